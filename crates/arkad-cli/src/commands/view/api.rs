//! The JSON API of `arkad view` (documented in the parent module): the viewer's state and
//! the answers to each request. Every answer is computed by the library; a bad request is an
//! [`ApiError`] with a 4xx status, never a panic.

use std::f64::consts::PI;

use arkad::collision::{CollisionChecker, CollisionData, CollisionOptions};
use arkad::dynamics::JointTrajectory;

use arkad::kinematics::{
    analyze_manipulability, forward_kinematics, skeleton, update_frames, world_joint_axes, Segment,
    TaskSpace,
};
use arkad::model::JointKind;
use arkad::spatial::TransformExt;
use arkad::{Data, Model};
use nalgebra::{Matrix4, Vector3};
use serde_json::{json, Map, Value};

use super::scene::Scene;
use crate::joints::{joint_table_from_text, joint_vector};
use crate::output::PoseSummary;

/// A joint value may pass its slider range by this much (rad or m): what a number loses on its
/// way through the page's JavaScript and back is far less.
const RANGE_TOLERANCE: f64 = 1e-9;

/// Range of a slider for a revolute joint without a position limit (rad).
const CONTINUOUS_HALF_RANGE: f64 = PI;

/// Range of a slider for a prismatic joint without a position limit (m).
const UNBOUNDED_PRISMATIC_HALF_RANGE: f64 = 1.0;

/// A trajectory is shown with at most this many frames (evenly spaced samples, the last one
/// included), which keeps its answer to a few megabytes.
pub const MAX_TRAJECTORY_FRAMES: usize = 300;

/// At the start configuration the largest radius of the drawn velocity ellipsoid is this
/// fraction of the figure's length.
const ELLIPSOID_DISPLAY_FRACTION: f64 = 0.15;

/// Drawn ellipsoid radii are at least this fraction of the figure's length, so that a
/// singular direction still draws (flat) instead of a degenerate matrix.
const ELLIPSOID_MIN_FRACTION: f64 = 1e-3;

/// A request the viewer cannot answer: the HTTP status and a readable message.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    /// 4xx status.
    pub status: u16,
    /// What was wrong.
    pub message: String,
}

impl ApiError {
    /// A 400 Bad Request.
    pub fn bad_request(message: impl Into<String>) -> Self {
        Self {
            status: 400,
            message: message.into(),
        }
    }
}

/// The viewer: the model, its scratch, the current configuration and the loaded trajectory.
pub struct Viewer {
    model: Model,
    data: Data,
    task: TaskSpace,
    q: Vec<f64>,
    ranges: Vec<(f64, f64)>,
    links: Vec<Segment>,
    /// Sum of the link lengths at the start configuration (m): the scale of the drawing.
    length: f64,
    /// Seconds of motion the drawn velocity ellipsoid shows (radius = σ · this).
    ellipsoid_seconds: f64,
    trajectory: Option<Value>,
    /// The links' shapes and the meshes the page may fetch.
    scene: Scene,
    /// The self-collision checker and its buffers, when the model's collision geometry can be
    /// checked (every collision mesh read).
    collision: Option<(CollisionChecker, CollisionData)>,
}

/// The slider range of each configuration variable: its position limits, ±π for a
/// revolute joint without them, ±1 m for such a prismatic joint.
fn slider_ranges(model: &Model) -> Vec<(f64, f64)> {
    (0..model.nq())
        .map(|k| {
            let j = model.dof_joint(k);
            let half = match j.kind {
                JointKind::Revolute => CONTINUOUS_HALF_RANGE,
                JointKind::Prismatic => UNBOUNDED_PRISMATIC_HALF_RANGE,
            };
            let (lo, hi) = (j.limits.lower, j.limits.upper);
            match (lo.is_finite(), hi.is_finite()) {
                (true, true) => (lo, hi),
                (true, false) => (lo, lo.max(half).max(lo + half)),
                (false, true) => (hi.min(-half).min(hi - half), hi),
                (false, false) => (-half, half),
            }
        })
        .collect()
}

