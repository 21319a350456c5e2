//! The base (identifiable) parameters, found numerically (Gautier 1991, *Numerical
//! calculation of the base inertial parameters of robots*, J. Robotic Systems 8(4)).
//!
//! The standard parameters π are not all identifiable: some never move a joint torque (the
//! mass of a first link turning about a vertical axis), others only in fixed combinations
//! (the mass of link j+1 acts as a point mass at the end of link j). Stacking the regressor
//! at `N` random states gives `W = [Y(x_1); …; Y(x_N)]` (`N·nq × p`), whose column space is
//! that of every possible regressor once N is large. A QR decomposition with column pivoting
//! (Businger & Golub 1965; Golub & Van Loan 2013, §5.4.2)
//!
//! ```text
//! W·P = Q·[R₁ R₂]      R₁ upper triangular r×r with |R₁ᵢᵢ| > tol,   rows below r ≈ 0
//! ```
//!
//! gives the rank r, the independent columns `W₁ = W·P₁` and the dependent ones
//! `W₂ = W₁·β` with `β = R₁⁻¹·R₂`. Then `W·π = W₁·(π₁ + β·π₂)`: the base parameters are
//!
//! ```text
//! π_b = π₁ + β·π₂ = K·π,     Y_b = Y·P₁
//! ```
//!
//! each named after its independent standard parameter and printed as the combination, e.g.
//! `Izz2 + 0.1865·m3 + 0.4318·mx3`. Columns that are zero at every state (never identifiable)
//! are left out of both. The states are drawn from a seeded generator and the pivot picks, among
//! columns whose remaining norms tie within [`PIVOT_TIE_TOLERANCE`], the first in π order, so
//! the names are the same from run to run.

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::params::ParameterSet;
use super::regressor::Regressor;
use crate::dynamics::DynamicsOptions;
use crate::error::{check_len, Error, Result};
use crate::model::Model;

/// A diagonal entry of R below this fraction of the largest one ends the rank.
pub const BASE_RANK_TOLERANCE: f64 = 1e-9;
/// Columns whose remaining norms are within this relative margin of the largest tie; the
/// first in π order is pivoted.
pub const PIVOT_TIE_TOLERANCE: f64 = 1e-6;
/// Coefficients of the regrouping below this magnitude are taken as 0 (they are rounding).
pub const COEFFICIENT_TOLERANCE: f64 = 1e-9;

/// Settings of [`BaseParameters::compute`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseParameterSettings {
    /// Random states stacked; 0 (the default) picks `max(50, 4·p / nq + 10)` for p
    /// parameters.
    pub samples: usize,
    /// Seed of the state generator (default 7).
    pub seed: u64,
    /// Rank tolerance relative to the largest diagonal of R (default [`BASE_RANK_TOLERANCE`]).
    pub tolerance: f64,
}

impl Default for BaseParameterSettings {
    fn default() -> Self {
        Self {
            samples: 0,
            seed: 7,
            tolerance: BASE_RANK_TOLERANCE,
        }
    }
}

impl BaseParameterSettings {
    /// Checks that the tolerance lies in (0, 1).
    pub fn validate(&self) -> Result<()> {
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(Error::invalid(
                "base-parameter tolerance",
                format!("{} must lie in (0, 1)", self.tolerance),
            ));
        }
        Ok(())
    }
}

/// The base parameters of a model: which standard parameters are independent, how the others
/// regroup onto them, and their names.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct BaseParameters {
    set: ParameterSet,
    standard_names: Vec<String>,
    independent: Vec<usize>,
    unidentifiable: Vec<usize>,
    /// `K` (r × p): `π_b = K·π`.
    k: DMatrix<f64>,
}

impl BaseParameters {
    /// The base parameters of `model` for the regressor of `options` ([`Regressor::new`]).
    pub fn compute(
        model: &Model,
        options: DynamicsOptions,
        settings: &BaseParameterSettings,
    ) -> Result<Self> {
        settings.validate()?;
        let mut reg = Regressor::new(model, options)?;
        let (nq, p) = (model.nq(), reg.n_params());
        let samples = if settings.samples == 0 {
            (4 * p / nq.max(1) + 10).max(50)
        } else {
            settings.samples
        };
        let mut w = DMatrix::zeros(samples * nq, p);
        let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
        let (mut q, mut qd, mut qdd) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
        for s in 0..samples {
            model.sample_configuration(&mut rng, &mut q)?;
            for k in 0..nq {
                qd[k] = rng.random_range(-1.0..1.0);
                qdd[k] = rng.random_range(-1.0..1.0);
            }
            let y = reg.compute(model, &q, &qd, &qdd)?;
            w.view_mut((s * nq, 0), (nq, p)).copy_from(y);
        }
        Ok(Self::from_stacked(
            &w,
            reg.parameter_set(),
            ParameterSet::names(reg.parameter_set(), model),
            settings.tolerance,
        ))
    }

