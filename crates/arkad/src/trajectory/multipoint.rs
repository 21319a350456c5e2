//! Multi-point trajectories of cubic segments with velocities at the via points, either
//! imposed or computed (Siciliano et al. 2009, §4.2.2, eq. 4.20–4.23; B&M §4.2).
//!
//! Each interval `[t_k, t_{k+1}]` is a cubic meeting the positions and velocities at its ends
//! (so the trajectory is C¹, not C²: the acceleration jumps at the via points). The
//! **computed** velocities follow the heuristic rule: with the segment slopes
//! `v̄_k = (q_k − q_{k−1})/(t_k − t_{k−1})`, `q̇_k = 0` when `v̄_k` and `v̄_{k+1}` differ in sign,
//! else `(v̄_k + v̄_{k+1})/2`; the end velocities are given.

use super::polynomial::{PolyKind, Polynomial};
use super::spline::check_times;
use super::{check_finite1, Point, TimingLaw};
use crate::error::{check_finite, check_len, Result};

/// Cubic segments of one coordinate through via points.
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSegments {
    t: Vec<f64>,
    velocities: Vec<f64>,
    segments: Vec<Polynomial>,
}

/// The via-point velocities of the heuristic rule, `v0`, `v1` at the ends.
pub fn computed_velocities(t: &[f64], q: &[f64], v0: f64, v1: f64) -> Result<Vec<f64>> {
    check_times(t)?;
    check_len("positions", q.len(), t.len())?;
    let n = t.len();
    let slope = |k: usize| (q[k] - q[k - 1]) / (t[k] - t[k - 1]);
    let mut v = vec![0.0; n];
    v[0] = v0;
    v[n - 1] = v1;
    for k in 1..n - 1 {
        let (a, b) = (slope(k), slope(k + 1));
        v[k] = if a.signum() != b.signum() || a == 0.0 || b == 0.0 {
            0.0
        } else {
            0.5 * (a + b)
        };
    }
    Ok(v)
}

impl CubicSegments {
    /// Through `(t_k, q_k)` with imposed velocities `v_k` at every point.
    pub fn with_velocities(t: &[f64], q: &[f64], v: &[f64]) -> Result<Self> {
        check_times(t)?;
        check_len("positions", q.len(), t.len())?;
        check_len("velocities", v.len(), t.len())?;
        check_finite("positions", q)?;
        check_finite("velocities", v)?;
        let mut segments = Vec::with_capacity(t.len() - 1);
        for k in 0..t.len() - 1 {
            let p = |i: usize| Point {
                q: q[i],
                qd: v[i],
                ..Point::default()
            };
            segments.push(Polynomial::new(
                PolyKind::Cubic,
                p(k),
                p(k + 1),
                t[k + 1] - t[k],
            )?);
        }
        Ok(Self {
            t: t.to_vec(),
            velocities: v.to_vec(),
            segments,
        })
    }

    /// Through `(t_k, q_k)` with the computed via-point velocities and end velocities `v0`, `v1`.
    pub fn with_computed_velocities(t: &[f64], q: &[f64], v0: f64, v1: f64) -> Result<Self> {
        check_finite1("v0", v0)?;
        check_finite1("v1", v1)?;
        let v = computed_velocities(t, q, v0, v1)?;
        let segments = Self::with_velocities(t, q, &v)?;
        super::check_representable(&segments, t, "positions")?;
        Ok(segments)
    }

    /// The velocities at the points.
    pub fn velocities(&self) -> &[f64] {
        &self.velocities
    }
}

impl TimingLaw for CubicSegments {
    fn duration(&self) -> f64 {
        self.t[self.t.len() - 1] - self.t[0]
    }

    /// `t` is absolute (the knots' clock), clamped to `[t_0, t_N]`.
    fn eval(&self, t: f64) -> Point {
        let n = self.t.len();
        let t = t.clamp(self.t[0], self.t[n - 1]);
        let k = match self.t.binary_search_by(|x| x.total_cmp(&t)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i.saturating_sub(1).min(n - 2),
        };
        self.segments[k].eval(t - self.t[k])
    }
}
