//! Mechanisms as graphs of rigid bodies and joints, at one configuration, for the analysis of
//! their mobility.
//!
//! A [`Mechanism`] lists its bodies (body 0 is the fixed frame, "ground") and its joints, each
//! joining two bodies, with the joint's location and axes in world coordinates at the
//! configuration being analysed. That is all the instantaneous (first-order) analysis needs:
//! every joint contributes the unit twists (screws) of its freedoms, and closed loops constrain
//! their sum (Davies 1981, "Kirchhoff's circulation law applied to multi-loop kinematic chains",
//! *Mech. Mach. Theory* 16(3); Tsai 1999, *Robot Analysis*, ch. 1).
//!
//! | file | what |
//! |---|---|
//! | [`mobility`] | Grübler-Kutzbach count and the rank of the loop-constraint Jacobian |
//! | `builders.rs` | mechanisms of serial models, Stewart platforms, delta robots and a four-bar |
//! | `description.rs` | the TOML description of a general mechanism |
//!
//! Twists are linear-first, `[v; ω]`, with `v` the velocity of the point at the world origin,
//! as everywhere in arkad: a revolute joint with unit axis `u` through `p` has the screw
//! `[p × u; u]`, a prismatic joint along `u` has `[u; 0]`.

pub(crate) mod builders;
#[cfg(feature = "toml")]
pub(crate) mod description;
pub(crate) mod mobility;

pub use builders::{
    delta_mechanism, four_bar, serial_mechanism, stewart_mechanism, DeltaLegs, StewartLegs,
};
#[cfg(feature = "toml")]
pub use description::{from_mechanism_toml_file, from_mechanism_toml_str};
pub use mobility::RANK_TOLERANCE;
pub use mobility::{mobility, Mobility};

use nalgebra::{Vector3, Vector6};

use crate::error::{check_finite, Error, Result};

/// The kind of a joint and its number of freedoms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MechanismJointKind {
    /// Rotation about one axis (1 freedom).
    Revolute,
    /// Translation along one axis (1 freedom).
    Prismatic,
    /// Rotation about and translation along one axis (2 freedoms).
    Cylindrical,
    /// Rotation about two intersecting axes (2 freedoms, a Hooke joint).
    Universal,
    /// Rotation about a point (3 freedoms, a ball joint).
    Spherical,
    /// No relative motion (a mimic joint, which follows its master, counts as one).
    Fixed,
}

impl MechanismJointKind {
    /// The number of freedoms `fᵢ`.
    pub fn freedoms(self) -> usize {
        match self {
            Self::Fixed => 0,
            Self::Revolute | Self::Prismatic => 1,
            Self::Cylindrical | Self::Universal => 2,
            Self::Spherical => 3,
        }
    }

    /// The name used in descriptions (`"revolute"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Revolute => "revolute",
            Self::Prismatic => "prismatic",
            Self::Cylindrical => "cylindrical",
            Self::Universal => "universal",
            Self::Spherical => "spherical",
            Self::Fixed => "fixed",
        }
    }
}

/// One joint of a mechanism, at the analysed configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct MechanismJoint {
    /// Name, for reports.
    pub name: String,
    /// Kind.
    pub kind: MechanismJointKind,
    /// The two bodies it joins: the motion is that of `bodies[1]` relative to `bodies[0]`.
    pub bodies: [usize; 2],
    /// A point on the joint's axes (the centre of a spherical or universal joint), world, m.
    pub point: Vector3<f64>,
    /// Unit axes, world: one for revolute, prismatic and cylindrical joints, two for a
    /// universal joint (the one fixed in `bodies[0]` first), none for spherical and fixed ones
    /// (a spherical joint rotates about all three world axes).
    pub axes: Vec<Vector3<f64>>,
}

