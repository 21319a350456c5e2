//! Piecewise-cubic motion of one coordinate: segments of constant jerk, each with its own
//! start acceleration (so a trapezoidal law, whose acceleration steps, fits as well as a
//! double-S law, whose acceleration is continuous).
//!
//! On a segment starting at time `t_k` in the state `(q, q̇, q̈)` with jerk `j`, after
//! `τ = t − t_k` (exact Taylor series of a cubic):
//! `q(τ) = q + q̇τ + q̈τ²/2 + jτ³/6`, `q̇(τ) = q̇ + q̈τ + jτ²/2`, `q̈(τ) = q̈ + jτ`.

use super::{Point, TimingLaw};

/// The most segments of one law: two seven-segment transitions of B&M §3.4 never need more
/// than three segments each, plus a cruise.
pub const MAX_PIECES: usize = 8;

/// A piecewise-cubic law; allocates nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piecewise {
    n: usize,
    t0: [f64; MAX_PIECES],
    q: [f64; MAX_PIECES],
    qd: [f64; MAX_PIECES],
    qdd: [f64; MAX_PIECES],
    j: [f64; MAX_PIECES],
    duration: f64,
    /// Position and velocity at the current end.
    end: [f64; 2],
    /// Acceleration at the end of the last segment.
    end_acc: f64,
}

impl Piecewise {
    /// An empty law at `q` moving with velocity `qd` (no segment yet, zero duration).
    pub fn new(q: f64, qd: f64) -> Self {
        Self {
            n: 0,
            t0: [0.0; MAX_PIECES],
            q: [0.0; MAX_PIECES],
            qd: [0.0; MAX_PIECES],
            qdd: [0.0; MAX_PIECES],
            j: [0.0; MAX_PIECES],
            duration: 0.0,
            end: [q, qd],
            end_acc: 0.0,
        }
    }

    /// Appends a segment lasting `tau` that starts with acceleration `acc` and has jerk `jerk`
    /// (ignored when `tau ≤ 0`). Position and velocity continue from the previous end.
    ///
    /// # Panics
    /// With more than [`MAX_PIECES`] segments (a bug in the caller, never input-dependent).
    pub fn push(&mut self, tau: f64, acc: f64, jerk: f64) {
        if !(tau > 0.0) {
            return;
        }
        assert!(self.n < MAX_PIECES, "Piecewise: too many segments");
        let k = self.n;
        let [q, qd] = self.end;
        self.t0[k] = self.duration;
        self.q[k] = q;
        self.qd[k] = qd;
        self.qdd[k] = acc;
        self.j[k] = jerk;
        self.end = [
            q + tau * (qd + tau * (acc / 2.0 + tau * jerk / 6.0)),
            qd + tau * (acc + tau * jerk / 2.0),
        ];
        self.end_acc = acc + tau * jerk;
        self.duration += tau;
        self.n += 1;
    }

    /// Sets the final position and velocity to their exact values (removing the round-off
    /// accumulated over the segments; the caller knows them).
    pub fn set_end(&mut self, q: f64, qd: f64) {
        self.end = [q, qd];
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.n
    }

    /// The same law mirrored: `q ↦ 2c − q` around `c` (every derivative changes sign).
    pub fn mirrored(&self, c: f64) -> Self {
        let mut m = *self;
        for k in 0..self.n {
            m.q[k] = 2.0 * c - self.q[k];
            m.qd[k] = -self.qd[k];
            m.qdd[k] = -self.qdd[k];
            m.j[k] = -self.j[k];
        }
        m.end = [2.0 * c - self.end[0], -self.end[1]];
        m.end_acc = -self.end_acc;
        m
    }
}

impl TimingLaw for Piecewise {
    fn duration(&self) -> f64 {
        self.duration
    }

    /// Before 0 the start state, after `T` the end state with zero acceleration (the law's
    /// boundary velocity continues: `q = q(T) + q̇(T)(t − T)`).
    fn eval(&self, t: f64) -> Point {
        if self.n == 0 || t >= self.duration {
            let dt = (t - self.duration).max(0.0);
            return Point {
                q: self.end[0] + self.end[1] * dt,
                qd: self.end[1],
                qdd: 0.0,
                qddd: 0.0,
            };
        }
        let t = t.max(0.0);
        // Last segment starting at or before t (at most MAX_PIECES, a linear scan is fastest).
        let mut k = 0;
        while k + 1 < self.n && self.t0[k + 1] <= t {
            k += 1;
        }
        let tau = t - self.t0[k];
        let (q, qd, a, j) = (self.q[k], self.qd[k], self.qdd[k], self.j[k]);
        Point {
            q: q + tau * (qd + tau * (a / 2.0 + tau * j / 6.0)),
            qd: qd + tau * (a + tau * j / 2.0),
            qdd: a + tau * j,
            qddd: j,
        }
    }
}
