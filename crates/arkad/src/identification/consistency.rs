//! Physically consistent parameters: a convex least-squares problem over the standard
//! parameters with one linear matrix inequality per body.
//!
//! ```text
//! minimise   ‖A·π − b‖² + δ²·‖π − π_ref‖²
//! subject to J_i(π) ⪰ 0,  m_i ≥ m_min          (every body: PSD pseudo-inertia, positive mass)
//!            Ia ≥ 0, Fv ≥ 0, Fcp ≥ 0, Fcn ≤ 0  (every drive: no negative inertia, dissipative friction)
//! ```
//!
//! `J_i` is the pseudo-inertia ([`pseudo_inertia`](super::params::pseudo_inertia)), linear in π,
//! so this is a semidefinite program (Wensing, Kim & Slotine 2017, IEEE RA-L 3(1), §IV). The
//! small `δ` picks, among the parameters that fit equally well (the null space of the base
//! parameters), the ones closest to `π_ref`.
//!
//! It is solved by the log-barrier interior-point method (Boyd & Vandenberghe 2004, *Convex
//! Optimization*, §11.3, with the generalised-inequality barrier `−log det J` of §11.6):
//!
//! ```text
//! for t = 1, μ, μ², …  until  m/t·f₀ ≤ ε·f(π):     (m = 4 per body + 1 per linear bound)
//!     minimise  t·f(π)/f₀ − Σ log det J_i(π) − Σ log s_k(π)   by Newton's method from the last point
//!     ∂/∂π_k (−log det J) = −tr(J⁻¹E_k),   ∂²/∂π_k∂π_l = tr(J⁻¹E_k·J⁻¹E_l)      (E_k = ∂J/∂π_k)
//! ```
//!
//! with a backtracking line search that keeps every `J_i` positive definite. The suboptimality
//! of the result is at most `m/t·f₀` (`f₀` the unconstrained minimum, or 10⁻⁸‖b‖² if that is
//! smaller), so the loop ends with `f` within a relative ε of its constrained minimum. A dense solver
//! suffices: the problems have at most a few hundred variables and 4×4 blocks.

use nalgebra::{DMatrix, DVector, Matrix4};

use super::params::{
    parameters_from_pseudo_inertia, pseudo_inertia, pseudo_inertia_min_eigenvalue, ParameterSet,
    DRIVE_PARAMETERS, LINK_PARAMETERS,
};
use crate::error::{check_len, Error, Result};

/// Relative accuracy of the objective at which the barrier method stops (default of
/// [`ConsistencySettings::tolerance`]).
pub const BARRIER_TOLERANCE: f64 = 1e-10;
/// A body is consistent when `m > 0` and `λ_min(J) ≥ −CONSISTENCY_TOLERANCE·tr(J)`.
pub const CONSISTENCY_TOLERANCE: f64 = 1e-9;
/// Newton's method stops centring when half the Newton decrement (an estimate of the distance
/// to the centre, in units of the barrier objective) is below this, or below the objective's
/// rounding (10⁻¹² of its value).
pub const NEWTON_TOLERANCE: f64 = 1e-9;
/// Default lower bound on each body's mass (kg).
pub const DEFAULT_MIN_MASS: f64 = 1e-6;

/// Settings of [`consistent_least_squares`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsistencySettings {
    /// Stop when the duality-gap bound `m/t·f₀` is below this fraction of the objective
    /// (default [`BARRIER_TOLERANCE`]).
    pub tolerance: f64,
    /// Growth of t per outer iteration (default 10).
    pub mu: f64,
    /// Cap on Newton steps over the whole run (default 1000).
    pub max_newton_steps: usize,
    /// Lower bound on each body's mass (kg; default [`DEFAULT_MIN_MASS`]).
    pub min_mass: f64,
}

impl Default for ConsistencySettings {
    fn default() -> Self {
        Self {
            tolerance: BARRIER_TOLERANCE,
            mu: 10.0,
            max_newton_steps: 1000,
            min_mass: DEFAULT_MIN_MASS,
        }
    }
}

