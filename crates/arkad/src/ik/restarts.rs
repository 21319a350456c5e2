//! [`IkSolver`]: the front of the IK module. It uses the analytic solver when the model's
//! structure has one (and the method asks for it), and otherwise runs numeric attempts —
//! first from the seed, then from deterministic random restarts — until one converges or the
//! [`Budget`] runs out, as TRAC-IK does (Beeson & Ames, "TRAC-IK: an open-source library for
//! improved solving of generic inverse kinematics", Humanoids 2015: random restarts of a
//! Jacobian solver within a time budget) — except that arkad's budget is counted in attempts
//! and iterations, not in time, unless the caller asks for a time limit.
//!
//! # Statuses
//!
//! `Converged` is reported only after the residuals of the returned configuration were checked
//! against the tolerances (and it lies inside the limits when they are enforced). Otherwise:
//!
//! - `Unreachable` — the analytic solver found no solution, or none inside the limits; or the
//!   target position is farther from the first joint than the chain can reach (the sum of its
//!   link lengths at q = 0 plus the prismatic strokes, checked before any iteration);
//! - `MaxIterations` — the budget ran out; the configuration with the lowest cost found is
//!   returned;
//! - `Degenerate` — with [`Method::Algebraic`], the elimination degenerates on this geometry
//!   or pose (see [`algebraic`](super::algebraic)).
//!
//! # Restarts
//!
//! Restart configurations are drawn by [`Model::sample_configuration`] (uniform within the
//! limits, ±π for an unlimited revolute joint, ±1 m for an unlimited prismatic one) from a
//! ChaCha8 generator re-seeded with [`IkSettings::random_seed`] at the start of every solve.
//! Before them, [`IkSettings::table_restarts`] attempts start from the entries of a seed
//! table (`seed_table.rs`: [`IkSettings::seed_table`] configurations drawn the same way, once
//! per solver — in its first solve that restarts, or earlier by
//! [`IkSolver::prepare_restarts`] —, from a generator seeded with `random_seed` too) whose
//! end-effector poses are nearest the target: most targets the seed misses are solved from the
//! first of them. A failing attempt costs little — damped least squares stops as soon as it
//! creeps ([`NumericSettings::stall_steps`]) — so trying many table entries is cheaper than a
//! few long attempts.
//!
//! # Collisions
//!
//! With a collision checker attached ([`IkSolver::set_collision_checker`]) a solution must
//! also be collision-free: a numeric attempt that converges to a colliding configuration
//! counts as failed and the next restart runs (a secondary goal's refinement only accepts
//! free configurations); the analytic and algebraic solvers choose the free solution nearest
//! the seed, and [`IkSolver::solve_all`] marks each of theirs. When every solution found
//! collides the status is [`IkStatus::InCollision`] and q is one of them.
//!
//! # Budget
//!
//! By default the work is bounded by counts alone — at most [`DEFAULT_MAX_ATTEMPTS`] attempts
//! and [`DEFAULT_MAX_ITERATIONS`] iterations in total per solve, each attempt with its own
//! iteration limit ([`NumericSettings::max_iterations`]) — so the same call gives the same
//! answer, bit for bit, on any machine and under any load. A wall-clock limit
//! ([`Budget::max_time`], TRAC-IK's protocol of 5 ms) is an option for real-time callers; with
//! it the answer depends on the machine's speed and load.

use std::time::{Duration, Instant};

use nalgebra::DVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::algebraic::{AlgebraicSolutions, AlgebraicSolver, AlgebraicStatus};
use super::analytic::{check_target, AnalyticSolutions, AnalyticSolver};
use super::nullspace::{Refinement, SecondaryGoal};
use super::numeric::{Attempt, LimitHandling, NumericMethod, NumericSettings, NumericSolver};
use super::seed_table::SeedTable;
use super::{IkStatus, Method, Task};
use crate::collision::{CollisionChecker, CollisionData};
use crate::error::{check_finite, check_len, Error, Result};
use crate::model::{Data, JointKind, Model};
use crate::spatial::Transform;

/// Attempts per numeric solve by default, the first from the seed.
pub const DEFAULT_MAX_ATTEMPTS: usize = 100;
/// Iterations per numeric solve by default, over all attempts: about 5 ms of damped least
/// squares on a 7-joint arm on this project's 2-core test machine (TRAC-IK's time budget,
/// turned into a count so that it does not depend on the machine).
pub const DEFAULT_MAX_ITERATIONS: usize = 5_000;

