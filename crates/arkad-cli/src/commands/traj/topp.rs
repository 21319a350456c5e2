//! `arkad traj topp ROBOT --points pts.csv`: the time-optimal parameterisation of the joint
//! path through the points under the robot's velocity, acceleration and torque limits
//! (TOPP-RA, `arkad::trajectory::topp`), and `arkad path … --law topp`, the same on a
//! Cartesian path mapped to joints by IK.
//!
//! The points file has the header `q1,…,qn` or `q:NAME,…` (one column per joint, any order)
//! and optionally
//! an `s` column, strictly increasing (else `s_i = i/(n−1)`); the path is the natural cubic
//! spline in `s`. Output: a summary, JSON (`{"status": "ok" | "infeasible", "infeasible_at":
//! {"index", "s"} | null, "duration", "grid": {"s", "sd"}, "samples": [{"t", "q", "qd",
//! "qdd", "tau"}]}`) or CSV (`t,q1,…,qn,qd1,…,qdn,qdd1,…,qddn,tau1,…,taun`), an SVG plot of
//! q̇, q̈ and τ against their limits; `--names` heads the CSV's joint columns `q:NAME`, … and
//! keys the JSON's joint arrays by name. Infeasible: the status (JSON with `--json`), exit 3.
//!
//! When the model has collision geometry or `--scene FILE` is given, the samples are checked
//! for collisions as `arkad path` does (`commands/path.rs`): JSON `"collision_checked"` and
//! `"first_collision": {"t", "sample", "a", "b"} | null`, one line of text.
//!
//! Drives: unless `--rigid`, motor inertia enters m(s) and Coulomb friction the constant
//! term; viscous friction is bounded conservatively through the path velocity limit when
//! every joint has a velocity limit, and left out of the plan otherwise (it is in the sampled
//! torques either way).

use std::io::Write;
use std::path::{Path, PathBuf};

use arkad::dynamics::DynamicsOptions;
use arkad::ik::{IkSettings, IkSolver};
use arkad::io::JointHeadings;
use arkad::spatial::Transform;
use arkad::trajectory::topp::{
    sample, topp, JointPath, Parameterisation, ToppConstraints, ToppSample, ToppSettings,
    ToppStatus, ToppWorkspace, ViscousFriction,
};
use arkad::trajectory::{OrientationInterp, Path as CartesianPath};
use arkad::Model;
use nalgebra::Translation3;
use serde_json::{json, Value};

use super::per_joint;
use crate::args::RobotArgs;
use crate::commands::collision::{CheckArgs, SampleCheck};
use crate::joints::{read_joint_table, JointNames};
use crate::output::check_output_files;
use crate::render::topp::{plot, ToppLimits};
use crate::{CliError, CliResult};

/// Options of `arkad traj topp`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// CSV of waypoints: header q1,…,qn or q:NAME,… (any order), optionally an s column
    /// (strictly increasing).
    #[arg(long)]
    points: PathBuf,
    /// Grid intervals N (N + 1 uniform grid points).
    #[arg(long, default_value_t = 100)]
    grid: usize,
    /// Joint velocity limit: one value for every joint or one per joint (default: the model's).
    #[arg(long)]
    vmax: Option<String>,
    /// Joint acceleration limit (default: the model's).
    #[arg(long)]
    amax: Option<String>,
    /// Scale of the model's torque limits (1 = rated).
    #[arg(long, default_value_t = 1.0)]
    torque_scale: f64,
    /// Rigid bodies only: no motor inertia or friction in the torques.
    #[arg(long)]
    rigid: bool,
    #[command(flatten)]
    out: ToppOutput,
    #[command(flatten)]
    check: CheckArgs,
}

