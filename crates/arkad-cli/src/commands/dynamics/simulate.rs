//! `arkad simulate`: a robot under a torque law, integrated in time; one CSV row per `--dt`
//! (`t,q1…,qd1…,qdd1…,tau1…,energy`; the joint columns `q:NAME`, … with `--names`),
//! optionally plotted to SVG.

use std::io::{IsTerminal, Write};
use std::ops::ControlFlow;
use std::path::PathBuf;

use arkad::dynamics::AdaptiveSettings;
use arkad::dynamics::{
    simulate, FrictionModel, Integrator, JointTrajectory, LimitPolicy, SimulationReport,
    SimulationSettings, SimulationStatus, TorqueLaw,
};
use arkad::io::JointHeadings;
use arkad::Model;
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use serde_json::json;

use crate::args::{check_cap, parse_list, parse_q, RobotArgs, MAX_TIME_SAMPLES};
use crate::commands::dynamics::{options, parse_vector};
use crate::joints::{joint_table_from_text, JointNames};
use crate::output::{check_output_files, print_json};
use crate::render;
use crate::{CliError, CliResult};

/// Torque laws.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Control {
    /// τ = 0 (free fall).
    Zero,
    /// A constant τ (`--tau`).
    Const,
    /// PD to a set point (`--target`, `--kp`, `--kd`; `--gravity-compensation` adds g(q)).
    Pd,
    /// Computed torque along a CSV reference (`--reference`, `--kp`, `--kd`).
    Ctc,
}

/// Integrators.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Method {
    /// Explicit Euler.
    Euler,
    /// Semi-implicit (symplectic) Euler, velocity first.
    SemiImplicit,
    /// Classical Runge-Kutta 4.
    Rk4,
    /// Adaptive Dormand-Prince 5(4), resampled at --dt.
    Rk45,
}

/// Joint-limit handling.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Limits {
    /// End the run when a joint leaves its limits.
    Stop,
    /// Go on and report each excursion.
    Report,
    /// Hold joints at their limits (inelastic stop) and report.
    Clamp,
}

/// Options of `arkad simulate`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Initial joint positions (rad or m); with `--control ctc`, the reference's first
    /// sample when omitted.
    #[arg(long, allow_hyphen_values = true)]
    q0: Option<String>,
    /// Initial joint velocities; zero when omitted.
    #[arg(long, allow_hyphen_values = true)]
    qd0: Option<String>,
    /// The torque law.
    #[arg(long, value_enum, default_value = "zero")]
    control: Control,
    /// Constant torque of `--control const` (N·m or N).
    #[arg(long, allow_hyphen_values = true)]
    tau: Option<String>,
    /// Set point of `--control pd`.
    #[arg(long, allow_hyphen_values = true)]
    target: Option<String>,
    /// Position gains: one value for every joint, or one per joint (`--control ctc`: 100
    /// when omitted).
    #[arg(long, allow_hyphen_values = true)]
    kp: Option<String>,
    /// Velocity gains: one value for every joint, or one per joint (`--control ctc`: 20 when
    /// omitted, critical damping with kp = 100).
    #[arg(long, allow_hyphen_values = true)]
    kd: Option<String>,
    /// With `--control pd`: add the gravity torque g(q).
    #[arg(long)]
    gravity_compensation: bool,
    /// Reference of `--control ctc`: CSV with header t,q1…,qd1…,qdd1… or the joint columns by
    /// name, q:NAME, … in any order (other columns ignored).
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Simulated time (s); 2 by default, the reference's last time with `--control ctc`. At
    /// most 10⁷ steps of --dt.
    #[arg(long)]
    duration: Option<f64>,
    /// Output interval and fixed step (s).
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Integration method.
    #[arg(long, value_enum, default_value = "rk4")]
    integrator: Method,
    /// Relative tolerance of rk45.
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
    /// Absolute tolerance of rk45.
    #[arg(long, default_value_t = 1e-10)]
    atol: f64,
    /// Rigid bodies only: no motor inertia, no friction.
    #[arg(long)]
    rigid: bool,
    /// Smooth the Coulomb friction step with tanh(q̇/EPS) (rad/s or m/s).
    #[arg(long)]
    friction_smoothing: Option<f64>,
    /// Joint limits: stop, report or clamp.
    #[arg(long, value_enum, default_value = "report")]
    limits: Limits,
    /// Standard deviation of Gaussian noise added to the logged torques (N·m or N).
    #[arg(long, default_value_t = 0.0)]
    noise: f64,
    /// Seed of the torque noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The CSV file to write (standard output without it).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also plot q, q̇, τ and the energy to this SVG file.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    names: JointNames,
}

/// Default gains of `--control ctc`: critically damped error dynamics, `kd = 2·sqrt(kp)`.
const CTC_KP: &str = "100";
/// See [`CTC_KP`].
const CTC_KD: &str = "20";
/// Simulated time without `--duration` (s), except under `--control ctc`.
const DEFAULT_DURATION: f64 = 2.0;

