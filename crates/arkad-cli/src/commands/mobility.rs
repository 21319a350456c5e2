//! `arkad mobility MODEL`: degrees of freedom by the Grübler-Kutzbach count and by the rank of
//! the loop constraints (`arkad::mechanism`).
//!
//! MODEL is a serial robot (built-in, .urdf, .xacro or .toml, or `-` for a description on
//! standard input, read with the package paths, SRDF and group every command takes), a
//! parallel robot (`stewart-6-6`,
//! `stewart-6-3`, `delta` or their TOML), the built-in `four-bar`, or a mechanism description
//! (`kind = "mechanism"`, documented in `crates/arkad/src/mechanism/description.rs`).

use std::path::{Path, PathBuf};

use arkad::mechanism::{
    delta_mechanism, four_bar, from_mechanism_toml_str, mobility, serial_mechanism,
    stewart_mechanism, DeltaLegs, Mechanism, StewartLegs,
};
use arkad::parallel::robots::{self as parallel_robots, ParallelRobot};
use serde_json::json;

use crate::args::{configuration, RobotArgs};
use crate::output::print_json;
use crate::{CliError, CliResult};

/// How the legs of a parallel robot are jointed.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum Legs {
    /// Stewart: universal, prismatic, spherical (the default).
    Ups,
    /// Stewart: spherical, prismatic, spherical.
    Sps,
    /// Delta: revolute parallelogram forearms (the default).
    Parallelogram,
    /// Delta: two ball-jointed rods per forearm.
    Rods,
}

/// Options of `arkad mobility`.
#[derive(clap::Args)]
pub struct Args {
    /// A serial or parallel robot, `four-bar`, or a mechanism description (.toml).
    model: String,
    /// Serial robots: end-effector frame of a URDF.
    #[arg(long)]
    ee: Option<String>,
    /// Serial robots: a xacro argument NAME=VALUE for `$(arg NAME)` (repeatable).
    #[arg(long = "xacro-arg", value_name = "NAME=VALUE")]
    xacro_arg: Vec<String>,
    /// Serial robots: where package NAME is, for package:// URIs and $(find NAME)
    /// (repeatable).
    #[arg(long = "package-path", value_name = "NAME=DIR")]
    package_path: Vec<String>,
    /// Serial robots: the SRDF (by default srdf/NAME.srdf beside the description's urdf/).
    #[arg(long)]
    srdf: Option<PathBuf>,
    /// Serial robots: a planning group of the SRDF whose tip is the end effector.
    #[arg(long, conflicts_with = "ee")]
    group: Option<String>,
    /// Serial robots: the configuration to analyse (default: the middle of the joint ranges).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "state")]
    q: Option<String>,
    /// Serial robots: a group state of the SRDF to analyse instead of --q.
    #[arg(long)]
    state: Option<String>,
    /// With --q: degrees for revolute joints.
    #[arg(long)]
    deg: bool,
    /// Parallel robots: how the legs are jointed.
    #[arg(long, value_enum)]
    legs: Option<Legs>,
    /// Machine-readable output: `{"dof": N, …}`.
    #[arg(long)]
    json: bool,
}

