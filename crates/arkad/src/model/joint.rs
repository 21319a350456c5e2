//! Joints: the one place that knows how a joint moves.
//!
//! A joint connects a parent body to its child body. Its frame sits at `parent_from_joint`
//! in the parent's frame when q = 0; the joint motion (a rotation about, or a translation
//! along, the unit `axis` given in the joint frame) is applied after that placement, so that
//! `parent_from_child(q) = parent_from_joint · motion(q)`, as in Pinocchio's `liMi`.
//! Algorithms ask the joint for its motion and its motion subspace; they never branch on the
//! joint type themselves.

use nalgebra::{Matrix3, Rotation3, Translation3, Unit, Vector3};

use crate::spatial::Transform;

/// What a joint does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum JointKind {
    /// Rotation about the axis; q in radians.
    Revolute,
    /// Translation along the axis; q in metres.
    Prismatic,
}

impl JointKind {
    /// "revolute" or "prismatic".
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }

    /// The unit of q: "rad" or "m".
    pub fn unit(self) -> &'static str {
        match self {
            JointKind::Revolute => "rad",
            JointKind::Prismatic => "m",
        }
    }
}

/// The joint axis, with the frame axes recognised so the common case costs less.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Axis {
    X,
    Y,
    Z,
    General(Unit<Vector3<f64>>),
}

impl Axis {
    fn classify(axis: &Unit<Vector3<f64>>) -> Axis {
        // Only exact unit axes take the fast path, so both paths give the same bits.
        let a = axis.as_ref();
        let is_unit = |i: usize| (0..3).all(|k| a[k] == if k == i { 1.0 } else { 0.0 });
        if is_unit(0) {
            Axis::X
        } else if is_unit(1) {
            Axis::Y
        } else if is_unit(2) {
            Axis::Z
        } else {
            Axis::General(*axis)
        }
    }
}

/// Position, velocity, acceleration, jerk and effort limits of one joint.
///
/// Position limits are `±∞` when the joint has none (a continuous joint); the others are
/// `None` when not given. Units: rad or m, per s, s², s³; N·m or N.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Maximum speed |q̇|.
    pub velocity: Option<f64>,
    /// Maximum |q̈|.
    pub acceleration: Option<f64>,
    /// Maximum |q⃛|.
    pub jerk: Option<f64>,
    /// Maximum |τ|.
    pub effort: Option<f64>,
}

impl Default for JointLimits {
    fn default() -> Self {
        Self {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: None,
            acceleration: None,
            jerk: None,
            effort: None,
        }
    }
}

impl JointLimits {
    /// Whether `q` lies within the position limits.
    pub fn contains(&self, q: f64) -> bool {
        q >= self.lower && q <= self.upper
    }

    /// Whether both position limits are finite.
    pub fn is_bounded(&self) -> bool {
        self.lower.is_finite() && self.upper.is_finite()
    }
}

/// The drive of a joint: motor and gearbox, motor-side parameters as Robotics Toolbox
/// defines them (Corke, *Robotics, Vision and Control*, 2017, §9.1).
///
/// The joint-side terms are `G²·Jm` (reflected motor inertia), `G²·B` (viscous friction) and
/// `|G|·Tc` (Coulomb friction). A URDF's joint-side `<dynamics damping friction>` is stored
/// divided by `G²` and `|G|` so that those products give back the file's values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Motor rotor inertia `Jm` (kg·m²), motor side.
    pub motor_inertia: f64,
    /// Gear ratio `G` (motor turns per joint turn); may be negative.
    pub gear_ratio: f64,
    /// Viscous friction `B` (N·m·s/rad), motor side.
    pub viscous: f64,
    /// Coulomb friction `Tc = [for q̇ > 0, for q̇ < 0]` (N·m), motor side; `Tc[1]` is
    /// normally negative.
    pub coulomb: [f64; 2],
}

impl Default for Drive {
    fn default() -> Self {
        Self {
            motor_inertia: 0.0,
            gear_ratio: 1.0,
            viscous: 0.0,
            coulomb: [0.0, 0.0],
        }
    }
}

impl Drive {
    /// Reflected motor inertia on the joint side, `G²·Jm`.
    pub fn reflected_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.motor_inertia
    }
}

/// How a joint's value follows the configuration vector: `q_joint = multiplier·q[index] + offset`.
///
/// An ordinary joint has its own index, multiplier 1 and offset 0; a URDF `mimic` joint shares
/// its master's index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    /// Index into the configuration vector q.
    pub index: usize,
    /// Factor applied to `q[index]`.
    pub multiplier: f64,
    /// Constant added afterwards.
    pub offset: f64,
}

