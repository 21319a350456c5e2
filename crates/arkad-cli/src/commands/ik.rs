//! `arkad ik`: inverse kinematics of a pose, or of JSON lines with `--batch`.
//!
//! ```text
//! arkad ik ROBOT --pose x,y,z,roll,pitch,yaw | --matrix m11,…,m44 [--all]
//!          [--method auto|analytic|newton|transpose|dls|algebraic] [--seed q1,…] [--deg] [--json]
//!          [--timeout-ms MS]
//! arkad ik ROBOT [--ee FRAME] --batch [--all] [--method …]
//! arkad ik ROBOT … --collision-free [--scene FILE] [--hull]
//! arkad ik ROBOT … --secondary limits|manipulability|collision [--d0 M]
//! ```
//!
//! The pose's rotation is `Rz(yaw)·Ry(pitch)·Rx(roll)`; `--matrix` takes the 4 × 4 homogeneous
//! matrix row by row. Exit status 0 when the solve converged, 3 when it did not (the result is
//! printed all the same), 2 for bad input. In batch mode each line `{"pose": [[4×4]], "seed":
//! [...]}` (seed optional, radians and metres; a list, or an object keyed by joint name) gets one line `{"status", "q", "residual_pos",
//! "residual_rot", "iterations", "time_us"}` (with `--all` also `"solutions"`), a bad line
//! `{"error": "…"}` (also a line that is not UTF-8, or empty: see [`crate::stream`]); the exit
//! status is 0 whenever standard input could be read.
//!
//! `--method algebraic` solves a general 6R arm through its eigenvalue problem (every real
//! solution, up to 16, with `--all`); where the elimination degenerates (a spherical wrist,
//! three parallel axes) the status is `"degenerate"` (exit 3).
//!
//! `--collision-free` (with `--scene FILE` for obstacles and `--hull` for convex hulls of the
//! meshes) reads the model's collision geometry and accepts only collision-free solutions:
//! numeric restarts skip colliding ones, the analytic and algebraic solvers return the free
//! solution nearest the seed. The reply and every solution of `--all` then carry
//! `"collision": true|false` and `"collision_pair": ["link_a", "link_b"]` (the first colliding
//! pair, URDF names) or null. When every solution found collides the status is
//! `"in_collision"` (exit 3); also in `--batch`.
//!
//! `--secondary limits|manipulability|collision` pursues a secondary goal of a redundant arm
//! in the null space of the task once a numeric solution is found (`arkad::ik::SecondaryGoal`):
//! away from the joint limits, away from singularities, or away from collisions (the pairs
//! closer than `--d0` metres, default 0.05, pushed apart; reads the collision geometry, with
//! `--scene` and `--hull` as above).

use std::time::Instant;

use arkad::ik::{
    IkReport, IkSettings, IkSolution, IkSolver, LimitHandling, Method, OrientationError,
};
use arkad::spatial::{EulerKind, EulerSequence, Transform, TransformExt};
use arkad::Model;
use nalgebra::Matrix4;
use serde_json::{json, Value};

use std::sync::Arc;

use arkad::collision::{CollisionAvoidance, CollisionChecker, DEFAULT_ACTIVATION_DISTANCE};
use arkad::ik::SecondaryGoal;

use crate::args::{parse_list, parse_q, show_joint_value, RobotArgs};
use crate::commands::collision::{pair_json, CheckArgs};
use crate::output::{clean, print_json};
use crate::stream::{answer_lines, error_record, line_text};
use crate::{CliError, CliResult};

