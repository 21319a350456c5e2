//! `arkad manipulability`: Yoshikawa's measure, condition number, isotropy and the velocity and
//! force ellipsoids at a configuration; `--svg FILE` draws the translational ellipses in the
//! three coordinate planes.

use std::path::Path;

use arkad::kinematics::{analyze_manipulability, EllipsoidPair, ManipulabilityReport, TaskSpace};
use serde_json::{json, Value};

use crate::args::{AngleUnits, Configuration, OutputFormat, RobotArgs};
use crate::output::{check_output_files, clean, print_json};
use crate::render;
use crate::CliResult;

/// Options of `arkad manipulability`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    config: Configuration,
    /// Task rows for the measure, e.g. x,y,rz (default: chosen from the robot's structure).
    #[arg(long)]
    task: Option<String>,
    /// Draw the translational velocity and force ellipses in the x-y, x-z and y-z planes into
    /// this SVG file.
    #[arg(long)]
    svg: Option<String>,
    #[command(flatten)]
    units: AngleUnits,
    #[command(flatten)]
    output: OutputFormat,
}

fn finite(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

fn pair_json(p: &EllipsoidPair) -> Value {
    let axes: Vec<Vec<f64>> = p
        .velocity
        .axes
        .column_iter()
        .map(|c| c.iter().copied().collect())
        .collect();
    json!({
        "axes": axes,
        "velocity_radii": p.velocity.radii.as_slice(),
        "force_radii": p.force.radii.iter().map(|&r| finite(r)).collect::<Vec<_>>(),
    })
}

fn to_json(name: &str, r: &ManipulabilityReport) -> Value {
    json!({
        "robot": name,
        "task": r.task.to_string(),
        "manipulability": r.measure,
        "condition_number": finite(r.condition_number),
        "isotropy": r.isotropy,
        "singular_values": r.singular_values,
        "axes": r.axes.iter().map(|a| a.as_slice().to_vec()).collect::<Vec<_>>(),
        "translational": pair_json(&r.translational),
        "rotational": pair_json(&r.rotational),
    })
}

fn fmt3(v: impl IntoIterator<Item = f64>) -> String {
    v.into_iter()
        .map(|x| {
            if x.is_finite() {
                format!("{:.6}", clean(x))
            } else {
                "inf".into()
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn print_pair(what: &str, p: &EllipsoidPair, v_unit: &str, f_unit: &str) -> CliResult {
    outln!(
        "  {what} velocity ellipsoid ({v_unit} per unit |qd|): radii [{}]",
        fmt3(p.velocity.radii.iter().copied())
    )?;
    for (k, c) in p.velocity.axes.column_iter().enumerate() {
        outln!("    axis {}: [{}]", k + 1, fmt3(c.iter().copied()))?;
    }
    outln!(
        "  {what} force ellipsoid ({f_unit} per unit |tau|): same axes, radii [{}]",
        fmt3(p.force.radii.iter().copied())
    )?;
    Ok(())
}

/// Prints the measures and ellipsoids; draws the SVG when asked.
pub fn run(args: Args) -> CliResult {
    check_output_files([("--svg", args.svg.as_deref().map(Path::new))])?;
    let model = args.robot.load(args.units.deg)?.model;
    let q = args.config.resolve(&model, args.units.deg)?;
    let task = match &args.task {
        Some(t) => t.parse::<TaskSpace>()?,
        None => TaskSpace::from_structure(&model),
    };
    let mut data = model.data();
    let r = analyze_manipulability(&model, &mut data, &q, task)?;
    if let Some(path) = &args.svg {
        render::manipulability::draw(Path::new(path), model.name(), &r.planes)?;
    }
    if args.output.json {
        return print_json(&to_json(model.name(), &r));
    }
    outln!(
        "{}: manipulability over the task rows {}",
        model.name(),
        r.task
    )?;
    outln!(
        "  measure w = {:.6e}, condition number {:.6e}, isotropy {:.6}",
        r.measure,
        r.condition_number,
        r.isotropy
    )?;
    outln!(
        "  singular values: [{}]",
        fmt3(r.singular_values.iter().copied())
    )?;
    print_pair("translational", &r.translational, "m/s", "N")?;
    print_pair("rotational", &r.rotational, "rad/s", "N·m")?;
    if let Some(path) = &args.svg {
        outln!("  ellipses drawn to {path}")?;
    }
    Ok(())
}
