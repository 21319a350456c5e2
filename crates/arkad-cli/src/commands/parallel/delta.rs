//! `arkad parallel delta ik|fk|jacobian|workspace`: the delta robot.
//!
//! JSON contract:
//! - `ik --model M --position x,y,z --json` → `{"angles": [3]}`;
//! - `fk --model M --angles a1,a2,a3 --json` → `{"position": [3], "conditioning": κ}`;
//! - `jacobian --model M --angles a1,a2,a3 --json` → `{"jacobian": 3×3, "parallel_distance": …,
//!   "serial_distance": …, "parallel_singular": …, "serial_singular": …}`;
//! - `workspace --model M [--resolution n] --json` → `{"volume": m³, "reachable_cells": …,
//!   "resolution": n, "bounds": 3×2, "reachable_bounds": 3×2}`.
//!
//! Angles are radians, degrees with `--deg`; an unreachable position, angles outside the
//! actuator range, or angles with no assembly exit with status 3.

use std::path::Path;

use arkad::parallel::robots;
use arkad::parallel::{
    delta_fk, delta_ik, delta_jacobian, delta_workspace, DeltaFkStatus, DeltaIkStatus, DeltaRobot,
    WorkspaceSettings,
};
use nalgebra::Vector3;
use serde_json::json;

use super::{angle_out, parse_array, write_svg};
use crate::args::OutputFormat;
use crate::output::{check_output_files, clean, print_json};
use crate::render;
use crate::{CliError, CliResult};

/// Options shared by the delta subcommands.
#[derive(clap::Args, Clone)]
struct Common {
    /// A built-in delta robot (delta) or a TOML description.
    #[arg(long, default_value = "delta")]
    model: String,
    /// Read and print actuator angles in degrees.
    #[arg(long)]
    deg: bool,
    #[command(flatten)]
    output: OutputFormat,
    /// Draw the robot (or the workspace slices) into this SVG file.
    #[arg(long)]
    svg: Option<String>,
}

/// Options of `arkad parallel delta`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand)]
enum Command {
    /// Inverse kinematics: the actuator angles for a platform position (closed form, per arm).
    Ik {
        #[command(flatten)]
        common: Common,
        /// Platform centre in the base frame: x,y,z (m; z is negative below the base).
        #[arg(long, allow_hyphen_values = true)]
        position: String,
    },
    /// Direct kinematics: the platform position for actuator angles (three spheres).
    Fk {
        #[command(flatten)]
        common: Common,
        /// Actuator angles a1,a2,a3 (rad; degrees with --deg; 0 = upper arm horizontal,
        /// positive downwards).
        #[arg(long, allow_hyphen_values = true)]
        angles: String,
    },
    /// Jacobian (platform velocity = J·actuator rates) and distances to singularities.
    Jacobian {
        #[command(flatten)]
        common: Common,
        /// Actuator angles a1,a2,a3.
        #[arg(long, allow_hyphen_values = true)]
        angles: String,
    },
    /// Reachable workspace, sampled, with its volume.
    Workspace {
        #[command(flatten)]
        common: Common,
        /// Cells per axis of the sampling grid.
        #[arg(long, default_value_t = 40)]
        resolution: usize,
    },
}

/// Runs one delta subcommand.
pub fn run(args: Args) -> CliResult {
    match args.command {
        Command::Ik { common, position } => ik(&common, &position),
        Command::Fk { common, angles } => fk(&common, &angles),
        Command::Jacobian { common, angles } => jacobian(&common, &angles),
        Command::Workspace { common, resolution } => workspace(&common, resolution),
    }
}

fn load(common: &Common) -> Result<DeltaRobot, CliError> {
    check_output_files([("--svg", common.svg.as_deref().map(Path::new))])?;
    Ok(robots::delta(&common.model)?)
}

fn parse_angles(common: &Common, text: &str) -> Result<[f64; 3], CliError> {
    let a = parse_array::<3>("--angles", text, "a1,a2,a3")?;
    Ok(if common.deg {
        a.map(f64::to_radians)
    } else {
        a
    })
}

