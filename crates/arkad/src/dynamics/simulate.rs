//! Simulation of a robot under a torque law.
//!
//! The plant is `q̈ = ABA(q, q̇, τ)` ([`aba`]) with the drive terms of
//! [`SimulationSettings::options`]; the torque law is evaluated inside the right-hand side, so
//! every integrator stage sees `τ(t, q, q̇)` (a continuous-time controller). Laws:
//!
//! | law | τ | source |
//! |---|---|---|
//! | [`TorqueLaw::Zero`] | 0 (free fall) | |
//! | [`TorqueLaw::Constant`] | a fixed τ | |
//! | [`TorqueLaw::Pd`] | `K_p·(q_d − q) − K_d·q̇` (`+ g(q)` with gravity compensation) | Siciliano et al. 2009, §8.5.2, eq. 8.51 |
//! | [`TorqueLaw::ComputedTorque`] | `M·(q̈_r + K_d·ė + K_p·e) + h + τ_f`, `e = q_r − q`, = RNEA(q, q̇, q̈_r + K_d·ė + K_p·e) | Siciliano §8.5.3, eq. 8.57 |
//!
//! Output is sampled every [`SimulationSettings::dt`]: the fixed-step integrators take exactly
//! that step, the adaptive one takes its own steps and is resampled by dense output. With
//! friction off and τ = 0 the total energy is conserved, which measures the integrators
//! (1000 steps per second, 10 s of free fall from `q = (0.3, −0.5, 0.8, −1.2, 0.4, 0.9)` rad
//! on `puma560 --rigid`; `E(10 s) − E(0)`,
//! printed by `cargo test -p arkad --test it dynamics_simulation::energy_drift -- --nocapture`):
//!
//! | integrator | steps | energy drift after 10 s |
//! |---|---:|---:|
//! | explicit Euler | 10 000 | +5.97 J |
//! | semi-implicit Euler | 10 000 | −0.44 J |
//! | RK4 | 10 000 | −5.3·10⁻⁹ J |
//! | Dormand-Prince 5(4), rtol 1e-8 | 1 305 | −1.6·10⁻⁷ J |
//!
//! Joint limits ([`LimitPolicy`]): stop the simulation, report the excursions, or clamp (an
//! inelastic stop: position held at the limit, velocity into the limit zeroed).

use std::ops::ControlFlow;

use nalgebra::DVector;

use super::aba::aba;
use super::energy::{energy, Energy};
use super::integrate::{AdaptiveSettings, AdaptiveStep, Integrator, SecondOrderSystem, Workspace};
use super::rnea::{gravity, rnea};
use super::{check_vector, DynamicsOptions};
use crate::error::{check_finite, check_len, Error, Result};
use crate::io::Table;
use crate::model::{Data, Model};

/// A joint trajectory sampled in time, interpolated linearly between samples and held at its
/// ends: the reference of [`TorqueLaw::ComputedTorque`].
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    nq: usize,
    times: Vec<f64>,
    /// Row r holds `q, q̇, q̈` (3·nq values) of sample r.
    rows: Vec<f64>,
}

impl JointTrajectory {
    /// From sample times (strictly increasing) and, per sample, `q`, `q̇`, `q̈` (nq each).
    pub fn new(
        times: Vec<f64>,
        q: &[DVector<f64>],
        qd: &[DVector<f64>],
        qdd: &[DVector<f64>],
    ) -> Result<Self> {
        let nq = q.first().map_or(0, |v| v.len());
        for (what, list) in [("q", q), ("qd", qd), ("qdd", qdd)] {
            check_len(
                &format!("trajectory {what} samples"),
                list.len(),
                times.len(),
            )?;
            for v in list {
                check_len(&format!("trajectory {what}"), v.len(), nq)?;
                check_finite(&format!("trajectory {what}"), v.as_slice())?;
            }
        }
        let rows = (0..times.len())
            .flat_map(|r| {
                q[r].iter()
                    .chain(qd[r].iter())
                    .chain(qdd[r].iter())
                    .copied()
            })
            .collect();
        let t = Self { nq, times, rows };
        t.check_times()
            .map_err(|m| Error::invalid("trajectory times", m))?;
        Ok(t)
    }

    /// Reads a CSV with the header `t,q1,…,qn,qd1,…,qdn,qdd1,…,qddn`; columns are found by
    /// name, others (such as `qddd1`) are ignored; the syntax and the errors
    /// (`file:line:column`) are [`crate::io::csv`]'s. `source_name` names the text in errors.
    pub fn from_csv_str(text: &str, nq: usize, source_name: &str) -> Result<Self> {
        Self::from_table(&Table::from_text(text, source_name)?, nq)
    }

