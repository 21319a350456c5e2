//! Forward dynamics through the joint-space inertia matrix: `M·q̈ = τ − h − τ_f` solved with
//! the Cholesky factorisation `M = L·Lᵀ` (Featherstone 2008, §6.3; Golub & Van Loan 2013,
//! Algorithm 4.2.1). The factor is kept in `data.dynamics.cholesky`, computed in place.

use nalgebra::{DMatrix, DVector};

use super::crba::crba;
use super::friction::friction_torque;
use super::rnea::nonlinear_effects;
use super::{check_vector, singular_inertia, DynamicsOptions};
use crate::error::Result;
use crate::model::{Data, Model};

/// Forward dynamics `q̈ = M⁻¹·(τ − h − τ_f)` with M from [`crba`] and h from
/// [`nonlinear_effects`], solved by Cholesky; into `data.dynamics.qdd`. Agrees with
/// [`aba`](super::aba::aba) to round-off, and handles mimic joints. An error if M is not
/// positive definite (a joint that moves no inertia). Allocates nothing.
pub fn forward_dynamics_cholesky<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    options: &DynamicsOptions,
) -> Result<&'a DVector<f64>> {
    check_vector(model, "tau", tau)?;
    crba(model, data, q, options)?;
    nonlinear_effects(model, data, q, qd)?;
    friction_torque(model, data, qd, options.friction)?;
    let d = &mut data.dynamics;
    super::square(&mut d.cholesky, d.nq);
    factor(&d.mass_matrix, &mut d.cholesky).map_err(|k| singular_inertia(model, k, false))?;
    for k in 0..model.nq() {
        d.qdd[k] = tau[k] - d.nle[k] - d.friction[k];
    }
    solve(&d.cholesky, d.qdd.as_mut_slice());
    super::check_result(model, "q̈", d.qdd.as_slice(), &[("qd", qd), ("tau", tau)])?;
    Ok(&d.qdd)
}

/// Writes the lower-triangular `L` with `M = L·Lᵀ` into `l` (its upper triangle is left as it
/// was). `Err(k)` when the k-th pivot is not positive.
pub(crate) fn factor(m: &DMatrix<f64>, l: &mut DMatrix<f64>) -> std::result::Result<(), usize> {
    let n = m.nrows();
    for j in 0..n {
        let mut pivot = m[(j, j)];
        for k in 0..j {
            pivot -= l[(j, k)] * l[(j, k)];
        }
        if !(pivot > 0.0) {
            return Err(j);
        }
        let ljj = pivot.sqrt();
        l[(j, j)] = ljj;
        for i in j + 1..n {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / ljj;
        }
    }
    Ok(())
}

/// Solves `L·Lᵀ·x = b` in place (`x` holds b on entry).
pub(crate) fn solve(l: &DMatrix<f64>, x: &mut [f64]) {
    let n = x.len();
    for i in 0..n {
        let mut s = x[i];
        for k in 0..i {
            s -= l[(i, k)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
}

/// `out = M⁻¹` from the factor of M.
pub(crate) fn inverse(l: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    out.fill_with_identity();
    for mut c in out.column_iter_mut() {
        solve(l, c.as_mut_slice());
    }
}
