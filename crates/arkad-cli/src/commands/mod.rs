//! One module per command.

pub mod bench;
pub mod dynamics;
pub mod eval;
pub mod fd;
pub mod fk;
pub mod info;
pub mod jacobian;
pub mod manipulability;
pub mod otg;
pub mod parallel;
pub mod parallel_bench;
pub mod parallel_delta;
pub mod parallel_stewart;
pub mod parallel_svg;
pub mod path;
pub mod path_svg;
pub mod robots;
pub mod simulate;
pub mod singularity;
pub mod statics;
pub mod traj;
pub mod traj_bench;
pub mod traj_spline;
pub mod traj_svg;
