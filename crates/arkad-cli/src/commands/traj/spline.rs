//! `arkad traj spline`: a cubic spline per joint through the points of a CSV file (header
//! `t,q1,…,qn`, or `q1,…,qn` with `--times` and `--duration`). The joint columns may be headed
//! by joint name instead (`q:NAME`, the joints in file order, as `--names` writes them); then
//! `--names` heads the output's joint columns (and keys its JSON) by those names.

use std::path::{Path, PathBuf};

use arkad::io::Table;
use arkad::trajectory::CubicSegments;
use arkad::trajectory::{allocate, TimeAllocation};
use arkad::trajectory::{global_polynomial, CubicSpline, EndConditions};
use arkad::trajectory::{JointLaws, TimingLaw};

use super::{emit, per_joint, OutputArgs};
use crate::render;
use crate::{CliError, CliResult};

/// End conditions on the command line.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Bc {
    /// Zero end accelerations.
    Natural,
    /// End velocities --v0, --v1 (default 0).
    Clamped,
    /// End velocities and accelerations (--v0, --v1, --a0, --a1) with two virtual points.
    Virtual,
    /// Cubic segments with via-point velocities by the sign rule (C¹ only).
    Heuristic,
}

/// Knot spacing on the command line.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Times {
    /// Equal intervals.
    Uniform,
    /// Proportional to the chord length.
    Chord,
    /// Proportional to the square root of the chord length.
    Centripetal,
}

/// Options of `arkad traj spline`.
#[derive(clap::Args)]
pub struct Args {
    /// CSV file with header t,q1,…,qn (or q1,…,qn with --times and --duration); or the
    /// joint columns headed q:NAME, the joints in file order.
    #[arg(long)]
    points: PathBuf,
    /// Head the CSV output's joint columns (and key the JSON output's joint arrays) by the
    /// joint names of the points file (its columns q:NAME).
    #[arg(long)]
    names: bool,
    /// End conditions.
    #[arg(long, value_enum, default_value_t = Bc::Natural)]
    bc: Bc,
    /// Knot times when the file has no t column.
    #[arg(long, value_enum)]
    times: Option<Times>,
    /// Total duration (s) for --times.
    #[arg(long)]
    duration: Option<f64>,
    /// End velocities (one value or one per joint; default 0).
    #[arg(long, allow_hyphen_values = true)]
    v0: Option<String>,
    /// End velocity at the last point.
    #[arg(long, allow_hyphen_values = true)]
    v1: Option<String>,
    /// Start acceleration (virtual end conditions).
    #[arg(long, allow_hyphen_values = true)]
    a0: Option<String>,
    /// End acceleration (virtual end conditions).
    #[arg(long, allow_hyphen_values = true)]
    a1: Option<String>,
    /// With --svg: plot instead the spline against the single polynomial of degree N + 3
    /// through the same points with the same end velocities and accelerations.
    #[arg(long, requires = "svg")]
    compare_polynomial: bool,
    #[command(flatten)]
    out: OutputArgs,
}

/// One coordinate's multi-point law.
enum Multi {
    Spline(CubicSpline),
    Segments(CubicSegments),
}

impl TimingLaw for Multi {
    fn duration(&self) -> f64 {
        match self {
            Multi::Spline(s) => s.duration(),
            Multi::Segments(s) => s.duration(),
        }
    }

    fn eval(&self, t: f64) -> arkad::trajectory::Point {
        match self {
            Multi::Spline(s) => s.eval(t),
            Multi::Segments(s) => s.eval(t),
        }
    }
}

/// Knot times when the file has them, one row of joint values per point, and the joint
/// names when the file heads its columns by name.
type Points = (Option<Vec<f64>>, Vec<Vec<f64>>, Option<Vec<String>>);

/// The joint names of the headings `q:NAME…` (all of them named, each name once), `None` for
/// `q1…qn`; any other heading is an error on the header line.
fn joint_names(table: &Table, headings: &[String]) -> Result<Option<Vec<String>>, CliError> {
    let named: Vec<Option<&str>> = headings.iter().map(|h| h.strip_prefix("q:")).collect();
    if !headings.is_empty() && named.iter().all(|n| n.is_some_and(|n| !n.is_empty())) {
        let names: Vec<String> = named.into_iter().flatten().map(str::to_string).collect();
        if let Some(k) = (1..names.len()).find(|&k| names[..k].contains(&names[k])) {
            return Err(table
                .header_error(format!("column 'q:{}' is there twice", names[k]))
                .into());
        }
        return Ok(Some(names));
    }
    for (k, name) in headings.iter().enumerate() {
        if *name != format!("q{}", k + 1) {
            return Err(table
                .header_error(format!(
                    "expected the header t,q1,…,qn or q1,…,qn (or the joints by name, q:NAME), got column '{name}'"
                ))
                .into());
        }
    }
    Ok(None)
}

