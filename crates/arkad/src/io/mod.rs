//! Reading the files arkad takes as data rather than as a robot description: numeric CSV
//! tables ([`csv`]), shared by identification logs, calibration measurements, reference
//! trajectories for simulation and the command line's point files, so that every one accepts
//! the same syntax and reports a fault the same way (`file:line:column: message`).

pub mod csv;

pub use self::csv::{JointHeadings, Table, JOINT_PREFIXES};
