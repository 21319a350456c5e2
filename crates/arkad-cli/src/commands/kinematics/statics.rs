//! `arkad statics`: the joint torques that hold an end-effector wrench, `τ = Jᵀ·γ`, or the
//! least-squares wrench that measured torques imply.
//!
//! The wrench `γ = [fx, fy, fz, mx, my, mz]` is the one the end effector exerts on the
//! environment, in world axes at the end-effector origin (N, N·m); τ is what the joints must
//! supply to hold it in equilibrium, gravity aside (the environment pushes back with −γ).

use arkad::kinematics::{ee_joint_torques, wrench_from_torques, TaskSpace};
use arkad::model::JointKind;
use nalgebra::{DVector, Vector6};
use serde_json::json;

use crate::args::{parse_list, AngleUnits, Configuration, OutputFormat, RobotArgs};
use crate::joints::JointNames;
use crate::output::{clean, print_json};
use crate::{CliError, CliResult};

/// Options of `arkad statics`.
#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("load").required(true).args(["wrench", "tau"])))]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    config: Configuration,
    /// Wrench the end effector exerts on the environment: fx,fy,fz,mx,my,mz (N, N·m; world
    /// axes at the end-effector origin).
    #[arg(long, allow_hyphen_values = true)]
    wrench: Option<String>,
    /// Measured joint torques (N·m, N for prismatic joints): print the least-squares wrench.
    #[arg(long, allow_hyphen_values = true)]
    tau: Option<String>,
    #[command(flatten)]
    units: AngleUnits,
    #[command(flatten)]
    output: OutputFormat,
    #[command(flatten)]
    names: JointNames,
}

/// Prints τ for a wrench, or the wrench for τ.
pub fn run(args: Args) -> CliResult {
    let model = args.robot.load(args.units.deg)?.model;
    let q = args.config.resolve(&model, args.units.deg)?;
    let mut data = model.data();
    let n = model.nq();
    let names = model.dof_names();
    if let Some(text) = &args.wrench {
        let w = parse_list("--wrench", text)?;
        if w.len() != 6 {
            return Err(CliError::Input(format!(
                "--wrench: expected 6 values (fx,fy,fz,mx,my,mz), got {}",
                w.len()
            )));
        }
        let wrench = Vector6::from_column_slice(&w);
        let mut tau = DVector::zeros(n);
        ee_joint_torques(&model, &mut data, &q, &wrench, &mut tau)?;
        if args.output.json {
            let mut answer = json!({"robot": model.name(), "wrench": w, "tau": tau.as_slice()});
            args.names.apply(&model, &mut answer, &["tau"]);
            return print_json(&answer);
        }
        outln!(
            "{}: joint torques that hold the wrench the end effector exerts, τ = Jᵀγ:",
            model.name()
        )?;
        for (k, t) in tau.iter().enumerate() {
            let unit = if model.dof_joint(k).kind == JointKind::Revolute {
                "N·m"
            } else {
                "N"
            };
            outln!("  {:<24} {:>14.6} {unit}", names[k], clean(*t))?;
        }
        return Ok(());
    }
    let tau = parse_list("--tau", args.tau.as_deref().unwrap_or_default())?;
    if tau.len() != n {
        return Err(CliError::Input(format!(
            "--tau: {} has {n} joints, got {} values",
            model.name(),
            tau.len()
        )));
    }
    let est = wrench_from_torques(
        &model,
        &mut data,
        &q,
        &DVector::from_vec(tau),
        TaskSpace::FULL,
    )?;
    if args.output.json {
        return print_json(&json!({
            "robot": model.name(),
            "wrench": est.wrench.as_slice(),
            "residual": est.residual,
            "rank": est.rank,
        }));
    }
    let w: Vec<String> = est
        .wrench
        .iter()
        .map(|v| format!("{:.6}", clean(*v)))
        .collect();
    outln!(
        "{}: least-squares end-effector wrench [fx, fy, fz, mx, my, mz] = [{}] (N, N·m)",
        model.name(),
        w.join(", ")
    )?;
    outln!(
        "  unexplained torque |Jᵀγ − τ| = {:.3e}; Jacobian rank {}",
        est.residual,
        est.rank
    )?;
    Ok(())
}
