//! `arkad manipulability`: Yoshikawa's measure, condition number, isotropy and the velocity and
//! force ellipsoids at a configuration; `--svg FILE` draws the translational ellipses in the
//! three coordinate planes.

use std::path::Path;

use arkad::kinematics::{
    analyze_manipulability, EllipsoidPair, ManipulabilityReport, PlaneEllipse, TaskSpace,
};
use nalgebra::Vector2;
use plotters::prelude::*;
use serde_json::{json, Value};

use crate::args::{parse_q, RobotArgs};
use crate::output::{clean, print_json};
use crate::{CliError, CliResult};

/// Options of `arkad manipulability`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Joint values, comma separated, root to tip (rad or m; degrees for revolute joints with --deg).
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// Task rows for the measure, e.g. x,y,rz (default: chosen from the robot's structure).
    #[arg(long)]
    task: Option<String>,
    /// Draw the translational velocity and force ellipses in the x-y, x-z and y-z planes into
    /// this SVG file.
    #[arg(long)]
    svg: Option<String>,
    /// Read joint values in degrees for revolute joints.
    #[arg(long)]
    deg: bool,
    /// Machine-readable output.
    #[arg(long)]
    json: bool,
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
    let model = args.robot.load(args.deg)?.model;
    let q = parse_q(&model, &args.q, args.deg)?;
    let task = match &args.task {
        Some(t) => t.parse::<TaskSpace>()?,
        None => TaskSpace::from_structure(&model),
    };
    let mut data = model.data();
    let r = analyze_manipulability(&model, &mut data, &q, task)?;
    if let Some(path) = &args.svg {
        draw(Path::new(path), model.name(), &r.planes)?;
    }
    if args.json {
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

/// The points of an ellipse with the given axes and radii inside the box
/// `[−limit·aspect, limit·aspect] × [−limit, limit]`, as
/// polylines (an unbounded force radius is drawn as a long, clipped ellipse: two lines).
fn ellipse_segments(
    e: &PlaneEllipse,
    radii: &Vector2<f64>,
    limit: f64,
    aspect: f64,
) -> Vec<Vec<(f64, f64)>> {
    let r = radii.map(|x| if x.is_finite() { x } else { 100.0 * limit });
    let mut segments = vec![Vec::new()];
    for i in 0..=720 {
        let t = i as f64 / 720.0 * std::f64::consts::TAU;
        let p = e.axes * Vector2::new(r[0] * t.cos(), r[1] * t.sin());
        if p.x.abs() <= limit * aspect && p.y.abs() <= limit {
            segments.last_mut().expect("not empty").push((p.x, p.y));
        } else if !segments.last().expect("not empty").is_empty() {
            segments.push(Vec::new());
        }
    }
    segments.retain(|s| s.len() > 1);
    segments
}

fn draw(path: &Path, robot: &str, planes: &[PlaneEllipse; 3]) -> CliResult {
    let fail = |e: String| CliError::Output(format!("{}: {e}", path.display()));
    let root = SVGBackend::new(path, (1320, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let names = ["x", "y", "z"];
    for (panel, e) in root.split_evenly((1, 3)).iter().zip(planes) {
        let finite = e
            .velocity_radii
            .iter()
            .chain(e.force_radii.iter())
            .copied()
            .filter(|r| r.is_finite());
        let limit = 1.15 * finite.fold(1e-9, f64::max);
        let (a, b) = (names[e.plane[0]], names[e.plane[1]]);
        let area = panel
            .titled(&format!("{robot}: {a}-{b} plane"), ("sans-serif", 18))
            .map_err(|e| fail(e.to_string()))?;
        // Equal scales on both axes, so that the ellipses keep their shape.
        let (w, h) = area.dim_in_pixel();
        let (margin, x_labels, y_labels) = (12, 36, 56);
        let aspect = (w.saturating_sub(2 * margin + y_labels)) as f64
            / (h.saturating_sub(2 * margin + x_labels)).max(1) as f64;
        let mut chart = ChartBuilder::on(&area)
            .margin(margin)
            .x_label_area_size(x_labels)
            .y_label_area_size(y_labels)
            .build_cartesian_2d(-limit * aspect..limit * aspect, -limit..limit)
            .map_err(|e| fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(a)
            .y_desc(b)
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        for (radii, color, label) in [
            (&e.velocity_radii, BLUE, "velocity (m/s per rad/s)"),
            (&e.force_radii, RED, "force (N per N·m)"),
        ] {
            for (k, s) in ellipse_segments(e, radii, limit, aspect)
                .into_iter()
                .enumerate()
            {
                let series = chart
                    .draw_series(LineSeries::new(s, color.stroke_width(2)))
                    .map_err(|e| fail(e.to_string()))?;
                if k == 0 {
                    series
                        .label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
                }
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| fail(e.to_string()))?;
    }
    root.present().map_err(|e| fail(e.to_string()))
}
