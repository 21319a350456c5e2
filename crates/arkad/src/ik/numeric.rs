//! Numeric IK: Newton-Raphson, the Jacobian transpose, and damped least squares /
//! Levenberg-Marquardt with adaptive damping — each iterate kept inside the joint limits.
//!
//! With the task error `e(q)` and task Jacobian `J_e` of [`pose_error`](super::pose_error)
//! (`e(q + δq) ≈ e − J_e·δq`), the error weights `K = diag(weights)` and the cost
//! `F(q) = ½·eᵀK·e`:
//!
//! - **Newton-Raphson** (Siciliano et al. 2009, §3.7.1, eq. 3.81 with the pseudo-inverse):
//!   `δq = (K^½J_e)†·K^½·e`, the minimum-norm least-squares step, computed as
//!   `J_eᵀK^½·(K^½J_e·J_eᵀK^½)⁺·K^½e` with the eigen-decomposition of the 6 × 6 matrix (singular
//!   values below `NEWTON_RANK_TOLERANCE·σ_max` dropped), full step.
//! - **Jacobian transpose** (eq. 3.84, `q_{k+1} = q_k + α·J_eᵀK·e_k`): the gradient of −F, with
//!   α either fixed or the exact minimiser of the linearised cost along it,
//!   `α = (eᵀK·Δx)/(ΔxᵀK·Δx)`, `Δx = J_e·J_eᵀK·e` (Buss, "Introduction to inverse kinematics with
//!   Jacobian transpose, pseudoinverse and damped least squares methods", 2004, §4).
//! - **Damped least squares / Levenberg-Marquardt** (Wampler 1986; Nakamura & Hanafusa 1986;
//!   eq. 3.59): `δq = argmin ‖K^½(J_e·δq − e)‖² + μ‖δq‖²`, i.e. `(J_eᵀKJ_e + μI)·δq = J_eᵀK·e`.
//!   With [`Damping::Adaptive`] μ follows Nielsen's rule (Madsen, Nielsen & Tingleff, *Methods
//!   for non-linear least squares problems*, 2004, §3.2): a step is accepted when the gain ratio
//!   `ρ = (F(q) − F(q + δq))/(L(0) − L(δq))` of actual to predicted decrease is positive, then
//!   `μ ← μ·max(1/3, 1 − (2ρ − 1)³)`; otherwise it is rejected and `μ ← μ·ν`, `ν ← 2ν`. The start
//!   is `μ₀ = τ·max diag(J_eᵀKJ_e)`. Since μ > 0 the step exists at singular configurations, so
//!   DLS converges from seeds at a singularity (stretched arm, aligned wrist).
//!
//! # Joint limits
//!
//! With [`LimitHandling::Enforce`] (the default) every iterate lies inside the limits, so the
//! solver never returns a configuration outside them:
//!
//! - DLS solves its step as the bounded QP of `numeric/box_qp.rs` (crate-private):
//!   `min ½δqᵀ(J_eᵀKJ_e + μI)δq − (J_eᵀKe)ᵀδq` subject to `q_min − q ≤ δq ≤ q_max − q` — the exact
//!   constrained LM step, not a clamped one, so it slides along a limit instead of stalling.
//! - Newton and the transpose method use projection: joints at a limit whose step points
//!   outwards are frozen (their column removed) and the step recomputed, then the iterate is
//!   clamped into the box (a projected Newton / projected gradient step).
//!
//! Every step is also capped to `max_step` in the ∞-norm (scaling keeps it inside the box).
//! Allocation: [`NumericSolver::new`] sizes every buffer; an attempt allocates nothing.

use nalgebra::{DMatrix, DVector, Matrix6, Matrix6xX, SymmetricEigen, Vector6};

use super::pose_error::{task_error, OrientationError, Task};
use super::{DEFAULT_POSITION_TOLERANCE, DEFAULT_ROTATION_TOLERANCE};
use crate::error::{Error, Result};
use crate::kinematics::forward::forward_pass;
use crate::kinematics::{ee_jacobian, ReferenceFrame};
use crate::model::{Data, Model};
use crate::numeric::box_qp::BoxQp;
use crate::spatial::Transform;

