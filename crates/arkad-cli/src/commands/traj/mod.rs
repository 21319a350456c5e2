//! `arkad traj`: point-to-point timing laws over n joints, synchronised; samples as a table,
//! JSON (`{"duration", "samples": [{"t", "q", "qd", "qdd", "qddd"}]}`) or CSV
//! (`t,q1,…,qn,qd1,…,qdd1,…,qddd1,…`), optional SVG plot.

use std::path::PathBuf;

pub mod spline;
pub mod topp;

use arkad::trajectory::Trapezoidal;
use arkad::trajectory::{sample, Samples};
use arkad::trajectory::{synchronise, JointLaw, LawKind, SyncOptions};
use arkad::trajectory::{JointLaws, Limits, Trajectory};
use arkad::trajectory::{Move, Reversal};
use serde_json::json;

use arkad::io::JointHeadings;

use crate::args::parse_list;
use crate::joints::key_by_names;
use crate::output::check_output_files;
use crate::render;
use crate::{CliError, CliResult};

/// Options of `arkad traj`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    law: Law,
}

#[derive(clap::Subcommand)]
enum Law {
    /// Cubic polynomial (boundary positions and velocities).
    Poly3(PtpArgs),
    /// Quintic polynomial (plus zero boundary accelerations).
    Poly5(PtpArgs),
    /// 7th-order polynomial (plus zero boundary jerks).
    Poly7(PtpArgs),
    /// Trapezoidal velocity (duration and acceleration, duration and velocity, or minimum time).
    Trapezoid(PtpArgs),
    /// Double-S, jerk-limited (minimum time or stretched to --duration).
    #[command(name = "double-s")]
    DoubleS(PtpArgs),
    /// Multi-point cubic spline through the points of a CSV file.
    Spline(spline::Args),
    /// Time-optimal parameterisation (TOPP-RA) of the joint path through the points of a CSV
    /// file under the velocity, acceleration and torque limits.
    Topp(topp::Args),
}

