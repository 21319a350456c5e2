//! `arkad path line|arc|spline ROBOT --points "x,y,z;…"`: an operational-space path with a
//! timing law on its arc length and an orientation interpolated from `--rpy-start` to
//! `--rpy-end`; prints the Cartesian samples (position, orientation, Frenet frame) and the
//! joint trajectory from IK, with the joint-limit, velocity and acceleration violations.
//! `--law topp` instead maps the path to joints by IK at 101 points uniform in arc length and
//! parameterises it time-optimally under the model's joint limits, with `--vmax` as the
//! end-effector speed limit (`commands/traj/topp.rs`; the JSON and CSV of `arkad traj topp`).
//!
//! When the model has collision geometry (read with its meshes) or `--scene FILE` is given,
//! the joint samples are checked for collisions (`--hull`: the meshes' convex hulls): JSON
//! `"collision_checked": true|false` and `"first_collision": {"t", "sample", "a", "b"}` (the
//! first colliding sample and its first colliding pair, URDF link names) or null; text output
//! one line. A collision is reported, not an error (the exit status is that of the IK). Geometry
//! that cannot be used (meshes not found) skips the check, saying why, unless `--scene` or
//! `--hull` asked for it (then exit 2). Not with `--micro-interpolation`.
//!
//! `--micro-interpolation --knot-spacing S` solves IK only every S seconds and interpolates the
//! joints linearly at the control rate `--dt` (`arkad::trajectory::micro_interpolation`); it
//! prints the maximum Cartesian deviation from the true path at S and at S·2^k (k = 2 … −3,
//! within [dt, duration]) to show the O(S²) trend. `--tolerance T` instead chooses the period:
//! halving from the whole duration until the measured maximum position deviation is ≤ T m,
//! then bisecting between the last failing and the first passing period. JSON keys:
//! `"length"`, `"duration"`, `"control_dt"`, `"knot_spacing"`, `"knots"`,
//! `"max_position_deviation"`, `"max_orientation_deviation"`, `"knot_position_error"`,
//! `"ik_failures"`, `"sweep"` (list of `{"knot_spacing", "max_position_deviation",
//! "max_orientation_deviation"}`: the periods evaluated), and with `--tolerance` also
//! `"tolerance"` and `"met"`. Exit 3 when a knot's IK fails or no period meets the tolerance.

use std::path::PathBuf;

use arkad::io::JointHeadings;
use arkad::kinematics::ee_pose;
use arkad::spatial::{rotation_to_rpy, rpy_to_rotation};
use arkad::trajectory::Arc;
use arkad::trajectory::BlendedPolyline;
use arkad::trajectory::Line;
use arkad::trajectory::Move;
use arkad::trajectory::OrientationInterp;
use arkad::trajectory::Path;
use arkad::trajectory::SplinePath;
use arkad::trajectory::{micro_interpolate, spacing_for_tolerance, MicroInterpolation};
use arkad::trajectory::{synchronise, LawKind, SyncOptions};
use arkad::trajectory::{to_joint_space, CartesianSample, CartesianTrajectory, JointPath};
use arkad::trajectory::{Limits, TimingLaw};
use nalgebra::Vector3;
use serde_json::json;

use crate::args::{check_cap, parse_list, RobotArgs, MAX_TIME_SAMPLES};
use crate::commands::collision::{CheckArgs, SampleCheck};
use crate::joints::JointNames;
use crate::output::check_output_files;
use crate::{CliError, CliResult};

/// The path primitive.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Kind {
    /// Straight segment through two points; through more, a polyline with --blend arcs.
    Line,
    /// Circular arc through three points.
    Arc,
    /// Quintic spline through two or more points.
    Spline,
}

/// The timing law on the arc length.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum LawArg {
    /// Double-S (needs --vmax, --amax, --jmax).
    #[value(name = "double-s")]
    DoubleS,
    /// Trapezoidal velocity (--vmax, --amax).
    Trapezoid,
    /// Cubic polynomial.
    Poly3,
    /// Quintic polynomial.
    Poly5,
    /// 7th-order polynomial.
    Poly7,
    /// Time-optimal under the model's joint velocity, acceleration and torque limits
    /// (TOPP-RA on the IK-mapped path; --vmax is then the end-effector speed limit).
    Topp,
}