impl ConsistencySettings {
    /// Checks `0 < tolerance < 1`, `mu > 1`, `min_mass ≥ 0`, at least one Newton step.
    pub fn validate(&self) -> Result<()> {
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(Error::invalid(
                "consistency tolerance",
                format!("{} must lie in (0, 1)", self.tolerance),
            ));
        }
        if !(self.mu > 1.0 && self.mu.is_finite()) {
            return Err(Error::invalid(
                "barrier mu",
                format!("{} must be finite and above 1", self.mu),
            ));
        }
        if !(self.min_mass >= 0.0 && self.min_mass.is_finite()) {
            return Err(Error::invalid(
                "minimum mass",
                format!("{} must be finite and non-negative", self.min_mass),
            ));
        }
        if self.max_newton_steps == 0 {
            return Err(Error::invalid("Newton steps", "at least one is needed"));
        }
        Ok(())
    }
}

/// The solution of [`consistent_least_squares`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ConsistentFit {
    /// The standard parameters.
    pub parameters: DVector<f64>,
    /// `‖A·π − b‖²` at the solution.
    pub residual: f64,
    /// Newton steps taken.
    pub newton_steps: usize,
    /// Whether the gap bound reached the tolerance (otherwise the step cap ended the run).
    pub converged: bool,
}

/// One body's consistency.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct LinkConsistency {
    /// Body index (0-based, model order).
    pub link: usize,
    /// Its mass (kg).
    pub mass: f64,
    /// The smallest eigenvalue of its pseudo-inertia.
    pub min_eigenvalue: f64,
    /// `m > 0` and `J ⪰ 0` (to [`CONSISTENCY_TOLERANCE`]).
    pub consistent: bool,
}

/// The consistency of every body of a standard parameter vector (its first `10·n_links`
/// entries).
pub fn check_links(pi: &[f64], n_links: usize) -> Vec<LinkConsistency> {
    (0..n_links)
        .map(|i| {
            let p = &pi[i * LINK_PARAMETERS..(i + 1) * LINK_PARAMETERS];
            let min_eigenvalue = pseudo_inertia_min_eigenvalue(p);
            let scale = pseudo_inertia(p).trace().abs();
            LinkConsistency {
                link: i,
                mass: p[0],
                min_eigenvalue,
                consistent: p[0] > 0.0 && min_eigenvalue >= -CONSISTENCY_TOLERANCE * scale,
            }
        })
        .collect()
}

/// A linear bound `sign·π_index − offset > 0`.
#[derive(Debug, Clone, Copy)]
struct Bound {
    index: usize,
    sign: f64,
    offset: f64,
}

/// The constraint structure: bodies and linear bounds.
struct Constraints {
    n_links: usize,
    bounds: Vec<Bound>,
    /// `E_k = ∂J/∂π_k` for the 10 parameters of a body.
    basis: [Matrix4<f64>; LINK_PARAMETERS],
}

impl Constraints {
    fn new(n_links: usize, set: ParameterSet, min_mass: f64) -> Self {
        let mut bounds: Vec<Bound> = (0..n_links)
            .map(|i| Bound {
                index: i * LINK_PARAMETERS,
                sign: 1.0,
                offset: min_mass,
            })
            .collect();
        if set.has_drives() {
            let base = n_links * LINK_PARAMETERS;
            for i in 0..n_links {
                let k = base + i * DRIVE_PARAMETERS;
                for (d, sign) in [1.0, 1.0, 1.0, -1.0].into_iter().enumerate() {
                    bounds.push(Bound {
                        index: k + d,
                        sign,
                        offset: 0.0,
                    });
                }
            }
        }
        let basis = std::array::from_fn(|k| {
            let mut e = [0.0; LINK_PARAMETERS];
            e[k] = 1.0;
            pseudo_inertia(&e)
        });
        Self {
            n_links,
            bounds,
            basis,
        }
    }

    /// The barrier parameter m: 4 per body, 1 per bound.
    fn degree(&self) -> f64 {
        (4 * self.n_links + self.bounds.len()) as f64
    }

