//! One module per command, grouped by the library's data flow: kinematics, inverse kinematics,
//! dynamics, identification, calibration, trajectories, parallel robots, mechanisms,
//! workspaces, then the batch interface, the benchmark and the viewer.

pub mod bench;
pub mod calibrate;
pub mod collision;
pub mod dynamics;
pub mod eval;
pub mod identification;
pub mod ik;
pub mod info;
pub mod kinematics;
pub mod mobility;
pub mod otg;
pub mod parallel;
pub mod path;
pub mod robots;
pub mod traj;
pub mod view;
pub mod workspace;
