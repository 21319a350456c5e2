//! Orientation interpolation between a start and an end orientation (Siciliano et al. 2009,
//! §4.3.2, eq. 4.41–4.43, axis-angle form): with `R_iᵀR_f = exp(θ k̂)` (`k̂` in the start frame),
//! `R(σ) = R_i exp(σθ k̂)` for a progress `σ ∈ [0, 1]`; the angular velocity in the world frame is
//! `ω = σ̇ θ R_i k̂` and its derivative `σ̈ θ R_i k̂` (constant axis). With `σ` linear in time this
//! is the constant-angular-velocity rotation about the axis-angle axis; it coincides with the
//! quaternion slerp between the two orientations (the shorter way, `θ ≤ π`).

use nalgebra::{Rotation3, Vector3};

use crate::spatial::axis_angle::{exp_so3, log_so3};

/// Interpolation between two orientations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientationInterp {
    start: Rotation3<f64>,
    /// `θ k̂` in the start frame.
    rotvec: Vector3<f64>,
}

/// Orientation, angular velocity and angular acceleration (world frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientationPoint {
    /// `world_from_tool` rotation.
    pub rotation: Rotation3<f64>,
    /// Angular velocity (rad/s).
    pub omega: Vector3<f64>,
    /// Angular acceleration (rad/s²).
    pub omega_dot: Vector3<f64>,
}

impl OrientationInterp {
    /// From `start` to `end`.
    pub fn new(start: Rotation3<f64>, end: Rotation3<f64>) -> Self {
        Self {
            start,
            rotvec: log_so3(&(start.transpose() * end)),
        }
    }

    /// The rotation angle `θ` (rad).
    pub fn angle(&self) -> f64 {
        self.rotvec.norm()
    }

    /// At progress `sigma` with rates `sigma_d`, `sigma_dd`.
    pub fn at(&self, sigma: f64, sigma_d: f64, sigma_dd: f64) -> OrientationPoint {
        let w = self.start * self.rotvec;
        OrientationPoint {
            rotation: self.start * exp_so3(&(sigma * self.rotvec)),
            omega: sigma_d * w,
            omega_dot: sigma_dd * w,
        }
    }
}