/// Output options of the TOPP commands.
#[derive(clap::Args, Clone)]
pub struct ToppOutput {
    /// Sampling step of the trajectory (s).
    #[arg(long, default_value_t = 0.001)]
    pub dt: f64,
    /// JSON on standard output.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Write the samples as CSV (t,q…,qd…,qdd…,tau…).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Plot velocity, acceleration and torque against their limits (SVG).
    #[arg(long)]
    pub svg: Option<PathBuf>,
    #[command(flatten)]
    pub names: JointNames,
}

impl ToppOutput {
    /// Checks, before any work, that the `--csv` and `--svg` files can be written (exit 2
    /// naming the flag and the path otherwise).
    pub fn check(&self) -> CliResult {
        check_output_files([
            ("--csv", self.csv.as_deref()),
            ("--svg", self.svg.as_deref()),
        ])
    }
}

/// Runs `arkad traj topp`.
pub fn run(a: Args) -> CliResult {
    a.out.check()?;
    let model = a.robot.load_for_drawing(false)?.model;
    let check = SampleCheck::new(&model, &a.robot.robot, &a.check)?;
    let (s, rows) = read_points(&a.points, &model.dof_names())?;
    let path = JointPath::through_waypoints(&rows, s.as_deref())?;
    let dynamics = if a.rigid {
        DynamicsOptions::RIGID
    } else {
        DynamicsOptions::FULL
    };
    let mut cons = ToppConstraints::from_model(&model, dynamics, a.torque_scale)
        .map_err(|e| CliError::Input(format!("--torque-scale: {e}")))?;
    let n = model.nq();
    if a.vmax.is_some() {
        cons.velocity = Some(per_joint("--vmax", a.vmax.as_deref(), n, 0.0)?);
    }
    if a.amax.is_some() {
        cons.acceleration = Some(per_joint("--amax", a.amax.as_deref(), n, 0.0)?);
    }
    solve_and_emit(&model, &check, &path, cons, a.grid, &a.out)
}

/// The waypoints of a points file: the path parameter of each (its `s` column, when there is
/// one) and the joint values of each.
type Waypoints = (Option<Vec<f64>>, Vec<Vec<f64>>);

/// Reads the waypoints of the joints `names`: the `s` column when there is one, and
/// `q1 … qn` (or `q:NAME`) per row.
fn read_points(path: &Path, names: &[&str]) -> Result<Waypoints, CliError> {
    let table = read_joint_table(path, names)?;
    let nq = names.len();
    let joints: Vec<String> = (1..=nq).map(|k| format!("q{k}")).collect();
    for name in table.header() {
        if name != "s" && !joints.contains(name) {
            return Err(table
                .header_error(format!(
                    "unexpected column '{name}' (the header is q1,…,q{nq} or q:NAME for each joint, optionally with s)"
                ))
                .into());
        }
    }
    let columns: Vec<usize> = joints
        .iter()
        .map(|j| table.column(j))
        .collect::<Result<_, _>>()?;
    if table.len() < 2 {
        return Err(table
            .header_error(format!(
                "{} waypoint(s), at least two are needed",
                table.len()
            ))
            .into());
    }
    let s_column = table.find("s");
    let mut s = Vec::with_capacity(table.len());
    let mut rows = Vec::with_capacity(table.len());
    for r in 0..table.len() {
        rows.push(table.values(r, &columns)?);
        if let Some(c) = s_column {
            let v = table.value(r, c)?;
            if let Some(&prev) = s.last() {
                if !(v > prev) {
                    return Err(table
                        .row_error(
                            r,
                            Some(c),
                            format!("column 's': {v} is not greater than the previous {prev}"),
                        )
                        .into());
                }
            }
            s.push(v);
        }
    }
    Ok((s_column.map(|_| s), rows))
}

