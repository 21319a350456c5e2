//! `arkad eval`: the batch interface. Reads JSON lines `{"q": [...], "qd": [...], "qdd": [...],
//! "tau": [...]}` (only `q` required) from standard input and writes one JSON line per input
//! line, in order. A key whose inputs are missing from the line is left out; a bad line gets
//! `{"error": "…"}` and the rest go on.

use std::io::{BufRead, Write};

use arkad::kinematics::{forward_kinematics, update_frames};
use arkad::{Data, Model};
use serde_json::{json, Map, Value};

use crate::args::RobotArgs;
use crate::output::rows;
use crate::{CliError, CliResult};

/// Options of `arkad eval`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Rigid bodies only: leave out motor inertia and friction in the dynamics keys.
    #[arg(long)]
    rigid: bool,
}

/// Runs the loop over standard input.
pub fn run(args: Args) -> CliResult {
    let model = args.robot.load(false)?.model;
    let mut data = model.data();
    let stdin = std::io::stdin();
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for line in stdin.lock().lines() {
        let line = line.map_err(|e| CliError::Input(format!("reading standard input: {e}")))?;
        let reply = match evaluate(&model, &mut data, &line, args.rigid) {
            Ok(v) => v,
            Err(e) => json!({ "error": e }),
        };
        serde_json::to_writer(&mut out, &reply).map_err(|e| CliError::Output(e.to_string()))?;
        writeln!(out)?;
    }
    out.flush()?;
    Ok(())
}

/// Reads a vector field of the request: absent → `None`; wrong type or length → error.
fn vector(req: &Map<String, Value>, key: &str, n: usize) -> Result<Option<Vec<f64>>, String> {
    let Some(v) = req.get(key) else {
        return Ok(None);
    };
    let list = v
        .as_array()
        .ok_or_else(|| format!("\"{key}\" must be a list of numbers"))?;
    let values: Option<Vec<f64>> = list.iter().map(Value::as_f64).collect();
    let values = values.ok_or_else(|| format!("\"{key}\" must be a list of numbers"))?;
    if values.len() != n {
        return Err(format!(
            "\"{key}\": expected {n} values, got {}",
            values.len()
        ));
    }
    Ok(Some(values))
}

/// Evaluates one request line.
fn evaluate(model: &Model, data: &mut Data, line: &str, rigid: bool) -> Result<Value, String> {
    let req: Value = serde_json::from_str(line).map_err(|e| format!("not a JSON object: {e}"))?;
    let req = req.as_object().ok_or("not a JSON object")?;
    let n = model.nq();
    let q = vector(req, "q", n)?.ok_or("missing \"q\"")?;
    let qd = vector(req, "qd", n)?;
    let qdd = vector(req, "qdd", n)?;
    let tau = vector(req, "tau", n)?;
    forward_kinematics(model, data, &q).map_err(|e| e.to_string())?;
    update_frames(model, data);
    let joint_poses: Vec<_> = data.joint_poses(model).map(rows).collect();
    let mut reply = json!({
        "ee_pose": rows(&data.world_from_ee),
        "joint_poses": joint_poses,
    });
    let fields = reply.as_object_mut().expect("a JSON object");
    super::kinematics::jacobian::eval_keys(model, data, &q, qd.as_deref(), qdd.as_deref(), fields)?;
    super::dynamics::eval_keys(
        model,
        data,
        &q,
        qd.as_deref(),
        qdd.as_deref(),
        tau.as_deref(),
        rigid,
        fields,
    )?;
    Ok(reply)
}