/// Runs with fewer samples than this get no progress bar.
const PROGRESS_MIN_SAMPLES: usize = 5000;
/// At most this many points per curve in the SVG.
const SVG_POINTS: usize = 2000;

fn gains(model: &Model, flag: &str, text: Option<&str>) -> Result<DVector<f64>, CliError> {
    let text = text.ok_or_else(|| CliError::Input(format!("this control law needs {flag}")))?;
    let v = parse_list(flag, text)?;
    match v.len() {
        1 => Ok(DVector::from_element(model.nq(), v[0])),
        n if n == model.nq() => Ok(DVector::from_vec(v)),
        n => Err(CliError::Input(format!(
            "{flag}: one value or {} values, got {n}",
            model.nq()
        ))),
    }
}

fn law(args: &Args, model: &Model) -> Result<TorqueLaw, CliError> {
    let need = |flag: &str, v: &Option<String>| {
        v.as_deref()
            .map(Some)
            .ok_or_else(|| CliError::Input(format!("this control law needs {flag}")))
            .and_then(|t| parse_vector(model, flag, t).map(DVector::from_vec))
    };
    Ok(match args.control {
        Control::Zero => TorqueLaw::Zero,
        Control::Const => TorqueLaw::Constant(need("--tau", &args.tau)?),
        Control::Pd => TorqueLaw::Pd {
            target: need("--target", &args.target)?,
            kp: gains(model, "--kp", args.kp.as_deref())?,
            kd: gains(model, "--kd", args.kd.as_deref())?,
            gravity_compensation: args.gravity_compensation,
        },
        Control::Ctc => {
            let path = args
                .reference
                .as_ref()
                .ok_or_else(|| CliError::Input("--control ctc needs --reference".into()))?;
            let text = std::fs::read_to_string(path)
                .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
            let table =
                joint_table_from_text(&text, &path.display().to_string(), &model.dof_names())?;
            TorqueLaw::ComputedTorque {
                reference: JointTrajectory::from_table(&table, model.nq())?,
                kp: gains(model, "--kp", args.kp.as_deref().or(Some(CTC_KP)))?,
                kd: gains(model, "--kd", args.kd.as_deref().or(Some(CTC_KD)))?,
            }
        }
    })
}

fn settings(args: &Args, law: &TorqueLaw) -> Result<SimulationSettings, CliError> {
    let mut o = options(args.rigid);
    if let Some(eps) = args.friction_smoothing {
        if !args.rigid {
            o.friction = FrictionModel::Smooth { epsilon: eps };
        }
    }
    if !(args.noise >= 0.0 && args.noise.is_finite()) {
        return Err(CliError::Input(format!(
            "--noise: {} must be finite and non-negative",
            args.noise
        )));
    }
    let duration = match (args.duration, law) {
        (Some(d), _) => d,
        (None, TorqueLaw::ComputedTorque { reference, .. }) => reference
            .times()
            .last()
            .copied()
            .unwrap_or(DEFAULT_DURATION),
        (None, _) => DEFAULT_DURATION,
    };
    if args.dt > 0.0 && duration > 0.0 {
        check_cap(
            "--dt",
            format!("{} over {duration} s", args.dt),
            duration / args.dt,
            "steps",
            MAX_TIME_SAMPLES,
        )?;
    }
    let s = SimulationSettings {
        duration,
        dt: args.dt,
        integrator: match args.integrator {
            Method::Euler => Integrator::Euler,
            Method::SemiImplicit => Integrator::SemiImplicitEuler,
            Method::Rk4 => Integrator::Rk4,
            Method::Rk45 => Integrator::DormandPrince45,
        },
        adaptive: AdaptiveSettings {
            rtol: args.rtol,
            atol: args.atol,
            ..AdaptiveSettings::default()
        },
        options: o,
        limits: match args.limits {
            Limits::Stop => LimitPolicy::Stop,
            Limits::Report => LimitPolicy::Report,
            Limits::Clamp => LimitPolicy::Clamp,
        },
    };
    s.validate()?;
    Ok(s)
}

/// The CSV header `t,q1,…,qn,qd1,…,qdd1,…,tau1,…,energy`, joint columns headed by
/// `headings`.
fn header(headings: JointHeadings) -> String {
    let mut cols = vec!["t".to_string()];
    for prefix in ["q", "qd", "qdd", "tau"] {
        cols.extend(headings.headings(prefix));
    }
    cols.push("energy".into());
    cols.join(",")
}