/// Options of `arkad path`.
#[derive(clap::Args)]
pub struct Args {
    /// line, arc or spline.
    #[arg(value_enum)]
    kind: Kind,
    #[command(flatten)]
    robot: RobotArgs,
    /// The points, "x,y,z;x,y,z;…" (m, world frame).
    #[arg(long, allow_hyphen_values = true)]
    points: String,
    /// Start orientation roll,pitch,yaw (rad); default: the end effector's at the seed.
    #[arg(long, allow_hyphen_values = true)]
    rpy_start: Option<String>,
    /// End orientation (default: the start orientation).
    #[arg(long, allow_hyphen_values = true)]
    rpy_end: Option<String>,
    /// Timing law of the arc length.
    #[arg(long, value_enum, default_value_t = LawArg::DoubleS)]
    law: LawArg,
    /// Path speed limit (m/s).
    #[arg(long)]
    vmax: Option<f64>,
    /// Path acceleration limit (m/s²).
    #[arg(long)]
    amax: Option<f64>,
    /// Path jerk limit (m/s³).
    #[arg(long)]
    jmax: Option<f64>,
    /// Duration (s) instead of the minimum time.
    #[arg(long)]
    duration: Option<f64>,
    /// Blend radius at the via points of a line through more than two points (m).
    #[arg(long, default_value_t = 0.0)]
    blend: f64,
    /// IK seed for the first sample (default: the middle of the joint limits).
    #[arg(long, allow_hyphen_values = true)]
    seed: Option<String>,
    /// Sampling step (s).
    #[arg(long, default_value_t = 0.01)]
    dt: f64,
    /// Write the samples as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Plot the path projected on the coordinate planes with Frenet frames (SVG).
    #[arg(long)]
    svg: Option<PathBuf>,
    /// JSON on standard output.
    #[arg(long)]
    json: bool,
    /// IK at knots only, joints linear in time between them at the control rate --dt.
    #[arg(long)]
    micro_interpolation: bool,
    /// Knot period of --micro-interpolation (s).
    #[arg(long, requires = "micro_interpolation", conflicts_with = "tolerance")]
    knot_spacing: Option<f64>,
    /// Choose the knot period so that the position deviation stays within T (m).
    #[arg(long, requires = "micro_interpolation")]
    tolerance: Option<f64>,
    #[command(flatten)]
    names: JointNames,
    #[command(flatten)]
    check: CheckArgs,
}

fn parse_points(text: &str) -> Result<Vec<Vector3<f64>>, CliError> {
    text.split(';')
        .filter(|s| !s.trim().is_empty())
        .map(|p| {
            let v = parse_list("--points", p)?;
            if v.len() != 3 {
                return Err(CliError::Input(format!("--points: '{p}' is not x,y,z")));
            }
            Ok(Vector3::new(v[0], v[1], v[2]))
        })
        .collect()
}

fn rpy(what: &str, text: &str) -> Result<nalgebra::Rotation3<f64>, CliError> {
    let v = parse_list(what, text)?;
    if v.len() != 3 {
        return Err(CliError::Input(format!("{what}: expected roll,pitch,yaw")));
    }
    Ok(rpy_to_rotation(v[0], v[1], v[2]))
}

/// Runs `arkad path`.
pub fn run(a: Args) -> CliResult {
    if a.micro_interpolation && a.knot_spacing.is_none() && a.tolerance.is_none() {
        return Err(CliError::Input(
            "--micro-interpolation needs --knot-spacing S or --tolerance T".into(),
        ));
    }
    check_output_files([("--csv", a.csv.as_deref()), ("--svg", a.svg.as_deref())])?;
    if a.micro_interpolation && a.check.given() {
        return Err(CliError::Input(
            "--scene and --hull do not apply to --micro-interpolation".into(),
        ));
    }
    let loaded = if a.micro_interpolation {
        a.robot.load(false)?
    } else {
        a.robot.load_for_drawing(false)?
    };
    let model = loaded.model;
    let check = if a.micro_interpolation {
        SampleCheck::Nothing
    } else {
        SampleCheck::new(&model, &a.robot.robot, &a.check)?
    };
    let pts = parse_points(&a.points)?;
    let need = match a.kind {
        Kind::Line => None,
        Kind::Arc => Some(3),
        Kind::Spline => None,
    };
    if need.is_some_and(|n| pts.len() != n) || pts.len() < 2 {
        return Err(CliError::Input(format!(
            "--points: {:?} needs {} points, got {}",
            a.kind,
            need.map_or("at least 2".to_string(), |n| n.to_string()),
            pts.len()
        )));
    }
    let seed = match &a.seed {
        Some(s) => crate::args::parse_q(&model, "--seed", s, false)?,
        None => model.neutral().iter().copied().collect(),
    };
    let mut data = model.data();
    let r_start = match &a.rpy_start {
        Some(t) => rpy("--rpy-start", t)?,
        None => ee_pose(&model, &mut data, &seed)?.rotation,
    };
    let r_end = match &a.rpy_end {
        Some(t) => rpy("--rpy-end", t)?,
        None => r_start,
    };
    let orientation = OrientationInterp::new(r_start, r_end);
    match a.kind {
        Kind::Line if pts.len() == 2 => finish(
            &a,
            &model,
            &check,
            &seed,
            Line::new(pts[0], pts[1])?,
            orientation,
        ),
        Kind::Line => finish(
            &a,
            &model,
            &check,
            &seed,
            BlendedPolyline::new(&pts, a.blend)?,
            orientation,
        ),
        Kind::Arc => finish(
            &a,
            &model,
            &check,
            &seed,
            Arc::through(pts[0], pts[1], pts[2])?,
            orientation,
        ),
        Kind::Spline => finish(
            &a,
            &model,
            &check,
            &seed,
            SplinePath::through(&pts)?,
            orientation,
        ),
    }
}

