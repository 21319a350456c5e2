//! Closed-loop inverse kinematics along a sampled end-effector trajectory (Siciliano et al.
//! 2009, §3.7.1–3.7.2; Sciavicco & Siciliano 1988).
//!
//! At sample k, with the task error `e_k` and task Jacobian `J_e` of
//! [`pose_error`](super::pose_error) at `q_k`, the joint velocity is
//!
//! ```text
//! pseudo-inverse:  q̇_k = J_e†·(ẋ_{d,k} + K·e_k) + (I − J_e†J_e)·q̇₀        (eq. 3.70, 3.54)
//! transpose:       q̇_k = J_eᵀ·K·e_k                                          (eq. 3.72)
//! ```
//!
//! integrated with explicit Euler, `q_{k+1} = q_k + Δt·q̇_k`. K is diagonal (1/s). `ẋ_d` is the
//! rate of the desired pose mapped into the error's coordinates: `[v_d; M_d·ω_d]` with
//! `M_d = J_l⁻¹(e_o)` for the rotation vector, `½(η_e·I − S(ε_e))` for the quaternion and `T(φ_d)⁻¹`
//! for Euler angles (the counterparts of `J_e`'s matrices, so that `ė = ẋ_d − J_e·q̇` exactly).
//! Given twists are used as `(v_d, ω_d)`; otherwise they are the finite differences
//! `(p_{k+1} − p_k)/Δt`, `log(R_{k+1}·R_kᵀ)/Δt` (zero at the last sample). The transpose variant
//! has no feed-forward: it tracks a moving target with a lag that shrinks as K grows.
//!
//! **Stability.** The discrete error obeys `e_{k+1} ≈ (I − Δt·K)·e_k` for the pseudo-inverse
//! variant, which is stable only for `0 < Δt·K_i < 2`; [`ClikSettings::validate`] rejects
//! gains outside it. **Singularities.** `J_e†` is damped near a singularity with Chiaverini's
//! rule, `λ² = (1 − (σ_min/ε)²)·λ_max²` for `σ_min < ε` (Chiaverini, Egeland & Kanestrøm 1991).
//! **Limits.** With [`LimitHandling::Enforce`] each `q_{k+1}` is clamped into the limits.

use nalgebra::{DVector, Matrix3, Matrix6, Matrix6xX, SymmetricEigen, Vector3, Vector6};

use super::nullspace::SecondaryGoal;
use super::numeric::{ee_pose_from_joints, LimitHandling};
use super::pose_error::{
    euler_rate_matrix, so3_right_jacobian_inverse, task_error, OrientationError, Task,
};
use crate::error::{check_finite, check_len, Error, Result};
use crate::kinematics::forward::forward_pass;
use crate::kinematics::{ee_jacobian, ReferenceFrame};
use crate::model::{Data, Model};
use crate::spatial::{log_so3, quat_from_rotation, rotation_to_euler, skew, Transform};

/// Which CLIK law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ClikVariant {
    /// `q̇ = J†(ẋ_d + K·e) + (I − J†J)·q̇₀` (default).
    #[default]
    PseudoInverse,
    /// `q̇ = Jᵀ·K·e`.
    Transpose,
}

/// Settings of [`clik`].
#[derive(Debug, Clone, PartialEq)]
pub struct ClikSettings {
    /// The law (default pseudo-inverse).
    pub variant: ClikVariant,
    /// Diagonal gain K (1/s; default 50 on every row). For the pseudo-inverse law `Δt·K < 2`.
    pub gain: [f64; 6],
    /// How the orientation error is measured (default the rotation vector).
    pub orientation: OrientationError,
    /// The task (`None`: [`Task::for_model`]).
    pub task: Option<Task>,
    /// Smallest singular value ε below which damping starts (default 0.01).
    pub damping_threshold: f64,
    /// The largest damping λ_max, reached at a singularity (default 0.05).
    pub max_damping: f64,
    /// A secondary goal, `q̇₀ = gain·∇w` (pseudo-inverse law only; default none).
    pub secondary: Option<SecondaryGoal>,
    /// Joint limits (default enforced by clamping).
    pub limits: LimitHandling,
}

impl Default for ClikSettings {
    fn default() -> Self {
        Self {
            variant: ClikVariant::PseudoInverse,
            gain: [50.0; 6],
            orientation: OrientationError::RotationVector,
            task: None,
            damping_threshold: 0.01,
            max_damping: 0.05,
            secondary: None,
            limits: LimitHandling::Enforce,
        }
    }
}

