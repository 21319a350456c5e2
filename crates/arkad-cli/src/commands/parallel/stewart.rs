//! `arkad parallel stewart ik|fk|jacobian|workspace`: the Stewart-Gough platform.
//!
//! JSON contract:
//! - `ik --model M --pose x,y,z,roll,pitch,yaw --json` → `{"lengths": [6]}`;
//! - `fk --model M --lengths l1,…,l6 [--guess x,y,z,roll,pitch,yaw] --json` →
//!   `{"pose": 4×4, "iterations": n}`; with `--all` →
//!   `{"solutions": [{"pose": 4×4, "within_limits": bool}, …], "complex_solutions": N}`;
//! - `jacobian --model M --pose … [--wrench fx,fy,fz,mx,my,mz] --json` →
//!   `{"jacobian": 6×6, "det": …, "sigma_min": …, "inverse_condition": …, "singular": …,
//!   "leg_forces": [6]}` (the last with `--wrench`);
//! - `workspace --model M [--orientation roll,pitch,yaw] [--resolution n] --json` →
//!   `{"volume": m³, "reachable_cells": …, "resolution": n, "bounds": 3×2, "reachable_bounds": 3×2}`.

use std::path::Path;
use std::time::Instant;

use arkad::parallel::robots;
use arkad::parallel::{
    leg_forces, pose_from_xyz_rpy, pose_to_xyz_rpy, stewart_fk_all, stewart_fk_newton, stewart_ik,
    stewart_jacobian, stewart_singularity, stewart_workspace, AllSolutionsSettings,
    NewtonFkSettings, NewtonFkStatus, StewartIkStatus, StewartPlatform, WorkspaceSettings,
};
use arkad::spatial::{rpy_to_rotation, Transform, TransformExt};
use nalgebra::Vector6;
use serde_json::json;

use super::{angle_out, parse_array, parse_pose, write_svg};
use crate::args::OutputFormat;
use crate::output::{check_output_files, clean, print_json};
use crate::render;
use crate::{CliError, CliResult};

/// Options shared by the Stewart subcommands.
#[derive(clap::Args, Clone)]
struct Common {
    /// A built-in platform (stewart-6-6, stewart-6-3) or a TOML description.
    #[arg(long, default_value = "stewart-6-6")]
    model: String,
    /// Read and print angles in degrees.
    #[arg(long)]
    deg: bool,
    #[command(flatten)]
    output: OutputFormat,
    /// Draw the platform (or the workspace slices) into this SVG file.
    #[arg(long)]
    svg: Option<String>,
}

/// Options of `arkad parallel stewart`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand)]
enum Command {
    /// Inverse kinematics: leg vectors and lengths for a platform pose (closed form).
    Ik {
        #[command(flatten)]
        common: Common,
        /// Platform pose in the base frame: x,y,z,roll,pitch,yaw (m, rad; degrees with --deg).
        #[arg(long, allow_hyphen_values = true)]
        pose: String,
    },
    /// Direct kinematics: Newton-Raphson from a guess, or every assembly with --all.
    Fk {
        #[command(flatten)]
        common: Common,
        /// Leg lengths l1,…,l6 (m).
        #[arg(long, allow_hyphen_values = true)]
        lengths: String,
        /// Starting pose of Newton's method: x,y,z,roll,pitch,yaw (default: the model's home).
        #[arg(long, allow_hyphen_values = true)]
        guess: Option<String>,
        /// Every assembly: elimination for 6-3 platforms, polynomial continuation otherwise.
        #[arg(long)]
        all: bool,
    },
    /// Jacobian (leg rates = J·twist), singularity measures, and leg forces for a wrench.
    Jacobian {
        #[command(flatten)]
        common: Common,
        /// Platform pose: x,y,z,roll,pitch,yaw.
        #[arg(long, allow_hyphen_values = true)]
        pose: String,
        /// Wrench the legs must exert on the platform: fx,fy,fz,mx,my,mz (N, N·m about the
        /// platform origin, base axes).
        #[arg(long, allow_hyphen_values = true)]
        wrench: Option<String>,
    },
    /// Constant-orientation workspace, sampled, with its volume.
    Workspace {
        #[command(flatten)]
        common: Common,
        /// Fixed orientation: roll,pitch,yaw (default 0,0,0).
        #[arg(long, allow_hyphen_values = true)]
        orientation: Option<String>,
        /// Cells per axis of the sampling grid.
        #[arg(long, default_value_t = 40)]
        resolution: usize,
    },
}