fn finish(
    a: &Args,
    model: &arkad::Model,
    check: &SampleCheck,
    seed: &[f64],
    path: impl Path,
    orientation: OrientationInterp,
) -> CliResult {
    let kind = match a.law {
        LawArg::Topp => return topp_law(a, model, check, seed, &path, &orientation),
        LawArg::DoubleS => LawKind::DoubleS,
        LawArg::Trapezoid => LawKind::Trapezoidal,
        LawArg::Poly3 => LawKind::Cubic,
        LawArg::Poly5 => LawKind::Quintic,
        LawArg::Poly7 => LawKind::Septic,
    };
    let lim = Limits::new(
        a.vmax.unwrap_or(f64::INFINITY),
        a.amax.unwrap_or(f64::INFINITY),
        a.jmax.unwrap_or(f64::INFINITY),
    );
    let len = path.length();
    let law = synchronise(
        kind,
        &[Move::rest(0.0, len)],
        &[lim],
        SyncOptions {
            duration: a.duration,
            ..SyncOptions::default()
        },
    )?
    .laws
    .remove(0);
    let traj = CartesianTrajectory::new(path, law, orientation)?;
    if a.micro_interpolation {
        return micro(a, model, seed, &traj);
    }
    let duration = traj.law.duration();
    if a.dt > 0.0 && duration.is_finite() {
        // The library refuses more than 10⁷ samples too, but without naming the flag.
        check_cap(
            "--dt",
            format!("{} over {duration} s", a.dt),
            duration / a.dt,
            "samples",
            MAX_TIME_SAMPLES,
        )?;
    }
    let samples = traj.sample(a.dt)?;
    let joints = to_joint_space(model, &samples, seed)?;
    if let Some(p) = &a.csv {
        write_csv(p, &samples, &joints, a.names.headings(&model.dof_names()))?;
    }
    if let Some(p) = &a.svg {
        crate::render::path::plot(p, &samples)?;
    }
    let mut json = to_json(len, duration, &samples, &joints);
    let collision = check.report(&joints.q, |k| samples[k].t, &mut json)?;
    if a.json {
        a.names.apply(model, &mut json, &["q", "qd", "qdd"]);
        outln!("{json}")?;
    } else if a.csv.is_none() {
        outln!(
            "path length {len:.6} m, duration {duration:.6} s, {} samples, {} violations",
            samples.len(),
            joints.violations.len()
        )?;
        if let Some(line) = collision {
            outln!("{line}")?;
        }
        for v in joints.violations.iter().take(20) {
            let joint = v
                .joint
                .map_or(String::new(), |j| format!(" joint {}", j + 1));
            outln!(
                "  t = {:.4} s{joint}: {} {}",
                samples[v.sample].t,
                v.kind,
                v.detail
            )?;
        }
        if joints.violations.len() > 20 {
            outln!("  … {} more", joints.violations.len() - 20)?;
        }
    }
    let failed = joints.violations.iter().filter(|v| v.kind == "ik").count();
    if failed > 0 {
        return Err(CliError::NoSolution(format!(
            "IK did not converge at {failed} of {} samples",
            samples.len()
        )));
    }
    Ok(())
}