/// Configurations in the seed table by default.
pub const DEFAULT_SEED_TABLE: usize = 4096;
/// Restarts from the nearest table entries by default.
pub const DEFAULT_TABLE_RESTARTS: usize = 32;
/// The table's generator is seeded with [`IkSettings::random_seed`] XOR this, so that it does
/// not repeat the random restarts' sequence.
const TABLE_SEED_SALT: u64 = 0x7AB1_E5EE_D000_0001;

/// When a numeric solve gives up: the first of the limits reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Opt-in wall-clock limit per solve (default `None`: the answer then depends only on the
    /// input). With a limit the solve stops after the attempt during which it ran out, so the
    /// answer depends on the machine's speed and load.
    pub max_time: Option<Duration>,
    /// Attempts per solve, the first from the seed (default [`DEFAULT_MAX_ATTEMPTS`]).
    pub max_attempts: usize,
    /// Iterations per solve over all attempts (default [`DEFAULT_MAX_ITERATIONS`]).
    pub max_iterations: usize,
}

impl Default for Budget {
    fn default() -> Self {
        Self {
            max_time: None,
            max_attempts: DEFAULT_MAX_ATTEMPTS,
            max_iterations: DEFAULT_MAX_ITERATIONS,
        }
    }
}

/// Settings of [`IkSolver`]. `Default`: automatic method, damped least squares, default
/// budget, random seed 0x5EED.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSettings {
    /// Which method (default [`Method::Auto`]).
    pub method: Method,
    /// Settings of the numeric attempts (its `method` is overridden by `method` when that is
    /// numeric).
    pub numeric: NumericSettings,
    /// The budget of a numeric solve.
    pub budget: Budget,
    /// Seed of the restart generator.
    pub random_seed: u64,
    /// A secondary goal for redundant arms (numeric methods; default none).
    pub secondary: Option<SecondaryGoal>,
    /// Attempts of [`IkSolver::solve_all`] with a numeric method (default 64; the budget's
    /// iteration and time limits also apply).
    pub all_attempts: usize,
    /// Two numeric solutions are the same when no joint differs by more than this (rad or m,
    /// revolute differences taken modulo 2π; default 1e-6).
    pub distinct_tolerance: f64,
    /// Configurations in the seed table of the numeric restarts (default
    /// [`DEFAULT_SEED_TABLE`]; 0 for none): built once per solver, when its method is numeric
    /// (module docs; [`IkSolver::prepare_restarts`]).
    pub seed_table: usize,
    /// Restarts from the table entries nearest the target, after the seed and before the
    /// random restarts (default [`DEFAULT_TABLE_RESTARTS`]).
    pub table_restarts: usize,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            method: Method::Auto,
            numeric: NumericSettings::default(),
            budget: Budget::default(),
            random_seed: 0x5EED,
            secondary: None,
            all_attempts: 64,
            distinct_tolerance: 1e-6,
            seed_table: DEFAULT_SEED_TABLE,
            table_restarts: DEFAULT_TABLE_RESTARTS,
        }
    }
}

impl IkSettings {
    /// The defaults with `method` (numeric methods get [`NumericSettings::for_method`]).
    pub fn with_method(method: Method) -> Self {
        let numeric = method
            .numeric()
            .map(NumericSettings::for_method)
            .unwrap_or_default();
        Self {
            method,
            numeric,
            ..Self::default()
        }
    }

    /// Checks every value.
    pub fn validate(&self) -> Result<()> {
        self.numeric.validate()?;
        if self.budget.max_attempts == 0 || self.budget.max_iterations == 0 {
            return Err(Error::invalid(
                "budget",
                "needs at least one attempt and one iteration",
            ));
        }
        if self.all_attempts == 0 {
            return Err(Error::invalid("all_attempts", "must be at least 1"));
        }
        if !(self.distinct_tolerance.is_finite() && self.distinct_tolerance > 0.0) {
            return Err(Error::invalid("distinct_tolerance", "must be positive"));
        }
        Ok(())
    }
}

/// The outcome of a solve; the configuration is [`IkSolver::q`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct IkReport {
    /// Converged, MaxIterations or Unreachable.
    pub status: IkStatus,
    /// The method that produced q ([`Method::Analytic`] or a numeric one).
    pub method: Method,
    /// Position residual of q (m).
    pub residual_pos: f64,
    /// Orientation residual of q (rad).
    pub residual_rot: f64,
    /// Numeric iterations over all attempts (0 for the analytic solver).
    pub iterations: usize,
    /// Numeric attempts (1 for the analytic solver).
    pub attempts: usize,
    /// Whether q lies inside the joint limits.
    pub within_limits: bool,
    /// The analytic solution is a representative of a continuum (singular configuration).
    pub singular: bool,
    /// The configuration label of an analytic solution (empty for numeric ones).
    pub label: &'static str,
    /// With a collision checker attached: whether q collides (`None` without one).
    pub collision: Option<bool>,
    /// The first colliding pair at q, an index for [`CollisionChecker::pair_names`].
    pub collision_pair: Option<usize>,
}

