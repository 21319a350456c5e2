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

use super::aba::project;
use super::cholesky::{factor, inverse};
use super::crba::crba;
use super::{singular_inertia, DynamicsOptions};
use crate::error::Result;
use crate::model::{Data, Model};
use crate::spatial::{ArticulatedInertia, Force};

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
    recursion(model, data, q, options)?;
    Ok(&data.dynamics.minv)
}

/// The recursion into `data.dynamics.minv`, on the widest instruction set this machine has:
/// compiled once for AVX2 and once for the target's baseline, the same bits from both (see
/// `aba.rs`).
#[inline(always)]
fn recursion(model: &Model, data: &mut Data, q: &[f64], options: &DynamicsOptions) -> Result<()> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, just detected.
        return unsafe { recursion_avx2(model, data, q, options) };
    }
    recursion_inline(model, data, q, options)
}

/// [`recursion_inline`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn recursion_avx2(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    options: &DynamicsOptions,
) -> Result<()> {
    recursion_inline(model, data, q, options)
}

/// The recursion itself.
#[inline(always)]
fn recursion_inline(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    options: &DynamicsOptions,
) -> Result<()> {
    // The kinematics pass first, then the world subspaces and inertias as a plain loop, which
    // compiles into the AVX2 instantiation as a whole.
    crate::kinematics::forward::forward_pass(model, data, q);
    let Data {
        world_from_joint,
        dynamics: d,
        ..
    } = data;
    for (i, world) in world_from_joint.iter().enumerate() {
        let c = &d.consts;
        d.world.s[i] = c.axis[i].transform(&c.s[i], world);
        d.world.inertia[i] = c.inertia[i].transform(world);
    }
    let joints = model.joints();
    let n = joints.len();
    super::square(&mut d.minv, d.nq);
    d.articulated.columns_sized(n);
    let (w, ab, c, out) = (&d.world, &mut d.articulated, &d.consts, &mut d.minv);
    for i in 0..n {
        ab.ia[i] = ArticulatedInertia::from_rigid(&w.inertia[i]);
        ab.pa_cols[i * n + i..(i + 1) * n].fill(Force::zero());
    }
    // Row i of M⁻¹ (columns i..n) is kept in column i of `out` (the lower triangle, contiguous
    // in the column-major matrix) until pass 2 mirrors it.
    let out = out.as_mut_slice();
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
        let (before, after) = ab.pa_cols.split_at_mut(i * n);
        let pa_i = &after[i..n];
        let row = &mut out[i * n + i..(i + 1) * n];
        for (r, pa) in row.iter_mut().zip(pa_i) {
            *r = -s.dot(pa);
        }
        row[0] += 1.0;
        if let Some(p) = j.parent {
            let ia = project(&ab.ia[i], &u_force, 1.0 / dd);
            ab.ia[p] += ia;
            let scaled = u_force * (1.0 / dd);
            for ((pp, pa), &r) in before[p * n + i..(p + 1) * n]
                .iter_mut()
                .zip(pa_i)
                .zip(&*row)
            {
                *pp += *pa + scaled * r;
            }
        }
    }
    for (i, j) in joints.iter().enumerate() {
        let (s, u_force, inv) = (w.s[i], ab.u_force[i], 1.0 / ab.d[i]);
        let (before, after) = ab.a_cols.split_at_mut(i * n);
        let a_i = &mut after[i..n];
        let row = &mut out[i * n + i..(i + 1) * n];
        match j.parent {
            Some(p) => {
                for ((a, ap), r) in a_i.iter_mut().zip(&before[p * n + i..(p + 1) * n]).zip(row) {
                    let m = (*r - ap.dot(&u_force)) * inv;
                    *r = m;
                    *a = *ap + s * m;
                }
            }
            None => {
                for (a, r) in a_i.iter_mut().zip(row) {
                    let m = *r * inv;
                    *r = m;
                    *a = s * m;
                }
            }
        }
    }
    for i in 0..n {
        for col in i + 1..n {
            out[col * n + i] = out[i * n + col];
        }
    }
    Ok(())
}
