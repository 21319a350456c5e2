//! Time integration of a second-order system `q̈ = f(t, q, q̇)`.
//!
//! The state is `x = [q; q̇]` (2n values) with `ẋ = [q̇; f(t, q, q̇)]`. Hairer, Nørsett & Wanner,
//! *Solving Ordinary Differential Equations I* (2nd ed., 1993):
//!
//! | integrator | step | order | source |
//! |---|---|---|---|
//! | [`Integrator::Euler`] | `x ← x + h·ẋ(t, x)` | 1 | §I.7 |
//! | [`Integrator::SemiImplicitEuler`] | `q̇ ← q̇ + h·f(t, q, q̇)`, then `q ← q + h·q̇` (velocity first; symplectic for conservative systems) | 1 | §II.16 (symplectic Euler) |
//! | [`Integrator::Rk4`] | classical Runge-Kutta, 4 stages | 4 | §II.1, Table 1.2 |
//! | [`Integrator::DormandPrince45`] | embedded 5(4) pair, 7 stages (FSAL), step-size control, dense output | 5 | Dormand & Prince (1980), *J. Comput. Appl. Math.* 6(1); §II.4–II.6 |
//!
//! The adaptive method takes its own steps and [`Workspace::dense_output`] evaluates the
//! 4th-order continuous extension of Shampine (1986) inside the last step (Hairer's `CONTD5`),
//! so that results can be resampled at any output times.

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};

/// A system `q̈ = f(t, q, q̇)` to integrate.
pub trait SecondOrderSystem {
    /// Writes `f(t, q, q̇)` into `qdd`.
    fn acceleration(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) -> Result<()>;
}

/// The integration methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Explicit (forward) Euler.
    Euler,
    /// Semi-implicit (symplectic) Euler: velocity first, then position with the new velocity.
    SemiImplicitEuler,
    /// Classical 4th-order Runge-Kutta.
    Rk4,
    /// Adaptive Dormand-Prince 5(4) with error control.
    DormandPrince45,
}

impl Integrator {
    /// Every integrator.
    pub const ALL: [Integrator; 4] = [
        Integrator::Euler,
        Integrator::SemiImplicitEuler,
        Integrator::Rk4,
        Integrator::DormandPrince45,
    ];

    /// The CLI name: `euler`, `semi-implicit`, `rk4`, `rk45`.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Euler => "euler",
            Integrator::SemiImplicitEuler => "semi-implicit",
            Integrator::Rk4 => "rk4",
            Integrator::DormandPrince45 => "rk45",
        }
    }
}

impl fmt::Display for Integrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Integrator {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Integrator::ALL
            .into_iter()
            .find(|i| i.name() == s)
            .ok_or_else(|| {
                Error::invalid(
                    "integrator",
                    format!("'{s}' is not one of euler, semi-implicit, rk4, rk45"),
                )
            })
    }
}

/// Error control of [`Integrator::DormandPrince45`]: a step is accepted when
/// `sqrt(mean((e_i / (atol + rtol·max(|x_i|, |x_i'|)))²)) ≤ 1` (Hairer et al. §II.4, eq. 4.10–4.11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveSettings {
    /// Relative tolerance (default 1e-8).
    pub rtol: f64,
    /// Absolute tolerance (default 1e-10).
    pub atol: f64,
    /// Largest step (s; default unbounded).
    pub max_step: f64,
    /// Smallest step before the integration gives up (s; default 1e-12).
    pub min_step: f64,
}

impl Default for AdaptiveSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            max_step: f64::INFINITY,
            min_step: 1e-12,
        }
    }
}

impl AdaptiveSettings {
    /// Checks that the tolerances are positive and `0 < min_step ≤ max_step`.
    pub fn validate(&self) -> Result<()> {
        let ok = |v: f64| v > 0.0 && !v.is_nan();
        if !(ok(self.rtol) && ok(self.atol) && self.rtol.is_finite() && self.atol.is_finite()) {
            return Err(Error::invalid(
                "tolerances",
                format!(
                    "rtol {} and atol {} must be positive and finite",
                    self.rtol, self.atol
                ),
            ));
        }
        if !(ok(self.min_step) && self.min_step <= self.max_step) {
            return Err(Error::invalid(
                "step limits",
                format!(
                    "need 0 < min_step ({}) ≤ max_step ({})",
                    self.min_step, self.max_step
                ),
            ));
        }
        Ok(())
    }
}

/// The outcome of one adaptive step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AdaptiveStep {
    /// The step of length `h` was accepted; `h_next` is the proposal for the next one.
    Accepted {
        /// The step taken.
        h: f64,
        /// The proposed next step.
        h_next: f64,
    },
    /// The error could not be met with a step of at least `min_step`.
    StepTooSmall {
        /// The last step tried.
        h: f64,
    },
}

// Dormand & Prince (1980), Table 2 (RK5(4)7M); Hairer et al. Table II.5.2.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights minus the embedded 4th-order ones.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Dense output coefficients (Hairer's `DOPRI5`, after Shampine 1986).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;

/// Scratch of the integrators for a system of n configuration variables (2n states), sized
/// once.
#[derive(Debug, Clone)]
pub struct Workspace {
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    dense: [Vec<f64>; 5],
    fsal: bool,
}