impl IkReport {
    /// The report a closed-form `method` starts from: one attempt, no solution yet.
    fn closed_form(method: Method) -> Self {
        Self {
            status: IkStatus::Unreachable,
            method,
            residual_pos: f64::INFINITY,
            residual_rot: f64::INFINITY,
            iterations: 0,
            attempts: 1,
            within_limits: true,
            singular: false,
            label: "",
            collision: None,
            collision_pair: None,
        }
    }
}

/// One solution of [`IkSolver::solve_all`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct IkSolution {
    /// Joint values.
    pub q: DVector<f64>,
    /// Configuration label (analytic), or `seed` / `restart N` (numeric: the attempt that found
    /// it).
    pub label: String,
    /// Whether q lies inside the joint limits.
    pub within_limits: bool,
    /// Position residual (m).
    pub residual_pos: f64,
    /// Orientation residual (rad).
    pub residual_rot: f64,
    /// A representative of a continuum of solutions.
    pub singular: bool,
    /// With a collision checker attached: whether q collides (`None` without one).
    pub collision: Option<bool>,
    /// The first colliding pair at q, an index for [`CollisionChecker::pair_names`].
    pub collision_pair: Option<usize>,
}

/// A collision checker attached to an [`IkSolver`], and its buffers.
#[derive(Debug, Clone)]
struct CollisionFilter<'m> {
    checker: &'m CollisionChecker,
    data: CollisionData,
    /// Per closed-form solution of the last solve: its first colliding pair (`None`: free).
    marks: Vec<Option<usize>>,
}

impl CollisionFilter<'_> {
    fn collides(&mut self, q: &[f64]) -> Result<bool> {
        self.checker.in_collision(&mut self.data, q)
    }

    fn first_pair(&mut self, q: &[f64]) -> Result<Option<usize>> {
        Ok(self
            .checker
            .colliding_pairs(&mut self.data, q)?
            .first()
            .copied())
    }

    /// The first colliding pair of each configuration into `marks`.
    fn mark<'q>(&mut self, qs: impl Iterator<Item = &'q [f64]>) -> Result<()> {
        self.marks.clear();
        for q in qs {
            let pair = self.first_pair(q)?;
            self.marks.push(pair);
        }
        Ok(())
    }
}

/// An upper bound on the distance of the end effector from the first joint's origin.
#[derive(Debug, Clone, Copy)]
struct Reach {
    origin: nalgebra::Vector3<f64>,
    radius: f64,
}

impl Reach {
    /// Sum of the distances between consecutive joint origins on the chain at q = 0 and from
    /// the last to the end effector, plus the prismatic strokes; `None` when a prismatic joint
    /// is unlimited or the chain is empty.
    fn of(model: &Model) -> Option<Reach> {
        let chain = model.chain_to_frame(model.ee_frame());
        let first = *chain.first()?;
        let mut data = model.data();
        let zero = vec![0.0; model.nq()];
        crate::kinematics::forward::forward_pass(model, &mut data, &zero);
        let ee = super::numeric::ee_pose_from_joints(model, &data)
            .translation
            .vector;
        let points: Vec<_> = chain
            .iter()
            .map(|&j| data.world_from_joint[j].translation.vector)
            .collect();
        let mut radius = 0.0;
        for (k, &j) in chain.iter().enumerate() {
            let next = points.get(k + 1).copied().unwrap_or(ee);
            radius += (next - points[k]).norm();
            let joint = &model.joints()[j];
            if joint.kind == JointKind::Prismatic {
                let l = &joint.limits;
                let m = joint.coupling.multiplier.abs();
                let stroke = l.lower.abs().max(l.upper.abs()) * m + joint.coupling.offset.abs();
                if !stroke.is_finite() {
                    return None;
                }
                radius += stroke;
            }
        }
        Some(Reach {
            origin: data.world_from_joint[first].translation.vector,
            radius: radius * (1.0 + 1e-9) + 1e-12,
        })
    }
}

