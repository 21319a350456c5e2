//! Analytic inverse kinematics: every solution of the arms whose structure has a closed form.
//!
//! | solver | structure (read from the geometry, see [`dispatch`]) | solutions |
//! |---|---|---|
//! | [`puma`] | Puma 560-type standard DH table (Paul & Zhang 1986) | 8, labelled `l/r`, `u/d`, `n/f` as Robotics Toolbox |
//! | [`opw`] | 6R, axis 1 ⊥ 2 ∥ 3, spherical wrist (Brandstötter et al. 2014) | 8 |
//! | [`ur`] | 6R, axes 2 ∥ 3 ∥ 4, axes 5 and 6 intersecting (UR3/5/10 and clones) | 8 |
//! | [`pieper`] | 3 joints (RRR or RRP) and a spherical wrist, any geometry (Pieper 1968) | up to 8 |
//! | [`scara`] | RRPR with parallel axes and the prismatic joint along them | 2 |
//! | [`planar`] | 2R or 3R with parallel axes | 2 |
//! | [`gantry`] | PPP with independent directions | 1 |
//!
//! Every solution comes with its residual (the model's own forward kinematics of the returned
//! q against the target, for the model's [`Task`]), whether it lies inside the joint limits and
//! its configuration label. A revolute joint's angle is wrapped, among its 2π equivalents, to
//! the one inside the limits nearest to the seed (or nearest to the limits when none is
//! inside). Singular cases (a continuum of solutions: wrist axes aligned, wrist centre on the
//! first axis) return one representative, taken from the seed where an angle is free, with the
//! flag [`AnalyticSolution::singular`] set — never NaN.
//!
//! Solving writes into an [`AnalyticSolutions`] buffer and allocates nothing.

pub mod dispatch;
pub mod gantry;
pub mod geometry;
pub mod opw;
pub mod pieper;
pub mod planar;
pub mod puma;
pub mod scara;
pub mod subproblems;
pub mod ur;

use std::f64::consts::TAU;
use std::fmt;

use crate::error::{check_finite, check_len, Error, Result};
use crate::kinematics::forward::forward_pass;
use crate::kinematics::update_frames;
use crate::model::{Data, JointKind, Model};
use crate::spatial::Transform;

use super::pose_error::Task;

pub use dispatch::detect;
pub use opw::{OpwParameters, OpwSolver};

/// The most joints an analytic solver handles.
pub const MAX_ANALYTIC_DOF: usize = 6;
/// The most solutions an analytic solver returns (a 6R arm has at most 8 with a spherical
/// wrist or three parallel axes).
pub const MAX_SOLUTIONS: usize = 8;
pub(crate) const SOLUTIONS_PER_ARM: usize = 8;
/// A joint value this close outside a limit (rad or m) is moved onto the limit: round-off of
/// the closed forms must not make a solution at the limit count as outside.
pub const LIMIT_SLACK: f64 = 1e-12;

/// Which closed form solves a model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AnalyticKind {
    /// Paul & Zhang's Puma 560 solution.
    Puma,
    /// OPW arm (ortho-parallel basis, spherical wrist).
    Opw,
    /// UR-type arm (three parallel axes, offset wrist).
    Ur,
    /// Pieper's decoupling (three joints and a spherical wrist).
    Pieper,
    /// SCARA (RRPR).
    Scara,
    /// Planar 2R or 3R.
    Planar,
    /// Cartesian gantry (PPP).
    Gantry,
}

impl AnalyticKind {
    /// A short name: `puma`, `opw`, `ur`, `pieper`, `scara`, `planar`, `gantry`.
    pub fn name(self) -> &'static str {
        match self {
            AnalyticKind::Puma => "puma",
            AnalyticKind::Opw => "opw",
            AnalyticKind::Ur => "ur",
            AnalyticKind::Pieper => "pieper",
            AnalyticKind::Scara => "scara",
            AnalyticKind::Planar => "planar",
            AnalyticKind::Gantry => "gantry",
        }
    }
}