    /// The trajectory in a table read by [`crate::io::csv`] ([`Self::from_csv_str`]).
    pub fn from_table(table: &Table, nq: usize) -> Result<Self> {
        let mut columns = vec![table.column("t")?];
        for prefix in ["q", "qd", "qdd"] {
            for k in 1..=nq {
                columns.push(table.column(&format!("{prefix}{k}"))?);
            }
        }
        let (mut times, mut rows) = (Vec::new(), Vec::new());
        for r in 0..table.len() {
            times.push(table.value(r, columns[0])?);
            for &col in &columns[1..] {
                rows.push(table.value(r, col)?);
            }
        }
        if times.is_empty() {
            return Err(table.header_error("no samples after the header"));
        }
        let t = Self { nq, times, rows };
        t.check_times().map_err(|m| table.header_error(m))?;
        Ok(t)
    }

    fn check_times(&self) -> std::result::Result<(), String> {
        if self.times.is_empty() {
            return Err("a trajectory needs at least one sample".into());
        }
        match self.times.windows(2).position(|w| !(w[1] > w[0])) {
            Some(r) => Err(format!(
                "times must increase strictly: sample {} at {} after {}",
                r + 1,
                self.times[r + 1],
                self.times[r]
            )),
            None => Ok(()),
        }
    }

    /// Number of configuration variables.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Sample times (s).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// `q`, `q̇`, `q̈` at time t into the three slices (nq each): linear interpolation between
    /// samples, the first or last sample outside their span.
    pub fn sample(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let n = self.nq;
        let r = self.times.partition_point(|&s| s <= t);
        let (r0, r1, w) = if r == 0 {
            (0, 0, 0.0)
        } else if r == self.times.len() {
            (r - 1, r - 1, 0.0)
        } else {
            (
                r - 1,
                r,
                (t - self.times[r - 1]) / (self.times[r] - self.times[r - 1]),
            )
        };
        let (a, b) = (
            &self.rows[3 * n * r0..3 * n * (r0 + 1)],
            &self.rows[3 * n * r1..3 * n * (r1 + 1)],
        );
        for (k, out) in [q, qd, qdd].into_iter().enumerate() {
            for i in 0..n {
                let j = k * n + i;
                out[i] = a[j] + w * (b[j] - a[j]);
            }
        }
    }
}

/// How the torque is chosen at each instant.
#[derive(Debug, Clone, PartialEq)]
pub enum TorqueLaw {
    /// τ = 0: free motion under gravity.
    Zero,
    /// A constant τ.
    Constant(DVector<f64>),
    /// PD control to a set point: `τ = K_p·(q_d − q) − K_d·q̇ (+ g(q))`.
    Pd {
        /// The set point `q_d`.
        target: DVector<f64>,
        /// Diagonal position gains.
        kp: DVector<f64>,
        /// Diagonal velocity gains.
        kd: DVector<f64>,
        /// Add `g(q)` (Siciliano's PD with gravity compensation, which has no steady-state error).
        gravity_compensation: bool,
    },
    /// Computed-torque (inverse dynamics) control along a reference trajectory.
    ComputedTorque {
        /// The reference `q_r(t)`, `q̇_r(t)`, `q̈_r(t)`.
        reference: JointTrajectory,
        /// Diagonal position gains.
        kp: DVector<f64>,
        /// Diagonal velocity gains.
        kd: DVector<f64>,
    },
}

impl TorqueLaw {
    /// Checks the sizes and values against the model.
    pub fn validate(&self, model: &Model) -> Result<()> {
        let v = |what: &str, x: &DVector<f64>| check_vector(model, what, x.as_slice());
        match self {
            TorqueLaw::Zero => Ok(()),
            TorqueLaw::Constant(tau) => v("tau", tau),
            TorqueLaw::Pd { target, kp, kd, .. } => {
                v("target", target)?;
                v("kp", kp)?;
                v("kd", kd)
            }
            TorqueLaw::ComputedTorque { reference, kp, kd } => {
                check_len("reference trajectory joints", reference.nq(), model.nq())?;
                v("kp", kp)?;
                v("kd", kd)
            }
        }
    }
}