/// Newton's pseudo-inverse drops eigenvalues of `J_e·J_eᵀ` below this times the largest
/// (singular values below 1e-6·σ_max).
pub const NEWTON_RANK_TOLERANCE: f64 = 1e-12;
/// The damping never falls below this times `max diag(J_eᵀKJ_e)`: it keeps `J_eᵀKJ_e + μI`
/// positive definite for redundant arms (whose `J_eᵀKJ_e` is singular) without slowing the
/// final quadratic convergence.
pub const MIN_RELATIVE_DAMPING: f64 = 1e-12;
/// An attempt stops when μ exceeds this times `max diag(J_eᵀKJ_e)`: no step decreases the cost
/// (a local minimum, or a target out of reach).
pub const MAX_RELATIVE_DAMPING: f64 = 1e12;

/// A step of adaptive damped least squares that lowers the cost by less than this fraction
/// counts towards [`NumericSettings::stall_steps`].
pub const STALL_DECREASE: f64 = 1e-2;

/// The numeric method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum NumericMethod {
    /// Newton-Raphson with the pseudo-inverse.
    Newton,
    /// Jacobian transpose (gradient).
    Transpose,
    /// Damped least squares / Levenberg-Marquardt (default).
    #[default]
    Dls,
}

/// The damping of [`NumericMethod::Dls`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    /// Levenberg-Marquardt with Nielsen's update, `μ₀ = tau·max diag(J_eᵀKJ_e)`.
    Adaptive {
        /// τ (default 1e-3).
        tau: f64,
    },
    /// A fixed damping factor λ (μ = λ²), every step taken (classic DLS).
    Fixed(f64),
}

impl Default for Damping {
    fn default() -> Self {
        Damping::Adaptive { tau: 1e-3 }
    }
}

/// Whether the solver keeps the iterates inside the joint limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LimitHandling {
    /// Every iterate inside the limits (default).
    #[default]
    Enforce,
    /// The limits are ignored (q may leave them).
    Ignore,
}

/// The step length of [`NumericMethod::Transpose`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum TransposeStep {
    /// The minimiser of the linearised cost along `J_eᵀK·e` (default).
    #[default]
    Optimal,
    /// A fixed gain α.
    Fixed(f64),
}

/// Settings of one numeric attempt. `Default` gives damped least squares with the defaults
/// documented on each field.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericSettings {
    /// The method (default [`NumericMethod::Dls`]).
    pub method: NumericMethod,
    /// Iterations per attempt (default 100; the transpose method needs far more).
    pub max_iterations: usize,
    /// Position tolerance (m; default [`DEFAULT_POSITION_TOLERANCE`]).
    pub position_tolerance: f64,
    /// Orientation tolerance (rad; default [`DEFAULT_ROTATION_TOLERANCE`]).
    pub rotation_tolerance: f64,
    /// How the orientation error is measured (default the rotation vector).
    pub orientation: OrientationError,
    /// The task; `None` (default) takes [`Task::for_model`].
    pub task: Option<Task>,
    /// Error weights K (linear rows in 1/m², angular in 1/rad²; default all 1).
    pub weights: [f64; 6],
    /// DLS damping (default adaptive, τ = 1e-3).
    pub damping: Damping,
    /// Largest change of one joint per iteration (rad or m; default 0.5).
    pub max_step: f64,
    /// Joint limits (default enforced).
    pub limits: LimitHandling,
    /// Step of the transpose method (default optimal).
    pub transpose_step: TransposeStep,
    /// An attempt stops early when the cost has fallen by less than 0.1 % over this many
    /// iterations (default 12): the attempt is stuck and a restart is cheaper.
    pub stall_window: usize,
    /// Adaptive damped least squares also stops after this many accepted steps in a row that
    /// each lowered the cost by less than [`STALL_DECREASE`] (default 2; 0 never): the attempt
    /// is creeping into a local minimum, in practice one at a joint limit. Rejected steps
    /// (the damping rising) neither count nor break the run. On 2000 panda attempts (issue
    /// 19), this stopped the failing ones after 16 iterations instead of 29 and only 2 of
    /// 1369 that would have converged.
    pub stall_steps: usize,
}

