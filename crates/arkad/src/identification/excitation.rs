//! Excitation trajectories: finite Fourier series optimised for the condition number of the
//! base regressor (Swevers, Ganseman, Tükel, De Schutter & Van Brussel 1997, *Optimal robot
//! excitation and identification*, IEEE Trans. Robotics and Automation 13(5)).
//!
//! Each joint follows, with `ω_f = 2π·f` (f the base frequency, by default 1/duration, so the
//! period is the trajectory's duration) and L harmonics,
//!
//! ```text
//! q_j(t)  = q_j0 + Σ_{l=1..L} [ a_jl/(ω_f·l)·sin(ω_f·l·t) − b_jl/(ω_f·l)·cos(ω_f·l·t) ]
//! q̇_j(t)  = Σ_l [ a_jl·cos(ω_f·l·t) + b_jl·sin(ω_f·l·t) ]
//! q̈_j(t)  = Σ_l ω_f·l·[ −a_jl·sin(ω_f·l·t) + b_jl·cos(ω_f·l·t) ]
//! ```
//!
//! periodic, so it ends where it starts. It starts (and ends) at rest when `q̇_j(0) = Σ_l a_jl = 0`
//! and `q̈_j(0) = ω_f·Σ_l l·b_jl = 0`: `a_j1` and `b_j1` are solved from these, the other
//! coefficients and the offsets are free.
//!
//! **Optimisation.** The cost is `log₁₀ cond(W_b)`, `W_b` the base regressor stacked at
//! [`ExcitationSettings::samples`] instants over one period (Swevers et al.'s criterion, on
//! the unscaled regressor), plus a quadratic penalty on torques above the effort limits. The
//! position, velocity and acceleration limits hold by construction: each joint's series is
//! scaled to the largest amplitude that keeps it within [`ExcitationSettings::margin`] of
//! its limits. The free coefficients are searched by a (1+1) evolution strategy with the
//! one-fifth success rule (Rechenberg 1973; Beyer & Schwefel 2002, §4.1), from the best of a few
//! random starts, all drawn from a generator seeded by [`ExcitationSettings::seed`]. Missing
//! limits take the documented defaults (`DEFAULT_*`).

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::base_params::BaseParameters;
use super::regressor::Regressor;
use crate::dynamics::{rnea, DynamicsOptions};
use crate::error::{Error, Result};
use crate::model::{JointKind, Model};

/// Velocity limit of a revolute joint without one (rad/s).
pub const DEFAULT_VELOCITY_LIMIT_REVOLUTE: f64 = 2.0;
/// Velocity limit of a prismatic joint without one (m/s).
pub const DEFAULT_VELOCITY_LIMIT_PRISMATIC: f64 = 0.5;
/// Acceleration limit of a revolute joint without one (rad/s²).
pub const DEFAULT_ACCELERATION_LIMIT_REVOLUTE: f64 = 5.0;
/// Acceleration limit of a prismatic joint without one (m/s²).
pub const DEFAULT_ACCELERATION_LIMIT_PRISMATIC: f64 = 2.0;
/// Half-range used for a joint without position limits, about 0 (rad or m).
pub const DEFAULT_POSITION_RANGE: f64 = std::f64::consts::PI;
/// Instants per period at which the limits are checked on the result.
pub const LIMIT_CHECK_SAMPLES: usize = 2000;

/// Settings of [`optimize_excitation`], with documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationSettings {
    /// Duration (s; default 10).
    pub duration: f64,
    /// Harmonics L per joint (default 5, at least 2).
    pub harmonics: usize,
    /// Base frequency (Hz); `None` (default): `1/duration`. The duration must be a whole number
    /// of periods.
    pub base_frequency: Option<f64>,
    /// Instants over one period at which the regressor is stacked (default 100).
    pub samples: usize,
    /// Cost evaluations of the search (default 600).
    pub iterations: usize,
    /// Seed of the search (default 0).
    pub seed: u64,
    /// Fraction of each limit the trajectory may use (default 0.95).
    pub margin: f64,
    /// Velocity limits replacing the model's (one per joint, or one for all).
    pub velocity_limits: Option<Vec<f64>>,
    /// Acceleration limits replacing the model's (one per joint, or one for all).
    pub acceleration_limits: Option<Vec<f64>>,
    /// The dynamics whose base regressor is conditioned and whose torques are limited
    /// (default [`DynamicsOptions::FULL`]).
    pub options: DynamicsOptions,
}

