//! The Coriolis/centrifugal matrix C(q, q̇): from the Christoffel symbols of an analytic ∂M/∂q,
//! and by a recursive O(n²) algorithm. Both give the same (Christoffel) matrix, for which
//! `C·q̇ = h − g` and `Ṁ − 2C` is skew-symmetric.
//!
//! **Christoffel symbols** (Siciliano et al. 2009, eq. 7.44–7.45):
//! `c_ijk = ½(∂m_ij/∂q_k + ∂m_ik/∂q_j − ∂m_jk/∂q_i)`, `C_ij = Σ_k c_ijk·q̇_k`.
//!
//! **∂M/∂q analytically** (world frame; `j ⪯ l` means j is l or an ancestor of it, `IC` the
//! composite inertias and `α_l = IC_l·S_l` of the CRBA, so `M_jl = S_jᵀ·α_l`). Moving `q_k`
//! turns the subtree of k rigidly about `S_k`, which rotates motion vectors by `S_k ×`,
//! forces by `S_k ×*` and leaves scalars of one subtree unchanged:
//!
//! ```text
//! (1) ∂M_jl/∂q_k = 0                                              for k ⪯ j
//! (2)            = −(S_k × S_j)ᵀ·α_l                               for j ≺ k ⪯ l
//! (3)            = −(S_k × S_j)ᵀ·IC_k·S_l − (S_k × S_l)ᵀ·IC_k·S_j   for l ≺ k
//! ```
//! and 0 for k off the path.
//!
//! **Recursively** (Echeandia & Wensing 2021, "Numerical methods to compute the Coriolis matrix
//! and Christoffel symbols for rigid-body systems", J. Comput. Nonlinear Dyn. 16(9); the
//! algorithm of Pinocchio's `computeCoriolisMatrix`): with body velocities `v_i`, world inertias
//! `I_i`, momenta `h_i = I_i·v_i` and `B_i = ½(v_i ×* I_i − I_i·v_i × + (h_i ×̄*))`, where
//! `(h ×̄*)·u = u ×* h`, the Christoffel matrix is `C = Σ_i J_iᵀ·(I_i·J̇_i + B_i·J_i)`. Summed
//! over subtrees (`BC`, `IC` composites, `ψ_k = S_k × v_λ(k)` so that `Ṡ_k = −ψ_k`):
//!
//! ```text
//! (4) β_j = BC_jᵀ·S_j = ½(İC_j·S_j − S_j ×* hC_j),   γ_j = BC_j·S_j − IC_j·ψ_j
//! (5) C_jk = β_jᵀ·S_k − α_jᵀ·ψ_k   for k ⪯ j,      C_kj = S_kᵀ·γ_j   for k ≺ j
//! ```
//! with `İC_j` the composite of the inertia rates `v_i ×* I_i − I_i·v_i ×` and `hC_j` the
//! composite momentum.

use nalgebra::DMatrix;

use super::crba::{composite_pass, world_bodies_from_q};
use super::{check_vector, DynamicsData};
use crate::error::Result;
use crate::model::{Data, Model};
use crate::spatial::Motion;

/// `∂M/∂q_k` for every k (equations 1–3), into `data.dynamics.mass_matrix_derivatives` (one
/// nq × nq matrix per k). Motor inertia is constant and does not appear. O(n³); allocates
/// nothing.
pub fn mass_matrix_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a [DMatrix<f64>]> {
    model.check_q("q", q)?;
    world_bodies_from_q(model, data, q);
    let d = &mut data.dynamics;
    composite_pass(model, d);
    d.mass_matrix_derivatives_sized();
    let (w, c, dm) = (&d.world, &d.consts, &mut d.mass_matrix_derivatives);
    dm.iter_mut().for_each(|m| m.fill(0.0));
    let joints = model.joints();
    let mut add = |k: usize, j: usize, l: usize, v: f64| {
        let m = &mut dm[c.index[k]];
        let scale = c.multiplier[k];
        c.add(m, j, l, scale * v);
        if j != l {
            c.add(m, l, j, scale * v);
        }
    };
    for l in 0..joints.len() {
        let mut jj = Some(l);
        while let Some(j) = jj {
            // (2): k from l up to, not including, j.
            let mut k = l;
            while k != j {
                add(k, j, l, -w.s[k].cross(&w.s[j]).dot(&w.alpha[l]));
                k = joints[k].parent.expect("j is an ancestor of k");
            }
            // (3): k a strict descendant of l.
            for k in l + 1..joints.len() {
                if is_ancestor(model, l, k) {
                    let ic = &w.inertia[k];
                    let v = -w.s[k].cross(&w.s[j]).dot(&ic.mul_motion(&w.s[l]))
                        - w.s[k].cross(&w.s[l]).dot(&ic.mul_motion(&w.s[j]));
                    add(k, j, l, v);
                }
            }
            jj = joints[j].parent;
        }
    }
    Ok(&d.mass_matrix_derivatives)
}

/// The Coriolis matrix from the Christoffel symbols of [`mass_matrix_derivatives`]: the
/// readable reference (O(n³)). Into `data.dynamics.coriolis`.
pub fn coriolis_christoffel<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'a DMatrix<f64>> {
    check_vector(model, "qd", qd)?;
    mass_matrix_derivatives(model, data, q)?;
    let d = &mut data.dynamics;
    super::square(&mut d.coriolis, d.nq);
    let (dm, c) = (&d.mass_matrix_derivatives, &mut d.coriolis);
    let n = model.nq();
    for i in 0..n {
        for j in 0..n {
            c[(i, j)] = (0..n)
                .map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k])
                .sum();
        }
    }
    super::check_result(model, "C(q, q̇)", d.coriolis.as_slice(), &[("qd", qd)])?;
    Ok(&d.coriolis)
}

