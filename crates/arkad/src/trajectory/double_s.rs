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
//! **Slowing down in between.** When `h_c(max(v₀, v₁, 0)) < 0`, i.e. `h` is shorter than a
//! single transition from `v₀` to `v₁` covers (B&M eq. 3.17), B&M declare the move infeasible.
//! But a jerk-limited transition lasts `2√(Δv/j_max)` for small `Δv`, so splitting it at a
//! lower cruise velocity `0 ≤ v_c < max(v₀, v₁)` can cover *less* distance; arkad searches those
//! laws too. `h_c` changes steeply (like `√|v_c − v_b|`) near the boundary velocities, so the
//! search grid is refined geometrically there and every sign change of `h_c` is bisected to
//! round-off; the fastest law is at one of those roots or at `±v_max`.
//!
//! **Very short moves.** When no forward law exists either, a law would have to overshoot `q₁`
//! and come back. By default ([`Reversal::Forbidden`]) arkad does **not** overshoot: it reports
//! [`Error::Infeasible`] naming the displacement and the distance needed.
//!
//! # Direction reversal
//!
//! With [`Reversal::Allowed`] the cruise velocity may also be negative (against the
//! displacement, `−v_max ≤ v_c < 0`): the law passes `q₁` (or backs up behind `q₀`), cruises
//! back at `v_c` over `h_c(v_c) ≤ 0` and ends with the transition to `v₁`. A forward law is used
//! whenever one exists, otherwise the fastest reversing law. With reversal allowed the minimum
//! time from moving boundary states equals Ruckig's time-optimal duration (tested over random
//! moves, `tests/it/trajectory_laws.rs`). Reversing laws also reach durations the forward ones
//! cannot: when the joint cannot stop before `q₁` (`h_c(0) < 0`), cruising back slower and
//! slower (`v_c → 0⁻`) reaches every long duration.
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
//! duration outside them is [`Error::Infeasible`]. When reversal is allowed and no forward law
//! takes the duration, arkad takes the reversing law of the **smallest backward speed** `|v_c|`
//! that does (the lowest peak velocity among them).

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
    reversal: bool,
}

/// Whether a law may move against its displacement (module docs, "Direction reversal").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Reversal {
    /// Only laws that never move against the displacement; moves too short for their
    /// boundary velocities are infeasible.
    #[default]
    Forbidden,
    /// Laws whose cruise runs against the displacement are allowed.
    Allowed,
}

impl Family {
    fn hc(&self, vc: f64) -> f64 {
        self.h
            - transition(self.v0, vc, self.a, self.j).disp
            - transition(vc, self.v1, self.a, self.j).disp
    }

    /// Total duration with cruise velocity `vc` (∞ when the cruise would take negative time or
    /// `vc = 0` with something left to cover).
    fn time(&self, vc: f64) -> f64 {
        let hc = self.hc(vc);
        let cruise = if hc == 0.0 {
            0.0
        } else if vc == 0.0 || (hc > 0.0) != (vc > 0.0) {
            return f64::INFINITY;
        } else {
            hc / vc
        };
        transition(self.v0, vc, self.a, self.j).t
            + cruise
            + transition(vc, self.v1, self.a, self.j).t
    }

    /// Whether a law cruising at `vc` exists: its cruise displacement has the sign of `vc`.
    fn ok(&self, vc: f64) -> bool {
        if vc >= 0.0 {
            self.hc(vc) >= 0.0
        } else {
            self.hc(vc) <= 0.0
        }
    }

    fn lowest_peak(&self) -> f64 {
        self.v0.max(self.v1).max(0.0)
    }

    /// The time-optimal forward cruise velocity, `None` for a move too short for its
    /// velocities.
    fn forward_star(&self) -> Option<f64> {
        let lo = self.lowest_peak();
        if self.hc(lo) < -1e-14 * self.h.max(1.0) {
            return None;
        }
        if self.hc(self.vmax) >= 0.0 {
            return Some(self.vmax);
        }
        // h_c decreases on [lo, vmax]: h_c(lo) ≥ 0 > h_c(vmax).
        Some(bisect(lo, self.vmax, |v| self.hc(v) >= 0.0))
    }

