//! `arkad eval`: the batch interface. Reads JSON lines `{"q": [...], "qd": [...], "qdd": [...],
//! "tau": [...]}` (only `q` required; each a list, or an object keyed by joint name) from
//! standard input and writes one JSON line per input
//! line, in order. A key whose inputs are missing from the line is left out; a bad line gets
//! `{"error": "…"}` and the rest go on: a line that is not UTF-8 or not a JSON object, an
//! empty line, an unknown key, a wrong count, or inputs so large that a result overflows (no
//! answer is ever `null`). See [`crate::stream`].
//!
//! The lines already read when one is answered (up to [`GROUP_LINES`]) are answered together
//! ([`answer_groups`]): the quantities `arkad::batch` computes — the end-effector Jacobian
//! (of the lines without `qd`, whose Jacobian comes with J̇ otherwise), M by CRBA, h and τ by
//! RNEA, q̈ by ABA — for all of them at once, the configurations in SIMD lanes; the others by
//! the single calls, line by line. A line's answer does not depend on the lines it is read
//! with, so a pipe fed line by line gets the answers a file gets. A batched quantity that
//! fails for some line of the group (a non-finite result, a singular M) is computed line by
//! line instead, so that each line gets the single call's error.

use std::io::BufReader;

use arkad::batch::{self, BatchData};
use arkad::kinematics::{forward_kinematics, update_frames, ReferenceFrame};
use arkad::{Data, Model};
use serde_json::{json, Map, Value};

use crate::joints::{joint_vector, key_by_name, JointNames};

use crate::args::RobotArgs;
use crate::output::rows;
use crate::stream::{answer_groups, error_record, line_text, GroupLine};
use crate::CliResult;

/// The keys a request line may have.
const KEYS: [&str; 4] = ["q", "qd", "qdd", "tau"];

/// Lines answered together at most: a multiple of every lane count (4 and 8), small enough
/// that a group's answers go out at once.
pub const GROUP_LINES: usize = 64;

/// The input buffer (bytes): the lines in it are the ones already read.
const INPUT_BUFFER: usize = 64 << 10;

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
    let mut eval = Evaluator::new(&model, args.rigid);
    let input = BufReader::with_capacity(INPUT_BUFFER, std::io::stdin().lock());
    answer_groups(input, std::io::stdout().lock(), GROUP_LINES, |lines| {
        let mut answers = eval.answer_group(&mut data, lines);
        if args.names.names {
            for answer in &mut answers {
                key_by_name(&model, answer, &JOINT_KEYS);
            }
        }
        answers
    })
}

/// The answer to one line of the stream (its bytes, without the end of line): the keys its
/// inputs allow, or an error record. `rigid` leaves out motor inertia and friction. The
/// command's own path, with a group of one line.
pub fn answer_line(model: &Model, data: &mut Data, line: &[u8], rigid: bool) -> Value {
    let mut eval = Evaluator::new(model, rigid);
    let mut answers = eval.answer_group(data, &[Ok(line)]);
    answers.pop().unwrap_or_else(|| error_record("no answer"))
}

/// One parsed request line.
struct Request {
    q: Vec<f64>,
    qd: Option<Vec<f64>>,
    qdd: Option<Vec<f64>>,
    tau: Option<Vec<f64>>,
}

/// Reads a vector field of the request: absent → `None`; a list or an object keyed by joint
/// name ([`joint_vector`]), else an error.
fn vector(model: &Model, req: &Map<String, Value>, key: &str) -> Result<Option<Vec<f64>>, String> {
    req.get(key)
        .map(|v| joint_vector(model, key, v))
        .transpose()
}

