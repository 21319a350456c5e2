//! Direct kinematics of the Stewart-Gough platform by Newton-Raphson: the real-time method.
//!
//! Unknown: the pose `(R, t)`. Equations: `fᵢ(R, t) = ‖t + R·pᵢ − bᵢ‖ − Lᵢ = 0`, i = 1…6. The
//! derivative of `fᵢ` along a twist `δx = (δv, δω)` (base axes) is row `i` of the Jacobian
//! `J` of [`crate::parallel::stewart::jacobian`], so each iteration solves the 6×6 system
//!
//! ```text
//! J(xₖ)·δx = −f(xₖ)        then   t ← t + δv,   R ← exp([δω]×)·R
//! ```
//!
//! (Merlet, *Parallel Robots*, 2nd ed., 2006, §4.3.1; the update on SO(3) keeps `R` a rotation,
//! Absil, Mahony & Sepulchre, *Optimization Algorithms on Matrix Manifolds*, 2008, §6.1).
//! Convergence is quadratic from a nearby pose — the previous control cycle's pose in a
//! real-time loop — but the method finds only the assembly in whose basin the guess lies, and
//! fails near singularities where `J` is not invertible. Measured (`cargo bench`, `arkad bench
//! stewart-6-6`): 3–4 iterations and about 1 µs from a guess a few millimetres and a degree
//! away; see `parallel/mod.rs` for the comparison with the all-solutions methods.

use nalgebra::{Matrix6, Vector3, Vector6};

use super::{check_leg_lengths, confirmed_by_ik};
use crate::error::{Error, Result};
use crate::parallel::stewart::ik::leg_vectors;
use crate::parallel::stewart::jacobian::fill_row;
use crate::parallel::stewart::{LimitViolation, StewartPlatform};
use crate::spatial::{exp_so3, Transform, TransformExt};

/// Default convergence tolerance on `max |‖lᵢ‖ − Lᵢ|`, relative to `max(1 m, platform scale)`:
/// a few hundred times the rounding error of a leg length.
pub const NEWTON_TOLERANCE: f64 = 1e-12;

/// Settings of [`stewart_fk_newton`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonFkSettings {
    /// Most Newton updates (default 30).
    pub max_iterations: usize,
    /// Convergence tolerance on the leg-length residual, relative to `max(1 m, scale)`
    /// (default [`NEWTON_TOLERANCE`]).
    pub tolerance: f64,
    /// Largest update per iteration: rad for the rotation, fraction of the platform scale for
    /// the translation (default 0.5). Limits overshoot from a far guess.
    pub max_step: f64,
}

impl Default for NewtonFkSettings {
    fn default() -> Self {
        Self {
            max_iterations: 30,
            tolerance: NEWTON_TOLERANCE,
            max_step: 0.5,
        }
    }
}

impl NewtonFkSettings {
    /// Checks that every field is in range.
    pub fn validate(&self) -> Result<()> {
        if self.max_iterations == 0 {
            return Err(Error::invalid("max_iterations", "must be at least 1"));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(Error::invalid("tolerance", "must be positive"));
        }
        if !(self.max_step.is_finite() && self.max_step > 0.0) {
            return Err(Error::invalid("max_step", "must be positive"));
        }
        Ok(())
    }
}

/// How Newton's method ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NewtonFkStatus {
    /// The residual is below the tolerance and the inverse kinematics of the pose gives the
    /// leg lengths to [`super::FK_CHECK_TOLERANCE`].
    Converged,
    /// `max_iterations` updates did not reach the tolerance (a far guess, or no assembly).
    NotConverged,
    /// The Jacobian could not be inverted at an iterate.
    Singular,
}

/// The outcome of [`stewart_fk_newton`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct NewtonFk {
    /// The last iterate: the platform pose when converged.
    pub pose: Transform,
    /// Newton updates performed.
    pub iterations: usize,
    /// `max |‖lᵢ‖ − Lᵢ|` at `pose`, m.
    pub residual: f64,
    /// How it ended.
    pub status: NewtonFkStatus,
    /// The first leg or joint limit violated at `pose`, if any.
    pub violation: Option<LimitViolation>,
}

