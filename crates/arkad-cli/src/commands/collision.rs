//! `arkad collision`: self-collision and obstacle checks of a robot with collision geometry.
//!
//! One configuration (`--q` or the SRDF group state `--state`), or with `--batch` JSON lines
//! `{"q": […]}` (a list, or an object keyed by joint name) on standard input,
//! one answer per line as `arkad eval` does (a bad line gets `{"error": "…"}`). The answer:
//! `{"in_collision", "min_distance", "pairs": [{"a", "b", "collision", "distance",
//! "point_a", "point_b"}]}`, one entry per active pair, links named as in the URDF, points
//! in the world frame, distance 0 for intersecting pairs.
//!
//! The SRDF's `<disable_collisions>` come from `--srdf`, or else from the file
//! `srdf/NAME.srdf` beside the package's `urdf/` folder (the ROS description layout), as
//! every command reads it; the meshes are read with the package paths every command takes.

use std::path::{Path, PathBuf};

use arkad::collision::{CollisionChecker, CollisionData, CollisionOptions, MeshMode, Scene};
use serde_json::{json, Map, Value};

use crate::args::{configuration, OutputFormat, RobotArgs};
use crate::joints::joint_vector;
use crate::output::print_json;
use crate::stream::{answer_lines, error_record, line_text};
use crate::{CliError, CliResult};

/// Options of `arkad collision`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Joint values, comma separated, root to tip (rad or m); not with --batch.
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present_any = ["batch", "state"],
        conflicts_with = "state"
    )]
    q: Option<String>,
    /// A group state of the SRDF instead of --q.
    #[arg(long, conflicts_with = "batch")]
    state: Option<String>,
    #[command(flatten)]
    check: CheckArgs,
    /// JSON lines {"q": [...]} on standard input, one answer per line.
    #[arg(long, conflicts_with = "q")]
    batch: bool,
    #[command(flatten)]
    output: OutputFormat,
}

/// The collision options shared by the commands that check what they compute (`collision`,
/// `ik --collision-free`, `path`, `traj topp`, `workspace --collision-free`).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct CheckArgs {
    /// Obstacles fixed in the world: a TOML scene file (`arkad::collision::Scene`).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Test the convex hulls of the meshes (faster, conservative) instead of their triangles.
    #[arg(long)]
    pub hull: bool,
}

impl CheckArgs {
    /// How meshes are represented.
    pub fn mode(&self) -> MeshMode {
        if self.hull {
            MeshMode::ConvexHull
        } else {
            MeshMode::Exact
        }
    }

    /// Whether a flag was given.
    pub fn given(&self) -> bool {
        self.scene.is_some() || self.hull
    }

    /// [`build_checker`] with these options.
    pub fn checker(&self, model: &arkad::Model, robot: &str) -> Result<CollisionChecker, CliError> {
        build_checker(model, robot, self.scene.as_deref(), self.mode())
    }
}

/// The names of pair `k` as a JSON list `["a", "b"]`.
pub fn pair_json(checker: &CollisionChecker, k: usize) -> Value {
    let (a, b) = checker.pair_names(k);
    json!([a, b])
}

/// Builds the checker and answers.
pub fn run(args: Args) -> CliResult {
    if args.batch {
        args.robot.reject_stdin("collision --batch")?;
    }
    let model = args.robot.load_for_drawing(false)?.model;
    let checker = args.check.checker(&model, &args.robot.robot)?;
    let mut data = checker.data();
    if args.batch {
        return answer_lines(std::io::stdin().lock(), std::io::stdout().lock(), |line| {
            answer_line(&checker, &mut data, line)
        });
    }
    let q = configuration(&model, args.q.as_deref(), args.state.as_deref(), false)?;
    let answer = check(&checker, &mut data, &q)?;
    if args.output.json {
        return print_json(&answer);
    }
    print_text(&answer)
}

/// The checker of `model` (loaded from `robot`, the robot argument as given, with its meshes
/// read and its SRDF applied) and the obstacles of `scene`. A model without collision
/// geometry is an error.
pub fn build_checker(
    model: &arkad::Model,
    robot: &str,
    scene: Option<&Path>,
    mode: MeshMode,
) -> Result<CollisionChecker, CliError> {
    let mut options = CollisionOptions::new();
    options.mesh_mode = mode;
    if let Some(path) = scene {
        options.scene =
            Scene::from_file(path).map_err(|e| CliError::Input(format!("--scene: {e}")))?;
    }
    if model.geometry().iter().all(|g| g.collisions.is_empty()) {
        return Err(CliError::Input(format!(
            "{robot}: the model has no collision geometry"
        )));
    }
    Ok(CollisionChecker::new(model, &options)?)
}

/// Whether `model` has collision geometry and every collision mesh of it was read, so that a
/// checker can be built on it.
pub fn has_checkable_geometry(model: &arkad::Model) -> bool {
    let mut collisions = model
        .geometry()
        .iter()
        .flat_map(|g| &g.collisions)
        .peekable();
    collisions.peek().is_some()
        && collisions.all(|c| c.shape.mesh().is_none_or(|m| m.data.is_some()))
}

