//! The bounded damped-least-squares step: a strictly convex quadratic program with box
//! constraints, solved exactly by a primal active-set method.
//!
//! ```text
//! minimise ½·xᵀH·x − gᵀx   subject to   l ≤ x ≤ u,   with l ≤ 0 ≤ u and H ≻ 0
//! ```
//!
//! For the damped-least-squares step `H = J_eᵀK·J_e + μI`, `g = J_eᵀK·e`, `l = q_min − q`,
//! `u = q_max − q`: the minimiser is the best Levenberg-Marquardt step that keeps the next
//! iterate inside the joint limits. Method: Nocedal & Wright, *Numerical Optimization*, 2nd ed.
//! 2006, Algorithm 16.3, specialised to bounds — the working set holds the joints fixed at a
//! bound; each iteration solves the equality-constrained problem on the free joints (a Cholesky
//! solve of the free block of H), steps to it or to the first bound in the way (which joins the
//! working set), and at a stationary point releases the bound whose multiplier `(H·x − g)_i` has
//! the wrong sign. The start `x = 0` is feasible; termination is finite (each working set is
//! visited once while the objective decreases strictly), capped at `4n` iterations.
//!
//! A dedicated solver rather than a general one (such as Clarabel, an interior-point method):
//! the problems have n ≤ a dozen variables and only bounds, the active-set method is exact
//! (no interior tolerance), needs no factorisation set-up per call, and works in buffers
//! allocated once — a general conic solver would cost more than the rest of the IK iteration.

use nalgebra::{DMatrix, DVector};

/// Workspace of the bounded QP for n variables.
#[derive(Debug, Clone)]
pub(crate) struct BoxQp {
    n: usize,
    /// Per variable: 0 free, −1 at its lower bound, +1 at its upper bound.
    state: Vec<i8>,
    free: Vec<usize>,
    chol: Vec<f64>,
    rhs: Vec<f64>,
}

impl BoxQp {
    /// A workspace for `n` variables.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            state: vec![0; n],
            free: Vec::with_capacity(n),
            chol: vec![0.0; n * n],
            rhs: vec![0.0; n],
        }
    }

    /// Solves the QP of the module docs into `x` (length n); returns the number of active-set
    /// iterations. `h` must be symmetric positive definite; `lower ≤ 0 ≤ upper` (infinite
    /// bounds allowed). Allocates nothing.
    pub fn solve(
        &mut self,
        h: &DMatrix<f64>,
        g: &DVector<f64>,
        lower: &DVector<f64>,
        upper: &DVector<f64>,
        x: &mut DVector<f64>,
    ) -> usize {
        let n = self.n;
        debug_assert!(h.nrows() == n && g.len() == n && x.len() == n);
        x.fill(0.0);
        for i in 0..n {
            self.state[i] = if lower[i] >= 0.0 && g[i] < 0.0 {
                -1
            } else if upper[i] <= 0.0 && g[i] > 0.0 {
                1
            } else {
                0
            };
            x[i] = match self.state[i] {
                -1 => lower[i],
                1 => upper[i],
                _ => 0.0,
            };
        }
        if self.state.iter().all(|&s| s == 0) && self.unconstrained_inside(h, g, lower, upper, x) {
            return 1;
        }
        for it in 0..4 * n.max(1) {
            // Equality-constrained minimiser on the free set: H_FF·x_F = g_F − H_FW·x_W.
            self.free.clear();
            self.free.extend((0..n).filter(|&i| self.state[i] == 0));
            let k = self.free.len();
            for (a, &i) in self.free.iter().enumerate() {
                let mut r = g[i];
                for j in 0..n {
                    if self.state[j] != 0 {
                        r -= h[(i, j)] * x[j];
                    }
                }
                self.rhs[a] = r;
                for (b, &j) in self.free.iter().enumerate() {
                    self.chol[a * k + b] = h[(i, j)];
                }
            }
            if !cholesky_solve(&mut self.chol[..k * k], k, &mut self.rhs[..k]) {
                return it;
            }
            // Step towards it, stopping at the first bound in the way.
            let mut alpha = 1.0;
            let mut blocking = None;
            for (a, &i) in self.free.iter().enumerate() {
                let p = self.rhs[a] - x[i];
                if p < 0.0 && self.rhs[a] < lower[i] {
                    let t = (lower[i] - x[i]) / p;
                    if t < alpha {
                        alpha = t;
                        blocking = Some((i, -1));
                    }
                } else if p > 0.0 && self.rhs[a] > upper[i] {
                    let t = (upper[i] - x[i]) / p;
                    if t < alpha {
                        alpha = t;
                        blocking = Some((i, 1));
                    }
                }
            }
            for (a, &i) in self.free.iter().enumerate() {
                x[i] += alpha.max(0.0) * (self.rhs[a] - x[i]);
            }
            if let Some((i, side)) = blocking {
                self.state[i] = side;
                x[i] = if side < 0 { lower[i] } else { upper[i] };
                continue;
            }
            // Stationary on this working set: release the worst multiplier of the wrong sign.
            let mut worst = 0.0;
            let mut release = None;
            for i in 0..n {
                if self.state[i] == 0 {
                    continue;
                }
                let lambda = h.row(i).dot(&x.transpose()) - g[i];
                let wrong = if self.state[i] < 0 { -lambda } else { lambda };
                if wrong > worst {
                    worst = wrong;
                    release = Some(i);
                }
            }
            match release {
                Some(i) if worst > 1e-14 * (1.0 + g.amax()) => self.state[i] = 0,
                _ => return it + 1,
            }
        }
        4 * n.max(1)
    }

    /// The fast path of most damped-least-squares steps: the unconstrained minimiser `H⁻¹g`
    /// (one Cholesky solve of the whole matrix, no index lists) into `x` when it lies inside
    /// the bounds — then it is the QP's solution; false (x untouched) otherwise.
    fn unconstrained_inside(
        &mut self,
        h: &DMatrix<f64>,
        g: &DVector<f64>,
        lower: &DVector<f64>,
        upper: &DVector<f64>,
        x: &mut DVector<f64>,
    ) -> bool {
        let n = self.n;
        // H is symmetric, so its column-major storage is also its row-major one.
        self.chol.copy_from_slice(h.as_slice());
        self.rhs.copy_from_slice(g.as_slice());
        if !cholesky_solve(&mut self.chol, n, &mut self.rhs) {
            return false;
        }
        let inside = self
            .rhs
            .iter()
            .zip(lower.iter().zip(upper.iter()))
            .all(|(v, (lo, hi))| (lo..=hi).contains(&v));
        if inside {
            x.copy_from_slice(&self.rhs);
        }
        inside
    }
}

