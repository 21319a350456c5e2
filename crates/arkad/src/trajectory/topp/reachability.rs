//! Reachability analysis: the backward pass of controllable sets and the greedy forward pass
//! (Pham & Pham 2018, §IV–V, Algorithm 1).
//!
//! With `x_i = ṡ²(s_i)`, `u_i = s̈` on `[s_i, s_{i+1}]` and `Δ_i = s_{i+1} − s_i`, constant
//! path acceleration gives
//!
//! ```text
//! (R1) x_{i+1} = x_i + 2·Δ_i·u_i
//! (R2) K_N = {ṡ_end²}
//!      K_i = { x ∈ [0, x̄_i] : ∃u, (u, x) ∈ Ω_i and x + 2Δ_i·u ∈ K_{i+1} }   i = N−1 … 0
//! (R3) x_0 = ṡ_start²,  u_i = max { u : (u, x_i) ∈ Ω_i, x_i + 2Δ_i·u ∈ K_{i+1} },
//!      x_{i+1} by (R1)
//! ```
//!
//! where `Ω_i` is the polygon of grid point i's constraints and `x̄_i` its velocity bound.
//! Each `K_i` is an interval (the projection of a polygon, [`x_range`]); the forward pass is
//! then greedy and time-optimal, and never gets stuck because every `x_{i+1}` it reaches is
//! controllable.

use super::lp2::{u_range, x_range, HalfPlane};
use super::{InfeasibleCause, StepMargin};

/// Rounding forgiven in the forward step, relative to the control's magnitude: the polygon
/// corner found by the backward pass may miss the forward step's interval by a few ulps.
const FORWARD_ROUNDING: f64 = 1e-9;

/// toppra 0.6.10's lowering of each forward step: `x_{i+1} ← max(x − 1e-8, 0.9999·x)`.
const TOPPRA_TINY: f64 = 1e-8;
/// The relative part of toppra's lowering.
const TOPPRA_RELATIVE: f64 = 0.9999;

/// Inputs and outputs of the two passes, sized `N + 1` (per grid point).
pub(crate) struct Passes<'a> {
    /// Each grid point's half-planes; two rows are pushed and popped for the window of (R2).
    pub rows: &'a mut [Vec<HalfPlane>],
    /// `x̄_i`.
    pub x_hi: &'a [f64],
    /// Grid positions.
    pub s: &'a [f64],
    /// Controllable sets (lower, upper).
    pub k_lo: &'a mut [f64],
    /// Upper ends of the controllable sets.
    pub k_hi: &'a mut [f64],
    /// The forward pass's `x_i`.
    pub x: &'a mut [f64],
}

/// Pushes the window `lo ≤ x + 2Δ·u ≤ hi` onto `rows`.
#[inline]
fn push_window(rows: &mut Vec<HalfPlane>, delta: f64, lo: f64, hi: f64) {
    rows.push(HalfPlane {
        a: 2.0 * delta,
        b: 1.0,
        g: hi,
    });
    rows.push(HalfPlane {
        a: -2.0 * delta,
        b: -1.0,
        g: -lo,
    });
}

impl Passes<'_> {
    /// (R2), from the end. On failure, the grid point and why.
    pub fn backward(&mut self, x_end: f64) -> Result<(), (usize, InfeasibleCause)> {
        let n = self.s.len() - 1;
        // The end state must be admissible at the last point itself.
        match x_range(&self.rows[n], 0.0, self.x_hi[n]) {
            Some((lo, hi)) if lo <= x_end && x_end <= hi => {}
            Some(_) => return Err((n, InfeasibleCause::EndVelocity)),
            None => return Err((self.first_inadmissible(n), InfeasibleCause::Uncontrollable)),
        }
        self.k_lo[n] = x_end;
        self.k_hi[n] = x_end;
        for i in (0..n).rev() {
            let delta = self.s[i + 1] - self.s[i];
            let rows = &mut self.rows[i];
            push_window(rows, delta, self.k_lo[i + 1], self.k_hi[i + 1]);
            let k = x_range(rows, 0.0, self.x_hi[i]);
            rows.truncate(rows.len() - 2);
            match k {
                Some((lo, hi)) => {
                    self.k_lo[i] = lo.max(0.0);
                    self.k_hi[i] = hi;
                }
                None => return Err((self.first_inadmissible(i), InfeasibleCause::Uncontrollable)),
            }
        }
        Ok(())
    }

    /// After a backward failure at `i`: the first grid point whose own constraints admit no
    /// state at all (the robot can neither move nor stay there), else `i`.
    fn first_inadmissible(&self, i: usize) -> usize {
        (0..=i)
            .find(|&j| x_range(&self.rows[j], 0.0, self.x_hi[j]).is_none())
            .unwrap_or(i)
    }

    /// (R3), with toppra's step lowering when `margin` asks for it.
    pub fn forward(
        &mut self,
        x_start: f64,
        margin: StepMargin,
    ) -> Result<(), (usize, InfeasibleCause)> {
        let n = self.s.len() - 1;
        let tol = FORWARD_ROUNDING * self.k_hi[0].max(1.0);
        if x_start < self.k_lo[0] - tol || x_start > self.k_hi[0] + tol {
            return Err((0, InfeasibleCause::StartVelocity));
        }
        self.x[0] = x_start.clamp(self.k_lo[0], self.k_hi[0]);
        for i in 0..n {
            let delta = self.s[i + 1] - self.s[i];
            let (lo, hi) = (self.k_lo[i + 1], self.k_hi[i + 1]);
            let rows = &mut self.rows[i];
            push_window(rows, delta, lo, hi);
            let range = u_range(rows, self.x[i]);
            rows.truncate(rows.len() - 2);
            let u = match range {
                Some((u_lo, u_hi))
                    if u_hi.is_finite() && u_lo <= u_hi + FORWARD_ROUNDING * (1.0 + u_hi.abs()) =>
                {
                    u_hi
                }
                _ => return Err((i, InfeasibleCause::Uncontrollable)),
            };
            let mut next = self.x[i] + 2.0 * delta * u;
            if margin == StepMargin::Toppra {
                next = (next - TOPPRA_TINY).max(TOPPRA_RELATIVE * next);
            }
            self.x[i + 1] = next.clamp(lo, hi);
            if self.x[i] == 0.0 && self.x[i + 1] == 0.0 {
                return Err((i, InfeasibleCause::Stalls));
            }
        }
        Ok(())
    }
}
