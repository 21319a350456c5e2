//! Inverse differential kinematics and redundancy resolution: pseudo-inverses, damped least
//! squares, the null-space projector and secondary objectives (Siciliano et al. 2009, §3.5).
//!
//! - Right pseudo-inverse of a full-row-rank task Jacobian, `J† = Jᵀ(J·Jᵀ)⁻¹` (eq. 3.52), and
//!   in general the SVD pseudo-inverse `J† = Σ_{σk > tol} σk⁻¹·ṽk·ukᵀ` (Golub & Van Loan 2013,
//!   §5.5.2).
//! - Weighted pseudo-inverse `J_W† = W⁻¹Jᵀ(J·W⁻¹·Jᵀ)⁻¹`, the solution minimising `½q̇ᵀWq̇`
//!   (eq. 3.53–3.54), for a diagonal weight matrix W.
//! - Damped least squares `q̇ = Jᵀ(J·Jᵀ + λ²I)⁻¹v = Σ σk/(σk² + λ²)·(ukᵀv)·ṽk` (Nakamura &
//!   Hanafusa 1986; Wampler 1986), with the damping switched on only near a singularity,
//!   `λ² = (1 − (σ_min/ε)²)·λ_max²` for `σ_min < ε` and 0 otherwise (Chiaverini, Egeland &
//!   Kanestrøm 1991; Chiaverini 1997).
//! - Null-space projector `N = I − J†J` and the redundancy resolution
//!   `q̇ = J†v + (I − J†J)·q̇₀` (eq. 3.54; Nakamura 1991, *Advanced Robotics: Redundancy and
//!   Optimization*, §4), with `q̇₀ = k₀·(∂w/∂q)ᵀ` the gradient of a secondary objective:
//!   Yoshikawa's manipulability, the distance from the joint limits (eq. 3.57) or the distance
//!   from a point obstacle (eq. 3.58).
//!
//! Everything works in [`TaskSvd`] and caller-provided buffers and allocates nothing.

use nalgebra::{Cholesky, DMatrix, DVector, Matrix6, Matrix6xX, MatrixXx6, Vector3, Vector6};

use super::jacobian::{
    compute_ee_jacobian, ee_jacobian_partial, ee_pose_from_joints, point_jacobian_into_scratch,
};
use super::manipulability::manipulability;
use super::task_space::{TaskSpace, TaskSvd, RANK_TOLERANCE};
use crate::error::{check_finite, check_len, Error, Result};
use crate::model::{Data, Model};

/// The SVD pseudo-inverse `J_task†` (n × 6: column r is zero unless row r is in the task),
/// dropping singular values at or below `rel_tol·σ_max`.
pub fn pseudo_inverse(svd: &TaskSvd, rel_tol: f64, out: &mut MatrixXx6<f64>) -> Result<()> {
    check_len("pseudo-inverse rows", out.nrows(), svd.nq())?;
    out.fill(0.0);
    for k in 0..svd.rank(rel_tol) {
        let u = svd.left_vector(k);
        let b = svd.scaled_right_vector(k);
        let s2 = svd.singular_values()[k].powi(2);
        for r in svd.task().indices() {
            out.column_mut(r).axpy(u[r] / s2, &b, 1.0);
        }
    }
    Ok(())
}

/// The closed forms report [`Error::Singular`] when the smallest squared Cholesky pivot of
/// `J·W⁻¹·Jᵀ` is at or below this times its largest diagonal entry. Forming `J·W⁻¹·Jᵀ` squares
/// the condition number, so this is `σ_min/σ_max ≲ 1.5e-6`; nearer to a singularity use the SVD
/// pseudo-inverse or damped least squares.
pub const CLOSED_FORM_TOLERANCE: f64 = 1e4 * f64::EPSILON;

/// `W⁻¹·J_taskᵀ·(J_task·W⁻¹·J_taskᵀ)⁻¹` for `W = diag(weights)` (n × 6, zero columns outside
/// the task); with all weights 1 this is the right pseudo-inverse `Jᵀ(J·Jᵀ)⁻¹`. The task
/// Jacobian must have full row rank, else [`Error::Singular`] (see
/// [`CLOSED_FORM_TOLERANCE`]).
pub fn weighted_pseudo_inverse(
    j: &Matrix6xX<f64>,
    task: TaskSpace,
    weights: &[f64],
    out: &mut MatrixXx6<f64>,
) -> Result<()> {
    check_len("weights", weights.len(), j.ncols())?;
    if let Some(w) = weights.iter().find(|&&w| !(w > 0.0 && w.is_finite())) {
        return Err(Error::invalid(
            "weights",
            format!("{w} is not positive and finite"),
        ));
    }
    closed_form(j, task, |c| 1.0 / weights[c], out)
}

