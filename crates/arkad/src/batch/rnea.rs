//! Batched inverse dynamics by the recursive Newton-Euler algorithm, in body frames.
//!
//! Featherstone 2008, RBDA Table 5.1, the passes of [`rnea`](crate::dynamics::rnea) on lanes:
//!
//! ```text
//! forward, i = 1..n:  v_i = x_i⁻¹·v_λ(i) + s_i·q̇_i
//!                     a_i = x_i⁻¹·a_λ(i) + v_i × s_i·q̇_i + s_i·q̈_i      a_0 = [−g; 0]
//!                     f_i = I_i·a_i + v_i ×* I_i·v_i
//! backward, i = n..1: τ_i = s_iᵀ·f_i,   f_λ(i) += x_i*·f_i
//! drive:              τ_i += G_i²·Jm_i·q̈_i + τ_f,i(q̇_i)
//! ```
//!
//! A motion subspace that is a frame axis is read off (`s·q̇` sets one entry, `sᵀ·f` picks
//! one), as the single call's `AxisSubspace` does; the subspace helpers here serve the CRBA
//! and ABA kernels too.

use super::dispatch::{Block, Kernel};
use super::lane::{self, Force, Inertia, Motion, Vec3, V};
use super::{fk, Consts, Io, Subspace};
use crate::dynamics::joint_friction;
use crate::dynamics::FrictionModel;
use crate::error::Result;

/// The other two axes `(a, b)` with `(k, a, b)` a cyclic permutation of `(0, 1, 2)`.
#[inline(always)]
pub(crate) fn cyclic(k: usize) -> (usize, usize) {
    match k {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    }
}

/// `m += s·k`.
#[inline(always)]
pub(crate) fn add_subspace<const L: usize, const F: bool>(
    m: &mut Motion<L, F>,
    s: &Subspace,
    k: V<L, F>,
) {
    match *s {
        Subspace::Linear(i) => m.lin.0[i] += k,
        Subspace::Angular(i) => m.ang.0[i] += k,
        Subspace::General(lin, ang) => {
            m.lin = m.lin.add_scaled(&Vec3::splat(&lin), k);
            m.ang = m.ang.add_scaled(&Vec3::splat(&ang), k);
        }
    }
}

/// `s·k` as a motion.
#[inline(always)]
pub(crate) fn subspace_times<const L: usize, const F: bool>(
    s: &Subspace,
    k: V<L, F>,
) -> Motion<L, F> {
    let mut m = Motion::zero();
    add_subspace(&mut m, s, k);
    m
}

/// `u × (e_i·k)`: entries `a`, `b` of `(u[b]·k, −u[a]·k)`, with `(i, a, b)` cyclic.
#[inline(always)]
fn cross_axis<const L: usize, const F: bool>(u: &Vec3<L, F>, i: usize, k: V<L, F>) -> Vec3<L, F> {
    let (a, b) = cyclic(i);
    let mut r = Vec3::zero();
    r.0[a] = u.0[b] * k;
    r.0[b] = -(u.0[a] * k);
    r
}

/// `v × (s·k)`.
#[inline(always)]
pub(crate) fn cross_subspace<const L: usize, const F: bool>(
    v: &Motion<L, F>,
    s: &Subspace,
    k: V<L, F>,
) -> Motion<L, F> {
    match *s {
        // [ω × 0 + v × e_i·k; ω × e_i·k]
        Subspace::Angular(i) => Motion {
            lin: cross_axis(&v.lin, i, k),
            ang: cross_axis(&v.ang, i, k),
        },
        // [ω × e_i·k; 0]
        Subspace::Linear(i) => Motion {
            lin: cross_axis(&v.ang, i, k),
            ang: Vec3::zero(),
        },
        Subspace::General(..) => v.cross(&subspace_times(s, k)),
    }
}

/// `sᵀ·f`.
#[inline(always)]
pub(crate) fn subspace_dot<const L: usize, const F: bool>(
    s: &Subspace,
    f: &Force<L, F>,
) -> V<L, F> {
    match *s {
        Subspace::Linear(i) => f.lin.0[i],
        Subspace::Angular(i) => f.ang.0[i],
        Subspace::General(lin, ang) => {
            Vec3::splat(&lin).dot(&f.lin) + Vec3::splat(&ang).dot(&f.ang)
        }
    }
}