/// The viscous-friction rule of the module docs, then the solve, the samples and the output.
fn solve_and_emit(
    model: &Model,
    check: &SampleCheck,
    path: &JointPath,
    mut cons: ToppConstraints,
    grid: usize,
    out: &ToppOutput,
) -> CliResult {
    if let Some(t) = cons.torque.as_mut() {
        t.viscous = ViscousFriction::BoundByVelocityLimit;
        let bounded = cons.ee_speed.is_some()
            || cons
                .velocity
                .as_ref()
                .is_some_and(|v| v.iter().all(|x| x.is_finite()));
        if !bounded {
            t.viscous = ViscousFriction::Omit;
        }
    }
    let dynamics = cons
        .torque
        .as_ref()
        .map_or(DynamicsOptions::FULL, |t| t.dynamics);
    let settings = ToppSettings {
        intervals: grid,
        ..ToppSettings::default()
    };
    let mut data = model.data();
    let mut ws = ToppWorkspace::new(model, grid.max(1));
    let p = topp(model, &mut data, path, &cons, &settings, &mut ws)
        .map_err(|e| CliError::Input(format!("{e}")))?;
    if let ToppStatus::Infeasible { index, s, cause } = p.status {
        if out.json {
            let mut json = to_json(&p, &[]);
            check.report::<Vec<f64>>(&[], |_| 0.0, &mut json)?;
            out.names.apply(model, &mut json, &JOINT_KEYS);
            outln!("{json}")?;
        } else {
            outln!("status infeasible at grid point {index} (s = {s}): {cause:?}")?;
        }
        return Err(CliError::NoSolution(format!(
            "no time-optimal parameterisation: infeasible at grid point {index} (s = {s}, {cause:?})"
        )));
    }
    let samples = sample(model, &mut data, path, &p, out.dt, &dynamics)
        .map_err(|e| CliError::Input(format!("--dt: {e}")))?;
    let limits = ToppLimits {
        velocity: cons.velocity.as_deref(),
        acceleration: cons.acceleration.as_deref(),
        torque: cons.torque.as_ref().map(|t| t.limits.as_slice()),
    };
    if let Some(file) = &out.svg {
        plot(file, &samples, &limits)?;
    }
    if let Some(file) = &out.csv {
        write_csv(file, out.names.headings(&model.dof_names()), &samples)?;
    }
    let mut json = to_json(&p, &samples);
    let q: Vec<&[f64]> = samples.iter().map(|s| s.q.as_slice()).collect();
    let collision = check.report(&q, |k| samples[k].t, &mut json)?;
    if out.json {
        out.names.apply(model, &mut json, &JOINT_KEYS);
        outln!("{json}")?;
    } else if out.csv.is_none() {
        summary(&p, &samples, &limits, grid)?;
        if let Some(line) = collision {
            outln!("{line}")?;
        }
    }
    Ok(())
}

/// The JSON of the module docs.
pub fn to_json(p: &Parameterisation, samples: &[ToppSample]) -> Value {
    let (status, at) = match p.status {
        ToppStatus::Ok => ("ok", Value::Null),
        ToppStatus::Infeasible { index, s, .. } => ("infeasible", json!({"index": index, "s": s})),
    };
    let rows: Vec<Value> = samples
        .iter()
        .map(|s| json!({"t": s.t, "q": s.q, "qd": s.qd, "qdd": s.qdd, "tau": s.tau}))
        .collect();
    json!({
        "status": status,
        "infeasible_at": at,
        "duration": p.duration,
        "grid": {"s": p.s, "sd": p.sd},
        "samples": rows,
    })
}

/// The joint arrays of the JSON samples, keyed by name with `--names`.
const JOINT_KEYS: [&str; 4] = ["q", "qd", "qdd", "tau"];