/// The answer for one configuration.
pub fn check(checker: &CollisionChecker, d: &mut CollisionData, q: &[f64]) -> arkad::Result<Value> {
    let pairs = checker.distances(d, q)?;
    let mut list = Vec::with_capacity(pairs.len());
    let mut min_distance = f64::INFINITY;
    for (k, p) in pairs.iter().enumerate() {
        let (a, b) = checker.pair_names(k);
        min_distance = min_distance.min(p.distance);
        list.push(json!({
            "a": a,
            "b": b,
            "collision": p.collision,
            "distance": p.distance,
            "point_a": [p.point_a.x, p.point_a.y, p.point_a.z],
            "point_b": [p.point_b.x, p.point_b.y, p.point_b.z],
        }));
    }
    let in_collision = pairs.iter().any(|p| p.collision);
    Ok(json!({
        "in_collision": in_collision,
        // No pair (JSON has no infinity): null.
        "min_distance": min_distance.is_finite().then_some(min_distance),
        "pairs": list,
    }))
}

/// The answer to one line of `--batch`: `{"q": […]}` (a list, or an object keyed by joint
/// name) in, [`check`]'s object or an error record out.
pub fn answer_line(checker: &CollisionChecker, d: &mut CollisionData, line: &[u8]) -> Value {
    let answer = line_text(line).and_then(|text| {
        let req: Value =
            serde_json::from_str(text).map_err(|e| format!("not a JSON object: {e}"))?;
        let req: &Map<String, Value> = req.as_object().ok_or("not a JSON object")?;
        if let Some(key) = req.keys().find(|k| k.as_str() != "q") {
            return Err(format!("unknown key {key:?} (the key is \"q\")"));
        }
        let q = req.get("q").ok_or("missing \"q\"")?;
        let q = joint_vector(checker.model(), "q", q)?;
        check(checker, d, &q).map_err(|e| e.to_string())
    });
    answer.unwrap_or_else(error_record)
}

/// One line per pair, colliding ones first, then the summary.
fn print_text(answer: &Value) -> CliResult {
    let pairs = answer["pairs"].as_array().map(Vec::as_slice).unwrap_or(&[]);
    let mut order: Vec<&Value> = pairs.iter().collect();
    order.sort_by(|x, y| {
        let d = |v: &Value| v["distance"].as_f64().unwrap_or(f64::INFINITY);
        d(x).total_cmp(&d(y))
    });
    for p in order {
        let flag = if p["collision"].as_bool() == Some(true) {
            "COLLISION"
        } else {
            "free"
        };
        outln!(
            "{:<24} {:<24} {flag:<9} {:.6} m",
            p["a"].as_str().unwrap_or(""),
            p["b"].as_str().unwrap_or(""),
            p["distance"].as_f64().unwrap_or(f64::NAN)
        )?;
    }
    outln!(
        "in collision: {}; minimum distance {} m over {} pairs",
        answer["in_collision"],
        answer["min_distance"]
            .as_f64()
            .map_or("-".into(), |d| format!("{d:.6}")),
        pairs.len()
    )?;
    Ok(())
}

/// The collision check of a sampled joint trajectory (`arkad path`, `arkad traj topp`): run
/// whenever the model has collision geometry or a scene is given.
pub enum SampleCheck {
    /// The model has no collision geometry and there is no scene: nothing to check.
    Nothing,
    /// The model has collision geometry that cannot be used (a mesh that was not read), and
    /// no collision flag asked for the check: why it was skipped.
    Skipped(String),
    /// The checker.
    Run(Box<CollisionChecker>),
}

impl SampleCheck {
    /// The check for `model` (loaded with its meshes from `robot`). With `--scene` or `--hull`
    /// a checker that cannot be built is an error; without, the check is skipped.
    pub fn new(model: &arkad::Model, robot: &str, check: &CheckArgs) -> Result<Self, CliError> {
        let geometry = model.geometry().iter().any(|g| !g.collisions.is_empty());
        if !geometry && !check.given() {
            return Ok(Self::Nothing);
        }
        match check.checker(model, robot) {
            Ok(c) => Ok(Self::Run(Box::new(c))),
            Err(CliError::Input(why) | CliError::NoSolution(why) | CliError::Output(why))
                if !check.given() =>
            {
                Ok(Self::Skipped(why))
            }
            Err(e) => Err(e),
        }
    }

    /// The first colliding sample of `q` (sample `k` at time `t(k)`): the JSON keys
    /// `"collision_checked"` and `"first_collision"` (`{"t", "sample", "a", "b"}` or null)
    /// into `json`, and the one line of text output (`None` with nothing to check).
    pub fn report<Q: AsRef<[f64]>>(
        &self,
        q: &[Q],
        t: impl Fn(usize) -> f64,
        json: &mut Value,
    ) -> Result<Option<String>, CliError> {
        let checker = match self {
            Self::Nothing => {
                json["collision_checked"] = json!(false);
                json["first_collision"] = Value::Null;
                return Ok(None);
            }
            Self::Skipped(why) => {
                json["collision_checked"] = json!(false);
                json["first_collision"] = Value::Null;
                return Ok(Some(format!("collision: not checked ({why})")));
            }
            Self::Run(c) => c,
        };
        let mut d = checker.data();
        let hit = arkad::collision::first_collision(checker, &mut d, q)?;
        json["collision_checked"] = json!(true);
        let line = match hit {
            Some(h) => {
                let (a, b) = checker.pair_names(h.pair);
                let time = t(h.sample);
                json["first_collision"] = json!({"t": time, "sample": h.sample, "a": a, "b": b});
                format!(
                    "first collision at t = {time:.6} s (sample {}): {a} with {b}",
                    h.sample
                )
            }
            None => {
                json["first_collision"] = Value::Null;
                format!(
                    "collision-free: {} samples, {} pairs checked",
                    q.len(),
                    checker.pair_count()
                )
            }
        };
        Ok(Some(line))
    }
}