    /// The barrier value, or `None` outside the interior.
    fn barrier(&self, x: &DVector<f64>) -> Option<f64> {
        let mut phi = 0.0;
        for i in 0..self.n_links {
            let j = pseudo_inertia(&x.as_slice()[i * LINK_PARAMETERS..(i + 1) * LINK_PARAMETERS]);
            let chol = j.cholesky()?;
            let l = chol.l();
            phi -= 2.0 * (0..4).map(|k| l[(k, k)].ln()).sum::<f64>();
        }
        for b in &self.bounds {
            let s = b.sign * x[b.index] - b.offset;
            if s <= 0.0 {
                return None;
            }
            phi -= s.ln();
        }
        phi.is_finite().then_some(phi)
    }

    /// Adds the barrier's gradient and Hessian at an interior point.
    fn add_derivatives(&self, x: &DVector<f64>, g: &mut DVector<f64>, h: &mut DMatrix<f64>) {
        for i in 0..self.n_links {
            let o = i * LINK_PARAMETERS;
            let j = pseudo_inertia(&x.as_slice()[o..o + LINK_PARAMETERS]);
            let jinv = j
                .try_inverse()
                .expect("interior point: J is positive definite");
            let m: [Matrix4<f64>; LINK_PARAMETERS] = std::array::from_fn(|k| jinv * self.basis[k]);
            for k in 0..LINK_PARAMETERS {
                g[o + k] -= m[k].trace();
                for l in 0..LINK_PARAMETERS {
                    h[(o + k, o + l)] += (m[k] * m[l]).trace();
                }
            }
        }
        for b in &self.bounds {
            let s = b.sign * x[b.index] - b.offset;
            g[b.index] -= b.sign / s;
            h[(b.index, b.index)] += 1.0 / (s * s);
        }
    }

    /// A strictly feasible point near `x`: each body's pseudo-inertia shifted up to a positive
    /// definite one (and its mass above the bound), each bound's value moved inside.
    fn interior_point(&self, x: &DVector<f64>) -> DVector<f64> {
        let mut out = x.clone();
        for i in 0..self.n_links {
            let o = i * LINK_PARAMETERS;
            let mut j = pseudo_inertia(&x.as_slice()[o..o + LINK_PARAMETERS]);
            let size = j.abs().max().max(1e-6);
            let lmin = (0.5 * (j + j.transpose())).symmetric_eigenvalues().min();
            let want = 1e-3 * size;
            if lmin < want {
                j += Matrix4::identity() * (want - lmin);
            }
            out.as_mut_slice()[o..o + LINK_PARAMETERS]
                .copy_from_slice(&parameters_from_pseudo_inertia(&j));
        }
        for b in &self.bounds {
            let margin = 1e-3 * out[b.index].abs().max(1e-3);
            if b.sign * out[b.index] - b.offset < margin {
                out[b.index] = b.sign * (b.offset + margin);
            }
        }
        out
    }
}