/// `--law topp`: `arkad traj topp` on the IK-mapped path (`commands/traj/topp.rs`).
fn topp_law(
    a: &Args,
    model: &arkad::Model,
    check: &SampleCheck,
    seed: &[f64],
    path: &impl Path,
    orientation: &OrientationInterp,
) -> CliResult {
    if a.amax.is_some() || a.jmax.is_some() || a.duration.is_some() || a.micro_interpolation {
        return Err(CliError::Input(
            "--law topp takes the model's joint limits and --vmax (end-effector speed) only, not --amax, --jmax, --duration or --micro-interpolation".into(),
        ));
    }
    let out = crate::commands::traj::topp::ToppOutput {
        dt: a.dt,
        json: a.json,
        csv: a.csv.clone(),
        svg: a.svg.clone(),
        names: a.names,
    };
    crate::commands::traj::topp::run_cartesian(
        (model, check),
        seed,
        (path, orientation),
        a.vmax,
        100,
        &out,
    )
}

fn row_rpy(s: &CartesianSample) -> [f64; 3] {
    rotation_to_rpy(&s.orientation.rotation).primary
}

fn to_json(
    len: f64,
    duration: f64,
    samples: &[CartesianSample],
    j: &JointPath,
) -> serde_json::Value {
    let v3 = |v: &Vector3<f64>| [v.x, v.y, v.z];
    let rows: Vec<_> = samples
        .iter()
        .enumerate()
        .map(|(i, s)| {
            json!({
                "t": s.t, "s": s.s[0], "sd": s.s[1], "sdd": s.s[2],
                "p": v3(&s.p), "v": v3(&s.v), "a": v3(&s.a),
                "rpy": row_rpy(s), "omega": v3(&s.orientation.omega),
                "frenet": {"t": v3(&s.frame.t), "n": v3(&s.frame.n), "b": v3(&s.frame.b), "defined": s.frame.frenet},
                "q": j.q[i], "qd": j.qd[i], "qdd": j.qdd[i],
            })
        })
        .collect();
    let violations: Vec<_> = j
        .violations
        .iter()
        .map(|v| json!({"t": samples[v.sample].t, "joint": v.joint.map(|k| k + 1), "kind": v.kind, "detail": v.detail}))
        .collect();
    json!({"length": len, "duration": duration, "samples": rows, "violations": violations})
}

/// The Cartesian samples and the joint trajectory, joint columns headed by `headings`.
fn write_csv(
    path: &PathBuf,
    samples: &[CartesianSample],
    j: &JointPath,
    headings: JointHeadings,
) -> CliResult {
    use std::io::Write;
    let err = |e: std::io::Error| CliError::Output(format!("{}: {e}", path.display()));
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).map_err(err)?);
    let mut header: Vec<String> =
        "t,s,sd,sdd,x,y,z,vx,vy,vz,roll,pitch,yaw,tx,ty,tz,nx,ny,nz,bx,by,bz"
            .split(',')
            .map(String::from)
            .collect();
    for prefix in ["q", "qd", "qdd"] {
        header.extend(headings.headings(prefix));
    }
    writeln!(w, "{}", header.join(",")).map_err(err)?;
    for (i, s) in samples.iter().enumerate() {
        let mut cells = vec![s.t, s.s[0], s.s[1], s.s[2]];
        for v in [s.p, s.v] {
            cells.extend(v.iter());
        }
        cells.extend(row_rpy(s));
        for v in [s.frame.t, s.frame.n, s.frame.b] {
            cells.extend(v.iter());
        }
        cells.extend(&j.q[i]);
        cells.extend(&j.qd[i]);
        cells.extend(&j.qdd[i]);
        let line: Vec<String> = cells.iter().map(f64::to_string).collect();
        writeln!(w, "{}", line.join(",")).map_err(err)?;
    }
    w.flush().map_err(err)?;
    Ok(())
}