/// `I·s`, the entries that `s` picks.
#[inline(always)]
pub(crate) fn inertia_times_subspace<const L: usize, const F: bool>(
    i: &Inertia<L, F>,
    s: &Subspace,
) -> Force<L, F> {
    let h = &i.h;
    match *s {
        Subspace::Linear(k) => {
            let (a, b) = cyclic(k);
            let mut f = Force::zero();
            f.lin.0[k] = i.mass;
            f.ang.0[a] = h.0[b];
            f.ang.0[b] = -h.0[a];
            f
        }
        Subspace::Angular(k) => {
            let (a, b) = cyclic(k);
            let mut f = Force::zero();
            f.lin.0[a] = -h.0[b];
            f.lin.0[b] = h.0[a];
            f.ang = i.rot.column(k);
            f
        }
        Subspace::General(..) => i.mul_motion(&subspace_times(s, V::splat(1.0))),
    }
}

/// Adds `τ_f(q̇_i)` lane by lane (the single call's scalar friction law) to `t`.
#[inline(always)]
pub(crate) fn add_friction<const L: usize, const F: bool>(
    t: &mut V<L, F>,
    drive: &crate::model::Drive,
    qd: V<L, F>,
    model: FrictionModel,
) {
    if model == FrictionModel::Off {
        return;
    }
    for l in 0..L {
        t.0[l] += joint_friction(drive, qd.0[l], model);
    }
}

/// The batched [`rnea`](super::rnea).
pub(crate) struct Rnea;

impl Kernel for Rnea {
    #[inline(always)]
    fn run<const L: usize, const F: bool>(
        c: &Consts,
        s: &mut Block<L, F>,
        io: &mut Io,
    ) -> Result<()> {
        let nq = c.nq;
        let drives = io.model.joints();
        let a0 = c.base_acceleration();
        for first in (0..io.n).step_by(L) {
            let lanes = L.min(io.n - first);
            io.gather_state(c, first, lanes, s);
            forward_pass(c, s, &a0);
            // Backward pass: joint torques, forces carried to the parents.
            for (i, j) in c.joints.iter().enumerate().rev() {
                let f = s.f[i];
                s.u[i] = subspace_dot(&j.s, &f);
                if let Some(p) = j.parent {
                    s.f[p] = s.f[p].add(&f.transform(&s.x[i]));
                }
            }
            let out = &mut s.out[..nq];
            out.fill(V::zero());
            for (i, (j, drive)) in c.joints.iter().zip(drives).enumerate() {
                let mut t = s.u[i];
                add_friction(&mut t, &drive.drive, s.qd[i], io.options.friction);
                if io.options.motor_inertia {
                    t = V::splat(j.armature).mul_add(s.third[i], t);
                }
                out[j.index] = V::splat(j.multiplier).mul_add(t, out[j.index]);
            }
            let rows = &mut io.out[nq * first..nq * (first + lanes)];
            lane::scatter_rows(out, rows, nq);
        }
        Ok(())
    }
}

/// The forward pass: `x`, `v`, `a`, `f` of every body from the joint lanes.
#[inline(always)]
fn forward_pass<const L: usize, const F: bool>(c: &Consts, s: &mut Block<L, F>, a0: &Motion<L, F>) {
    for (i, j) in c.joints.iter().enumerate() {
        let x = fk::parent_from_child(j, s.theta[i]);
        let (mut v, mut a) = match j.parent {
            Some(p) => (s.v[p].inverse_transform(&x), s.a[p].inverse_transform(&x)),
            None => (Motion::zero(), a0.inverse_transform(&x)),
        };
        let qd = s.qd[i];
        add_subspace(&mut v, &j.s, qd);
        a = a.add(&cross_subspace(&v, &j.s, qd));
        add_subspace(&mut a, &j.s, s.third[i]);
        let inertia = Inertia::splat(&j.inertia);
        let f = inertia
            .mul_motion(&a)
            .add(&v.cross_force(&inertia.mul_motion(&v)));
        s.x[i] = x;
        s.v[i] = v;
        s.a[i] = a;
        s.f[i] = f;
    }
}
