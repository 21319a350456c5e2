//! Analytic derivatives of inverse and forward dynamics.
//!
//! Carpentier & Mansard (2018), "Analytical derivatives of rigid body dynamics algorithms",
//! Robotics: Science and Systems XIV, in the world frame. Moving `q_k` turns the subtree of k
//! rigidly about `S_k`, except that the velocity and acceleration of k's parent stay put; with
//! `ψ_k = S_k × v_λ(k)` and `φ_k = S_k × a_λ(k) − ψ_k × v_λ(k)` this gives, for every body i in
//! the subtree of k, `∂f_i/∂q_k = S_k ×* f_i − I_i·φ_k − 2·B_i·ψ_k` and
//! `∂f_i/∂q̇_k = 2·(B_i·S_k − I_i·ψ_k)`, `B_i` as in [`coriolis`](super::coriolis). Summed over
//! subtrees (composites `IC`, `BC`, `F`; `α_j = IC_j·S_j`, `β_j = BC_jᵀ·S_j`), with `τ_j = S_jᵀ·F_j`:
//!
//! ```text
//! (1) ∂τ_j/∂q_k = −α_jᵀ·φ_k − 2·β_jᵀ·ψ_k                    for k ⪯ j
//! (2) ∂τ_j/∂q_k = S_jᵀ·ρ_k,  ρ_k = S_k ×* F_k − IC_k·φ_k − 2·BC_k·ψ_k    for j ≺ k
//! (3) ∂τ/∂q̇ = 2·C(q, q̇) + ∂τ_f/∂q̇,    ∂τ/∂q̈ = M
//! ```
//!
//! (in (1) the rotation of `S_j` and of `F_j` cancel). Forward dynamics follows from
//! `q̈ = M⁻¹·(τ − h − τ_f)`: `∂q̈/∂q = −M⁻¹·∂τ/∂q`, `∂q̈/∂q̇ = −M⁻¹·∂τ/∂q̇` evaluated at
//! `q̈ = ABA(q, q̇, τ)`, and `∂q̈/∂τ = M⁻¹` (Carpentier & Mansard 2018, §IV).

use nalgebra::{DMatrix, DVector};

use super::aba::aba;
use super::cholesky::{factor, inverse};
use super::coriolis::{fill_coriolis, world_pass};
use super::crba::{fill_mass_matrix, world_bodies_from_q};
use super::friction::{joint_friction, joint_friction_derivative};
use super::{check_vector, singular_inertia, DynamicsOptions};
use crate::error::Result;
use crate::model::{Data, Model};

/// The partial derivatives of inverse dynamics at (q, q̇, q̈), views into `data.dynamics`.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct RneaDerivatives<'a> {
    /// `τ(q, q̇, q̈)` itself.
    pub tau: &'a DVector<f64>,
    /// `∂τ/∂q`.
    pub dtau_dq: &'a DMatrix<f64>,
    /// `∂τ/∂q̇`.
    pub dtau_dqd: &'a DMatrix<f64>,
    /// `∂τ/∂q̈ = M(q)`.
    pub dtau_dqdd: &'a DMatrix<f64>,
}

/// The partial derivatives of forward dynamics at (q, q̇, τ), views into `data.dynamics`.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub struct AbaDerivatives<'a> {
    /// `q̈(q, q̇, τ)` itself.
    pub qdd: &'a DVector<f64>,
    /// `∂q̈/∂q`.
    pub dqdd_dq: &'a DMatrix<f64>,
    /// `∂q̈/∂q̇`.
    pub dqdd_dqd: &'a DMatrix<f64>,
    /// `∂q̈/∂τ = M(q)⁻¹`.
    pub dqdd_dtau: &'a DMatrix<f64>,
}

/// `τ`, `∂τ/∂q`, `∂τ/∂q̇` and `M` at (q, q̇, q̈), equations (1)–(3), with the drive terms of
/// `options`. Into `data.dynamics.{tau, dtau_dq, dtau_dqd, mass_matrix, coriolis}`. O(n²)
/// after two passes; allocates nothing.
///
/// ```
/// use arkad::dynamics::{rnea_derivatives, DynamicsOptions};
/// let model = arkad::model::robots::builtin("panda-mdh").unwrap();
/// let mut data = model.data();
/// let d = rnea_derivatives(&model, &mut data, &[0.1; 7], &[0.2; 7], &[0.3; 7], &DynamicsOptions::RIGID).unwrap();
/// assert_eq!(d.dtau_dq.shape(), (7, 7));
/// ```
pub fn rnea_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    options: &DynamicsOptions,
) -> Result<RneaDerivatives<'a>> {
    model.check_q("q", q)?;
    check_vector(model, "qd", qd)?;
    check_vector(model, "qdd", qdd)?;
    options.validate()?;
    let d = &mut data.dynamics;
    d.consts.gather(qd, &mut d.joint.qd);
    d.consts.gather(qdd, &mut d.joint.qdd);
    derivatives_pass(model, data, q, options);
    let d = &data.dynamics;
    Ok(RneaDerivatives {
        tau: &d.tau,
        dtau_dq: &d.dtau_dq,
        dtau_dqd: &d.dtau_dqd,
        dtau_dqdd: &d.mass_matrix,
    })
}

