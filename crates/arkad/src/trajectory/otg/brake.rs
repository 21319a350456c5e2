//! The brake pre-phase: brings a joint whose current state violates, or will inevitably
//! violate, a limit back within the limits before the time-optimal profile starts.
//!
//! A state `(v, a)` is *safe* when `|a| ≤ a_max` and the velocity reached by ramping the
//! acceleration to zero with the full jerk, `v + a|a|/(2 j_max)`, lies within `±v_max`. From an
//! unsafe state no trajectory keeps every limit, so, as Ruckig does (Berscheid & Kröger 2021,
//! "Jerk-limited real-time trajectory generation with arbitrary target states", RSS, §V-D),
//! the joint first brakes with the full jerk against the offending motion and the reported
//! duration includes that phase. The rule, for the positive side (the negative side mirrors it):
//!
//! * **velocity brake** (`v > v_max`, or `a > 0` and `v + a²/(2j) > v_max`): jerk `−j` until the
//!   velocity comes back down to `max(v_max, (v_peak − v_max)/2)`, where `v_peak = v + a²/(2j)`
//!   (the second term only matters for an acceleration so large that it would overshoot far
//!   past the limit); if the acceleration reaches `−a_max` first, it is held there until the
//!   velocity is `max(v_max, −v_max + a_max²/(2j))`;
//! * **acceleration brake** (`a > a_max`): jerk `−j` until `a = a_max` (or a velocity brake if
//!   the velocity at `a = 0` would still exceed `v_max`); if the velocity is then below `−v_max`,
//!   `a_max` is held until the velocity is back within the limits.
//!
//! Every brake segment is shortened (velocity brake) or lengthened (acceleration brake) by
//! [`BRAKE_EPS`] so that the state after it is strictly inside the limits; durations agree with
//! Ruckig's to round-off.

/// Time margin of the brake segments (s), as Ruckig uses.
pub const BRAKE_EPS: f64 = 2.2e-14;

/// A brake phase: at most two segments `(duration, jerk)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Brake {
    /// The segments; a zero duration means the segment is absent.
    pub segments: [(f64, f64); 2],
}

impl Brake {
    /// Total duration of the brake (s).
    pub fn duration(&self) -> f64 {
        let d = self.segments[0].0.max(0.0) + self.segments[1].0.max(0.0);
        if d > 0.0 {
            d
        } else {
            0.0
        }
    }

    /// Whether there is no brake phase.
    pub fn is_none(&self) -> bool {
        self.duration() == 0.0
    }

    fn mirrored(self) -> Self {
        let [(t0, j0), (t1, j1)] = self.segments;
        Self {
            segments: [(t0, -j0), (t1, -j1)],
        }
    }
}

/// Velocity after a time `t` with jerk `j` from `(v, a)`.
fn v_after(v: f64, a: f64, j: f64, t: f64) -> f64 {
    v + t * (a + j * t / 2.0)
}

/// The brake for the state `(v, a)` under symmetric limits `v_max`, `a_max`, `j_max` (all > 0).
pub fn brake(v: f64, a: f64, v_max: f64, a_max: f64, j_max: f64) -> Brake {
    let stop_up = v + a * a / (2.0 * j_max);
    let stop_down = v - a * a / (2.0 * j_max);
    if a > a_max {
        acceleration_brake(v, a, v_max, a_max, j_max)
    } else if a < -a_max {
        acceleration_brake(-v, -a, v_max, a_max, j_max).mirrored()
    } else if (v > v_max && stop_down > -v_max) || (a > 0.0 && stop_up > v_max) {
        velocity_brake(v, a, v_max, a_max, j_max)
    } else if (v < -v_max && stop_up < v_max) || (a < 0.0 && stop_down < -v_max) {
        velocity_brake(-v, -a, v_max, a_max, j_max).mirrored()
    } else {
        Brake::default()
    }
}

/// Jerk `−j` against a velocity that is, or will be, above `v_max`.
fn velocity_brake(v: f64, a: f64, v_max: f64, a_max: f64, j: f64) -> Brake {
    // On the descending branch v(t) = v_peak − j (t − a/j)²/2: the times at which it reaches
    // v_max and the midpoint (v_peak − v_max)/2.
    let t_to_a_min = (a + a_max) / j;
    let t_to_v_max = a / j + (a * a + 2.0 * j * (v - v_max)).max(0.0).sqrt() / j;
    let t_to_v_mid = a / j + (a * a / 2.0 + j * (v + v_max)).max(0.0).sqrt() / j;
    let t_ramp = t_to_v_max.min(t_to_v_mid);
    if t_to_a_min < t_ramp {
        let v_at_a_min = v_after(v, a, -j, t_to_a_min);
        let hold_to_v_max = (v_at_a_min - v_max) / a_max;
        let hold_to_v_low = (v_at_a_min + v_max) / a_max - a_max / (2.0 * j);
        Brake {
            segments: [
                ((t_to_a_min - BRAKE_EPS).max(0.0), -j),
                (hold_to_v_max.min(hold_to_v_low).max(0.0), 0.0),
            ],
        }
    } else {
        Brake {
            segments: [((t_ramp - BRAKE_EPS).max(0.0), -j), (0.0, 0.0)],
        }
    }
}

/// Jerk `−j` from an acceleration above `a_max`.
fn acceleration_brake(v: f64, a: f64, v_max: f64, a_max: f64, j: f64) -> Brake {
    let t_to_a_max = (a - a_max) / j;
    let v_at_a_max = v_after(v, a, -j, t_to_a_max);
    let v_at_a_zero = v_after(v, a, -j, a / j);
    if v_at_a_zero > v_max {
        velocity_brake(v, a, v_max, a_max, j)
    } else if v_at_a_max < -v_max {
        let hold_to_v_min = -(v_at_a_max + v_max) / a_max;
        let hold_to_v_max = -a_max / (2.0 * j) - (v_at_a_max - v_max) / a_max;
        Brake {
            segments: [
                (t_to_a_max + BRAKE_EPS, -j),
                (hold_to_v_min.min((hold_to_v_max - BRAKE_EPS).max(0.0)), 0.0),
            ],
        }
    } else {
        Brake {
            segments: [(t_to_a_max + BRAKE_EPS, -j), (0.0, 0.0)],
        }
    }
}
