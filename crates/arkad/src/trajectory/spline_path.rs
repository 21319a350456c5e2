//! Spline path through points `P₀ … P_N` with 5th-order polynomial segments (B&M §4.5 and
//! §8.5; Siciliano et al. 2009, §4.3), numerically re-parametrised by arc length.
//!
//! The curve is built in the chord-length parameter `u` (`u₀ = 0`, `u_{k+1} = u_k + h_k`,
//! `h_k = ‖P_{k+1} − P_k‖`). At the knots the first and second derivatives are estimated by the
//! chord-length-weighted rule: with chord directions `d_k = (P_k − P_{k−1})/h_{k−1}`,
//!
//! ```text
//! t_k = (h_k d_k + h_{k−1} d_{k+1}) / (h_{k−1} + h_k)        (interior knots)
//! a_k = (h_k (t_k − t_{k−1})/h_{k−1} + h_{k−1} (t_{k+1} − t_k)/h_k) / (h_{k−1} + h_k)
//! ```
//!
//! with one-sided rules at the ends (`t₀ = d₁`, `a₀ = (t₁ − t₀)/h₀`, and mirrored). Each
//! segment is the quintic Hermite polynomial meeting `P`, `t`, `a` at both ends (so the path is
//! C² in `u`). The arc length `s(u) = ∫‖p′(u)‖du` is integrated by 5-point Gauss–Legendre on 16
//! sub-intervals per segment and inverted by Newton's method; then
//! `dp/ds = p′/‖p′‖`, `d²p/ds² = (p″ − (t·p″) t)/‖p′‖²`.

use nalgebra::Vector3;

use super::path::{check_point, Path, PathPoint};
use crate::error::{Error, Result};

const SUB: usize = 16;
const GL_X: [f64; 5] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683_1,
    0.0,
    0.538_469_310_105_683_1,
    0.906_179_845_938_664,
];
const GL_W: [f64; 5] = [
    0.236_926_885_056_189_1,
    0.478_628_670_499_366_5,
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_5,
    0.236_926_885_056_189_1,
];

/// A quintic spline path.
#[derive(Clone, Debug, PartialEq)]
pub struct SplinePath {
    /// Per segment: chord length and coefficients in `τ ∈ [0, 1]` (lowest first).
    h: Vec<f64>,
    c: Vec<[Vector3<f64>; 6]>,
    /// Arc length at the sub-interval nodes, `SUB + 1` per segment.
    s_nodes: Vec<f64>,
    length: f64,
}

impl SplinePath {
    /// Through `points` (at least two; consecutive points distinct).
    pub fn through(points: &[Vector3<f64>]) -> Result<Self> {
        if points.len() < 2 {
            return Err(Error::invalid(
                "spline path",
                "at least two points are needed",
            ));
        }
        for p in points {
            check_point("spline path point", p)?;
        }
        let n = points.len();
        let h: Vec<f64> = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
        if let Some(k) = h.iter().position(|&x| !(x > 0.0)) {
            return Err(Error::invalid(
                "spline path",
                format!("points {} and {} coincide", k + 1, k + 2),
            ));
        }
        let d: Vec<Vector3<f64>> = (0..n - 1)
            .map(|k| (points[k + 1] - points[k]) / h[k])
            .collect();
        let mut t = vec![Vector3::zeros(); n];
        t[0] = d[0];
        t[n - 1] = d[n - 2];
        for k in 1..n - 1 {
            t[k] = (h[k] * d[k - 1] + h[k - 1] * d[k]) / (h[k - 1] + h[k]);
        }
        let mut a = vec![Vector3::zeros(); n];
        if n > 2 {
            a[0] = (t[1] - t[0]) / h[0];
            a[n - 1] = (t[n - 1] - t[n - 2]) / h[n - 2];
            for k in 1..n - 1 {
                a[k] = (h[k] * (t[k] - t[k - 1]) / h[k - 1] + h[k - 1] * (t[k + 1] - t[k]) / h[k])
                    / (h[k - 1] + h[k]);
            }
        }
        let mut c = Vec::with_capacity(n - 1);
        for k in 0..n - 1 {
            let hk = h[k];
            let c0 = points[k];
            let c1 = hk * t[k];
            let c2 = 0.5 * hk * hk * a[k];
            let pp = points[k + 1] - c0 - c1 - c2;
            let vv = hk * t[k + 1] - c1 - 2.0 * c2;
            let aa = hk * hk * a[k + 1] - 2.0 * c2;
            c.push([
                c0,
                c1,
                c2,
                10.0 * pp - 4.0 * vv + 0.5 * aa,
                -15.0 * pp + 7.0 * vv - aa,
                6.0 * pp - 3.0 * vv + 0.5 * aa,
            ]);
        }
        let mut path = Self {
            h,
            c,
            s_nodes: Vec::with_capacity((n - 1) * (SUB + 1)),
            length: 0.0,
        };
        let mut s = 0.0;
        for k in 0..n - 1 {
            path.s_nodes.push(s);
            for j in 0..SUB {
                s += path.arc(k, j as f64 / SUB as f64, (j + 1) as f64 / SUB as f64);
                path.s_nodes.push(s);
            }
        }
        path.length = s;
        Ok(path)
    }

    /// `p`, `dp/du`, `d²p/du²` on segment `k` at `τ`.
    fn local(&self, k: usize, tau: f64) -> [Vector3<f64>; 3] {
        let c = &self.c[k];
        let h = self.h[k];
        let p = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
        let dp =
            c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
        let ddp = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
        [p, dp / h, ddp / (h * h)]
    }

    /// Arc length of segment `k` between `τ = a` and `τ = b` (Gauss–Legendre, 5 points).
    fn arc(&self, k: usize, a: f64, b: f64) -> f64 {
        let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
        let sum: f64 = GL_X
            .iter()
            .zip(GL_W)
            .map(|(x, w)| w * self.local(k, m + r * x)[1].norm())
            .sum();
        sum * r * self.h[k]
    }

    /// The segment and `τ` at arc length `s`.
    fn locate(&self, s: f64) -> (usize, f64) {
        let s = s.clamp(0.0, self.length);
        let i = match self.s_nodes.binary_search_by(|x| x.total_cmp(&s)) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        };
        let i = i.min(self.s_nodes.len() - 2);
        let (k, j) = (i / (SUB + 1), i % (SUB + 1));
        let (k, j) = if j == SUB { (k, SUB - 1) } else { (k, j) };
        let (k, j) = if k >= self.c.len() {
            (self.c.len() - 1, SUB - 1)
        } else {
            (k, j)
        };
        let tau0 = j as f64 / SUB as f64;
        let s0 = self.s_nodes[k * (SUB + 1) + j];
        let mut tau = tau0 + (s - s0) / (self.local(k, tau0)[1].norm() * self.h[k]);
        for _ in 0..20 {
            let f = s0 + self.arc(k, tau0, tau) - s;
            let step = f / (self.local(k, tau)[1].norm() * self.h[k]);
            tau -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        (k, tau.clamp(0.0, 1.0))
    }
}

impl Path for SplinePath {
    fn length(&self) -> f64 {
        self.length
    }

    fn at(&self, s: f64) -> PathPoint {
        let (k, tau) = self.locate(s);
        let [p, d1, d2] = self.local(k, tau);
        let v = d1.norm();
        let t = d1 / v;
        PathPoint {
            p,
            dp: t,
            ddp: (d2 - t.dot(&d2) * t) / (v * v),
        }
    }
}