impl Default for NumericSettings {
    fn default() -> Self {
        Self {
            method: NumericMethod::Dls,
            max_iterations: 100,
            position_tolerance: DEFAULT_POSITION_TOLERANCE,
            rotation_tolerance: DEFAULT_ROTATION_TOLERANCE,
            orientation: OrientationError::RotationVector,
            task: None,
            weights: [1.0; 6],
            damping: Damping::default(),
            max_step: 0.5,
            limits: LimitHandling::Enforce,
            transpose_step: TransposeStep::Optimal,
            stall_window: 12,
            stall_steps: 2,
        }
    }
}

impl NumericSettings {
    /// The defaults for `method` (the transpose method gets 5,000 iterations per attempt and a
    /// window of 200 iterations: it converges linearly).
    pub fn for_method(method: NumericMethod) -> Self {
        let mut s = Self {
            method,
            ..Self::default()
        };
        if method == NumericMethod::Transpose {
            s.max_iterations = 5000;
            s.stall_window = 200;
        }
        s
    }

    /// Checks every value.
    pub fn validate(&self) -> Result<()> {
        let positive = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(
                    what,
                    format!("must be finite and positive, got {v}"),
                ))
            }
        };
        if self.max_iterations == 0 {
            return Err(Error::invalid("max_iterations", "must be at least 1"));
        }
        positive("position_tolerance", self.position_tolerance)?;
        positive("rotation_tolerance", self.rotation_tolerance)?;
        positive("max_step", self.max_step)?;
        if self.weights.iter().any(|w| !w.is_finite() || *w < 0.0)
            || self.weights.iter().all(|w| *w == 0.0)
        {
            return Err(Error::invalid(
                "weights",
                "must be finite, non-negative and not all zero",
            ));
        }
        match self.damping {
            Damping::Adaptive { tau } => positive("damping tau", tau)?,
            Damping::Fixed(l) => positive("damping", l)?,
        }
        if let TransposeStep::Fixed(a) = self.transpose_step {
            positive("transpose step", a)?;
        }
        if let Some(t) = &self.task {
            t.validate()?;
        }
        Ok(())
    }
}

/// The outcome of one attempt (the configuration is in [`NumericSolver::q`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attempt {
    /// Residuals within the tolerances.
    pub converged: bool,
    /// Iterations used.
    pub iterations: usize,
    /// Position residual (m).
    pub residual_pos: f64,
    /// Orientation residual (rad).
    pub residual_rot: f64,
    /// The weighted cost `½eᵀKe`.
    pub cost: f64,
}

/// The workspace of the numeric solvers for one model.
#[derive(Debug, Clone)]
pub struct NumericSolver {
    n: usize,
    pub(crate) task: Task,
    j: Matrix6xX<f64>,
    pub(crate) jt: Matrix6xX<f64>,
    jt_try: Matrix6xX<f64>,
    jk: Matrix6xX<f64>,
    e: Vector6<f64>,
    e_try: Vector6<f64>,
    h: DMatrix<f64>,
    g: DVector<f64>,
    dq: DVector<f64>,
    pub(crate) q: DVector<f64>,
    q_try: DVector<f64>,
    lower: DVector<f64>,
    upper: DVector<f64>,
    step_lo: DVector<f64>,
    step_hi: DVector<f64>,
    free: Vec<bool>,
    qp: BoxQp,
    history: Vec<f64>,
    pub(crate) pose: Transform,
}

impl NumericSolver {
    /// Buffers for `model` with the task of `settings` (or the model's own).
    pub fn new(model: &Model, settings: &NumericSettings) -> Result<Self> {
        settings.validate()?;
        let n = model.nq();
        if n == 0 {
            return Err(Error::invalid("model", "has no joints to solve for"));
        }
        let task = settings.task.unwrap_or_else(|| Task::for_model(model));
        let (lower, upper) = model.position_limits();
        Ok(Self {
            n,
            task,
            j: Matrix6xX::zeros(n),
            jt: Matrix6xX::zeros(n),
            jt_try: Matrix6xX::zeros(n),
            jk: Matrix6xX::zeros(n),
            e: Vector6::zeros(),
            e_try: Vector6::zeros(),
            h: DMatrix::zeros(n, n),
            g: DVector::zeros(n),
            dq: DVector::zeros(n),
            q: DVector::zeros(n),
            q_try: DVector::zeros(n),
            lower,
            upper,
            step_lo: DVector::zeros(n),
            step_hi: DVector::zeros(n),
            free: vec![true; n],
            qp: BoxQp::new(n),
            history: vec![0.0; settings.stall_window.max(1) + 1],
            pose: Transform::identity(),
        })
    }

