//! # arkad — robot manipulator kinematics and dynamics
//!
//! The modules follow the data flow: [`spatial`] maths → [`model`] (what the robot is) →
//! [`kinematics`] (where its frames are).
#![warn(missing_docs)]

pub mod error;
pub mod kinematics;
pub mod model;
pub mod spatial;

pub use error::{Error, Result};
pub use model::{Data, Model};

/// The README's Rust example, compiled and run as a doctest.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