/// Reads the points file (`arkad::io::csv`): optional times (shifted to start at 0), rows of
/// joint values and the joint names of a header that has them.
fn read_points(path: &Path) -> Result<Points, CliError> {
    let table = Table::read_file(path)?;
    let names = table.header();
    let has_t = names.first().is_some_and(|n| n == "t");
    let n = names.len() - usize::from(has_t);
    let joints = joint_names(&table, &names[usize::from(has_t)..])?;
    if table.len() < 2 {
        let why = "a spline needs at least two points (rows after the header)";
        return Err(match table.len() {
            0 => table.header_error(format!("no points: {why}")),
            _ => table.row_error(0, None, format!("one point only: {why}")),
        }
        .into());
    }
    let all: Vec<usize> = (0..names.len()).collect();
    let (mut times, mut rows): (Vec<f64>, _) = (Vec::new(), Vec::new());
    for r in 0..table.len() {
        let cells = table.values(r, &all)?;
        if has_t {
            if let Some(&prev) = times.last() {
                if !(cells[0] > prev) {
                    return Err(table
                        .row_error(
                            r,
                            Some(0),
                            format!(
                                "t = {} is not after the previous point's t = {prev}: times must increase strictly",
                                cells[0]
                            ),
                        )
                        .into());
                }
            }
            times.push(cells[0]);
        }
        rows.push(cells[usize::from(has_t)..usize::from(has_t) + n].to_vec());
    }
    let times = has_t.then(|| {
        let t0 = times.first().copied().unwrap_or(0.0);
        times.iter().map(|t| t - t0).collect()
    });
    Ok((times, rows, joints))
}

/// Runs `arkad traj spline`.
pub fn run(a: Args) -> CliResult {
    a.out.check()?;
    let (times, rows, joints) = read_points(&a.points)?;
    let joint_names: Option<Vec<&str>> = joints
        .as_ref()
        .map(|j| j.iter().map(String::as_str).collect());
    let names = match (a.names, joint_names.as_deref()) {
        (false, _) => None,
        (true, Some(names)) => Some(names),
        (true, None) => {
            return Err(CliError::Input(format!(
                "--names: {} heads its joint columns by number (q1…); head them q:NAME to name the joints",
                a.points.display()
            )))
        }
    };
    let in_file = |j: usize| {
        let path = a.points.display().to_string();
        let column = joint_names
            .as_ref()
            .map_or(format!("q{}", j + 1), |n| format!("q:{}", n[j]));
        move |e: arkad::Error| CliError::Input(format!("{path}: column {column}: {e}"))
    };
    let t = match (times, a.times, a.duration) {
        (Some(_), Some(_), _) => {
            return Err(CliError::Input(
                "--times: the file already has a t column".into(),
            ));
        }
        (Some(t), None, _) => t,
        (None, Some(kind), Some(d)) => {
            let kind = match kind {
                Times::Uniform => TimeAllocation::Uniform,
                Times::Chord => TimeAllocation::Chord,
                Times::Centripetal => TimeAllocation::Centripetal,
            };
            allocate(&rows, kind, d)?
        }
        (None, _, _) => {
            return Err(CliError::Input(
                "the points have no t column: give --times uniform|chord|centripetal and --duration".into(),
            ));
        }
    };
    let n = rows.first().map_or(0, Vec::len);
    let v0 = per_joint("--v0", a.v0.as_deref(), n, 0.0)?;
    let v1 = per_joint("--v1", a.v1.as_deref(), n, 0.0)?;
    let a0 = per_joint("--a0", a.a0.as_deref(), n, 0.0)?;
    let a1 = per_joint("--a1", a.a1.as_deref(), n, 0.0)?;
    let mut laws = Vec::with_capacity(n);
    for j in 0..n {
        let q: Vec<f64> = rows.iter().map(|r| r[j]).collect();
        let bc = match a.bc {
            Bc::Natural => EndConditions::Natural,
            Bc::Clamped => EndConditions::Clamped {
                v0: v0[j],
                v1: v1[j],
            },
            Bc::Virtual => EndConditions::Virtual {
                v0: v0[j],
                v1: v1[j],
                a0: a0[j],
                a1: a1[j],
            },
            Bc::Heuristic => {
                laws.push(Multi::Segments(
                    CubicSegments::with_computed_velocities(&t, &q, v0[j], v1[j])
                        .map_err(in_file(j))?,
                ));
                continue;
            }
        };
        laws.push(Multi::Spline(
            CubicSpline::new(&t, &q, bc).map_err(in_file(j))?,
        ));
    }
    let traj = JointLaws { laws };
    if a.compare_polynomial {
        let mut out = a.out.clone();
        let svg = out.svg.take().unwrap_or_default();
        emit(&traj, &out, None, names)?;
        let polys: Vec<Vec<f64>> = (0..n)
            .map(|j| {
                let q: Vec<f64> = rows.iter().map(|r| r[j]).collect();
                global_polynomial(&t, &q, (v0[j], v1[j]), (a0[j], a1[j]))
            })
            .collect::<Result<_, _>>()?;
        return render::spline::compare_plot(&svg, &t, &rows, &traj, &polys)
            .map_err(|e| CliError::Output(format!("{}: {e}", svg.display())));
    }
    emit(&traj, &a.out, None, names)
}