/// The right pseudo-inverse `J_taskᵀ(J_task·J_taskᵀ)⁻¹` of a full-row-rank task Jacobian
/// ([`weighted_pseudo_inverse`] with unit weights; the same errors).
pub fn right_pseudo_inverse(
    j: &Matrix6xX<f64>,
    task: TaskSpace,
    out: &mut MatrixXx6<f64>,
) -> Result<()> {
    closed_form(j, task, |_| 1.0, out)
}

/// `W⁻¹Jᵀ(J·W⁻¹·Jᵀ)⁻¹` with `W⁻¹ = diag(inv_weight(c))`, by a Cholesky factorisation of
/// `J·W⁻¹·Jᵀ` padded with the identity to 6 × 6 (which leaves the task block's inverse as it is).
fn closed_form(
    j: &Matrix6xX<f64>,
    task: TaskSpace,
    inv_weight: impl Fn(usize) -> f64,
    out: &mut MatrixXx6<f64>,
) -> Result<()> {
    let n = j.ncols();
    check_len("pseudo-inverse rows", out.nrows(), n)?;
    let rows = TaskRows::of(task);
    let mut a = Matrix6::identity();
    for x in 0..rows.len {
        for y in 0..rows.len {
            a[(x, y)] = (0..n)
                .map(|c| j[(rows.r[x], c)] * j[(rows.r[y], c)] * inv_weight(c))
                .sum();
        }
    }
    let scale = (0..rows.len).map(|x| a[(x, x)]).fold(0.0, f64::max);
    let singular = || {
        Error::Singular {
        what: "task Jacobian".into(),
        why: "it has no full row rank, so J·W⁻¹·Jᵀ cannot be inverted (use the SVD pseudo-inverse or damped least squares)".into(),
    }
    };
    let chol = Cholesky::new(a).ok_or_else(singular)?;
    let min_pivot = chol
        .l_dirty()
        .diagonal()
        .iter()
        .take(rows.len)
        .fold(f64::INFINITY, |m, &d| m.min(d * d));
    if !(min_pivot > CLOSED_FORM_TOLERANCE * scale) {
        return Err(singular());
    }
    let a_inv = chol.inverse();
    out.fill(0.0);
    for y in 0..rows.len {
        for x in 0..rows.len {
            let c = a_inv[(x, y)];
            for i in 0..n {
                out[(i, rows.r[y])] += j[(rows.r[x], i)] * inv_weight(i) * c;
            }
        }
    }
    Ok(())
}

/// The task rows as a fixed list (no allocation).
#[derive(Clone, Copy)]
struct TaskRows {
    r: [usize; 6],
    len: usize,
}

impl TaskRows {
    fn of(task: TaskSpace) -> Self {
        let mut v = TaskRows { r: [0; 6], len: 0 };
        for r in task.indices() {
            v.r[v.len] = r;
            v.len += 1;
        }
        v
    }
}

/// Settings of [`damped_least_squares`]: the damping switches on below `threshold` and
/// reaches `max_damping` at a singularity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingSettings {
    /// ε: the smallest singular value below which damping starts (default 0.05, in the units
    /// of the Jacobian, m/rad for the linear rows).
    pub threshold: f64,
    /// λ_max, the damping at σ_min = 0 (default 0.1).
    pub max_damping: f64,
}

impl Default for DampingSettings {
    fn default() -> Self {
        Self {
            threshold: 0.05,
            max_damping: 0.1,
        }
    }
}

impl DampingSettings {
    /// Checks that both values are finite, the threshold positive and the damping
    /// non-negative.
    pub fn validate(&self) -> Result<()> {
        if !(self.threshold > 0.0 && self.threshold.is_finite()) {
            return Err(Error::invalid(
                "damping threshold",
                format!("{} must be positive", self.threshold),
            ));
        }
        if !(self.max_damping >= 0.0 && self.max_damping.is_finite()) {
            return Err(Error::invalid(
                "maximum damping",
                format!("{} must be non-negative", self.max_damping),
            ));
        }
        Ok(())
    }

    /// `λ² = (1 − (σ_min/ε)²)·λ_max²` below the threshold, 0 above it.
    pub fn damping_squared(&self, smallest_singular_value: f64) -> f64 {
        let x = smallest_singular_value / self.threshold;
        if x >= 1.0 {
            0.0
        } else {
            (1.0 - x * x) * self.max_damping * self.max_damping
        }
    }
}