/// Parses one request line.
fn parse(model: &Model, line: &[u8]) -> Result<Request, String> {
    let text = line_text(line)?;
    let req: Value = serde_json::from_str(text).map_err(|e| format!("not a JSON object: {e}"))?;
    let req = req.as_object().ok_or("not a JSON object")?;
    if let Some(key) = req.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(format!(
            "unknown key {key:?} (the keys are {})",
            KEYS.map(|k| format!("\"{k}\"")).join(", ")
        ));
    }
    Ok(Request {
        q: vector(model, req, "q")?.ok_or("missing \"q\"")?,
        qd: vector(model, req, "qd")?,
        qdd: vector(model, req, "qdd")?,
        tau: vector(model, req, "tau")?,
    })
}

/// The results of a group's batched calls for one line, each row-major, where the batch
/// computed them.
#[derive(Default, Clone, Copy)]
pub struct Batched<'a> {
    /// The end-effector Jacobian, 6 × nq (lines without `qd`).
    pub jacobian: Option<&'a [f64]>,
    /// M, nq × nq.
    pub m: Option<&'a [f64]>,
    /// h(q, q̇).
    pub h: Option<&'a [f64]>,
    /// τ(q, q̇, q̈).
    pub rnea: Option<&'a [f64]>,
    /// q̈(q, q̇, τ).
    pub aba: Option<&'a [f64]>,
}

/// One batched quantity of a group: for each line, its row of `values`, if the batch
/// computed it.
#[derive(Default)]
struct Column {
    slot: Vec<Option<usize>>,
    values: Vec<f64>,
    width: usize,
}

impl Column {
    fn row(&self, line: usize) -> Option<&[f64]> {
        let k = (*self.slot.get(line)?)?;
        Some(&self.values[k * self.width..(k + 1) * self.width])
    }

    /// Stacks the `K` inputs of the lines `pick` selects and runs the batched call `run` on
    /// them (`width` results per line); if it fails, no line has a row.
    fn fill<const K: usize>(
        &mut self,
        inputs: &mut [Vec<f64>; 3],
        requests: &[Result<Request, String>],
        width: usize,
        pick: impl for<'r> Fn(&'r Request) -> Option<[&'r [f64]; K]>,
        run: impl FnOnce(&[Vec<f64>; 3], &mut [f64]) -> arkad::Result<()>,
    ) {
        self.slot.clear();
        self.width = width;
        inputs.iter_mut().for_each(Vec::clear);
        let mut count = 0;
        for r in requests {
            let picked = r.as_ref().ok().and_then(&pick);
            self.slot.push(picked.map(|x| {
                for (buf, v) in inputs.iter_mut().zip(x) {
                    buf.extend_from_slice(v);
                }
                count += 1;
                count - 1
            }));
        }
        self.values.clear();
        self.values.resize(count * width, 0.0);
        if count == 0 || run(&*inputs, &mut self.values).is_err() {
            self.slot.fill(None);
        }
    }
}

/// The evaluator of `arkad eval`'s groups of lines: the batched workspace and the stacked
/// inputs and results of a group, reused from group to group.
pub struct Evaluator<'m> {
    model: &'m Model,
    rigid: bool,
    batch: BatchData,
    inputs: [Vec<f64>; 3],
    zeros: Vec<f64>,
    jacobian: Column,
    m: Column,
    h: Column,
    rnea: Column,
    aba: Column,
}

impl<'m> Evaluator<'m> {
    /// The evaluator for `model`; `rigid` leaves out motor inertia and friction.
    pub fn new(model: &'m Model, rigid: bool) -> Self {
        Self {
            model,
            rigid,
            batch: BatchData::new(model),
            inputs: Default::default(),
            zeros: Vec::new(),
            jacobian: Column::default(),
            m: Column::default(),
            h: Column::default(),
            rnea: Column::default(),
            aba: Column::default(),
        }
    }