impl Workspace {
    /// Buffers for `n` configuration variables.
    pub fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; 2 * n]),
            stage: vec![0.0; 2 * n],
            dense: std::array::from_fn(|_| vec![0.0; 2 * n]),
            fsal: false,
        }
    }

    /// Forgets the derivative carried from the last adaptive step (call after changing the
    /// state from outside, e.g. at a joint stop).
    pub fn reset(&mut self) {
        self.fsal = false;
    }

    /// One step of length `h` of a fixed-step method, `x = [q; q̇]` updated in place.
    ///
    /// # Panics
    /// For [`Integrator::DormandPrince45`] (use [`Workspace::adaptive_step`]).
    pub fn fixed_step(
        &mut self,
        method: Integrator,
        sys: &mut dyn SecondOrderSystem,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<()> {
        let n = x.len() / 2;
        match method {
            Integrator::Euler => {
                derivative(sys, t, x, &mut self.k[0])?;
                axpy(x, h, &self.k[0]);
            }
            Integrator::SemiImplicitEuler => {
                let (q, qd) = x.split_at_mut(n);
                sys.acceleration(t, q, qd, &mut self.k[0][n..])?;
                for i in 0..n {
                    qd[i] += h * self.k[0][n + i];
                    q[i] += h * qd[i];
                }
            }
            Integrator::Rk4 => {
                let [k1, k2, k3, k4, ..] = &mut self.k;
                derivative(sys, t, x, k1)?;
                combine(&mut self.stage, x, &[(0.5 * h, k1)]);
                derivative(sys, t + 0.5 * h, &self.stage, k2)?;
                combine(&mut self.stage, x, &[(0.5 * h, k2)]);
                derivative(sys, t + 0.5 * h, &self.stage, k3)?;
                combine(&mut self.stage, x, &[(h, k3)]);
                derivative(sys, t + h, &self.stage, k4)?;
                for i in 0..x.len() {
                    x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            Integrator::DormandPrince45 => {
                panic!("fixed_step: Dormand-Prince is adaptive; use adaptive_step")
            }
        }
        Ok(())
    }

    /// One accepted Dormand-Prince step from (t, x), trying `h` first and shrinking it until the
    /// error test passes; `x` becomes the new state. The step can then be resampled with
    /// [`Workspace::dense_output`].
    pub fn adaptive_step(
        &mut self,
        sys: &mut dyn SecondOrderSystem,
        t: f64,
        x: &mut [f64],
        h: f64,
        settings: &AdaptiveSettings,
    ) -> Result<AdaptiveStep> {
        let mut h = h.min(settings.max_step);
        if !self.fsal {
            derivative(sys, t, x, &mut self.k[0])?;
        }
        let mut fac_max = FAC_MAX;
        loop {
            if h < settings.min_step {
                return Ok(AdaptiveStep::StepTooSmall { h });
            }
            for s in 1..7 {
                let (done, rest) = self.k.split_at_mut(s);
                for i in 0..x.len() {
                    self.stage[i] = x[i] + h * (0..s).map(|r| A[s][r] * done[r][i]).sum::<f64>();
                }
                derivative(sys, t + C[s] * h, &self.stage, &mut rest[0])?;
            }
            // Stage 7 was evaluated at the 5th-order solution (FSAL), which is in `stage`.
            let mut err = 0.0;
            for i in 0..x.len() {
                let e = h * (0..7).map(|r| E[r] * self.k[r][i]).sum::<f64>();
                let scale = settings.atol + settings.rtol * x[i].abs().max(self.stage[i].abs());
                err += (e / scale).powi(2);
            }
            // A non-finite stage (the dynamics blew up inside the step) counts as a failed test.
            let err = (err / x.len().max(1) as f64).sqrt();
            let err = if err.is_nan() { f64::INFINITY } else { err };
            let fac = (SAFETY * err.powf(-0.2)).clamp(FAC_MIN, fac_max);
            if err <= 1.0 {
                let [r1, r2, r3, r4, r5] = &mut self.dense;
                let k = &self.k;
                for i in 0..x.len() {
                    r1[i] = x[i];
                    r2[i] = self.stage[i] - x[i];
                    r3[i] = h * k[0][i] - r2[i];
                    r4[i] = r2[i] - h * k[6][i] - r3[i];
                    r5[i] = h * (0..7).map(|r| D[r] * k[r][i]).sum::<f64>();
                }
                x.copy_from_slice(&self.stage);
                let [k1, .., k7] = &mut self.k;
                k1.copy_from_slice(k7);
                self.fsal = true;
                return Ok(AdaptiveStep::Accepted {
                    h,
                    h_next: (h * fac).min(settings.max_step),
                });
            }
            fac_max = 1.0;
            h *= fac;
        }
    }

    /// The state at `t_old + θ·h` (0 ≤ θ ≤ 1) of the last accepted adaptive step, by the
    /// 4th-order continuous extension `y₀ + θ(r₂ + (1−θ)(r₃ + θ(r₄ + (1−θ)r₅)))`, into `out`.
    pub fn dense_output(&self, theta: f64, out: &mut [f64]) {
        let [r1, r2, r3, r4, r5] = &self.dense;
        let s = 1.0 - theta;
        for i in 0..out.len() {
            out[i] = r1[i] + theta * (r2[i] + s * (r3[i] + theta * (r4[i] + s * r5[i])));
        }
    }
}

/// `out = [q̇; f(t, q, q̇)]` for `x = [q; q̇]`.
fn derivative(sys: &mut dyn SecondOrderSystem, t: f64, x: &[f64], out: &mut [f64]) -> Result<()> {
    let n = x.len() / 2;
    out[..n].copy_from_slice(&x[n..]);
    sys.acceleration(t, &x[..n], &x[n..], &mut out[n..])
}

fn axpy(x: &mut [f64], h: f64, k: &[f64]) {
    x.iter_mut().zip(k).for_each(|(x, k)| *x += h * k);
}

/// `out = x + Σ h_r·k_r`.
fn combine(out: &mut [f64], x: &[f64], terms: &[(f64, &Vec<f64>)]) {
    out.copy_from_slice(x);
    for (h, k) in terms {
        axpy(out, *h, k);
    }
}