/// `q̈ = ABA(q, q̇, τ)` and `∂q̈/∂q`, `∂q̈/∂q̇`, `∂q̈/∂τ = M⁻¹`, with the drive terms of
/// `options`. Into `data.dynamics.{qdd, dqdd_dq, dqdd_dqd, minv}` (and what
/// [`rnea_derivatives`] fills). Allocates nothing.
pub fn aba_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    options: &DynamicsOptions,
) -> Result<AbaDerivatives<'a>> {
    aba(model, data, q, qd, tau, options)?;
    let d = &mut data.dynamics;
    d.consts.gather(qd, &mut d.joint.qd);
    d.consts.gather(d.qdd.as_slice(), &mut d.joint.qdd);
    derivatives_pass(model, data, q, options);
    let d = &mut data.dynamics;
    for m in [
        &mut d.cholesky,
        &mut d.minv,
        &mut d.dqdd_dq,
        &mut d.dqdd_dqd,
    ] {
        super::square(m, d.nq);
    }
    factor(&d.mass_matrix, &mut d.cholesky).map_err(|k| singular_inertia(model, k, false))?;
    inverse(&d.cholesky, &mut d.minv);
    negated_product(&d.minv, &d.dtau_dq, &mut d.dqdd_dq);
    negated_product(&d.minv, &d.dtau_dqd, &mut d.dqdd_dqd);
    Ok(AbaDerivatives {
        qdd: &d.qdd,
        dqdd_dq: &d.dqdd_dq,
        dqdd_dqd: &d.dqdd_dqd,
        dqdd_dtau: &d.minv,
    })
}

/// `out = −a·b` for square matrices of one size. A plain loop: nalgebra's `gemm` hands dynamic
/// matrices to `matrixmultiply`, which allocates packing buffers, and at robot sizes
/// (n ≤ a dozen) the loop is faster anyway.
fn negated_product(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let n = a.nrows();
    for j in 0..n {
        let bj = b.column(j);
        for i in 0..n {
            let mut s = 0.0;
            for k in 0..n {
                s += a[(i, k)] * bj[k];
            }
            out[(i, j)] = -s;
        }
    }
}

/// Equations (1)–(3) for the joint rates in `data.dynamics.joint`.
fn derivatives_pass(model: &Model, data: &mut Data, q: &[f64], options: &DynamicsOptions) {
    world_bodies_from_q(model, data, q);
    let d = &mut data.dynamics;
    world_pass::<true>(model, d);
    fill_mass_matrix(model, d, options);
    fill_coriolis(model, d);
    super::square(&mut d.dtau_dq, d.nq);
    super::square(&mut d.dtau_dqd, d.nq);
    let (w, c, joints) = (&d.world, &d.consts, model.joints());
    let (dq, dv, tau) = (&mut d.dtau_dq, &mut d.dtau_dqd, &mut d.tau);
    dq.fill(0.0);
    tau.fill(0.0);
    for j in 0..joints.len() {
        let (alpha, beta2) = (&w.alpha[j], w.beta[j] * 2.0);
        let mut kk = Some(j);
        while let Some(k) = kk {
            c.add(dq, j, k, -w.phi[k].dot(alpha) - w.psi[k].dot(&beta2));
            if k != j {
                c.add(dq, k, j, w.s[k].dot(&w.rho[j]));
            }
            kk = joints[k].parent;
        }
        let (qd, qdd, drive) = (d.joint.qd[j], d.joint.qdd[j], &joints[j].drive);
        let mut t = w.s[j].dot(&w.force[j]) + joint_friction(drive, qd, options.friction);
        if options.motor_inertia {
            t += c.armature[j] * qdd;
        }
        tau[c.index[j]] += c.multiplier[j] * t;
    }
    dv.copy_from(&d.coriolis);
    *dv *= 2.0;
    for (j, drive) in joints.iter().map(|j| &j.drive).enumerate() {
        c.add(
            dv,
            j,
            j,
            joint_friction_derivative(drive, d.joint.qd[j], options.friction),
        );
    }
}
