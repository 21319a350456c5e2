//! Robot models: the immutable [`Model`] (what the robot is) and its per-thread [`Data`]
//! (scratch every algorithm writes into, sized once so hot paths never allocate).
//!
//! A model is a kinematic tree of 1-DOF [`Joint`]s listed parents first; joint `i` moves body
//! `i`, whose frame is the joint frame after the motion. Named [`Frame`]s ride on bodies (URDF
//! links, DH frames, tool points). The end effector is a frame plus a tool transform.
//!
//! Builders: `dh.rs` (standard and modified Denavit-Hartenberg), [`urdf`], [`toml`]; the
//! built-in robots are in [`robots`]; `reduce.rs` locks joints (Pinocchio's `buildReducedModel`).

pub(crate) mod data;
pub(crate) mod dh;
pub(crate) mod frame;
pub(crate) mod joint;
pub(crate) mod reduce;
#[cfg(all(feature = "urdf", feature = "toml"))]
pub mod robots;
pub(crate) mod sampling;
#[cfg(feature = "toml")]
pub mod toml;
#[cfg(feature = "urdf")]
pub mod urdf;

pub use data::Data;
pub use dh::inertia_tensor;
pub use dh::{DhConvention, DhLink, DhTable};
pub use frame::Frame;
pub use joint::{Coupling, Drive, Joint, JointKind, JointLimits};

use nalgebra::{DVector, Vector3};

use crate::error::{check_finite, check_len, Error, Result};
use crate::spatial::{Inertia, Transform};

/// Standard gravity used when a description gives none: `[0, 0, −9.81]` m/s² in the world frame.
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// What a robot is: joints, bodies, frames, end effector, gravity. Immutable once built;
/// variants (another tool, a payload, locked joints) are new models.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    name: String,
    description: String,
    joints: Vec<Joint>,
    link_inertias: Vec<Inertia>,
    body_inertias: Vec<Inertia>,
    frames: Vec<Frame>,
    link_frames: Vec<usize>,
    nq: usize,
    gravity: Vector3<f64>,
    ee_frame: usize,
    tool: Transform,
    payload: Option<Inertia>,
    dh: Option<DhTable>,
}

/// The parts a builder assembles into a [`Model`]; [`Model::new`] validates them.
#[derive(Debug, Clone)]
pub struct ModelParts {
    /// Robot name.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Joints, parents before children.
    pub joints: Vec<Joint>,
    /// The inertia of each joint's body, in that joint's frame.
    pub link_inertias: Vec<Inertia>,
    /// Named frames; frame 0 is the world (root) frame.
    pub frames: Vec<Frame>,
    /// For each joint, the frame whose pose is reported as that joint's pose.
    pub link_frames: Vec<usize>,
    /// Gravity in the world frame.
    pub gravity: Vector3<f64>,
    /// Index of the end-effector frame.
    pub ee_frame: usize,
    /// Tool transform applied after the end-effector frame.
    pub tool: Transform,
    /// The DH table the model was built from, if any.
    pub dh: Option<DhTable>,
}

