//! Direct kinematics: the world pose of every joint and frame.
//!
//! One base-to-tip pass, `world_from_joint[i] = world_from_joint[parent(i)] · parent_from_joint_i(q_i)`
//! (Siciliano et al. 2009, §2.9, eq. 2.50, generalised to trees as in Featherstone 2008, §4.1).

use crate::error::Result;
use crate::model::{Data, Joint, Model};
use crate::spatial::Transform;

/// Computes `data.joint_values`, `data.parent_from_joint` and `data.world_from_joint` for
/// configuration `q` (length [`Model::nq`], rad or m). Allocates nothing.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    model.check_q("q", q)?;
    forward_pass(model, data, q);
    Ok(())
}

/// The base-to-tip pass, after the arguments were checked.
pub(crate) fn forward_pass(model: &Model, data: &mut Data, q: &[f64]) {
    let Data {
        joint_values,
        parent_from_joint,
        world_from_joint,
        ..
    } = data;
    // The previous joint's world pose, kept in registers: on a serial chain it is the parent's,
    // and reading it back from the store just made would wait on that store.
    let mut previous = Transform::identity();
    for_each_parent_from_child(model, q, |i, joint, qi, parent_from_child| {
        joint_values[i] = qi;
        parent_from_joint[i] = parent_from_child;
        let world = match joint.parent {
            Some(p) if p + 1 == i => previous * parent_from_child,
            Some(p) => world_from_joint[p] * parent_from_child,
            None => parent_from_child,
        };
        world_from_joint[i] = world;
        previous = world;
    });
}

/// Joints per block of sines and cosines taken at once.
const SIN_COS_BLOCK: usize = 8;

/// Calls `f(i, joint_i, q_i, parent_from_child_i(q_i))` for every joint in order (parents
/// first), the sines and cosines of each block of joints taken at once
/// ([`sin_cos_block`](crate::numeric::sincos::sin_cos_block)) rather than one libm call each.
/// The shared first step of every base-to-tip pass.
#[inline(always)]
pub(crate) fn for_each_parent_from_child(
    model: &Model,
    q: &[f64],
    mut f: impl FnMut(usize, &Joint, f64, Transform),
) {
    let mut values = [0.0; SIN_COS_BLOCK];
    let mut sin = [0.0; SIN_COS_BLOCK];
    let mut cos = [0.0; SIN_COS_BLOCK];
    for (b, block) in model.joints().chunks(SIN_COS_BLOCK).enumerate() {
        for (v, joint) in values.iter_mut().zip(block) {
            *v = joint.value(q);
        }
        crate::numeric::sincos::sin_cos_block(&values, &mut sin, &mut cos);
        let start = b * SIN_COS_BLOCK;
        for (k, (joint, ((&qi, &s), &c))) in block
            .iter()
            .zip(values.iter().zip(&sin).zip(&cos))
            .enumerate()
        {
            f(
                start + k,
                joint,
                qi,
                joint.parent_from_child_sin_cos(qi, s, c),
            );
        }
    }
}

/// Computes `data.world_from_frame` and `data.world_from_ee` from the joint poses of the last
/// [`forward_kinematics`] call. Allocates nothing.
pub fn update_frames(model: &Model, data: &mut Data) {
    for (k, frame) in model.frames().iter().enumerate() {
        data.world_from_frame[k] = match frame.parent {
            Some(j) => data.world_from_joint[j] * frame.joint_from_frame,
            None => frame.joint_from_frame,
        };
    }
    data.world_from_ee = data.world_from_frame[model.ee_frame()] * model.tool();
}

/// Forward kinematics of all joints and frames; returns the end-effector pose
/// (`world_from_ee`).
///
/// ```
/// use arkad::model::robots;
/// let model = robots::builtin("puma560").unwrap();
/// let mut data = model.data();
/// let pose = arkad::kinematics::ee_pose(&model, &mut data, &[0.0; 6]).unwrap();
/// // Standard DH at q = 0: x = a2 + a3, y = −d3, z = d1 + d4, the tool aligned with the world.
/// let (a2, a3, d1, d3, d4) = (0.4318, 0.0203, 0.67183, 0.15005, 0.4318);
/// let expected = nalgebra::Vector3::new(a2 + a3, -d3, d1 + d4);
/// assert!((pose.translation.vector - expected).norm() < 1e-12);
/// assert!((pose.rotation.matrix() - nalgebra::Matrix3::identity()).norm() < 1e-12);
/// ```
pub fn ee_pose(model: &Model, data: &mut Data, q: &[f64]) -> Result<Transform> {
    forward_kinematics(model, data, q)?;
    update_frames(model, data);
    let pose = data.world_from_ee;
    if !pose.translation.vector.iter().all(|v| v.is_finite()) {
        // Prismatic values near the top of the double range overflow when added up.
        let largest = q.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        return Err(crate::Error::invalid(
            "q",
            format!(
                "the pose overflows the double range (|q| up to {largest:e}): give smaller values"
            ),
        ));
    }
    Ok(pose)
}
