//! Rest-to-rest moves of one joint in closed form: the fast path for a joint that starts and
//! ends with zero velocity and acceleration (Ruckig's own special case of its step 1 and 2,
//! Berscheid & Kröger 2021, RSS, §IV).
//!
//! From rest to rest every extremal profile is symmetric (the maximiser of the displacement
//! in a time `T` is unique and its time reversal is a maximiser too), so the joint accelerates
//! to a peak velocity `v_p ≤ v_max`, cruises for `T_c ≥ 0` and decelerates in mirror image. The
//! acceleration phase lasts (Biagiotti & Melchiorri 2008, *Trajectory Planning for Automatic
//! Machines and Robots*, §3.4)
//!
//! ```text
//! T_a(v_p) = v_p/a_max + a_max/j_max      when v_p ≥ a_max²/j_max (the acceleration saturates),
//! T_a(v_p) = 2·√(v_p/j_max)               otherwise,
//! ```
//!
//! and the displacement in a total time `T = 2T_a + T_c` is `D = v_p (T − T_a(v_p))`, which
//! grows with `v_p` on `T_c ≥ 0`. Holding the joint at rest is always possible, so `D_max(T)`
//! never falls: the feasible durations are `[T_min, ∞)` with no gap. The minimum time and
//! the profile for a given `T` are roots of a quadratic (saturated branch) or of the cubic
//! `2s³ − T s² + D/j_max = 0` in the jerk-phase duration `s` (the other branch), solved in
//! closed form (the trigonometric form of a cubic with three real roots) and polished by one
//! Newton step.

/// The duration of the acceleration phase up to the peak velocity `vp` (module docs).
fn accel_time(vp: f64, am: f64, jm: f64) -> f64 {
    if vp * jm >= am * am {
        vp / am + am / jm
    } else {
        2.0 * (vp / jm).sqrt()
    }
}

/// The shortest rest-to-rest move by `dp` under the limits `vm`, `am`, `jm` (all > 0).
pub fn min_time(dp: f64, vm: f64, am: f64, jm: f64) -> f64 {
    let d = dp.abs();
    if d == 0.0 {
        return 0.0;
    }
    let ta = accel_time(vm, am, jm);
    if d >= vm * ta {
        // The velocity limit is reached: cruise for the rest.
        return ta + d / vm;
    }
    let tj = am / jm;
    if d >= 2.0 * am * tj * tj {
        // The acceleration saturates, no cruise: d = v_p (v_p/a + a/j), the positive root
        // written without cancellation.
        let vp = 2.0 * d / (tj + (tj * tj + 4.0 * d / am).sqrt());
        2.0 * (vp / am + tj)
    } else {
        // Four jerk phases of s each: d = 2 j s³.
        4.0 * (d / (2.0 * jm)).cbrt()
    }
}

/// The seven segments `(duration, jerk)` of the symmetric rest-to-rest move by `dp` lasting
/// `t` (at least [`min_time`]); `None` when `t` is below the minimum beyond round-off.
pub fn profile(dp: f64, t: f64, vm: f64, am: f64, jm: f64) -> Option<[(f64, f64); 7]> {
    let d = dp.abs();
    let sign = if dp < 0.0 { -1.0 } else { 1.0 };
    if d == 0.0 || !(t > 0.0) {
        return Some([(0.0, 0.0); 7]);
    }
    let tj = am / jm;
    // The displacement with the peak velocity a²/j (where the acceleration starts to
    // saturate) and the longest cruise: below it, or when t is too short for that peak, the
    // acceleration stays under a_max.
    let saturating = (am * tj) * (t - 2.0 * tj);
    let (s, hold, vp) = if t >= 4.0 * tj && d >= saturating {
        // d = v_p (b − v_p/a), b = t − a/j: the smaller root (the one with T_c ≥ 0).
        let b = t - tj;
        let disc = b * b - 4.0 * d / am;
        if disc < -1e-12 * b * b {
            return None;
        }
        // Near the shortest time the two roots are close (disc → (a/j)², tiny against b² when
        // a/j ≪ t) and round-off can push v_p past the no-cruise peak: D is flat there, so
        // capping v_p at the peak changes the displacement only to second order.
        let vp = (2.0 * d / (b + disc.max(0.0).sqrt())).min(am * (0.5 * t - tj));
        if vp * (b - vp / am) < d * (1.0 - 1e-12) {
            // Below the shortest time: the cap falls short of the displacement.
            return None;
        }
        (tj, (vp / am - tj).max(0.0), vp)
    } else {
        let s = jerk_phase(d / jm, t)?;
        (s, 0.0, jm * s * s)
    };
    if vp > vm * (1.0 + 1e-12) {
        return None;
    }
    let ta = 2.0 * s + hold;
    let cruise = t - 2.0 * ta;
    if cruise < -1e-12 * (1.0 + t) {
        return None;
    }
    let j = sign * jm;
    Some([
        (s, j),
        (hold, 0.0),
        (s, -j),
        (cruise.max(0.0), 0.0),
        (s, -j),
        (hold, 0.0),
        (s, j),
    ])
}

