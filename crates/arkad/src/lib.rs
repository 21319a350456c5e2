//! # arkad — robot manipulator kinematics and dynamics
#![warn(missing_docs)]

pub mod error;
pub mod spatial;

pub use error::{Error, Result};