fn point(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn matrix_rows(m: &Matrix4<f64>) -> [[f64; 4]; 4] {
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
}

/// A JSON number, or `null` for an infinite one (JSON has no infinity).
fn finite(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

impl Viewer {
    /// The viewer of `model`, starting at [`Model::neutral`].
    pub fn new(model: Model) -> Result<Self, arkad::Error> {
        let task = TaskSpace::from_structure(&model);
        let mut viewer = Self {
            data: model.data(),
            q: model.neutral().as_slice().to_vec(),
            ranges: slider_ranges(&model),
            task,
            links: Vec::new(),
            length: 1.0,
            ellipsoid_seconds: 1.0,
            trajectory: None,
            scene: Scene::new(&model),
            collision: CollisionChecker::new(&model, &CollisionOptions::new())
                .ok()
                .filter(|c| c.pair_count() > 0)
                .map(|c| {
                    let d = c.data();
                    (c, d)
                }),
            model,
        };
        forward_kinematics(&viewer.model, &mut viewer.data, &viewer.q)?;
        update_frames(&viewer.model, &mut viewer.data);
        skeleton(&viewer.model, &viewer.data, &mut viewer.links);
        let length: f64 = viewer.links.iter().map(|s| (s.end - s.start).norm()).sum();
        if length > 0.0 {
            viewer.length = length;
        }
        let report = analyze_manipulability(&viewer.model, &mut viewer.data, &viewer.q, task)?;
        let sigma_max = report.translational.velocity.radii.max();
        if sigma_max > 0.0 {
            viewer.ellipsoid_seconds = ELLIPSOID_DISPLAY_FRACTION * viewer.length / sigma_max;
        }
        Ok(viewer)
    }

    /// `GET /api/model`: the robot, its joints and slider ranges, and the drawing scales.
    pub fn model_json(&self) -> Value {
        let m = &self.model;
        let joints: Vec<Value> = (0..m.nq())
            .map(|k| {
                let j = m.dof_joint(k);
                json!({
                    "name": j.name,
                    "kind": j.kind.name(),
                    "unit": j.kind.unit(),
                    "lower": finite(j.limits.lower),
                    "upper": finite(j.limits.upper),
                    "min": self.ranges[k].0,
                    "max": self.ranges[k].1,
                })
            })
            .collect();
        json!({
            "name": m.name(),
            "description": m.description(),
            "nq": m.nq(),
            "joints": joints,
            "ee_frame": m.frames()[m.ee_frame()].name,
            "task": self.task.to_string(),
            "length": self.length,
            "ellipsoid_seconds": self.ellipsoid_seconds,
            "geometry": self.scene.json(),
        })
    }

    /// The links' shapes and meshes.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// `GET /api/state`: everything drawn and read out at the current configuration.
    pub fn state_json(&mut self) -> Result<Value, ApiError> {
        let q = std::mem::take(&mut self.q);
        let state = self.state_at(&q);
        self.q = q;
        state
    }

    /// The state at `q` (any finite values of the right length; limits are the caller's
    /// business).
    fn state_at(&mut self, q: &[f64]) -> Result<Value, ApiError> {
        let fail = |e: arkad::Error| ApiError::bad_request(e.to_string());
        let (model, data) = (&self.model, &mut self.data);
        forward_kinematics(model, data, q).map_err(fail)?;
        update_frames(model, data);
        skeleton(model, data, &mut self.links);
        let links: Vec<[[f64; 3]; 2]> = self
            .links
            .iter()
            .map(|s| [point(&s.start), point(&s.end)])
            .collect();
        let joints: Vec<Value> = world_joint_axes(model, data)
            .zip(&data.world_from_joint)
            .map(|(a, pose)| {
                json!({
                    "origin": point(&a.origin),
                    "axis": point(&a.direction),
                    "pose": pose.to_rows(),
                })
            })
            .collect();
        let ee_pose = data.world_from_ee;
        let ee = PoseSummary::new(&ee_pose, false).to_json();
        let report = analyze_manipulability(model, data, q, self.task).map_err(fail)?;
        let v = report.translational.velocity;
        let floor = ELLIPSOID_MIN_FRACTION * self.length;
        let mut placement = Matrix4::identity();
        for k in 0..3 {
            let r = (v.radii[k] * self.ellipsoid_seconds).max(floor);
            placement
                .fixed_view_mut::<3, 1>(0, k)
                .copy_from(&(v.axes.column(k) * r));
        }
        placement
            .fixed_view_mut::<3, 1>(0, 3)
            .copy_from(&ee_pose.translation.vector);
        let axes: Vec<[f64; 3]> = (0..3)
            .map(|k| std::array::from_fn(|r| v.axes[(r, k)]))
            .collect();
        Ok(json!({
            "q": q,
            "joints": joints,
            "links": links,
            "ee": ee,
            "ee_rpy_deg": PoseSummary::new(&ee_pose, true).rpy,
            "manipulability": {
                "task": report.task.to_string(),
                "measure": report.measure,
                "condition_number": finite(report.condition_number),
                "singular_values": report.singular_values,
            },
            "ellipsoid": {
                "axes": axes,
                "radii": v.radii.as_slice(),
                "world_from_ellipsoid": matrix_rows(&placement),
            },
            "link_poses": self.scene.link_poses(data),
            "fallback_links": self.scene.fallback_sticks(data),
            "warnings": model.limit_violations(q),
            "collision": self.collision_json(q).map_err(fail)?,
        }))
    }

    /// The `collision` entry of a state: `null` without a checker, else the links of the
    /// colliding pairs and the closest pair with its distance and witness points (as
    /// `arkad collision --json` gives them).
    fn collision_json(&mut self, q: &[f64]) -> arkad::Result<Value> {
        let Some((checker, d)) = &mut self.collision else {
            return Ok(Value::Null);
        };
        let pairs = checker.distances(d, q)?;
        let mut links: Vec<&str> = Vec::new();
        let mut colliding = Vec::new();
        for (k, _) in pairs.iter().enumerate().filter(|(_, p)| p.collision) {
            let (a, b) = checker.pair_names(k);
            colliding.push(json!([a, b]));
            links.extend([a, b]);
        }
        links.sort_unstable();
        links.dedup();
        let closest = (0..pairs.len())
            .min_by(|&i, &j| pairs[i].distance.total_cmp(&pairs[j].distance))
            .map(|k| {
                let (a, b) = checker.pair_names(k);
                let p = &pairs[k];
                json!({
                    "a": a,
                    "b": b,
                    "distance": p.distance,
                    "point_a": [p.point_a.x, p.point_a.y, p.point_a.z],
                    "point_b": [p.point_b.x, p.point_b.y, p.point_b.z],
                })
            });
        Ok(json!({
            "in_collision": !colliding.is_empty(),
            "colliding_links": links,
            "colliding_pairs": colliding,
            "closest": closest,
        }))
    }

    /// Checks one joint value against its slider range.
    fn check_value(&self, k: usize, value: f64) -> Result<(), ApiError> {
        let (lo, hi) = self.ranges[k];
        let name = &self.model.dof_joint(k).name;
        if !value.is_finite() {
            return Err(ApiError::bad_request(format!(
                "joint {name}: {value} is not a finite number"
            )));
        }
        if value < lo - RANGE_TOLERANCE || value > hi + RANGE_TOLERANCE {
            return Err(ApiError::bad_request(format!(
                "joint {name}: {value} is outside its range [{lo}, {hi}]"
            )));
        }
        Ok(())
    }

    /// `POST /api/state {"q": [...]}`: sets the whole configuration (a list in configuration
    /// order, or an object keyed by joint name); answers the new state.
    pub fn set_state(&mut self, body: &str) -> Result<Value, ApiError> {
        let request = parse_object(body)?;
        let value = request
            .get("q")
            .ok_or_else(|| ApiError::bad_request("missing \"q\""))?;
        let n = self.model.nq();
        if let Some(list) = value.as_array().filter(|l| l.len() != n) {
            return Err(ApiError::bad_request(format!(
                "\"q\": {} has {n} joints ({}), got {} values",
                self.model.name(),
                self.model.dof_names().join(", "),
                list.len()
            )));
        }
        let q = joint_vector(&self.model, "q", value).map_err(ApiError::bad_request)?;
        for (k, &v) in q.iter().enumerate() {
            self.check_value(k, v)?;
        }
        let state = self.state_at(&q)?;
        self.q = q;
        Ok(state)
    }

    /// `POST /api/joint {"joint": NAME, "value": V}`: moves one joint; answers the new state.
    pub fn set_joint(&mut self, body: &str) -> Result<Value, ApiError> {
        let request = parse_object(body)?;
        let name = request
            .get("joint")
            .and_then(Value::as_str)
            .ok_or_else(|| ApiError::bad_request("\"joint\" must be a joint name"))?;
        let value = request
            .get("value")
            .and_then(Value::as_f64)
            .ok_or_else(|| ApiError::bad_request("\"value\" must be a number"))?;
        let names = self.model.dof_names();
        let k = names.iter().position(|n| *n == name).ok_or_else(|| {
            ApiError::bad_request(format!(
                "unknown joint '{name}' (joints: {})",
                names.join(", ")
            ))
        })?;
        self.check_value(k, value)?;
        let mut q = self.q.clone();
        q[k] = value;
        let state = self.state_at(&q)?;
        self.q = q;
        Ok(state)
    }

    /// `GET /api/trajectory`: the loaded trajectory, or `null`.
    pub fn trajectory_json(&self) -> Value {
        self.trajectory.clone().unwrap_or(Value::Null)
    }

    /// `POST /api/trajectory` (CSV body) and `--traj FILE`: reads a trajectory written by
    /// `arkad traj --csv` or `arkad path --csv` (columns `t`, `q1…qn`, `qd1…`, `qdd1…` found
    /// by name, or headed by joint name, `q:NAME`, …, as `--names` writes them) and answers its frames: at most [`MAX_TRAJECTORY_FRAMES`] states with their
    /// times. Samples outside the joint limits are shown, with a warning per joint.
    pub fn load_trajectory(&mut self, source: &str, text: &str) -> Result<Value, ApiError> {
        let n = self.model.nq();
        let table = joint_table_from_text(text, source, &self.model.dof_names())
            .map_err(|e| ApiError::bad_request(e.to_string()))?;
        let q_columns = table
            .header()
            .iter()
            .filter(|c| {
                c.strip_prefix('q')
                    .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
            })
            .count();
        if q_columns != n {
            return Err(ApiError::bad_request(format!(
                "{source}: {q_columns} joint columns (q1, q2, …) for {}, which has {n} joints",
                self.model.name()
            )));
        }
        let traj = JointTrajectory::from_table(&table, n)
            .map_err(|e| ApiError::bad_request(e.to_string()))?;
        let times = traj.times();
        let count = times.len();
        let frames_wanted = count.min(MAX_TRAJECTORY_FRAMES);
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut frames = Vec::with_capacity(frames_wanted);
        let mut outside = vec![None; n];
        for f in 0..frames_wanted {
            // Evenly spaced sample indices, the first and the last included.
            let r = if frames_wanted > 1 {
                f * (count - 1) / (frames_wanted - 1)
            } else {
                0
            };
            traj.sample(times[r], &mut q, &mut qd, &mut qdd);
            for (k, slot) in outside.iter_mut().enumerate() {
                let (lo, hi) = self.ranges[k];
                if slot.is_none() && (q[k] < lo - RANGE_TOLERANCE || q[k] > hi + RANGE_TOLERANCE) {
                    *slot = Some((times[r], q[k]));
                }
            }
            frames.push(json!({ "t": times[r], "state": self.state_at(&q)? }));
        }
        let warnings: Vec<String> = outside
            .iter()
            .enumerate()
            .filter_map(|(k, s)| {
                s.map(|(t, v)| {
                    let (lo, hi) = self.ranges[k];
                    format!(
                        "joint {} leaves its range [{lo}, {hi}] (first at t = {t} s: {v})",
                        self.model.dof_joint(k).name
                    )
                })
            })
            .collect();
        let answer = json!({
            "source": source,
            "duration": times[count - 1] - times[0],
            "samples": count,
            "frames": frames,
            "warnings": warnings,
        });
        self.trajectory = Some(answer.clone());
        Ok(answer)
    }
}

/// Parses a request body that must be one JSON object.
fn parse_object(body: &str) -> Result<Map<String, Value>, ApiError> {
    match serde_json::from_str::<Value>(body) {
        Ok(Value::Object(map)) => Ok(map),
        Ok(_) => Err(ApiError::bad_request("the body must be a JSON object")),
        Err(e) => Err(ApiError::bad_request(format!("malformed JSON: {e}"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use arkad::kinematics::ee_pose;
    use arkad::model::robots;

    fn viewer(name: &str) -> Viewer {
        Viewer::new(robots::builtin(name).unwrap()).unwrap()
    }

    #[test]
    fn the_state_is_the_library_forward_kinematics() {
        let mut v = viewer("panda");
        let q = [0.1, -0.2, 0.3, -1.5, 0.2, 1.2, 0.5];
        let state = v
            .set_state(&json!({ "q": q }).to_string())
            .expect("a valid q");
        let model = robots::builtin("panda").unwrap();
        let mut data = model.data();
        let pose = ee_pose(&model, &mut data, &q).unwrap();
        assert_eq!(state["ee"], PoseSummary::new(&pose, false).to_json());
        assert_eq!(state["joints"].as_array().unwrap().len(), 7);
        assert_eq!(state["q"], json!(q));
        let ell = &state["ellipsoid"]["world_from_ellipsoid"];
        for r in 0..3 {
            assert_eq!(ell[r][3], json!(pose.translation.vector[r]));
        }
    }

    #[test]
    fn bad_requests_are_400_and_keep_the_state() {
        let mut v = viewer("puma560");
        let before = v.state_json().unwrap();
        for body in [
            "{",
            "[1, 2]",
            r#"{"q": [0, 0]}"#,
            r#"{"q": [0, 0, 0, 0, 0, "x"]}"#,
            r#"{"q": [0, 0, 9, 0, 0, 0]}"#,
        ] {
            let e = v.set_state(body).unwrap_err();
            assert_eq!(e.status, 400, "{body}: {}", e.message);
        }
        for body in [
            r#"{"joint": "elbow", "value": 0}"#,
            r#"{"joint": "joint2", "value": 99}"#,
            r#"{"joint": "joint2"}"#,
            "null",
        ] {
            let e = v.set_joint(body).unwrap_err();
            assert_eq!(e.status, 400, "{body}: {}", e.message);
        }
        assert!(v
            .set_joint(r#"{"joint": "elbow", "value": 0}"#)
            .unwrap_err()
            .message
            .contains("unknown joint 'elbow'"));
        assert_eq!(v.state_json().unwrap(), before);
    }

    #[test]
    fn continuous_joints_get_plus_minus_pi() {
        let model = robots::builtin("panda").unwrap();
        let ranges = slider_ranges(&model);
        assert_eq!(ranges[0], (-2.8973, 2.8973));
        let ur5 = robots::builtin("ur5").unwrap();
        for (k, r) in slider_ranges(&ur5).iter().enumerate() {
            let l = ur5.dof_joint(k).limits;
            if l.is_bounded() {
                assert_eq!(*r, (l.lower, l.upper));
            } else {
                assert_eq!(*r, (-PI, PI));
            }
        }
    }

    #[test]
    fn trajectories_from_traj_and_path_csv_are_read_by_column_name() {
        let mut v = viewer("planar2r");
        let csv = "t,q1,q2,qd1,qd2,qdd1,qdd2,qddd1,qddd2\n0,0,0,0,0,0,0,0,0\n0.5,0.1,0.2,0,0,0,0,0,0\n1,0.2,0.4,0,0,0,0,0,0\n";
        let t = v.load_trajectory("a.csv", csv).unwrap();
        assert_eq!(t["samples"], 3);
        assert_eq!(t["duration"], 1.0);
        let frames = t["frames"].as_array().unwrap();
        assert_eq!(frames.len(), 3);
        assert_eq!(frames[2]["state"]["q"], json!([0.2, 0.4]));
        assert_eq!(v.trajectory_json(), t);
        let e = v
            .load_trajectory("b.csv", "t,q1,qd1,qdd1\n0,0,0,0\n")
            .unwrap_err();
        assert!(e.message.contains("1 joint columns"), "{}", e.message);
        let e = v
            .load_trajectory("c.csv", "t,q1,q2,qd1,qd2,qdd1,qdd2\n0,0,x,0,0,0,0\n")
            .unwrap_err();
        assert!(e.message.contains("c.csv:2"), "{}", e.message);
    }

    #[test]
    fn trajectories_with_joint_columns_by_name_are_read_in_any_order() {
        let mut v = viewer("planar2r");
        let [a, b] = [0, 1].map(|k| v.model.dof_joint(k).name.clone());
        let numbered = "t,q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0,0\n1,0.2,0.4,0,0,0,0\n";
        let named = format!(
            "t,qdd:{b},q:{b},qd:{a},q:{a},qd:{b},qdd:{a}\n0,0,0,0,0,0,0\n1,0,0.4,0,0.2,0,0\n"
        );
        let mut by_number = v.load_trajectory("a.csv", numbered).unwrap();
        let mut by_name = v.load_trajectory("a.csv", &named).unwrap();
        assert_eq!(by_name["frames"][1]["state"]["q"], json!([0.2, 0.4]));
        by_number["source"] = json!("");
        by_name["source"] = json!("");
        assert_eq!(by_name, by_number);
        let e = v
            .load_trajectory("e.csv", "t,q:elbow,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0,0\n")
            .unwrap_err();
        assert!(
            e.message.contains("e.csv:1:2") && e.message.contains("unknown joint 'elbow'"),
            "{}",
            e.message
        );
        // A state keyed by joint name.
        let state = v
            .set_state(&json!({ "q": { b.as_str(): 0.4, a.as_str(): 0.2 } }).to_string())
            .unwrap();
        assert_eq!(state["q"], json!([0.2, 0.4]));
    }

    #[test]
    fn long_trajectories_are_thinned_to_evenly_spaced_frames() {
        let mut v = viewer("planar2r");
        let mut csv = String::from("t,q1,q2,qd1,qd2,qdd1,qdd2\n");
        for i in 0..1001 {
            let t = i as f64 * 1e-3;
            csv.push_str(&format!("{t},{t},0,1,0,0,0\n"));
        }
        let t = v.load_trajectory("long.csv", &csv).unwrap();
        let frames = t["frames"].as_array().unwrap();
        assert_eq!(frames.len(), MAX_TRAJECTORY_FRAMES);
        assert_eq!(frames[0]["t"], 0.0);
        assert_eq!(frames[MAX_TRAJECTORY_FRAMES - 1]["t"], 1.0);
    }
}