/// Runs one Stewart subcommand.
pub fn run(args: Args) -> CliResult {
    match args.command {
        Command::Ik { common, pose } => ik(&common, &pose),
        Command::Fk {
            common,
            lengths,
            guess,
            all,
        } => fk(&common, &lengths, guess.as_deref(), all),
        Command::Jacobian {
            common,
            pose,
            wrench,
        } => jacobian(&common, &pose, wrench.as_deref()),
        Command::Workspace {
            common,
            orientation,
            resolution,
        } => workspace(&common, orientation.as_deref(), resolution),
    }
}

fn load(common: &Common) -> Result<StewartPlatform, CliError> {
    check_output_files([("--svg", common.svg.as_deref().map(Path::new))])?;
    Ok(robots::stewart(&common.model)?)
}

fn pose_text(pose: &Transform, deg: bool) -> String {
    let p = pose_to_xyz_rpy(pose);
    format!(
        "x {:.6}  y {:.6}  z {:.6} m   roll {:.6}  pitch {:.6}  yaw {:.6} {}",
        clean(p[0]),
        clean(p[1]),
        clean(p[2]),
        clean(angle_out(p[3], deg)),
        clean(angle_out(p[4], deg)),
        clean(angle_out(p[5], deg)),
        if deg { "deg" } else { "rad" }
    )
}

fn ik(common: &Common, pose: &str) -> CliResult {
    let platform = load(common)?;
    let pose = pose_from_xyz_rpy(parse_pose("--pose", pose, common.deg)?);
    let ik = stewart_ik(&platform, &pose)?;
    if let Some(path) = &common.svg {
        write_svg(
            path,
            &render::parallel::stewart(&platform, &pose, &format!("{} — ik", platform.name())),
        )?;
    }
    if let StewartIkStatus::OutOfLimits(v) = ik.status {
        return Err(CliError::NoSolution(format!("pose out of reach: {v}")));
    }
    if common.output.json {
        return print_json(&json!({ "lengths": ik.lengths }));
    }
    let angles = platform.joint_angles(&pose, &ik.legs);
    outln!("{} at {}", platform.name(), pose_text(&pose, common.deg))?;
    outln!(
        "{:>4} {:>10}   {:>28}   {:>9} {:>9}",
        "leg",
        "length m",
        "leg vector (base frame) m",
        "U joint",
        "S joint"
    )?;
    for i in 0..6 {
        let l = ik.legs[i];
        outln!(
            "{:>4} {:>10.6}   [{:>8.5}, {:>8.5}, {:>8.5}]   {:>9.4} {:>9.4}",
            i + 1,
            ik.lengths[i],
            clean(l.x),
            clean(l.y),
            clean(l.z),
            angle_out(angles[i][0], common.deg),
            angle_out(angles[i][1], common.deg)
        )?;
    }
    Ok(())
}

