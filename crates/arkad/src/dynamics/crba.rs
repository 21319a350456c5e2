//! The joint-space inertia matrix by the composite rigid body algorithm (CRBA).
//!
//! Featherstone 2008, RBDA Table 6.2 (Walker & Orin 1982), in body frames, with
//! `x_i = λ(i)_X_i(q_i)` (parent ← child) and `S_i`, `I_i` constant in body i's frame:
//!
//! ```text
//! (1) IC_i = I_i + Σ_{children c} x_c*·IC_c·x_c⁻¹   (tip to base)
//! (2) F = IC_i·S_i,  M_ii = S_iᵀ·F
//! (3) for j = i, λ(i), ... while λ(j) exists:  F = x_j*·F,  j = λ(j),  M_ij = M_ji = S_jᵀ·F
//! (4) M_ii += G_i²·Jm_i         (motor inertia, unless rigid)
//! ```
//!
//! No world poses are formed: each composite inertia moves one link up by its parent transform,
//! and each force column `F` is carried up the chain by the same transforms (Pinocchio's
//! `LOCAL` convention). The full symmetric matrix is written (not a triangle). Mimic joints
//! contract (3) into `M[k_i, k_j] += m_i·m_j·S_jᵀ·F`.
//!
//! The world-frame variant (world inertias add without transforms, `α_i = IC_i·S_i`,
//! `M_ij = S_jᵀ·α_i`) is kept for the algorithms that need world composites
//! ([`coriolis`](super::coriolis), [`derivatives`](super::derivatives)).

use nalgebra::DMatrix;

use super::{DynamicsData, DynamicsOptions};
use crate::error::Result;
use crate::kinematics::forward::for_each_parent_from_child;
use crate::model::{Data, Model};

/// The joint-space inertia matrix `M(q)` (nq × nq, kg·m² / kg), into
/// `data.dynamics.mass_matrix`; with [`DynamicsOptions::RIGID`] without motor inertia.
/// Works in body frames (it fills `data.dynamics.body.x` and the composite inertias
/// `.inertia`, except the root's on a serial chain; not the kinematics blocks of `data`).
/// Allocates nothing.
///
/// ```
/// use arkad::dynamics::{crba, DynamicsOptions};
/// let model = arkad::model::robots::builtin("stanford").unwrap();
/// let mut data = model.data();
/// let m = crba(&model, &mut data, &[0.1, 0.2, 0.3, 0.4, 0.5, 0.6], &DynamicsOptions::FULL).unwrap();
/// assert_eq!(m, &m.transpose());
/// ```
pub fn crba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    options: &DynamicsOptions,
) -> Result<&'a DMatrix<f64>> {
    model.check_q("q", q)?;
    options.validate()?;
    let d = &mut data.dynamics;
    let joints = model.joints();
    let chain = !d.consts.has_mimic
        && joints.len() > 1
        && joints
            .iter()
            .enumerate()
            .all(|(i, j)| j.parent == i.checked_sub(1));
    both_passes(model, d, q, options, chain);
    Ok(&d.mass_matrix)
}

/// Equations (1)–(4) into `d.mass_matrix`, on the widest instruction set this machine has:
/// compiled once for AVX2 and once for the target's baseline, the same bits from both (see
/// `aba.rs`).
#[inline(always)]
fn both_passes(
    model: &Model,
    d: &mut DynamicsData,
    q: &[f64],
    options: &DynamicsOptions,
    chain: bool,
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, just detected.
        return unsafe { both_passes_avx2(model, d, q, options, chain) };
    }
    both_passes_inline(model, d, q, options, chain)
}

/// [`both_passes_inline`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn both_passes_avx2(
    model: &Model,
    d: &mut DynamicsData,
    q: &[f64],
    options: &DynamicsOptions,
    chain: bool,
) {
    both_passes_inline(model, d, q, options, chain)
}

/// Equations (1)–(4).
#[inline(always)]
fn both_passes_inline(
    model: &Model,
    d: &mut DynamicsData,
    q: &[f64],
    options: &DynamicsOptions,
    chain: bool,
) {
    local_composites(model, d, q, chain);
    fill_local(model, d, options, chain);
}

