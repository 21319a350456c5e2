//! Kinematics: where every frame is, and how fast it moves.

pub mod forward;

pub use forward::{ee_pose, forward_kinematics, update_frames};