impl ClikSettings {
    /// Checks the values against the time step `dt` (s).
    pub fn validate(&self, dt: f64) -> Result<()> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::invalid("dt", format!("must be positive, got {dt}")));
        }
        check_finite("CLIK gain", &self.gain)?;
        if self.gain.iter().any(|k| *k < 0.0) {
            return Err(Error::invalid("CLIK gain", "must not be negative"));
        }
        if self.variant == ClikVariant::PseudoInverse && self.gain.iter().any(|k| k * dt >= 2.0) {
            return Err(Error::invalid(
                "CLIK gain",
                format!("Δt·K must stay below 2 for the explicit Euler loop to be stable (Δt = {dt} s, K = {:?})", self.gain),
            ));
        }
        if !(self.damping_threshold >= 0.0 && self.max_damping >= 0.0) {
            return Err(Error::invalid("CLIK damping", "must not be negative"));
        }
        if let Some(t) = &self.task {
            t.validate()?;
        }
        Ok(())
    }
}

/// The result of [`clik`]: one entry per trajectory sample.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ClikReport {
    /// `q_k`, the configuration at sample k (`q_0` is the start).
    pub q: Vec<DVector<f64>>,
    /// Position tracking error at each sample (m).
    pub position_error: Vec<f64>,
    /// Orientation tracking error at each sample (rad).
    pub rotation_error: Vec<f64>,
}

impl ClikReport {
    /// Largest position error (m).
    pub fn max_position_error(&self) -> f64 {
        self.position_error.iter().fold(0.0, |m, v| m.max(*v))
    }

    /// Largest orientation error (rad).
    pub fn max_rotation_error(&self) -> f64 {
        self.rotation_error.iter().fold(0.0, |m, v| m.max(*v))
    }

    /// Root-mean-square position error (m).
    pub fn rms_position_error(&self) -> f64 {
        rms(&self.position_error)
    }

    /// Root-mean-square orientation error (rad).
    pub fn rms_rotation_error(&self) -> f64 {
        rms(&self.rotation_error)
    }
}