/// What [`damped_least_squares`] used.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct DampedSolution {
    /// The damping λ (0 away from singularities).
    pub damping: f64,
    /// σ_min of the task Jacobian.
    pub smallest_singular_value: f64,
}

/// The damped least-squares joint velocities `Jᵀ(J·Jᵀ + λ²I)⁻¹·v` for the task twist `v` (six
/// Jacobian coordinates; rows outside the task ignored), into `out` (module docs).
pub fn damped_least_squares(
    svd: &TaskSvd,
    v: &Vector6<f64>,
    settings: &DampingSettings,
    out: &mut DVector<f64>,
) -> Result<DampedSolution> {
    settings.validate()?;
    check_len("joint velocities", out.len(), svd.nq())?;
    check_finite("task twist", v.as_slice())?;
    let s = svd.singular_values();
    let smallest = s.last().copied().unwrap_or(0.0);
    let l2 = settings.damping_squared(smallest);
    svd.combine(
        v,
        s.len(),
        |sigma| {
            let d = sigma * sigma + l2;
            if d > 0.0 {
                1.0 / d
            } else {
                0.0
            }
        },
        out,
    );
    Ok(DampedSolution {
        damping: l2.sqrt(),
        smallest_singular_value: smallest,
    })
}

/// The null-space projector `N = I − J†J` (n × n), singular values at or below
/// `rel_tol·σ_max` counting as zero.
pub fn null_space_projector(svd: &TaskSvd, rel_tol: f64, out: &mut DMatrix<f64>) -> Result<()> {
    let n = svd.nq();
    check_len("projector rows", out.nrows(), n)?;
    check_len("projector columns", out.ncols(), n)?;
    out.fill_with_identity();
    for k in 0..svd.rank(rel_tol) {
        let b = svd.scaled_right_vector(k);
        let s2 = svd.singular_values()[k].powi(2);
        out.ger(-1.0 / s2, &b, &b, 1.0);
    }
    Ok(())
}

/// The redundancy resolution `q̇ = J†v + (I − J†J)·q̇₀` into `out`: the minimum-norm joint
/// velocities for the task twist `v` plus the part of `q̇₀` (a secondary objective's gradient
/// times a gain k₀) that does not disturb the task.
pub fn null_space_motion(
    svd: &TaskSvd,
    v: &Vector6<f64>,
    qd0: &DVector<f64>,
    rel_tol: f64,
    out: &mut DVector<f64>,
) -> Result<()> {
    check_len("joint velocities", out.len(), svd.nq())?;
    check_len("secondary joint velocities", qd0.len(), svd.nq())?;
    svd.solve(v, rel_tol, out);
    *out += qd0;
    for k in 0..svd.rank(rel_tol) {
        let b = svd.scaled_right_vector(k);
        out.axpy(-b.dot(qd0) / svd.singular_values()[k].powi(2), &b, 1.0);
    }
    Ok(())
}

/// How well [`joint_velocities`] met the twist.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct VelocitySolution {
    /// Rank of the task Jacobian.
    pub rank: usize,
    /// `‖J_task·q̇ − v_task‖`: zero unless the twist has a component along a lost direction.
    pub residual: f64,
}

/// Forward kinematics and the minimum-norm joint velocities `q̇ = J_task†·v` for the task twist
/// `v` (world-aligned at the end-effector origin, linear then angular) at `q`, into `out`.
pub fn joint_velocities(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &Vector6<f64>,
    task: TaskSpace,
    out: &mut DVector<f64>,
) -> Result<VelocitySolution> {
    check_finite("twist", v.as_slice())?;
    check_len("joint velocities", out.len(), model.nq())?;
    compute_ee_jacobian(model, data, q)?;
    let svd = &mut data.jacobian.svd;
    svd.compute(&data.jacobian.ee, task)?;
    svd.solve(v, RANK_TOLERANCE, out);
    let achieved = &data.jacobian.ee * &*out;
    let residual = task
        .indices()
        .map(|r| (achieved[r] - v[r]).powi(2))
        .sum::<f64>()
        .sqrt();
    Ok(VelocitySolution {
        rank: svd.rank(RANK_TOLERANCE),
        residual,
    })
}