impl NewtonFk {
    /// Whether the method converged.
    pub fn converged(&self) -> bool {
        self.status == NewtonFkStatus::Converged
    }
}

/// Direct kinematics by Newton-Raphson from `guess` (module docs). Allocation-free.
///
/// Errors: leg lengths that are not finite and positive, a non-finite guess, or invalid
/// settings. Not converging is a status.
///
/// ```
/// use arkad::parallel::{pose_from_xyz_rpy, robots, stewart_fk_newton, stewart_ik, NewtonFkSettings};
///
/// let hexapod = robots::stewart("stewart-6-6").unwrap();
/// let pose = pose_from_xyz_rpy([0.02, -0.01, 0.39, 0.05, -0.03, 0.1]);
/// let lengths = stewart_ik(&hexapod, &pose).unwrap().lengths;
/// let guess = pose_from_xyz_rpy([0.0, 0.0, 0.38, 0.0, 0.0, 0.0]);
/// let fk = stewart_fk_newton(&hexapod, &lengths, &guess, &NewtonFkSettings::default()).unwrap();
/// assert!(fk.converged() && fk.iterations <= 6);
/// assert!((fk.pose.to_homogeneous() - pose.to_homogeneous()).amax() < 1e-12);
/// ```
pub fn stewart_fk_newton(
    platform: &StewartPlatform,
    lengths: &[f64; 6],
    guess: &Transform,
    settings: &NewtonFkSettings,
) -> Result<NewtonFk> {
    settings.validate()?;
    check_leg_lengths(lengths)?;
    if guess.to_matrix4().iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid("guess", "must be finite"));
    }
    let scale = platform.scale();
    let tol = settings.tolerance * scale.max(1.0);
    let max_translation = settings.max_step * scale;
    let mut pose = *guess;
    let mut status = NewtonFkStatus::NotConverged;
    let mut iterations = 0;
    let mut residual;
    let mut j = Matrix6::zeros();
    let mut f = Vector6::zeros();
    loop {
        let legs = leg_vectors(platform, &pose);
        residual = 0.0_f64;
        for (i, l) in legs.iter().enumerate() {
            let len = l.norm();
            f[i] = len - lengths[i];
            residual = residual.max(f[i].abs());
            let n = if len > 0.0 { l / len } else { Vector3::zeros() };
            fill_row(
                &mut j,
                i,
                &n,
                &(pose.rotation * platform.platform_points()[i]),
            );
        }
        if residual <= tol {
            // The answer is returned as converged only when the IK of the pose confirms it.
            if confirmed_by_ik(platform, &pose, lengths) {
                status = NewtonFkStatus::Converged;
            }
            break;
        }
        if iterations == settings.max_iterations {
            break;
        }
        let Some(dx) = j.lu().solve(&(-f)) else {
            status = NewtonFkStatus::Singular;
            break;
        };
        if dx.iter().any(|v| !v.is_finite()) {
            status = NewtonFkStatus::Singular;
            break;
        }
        let mut dv = Vector3::new(dx[0], dx[1], dx[2]);
        let mut dw = Vector3::new(dx[3], dx[4], dx[5]);
        if dv.norm() > max_translation {
            dv *= max_translation / dv.norm();
        }
        if dw.norm() > settings.max_step {
            dw *= settings.max_step / dw.norm();
        }
        pose.translation.vector += dv;
        pose.rotation = exp_so3(&dw) * pose.rotation;
        iterations += 1;
    }
    let legs = leg_vectors(platform, &pose);
    let violation = platform
        .length_violation(&legs.map(|l| l.norm()))
        .or_else(|| platform.joint_violation(&pose, &legs));
    Ok(NewtonFk {
        pose,
        iterations,
        residual,
        status,
        violation,
    })
}
