//! The Jacobian of the delta robot, its statics and its singularities.
//!
//! Each lower arm keeps its length: `gᵢ = ‖sᵢ‖² − b² = 0` with `sᵢ = p + Rz(φᵢ)·(r, 0, 0) −
//! Eᵢ(θᵢ)` the lower-arm vector from elbow to platform joint. Differentiating,
//!
//! ```text
//! sᵢᵀ ṗ = (sᵢ · E'ᵢ(θᵢ)) θ̇ᵢ,    i.e.   A ṗ = B θ̇,    A = [s₁ᵀ; s₂ᵀ; s₃ᵀ],  B = diag(sᵢ·E'ᵢ)
//! ṗ = J θ̇,   J = A⁻¹ B
//! ```
//!
//! (Gosselin & Angeles, "Singularity analysis of closed-loop kinematic chains", *IEEE TRA*
//! 6(3), 1990, who name the two ways this fails):
//!
//! - **parallel singularity** (type II), `det A = 0`: the three lower arms are coplanar or
//!   parallel, the platform moves with the actuators locked and the sphere intersection of
//!   [`super::fk`] degenerates;
//! - **serial singularity** (type I), some `sᵢ·E'ᵢ = 0`: a lower arm lies in the plane of its
//!   upper arm's motion, fully stretched or folded, at the edge of the workspace.
//!
//! The distances reported are the inverse condition number of `A` with unit rows (1 when the
//! lower arms are mutually orthogonal) and `min |sᵢ·E'ᵢ| / (a·b)` = the smallest `|cos|` of the
//! angle between a lower arm and its elbow's velocity direction.
//!
//! Statics: by virtual work the actuator torques that balance a force `f` applied to the
//! platform (base axes) are `τ = −Jᵀ f`, and the torques that make the platform push with `f`
//! are `Jᵀ f`.

use nalgebra::{Matrix3, Vector3};

use super::DeltaRobot;
use crate::error::{check_finite, Result};

/// Distance (inverse condition number, or `|cos|`) below which a configuration is reported
/// singular.
pub const DELTA_SINGULARITY_TOLERANCE: f64 = 1e-8;

/// The Jacobian of a delta configuration and its distances to the two kinds of singularity.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct DeltaJacobian {
    /// `J = A⁻¹B` with `ṗ = J θ̇` (m/rad); `None` at a parallel singularity.
    pub jacobian: Option<Matrix3<f64>>,
    /// `A`: rows are the lower-arm vectors `sᵢᵀ`, m.
    pub a: Matrix3<f64>,
    /// The diagonal of `B`: `sᵢ · E'ᵢ`, m².
    pub b: Vector3<f64>,
    /// Inverse condition number of `A` with unit rows, in `[0, 1]`.
    pub parallel_distance: f64,
    /// `min |sᵢ·E'ᵢ| / (a·b)`, in `[0, 1]`.
    pub serial_distance: f64,
    /// `parallel_distance < DELTA_SINGULARITY_TOLERANCE`.
    pub parallel_singular: bool,
    /// `serial_distance < DELTA_SINGULARITY_TOLERANCE`.
    pub serial_singular: bool,
}

/// The Jacobian at actuator angles `angles` and the matching platform position `position`
/// (from [`super::fk`] or the input of [`super::ik`]). Allocation-free.
///
/// Errors: non-finite input.
///
/// ```
/// use arkad::parallel::{delta_fk, delta_jacobian, robots};
/// use nalgebra::Vector3;
///
/// let delta = robots::delta("delta").unwrap();
/// let angles = [0.4, 0.5, 0.6];
/// let p = delta_fk(&delta, &angles).unwrap().position;
/// let j = delta_jacobian(&delta, &angles, &p).unwrap();
/// let dq = Vector3::new(1e-7, -2e-7, 1e-7);
/// let p2 = delta_fk(&delta, &[0.4 + 1e-7, 0.5 - 2e-7, 0.6 + 1e-7]).unwrap().position;
/// assert!((j.jacobian.unwrap() * dq - (p2 - p)).amax() < 1e-12);
/// ```
pub fn delta_jacobian(
    robot: &DeltaRobot,
    angles: &[f64; 3],
    position: &Vector3<f64>,
) -> Result<DeltaJacobian> {
    check_finite("actuator angles", angles)?;
    check_finite("position", position.as_slice())?;
    let s: [Vector3<f64>; 3] =
        std::array::from_fn(|i| robot.platform_joint(i, position) - robot.elbow(i, angles[i]));
    let a = Matrix3::from_rows(&[s[0].transpose(), s[1].transpose(), s[2].transpose()]);
    let b = Vector3::from_fn(|i, _| s[i].dot(&robot.elbow_derivative(i, angles[i])));
    let unit = Matrix3::from_rows(&std::array::from_fn::<_, 3, _>(|i| {
        let n = s[i].norm();
        if n > 0.0 {
            (s[i] / n).transpose()
        } else {
            s[i].transpose()
        }
    }));
    let sv = unit.singular_values();
    let parallel_distance = if sv.max() > 0.0 {
        sv.min() / sv.max()
    } else {
        0.0
    };
    let ab = robot.upper_arm() * robot.lower_arm();
    let serial_distance = b.iter().map(|v| v.abs() / ab).fold(f64::INFINITY, f64::min);
    let parallel_singular = parallel_distance < DELTA_SINGULARITY_TOLERANCE;
    let jacobian = if parallel_singular {
        None
    } else {
        a.lu().solve(&Matrix3::from_diagonal(&b))
    };
    Ok(DeltaJacobian {
        jacobian,
        a,
        b,
        parallel_distance,
        serial_distance,
        parallel_singular,
        serial_singular: serial_distance < DELTA_SINGULARITY_TOLERANCE,
    })
}

/// The actuator torques `τ = Jᵀ f` that make the platform exert force `f` (N, base axes);
/// `−Jᵀ f` balances a load `f` applied to it.
pub fn delta_torques(jacobian: &Matrix3<f64>, force: &Vector3<f64>) -> Vector3<f64> {
    jacobian.transpose() * force
}
