//! `arkad excite`: an optimised excitation trajectory for identification (finite Fourier series,
//! Swevers et al. 1997; `arkad::identification::excitation`), sampled to CSV with the header
//! `t,q1,…,qn,qd1,…,qdn,qdd1,…,qddn` (the joint columns `q:NAME`, … with `--names`), the
//! reference format of `arkad simulate --control ctc`.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;

use arkad::identification::{
    optimize_excitation, BaseParameterSettings, BaseParameters, ExcitationSettings,
};
use arkad::io::JointHeadings;
use serde_json::json;

use crate::args::{check_cap, parse_list, RobotArgs, MAX_TIME_SAMPLES};
use crate::commands::dynamics::options;
use crate::joints::JointNames;
use crate::output::{check_output_files, print_json};
use crate::{CliError, CliResult};

/// Options of `arkad excite`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Duration of the trajectory (s); a whole number of periods of the base frequency.
    #[arg(long, default_value_t = 10.0)]
    duration: f64,
    /// Harmonics of the Fourier series per joint (at least 2).
    #[arg(long, default_value_t = 5)]
    harmonics: usize,
    /// Base (fundamental) frequency (Hz); 1/duration when omitted.
    #[arg(long)]
    base_frequency: Option<f64>,
    /// Seed of the search: the same seed gives the same trajectory.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Cost evaluations of the search.
    #[arg(long, default_value_t = 600)]
    iterations: usize,
    /// Regressor samples per period at which the condition number is evaluated.
    #[arg(long, default_value_t = 100)]
    samples: usize,
    /// Velocity limits replacing the model's: one value for every joint or one per joint
    /// (default: the model's, else 2 rad/s or 0.5 m/s).
    #[arg(long)]
    qdlim: Option<String>,
    /// Acceleration limits replacing the model's: one value for every joint or one per joint
    /// (default: the model's, else 5 rad/s² or 2 m/s²).
    #[arg(long)]
    qddlim: Option<String>,
    /// Rigid bodies only: condition the base regressor without drive parameters.
    #[arg(long)]
    rigid: bool,
    /// Sampling interval of the CSV (s); at most 10⁷ samples over --duration.
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// The CSV file to write (standard output without it).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the summary as JSON (with --out, so the CSV does not share standard output).
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    names: JointNames,
}

/// Searches with at least this many evaluations get a progress bar.
const PROGRESS_MIN_EVALUATIONS: usize = 200;

/// The CSV header `t,q1,…,qn,qd1,…,qdn,qdd1,…,qddn`, joint columns headed by `headings`.
fn header(headings: JointHeadings) -> String {
    let mut cols = vec!["t".to_string()];
    for prefix in ["q", "qd", "qdd"] {
        cols.extend(headings.headings(prefix));
    }
    cols.join(",")
}

