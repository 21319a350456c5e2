//! `arkad bench`: ns per call of the library's hot paths on this machine, with the peer
//! figures beside them; the timing itself is in [`crate::bench`].

use std::path::PathBuf;

use arkad::ik::{AnalyticSolver, Method};
use serde_json::{json, Map, Value};

use crate::args::{check_cap, RobotArgs, MAX_TIMED_CALLS};
use crate::bench::serial::{measure, pinocchio_ns, Timings};
use crate::bench::{ik, otg, parallel, topp, trajectory};
use crate::output::print_json;
use crate::{CliError, CliResult};

/// What the Pinocchio column is: figures stored from one earlier run, so its ratio drifts with
/// this machine's load; same-run ratios come from the script it names.
const PINOCCHIO_SOURCE: &str = "a stored reference run (tests/data/peers/README.md), not timed now: for same-run ratios run tools/bench/vs_pinocchio.sh";

/// IK targets of the solve-rate statistics: at most this many (up to some minutes of solves
/// per method).
const MAX_IK_TARGETS: f64 = 1e6;

/// Options of `arkad bench`.
#[derive(clap::Args)]
pub struct Args {
    /// A built-in robot name (see `arkad robots`), a .urdf file or a .toml file; not needed
    /// with --otg-problems or --only.
    #[arg(required_unless_present_any = ["otg_problems", "only"])]
    robot: Option<String>,
    /// End-effector frame (URDF models): the chain from the root to it is the model.
    #[arg(long)]
    ee: Option<String>,
    /// Tool transform after the end-effector frame: x,y,z,roll,pitch,yaw (m, rad).
    #[arg(long, allow_hyphen_values = true)]
    tool: Option<String>,
    /// Point-mass payload at the tool frame: m,cx,cy,cz (kg, m in the tool frame).
    #[arg(long, allow_hyphen_values = true)]
    payload: Option<String>,
    /// Gravity in the world frame: gx,gy,gz (m/s²).
    #[arg(long, allow_hyphen_values = true)]
    gravity: Option<String>,
    /// A xacro argument NAME=VALUE for `$(arg NAME)` (repeatable; xacro robots only).
    #[arg(long = "xacro-arg", value_name = "NAME=VALUE")]
    pub xacro_arg: Vec<String>,
    /// Where package NAME is: resolves package://NAME/… URIs (repeatable; as every command).
    #[arg(long = "package-path", value_name = "NAME=DIR")]
    pub package_path: Vec<String>,
    /// The SRDF; by default srdf/NAME.srdf beside the description's urdf/ folder.
    #[arg(long)]
    pub srdf: Option<std::path::PathBuf>,
    /// A planning group of the SRDF whose tip is the end effector (instead of --ee).
    #[arg(long, conflicts_with = "ee")]
    pub group: Option<String>,
    /// Calls per timed loop (--iters × --reps at most 10⁸).
    #[arg(long, default_value_t = 100_000)]
    iters: usize,
    /// Timed loops; the median is reported.
    #[arg(long, default_value_t = 5)]
    reps: usize,
    /// IK targets for the solve-rate statistics (0 to skip them; at most 10⁶).
    #[arg(long, default_value_t = 10_000)]
    ik_targets: usize,
    /// Machine-readable output: {"robot": …, "ns_per_call": {"fk": …, …}, …, "topp": {…}}.
    #[arg(long)]
    json: bool,
    /// Time only this entry: `topp` (the time-optimal parameterisation; JSON
    /// {"topp": {"ns_per_call", "case"}}, `case` the paths and limits timed).
    #[arg(long, value_parser = ["topp"])]
    only: Option<String>,
    /// Time the OTG on the problems of FILE (repeatable), the files Ruckig's peer harness
    /// writes (`tests/data/peers/README.md`): per file the median over --reps passes of the
    /// mean ns per calculate. JSON {"otg_problems": [{"file", "problems", "ns_per_call"}]}.
    #[arg(long, value_name = "FILE")]
    otg_problems: Vec<PathBuf>,
}

