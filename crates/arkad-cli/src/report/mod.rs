//! `arkad report ROBOT --out DIR`: a self-contained HTML analysis report, `DIR/index.html`.
//!
//! One file per section; every number comes from the library (`arkad::workspace`,
//! `arkad::analysis`, `arkad::parallel`, the timing code of `arkad bench`), this module only
//! lays it out. The page is well-formed XHTML with inline SVG and an inline style sheet: no
//! script, no network, no external font. Everything but the timing section (between
//! [`html::TIMING_BEGIN`] and [`html::TIMING_END`]) is the same for the same `--seed` and
//! `--samples`.

mod closed_loop;
mod collision;
mod html;
mod model;
mod parallel;
mod timing;
mod topp;
mod trajectory;
mod workspace;

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::args::{check_cap, RobotArgs, MAX_TIMED_CALLS, MAX_WORKSPACE_SAMPLES};
use crate::{CliError, CliResult};

/// Options of `arkad report`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Output folder; the report is DIR/index.html (created if missing).
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    settings: Settings,
}

/// What a report samples and times: the options of `arkad report` besides the robot and the
/// folder, shared with the Python package's `arkad.report`.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct Settings {
    /// Configurations sampled for the workspace (serial arms; parallel robots: cells of the
    /// workspace grid, about this many); at most 2·10⁷.
    #[arg(long, default_value_t = 50_000)]
    pub samples: usize,
    /// Seed of the workspace sampler.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Calls per timed loop in the timing section (0 skips the timing); three loops per
    /// entry, at most 10⁸ calls in all.
    #[arg(long, default_value_t = 10_000)]
    pub bench_iters: usize,
}

impl Default for Settings {
    /// The defaults of `arkad report`.
    fn default() -> Self {
        Self {
            samples: 50_000,
            seed: 1,
            bench_iters: 10_000,
        }
    }
}

