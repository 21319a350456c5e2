//! What an IK solve must achieve (the [`Task`]) and how the orientation error is measured
//! ([`OrientationError`]).
//!
//! The numeric solvers work with an error vector `e` (six entries, zero beyond the task's rows)
//! and a task Jacobian `J_e` such that `e(q + δq) ≈ e(q) − J_e·δq`; [`task_error`] builds both
//! from the world-aligned end-effector Jacobian `J = [J_v; J_ω]` (rows linear then angular).
//!
//! # Position
//!
//! `e_p = p_d − p`, `J_e = J_v` (every task has the position rows, all three or a subset).
//!
//! # Orientation (Siciliano et al. 2009, §3.7.3)
//!
//! - [`OrientationError::RotationVector`] (the default): the SO(3) logarithm
//!   `e_o = log(R_d·Rᵀ)` (world frame). Since `d/dt (R_d·Rᵀ) = −(R_d·Rᵀ)·S(ω)`, its exact rate is
//!   `ė_o = −J_r⁻¹(e_o)·ω` with the right Jacobian of SO(3),
//!   `J_r⁻¹(φ) = I + ½S(φ) + (1/θ² − (1 + cos θ)/(2θ·sin θ))·S(φ)²` (Chirikjian 2012, vol. 2,
//!   §10.6; Barfoot 2017, eq. 7.77), so `J_e = J_r⁻¹(e_o)·J_ω` and Newton's step is exact to first
//!   order at any error, not only near the target.
//! - [`OrientationError::Quaternion`]: the vector part of the error quaternion
//!   `Q_e = Q_d ∗ Q⁻¹` (sign chosen so that `η_e ≥ 0`),
//!   `e_o = η·ε_d − η_d·ε − S(ε_d)·ε` (eq. 3.91). From `Q̇ = ½(0, ω) ∗ Q`,
//!   `ε̇_e = −½(η_e·I + S(ε_e))·ω`, so `J_e = ½(η_e·I + S(ε_e))·J_ω`.
//! - [`OrientationError::Euler`]: `e_o = φ_d − φ` for a set of Euler angles (each difference
//!   wrapped to (−π, π], the target's branch nearest the current angles), with the analytical
//!   Jacobian `J_e = T(φ)⁻¹·J_ω`, where `ω = T(φ)·φ̇` (eq. 3.64 generalised to every sequence:
//!   for intrinsic `R = R_a1(φ1)R_a2(φ2)R_a3(φ3)`, `T = [e_a1, R_a1·e_a2, R_a1·R_a2·e_a3]`). At a
//!   representation singularity T is inverted with damping `EULER_DAMPING` — the weak point
//!   that comparing the three shows.
//!
//! # Tasks
//!
//! - [`Task::Pose`]: the full pose (6 rows).
//! - [`Task::Position`]: the position only (3 rows).
//! - [`Task::Axis`]: position plus the alignment of a tool axis `a` (in the end-effector frame)
//!   with the target's same axis, the rotation about it free (5 rows). The axis moves with the
//!   tool, so no fixed world-frame mask expresses it: the two orientation rows are the
//!   components of the rotation vector taking `R·a` onto `R_d·a` along two directions `b₁, b₂ ⊥ R·a`
//!   recomputed at every step, `J_e = [J_v; b₁ᵀJ_ω; b₂ᵀJ_ω]`.
//! - [`Task::Rows`]: a subset of the world-frame rows `x, y, z, rx, ry, rz` ([`TaskSpace`]), for
//!   arms with fewer than six joints (planar arms, SCARA, gantries).

use nalgebra::{Matrix3, Matrix6xX, Rotation3, Vector3, Vector6};

use crate::error::{check_finite, Error, Result};
use crate::kinematics::TaskSpace;
use crate::model::Model;
use crate::spatial::{
    log_so3, quat_from_rotation, rot_x, rot_y, rot_z, rotation_to_euler, skew, EulerKind,
    EulerSequence, Transform,
};

use super::analytic::geometry::any_perpendicular;

/// Damping λ of `(TᵀT + λ²I)⁻¹Tᵀ` used for the Euler-angle rate matrix T when
/// `|det T| < EULER_SINGULAR_DET` (gimbal lock).
pub const EULER_DAMPING: f64 = 1e-3;
/// Below this `|det T|` the Euler-angle rate matrix is treated as singular.
pub const EULER_SINGULAR_DET: f64 = 1e-9;