impl Default for ExcitationSettings {
    fn default() -> Self {
        Self {
            duration: 10.0,
            harmonics: 5,
            base_frequency: None,
            samples: 100,
            iterations: 600,
            seed: 0,
            margin: 0.95,
            velocity_limits: None,
            acceleration_limits: None,
            options: DynamicsOptions::FULL,
        }
    }
}

impl ExcitationSettings {
    /// Checks the values, and that the duration is a whole number of periods.
    pub fn validate(&self) -> Result<()> {
        if !(self.duration > 0.0 && self.duration.is_finite()) {
            return Err(Error::invalid(
                "duration",
                format!("{} s must be positive and finite", self.duration),
            ));
        }
        if self.harmonics < 2 {
            return Err(Error::invalid("harmonics", format!("{} is too few: starting and ending at rest takes two coefficients per joint, so at least 2 harmonics are needed", self.harmonics)));
        }
        if self.samples < 2 || self.iterations == 0 {
            return Err(Error::invalid(
                "excitation search",
                "needs at least 2 samples and 1 iteration",
            ));
        }
        if !(self.margin > 0.0 && self.margin <= 1.0) {
            return Err(Error::invalid(
                "margin",
                format!("{} must lie in (0, 1]", self.margin),
            ));
        }
        let f = self.frequency();
        if !(f > 0.0 && f.is_finite()) {
            return Err(Error::invalid(
                "base frequency",
                format!("{f} Hz must be positive and finite"),
            ));
        }
        let periods = self.duration * f;
        if (periods - periods.round()).abs() > 1e-9 * periods.max(1.0) || periods.round() < 1.0 {
            return Err(Error::invalid("base frequency", format!("{f} Hz over {} s is {periods} periods: the duration must be a whole number of periods for the trajectory to end at rest where it started", self.duration)));
        }
        options_check(&self.velocity_limits, "velocity limits")?;
        options_check(&self.acceleration_limits, "acceleration limits")?;
        self.options.validate()
    }

    /// The base frequency (Hz).
    pub fn frequency(&self) -> f64 {
        self.base_frequency.unwrap_or(1.0 / self.duration)
    }
}

fn options_check(v: &Option<Vec<f64>>, what: &str) -> Result<()> {
    if let Some(v) = v {
        if v.is_empty() || v.iter().any(|x| !(*x > 0.0 && x.is_finite())) {
            return Err(Error::invalid(what, "each must be positive and finite"));
        }
    }
    Ok(())
}

/// A finite Fourier series per joint (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct FourierTrajectory {
    /// `ω_f` (rad/s).
    pub omega: f64,
    /// Offsets `q_j0`.
    pub q0: DVector<f64>,
    /// Sine coefficients `a_jl` (nq × L) of q̇.
    pub a: DMatrix<f64>,
    /// Cosine coefficients `b_jl` (nq × L) of q̇.
    pub b: DMatrix<f64>,
}

impl FourierTrajectory {
    /// Number of joints.
    pub fn nq(&self) -> usize {
        self.q0.len()
    }

    /// The period `2π/ω_f` (s).
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.omega
    }

    /// `q`, `q̇`, `q̈` at time t into the slices (nq each).
    pub fn evaluate(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        for j in 0..self.nq() {
            let (mut p, mut v, mut acc) = (self.q0[j], 0.0, 0.0);
            for l in 0..self.a.ncols() {
                let wl = self.omega * (l + 1) as f64;
                let (s, c) = (wl * t).sin_cos();
                let (a, b) = (self.a[(j, l)], self.b[(j, l)]);
                p += (a * s - b * c) / wl;
                v += a * c + b * s;
                acc += wl * (-a * s + b * c);
            }
            q[j] = p;
            qd[j] = v;
            qdd[j] = acc;
        }
    }
}

