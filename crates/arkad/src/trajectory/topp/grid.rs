//! The geometric path `q(s)` and its derivatives `q′(s)`, `q″(s)` at the grid points.
//!
//! The path through waypoints `q_0 … q_{n−1}` puts waypoint `k` at `s_k = k/(n − 1)` unless
//! the caller gives the `s_k`, and interpolates each joint by the cubic spline in `s` with
//! natural end conditions (`q″ = 0` at both ends), as toppra's
//! `SplineInterpolator(ss, waypoints, bc_type="natural")` does. Clamped ends would make
//! `q′ = 0` there, where `q̇ = q′·ṡ` leaves `ṡ` unbounded and the problem is singular.

use super::super::spline::{CubicSpline, EndConditions};
use super::super::TimingLaw;
use crate::error::{Error, Result};

/// A joint-space path `q(s)`, `s ∈ [s_0, s_{n−1}]`: one natural cubic spline per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointPath {
    splines: Vec<CubicSpline>,
    start: f64,
    end: f64,
}

impl JointPath {
    /// The natural cubic spline through `waypoints` (`n ≥ 2` rows of one value per joint) at
    /// path positions `s` (strictly increasing, one per waypoint), or at `k/(n − 1)` when
    /// `s` is `None`.
    ///
    /// ```
    /// use arkad::trajectory::topp::JointPath;
    /// let path = JointPath::through_waypoints(&[vec![0.0, 1.0], vec![1.0, 0.0]], None).unwrap();
    /// assert_eq!(path.domain(), (0.0, 1.0));
    /// ```
    pub fn through_waypoints(waypoints: &[Vec<f64>], s: Option<&[f64]>) -> Result<Self> {
        let n = waypoints.len();
        if n < 2 {
            return Err(Error::invalid(
                "waypoints",
                format!("{n} given, at least two are needed"),
            ));
        }
        let dofs = waypoints[0].len();
        if dofs == 0 {
            return Err(Error::invalid("waypoints", "no joint values"));
        }
        for w in waypoints {
            crate::error::check_len("waypoint", w.len(), dofs)?;
        }
        let uniform: Vec<f64>;
        let s = match s {
            Some(s) => {
                crate::error::check_len("path positions s", s.len(), n)?;
                s
            }
            None => {
                uniform = (0..n).map(|k| k as f64 / (n - 1) as f64).collect();
                &uniform
            }
        };
        let mut column = vec![0.0; n];
        let mut splines = Vec::with_capacity(dofs);
        for j in 0..dofs {
            for (c, w) in column.iter_mut().zip(waypoints) {
                *c = w[j];
            }
            splines.push(CubicSpline::new(s, &column, EndConditions::Natural)?);
        }
        Ok(Self {
            splines,
            start: s[0],
            end: s[n - 1],
        })
    }

    /// Number of joints.
    pub fn dofs(&self) -> usize {
        self.splines.len()
    }

    /// The path interval `(s_0, s_{n−1})`.
    pub fn domain(&self) -> (f64, f64) {
        (self.start, self.end)
    }

    /// Writes `q(s)`, `q′(s)` and `q″(s)` (each of [`Self::dofs`] values); `s` is clamped to
    /// the domain.
    pub fn eval_into(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        for (j, spline) in self.splines.iter().enumerate() {
            let p = spline.eval(s);
            q[j] = p.q;
            dq[j] = p.qd;
            ddq[j] = p.qdd;
        }
    }
}

/// The uniform grid `s_i = s_0 + i·(s_end − s_0)/N`, `i = 0 … N`, and the path and its
/// derivatives there (row-major, one row of `dofs` values per grid point).
#[derive(Clone, Debug, Default)]
pub(crate) struct PathGrid {
    /// Grid positions `s_i` (N + 1).
    pub s: Vec<f64>,
    /// `q(s_i)`.
    pub q: Vec<f64>,
    /// `q′(s_i)`.
    pub dq: Vec<f64>,
    /// `q″(s_i)`.
    pub ddq: Vec<f64>,
    /// Joints per row.
    pub dofs: usize,
}

impl PathGrid {
    /// Resizes for `intervals + 1` grid points of `dofs` joints (allocates only on growth).
    pub fn resize(&mut self, dofs: usize, intervals: usize) {
        let points = intervals + 1;
        self.dofs = dofs;
        self.s.resize(points, 0.0);
        for v in [&mut self.q, &mut self.dq, &mut self.ddq] {
            v.resize(points * dofs, 0.0);
        }
    }

    /// Fills the grid from `path` (sized by [`Self::resize`] first). The positions are
    /// computed as `s_0 + i·Δ` with the last one set to `s_end` exactly, so that rounding
    /// never leaves the path's domain.
    pub fn fill(&mut self, path: &JointPath) {
        let (start, end) = path.domain();
        let n = self.s.len() - 1;
        let step = (end - start) / n as f64;
        let d = self.dofs;
        for i in 0..=n {
            let s = if i == n { end } else { start + i as f64 * step };
            self.s[i] = s;
            let r = i * d..(i + 1) * d;
            path.eval_into(
                s,
                &mut self.q[r.clone()],
                &mut self.dq[r.clone()],
                &mut self.ddq[r],
            );
        }
    }

    /// The rows of grid point `i`: `(q, q′, q″)`.
    pub fn point(&self, i: usize) -> (&[f64], &[f64], &[f64]) {
        let r = i * self.dofs..(i + 1) * self.dofs;
        (&self.q[r.clone()], &self.dq[r.clone()], &self.ddq[r])
    }
}
