//! Geometric paths in operational space parametrised by arc length `s ∈ [0, L]`
//! (Siciliano et al. 2009, §4.3): the position `p(s)` and its derivatives with respect to `s`.
//! A trajectory is a path plus a timing law `s(t)`: `ṗ = p′ṡ`, `p̈ = p′s̈ + p″ṡ²`.

use nalgebra::Vector3;

/// The position and its first two arc-length derivatives at one `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    /// `p(s)` (m).
    pub p: Vector3<f64>,
    /// `dp/ds`, the unit tangent.
    pub dp: Vector3<f64>,
    /// `d²p/ds²`, the curvature vector (curvature κ = its norm).
    pub ddp: Vector3<f64>,
}

/// A path parametrised by arc length.
pub trait Path {
    /// Total length `L` (m).
    fn length(&self) -> f64;
    /// The point at `s`, clamped to `[0, L]`.
    fn at(&self, s: f64) -> PathPoint;
}

/// Checks a point is finite.
pub(crate) fn check_point(what: &str, p: &Vector3<f64>) -> crate::Result<()> {
    crate::error::check_finite(what, p.as_slice())
}