/// Output options shared by the trajectory commands.
#[derive(clap::Args, Clone)]
pub struct OutputArgs {
    /// Sampling step (s).
    #[arg(long, default_value_t = 0.001)]
    pub dt: f64,
    /// JSON on standard output: {"duration", "samples": [{"t", "q", "qd", "qdd", "qddd"}]}.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Write the samples as CSV (t,q1,…,qn,qd1,…,qdn,qdd1,…,qddn,qddd1,…,qdddn).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Plot position, velocity, acceleration and jerk against time (SVG).
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

impl OutputArgs {
    /// Checks, before any work, that the `--csv` and `--svg` files can be written (exit 2
    /// naming the flag and the path otherwise).
    pub fn check(&self) -> CliResult {
        check_output_files([
            ("--csv", self.csv.as_deref()),
            ("--svg", self.svg.as_deref()),
        ])
    }
}

/// Options of the point-to-point laws.
#[derive(clap::Args)]
pub struct PtpArgs {
    /// Start positions, one per joint (comma-separated).
    #[arg(long, allow_hyphen_values = true)]
    q0: String,
    /// End positions.
    #[arg(long, allow_hyphen_values = true)]
    q1: String,
    /// Start velocities (default 0).
    #[arg(long, allow_hyphen_values = true)]
    v0: Option<String>,
    /// End velocities (default 0).
    #[arg(long, allow_hyphen_values = true)]
    v1: Option<String>,
    /// Velocity limit: one value for every joint or one per joint.
    #[arg(long)]
    vmax: Option<String>,
    /// Acceleration limit.
    #[arg(long)]
    amax: Option<String>,
    /// Jerk limit.
    #[arg(long)]
    jmax: Option<String>,
    /// Duration (s); without it, the minimum time under the limits.
    #[arg(long)]
    duration: Option<f64>,
    /// Phase synchronisation (rest-to-rest): one normalised law, a straight line in joint space.
    #[arg(long)]
    phase: bool,
    /// With boundary velocities: allow laws that pass the target (or back up) and come back,
    /// for moves too short to stop in and for durations the forward laws cannot take.
    #[arg(long)]
    allow_reversal: bool,
    #[command(flatten)]
    out: OutputArgs,
}

/// Runs `arkad traj`.
pub fn run(args: Args) -> CliResult {
    match args.law {
        Law::Poly3(a) => ptp(LawKind::Cubic, a),
        Law::Poly5(a) => ptp(LawKind::Quintic, a),
        Law::Poly7(a) => ptp(LawKind::Septic, a),
        Law::Trapezoid(a) => ptp(LawKind::Trapezoidal, a),
        Law::DoubleS(a) => ptp(LawKind::DoubleS, a),
        Law::Spline(a) => spline::run(a),
        Law::Topp(a) => topp::run(a),
    }
}

/// One value per joint, or one value broadcast to `n` joints.
pub fn per_joint(
    what: &str,
    text: Option<&str>,
    n: usize,
    default: f64,
) -> Result<Vec<f64>, CliError> {
    let Some(text) = text else {
        return Ok(vec![default; n]);
    };
    let v = parse_list(what, text)?;
    match v.len() {
        1 => Ok(vec![v[0]; n]),
        m if m == n => Ok(v),
        m => Err(CliError::Input(format!(
            "{what}: expected 1 or {n} values (one per joint), got {m}"
        ))),
    }
}

fn ptp(kind: LawKind, a: PtpArgs) -> CliResult {
    a.out.check()?;
    let q0 = parse_list("--q0", &a.q0)?;
    let n = q0.len();
    let q1 = per_joint("--q1", Some(&a.q1), n, 0.0)?;
    if parse_list("--q1", &a.q1)?.len() != n {
        return Err(CliError::Input(format!(
            "--q1: expected {n} values like --q0"
        )));
    }
    let v0 = per_joint("--v0", a.v0.as_deref(), n, 0.0)?;
    let v1 = per_joint("--v1", a.v1.as_deref(), n, 0.0)?;
    let vmax = per_joint("--vmax", a.vmax.as_deref(), n, f64::INFINITY)?;
    let amax = per_joint("--amax", a.amax.as_deref(), n, f64::INFINITY)?;
    let jmax = per_joint("--jmax", a.jmax.as_deref(), n, f64::INFINITY)?;
    let moves: Vec<Move> = (0..n)
        .map(|k| Move {
            q0: q0[k],
            q1: q1[k],
            v0: v0[k],
            v1: v1[k],
        })
        .collect();
    let limits: Vec<Limits> = (0..n)
        .map(|k| Limits::new(vmax[k], amax[k], jmax[k]))
        .collect();
    if kind == LawKind::DoubleS && a.jmax.is_none() {
        return Err(CliError::Input(
            "double-s needs --jmax (and --vmax, --amax)".into(),
        ));
    }
    let traj = if kind == LawKind::Trapezoidal && a.duration.is_some() && a.amax.is_none() {
        // Duration and cruise velocity (rest to rest).
        let t = a.duration.unwrap_or_default();
        if a.vmax.is_none() {
            return Err(CliError::Input(
                "trapezoid with --duration needs --amax (blend acceleration) or --vmax (cruise velocity)".into(),
            ));
        }
        let mut laws = Vec::with_capacity(n);
        for (k, m) in moves.iter().enumerate() {
            if m.v0 != 0.0 || m.v1 != 0.0 {
                return Err(CliError::Input(
                    "trapezoid from --duration and --vmax is rest to rest; give --amax for boundary velocities".into(),
                ));
            }
            let law = Trapezoidal::with_duration_velocity(m.q0, m.q1, t, vmax[k])
                .map_err(|e| CliError::Input(format!("joint {}: {e}", k + 1)))?;
            laws.push(JointLaw::Trapezoidal(law));
        }
        JointLaws { laws }
    } else {
        synchronise(
            kind,
            &moves,
            &limits,
            SyncOptions {
                duration: a.duration,
                phase: a.phase,
                reversal: if a.allow_reversal {
                    Reversal::Allowed
                } else {
                    Reversal::Forbidden
                },
            },
        )?
    };
    emit(&traj, &a.out, Some(&limits), None)
}

/// Samples `traj` and writes it as the output options ask; with `names` (`--names`, the
/// joints in order), the CSV heads its joint columns `q:NAME` and the JSON keys its joint
/// arrays by name.
pub fn emit(
    traj: &impl Trajectory,
    out: &OutputArgs,
    limits: Option<&[Limits]>,
    names: Option<&[&str]>,
) -> CliResult {
    let samples = sample(traj, out.dt)?;
    let headings = names.map_or(
        JointHeadings::Numbered(samples.dofs()),
        JointHeadings::Named,
    );
    if let Some(path) = &out.svg {
        render::traj::plot(path, &samples, limits)?;
    }
    if let Some(path) = &out.csv {
        let file = std::fs::File::create(path)
            .map_err(|e| CliError::Output(format!("{}: {e}", path.display())))?;
        samples
            .write_csv_with(std::io::BufWriter::new(file), headings)
            .map_err(|e| CliError::Output(format!("{}: {e}", path.display())))?;
    }
    if out.json {
        let mut answer = samples_json(traj.duration(), &samples);
        if let Some(names) = names {
            key_by_names(names, &mut answer, &["q", "qd", "qdd", "qddd"]);
        }
        outln!("{answer}")?;
    } else if out.csv.is_none() {
        table(traj.duration(), &samples)?;
    }
    Ok(())
}

/// `{"duration", "samples": [{"t", "q", "qd", "qdd", "qddd"}]}`.
pub fn samples_json(duration: f64, s: &Samples) -> serde_json::Value {
    let rows: Vec<serde_json::Value> =
        s.t.iter()
            .zip(&s.points)
            .map(|(t, r)| {
                json!({
                    "t": t,
                    "q": r.iter().map(|p| p.q).collect::<Vec<_>>(),
                    "qd": r.iter().map(|p| p.qd).collect::<Vec<_>>(),
                    "qdd": r.iter().map(|p| p.qdd).collect::<Vec<_>>(),
                    "qddd": r.iter().map(|p| p.qddd).collect::<Vec<_>>(),
                })
            })
            .collect();
    json!({ "duration": duration, "samples": rows })
}

fn table(duration: f64, s: &Samples) -> CliResult {
    outln!("duration {duration:.9} s, {} samples", s.t.len())?;
    outln!(
        "{:>5} {:>13} {:>13} {:>13} {:>13} {:>13}",
        "joint",
        "q(0)",
        "q(T)",
        "max|q̇|",
        "max|q̈|",
        "max|q⃛|"
    )?;
    for k in 0..s.dofs() {
        let peak = |f: fn(&arkad::trajectory::Point) -> f64| {
            s.points.iter().map(|r| f(&r[k]).abs()).fold(0.0, f64::max)
        };
        let first = s.points.first().map_or(0.0, |r| r[k].q);
        let last = s.points.last().map_or(0.0, |r| r[k].q);
        outln!(
            "{:>5} {:>13.6} {:>13.6} {:>13.6} {:>13.6} {:>13.6}",
            k + 1,
            first,
            last,
            peak(|p| p.qd),
            peak(|p| p.qdd),
            peak(|p| p.qddd)
        )?;
    }
    Ok(())
}