/// The Coriolis matrix `C(q, q̇)` by the recursive algorithm (equations 4–5), into
/// `data.dynamics.coriolis`. O(n²) after one base-to-tip and one tip-to-base pass; allocates
/// nothing.
///
/// ```
/// use arkad::dynamics::{coriolis, nonlinear_effects, gravity};
/// let model = arkad::model::robots::builtin("puma560").unwrap();
/// let mut data = model.data();
/// let (q, qd) = ([0.1, 0.2, -0.3, 0.4, 0.5, 0.6], [0.5, -0.4, 0.3, 0.2, -0.1, 0.7]);
/// let cqd = coriolis(&model, &mut data, &q, &qd).unwrap() * nalgebra::DVector::from_column_slice(&qd);
/// let g = gravity(&model, &mut data, &q).unwrap().clone();
/// let h = nonlinear_effects(&model, &mut data, &q, &qd).unwrap();
/// assert!((cqd - (h - g)).norm() < 1e-12);
/// ```
pub fn coriolis<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'a DMatrix<f64>> {
    model.check_q("q", q)?;
    check_vector(model, "qd", qd)?;
    world_bodies_from_q(model, data, q);
    let d = &mut data.dynamics;
    d.consts.gather(qd, &mut d.joint.qd);
    world_pass::<false>(model, d);
    fill_coriolis(model, d);
    super::check_result(model, "C(q, q̇)", d.coriolis.as_slice(), &[("qd", qd)])?;
    Ok(&d.coriolis)
}

/// The world-frame pass of [`coriolis`] and, with `ACC`, of the derivatives: velocities,
/// inertia rates, momenta (and accelerations, forces) base to tip, their composites tip to
/// base, and `α`, `β`, `γ` (and `ρ`). Reads `d.joint.qd` (and `d.joint.qdd`) and the world
/// bodies of [`world_bodies_from_q`].
#[inline]
pub(crate) fn world_pass<const ACC: bool>(model: &Model, d: &mut DynamicsData) {
    let (w, joint) = (&mut d.world, &d.joint);
    let a0 = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    let joints = model.joints();
    for (i, j) in joints.iter().enumerate() {
        let (vp, ap) = match j.parent {
            Some(p) => (w.v[p], w.a[p]),
            None => (Motion::zero(), a0),
        };
        let s = w.s[i];
        let vj = s * joint.qd[i];
        let v = vp + vj;
        let inertia = w.inertia[i];
        let h = inertia.mul_motion(&v);
        w.psi[i] = s.cross(&vp);
        w.momentum[i] = h;
        w.inertia_rate[i] = inertia.rate(&v);
        if ACC {
            let a = ap + s * joint.qdd[i] + v.cross(&vj);
            w.phi[i] = s.cross(&ap) - w.psi[i].cross(&vp);
            w.force[i] = inertia.mul_motion(&a) + v.cross_force(&h);
            w.a[i] = a;
        }
        w.v[i] = v;
    }
    for (i, j) in joints.iter().enumerate().rev() {
        let (s, psi) = (w.s[i], w.psi[i]);
        let (ic, ir, hc) = (w.inertia[i], w.inertia_rate[i], w.momentum[i]);
        let (ir_s, s_h) = (ir.mul_motion(&s), s.cross_force(&hc));
        w.alpha[i] = ic.mul_motion(&s);
        w.beta[i] = (ir_s - s_h) * 0.5;
        w.gamma[i] = (ir_s + s_h) * 0.5 - ic.mul_motion(&psi);
        if ACC {
            let phi = w.phi[i];
            w.rho[i] = s.cross_force(&w.force[i])
                - ic.mul_motion(&phi)
                - ir.mul_motion(&psi)
                - psi.cross_force(&hc);
        }
        if let Some(p) = j.parent {
            w.inertia[p] += ic;
            w.inertia_rate[p] += ir;
            w.momentum[p] += hc;
            if ACC {
                let f = w.force[i];
                w.force[p] += f;
            }
        }
    }
}

/// Equation (5) into `d.coriolis`.
#[inline]
pub(crate) fn fill_coriolis(model: &Model, d: &mut DynamicsData) {
    super::square(&mut d.coriolis, d.nq);
    let (w, c, out) = (&d.world, &d.consts, &mut d.coriolis);
    out.fill(0.0);
    let joints = model.joints();
    for j in 0..joints.len() {
        let (alpha, beta, gamma) = (&w.alpha[j], &w.beta[j], &w.gamma[j]);
        c.add(out, j, j, w.s[j].dot(beta) - w.psi[j].dot(alpha));
        let mut kk = joints[j].parent;
        while let Some(k) = kk {
            c.add(out, j, k, w.s[k].dot(beta) - w.psi[k].dot(alpha));
            c.add(out, k, j, w.s[k].dot(gamma));
            kk = joints[k].parent;
        }
    }
}

/// Whether joint `a` is a strict ancestor of joint `b`.
fn is_ancestor(model: &Model, a: usize, b: usize) -> bool {
    let mut j = model.joints()[b].parent;
    while let Some(p) = j {
        if p == a {
            return true;
        }
        j = model.joints()[p].parent;
    }
    false
}