/// `--micro-interpolation`: the interpolation at the given or chosen knot period, the sweep of
/// periods, and the report.
fn micro<P: Path, L: TimingLaw>(
    a: &Args,
    model: &arkad::Model,
    seed: &[f64],
    traj: &CartesianTrajectory<P, L>,
) -> CliResult {
    let duration = traj.law.duration();
    let (result, sweep, tolerance) = match (a.knot_spacing, a.tolerance) {
        (Some(h), None) => {
            let r = micro_interpolate(model, traj, seed, h, a.dt)?;
            let mut sweep = Vec::new();
            for k in (-3..=2).rev() {
                let hk = h * 2f64.powi(k);
                if hk < a.dt * (1.0 - 1e-12) || hk > duration * (1.0 + 1e-12) {
                    continue;
                }
                let rk = if k == 0 {
                    r.clone()
                } else {
                    micro_interpolate(model, traj, seed, hk, a.dt)?
                };
                sweep.push((hk, rk.max_position_deviation, rk.max_orientation_deviation));
            }
            (r, sweep, None)
        }
        (None, Some(t)) => {
            let c = spacing_for_tolerance(model, traj, seed, t, a.dt)?;
            (c.result, c.evaluations, Some((t, c.met)))
        }
        _ => unreachable!("checked in run; clap makes the two flags exclusive"),
    };
    if let Some(p) = &a.csv {
        write_micro_csv(p, &result, a.names.headings(&model.dof_names()))?;
    }
    let len = traj.path.length();
    if a.json {
        let sweep: Vec<_> = sweep
            .iter()
            .map(|&(h, p, o)| json!({"knot_spacing": h, "max_position_deviation": p, "max_orientation_deviation": o}))
            .collect();
        let mut v = json!({
            "length": len, "duration": duration, "control_dt": a.dt,
            "knot_spacing": result.knot_spacing, "knots": result.knot_t.len(),
            "max_position_deviation": result.max_position_deviation,
            "max_orientation_deviation": result.max_orientation_deviation,
            "knot_position_error": result.knot_position_error,
            "ik_failures": result.ik_failures.iter().map(|&k| result.knot_t[k]).collect::<Vec<_>>(),
            "sweep": sweep,
        });
        if let Some((t, met)) = tolerance {
            v["tolerance"] = json!(t);
            v["met"] = json!(met);
        }
        outln!("{v}")?;
    } else {
        outln!(
            "path length {len:.6} m, duration {duration:.6} s, control period {} s",
            a.dt
        )?;
        outln!(
            "{:>14} {:>16} {:>16} {:>8}",
            "knot period s",
            "max dev pos m",
            "max dev rot rad",
            "ratio"
        )?;
        let mut sorted = sweep.clone();
        sorted.sort_by(|x, y| y.0.total_cmp(&x.0));
        for (i, &(h, p, o)) in sorted.iter().enumerate() {
            let ratio = if i > 0 && p > 0.0 {
                format!("{:.2}", sorted[i - 1].1 / p)
            } else {
                String::new()
            };
            outln!("{h:>14.6} {p:>16.3e} {o:>16.3e} {ratio:>8}")?;
        }
        outln!(
            "knot period {:.6} s ({} knots): max deviation {:.3e} m, {:.3e} rad; knot IK error {:.1e} m",
            result.knot_spacing,
            result.knot_t.len(),
            result.max_position_deviation,
            result.max_orientation_deviation,
            result.knot_position_error
        )?;
        if let Some((t, met)) = tolerance {
            outln!(
                "tolerance {t:.3e} m: {}",
                if met { "met" } else { "not met" }
            )?;
        }
    }
    if !result.ik_failures.is_empty() {
        return Err(CliError::NoSolution(format!(
            "IK did not converge at {} of {} knots",
            result.ik_failures.len(),
            result.knot_t.len()
        )));
    }
    if let Some((t, false)) = tolerance {
        return Err(CliError::NoSolution(format!(
            "no knot period down to the control period {} s meets the tolerance {t} m",
            a.dt
        )));
    }
    Ok(())
}

/// The interpolated joints and their deviations, joint columns headed by `headings`.
fn write_micro_csv(path: &PathBuf, r: &MicroInterpolation, headings: JointHeadings) -> CliResult {
    use std::io::Write;
    let err = |e: std::io::Error| CliError::Output(format!("{}: {e}", path.display()));
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).map_err(err)?);
    let mut header = vec!["t".to_string()];
    header.extend(headings.headings("q"));
    header.push("position_deviation".into());
    header.push("orientation_deviation".into());
    writeln!(w, "{}", header.join(",")).map_err(err)?;
    for i in 0..r.t.len() {
        let mut cells = vec![r.t[i]];
        cells.extend(&r.q[i]);
        cells.push(r.position_deviation[i]);
        cells.push(r.orientation_deviation[i]);
        let line: Vec<String> = cells.iter().map(f64::to_string).collect();
        writeln!(w, "{}", line.join(",")).map_err(err)?;
    }
    w.flush().map_err(err)?;
    Ok(())
}