impl fmt::Display for AnalyticKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One analytic solution.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct AnalyticSolution {
    /// Joint values (the first `nq` entries are used).
    pub q: [f64; MAX_ANALYTIC_DOF],
    nq: usize,
    /// The configuration label (for example `"lun"` or `"front-up-noflip"`; see each solver).
    pub label: &'static str,
    /// Whether q lies inside the joint limits.
    pub within_limits: bool,
    /// Position residual ‖p_d − p‖ of the model's forward kinematics at q (m), over the task's
    /// position rows.
    pub residual_pos: f64,
    /// Orientation residual (rad): the angle of `R_d·Rᵀ` for a pose task (see
    /// [`Task::residuals`]).
    pub residual_rot: f64,
    /// The solution is one representative of a continuum (a singular configuration) or a
    /// double root on the workspace boundary.
    pub singular: bool,
}

impl AnalyticSolution {
    /// The joint values.
    pub fn q(&self) -> &[f64] {
        &self.q[..self.nq]
    }
}

/// The solutions of one analytic solve, in a fixed-size buffer.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct AnalyticSolutions {
    nq: usize,
    len: usize,
    items: [AnalyticSolution; MAX_SOLUTIONS],
}

pub(crate) type RawSolutions = AnalyticSolutions;

impl AnalyticSolutions {
    /// An empty buffer for `nq` joints.
    pub fn new(nq: usize) -> Self {
        let empty = AnalyticSolution {
            q: [0.0; MAX_ANALYTIC_DOF],
            nq: nq.min(MAX_ANALYTIC_DOF),
            label: "",
            within_limits: false,
            residual_pos: f64::INFINITY,
            residual_rot: f64::INFINITY,
            singular: false,
        };
        Self {
            nq,
            len: 0,
            items: [empty; MAX_SOLUTIONS],
        }
    }

    /// Number of solutions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The solutions.
    pub fn as_slice(&self) -> &[AnalyticSolution] {
        &self.items[..self.len]
    }

    /// Iterates over the solutions.
    pub fn iter(&self) -> std::slice::Iter<'_, AnalyticSolution> {
        self.as_slice().iter()
    }

    pub(crate) fn clear(&mut self) {
        self.len = 0;
    }

    pub(crate) fn push(&mut self, q: &[f64], label: &'static str, singular: bool) {
        debug_assert!(
            self.len < MAX_SOLUTIONS,
            "analytic solver returned too many solutions"
        );
        if self.len == MAX_SOLUTIONS || q.iter().any(|v| !v.is_finite()) {
            return;
        }
        let s = &mut self.items[self.len];
        s.q = [0.0; MAX_ANALYTIC_DOF];
        s.q[..self.nq].copy_from_slice(&q[..self.nq]);
        s.nq = self.nq;
        s.label = label;
        s.singular = singular;
        s.within_limits = false;
        s.residual_pos = f64::INFINITY;
        s.residual_rot = f64::INFINITY;
        self.len += 1;
    }

    fn items_mut(&mut self) -> &mut [AnalyticSolution] {
        &mut self.items[..self.len]
    }
}

/// The closed forms, one per structure.
#[derive(Debug, Clone)]
pub(crate) enum Structure {
    Puma(puma::PumaSolver),
    Opw(opw::OpwSolver),
    Ur(ur::UrSolver),
    Pieper(pieper::PieperSolver),
    Scara(scara::ScaraSolver),
    Planar(planar::PlanarSolver),
    Gantry(gantry::GantrySolver),
}

impl Structure {
    fn kind(&self) -> AnalyticKind {
        match self {
            Structure::Puma(_) => AnalyticKind::Puma,
            Structure::Opw(_) => AnalyticKind::Opw,
            Structure::Ur(_) => AnalyticKind::Ur,
            Structure::Pieper(_) => AnalyticKind::Pieper,
            Structure::Scara(_) => AnalyticKind::Scara,
            Structure::Planar(_) => AnalyticKind::Planar,
            Structure::Gantry(_) => AnalyticKind::Gantry,
        }
    }