/// What to do when a joint leaves its position limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LimitPolicy {
    /// End the simulation at the first state outside the limits (status [`SimulationStatus::JointLimit`]).
    Stop,
    /// Go on, and list each excursion in [`SimulationReport::limit_events`].
    #[default]
    Report,
    /// Hold the joint at the limit and zero its velocity into it (an inelastic stop), and list it.
    Clamp,
}

/// Settings of [`simulate`], with documented defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationSettings {
    /// Simulated time (s; default 2).
    pub duration: f64,
    /// Output interval, and the step of the fixed-step integrators (s; default 1e-3).
    pub dt: f64,
    /// Integration method (default [`Integrator::Rk4`]).
    pub integrator: Integrator,
    /// Error control of [`Integrator::DormandPrince45`].
    pub adaptive: AdaptiveSettings,
    /// Which drive terms the plant has (default [`DynamicsOptions::FULL`]).
    pub options: DynamicsOptions,
    /// Joint limits (default [`LimitPolicy::Report`]).
    pub limits: LimitPolicy,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            duration: 2.0,
            dt: 1e-3,
            integrator: Integrator::Rk4,
            adaptive: AdaptiveSettings::default(),
            options: DynamicsOptions::FULL,
            limits: LimitPolicy::Report,
        }
    }
}

impl SimulationSettings {
    /// The number of output intervals, `round(duration / dt)`.
    pub fn intervals(&self) -> usize {
        (self.duration / self.dt).round() as usize
    }

    /// Checks `duration ≥ 0`, `dt > 0` (both finite) and the nested settings.
    pub fn validate(&self) -> Result<()> {
        if !(self.duration >= 0.0 && self.duration.is_finite()) {
            return Err(Error::invalid(
                "duration",
                format!("{} must be finite and non-negative", self.duration),
            ));
        }
        if !(self.dt > 0.0 && self.dt.is_finite()) {
            return Err(Error::invalid(
                "dt",
                format!("{} must be positive and finite", self.dt),
            ));
        }
        if self.duration / self.dt > 1e9 {
            return Err(Error::invalid(
                "dt",
                format!(
                    "{} s over {} s is more than 10⁹ samples",
                    self.dt, self.duration
                ),
            ));
        }
        self.adaptive.validate()?;
        self.options.validate()
    }
}

/// One output sample, handed to the observer of [`simulate`].
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Time (s).
    pub t: f64,
    /// Joint positions.
    pub q: &'a [f64],
    /// Joint velocities.
    pub qd: &'a [f64],
    /// Joint accelerations at this state.
    pub qdd: &'a [f64],
    /// The torque the law applies at this state.
    pub tau: &'a [f64],
    /// Kinetic and potential energy.
    pub energy: Energy,
}

/// How a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SimulationStatus {
    /// The whole duration was simulated.
    Completed,
    /// A joint left its limits under [`LimitPolicy::Stop`].
    JointLimit {
        /// The configuration index.
        index: usize,
        /// When (s).
        time: f64,
    },
    /// The adaptive integrator could not meet its tolerance with its smallest step.
    StepSizeUnderflow {
        /// When (s).
        time: f64,
    },
    /// The state stopped being finite.
    Diverged {
        /// When (s).
        time: f64,
    },
    /// The observer asked to stop.
    Interrupted {
        /// When (s).
        time: f64,
    },
}

/// A joint leaving its limits.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct LimitEvent {
    /// The configuration index.
    pub index: usize,
    /// When (s).
    pub time: f64,
    /// The joint value at that time.
    pub value: f64,
}

/// The result of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SimulationReport {
    /// How it ended.
    pub status: SimulationStatus,
    /// Output samples produced.
    pub samples: usize,
    /// Integrator steps taken.
    pub steps: usize,
    /// Each time a joint left its limits (with [`LimitPolicy::Report`] and [`LimitPolicy::Clamp`]).
    pub limit_events: Vec<LimitEvent>,
}

/// The controlled robot as a second-order system.
struct Plant<'a> {
    model: &'a Model,
    data: &'a mut Data,
    law: &'a TorqueLaw,
    options: DynamicsOptions,
    tau: Vec<f64>,
    scratch: [Vec<f64>; 4],
}

