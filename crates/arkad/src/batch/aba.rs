//! Batched forward dynamics by the articulated-body algorithm, in body frames.
//!
//! Featherstone 2008, RBDA Table 7.1, the three passes of [`aba`](crate::dynamics::aba) on
//! lanes (why body frames: see there):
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
//! Needs one joint per configuration variable; [`aba`](super::aba) sends models with mimic
//! joints to the single call before this kernel runs.

use super::dispatch::{Block, Kernel};
use super::lane::{self, Articulated, Force, Inertia, Motion, Vec3, V};
use super::rnea::{add_friction, add_subspace, cross_subspace, subspace_dot, subspace_times};
use super::{fk, Consts, Io, Subspace};
use crate::error::Result;

/// `IA·s`.
#[inline(always)]
fn articulated_times_subspace<const L: usize, const F: bool>(
    ia: &Articulated<L, F>,
    s: &Subspace,
) -> Force<L, F> {
    match *s {
        // [A·e_k; Bᵀ·e_k]
        Subspace::Linear(k) => Force {
            lin: ia.a.column(k),
            ang: Vec3(ia.b.0[k]),
        },
        // [B·e_k; D·e_k]
        Subspace::Angular(k) => Force {
            lin: ia.b.column(k),
            ang: ia.d.column(k),
        },
        Subspace::General(..) => ia.mul_motion(&subspace_times(s, V::splat(1.0))),
    }
}

/// The batched [`aba`](super::aba).
pub(crate) struct Aba;

impl Kernel for Aba {
    const FUSED: bool = false;

    #[inline(always)]
    fn run<const L: usize, const F: bool>(
        c: &Consts,
        s: &mut Block<L, F>,
        io: &mut Io,
    ) -> Result<()> {
        let nq = c.nq;
        let a0 = c.base_acceleration();
        for first in (0..io.n).step_by(L) {
            let lanes = L.min(io.n - first);
            io.gather_state(c, first, lanes, s);
            velocity_pass(c, s, io);
            articulated_pass(c, s, io, first, lanes)?;
            for (i, j) in c.joints.iter().enumerate() {
                let ap = match j.parent {
                    Some(p) => &s.a[p],
                    None => &a0,
                };
                let a = ap.inverse_transform(&s.x[i]).add(&s.c[i]);
                let qdd = (s.u[i] - a.dot(&s.u_force[i])) / s.d[i];
                let mut a = a;
                add_subspace(&mut a, &j.s, qdd);
                s.a[i] = a;
                s.out[i] = qdd;
            }
            let rows = &mut io.out[nq * first..nq * (first + lanes)];
            lane::scatter_rows(&s.out, rows, nq);
        }
        Ok(())
    }
}

/// Pass 1: `x`, `v`, `c`, `IA`, `pA` and `τ − τ_f` of every body.
#[inline(always)]
fn velocity_pass<const L: usize, const F: bool>(c: &Consts, s: &mut Block<L, F>, io: &Io) {
    let drives = io.model.joints();
    for (i, (j, joint)) in c.joints.iter().zip(drives).enumerate() {
        let x = fk::parent_from_child(j, s.theta[i]);
        let mut v = match j.parent {
            Some(p) => s.v[p].inverse_transform(&x),
            None => Motion::zero(),
        };
        let qd = s.qd[i];
        add_subspace(&mut v, &j.s, qd);
        let inertia = Inertia::splat(&j.inertia);
        s.x[i] = x;
        s.v[i] = v;
        s.c[i] = cross_subspace(&v, &j.s, qd);
        s.ia[i] = Articulated::from_rigid(&inertia);
        s.f[i] = v.cross_force(&inertia.mul_motion(&v));
        let mut friction = V::zero();
        add_friction(&mut friction, &joint.drive, qd, io.options.friction);
        s.u[i] = s.third[i] - friction;
    }
}

/// Pass 2, tip to base; an error names the first configuration of the group where a joint
/// moves no inertia.
#[inline(always)]
fn articulated_pass<const L: usize, const F: bool>(
    c: &Consts,
    s: &mut Block<L, F>,
    io: &Io,
    first: usize,
    lanes: usize,
) -> Result<()> {
    for (i, j) in c.joints.iter().enumerate().rev() {
        let u_force = articulated_times_subspace(&s.ia[i], &j.s);
        let armature = if io.options.motor_inertia {
            j.armature
        } else {
            0.0
        };
        let dd = subspace_dot(&j.s, &u_force) + V::splat(armature);
        if let Some(l) = (0..lanes).find(|&l| !(dd.0[l] > 0.0)) {
            let e = crate::dynamics::singular_inertia(io.model, i, true);
            return Err(super::at_configuration(first + l, e));
        }
        let u = s.u[i] - subspace_dot(&j.s, &s.f[i]);
        (s.u_force[i], s.d[i], s.u[i]) = (u_force, dd, u);
        if let Some(p) = j.parent {
            let mut ia = s.ia[i];
            ia.sub_outer(&u_force, dd.recip());
            let k = u / dd;
            let pa = s.f[i].add(&ia.mul_motion(&s.c[i])).add(&Force {
                lin: u_force.lin.scale(k),
                ang: u_force.ang.scale(k),
            });
            let x = &s.x[i];
            let moved = ia.transform(x);
            s.ia[p] = s.ia[p].add(&moved);
            s.f[p] = s.f[p].add(&pa.transform(x));
        }
    }
    Ok(())
}
