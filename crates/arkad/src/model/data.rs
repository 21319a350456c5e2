//! The per-thread workspace of a [`Model`](super::Model).
//!
//! Every buffer is sized by [`Data::new`]; algorithms only write into them. Which algorithm
//! fills which block:
//!
//! | block | filled by |
//! |---|---|
//! | `joint_values`, `parent_from_joint`, `world_from_joint` | [`forward_kinematics`](crate::kinematics::forward_kinematics) |
//! | `world_from_frame`, `world_from_ee` | [`update_frames`](crate::kinematics::update_frames) |
//! | `jacobian` | the Jacobian algorithms, see [`JacobianData`](crate::kinematics::JacobianData) |
//! | `dynamics` | the dynamics algorithms, see [`DynamicsData`](crate::dynamics::DynamicsData) |

use crate::spatial::Transform;

use super::Model;

/// Scratch for one thread: results of the last call of each algorithm.
#[derive(Debug, Clone)]
pub struct Data {
    /// Each joint's value (mimic couplings applied).
    pub joint_values: Vec<f64>,
    /// `parent_from_child(q)` of each joint (Pinocchio's `liMi`).
    pub parent_from_joint: Vec<Transform>,
    /// World pose of each joint's body frame (Pinocchio's `oMi`).
    pub world_from_joint: Vec<Transform>,
    /// World pose of each named frame (Pinocchio's `oMf`).
    pub world_from_frame: Vec<Transform>,
    /// World pose of the end effector: the end-effector frame times the tool.
    pub world_from_ee: Transform,
    /// Jacobians, body velocities and the task-space SVD workspace.
    pub jacobian: crate::kinematics::JacobianData,
    /// Inverse and forward dynamics, their derivatives and results.
    pub dynamics: crate::dynamics::DynamicsData,
}

impl Data {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.njoints();
        Self {
            joint_values: vec![0.0; n],
            parent_from_joint: vec![Transform::identity(); n],
            world_from_joint: vec![Transform::identity(); n],
            world_from_frame: vec![Transform::identity(); model.frames().len()],
            world_from_ee: Transform::identity(),
            jacobian: crate::kinematics::JacobianData::new(model),
            dynamics: crate::dynamics::DynamicsData::new(model),
        }
    }

    /// World pose of each joint's reported frame (see [`Model::link_frames`]), valid after
    /// [`update_frames`](crate::kinematics::update_frames).
    pub fn joint_poses<'a>(&'a self, model: &'a Model) -> impl Iterator<Item = &'a Transform> + 'a {
        model
            .link_frames()
            .iter()
            .map(|&f| &self.world_from_frame[f])
    }
}
