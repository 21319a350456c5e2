//! `arkad dynamics`: inverse dynamics at a state, τ and its parts (inertial, Coriolis, gravity,
//! friction), with M, C and g. Also the dynamics keys of `arkad eval`.

pub mod fd;
pub mod simulate;

use arkad::dynamics::{
    aba, coriolis, crba, friction_torque, gravity, nonlinear_effects, rnea, DynamicsOptions,
};
use arkad::{Data, Model};
use nalgebra::{DMatrix, DVector};
use serde_json::{json, Map, Value};

use crate::args::{parse_list, OutputFormat, RobotArgs, StateArgs};
use crate::joints::JointNames;
use crate::output::{clean, print_json};
use crate::{CliError, CliResult};

/// Options of `arkad dynamics`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    state: StateArgs,
    /// Joint accelerations (rad/s² or m/s²); zero when omitted.
    #[arg(long, allow_hyphen_values = true)]
    qdd: Option<String>,
    /// Rigid bodies only: leave out motor inertia and friction.
    #[arg(long)]
    rigid: bool,
    #[command(flatten)]
    output: OutputFormat,
    #[command(flatten)]
    names: JointNames,
}

/// The drive terms the `--rigid` switch selects.
pub fn options(rigid: bool) -> DynamicsOptions {
    if rigid {
        DynamicsOptions::RIGID
    } else {
        DynamicsOptions::FULL
    }
}

/// Parses an nq-vector option (`--qd`, `--tau`, …); zeros when absent.
pub fn parse_vector(model: &Model, flag: &str, text: Option<&str>) -> Result<Vec<f64>, CliError> {
    let Some(text) = text else {
        return Ok(vec![0.0; model.nq()]);
    };
    let v = parse_list(flag, text)?;
    if v.len() != model.nq() {
        return Err(CliError::Input(format!(
            "{flag}: {} has {} joints ({}), got {} values",
            model.name(),
            model.nq(),
            model.dof_names().join(", "),
            v.len()
        )));
    }
    Ok(v)
}

/// A matrix as row-major nested lists.
pub fn matrix_rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// Prints a matrix, one row per line.
pub fn print_matrix(name: &str, m: &DMatrix<f64>) -> CliResult {
    outln!("{name}")?;
    for r in m.row_iter() {
        outln!(
            "  [{}]",
            r.iter()
                .map(|v| format!("{:>11.6}", clean(*v)))
                .collect::<Vec<_>>()
                .join(" ")
        )?;
    }
    Ok(())
}

/// The parts of τ at one state.
struct Parts {
    tau: DVector<f64>,
    inertial: DVector<f64>,
    coriolis: DVector<f64>,
    gravity: DVector<f64>,
    friction: DVector<f64>,
    m: DMatrix<f64>,
    c: DMatrix<f64>,
}

fn parts(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    o: &DynamicsOptions,
) -> Result<Parts, CliError> {
    let (qd_v, qdd_v) = (
        DVector::from_column_slice(qd),
        DVector::from_column_slice(qdd),
    );
    let tau = rnea(model, data, q, qd, qdd, o)?.clone();
    let m = crba(model, data, q, o)?.clone();
    let c = coriolis(model, data, q, qd)?.clone();
    Ok(Parts {
        tau,
        inertial: &m * qdd_v,
        coriolis: &c * qd_v,
        gravity: gravity(model, data, q)?.clone(),
        friction: friction_torque(model, data, qd, o.friction)?.clone(),
        m,
        c,
    })
}