    /// The base parameters of a stacked regressor `w` (columns in π order, named `names`).
    pub fn from_stacked(
        w: &DMatrix<f64>,
        set: ParameterSet,
        names: Vec<String>,
        tolerance: f64,
    ) -> Self {
        let p = w.ncols();
        debug_assert_eq!(names.len(), p);
        let (r, perm, rmat) = pivoted_qr(w.clone(), tolerance);
        let independent: Vec<usize> = perm[..r].to_vec();
        let dependent: Vec<usize> = perm[r..].to_vec();
        // β = R₁⁻¹·R₂ by back substitution.
        let r1 = rmat.view((0, 0), (r, r)).upper_triangle();
        let r2 = rmat.view((0, r), (r, p - r)).into_owned();
        let beta = if r > 0 {
            r1.solve_upper_triangular(&r2)
                .unwrap_or_else(|| DMatrix::zeros(r, p - r))
        } else {
            DMatrix::zeros(0, p - r)
        };
        let col_norm: Vec<f64> = (0..p).map(|c| w.column(c).norm()).collect();
        let max_norm = col_norm.iter().cloned().fold(0.0, f64::max);
        let unidentifiable: Vec<usize> = dependent
            .iter()
            .copied()
            .filter(|&c| col_norm[c] <= tolerance * max_norm)
            .collect();
        let mut k = DMatrix::zeros(r, p);
        for (i, &c) in independent.iter().enumerate() {
            k[(i, c)] = 1.0;
            for (j, &d) in dependent.iter().enumerate() {
                let b = beta[(i, j)];
                if b.abs() > COEFFICIENT_TOLERANCE && !unidentifiable.contains(&d) {
                    k[(i, d)] = b;
                }
            }
        }
        // Keep the base parameters in π order of their independent parameter.
        let mut order: Vec<usize> = (0..r).collect();
        order.sort_by_key(|&i| independent[i]);
        let k = DMatrix::from_fn(r, p, |i, j| k[(order[i], j)]);
        let independent = order.iter().map(|&i| independent[i]).collect();
        Self {
            set,
            standard_names: names,
            independent,
            unidentifiable,
            k,
        }
    }

    /// Number of base parameters r.
    pub fn count(&self) -> usize {
        self.independent.len()
    }

    /// Number of standard parameters p.
    pub fn n_standard(&self) -> usize {
        self.k.ncols()
    }

    /// The parameter set of the standard parameters.
    pub fn parameter_set(&self) -> ParameterSet {
        self.set
    }

    /// The standard column behind each base parameter (`Y_b = Y·P₁`), in π order.
    pub fn columns(&self) -> &[usize] {
        &self.independent
    }

    /// The standard parameters that no torque depends on.
    pub fn unidentifiable(&self) -> &[usize] {
        &self.unidentifiable
    }

    /// The names of the standard parameters.
    pub fn standard_names(&self) -> &[String] {
        &self.standard_names
    }

    /// The base parameters' names: that of the independent standard parameter of each.
    pub fn names(&self) -> Vec<String> {
        self.independent
            .iter()
            .map(|&c| self.standard_names[c].clone())
            .collect()
    }

    /// The regrouping matrix `K` (r × p) with `π_b = K·π`.
    pub fn matrix(&self) -> &DMatrix<f64> {
        &self.k
    }

    /// `π_b = K·π`.
    pub fn from_standard(&self, pi: &DVector<f64>) -> Result<DVector<f64>> {
        check_len("standard parameters", pi.len(), self.n_standard())?;
        Ok(&self.k * pi)
    }

    /// The base regressor `Y_b = Y·P₁` of a regressor (or stack of regressors) `y` with the
    /// standard columns.
    pub fn base_regressor(&self, y: &DMatrix<f64>) -> DMatrix<f64> {
        y.select_columns(&self.independent)
    }