/// The gradient `(∂w/∂q)ᵀ` of Yoshikawa's measure of the task Jacobian into `out`; returns w.
///
/// With `∂σk/∂q_i = ukᵀ·(∂J/∂q_i)·ṽk`, `∂w/∂q_i = Σk (Π_{l≠k} σl)·ukᵀ·(∂J/∂q_i)·ṽk`, which is
/// `w·tr(J†·∂J/∂q_i)` away from singularities; `∂J/∂q_i` is J̇ for `q̇ = e_i`. Runs forward
/// kinematics.
pub fn manipulability_gradient(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    task: TaskSpace,
    out: &mut DVector<f64>,
) -> Result<f64> {
    let n = model.nq();
    check_len("gradient", out.len(), n)?;
    compute_ee_jacobian(model, data, q)?;
    data.jacobian.svd.compute(&data.jacobian.ee, task)?;
    let w = manipulability(&data.jacobian.svd);
    for i in 0..n {
        ee_jacobian_partial(model, data, i);
        let (svd, d) = (&data.jacobian.svd, &data.jacobian.scratch_dot);
        let s = svd.singular_values();
        out[i] = (0..s.len())
            .filter(|&k| s[k] > 0.0)
            .map(|k| {
                let others: f64 = (0..s.len()).filter(|&l| l != k).map(|l| s[l]).product();
                let dk = d * svd.scaled_right_vector(k);
                others * svd.left_vector(k).dot(&dk) / s[k]
            })
            .sum();
    }
    Ok(w)
}

/// The joint-limit objective `w(q) = −(1/2n)·Σ ((q_i − q̄_i)/(q_iM − q_im))²` (Siciliano et al.
/// 2009, eq. 3.57; largest at the centre of the ranges), its gradient into `out`; returns w.
/// Joints without finite limits contribute nothing.
pub fn joint_limit_gradient(model: &Model, q: &[f64], out: &mut DVector<f64>) -> Result<f64> {
    model.check_q("q", q)?;
    let n = model.nq();
    check_len("gradient", out.len(), n)?;
    let mut w = 0.0;
    for (k, &qk) in q.iter().enumerate() {
        let l = &model.dof_joint(k).limits;
        out[k] = 0.0;
        if l.is_bounded() && l.upper > l.lower {
            let range = l.upper - l.lower;
            let x = (qk - 0.5 * (l.upper + l.lower)) / range;
            w -= x * x / (2.0 * n as f64);
            out[k] = -x / (range * n as f64);
        }
    }
    Ok(w)
}

/// The point of the robot nearest to an obstacle, as found by [`obstacle_gradient`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ObstacleDistance {
    /// The distance (m).
    pub distance: f64,
    /// The body (joint index) the nearest point belongs to.
    pub body: usize,
    /// The nearest point, world coordinates.
    pub point: Vector3<f64>,
}

/// The distance objective `w(q) = min ‖p(q) − o‖` from a point obstacle `o` (Siciliano et al.
/// 2009, eq. 3.58), its gradient `(∂w/∂q)ᵀ = J_P(p)ᵀ·(p − o)/‖p − o‖` into `out` (zero when the
/// obstacle touches the robot), and the nearest point.
///
/// Each body of the end-effector chain is the segment from its origin to the point where the
/// next joint is attached to it (the joint frame before its motion; the end-effector origin for
/// the last body), so that every segment moves rigidly with its body. The gradient of the minimum is that of the nearest point held fixed on
/// its body (envelope theorem). Runs forward kinematics; uses `data.jacobian.scratch`.
pub fn obstacle_gradient(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    obstacle: &Vector3<f64>,
    out: &mut DVector<f64>,
) -> Result<ObstacleDistance> {
    check_finite("obstacle", obstacle.as_slice())?;
    check_len("gradient", out.len(), model.nq())?;
    super::forward_kinematics(model, data, q)?;
    let ee = ee_pose_from_joints(model, data).translation.vector;
    let mut best: Option<ObstacleDistance> = None;
    let mut tip = ee;
    let mut next = model.frames()[model.ee_frame()].parent;
    while let Some(i) = next {
        let a = data.world_from_joint[i].translation.vector;
        let d = tip - a;
        let t = if d.norm_squared() > 0.0 {
            ((obstacle - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = a + d * t;
        let dist = (p - obstacle).norm();
        if best.is_none_or(|b| dist < b.distance) {
            best = Some(ObstacleDistance {
                distance: dist,
                body: i,
                point: p,
            });
        }
        next = model.joints()[i].parent;
        if let Some(p) = next {
            tip = (data.world_from_joint[p] * model.joints()[i].parent_from_joint)
                .translation
                .vector;
        }
    }
    out.fill(0.0);
    let Some(best) = best else {
        return Ok(ObstacleDistance {
            distance: (ee - obstacle).norm(),
            body: 0,
            point: ee,
        });
    };
    if best.distance > 0.0 {
        point_jacobian_into_scratch(model, data, best.body, &best.point);
        let normal = (best.point - obstacle) / best.distance;
        out.gemv_tr(1.0, &data.jacobian.scratch.fixed_rows::<3>(0), &normal, 0.0);
    }
    Ok(best)
}