fn fk(common: &Common, lengths: &str, guess: Option<&str>, all: bool) -> CliResult {
    let platform = load(common)?;
    let lengths = parse_array::<6>("--lengths", lengths, "l1,…,l6")?;
    if let Some(i) = lengths.iter().position(|&l| l <= 0.0) {
        return Err(CliError::Input(format!(
            "--lengths: leg {} has length {} (must be positive)",
            i + 1,
            lengths[i]
        )));
    }
    if let Some(v) = platform.length_violation(&lengths) {
        return Err(CliError::NoSolution(v.to_string()));
    }
    if all {
        if guess.is_some() {
            return Err(CliError::Input(
                "--guess applies to Newton's method, not to --all".into(),
            ));
        }
        return fk_all(common, &platform, &lengths);
    }
    let guess = match guess {
        Some(g) => pose_from_xyz_rpy(parse_pose("--guess", g, common.deg)?),
        None => *platform.home(),
    };
    let start = Instant::now();
    let fk = stewart_fk_newton(&platform, &lengths, &guess, &NewtonFkSettings::default())?;
    let elapsed = start.elapsed();
    match fk.status {
        NewtonFkStatus::Converged => {}
        NewtonFkStatus::NotConverged => {
            return Err(CliError::NoSolution(format!(
                "Newton's method did not converge from the guess in {} iterations (residual {:.3e} m); \
                 try another --guess or --all",
                fk.iterations, fk.residual
            )))
        }
        NewtonFkStatus::Singular => {
            return Err(CliError::NoSolution(format!(
                "Newton's method met a singular Jacobian after {} iterations; try another --guess or --all",
                fk.iterations
            )))
        }
    }
    if let Some(path) = &common.svg {
        write_svg(
            path,
            &render::parallel::stewart(&platform, &fk.pose, &format!("{} — fk", platform.name())),
        )?;
    }
    if common.output.json {
        return print_json(&json!({ "pose": fk.pose.to_rows(), "iterations": fk.iterations }));
    }
    outln!(
        "{}: Newton-Raphson converged in {} iterations, {:.1} µs, residual {:.2e} m",
        platform.name(),
        fk.iterations,
        elapsed.as_secs_f64() * 1e6,
        fk.residual
    )?;
    outln!("  pose {}", pose_text(&fk.pose, common.deg))?;
    for row in fk.pose.to_rows() {
        outln!(
            "  [{}]",
            row.map(|v| format!("{:>10.6}", clean(v))).join(" ")
        )?;
    }
    if let Some(v) = fk.violation {
        outln!("  warning: {v}")?;
    }
    Ok(())
}

fn fk_all(common: &Common, platform: &StewartPlatform, lengths: &[f64; 6]) -> CliResult {
    let start = Instant::now();
    let all = stewart_fk_all(platform, lengths, &AllSolutionsSettings::default())?;
    let elapsed = start.elapsed();
    if all.assemblies.is_empty() {
        return Err(CliError::NoSolution(format!(
            "no real assembly for these leg lengths ({} complex solutions, none real)",
            all.complex_solutions
        )));
    }
    if let Some(path) = &common.svg {
        write_svg(
            path,
            &render::parallel::stewart(
                platform,
                &all.assemblies[0].pose,
                &format!(
                    "{} — assembly 1 of {}",
                    platform.name(),
                    all.assemblies.len()
                ),
            ),
        )?;
    }
    if common.output.json {
        let solutions: Vec<_> = all
            .assemblies
            .iter()
            .map(|a| json!({"pose": a.pose.to_rows(), "within_limits": a.within_limits}))
            .collect();
        return print_json(&json!({
            "solutions": solutions,
            "complex_solutions": all.complex_solutions,
        }));
    }
    outln!(
        "{}: {} real assemblies of {} complex solutions by {} ({} {}), {:.2} ms",
        platform.name(),
        all.assemblies.len(),
        all.complex_solutions,
        all.method.name(),
        all.paths,
        match all.method {
            arkad::parallel::AllSolutionsMethod::Continuation => "paths",
            arkad::parallel::AllSolutionsMethod::Elimination => "degree",
        },
        elapsed.as_secs_f64() * 1e3
    )?;
    for (k, a) in all.assemblies.iter().enumerate() {
        outln!(
            "{:>3}  {}  {}",
            k + 1,
            pose_text(&a.pose, common.deg),
            match a.violation {
                None => "within limits".to_string(),
                Some(v) => format!("violates: {v}"),
            }
        )?;
    }
    Ok(())
}

