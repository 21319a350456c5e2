//! Double-S (seven-segment, jerk-limited) timing law with non-zero boundary velocities
//! (Biagiotti & Melchiorri 2008, "B&M", §3.4), minimum-time or stretched to a longer duration.
//!
//! # Shape
//!
//! A law is a velocity *transition* from `v₀` to a cruise velocity `v_c`, a cruise at `v_c`,
//! and a transition from `v_c` to `v₁`; accelerations are zero at both ends. A transition by
//! `Δv = |v_b − v_a|` under `a_max`, `j_max` is a jerk pulse, a constant acceleration and an
//! opposite jerk pulse (B&M eq. 3.19–3.20):
//!
//! - `Δv·j_max ≥ a_max²` (the acceleration limit is reached): `T_j = a_max/j_max`,
//!   `T = T_j + Δv/a_max`;
//! - otherwise (degenerate, maximum acceleration not reached): `T_j = √(Δv/j_max)`, `T = 2T_j`,
//!   peak acceleration `j_max T_j`;
//!
//! and covers `(v_a + v_b) T / 2` (the acceleration is symmetric in time). With
//! `j_max = ∞` the pulses vanish and the law is the trapezoidal one with non-zero boundary
//! velocities (B&M §3.2.3), see [`super::trapezoidal`].
//!
//! # Minimum time (B&M §3.4.1, made exact)
//!
//! The displacement `h = q₁ − q₀` is normalised to `h ≥ 0` (the law is mirrored for `h < 0`).
//! The cruise displacement `h_c(v_c) = h − d(v₀→v_c) − d(v_c→v₁)` decreases in `v_c` for
//! `v_c ≥ max(v₀, v₁, 0)`, so the fastest law cruises at `v_max` when `h_c(v_max) ≥ 0`
//! (maximum velocity reached) and otherwise has no cruise, at the root of `h_c` found by
//! bisection to round-off (maximum velocity not reached). B&M reduce `a_max` by a factor `γ`
//! iteratively instead; the root here is the exact time-optimal member of the same family.
//!
//! **Very short moves.** When `h_c(max(v₀, v₁, 0)) < 0`, i.e. `h` is shorter than the distance a
//! single transition from `v₀` to `v₁` needs (B&M eq. 3.17), a law of this family would have to
//! overshoot `q₁` and come back. arkad does **not** overshoot: it reports
//! [`Error::Infeasible`] naming the displacement and the distance needed. (The state-to-state
//! generator [`super::otg`] does plan such overshooting motions.)
//!
//! # Stretched to a longer duration
//!
//! For a prescribed `T > T_min` arkad keeps the transitions at the limits and lowers the cruise
//! velocity: it chooses the **highest cruise velocity `v_c ≤ v_c*`** (the time-optimal one) with
//! `T(v_c) = T_{v₀→v_c} + T_{v_c→v₁} + h_c(v_c)/v_c = T`. For rest-to-rest moves `T(v_c)` is
//! monotone, so the solution is unique and every `T ≥ T_min` is reachable; it is also the law
//! of lowest peak velocity that keeps the accelerations at their limits. With non-zero boundary
//! velocities the reachable durations can be bounded (stopping in time needs
//! `h ≥ d(v₀→0) + d(0→v₁)`) or have gaps; [`DoubleS::feasible_durations`] lists them and a
//! duration outside them is [`Error::Infeasible`].

use super::piecewise::Piecewise;
use super::{check_finite1, Limits, Point, TimingLaw};
use crate::error::{Error, Result};

/// A transition from `va` to `vb`: jerk-pulse length, total time, displacement.
#[derive(Clone, Copy, Debug)]
struct Transition {
    tj: f64,
    t: f64,
    peak_acc: f64,
    disp: f64,
}

fn transition(va: f64, vb: f64, a: f64, j: f64) -> Transition {
    let dv = (vb - va).abs();
    if dv == 0.0 {
        return Transition {
            tj: 0.0,
            t: 0.0,
            peak_acc: 0.0,
            disp: 0.0,
        };
    }
    let (tj, t, peak_acc) = if j.is_infinite() {
        (0.0, dv / a, a)
    } else if dv * j >= a * a {
        (a / j, a / j + dv / a, a)
    } else {
        let tj = (dv / j).sqrt();
        (tj, 2.0 * tj, j * tj)
    };
    Transition {
        tj,
        t,
        peak_acc,
        disp: 0.5 * (va + vb) * t,
    }
}