/// Times each algorithm and prints the table or the JSON object.
pub fn run(args: Args) -> CliResult {
    if args.iters == 0 {
        return Err(CliError::Input("--iters must be at least 1".into()));
    }
    check_cap(
        "--iters",
        format!("{} (with --reps {})", args.iters, args.reps),
        args.iters as f64 * args.reps as f64,
        "timed calls per entry",
        MAX_TIMED_CALLS,
    )?;
    check_cap(
        "--ik-targets",
        args.ik_targets,
        args.ik_targets as f64,
        "IK targets",
        MAX_IK_TARGETS,
    )?;
    if args.only.is_some() {
        return run_topp(args.iters, args.reps, args.json, true);
    }
    let Some(name) = args.robot.clone() else {
        if args.otg_problems.is_empty() {
            return Err(CliError::Input(
                "give ROBOT, or --otg-problems FILE to time the OTG alone".into(),
            ));
        }
        return run_otg_problems(&args.otg_problems, args.reps, args.json);
    };
    let robot = RobotArgs {
        robot: name,
        xacro_arg: args.xacro_arg.clone(),
        ee: args.ee.clone(),
        tool: args.tool.clone(),
        payload: args.payload.clone(),
        gravity: args.gravity.clone(),
        package_path: args.package_path.clone(),
        srdf: args.srdf.clone(),
        group: args.group.clone(),
    };
    if !args.otg_problems.is_empty() {
        return Err(CliError::Input(
            "--otg-problems is timed alone: give it without ROBOT".into(),
        ));
    }
    if let Some(b) = arkad::parallel::robots::find(&robot.robot) {
        return run_parallel(b.name, args.iters, args.reps, args.json);
    }
    let model = robot.load(false)?.model;
    let Timings {
        mut results,
        has_dynamics,
    } = measure(&model, args.iters, args.reps)?;
    // The collision entries, for a robot whose description has collision geometry and whose
    // collision meshes were read (a built-in robot names mesh files it does not ship).
    let has_collisions = model.geometry().iter().any(|g| !g.collisions.is_empty());
    let with_meshes = match has_collisions {
        true => Some(robot.load_for_drawing(false)?.model),
        false => None,
    };
    if let Some(with_meshes) = with_meshes.filter(super::collision::has_checkable_geometry) {
        let checker = super::collision::build_checker(
            &with_meshes,
            &robot.robot,
            None,
            arkad::collision::MeshMode::Exact,
        )?;
        results.extend(crate::bench::collision::measure(
            &checker, args.iters, args.reps,
        ));
    }
    let mut ik_stats = Vec::new();
    if args.ik_targets > 0 {
        let configurations = ik::configurations(&model, args.ik_targets, 3);
        let targets = ik::targets(&model, &configurations)?;
        ik_stats.push(ik::stats(&model, &targets, Method::Dls)?);
        if AnalyticSolver::detect(&model).is_some() {
            ik_stats.push(ik::stats(&model, &targets, Method::Analytic)?);
        }
        if results.iter().any(|r| r.0 == "ik_algebraic") {
            ik_stats.push(ik::stats(&model, &targets, Method::Algebraic)?);
        }
    }
    let ik_peers = ik::peers(model.name());
    if args.json {
        let ns: Map<String, Value> = results
            .iter()
            .map(|(k, _, v)| (k.to_string(), json!(v)))
            .collect();
        let peer: Map<String, Value> = results
            .iter()
            .filter_map(|(k, _, v)| {
                pinocchio_ns(model.name(), k)
                    .map(|p| (k.to_string(), json!({"ns_per_call": p, "ratio": v / p})))
            })
            .collect();
        let traj: Map<String, Value> = trajectory::results(args.iters, args.reps)
            .iter()
            .map(|(k, _, v, p)| {
                let peer = p.map(|p| json!({"ns_per_call": p, "ratio": v / p}));
                (k.to_string(), json!({"ns_per_call": v, "ruckig": peer}))
            })
            .collect();
        let mut v = json!({"robot": model.name(), "ns_per_call": ns, "pinocchio": peer, "pinocchio_source": PINOCCHIO_SOURCE, "trajectory": traj});
        if !ik_stats.is_empty() {
            v["ik"] = Value::Array(ik_stats.iter().map(|s| s.to_json()).collect());
        }
        if let Some((_, p)) = ik_peers {
            v["ik_peers"] = p;
        }
        let (ns, case) = topp::measure(args.iters, args.reps)?;
        v["topp"] = json!({"ns_per_call": ns, "case": case});
        return print_json(&v);
    }
    outln!(
        "{} ({} joints): median of {} loops of {} calls",
        model.name(),
        model.nq(),
        args.reps,
        args.iters
    )?;
    outln!(
        "{:<16} {:>10} {:>10} {:>7}  what",
        "key",
        "ns/call",
        "pinocchio†",
        "ratio†"
    )?;
    if results
        .iter()
        .any(|(k, _, _)| pinocchio_ns(model.name(), k).is_some())
    {
        outln!("† pinocchio: {PINOCCHIO_SOURCE}")?;
    }
    if !has_dynamics {
        outln!("(no dynamics entries: the model has no inertia, so M is singular)")?;
    }
    for (k, what, v) in results {
        let (peer, ratio) = match pinocchio_ns(model.name(), k) {
            Some(p) => (format!("{p:.0}"), format!("{:.2}", v / p)),
            None => ("-".into(), "-".into()),
        };
        outln!("{k:<16} {v:>10.1} {peer:>10} {ratio:>7}  {what}")?;
    }
    if !ik_stats.is_empty() {
        outln!("IK from the middle of the limits to the poses of random configurations within them, limits enforced; solved = FK residual < 1e-6 m and 1e-6 rad, inside the limits:")?;
    }
    for s in &ik_stats {
        outln!("{}", s.to_text())?;
    }
    if let Some((lines, _)) = ik_peers {
        for l in lines {
            outln!("{l}")?;
        }
    }
    outln!(
        "{:<16} {:>10} {:>10} {:>7}  what (robot-independent)",
        "key",
        "ns/call",
        "ruckig",
        "ratio"
    )?;
    for (k, what, v, p) in trajectory::results(args.iters, args.reps) {
        let (peer, ratio) = match p {
            Some(p) => (format!("{p:.0}"), format!("{:.2}", v / p)),
            None => ("-".into(), "-".into()),
        };
        outln!("{k:<16} {v:>10.1} {peer:>10} {ratio:>7}  {what}")?;
    }
    run_topp(args.iters, args.reps, false, false)
}