/// Options of `arkad ik`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Target pose x,y,z,roll,pitch,yaw (m, rad; degrees with --deg), R = Rz(yaw)·Ry(pitch)·Rx(roll).
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["matrix", "batch"])]
    pose: Option<String>,
    /// Target as the 16 entries m11,…,m44 of the homogeneous matrix, row by row.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "batch")]
    matrix: Option<String>,
    /// Print every solution: all analytic ones, or the distinct converged ones of the restarts.
    #[arg(long)]
    all: bool,
    /// auto (analytic when the structure allows, else dls), analytic, newton, transpose, dls or
    /// algebraic (every real solution of a general 6R arm).
    #[arg(long, default_value = "auto")]
    method: String,
    /// Seed configuration (default: the middle of the joint limits).
    #[arg(long, allow_hyphen_values = true)]
    seed: Option<String>,
    /// Angles of --pose, --seed and the printed q in degrees (revolute joints).
    #[arg(long)]
    deg: bool,
    /// Machine-readable output (the object of a batch line).
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    names: crate::joints::JointNames,
    /// Read JSON lines {"pose": [[…]], "seed": […]} from standard input.
    #[arg(long)]
    batch: bool,
    /// Orientation error of the numeric methods: log (rotation vector), quaternion, rpy or zyz.
    #[arg(long, default_value = "log")]
    error: String,
    /// Let the numeric methods leave the joint limits.
    #[arg(long)]
    no_limits: bool,
    /// Wall-clock limit per solve of the numeric methods (ms). By default there is none: the
    /// work is bounded by attempts and iterations, so the answer does not depend on the load.
    #[arg(long, value_name = "MS")]
    timeout_ms: Option<f64>,
    /// Accept only solutions free of self-collision (and of the --scene obstacles).
    #[arg(long)]
    collision_free: bool,
    /// Secondary goal of the numeric methods, pursued in the null space of the task: limits
    /// (centre of the joint ranges), manipulability or collision (keep pairs apart).
    #[arg(long, value_parser = ["limits", "manipulability", "collision"])]
    secondary: Option<String>,
    /// Activation distance of --secondary collision (m): closer pairs are pushed apart.
    #[arg(long)]
    d0: Option<f64>,
    #[command(flatten)]
    check: CheckArgs,
}

fn settings(args: &Args) -> Result<IkSettings, CliError> {
    let method: Method = args.method.parse()?;
    let mut s = IkSettings::with_method(method);
    s.numeric.orientation = match args.error.to_ascii_lowercase().as_str() {
        "log" | "rotation-vector" => OrientationError::RotationVector,
        "quaternion" => OrientationError::Quaternion,
        "rpy" => OrientationError::Euler(EulerSequence::Xyz, EulerKind::Extrinsic),
        "zyz" => OrientationError::Euler(EulerSequence::Zyz, EulerKind::Intrinsic),
        other => {
            return Err(CliError::Input(format!(
            "--error: unknown orientation error '{other}' (expected log, quaternion, rpy or zyz)"
        )))
        }
    };
    if args.no_limits {
        s.numeric.limits = LimitHandling::Ignore;
    }
    if let Some(ms) = args.timeout_ms {
        if !(ms.is_finite() && ms > 0.0) {
            return Err(CliError::Input(format!(
                "--timeout-ms must be positive, got {ms}"
            )));
        }
        s.budget.max_time = Some(std::time::Duration::from_secs_f64(ms * 1e-3));
    }
    Ok(s)
}

/// The target pose from --pose or --matrix.
fn target(args: &Args) -> Result<Transform, CliError> {
    match (&args.pose, &args.matrix) {
        (Some(p), None) => {
            let v = parse_list("--pose", p)?;
            let [x, y, z, r, pi, w]: [f64; 6] = v.clone().try_into().map_err(|_| {
                CliError::Input(format!("--pose: expected 6 values (x,y,z,roll,pitch,yaw), got {}", v.len()))
            })?;
            let k = if args.deg { std::f64::consts::PI / 180.0 } else { 1.0 };
            Ok(Transform::from_xyz_rpy([x, y, z], [r * k, pi * k, w * k]))
        }
        (None, Some(m)) => {
            let v = parse_list("--matrix", m)?;
            if v.len() != 16 {
                return Err(CliError::Input(format!(
                    "--matrix: expected 16 values (the 4×4 matrix row by row), got {}",
                    v.len()
                )));
            }
            Ok(Transform::try_from_matrix4(&Matrix4::from_row_slice(&v))?)
        }
        _ => Err(CliError::Input("give the target with --pose x,y,z,roll,pitch,yaw or --matrix m11,…,m44 (or use --batch)".into())),
    }
}

