//! Analyses that combine the other layers on one robot: a demonstration motion (a double-S
//! point-to-point move and a Cartesian line), the conditioning and the inverse-dynamics
//! torques along a joint trajectory, and a closed-loop tracking check under computed-torque
//! control. `arkad report` shows them; each is an ordinary library call.
//!
//! | file | what |
//! |---|---|
//! | `demonstration.rs` | the home configuration, the demonstration moves and their limits |
//! | `profile.rs` | σ_min, manipulability and RNEA torques along sampled joint states |
//! | `tracking.rs` | computed-torque simulation along a reference, and its tracking error |
//! | `conditioning.rs` | parallel robots: conditioning over a sampled workspace, seeded IK/DK round trips |
//! | `line_profile.rs` | parallel robots: a straight platform motion, its actuator positions, rates and conditioning |

pub(crate) mod conditioning;
pub(crate) mod demonstration;
pub(crate) mod line_profile;
pub(crate) mod profile;
pub(crate) mod tracking;

pub use conditioning::{
    delta_conditioning, delta_round_trip, stewart_conditioning, stewart_round_trip, RoundTrip,
};
pub use demonstration::{
    cartesian_line, has_dynamics, home_configuration, point_to_point, CartesianLine, PointToPoint,
    DEMO_DT,
};
pub use line_profile::{delta_line, stewart_line, LineProfile};
pub use profile::{joint_profile, JointProfile};
pub use tracking::{ctc_tracking, Tracking, TrackingSettings};
