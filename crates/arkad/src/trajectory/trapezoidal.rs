//! Trapezoidal velocity profile: a constant-acceleration blend, a cruise at constant velocity
//! and a constant-deceleration blend (linear segments with parabolic blends; Siciliano et al.
//! 2009, §4.2.1, eq. 4.6–4.9; B&M §3.2).
//!
//! Rest to rest, with `h = |q₁ − q₀|`, acceleration `a`, cruise velocity `v`, blend time `t_a`
//! and duration `T = 2t_a + t_cruise`, three ways to specify it:
//!
//! - [`Trapezoidal::with_duration_acceleration`]: `T` and `a`, feasible only when
//!   `a ≥ 4h/T²` (Siciliano eq. 4.9); then `t_a = T/2 − ½√((T²a − 4h)/a)` (eq. 4.8);
//!   `a = 4h/T²` is the triangular profile.
//! - [`Trapezoidal::with_duration_velocity`]: `T` and `v`, feasible only when
//!   `h/T < v ≤ 2h/T` (B&M eq. 3.9); then `t_a = T − h/v`, `a = v/t_a`.
//! - [`Trapezoidal::min_time`]: from `v_max` and `a_max`, `t_a = v_max/a_max` and
//!   `T = h/v_max + v_max/a_max` when `h ≥ v_max²/a_max`; otherwise the **triangular** case
//!   (maximum velocity never reached): `t_a = √(h/a_max)`, `T = 2t_a`, peak velocity
//!   `√(h a_max)` (B&M eq. 3.10–3.11).
//!
//! An infeasible combination is [`Error::Infeasible`] naming the bound that fails. With
//! non-zero boundary velocities (B&M §3.2.3) the law is the double-S law of
//! [`super::double_s`] with an infinite jerk limit: [`Trapezoidal::min_time_moving`] and
//! [`Trapezoidal::with_duration_moving`].

use super::double_s::{DoubleS, Move};
use super::piecewise::Piecewise;
use super::{check_finite1, check_positive, Limits, Point, TimingLaw};
use crate::error::{Error, Result};

/// A trapezoidal velocity law of one coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trapezoidal {
    law: Piecewise,
    blend: f64,
    cruise_velocity: f64,
    acceleration: f64,
}

impl Trapezoidal {
    /// Rest to rest from the blend time `ta` and acceleration magnitude `a` over duration `t`.
    fn rest(q0: f64, q1: f64, t: f64, ta: f64, a: f64) -> Self {
        let s = if q1 >= q0 { 1.0 } else { -1.0 };
        let mut law = Piecewise::new(q0, 0.0);
        law.push(ta, s * a, 0.0);
        law.push(t - 2.0 * ta, 0.0, 0.0);
        law.push(ta, -s * a, 0.0);
        law.set_end(q1, 0.0);
        Self {
            law,
            blend: ta,
            cruise_velocity: s * a * ta,
            acceleration: a,
        }
    }

    fn hold(q0: f64, t: f64) -> Self {
        let mut law = Piecewise::new(q0, 0.0);
        law.push(t, 0.0, 0.0);
        Self {
            law,
            blend: 0.0,
            cruise_velocity: 0.0,
            acceleration: 0.0,
        }
    }

    /// Rest to rest in `duration` with blend acceleration magnitude `acceleration`.
    pub fn with_duration_acceleration(
        q0: f64,
        q1: f64,
        duration: f64,
        acceleration: f64,
    ) -> Result<Self> {
        check_finite1("q0", q0)?;
        check_finite1("q1", q1)?;
        check_positive("duration", duration)?;
        check_positive("acceleration", acceleration.abs())?;
        let (h, t, a) = ((q1 - q0).abs(), duration, acceleration.abs());
        if h == 0.0 {
            return Ok(Self::hold(q0, t));
        }
        let need = 4.0 * h / (t * t);
        if a < need * (1.0 - 1e-15) {
            return Err(Error::infeasible(
                "acceleration",
                format!(
                    "|q̈| = {a} < 4|Δq|/T² = {need} (Δq = {}, T = {t} s)",
                    q1 - q0
                ),
            ));
        }
        let ta = 0.5 * t - 0.5 * ((t * t * a - 4.0 * h).max(0.0) / a).sqrt();
        Ok(Self::rest(q0, q1, t, ta, a))
    }