/// One joint of a kinematic tree, together with the body it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Unique name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Parent joint index; `None` when the joint hangs from the world (the root body).
    pub parent: Option<usize>,
    /// Placement of the joint frame in the parent's joint frame at q = 0.
    pub parent_from_joint: Transform,
    axis: Unit<Vector3<f64>>,
    fast_axis: Axis,
    /// Limits.
    pub limits: JointLimits,
    /// Motor, gearbox and friction.
    pub drive: Drive,
    /// Where the joint's value comes from in q.
    pub coupling: Coupling,
}

impl Joint {
    /// A joint with default limits, an ideal drive and its own configuration index.
    pub fn new(
        name: impl Into<String>,
        kind: JointKind,
        parent: Option<usize>,
        parent_from_joint: Transform,
        axis: Unit<Vector3<f64>>,
        index: usize,
    ) -> Self {
        Self {
            name: name.into(),
            kind,
            parent,
            parent_from_joint,
            axis,
            fast_axis: Axis::classify(&axis),
            limits: JointLimits::default(),
            drive: Drive::default(),
            coupling: Coupling {
                index,
                multiplier: 1.0,
                offset: 0.0,
            },
        }
    }

    /// The unit axis in the joint frame.
    pub fn axis(&self) -> &Unit<Vector3<f64>> {
        &self.axis
    }

    /// The frame axis (0, 1 or 2) when the axis is exactly one, else `None`: the world axis of
    /// such a joint is a column of its world rotation, read off rather than multiplied out.
    #[inline(always)]
    pub(crate) fn frame_axis(&self) -> Option<usize> {
        match self.fast_axis {
            Axis::X => Some(0),
            Axis::Y => Some(1),
            Axis::Z => Some(2),
            Axis::General(_) => None,
        }
    }

    /// The joint's own value, `multiplier·q[index] + offset`, read from the configuration q.
    pub fn value(&self, q: &[f64]) -> f64 {
        self.coupling.multiplier * q[self.coupling.index] + self.coupling.offset
    }

    /// The joint motion `joint_from_child(q)`: a rotation about, or translation along, the axis.
    pub fn motion(&self, q: f64) -> Transform {
        match self.kind {
            JointKind::Revolute => Transform::from_parts(
                Translation3::identity(),
                Rotation3::from_axis_angle(&self.axis, q),
            ),
            JointKind::Prismatic => Transform::from_parts(
                Translation3::from(self.axis.into_inner() * q),
                Rotation3::identity(),
            ),
        }
    }

    /// `parent_from_child(q) = parent_from_joint · motion(q)`, with the product written out for
    /// axis-aligned joints (a rotation about a frame axis touches two columns only).
    #[inline(always)]
    pub fn parent_from_child(&self, q: f64) -> Transform {
        let (s, c) = match self.kind {
            JointKind::Revolute => q.sin_cos(),
            JointKind::Prismatic => (0.0, 1.0),
        };
        self.parent_from_child_sin_cos(q, s, c)
    }

    /// [`parent_from_child`](Self::parent_from_child) given `s = sin q`, `c = cos q` (read by
    /// revolute joints only), so that the passes can take the sines of all joints at once.
    #[inline(always)]
    pub(crate) fn parent_from_child_sin_cos(&self, q: f64, s: f64, c: f64) -> Transform {
        let p = &self.parent_from_joint;
        match self.kind {
            JointKind::Revolute => {
                let r = p.rotation.matrix();
                // Constant column indices, so that the matrix stays in registers (an index known
                // only at run time sends it through the stack).
                let m = match self.fast_axis {
                    Axis::X => turn_columns::<1, 2>(r, s, c),
                    Axis::Y => turn_columns::<2, 0>(r, s, c),
                    Axis::Z => turn_columns::<0, 1>(r, s, c),
                    Axis::General(_) => return p * self.motion(q),
                };
                Transform::from_parts(p.translation, Rotation3::from_matrix_unchecked(m))
            }
            JointKind::Prismatic => {
                let t = p.translation.vector + p.rotation * (self.axis.into_inner() * q);
                Transform::from_parts(Translation3::from(t), p.rotation)
            }
        }
    }
}

/// `r·Rk(q)` for the rotation Rk about frame axis k, given `s = sin q`, `c = cos q`, with
/// `(k, I, J)` cyclic: columns I and J turn in their plane,
/// `[.., c·r_I + s·r_J, −s·r_I + c·r_J, ..]`, and column k stays (Siciliano et al. 2009, eq. 2.6–2.8).
#[inline(always)]
fn turn_columns<const I: usize, const J: usize>(r: &Matrix3<f64>, s: f64, c: f64) -> Matrix3<f64> {
    let mut m = *r;
    for k in 0..3 {
        let (ri, rj) = (r[(k, I)], r[(k, J)]);
        m[(k, I)] = ri * c + rj * s;
        m[(k, J)] = rj * c - ri * s;
    }
    m
}
