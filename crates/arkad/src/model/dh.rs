//! Denavit-Hartenberg tables and the models built from them.
//!
//! - Standard DH (Siciliano et al. 2009, §2.8.2, eq. 2.52): `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)`.
//! - Modified DH (Craig, *Introduction to Robotics*, 3rd ed., §3.4, eq. 3.6):
//!   `A_i = Rx(α_i)·Tx(a_i)·Rz(θ_i)·Tz(d_i)`, with row i's `a` and `α` used in row i's own A_i.
//!
//! Hayati's extra rotation (Hayati & Mirmirani 1985, "Improving the absolute positioning
//! accuracy of robot manipulators", J. Robotic Systems 2(4)): an optional `β_i` about the y axis
//! appended to each row — standard `A_i = Rz(θ)·Tz(d)·Tx(a)·Rx(α)·Ry(β)`, modified
//! `A_i = Rx(α)·Tx(a)·Ry(β)·Rz(θ)·Tz(d)` — so that a joint axis tilted out of parallel with the
//! previous one is a small `β` rather than a huge `d` (see [`crate::calibration`]). It is 0 in
//! every published table.
//!
//! Revolute joints: `θ_i = q_i + offset_i` (`theta` unused); prismatic: `d_i = q_i + offset_i`
//! with the constant `θ_i = theta`. A flipped joint moves in the negative sense (q → −q).
//! `fkine = base · A_1 ⋯ A_n · tool` (Robotics Toolbox's definition).
//!
//! Each A_i is split as `pre_i · motion(q_i) · post_i`, the motion being a rotation about (or
//! a translation along) ±z. Body i's frame is the joint frame after the motion, so it lies on
//! joint i's axis; DH frame i is the named frame `link{i}` at `post_i` on body i, and the
//! inertial parameters, given in DH frame i, are carried into body i's frame.

use nalgebra::{Matrix3, Vector3};

use super::joint::Drive;
use super::{Frame, Joint, JointKind, JointLimits, Model, ModelParts, DEFAULT_GRAVITY};
use crate::error::{check_finite, Error, Result};
use crate::spatial::{rot_x, rot_y, rot_z, Inertia, Transform, TransformExt};

/// Which Denavit-Hartenberg convention a table follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum DhConvention {
    /// `A = Rz(θ)·Tz(d)·Tx(a)·Rx(α)`.
    Standard,
    /// Craig's `A = Rx(α)·Tx(a)·Rz(θ)·Tz(d)`.
    Modified,
}

impl DhConvention {
    /// "standard" or "modified".
    pub fn name(self) -> &'static str {
        match self {
            DhConvention::Standard => "standard",
            DhConvention::Modified => "modified",
        }
    }
}

/// One row of a DH table with its joint's limits and dynamics.
#[derive(Debug, Clone, PartialEq)]
pub struct DhLink {
    /// Joint type.
    pub kind: JointKind,
    /// Link length `a` (m).
    pub a: f64,
    /// Link twist `α` (rad).
    pub alpha: f64,
    /// Link offset `d` (m); unused as a constant for prismatic joints.
    pub d: f64,
    /// Joint angle `θ` (rad); the constant angle of a prismatic joint.
    pub theta: f64,
    /// Hayati's rotation `β` about y (rad), 0 for a plain DH row (module docs).
    pub beta: f64,
    /// Added to q: `θ = q + offset` (revolute) or `d = q + offset` (prismatic).
    pub offset: f64,
    /// The joint moves in the negative sense.
    pub flip: bool,
    /// Limits.
    pub limits: JointLimits,
    /// Link mass, centre of mass `r` and inertia `I` about the centre of mass, in DH frame i.
    pub inertia: Inertia,
    /// Motor and friction (motor side).
    pub drive: Drive,
}

impl DhLink {
    /// A massless revolute row with no limits.
    pub fn revolute(a: f64, alpha: f64, d: f64, offset: f64) -> Self {
        Self {
            kind: JointKind::Revolute,
            a,
            alpha,
            d,
            theta: 0.0,
            beta: 0.0,
            offset,
            flip: false,
            limits: JointLimits::default(),
            inertia: Inertia::zero(),
            drive: Drive::default(),
        }
    }

    /// A massless prismatic row with constant angle `theta` and no limits.
    pub fn prismatic(a: f64, alpha: f64, theta: f64, offset: f64) -> Self {
        Self {
            kind: JointKind::Prismatic,
            theta,
            ..Self::revolute(a, alpha, 0.0, offset)
        }
    }

    /// Sets the position limits.
    pub fn with_limits(mut self, lower: f64, upper: f64) -> Self {
        self.limits.lower = lower;
        self.limits.upper = upper;
        self
    }

    /// `A_i(q)` of this row in `convention`.
    pub fn transform(&self, convention: DhConvention, q: f64) -> Transform {
        let (pre, post) = self.split(convention);
        let q = if self.flip { -q } else { q };
        let motion = match self.kind {
            JointKind::Revolute => Transform::from_rotation(rot_z(q)),
            JointKind::Prismatic => Transform::from_xyz(0.0, 0.0, q),
        };
        pre * motion * post
    }

