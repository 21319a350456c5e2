//! Spatial mathematics: rotations, orientation representations and rigid transforms.
//!
//! Conventions (stated once, used throughout arkad):
//! - SI units, angles in radians.
//! - A rigid transform is a [`Transform`] (`nalgebra::IsometryMatrix3<f64>`): a rotation matrix
//!   and a translation. Names carry frames: `world_from_link` maps coordinates in the link
//!   frame to coordinates in the world frame, so `world_from_tool = world_from_link * link_from_tool`.
//! - Quaternions are written `{η, ε}` = `(w, x, y, z)`; constructors name the order.
//! - Roll-pitch-yaw is `R = Rz(yaw)·Ry(pitch)·Rx(roll)` and is always listed roll, pitch, yaw.

pub mod rotation;
pub mod transform;

pub use rotation::{rot_x, rot_y, rot_z, skew, vee};
pub use transform::{Transform, TransformExt};
