//! The batched joint-space inertia matrix by the composite rigid body algorithm.
//!
//! Featherstone 2008, RBDA Table 6.2, in body frames, as [`crba`](crate::dynamics::crba):
//!
//! ```text
//! (1) IC_i = I_i + Σ_{children c} x_c*·IC_c·x_c⁻¹   (tip to base)
//! (2) F = IC_i·S_i,  M_ii = S_iᵀ·F
//! (3) for j = i, λ(i), ... while λ(j) exists:  F = x_j*·F,  j = λ(j),  M_ij = M_ji = S_jᵀ·F
//! (4) M_ii += G_i²·Jm_i         (motor inertia, unless rigid)
//! ```
//!
//! Mimic joints contract the entries, `M[k_i, k_j] += m_i·m_j·S_jᵀ·F`.

use super::dispatch::{Block, Kernel};
use super::lane::{self, Inertia, V};
use super::rnea::{inertia_times_subspace, subspace_dot};
use super::{fk, Consts, Io};
use crate::error::Result;

/// The batched [`crba`](super::crba).
pub(crate) struct Crba;

impl Kernel for Crba {
    #[inline(always)]
    fn run<const L: usize, const F: bool>(
        c: &Consts,
        s: &mut Block<L, F>,
        io: &mut Io,
    ) -> Result<()> {
        let nq = c.nq;
        let width = nq * nq;
        for first in (0..io.n).step_by(L) {
            let lanes = L.min(io.n - first);
            Io::gather(c, io.q, first, lanes, true, &mut s.theta);
            // (1): the composite inertias, tip to base.
            for (i, j) in c.joints.iter().enumerate() {
                s.x[i] = fk::parent_from_child(j, s.theta[i]);
                s.inertia[i] = Inertia::splat(&j.inertia);
            }
            for (i, j) in c.joints.iter().enumerate().rev() {
                if let Some(p) = j.parent {
                    let moved = s.inertia[i].transform(&s.x[i]);
                    s.inertia[p] = s.inertia[p].add(&moved);
                }
            }
            // (2)–(4): each force column carried up the chain.
            let m = &mut s.out[..width];
            m.fill(V::zero());
            let mut add = |i: usize, k: usize, v: V<L, F>| {
                let (a, b) = (&c.joints[i], &c.joints[k]);
                let e = &mut m[a.index * nq + b.index];
                *e = V::splat(a.multiplier * b.multiplier).mul_add(v, *e);
            };
            for (i, ji) in c.joints.iter().enumerate() {
                let mut f = inertia_times_subspace(&s.inertia[i], &ji.s);
                let armature = if io.options.motor_inertia {
                    ji.armature
                } else {
                    0.0
                };
                add(i, i, subspace_dot(&ji.s, &f) + V::splat(armature));
                let mut j = i;
                while let Some(k) = c.joints[j].parent {
                    f = f.transform(&s.x[j]);
                    let v = subspace_dot(&c.joints[k].s, &f);
                    add(i, k, v);
                    add(k, i, v);
                    j = k;
                }
            }
            let rows = &mut io.out[width * first..width * (first + lanes)];
            lane::scatter_rows(&s.out, rows, width);
        }
        Ok(())
    }
}
