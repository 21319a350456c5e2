//! # arkad — robot manipulator kinematics and dynamics
//!
//! The modules follow the data flow: [`spatial`] maths → [`model`] (what the robot is) →
//! [`kinematics`] (where its frames are, how fast they move, singularities, redundancy) →
//! [`ik`] (joint values for a pose) and [`dynamics`] (torques and motion) →
//! [`identification`] (dynamic parameters from data), [`calibration`] (geometric parameters
//! from measured poses), [`trajectory`] (timing laws and paths), [`parallel`] (Stewart
//! platform, delta robot), [`mechanism`] (mobility of any linkage) and [`workspace`]
//! (reachable and dexterous); [`analysis`] combines them on one robot (the demonstration
//! motion of `arkad report`).
#![warn(missing_docs)]

pub mod analysis;
pub mod batch;
pub mod calibration;
pub mod collision;
pub mod dynamics;
pub(crate) mod error;
pub mod identification;
pub mod ik;
pub mod io;
pub mod kinematics;
pub mod mechanism;
pub mod model;
mod numeric;
pub mod parallel;
pub mod spatial;
pub mod trajectory;
pub mod workspace;

pub use error::{Error, Result};
pub use model::{Data, Model};
/// The nalgebra version arkad's API is written in (poses, vectors, matrices), so users need
/// no separate, possibly mismatched, dependency on it.
pub use nalgebra;

/// The crate README's Rust example, compiled and run as a doctest. It is the crate's own
/// README (inside the package, so the published crate's doctests still build);
/// `tests/it/readme.rs` checks that the workspace README shows the same example.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