    /// The time-optimal cruise velocity: `v*` when it exists; otherwise the fastest law over the
    /// cells of the family (forward ones cruising below `max(v₀, v₁)`, and reversing ones when
    /// allowed), else an `Err` naming the distance needed.
    fn fastest(&self) -> Result<f64> {
        if let Some(v) = self.forward_star() {
            return Ok(v);
        }
        // The minimum lies on a cell end: at ±v_max or where h_c crosses 0 (module docs).
        let best = all_cells(self)
            .into_iter()
            .flat_map(|(x, y)| [x, y])
            .min_by(|a, b| self.time(*a).total_cmp(&self.time(*b)));
        if let Some(v) = best {
            return Ok(v);
        }
        let shortest = grid(self.vmax)
            .into_iter()
            .map(|v| self.h - self.hc(v))
            .fold(f64::INFINITY, f64::min);
        Err(Error::infeasible(
            "displacement",
            format!(
                "|q1 - q0| = {} is shorter than the {shortest} a double-S needs to go from v0 = \
                 {} to v1 = {} (it would overshoot)",
                self.h, self.v0, self.v1
            ),
        ))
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

    /// Finite boundary states, valid limits (finite velocity and acceleration) and boundary
    /// velocities within the velocity limit.
    pub(super) fn validate(&self, limits: &Limits) -> Result<()> {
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
    fn family(&self, limits: &Limits, reversal: Reversal) -> (f64, Family) {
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
                reversal: reversal == Reversal::Allowed,
            },
        )
    }
}

impl DoubleS {
    /// The minimum-time law under `limits` (`limits.jerk = ∞` gives the trapezoidal law),
    /// without direction reversal. Errors: invalid input, or [`Error::Infeasible`] for a
    /// boundary velocity beyond the limit or a move too short for its boundary velocities (see
    /// the module docs).
    pub fn min_time(m: Move, limits: Limits) -> Result<Self> {
        Self::plan(m, limits, None, Reversal::Forbidden)
    }

    /// The law of duration `duration` (≥ the minimum time) without direction reversal, with
    /// the highest cruise velocity that meets it (module docs). [`Error::Infeasible`] names the
    /// bound when no law of this family takes that duration.
    pub fn with_duration(m: Move, limits: Limits, duration: f64) -> Result<Self> {
        Self::plan(m, limits, Some(duration), Reversal::Forbidden)
    }

    /// The minimum-time law (`duration = None`) or the law of a prescribed duration, with or
    /// without direction reversal ([`Reversal`]); the laws chosen are those of the module docs.
    pub fn plan(
        m: Move,
        limits: Limits,
        duration: Option<f64>,
        reversal: Reversal,
    ) -> Result<Self> {
        m.validate(&limits)?;
        let (s, f) = m.family(&limits, reversal);
        let vstar = f.fastest()?;
        let Some(duration) = duration else {
            return Ok(Self::build(&m, s, &f, vstar));
        };
        super::check_positive("duration", duration)?;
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
        // Forward cells from v* down (highest cruise velocity first), then reversing cells
        // from 0⁻ outwards (smallest backward speed first).
        for (fast, slow) in all_cells(&f) {
            let (tf, ts) = (f.time(fast), f.time(slow));
            if tf <= duration && duration <= ts {
                let vc = bisect_toward(slow, fast, |v| f.time(v) >= duration);
                let law = Self::build(&m, s, &f, vc);
                if (law.duration() - duration).abs() <= 1e-9 * duration {
                    return Ok(law);
                }
            }
        }
        let how = match reversal {
            Reversal::Forbidden => "without overshooting",
            Reversal::Allowed => "even reversing",
        };
        Err(Error::infeasible(
            "duration",
            format!(
                "no double-S law from v0 = {} to v1 = {} over {} takes {duration} s {how} \
                 (reachable: {})",
                m.v0,
                m.v1,
                m.q1 - m.q0,
                show_intervals(&feasible(&f))
            ),
        ))
    }

    /// The durations this move can take within `limits` without direction reversal, as
    /// closed intervals (the last may end at `∞`); the first starts at the minimum time.
    pub fn feasible_durations(m: Move, limits: Limits) -> Result<Vec<(f64, f64)>> {
        Self::feasible_durations_with(m, limits, Reversal::Forbidden)
    }

