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
pub(crate) mod geometry;
pub(crate) mod joint;
#[cfg(feature = "meshes")]
pub mod mesh;
pub(crate) mod package;
pub(crate) mod reduce;
#[cfg(all(feature = "urdf", feature = "toml"))]
pub mod robots;
pub(crate) mod sampling;
#[cfg(feature = "urdf")]
pub mod srdf;
#[cfg(feature = "toml")]
pub mod toml;
#[cfg(feature = "urdf")]
pub mod urdf;
#[cfg(feature = "urdf")]
pub mod xacro;

pub use data::Data;
pub use dh::inertia_tensor;
pub use dh::{DhConvention, DhLink, DhTable};
pub use frame::Frame;
pub use geometry::{Aabb, Geometry, LinkGeometry, Material, Mesh, MeshData, MeshPart, Shape};
pub use joint::{Coupling, Drive, Joint, JointKind, JointLimits};
pub use package::{PackageResolver, Unresolved, ARKAD_PACKAGE_PATH};

use std::collections::HashSet;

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
    /// For each configuration index, the first joint it drives (so `dof_joint` is O(1)).
    dof_joints: Vec<usize>,
    /// What is physically doubtful but computable (see [`Model::warnings`]).
    warnings: Vec<String>,
    gravity: Vector3<f64>,
    ee_frame: usize,
    tool: Transform,
    payload: Option<Inertia>,
    dh: Option<DhTable>,
    /// Visual and collision elements, one entry per link that has any, by frame index.
    geometry: Vec<LinkGeometry>,
    /// What an SRDF says about the robot (shared: it never changes with the model's variants).
    #[cfg(feature = "urdf")]
    semantics: Option<std::sync::Arc<srdf::Semantics>>,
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
    /// Validates and assembles a model. Linear in the size of the description (names are
    /// checked for duplicates through hash sets): 100 000 joints take well under a second.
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
        let mut joint_names = HashSet::with_capacity(n);
        for (i, j) in joints.iter().enumerate() {
            if let Some(p) = j.parent {
                if p >= i {
                    return bad(format!("joint '{}' is listed before its parent", j.name));
                }
            }
            if !joint_names.insert(j.name.as_str()) {
                return bad(format!("joint name '{}' is used twice", j.name));
            }
            if !is_finite_transform(&j.parent_from_joint) {
                return bad(format!("joint '{}': placement is not finite", j.name));
            }
            if !j.axis().iter().all(|v| v.is_finite()) {
                return bad(format!("joint '{}': axis is not finite", j.name));
            }
            check_finite(
                &format!("{name}: coupling of joint '{}'", j.name),
                &[j.coupling.multiplier, j.coupling.offset],
            )?;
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
                    if v.is_nan() {
                        return bad(format!(
                            "joint '{}': {what} limit is NaN (must be a number, at least 0)",
                            j.name
                        ));
                    }
                    if v < 0.0 {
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
        if nq > n {
            return bad(format!(
                "configuration index {} but only {n} joints",
                nq - 1
            ));
        }
        // The master of each index: the first joint with an identity coupling (a mimic may
        // come before its master), else the first joint.
        let mut dof_joints = vec![usize::MAX; nq];
        let identity = |j: &Joint| j.coupling.multiplier == 1.0 && j.coupling.offset == 0.0;
        for (i, j) in joints.iter().enumerate().rev() {
            let k = j.coupling.index;
            if dof_joints[k] == usize::MAX || identity(j) || !identity(&joints[dof_joints[k]]) {
                dof_joints[k] = i;
            }
        }
        if let Some(k) = dof_joints.iter().position(|&i| i == usize::MAX) {
            return bad(format!("configuration index {k} drives no joint"));
        }
        let mut warnings = Vec::new();
        for (i, b) in link_inertias.iter().enumerate() {
            validate_inertia(b)
                .map_err(|m| err(format!("body of joint '{}': {m}", joints[i].name)))?;
            if let Some(w) = triangle_warning(&b.inertia_com) {
                warnings.push(format!("{name}: body of joint '{}': {w}", joints[i].name));
            }
        }
        let mut frame_names = HashSet::with_capacity(frames.len());
        for f in &frames {
            if f.parent.is_some_and(|p| p >= n) {
                return bad(format!("frame '{}' hangs from a missing joint", f.name));
            }
            if !is_finite_transform(&f.joint_from_frame) {
                return bad(format!("frame '{}': placement is not finite", f.name));
            }
            if f.parent_frame.is_some_and(|p| p >= frames.len()) {
                return bad(format!("frame '{}' hangs from a missing frame", f.name));
            }
            if !frame_names.insert(f.name.as_str()) {
                return bad(format!("frame name '{}' is used twice", f.name));
            }
        }
        if link_frames.iter().any(|&f| f >= frames.len()) || ee_frame >= frames.len() {
            return bad("frame index out of range".into());
        }
        check_finite(&format!("{name}: gravity"), gravity.as_slice())?;
        if !is_finite_transform(&tool) {
            return bad("tool transform is not finite".into());
        }
        let mut model = Self {
            name,
            description,
            body_inertias: link_inertias.clone(),
            joints,
            link_inertias,
            frames,
            link_frames,
            nq,
            dof_joints,
            warnings,
            gravity,
            ee_frame,
            tool,
            payload: None,
            dh,
            geometry: Vec::new(),
            #[cfg(feature = "urdf")]
            semantics: None,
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

    /// What is doubtful about the description but still computable, one line each: a body
    /// whose principal moments of inertia violate the triangle inequality (`I₁ + I₂ ≥ I₃`,
    /// which every real body satisfies; simplified tables such as Corke's Puma 560 break it).
    /// The CLI prints these to stderr for models read from files.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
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

    /// For each configuration index, the joint it drives directly, the master of any mimics:
    /// the first joint with that index whose coupling is the identity (multiplier 1, offset
    /// 0), else the first joint with that index.
    ///
    /// Panics if `index >= nq`.
    pub fn dof_joint(&self, index: usize) -> &Joint {
        &self.joints[self.dof_joints[index]]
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
        let mut has_child = vec![false; self.frames.len()];
        for f in &self.frames {
            if let Some(p) = f.parent_frame {
                has_child[p] = true;
            }
        }
        (1..self.frames.len()).filter(|&k| !has_child[k]).collect()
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

    /// The visual and collision elements of the links that have any, in frame order (see
    /// [`Geometry::origin`] for the frames their poses are in).
    pub fn geometry(&self) -> &[LinkGeometry] {
        &self.geometry
    }

    /// The visual and collision elements of the link (frame) called `link`; `None` when it
    /// has none.
    pub fn link_geometry(&self, link: &str) -> Option<&LinkGeometry> {
        self.geometry.iter().find(|g| g.link == link)
    }

    /// The same model with these visual and collision elements (replacing any it had). Each
    /// entry's `frame` must be a frame of the model called `link`, at most one entry per
    /// frame; sizes, radii, lengths and scales must be finite and not negative, origins
    /// finite.
    pub fn with_geometry(mut self, mut geometry: Vec<LinkGeometry>) -> Result<Self> {
        geometry.sort_by_key(|g| g.frame);
        for (k, g) in geometry.iter().enumerate() {
            let bad = |m: String| {
                Err(Error::Model(format!(
                    "{}: geometry of link '{}': {m}",
                    self.name, g.link
                )))
            };
            match self.frames.get(g.frame) {
                Some(f) if f.name == g.link => {}
                Some(f) => return bad(format!("frame {} is '{}', not the link", g.frame, f.name)),
                None => return bad(format!("frame {} does not exist", g.frame)),
            }
            if k > 0 && geometry[k - 1].frame == g.frame {
                return bad("listed twice".into());
            }
            for e in g.all() {
                if let Err(m) = geometry::validate(e) {
                    return bad(m);
                }
            }
        }
        self.geometry = geometry;
        Ok(self)
    }

    /// The same model with its geometry changed by `f` (the frames stay those of the model).
    #[cfg(feature = "meshes")]
    pub(crate) fn map_geometry(mut self, f: impl FnMut(&mut Geometry, &str)) -> Self {
        let mut f = f;
        for g in &mut self.geometry {
            let link = g.link.clone();
            for e in g.all_mut() {
                f(e, &link);
            }
        }
        self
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
    negative_moment(&b.inertia_com).map_or(Ok(()), Err)
}

/// Whether every number of a rigid transform is finite.
fn is_finite_transform(t: &Transform) -> bool {
    t.translation.vector.iter().all(|v| v.is_finite())
        && t.rotation.matrix().iter().all(|v| v.is_finite())
}

/// Relative rounding allowance for the principal moments: a tensor computed in floating point
/// from a physical body may have moments a few ulps below zero or below the triangle bound.
const MOMENT_TOLERANCE: f64 = 1e-9;

/// The principal moments of a symmetric rotational inertia, ascending.
fn principal_moments(tensor: &nalgebra::Matrix3<f64>) -> [f64; 3] {
    let e = tensor.symmetric_eigenvalues();
    let mut m = [e[0], e[1], e[2]];
    m.sort_by(f64::total_cmp);
    m
}

/// Why a rotational inertia cannot be a body's: a negative principal moment (a positive
/// semi-definite tensor is the least any mass distribution gives).
pub(crate) fn negative_moment(tensor: &nalgebra::Matrix3<f64>) -> Option<String> {
    if !tensor.iter().all(|v| v.is_finite()) {
        // Reported as not finite by the caller's own checks; an eigen-solver must not see it.
        return None;
    }
    let m = principal_moments(tensor);
    let scale = m[2].abs().max(m[0].abs());
    (m[0] < -MOMENT_TOLERANCE * scale).then(|| {
        format!(
            "inertia matrix has a negative principal moment {:.6e} (principal moments {:.6e}, {:.6e}, {:.6e}): it must be positive semi-definite",
            m[0], m[0], m[1], m[2]
        )
    })
}

/// A warning when the principal moments break the triangle inequality `I₁ + I₂ ≥ I₃`.
fn triangle_warning(tensor: &nalgebra::Matrix3<f64>) -> Option<String> {
    if !tensor.iter().all(|v| v.is_finite()) {
        return None;
    }
    let m = principal_moments(tensor);
    (m[0] + m[1] < m[2] * (1.0 - MOMENT_TOLERANCE)).then(|| {
        format!(
            "principal moments {:.6e}, {:.6e}, {:.6e} violate the triangle inequality ({:.6e} + {:.6e} < {:.6e}): no rigid body has them",
            m[0], m[1], m[2], m[0], m[1], m[2]
        )
    })
}
