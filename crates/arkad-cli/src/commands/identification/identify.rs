//! `arkad identify`: dynamic parameters from a measured log (`arkad::identification`): base
//! parameters with standard deviations, fit quality per joint, consistency, optional
//! validation on a second log, an SVG/summary report and the identified model.
//!
//! JSON: `"robot"`, `"method"`, `"n_base"`, `"parameters"` (a list of `{"name", "expression",
//! "value", "std", "relative_std"}`, relative in percent), `"rms_residual"` (per joint, on the
//! identification data), `"rms_validation"` (per joint, with `--validate`), `"sigma"`,
//! `"condition_number"`, `"rows"`, `"lambda"` (damped), `"std_meaning"`, `"consistency"`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use arkad::identification::DEFAULT_MIN_VELOCITY;
use arkad::identification::{
    estimate, log_from_table, model_with_parameters, parameters, prepare, std_meaning,
    BaseParameterSettings, BaseParameters, Estimate, EstimationSettings, LambdaChoice, Method,
    Observations, ParameterSet, PreprocessSettings, Samples,
};
use arkad::model::toml::to_toml_string;
use arkad::model::urdf::to_urdf_string;
use arkad::Model;
use nalgebra::DVector;
use serde_json::{json, Value};

use crate::args::RobotArgs;
use crate::commands::dynamics::options;
use crate::joints::{read_joint_table, JointNames};
use crate::output::{check_output_dir, check_output_files, print_json};
use crate::render;
use crate::{CliError, CliResult};

/// Estimators.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum MethodArg {
    /// Ordinary least squares on the base parameters.
    Ols,
    /// Weighted least squares (per-joint noise from the residual).
    Wls,
    /// Damped least squares around the prior (standard parameters).
    Damped,
    /// Physically consistent standard parameters (semidefinite constraints).
    Consistent,
}

/// Options of `arkad identify`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// The measured log: CSV with header t,q1…,[qd1…,qdd1…,]tau1… (columns by name; the
    /// joint columns may be headed by joint name, q:NAME, tau:NAME, …).
    #[arg(long)]
    data: PathBuf,
    /// The estimator.
    #[arg(long, value_enum, default_value = "ols")]
    method: MethodArg,
    /// A robot description whose parameters are the prior π₀ (default: ROBOT's own).
    #[arg(long)]
    prior: Option<String>,
    /// λ of the damped method: a number ≥ 0, `gcv` (default) or `lcurve`.
    #[arg(long)]
    lambda: Option<String>,
    /// Leave the drive parameters (motor inertia, friction) out of the parameter set.
    #[arg(long)]
    rigid: bool,
    /// A second log whose torques the identified model predicts.
    #[arg(long)]
    validate: Option<PathBuf>,
    /// Write measured-vs-predicted torque plots (SVG) and a summary into this directory.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Write the identified model (the consistent estimate) to FILE.toml or FILE.urdf.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Cut-off of the zero-phase low-pass filter (Hz); by default the log is filtered only
    /// when q̇ or q̈ must be differentiated from q.
    #[arg(long)]
    cutoff: Option<f64>,
    /// Keep every N-th sample.
    #[arg(long, default_value_t = 1)]
    decimate: usize,
    /// Rows of joints slower than this are dropped when Coulomb friction is identified
    /// (rad/s or m/s).
    #[arg(long, default_value_t = DEFAULT_MIN_VELOCITY)]
    min_velocity: f64,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    names: JointNames,
}

/// Logs with at least this many samples get a progress bar.
const PROGRESS_MIN_SAMPLES: usize = 2000;

fn lambda_choice(args: &Args) -> Result<LambdaChoice, CliError> {
    let Some(text) = args.lambda.as_deref() else {
        return Ok(LambdaChoice::Gcv);
    };
    if args.method != MethodArg::Damped {
        return Err(CliError::Input(
            "--lambda applies to --method damped only".into(),
        ));
    }
    match text.trim().to_ascii_lowercase().as_str() {
        "gcv" => Ok(LambdaChoice::Gcv),
        "lcurve" | "l-curve" => Ok(LambdaChoice::LCurve),
        t => t
            .parse::<f64>()
            .ok()
            .filter(|l| *l >= 0.0 && l.is_finite())
            .map(LambdaChoice::Fixed)
            .ok_or_else(|| {
                CliError::Input(format!(
                    "--lambda: '{text}' is neither a non-negative number, gcv nor lcurve"
                ))
            }),
    }
}

/// Reads and prepares a log; errors about its contents (too few samples to filter, uneven
/// sampling) name the file.
fn load_samples(path: &Path, model: &Model, pre: &PreprocessSettings) -> Result<Samples, CliError> {
    let log = log_from_table(&read_joint_table(path, &model.dof_names())?, model.nq())?;
    prepare(&log, pre).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))
}