/// Runs the simulation, writes the CSV (and SVG) and prints the summary.
pub fn run(args: Args) -> CliResult {
    check_output_files([
        ("--out", args.out.as_deref()),
        ("--svg", args.svg.as_deref()),
    ])?;
    let model = args.robot.load(false)?.model;
    let law = law(&args, &model)?;
    let (q0, qd0) = match (&args.q0, &law) {
        (Some(text), _) => (
            parse_q(&model, "--q0", text, false)?,
            parse_vector(&model, "--qd0", args.qd0.as_deref())?,
        ),
        (None, TorqueLaw::ComputedTorque { reference, .. }) => {
            let n = model.nq();
            let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            reference.sample(reference.times()[0], &mut q, &mut qd, &mut qdd);
            if args.qd0.is_some() {
                qd = parse_vector(&model, "--qd0", args.qd0.as_deref())?;
            }
            (q, qd)
        }
        (None, _) => {
            return Err(CliError::Input(
                "--q0 is required (--control ctc without it starts on the reference)".into(),
            ))
        }
    };
    let s = settings(&args, &law)?;
    law.validate(&model)?;
    let n = model.nq();
    let mut out: Box<dyn Write> = match &args.out {
        Some(p) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(p)
                .map_err(|e| CliError::Input(format!("{}: {e}", p.display())))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    writeln!(out, "{}", header(args.names.headings(&model.dof_names())))?;
    let total = s.intervals() + 1;
    let bar = if std::io::stderr().is_terminal() && total >= PROGRESS_MIN_SAMPLES {
        indicatif::ProgressBar::with_draw_target(
            Some(total as u64),
            indicatif::ProgressDrawTarget::stderr(),
        )
    } else {
        indicatif::ProgressBar::hidden()
    };
    let (stride, mut count) = (total.div_ceil(SVG_POINTS), 0usize);
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(args.seed);
    let (mut first, mut last) = (None, 0.0);
    let mut io_error = None;
    let mut data = model.data();
    let mut line = String::new();
    let report = simulate(&model, &mut data, &q0, &qd0, &law, &s, |x| {
        let e = x.energy.total();
        first.get_or_insert(e);
        last = e;
        let mut row = Vec::with_capacity(2 + 4 * n);
        row.push(x.t);
        row.extend(x.q.iter().chain(x.qd).chain(x.qdd));
        row.extend(x.tau.iter().map(|t| {
            if args.noise > 0.0 {
                t + args.noise * rng.sample::<f64, _>(rand_distr::StandardNormal)
            } else {
                *t
            }
        }));
        row.push(e);
        line.clear();
        for (k, v) in row.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            line.push_str(&v.to_string());
        }
        if let Err(err) = writeln!(out, "{line}") {
            io_error = Some(err);
            return ControlFlow::Break(());
        }
        bar.inc(1);
        if args.svg.is_some() && count % stride == 0 {
            rows.push(row);
        }
        count += 1;
        ControlFlow::Continue(())
    })?;
    bar.finish_and_clear();
    if let Some(e) = io_error {
        return Err(e.into());
    }
    out.flush()?;
    drop(out);
    if let Some(path) = &args.svg {
        render::simulate::plot(path, &model, &rows)
            .map_err(|e| CliError::Output(format!("{}: {e}", path.display())))?;
    }
    summarize(&args, &model, &s, &report, first.unwrap_or(0.0), last)
}

fn status_text(status: &SimulationStatus, model: &Model) -> String {
    match *status {
        SimulationStatus::Completed => "completed".into(),
        SimulationStatus::JointLimit { index, time } => format!(
            "stopped: {} left its limits at t = {time} s",
            model.dof_names()[index]
        ),
        SimulationStatus::StepSizeUnderflow { time } => {
            format!("failed: the adaptive step fell below its minimum at t = {time} s")
        }
        SimulationStatus::Diverged { time } => {
            format!("failed: the state diverged at t = {time} s")
        }
        SimulationStatus::Interrupted { time } => format!("interrupted at t = {time} s"),
    }
}

fn summarize(
    args: &Args,
    model: &Model,
    s: &SimulationSettings,
    report: &SimulationReport,
    e0: f64,
    e1: f64,
) -> CliResult {
    let status = status_text(&report.status, model);
    let events: Vec<String> = report
        .limit_events
        .iter()
        .map(|e| {
            let l = &model.dof_joint(e.index).limits;
            format!(
                "{} left [{}, {}] at t = {} s (value {})",
                model.dof_names()[e.index],
                l.lower,
                l.upper,
                e.time,
                e.value
            )
        })
        .collect();
    if args.json {
        print_json(&json!({
            "robot": model.name(),
            "integrator": s.integrator.name(),
            "status": status,
            "samples": report.samples,
            "steps": report.steps,
            "energy_start": e0,
            "energy_end": e1,
            "energy_drift": e1 - e0,
            "limit_events": events,
        }))?;
    } else {
        // With the CSV on standard output the summary goes to standard error.
        let text = format!(
            "{}: {} with dt = {} s over {} s: {status}; {} samples, {} integrator steps\nenergy: {e0:.9} J at the start, {e1:.9} J at the end (drift {:.3e} J)\n{}",
            model.name(),
            s.integrator,
            s.dt,
            s.duration,
            report.samples,
            report.steps,
            e1 - e0,
            events.iter().map(|e| format!("joint limit: {e}\n")).collect::<String>(),
        );
        if args.out.is_some() {
            out!("{text}")?;
        } else {
            eprint!("{text}");
        }
    }
    match report.status {
        SimulationStatus::StepSizeUnderflow { .. } | SimulationStatus::Diverged { .. } => {
            Err(CliError::NoSolution(status))
        }
        _ => Ok(()),
    }
}