/// Prints τ and its parts, M, C and g.
pub fn run(args: Args) -> CliResult {
    let model = args.robot.load(false)?.model;
    let q = args.state.positions(&model)?;
    let qd = parse_vector(&model, "--qd", args.state.qd.as_deref())?;
    let qdd = parse_vector(&model, "--qdd", args.qdd.as_deref())?;
    let mut data = model.data();
    let p = parts(&model, &mut data, &q, &qd, &qdd, &options(args.rigid))?;
    let v = |x: &DVector<f64>| x.as_slice().to_vec();
    if args.output.json {
        let mut answer = json!({
            "robot": model.name(),
            "rigid": args.rigid,
            "tau": v(&p.tau),
            "inertial": v(&p.inertial),
            "coriolis": v(&p.coriolis),
            "gravity": v(&p.gravity),
            "friction": v(&p.friction),
            "M": matrix_rows(&p.m),
            "C": matrix_rows(&p.c),
            "g": v(&p.gravity),
            "warnings": model.limit_violations(&q),
        });
        let keys = ["tau", "inertial", "coriolis", "gravity", "friction", "g"];
        args.names.apply(&model, &mut answer, &keys);
        return print_json(&answer);
    }
    for w in model.limit_violations(&q) {
        eprintln!("warning: {w}");
    }
    let model_kind = if args.rigid {
        "rigid bodies"
    } else {
        "with motor inertia and friction"
    };
    outln!(
        "{} ({} joints, {model_kind}): τ = M·q̈ + C·q̇ + g + τ_f",
        model.name(),
        model.nq()
    )?;
    outln!(
        "{:<12} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "joint",
        "tau",
        "inertial",
        "coriolis",
        "gravity",
        "friction"
    )?;
    for (k, name) in model.dof_names().iter().enumerate() {
        let row = [
            p.tau[k],
            p.inertial[k],
            p.coriolis[k],
            p.gravity[k],
            p.friction[k],
        ];
        outln!(
            "{name:<12} {}",
            row.map(|x| format!("{:>12.6}", clean(x))).join(" ")
        )?;
    }
    print_matrix("M (joint-space inertia)", &p.m)?;
    print_matrix("C (Coriolis, Christoffel)", &p.c)?;
    outln!(
        "g  [{}]",
        p.gravity
            .iter()
            .map(|x| format!("{:.6}", clean(*x)))
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The dynamics keys of one `arkad eval` request: `M`, `g`, `rnea` and `h`, `C`, `friction`
/// (needs qd, qdd as listed), `aba` (needs qd, tau). `friction` is −τ_f, the torque friction
/// exerts on the joints. `pre` holds what the group's batched calls computed for this line
/// (M, h, τ, q̈); the rest, and what they did not compute, come from the single calls.
#[allow(clippy::too_many_arguments)]
pub fn eval_keys(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    tau: Option<&[f64]>,
    rigid: bool,
    pre: &crate::commands::eval::Batched,
    reply: &mut Map<String, Value>,
) -> Result<(), String> {
    let o = options(rigid);
    let e = |e: arkad::Error| e.to_string();
    let v = |x: &DVector<f64>| json!(x.as_slice());
    let m = match pre.m {
        Some(m) => json!(m.chunks_exact(model.nq().max(1)).collect::<Vec<_>>()),
        None => json!(matrix_rows(crba(model, data, q, &o).map_err(e)?)),
    };
    reply.insert("M".into(), m);
    reply.insert("g".into(), v(gravity(model, data, q).map_err(e)?));
    if let Some(qd) = qd {
        let h = match pre.h {
            Some(h) => json!(h),
            None => v(nonlinear_effects(model, data, q, qd).map_err(e)?),
        };
        reply.insert("h".into(), h);
        reply.insert(
            "C".into(),
            json!(matrix_rows(coriolis(model, data, q, qd).map_err(e)?)),
        );
        reply.insert(
            "friction".into(),
            v(&-friction_torque(model, data, qd, o.friction)
                .map_err(e)?
                .clone()),
        );
        if let Some(qdd) = qdd {
            let tau = match pre.rnea {
                Some(t) => json!(t),
                None => v(rnea(model, data, q, qd, qdd, &o).map_err(e)?),
            };
            reply.insert("rnea".into(), tau);
        }
        if let Some(tau) = tau {
            let qdd = match pre.aba {
                Some(a) => json!(a),
                None => v(aba(model, data, q, qd, tau, &o).map_err(e)?),
            };
            reply.insert("aba".into(), qdd);
        }
    }
    Ok(())
}
