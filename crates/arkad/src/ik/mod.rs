//! Inverse kinematics: every analytic solution where the structure allows it, numeric solvers
//! that respect the joint limits everywhere else, and closed-loop IK along a trajectory.
//!
//! | file | what |
//! |---|---|
//! | [`algebraic`] | every real solution of a general 6R arm (up to 16) from the Raghavan-Roth equations and a 24 × 24 eigenvalue problem (Manocha & Canny) |
//! | [`analytic`] | closed forms returning every solution: OPW arms, the Puma 560, UR-type arms, Pieper's decoupling, SCARA, planar 2R/3R, Cartesian gantries; the structure is detected from the geometry ([`analytic::dispatch`]) |
//! | `pose_error.rs` | the task ([`Task`]: pose, position, 5-DOF axis alignment, world rows) and the orientation error ([`OrientationError`]: rotation vector, quaternion, Euler angles) |
//! | `numeric.rs` | Newton-Raphson, Jacobian transpose, damped least squares / Levenberg-Marquardt; steps that never leave the joint limits |
//! | `restarts.rs` | [`IkSolver`]: analytic dispatch, or numeric attempts from the seed, the nearest seed-table entries and deterministic random restarts within a budget of attempts and iterations |
//! | `seed_table.rs` | the restarts' table of configurations and their poses, searched for the entries nearest the target |
//! | `nullspace.rs` | secondary goals of redundant arms in the null space of the task |
//! | [`clik`] | closed-loop IK along a sampled end-effector trajectory |
//!
//! # Outcomes and errors
//!
//! Bad input (a seed of the wrong length, a NaN in the target, invalid settings) is an
//! [`Error`]. A solver that ran but did not succeed reports an [`IkStatus`] inside
//! `Ok`: success ([`IkStatus::Converged`]) is only reported after the residual of the returned
//! configuration was checked against the tolerances, and a configuration is only returned when
//! it lies inside the joint limits (with [`LimitHandling::Enforce`], the default).
//!
//! ```
//! use arkad::ik::{IkSettings, IkSolver, IkStatus};
//! use arkad::kinematics::ee_pose;
//! use arkad::model::robots::builtin;
//!
//! let model = builtin("puma560").unwrap();
//! let mut data = model.data();
//! let target = ee_pose(&model, &mut data, &[0.3, 0.5, -0.4, 0.2, 0.6, -0.1]).unwrap();
//! let mut solver = IkSolver::new(&model, IkSettings::default()).unwrap();
//! let report = solver.solve(&target, None).unwrap();
//! assert_eq!(report.status, IkStatus::Converged);
//! assert!(report.residual_pos < 1e-9 && report.residual_rot < 1e-9);
//! let q = solver.q();
//! assert_eq!(q.len(), 6);
//! ```

pub mod algebraic;
pub mod analytic;
pub(crate) mod clik;
pub(crate) mod nullspace;
pub(crate) mod numeric;
pub(crate) mod pose_error;
pub(crate) mod restarts;
pub(crate) mod seed_table;

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};

pub use analytic::{AnalyticKind, AnalyticSolution, AnalyticSolutions, AnalyticSolver};
pub use clik::{clik, ClikReport, ClikSettings, ClikVariant};
pub use nullspace::{SecondaryData, SecondaryGoal, SecondaryObjective};
pub use numeric::{
    Attempt, NumericSolver, MAX_RELATIVE_DAMPING, MIN_RELATIVE_DAMPING, NEWTON_RANK_TOLERANCE,
    STALL_DECREASE,
};
pub use numeric::{Damping, LimitHandling, NumericMethod, NumericSettings, TransposeStep};
pub use pose_error::{
    euler_rate_matrix, rotation_angle, so3_right_jacobian_inverse, task_error, EULER_DAMPING,
    EULER_SINGULAR_DET,
};
pub use pose_error::{OrientationError, Task};
pub use restarts::{
    Budget, IkReport, IkSettings, IkSolution, IkSolver, DEFAULT_MAX_ATTEMPTS,
    DEFAULT_MAX_ITERATIONS, DEFAULT_SEED_TABLE, DEFAULT_TABLE_RESTARTS,
};

