//! Batched direct kinematics: the end-effector pose of `L` configurations per pass, and the
//! joint transforms every batched kernel starts from.
//!
//! The same base-to-tip pass as [`forward`](crate::kinematics::forward) (Siciliano et al.
//! 2009, eq. 2.50; Featherstone 2008, §4.1), `world_from_joint[i] = world_from_joint[λ(i)] ·
//! parent_from_joint_i · motion_i(q_i)`, over the chain to the end effector only.

use super::dispatch::{Block, Kernel};
use super::lane::{Mat3, Pose, Vec3, V};
use super::{Consts, Io, JointConst, JointMotion};
use crate::error::Result;

/// `parent_from_child(θ) = parent_from_joint · motion(θ)` of joint `j` in every lane, as
/// [`Joint::parent_from_child`](crate::model::Joint::parent_from_child) forms it.
#[inline(always)]
pub(crate) fn parent_from_child<const L: usize, const F: bool>(
    j: &JointConst,
    theta: V<L, F>,
) -> Pose<L, F> {
    let placement = Pose::splat(&j.placement);
    match j.motion {
        JointMotion::RotateColumns(a, b) => {
            // Columns a, b rotate in their plane: R·Rk(θ) = [.., c·ra + s·rb, −s·ra + c·rb, ..].
            let (s, c) = theta.sin_cos();
            let mut r = placement.r.0;
            for row in &mut r {
                let (ra, rb) = (row[a], row[b]);
                row[a] = rb.mul_add(s, ra * c);
                row[b] = rb.mul_sub(c, ra * s);
            }
            Pose {
                r: Mat3(r),
                p: placement.p,
            }
        }
        JointMotion::Rotate(u) => {
            // Rodrigues' formula, written as nalgebra's `Rotation3::from_axis_angle`.
            let (s, c) = theta.sin_cos();
            let one = V::splat(1.0);
            let omc = one - c;
            let [x, y, z] = u.map(V::splat);
            let (xx, yy, zz) = (x * x, y * y, z * z);
            let (xy, xz, yz) = (x * y * omc, x * z * omc, y * z * omc);
            let m = Mat3([
                [xx + (one - xx) * c, xy - z * s, xz + y * s],
                [xy + z * s, yy + (one - yy) * c, yz - x * s],
                [xz - y * s, yz + x * s, zz + (one - zz) * c],
            ]);
            Pose {
                r: placement.r.mul(&m),
                p: placement.p,
            }
        }
        JointMotion::Translate(u) => Pose {
            p: placement.r.mul_vec(&Vec3::splat(&u).scale(theta)) + placement.p,
            r: placement.r,
        },
    }
}

/// The world poses of the joints on the chain to the end effector into `s.world` (from the
/// joint values `s.theta`); returns `world_from_ee`.
#[inline(always)]
pub(crate) fn chain_poses<const L: usize, const F: bool>(
    c: &Consts,
    s: &mut Block<L, F>,
) -> Pose<L, F> {
    for &i in &c.chain {
        let j = &c.joints[i];
        let x = parent_from_child(j, s.theta[i]);
        s.world[i] = match j.parent {
            Some(p) => s.world[p].compose(&x),
            None => x,
        };
    }
    let body_from_ee = Pose::splat(&c.body_from_ee);
    match c.ee_body {
        Some(b) => s.world[b].compose(&body_from_ee),
        None => body_from_ee,
    }
}

/// The batched [`fk`](super::fk).
pub(crate) struct Fk;

impl Kernel for Fk {
    #[inline(always)]
    fn run<const L: usize, const F: bool>(
        c: &Consts,
        s: &mut Block<L, F>,
        io: &mut Io,
    ) -> Result<()> {
        for first in (0..io.n).step_by(L) {
            let lanes = L.min(io.n - first);
            Io::gather(c, io.q, first, lanes, true, &mut s.theta);
            s.ee = chain_poses(c, s);
            // Read back through an opaque reference, so the pose is stored to its lanes first:
            // otherwise LLVM forwards each lane straight into the strided rows below and
            // scalarises the products that form it (callgrind: 1082 → 657 instructions per
            // panda configuration with the store).
            let ee = std::hint::black_box(&s.ee);
            for (l, out) in io.out[16 * first..16 * (first + lanes)]
                .chunks_exact_mut(16)
                .enumerate()
            {
                for r in 0..3 {
                    for k in 0..3 {
                        out[4 * r + k] = ee.r.0[r][k].0[l];
                    }
                    out[4 * r + 3] = ee.p.0[r].0[l];
                }
                out[12..].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
            }
        }
        Ok(())
    }
}