    /// Rest to rest in `duration` with cruise velocity magnitude `velocity`.
    pub fn with_duration_velocity(q0: f64, q1: f64, duration: f64, velocity: f64) -> Result<Self> {
        check_finite1("q0", q0)?;
        check_finite1("q1", q1)?;
        check_positive("duration", duration)?;
        check_positive("velocity", velocity.abs())?;
        let (h, t, v) = ((q1 - q0).abs(), duration, velocity.abs());
        if h == 0.0 {
            return Ok(Self::hold(q0, t));
        }
        if v <= h / t {
            return Err(Error::infeasible(
                "velocity",
                format!(
                    "|q̇| = {v} ≤ |Δq|/T = {} (too slow to cover Δq = {} in {t} s)",
                    h / t,
                    q1 - q0
                ),
            ));
        }
        if v > 2.0 * h / t * (1.0 + 1e-15) {
            return Err(Error::infeasible(
                "velocity",
                format!("|q̇| = {v} > 2|Δq|/T = {} (no room to blend)", 2.0 * h / t),
            ));
        }
        let ta = (t - h / v).min(0.5 * t);
        Ok(Self::rest(q0, q1, t, ta, v / ta))
    }

    /// Rest to rest in minimum time under `max_velocity` (may be `∞`) and `max_acceleration`
    /// (triangular when the velocity limit is not reached).
    pub fn min_time(q0: f64, q1: f64, max_velocity: f64, max_acceleration: f64) -> Result<Self> {
        check_finite1("q0", q0)?;
        check_finite1("q1", q1)?;
        if !(max_velocity > 0.0) {
            return Err(Error::invalid(
                "velocity limit",
                format!("{max_velocity} (must be > 0; ∞ for none)"),
            ));
        }
        check_positive("acceleration limit", max_acceleration)?;
        let (h, v, a) = ((q1 - q0).abs(), max_velocity, max_acceleration);
        if h == 0.0 {
            return Ok(Self::hold(q0, 0.0));
        }
        if h >= v * v / a {
            let ta = v / a;
            Ok(Self::rest(q0, q1, h / v + ta, ta, a))
        } else {
            let ta = (h / a).sqrt();
            Ok(Self::rest(q0, q1, 2.0 * ta, ta, a))
        }
    }

    pub(super) fn from_double_s(d: DoubleS) -> Self {
        Self {
            law: *d.piecewise(),
            blend: 0.0,
            cruise_velocity: d.cruise_velocity(),
            acceleration: d.peak_acceleration(),
        }
    }

    /// Minimum time with non-zero boundary velocities (B&M §3.2.3): the double-S law with
    /// `j_max = ∞`, same infeasibility rules (module docs of `double_s.rs`).
    pub fn min_time_moving(m: Move, max_velocity: f64, max_acceleration: f64) -> Result<Self> {
        let lim = Limits::new(max_velocity, max_acceleration, f64::INFINITY);
        DoubleS::min_time(m, lim).map(Self::from_double_s)
    }

    /// A prescribed duration with non-zero boundary velocities and blends at `max_acceleration`.
    pub fn with_duration_moving(
        m: Move,
        max_velocity: f64,
        max_acceleration: f64,
        duration: f64,
    ) -> Result<Self> {
        let lim = Limits::new(max_velocity, max_acceleration, f64::INFINITY);
        DoubleS::with_duration(m, lim, duration).map(Self::from_double_s)
    }

    /// Blend time `t_a` of a rest-to-rest law (0 for the moving variants).
    pub fn blend_time(&self) -> f64 {
        self.blend
    }

    /// Cruise velocity (signed; the peak velocity of a triangular law).
    pub fn cruise_velocity(&self) -> f64 {
        self.cruise_velocity
    }

    /// Blend acceleration magnitude.
    pub fn acceleration(&self) -> f64 {
        self.acceleration
    }

    /// Whether the law has no cruise (triangular velocity).
    pub fn is_triangular(&self) -> bool {
        self.blend > 0.0
            && (self.law.duration() - 2.0 * self.blend).abs() <= 1e-12 * self.law.duration()
    }
}

impl TimingLaw for Trapezoidal {
    fn duration(&self) -> f64 {
        self.law.duration()
    }

    fn eval(&self, t: f64) -> Point {
        self.law.eval(t)
    }
}