impl Plant<'_> {
    /// The law's torque at (t, q, q̇) into `self.tau`.
    fn torque(&mut self, t: f64, q: &[f64], qd: &[f64]) -> Result<()> {
        match self.law {
            TorqueLaw::Zero => self.tau.fill(0.0),
            TorqueLaw::Constant(c) => self.tau.copy_from_slice(c.as_slice()),
            TorqueLaw::Pd {
                target,
                kp,
                kd,
                gravity_compensation,
            } => {
                for i in 0..q.len() {
                    self.tau[i] = kp[i] * (target[i] - q[i]) - kd[i] * qd[i];
                }
                if *gravity_compensation {
                    match gravity(self.model, self.data, q) {
                        Ok(g) => self.tau.iter_mut().zip(g.iter()).for_each(|(t, g)| *t += g),
                        // Overflow (see `acceleration`): the run diverges.
                        Err(Error::InvalidArgument { .. }) => self.tau.fill(f64::NAN),
                        Err(e) => return Err(e),
                    }
                }
            }
            TorqueLaw::ComputedTorque { reference, kp, kd } => {
                let [qr, qdr, qddr, cmd] = &mut self.scratch;
                reference.sample(t, qr, qdr, qddr);
                for i in 0..q.len() {
                    cmd[i] = qddr[i] + kd[i] * (qdr[i] - qd[i]) + kp[i] * (qr[i] - q[i]);
                }
                match rnea(self.model, self.data, q, qd, cmd, &self.options) {
                    Ok(tau) => self.tau.copy_from_slice(tau.as_slice()),
                    // A command that overflows (see `acceleration`): the run diverges.
                    Err(Error::InvalidArgument { .. }) => self.tau.fill(f64::NAN),
                    Err(e) => return Err(e),
                }
            }
        }
        Ok(())
    }
}

impl SecondOrderSystem for Plant<'_> {
    fn acceleration(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) -> Result<()> {
        // A state that blew up inside a step propagates as NaN, and the run ends as diverged.
        if q.iter().chain(qd).any(|v| !v.is_finite()) {
            qdd.fill(f64::NAN);
            return Ok(());
        }
        self.torque(t, q, qd)?;
        if self.tau.iter().any(|v| !v.is_finite()) {
            qdd.fill(f64::NAN);
            return Ok(());
        }
        match aba(self.model, self.data, q, qd, &self.tau, &self.options) {
            Ok(a) => qdd.copy_from_slice(a.as_slice()),
            // Every argument was checked when the run began and q, q̇, τ are finite here: an
            // invalid argument now is q̈ overflowing, a run that diverged.
            Err(Error::InvalidArgument { .. }) => qdd.fill(f64::NAN),
            Err(e) => return Err(e),
        }
        Ok(())
    }
}

