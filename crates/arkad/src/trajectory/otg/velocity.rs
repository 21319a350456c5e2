//! The velocity interface: a joint must reach a target velocity and acceleration, its position
//! is free and its velocity unlimited (Ruckig's `ControlInterface::Velocity`, Berscheid &
//! Kröger 2021, RSS, §IV: the same problem one order lower).
//!
//! In a fixed time `T` the acceleration goes `a₀ → a₁` with the full jerk, holds `a₁` for
//! `t_h ≥ 0`, and goes `a₁ → a_f` with the full jerk: with `|a₁| ≤ a_max` these three-segment
//! profiles reach every velocity change the limits allow in `T` (the reachable changes form an
//! interval, and the family runs continuously from its lowest to its highest end). The velocity
//! change grows monotonically with `a₁` (its derivative is `t_h`), and is quadratic in `a₁` on
//! each of the three branches `a₁ ≥ max(a₀, a_f)`, between them, `a₁ ≤ min(a₀, a_f)`, so `a₁`
//! is a closed-form root. The durations a joint can take are `[T_v, ∞)` less at most one gap,
//! [`extremal::velocity_gap`](super::extremal::velocity_gap).

use super::brake::Brake;
use super::extremal::{velocity_gap, Edge, TIME_TOL};
use super::Blocked;

/// Time margin of the acceleration brake (s), as Ruckig uses (one machine epsilon).
const VELOCITY_BRAKE_EPS: f64 = f64::EPSILON;

/// The velocity-interface brake: an acceleration beyond `±a_max` ramps back with the full jerk.
pub fn brake(a0: f64, a_max: f64, j: f64) -> Brake {
    let mut b = Brake::default();
    if a0 > a_max {
        b.segments[0] = ((a0 - a_max) / j + VELOCITY_BRAKE_EPS, -j);
    } else if a0 < -a_max {
        b.segments[0] = ((-a_max - a0) / j + VELOCITY_BRAKE_EPS, j);
    }
    b
}

/// The shortest time to bring `(v₀, a₀)` to `(v_f, a_f)`: up to `a₁ = √(jΔv + (a₀² + a_f²)/2)`
/// (held at `a_max` if beyond) when the velocity must rise by more than the direct ramp gives,
/// else the mirror image.
pub fn min_time(e: &Edge) -> f64 {
    let (a0, af, j, amax) = (e.a0, e.af, e.j, e.a);
    let dv = e.vf - e.v0;
    let direct = (af - a0).abs() * (af + a0) / (2.0 * j);
    let (a0, af, dv) = if dv >= direct {
        (a0, af, dv)
    } else {
        (-a0, -af, -dv)
    };
    let a1sq = j * dv + (a0 * a0 + af * af) / 2.0;
    if a1sq <= amax * amax {
        (2.0 * a1sq.max(0.0).sqrt() - a0 - af) / j
    } else {
        (2.0 * amax - a0 - af) / j
            + (dv - (2.0 * amax * amax - a0 * a0 - af * af) / (2.0 * j)) / amax
    }
}

/// The blocked durations (brake excluded): `[0, T_v)` and the gap, if any.
pub fn blocked(e: &Edge) -> Blocked {
    let tv = min_time(e);
    let mut b = Blocked {
        t_min: tv,
        ..Blocked::default()
    };
    if let Some(g) = velocity_gap(e, tv) {
        b.gaps[0] = g;
        b.n_gaps = 1;
    }
    b
}

/// The three segments `(duration, jerk)` of duration `t`, or `None` when `t` is not feasible.
pub fn profile(e: &Edge, t: f64) -> Option<[(f64, f64); 3]> {
    solve(e, t)
        .or_else(|| solve(e, t * (1.0 + 1e-13)))
        .or_else(|| solve(e, t * (1.0 - 1e-13)))
}

fn solve(e: &Edge, t: f64) -> Option<[(f64, f64); 3]> {
    let (a0, af, j, amax) = (e.a0, e.af, e.j, e.a);
    let dv = e.vf - e.v0;
    let (lo, hi) = (a0.min(af), a0.max(af));
    let spread = hi - lo;
    if j * t < spread * (1.0 - TIME_TOL) - TIME_TOL {
        return None;
    }
    // Velocity change on the middle branch as a function of a₁, and its value at both ends.
    let mid = |a1: f64| (af - a0).abs() * (af + a0) / (2.0 * j) + a1 * (t - spread / j);
    let a1 = if dv >= mid(hi) {
        let u = j * t + a0 + af;
        let disc = u * u - 4.0 * ((a0 * a0 + af * af) / 2.0 + j * dv);
        (u - disc.max(0.0).sqrt()) / 2.0
    } else if dv >= mid(lo) {
        let w = t - spread / j;
        if w > 0.0 {
            (dv - (af - a0).abs() * (af + a0) / (2.0 * j)) / w
        } else {
            0.5 * (lo + hi)
        }
    } else {
        let d = j * t - a0 - af;
        let disc = d * d - 4.0 * ((a0 * a0 + af * af) / 2.0 - j * dv);
        (-d + disc.max(0.0).sqrt()) / 2.0
    };
    if !a1.is_finite() || a1.abs() > amax * (1.0 + 1e-12) {
        return None;
    }
    let a1 = a1.clamp(-amax, amax);
    let (t1, t3) = ((a1 - a0).abs() / j, (af - a1).abs() / j);
    let th = t - t1 - t3;
    if th < -TIME_TOL * (1.0 + t) {
        return None;
    }
    let sgn = |x: f64| if x >= 0.0 { j } else { -j };
    let segs = [(t1, sgn(a1 - a0)), (th.max(0.0), 0.0), (t3, sgn(af - a1))];
    // The closed form can fall on the wrong branch by round-off: accept it only if it lands.
    let (mut v, mut a) = (e.v0, a0);
    for &(tau, jerk) in &segs {
        v += tau * (a + tau * jerk / 2.0);
        a += tau * jerk;
    }
    let scale = 1.0 + e.v0.abs() + e.vf.abs() + amax;
    if (v - e.vf).abs() > 1e-9 * scale || (a - af).abs() > 1e-9 * scale {
        return None;
    }
    Some(segs)
}
