//! `arkad bench`: ns per call of the library's hot paths on this machine.
//!
//! Method (the one `../shared/peers` uses for its peer figures): a pool of 1,000 random
//! configurations uniform within the joint limits (seeded), a warm-up, then `reps` timed loops
//! of `iters` calls cycling through the pool; the figure is the median loop's time per call.

use std::hint::black_box;
use std::time::Instant;

use arkad::kinematics::forward_kinematics;
use arkad::Model;
use rand::{Rng, SeedableRng};
use serde_json::{json, Map, Value};

use crate::args::RobotArgs;
use crate::output::print_json;
use crate::{CliError, CliResult};

/// Options of `arkad bench`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Calls per timed loop.
    #[arg(long, default_value_t = 100_000)]
    iters: usize,
    /// Timed loops; the median is reported.
    #[arg(long, default_value_t = 5)]
    reps: usize,
    /// Machine-readable output: {"robot": …, "ns_per_call": {"fk": …, …}}.
    #[arg(long)]
    json: bool,
}

const POOL: usize = 1000;

/// Random configurations within the limits (±π where a joint has none).
fn pool(model: &Model) -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let (lo, hi) = model.position_limits();
    (0..POOL)
        .map(|_| {
            (0..model.nq())
                .map(|k| {
                    let (a, b) = if lo[k].is_finite() && hi[k].is_finite() {
                        (lo[k], hi[k])
                    } else {
                        (-3.14159, 3.14159)
                    };
                    if a < b {
                        rng.random_range(a..b)
                    } else {
                        a
                    }
                })
                .collect()
        })
        .collect()
}

/// Median ns per call of `f` over the pool.
fn time(iters: usize, reps: usize, pool: &[Vec<f64>], mut f: impl FnMut(&[f64])) -> f64 {
    for q in pool.iter().cycle().take(iters.min(10_000)) {
        f(black_box(q));
    }
    let mut loops: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let start = Instant::now();
            for q in pool.iter().cycle().take(iters) {
                f(black_box(q));
            }
            start.elapsed().as_nanos() as f64 / iters as f64
        })
        .collect();
    loops.sort_by(f64::total_cmp);
    loops[loops.len() / 2]
}

/// Times each algorithm and prints the table or the JSON object.
pub fn run(args: Args) -> CliResult {
    if args.iters == 0 {
        return Err(CliError::Input("--iters must be at least 1".into()));
    }
    let model = args.robot.load(false)?.model;
    let pool = pool(&model);
    let mut data = model.data();
    let mut results: Vec<(&str, &str, f64)> = Vec::new();
    let fk = time(args.iters, args.reps, &pool, |q| {
        forward_kinematics(&model, &mut data, q).expect("pool configurations are valid");
        black_box(&data.world_from_joint);
    });
    results.push(("fk", "forward kinematics, all joint frames", fk));
    if args.json {
        let ns: Map<String, Value> = results
            .iter()
            .map(|(k, _, v)| (k.to_string(), json!(v)))
            .collect();
        return print_json(&json!({"robot": model.name(), "ns_per_call": ns}));
    }
    outln!(
        "{} ({} joints): median of {} loops of {} calls",
        model.name(),
        model.nq(),
        args.reps,
        args.iters
    )?;
    outln!("{:<10} {:>12}  what", "key", "ns/call")?;
    for (k, what, v) in results {
        outln!("{k:<10} {v:>12.1}  {what}")?;
    }
    Ok(())
}