    /// [`DoubleS::feasible_durations`] with or without direction reversal.
    pub fn feasible_durations_with(
        m: Move,
        limits: Limits,
        reversal: Reversal,
    ) -> Result<Vec<(f64, f64)>> {
        m.validate(&limits)?;
        let (_, f) = m.family(&limits, reversal);
        f.fastest()?;
        if f.h == 0.0 && f.v0 == 0.0 && f.v1 == 0.0 {
            return Ok(vec![(0.0, f64::INFINITY)]);
        }
        Ok(feasible(&f))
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
        if hc != 0.0 && vc != 0.0 && (hc > 0.0) == (vc > 0.0) {
            law.push(hc / vc, 0.0, 0.0);
        }
        push_transition(&mut law, vc, f.v1);
        law.set_end(m.q1, m.v1);
        Self {
            law,
            cruise_velocity: s * vc,
            peak_velocity: vc.abs().max(f.v0.abs()).max(f.v1.abs()),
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

/// A cell of cruise velocities `(fast, slow)` on which a law exists throughout; the duration
/// grows from the `fast` end to the `slow` one.
type Cell = (f64, f64);

/// Cells over the grid `pts` (ordered from fast to slow), trimmed to where [`Family::ok`] holds.
fn cells_on(f: &Family, pts: &[f64]) -> Vec<Cell> {
    let mut out = Vec::with_capacity(pts.len());
    for w in pts.windows(2) {
        let (fast, slow) = (w[0], w[1]);
        match (f.ok(fast), f.ok(slow)) {
            (true, true) => out.push((fast, slow)),
            (true, false) => out.push((fast, bisect_toward(fast, slow, |v| f.ok(v)))),
            (false, true) => out.push((bisect_toward(slow, fast, |v| f.ok(v)), slow)),
            (false, false) => {}
        }
    }
    out
}

/// Cruise speeds from `top` down towards 0: 64 uniform steps, then a geometric tail (durations
/// grow like `1/v_c`).
fn grid(top: f64) -> Vec<f64> {
    let mut pts: Vec<f64> = (0..=64).map(|k| top * (1.0 - k as f64 / 64.0)).collect();
    pts.pop();
    let mut v = top / 64.0;
    for _ in 0..48 {
        v *= 0.5;
        pts.push(v);
    }
    pts
}

/// The grid of one sign of cruise velocity (`sign · grid(top)`), refined around the boundary
/// velocities: a transition's jerk pulse grows like `√|v_c − v_b|`, so `h_c` changes steeply
/// there and can have roots a uniform grid misses. Ordered from fast to slow.
fn signed_grid(f: &Family, top: f64, sign: f64) -> Vec<f64> {
    let mut pts: Vec<f64> = grid(top).into_iter().map(|v| sign * v).collect();
    for c in [f.v0, f.v1] {
        let mut d = f.vmax / 64.0;
        pts.push(c);
        for _ in 0..40 {
            pts.extend([c - d, c + d]);
            d *= 0.5;
        }
    }
    pts.retain(|&v| sign * v > 0.0 && sign * v <= top);
    pts.sort_by(|a, b| (sign * b).total_cmp(&(sign * a)));
    pts.dedup();
    pts
}

/// Forward cells from `v*` (or `v_max` when the fastest forward law cruises below
/// `max(v₀, v₁)`) down towards 0.
fn forward_cells(f: &Family) -> Vec<Cell> {
    cells_on(f, &signed_grid(f, f.forward_star().unwrap_or(f.vmax), 1.0))
}

/// Reversing cells from `−v_max` up towards 0⁻, listed from 0⁻ outwards (slowest first).
fn reversal_cells(f: &Family) -> Vec<Cell> {
    let mut out = cells_on(f, &signed_grid(f, f.vmax, -1.0));
    out.reverse();
    out
}

/// Every cell of the family in the order the stretched-law choice scans them.
fn all_cells(f: &Family) -> Vec<Cell> {
    let mut out = forward_cells(f);
    if f.reversal {
        out.extend(reversal_cells(f));
    }
    out
}

/// The point nearest `bad` between `good` (`pred` true) and `bad` (`pred` false) where `pred`
/// holds, bisected to round-off.
fn bisect_toward(good: f64, bad: f64, pred: impl Fn(f64) -> bool) -> f64 {
    let (mut g, mut b) = (good, bad);
    for _ in 0..200 {
        let mid = 0.5 * (g + b);
        if mid == g || mid == b {
            break;
        }
        if pred(mid) {
            g = mid;
        } else {
            b = mid;
        }
    }
    g
}

fn feasible(f: &Family) -> Vec<(f64, f64)> {
    let interval = |(x, y): Cell| {
        let (a, b) = (f.time(x), f.time(y));
        (a.min(b), a.max(b))
    };
    let forward = forward_cells(f);
    let mut iv: Vec<(f64, f64)> = forward.into_iter().map(interval).collect();
    // Cruise velocities below the last cell: durations beyond its end when stopping is possible.
    if f.hc(0.0) > 0.0 {
        if let Some(last) = iv.last_mut() {
            last.1 = f64::INFINITY;
        }
    }
    if f.reversal {
        let mut rev: Vec<(f64, f64)> = reversal_cells(f).into_iter().map(interval).collect();
        // Backward cruise slower than the first cell: every longer duration, when the joint
        // cannot stop before q1.
        if f.hc(0.0) < 0.0 {
            if let Some(first) = rev.first_mut() {
                first.1 = f64::INFINITY;
            }
        }
        iv.append(&mut rev);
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