fn jacobian(common: &Common, pose: &str, wrench: Option<&str>) -> CliResult {
    let platform = load(common)?;
    let pose = pose_from_xyz_rpy(parse_pose("--pose", pose, common.deg)?);
    let j = stewart_jacobian(&platform, &pose)?;
    let m = stewart_singularity(&platform, &pose)?;
    let forces = match wrench {
        Some(w) => {
            let w = Vector6::from(parse_array::<6>("--wrench", w, "fx,fy,fz,mx,my,mz")?);
            Some(leg_forces(&j, &w).ok_or_else(|| {
                CliError::NoSolution(
                    "the pose is singular: the legs cannot resist every wrench there".into(),
                )
            })?)
        }
        None => None,
    };
    if let Some(path) = &common.svg {
        write_svg(
            path,
            &render::parallel::stewart(
                &platform,
                &pose,
                &format!("{} — jacobian", platform.name()),
            ),
        )?;
    }
    let rows: Vec<Vec<f64>> = j.row_iter().map(|r| r.iter().copied().collect()).collect();
    if common.output.json {
        let mut v = json!({
            "jacobian": rows,
            "det": m.det,
            "det_homogeneous": m.det_homogeneous,
            "sigma_min": m.sigma_min,
            "inverse_condition": m.inverse_condition,
            "singular": m.singular,
        });
        if let Some(f) = forces {
            v["leg_forces"] = json!(f.as_slice());
        }
        return print_json(&v);
    }
    outln!("{} at {}", platform.name(), pose_text(&pose, common.deg))?;
    outln!("Jacobian J (leg rates = J·(v, ω); rows legs 1–6, columns vx vy vz ωx ωy ωz):")?;
    for r in &rows {
        outln!(
            "  [{}]",
            r.iter()
                .map(|v| format!("{:>10.6}", clean(*v)))
                .collect::<Vec<_>>()
                .join(" ")
        )?;
    }
    outln!(
        "det J = {:.6e} m³; homogeneous (ℓ = {:.4} m): det {:.6e}, σ_min {:.6}, σ_min/σ_max {:.6}{}",
        m.det,
        platform.characteristic_length(),
        m.det_homogeneous,
        m.sigma_min,
        m.inverse_condition,
        if m.singular { "  SINGULAR" } else { "" }
    )?;
    if let Some(f) = forces {
        outln!(
            "leg forces (N, + pushes the platform): [{}]",
            f.iter()
                .map(|v| format!("{:.4}", clean(*v)))
                .collect::<Vec<_>>()
                .join(", ")
        )?;
    }
    Ok(())
}

fn workspace(common: &Common, orientation: Option<&str>, resolution: usize) -> CliResult {
    let platform = load(common)?;
    let rpy = match orientation {
        Some(o) => {
            let mut v = parse_array::<3>("--orientation", o, "roll,pitch,yaw")?;
            if common.deg {
                v = v.map(f64::to_radians);
            }
            v
        }
        None => [0.0; 3],
    };
    let r = rpy_to_rotation(rpy[0], rpy[1], rpy[2]);
    let settings = WorkspaceSettings {
        resolution,
        ..Default::default()
    };
    let w = stewart_workspace(&platform, &r, &settings)?;
    if let Some(path) = &common.svg {
        write_svg(
            path,
            &render::parallel::workspace(
                &w,
                &format!("{} — constant-orientation workspace", platform.name()),
            ),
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
        "{}: constant-orientation workspace at roll {:.4} pitch {:.4} yaw {:.4} {}",
        platform.name(),
        angle_out(rpy[0], common.deg),
        angle_out(rpy[1], common.deg),
        angle_out(rpy[2], common.deg),
        if common.deg { "deg" } else { "rad" }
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
