//! `arkad parallel`: parallel robots — `stewart ik|fk|jacobian|workspace` and
//! `delta ik|fk|jacobian|workspace` (see `stewart.rs` and `delta.rs`).
//!
//! Every subcommand takes `--model M`: a built-in (`stewart-6-6`, `stewart-6-3`, `delta`; see
//! `arkad robots`) or a TOML description (`crates/arkad/src/parallel/stewart/mod.rs` and
//! `delta/mod.rs` document the fields). Poses are `x,y,z,roll,pitch,yaw` with
//! `R = Rz(yaw)·Ry(pitch)·Rx(roll)`; `--deg` reads and prints angles in degrees. A pose that
//! needs a leg outside its limits, a position out of reach, or leg lengths with no assembly
//! exit with status 3 and one line on standard error.

pub mod delta;
pub mod stewart;

use crate::args::parse_list;
use crate::{CliError, CliResult};

/// Options of `arkad parallel`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    robot: Robot,
}

#[derive(clap::Subcommand)]
enum Robot {
    /// Stewart-Gough platform (hexapod): ik, fk (Newton or --all), jacobian, workspace.
    Stewart(stewart::Args),
    /// Delta robot (Clavel): ik, fk, jacobian, workspace.
    Delta(delta::Args),
}

/// Runs the chosen subcommand.
pub fn run(args: Args) -> CliResult {
    match args.robot {
        Robot::Stewart(a) => stewart::run(a),
        Robot::Delta(a) => delta::run(a),
    }
}

/// Parses exactly `N` comma-separated numbers, naming them in the error.
pub fn parse_array<const N: usize>(
    flag: &str,
    text: &str,
    names: &str,
) -> Result<[f64; N], CliError> {
    let v = parse_list(flag, text)?;
    let n = v.len();
    v.try_into()
        .map_err(|_| CliError::Input(format!("{flag}: expected {N} values ({names}), got {n}")))
}

/// Parses `x,y,z,roll,pitch,yaw`, the angles in degrees with `deg`.
pub fn parse_pose(flag: &str, text: &str, deg: bool) -> Result<[f64; 6], CliError> {
    let mut p = parse_array::<6>(flag, text, "x,y,z,roll,pitch,yaw")?;
    if deg {
        for a in &mut p[3..] {
            *a = a.to_radians();
        }
    }
    Ok(p)
}

/// Writes an SVG file.
pub fn write_svg(path: &str, svg: &str) -> CliResult {
    std::fs::write(path, svg).map_err(|e| CliError::Output(format!("--svg {path}: {e}")))
}

/// Degrees or radians, for display.
pub fn angle_out(v: f64, deg: bool) -> f64 {
    if deg {
        v.to_degrees()
    } else {
        v
    }
}
