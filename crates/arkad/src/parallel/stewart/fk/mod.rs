//! Direct kinematics of the Stewart-Gough platform: the pose from the six leg lengths.
//!
//! | file | what |
//! |---|---|
//! | [`newton`] | Newton-Raphson from a guess: one assembly, real time |
//! | [`elimination`] | all 16 assemblies of a 6-3 platform from a degree-16 polynomial |
//! | [`homotopy`] | all 40 assemblies of a general platform by a parameter homotopy |
//! | [`assembly_solver`] | all assemblies of one platform, fast: one start system per geometry, paths in the leg lengths |
//! | [`assemblies`] | the all-solutions result, and the choice between the two methods |
//!
//! The methods are compared in the [`crate::parallel`] module docs. All three take the leg
//! lengths the same way and reject them the same way (`check_leg_lengths` in this file).

pub mod assemblies;
pub mod assembly_solver;
pub mod elimination;
pub mod homotopy;
pub mod newton;

pub use crate::numeric::homotopy::TrackerSettings;
pub use assemblies::{
    stewart_fk_all, AllSolutionsMethod, AllSolutionsSettings, Assembly, StewartAssemblies,
};
pub use assembly_solver::StewartAssemblySolver;
pub use elimination::{stewart_fk_elimination, EliminationSettings};
pub use homotopy::{stewart_fk_homotopy, HomotopySettings};
pub use newton::{stewart_fk_newton, NewtonFk, NewtonFkSettings, NewtonFkStatus};

use crate::error::{check_finite, Error, Result};
use crate::parallel::stewart::{stewart_ik, StewartPlatform};
use crate::spatial::Transform;

/// Relative tolerance of the check every direct-kinematics answer passes before it is
/// returned: the inverse kinematics of the pose gives each input leg length `Lᵢ` to within
/// `FK_CHECK_TOLERANCE · Lᵢ`. A thousand times looser than the Newton tolerance, so that
/// only a wrong answer (not rounding) fails it.
pub const FK_CHECK_TOLERANCE: f64 = 1e-9;

/// Whether the inverse kinematics (closed form, allocation-free) of `pose` gives `lengths`
/// to [`FK_CHECK_TOLERANCE`]: the opposite map as the check of a direct-kinematics answer.
pub(crate) fn confirmed_by_ik(
    platform: &StewartPlatform,
    pose: &Transform,
    lengths: &[f64; 6],
) -> bool {
    stewart_ik(platform, pose).is_ok_and(|ik| {
        ik.lengths
            .iter()
            .zip(lengths)
            .all(|(got, want)| (got - want).abs() <= FK_CHECK_TOLERANCE * want)
    })
}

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