/// Optimises the trajectory, writes the CSV and prints the condition number.
pub fn run(args: Args) -> CliResult {
    if args.json && args.out.is_none() {
        return Err(CliError::Input(
            "--json needs --out FILE: without it the CSV goes to standard output".into(),
        ));
    }
    check_output_files([("--out", args.out.as_deref())])?;
    let model = args.robot.load(false)?.model;
    let dyn_options = options(args.rigid);
    if !(args.dt > 0.0 && args.dt.is_finite()) {
        return Err(CliError::Input(format!(
            "--dt: {} must be positive and finite",
            args.dt
        )));
    }
    if args.duration > 0.0 {
        check_cap(
            "--dt",
            format!("{} over {} s", args.dt, args.duration),
            args.duration / args.dt,
            "samples",
            MAX_TIME_SAMPLES,
        )?;
    }
    let limits = |flag: &str, v: &Option<String>| -> Result<Option<Vec<f64>>, CliError> {
        v.as_deref()
            .map(|t| {
                let v = parse_list(flag, t)?;
                if v.len() != 1 && v.len() != model.nq() {
                    return Err(CliError::Input(format!(
                        "{flag}: one value or {} values, got {}",
                        model.nq(),
                        v.len()
                    )));
                }
                Ok(v)
            })
            .transpose()
    };
    let settings = ExcitationSettings {
        duration: args.duration,
        harmonics: args.harmonics,
        base_frequency: args.base_frequency,
        samples: args.samples,
        iterations: args.iterations,
        seed: args.seed,
        velocity_limits: limits("--qdlim", &args.qdlim)?,
        acceleration_limits: limits("--qddlim", &args.qddlim)?,
        options: dyn_options,
        ..ExcitationSettings::default()
    };
    settings.validate()?;
    let base = BaseParameters::compute(&model, dyn_options, &BaseParameterSettings::default())?;
    let bar = if std::io::stderr().is_terminal() && args.iterations >= PROGRESS_MIN_EVALUATIONS {
        indicatif::ProgressBar::with_draw_target(
            Some(args.iterations as u64),
            indicatif::ProgressDrawTarget::stderr(),
        )
    } else {
        indicatif::ProgressBar::hidden()
    };
    let result = optimize_excitation(&model, &base, &settings, |done, _| {
        bar.set_position(done as u64)
    })?;
    bar.finish_and_clear();

    let n = model.nq();
    let mut out: Box<dyn Write> = match &args.out {
        Some(p) => Box::new(std::io::BufWriter::new(
            std::fs::File::create(p)
                .map_err(|e| CliError::Input(format!("{}: {e}", p.display())))?,
        )),
        None => Box::new(std::io::BufWriter::new(std::io::stdout().lock())),
    };
    writeln!(out, "{}", header(args.names.headings(&model.dof_names())))?;
    let samples = (args.duration / args.dt).round() as usize;
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut line = String::new();
    for k in 0..=samples {
        let t = (k as f64 * args.dt).min(args.duration);
        result.trajectory.evaluate(t, &mut q, &mut qd, &mut qdd);
        line.clear();
        line.push_str(&t.to_string());
        for v in q.iter().chain(&qd).chain(&qdd) {
            line.push(',');
            line.push_str(&v.to_string());
        }
        writeln!(out, "{line}")?;
    }
    out.flush()?;
    drop(out);

    result.trajectory.evaluate(0.0, &mut q, &mut qd, &mut qdd);
    let names = model.dof_names();
    let violated: Vec<String> = if result.limits_ok {
        Vec::new()
    } else {
        (0..n)
            .filter(|&j| {
                let [_, _, v, a, e] = result.limits[j];
                result.peak_qd[j] > v || result.peak_qdd[j] > a || result.peak_tau[j] > e
            })
            .map(|j| names[j].to_string())
            .collect()
    };
    if args.json {
        let mut answer = json!({
            "robot": model.name(),
            "condition_number": result.condition,
            "n_base": base.count(),
            "duration": args.duration,
            "base_frequency": settings.frequency(),
            "harmonics": args.harmonics,
            "seed": args.seed,
            "samples": samples + 1,
            "evaluations": result.evaluations,
            "q0": q,
            "peak_qd": result.peak_qd.as_slice(),
            "peak_qdd": result.peak_qdd.as_slice(),
            "peak_tau": result.peak_tau.as_slice(),
            "limits_ok": result.limits_ok,
        });
        let keys = ["q0", "peak_qd", "peak_qdd", "peak_tau"];
        args.names.apply(&model, &mut answer, &keys);
        return print_json(&answer);
    }
    let q0 = q
        .iter()
        .map(|v| format!("{v:.6}"))
        .collect::<Vec<_>>()
        .join(",");
    let mut text = format!(
        "{}: Fourier excitation, {} harmonics at {} Hz over {} s (seed {}): condition number {:.4} of the {} base parameters ({} evaluations)\nstarts and ends at rest at q = {q0}\n",
        model.name(),
        args.harmonics,
        settings.frequency(),
        args.duration,
        args.seed,
        result.condition,
        base.count(),
        result.evaluations,
    );
    text.push_str(&format!(
        "{:>10} {:>12} {:>12} {:>12}\n",
        "joint", "peak |qd|", "peak |qdd|", "peak |tau|"
    ));
    for j in 0..n {
        text.push_str(&format!(
            "{:>10} {:>12.4} {:>12.4} {:>12.4}\n",
            names[j], result.peak_qd[j], result.peak_qdd[j], result.peak_tau[j]
        ));
    }
    if !violated.is_empty() {
        text.push_str(&format!(
            "warning: the torque limits could not all be met (joints {})\n",
            violated.join(", ")
        ));
    }
    // With the CSV on standard output the summary goes to standard error.
    if args.out.is_some() {
        out!("{text}")?;
    } else {
        eprint!("{text}");
    }
    Ok(())
}
