//! `arkad otg`: time-optimal jerk-limited state-to-state motion (the Ruckig problem).
//! `--batch` reads JSON lines `{"current": {"position", "velocity", "acceleration"}, "target":
//! {…}, "max_velocity", "max_acceleration", "max_jerk"}` and optional `"minimum_duration"`,
//! `"synchronization": "time" | "phase" | "none"` (default "time"), `"control_interface":
//! "position" | "velocity"` (default "position"; with "velocity" the target position may be
//! left out) and `"enabled": [bool, …]` (default all true); a missing velocity or acceleration
//! is zero. It writes one line per input: `{"duration": …}` (plus `"samples"` with `--dt`) or
//! `{"error": …}` (also a line that is not UTF-8, or empty: see [`crate::stream`]).
//! `--input FILE` solves one case.

use std::path::PathBuf;

use arkad::trajectory::otg::{
    ControlInterface, KinematicState, Otg, OtgInput, OtgStatus, OtgTrajectory, Synchronization,
};
use arkad::trajectory::sample;
use arkad::trajectory::Limits;
use serde::Deserialize;
use serde_json::{json, Value};

use crate::args::{over_cap, MAX_TIME_SAMPLES};
use crate::commands::traj::samples_json;
use crate::output::check_output_files;
use crate::render;
use crate::stream::{answer_lines, error_record, line_text};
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
    /// Add samples every dt seconds to the output (at most 10⁷ over the duration).
    #[arg(long)]
    dt: Option<f64>,
    /// Plot the trajectory (with --input).
    #[arg(long, requires = "input")]
    svg: Option<PathBuf>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateJson {
    position: Option<Vec<f64>>,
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
    #[serde(default)]
    synchronization: SyncJson,
    #[serde(default)]
    control_interface: InterfaceJson,
    enabled: Option<Vec<bool>>,
}

/// `"synchronization"`.
#[derive(Deserialize, Default, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum SyncJson {
    #[default]
    Time,
    Phase,
    None,
}

/// `"control_interface"`.
#[derive(Deserialize, Default, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum InterfaceJson {
    #[default]
    Position,
    Velocity,
}

/// The state; a missing position is `fill` (the current positions, for a velocity target).
fn state(s: StateJson, name: &str, fill: Option<&[f64]>) -> Result<KinematicState, String> {
    let position = match (s.position, fill) {
        (Some(p), _) => p,
        (None, Some(f)) => f.to_vec(),
        (None, None) => return Err(format!("bad input: missing field `position` in `{name}`")),
    };
    let n = position.len();
    Ok(KinematicState {
        velocity: s.velocity.unwrap_or_else(|| vec![0.0; n]),
        acceleration: s.acceleration.unwrap_or_else(|| vec![0.0; n]),
        position,
    })
}

fn parse(text: &str) -> Result<OtgInput, String> {
    let c: CaseJson = serde_json::from_str(text).map_err(|e| format!("bad input: {e}"))?;
    let control_interface = match c.control_interface {
        InterfaceJson::Position => ControlInterface::Position,
        InterfaceJson::Velocity => ControlInterface::Velocity,
    };
    let current = state(c.current, "current", None)?;
    let fill = (control_interface == ControlInterface::Velocity).then_some(&current.position[..]);
    let target = state(c.target, "target", fill)?;
    Ok(OtgInput {
        current,
        target,
        max_velocity: c.max_velocity,
        max_acceleration: c.max_acceleration,
        max_jerk: c.max_jerk,
        minimum_duration: c.minimum_duration,
        synchronization: match c.synchronization {
            SyncJson::Time => Synchronization::Time,
            SyncJson::Phase => Synchronization::Phase,
            SyncJson::None => Synchronization::None,
        },
        control_interface,
        enabled: c.enabled.unwrap_or_default(),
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

/// Refuses a `--dt` that would sample `traj` more than [`MAX_TIME_SAMPLES`] times.
fn check_dt(traj: &OtgTrajectory, dt: f64) -> Result<(), String> {
    if dt > 0.0 && traj.duration > 0.0 {
        if let Some(m) = over_cap(
            "--dt",
            format!("{dt} over {} s", traj.duration),
            traj.duration / dt,
            "samples",
            MAX_TIME_SAMPLES,
        ) {
            return Err(m);
        }
    }
    Ok(())
}

fn reply(traj: &OtgTrajectory, dt: Option<f64>) -> Result<Value, String> {
    match dt {
        None => Ok(json!({ "duration": traj.duration })),
        Some(dt) => {
            check_dt(traj, dt)?;
            let s = sample(traj, dt).map_err(|e| e.to_string())?;
            Ok(samples_json(traj.duration, &s))
        }
    }
}

/// Runs `arkad otg`.
pub fn run(args: Args) -> CliResult {
    check_output_files([("--svg", args.svg.as_deref())])?;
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
            if let Some(dt) = args.dt {
                check_dt(&traj, dt).map_err(CliError::Input)?;
            }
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
    answer_lines(std::io::stdin().lock(), std::io::stdout().lock(), |line| {
        answer_line(line, args.dt)
    })
}

/// The answer to one line of `--batch` (its bytes, without the end of line): the duration
/// (and the samples every `dt` seconds), or an error record.
pub fn answer_line(line: &[u8], dt: Option<f64>) -> Value {
    line_text(line)
        .and_then(parse)
        .and_then(|input| {
            let traj = solve(&input).map_err(|(_, m)| m)?;
            reply(&traj, dt)
        })
        .unwrap_or_else(error_record)
}