    /// The configuration of the last attempt.
    pub fn q(&self) -> &DVector<f64> {
        &self.q
    }

    /// The task being solved.
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// Forward kinematics, Jacobian and task error at `q`: into (`jt_out`, `e_out`); returns
    /// (residual_pos, residual_rot, cost) and leaves the end-effector pose in `self.pose`.
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        model: &Model,
        data: &mut Data,
        settings: &NumericSettings,
        task: &Task,
        target: &Transform,
        q: &DVector<f64>,
        j: &mut Matrix6xX<f64>,
        jt_out: &mut Matrix6xX<f64>,
        e_out: &mut Vector6<f64>,
        pose: &mut Transform,
    ) -> (f64, f64, f64) {
        forward_pass(model, data, q.as_slice());
        *pose = ee_pose_from_joints(model, data);
        ee_jacobian(model, data, ReferenceFrame::LocalWorldAligned, j)
            .expect("sized for the model");
        let (p, r) = task_error(task, settings.orientation, pose, target, j, e_out, jt_out);
        let cost = 0.5
            * (0..6)
                .map(|i| settings.weights[i] * e_out[i] * e_out[i])
                .sum::<f64>();
        (p, r, cost)
    }

    /// One attempt from `start`: iterates until the residuals are within the tolerances, the
    /// iteration limit, or a stall. The result is in [`NumericSolver::q`]. Allocates nothing.
    pub fn run(
        &mut self,
        model: &Model,
        data: &mut Data,
        settings: &NumericSettings,
        target: &Transform,
        start: &[f64],
    ) -> Attempt {
        self.q.copy_from_slice(start);
        clamp(&mut self.q, &self.lower, &self.upper, settings);
        let task = self.task;
        let (mut pos, mut rot, mut cost) = Self::evaluate(
            model,
            data,
            settings,
            &task,
            target,
            &self.q,
            &mut self.j,
            &mut self.jt,
            &mut self.e,
            &mut self.pose,
        );
        let done =
            |p: f64, r: f64| p <= settings.position_tolerance && r <= settings.rotation_tolerance;
        let mut attempt = Attempt {
            converged: done(pos, rot),
            iterations: 0,
            residual_pos: pos,
            residual_rot: rot,
            cost,
        };
        if attempt.converged {
            return attempt;
        }
        let window = self.history.len() - 1;
        let mut mu = 0.0;
        let mut nu = 2.0;
        let mut creeping = 0;
        for it in 1..=settings.max_iterations {
            attempt.iterations = it;
            let accepted = match settings.method {
                NumericMethod::Dls => {
                    let scale = self.normal_equations(settings);
                    if it == 1 {
                        mu = match settings.damping {
                            Damping::Adaptive { tau } => tau * scale,
                            Damping::Fixed(l) => l * l,
                        };
                    }
                    let floor = MIN_RELATIVE_DAMPING * scale.max(f64::MIN_POSITIVE);
                    mu = mu.max(floor);
                    if mu > MAX_RELATIVE_DAMPING * scale.max(f64::MIN_POSITIVE) {
                        break;
                    }
                    self.dls_step(mu, settings);
                    let pred = self.predicted_decrease(settings);
                    let (p, r, c) = self.try_step(model, data, settings, &task, target);
                    let fixed = matches!(settings.damping, Damping::Fixed(_));
                    let rho = if pred > 0.0 { (cost - c) / pred } else { -1.0 };
                    if fixed || rho > 0.0 {
                        if !fixed {
                            mu *= (1.0 / 3.0f64).max(1.0 - (2.0 * rho - 1.0).powi(3));
                            nu = 2.0;
                            creeping = if c > (1.0 - STALL_DECREASE) * cost {
                                creeping + 1
                            } else {
                                0
                            };
                        }
                        self.accept();
                        (pos, rot, cost) = (p, r, c);
                        true
                    } else {
                        mu *= nu;
                        nu *= 2.0;
                        false
                    }
                }
                NumericMethod::Newton => {
                    self.projected_step(settings, |s, st| s.newton_direction(st));
                    let (p, r, c) = self.try_step(model, data, settings, &task, target);
                    self.accept();
                    (pos, rot, cost) = (p, r, c);
                    true
                }
                NumericMethod::Transpose => {
                    self.projected_step(settings, |s, st| s.transpose_direction(st));
                    let (p, r, c) = self.try_step(model, data, settings, &task, target);
                    self.accept();
                    (pos, rot, cost) = (p, r, c);
                    true
                }
            };
            attempt.residual_pos = pos;
            attempt.residual_rot = rot;
            attempt.cost = cost;
            if accepted && done(pos, rot) {
                attempt.converged = true;
                return attempt;
            }
            if !cost.is_finite() || (settings.stall_steps > 0 && creeping >= settings.stall_steps) {
                break;
            }
            // Stall detection over the last `window` iterations.
            let slot = it % (window + 1);
            let old = self.history[(it + 1) % (window + 1)];
            self.history[slot] = cost;
            if it > window && cost > (1.0 - 1e-3) * old {
                break;
            }
        }
        attempt
    }

    /// `H = J_eᵀKJ_e`, `g = J_eᵀK·e`; returns `max diag H` (the damping scale).
    fn normal_equations(&mut self, settings: &NumericSettings) -> f64 {
        if settings.weights.iter().all(|&w| w == 1.0) {
            self.h.gemm_tr(1.0, &self.jt, &self.jt, 0.0);
        } else {
            self.jk.copy_from(&self.jt);
            for r in 0..6 {
                let w = settings.weights[r];
                if w != 1.0 {
                    self.jk.row_mut(r).scale_mut(w);
                }
            }
            self.h.gemm_tr(1.0, &self.jk, &self.jt, 0.0);
        }
        self.g.gemv_tr(
            1.0,
            &self.jt,
            &(self.e.component_mul(&Vector6::from(settings.weights))),
            0.0,
        );
        (0..self.n).fold(0.0f64, |m, i| m.max(self.h[(i, i)]))
    }

    /// The DLS step for damping μ into `dq` (bounded QP when the limits are enforced).
    fn dls_step(&mut self, mu: f64, settings: &NumericSettings) {
        for i in 0..self.n {
            self.h[(i, i)] += mu;
        }
        for i in 0..self.n {
            let (lo, hi) = match settings.limits {
                LimitHandling::Enforce => (self.lower[i] - self.q[i], self.upper[i] - self.q[i]),
                LimitHandling::Ignore => (f64::NEG_INFINITY, f64::INFINITY),
            };
            self.step_lo[i] = lo.min(0.0);
            self.step_hi[i] = hi.max(0.0);
        }
        self.qp
            .solve(&self.h, &self.g, &self.step_lo, &self.step_hi, &mut self.dq);
        for i in 0..self.n {
            self.h[(i, i)] -= mu;
        }
        cap(&mut self.dq, settings.max_step);
    }

    /// `L(0) − L(δq) = eᵀK·(J_e·δq) − ½‖K^½·J_e·δq‖²`.
    fn predicted_decrease(&self, settings: &NumericSettings) -> f64 {
        let jdq = &self.jt * &self.dq;
        (0..6)
            .map(|r| settings.weights[r] * (self.e[r] * jdq[r] - 0.5 * jdq[r] * jdq[r]))
            .sum()
    }

    /// Evaluates `q + δq` (clamped) into the trial buffers.
    fn try_step(
        &mut self,
        model: &Model,
        data: &mut Data,
        settings: &NumericSettings,
        task: &Task,
        target: &Transform,
    ) -> (f64, f64, f64) {
        self.q_try.copy_from(&self.q);
        self.q_try += &self.dq;
        clamp(&mut self.q_try, &self.lower, &self.upper, settings);
        Self::evaluate(
            model,
            data,
            settings,
            task,
            target,
            &self.q_try,
            &mut self.j,
            &mut self.jt_try,
            &mut self.e_try,
            &mut self.pose,
        )
    }

    fn accept(&mut self) {
        std::mem::swap(&mut self.q, &mut self.q_try);
        std::mem::swap(&mut self.jt, &mut self.jt_try);
        std::mem::swap(&mut self.e, &mut self.e_try);
    }

    /// A projected step: joints at a limit whose step points outwards are frozen and the
    /// direction recomputed (at most n times), then the step is capped.
    fn projected_step(
        &mut self,
        settings: &NumericSettings,
        direction: impl Fn(&mut Self, &NumericSettings),
    ) {
        self.free.iter_mut().for_each(|f| *f = true);
        for _ in 0..=self.n {
            direction(self, settings);
            if settings.limits == LimitHandling::Ignore {
                break;
            }
            let mut changed = false;
            for i in 0..self.n {
                let at_lo = self.q[i] <= self.lower[i] && self.dq[i] < 0.0;
                let at_hi = self.q[i] >= self.upper[i] && self.dq[i] > 0.0;
                if self.free[i] && (at_lo || at_hi) {
                    self.free[i] = false;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        for i in 0..self.n {
            if !self.free[i] {
                self.dq[i] = 0.0;
            }
        }
        cap(&mut self.dq, settings.max_step);
    }

    /// Newton's direction with the frozen columns removed (module docs).
    fn newton_direction(&mut self, settings: &NumericSettings) {
        let sqrt_w: Vector6<f64> = Vector6::from(settings.weights).map(f64::sqrt);
        let mut a = Matrix6::<f64>::zeros();
        for k in 0..self.n {
            if !self.free[k] {
                continue;
            }
            let c = self.jt.column(k).component_mul(&sqrt_w);
            a += c * c.transpose();
        }
        let eig = SymmetricEigen::new(a);
        let top = eig.eigenvalues.amax();
        let ke = self.e.component_mul(&sqrt_w);
        let mut y = Vector6::zeros();
        for i in 0..6 {
            let l = eig.eigenvalues[i];
            if l > NEWTON_RANK_TOLERANCE * top && l > 0.0 {
                let u = eig.eigenvectors.column(i);
                y += u * (u.dot(&ke) / l);
            }
        }
        let y = y.component_mul(&sqrt_w);
        for k in 0..self.n {
            self.dq[k] = if self.free[k] {
                self.jt.column(k).dot(&y)
            } else {
                0.0
            };
        }
    }

    /// The transpose method's direction `α·J_eᵀK·e` with the frozen joints removed.
    fn transpose_direction(&mut self, settings: &NumericSettings) {
        let ke = self.e.component_mul(&Vector6::from(settings.weights));
        for k in 0..self.n {
            self.dq[k] = if self.free[k] {
                self.jt.column(k).dot(&ke)
            } else {
                0.0
            };
        }
        let alpha = match settings.transpose_step {
            TransposeStep::Fixed(a) => a,
            TransposeStep::Optimal => {
                let dx = &self.jt * &self.dq;
                let num: f64 = (0..6)
                    .map(|r| settings.weights[r] * self.e[r] * dx[r])
                    .sum();
                let den: f64 = (0..6).map(|r| settings.weights[r] * dx[r] * dx[r]).sum();
                if den > 0.0 {
                    num / den
                } else {
                    0.0
                }
            }
        };
        self.dq *= alpha;
    }
}

/// Clamps q into the limits when they are enforced.
fn clamp(
    q: &mut DVector<f64>,
    lower: &DVector<f64>,
    upper: &DVector<f64>,
    settings: &NumericSettings,
) {
    if settings.limits == LimitHandling::Enforce {
        for i in 0..q.len() {
            q[i] = q[i].clamp(lower[i], upper[i]);
        }
    }
}

/// Scales `dq` so that its largest entry is at most `max_step`.
fn cap(dq: &mut DVector<f64>, max_step: f64) {
    let m = dq.amax();
    if m > max_step {
        *dq *= max_step / m;
    }
}

/// The end-effector pose (`world_from_ee`) from the joint poses of the last forward pass.
pub(crate) fn ee_pose_from_joints(model: &Model, data: &Data) -> Transform {
    let f = &model.frames()[model.ee_frame()];
    let frame = match f.parent {
        Some(j) => data.world_from_joint[j] * f.joint_from_frame,
        None => f.joint_from_frame,
    };
    frame * model.tool()
}
