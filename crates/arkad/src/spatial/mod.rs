//! Spatial mathematics: rotations, orientation representations and rigid transforms.
//!
//! Conventions (stated once, used throughout arkad):
//! - SI units, angles in radians.
//! - A rigid transform is a [`Transform`] (`nalgebra::IsometryMatrix3<f64>`): a rotation matrix
//!   and a translation. Names carry frames: `world_from_link` maps coordinates in the link
//!   frame to coordinates in the world frame, so `world_from_tool = world_from_link * link_from_tool`.
//! - Quaternions are written `{η, ε}` = `(w, x, y, z)`; constructors name the order.
//! - Roll-pitch-yaw is `R = Rz(yaw)·Ry(pitch)·Rx(roll)` and is always listed roll, pitch, yaw.

pub(crate) mod axis_angle;
pub(crate) mod euler;
pub(crate) mod quaternion;
pub(crate) mod rotation;
pub(crate) mod transform;

pub use axis_angle::{axis_angle_to_rotation, exp_so3, log_so3, rotation_to_axis_angle, AxisAngle};
pub use euler::{
    euler_to_rotation, rotation_to_euler, rotation_to_rpy, rpy_to_rotation, EulerKind,
    EulerSequence, EulerSolution, GIMBAL_LOCK_TOLERANCE,
};
pub use quaternion::{
    quat_canonical, quat_from_rotation, quat_from_wxyz, quat_from_xyzw, quat_to_rotation,
    quat_to_wxyz, quat_to_xyzw, rotation_slerp, slerp,
};
pub use rotation::{rot_x, rot_y, rot_z, skew, vee};
pub use transform::orthonormalize;
pub use transform::{Transform, TransformExt};
pub(crate) mod inertia;
pub use inertia::Inertia;
pub(crate) mod force;
pub(crate) mod motion;
pub(crate) mod spatial_inertia;
pub use force::Force;
pub use motion::Motion;
pub use spatial_inertia::{ArticulatedInertia, SpatialInertia};
pub use transform::ORTHONORMALITY_TOLERANCE;