/// Refuses a log with fewer equations than base parameters, naming the file and the samples
/// needed (each sample gives one equation per joint, less the rows dropped below
/// `--min-velocity`).
fn check_enough_rows(
    path: &Path,
    obs: &Observations,
    samples: &Samples,
    base: &BaseParameters,
) -> CliResult {
    let (rows, needed) = (obs.rows(), base.count().max(1));
    if rows >= needed {
        return Ok(());
    }
    Err(CliError::Input(format!(
        "{}: {} samples give {rows} equations for {needed} base parameters: at least {} samples are needed",
        path.display(),
        samples.len(),
        needed.div_ceil(obs.nq.max(1))
    )))
}

fn progress_bar(samples: usize) -> indicatif::ProgressBar {
    if std::io::stderr().is_terminal() && samples >= PROGRESS_MIN_SAMPLES {
        indicatif::ProgressBar::with_draw_target(
            Some(samples as u64),
            indicatif::ProgressDrawTarget::stderr(),
        )
    } else {
        indicatif::ProgressBar::hidden()
    }
}

fn stack(
    model: &Model,
    args: &Args,
    samples: &Samples,
    min_velocity: f64,
) -> Result<Observations, CliError> {
    let bar = progress_bar(samples.len());
    let obs = Observations::build(
        model,
        options(args.rigid),
        samples,
        min_velocity,
        |done, _| bar.set_position(done as u64),
    )?;
    bar.finish_and_clear();
    Ok(obs)
}

/// Identifies the parameters and prints, plots and writes the results.
pub fn run(args: Args) -> CliResult {
    check_output_files([("--out", args.out.as_deref())])?;
    if let Some(dir) = &args.report {
        check_output_dir("--report", dir)?;
    }
    let model = args.robot.load(false)?.model;
    let out_format = match &args.out {
        None => None,
        Some(p) => match p.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("toml") => Some(false),
            Some(e) if e.eq_ignore_ascii_case("urdf") => Some(true),
            _ => {
                return Err(CliError::Input(format!(
                    "--out {}: the file must end in .toml or .urdf",
                    p.display()
                )))
            }
        },
    };
    let settings = EstimationSettings {
        method: match args.method {
            MethodArg::Ols => Method::Ols,
            MethodArg::Wls => Method::Wls,
            MethodArg::Damped => Method::Damped,
            MethodArg::Consistent => Method::Consistent,
        },
        lambda: lambda_choice(&args)?,
        ..EstimationSettings::default()
    };
    let pre = PreprocessSettings {
        cutoff_hz: args.cutoff,
        decimate: args.decimate,
    };
    pre.validate()?;
    let dyn_options = options(args.rigid);
    let set = ParameterSet::for_options(&dyn_options);
    let prior = match &args.prior {
        None => parameters(&model, set),
        Some(p) => {
            // The prior is read as ROBOT is: the same package paths, SRDF group, --ee, tool
            // and payload, so that its parameters are those of the same chain.
            let prior_args = RobotArgs {
                robot: p.clone(),
                ..args.robot.clone()
            };
            let prior_model = prior_args.load(false)?.model;
            let pi = parameters(&prior_model, set);
            if pi.len() != set.count(&model) || prior_model.nq() != model.nq() {
                return Err(CliError::Input(format!(
                    "--prior {p}: {} has {} joints and {} parameters, {} has {} and {}",
                    prior_model.name(),
                    prior_model.nq(),
                    pi.len(),
                    model.name(),
                    model.nq(),
                    set.count(&model)
                )));
            }
            pi
        }
    };

    let samples = load_samples(&args.data, &model, &pre)?;
    let obs = stack(&model, &args, &samples, args.min_velocity)?;
    let base = BaseParameters::compute(&model, dyn_options, &BaseParameterSettings::default())?;
    check_enough_rows(&args.data, &obs, &samples, &base)?;
    let est = estimate(&obs, &base, &prior, &settings)?;

    let validation = match &args.validate {
        None => None,
        Some(path) => {
            let s = load_samples(path, &model, &pre)?;
            let v = stack(&model, &args, &s, args.min_velocity)?;
            let rms = v.rms_per_joint(&(&v.tau - est.predict(&base, &v)));
            Some((s, rms))
        }
    };

    let identified = match out_format {
        None => None,
        Some(urdf) => {
            let m = model_with_parameters(&model, set, est.consistent_parameters().as_slice())?;
            Some((m, urdf))
        }
    };
    if let (Some((m, urdf)), Some(path)) = (&identified, &args.out) {
        let text = if *urdf {
            to_urdf_string(m)
        } else {
            to_toml_string(m)
        };
        std::fs::write(path, text)
            .map_err(|e| CliError::Output(format!("--out {}: {e}", path.display())))?;
    }

    let mut summary = summary_json(&model, &base, &est, validation.as_ref().map(|v| &v.1))?;
    args.names
        .apply(&model, &mut summary, &["rms_residual", "rms_validation"]);
    let text = summary_text(&model, &base, &est, validation.as_ref().map(|v| &v.1));
    if let Some(dir) = &args.report {
        write_report(
            dir,
            &model,
            &args,
            &base,
            &est,
            &samples,
            validation.as_ref().map(|v| &v.0),
            &summary,
            &text,
        )?;
    }
    if args.json {
        print_json(&summary)
    } else {
        out!("{text}")
    }
}