/// The robot a report is about: a serial model, or a built-in parallel robot by name.
#[derive(Clone, Copy)]
pub enum Subject<'a> {
    /// A serial arm.
    Serial(&'a arkad::Model),
    /// A built-in parallel robot (`stewart-6-6`, `delta`, …).
    Parallel(&'a str),
}

/// Timed loops per entry of the timing section (the median is shown).
const BENCH_REPS: usize = 3;

/// The file the report is written to, opened before any computation so that an unwritable
/// `--out` fails at once.
fn open_output(dir: &Path) -> Result<(PathBuf, std::fs::File), CliError> {
    let fail = |e: std::io::Error| {
        CliError::Input(format!(
            "--out {}: cannot write the report there: {e}",
            dir.display()
        ))
    };
    std::fs::create_dir_all(dir).map_err(fail)?;
    let path = dir.join("index.html");
    let file = std::fs::File::create(&path).map_err(fail)?;
    Ok((path, file))
}

/// What the terminal summary says after the report is written.
pub struct Summary {
    /// Robot name.
    pub robot: String,
    /// One line per section.
    pub lines: Vec<String>,
}

/// Builds and writes the report, then prints the summary.
pub fn run(args: Args) -> CliResult {
    let start = Instant::now();
    let parallel = arkad::parallel::robots::find(&args.robot.robot);
    let serial = match parallel {
        Some(_) => None,
        None => {
            // The sketch draws the visual meshes; one not found is drawn as its stick only.
            let loaded = args.robot.load_for_drawing(false)?;
            for w in &loaded.warnings {
                eprintln!("warning: {w}");
            }
            Some(loaded.model)
        }
    };
    let subject = match (&serial, parallel) {
        (Some(model), _) => Subject::Serial(model),
        (None, Some(b)) => Subject::Parallel(b.name),
        (None, None) => unreachable!("a robot is either serial or parallel"),
    };
    let (path, bytes, summary) = write(subject, &args.out, &args.settings)?;
    outln!("arkad report: {}", summary.robot)?;
    for l in &summary.lines {
        outln!("  {l}")?;
    }
    outln!(
        "  {} KiB written in {:.1} s",
        bytes.div_ceil(1024),
        start.elapsed().as_secs_f64()
    )?;
    let shown = std::fs::canonicalize(&path).unwrap_or(path);
    outln!("open {}", shown.display())?;
    Ok(())
}

/// Builds the report of `subject` and writes it to `out/index.html` (the folder is created if
/// missing): the path written, its size in bytes and the summary. The whole of `arkad report`
/// but the printing; the Python package's `arkad.report` calls it. Errors name the flag
/// (`--samples`, `--bench-iters`, `--out`) as the command line has them.
pub fn write(
    subject: Subject<'_>,
    out: &Path,
    settings: &Settings,
) -> Result<(PathBuf, usize, Summary), CliError> {
    check_cap(
        "--samples",
        settings.samples,
        settings.samples as f64,
        "workspace samples",
        MAX_WORKSPACE_SAMPLES,
    )?;
    check_cap(
        "--bench-iters",
        settings.bench_iters,
        settings.bench_iters as f64 * BENCH_REPS as f64,
        "timed calls per entry",
        MAX_TIMED_CALLS,
    )?;
    if settings.samples < 8 {
        return Err(CliError::Input(format!(
            "--samples {}: need at least 8",
            settings.samples
        )));
    }
    let (path, mut file) = open_output(out)?;
    let built = match subject {
        Subject::Serial(model) => serial_report(model, settings),
        Subject::Parallel(name) => parallel::report(name, settings),
    };
    let (page, summary) = match built {
        Ok(x) => x,
        Err(e) => {
            drop(file);
            let _ = std::fs::remove_file(&path);
            return Err(e);
        }
    };
    file.write_all(page.as_bytes())
        .and_then(|_| file.flush())
        .map_err(|e| CliError::Input(format!("--out {}: {e}", path.display())))?;
    Ok((path, page.len(), summary))
}

fn serial_report(model: &arkad::Model, args: &Settings) -> Result<(String, Summary), CliError> {
    let has_dynamics = arkad::analysis::has_dynamics(model);
    let home = arkad::analysis::home_configuration(model);
    let sampled = workspace::sample(model, args.samples, args.seed)?;
    let demo = trajectory::compute(model, has_dynamics)?;
    let topp_demo = topp::compute(model, &demo.ptp, has_dynamics)?;
    let tracking = if has_dynamics {
        Some(closed_loop::compute(model, &demo.ptp)?)
    } else {
        None
    };
    let self_collision = collision::compute(model, args.samples, args.seed)?;
    let timings = if args.bench_iters > 0 {
        Some(crate::bench::serial::measure(
            model,
            args.bench_iters,
            BENCH_REPS,
        )?)
    } else {
        None
    };
    let mut contents = vec![("model", "Model"), ("workspace", "Workspace")];
    if self_collision.is_some() {
        contents.push(("self-collision", "Self-collision"));
    }
    contents.extend([
        ("trajectory", "Trajectory"),
        ("topp", "Time-optimal"),
        ("closed-loop", "Closed loop"),
        ("timing", "Timing"),
    ]);
    let mut page = html::Page::new(&format!("arkad report: {}", model.name()), &contents);
    model::section(&mut page, model, &home, has_dynamics)?;
    workspace::section(&mut page, model, &sampled)?;
    if let Some(s) = &self_collision {
        collision::section(&mut page, model, s)?;
    }
    trajectory::section(&mut page, model, &demo, has_dynamics)?;
    topp::section(&mut page, model, &demo, topp_demo.as_ref())?;
    closed_loop::section(&mut page, model, tracking.as_ref())?;
    let note = timings
        .as_ref()
        .filter(|t| !t.has_dynamics)
        .map(|_| "No dynamics entries: the model has no inertia.");
    timing::section(
        &mut page,
        timings.as_ref().map_or(&[][..], |t| &t.results[..]),
        args.bench_iters,
        BENCH_REPS,
        note,
    );
    let page = page.finish(&format!(
        "Written by arkad {} (arkad report {} --samples {} --seed {}).",
        env!("CARGO_PKG_VERSION"),
        model.name(),
        args.samples,
        args.seed
    ));
    let w = &sampled.reachable;
    let ik_failures = demo
        .line
        .joints
        .violations
        .iter()
        .filter(|v| v.kind == "ik")
        .count();
    let mut lines = vec![
        format!(
            "workspace: {} samples, volume {:.4} m³, {} near-singular",
            w.samples, w.volume, sampled.map.near_singular_count
        ),
        format!(
            "trajectory: double-S {:.3} s, line {:.3} s ({} IK failures)",
            demo.ptp.duration(),
            demo.line.duration,
            ik_failures
        ),
        match topp_demo.as_ref().and_then(|t| t.param.duration) {
            Some(d) => format!(
                "time-optimal (TOPP-RA) under the torque limits: {d:.3} s against the double-S {:.3} s",
                demo.ptp.duration()
            ),
            None => "time-optimal (TOPP-RA): none".to_string(),
        },
    ];
    if let Some(s) = &self_collision {
        lines.push(format!(
            "self-collision: {} of {} samples collide ({} pairs tested)",
            s.colliding_samples,
            s.samples,
            s.pairs.len()
        ));
    }
    lines.push(match &tracking {
        Some(t) => format!(
            "closed loop: computed torque, error {:.2e} at the end from a {} offset, at most {:.2e} from the reference start",
            t.offset.final_error,
            arkad::analysis::TrackingSettings::default().initial_offset,
            t.exact.max_error()
        ),
        None => "closed loop: none (no inertias)".to_string(),
    });
    Ok((
        page,
        Summary {
            robot: format!("{} ({} joints)", model.name(), model.nq()),
            lines,
        },
    ))
}