fn unit(deg: bool) -> &'static str {
    if deg {
        "deg"
    } else {
        "rad"
    }
}

fn range_text(robot: &DeltaRobot, deg: bool) -> String {
    let [lo, hi] = robot.angle_limits();
    format!(
        "[{:.4}, {:.4}] {}",
        angle_out(lo, deg),
        angle_out(hi, deg),
        unit(deg)
    )
}

/// The platform position for valid angles, or the exit-3 error.
fn assemble(
    robot: &DeltaRobot,
    angles: &[f64; 3],
    deg: bool,
) -> Result<(Vector3<f64>, f64), CliError> {
    let fk = delta_fk(robot, angles)?;
    match fk.status {
        DeltaFkStatus::Assembled => Ok((fk.position, fk.conditioning)),
        DeltaFkStatus::OutOfLimits { arm, angle } => Err(CliError::NoSolution(format!(
            "arm {} at {:.4} {} is outside its actuator range {}",
            arm + 1,
            angle_out(angle, deg),
            unit(deg),
            range_text(robot, deg)
        ))),
        DeltaFkStatus::Unreachable => Err(CliError::NoSolution(
            "no assembly: the three lower arms cannot meet at one platform position".into(),
        )),
        DeltaFkStatus::Singular => Err(CliError::NoSolution(format!(
            "singular configuration: the lower arms are (nearly) coplanar, conditioning {:.3e}",
            fk.conditioning
        ))),
        DeltaFkStatus::CheckFailed { arm, residual } => Err(CliError::NoSolution(format!(
            "no trusted assembly: the inverse kinematics does not reproduce arm {}'s angle at \
             the computed position (relative residual {residual:.3e})",
            arm + 1
        ))),
    }
}

fn ik(common: &Common, position: &str) -> CliResult {
    let robot = load(common)?;
    let p = Vector3::from(parse_array::<3>("--position", position, "x,y,z")?);
    let ik = delta_ik(&robot, &p)?;
    match ik.status {
        DeltaIkStatus::Reachable => {}
        DeltaIkStatus::Unreachable { arm } => {
            return Err(CliError::NoSolution(format!(
                "position ({}, {}, {}) m is out of reach of arm {}",
                p.x,
                p.y,
                p.z,
                arm + 1
            )))
        }
        DeltaIkStatus::MirrorAssembly { reached } => {
            return Err(CliError::NoSolution(format!(
                "position ({}, {}, {}) m is unreachable: the arms meet it only in the mirror \
                 assembly above the base; those angles put the platform at ({:.6}, {:.6}, {:.6}) m",
                p.x, p.y, p.z, reached.x, reached.y, reached.z
            )))
        }
        DeltaIkStatus::OutOfLimits { arm, angle } => {
            return Err(CliError::NoSolution(format!(
                "position ({}, {}, {}) m needs arm {} at {:.4} {}, outside its actuator range {}",
                p.x,
                p.y,
                p.z,
                arm + 1,
                angle_out(angle, common.deg),
                unit(common.deg),
                range_text(&robot, common.deg)
            )))
        }
    }
    if let Some(path) = &common.svg {
        write_svg(
            path,
            &render::parallel::delta(&robot, &ik.angles, &p, &format!("{} — ik", robot.name())),
        )?;
    }
    let angles = ik.angles.map(|a| angle_out(a, common.deg));
    if common.output.json {
        return print_json(&json!({ "angles": angles }));
    }
    outln!(
        "{}: platform at ({:.6}, {:.6}, {:.6}) m",
        robot.name(),
        clean(p.x),
        clean(p.y),
        clean(p.z)
    )?;
    outln!(
        "  actuator angles ({}): {:.9}, {:.9}, {:.9}",
        unit(common.deg),
        angles[0],
        angles[1],
        angles[2]
    )?;
    Ok(())
}