/// The result of [`optimize_excitation`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExcitationResult {
    /// The optimised trajectory.
    pub trajectory: FourierTrajectory,
    /// `cond(W_b)` on the evaluation grid.
    pub condition: f64,
    /// Cost evaluations made.
    pub evaluations: usize,
    /// Per joint, the largest |q̇|, |q̈| and |τ| over one period ([`LIMIT_CHECK_SAMPLES`]).
    pub peak_qd: DVector<f64>,
    /// Largest |q̈| per joint.
    pub peak_qdd: DVector<f64>,
    /// Largest |τ| per joint.
    pub peak_tau: DVector<f64>,
    /// Whether every position, velocity, acceleration and torque limit holds on the check grid.
    pub limits_ok: bool,
    /// The limits used: `[lower, upper, velocity, acceleration, effort]` per joint (effort ∞
    /// when the model has none).
    pub limits: Vec<[f64; 5]>,
}

/// Per-joint limits `[lower, upper, velocity, acceleration, effort]`.
fn joint_limits(model: &Model, settings: &ExcitationSettings) -> Result<Vec<[f64; 5]>> {
    let n = model.nq();
    let pick = |v: &Option<Vec<f64>>, k: usize, what: &str| -> Result<Option<f64>> {
        match v {
            None => Ok(None),
            Some(v) if v.len() == 1 => Ok(Some(v[0])),
            Some(v) if v.len() == n => Ok(Some(v[k])),
            Some(v) => Err(Error::Dimension {
                what: what.into(),
                expected: n,
                got: v.len(),
            }),
        }
    };
    (0..n)
        .map(|k| {
            let j = model.dof_joint(k);
            let l = &j.limits;
            let revolute = j.kind == JointKind::Revolute;
            let (lo, hi) = if l.is_bounded() && l.lower < l.upper {
                (l.lower, l.upper)
            } else {
                (-DEFAULT_POSITION_RANGE, DEFAULT_POSITION_RANGE)
            };
            let v = pick(&settings.velocity_limits, k, "velocity limits")?
                .or(l.velocity.filter(|v| *v > 0.0))
                .unwrap_or(if revolute {
                    DEFAULT_VELOCITY_LIMIT_REVOLUTE
                } else {
                    DEFAULT_VELOCITY_LIMIT_PRISMATIC
                });
            let a = pick(&settings.acceleration_limits, k, "acceleration limits")?
                .or(l.acceleration.filter(|a| *a > 0.0))
                .unwrap_or(if revolute {
                    DEFAULT_ACCELERATION_LIMIT_REVOLUTE
                } else {
                    DEFAULT_ACCELERATION_LIMIT_PRISMATIC
                });
            Ok([
                lo,
                hi,
                v,
                a,
                l.effort.filter(|e| *e > 0.0).unwrap_or(f64::INFINITY),
            ])
        })
        .collect()
}

/// The search problem: free coefficients → trajectory → cost.
struct Problem<'a> {
    model: &'a Model,
    base: &'a BaseParameters,
    limits: Vec<[f64; 5]>,
    omega: f64,
    harmonics: usize,
    margin: f64,
    samples: usize,
    regressor: Regressor,
    data: crate::Data,
    options: DynamicsOptions,
}

