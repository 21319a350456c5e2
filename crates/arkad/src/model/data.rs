//! The per-thread workspace of a [`Model`](super::Model): the hub where the scratch blocks
//! of every algorithm meet, as Pinocchio's `multibody/data.hpp` is.
//!
//! # The exception to the layering rule
//!
//! Each layer uses only the layers above it (ARCHITECTURE.md), with one exception: this
//! file, in the model layer, imports the types of two blocks owned by layers below it —
//! [`JacobianData`] from `kinematics/jacobian.rs` and [`DynamicsData`] from `dynamics/mod.rs`
//! — and nothing else from below. It only composes them: each block is declared, sized
//! (`::new(model)`) and filled in its own layer, which keeps the algorithms' scratch next to
//! the algorithms, while one `&mut Data` still carries all of it, so an algorithm that builds
//! on another (ABA on forward kinematics, the task SVD on the Jacobian) takes a single
//! workspace and allocates nothing. The poses of direct kinematics are fields of `Data`
//! itself, as nearly every algorithm reads them. No other file of the model layer, and no
//! block type, may import from a lower layer.
//!
//! # Sizing
//!
//! [`Data::new`] sizes every buffer whose size is linear in the number of joints: the poses,
//! the Jacobians, the body, world and articulated-body blocks. The quadratic and cubic blocks
//! of the dynamics (the nq × nq matrices, ∂M/∂q, the columns of M⁻¹) are sized by the first
//! algorithm that needs them, so that forward kinematics of a 1000-joint chain takes a few
//! megabytes, not the 8 GB of ∂M/∂q. The rule for hot paths: **the first call of an
//! algorithm on a `Data` may allocate the blocks it fills; every later call allocates
//! nothing**. Callers that may not allocate even once call [`Data::reserve_all`] after
//! [`Data::new`] (`tests/no_allocation.rs` checks both: first calls after `reserve_all`, and
//! repeated calls on a fresh `Data`).
//!
//! Which algorithm fills which block:
//!
//! | block | owned by | filled by |
//! |---|---|---|
//! | `joint_values`, `parent_from_joint`, `world_from_joint` | `Data` | [`forward_kinematics`](crate::kinematics::forward_kinematics) |
//! | `world_from_frame`, `world_from_ee` | `Data` | [`update_frames`](crate::kinematics::update_frames) |
//! | `jacobian` | kinematics | the Jacobian algorithms, see [`JacobianData`] |
//! | `dynamics` | dynamics | the dynamics algorithms, see [`DynamicsData`] |

use crate::dynamics::DynamicsData;
use crate::kinematics::JacobianData;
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
    pub jacobian: JacobianData,
    /// Inverse and forward dynamics, their derivatives and results.
    pub dynamics: DynamicsData,
}

impl Data {
    /// Buffers sized for `model`: the linear ones now, the quadratic ones on first use.
    pub fn new(model: &Model) -> Self {
        let n = model.njoints();
        Self {
            joint_values: vec![0.0; n],
            parent_from_joint: vec![Transform::identity(); n],
            world_from_joint: vec![Transform::identity(); n],
            world_from_frame: vec![Transform::identity(); model.frames().len()],
            world_from_ee: Transform::identity(),
            jacobian: JacobianData::new(model),
            dynamics: DynamicsData::new(model),
        }
    }

    /// Sizes every block that is otherwise sized on first use (see the module's sizing rule),
    /// so that not even the first call of an algorithm allocates. Costs O(nq³) memory (∂M/∂q):
    /// about 8 MB for 50 joints, 8 GB for 1000.
    pub fn reserve_all(&mut self) {
        self.dynamics.reserve_all();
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