/// Equation (1) in body frames: `body.x` the parent transforms, `body.inertia` the composite
/// inertias. On a serial chain each composite is written once, and the root's is left out
/// (`fill_local` forms `M₀₀` from the composite of body 1 directly).
#[inline(always)]
fn local_composites(model: &Model, d: &mut DynamicsData, q: &[f64], chain: bool) {
    let (b, c) = (&mut d.body, &d.consts);
    let joints = model.joints();
    for_each_parent_from_child(model, q, |i, _, _, x| b.x[i] = x);
    let n = joints.len();
    if chain {
        b.inertia[n - 1] = c.inertia[n - 1];
        for i in (1..n - 1).rev() {
            b.inertia[i] = c.inertia[i] + b.inertia[i + 1].transform(&b.x[i + 1]);
        }
        return;
    }
    b.inertia[..n].copy_from_slice(&c.inertia[..n]);
    for (i, j) in joints.iter().enumerate().rev() {
        if let Some(p) = j.parent {
            let moved = b.inertia[i].transform(&b.x[i]);
            b.inertia[p] += moved;
        }
    }
}

/// Equations (2)–(4) from `body.inertia` and `body.x`.
#[inline(always)]
fn fill_local(model: &Model, d: &mut DynamicsData, options: &DynamicsOptions, chain: bool) {
    super::square(&mut d.mass_matrix, d.nq);
    let (b, c, m) = (&mut d.body, &d.consts, &mut d.mass_matrix);
    let joints = model.joints();
    let armature = |i: usize| {
        if options.motor_inertia {
            c.armature[i]
        } else {
            0.0
        }
    };
    let n = joints.len();
    if chain {
        // A serial chain: all columns of the subtree move up together (independent transforms
        // rather than one long dependency chain per column), each entry written once.
        let (cols, out) = (&mut b.columns, m.as_mut_slice());
        // M₀₀ = S₀ᵀ·(I₀ + x₁*·IC₁·x₁⁻¹)·S₀ = S₀ᵀ·I₀·S₀ + mᵀ·IC₁·m with m = x₁⁻¹·S₀ (power
        // is frame-invariant), cheaper than moving IC₁ to the root.
        let m0 = c.s[0].inverse_transform(&b.x[1]);
        out[0] = c.axis[0].dot(&c.s[0], &c.axis[0].inertia_times(&c.inertia[0], &c.s[0]))
            + m0.dot(&b.inertia[1].mul_motion(&m0))
            + armature(0);
        for j in (1..n).rev() {
            cols[j] = c.axis[j].inertia_times(&b.inertia[j], &c.s[j]);
            out[j * n + j] = c.axis[j].dot(&c.s[j], &cols[j]) + armature(j);
            // Row 0 is written from frame 1 (below); the columns never reach frame 0.
            for col in j + 1..n {
                let v = c.axis[j].dot(&c.s[j], &cols[col]);
                out[col * n + j] = v;
                out[j * n + col] = v;
            }
            if j == 1 {
                // At the root only the one entry S_0ᵀ·F of each carried column is needed.
                for col in 1..n {
                    let v = c.axis[0].dot_transformed(&c.s[0], &cols[col], &b.x[1]);
                    out[col * n] = v;
                    out[col] = v;
                }
            } else if j > 1 {
                let x = &b.x[j];
                for f in &mut cols[j..n] {
                    *f = f.transform(x);
                }
            }
        }
        return;
    }
    if !c.has_mimic {
        // One joint per column: write each entry once (zeros stay only between branches).
        let out = m.as_mut_slice();
        out.fill(0.0);
        for i in 0..n {
            let mut f = c.axis[i].inertia_times(&b.inertia[i], &c.s[i]);
            out[i * n + i] = c.axis[i].dot(&c.s[i], &f) + armature(i);
            let mut j = i;
            while let Some(k) = joints[j].parent {
                // At the root only the one entry S_kᵀ·F of the carried force is needed.
                let v = if joints[k].parent.is_some() {
                    f = f.transform(&b.x[j]);
                    c.axis[k].dot(&c.s[k], &f)
                } else {
                    c.axis[k].dot_transformed(&c.s[k], &f, &b.x[j])
                };
                out[i * n + k] = v;
                out[k * n + i] = v;
                j = k;
            }
        }
        return;
    }
    m.fill(0.0);
    for i in 0..joints.len() {
        let mut f = c.axis[i].inertia_times(&b.inertia[i], &c.s[i]);
        c.add(m, i, i, c.axis[i].dot(&c.s[i], &f) + armature(i));
        let mut j = i;
        while let Some(k) = joints[j].parent {
            f = f.transform(&b.x[j]);
            let v = c.axis[k].dot(&c.s[k], &f);
            c.add(m, i, k, v);
            c.add(m, k, i, v);
            j = k;
        }
    }
}