/// `t,q1,…,qn,qd1,…,qdn,qdd1,…,qddn,tau1,…,taun` (joint columns headed by `headings`), one
/// row per sample.
fn write_csv(file: &Path, headings: JointHeadings, samples: &[ToppSample]) -> CliResult {
    let fail = |e: std::io::Error| CliError::Output(format!("{}: {e}", file.display()));
    let mut w = std::io::BufWriter::new(std::fs::File::create(file).map_err(fail)?);
    let mut header = vec!["t".to_string()];
    for prefix in JOINT_KEYS {
        header.extend(headings.headings(prefix));
    }
    writeln!(w, "{}", header.join(",")).map_err(fail)?;
    for s in samples {
        let cells: Vec<String> = std::iter::once(&s.t)
            .chain(&s.q)
            .chain(&s.qd)
            .chain(&s.qdd)
            .chain(&s.tau)
            .map(|v| v.to_string())
            .collect();
        writeln!(w, "{}", cells.join(",")).map_err(fail)?;
    }
    w.flush().map_err(fail)
}

/// The duration and, per joint, the peaks of |q̇|, |q̈|, |τ| as fractions of their limits.
fn summary(
    p: &Parameterisation,
    samples: &[ToppSample],
    limits: &ToppLimits,
    grid: usize,
) -> CliResult {
    outln!(
        "status ok, duration {:.9} s, {grid} grid intervals, {} samples",
        p.duration.unwrap_or(0.0),
        samples.len()
    )?;
    outln!(
        "{:>5} {:>12} {:>12} {:>12}   peak / limit",
        "joint",
        "|q̇|",
        "|q̈|",
        "|τ|"
    )?;
    let n = samples.first().map_or(0, |s| s.q.len());
    for k in 0..n {
        let ratio = |pick: fn(&ToppSample) -> &[f64], lim: Option<&[f64]>| {
            let peak = samples.iter().map(|s| pick(s)[k].abs()).fold(0.0, f64::max);
            match lim.map(|l| l[k]) {
                Some(l) if l.is_finite() => format!("{:.4}", peak / l),
                _ => format!("{peak:.4e}"),
            }
        };
        outln!(
            "{:>5} {:>12} {:>12} {:>12}",
            k + 1,
            ratio(|s| &s.qd, limits.velocity),
            ratio(|s| &s.qdd, limits.acceleration),
            ratio(|s| &s.tau, limits.torque)
        )?;
    }
    Ok(())
}

/// `arkad path … --law topp`: IK at `grid + 1` points uniform in arc length (seeded with
/// `seed`, then with the previous solution), the natural spline through them in
/// `s = σ/length`, then TOPP under the model's joint limits and, with `ee_speed`, the
/// end-effector speed limit (m/s). Exit 3 when an IK point fails or the path is infeasible;
/// the samples are checked for collisions by `check`.
pub fn run_cartesian<P: CartesianPath>(
    (model, check): (&Model, &SampleCheck),
    seed: &[f64],
    (path, orientation): (&P, &OrientationInterp),
    ee_speed: Option<f64>,
    grid: usize,
    out: &ToppOutput,
) -> CliResult {
    if grid == 0 {
        return Err(CliError::Input("--grid: must be at least 1".into()));
    }
    let len = path.length();
    let mut solver = IkSolver::new(model, IkSettings::default())?;
    let mut prev = seed.to_vec();
    let mut rows = Vec::with_capacity(grid + 1);
    for k in 0..=grid {
        let sigma = len * k as f64 / grid as f64;
        let target = Transform::from_parts(
            Translation3::from(path.at(sigma).p),
            orientation.at(sigma / len, 0.0, 0.0).rotation,
        );
        let report = solver.solve(&target, Some(&prev))?;
        if report.status != arkad::ik::IkStatus::Converged {
            return Err(CliError::NoSolution(format!(
                "IK did not converge at arc length {sigma:.6} m ({})",
                report.status.name()
            )));
        }
        prev = solver.q().to_vec();
        rows.push(prev.clone());
    }
    let joint_path = JointPath::through_waypoints(&rows, None)?;
    let mut cons = ToppConstraints::from_model(model, DynamicsOptions::FULL, 1.0)?;
    cons.ee_speed = ee_speed;
    solve_and_emit(model, check, &joint_path, cons, grid, out)
}
