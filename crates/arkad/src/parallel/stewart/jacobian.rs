//! The Jacobian of the Stewart-Gough platform and its statics.
//!
//! # Velocities
//!
//! The platform twist is `ẋ = (v, ω)`, linear first as everywhere in arkad: `v` is the
//! velocity of the platform frame's origin and `ω` the platform's angular velocity, both in
//! base axes. Leg `i` has vector `lᵢ = t + R·pᵢ − bᵢ`, unit vector `nᵢ`, and
//! `l̇ᵢ = v + ω × (R·pᵢ)`, so its length changes at
//!
//! ```text
//! L̇ᵢ = nᵢ·l̇ᵢ = nᵢᵀ v + ((R·pᵢ) × nᵢ)ᵀ ω,        i.e.   L̇ = J ẋ,
//! J = [ n₁ᵀ  ((R·p₁) × n₁)ᵀ ; … ; n₆ᵀ  ((R·p₆) × n₆)ᵀ ]        (6 × 6)
//! ```
//!
//! (Merlet, *Parallel Robots*, 2nd ed., 2006, §3.1.1 and §5.2, the "inverse Jacobian" `J⁻¹` in
//! his notation). Its rows are the Plücker coordinates of the leg lines about the platform
//! origin.
//!
//! # Statics
//!
//! By virtual work, `τᵀ δL = wᵀ δx` for leg forces `τ` (N, positive when a leg pushes the
//! platform away from the base, along `nᵢ`) and the wrench `w = (f, m)` the legs exert on the
//! platform (force, and moment about the platform origin, base axes):
//!
//! ```text
//! w = Jᵀ τ          and, away from singularities,   τ = J⁻ᵀ w.
//! ```
//!
//! To hold an external load `w_ext` on the platform, the legs must exert `w = −w_ext`
//! (Merlet 2006, §6.1).

use nalgebra::{Matrix6, Vector6};

use super::ik::leg_vectors;
use super::StewartPlatform;
use crate::error::{Error, Result};
use crate::spatial::{Transform, TransformExt};

/// The 6×6 Jacobian `J` with `L̇ = J·(v, ω)` (module docs). Allocation-free.
///
/// Errors: a non-finite pose, or a leg of zero length (its direction is undefined).
///
/// ```
/// use arkad::parallel::{pose_from_xyz_rpy, robots, stewart_ik, stewart_jacobian};
/// use nalgebra::Vector6;
///
/// let hexapod = robots::stewart("stewart-6-6").unwrap();
/// let pose = pose_from_xyz_rpy([0.0, 0.01, 0.37, 0.02, 0.0, 0.1]);
/// let j = stewart_jacobian(&hexapod, &pose).unwrap();
/// // Moving up at 1 mm/s lengthens every leg by its vertical direction cosine.
/// let rates = j * Vector6::new(0.0, 0.0, 1e-3, 0.0, 0.0, 0.0);
/// let ik = stewart_ik(&hexapod, &pose).unwrap();
/// assert!((rates[0] - 1e-3 * ik.legs[0].z / ik.lengths[0]).abs() < 1e-15);
/// ```
pub fn stewart_jacobian(platform: &StewartPlatform, pose: &Transform) -> Result<Matrix6<f64>> {
    if pose.to_matrix4().iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid("pose", "must be finite"));
    }
    let legs = leg_vectors(platform, pose);
    let mut j = Matrix6::zeros();
    for (i, l) in legs.iter().enumerate() {
        let len = l.norm();
        if !(len > 0.0) {
            return Err(Error::Singular {
                what: "Stewart Jacobian".into(),
                why: format!("leg {} has zero length", i + 1),
            });
        }
        fill_row(
            &mut j,
            i,
            &(l / len),
            &(pose.rotation * platform.platform_points()[i]),
        );
    }
    Ok(j)
}

/// Writes row `i` of the Jacobian: `[nᵀ, (r × n)ᵀ]` with `r = R·pᵢ`.
pub(crate) fn fill_row(
    j: &mut Matrix6<f64>,
    i: usize,
    n: &nalgebra::Vector3<f64>,
    r: &nalgebra::Vector3<f64>,
) {
    let m = r.cross(n);
    for k in 0..3 {
        j[(i, k)] = n[k];
        j[(i, k + 3)] = m[k];
    }
}

/// The wrench `w = Jᵀ τ` (force then moment about the platform origin, base axes) that leg
/// forces `τ` exert on the platform.
pub fn platform_wrench(jacobian: &Matrix6<f64>, leg_forces: &Vector6<f64>) -> Vector6<f64> {
    jacobian.transpose() * leg_forces
}

/// The leg forces `τ = J⁻ᵀ w` that exert wrench `w` on the platform; `None` at a singularity,
/// where `Jᵀ` cannot be inverted (some wrenches cannot be resisted).
///
/// ```
/// use arkad::parallel::{leg_forces, platform_wrench, pose_from_xyz_rpy, robots, stewart_jacobian};
/// use nalgebra::Vector6;
///
/// let hexapod = robots::stewart("stewart-6-6").unwrap();
/// let j = stewart_jacobian(&hexapod, hexapod.home()).unwrap();
/// let hold = Vector6::new(0.0, 0.0, 98.1, 0.0, 0.0, 0.0); // 10 kg held up
/// let tau = leg_forces(&j, &hold).unwrap();
/// assert!((platform_wrench(&j, &tau) - hold).amax() < 1e-9);
/// ```
pub fn leg_forces(jacobian: &Matrix6<f64>, wrench: &Vector6<f64>) -> Option<Vector6<f64>> {
    jacobian.transpose().lu().solve(wrench)
}