    /// Raw solutions (joint values not wrapped, no residuals) for `target` (`world_from_ee`).
    fn solve(&self, target: &Transform, fallback: &[f64], out: &mut RawSolutions) {
        out.clear();
        match self {
            Structure::Puma(s) => s.solve(target, fallback, out),
            Structure::Opw(s) => s.solve(target, fallback, out),
            Structure::Ur(s) => s.solve(target, fallback, out),
            Structure::Pieper(s) => s.solve(target, fallback, out),
            Structure::Scara(s) => s.solve(target, fallback, out),
            Structure::Planar(s) => s.solve(target, fallback, out),
            Structure::Gantry(s) => s.solve(target, fallback, out),
        }
    }
}

/// An analytic solver bound to a model's structure (found by [`AnalyticSolver::detect`]).
#[derive(Debug, Clone)]
pub struct AnalyticSolver {
    structure: Structure,
    nq: usize,
    revolute: [bool; MAX_ANALYTIC_DOF],
    lower: [f64; MAX_ANALYTIC_DOF],
    upper: [f64; MAX_ANALYTIC_DOF],
    task: Task,
}

impl AnalyticSolver {
    /// The analytic solver matching the model's geometry, if any (see [`dispatch`]). The match
    /// is verified: the solver must reproduce four configurations spread over the joint ranges
    /// from their forward kinematics.
    ///
    /// ```
    /// use arkad::ik::{AnalyticKind, AnalyticSolver};
    /// use arkad::model::robots::builtin;
    ///
    /// let ur5 = builtin("ur5").unwrap();
    /// assert_eq!(AnalyticSolver::detect(&ur5).unwrap().kind(), AnalyticKind::Ur);
    /// assert!(AnalyticSolver::detect(&builtin("panda").unwrap()).is_none());
    /// ```
    pub fn detect(model: &Model) -> Option<Self> {
        dispatch::detect(model)
    }

    pub(crate) fn from_structure(model: &Model, structure: Structure) -> Self {
        let n = model.nq().min(MAX_ANALYTIC_DOF);
        let mut revolute = [false; MAX_ANALYTIC_DOF];
        let mut lower = [f64::NEG_INFINITY; MAX_ANALYTIC_DOF];
        let mut upper = [f64::INFINITY; MAX_ANALYTIC_DOF];
        for k in 0..n {
            let j = model.dof_joint(k);
            revolute[k] = j.kind == JointKind::Revolute;
            lower[k] = j.limits.lower;
            upper[k] = j.limits.upper;
        }
        Self {
            structure,
            nq: n,
            revolute,
            lower,
            upper,
            task: Task::for_model(model),
        }
    }

    /// Which closed form this is.
    pub fn kind(&self) -> AnalyticKind {
        self.structure.kind()
    }

    /// The task the residuals are measured on (the model's [`Task::for_model`]).
    pub fn task(&self) -> &Task {
        &self.task
    }

    /// Number of joints.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Every solution for the end-effector pose `target` (`world_from_ee`), with residuals,
    /// limit status and labels, into `out` (see the module docs). `seed` (length nq) picks
    /// among 2π equivalents and fills the free angles of singular cases.
    ///
    /// `data` must belong to `model`, the model this solver was detected on; it is used for the
    /// forward kinematics of the residuals. Allocates nothing.
    pub fn solve(
        &self,
        model: &Model,
        data: &mut Data,
        target: &Transform,
        seed: &[f64],
        out: &mut AnalyticSolutions,
    ) -> Result<()> {
        check_len("seed", seed.len(), self.nq)?;
        check_len("joints of the model", model.nq(), self.nq)?;
        check_finite("seed", seed)?;
        check_target(target)?;
        if out.nq != self.nq {
            *out = AnalyticSolutions::new(self.nq);
        }
        self.structure.solve(target, seed, out);
        for s in out.items_mut() {
            self.wrap(s, seed);
            forward_pass(model, data, s.q());
            update_frames(model, data);
            let (p, r) = self.task.residuals(&data.world_from_ee, target);
            s.residual_pos = p;
            s.residual_rot = r;
        }
        Ok(())
    }