impl Problem<'_> {
    fn dimension(&self) -> usize {
        self.model.nq() * (2 * self.harmonics - 1)
    }

    /// The trajectory of free coefficients `z` (per joint: offset parameter, a_2..a_L, b_2..b_L),
    /// each joint scaled to its limits.
    fn trajectory(&self, z: &[f64]) -> FourierTrajectory {
        let (n, l) = (self.model.nq(), self.harmonics);
        let per = 2 * l - 1;
        let mut traj = FourierTrajectory {
            omega: self.omega,
            q0: DVector::zeros(n),
            a: DMatrix::zeros(n, l),
            b: DMatrix::zeros(n, l),
        };
        for j in 0..n {
            let zj = &z[j * per..(j + 1) * per];
            let [lo, hi, ..] = self.limits[j];
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            traj.q0[j] = mid + 0.6 * half * zj[0].tanh();
            for k in 1..l {
                traj.a[(j, k)] = zj[k];
                traj.b[(j, k)] = zj[l - 1 + k];
            }
            traj.a[(j, 0)] = -(1..l).map(|k| traj.a[(j, k)]).sum::<f64>();
            traj.b[(j, 0)] = -(1..l).map(|k| (k + 1) as f64 * traj.b[(j, k)]).sum::<f64>();
        }
        self.scale_to_limits(&mut traj);
        traj
    }

    /// Scales each joint's coefficients to the largest amplitude within the margin of its
    /// position, velocity and acceleration limits (checked on a grid of the period).
    fn scale_to_limits(&self, traj: &mut FourierTrajectory) {
        let n = self.model.nq();
        let grid = 4 * self.samples.max(64);
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut peaks = vec![[f64::NEG_INFINITY, f64::INFINITY, 0.0, 0.0]; n];
        let period = traj.period();
        for k in 0..grid {
            traj.evaluate(period * k as f64 / grid as f64, &mut q, &mut qd, &mut qdd);
            for j in 0..n {
                let dq = q[j] - traj.q0[j];
                let pk = &mut peaks[j];
                pk[0] = pk[0].max(dq);
                pk[1] = pk[1].min(dq);
                pk[2] = pk[2].max(qd[j].abs());
                pk[3] = pk[3].max(qdd[j].abs());
            }
        }
        for j in 0..n {
            let [lo, hi, vmax, amax, _] = self.limits[j];
            let [up, down, v, a] = peaks[j];
            let mut s = f64::INFINITY;
            if up > 0.0 {
                s = s.min((hi - traj.q0[j]) / up);
            }
            if down < 0.0 {
                s = s.min((traj.q0[j] - lo) / -down);
            }
            if v > 0.0 {
                s = s.min(vmax / v);
            }
            if a > 0.0 {
                s = s.min(amax / a);
            }
            let s = if s.is_finite() {
                self.margin * s.max(0.0)
            } else {
                0.0
            };
            for l in 0..self.harmonics {
                traj.a[(j, l)] *= s;
                traj.b[(j, l)] *= s;
            }
        }
    }

    /// `(log₁₀ cond(W_b) + torque penalty, cond)`.
    fn cost(&mut self, traj: &FourierTrajectory) -> Result<(f64, f64)> {
        let n = self.model.nq();
        let r = self.base.count();
        let mut gram = DMatrix::<f64>::zeros(r, r);
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut penalty = 0.0;
        let period = traj.period();
        let cols = self.base.columns();
        for k in 0..self.samples {
            traj.evaluate(
                period * k as f64 / self.samples as f64,
                &mut q,
                &mut qd,
                &mut qdd,
            );
            let y = self.regressor.compute(self.model, &q, &qd, &qdd)?;
            for (a, &ca) in cols.iter().enumerate() {
                for (b, &cb) in cols.iter().enumerate().skip(a) {
                    let dot: f64 = (0..n).map(|i| y[(i, ca)] * y[(i, cb)]).sum();
                    gram[(a, b)] += dot;
                }
            }
            let tau = rnea(self.model, &mut self.data, &q, &qd, &qdd, &self.options)?;
            for j in 0..n {
                let over = tau[j].abs() / self.limits[j][4] - 1.0;
                if over > 0.0 {
                    penalty += over * over;
                }
            }
        }
        let gram = DMatrix::from_fn(
            r,
            r,
            |i, j| if i <= j { gram[(i, j)] } else { gram[(j, i)] },
        );
        let eig = gram.symmetric_eigenvalues();
        let (emax, emin) = (eig.max(), eig.min());
        let cond = if emin > 0.0 {
            (emax / emin).sqrt()
        } else {
            f64::INFINITY
        };
        let c = if cond.is_finite() { cond.log10() } else { 20.0 };
        Ok((c + 10.0 * penalty / self.samples as f64, cond))
    }
}