/// The IK front end for one model (see the module docs). Holds every buffer, and the seed
/// table of a numeric method: a solve allocates nothing (except [`IkSolver::solve_all`], which
/// returns owned solutions).
#[derive(Debug, Clone)]
pub struct IkSolver<'m> {
    model: &'m Model,
    data: Data,
    settings: IkSettings,
    analytic: Option<AnalyticSolver>,
    analytic_out: AnalyticSolutions,
    algebraic: Option<AlgebraicSolver>,
    algebraic_out: AlgebraicSolutions,
    numeric: NumericSolver,
    refinement: Refinement,
    reach: Option<Reach>,
    rng: ChaCha8Rng,
    table: Option<SeedTable>,
    q: DVector<f64>,
    best: DVector<f64>,
    seed: DVector<f64>,
    start: DVector<f64>,
    neutral: DVector<f64>,
    lower: DVector<f64>,
    upper: DVector<f64>,
    solutions: Vec<IkSolution>,
    collision: Option<CollisionFilter<'m>>,
}

impl<'m> IkSolver<'m> {
    /// A solver for `model`. With [`Method::Auto`] or [`Method::Analytic`] the model's
    /// structure is detected ([`AnalyticSolver::detect`]); [`Method::Analytic`] on a model
    /// without one is an error, and so is [`Method::Algebraic`] on a model that is not a chain
    /// of six revolute joints.
    pub fn new(model: &'m Model, settings: IkSettings) -> Result<Self> {
        settings.validate()?;
        if let Some(goal) = &settings.secondary {
            goal.validate(model)?;
        }
        let mut numeric_settings = settings.numeric.clone();
        if let Some(m) = settings.method.numeric() {
            numeric_settings.method = m;
        }
        let settings = IkSettings {
            numeric: numeric_settings,
            ..settings
        };
        let analytic = match settings.method {
            Method::Auto | Method::Analytic => AnalyticSolver::detect(model),
            _ => None,
        };
        if settings.method == Method::Analytic && analytic.is_none() {
            return Err(Error::invalid(
                "method",
                format!(
                    "no analytic solver matches the structure of '{}' (use newton, transpose or dls)",
                    model.name()
                ),
            ));
        }
        let algebraic = match settings.method {
            Method::Algebraic => Some(AlgebraicSolver::new(model)?),
            _ => None,
        };
        let n = model.nq();
        let numeric = NumericSolver::new(model, &settings.numeric)?;
        let (lower, upper) = model.position_limits();
        Ok(Self {
            neutral: model.neutral(),
            lower,
            upper,
            data: model.data(),
            analytic_out: AnalyticSolutions::new(n.min(super::analytic::MAX_ANALYTIC_DOF)),
            algebraic_out: AlgebraicSolutions::new(),
            algebraic,
            refinement: Refinement::new(n, settings.secondary.as_ref()),
            reach: Reach::of(model),
            rng: ChaCha8Rng::seed_from_u64(settings.random_seed),
            table: None,
            q: DVector::zeros(n),
            best: DVector::zeros(n),
            seed: DVector::zeros(n),
            start: DVector::zeros(n),
            solutions: Vec::new(),
            collision: None,
            numeric,
            analytic,
            settings,
            model,
        })
    }

    /// Builds the restarts' seed table now (about a millisecond for the default 4096 entries)
    /// instead of in the first solve that restarts, so that no later solve pays for it or
    /// allocates: for real-time callers and benchmarks. A solver made for one call, which
    /// needs no restart most of the time, is cheaper without it. Does nothing for the
    /// analytic and algebraic methods or when the table is off.
    pub fn prepare_restarts(&mut self) -> Result<()> {
        let numeric_method = self.analytic.is_none() && self.algebraic.is_none();
        if self.table.is_none()
            && numeric_method
            && self.settings.seed_table > 0
            && self.settings.table_restarts > 0
        {
            self.build_table()?;
        }
        Ok(())
    }

    /// From now on, solutions must be free of collisions under `checker` (module
    /// documentation). Errors: a checker built for a model with other joints.
    pub fn set_collision_checker(&mut self, checker: &'m CollisionChecker) -> Result<()> {
        let theirs = checker.model();
        if theirs.nq() != self.model.nq() || theirs.dof_names() != self.model.dof_names() {
            return Err(Error::invalid(
                "collision checker",
                format!(
                    "built for '{}' ({} joints), not for the IK model '{}' ({} joints)",
                    theirs.name(),
                    theirs.nq(),
                    self.model.name(),
                    self.model.nq()
                ),
            ));
        }
        self.collision = Some(CollisionFilter {
            checker,
            data: checker.data(),
            // Up to 16 closed-form solutions (a general 6R arm); more would only grow it once.
            marks: Vec::with_capacity(16),
        });
        Ok(())
    }