fn fk(common: &Common, angles: &str) -> CliResult {
    let robot = load(common)?;
    let angles = parse_angles(common, angles)?;
    let (p, conditioning) = assemble(&robot, &angles, common.deg)?;
    if let Some(path) = &common.svg {
        write_svg(
            path,
            &render::parallel::delta(&robot, &angles, &p, &format!("{} — fk", robot.name())),
        )?;
    }
    if common.output.json {
        return print_json(&json!({ "position": [p.x, p.y, p.z], "conditioning": conditioning }));
    }
    outln!(
        "{}: platform at ({:.9}, {:.9}, {:.9}) m",
        robot.name(),
        clean(p.x),
        clean(p.y),
        clean(p.z)
    )?;
    outln!(
        "  conditioning of the sphere intersection κ = {:.3} (position error ≈ κ × input error)",
        conditioning
    )?;
    Ok(())
}

fn jacobian(common: &Common, angles: &str) -> CliResult {
    let robot = load(common)?;
    let angles = parse_angles(common, angles)?;
    let (p, _) = assemble(&robot, &angles, common.deg)?;
    let j = delta_jacobian(&robot, &angles, &p)?;
    let rows: Option<Vec<Vec<f64>>> = j
        .jacobian
        .map(|m| m.row_iter().map(|r| r.iter().copied().collect()).collect());
    if let Some(path) = &common.svg {
        write_svg(
            path,
            &render::parallel::delta(&robot, &angles, &p, &format!("{} — jacobian", robot.name())),
        )?;
    }
    if common.output.json {
        return print_json(&json!({
            "jacobian": rows,
            "position": [p.x, p.y, p.z],
            "parallel_distance": j.parallel_distance,
            "serial_distance": j.serial_distance,
            "parallel_singular": j.parallel_singular,
            "serial_singular": j.serial_singular,
        }));
    }
    outln!(
        "{}: platform at ({:.6}, {:.6}, {:.6}) m",
        robot.name(),
        clean(p.x),
        clean(p.y),
        clean(p.z)
    )?;
    match &rows {
        Some(rows) => {
            outln!("Jacobian (ṗ = J·θ̇, m/rad; columns arms 1–3):")?;
            for r in rows {
                outln!(
                    "  [{}]",
                    r.iter()
                        .map(|v| format!("{:>10.6}", clean(*v)))
                        .collect::<Vec<_>>()
                        .join(" ")
                )?;
            }
        }
        None => outln!("Jacobian: none (parallel singularity)")?,
    }
    outln!(
        "distance to parallel singularity {:.6}{}, to serial singularity {:.6}{}",
        j.parallel_distance,
        if j.parallel_singular { " SINGULAR" } else { "" },
        j.serial_distance,
        if j.serial_singular { " SINGULAR" } else { "" }
    )?;
    Ok(())
}

fn workspace(common: &Common, resolution: usize) -> CliResult {
    let robot = load(common)?;
    let settings = WorkspaceSettings {
        resolution,
        ..Default::default()
    };
    let w = delta_workspace(&robot, &settings)?;
    if let Some(path) = &common.svg {
        write_svg(
            path,
            &render::parallel::workspace(&w, &format!("{} — reachable workspace", robot.name())),
        )?;
    }
    if common.output.json {
        return print_json(&json!({
            "volume": w.volume,
            "reachable_cells": w.reachable_cells,
            "resolution": w.resolution,
            "bounds": w.bounds,
            "reachable_bounds": w.reachable_bounds(),
        }));
    }
    outln!(
        "{}: reachable workspace within the actuator range {}",
        robot.name(),
        range_text(&robot, common.deg)
    )?;
    outln!(
        "  volume {:.6} m³ ({} of {} cells of {:.3e} m³)",
        w.volume,
        w.reachable_cells,
        resolution.pow(3),
        w.cell_volume()
    )?;
    if let Some(b) = w.reachable_bounds() {
        outln!(
            "  extent x [{:.4}, {:.4}]  y [{:.4}, {:.4}]  z [{:.4}, {:.4}] m",
            b[0][0],
            b[0][1],
            b[1][0],
            b[1][1],
            b[2][0],
            b[2][1]
        )?;
    }
    Ok(())
}