/// How the orientation error is measured (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OrientationError {
    /// The rotation vector `log(R_d·Rᵀ)`, with the exact SO(3) Jacobian (default).
    #[default]
    RotationVector,
    /// The vector part of the error quaternion.
    Quaternion,
    /// Differences of Euler angles of a sequence and kind (roll-pitch-yaw is
    /// `Euler(EulerSequence::Xyz, EulerKind::Extrinsic)`).
    Euler(EulerSequence, EulerKind),
}

/// What the end effector must achieve (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Task {
    /// Position and orientation.
    #[default]
    Pose,
    /// Position only.
    Position,
    /// Position and the direction of a tool axis; the rotation about that axis is free.
    Axis {
        /// The unit axis in the end-effector frame (for instance `[0, 0, 1]`, the approach
        /// direction).
        tool_axis: Vector3<f64>,
    },
    /// A subset of the world-frame rows.
    Rows(TaskSpace),
}

impl Task {
    /// The task a model's structure gives its end effector: [`TaskSpace::from_structure`]
    /// (all six rows for a spatial 6- or 7-joint arm, `x, y, rz` for a planar 3R arm in the
    /// x-y plane, `x, y, z` for a gantry, …) as a task.
    pub fn for_model(model: &Model) -> Task {
        let t = TaskSpace::from_structure(model);
        if t == TaskSpace::FULL {
            Task::Pose
        } else if t == TaskSpace::POSITION {
            Task::Position
        } else {
            Task::Rows(t)
        }
    }

    /// The 5-DOF task aligning `tool_axis` (end-effector frame, normalised here).
    pub fn axis(tool_axis: Vector3<f64>) -> Result<Task> {
        check_finite("tool axis", tool_axis.as_slice())?;
        let n = tool_axis.norm();
        if n < 1e-12 {
            return Err(Error::invalid("tool axis", "must not be zero"));
        }
        Ok(Task::Axis {
            tool_axis: tool_axis / n,
        })
    }

    /// Number of rows.
    pub fn dim(&self) -> usize {
        match self {
            Task::Pose => 6,
            Task::Position => 3,
            Task::Axis { .. } => 5,
            Task::Rows(t) => t.dim(),
        }
    }

    /// Checks a [`Task::Axis`] built by hand (unit, finite axis).
    pub fn validate(&self) -> Result<()> {
        if let Task::Axis { tool_axis } = self {
            check_finite("tool axis", tool_axis.as_slice())?;
            if (tool_axis.norm() - 1.0).abs() > 1e-9 {
                return Err(Error::invalid(
                    "tool axis",
                    "must be a unit vector (use Task::axis)",
                ));
            }
        }
        Ok(())
    }

    /// The world-frame row mask of the task's Jacobian as [`task_error`] writes it (the axis
    /// task's rows 3 and 4 are its two alignment rows).
    pub fn task_space(&self) -> TaskSpace {
        match self {
            Task::Pose => TaskSpace::FULL,
            Task::Position => TaskSpace::POSITION,
            Task::Axis { .. } => TaskSpace::from_rows([true, true, true, true, true, false])
                .unwrap_or(TaskSpace::FULL),
            Task::Rows(t) => *t,
        }
    }

    /// The residuals of `current` against `target` for this task: the norm of the position
    /// error over the task's position rows (m), and the orientation error (rad): the angle of
    /// `R_d·Rᵀ` for a pose, the angle between the tool axes for an axis task, the norm of the
    /// selected components of `log(R_d·Rᵀ)` for rows, 0 for a position task.
    pub fn residuals(&self, current: &Transform, target: &Transform) -> (f64, f64) {
        let dp = target.translation.vector - current.translation.vector;
        match self {
            Task::Pose => (
                dp.norm(),
                rotation_angle(&current.rotation, &target.rotation),
            ),
            Task::Position => (dp.norm(), 0.0),
            Task::Axis { tool_axis } => {
                let a = current.rotation * tool_axis;
                let ad = target.rotation * tool_axis;
                (dp.norm(), a.cross(&ad).norm().atan2(a.dot(&ad)))
            }
            Task::Rows(t) => {
                let w = log_so3(&(target.rotation * current.rotation.transpose()));
                // Folded from +0 (an empty f64 `sum` is −0, which would print as "-0").
                let pos = (0..3)
                    .filter(|&r| t.contains(r))
                    .fold(0.0, |acc, r| acc + dp[r] * dp[r]);
                let rot = (0..3)
                    .filter(|&r| t.contains(r + 3))
                    .fold(0.0, |acc, r| acc + w[r] * w[r]);
                (pos.sqrt(), rot.sqrt())
            }
        }
    }
}

