//! `arkad eval`: the batch interface. Reads JSON lines `{"q": [...], "qd": [...], "qdd": [...],
//! "tau": [...]}` (only `q` required; each a list, or an object keyed by joint name) from
//! standard input and writes one JSON line per input
//! line, in order. A key whose inputs are missing from the line is left out; a bad line gets
//! `{"error": "…"}` and the rest go on: a line that is not UTF-8 or not a JSON object, an
//! empty line, an unknown key, a wrong count, or inputs so large that a result overflows (no
//! answer is ever `null`). See [`crate::stream`].

use arkad::kinematics::{forward_kinematics, update_frames};
use arkad::{Data, Model};
use serde_json::{json, Map, Value};

use crate::joints::{joint_vector, key_by_name, JointNames};

use crate::args::RobotArgs;
use crate::output::rows;
use crate::stream::{answer_lines, error_record, line_text};
use crate::CliResult;

/// The keys a request line may have.
const KEYS: [&str; 4] = ["q", "qd", "qdd", "tau"];

/// Options of `arkad eval`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Rigid bodies only: leave out motor inertia and friction in the dynamics keys.
    #[arg(long)]
    rigid: bool,
    #[command(flatten)]
    names: JointNames,
}

/// The answer keys that are one value per joint (what `--names` keys by joint name).
const JOINT_KEYS: [&str; 5] = ["g", "h", "friction", "rnea", "aba"];

/// Runs the loop over standard input.
pub fn run(args: Args) -> CliResult {
    args.robot.reject_stdin("eval")?;
    let model = args.robot.load(false)?.model;
    let mut data = model.data();
    answer_lines(std::io::stdin().lock(), std::io::stdout().lock(), |line| {
        let mut answer = answer_line(&model, &mut data, line, args.rigid);
        if args.names.names {
            key_by_name(&model, &mut answer, &JOINT_KEYS);
        }
        answer
    })
}

/// The answer to one line of the stream (its bytes, without the end of line): the keys its
/// inputs allow, or an error record. `rigid` leaves out motor inertia and friction.
pub fn answer_line(model: &Model, data: &mut Data, line: &[u8], rigid: bool) -> Value {
    match line_text(line).and_then(|text| evaluate(model, data, text, rigid)) {
        Ok(v) => v,
        Err(e) => error_record(e),
    }
}

/// Reads a vector field of the request: absent → `None`; a list or an object keyed by joint
/// name ([`joint_vector`]), else an error.
fn vector(model: &Model, req: &Map<String, Value>, key: &str) -> Result<Option<Vec<f64>>, String> {
    req.get(key)
        .map(|v| joint_vector(model, key, v))
        .transpose()
}

/// Evaluates one request line.
fn evaluate(model: &Model, data: &mut Data, line: &str, rigid: bool) -> Result<Value, String> {
    let req: Value = serde_json::from_str(line).map_err(|e| format!("not a JSON object: {e}"))?;
    let req = req.as_object().ok_or("not a JSON object")?;
    if let Some(key) = req.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(format!(
            "unknown key {key:?} (the keys are {})",
            KEYS.map(|k| format!("\"{k}\"")).join(", ")
        ));
    }
    let q = vector(model, req, "q")?.ok_or("missing \"q\"")?;
    let qd = vector(model, req, "qd")?;
    let qdd = vector(model, req, "qdd")?;
    let tau = vector(model, req, "tau")?;
    forward_kinematics(model, data, &q).map_err(|e| e.to_string())?;
    update_frames(model, data);
    let joint_poses: Vec<_> = data.joint_poses(model).map(rows).collect();
    let mut fields = Map::new();
    fields.insert("ee_pose".into(), json!(rows(&data.world_from_ee)));
    fields.insert("joint_poses".into(), json!(joint_poses));
    super::kinematics::jacobian::eval_keys(
        model,
        data,
        &q,
        qd.as_deref(),
        qdd.as_deref(),
        &mut fields,
    )?;
    super::dynamics::eval_keys(
        model,
        data,
        &q,
        qd.as_deref(),
        qdd.as_deref(),
        tau.as_deref(),
        rigid,
        &mut fields,
    )?;
    // Every answer is finite for finite inputs unless they are huge (a qd of 1e155 squares
    // past f64::MAX in the Coriolis terms); JSON would show the overflow as `null`.
    if let Some((key, _)) = fields.iter().find(|(_, v)| has_null(v)) {
        let inputs = [
            ("q", Some(&q)),
            ("qd", qd.as_ref()),
            ("qdd", qdd.as_ref()),
            ("tau", tau.as_ref()),
        ];
        let cause = largest_input(&inputs).map_or(String::new(), |(name, m)| {
            format!(" (the largest is \"{name}\", magnitude {m:e})")
        });
        return Err(format!(
            "the inputs are too large: \"{key}\" overflows{cause}"
        ));
    }
    Ok(Value::Object(fields))
}

/// The input with the entry of largest magnitude, and that magnitude: the likely cause of an
/// overflow.
fn largest_input<'a>(inputs: &[(&'a str, Option<&Vec<f64>>)]) -> Option<(&'a str, f64)> {
    inputs
        .iter()
        .filter_map(|&(name, v)| Some((name, v?.iter().fold(0.0f64, |m, x| m.max(x.abs())))))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// Whether a JSON answer holds a `null`: a number that was not finite.
fn has_null(v: &Value) -> bool {
    match v {
        Value::Null => true,
        Value::Array(a) => a.iter().any(has_null),
        Value::Object(o) => o.values().any(has_null),
        _ => false,
    }
}
