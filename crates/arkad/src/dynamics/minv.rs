//! The inverse of the joint-space inertia matrix, computed directly by an articulated-body
//! recursion.
//!
//! Carpentier (2018), "Analytical inverse of the joint space inertia matrix", HAL-01790934 (the
//! algorithm of Pinocchio's `computeMinverse`), in the world frame. M⁻¹ is the map τ ↦ q̈ of the
//! ABA ([`aba`](super::aba::aba)) at zero velocity and gravity; running it for the n unit torques
//! at once, the bias forces and accelerations become 6 × n blocks `PA_i`, `A_i`:
//!
//! ```text
//! pass 1, i = n..1:  U_i = IA_i·S_i,  D_i = S_iᵀ·U_i + G_i²·Jm_i
//!                    u_i = e_iᵀ − S_iᵀ·PA_i                   (a row, columns i..n)
//!                    IA_λ(i) += IA_i − U_i·U_iᵀ/D_i,   PA_λ(i) += PA_i + U_i·u_i/D_i
//! pass 2, i = 1..n:  M⁻¹[i, j] = (u_i[j] − U_iᵀ·A_λ(i)[j])/D_i,   A_i[j] = A_λ(i)[j] + S_i·M⁻¹[i, j]
//! ```
//!
//! for columns `j ≥ i` only, since M⁻¹ is symmetric (with parents listed first the columns of
//! a subtree are all ≥ i); the lower triangle is then mirrored.

use nalgebra::DMatrix;

use super::cholesky::{factor, inverse};
use super::crba::{crba, world_bodies_from_q};
use super::{singular_inertia, DynamicsOptions};
use crate::error::Result;
use crate::model::{Data, Model};
use crate::spatial::{ArticulatedInertia, Force, Motion};

/// `M(q)⁻¹` (nq × nq) into `data.dynamics.minv`, with motor inertia in M unless
/// [`DynamicsOptions::RIGID`]. For a model with mimic joints, by Cholesky of [`crba`]'s M. An
/// error if M is singular. Also fills the kinematics blocks of `data`; allocates nothing.
pub fn minv<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    options: &DynamicsOptions,
) -> Result<&'a DMatrix<f64>> {
    model.check_q("q", q)?;
    options.validate()?;
    if data.dynamics.consts.has_mimic {
        crba(model, data, q, options)?;
        // crba works in body frames; the kinematics blocks are part of this function's output.
        crate::kinematics::forward::forward_pass(model, data, q);
        let d = &mut data.dynamics;
        super::square(&mut d.cholesky, d.nq);
        super::square(&mut d.minv, d.nq);
        factor(&d.mass_matrix, &mut d.cholesky).map_err(|k| singular_inertia(model, k, false))?;
        inverse(&d.cholesky, &mut d.minv);
        return Ok(&d.minv);
    }
    world_bodies_from_q(model, data, q);
    let d = &mut data.dynamics;
    let joints = model.joints();
    let n = joints.len();
    super::square(&mut d.minv, d.nq);
    d.articulated.columns_sized(n);
    let (w, ab, c, out) = (&d.world, &mut d.articulated, &d.consts, &mut d.minv);
    for i in 0..n {
        ab.ia[i] = ArticulatedInertia::from_rigid(&w.inertia[i]);
        ab.pa_cols[i * n + i..(i + 1) * n].fill(Force::zero());
    }
    for (i, j) in joints.iter().enumerate().rev() {
        let s = &w.s[i];
        let u_force = ab.ia[i].mul_motion(s);
        let dd = s.dot(&u_force)
            + if options.motor_inertia {
                c.armature[i]
            } else {
                0.0
            };
        if !(dd > 0.0) {
            return Err(singular_inertia(model, i, true));
        }
        (ab.u_force[i], ab.d[i]) = (u_force, dd);
        for col in i..n {
            out[(i, col)] = if col == i { 1.0 } else { 0.0 } - s.dot(&ab.pa_cols[i * n + col]);
        }
        if let Some(p) = j.parent {
            let mut ia = ab.ia[i];
            ia.sub_outer(&u_force, 1.0 / dd);
            ab.ia[p] += ia;
            for col in i..n {
                let pa = ab.pa_cols[i * n + col] + u_force * (out[(i, col)] / dd);
                ab.pa_cols[p * n + col] += pa;
            }
        }
    }
    for (i, j) in joints.iter().enumerate() {
        let (s, u_force, dd) = (w.s[i], ab.u_force[i], ab.d[i]);
        for col in i..n {
            let ap = j.parent.map_or(Motion::zero(), |p| ab.a_cols[p * n + col]);
            let m = (out[(i, col)] - ap.dot(&u_force)) / dd;
            out[(i, col)] = m;
            out[(col, i)] = m;
            ab.a_cols[i * n + col] = ap + s * m;
        }
    }
    Ok(&d.minv)
}
