//! The batched end-effector Jacobian.
//!
//! Column `k_i` sums, over the joints on the chain to the end effector, `m_i` times the joint's
//! contribution (Siciliano et al. 2009, §3.1.3, eq. 3.30), as
//! [`jacobian`](crate::kinematics::jacobian) forms it:
//!
//! ```text
//! revolute: [a_i × (p − p_i); a_i]     prismatic: [a_i; 0]
//! ```
//!
//! `a_i` the joint axis and `p_i` the joint origin in the world, `p` the end-effector origin;
//! then re-expressed in the frame asked for: local `[Rᵀ·v; Rᵀ·ω]`, world `[v + p × ω; ω]`.

use super::dispatch::{Block, Kernel};
use super::lane::{self, Vec3, V};
use super::{fk, Consts, Io, JointMotion};
use crate::error::Result;
use crate::kinematics::ReferenceFrame;

/// The batched [`jacobian`](super::jacobian).
pub(crate) struct Jacobian;

impl Kernel for Jacobian {
    #[inline(always)]
    fn run<const L: usize, const F: bool>(
        c: &Consts,
        s: &mut Block<L, F>,
        io: &mut Io,
    ) -> Result<()> {
        let nq = c.nq;
        let width = 6 * nq;
        for first in (0..io.n).step_by(L) {
            let lanes = L.min(io.n - first);
            Io::gather(c, io.q, first, lanes, true, &mut s.theta);
            let ee = fk::chain_poses(c, s);
            columns(c, s, &ee.p);
            let cols = &mut s.out[..width];
            match io.reference {
                ReferenceFrame::LocalWorldAligned => {}
                ReferenceFrame::Local => {
                    for k in 0..nq {
                        for part in [0, 3] {
                            let v = Vec3([0, 1, 2].map(|r| cols[(part + r) * nq + k]));
                            let w = ee.r.tr_mul_vec(&v);
                            for r in 0..3 {
                                cols[(part + r) * nq + k] = w.0[r];
                            }
                        }
                    }
                }
                ReferenceFrame::World => {
                    for k in 0..nq {
                        let lin = Vec3([0, 1, 2].map(|r| cols[r * nq + k]));
                        let ang = Vec3([3, 4, 5].map(|r| cols[r * nq + k]));
                        let w = lin + ee.p.cross(&ang);
                        for r in 0..3 {
                            cols[r * nq + k] = w.0[r];
                        }
                    }
                }
            }
            let rows = &mut io.out[width * first..width * (first + lanes)];
            lane::scatter_rows(cols, rows, width);
        }
        Ok(())
    }
}

/// The world-aligned columns for the end-effector origin `p` into `s.out` (6 × nq, row-major),
/// from the chain's world poses.
#[inline(always)]
fn columns<const L: usize, const F: bool>(c: &Consts, s: &mut Block<L, F>, p: &Vec3<L, F>) {
    let nq = c.nq;
    let cols = &mut s.out[..6 * nq];
    cols.fill(V::zero());
    for &i in c.chain.iter().rev() {
        let j = &c.joints[i];
        let pose = &s.world[i];
        let m = V::splat(j.multiplier);
        let k = j.index;
        let add = |cols: &mut [V<L, F>], first_row: usize, v: &Vec3<L, F>| {
            for r in 0..3 {
                let e = &mut cols[(first_row + r) * nq + k];
                *e = v.0[r].mul_add(m, *e);
            }
        };
        match j.motion {
            JointMotion::RotateColumns(..) | JointMotion::Rotate(_) => {
                let a = axis(j, pose);
                add(cols, 0, &a.cross(&(*p - pose.p)));
                add(cols, 3, &a);
            }
            JointMotion::Translate(_) => add(cols, 0, &axis(j, pose)),
        }
    }
}

/// The joint axis in the world, `R_i·axis` (a column of `R_i` for a frame axis).
#[inline(always)]
fn axis<const L: usize, const F: bool>(
    j: &super::JointConst,
    pose: &super::lane::Pose<L, F>,
) -> Vec3<L, F> {
    match (j.motion, j.s) {
        (JointMotion::RotateColumns(a, b), _) => pose.r.column(3 - a - b),
        (_, super::Subspace::Linear(k)) => pose.r.column(k),
        (JointMotion::Rotate(u) | JointMotion::Translate(u), _) => pose.r.mul_vec(&Vec3::splat(&u)),
    }
}