    /// The answers to a group of lines, in order.
    pub fn answer_group(&mut self, data: &mut Data, lines: &[GroupLine]) -> Vec<Value> {
        let model = self.model;
        let requests: Vec<Result<Request, String>> = lines
            .iter()
            .map(|l| l.clone().and_then(|l| parse(model, l)))
            .collect();
        if model.nq() > 0 {
            self.run_batches(&requests);
        } else {
            for c in [
                &mut self.jacobian,
                &mut self.m,
                &mut self.h,
                &mut self.rnea,
                &mut self.aba,
            ] {
                c.slot.clear();
            }
        }
        requests
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let pre = Batched {
                    jacobian: self.jacobian.row(k),
                    m: self.m.row(k),
                    h: self.h.row(k),
                    rnea: self.rnea.row(k),
                    aba: self.aba.row(k),
                };
                match r {
                    Ok(r) => {
                        evaluate(model, data, r, self.rigid, &pre).unwrap_or_else(error_record)
                    }
                    Err(e) => error_record(e.clone()),
                }
            })
            .collect()
    }

    /// The batched calls of a group.
    fn run_batches(&mut self, requests: &[Result<Request, String>]) {
        let (model, nq) = (self.model, self.model.nq());
        let o = super::dynamics::options(self.rigid);
        let rigid = arkad::dynamics::DynamicsOptions::RIGID;
        let (b, inputs) = (&mut self.batch, &mut self.inputs);
        let lwa = ReferenceFrame::LocalWorldAligned;
        self.jacobian.fill(
            inputs,
            requests,
            6 * nq,
            |r| r.qd.is_none().then_some([&r.q[..]]),
            |[q, ..], out| batch::jacobian(model, b, q, lwa, out),
        );
        self.m.fill(
            inputs,
            requests,
            nq * nq,
            |r| Some([&r.q[..]]),
            |[q, ..], out| batch::crba(model, b, q, &o, out),
        );
        let zeros = &mut self.zeros;
        self.h.fill(
            inputs,
            requests,
            nq,
            |r| Some([&r.q[..], r.qd.as_deref()?]),
            |[q, qd, _], out| {
                zeros.resize(q.len(), 0.0);
                batch::rnea(model, b, [&q[..], &qd[..], &zeros[..]], &rigid, out)
            },
        );
        self.rnea.fill(
            inputs,
            requests,
            nq,
            |r| Some([&r.q[..], r.qd.as_deref()?, r.qdd.as_deref()?]),
            |[q, qd, qdd], out| batch::rnea(model, b, [&q[..], &qd[..], &qdd[..]], &o, out),
        );
        self.aba.fill(
            inputs,
            requests,
            nq,
            |r| Some([&r.q[..], r.qd.as_deref()?, r.tau.as_deref()?]),
            |[q, qd, tau], out| batch::aba(model, b, [&q[..], &qd[..], &tau[..]], &o, out),
        );
    }
}

/// Evaluates one request line; `pre` holds what the group's batched calls computed for it.
fn evaluate(
    model: &Model,
    data: &mut Data,
    req: &Request,
    rigid: bool,
    pre: &Batched,
) -> Result<Value, String> {
    let Request { q, qd, qdd, tau } = req;
    forward_kinematics(model, data, q).map_err(|e| e.to_string())?;
    update_frames(model, data);
    let joint_poses: Vec<_> = data.joint_poses(model).map(rows).collect();
    let mut fields = Map::new();
    fields.insert("ee_pose".into(), json!(rows(&data.world_from_ee)));
    fields.insert("joint_poses".into(), json!(joint_poses));
    super::kinematics::jacobian::eval_keys(
        model,
        data,
        q,
        qd.as_deref(),
        qdd.as_deref(),
        pre.jacobian,
        &mut fields,
    )?;
    super::dynamics::eval_keys(
        model,
        data,
        q,
        qd.as_deref(),
        qdd.as_deref(),
        tau.as_deref(),
        rigid,
        pre,
        &mut fields,
    )?;
    // Every answer is finite for finite inputs unless they are huge (a qd of 1e155 squares
    // past f64::MAX in the Coriolis terms); JSON would show the overflow as `null`.
    if let Some((key, _)) = fields.iter().find(|(_, v)| has_null(v)) {
        let inputs = [
            ("q", Some(q)),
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