/// Default position tolerance of a converged solution (m): the residual `‖p_d − p‖`.
pub const DEFAULT_POSITION_TOLERANCE: f64 = 1e-9;
/// Default orientation tolerance of a converged solution (rad): the angle of `R_d·Rᵀ`.
pub const DEFAULT_ROTATION_TOLERANCE: f64 = 1e-9;

/// The outcome of an IK solve. A status is a result, not an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum IkStatus {
    /// The returned configuration reaches the target within the tolerances and lies inside
    /// the joint limits (checked before returning).
    Converged,
    /// The budget ran out before a configuration within the tolerances was found; the best one
    /// found is returned.
    MaxIterations,
    /// The target is outside the reachable workspace as far as can be told: an analytic solver
    /// found no solution (or none inside the limits), or the target is farther from the first
    /// joint than the chain can reach.
    Unreachable,
    /// The algebraic solver's elimination degenerates on this geometry or pose (a spherical
    /// wrist, three parallel axes: see [`algebraic`]); no solution is claimed.
    Degenerate,
    /// With a collision checker ([`IkSolver::set_collision_checker`]): every solution found
    /// reaches the target but collides; the one returned is such a solution.
    InCollision,
}

impl IkStatus {
    /// `"converged"`, `"max_iterations"`, `"unreachable"`, `"degenerate"` or `"in_collision"`
    /// (the batch interface's spelling).
    pub fn name(self) -> &'static str {
        match self {
            IkStatus::Converged => "converged",
            IkStatus::MaxIterations => "max_iterations",
            IkStatus::Unreachable => "unreachable",
            IkStatus::Degenerate => "degenerate",
            IkStatus::InCollision => "in_collision",
        }
    }

    /// Whether the solve succeeded.
    pub fn is_converged(self) -> bool {
        self == IkStatus::Converged
    }
}

impl fmt::Display for IkStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Which IK method [`IkSolver`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Method {
    /// The analytic solver when the model's geometry matches one, damped least squares
    /// otherwise (the default).
    #[default]
    Auto,
    /// The analytic solver; an error when no analytic structure matches the model.
    Analytic,
    /// Newton-Raphson with the pseudo-inverse Jacobian.
    Newton,
    /// The Jacobian-transpose (gradient) method.
    Transpose,
    /// Damped least squares / Levenberg-Marquardt with adaptive damping.
    Dls,
    /// Every real solution of a general 6R arm from the eigenvalue problem of [`algebraic`];
    /// an error for models that are not a chain of six revolute joints.
    Algebraic,
}

impl Method {
    /// The name the CLI takes: `auto`, `analytic`, `newton`, `transpose`, `dls`, `algebraic`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::Analytic => "analytic",
            Method::Newton => "newton",
            Method::Transpose => "transpose",
            Method::Dls => "dls",
            Method::Algebraic => "algebraic",
        }
    }

    /// The numeric method this stands for, if it is one.
    pub fn numeric(self) -> Option<NumericMethod> {
        match self {
            Method::Newton => Some(NumericMethod::Newton),
            Method::Transpose => Some(NumericMethod::Transpose),
            Method::Dls => Some(NumericMethod::Dls),
            Method::Auto | Method::Analytic | Method::Algebraic => None,
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = Error;

    /// Parses `auto`, `analytic`, `newton`, `transpose`, `dls` (also `lm`), `algebraic`,
    /// case-insensitively.
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "auto" => Ok(Method::Auto),
            "analytic" => Ok(Method::Analytic),
            "newton" => Ok(Method::Newton),
            "transpose" => Ok(Method::Transpose),
            "dls" | "lm" => Ok(Method::Dls),
            "algebraic" => Ok(Method::Algebraic),
            other => Err(Error::invalid(
                "IK method",
                format!(
                    "unknown method '{other}' (expected auto, analytic, newton, transpose, dls or algebraic)"
                ),
            )),
        }
    }
}

/// Wraps an angle to `(−π, π]`.
pub(crate) fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}
