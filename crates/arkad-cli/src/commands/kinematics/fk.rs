//! `arkad fk`: the end-effector pose at a configuration.

use arkad::kinematics::ee_pose;
use serde_json::json;

use crate::args::{Configuration, OutputFormat, RobotArgs};
use crate::output::{print_json, PoseSummary};
use crate::CliResult;

/// Options of `arkad fk`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    config: Configuration,
    /// Read and print angles in degrees (prismatic joints stay in metres).
    #[arg(long)]
    deg: bool,
    #[command(flatten)]
    output: OutputFormat,
}

/// Prints the end-effector pose.
pub fn run(args: Args) -> CliResult {
    let model = args.robot.load(args.deg)?.model;
    let q = args.config.resolve(&model, args.deg)?;
    let warnings = model.limit_violations(&q);
    let mut data = model.data();
    let pose = ee_pose(&model, &mut data, &q)?;
    let summary = PoseSummary::new(&pose, args.deg);
    if args.output.json {
        let mut v = summary.to_json();
        v["warnings"] = json!(warnings);
        return print_json(&v);
    }
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let ee = &model.frames()[model.ee_frame()].name;
    outln!(
        "{} end effector ({ee}{}):",
        model.name(),
        if model.tool() == &arkad::spatial::Transform::identity() {
            ""
        } else {
            " · tool"
        }
    )?;
    out!("{}", summary.to_text(args.deg))?;
    Ok(())
}
