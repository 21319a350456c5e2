//! Inverse kinematics of the Stewart-Gough platform, in closed form.
//!
//! For the pose `(R, t)` of the platform frame in the base frame, leg `i` is the vector
//! `lᵢ = t + R·pᵢ − bᵢ` from its base point to its platform point and its length is
//! `Lᵢ = ‖lᵢ‖` (Merlet, *Parallel Robots*, 2nd ed., 2006, §3.1, eq. 3.1). The unit vectors
//! `nᵢ = lᵢ/Lᵢ` are the rows of the Jacobian ([`super::stewart_jacobian`]).

use nalgebra::Vector3;

use super::{LimitViolation, StewartPlatform};
use crate::error::{Error, Result};
use crate::spatial::{Transform, TransformExt};

/// Whether the pose can be taken within the model's limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StewartIkStatus {
    /// Every leg length and joint angle is within its limits.
    WithinLimits,
    /// The first limit the pose violates (leg lengths are checked before joint angles).
    OutOfLimits(LimitViolation),
}

/// Leg vectors and lengths of a platform pose.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct StewartIk {
    /// `lᵢ = t + R·pᵢ − bᵢ`, base frame, m.
    pub legs: [Vector3<f64>; 6],
    /// `Lᵢ = ‖lᵢ‖`, m.
    pub lengths: [f64; 6],
    /// Within the limits, or the first violated limit.
    pub status: StewartIkStatus,
}

impl StewartIk {
    /// Whether every limit is met.
    pub fn within_limits(&self) -> bool {
        self.status == StewartIkStatus::WithinLimits
    }
}

/// The leg vectors `lᵢ = t + R·pᵢ − bᵢ` (no checks, no allocation).
pub fn leg_vectors(platform: &StewartPlatform, pose: &Transform) -> [Vector3<f64>; 6] {
    let b = platform.base_points();
    let p = platform.platform_points();
    std::array::from_fn(|i| pose.translation.vector + pose.rotation * p[i] - b[i])
}

/// Inverse kinematics: the leg vectors and lengths for a platform pose, and whether the pose
/// respects the leg and joint limits (a status, not an error). Allocation-free.
///
/// Errors: a pose with non-finite entries.
///
/// ```
/// use arkad::parallel::{pose_from_xyz_rpy, robots, stewart_ik};
///
/// let hexapod = robots::stewart("stewart-6-6").unwrap();
/// let ik = stewart_ik(&hexapod, &pose_from_xyz_rpy([0.01, 0.0, 0.38, 0.0, 0.05, 0.0])).unwrap();
/// assert!(ik.within_limits());
/// assert!((ik.lengths[0] - ik.legs[0].norm()).abs() < 1e-15);
/// ```
pub fn stewart_ik(platform: &StewartPlatform, pose: &Transform) -> Result<StewartIk> {
    if pose.to_matrix4().iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid("pose", "must be finite"));
    }
    let legs = leg_vectors(platform, pose);
    let lengths = legs.map(|l| l.norm());
    // A platform 1e154 m away has finite legs whose squared lengths overflow: bad input, not
    // an infinite length.
    if let Some(l) = lengths.iter().find(|l| !l.is_finite()) {
        return Err(Error::invalid(
            "pose",
            format!("a leg length overflows the double range ({l}): give a pose within 1e150 m"),
        ));
    }
    let status = match platform
        .length_violation(&lengths)
        .or_else(|| platform.joint_violation(pose, &legs))
    {
        None => StewartIkStatus::WithinLimits,
        Some(v) => StewartIkStatus::OutOfLimits(v),
    };
    Ok(StewartIk {
        legs,
        lengths,
        status,
    })
}