/// The angle of the rotation `R_d·Rᵀ` (rad), accurate at small angles.
pub fn rotation_angle(current: &Rotation3<f64>, target: &Rotation3<f64>) -> f64 {
    let m = (target * current.transpose()).into_inner();
    let v = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    );
    (0.5 * v.norm()).atan2(0.5 * (m.trace() - 1.0))
}

/// `J_r⁻¹(φ)`, the inverse right Jacobian of SO(3) (see the module docs).
pub fn so3_right_jacobian_inverse(phi: &Vector3<f64>) -> Matrix3<f64> {
    let theta = phi.norm();
    let beta = if theta < 1e-4 {
        1.0 / 12.0 + theta * theta / 720.0
    } else {
        let h = 0.5 * theta;
        1.0 / (theta * theta) - h.cos() / h.sin() / (2.0 * theta)
    };
    let s = skew(phi);
    Matrix3::identity() + s * 0.5 + s * s * beta
}

/// The rate matrix T(φ) of Euler angles, `ω = T(φ)·φ̇` (world frame; see the module docs).
pub fn euler_rate_matrix(seq: EulerSequence, kind: EulerKind, angles: [f64; 3]) -> Matrix3<f64> {
    let rot = |axis: usize, a: f64| match axis {
        0 => rot_x(a),
        1 => rot_y(a),
        _ => rot_z(a),
    };
    let unit = |axis: usize| {
        let mut e = Vector3::zeros();
        e[axis] = 1.0;
        e
    };
    let ax = seq.axes();
    // Intrinsic order of the factors (outermost first) and the angle index of each.
    let (order, idx) = match kind {
        EulerKind::Intrinsic => ([ax[0], ax[1], ax[2]], [0, 1, 2]),
        EulerKind::Extrinsic => ([ax[2], ax[1], ax[0]], [2, 1, 0]),
    };
    let r1 = rot(order[0], angles[idx[0]]);
    let r12 = r1 * rot(order[1], angles[idx[1]]);
    let cols = [unit(order[0]), r1 * unit(order[1]), r12 * unit(order[2])];
    let mut t = Matrix3::zeros();
    for k in 0..3 {
        t.set_column(idx[k], &cols[k]);
    }
    t
}

/// Fills the error `e` and the task Jacobian `jt` (6 × n; rows beyond the task zero) for the
/// end effector at `current` with world-aligned Jacobian `j`, against `target`, so that
/// `e(q + δq) ≈ e(q) − jt·δq` (module docs). Returns the residuals of [`Task::residuals`].
/// Allocates nothing.
pub fn task_error(
    task: &Task,
    orientation: OrientationError,
    current: &Transform,
    target: &Transform,
    j: &Matrix6xX<f64>,
    e: &mut Vector6<f64>,
    jt: &mut Matrix6xX<f64>,
) -> (f64, f64) {
    let n = j.ncols();
    let dp = target.translation.vector - current.translation.vector;
    e.fill(0.0);
    jt.fill(0.0);
    let pos_rows = match task {
        Task::Rows(t) => [t.contains(0), t.contains(1), t.contains(2)],
        _ => [true; 3],
    };
    for r in 0..3 {
        if pos_rows[r] {
            e[r] = dp[r];
            jt.row_mut(r).copy_from(&j.row(r));
        }
    }
    let jw = j.fixed_rows::<3>(3);
    match task {
        Task::Position => {}
        Task::Axis { tool_axis } => {
            let a = current.rotation * tool_axis;
            let ad = target.rotation * tool_axis;
            let n_axis = a.cross(&ad);
            let (s, c) = (n_axis.norm(), a.dot(&ad));
            let phi = if s > 1e-300 {
                n_axis * (s.atan2(c) / s)
            } else if c > 0.0 {
                Vector3::zeros()
            } else {
                any_perpendicular(&a) * std::f64::consts::PI
            };
            let b1 = any_perpendicular(&a);
            let b2 = a.cross(&b1);
            e[3] = b1.dot(&phi);
            e[4] = b2.dot(&phi);
            for k in 0..n {
                let w = Vector3::new(jw[(0, k)], jw[(1, k)], jw[(2, k)]);
                jt[(3, k)] = b1.dot(&w);
                jt[(4, k)] = b2.dot(&w);
            }
        }
        Task::Pose | Task::Rows(_) => {
            let (eo, m) = orientation_rows(orientation, current, target);
            let rot_rows = match task {
                Task::Rows(t) => [t.contains(3), t.contains(4), t.contains(5)],
                _ => [true; 3],
            };
            for k in 0..n {
                let w = Vector3::new(jw[(0, k)], jw[(1, k)], jw[(2, k)]);
                let col = m * w;
                for r in 0..3 {
                    if rot_rows[r] {
                        jt[(3 + r, k)] = col[r];
                    }
                }
            }
            for r in 0..3 {
                if rot_rows[r] {
                    e[3 + r] = eo[r];
                }
            }
        }
    }
    task.residuals(current, target)
}

