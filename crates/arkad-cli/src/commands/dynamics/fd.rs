//! `arkad fd`: forward dynamics, the joint accelerations a torque produces at a state, and with
//! `--derivatives` their partial derivatives.

use arkad::dynamics::{aba, aba_derivatives};
use serde_json::json;

use crate::args::{OutputFormat, RobotArgs, StateArgs};
use crate::commands::dynamics::{matrix_rows, options, parse_vector, print_matrix};
use crate::joints::JointNames;
use crate::output::{clean, print_json};
use crate::CliResult;

/// Options of `arkad fd`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    state: StateArgs,
    /// Joint torques or forces (N·m or N); zero when omitted.
    #[arg(long, allow_hyphen_values = true)]
    tau: Option<String>,
    /// Rigid bodies only: leave out motor inertia and friction.
    #[arg(long)]
    rigid: bool,
    /// Also print ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ = M⁻¹.
    #[arg(long)]
    derivatives: bool,
    #[command(flatten)]
    output: OutputFormat,
    #[command(flatten)]
    names: JointNames,
}

/// Prints q̈ = M⁻¹(τ − h − τ_f).
pub fn run(args: Args) -> CliResult {
    let model = args.robot.load(false)?.model;
    let q = args.state.positions(&model)?;
    let qd = parse_vector(&model, "--qd", args.state.qd.as_deref())?;
    let tau = parse_vector(&model, "--tau", args.tau.as_deref())?;
    let o = options(args.rigid);
    let mut data = model.data();
    let qdd = aba(&model, &mut data, &q, &qd, &tau, &o)?.clone();
    let derivatives = if args.derivatives {
        let d = aba_derivatives(&model, &mut data, &q, &qd, &tau, &o)?;
        Some((d.dqdd_dq.clone(), d.dqdd_dqd.clone(), d.dqdd_dtau.clone()))
    } else {
        None
    };
    if args.output.json {
        let mut v = json!({"robot": model.name(), "rigid": args.rigid, "qdd": qdd.as_slice(), "warnings": model.limit_violations(&q)});
        if let Some((dq, dqd, dtau)) = &derivatives {
            v["dqdd_dq"] = json!(matrix_rows(dq));
            v["dqdd_dqd"] = json!(matrix_rows(dqd));
            v["dqdd_dtau"] = json!(matrix_rows(dtau));
        }
        args.names.apply(&model, &mut v, &["qdd"]);
        return print_json(&v);
    }
    for w in model.limit_violations(&q) {
        eprintln!("warning: {w}");
    }
    let kind = if args.rigid {
        "rigid bodies"
    } else {
        "with motor inertia and friction"
    };
    outln!("{} ({kind}): q̈ = M⁻¹(τ − h − τ_f)", model.name())?;
    for (k, name) in model.dof_names().iter().enumerate() {
        outln!("  {name:<12} {:>14.6}", clean(qdd[k]))?;
    }
    if let Some((dq, dqd, dtau)) = &derivatives {
        print_matrix("∂q̈/∂q", dq)?;
        print_matrix("∂q̈/∂q̇", dqd)?;
        print_matrix("∂q̈/∂τ = M⁻¹", dtau)?;
    }
    Ok(())
}