fn rms(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else {
        (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
    }
}

/// `M_d` with `ė_o = M_d·ω_d − M·ω` (module docs).
fn target_rate_matrix(
    kind: OrientationError,
    current: &Transform,
    target: &Transform,
) -> Matrix3<f64> {
    match kind {
        OrientationError::RotationVector => {
            let eo = log_so3(&(target.rotation * current.rotation.transpose()));
            so3_right_jacobian_inverse(&-eo)
        }
        OrientationError::Quaternion => {
            let qe = quat_from_rotation(&target.rotation)
                * quat_from_rotation(&current.rotation).inverse();
            let (eta, eps) = if qe.w < 0.0 {
                (-qe.w, -qe.imag())
            } else {
                (qe.w, qe.imag())
            };
            (Matrix3::identity() * eta - skew(&eps)) * 0.5
        }
        OrientationError::Euler(seq, k) => {
            let phi = rotation_to_euler(seq, k, &target.rotation).primary;
            euler_rate_matrix(seq, k, phi)
                .try_inverse()
                .unwrap_or_else(Matrix3::zeros)
        }
    }
}

/// Follows the sampled trajectory `poses` (world_from_ee, one per Δt = `dt`) from `q0`
/// (module docs). `twists`, when given, are the desired `[v; ω]` (world frame, linear first)
/// at each sample. Returns the configuration and the tracking errors at every sample.
pub fn clik(
    model: &Model,
    data: &mut Data,
    q0: &[f64],
    poses: &[Transform],
    twists: Option<&[Vector6<f64>]>,
    dt: f64,
    settings: &ClikSettings,
) -> Result<ClikReport> {
    settings.validate(dt)?;
    model.check_q("q0", q0)?;
    if poses.is_empty() {
        return Err(Error::invalid("trajectory", "has no samples"));
    }
    if let Some(t) = twists {
        check_len("twists", t.len(), poses.len())?;
    }
    for p in poses {
        super::analytic::check_target(p)?;
    }
    if let Some(goal) = &settings.secondary {
        goal.validate(model)?;
    }
    let n = model.nq();
    let task = settings.task.unwrap_or_else(|| Task::for_model(model));
    let (lower, upper) = model.position_limits();
    let mut q = DVector::from_column_slice(q0);
    let (mut j, mut jt) = (Matrix6xX::zeros(n), Matrix6xX::zeros(n));
    let mut e = Vector6::zeros();
    let mut qd = DVector::zeros(n);
    let mut z = DVector::zeros(n);
    let mut scratch = settings
        .secondary
        .as_ref()
        .map(SecondaryGoal::data)
        .unwrap_or_default();
    let mut report = ClikReport {
        q: Vec::with_capacity(poses.len()),
        position_error: Vec::with_capacity(poses.len()),
        rotation_error: Vec::with_capacity(poses.len()),
    };
    let rows = task.task_space();
    for (k, target) in poses.iter().enumerate() {
        forward_pass(model, data, q.as_slice());
        let pose = ee_pose_from_joints(model, data);
        ee_jacobian(model, data, ReferenceFrame::LocalWorldAligned, &mut j)?;
        let (p, r) = task_error(
            &task,
            settings.orientation,
            &pose,
            target,
            &j,
            &mut e,
            &mut jt,
        );
        report.q.push(q.clone());
        report.position_error.push(p);
        report.rotation_error.push(r);
        if k + 1 == poses.len() {
            break;
        }
        let ke = Vector6::from_fn(|i, _| settings.gain[i] * e[i]);
        match settings.variant {
            ClikVariant::Transpose => qd.gemv_tr(1.0, &jt, &ke, 0.0),
            ClikVariant::PseudoInverse => {
                let (v, w) = match twists {
                    Some(t) => (
                        t[k].fixed_rows::<3>(0).into_owned(),
                        t[k].fixed_rows::<3>(3).into_owned(),
                    ),
                    None => {
                        let next = &poses[k + 1];
                        (
                            (next.translation.vector - target.translation.vector) / dt,
                            log_so3(&(next.rotation * target.rotation.transpose())) / dt,
                        )
                    }
                };
                let md = target_rate_matrix(settings.orientation, &pose, target);
                let wd: Vector3<f64> = md * w;
                let mut xd = Vector6::zeros();
                for i in 0..3 {
                    if rows.contains(i) {
                        xd[i] = v[i];
                    }
                }
                if let Task::Pose | Task::Rows(_) = task {
                    for i in 0..3 {
                        if rows.contains(3 + i) {
                            xd[3 + i] = wd[i];
                        }
                    }
                }
                let rhs = xd + ke;
                let (a, unused) = gram(&jt, &rows);
                let eig = SymmetricEigen::new(a);
                let y = damped_solve(&eig, &rhs, &unused, settings);
                qd.gemv_tr(1.0, &jt, &y, 0.0);
                if let Some(goal) = &settings.secondary {
                    goal.gradient(model, data, &mut scratch, q.as_slice(), rows, &mut z)?;
                    z *= goal.gain;
                    let jz = &jt * &z;
                    let y0 = exact_solve(&eig, &jz, &unused);
                    z.gemv_tr(-1.0, &jt, &y0, 1.0);
                    qd += &z;
                }
            }
        }
        q.axpy(dt, &qd, 1.0);
        if settings.limits == LimitHandling::Enforce {
            for i in 0..n {
                q[i] = q[i].clamp(lower[i], upper[i]);
            }
        }
    }
    Ok(report)
}

/// `J_e·J_eᵀ` with 1 on the diagonal of the rows outside the task (their right-hand sides are
/// zero, so they contribute nothing but keep the matrix invertible); the mask of those rows.
fn gram(jt: &Matrix6xX<f64>, rows: &crate::kinematics::TaskSpace) -> (Matrix6<f64>, [bool; 6]) {
    let mut a = Matrix6::zeros();
    a.gemm(1.0, jt, &jt.transpose(), 0.0);
    let mut unused = [false; 6];
    for (r, u) in unused.iter_mut().enumerate() {
        if !rows.contains(r) || jt.row(r).amax() == 0.0 {
            a[(r, r)] = 1.0;
            *u = true;
        }
    }
    (a, unused)
}

/// `(J·Jᵀ + λ²I)⁻¹·v` with Chiaverini's variable damping.
fn damped_solve(
    eig: &SymmetricEigen<f64, nalgebra::U6>,
    v: &Vector6<f64>,
    unused: &[bool; 6],
    s: &ClikSettings,
) -> Vector6<f64> {
    let sigma_min2 = eig
        .eigenvalues
        .iter()
        .fold(f64::INFINITY, |m, l| m.min(*l))
        .max(0.0);
    let eps2 = s.damping_threshold * s.damping_threshold;
    let lambda2 = if sigma_min2 < eps2 && eps2 > 0.0 {
        (1.0 - sigma_min2 / eps2) * s.max_damping * s.max_damping
    } else {
        0.0
    };
    let mut y = Vector6::zeros();
    for i in 0..6 {
        let l = eig.eigenvalues[i] + lambda2;
        if l > 0.0 {
            let u = eig.eigenvectors.column(i);
            y += u * (u.dot(v) / l);
        }
    }
    for (r, &u) in unused.iter().enumerate() {
        if u {
            y[r] = 0.0;
        }
    }
    y
}

/// `(J·Jᵀ)⁺·v` with eigenvalues below 1e-12 of the largest dropped (for the null-space
/// projector `I − J†J`).
fn exact_solve(
    eig: &SymmetricEigen<f64, nalgebra::U6>,
    v: &Vector6<f64>,
    unused: &[bool; 6],
) -> Vector6<f64> {
    let top = eig.eigenvalues.amax();
    let mut y = Vector6::zeros();
    for i in 0..6 {
        let l = eig.eigenvalues[i];
        if l > 1e-12 * top {
            let u = eig.eigenvectors.column(i);
            y += u * (u.dot(v) / l);
        }
    }
    for (r, &u) in unused.iter().enumerate() {
        if u {
            y[r] = 0.0;
        }
    }
    y
}
