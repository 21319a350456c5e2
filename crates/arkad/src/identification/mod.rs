//! Dynamic parameter identification: from a log of joint positions and torques to identified
//! parameters with uncertainties and a validation.
//!
//! The workflow (Swevers et al. 2007, *Dynamic model identification for industrial robots*,
//! IEEE Control Systems 27(5); Khalil & Dombre 2002, *Modeling, Identification and Control of
//! Robots*, ch. 12):
//!
//! 1. the dynamics are linear in the parameters, `τ = Y(q, q̇, q̈)·π` ([`regressor`], with π
//!    ordered and referred as `params.rs` states);
//! 2. only some combinations of π are identifiable: the base parameters (`base_params.rs`);
//! 3. an excitation trajectory makes them well determined (`excitation.rs`);
//! 4. the measured log is filtered and differentiated (`data.rs`);
//! 5. least squares estimate them, with their standard deviations ([`estimate`]), optionally
//!    under physical-consistency constraints (`consistency.rs`);
//! 6. the identified model predicts the torques of another log (validation).
//!
//! | file | computes | source |
//! |---|---|---|
//! | [`regressor`] | `Y(q, q̇, q̈)`, recursively in body frames | Atkeson, An & Hollerbach 1986; Featherstone 2008, Table 5.1 |
//! | `params.rs` | π ↔ model inertias and drives; pseudo-inertia | Wensing, Kim & Slotine 2017 |
//! | `base_params.rs` | base parameters by pivoted QR, regrouping, names | Gautier 1991 |
//! | [`estimate`] | OLS, WLS, damped LS (GCV, L-curve), consistent; σ of each estimate | Gautier 1997; Hansen 1998 |
//! | `consistency.rs` | the semidefinite least-squares problem, log-barrier interior point | Boyd & Vandenberghe 2004, §11 |
//! | `excitation.rs` | optimised finite Fourier series | Swevers, Ganseman et al. 1997 |
//! | `data.rs` | CSV logs, zero-phase filtering, central differences, decimation | Gustafsson 1996 |

pub(crate) mod base_params;
pub(crate) mod consistency;
pub(crate) mod data;
pub(crate) mod estimate;
pub(crate) mod excitation;
pub(crate) mod params;
pub(crate) mod regressor;
pub(crate) mod summary;

pub use base_params::{
    significant, BASE_RANK_TOLERANCE, COEFFICIENT_TOLERANCE, PIVOT_TIE_TOLERANCE,
};
pub use base_params::{BaseParameterSettings, BaseParameters};
pub use consistency::{
    check_links, consistent_least_squares, ConsistencySettings, ConsistentFit, LinkConsistency,
};
pub use consistency::{
    BARRIER_TOLERANCE, CONSISTENCY_TOLERANCE, DEFAULT_MIN_MASS, NEWTON_TOLERANCE,
};
pub use data::{log_from_table, prepare, read_log_file, read_log_str};
pub use data::{Butterworth2, DEFAULT_MIN_VELOCITY, UNIFORM_SAMPLING_TOLERANCE};
pub use data::{JointLog, PreprocessSettings, Samples};
pub use estimate::{
    estimate, ConsistencyReport, Estimate, EstimationSettings, LambdaChoice, Method, Observations,
};
pub use estimate::{CHANGE_TOLERANCE, DEFAULT_MAX_CONDITION, NEAR_SIGMAS, PRIOR_WEIGHT};
pub use excitation::{
    optimize_excitation, ExcitationResult, ExcitationSettings, FourierTrajectory,
};
pub use excitation::{
    DEFAULT_ACCELERATION_LIMIT_PRISMATIC, DEFAULT_ACCELERATION_LIMIT_REVOLUTE,
    DEFAULT_POSITION_RANGE, DEFAULT_VELOCITY_LIMIT_PRISMATIC, DEFAULT_VELOCITY_LIMIT_REVOLUTE,
    LIMIT_CHECK_SAMPLES,
};
pub use params::{
    drive_from_parameters, drive_parameters, link_inertia_from_parameters, link_parameters,
    origin_inertia, parameters_from_pseudo_inertia, pseudo_inertia, pseudo_inertia_min_eigenvalue,
    DRIVE_PARAMETERS, DRIVE_PARAMETER_NAMES, LINK_PARAMETERS, LINK_PARAMETER_NAMES,
};
pub use params::{model_with_parameters, parameters, ParameterSet};
pub use regressor::{regressor, Regressor};
pub use summary::{std_meaning, ConsistencySummary, ParameterSummary, Summary};