/// The `topp` entry alone (`--only topp`, JSON or a line) or as the last line of the table.
fn run_topp(iters: usize, reps: usize, json_out: bool, alone: bool) -> CliResult {
    let (ns, case) = topp::measure(iters, reps)?;
    if json_out {
        return print_json(&json!({"topp": {"ns_per_call": ns, "case": case}}));
    }
    if alone {
        outln!("median of {reps} loops of {} calls", iters.min(2_000))?;
    }
    outln!(
        "{:<16} {ns:>10.1} {:>10} {:>7}  TOPP-RA, panda 7 joints, N = {}, velocity, acceleration and {} % torque limits",
        "topp",
        "-",
        "-",
        topp::GRID,
        topp::TORQUE_SCALE * 100.0
    )?;
    Ok(())
}

/// `--otg-problems`: each file timed in turn (see [`otg::time_file`]), a table or the JSON
/// object `{"otg_problems": [{"file", "problems", "ns_per_call"}]}`.
fn run_otg_problems(files: &[PathBuf], reps: usize, json_out: bool) -> CliResult {
    let mut rows = Vec::with_capacity(files.len());
    for f in files {
        rows.push(otg::time_file(f, reps).map_err(CliError::Input)?);
    }
    if json_out {
        let list: Vec<Value> = rows
            .iter()
            .map(|r| json!({"file": r.file, "problems": r.problems, "ns_per_call": r.ns_per_call}))
            .collect();
        return print_json(&json!({ "otg_problems": list }));
    }
    outln!("OTG calculate: median of {reps} passes over each file, mean ns per call")?;
    outln!("{:>10} {:>9} {:>5}  file", "ns/call", "problems", "dofs")?;
    for r in &rows {
        outln!(
            "{:>10.1} {:>9} {:>5}  {}",
            r.ns_per_call,
            r.problems,
            r.dofs,
            r.file
        )?;
    }
    Ok(())
}

/// Times the algorithms of the built-in parallel robot `name` and prints them.
fn run_parallel(name: &str, iters: usize, reps: usize, json_out: bool) -> CliResult {
    let results = parallel::measure(name, iters, reps)?;
    if json_out {
        let ns: Map<String, Value> = results
            .iter()
            .map(|(k, _, v)| (k.to_string(), json!(v)))
            .collect();
        return print_json(&json!({"robot": name, "ns_per_call": ns}));
    }
    outln!("{name}: median of {reps} loops of {iters} calls")?;
    outln!("{:<18} {:>14}  what", "key", "ns/call")?;
    for (k, what, v) in results {
        outln!("{k:<18} {v:>14.1}  {what}")?;
    }
    Ok(())
}
