//! Time-optimal path parameterisation (TOPP) by reachability analysis, under joint velocity,
//! acceleration and torque limits and an end-effector speed limit.
//!
//! Pham & Pham (2018), "A new approach to time-optimal path parameterization based on
//! reachability analysis", IEEE T-RO 34(3), the algorithm of the `toppra` library. Given a
//! geometric path `q(s)` ([`JointPath`]), find the fastest timing `s(t)` that keeps every
//! constraint: on a uniform grid of N + 1 points, with `x = ṡ²` and `u = s̈` constant per
//! interval, every constraint is linear in `(u, x)` ([`constraints`]); the controllable sets
//! are computed backwards and the path velocity chosen greedily forwards
//! ([`reachability`]), each step a two-variable LP solved exactly in `O(m)` for `m`
//! constraint rows ([`lp2`]). The torque coefficients of every grid point come from one fused
//! Newton-Euler pass (`path_dynamics.rs`: `M·q′`, `M·q″ + C(q, q′)·q′` and `g` share the joint
//! transforms). The result is sampled in time by [`sample`] ([`sampling`]). Once a
//! [`ToppWorkspace`] is sized, a solve allocates only the four vectors of its result.
//!
//! Drives ([`TorqueLimits::dynamics`] = [`DynamicsOptions::FULL`](crate::dynamics::DynamicsOptions::FULL);
//! `arkad traj topp` without `--rigid`): the reflected motor inertia `G²·Jm` enters `m(s)` (the
//! coefficient of `s̈`) and the `ṡ²` term, Coulomb friction the constant term `c(s)` on the side
//! of the motion. Viscous friction is linear in `ṡ`, which no constraint of TOPP-RA's LP (linear
//! in `s̈` and `ṡ²`) holds exactly: [`ViscousFriction::Omit`] leaves it out of the plan (the
//! library's default), [`ViscousFriction::BoundByVelocityLimit`] bounds it conservatively by
//! its value at the largest path velocity the velocity limits allow at each grid point (what
//! the CLI and the report use whenever every joint has a velocity limit); see [`constraints`].
//!
//! | symbol | meaning |
//! |---|---|
//! | `s`, `ṡ`, `s̈` | path position, velocity, acceleration |
//! | `x_i`, `u_i` | `ṡ²` at grid point i, `s̈` on `[s_i, s_{i+1}]` |
//! | `q′`, `q″` | `dq/ds`, `d²q/ds²` |
//! | `K_i` | the controllable set: the `x_i` from which `ṡ_end` can still be reached |
//!
//! The durations are `t_{i+1} − t_i = 2Δ_i/(ṡ_i + ṡ_{i+1})`. An exact solve puts the path
//! velocity on the boundary of the constraints; toppra 0.6.10 instead lowers each forward
//! step by `min(1e-8, 1e-4·x)`, i.e. to `max(x − 1e-8, 0.9999·x)`, against rounding (the
//! issue's "max(1e-8, 1e-4·ṡ²)" misreads toppra's code: it is the smaller of the two), which
//! [`StepMargin::Toppra`] reproduces for comparisons. The two differ by up to ~1e-3 in duration where ṡ nearly
//! vanishes under torque limits, either way: with collocated constraints the greedy step's
//! reach `x + 2Δ·u_max(x)` need not grow with `x`, so a slightly lower `x_i` can even be
//! faster later.
//!
//! Infeasible paths are a [`ToppStatus::Infeasible`] naming the grid point, not an error.
//!
//! ```
//! use arkad::trajectory::topp::{topp, JointPath, ToppConstraints, ToppSettings, ToppWorkspace};
//! let model = arkad::model::robots::builtin("planar2r").unwrap();
//! let mut data = model.data();
//! let path = JointPath::through_waypoints(&[vec![0.0, 0.0], vec![0.5, 0.3], vec![1.0, 0.2]], None).unwrap();
//! let constraints = ToppConstraints {
//!     velocity: Some(vec![1.0, 1.0]),
//!     acceleration: Some(vec![2.0, 2.0]),
//!     ..Default::default()
//! };
//! let settings = ToppSettings::default();
//! let mut ws = ToppWorkspace::new(&model, settings.intervals);
//! let p = topp(&model, &mut data, &path, &constraints, &settings, &mut ws).unwrap();
//! assert!(p.status.is_ok() && p.duration.unwrap() > 1.0);
//! ```

