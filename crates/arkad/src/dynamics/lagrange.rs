//! The Lagrange formulation: M(q) and g(q) from the link Jacobians, a readable reference for
//! the recursive algorithms.
//!
//! Siciliano et al. 2009, §7.2: with `J_P,i`, `J_O,i` the linear and angular rows of the
//! world-aligned Jacobian of body i's centre of mass, `R_i` its orientation and `I_i` its
//! inertia about the centre of mass in body axes,
//!
//! ```text
//! M(q) = Σ_i m_i·J_P,iᵀ·J_P,i + J_O,iᵀ·R_i·I_i·R_iᵀ·J_O,i  (+ diag G²·Jm)     (eq. 7.32)
//! g_j(q) = −Σ_i m_i·g₀ᵀ·J_P,i[:, j]                                          (eq. 7.39)
//! ```
//!
//! The Jacobians come from [`point_jacobian`]. O(n³); the fast M is [`crba`](super::crba::crba).

use nalgebra::{DMatrix, DVector, Matrix6xX};

use super::DynamicsOptions;
use crate::error::Result;
use crate::kinematics::forward::forward_pass as kinematics_pass;
use crate::kinematics::point_jacobian;
use crate::model::{Data, Model};

/// M(q) by equation 7.32, into `data.dynamics.mass_matrix`. Also fills the kinematics blocks
/// of `data`; allocates nothing.
pub fn mass_matrix_lagrange<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    options: &DynamicsOptions,
) -> Result<&'a DMatrix<f64>> {
    model.check_q("q", q)?;
    kinematics_pass(model, data, q);
    let mut jac = std::mem::replace(&mut data.dynamics.jacobian, Matrix6xX::zeros(0));
    let mut m = std::mem::replace(&mut data.dynamics.mass_matrix, DMatrix::zeros(0, 0));
    super::square(&mut m, model.nq());
    m.fill(0.0);
    let n = model.nq();
    for (i, b) in model.body_inertias().iter().enumerate() {
        let x = &data.world_from_joint[i];
        point_jacobian(
            model,
            data,
            i,
            &x.transform_point(&b.com.into()).coords,
            &mut jac,
        );
        let r = x.rotation.matrix();
        let inertia = r * b.inertia_com * r.transpose();
        for a in 0..n {
            let (pa, oa) = (jac.fixed_view::<3, 1>(0, a), jac.fixed_view::<3, 1>(3, a));
            for c in 0..n {
                let (pc, oc) = (jac.fixed_view::<3, 1>(0, c), jac.fixed_view::<3, 1>(3, c));
                m[(a, c)] += b.mass * pa.dot(&pc) + oa.dot(&(inertia * oc));
            }
        }
    }
    if options.motor_inertia {
        let c = &data.dynamics.consts;
        for i in 0..model.njoints() {
            m[(c.index[i], c.index[i])] += c.multiplier[i] * c.multiplier[i] * c.armature[i];
        }
    }
    data.dynamics.jacobian = jac;
    data.dynamics.mass_matrix = m;
    Ok(&data.dynamics.mass_matrix)
}

/// g(q) by equation 7.39, into `data.dynamics.gravity`. Also fills the kinematics blocks of
/// `data`; allocates nothing.
pub fn gravity_lagrange<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    kinematics_pass(model, data, q);
    let mut jac = std::mem::replace(&mut data.dynamics.jacobian, Matrix6xX::zeros(0));
    let g0 = *model.gravity();
    let mut g = std::mem::replace(&mut data.dynamics.gravity, DVector::zeros(0));
    g.fill(0.0);
    for (i, b) in model.body_inertias().iter().enumerate() {
        let x = &data.world_from_joint[i];
        point_jacobian(
            model,
            data,
            i,
            &x.transform_point(&b.com.into()).coords,
            &mut jac,
        );
        for j in 0..model.nq() {
            g[j] -= b.mass * g0.dot(&jac.fixed_view::<3, 1>(0, j));
        }
    }
    data.dynamics.jacobian = jac;
    data.dynamics.gravity = g;
    Ok(&data.dynamics.gravity)
}
