//! `arkad singularity`: whether a configuration is singular for the robot's task, the lost
//! operational-space directions, the joint motions that move nothing, and the kind of
//! singularity.

use arkad::kinematics::{
    analyze_singularity, SingularityReport, SingularitySettings, TaskSpace, RANK_TOLERANCE,
};
use arkad::Model;
use serde_json::{json, Value};

use crate::args::{AngleUnits, Configuration, OutputFormat, RobotArgs};
use crate::output::{clean, print_json};
use crate::{CliError, CliResult};

/// Options of `arkad singularity`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    config: Configuration,
    /// Task rows, e.g. x,y,rz or position (default: chosen from the robot's structure).
    #[arg(long)]
    task: Option<String>,
    /// Relative rank tolerance: singular values at or below tol·σ_max count as zero.
    #[arg(long, default_value_t = RANK_TOLERANCE)]
    tol: f64,
    #[command(flatten)]
    units: AngleUnits,
    #[command(flatten)]
    output: OutputFormat,
}

fn list(v: impl IntoIterator<Item = f64>) -> String {
    v.into_iter()
        .map(|x| format!("{:.6}", clean(x)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The JSON of `--json`: the report's own serialisation (shared with the Python bindings) and
/// the robot's name.
fn to_json(model: &Model, r: &SingularityReport) -> Result<Value, CliError> {
    let mut v = serde_json::to_value(r).map_err(|e| CliError::Output(e.to_string()))?;
    v["robot"] = json!(model.name());
    Ok(v)
}

/// Prints the verdict and the lost directions.
pub fn run(args: Args) -> CliResult {
    let model = args.robot.load(args.units.deg)?.model;
    let q = args.config.resolve(&model, args.units.deg)?;
    let settings = SingularitySettings {
        task: args
            .task
            .as_deref()
            .map(str::parse::<TaskSpace>)
            .transpose()?,
        rank_tolerance: args.tol,
    };
    let mut data = model.data();
    let r = analyze_singularity(&model, &mut data, &q, &settings)?;
    if args.output.json {
        return print_json(&to_json(&model, &r)?);
    }
    let verdict = if r.is_singular() {
        "SINGULAR"
    } else {
        "regular"
    };
    outln!(
        "{}: {verdict} (rank {} of {}; task rows {}; tolerance {:.3e})",
        model.name(),
        r.rank,
        r.full_rank,
        r.task,
        r.tolerance
    )?;
    outln!(
        "  singular values: {}",
        list(r.singular_values.iter().copied())
    )?;
    outln!(
        "  condition number {:.6e}, smallest singular value {:.6e}",
        r.condition_number,
        r.smallest_singular_value
    )?;
    if let Some(d) = r.determinant {
        outln!("  determinant {:.6e}", d)?;
    }
    if let Some(w) = &r.wrist_partition {
        let names = w.names();
        let verdict = if names.is_empty() {
            "none".to_string()
        } else {
            names.join(" and ")
        };
        outln!(
            "  spherical wrist at [{}]: arm σ [{}], wrist σ [{}]; singularity: {verdict}",
            list(w.wrist_centre.iter().copied()),
            list(w.arm_singular_values.iter().copied()),
            list(w.wrist_singular_values.iter().copied())
        )?;
    }
    for (k, l) in r.lost_directions.iter().enumerate() {
        outln!(
            "  lost direction {} ({}, σ = {:.3e}): [vx, vy, vz, wx, wy, wz] = [{}]",
            k + 1,
            l.kind.name(),
            l.singular_value,
            list(l.direction.iter().copied())
        )?;
    }
    let names = model.dof_names();
    for (k, v) in r.null_motions.iter().enumerate() {
        outln!(
            "  null motion {} (joint rates that move nothing): [{}] over [{}]",
            k + 1,
            list(v.iter().copied()),
            names.join(", ")
        )?;
    }
    for (a, b) in &r.aligned_axes {
        outln!("  aligned axes: {} and {}", names[*a], names[*b])?;
    }
    Ok(())
}