/// The JSON of `--json`: the library's summary (shared with the Python bindings) and the
/// robot's name.
fn summary_json(
    model: &Model,
    base: &BaseParameters,
    est: &Estimate,
    rms_validation: Option<&DVector<f64>>,
) -> Result<Value, CliError> {
    let mut v = serde_json::to_value(est.summary(base, rms_validation))
        .map_err(|e| CliError::Output(e.to_string()))?;
    v["robot"] = json!(model.name());
    Ok(v)
}

fn summary_text(
    model: &Model,
    base: &BaseParameters,
    est: &Estimate,
    rms_validation: Option<&DVector<f64>>,
) -> String {
    let names = base.names();
    let expressions = base.expressions();
    let rel = est.relative_std_percent();
    let mut s = format!(
        "{}: {} estimate of {} base parameters from {} equations, condition number {:.4e}{}\n",
        model.name(),
        est.method.name(),
        base.count(),
        est.rows,
        est.condition,
        est.lambda
            .map_or(String::new(), |l| format!(", λ = {l:.4e}"))
    );
    s.push_str(&format!(
        "{:>8} {:>14} {:>12} {:>9}  expression\n",
        "name", "value", "std", "std %"
    ));
    for i in 0..base.count() {
        s.push_str(&format!(
            "{:>8} {:>14.6e} {:>12.4e} {:>9.3}  {}\n",
            names[i], est.base[i], est.base_std[i], rel[i], expressions[i]
        ));
    }
    s.push_str(&format!("std: {}\n", std_meaning(est.method)));
    s.push_str(&format!(
        "{:>10} {:>14} {:>14}{}\n",
        "joint",
        "rms residual",
        "noise σ",
        if rms_validation.is_some() {
            format!(" {:>14}", "rms validation")
        } else {
            String::new()
        }
    ));
    for (j, name) in model.dof_names().iter().enumerate() {
        s.push_str(&format!(
            "{:>10} {:>14.6e} {:>14.6e}{}\n",
            name,
            est.rms_residual[j],
            est.sigma[j],
            rms_validation.map_or(String::new(), |r| format!(" {:>14.6e}", r[j]))
        ));
    }
    let c = &est.consistency;
    let bad: Vec<String> = c
        .links
        .iter()
        .filter(|l| !l.consistent)
        .map(|l| (l.link + 1).to_string())
        .collect();
    if est.method == Method::Consistent {
        s.push_str(&format!(
            "physically consistent: every body has m > 0 and a positive semidefinite pseudo-inertia; base parameters within {:.2} σ of OLS\n",
            c.max_deviation_sigma
        ));
    } else {
        s.push_str(&format!(
            "consistency: {}; the nearest consistent set {} (max deviation {:.2} σ){}\n",
            if bad.is_empty() {
                "every body of the completed estimate is consistent".to_string()
            } else {
                format!(
                    "bodies {} of the completed estimate are not",
                    bad.join(", ")
                )
            },
            if c.exists_near {
                "exists near the estimate"
            } else {
                "is not near the estimate"
            },
            c.max_deviation_sigma,
            if c.changed_links.is_empty() {
                String::new()
            } else {
                format!(
                    ", changing bodies {}",
                    c.changed_links
                        .iter()
                        .map(|i| (i + 1).to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            }
        ));
    }
    s
}

#[allow(clippy::too_many_arguments)]
fn write_report(
    dir: &Path,
    model: &Model,
    args: &Args,
    base: &BaseParameters,
    est: &Estimate,
    samples: &Samples,
    validation: Option<&Samples>,
    summary: &Value,
    text: &str,
) -> CliResult {
    let io = |e: std::io::Error| CliError::Output(format!("--report {}: {e}", dir.display()));
    std::fs::create_dir_all(dir).map_err(io)?;
    std::fs::write(dir.join("summary.txt"), text).map_err(io)?;
    std::fs::write(
        dir.join("summary.json"),
        serde_json::to_string_pretty(summary).unwrap_or_default(),
    )
    .map_err(io)?;
    let mut logs = vec![("identification", samples)];
    if let Some(v) = validation {
        logs.push(("validation", v));
    }
    for (what, s) in logs {
        // Every row, so the curves follow the samples in time.
        let all = stack(model, args, s, 0.0)?;
        let predicted = est.predict(base, &all);
        let path = dir.join(format!("torques_{what}.svg"));
        render::identify::plot(&path, model, s, &all.tau, &predicted, what)
            .map_err(|e| CliError::Output(format!("{}: {e}", path.display())))?;
    }
    Ok(())
}