/// Solves the problem of the module documentation for `A` (rows × p), `b`, `π_ref` and `δ`,
/// with `n_links` bodies and the drives of `set`.
pub fn consistent_least_squares(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    reference: &DVector<f64>,
    delta: f64,
    n_links: usize,
    set: ParameterSet,
    settings: &ConsistencySettings,
) -> Result<ConsistentFit> {
    settings.validate()?;
    let p = a.ncols();
    check_len("consistency right-hand side", b.len(), a.nrows())?;
    check_len("reference parameters", reference.len(), p)?;
    let expected = n_links * LINK_PARAMETERS
        + if set.has_drives() {
            n_links * DRIVE_PARAMETERS
        } else {
            0
        };
    check_len("consistency parameters", p, expected)?;
    if !(delta > 0.0 && delta.is_finite()) {
        return Err(Error::invalid(
            "prior weight δ",
            format!("{delta} must be positive and finite"),
        ));
    }
    let cons = Constraints::new(n_links, set, settings.min_mass);
    // f(π) = πᵀ·P·π − 2·qᵀ·π + c with P = AᵀA + δ²·1, q = Aᵀb + δ²·π_ref.
    let d2 = delta * delta;
    let mut pm = a.tr_mul(a);
    for k in 0..p {
        pm[(k, k)] += d2;
    }
    let q = a.tr_mul(b) + reference * d2;
    let c = b.norm_squared() + d2 * reference.norm_squared();
    let f = |x: &DVector<f64>| (x.dot(&(&pm * x)) - 2.0 * q.dot(x) + c).max(0.0);
    let unconstrained = pm
        .clone()
        .cholesky()
        .map(|ch| ch.solve(&q))
        .unwrap_or_else(|| reference.clone());
    let f0 = f(&unconstrained).max(1e-8 * c).max(f64::MIN_POSITIVE);
    let mut x = cons.interior_point(reference);
    let m = cons.degree();
    let mut t = 1.0;
    let mut steps = 0;
    let mut converged = false;
    'outer: loop {
        // Newton's method on F(x) = t·f(x)/f0 + φ(x).
        loop {
            if steps >= settings.max_newton_steps {
                break 'outer;
            }
            let big_f = |x: &DVector<f64>| cons.barrier(x).map(|phi| t * f(x) / f0 + phi);
            let fx = big_f(&x).expect("the iterate stays interior");
            let mut g = (&pm * &x - &q) * (2.0 * t / f0);
            let mut h = &pm * (2.0 * t / f0);
            cons.add_derivatives(&x, &mut g, &mut h);
            let dx = solve_spd(&h, &(-&g));
            let decrement = -g.dot(&dx);
            steps += 1;
            if !(decrement.is_finite()) || decrement / 2.0 <= NEWTON_TOLERANCE.max(1e-12 * fx.abs())
            {
                break;
            }
            let mut alpha = 1.0;
            let mut accepted = false;
            // Steps below 2⁻³⁰ only chase rounding in F: the point is centred as well as F can
            // tell, so move on to the next t.
            for _ in 0..30 {
                let trial = &x + &dx * alpha;
                if let Some(ft) = big_f(&trial) {
                    if ft <= fx - 0.25 * alpha * decrement {
                        x = trial;
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        if m / t * f0 <= settings.tolerance * f(&x).max(f0) {
            converged = true;
            break;
        }
        t *= settings.mu;
    }
    let residual = (a * &x - b).norm_squared();
    Ok(ConsistentFit {
        parameters: x,
        residual,
        newton_steps: steps,
        converged,
    })
}

/// Solves `H·x = r` for a symmetric positive definite H, with Jacobi scaling (Newton steps are
/// invariant to it, the factorisation's accuracy is not) and an LU fallback.
fn solve_spd(h: &DMatrix<f64>, r: &DVector<f64>) -> DVector<f64> {
    let n = h.nrows();
    let d = DVector::from_fn(n, |i, _| {
        1.0 / h[(i, i)].abs().max(f64::MIN_POSITIVE).sqrt()
    });
    let hs = DMatrix::from_fn(n, n, |i, j| h[(i, j)] * d[i] * d[j]);
    let rs = r.component_mul(&d);
    let y = match hs.clone().cholesky() {
        Some(ch) => ch.solve(&rs),
        None => hs.lu().solve(&rs).unwrap_or_else(|| DVector::zeros(n)),
    };
    y.component_mul(&d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identification::params::link_parameters;
    use crate::spatial::Inertia;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn projects_an_inconsistent_body_onto_the_consistent_set() {
        // One body, fit its parameters directly (A = 1) to a target with I_zz > I_xx + I_yy.
        let bad = link_parameters(&Inertia::new(
            1.0,
            Vector3::new(0.1, 0.0, 0.0),
            Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.5)),
        ));
        let target = DVector::from_column_slice(&bad);
        let a = DMatrix::identity(10, 10);
        let fit = consistent_least_squares(
            &a,
            &target,
            &target,
            1e-6,
            1,
            ParameterSet::Rigid,
            &ConsistencySettings::default(),
        )
        .unwrap();
        assert!(fit.converged);
        let links = check_links(fit.parameters.as_slice(), 1);
        assert!(links[0].consistent, "{links:?}");
        // A consistent target is reproduced.
        let good = DVector::from_column_slice(&link_parameters(&Inertia::new(
            2.0,
            Vector3::new(0.1, -0.2, 0.0),
            Matrix3::from_diagonal(&Vector3::new(0.3, 0.2, 0.25)),
        )));
        let fit = consistent_least_squares(
            &a,
            &good,
            &good,
            1e-6,
            1,
            ParameterSet::Rigid,
            &ConsistencySettings::default(),
        )
        .unwrap();
        assert!(
            (&fit.parameters - &good).amax() < 1e-6,
            "{}",
            (&fit.parameters - &good).amax()
        );
    }
}