/// Runs the command.
pub fn run(args: Args) -> CliResult {
    if args.batch && args.deg {
        return Err(CliError::Input(
            "--deg does not apply to --batch (its JSON is in radians and metres)".into(),
        ));
    }
    if args.batch {
        args.robot.reject_stdin("ik --batch")?;
    }
    let avoid = args.secondary.as_deref() == Some("collision");
    let geometry = args.collision_free || avoid;
    if args.check.given() && !geometry {
        return Err(CliError::Input(
            "--scene and --hull apply with --collision-free or --secondary collision".into(),
        ));
    }
    if args.d0.is_some() && !avoid {
        return Err(CliError::Input(
            "--d0 applies with --secondary collision".into(),
        ));
    }
    let (model, checker) = if geometry {
        let model = args.robot.load_for_drawing(args.deg)?.model;
        let checker = args.check.checker(&model, &args.robot.robot)?;
        (model, Some(Arc::new(checker)))
    } else {
        (args.robot.load(args.deg)?.model, None)
    };
    let mut settings = settings(&args)?;
    settings.secondary = match args.secondary.as_deref() {
        None => None,
        Some("limits") => Some(SecondaryGoal::joint_limits()),
        Some("manipulability") => Some(SecondaryGoal::manipulability()),
        Some(_) => {
            let d0 = args.d0.unwrap_or(DEFAULT_ACTIVATION_DISTANCE);
            let checker = checker.clone().expect("read above for collision avoidance");
            let avoidance = CollisionAvoidance::new(checker, d0)
                .map_err(|e| CliError::Input(format!("--d0: {e}")))?;
            Some(SecondaryGoal::collision_avoidance(avoidance))
        }
    };
    let mut solver = IkSolver::new(&model, settings)?;
    if args.secondary.is_some() && matches!(solver.method(), Method::Analytic | Method::Algebraic) {
        return Err(CliError::Input(format!(
            "--secondary applies to the numeric methods (newton, transpose, dls), not to the {} solver of '{}'",
            solver.method(),
            model.name()
        )));
    }
    if args.collision_free {
        let c = checker.as_deref().expect("read above for --collision-free");
        solver.set_collision_checker(c)?;
    }
    if args.batch {
        return batch(&model, &mut solver, args.all, args.names.names);
    }
    let target = target(&args)?;
    let seed = args
        .seed
        .as_deref()
        .map(|s| parse_q(&model, "--seed", s, args.deg))
        .transpose()?;
    let started = Instant::now();
    let (report, solutions) = if args.all {
        let (r, s) = solver.solve_all(&target, seed.as_deref())?;
        (r, s.to_vec())
    } else {
        (solver.solve(&target, seed.as_deref())?, Vec::new())
    };
    let time_us = started.elapsed().as_secs_f64() * 1e6;
    let q = solver.q().to_vec();
    let checker = solver.collision_checker();
    if args.json {
        let mut v = reply(&report, &q, time_us, checker);
        if args.all {
            v["solutions"] = solutions_json(&solutions, checker);
        }
        if args.names.names {
            crate::joints::key_by_name(&model, &mut v, &["q"]);
        }
        print_json(&v)?;
    } else {
        print_text(&model, &solver, &report, &q, &solutions, args.all, args.deg)?;
    }
    if report.status.is_converged() {
        Ok(())
    } else if let (Some(c), Some(k)) = (checker, report.collision_pair) {
        let (a, b) = c.pair_names(k);
        Err(CliError::NoSolution(format!(
            "{}: every solution found collides (this one: {a} with {b})",
            report.status
        )))
    } else {
        Err(CliError::NoSolution(format!(
            "{} (residual {:.3e} m, {:.3e} rad)",
            report.status, report.residual_pos, report.residual_rot
        )))
    }
}