    /// `(pre, post)` with `A_i = pre · motion(q) · post`.
    fn split(&self, convention: DhConvention) -> (Transform, Transform) {
        let rz = |t: f64| Transform::from_rotation(rot_z(t));
        let rx = |t: f64| Transform::from_rotation(rot_x(t));
        let ry = |t: f64| Transform::from_rotation(rot_y(t));
        let tz = |d: f64| Transform::from_xyz(0.0, 0.0, d);
        let tx = |a: f64| Transform::from_xyz(a, 0.0, 0.0);
        // Rz(θ) and Tz(d) commute, so the constant part of θ or d moves into `pre`.
        let constant = match self.kind {
            JointKind::Revolute => tz(self.d) * rz(self.offset),
            JointKind::Prismatic => rz(self.theta) * tz(self.offset),
        };
        match convention {
            DhConvention::Standard => (constant, tx(self.a) * rx(self.alpha) * ry(self.beta)),
            DhConvention::Modified => (
                rx(self.alpha) * tx(self.a) * ry(self.beta) * constant,
                Transform::identity(),
            ),
        }
    }
}

/// A DH table: convention, rows, base and tool transforms.
#[derive(Debug, Clone, PartialEq)]
pub struct DhTable {
    /// Standard or modified.
    pub convention: DhConvention,
    /// One row per joint, base to tip.
    pub links: Vec<DhLink>,
    /// `world_from_base`.
    pub base: Transform,
    /// `flange_from_tool`.
    pub tool: Transform,
}

impl DhTable {
    /// A table with identity base and tool.
    pub fn new(convention: DhConvention, links: Vec<DhLink>) -> Self {
        Self {
            convention,
            links,
            base: Transform::identity(),
            tool: Transform::identity(),
        }
    }

    /// `base · A_1 ⋯ A_n · tool`, computed directly from the table (a check on the model).
    pub fn fkine(&self, q: &[f64]) -> Result<Transform> {
        crate::error::check_len("q", q.len(), self.links.len())?;
        Ok(self.links.iter().zip(q).fold(self.base, |t, (l, &qi)| {
            t * l.transform(self.convention, qi)
        }) * self.tool)
    }
}

impl Model {
    /// Builds a serial model from a DH table.
    ///
    /// Frames: `world` (frame 0), `base`, and `link1` … `linkN` (DH frame i); joints `joint1` …
    /// `jointN`. The end effector is `linkN` with the table's tool. Gravity defaults to
    /// [`DEFAULT_GRAVITY`].
    pub fn from_dh(
        name: impl Into<String>,
        description: impl Into<String>,
        table: DhTable,
        gravity: Option<Vector3<f64>>,
    ) -> Result<Model> {
        let name = name.into();
        if table.links.is_empty() {
            return Err(Error::Model(format!("{name}: the DH table has no rows")));
        }
        let mut joints = Vec::with_capacity(table.links.len());
        let mut inertias = Vec::with_capacity(table.links.len());
        let mut frames = vec![
            Frame::new("world", None, Transform::identity()),
            Frame::new("base", None, table.base),
        ];
        let mut link_frames = Vec::with_capacity(table.links.len());
        let mut prev_post = table.base;
        for (i, link) in table.links.iter().enumerate() {
            check_finite(
                &format!("{name}: DH row {}", i + 1),
                &[
                    link.a,
                    link.alpha,
                    link.d,
                    link.theta,
                    link.beta,
                    link.offset,
                ],
            )?;
            let (pre, post) = link.split(table.convention);
            let axis = if link.flip {
                -Vector3::z_axis()
            } else {
                Vector3::z_axis()
            };
            let parent = i.checked_sub(1);
            let mut joint = Joint::new(
                format!("joint{}", i + 1),
                link.kind,
                parent,
                prev_post * pre,
                axis,
                i,
            );
            joint.limits = link.limits;
            joint.drive = link.drive;
            joints.push(joint);
            inertias.push(link.inertia.transformed(&post));
            let mut frame = Frame::new(format!("link{}", i + 1), Some(i), post);
            frame.parent_frame = Some(frames.len() - 1).filter(|_| i > 0);
            link_frames.push(frames.len());
            frames.push(frame);
            prev_post = post;
        }
        let ee_frame = frames.len() - 1;
        Model::new(ModelParts {
            name,
            description: description.into(),
            joints,
            link_inertias: inertias,
            frames,
            link_frames,
            gravity: gravity.unwrap_or(Vector3::from(DEFAULT_GRAVITY)),
            ee_frame,
            tool: table.tool,
            dh: Some(table),
        })
    }
}

/// The inertia tensor from its six independent entries (`Ixx, Iyy, Izz, Ixy, Iyz, Ixz`).
pub fn inertia_tensor(ixx: f64, iyy: f64, izz: f64, ixy: f64, iyz: f64, ixz: f64) -> Matrix3<f64> {
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}