pub mod constraints;
pub mod grid;
pub mod lp2;
mod path_dynamics;
pub mod reachability;
pub mod sampling;

pub use constraints::{ToppConstraints, TorqueLimits, ViscousFriction};
pub use grid::JointPath;
pub use sampling::{sample, ToppSample};

use crate::error::{check_len, Error, Result};
use crate::model::{Data, Model};
use constraints::RowScratch;
use grid::PathGrid;
use lp2::HalfPlane;
use reachability::Passes;

/// How the forward pass rounds each step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StepMargin {
    /// The exact greedy step (the default).
    #[default]
    Exact,
    /// toppra 0.6.10's lowering `x_{i+1} ← max(x − 1e-8, 0.9999·x)`, for comparisons.
    Toppra,
}

/// Settings of [`topp`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToppSettings {
    /// Grid intervals N (N + 1 uniform points); default 100.
    pub intervals: usize,
    /// Path velocity at the start, `ṡ(s_0) ≥ 0`; default 0.
    pub sd_start: f64,
    /// Path velocity at the end; default 0.
    pub sd_end: f64,
    /// Forward-step rounding; default [`StepMargin::Exact`].
    pub margin: StepMargin,
}

impl Default for ToppSettings {
    fn default() -> Self {
        Self {
            intervals: 100,
            sd_start: 0.0,
            sd_end: 0.0,
            margin: StepMargin::Exact,
        }
    }
}

impl ToppSettings {
    /// Checks N ≥ 1 and finite non-negative boundary velocities.
    pub fn validate(&self) -> Result<()> {
        if self.intervals == 0 {
            return Err(Error::invalid("grid intervals", "0 (must be ≥ 1)"));
        }
        for (what, v) in [
            ("start path velocity", self.sd_start),
            ("end path velocity", self.sd_end),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::invalid(
                    what,
                    format!("{v} (must be finite and ≥ 0)"),
                ));
            }
        }
        Ok(())
    }
}

/// Why a path cannot be parameterised.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InfeasibleCause {
    /// No state at all satisfies the grid point's constraints (e.g. the torque cannot hold
    /// the robot there), or none from which the end can be reached.
    Uncontrollable,
    /// The start velocity is outside the first controllable set.
    StartVelocity,
    /// The end velocity is not admissible at the last grid point.
    EndVelocity,
    /// The path velocity is zero at two consecutive grid points (infinite duration).
    Stalls,
}

/// The outcome of [`topp`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ToppStatus {
    /// A parameterisation was found.
    Ok,
    /// None exists on this grid.
    Infeasible {
        /// The first grid point where it fails.
        index: usize,
        /// Its path position.
        s: f64,
        /// Why.
        cause: InfeasibleCause,
    },
}

impl ToppStatus {
    /// Whether a parameterisation was found.
    pub fn is_ok(&self) -> bool {
        matches!(self, ToppStatus::Ok)
    }
}

/// A path parameterisation on the grid: `ṡ(s_i)`, `s̈` per interval and the times.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameterisation {
    /// Whether it succeeded.
    pub status: ToppStatus,
    /// Grid positions `s_i` (N + 1).
    pub s: Vec<f64>,
    /// Path velocities `ṡ_i` (N + 1; empty when infeasible).
    pub sd: Vec<f64>,
    /// Path accelerations `u_i = (ṡ²_{i+1} − ṡ²_i)/(2Δ_i)` (N; empty when infeasible).
    pub sdd: Vec<f64>,
    /// Times `t_i` of the grid points (N + 1; empty when infeasible).
    pub t: Vec<f64>,
    /// Duration `t_N` (s); `None` when infeasible.
    pub duration: Option<f64>,
}