/// The orientation error and the matrix M with `ė_o = −M·ω` (module docs).
fn orientation_rows(
    kind: OrientationError,
    current: &Transform,
    target: &Transform,
) -> (Vector3<f64>, Matrix3<f64>) {
    match kind {
        OrientationError::RotationVector => {
            let eo = log_so3(&(target.rotation * current.rotation.transpose()));
            (eo, so3_right_jacobian_inverse(&eo))
        }
        OrientationError::Quaternion => {
            let q = quat_from_rotation(&current.rotation);
            let qd = quat_from_rotation(&target.rotation);
            let qe = qd * q.inverse();
            let (mut eta, mut eps) = (qe.w, qe.imag());
            if eta < 0.0 {
                eta = -eta;
                eps = -eps;
            }
            (eps, (Matrix3::identity() * eta + skew(&eps)) * 0.5)
        }
        OrientationError::Euler(seq, k) => {
            let cur = rotation_to_euler(seq, k, &current.rotation).primary;
            let tgt = rotation_to_euler(seq, k, &target.rotation);
            let diff = |b: &[f64; 3]| -> Vector3<f64> {
                Vector3::new(
                    super::wrap_angle(b[0] - cur[0]),
                    super::wrap_angle(b[1] - cur[1]),
                    super::wrap_angle(b[2] - cur[2]),
                )
            };
            let (d1, d2) = (diff(&tgt.primary), diff(&tgt.secondary));
            let eo = if d1.norm() <= d2.norm() { d1 } else { d2 };
            let t = euler_rate_matrix(seq, k, cur);
            let inv = if t.determinant().abs() >= EULER_SINGULAR_DET {
                t.try_inverse().unwrap_or_else(Matrix3::zeros)
            } else {
                let l2 = EULER_DAMPING * EULER_DAMPING;
                (t.transpose() * t + Matrix3::identity() * l2)
                    .try_inverse()
                    .map(|m| m * t.transpose())
                    .unwrap_or_else(Matrix3::zeros)
            };
            (eo, inv)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{euler_to_rotation, exp_so3};

    #[test]
    fn right_jacobian_inverse_matches_finite_differences() {
        let phi = Vector3::new(0.4, -1.1, 0.9);
        let jinv = so3_right_jacobian_inverse(&phi);
        // exp(φ + δ) ≈ exp(φ)·exp(J_r(φ)δ): check log(exp(φ)·exp(w)) ≈ φ + J_r⁻¹ w.
        let w = Vector3::new(1e-6, -2e-6, 0.5e-6);
        let moved = log_so3(&(exp_so3(&phi) * exp_so3(&w)));
        assert!(((moved - phi) - jinv * w).norm() < 1e-11);
    }

    #[test]
    fn euler_rate_matrix_maps_angle_rates_to_angular_velocity() {
        for (seq, kind) in [
            (EulerSequence::Zyz, EulerKind::Intrinsic),
            (EulerSequence::Xyz, EulerKind::Extrinsic),
            (EulerSequence::Zxy, EulerKind::Intrinsic),
        ] {
            let a = [0.3, -0.7, 1.1];
            let rate = Vector3::new(0.2, -0.5, 0.9);
            let h = 1e-7;
            let r0 = euler_to_rotation(seq, kind, a);
            let a1 = [a[0] + h * rate[0], a[1] + h * rate[1], a[2] + h * rate[2]];
            let r1 = euler_to_rotation(seq, kind, a1);
            let w = log_so3(&(r1 * r0.transpose())) / h;
            let t = euler_rate_matrix(seq, kind, a);
            assert!((t * rate - w).norm() < 1e-6, "{seq:?} {kind:?}");
        }
    }
}
