//! Kinematic calibration of serial DH arms: the geometric parameters — DH errors of every row,
//! base and tool transforms — estimated from measured tool poses (or positions only, as a laser
//! tracker gives) at known joint configurations.
//!
//! | module | what |
//! |---|---|
//! | `parameterisation.rs` | the parameters and the forward kinematics they define |
//! | `identification_jacobian.rs` | ∂(measured pose)/∂(parameters), analytic; the residual |
//! | `solver.rs` | Levenberg-Marquardt, standard deviations, residuals before and after |
//! | `identifiability.rs` | the identifiable set, why the others are not, observability indices |
//! | `pose_selection.rs` | greedy choice of configurations that maximises the observability |
//! | `measurements.rs` | measurements, their CSV form, synthetic data from a perturbed robot |
//!
//! **Why Hayati's parameter.** When two consecutive joint axes are parallel, the DH common
//! normal is anywhere along them: a tilt of a few hundredths of a degree moves the DH frame
//! far along the axis, so `d` jumps and the identification Jacobian is near-singular —
//! the DH model is not *proportional* in the sense of Hayati & Mirmirani (1985), "Improving the
//! absolute positioning accuracy of robot manipulators", J. Robotic Systems 2(4), 397–413. Their
//! remedy adds a rotation `β` about the y axis and drops `d` for such a row, so a small tilt is
//! a small `β`; see also Mooring, Roth & Driels (1991), *Fundamentals of Manipulator
//! Calibration*, §3.3, and Siciliano et al. (2009), §2.11 (calibration). arkad uses it because
//! it keeps the result a DH table — each calibrated row is the nominal row plus errors, plus
//! one optional `beta` field in the TOML description ([`crate::model::toml`]) — where the
//! six-parameter per-link form would replace the table with general transforms. Rows are
//! "parallel" when `|sin α| <` [`parameterisation::PARALLEL_SIN`]; the others keep `d`, and no
//! row has both (the fifth parameter would duplicate the next row's).
//!
//! Scope: models with a DH table (the built-ins `puma560`, `kr5`, `stanford`, `panda-mdh`,
//! `planar2r`, `planar3r`, `scara`, `gantry` and DH-form TOML files). URDF models (`panda`,
//! `ur5`, `iiwa`) and tree-form TOML files are rejected with an error that says so.

pub(crate) mod identifiability;
pub(crate) mod identification_jacobian;
pub(crate) mod measurements;
pub(crate) mod parameterisation;
pub(crate) mod pose_selection;
pub(crate) mod solver;

pub use identifiability::{identifiability, Identifiability, Unidentifiable};
pub use identifiability::{observability, IDENTIFIABILITY_TOLERANCE};
pub use identification_jacobian::{identification_jacobian, scaled_jacobian, Scaling};
pub use identification_jacobian::{residual, rows_per_pose};
pub use measurements::{
    csv_header, csv_header_with, measurements_from_csv, measurements_from_table,
    measurements_to_csv, measurements_to_csv_with, random_configurations, random_errors,
    read_measurements_file, simulate_measurements,
};
pub use measurements::{Measurement, MeasurementKind};
pub use parameterisation::PARALLEL_SIN;
pub use parameterisation::{CalibrationModel, LinkField, Parameter, ParameterKind};
pub use pose_selection::{select_poses, PoseSelection};
pub use solver::{
    calibrate, residual_rms, Calibration, CalibrationSettings, CalibrationStatus, ResidualRms,
};