/// The JSON object of one solve (a batch line); with a collision checker also
/// `"collision"` and `"collision_pair"`.
fn reply(report: &IkReport, q: &[f64], time_us: f64, checker: Option<&CollisionChecker>) -> Value {
    let mut v = json!({
        "status": report.status.name(),
        "q": q,
        "residual_pos": report.residual_pos,
        "residual_rot": report.residual_rot,
        "iterations": report.iterations,
        "time_us": time_us,
    });
    mark(&mut v, checker, report.collision, report.collision_pair);
    v
}

/// `"collision": bool, "collision_pair": ["a", "b"] | null` into `v` when there is a checker.
fn mark(
    v: &mut Value,
    checker: Option<&CollisionChecker>,
    collision: Option<bool>,
    pair: Option<usize>,
) {
    if let (Some(c), Some(collides)) = (checker, collision) {
        v["collision"] = json!(collides);
        v["collision_pair"] = pair.map_or(Value::Null, |k| pair_json(c, k));
    }
}

fn solutions_json(solutions: &[IkSolution], checker: Option<&CollisionChecker>) -> Value {
    Value::Array(
        solutions
            .iter()
            .map(|s| {
                let mut v = json!({
                    "q": s.q.as_slice(),
                    "label": s.label,
                    "within_limits": s.within_limits,
                    "residual_pos": s.residual_pos,
                    "residual_rot": s.residual_rot,
                });
                mark(&mut v, checker, s.collision, s.collision_pair);
                v
            })
            .collect(),
    )
}

/// `"  free"` or `"  COLLISION a–b"` with a checker, empty without.
fn collision_text(
    checker: Option<&CollisionChecker>,
    collision: Option<bool>,
    pair: Option<usize>,
) -> String {
    match (checker, collision, pair) {
        (Some(c), Some(true), Some(k)) => {
            let (a, b) = c.pair_names(k);
            format!("  COLLISION {a}–{b}")
        }
        (Some(_), Some(_), _) => "  collision-free".into(),
        _ => String::new(),
    }
}

fn joints(model: &Model, q: &[f64], deg: bool) -> String {
    q.iter()
        .enumerate()
        .map(|(k, &v)| format!("{:>10.6}", clean(show_joint_value(model, k, v, deg))))
        .collect::<Vec<_>>()
        .join(" ")
}

fn print_text(
    model: &Model,
    solver: &IkSolver<'_>,
    report: &IkReport,
    q: &[f64],
    solutions: &[IkSolution],
    all: bool,
    deg: bool,
) -> CliResult {
    let method = match solver.analytic() {
        Some(a) => format!("analytic ({})", a.kind()),
        None if report.method == Method::Algebraic => {
            let out = solver.algebraic_solutions();
            let d = out.diagnostics();
            format!(
                "algebraic ({}; {} real roots, {} solutions, leading-matrix rcond {:.1e})",
                out.status(),
                d.real_roots,
                out.len(),
                d.leading_rcond
            )
        }
        None => format!(
            "{} ({} attempts, {} iterations)",
            report.method, report.attempts, report.iterations
        ),
    };
    let unit = if deg { "deg" } else { "rad" };
    outln!("{}: {method}, {}", model.name(), report.status)?;
    outln!("  q ({unit}/m) {}", joints(model, q, deg))?;
    let checker = solver.collision_checker();
    outln!(
        "  residual    {:.3e} m  {:.3e} rad{}{}{}{}",
        report.residual_pos,
        report.residual_rot,
        if report.label.is_empty() {
            String::new()
        } else {
            format!("  label {}", report.label)
        },
        if report.within_limits {
            "  within limits"
        } else {
            "  OUTSIDE limits"
        },
        if report.singular {
            "  singular (one of a continuum)"
        } else {
            ""
        },
        collision_text(checker, report.collision, report.collision_pair)
    )?;
    if all {
        outln!("  {} solutions:", solutions.len())?;
        outln!(
            "  {:>2}  {:<18} {:<7} {:>11} {:>11}  q ({unit}/m)",
            "#",
            "label",
            "limits",
            "res. m",
            "res. rad"
        )?;
        for (i, s) in solutions.iter().enumerate() {
            outln!(
                "  {:>2}  {:<18} {:<7} {:>11.3e} {:>11.3e}  {}{}{}",
                i + 1,
                s.label,
                if s.within_limits { "inside" } else { "outside" },
                s.residual_pos,
                s.residual_rot,
                joints(model, s.q.as_slice(), deg),
                if s.singular { "  (singular)" } else { "" },
                collision_text(checker, s.collision, s.collision_pair)
            )?;
        }
    }
    Ok(())
}