/// The family of laws of one normalised move (`h ≥ 0`).
#[derive(Clone, Copy, Debug)]
struct Family {
    h: f64,
    v0: f64,
    v1: f64,
    a: f64,
    j: f64,
    vmax: f64,
}

impl Family {
    fn hc(&self, vc: f64) -> f64 {
        self.h
            - transition(self.v0, vc, self.a, self.j).disp
            - transition(vc, self.v1, self.a, self.j).disp
    }

    /// Total duration with cruise velocity `vc` (∞ when the cruise would be negative or
    /// `vc = 0` with something left to cover).
    fn time(&self, vc: f64) -> f64 {
        let hc = self.hc(vc);
        let cruise = if hc == 0.0 {
            0.0
        } else if hc < 0.0 || vc <= 0.0 {
            return f64::INFINITY;
        } else {
            hc / vc
        };
        transition(self.v0, vc, self.a, self.j).t
            + cruise
            + transition(vc, self.v1, self.a, self.j).t
    }

    fn lowest_peak(&self) -> f64 {
        self.v0.max(self.v1).max(0.0)
    }

    /// The time-optimal cruise velocity (an `Err` for a move too short for its velocities).
    fn fastest(&self) -> Result<f64> {
        let lo = self.lowest_peak();
        let hc_lo = self.hc(lo);
        if hc_lo < -1e-14 * self.h.max(1.0) {
            return Err(Error::infeasible(
                "displacement",
                format!(
                    "|q1 - q0| = {} is shorter than the {} a double-S needs to go from v0 = {} to \
                     v1 = {} (it would overshoot)",
                    self.h,
                    self.h - hc_lo,
                    self.v0,
                    self.v1
                ),
            ));
        }
        if self.hc(self.vmax) >= 0.0 {
            return Ok(self.vmax);
        }
        // h_c decreases on [lo, vmax]: h_c(lo) ≥ 0 > h_c(vmax).
        Ok(bisect(lo, self.vmax, |v| self.hc(v) >= 0.0))
    }
}

/// The largest `x` in `[lo, hi]` with `pred(x)` true, for `pred` true at `lo` and false at `hi`,
/// bisected until the bracket stops shrinking (round-off).
fn bisect(mut lo: f64, mut hi: f64, pred: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if pred(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// A double-S law of one coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleS {
    law: Piecewise,
    cruise_velocity: f64,
    peak_velocity: f64,
    peak_acceleration: f64,
}

/// A move of one coordinate: boundary positions and velocities (accelerations are zero).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Move {
    /// Start position.
    pub q0: f64,
    /// End position.
    pub q1: f64,
    /// Start velocity.
    pub v0: f64,
    /// End velocity.
    pub v1: f64,
}

impl Move {
    /// A rest-to-rest move.
    pub fn rest(q0: f64, q1: f64) -> Self {
        Self {
            q0,
            q1,
            v0: 0.0,
            v1: 0.0,
        }
    }

