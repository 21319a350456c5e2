//! Direct kinematics of the Stewart-Gough platform: the pose from the six leg lengths.
//!
//! | file | what |
//! |---|---|
//! | [`newton`] | Newton-Raphson from a guess: one assembly, real time |
//! | [`elimination`] | all 16 assemblies of a 6-3 platform from a degree-16 polynomial |
//! | [`homotopy`] | all 40 assemblies of a general platform by a parameter homotopy |
//! | [`assemblies`] | the all-solutions result, and the choice between the two methods |
//!
//! The methods are compared in the [`crate::parallel`] module docs. All three take the leg
//! lengths the same way and reject them the same way (`check_leg_lengths` in this file).

pub mod assemblies;
pub mod elimination;
pub mod homotopy;
pub mod newton;

pub use crate::numeric::homotopy::TrackerSettings;
pub use assemblies::{
    stewart_fk_all, AllSolutionsMethod, AllSolutionsSettings, Assembly, StewartAssemblies,
};
pub use elimination::{stewart_fk_elimination, EliminationSettings};
pub use homotopy::{stewart_fk_homotopy, HomotopySettings};
pub use newton::{stewart_fk_newton, NewtonFk, NewtonFkSettings, NewtonFkStatus};

use crate::error::{check_finite, Error, Result};

/// The input check every direct-kinematics solver starts with: six finite, positive leg
/// lengths (m). One function so that the three solvers report a bad length identically.
pub(crate) fn check_leg_lengths(lengths: &[f64; 6]) -> Result<()> {
    check_finite("leg lengths", lengths)?;
    match lengths.iter().position(|&l| l <= 0.0) {
        Some(i) => Err(Error::invalid(
            "leg lengths",
            format!("leg {} has length {} (must be positive)", i + 1, lengths[i]),
        )),
        None => Ok(()),
    }
}