impl Model {
    /// Validates and assembles a model.
    pub fn new(parts: ModelParts) -> Result<Self> {
        let ModelParts {
            name,
            description,
            joints,
            link_inertias,
            frames,
            link_frames,
            gravity,
            ee_frame,
            tool,
            dh,
        } = parts;
        let n = joints.len();
        let bad = |m: String| Err(Error::Model(format!("{name}: {m}")));
        let err = |m: String| Error::Model(format!("{name}: {m}"));
        if link_inertias.len() != n || link_frames.len() != n {
            return bad(format!(
                "{n} joints but {} inertias and {} link frames",
                link_inertias.len(),
                link_frames.len()
            ));
        }
        if frames.is_empty() || frames[0].parent.is_some() {
            return bad("frame 0 must be the world frame".into());
        }
        for (i, j) in joints.iter().enumerate() {
            if let Some(p) = j.parent {
                if p >= i {
                    return bad(format!("joint '{}' is listed before its parent", j.name));
                }
            }
            if joints[..i].iter().any(|o| o.name == j.name) {
                return bad(format!("joint name '{}' is used twice", j.name));
            }
            let l = &j.limits;
            if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
                return bad(format!(
                    "joint '{}': position limits [{}, {}] are not an interval",
                    j.name, l.lower, l.upper
                ));
            }
            for (what, v) in [
                ("velocity", l.velocity),
                ("acceleration", l.acceleration),
                ("jerk", l.jerk),
                ("effort", l.effort),
            ] {
                if let Some(v) = v {
                    if v.is_nan() || v < 0.0 {
                        return bad(format!("joint '{}': negative {what} limit {v}", j.name));
                    }
                }
            }
            let d = &j.drive;
            check_finite(
                &format!("{name}: drive of joint '{}'", j.name),
                &[
                    d.motor_inertia,
                    d.gear_ratio,
                    d.viscous,
                    d.coulomb[0],
                    d.coulomb[1],
                ],
            )?;
            if d.motor_inertia < 0.0 {
                return bad(format!("joint '{}': negative motor inertia", j.name));
            }
        }
        let nq = joints
            .iter()
            .map(|j| j.coupling.index + 1)
            .max()
            .unwrap_or(0);
        for k in 0..nq {
            if !joints.iter().any(|j| j.coupling.index == k) {
                return bad(format!("configuration index {k} drives no joint"));
            }
        }
        for (i, b) in link_inertias.iter().enumerate() {
            validate_inertia(b)
                .map_err(|m| err(format!("body of joint '{}': {m}", joints[i].name)))?;
        }
        for (k, f) in frames.iter().enumerate() {
            if f.parent.is_some_and(|p| p >= n) {
                return bad(format!("frame '{}' hangs from a missing joint", f.name));
            }
            if frames[..k].iter().any(|o| o.name == f.name) {
                return bad(format!("frame name '{}' is used twice", f.name));
            }
        }
        if link_frames.iter().any(|&f| f >= frames.len()) || ee_frame >= frames.len() {
            return bad("frame index out of range".into());
        }
        check_finite(&format!("{name}: gravity"), gravity.as_slice())?;
        let mut model = Self {
            name,
            description,
            body_inertias: link_inertias.clone(),
            joints,
            link_inertias,
            frames,
            link_frames,
            nq,
            gravity,
            ee_frame,
            tool,
            payload: None,
            dh,
        };
        model.refresh_bodies();
        Ok(model)
    }

    /// Adds the payload (if any) to the end-effector body.
    fn refresh_bodies(&mut self) {
        self.body_inertias.clone_from(&self.link_inertias);
        if let Some(p) = &self.payload {
            let f = &self.frames[self.ee_frame];
            let frame_from_tool = f.joint_from_frame * self.tool;
            if let Some(j) = f.parent {
                self.body_inertias[j] =
                    self.body_inertias[j].combined(&p.transformed(&frame_from_tool));
            }
        }
    }

    /// Robot name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// One-line description.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Number of configuration variables (the length of q, q̇, q̈, τ).
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Number of joints (at least `nq`; more when some are mimic joints).
    pub fn njoints(&self) -> usize {
        self.joints.len()
    }

    /// The joints, parents first.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// For each configuration index, the first joint it drives (the master of any mimics).
    pub fn dof_joint(&self, index: usize) -> &Joint {
        self.joints
            .iter()
            .find(|j| j.coupling.index == index)
            .expect("validated: every index drives a joint")
    }

    /// Names of the configuration variables, in q order.
    pub fn dof_names(&self) -> Vec<&str> {
        (0..self.nq)
            .map(|k| self.dof_joint(k).name.as_str())
            .collect()
    }

    /// Body inertias in joint frames, payload included.
    pub fn body_inertias(&self) -> &[Inertia] {
        &self.body_inertias
    }

    /// Body inertias in joint frames, without the payload.
    pub fn link_inertias(&self) -> &[Inertia] {
        &self.link_inertias
    }

    /// Total mass of the moving bodies (payload included).
    pub fn total_mass(&self) -> f64 {
        self.body_inertias.iter().map(|b| b.mass).sum()
    }

    /// The named frames; frame 0 is the world.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Index of a frame by name.
    pub fn frame_index(&self, name: &str) -> Result<usize> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| Error::UnknownName {
                kind: "frame",
                name: name.to_string(),
                candidates: self.frames.iter().map(|f| f.name.clone()).collect(),
            })
    }

    /// Index of a joint by name.
    pub fn joint_index(&self, name: &str) -> Result<usize> {
        self.joints
            .iter()
            .position(|j| j.name == name)
            .ok_or_else(|| Error::UnknownName {
                kind: "joint",
                name: name.to_string(),
                candidates: self.joints.iter().map(|j| j.name.clone()).collect(),
            })
    }

    /// For each joint, the frame whose world pose is reported as the joint's pose (URDF: the
    /// child link; DH: frame i of the convention).
    pub fn link_frames(&self) -> &[usize] {
        &self.link_frames
    }

    /// Gravity in the world frame (m/s²).
    pub fn gravity(&self) -> &Vector3<f64> {
        &self.gravity
    }

    /// The end-effector frame index.
    pub fn ee_frame(&self) -> usize {
        self.ee_frame
    }

    /// The tool transform, `ee_frame_from_tool`.
    pub fn tool(&self) -> &Transform {
        &self.tool
    }

    /// The payload carried at the tool frame, if any (its inertia in tool-frame coordinates).
    pub fn payload(&self) -> Option<&Inertia> {
        self.payload.as_ref()
    }

    /// The DH table the model was built from, if it was.
    pub fn dh(&self) -> Option<&DhTable> {
        self.dh.as_ref()
    }

    /// The joints on the chain from the root to `frame`, root first.
    pub fn chain_to_frame(&self, frame: usize) -> Vec<usize> {
        let mut chain = Vec::new();
        let mut j = self.frames[frame].parent;
        while let Some(i) = j {
            chain.push(i);
            j = self.joints[i].parent;
        }
        chain.reverse();
        chain
    }

    /// The frames at the tips of the tree: those that no other frame hangs from (through
    /// [`Frame::parent_frame`]). These are the end effectors a user may pick.
    pub fn leaf_frames(&self) -> Vec<usize> {
        (1..self.frames.len())
            .filter(|&k| !self.frames.iter().any(|o| o.parent_frame == Some(k)))
            .collect()
    }

    /// Whether some joint has two children (the tree branches), so that the chain to the end
    /// effector is a choice.
    pub fn is_tree_branching(&self) -> bool {
        let mut children = vec![0usize; self.njoints() + 1];
        for j in &self.joints {
            children[j.parent.map_or(self.njoints(), |p| p)] += 1;
        }
        children.iter().any(|&c| c > 1)
    }

    /// The same model with another end-effector frame.
    pub fn with_ee_frame(mut self, frame: &str) -> Result<Self> {
        let k = self.frame_index(frame)?;
        self.set_ee_frame(k);
        Ok(self)
    }

    fn set_ee_frame(&mut self, frame: usize) {
        self.ee_frame = frame;
        self.refresh_bodies();
    }

    /// The same model with another tool transform (replacing any the description gave).
    pub fn with_tool(mut self, tool: Transform) -> Self {
        self.tool = tool;
        if let Some(dh) = &mut self.dh {
            dh.tool = tool;
        }
        self.refresh_bodies();
        self
    }

    /// The same model carrying a payload at the tool frame (replacing any earlier payload).
    pub fn with_payload(mut self, payload: Inertia) -> Result<Self> {
        validate_inertia(&payload).map_err(|m| Error::invalid("payload", m))?;
        self.payload = Some(payload);
        self.refresh_bodies();
        Ok(self)
    }

    /// The same model under another gravity vector (world frame, m/s²).
    pub fn with_gravity(mut self, gravity: Vector3<f64>) -> Result<Self> {
        check_finite("gravity", gravity.as_slice())?;
        self.gravity = gravity;
        Ok(self)
    }

    /// The same model with its name changed.
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }

    /// The same model with its description changed.
    pub fn with_description(mut self, description: impl Into<String>) -> Self {
        self.description = description.into();
        self
    }

    /// Checks that `q` has `nq` finite values.
    pub fn check_q(&self, what: &str, q: &[f64]) -> Result<()> {
        check_len(what, q.len(), self.nq)?;
        check_finite(what, q)
    }

    /// The position limits as two vectors (lower, upper), in q order.
    pub fn position_limits(&self) -> (DVector<f64>, DVector<f64>) {
        let lo = DVector::from_iterator(
            self.nq,
            (0..self.nq).map(|k| self.dof_joint(k).limits.lower),
        );
        let hi = DVector::from_iterator(
            self.nq,
            (0..self.nq).map(|k| self.dof_joint(k).limits.upper),
        );
        (lo, hi)
    }

    /// A configuration at the middle of the limits (0 for unbounded joints).
    pub fn neutral(&self) -> DVector<f64> {
        DVector::from_iterator(
            self.nq,
            (0..self.nq).map(|k| {
                let l = &self.dof_joint(k).limits;
                if l.is_bounded() {
                    0.5 * (l.lower + l.upper)
                } else {
                    0.0
                }
            }),
        )
    }

    /// The joints whose value in `q` lies outside the position limits, with messages.
    pub fn limit_violations(&self, q: &[f64]) -> Vec<String> {
        (0..self.nq.min(q.len()))
            .filter_map(|k| {
                let j = self.dof_joint(k);
                (!j.limits.contains(q[k])).then(|| {
                    format!(
                        "q[{k}] = {} ({}) is outside the limits [{}, {}]",
                        q[k], j.name, j.limits.lower, j.limits.upper
                    )
                })
            })
            .collect()
    }

    /// Allocates the per-thread workspace for this model.
    pub fn data(&self) -> Data {
        Data::new(self)
    }
}

/// Checks that an inertia is physical enough to compute with: finite, non-negative mass,
/// symmetric rotational inertia.
fn validate_inertia(b: &Inertia) -> std::result::Result<(), String> {
    if !b.mass.is_finite() || b.mass < 0.0 {
        return Err(format!("mass {} must be finite and non-negative", b.mass));
    }
    if b.com
        .iter()
        .chain(b.inertia_com.iter())
        .any(|v| !v.is_finite())
    {
        return Err("centre of mass and inertia must be finite".into());
    }
    let asym = (b.inertia_com - b.inertia_com.transpose()).abs().max();
    if asym > 1e-9 * (1.0 + b.inertia_com.abs().max()) {
        return Err(format!(
            "inertia matrix is not symmetric (asymmetry {asym:.3e})"
        ));
    }
    Ok(())
}
