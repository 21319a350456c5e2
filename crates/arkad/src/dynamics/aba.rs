//! Forward dynamics by the articulated-body algorithm (ABA).
//!
//! Featherstone 2008, RBDA Table 7.1 (Featherstone 1983), in body frames, with
//! `x_i = λ(i)_X_i(q_i)` (parent ← child) and `S_i`, `I_i` constant in body i's frame:
//!
//! ```text
//! pass 1, i = 1..n:  v_i = x_i⁻¹·v_λ(i) + S_i·q̇_i,   c_i = v_i × S_i·q̇_i
//!                    IA_i = I_i,   pA_i = v_i ×* I_i·v_i
//! pass 2, i = n..1:  U_i = IA_i·S_i,   D_i = S_iᵀ·U_i + G_i²·Jm_i,   u_i = τ_i − τ_f,i − S_iᵀ·pA_i
//!                    Ia = IA_i − U_i·U_iᵀ/D_i,   pa = pA_i + Ia·c_i + U_i·u_i/D_i
//!                    IA_λ(i) += x_i*·Ia·x_i⁻¹,   pA_λ(i) += x_i*·pa
//! pass 3, i = 1..n:  a_i = x_i⁻¹·a_λ(i) + c_i   (a_0 = [−g; 0]),
//!                    q̈_i = (u_i − U_iᵀ·a_i)/D_i,   a_i += S_i·q̈_i
//! ```
//!
//! Why body frames, not the world frame (where children's inertias add without a transform):
//! at the world origin a light wrist body far out on the arm has an inertia of size `m·|p|²`,
//! and `D_i = S_iᵀ·IA_i·S_i` — its own small inertia about its axis — is the difference of
//! such terms; the digits lost there (1e-4 of them on a mobile arm with 0.05 kg wrist links
//! 1.5 m from the origin) are amplified by every parent's projection `IA − U·Uᵀ/D`. In the
//! body's own frame nothing cancels (`tests/it/aba_precision.rs`).
//!
//! The motor inertia `G²·Jm` is a scalar added to `D_i` (what Pinocchio calls armature).

use nalgebra::DVector;

use super::cholesky::forward_dynamics_cholesky;
use super::friction::joint_friction;
use super::{check_vector, singular_inertia, DynamicsOptions};
use crate::error::Result;
use crate::kinematics::forward::for_each_parent_from_child;
use crate::model::{Data, Model};
use crate::spatial::{ArticulatedInertia, Motion};

/// Forward dynamics `q̈ = M⁻¹·(τ − h(q, q̇) − τ_f(q̇))` by the ABA, into `data.dynamics.qdd`.
///
/// `tau` (N·m or N) has [`Model::nq`] values. A model with mimic joints is solved by
/// [`forward_dynamics_cholesky`] instead (same result). An error if some joint moves no inertia
/// (M singular). Also fills the kinematics blocks of `data`; allocates nothing.
///
/// ```
/// use arkad::dynamics::{aba, rnea, DynamicsOptions};
/// let model = arkad::model::robots::builtin("puma560").unwrap();
/// let mut data = model.data();
/// let (q, qd, qdd) = ([0.1, 0.2, -0.3, 0.4, 0.5, 0.6], [0.5, -0.4, 0.3, 0.2, -0.1, 0.7], [1.0; 6]);
/// let o = DynamicsOptions::FULL;
/// let tau = rnea(&model, &mut data, &q, &qd, &qdd, &o).unwrap().clone();
/// let back = aba(&model, &mut data, &q, &qd, tau.as_slice(), &o).unwrap();
/// assert!(back.iter().all(|a| (a - 1.0).abs() < 1e-9));
/// ```
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    options: &DynamicsOptions,
) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    check_vector(model, "qd", qd)?;
    check_vector(model, "tau", tau)?;
    options.validate()?;
    if data.dynamics.consts.has_mimic {
        return forward_dynamics_cholesky(model, data, q, qd, tau, options);
    }
    let Data {
        joint_values,
        parent_from_joint,
        world_from_joint,
        dynamics: d,
        ..
    } = data;
    let (b, ab, c) = (&mut d.body, &mut d.articulated, &d.consts);
    let joints = model.joints();
    for_each_parent_from_child(model, q, |i, j, qi, x| {
        let (world, vp) = match j.parent {
            Some(p) => (world_from_joint[p] * x, b.v[p].inverse_transform(&x)),
            None => (x, Motion::zero()),
        };
        (joint_values[i], parent_from_joint[i], world_from_joint[i]) = (qi, x, world);
        let (s, axis) = (&c.s[i], c.axis[i]);
        let mut v = vp;
        axis.add_scaled(s, qd[i], &mut v);
        let inertia = &c.inertia[i];
        b.x[i] = x;
        b.v[i] = v;
        ab.c[i] = axis.cross_scaled(&v, s, qd[i]);
        ab.ia[i] = ArticulatedInertia::from_rigid(inertia);
        ab.pa[i] = v.cross_force(&inertia.mul_motion(&v));
        ab.u[i] = tau[i] - joint_friction(&j.drive, qd[i], options.friction);
    });
    for (i, j) in joints.iter().enumerate().rev() {
        let s = &c.s[i];
        let u_force = c.axis[i].articulated_times(&ab.ia[i], s);
        let dd = c.axis[i].dot(s, &u_force)
            + if options.motor_inertia {
                c.armature[i]
            } else {
                0.0
            };
        if !(dd > 0.0) {
            return Err(singular_inertia(model, i, true));
        }
        let u = ab.u[i] - c.axis[i].dot(s, &ab.pa[i]);
        (ab.u_force[i], ab.d[i], ab.u[i]) = (u_force, dd, u);
        if let Some(p) = j.parent {
            let mut ia = ab.ia[i];
            ia.sub_outer(&u_force, 1.0 / dd);
            let pa = ab.pa[i] + ia.mul_motion(&ab.c[i]) + u_force * (u / dd);
            let x = &b.x[i];
            let moved = ia.transform(x);
            ab.ia[p] += moved;
            ab.pa[p] += pa.transform(x);
        }
    }
    let a0 = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    for (i, j) in joints.iter().enumerate() {
        let ap = match j.parent {
            Some(p) => b.a[p],
            None => a0,
        };
        let a = ap.inverse_transform(&b.x[i]) + ab.c[i];
        let qdd = (ab.u[i] - a.dot(&ab.u_force[i])) / ab.d[i];
        let mut a = a;
        c.axis[i].add_scaled(&c.s[i], qdd, &mut a);
        b.a[i] = a;
        d.qdd[i] = qdd;
    }
    super::check_result(model, "q̈", d.qdd.as_slice(), &[("qd", qd), ("tau", tau)])?;
    Ok(&d.qdd)
}
