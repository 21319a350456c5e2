//! `arkad workspace ROBOT`: the sampled reachable workspace (volume, extent, cross-sections)
//! and, with `--dexterous`, the dexterity of its points (`arkad::workspace`).
//!
//! `--collision-free` reads the model's collision geometry and drops every sampled
//! configuration in self-collision (or hitting the `--scene` obstacles; `--hull` tests the
//! meshes' convex hulls): the workspace is that of the free samples, and the JSON gains
//! `"collision_free": true` and `"dropped_samples"` (how many of the drawn samples collided).

use std::io::IsTerminal;
use std::path::PathBuf;

use arkad::workspace::{
    dexterous_workspace, orientation_set, reachable_workspace, reachable_workspace_collision_free,
    DexterousSettings, ReachableSettings, ReachableWorkspace,
};
use serde_json::json;

use crate::args::{check_cap, OutputFormat, RobotArgs, MAX_WORKSPACE_SAMPLES};
use crate::commands::collision::CheckArgs;
use crate::output::{check_output_files, print_json};
use crate::render;
use crate::CliResult;

/// Points of `--dexterous`: at most this many (each takes 24 inverse kinematics solves).
const MAX_DEXTERITY_POINTS: f64 = 1e5;

/// Options of `arkad workspace`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Configurations to draw, uniformly inside the joint limits (at most 2·10⁷).
    #[arg(long, default_value_t = 200_000)]
    samples: usize,
    /// Voxels along the longest side of the bounding box.
    #[arg(long, default_value_t = 40)]
    resolution: usize,
    /// Seed of the sampler.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Also test reachable points with 24 orientations by inverse kinematics.
    #[arg(long)]
    dexterous: bool,
    /// With --dexterous: how many reachable points to test (at most 10⁵; 24 IK solves each).
    #[arg(long, default_value_t = 300)]
    points: usize,
    /// Draw the cross-sections through the workspace's centre in the three coordinate planes.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Drop the samples in collision (self-collision, and the --scene obstacles).
    #[arg(long)]
    collision_free: bool,
    #[command(flatten)]
    check: CheckArgs,
    #[command(flatten)]
    output: OutputFormat,
}

/// A progress bar on standard error when it is a terminal (hidden otherwise).
pub fn bar(total: usize) -> indicatif::ProgressBar {
    if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::with_draw_target(
            Some(total as u64),
            indicatif::ProgressDrawTarget::stderr(),
        )
    } else {
        indicatif::ProgressBar::hidden()
    }
}

/// Samples, prints and draws.
pub fn run(args: Args) -> CliResult {
    check_output_files([("--svg", args.svg.as_deref())])?;
    check_cap(
        "--samples",
        args.samples,
        args.samples as f64,
        "configurations",
        MAX_WORKSPACE_SAMPLES,
    )?;
    check_cap(
        "--points",
        args.points,
        args.points as f64,
        "dexterity points",
        MAX_DEXTERITY_POINTS,
    )?;
    if args.check.given() && !args.collision_free {
        return Err(crate::CliError::Input(
            "--scene and --hull apply with --collision-free".into(),
        ));
    }
    let model = if args.collision_free {
        args.robot.load_for_drawing(false)?.model
    } else {
        args.robot.load(false)?.model
    };
    let settings = ReachableSettings {
        samples: args.samples,
        resolution: args.resolution,
        seed: args.seed,
    };
    let progress = bar(args.samples);
    let report = |done: usize| progress.set_position(done as u64);
    let w = if args.collision_free {
        let checker = args.check.checker(&model, &args.robot.robot)?;
        reachable_workspace_collision_free(&model, &checker, &settings, &report)?
    } else {
        reachable_workspace(&model, &settings, &report)?
    };
    progress.finish_and_clear();
    let d = if args.dexterous {
        let progress = bar(args.points);
        let s = DexterousSettings {
            points: args.points,
            ..Default::default()
        };
        let d = dexterous_workspace(&model, &w, &s, &|done| progress.set_position(done as u64))?;
        progress.finish_and_clear();
        Some(d)
    } else {
        None
    };
    let centre = centre(&w);
    if let Some(path) = &args.svg {
        render::workspace::draw(path, model.name(), &w, d.as_ref(), &centre)?;
    }
    if args.output.json {
        let mut v = json!({
            "robot": model.name(),
            "samples": w.samples,
            "voxel_size": w.grid.size,
            "bounds": w.grid.bounds,
            "occupied_voxels": w.occupied,
            "volume": w.volume,
            "volume_half_samples": w.volume_half,
            "max_reach": w.max_reach,
        });
        if args.collision_free {
            v["collision_free"] = json!(true);
            v["dropped_samples"] = json!(w.dropped);
        }
        if let Some(d) = &d {
            v["dexterous"] = json!({
                "points": d.points.len(),
                "orientations": orientation_set().len(),
                "dexterous_points": d.dexterous_points,
                "volume": d.volume,
                "mean_dexterity": d.mean_dexterity,
            });
        }
        return print_json(&v);
    }
    outln!(
        "{}: reachable workspace from {} samples, voxels of {:.4} m",
        model.name(),
        w.samples,
        w.grid.size
    )?;
    if args.collision_free {
        outln!(
            "  collision-free: {} of {} drawn samples dropped as colliding",
            w.dropped,
            w.samples + w.dropped
        )?;
    }
    outln!(
        "  volume {:.4} m³ ({} voxels; {:.4} m³ from half the samples), farthest point {:.4} m from the base",
        w.volume,
        w.occupied,
        w.volume_half,
        w.max_reach
    )?;
    for (axis, [lo, hi]) in ["x", "y", "z"].iter().zip(w.grid.bounds) {
        outln!("  {axis} from {lo:.4} to {hi:.4} m")?;
    }
    if let Some(d) = &d {
        outln!(
            "  dexterous: {} of {} tested points reach all {} orientations; volume {:.4} m³, mean dexterity {:.3}",
            d.dexterous_points,
            d.points.len(),
            orientation_set().len(),
            d.volume,
            d.mean_dexterity
        )?;
    }
    if let Some(path) = &args.svg {
        outln!("  cross-sections: {}", path.display())?;
    }
    Ok(())
}

/// The centre of the occupied voxels.
fn centre(w: &ReachableWorkspace) -> [f64; 3] {
    let mut sum = nalgebra::Vector3::zeros();
    for i in (0..w.grid.len()).filter(|&i| w.hits[i] > 0) {
        sum += w.grid.centre(i);
    }
    let c = sum / w.occupied.max(1) as f64;
    [c.x, c.y, c.z]
}