impl MechanismJoint {
    /// A joint, with its axes normalised. Errors: a wrong number of axes for the kind, a zero
    /// or non-finite axis or point, or two parallel axes of a universal joint.
    pub fn new(
        name: impl Into<String>,
        kind: MechanismJointKind,
        bodies: [usize; 2],
        point: Vector3<f64>,
        axes: &[Vector3<f64>],
    ) -> Result<Self> {
        let name = name.into();
        check_finite("joint point", point.as_slice())?;
        let expected = match kind {
            MechanismJointKind::Revolute
            | MechanismJointKind::Prismatic
            | MechanismJointKind::Cylindrical => 1,
            MechanismJointKind::Universal => 2,
            MechanismJointKind::Spherical | MechanismJointKind::Fixed => 0,
        };
        if axes.len() != expected {
            return Err(Error::invalid(
                "joint axes",
                format!(
                    "joint '{name}' ({}) needs {expected} axes, got {}",
                    kind.name(),
                    axes.len()
                ),
            ));
        }
        let mut unit = Vec::with_capacity(axes.len());
        for a in axes {
            check_finite("joint axis", a.as_slice())?;
            let n = a.norm();
            if n < 1e-12 {
                return Err(Error::invalid(
                    "joint axis",
                    format!("joint '{name}': zero axis"),
                ));
            }
            unit.push(a / n);
        }
        if kind == MechanismJointKind::Universal && unit[0].cross(&unit[1]).norm() < 1e-9 {
            return Err(Error::invalid(
                "joint axes",
                format!("joint '{name}': the two axes of a universal joint are parallel"),
            ));
        }
        if bodies[0] == bodies[1] {
            return Err(Error::invalid(
                "joint bodies",
                format!("joint '{name}' joins body {} to itself", bodies[0]),
            ));
        }
        Ok(Self {
            name,
            kind,
            bodies,
            point,
            axes: unit,
        })
    }

    /// The unit twists of the joint's freedoms, `[v; ω]` about the world origin.
    pub fn screws(&self) -> Vec<Vector6<f64>> {
        let revolute = |u: &Vector3<f64>| {
            let v = self.point.cross(u);
            Vector6::new(v.x, v.y, v.z, u.x, u.y, u.z)
        };
        let prismatic = |u: &Vector3<f64>| Vector6::new(u.x, u.y, u.z, 0.0, 0.0, 0.0);
        match self.kind {
            MechanismJointKind::Revolute => vec![revolute(&self.axes[0])],
            MechanismJointKind::Prismatic => vec![prismatic(&self.axes[0])],
            MechanismJointKind::Cylindrical => {
                vec![revolute(&self.axes[0]), prismatic(&self.axes[0])]
            }
            MechanismJointKind::Universal => self.axes.iter().map(revolute).collect(),
            MechanismJointKind::Spherical => [Vector3::x(), Vector3::y(), Vector3::z()]
                .iter()
                .map(revolute)
                .collect(),
            MechanismJointKind::Fixed => Vec::new(),
        }
    }
}

/// A mechanism at one configuration: bodies and joints (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Mechanism {
    name: String,
    bodies: Vec<String>,
    joints: Vec<MechanismJoint>,
}

impl Mechanism {
    /// A mechanism from its body names (the first is the fixed body) and joints. Errors: no
    /// body, a joint naming a body that does not exist, or a body not connected to the fixed
    /// one through joints.
    pub fn new(
        name: impl Into<String>,
        bodies: Vec<String>,
        joints: Vec<MechanismJoint>,
    ) -> Result<Self> {
        let name = name.into();
        if bodies.is_empty() {
            return Err(Error::Model(format!("mechanism '{name}' has no body")));
        }
        for j in &joints {
            if let Some(&b) = j.bodies.iter().find(|&&b| b >= bodies.len()) {
                return Err(Error::Model(format!(
                    "joint '{}' names body {b}, but there are {} bodies",
                    j.name,
                    bodies.len()
                )));
            }
        }
        let m = Self {
            name,
            bodies,
            joints,
        };
        let (_, order) = m.spanning_tree();
        if let Some(b) = (0..m.bodies.len()).find(|b| !order.contains(b)) {
            return Err(Error::Model(format!(
                "body '{}' of mechanism '{}' is not connected to '{}'",
                m.bodies[b], m.name, m.bodies[0]
            )));
        }
        Ok(m)
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The body names; body 0 is fixed.
    pub fn bodies(&self) -> &[String] {
        &self.bodies
    }

    /// The joints.
    pub fn joints(&self) -> &[MechanismJoint] {
        &self.joints
    }

    /// A breadth-first spanning tree from the fixed body: for each body the joint that reaches
    /// it (`None` for the fixed body and for unreached ones), and the bodies in the order they
    /// were reached (the fixed body first).
    pub(crate) fn spanning_tree(&self) -> (Vec<Option<usize>>, Vec<usize>) {
        let nb = self.bodies.len();
        let mut via = vec![None; nb];
        let mut reached = vec![false; nb];
        reached[0] = true;
        let mut order = Vec::with_capacity(nb);
        let mut queue = std::collections::VecDeque::from([0usize]);
        while let Some(b) = queue.pop_front() {
            order.push(b);
            for (k, j) in self.joints.iter().enumerate() {
                let other = if j.bodies[0] == b {
                    j.bodies[1]
                } else if j.bodies[1] == b {
                    j.bodies[0]
                } else {
                    continue;
                };
                if !reached[other] {
                    reached[other] = true;
                    via[other] = Some(k);
                    queue.push_back(other);
                }
            }
        }
        (via, order)
    }
}