/// The buffers of [`topp`], sized by the model and the grid so that the solve allocates only
/// its result.
#[derive(Clone, Debug, Default)]
pub struct ToppWorkspace {
    grid: PathGrid,
    rows: Vec<Vec<HalfPlane>>,
    x_hi: Vec<f64>,
    k_lo: Vec<f64>,
    k_hi: Vec<f64>,
    x: Vec<f64>,
    scratch: RowScratch,
}

impl ToppWorkspace {
    /// Buffers for `model` on a grid of `intervals` intervals.
    pub fn new(model: &Model, intervals: usize) -> Self {
        let mut ws = Self::default();
        ws.resize(model.nq(), model.njoints(), intervals);
        ws
    }

    /// Resizes (allocating only when growing).
    fn resize(&mut self, nq: usize, joints: usize, intervals: usize) {
        let points = intervals + 1;
        self.grid.resize(nq, intervals);
        // Two rows per joint for accelerations and torques, and two for the window.
        self.rows
            .resize_with(points, || Vec::with_capacity(4 * nq + 2));
        for v in [&mut self.x_hi, &mut self.k_lo, &mut self.k_hi, &mut self.x] {
            v.resize(points, 0.0);
        }
        self.scratch.resize(nq, joints);
    }
}

/// The time-optimal parameterisation of `path` under `constraints` on a grid of
/// `settings.intervals` intervals (Pham & Pham 2018, Algorithm 1; module docs).
///
/// `path` has one value per joint of `model` (its `nq`); the torques come from the RNEA of
/// `model`. Bad input is an error; an infeasible path is `Ok` with
/// [`ToppStatus::Infeasible`].
pub fn topp(
    model: &Model,
    data: &mut Data,
    path: &JointPath,
    constraints: &ToppConstraints,
    settings: &ToppSettings,
    ws: &mut ToppWorkspace,
) -> Result<Parameterisation> {
    settings.validate()?;
    check_len("path", path.dofs(), model.nq())?;
    constraints.validate(model.nq())?;
    let n = settings.intervals;
    ws.resize(model.nq(), model.njoints(), n);
    ws.grid.fill(path);
    for i in 0..=n {
        ws.x_hi[i] = constraints::fill_rows(
            model,
            data,
            constraints,
            ws.grid.point(i),
            &mut ws.scratch,
            &mut ws.rows[i],
        )?;
    }
    let mut passes = Passes {
        rows: &mut ws.rows[..=n],
        x_hi: &ws.x_hi[..=n],
        s: &ws.grid.s[..=n],
        k_lo: &mut ws.k_lo[..=n],
        k_hi: &mut ws.k_hi[..=n],
        x: &mut ws.x[..=n],
    };
    let outcome = passes
        .backward(settings.sd_end * settings.sd_end)
        .and_then(|()| passes.forward(settings.sd_start * settings.sd_start, settings.margin));
    let s = ws.grid.s[..=n].to_vec();
    if let Err((index, cause)) = outcome {
        return Ok(Parameterisation {
            status: ToppStatus::Infeasible {
                index,
                s: s[index],
                cause,
            },
            s,
            sd: Vec::new(),
            sdd: Vec::new(),
            t: Vec::new(),
            duration: None,
        });
    }
    Ok(timing(s, &ws.x[..=n]))
}

/// `ṡ_i = √x_i`, `u_i` from (R1) and the times of the grid points.
fn timing(s: Vec<f64>, x: &[f64]) -> Parameterisation {
    let n = s.len() - 1;
    let sd: Vec<f64> = x.iter().map(|v| v.max(0.0).sqrt()).collect();
    let mut sdd = Vec::with_capacity(n);
    let mut t = Vec::with_capacity(n + 1);
    t.push(0.0);
    for i in 0..n {
        let delta = s[i + 1] - s[i];
        sdd.push((x[i + 1] - x[i]) / (2.0 * delta));
        t.push(t[i] + 2.0 * delta / (sd[i] + sd[i + 1]));
    }
    let duration = Some(t[n]);
    Parameterisation {
        status: ToppStatus::Ok,
        s,
        sd,
        sdd,
        t,
        duration,
    }
}