    fn validate(&self, limits: &Limits) -> Result<()> {
        check_finite1("q0", self.q0)?;
        check_finite1("q1", self.q1)?;
        check_finite1("v0", self.v0)?;
        check_finite1("v1", self.v1)?;
        limits.validate()?;
        if !limits.velocity.is_finite() || !limits.acceleration.is_finite() {
            return Err(Error::invalid(
                "limits",
                "the velocity and acceleration limits must be finite",
            ));
        }
        for (name, v) in [("v0", self.v0), ("v1", self.v1)] {
            if v.abs() > limits.velocity {
                return Err(Error::infeasible(
                    "velocity",
                    format!(
                        "|{name}| = {} exceeds the velocity limit {}",
                        v.abs(),
                        limits.velocity
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The sign `σ` of the displacement (+1 for zero) and the normalised family.
    fn family(&self, limits: &Limits) -> (f64, Family) {
        let s = if self.q1 >= self.q0 { 1.0 } else { -1.0 };
        (
            s,
            Family {
                h: (self.q1 - self.q0).abs(),
                v0: s * self.v0,
                v1: s * self.v1,
                a: limits.acceleration,
                j: limits.jerk,
                vmax: limits.velocity,
            },
        )
    }
}

impl DoubleS {
    /// The minimum-time law under `limits` (`limits.jerk = ∞` gives the trapezoidal law).
    /// Errors: invalid input, or [`Error::Infeasible`] for a boundary velocity beyond the
    /// limit or a move too short for its boundary velocities (see the module docs).
    pub fn min_time(m: Move, limits: Limits) -> Result<Self> {
        m.validate(&limits)?;
        let (s, f) = m.family(&limits);
        let vc = f.fastest()?;
        Ok(Self::build(&m, s, &f, vc))
    }

    /// The law of duration `duration` (≥ the minimum time), with the highest cruise velocity
    /// that meets it (module docs). [`Error::Infeasible`] names the bound when no law of this
    /// family takes that duration.
    pub fn with_duration(m: Move, limits: Limits, duration: f64) -> Result<Self> {
        m.validate(&limits)?;
        super::check_positive("duration", duration)?;
        let (s, f) = m.family(&limits);
        let vstar = f.fastest()?;
        let tmin = f.time(vstar);
        let tol = 1e-12 * duration.max(1.0);
        if duration < tmin - tol {
            return Err(Error::infeasible(
                "duration",
                format!(
                    "{duration} s is shorter than the minimum time {tmin} s under v_max = {}, \
                     a_max = {}, j_max = {}",
                    limits.velocity, limits.acceleration, limits.jerk
                ),
            ));
        }
        if duration <= tmin + tol {
            return Ok(Self::build(&m, s, &f, vstar));
        }
        if f.h == 0.0 && f.v0 == 0.0 && f.v1 == 0.0 {
            let mut law = Piecewise::new(m.q0, 0.0);
            law.push(duration, 0.0, 0.0);
            law.set_end(m.q1, 0.0);
            return Ok(Self {
                law,
                cruise_velocity: 0.0,
                peak_velocity: 0.0,
                peak_acceleration: 0.0,
            });
        }
        if f.v0 == 0.0 && f.v1 == 0.0 {
            // Rest to rest: T(v) = h/v + T_{0→v} is monotone and T(h/T) ≥ T, so one bisection
            // on [h/T, v*] suffices.
            let vc = bisect((f.h / duration).min(vstar), vstar, |v| {
                f.time(v) >= duration
            });
            return Ok(Self::build(&m, s, &f, vc));
        }
        for (hi, lo) in cells(&f, vstar) {
            let (th, tl) = (f.time(hi), f.time(lo));
            if th <= duration && duration <= tl {
                // T(v) falls from tl at lo to th at hi: the largest v with T(v) ≥ duration.
                let vc = bisect(lo, hi, |v| f.time(v) >= duration);
                let law = Self::build(&m, s, &f, vc);
                if (law.duration() - duration).abs() <= 1e-9 * duration {
                    return Ok(law);
                }
            }
        }
        Err(Error::infeasible(
            "duration",
            format!(
                "no double-S law from v0 = {} to v1 = {} over {} takes {duration} s without \
                 overshooting (reachable: {})",
                m.v0,
                m.v1,
                m.q1 - m.q0,
                show_intervals(&feasible(&f, vstar))
            ),
        ))
    }

    /// The durations this move can take within `limits`, as closed intervals (the last may
    /// end at `∞`); the first starts at the minimum time.
    pub fn feasible_durations(m: Move, limits: Limits) -> Result<Vec<(f64, f64)>> {
        m.validate(&limits)?;
        let (_, f) = m.family(&limits);
        let vstar = f.fastest()?;
        if f.h == 0.0 && f.v0 == 0.0 && f.v1 == 0.0 {
            return Ok(vec![(0.0, f64::INFINITY)]);
        }
        Ok(feasible(&f, vstar))
    }

    fn build(m: &Move, s: f64, f: &Family, vc: f64) -> Self {
        let mut law = Piecewise::new(m.q0, m.v0);
        let mut peak_acc: f64 = 0.0;
        let mut push_transition = |law: &mut Piecewise, va: f64, vb: f64| {
            let tr = transition(va, vb, f.a, f.j);
            let dir = s * (vb - va).signum();
            peak_acc = peak_acc.max(tr.peak_acc);
            if tr.tj == 0.0 {
                law.push(tr.t, dir * tr.peak_acc, 0.0);
            } else {
                law.push(tr.tj, 0.0, dir * f.j);
                law.push(tr.t - 2.0 * tr.tj, dir * tr.peak_acc, 0.0);
                law.push(tr.tj, dir * tr.peak_acc, -dir * f.j);
            }
        };
        push_transition(&mut law, f.v0, vc);
        let hc = f.hc(vc);
        if hc > 0.0 && vc > 0.0 {
            law.push(hc / vc, 0.0, 0.0);
        }
        push_transition(&mut law, vc, f.v1);
        law.set_end(m.q1, m.v1);
        Self {
            law,
            cruise_velocity: s * vc,
            peak_velocity: vc.max(f.v0.abs()).max(f.v1.abs()),
            peak_acceleration: peak_acc,
        }
    }

    /// The cruise velocity (signed).
    pub fn cruise_velocity(&self) -> f64 {
        self.cruise_velocity
    }

    /// `max |q̇|` over the law.
    pub fn peak_velocity(&self) -> f64 {
        self.peak_velocity
    }

    /// `max |q̈|` over the law.
    pub fn peak_acceleration(&self) -> f64 {
        self.peak_acceleration
    }

    /// The underlying segments.
    pub fn piecewise(&self) -> &Piecewise {
        &self.law
    }
}

impl TimingLaw for DoubleS {
    fn duration(&self) -> f64 {
        self.law.duration()
    }

    fn eval(&self, t: f64) -> Point {
        self.law.eval(t)
    }
}

/// Cruise-velocity cells `(hi, lo)` from `v*` down towards 0: 64 uniform cells, then a
/// geometric tail (durations grow like `1/v_c`).
fn cells(f: &Family, vstar: f64) -> Vec<(f64, f64)> {
    let mut pts: Vec<f64> = (0..=64).map(|k| vstar * (1.0 - k as f64 / 64.0)).collect();
    pts.pop();
    let mut v = vstar / 64.0;
    for _ in 0..48 {
        v *= 0.5;
        pts.push(v);
    }
    let mut out = Vec::with_capacity(pts.len());
    for w in pts.windows(2) {
        let (hi, lo) = (w[0], w[1]);
        let (ok_hi, ok_lo) = (f.hc(hi) >= 0.0, f.hc(lo) >= 0.0);
        match (ok_hi, ok_lo) {
            (true, true) => out.push((hi, lo)),
            (true, false) => out.push((hi, bisect_feasible(f, hi, lo))),
            (false, true) => out.push((bisect_feasible(f, lo, hi), lo)),
            (false, false) => {}
        }
    }
    out
}

/// The point nearest `bad` between `good` (h_c ≥ 0) and `bad` (h_c < 0) where h_c ≥ 0.
fn bisect_feasible(f: &Family, good: f64, bad: f64) -> f64 {
    let (mut g, mut b) = (good, bad);
    for _ in 0..200 {
        let mid = 0.5 * (g + b);
        if mid == g || mid == b {
            break;
        }
        if f.hc(mid) >= 0.0 {
            g = mid;
        } else {
            b = mid;
        }
    }
    g
}

fn feasible(f: &Family, vstar: f64) -> Vec<(f64, f64)> {
    let mut iv: Vec<(f64, f64)> = cells(f, vstar)
        .into_iter()
        .map(|(hi, lo)| {
            let (a, b) = (f.time(hi), f.time(lo));
            (a.min(b), a.max(b))
        })
        .collect();
    // Cruise velocities below the last cell: durations beyond its end when stopping is possible.
    if f.hc(0.0) > 0.0 {
        if let Some(last) = iv.last_mut() {
            last.1 = f64::INFINITY;
        }
    }
    iv.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (a, b) in iv {
        match out.last_mut() {
            Some(l) if a <= l.1 * (1.0 + 1e-12) => l.1 = l.1.max(b),
            _ => out.push((a, b)),
        }
    }
    out
}

fn show_intervals(iv: &[(f64, f64)]) -> String {
    iv.iter()
        .map(|(a, b)| format!("[{a}, {b}] s"))
        .collect::<Vec<_>>()
        .join(" ∪ ")
}