/// The root `s ∈ (0, t/4]` of `2s³ − t s² + c = 0` (`c = D/j > 0`, `c ≤ t³/32`): with
/// `s = t/6 + (t/3) cos φ` the cubic is `cos 3φ = 1 − 54c/t³`; the root wanted is
/// `φ = 2π/3 − ψ`, `ψ = θ/3`, `θ = 2 asin(√(27c/t³))`, and
/// `1/2 + cos(2π/3 − ψ) = sin²(ψ/2) + (√3/2) sin ψ` gives `s` without cancellation when `c`
/// is small (both half-angle forms keep the digits there); then one Newton step. `None` when `c > t³/32` beyond round-off (no root with
/// a non-negative cruise).
fn jerk_phase(c: f64, t: f64) -> Option<f64> {
    let x = 27.0 * c / (t * t * t);
    if x > 27.0 / 32.0 * (1.0 + 1e-12) {
        return None;
    }
    let psi = 2.0 * x.min(1.0).sqrt().asin() / 3.0;
    let half = (0.5 * psi).sin();
    let s = t / 3.0 * (half * half + 0.75f64.sqrt() * psi.sin());
    let f = (2.0 * s - t) * s * s + c;
    let df = (6.0 * s - 2.0 * t) * s;
    let s = if df != 0.0 { s - f / df } else { s };
    Some(s.clamp(0.0, t / 4.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn end(segs: &[(f64, f64); 7]) -> [f64; 4] {
        let (mut p, mut v, mut a, mut t) = (0.0, 0.0, 0.0, 0.0);
        for &(tau, j) in segs {
            (p, v, a) = super::super::profile::integrate(tau, p, v, a, j);
            t += tau;
        }
        [p, v, a, t]
    }

    #[test]
    fn every_branch_lands_on_its_target() {
        for &(dp, vm, am, jm) in &[
            (2.0, 1.0, 2.0, 10.0),
            (0.01, 1.0, 2.0, 10.0),
            (0.3, 1.0, 2.0, 10.0),
            (-1.5, 0.7, 3.0, 4.0),
            (1.448, 2.085, 4.773, 2.437),
            (1e-3, 1e-6, 1e-6, 1e6),
            (1e3, 1e-6, 1.0, 1.0),
            (1.0, 1e-6, 1.0, 1e6),
            (1.6, 1e6, 1.0, 1e6),
        ] {
            let t0 = min_time(dp, vm, am, jm);
            for t in [t0, t0 * 1.01, t0 * 3.0] {
                let segs = profile(dp, t, vm, am, jm).unwrap();
                let [p, v, a, tt] = end(&segs);
                assert!((p - dp).abs() <= 1e-12 * (1.0 + dp.abs()), "{dp} {t}: {p}");
                assert!(v.abs() <= 1e-12 * (1.0 + vm) && a.abs() <= 1e-12 * (1.0 + am));
                assert!((tt - t).abs() <= 1e-12 * t);
            }
            assert!(profile(dp, t0 * (1.0 - 1e-6), vm, am, jm).is_none());
        }
    }
}