    /// Base parameter i as a readable combination, e.g. `Izz2 + 0.1865·m3 - 0.4318·mx3`
    /// (coefficients to 4 significant digits).
    pub fn expression(&self, i: usize) -> String {
        let mut s = self.standard_names[self.independent[i]].clone();
        for (c, name) in self.standard_names.iter().enumerate() {
            let b = self.k[(i, c)];
            if c == self.independent[i] || b == 0.0 {
                continue;
            }
            let sign = if b < 0.0 { '-' } else { '+' };
            let coefficient = significant(b.abs(), 4);
            if coefficient == "1" {
                s.push_str(&format!(" {sign} {name}"));
            } else {
                s.push_str(&format!(" {sign} {coefficient}·{name}"));
            }
        }
        s
    }

    /// Every base parameter's [`expression`](Self::expression).
    pub fn expressions(&self) -> Vec<String> {
        (0..self.count()).map(|i| self.expression(i)).collect()
    }
}

/// `x` to `digits` significant digits, trailing zeros removed (`0.18645 → 0.1865`, `1 → 1`).
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Householder QR with column pivoting of `a` (m × p): returns the rank r (diagonal of R above
/// `tol·|R₀₀|`), the column permutation and R (min(m, p) × p, columns permuted).
/// Golub & Van Loan 2013, Algorithm 5.4.1, with deterministic tie-breaking.
fn pivoted_qr(mut a: DMatrix<f64>, tol: f64) -> (usize, Vec<usize>, DMatrix<f64>) {
    let (m, p) = a.shape();
    let steps = m.min(p);
    let mut perm: Vec<usize> = (0..p).collect();
    let mut norms: Vec<f64> = (0..p).map(|c| a.column(c).norm_squared()).collect();
    let mut rank = 0;
    let mut r00 = 0.0;
    for k in 0..steps {
        // Recompute the remaining norms exactly (cheap here, and immune to cancellation).
        for c in k..p {
            norms[c] = a.view((k, c), (m - k, 1)).norm_squared();
        }
        let max = norms[k..].iter().cloned().fold(0.0, f64::max);
        if max == 0.0 {
            break;
        }
        let threshold = max * (1.0 - PIVOT_TIE_TOLERANCE).powi(2);
        let best = (k..p)
            .filter(|&c| norms[c] >= threshold)
            .min_by_key(|&c| perm[c])
            .expect("the maximum is attained");
        a.swap_columns(k, best);
        perm.swap(k, best);
        norms.swap(k, best);
        // Householder reflection zeroing a[k+1.., k].
        let x = a.view((k, k), (m - k, 1)).into_owned();
        let alpha = -x[0].signum() * x.norm();
        let alpha = if alpha == 0.0 { -x.norm() } else { alpha };
        let mut v = x;
        v[0] -= alpha;
        let vnorm2 = v.norm_squared();
        if vnorm2 > 0.0 {
            for c in k..p {
                let d = 2.0 * (0..m - k).map(|i| v[i] * a[(k + i, c)]).sum::<f64>() / vnorm2;
                for i in 0..m - k {
                    a[(k + i, c)] -= d * v[i];
                }
            }
        }
        let diag = a[(k, k)].abs();
        if k == 0 {
            r00 = diag;
        }
        if diag <= tol * r00 {
            break;
        }
        rank = k + 1;
    }
    let rows = steps;
    let r = DMatrix::from_fn(
        rows,
        p,
        |i, j| if i <= j || j >= rank { a[(i, j)] } else { 0.0 },
    );
    (rank, perm, r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(significant(0.18645, 4), "0.1865");
        assert_eq!(significant(1.0, 4), "1");
        assert_eq!(significant(123.456, 4), "123.5");
        assert_eq!(significant(0.0203, 4), "0.0203");
    }

    #[test]
    fn qr_finds_dependent_columns() {
        // Column 2 = 2·col0 − col1; column 3 is zero.
        let w = DMatrix::from_fn(6, 4, |i, j| {
            let (a, b) = ((i as f64 + 1.0).sin(), (i as f64 * 0.7).cos());
            match j {
                0 => a,
                1 => b,
                2 => 2.0 * a - b,
                _ => 0.0,
            }
        });
        let names = ["a", "b", "c", "d"].map(String::from).to_vec();
        let base =
            BaseParameters::from_stacked(&w, ParameterSet::Rigid, names, BASE_RANK_TOLERANCE);
        assert_eq!(base.count(), 2);
        assert_eq!(base.unidentifiable(), &[3]);
        let pi = DVector::from_vec(vec![1.0, 2.0, 3.0, 4.0]);
        let pb = base.from_standard(&pi).unwrap();
        let yb = base.base_regressor(&w);
        assert!((&yb * pb - &w * pi).amax() < 1e-12);
    }
}