/// Simulates `model` from (q0, q̇0) under `law`, calling `observer` with each output sample
/// (t = 0, dt, 2·dt, …, duration); the observer may stop the run with `ControlFlow::Break`.
///
/// Bad arguments are an `Err`; how the run ended (completed, a joint limit, divergence) is the
/// report's status. Buffers are allocated once, at the start.
///
/// ```
/// use arkad::dynamics::{simulate, SimulationSettings, TorqueLaw};
/// let model = arkad::model::robots::builtin("planar2r").unwrap();
/// let mut data = model.data();
/// let settings = SimulationSettings { duration: 0.5, ..SimulationSettings::default() };
/// let mut last_t = 0.0;
/// let report = simulate(&model, &mut data, &[0.1, 0.0], &[0.0, 0.0], &TorqueLaw::Zero, &settings, |s| {
///     last_t = s.t;
///     std::ops::ControlFlow::Continue(())
/// })
/// .unwrap();
/// assert_eq!(report.samples, 501);
/// assert!((last_t - 0.5).abs() < 1e-12);
/// ```
pub fn simulate(
    model: &Model,
    data: &mut Data,
    q0: &[f64],
    qd0: &[f64],
    law: &TorqueLaw,
    settings: &SimulationSettings,
    mut observer: impl FnMut(&Sample) -> ControlFlow<()>,
) -> Result<SimulationReport> {
    model.check_q("q0", q0)?;
    check_vector(model, "qd0", qd0)?;
    settings.validate()?;
    law.validate(model)?;
    let n = model.nq();
    let mut plant = Plant {
        model,
        data,
        law,
        options: settings.options,
        tau: vec![0.0; n],
        scratch: std::array::from_fn(|_| vec![0.0; n]),
    };
    let mut ws = Workspace::new(n);
    let mut x: Vec<f64> = q0.iter().chain(qd0).copied().collect();
    let mut out = x.clone();
    let mut qdd = vec![0.0; n];
    let mut report = SimulationReport {
        status: SimulationStatus::Completed,
        samples: 0,
        steps: 0,
        limit_events: Vec::new(),
    };
    let mut outside = vec![false; n];
    let intervals = settings.intervals();
    let dt = settings.dt;
    // Logs the state in `state` at time t; `None` to go on, `Some(status)` to end.
    let mut log = |plant: &mut Plant,
                   state: &mut [f64],
                   t: f64,
                   report: &mut SimulationReport|
     -> Result<Option<SimulationStatus>> {
        if state.iter().any(|v| !v.is_finite()) {
            return Ok(Some(SimulationStatus::Diverged { time: t }));
        }
        if let Some(status) = apply_limits(model, settings.limits, state, t, &mut outside, report) {
            return Ok(Some(status));
        }
        let (q, qd) = state.split_at(n);
        plant.acceleration(t, q, qd, &mut qdd)?;
        let e = energy(model, plant.data, q, qd, &settings.options)?;
        report.samples += 1;
        let sample = Sample {
            t,
            q,
            qd,
            qdd: &qdd,
            tau: &plant.tau,
            energy: e,
        };
        Ok(observer(&sample)
            .is_break()
            .then_some(SimulationStatus::Interrupted { time: t }))
    };
    if let Some(status) = log(&mut plant, &mut x, 0.0, &mut report)? {
        report.status = status;
        return Ok(report);
    }
    if settings.integrator != Integrator::DormandPrince45 {
        for k in 1..=intervals {
            ws.fixed_step(
                settings.integrator,
                &mut plant,
                (k - 1) as f64 * dt,
                &mut x,
                dt,
            )?;
            report.steps += 1;
            if let Some(status) = log(&mut plant, &mut x, k as f64 * dt, &mut report)? {
                report.status = status;
                return Ok(report);
            }
        }
        return Ok(report);
    }
    let (mut t, mut h, mut next) = (0.0, dt, 1);
    let end = intervals as f64 * dt;
    while next <= intervals {
        let step = ws.adaptive_step(
            &mut plant,
            t,
            &mut x,
            h.min(end - t).max(settings.adaptive.min_step),
            &settings.adaptive,
        )?;
        let AdaptiveStep::Accepted { h: taken, h_next } = step else {
            report.status = SimulationStatus::StepSizeUnderflow { time: t };
            return Ok(report);
        };
        report.steps += 1;
        let t_new = if end - (t + taken) < 1e-9 * dt {
            end
        } else {
            t + taken
        };
        while next <= intervals && next as f64 * dt <= t_new + 1e-9 * dt {
            let tk = next as f64 * dt;
            ws.dense_output(((tk - t) / taken).clamp(0.0, 1.0), &mut out);
            if let Some(status) = log(&mut plant, &mut out, tk, &mut report)? {
                report.status = status;
                return Ok(report);
            }
            next += 1;
        }
        if x.iter().any(|v| !v.is_finite()) {
            report.status = SimulationStatus::Diverged { time: t_new };
            return Ok(report);
        }
        if settings.limits == LimitPolicy::Clamp && clamp(model, &mut x) {
            ws.reset();
        }
        (t, h) = (t_new, h_next);
    }
    Ok(report)
}

/// Applies the limit policy to a state about to be logged; `Some` ends the run.
fn apply_limits(
    model: &Model,
    policy: LimitPolicy,
    x: &mut [f64],
    t: f64,
    outside: &mut [bool],
    report: &mut SimulationReport,
) -> Option<SimulationStatus> {
    let n = model.nq();
    for k in 0..n {
        let inside = model.dof_joint(k).limits.contains(x[k]);
        if !inside && !outside[k] {
            if policy == LimitPolicy::Stop {
                return Some(SimulationStatus::JointLimit { index: k, time: t });
            }
            report.limit_events.push(LimitEvent {
                index: k,
                time: t,
                value: x[k],
            });
        }
        outside[k] = !inside;
    }
    if policy == LimitPolicy::Clamp {
        clamp(model, x);
    }
    None
}

/// Holds every joint within its limits, zeroing velocities into a limit; whether any changed.
fn clamp(model: &Model, x: &mut [f64]) -> bool {
    let n = model.nq();
    let mut changed = false;
    for k in 0..n {
        let l = &model.dof_joint(k).limits;
        if x[k] < l.lower || x[k] > l.upper {
            x[k] = x[k].clamp(l.lower, l.upper);
            changed = true;
        }
        if (x[k] <= l.lower && x[n + k] < 0.0) || (x[k] >= l.upper && x[n + k] > 0.0) {
            x[n + k] = 0.0;
            changed = true;
        }
    }
    changed
}