    /// The collision checker attached, if any.
    pub fn collision_checker(&self) -> Option<&'m CollisionChecker> {
        self.collision.as_ref().map(|f| f.checker)
    }

    /// The settings (with the numeric method resolved).
    pub fn settings(&self) -> &IkSettings {
        &self.settings
    }

    /// The analytic solver in use, if any.
    pub fn analytic(&self) -> Option<&AnalyticSolver> {
        self.analytic.as_ref()
    }

    /// The method [`IkSolver::solve`] uses: [`Method::Analytic`], [`Method::Algebraic`] or the
    /// numeric one.
    pub fn method(&self) -> Method {
        if self.algebraic.is_some() {
            Method::Algebraic
        } else if self.analytic.is_some() {
            Method::Analytic
        } else {
            match self.settings.numeric.method {
                NumericMethod::Newton => Method::Newton,
                NumericMethod::Transpose => Method::Transpose,
                NumericMethod::Dls => Method::Dls,
            }
        }
    }

    /// The configuration of the last solve (inside the limits when they are enforced).
    pub fn q(&self) -> &[f64] {
        self.q.as_slice()
    }

    /// The solutions of the last algebraic solve (empty otherwise).
    pub fn algebraic_solutions(&self) -> &AlgebraicSolutions {
        &self.algebraic_out
    }

    /// The analytic solutions of the last analytic solve (empty otherwise).
    pub fn analytic_solutions(&self) -> &AnalyticSolutions {
        &self.analytic_out
    }

    fn prepare(&mut self, target: &Transform, seed: Option<&[f64]>) -> Result<()> {
        check_target(target)?;
        match seed {
            Some(s) => {
                check_len("seed", s.len(), self.model.nq())?;
                check_finite("seed", s)?;
                self.seed.copy_from_slice(s);
            }
            None => self.seed.copy_from(&self.neutral),
        }
        self.rng = ChaCha8Rng::seed_from_u64(self.settings.random_seed);
        Ok(())
    }

    /// One solution for `target` (`world_from_ee`) from `seed` (length nq; `None` for the
    /// middle of the limits): the analytic solution inside the limits nearest the seed, or the
    /// first numeric attempt that converges. The configuration is then [`IkSolver::q`].
    pub fn solve(&mut self, target: &Transform, seed: Option<&[f64]>) -> Result<IkReport> {
        self.prepare(target, seed)?;
        let mut report = if self.algebraic.is_some() {
            self.solve_algebraic(target)?
        } else if self.analytic.is_some() {
            self.solve_analytic(target)?
        } else {
            self.solve_numeric(target, false)?
        };
        self.report_collision(&mut report)?;
        Ok(report)
    }

    /// With a checker: whether the returned q collides, and the pair. A converged solution
    /// was chosen free.
    fn report_collision(&mut self, report: &mut IkReport) -> Result<()> {
        if let Some(f) = self.collision.as_mut() {
            report.collision_pair = if report.status.is_converged() {
                None
            } else {
                f.first_pair(self.q.as_slice())?
            };
            report.collision = Some(report.collision_pair.is_some());
        }
        Ok(())
    }

    /// The collision marks of closed-form solution `i` of the last solve.
    fn marks(&self, i: usize) -> (Option<bool>, Option<usize>) {
        match &self.collision {
            Some(f) => {
                let pair = f.marks.get(i).copied().flatten();
                (Some(pair.is_some()), pair)
            }
            None => (None, None),
        }
    }

    /// Every solution: all analytic or algebraic ones (inside the limits or not, each with its
    /// residual and label), or the distinct converged ones found from the seed and up to
    /// [`IkSettings::all_attempts`] restarts. The report and [`IkSolver::q`] describe the best
    /// (as [`IkSolver::solve`] would choose it).
    pub fn solve_all(
        &mut self,
        target: &Transform,
        seed: Option<&[f64]>,
    ) -> Result<(IkReport, &[IkSolution])> {
        self.prepare(target, seed)?;
        self.solutions.clear();
        let mut report = if self.algebraic.is_some() {
            let r = self.solve_algebraic(target)?;
            for (i, s) in self.algebraic_out.iter().enumerate() {
                let (collision, collision_pair) = self.marks(i);
                self.solutions.push(IkSolution {
                    q: DVector::from_column_slice(s.q()),
                    label: String::new(),
                    within_limits: s.within_limits,
                    residual_pos: s.residual_pos,
                    residual_rot: s.residual_rot,
                    singular: false,
                    collision,
                    collision_pair,
                });
            }
            r
        } else if self.analytic.is_some() {
            let r = self.solve_analytic(target)?;
            for (i, s) in self.analytic_out.iter().enumerate() {
                let (collision, collision_pair) = self.marks(i);
                self.solutions.push(IkSolution {
                    q: DVector::from_column_slice(s.q()),
                    label: s.label.to_string(),
                    within_limits: s.within_limits,
                    residual_pos: s.residual_pos,
                    residual_rot: s.residual_rot,
                    singular: s.singular,
                    collision,
                    collision_pair,
                });
            }
            r
        } else {
            self.solve_numeric(target, true)?
        };
        self.report_collision(&mut report)?;
        Ok((report, &self.solutions))
    }

    fn tolerances_met(&self, p: f64, r: f64) -> bool {
        p <= self.settings.numeric.position_tolerance
            && r <= self.settings.numeric.rotation_tolerance
    }

    /// Among closed-form solutions `(q, position residual, rotation residual, within limits)`,
    /// the index of the one nearest the seed (squared joint distance) that meets the tolerances
    /// and, when enforced, the limits, and with `free` and a checker, is free of collisions
    /// (the marks of the last solve).
    fn nearest_to_seed<'s>(
        &self,
        solutions: impl Iterator<Item = (&'s [f64], f64, f64, bool)>,
        free: bool,
    ) -> Option<usize> {
        let enforce = self.settings.numeric.limits == LimitHandling::Enforce;
        let mut best: Option<(f64, usize)> = None;
        for (i, (q, pos, rot, within)) in solutions.enumerate() {
            if !self.tolerances_met(pos, rot) || (enforce && !within) {
                continue;
            }
            if free && self.marks(i).0 == Some(true) {
                continue;
            }
            let d: f64 = q
                .iter()
                .zip(self.seed.iter())
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, i));
            }
        }
        best.map(|(_, i)| i)
    }

    fn solve_analytic(&mut self, target: &Transform) -> Result<IkReport> {
        let solver = self.analytic.as_ref().expect("checked by the caller");
        let n = solver.nq();
        solver.solve(
            self.model,
            &mut self.data,
            target,
            &self.seed.as_slice()[..n],
            &mut self.analytic_out,
        )?;
        if let Some(f) = self.collision.as_mut() {
            f.mark(self.analytic_out.iter().map(|s| s.q()))?;
        }
        let (best, status) = self.choose(|this, free| {
            this.nearest_to_seed(
                this.analytic_out
                    .iter()
                    .map(|s| (s.q(), s.residual_pos, s.residual_rot, s.within_limits)),
                free,
            )
        });
        let mut report = IkReport::closed_form(Method::Analytic);
        match best {
            Some(i) => {
                let s = self.analytic_out.as_slice()[i];
                self.q.copy_from_slice(s.q());
                report.status = status;
                report.residual_pos = s.residual_pos;
                report.residual_rot = s.residual_rot;
                report.within_limits = s.within_limits;
                report.singular = s.singular;
                report.label = s.label;
            }
            None => {
                let task = *solver.task();
                self.seed_within_limits(target, &task, &mut report)?;
            }
        }
        Ok(report)
    }

    /// Every algebraic solution, then the one inside the limits nearest the seed (as for the
    /// analytic solvers).
    fn solve_algebraic(&mut self, target: &Transform) -> Result<IkReport> {
        let solver = self.algebraic.as_ref().expect("checked by the caller");
        solver.solve(
            self.model,
            &mut self.data,
            target,
            self.seed.as_slice(),
            &mut self.algebraic_out,
        )?;
        if let Some(f) = self.collision.as_mut() {
            f.mark(self.algebraic_out.iter().map(|s| s.q()))?;
        }
        let (best, status) = self.choose(|this, free| {
            this.nearest_to_seed(
                this.algebraic_out
                    .iter()
                    .map(|s| (s.q(), s.residual_pos, s.residual_rot, s.within_limits)),
                free,
            )
        });
        let mut report = IkReport::closed_form(Method::Algebraic);
        if let Some(i) = best {
            let s = self.algebraic_out.as_slice()[i];
            self.q.copy_from_slice(s.q());
            report.status = status;
            report.residual_pos = s.residual_pos;
            report.residual_rot = s.residual_rot;
            report.within_limits = s.within_limits;
            return Ok(report);
        }
        if matches!(self.algebraic_out.status(), AlgebraicStatus::Degenerate(_)) {
            report.status = IkStatus::Degenerate;
        }
        let task = *self.numeric.task();
        self.seed_within_limits(target, &task, &mut report)?;
        Ok(report)
    }

    /// The closed-form solution to return, by `nearest(self, free)`: the nearest free one
    /// (converged), else with a checker the nearest colliding one (in collision).
    fn choose(&self, nearest: impl Fn(&Self, bool) -> Option<usize>) -> (Option<usize>, IkStatus) {
        if let Some(i) = nearest(self, true) {
            return (Some(i), IkStatus::Converged);
        }
        match self.collision {
            Some(_) => (nearest(self, false), IkStatus::InCollision),
            None => (None, IkStatus::Converged),
        }
    }

    /// No closed-form solution to return: the answer is the seed, clamped into the limits when
    /// they are enforced, with its residual to `target` under `task`.
    fn seed_within_limits(
        &mut self,
        target: &Transform,
        task: &Task,
        report: &mut IkReport,
    ) -> Result<()> {
        self.q.copy_from(&self.seed);
        if self.settings.numeric.limits == LimitHandling::Enforce {
            for k in 0..self.q.len() {
                self.q[k] = self.q[k].clamp(self.lower[k], self.upper[k]);
            }
        }
        let pose = crate::kinematics::ee_pose(self.model, &mut self.data, self.q.as_slice())?;
        let (p, r) = task.residuals(&pose, target);
        report.residual_pos = p;
        report.residual_rot = r;
        report.within_limits = self.within_limits();
        Ok(())
    }

    /// Builds the seed table from its own generator (module docs).
    fn build_table(&mut self) -> Result<()> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.settings.random_seed ^ TABLE_SEED_SALT);
        self.table = Some(SeedTable::build(
            self.model,
            &mut self.data,
            self.settings.seed_table,
            &mut rng,
        )?);
        Ok(())
    }

    /// Ranks the seed table (built on first use) for `target`: its `count` nearest entries.
    fn rank_table(&mut self, target: &Transform, count: usize) -> Result<()> {
        if self.table.is_none() {
            self.build_table()?;
        }
        let task = *self.numeric.task();
        let table = self.table.as_mut().expect("built above");
        debug_assert_eq!(table.len(), self.settings.seed_table);
        table.rank(&task, target, count);
        Ok(())
    }

    fn random_start(&mut self) -> Result<()> {
        self.model
            .sample_configuration(&mut self.rng, self.start.as_mut_slice())
    }

    fn unreachable_by_reach(&self, target: &Transform) -> bool {
        let Some(reach) = self.reach else {
            return false;
        };
        let ts = self.numeric.task().task_space();
        if !(0..3).all(|r| ts.contains(r)) {
            return false;
        }
        let d = (target.translation.vector - reach.origin).norm();
        d > reach.radius + self.settings.numeric.position_tolerance
    }

    fn solve_numeric(&mut self, target: &Transform, all: bool) -> Result<IkReport> {
        // Read only when the caller asked for a time limit (`Budget::max_time`).
        let started = self.settings.budget.max_time.map(|_| Instant::now());
        let budget = self.settings.budget;
        let mut report = IkReport {
            status: IkStatus::MaxIterations,
            method: self.method(),
            residual_pos: f64::INFINITY,
            residual_rot: f64::INFINITY,
            iterations: 0,
            attempts: 0,
            within_limits: true,
            singular: false,
            label: "",
            collision: None,
            collision_pair: None,
        };
        let max_attempts = if all {
            budget.max_attempts.min(self.settings.all_attempts)
        } else {
            budget.max_attempts
        };
        let mut best_cost = f64::INFINITY;
        let mut found = false;
        // A converged attempt that collides (with a checker): the best answer while none is free.
        let mut colliding = false;
        if self.unreachable_by_reach(target) {
            // Out of reach: no iteration; the seed (inside the limits) with its residual.
            self.q.copy_from(&self.seed);
            if self.settings.numeric.limits == LimitHandling::Enforce {
                for k in 0..self.q.len() {
                    self.q[k] = self.q[k].clamp(self.lower[k], self.upper[k]);
                }
            }
            let pose = crate::kinematics::ee_pose(self.model, &mut self.data, self.q.as_slice())?;
            let (p, r) = self.numeric.task().residuals(&pose, target);
            report.residual_pos = p;
            report.residual_rot = r;
            report.status = IkStatus::Unreachable;
            report.within_limits = self.within_limits();
            return Ok(report);
        }
        let table_restarts = self.settings.table_restarts.min(self.settings.seed_table);
        for attempt in 0..max_attempts {
            if attempt == 0 {
                self.start.copy_from(&self.seed);
            } else if attempt <= table_restarts {
                if attempt == 1 {
                    self.rank_table(target, table_restarts)?;
                }
                let table = self.table.as_ref().expect("ranked above");
                match table.ranked(attempt - 1) {
                    Some(q) => self.start.copy_from_slice(q),
                    None => self.random_start()?,
                }
            } else {
                self.random_start()?;
            }
            let settings = &self.settings.numeric;
            let a = self.numeric.run(
                self.model,
                &mut self.data,
                settings,
                target,
                self.start.as_slice(),
            );
            report.attempts += 1;
            report.iterations += a.iterations;
            let free = match self.collision.as_mut() {
                Some(f) if a.converged => !f.collides(self.numeric.q().as_slice())?,
                _ => true,
            };
            if a.converged && !free {
                if !found {
                    self.record(&a, &mut report, &mut best_cost);
                    colliding = true;
                }
            } else if a.converged {
                if !found || !all {
                    self.record(&a, &mut report, &mut best_cost);
                    found = true;
                }
                if all {
                    self.push_distinct(&a, attempt);
                } else {
                    break;
                }
            } else if !found && !colliding {
                self.record(&a, &mut report, &mut best_cost);
            }
            let out_of_time = budget
                .max_time
                .zip(started)
                .is_some_and(|(t, s)| s.elapsed() >= t);
            if out_of_time || report.iterations >= budget.max_iterations {
                break;
            }
        }
        self.q.copy_from(&self.best);
        if found {
            if let Some(goal) = self.settings.secondary.clone() {
                self.numeric.run(
                    self.model,
                    &mut self.data,
                    &self.settings.numeric,
                    target,
                    self.best.as_slice(),
                );
                let filter = &mut self.collision;
                let mut free = |q: &[f64]| match filter.as_mut() {
                    Some(f) => f.collides(q).map(|c| !c),
                    None => Ok(true),
                };
                report.iterations += self.refinement.run(
                    &mut self.numeric,
                    self.model,
                    &mut self.data,
                    &self.settings.numeric,
                    target,
                    &goal,
                    &mut free,
                )?;
                self.q.copy_from(self.numeric.q());
                let pose =
                    crate::kinematics::ee_pose(self.model, &mut self.data, self.q.as_slice())?;
                let (p, r) = self.numeric.task().residuals(&pose, target);
                report.residual_pos = p;
                report.residual_rot = r;
            }
        }
        // The final check: success only with the residuals of the returned q within tolerance.
        report.within_limits = self.within_limits();
        let enforce = self.settings.numeric.limits == LimitHandling::Enforce;
        report.status = if found
            && self.tolerances_met(report.residual_pos, report.residual_rot)
            && (report.within_limits || !enforce)
        {
            IkStatus::Converged
        } else if !found && colliding {
            IkStatus::InCollision
        } else {
            IkStatus::MaxIterations
        };
        Ok(report)
    }

    fn within_limits(&self) -> bool {
        self.q
            .iter()
            .enumerate()
            .all(|(k, &v)| v >= self.lower[k] && v <= self.upper[k])
    }

    fn record(&mut self, a: &Attempt, report: &mut IkReport, best_cost: &mut f64) {
        if a.cost < *best_cost || a.converged {
            *best_cost = a.cost;
            self.best.copy_from(self.numeric.q());
            report.residual_pos = a.residual_pos;
            report.residual_rot = a.residual_rot;
        }
    }

    fn push_distinct(&mut self, a: &Attempt, attempt: usize) {
        let q = self.numeric.q();
        let model = self.model;
        let tol = self.settings.distinct_tolerance;
        let same = |other: &DVector<f64>| {
            (0..q.len()).all(|k| {
                let d = q[k] - other[k];
                let d = if model.dof_joint(k).kind == JointKind::Revolute {
                    super::wrap_angle(d)
                } else {
                    d
                };
                d.abs() <= tol
            })
        };
        if self.solutions.iter().any(|s| same(&s.q)) {
            return;
        }
        let within = model.limit_violations(q.as_slice()).is_empty();
        self.solutions.push(IkSolution {
            q: q.clone(),
            label: if attempt == 0 {
                "seed".to_string()
            } else {
                format!("restart {attempt}")
            },
            within_limits: within,
            residual_pos: a.residual_pos,
            residual_rot: a.residual_rot,
            singular: false,
            collision: self.collision.as_ref().map(|_| false),
            collision_pair: None,
        });
    }
}
