//! Singularities of the Stewart-Gough platform and the distance to them.
//!
//! At a (parallel, "type II") singularity the Jacobian `J` of [`super::stewart_jacobian`]
//! loses rank: the leg lines become linearly dependent, the platform gains an uncontrolled
//! motion with the legs locked, and some wrenches need infinite leg forces (Gosselin & Angeles,
//! "Singularity analysis of closed-loop kinematic chains", *IEEE TRA* 6(3), 1990; Merlet 2006,
//! ch. 6). `det J = 0` detects it.
//!
//! `det J` has units (m³) and no scale, so the distance is measured on the dimensionally
//! homogeneous Jacobian `Jₕ = [J_v, J_ω/ℓ]`, which maps `(v, ℓ·ω)` to leg rates, with `ℓ` the
//! platform's characteristic length ([`StewartPlatform::characteristic_length`]). Its smallest
//! singular value `σ_min` is the spectral-norm distance from `Jₕ` to the nearest singular
//! matrix (Eckart-Young; Golub & Van Loan, *Matrix Computations*, 4th ed., 2013, Thm. 2.4.8),
//! and `σ_min/σ_max` is the inverse condition number, 1 for an isotropic pose and 0 at a
//! singularity.

use nalgebra::Matrix6;

use super::jacobian::stewart_jacobian;
use super::StewartPlatform;
use crate::error::Result;
use crate::spatial::Transform;

/// Inverse condition number `σ_min/σ_max` of the homogeneous Jacobian below which a pose is
/// reported as singular (a relative perturbation of this size of the leg geometry makes `J`
/// singular, at the level of double-precision round-off in `J⁻¹`).
pub const SINGULARITY_TOLERANCE: f64 = 1e-8;

/// How close a pose is to a singularity.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SingularityMeasure {
    /// `det J` (m³).
    pub det: f64,
    /// `det Jₕ` (dimensionless).
    pub det_homogeneous: f64,
    /// Smallest singular value of `Jₕ`: the distance to the nearest singular Jacobian.
    pub sigma_min: f64,
    /// Largest singular value of `Jₕ`.
    pub sigma_max: f64,
    /// `σ_min/σ_max` in `[0, 1]`.
    pub inverse_condition: f64,
    /// Whether `inverse_condition < SINGULARITY_TOLERANCE`.
    pub singular: bool,
}

/// The homogeneous Jacobian `Jₕ = [J_v, J_ω/ℓ]` (module docs).
pub fn homogeneous_jacobian(platform: &StewartPlatform, j: &Matrix6<f64>) -> Matrix6<f64> {
    let mut jh = *j;
    let ell = platform.characteristic_length();
    for c in 3..6 {
        for r in 0..6 {
            jh[(r, c)] /= ell;
        }
    }
    jh
}

/// The singularity measures of a pose (module docs). Allocation-free.
///
/// ```
/// use arkad::parallel::{pose_from_xyz_rpy, robots, stewart_singularity};
///
/// let hexapod = robots::stewart("stewart-6-6").unwrap();
/// let m = stewart_singularity(&hexapod, hexapod.home()).unwrap();
/// assert!(!m.singular && m.inverse_condition > 0.05);
/// ```
pub fn stewart_singularity(
    platform: &StewartPlatform,
    pose: &Transform,
) -> Result<SingularityMeasure> {
    let j = stewart_jacobian(platform, pose)?;
    Ok(measure(platform, &j))
}

/// The singularity measures of a Jacobian already computed at a pose.
pub fn measure(platform: &StewartPlatform, j: &Matrix6<f64>) -> SingularityMeasure {
    let jh = homogeneous_jacobian(platform, j);
    let s = jh.singular_values();
    let sigma_max = s.max();
    let sigma_min = s.min();
    let inverse_condition = if sigma_max > 0.0 {
        sigma_min / sigma_max
    } else {
        0.0
    };
    SingularityMeasure {
        det: j.determinant(),
        det_homogeneous: jh.determinant(),
        sigma_min,
        sigma_max,
        inverse_condition,
        singular: inverse_condition < SINGULARITY_TOLERANCE,
    }
}
