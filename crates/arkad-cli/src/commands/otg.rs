//! `arkad otg`: time-optimal jerk-limited state-to-state motion (the Ruckig problem).
//! `--batch` reads JSON lines `{"current": {"position", "velocity", "acceleration"}, "target":
//! {…}, "max_velocity", "max_acceleration", "max_jerk"}` and an optional `"minimum_duration"` (a
//! missing velocity or acceleration is zero) and writes one line per input: `{"duration": …}` (plus `"samples"` with `--dt`) or
//! `{"error": …}`. `--input FILE` solves one case.

use std::io::{BufRead, Write};
use std::path::PathBuf;

use arkad::trajectory::otg::{KinematicState, Otg, OtgInput, OtgStatus, OtgTrajectory};
use arkad::trajectory::sample;
use arkad::trajectory::Limits;
use serde::Deserialize;
use serde_json::{json, Value};

use crate::commands::traj::samples_json;
use crate::render;
use crate::{CliError, CliResult};

/// Options of `arkad otg`.
#[derive(clap::Args)]
pub struct Args {
    /// JSON lines on standard input, one JSON line out per line.
    #[arg(long, conflicts_with = "input")]
    batch: bool,
    /// One case as a JSON file.
    #[arg(long)]
    input: Option<PathBuf>,
    /// Add samples every dt seconds to the output.
    #[arg(long)]
    dt: Option<f64>,
    /// Plot the trajectory (with --input).
    #[arg(long, requires = "input")]
    svg: Option<PathBuf>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateJson {
    position: Vec<f64>,
    velocity: Option<Vec<f64>>,
    acceleration: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseJson {
    current: StateJson,
    target: StateJson,
    max_velocity: Vec<f64>,
    max_acceleration: Vec<f64>,
    max_jerk: Vec<f64>,
    minimum_duration: Option<f64>,
}

fn state(s: StateJson) -> KinematicState {
    let n = s.position.len();
    KinematicState {
        velocity: s.velocity.unwrap_or_else(|| vec![0.0; n]),
        acceleration: s.acceleration.unwrap_or_else(|| vec![0.0; n]),
        position: s.position,
    }
}

fn parse(text: &str) -> Result<OtgInput, String> {
    let c: CaseJson = serde_json::from_str(text).map_err(|e| format!("bad input: {e}"))?;
    Ok(OtgInput {
        current: state(c.current),
        target: state(c.target),
        max_velocity: c.max_velocity,
        max_acceleration: c.max_acceleration,
        max_jerk: c.max_jerk,
        minimum_duration: c.minimum_duration,
    })
}

/// Solves one case: the trajectory, or an error line (`Err(true)` for a solver failure).
fn solve(input: &OtgInput) -> Result<OtgTrajectory, (bool, String)> {
    let n = input.dofs();
    let mut otg = Otg::new(n);
    let mut traj = OtgTrajectory::new(n);
    match otg.calculate(input, &mut traj) {
        Ok(OtgStatus::Solved) => Ok(traj),
        Ok(OtgStatus::Failed { joint }) => Err((
            true,
            format!("joint {}: no profile found (numerical failure)", joint + 1),
        )),
        Err(e) => Err((false, e.to_string())),
    }
}

fn reply(traj: &OtgTrajectory, dt: Option<f64>) -> Result<Value, String> {
    match dt {
        None => Ok(json!({ "duration": traj.duration })),
        Some(dt) => {
            let s = sample(traj, dt).map_err(|e| e.to_string())?;
            Ok(samples_json(traj.duration, &s))
        }
    }
}

/// Runs `arkad otg`.
pub fn run(args: Args) -> CliResult {
    if let Some(path) = &args.input {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
        let input =
            parse(&text).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
        let traj = solve(&input).map_err(|(failed, m)| {
            if failed {
                CliError::NoSolution(m)
            } else {
                CliError::Input(m)
            }
        })?;
        if let Some(svg) = &args.svg {
            let s = sample(&traj, args.dt.unwrap_or(traj.duration.max(1e-9) / 1000.0))?;
            let limits: Vec<Limits> = (0..input.dofs())
                .map(|k| {
                    Limits::new(
                        input.max_velocity[k],
                        input.max_acceleration[k],
                        input.max_jerk[k],
                    )
                })
                .collect();
            render::traj::plot(svg, &s, Some(&limits))?;
        }
        let v = reply(&traj, args.dt).map_err(CliError::Input)?;
        return outln!("{v}");
    }
    if !args.batch {
        return Err(CliError::Input(
            "give --batch (JSON lines on standard input) or --input FILE".into(),
        ));
    }
    let stdin = std::io::stdin();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for line in stdin.lock().lines() {
        let line = line.map_err(|e| CliError::Input(format!("reading standard input: {e}")))?;
        if line.trim().is_empty() {
            continue;
        }
        let v = parse(&line)
            .and_then(|input| {
                let traj = solve(&input).map_err(|(_, m)| m)?;
                reply(&traj, args.dt)
            })
            .unwrap_or_else(|e| json!({ "error": e }));
        serde_json::to_writer(&mut out, &v).map_err(|e| CliError::Output(e.to_string()))?;
        writeln!(out)?;
    }
    out.flush()?;
    Ok(())
}
