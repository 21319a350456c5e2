//! Phase synchronisation: every joint follows the limiting joint's profile scaled by one
//! factor, so the motion is a straight line in joint space (Ruckig's
//! `Synchronization::Phase`, Berscheid & Kröger 2021, RSS, §V-C).
//!
//! It applies when the boundary vectors are collinear: displacement (position interface only),
//! start velocity and acceleration, target velocity and acceleration all equal to `c_k` times
//! those of one reference joint, with the same `c_k` per joint (the reference is the first
//! joint with a non-zero entry, tested in that order; the comparison is to one machine epsilon,
//! absolute, Ruckig's rule). Joint `k` then runs the limiting joint's jerk scaled by
//! `c_k / c_lim` from its own start state; it reaches its target exactly when the inputs are
//! collinear, and it is accepted only if the scaled velocity, acceleration and jerk stay within
//! the joint's own limits. Otherwise the trajectory falls back to time synchronisation (the
//! duration is the same either way: the limiting joint's).

use super::profile::JerkProfile;
use super::{ControlInterface, OtgInput};

/// Ruckig's collinearity tolerance (absolute).
const COLLINEAR_EPS: f64 = f64::EPSILON;
/// Relative slack on a joint's limits for the scaled profile (round-off of the scaling).
const LIMIT_SLACK: f64 = 1e-12;

/// The boundary value `which` (0 displacement, 1 v₀, 2 a₀, 3 v_f, 4 a_f) of joint `k`.
fn entry(input: &OtgInput, which: usize, k: usize) -> f64 {
    match which {
        0 => input.target.position[k] - input.current.position[k],
        1 => input.current.velocity[k],
        2 => input.current.acceleration[k],
        3 => input.target.velocity[k],
        _ => input.target.acceleration[k],
    }
}

/// The scale of every enabled joint relative to the limiting joint `lim` (written to
/// `ratio`, 0 for disabled joints), or `false` when the inputs are not collinear.
pub fn ratios(input: &OtgInput, enabled: &[bool], lim: usize, ratio: &mut [f64]) -> bool {
    let n = input.dofs();
    let first = if input.control_interface == ControlInterface::Position {
        0
    } else {
        1
    };
    // The reference joint and the vector that scales: the first non-zero entry.
    let Some((r, which)) = (0..n).filter(|&k| enabled[k]).find_map(|k| {
        (first..5)
            .find(|&w| entry(input, w, k).abs() > COLLINEAR_EPS)
            .map(|w| (k, w))
    }) else {
        return false;
    };
    let s_ref = entry(input, which, r);
    for k in 0..n {
        if !enabled[k] {
            continue;
        }
        let c = entry(input, which, k) / s_ref;
        for w in first..5 {
            if (entry(input, w, k) - c * entry(input, w, r)).abs() > COLLINEAR_EPS {
                return false;
            }
        }
        ratio[k] = c;
    }
    let c_lim = ratio[lim];
    if c_lim == 0.0 {
        return false;
    }
    for k in 0..n {
        ratio[k] /= c_lim;
    }
    true
}

/// The largest |velocity|, |acceleration| and |jerk| along `p`: the acceleration is linear on
/// a segment, so its extremes are at the ends; the velocity's also where the acceleration
/// crosses zero inside a segment.
pub fn peaks(p: &JerkProfile) -> [f64; 3] {
    let [_, v0, a0, _] = p.eval(0.0);
    let mut pk = [v0.abs(), a0.abs(), 0.0];
    for s in 0..p.len() {
        let (t0, tau, j) = p.segment(s);
        let [_, v, a, _] = p.eval(t0);
        let (v1, a1) = (v + tau * (a + tau * j / 2.0), a + tau * j);
        pk[0] = pk[0].max(v1.abs());
        pk[1] = pk[1].max(a1.abs());
        pk[2] = pk[2].max(j.abs());
        if j != 0.0 {
            let tz = -a / j;
            if tz > 0.0 && tz < tau {
                pk[0] = pk[0].max((v - a * a / (2.0 * j)).abs());
            }
        }
    }
    pk
}

/// Writes into `out` the profile `lim` scaled by `c` from the start state `(p, v, a)`, if it
/// keeps the limits `[v_max, a_max, j_max]` (`v_max` ignored when `check_velocity` is false).
pub fn scaled(
    lim: &JerkProfile,
    lim_peaks: [f64; 3],
    c: f64,
    start: [f64; 3],
    limits: [f64; 3],
    check_velocity: bool,
    out: &mut JerkProfile,
) -> bool {
    for (i, (&pk, &l)) in lim_peaks.iter().zip(&limits).enumerate() {
        if (i > 0 || check_velocity) && c.abs() * pk > l * (1.0 + LIMIT_SLACK) {
            return false;
        }
    }
    *out = JerkProfile::new(start[0], start[1], start[2]);
    for s in 0..lim.len() {
        let (_, tau, j) = lim.segment(s);
        out.push(tau, c * j);
    }
    true
}