/// Equations (1)–(2): `world.inertia` becomes the composite inertias, `world.alpha` the `α_i`.
#[inline]
pub(crate) fn composite_pass(model: &Model, d: &mut DynamicsData) {
    let w = &mut d.world;
    for (i, j) in model.joints().iter().enumerate().rev() {
        w.alpha[i] = w.inertia[i].mul_motion(&w.s[i]);
        if let Some(p) = j.parent {
            let ic = w.inertia[i];
            w.inertia[p] += ic;
        }
    }
}

/// The kinematics pass (it fills `joint_values`, `parent_from_joint`, `world_from_joint`, as
/// [`forward_kinematics`](crate::kinematics::forward_kinematics) does) fused with the world
/// motion subspaces `S_i` and world inertias `I_i` of every body.
#[inline(always)]
pub(crate) fn world_bodies_from_q(model: &Model, data: &mut Data, q: &[f64]) {
    let Data {
        joint_values,
        parent_from_joint,
        world_from_joint,
        dynamics: d,
        ..
    } = data;
    let (w, c) = (&mut d.world, &d.consts);
    for_each_parent_from_child(model, q, |i, j, qi, x| {
        let world = match j.parent {
            Some(p) => world_from_joint[p] * x,
            None => x,
        };
        joint_values[i] = qi;
        parent_from_joint[i] = x;
        world_from_joint[i] = world;
        w.s[i] = c.axis[i].transform(&c.s[i], &world);
        w.inertia[i] = c.inertia[i].transform(&world);
    });
}

/// Equations (3)–(4) from `world.alpha` and `world.s`.
#[inline]
pub(crate) fn fill_mass_matrix(model: &Model, d: &mut DynamicsData, options: &DynamicsOptions) {
    super::square(&mut d.mass_matrix, d.nq);
    let (w, c, m) = (&d.world, &d.consts, &mut d.mass_matrix);
    let joints = model.joints();
    if !c.has_mimic {
        // One joint per column: write each entry once (zeros stay only between branches).
        let n = joints.len();
        let out = m.as_mut_slice();
        out.fill(0.0);
        for i in 0..n {
            let alpha = &w.alpha[i];
            out[i * n + i] = w.s[i].dot(alpha)
                + if options.motor_inertia {
                    c.armature[i]
                } else {
                    0.0
                };
            let mut j = joints[i].parent;
            while let Some(k) = j {
                let v = w.s[k].dot(alpha);
                out[i * n + k] = v;
                out[k * n + i] = v;
                j = joints[k].parent;
            }
        }
        return;
    }
    m.fill(0.0);
    for i in 0..joints.len() {
        let alpha = &w.alpha[i];
        let diag = w.s[i].dot(alpha)
            + if options.motor_inertia {
                c.armature[i]
            } else {
                0.0
            };
        c.add(m, i, i, diag);
        let mut j = joints[i].parent;
        while let Some(k) = j {
            let v = w.s[k].dot(alpha);
            c.add(m, i, k, v);
            c.add(m, k, i, v);
            j = joints[k].parent;
        }
    }
}
