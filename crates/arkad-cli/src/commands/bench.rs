//! `arkad bench`: ns per call of the library's hot paths on this machine, with the peer
//! figures beside them; the timing itself is in [`crate::bench`].

use arkad::ik::{AnalyticSolver, Method};
use serde_json::{json, Map, Value};

use crate::args::{check_cap, RobotArgs, MAX_TIMED_CALLS};
use crate::bench::serial::{measure, pinocchio_ns, Timings};
use crate::bench::{ik, parallel, topp, trajectory};
use crate::output::print_json;
use crate::{CliError, CliResult};

/// IK targets of the solve-rate statistics: at most this many (up to some minutes of solves
/// per method).
const MAX_IK_TARGETS: f64 = 1e6;

/// Options of `arkad bench`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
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
    if let Some(b) = arkad::parallel::robots::find(&args.robot.robot) {
        return run_parallel(b.name, args.iters, args.reps, args.json);
    }
    let model = args.robot.load(false)?.model;
    let Timings {
        mut results,
        has_dynamics,
    } = measure(&model, args.iters, args.reps)?;
    // The collision entries, for a robot whose description has collision geometry.
    if model.geometry().iter().any(|g| !g.collisions.is_empty()) {
        let checker = super::collision::build_checker(
            &model,
            &args.robot.robot,
            None,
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
        let mut v = json!({"robot": model.name(), "ns_per_call": ns, "pinocchio": peer, "trajectory": traj});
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
        "pinocchio",
        "ratio"
    )?;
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