/// Reads a pose and optional seed from a batch line.
fn parse_line(model: &Model, line: &str) -> Result<(Transform, Option<Vec<f64>>), String> {
    let req: Value = serde_json::from_str(line).map_err(|e| format!("not a JSON object: {e}"))?;
    let req = req.as_object().ok_or("not a JSON object")?;
    let rows = req
        .get("pose")
        .ok_or("missing \"pose\"")?
        .as_array()
        .ok_or("\"pose\" must be a 4×4 list of lists")?;
    let mut m = Matrix4::zeros();
    if rows.len() != 4 {
        return Err(format!("\"pose\": expected 4 rows, got {}", rows.len()));
    }
    for (i, row) in rows.iter().enumerate() {
        let row = row
            .as_array()
            .ok_or("\"pose\" must be a 4×4 list of lists")?;
        if row.len() != 4 {
            return Err(format!(
                "\"pose\": row {i} has {} entries, expected 4",
                row.len()
            ));
        }
        for (j, v) in row.iter().enumerate() {
            m[(i, j)] = v.as_f64().ok_or("\"pose\" entries must be numbers")?;
        }
    }
    let pose = Transform::try_from_matrix4(&m).map_err(|e| e.to_string())?;
    let seed = match req.get("seed") {
        None | Some(Value::Null) => None,
        Some(v) => Some(crate::joints::joint_vector(model, "seed", v)?),
    };
    Ok((pose, seed))
}

fn batch(model: &Model, solver: &mut IkSolver<'_>, all: bool, names: bool) -> CliResult {
    answer_lines(std::io::stdin().lock(), std::io::stdout().lock(), |line| {
        let mut answer = answer_line(model, solver, line, all);
        if names {
            crate::joints::key_by_name(model, &mut answer, &["q"]);
        }
        answer
    })
}

/// The answer to one line of `--batch` (its bytes, without the end of line): the solve's
/// object (with `"solutions"` when `all`), or an error record.
pub fn answer_line(model: &Model, solver: &mut IkSolver<'_>, line: &[u8], all: bool) -> Value {
    let (pose, seed) = match line_text(line).and_then(|text| parse_line(model, text)) {
        Ok(request) => request,
        Err(e) => return error_record(e),
    };
    let started = Instant::now();
    let result = if all {
        solver
            .solve_all(&pose, seed.as_deref())
            .map(|(r, s)| (r, s.to_vec()))
    } else {
        solver
            .solve(&pose, seed.as_deref())
            .map(|r| (r, Vec::new()))
    };
    let time_us = started.elapsed().as_secs_f64() * 1e6;
    match result {
        Err(e) => error_record(e.to_string()),
        Ok((report, solutions)) => {
            let checker = solver.collision_checker();
            let mut v = reply(&report, solver.q(), time_us, checker);
            if all {
                v["solutions"] = solutions_json(&solutions, checker);
            }
            v
        }
    }
}