/// Solves `A·x = b` in place for a symmetric positive definite k × k matrix (row-major in
/// `a`, overwritten by its Cholesky factor); false when A is not positive definite.
fn cholesky_solve(a: &mut [f64], k: usize, b: &mut [f64]) -> bool {
    for j in 0..k {
        let mut d = a[j * k + j];
        for p in 0..j {
            d -= a[j * k + p] * a[j * k + p];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        a[j * k + j] = d;
        for i in j + 1..k {
            let mut s = a[i * k + j];
            for p in 0..j {
                s -= a[i * k + p] * a[j * k + p];
            }
            a[i * k + j] = s / d;
        }
    }
    for i in 0..k {
        let mut s = b[i];
        for p in 0..i {
            s -= a[i * k + p] * b[p];
        }
        b[i] = s / a[i * k + i];
    }
    for i in (0..k).rev() {
        let mut s = b[i];
        for p in i + 1..k {
            s -= a[p * k + i] * b[p];
        }
        b[i] = s / a[i * k + i];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force over the 3ⁿ face combinations for a tiny problem.
    fn brute(h: &DMatrix<f64>, g: &DVector<f64>, l: &DVector<f64>, u: &DVector<f64>) -> f64 {
        let n = g.len();
        let mut best = f64::INFINITY;
        for code in 0..3usize.pow(n as u32) {
            let mut c = code;
            let state: Vec<i8> = (0..n)
                .map(|_| {
                    let s = (c % 3) as i8 - 1;
                    c /= 3;
                    s
                })
                .collect();
            let free: Vec<usize> = (0..n).filter(|&i| state[i] == 0).collect();
            let mut x = DVector::from_fn(n, |i, _| match state[i] {
                -1 => l[i],
                1 => u[i],
                _ => 0.0,
            });
            if !free.is_empty() {
                let hf = DMatrix::from_fn(free.len(), free.len(), |a, b| h[(free[a], free[b])]);
                let rf = DVector::from_fn(free.len(), |a, _| {
                    g[free[a]]
                        - (0..n)
                            .filter(|&j| state[j] != 0)
                            .map(|j| h[(free[a], j)] * x[j])
                            .sum::<f64>()
                });
                let xf = hf.cholesky().unwrap().solve(&rf);
                for (a, &i) in free.iter().enumerate() {
                    x[i] = xf[a];
                }
            }
            if (0..n).all(|i| x[i] >= l[i] - 1e-12 && x[i] <= u[i] + 1e-12) {
                let f = 0.5 * x.dot(&(h * &x)) - g.dot(&x);
                best = best.min(f);
            }
        }
        best
    }

    #[test]
    fn matches_brute_force() {
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut qp = BoxQp::new(4);
        for _ in 0..200 {
            let a = DMatrix::from_fn(6, 4, |_, _| rnd());
            let h = a.transpose() * &a + DMatrix::identity(4, 4) * 0.01;
            let g = DVector::from_fn(4, |_, _| 3.0 * rnd());
            let l = DVector::from_fn(4, |_, _| -rnd().abs());
            let u = DVector::from_fn(4, |_, _| rnd().abs());
            let mut x = DVector::zeros(4);
            qp.solve(&h, &g, &l, &u, &mut x);
            assert!((0..4).all(|i| x[i] >= l[i] - 1e-12 && x[i] <= u[i] + 1e-12));
            let f = 0.5 * x.dot(&(&h * &x)) - g.dot(&x);
            let best = brute(&h, &g, &l, &u);
            assert!(
                (f - best).abs() <= 1e-9 * (1.0 + best.abs()),
                "{f} vs {best}"
            );
        }
    }
}