/// Optimises an excitation trajectory for `model`'s base parameters `base` (computed for
/// `settings.options`). `progress(done, total)` is called after each cost evaluation.
///
/// Deterministic for a given seed. The result's condition number is measured on the same grid
/// the search used; the limits are checked on a finer one.
pub fn optimize_excitation(
    model: &Model,
    base: &BaseParameters,
    settings: &ExcitationSettings,
    mut progress: impl FnMut(usize, usize),
) -> Result<ExcitationResult> {
    settings.validate()?;
    let limits = joint_limits(model, settings)?;
    let mut problem = Problem {
        model,
        base,
        limits: limits.clone(),
        omega: std::f64::consts::TAU * settings.frequency(),
        harmonics: settings.harmonics,
        margin: settings.margin,
        samples: settings.samples,
        regressor: Regressor::new(model, settings.options)?,
        data: model.data(),
        options: settings.options,
    };
    if problem.regressor.n_params() != base.n_standard() {
        return Err(Error::invalid(
            "base parameters",
            "computed for another parameter set than the excitation's dynamics options",
        ));
    }
    let d = problem.dimension();
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let total = settings.iterations;
    let starts = (total / 10).clamp(1, 20);
    let mut best_z = vec![0.0; d];
    let mut best = f64::INFINITY;
    let mut evals = 0;
    for _ in 0..starts {
        let z: Vec<f64> = (0..d)
            .map(|_| rng.sample::<f64, _>(StandardNormal))
            .collect();
        let (c, _) = problem.cost(&problem.trajectory(&z))?;
        evals += 1;
        progress(evals, total);
        if c < best {
            best = c;
            best_z = z;
        }
    }
    let mut sigma = 0.3;
    while evals < total {
        let z: Vec<f64> = best_z
            .iter()
            .map(|v| v + sigma * rng.sample::<f64, _>(StandardNormal))
            .collect();
        let (c, _) = problem.cost(&problem.trajectory(&z))?;
        evals += 1;
        progress(evals, total);
        if c <= best {
            best = c;
            best_z = z;
            sigma = (sigma * (1.0f64 / 3.0).exp()).min(2.0);
        } else {
            sigma = (sigma * (-1.0f64 / 12.0).exp()).max(1e-4);
        }
    }
    let trajectory = problem.trajectory(&best_z);
    let (_, condition) = problem.cost(&trajectory)?;
    // Check the limits on a fine grid.
    let n = model.nq();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut peak_qd, mut peak_qdd, mut peak_tau) =
        (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
    let mut limits_ok = true;
    let mut data = model.data();
    for k in 0..=LIMIT_CHECK_SAMPLES {
        trajectory.evaluate(
            trajectory.period() * k as f64 / LIMIT_CHECK_SAMPLES as f64,
            &mut q,
            &mut qd,
            &mut qdd,
        );
        let tau = rnea(model, &mut data, &q, &qd, &qdd, &settings.options)?;
        for j in 0..n {
            let [lo, hi, vmax, amax, emax] = limits[j];
            peak_qd[j] = f64::max(peak_qd[j], qd[j].abs());
            peak_qdd[j] = f64::max(peak_qdd[j], qdd[j].abs());
            peak_tau[j] = f64::max(peak_tau[j], tau[j].abs());
            let eps = 1e-9;
            if q[j] < lo - eps
                || q[j] > hi + eps
                || qd[j].abs() > vmax * (1.0 + eps)
                || qdd[j].abs() > amax * (1.0 + eps)
                || tau[j].abs() > emax
            {
                limits_ok = false;
            }
        }
    }
    Ok(ExcitationResult {
        trajectory,
        condition,
        evaluations: evals + 1,
        peak_qd,
        peak_qdd,
        peak_tau,
        limits_ok,
        limits,
    })
}