/// Builds the mechanism and prints both counts.
pub fn run(args: Args) -> CliResult {
    let mechanism = mechanism(&args)?;
    let m = mobility(&mechanism)?;
    if args.json {
        return print_json(&json!({
            "dof": m.dof,
            "mechanism": mechanism.name(),
            "bodies": m.bodies,
            "joints": m.joints,
            "freedoms": m.freedoms,
            "loops": m.loops,
            "motion_space": m.motion_space,
            "gruebler": {
                "count": m.gruebler_count,
                "idle": m.idle_freedoms,
                "dof": m.gruebler(),
            },
            "constraint_rank": m.constraint_rank,
            "null_space": m.null_space,
            "count_fails": m.count_fails(),
        }));
    }
    let unit = if m.dof == 1 { "degree" } else { "degrees" };
    outln!("{}: {} {unit} of freedom", mechanism.name(), m.dof)?;
    outln!(
        "  bodies {} (the fixed one included), joints {}, joint freedoms {}, independent loops {}",
        m.bodies,
        m.joints,
        m.freedoms,
        m.loops
    )?;
    outln!(
        "  Grübler-Kutzbach (λ = {}): {}·({} − {} − 1) + {} − {} idle = {}",
        m.motion_space,
        m.motion_space,
        m.bodies,
        m.joints,
        m.freedoms,
        m.idle_freedoms,
        m.gruebler()
    )?;
    outln!(
        "  loop constraints: rank {} of {} equations, {} joint motions allowed, {} of them idle → mobility {}",
        m.constraint_rank,
        6 * m.loops,
        m.null_space,
        m.null_space - m.dof,
        m.dof
    )?;
    if m.count_fails() {
        outln!(
            "  the count is wrong here: the loop equations are dependent (an overconstrained mechanism)"
        )?;
    }
    Ok(())
}

fn mechanism(args: &Args) -> Result<Mechanism, CliError> {
    if args.model == "four-bar" {
        return Ok(four_bar());
    }
    let path = Path::new(&args.model);
    let is_toml = path.extension().is_some_and(|e| e == "toml");
    if is_toml {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
        let table: Option<toml::Table> = toml::from_str(&text).ok();
        let kind = table
            .as_ref()
            .and_then(|t| t.get("kind"))
            .and_then(|k| k.as_str());
        match kind {
            Some("mechanism") => return Ok(from_mechanism_toml_str(&text, &args.model)?),
            Some("stewart") | Some("delta") => {
                return parallel(args, parallel_robots::load(&args.model)?)
            }
            _ => {}
        }
    }
    if parallel_robots::find(&args.model).is_some() {
        return parallel(args, parallel_robots::load(&args.model)?);
    }
    let robot = RobotArgs {
        robot: args.model.clone(),
        xacro_arg: args.xacro_arg.clone(),
        ee: args.ee.clone(),
        tool: None,
        payload: None,
        gravity: None,
        package_path: args.package_path.clone(),
        srdf: args.srdf.clone(),
        group: args.group.clone(),
    };
    let model = robot.load(args.deg)?.model;
    let q = match (&args.q, &args.state) {
        (None, None) => model.neutral().as_slice().to_vec(),
        (q, state) => configuration(&model, q.as_deref(), state.as_deref(), args.deg)?,
    };
    Ok(serial_mechanism(&model, &q)?)
}

fn parallel(args: &Args, robot: ParallelRobot) -> Result<Mechanism, CliError> {
    if args.q.is_some() || args.state.is_some() {
        return Err(CliError::Input(
            "--q and --state apply to serial robots; a parallel robot is analysed at its home pose"
                .into(),
        ));
    }
    Ok(match robot {
        ParallelRobot::Stewart(s) => {
            let legs = match args.legs {
                None | Some(Legs::Ups) => StewartLegs::Ups,
                Some(Legs::Sps) => StewartLegs::Sps,
                Some(other) => return Err(bad_legs(other, "ups or sps")),
            };
            stewart_mechanism(&s, s.home(), legs)?
        }
        ParallelRobot::Delta(d) => {
            let legs = match args.legs {
                None | Some(Legs::Parallelogram) => DeltaLegs::Parallelogram,
                Some(Legs::Rods) => DeltaLegs::BallJointRods,
                Some(other) => return Err(bad_legs(other, "parallelogram or rods")),
            };
            delta_mechanism(&d, d.home(), legs)?
        }
    })
}

fn bad_legs(legs: Legs, expected: &str) -> CliError {
    let legs = format!("{legs:?}").to_lowercase();
    CliError::Input(format!("--legs {legs}: this robot's legs are {expected}"))
}