    /// The raw closed-form solutions without wrapping or residuals (for benchmarks of the
    /// closed forms alone).
    pub fn solve_raw(
        &self,
        target: &Transform,
        seed: &[f64],
        out: &mut AnalyticSolutions,
    ) -> Result<()> {
        check_len("seed", seed.len(), self.nq)?;
        check_target(target)?;
        if out.nq != self.nq {
            *out = AnalyticSolutions::new(self.nq);
        }
        self.structure.solve(target, seed, out);
        Ok(())
    }

    /// Wraps the revolute angles to the 2π equivalent inside the limits nearest the seed,
    /// moves values within [`LIMIT_SLACK`] of a limit onto it, and sets `within_limits`.
    fn wrap(&self, s: &mut AnalyticSolution, seed: &[f64]) {
        let mut inside = true;
        for k in 0..self.nq {
            let (lo, hi) = (self.lower[k], self.upper[k]);
            let mut v = s.q[k];
            if self.revolute[k] {
                v = wrap_near(v, seed[k], lo, hi);
            }
            if v < lo && v >= lo - LIMIT_SLACK {
                v = lo;
            }
            if v > hi && v <= hi + LIMIT_SLACK {
                v = hi;
            }
            inside &= v >= lo && v <= hi;
            s.q[k] = v;
        }
        s.within_limits = inside;
    }
}

/// The 2π equivalent of `v` inside `[lo, hi]` nearest to `seed`; when none is inside, the one
/// nearest to the interval.
pub(crate) fn wrap_near(v: f64, seed: f64, lo: f64, hi: f64) -> f64 {
    let near_seed = |x: f64| x + TAU * ((seed - x) / TAU).round();
    match (lo.is_finite(), hi.is_finite()) {
        (false, false) => near_seed(v),
        (true, true) => {
            let k_min = ((lo - v) / TAU).ceil();
            let k_max = ((hi - v) / TAU).floor();
            if k_min <= k_max {
                let k = ((seed - v) / TAU).round().clamp(k_min, k_max);
                v + TAU * k
            } else {
                let below = v + TAU * k_max;
                let above = v + TAU * k_min;
                if lo - below <= above - hi {
                    below
                } else {
                    above
                }
            }
        }
        (true, false) => {
            let x = near_seed(v);
            if x >= lo {
                x
            } else {
                x + TAU * ((lo - x) / TAU).ceil()
            }
        }
        (false, true) => {
            let x = near_seed(v);
            if x <= hi {
                x
            } else {
                x - TAU * ((x - hi) / TAU).ceil()
            }
        }
    }
}

/// Checks that a target pose is finite.
pub(crate) fn check_target(target: &Transform) -> Result<()> {
    check_finite("target translation", target.translation.vector.as_slice())?;
    check_finite("target rotation", target.rotation.matrix().as_slice())?;
    // The residuals and costs square the position error: a target beyond ~1e154 m would
    // make them infinite (printed as null), so it is bad input, as other overflows are.
    let p = &target.translation.vector;
    if !p.norm_squared().is_finite() {
        return Err(Error::invalid(
            "target translation",
            format!(
                "|({:e}, {:e}, {:e})| squared overflows the double range: give a target within 1e150 m",
                p.x, p.y, p.z
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn wrap_picks_the_equivalent_inside_the_limits_nearest_the_seed() {
        assert!((wrap_near(-0.1, 6.0, -2.0 * PI, 2.0 * PI) - (-0.1 + TAU)).abs() < 1e-12);
        assert!(
            (wrap_near(0.1, 6.0, -2.0 * PI, 2.0 * PI) - 0.1).abs() < 1e-12,
            "0.1 + 2π is nearer the seed but outside the limits"
        );
        assert!((wrap_near(0.1 + TAU, 0.0, -2.0 * PI, 2.0 * PI) - 0.1).abs() < 1e-12);
        assert!(
            (wrap_near(3.0, 0.0, -1.0, 1.0) - 3.0).abs() < 1e-12,
            "none inside: nearest to the range"
        );
        assert!((wrap_near(-3.2, 0.0, -PI, PI) - (-3.2 + TAU)).abs() < 1e-12);
        assert!(
            (wrap_near(7.0, 0.0, f64::NEG_INFINITY, f64::INFINITY) - (7.0 - TAU)).abs() < 1e-12
        );
    }
}
