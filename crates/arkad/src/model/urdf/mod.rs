//! URDF robot descriptions: loading with urdfdom's semantics, and export.
//!
//! # Loading ([`from_urdf_str`], [`from_urdf_file`])
//!
//! The model follows what urdfdom and Pinocchio make of a file:
//!
//! - **Root.** The root link (the one link that is no joint's child) is the world, frame 0,
//!   named after the link. A second root, a link that is the child of two joints, and a
//!   cycle are errors.
//! - **Joints.** `revolute`, `continuous` (revolute with `±∞` position limits) and `prismatic`
//!   joints become [`Joint`]s; `fixed` joints are merged: a link on a fixed joint rides on
//!   the body of the nearest movable ancestor (or on the world). `floating` and `planar` are
//!   rejected. A joint's `parent_from_joint` is its `<origin>` composed with the fixed
//!   transforms from the child link of that ancestor. `<axis xyz>` defaults to `1 0 0` and is
//!   normalised; a zero axis is an error.
//! - **Origins.** `<origin xyz rpy>`: a missing element or attribute is zero; `rpy` is the
//!   fixed-axis XYZ convention `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
//! - **Order.** Joints are ordered parents first and otherwise in document order (the
//!   smallest topological order by position in the file); configuration indices go to the
//!   non-mimic movable joints in that order. A file that lists parents first is therefore
//!   read in file order. (Pinocchio numbers the joints of a branched tree depth first, with
//!   siblings sorted by joint name as urdfdom keeps joints in a sorted map, so the orders can
//!   differ on branched trees; on serial chains, with or without fixed side links, they agree.)
//! - **Frames.** Every link becomes a [`Frame`] named after it, on the body that carries it;
//!   its `parent_frame` is the frame of its parent link, so the leaves of the link tree are
//!   the frames nothing hangs from ([`urdf_leaf_links`]). Joint `i`'s reported frame
//!   ([`Model::link_frames`]) is its child link: the world pose of that link after the joint
//!   motion (Pinocchio's `oMi`).
//! - **Limits.** `<limit lower upper effort velocity>`: `lower` and `upper` default to 0 as in
//!   urdfdom, **but a revolute or prismatic joint whose limits are `lower = upper = 0` (or that
//!   has no `<limit>` element) is read as having no position limits** (`±∞`): such files (the
//!   double pendulum of example-robot-data) mean "unlimited", not "locked". `effort` and
//!   `velocity`, which urdfdom requires, are `None` when absent. Infinite values (`inf`) are
//!   accepted in `<limit>`; NaN nowhere.
//! - **Inertia.** `<inertial>`: the `<origin>` places the centre of mass and rotates the
//!   inertia tensor (given about the centre of mass, in the inertial frame's axes) into the
//!   link frame; the link inertia is then expressed in its body's frame, and the links of a
//!   body are lumped with [`Inertia::combined`]. Links fixed to the world contribute nothing.
//!   `<mass value>` and all six `<inertia>` entries are required when `<inertial>` is present.
//! - **Friction.** `<dynamics damping friction>` (joint side) is stored in the motor-side
//!   form of [`Drive`]: with the gear ratio `G` of a `<transmission>` that names the joint
//!   (its `<joint><mechanicalReduction>`, else its `<actuator><mechanicalReduction>`, else a
//!   `<mechanicalReduction>` directly in the transmission; default 1), `viscous = damping/G²`
//!   and `coulomb = [friction/|G|, −friction/|G|]`, so that `G²·B` and `|G|·Tc` give back the
//!   file's values. The motor inertia is 0.
//! - **Mimic.** `<mimic joint multiplier offset>` (defaults 1 and 0): the joint shares its
//!   master's configuration index with that multiplier and offset, so it is not part of q.
//!   The master must exist, be movable and not be a mimic itself; it may come before or
//!   after the mimic (element order carries no meaning, as in urdfdom and Pinocchio).
//! - **Geometry.** `<visual>` and `<collision>` (box, cylinder, sphere, mesh with `scale`),
//!   their `<origin>` in the link frame and a visual's `<material>` (its `<color rgba>`, or
//!   those of the robot-level `<material>` of that name) are kept on the model per link
//!   ([`Model::geometry`]); mesh URIs are resolved and read only when asked
//!   ([`Model::with_meshes`](crate::model::Model::with_meshes), with a
//!   [`PackageResolver`](crate::model::PackageResolver)).
//! - **End effector.** The leaf link at the end of the longest chain of links (the last link
//!   of a serial chain; ties go to the first in joint order), unless an `<arkad:end_effector>`
//!   element names one. Gravity is [`DEFAULT_GRAVITY`].
//! - **Names.** The model's name is the robot's `name` attribute; its description is that
//!   name with the source name.
//! - Unknown elements and attributes are ignored, as urdfdom does.
//!
//! Malformed XML, malformed numbers (`"1.0 abc"`), missing required attributes, duplicated
//! names, unknown links, cycles and unsupported joints are [`Error::Parse`] errors that give
//! the source name and the 1-based line of the offending element.
//!
//! # arkad extensions
//!
//! Elements in the namespace [`ARKAD_NAMESPACE`] (written with the prefix `arkad:`) carry
//! what plain URDF cannot express; other URDF tools ignore them. Inside a `<joint>`:
//!
//! - `<arkad:drive motor_inertia gear_ratio viscous coulomb_pos coulomb_neg/>`: the motor-side
//!   [`Drive`] (defaults 0, 1, 0, 0, 0). It replaces what `<dynamics>` and `<transmission>`
//!   would give.
//! - `<arkad:limit acceleration jerk/>`: the limits URDF has no attribute for.
//! - `<arkad:joint_frame link/>`: the link reported as the joint's pose instead of its child.
//! - `<arkad:coupling multiplier offset/>`: a non-mimic joint's own coupling
//!   `q_joint = multiplier·q + offset` (mimics of it are then relative to q, not to its value).
//!
//! Inside `<robot>`: `<arkad:end_effector link/>`, `<arkad:tool xyz rpy/>` (the tool
//! transform, see [`Model::with_tool`]), `<arkad:payload mass xyz ixx ixy ixz iyy iyz izz/>`
//! (a payload at the tool frame, centre of mass `xyz` and inertia about it in tool axes, see
//! [`Model::with_payload`]) and `<arkad:gravity xyz/>`.
//!
//! # Export ([`to_urdf_string`])
//!
//! Any model can be written out, so that loading the text back gives the same kinematics
//! (every named frame's world pose, the same end-effector frame and tool) and the same
//! dynamics (body inertias, drives, limits, mimic couplings, payload, gravity). Each body
//! becomes a link: the frame at the body's origin when there is one (a URDF child link),
//! otherwise a new link `body{i}` (DH models, whose frames `link{i}` are not at the joint);
//! every other frame becomes a link on a fixed joint, under its `parent_frame` when that
//! frame is on the same body. The whole body inertia goes on the body's link. Friction is
//! also written as joint-side `<dynamics>` (`damping = G²·B`, `friction = |G|·(Tc₊ − Tc₋)/2`,
//! i.e. gear ratio 1), for other tools; the motor inertia, the gear ratio and an asymmetric
//! Coulomb friction exist only in `<arkad:drive>`. A DH model's table ([`Model::dh`]) and the
//! names of merged fixed joints are not kept.
//!
//! # Layout
//!
//! One file per step or element kind: `read.rs` (the XML document, element lookup, errors
//! with lines), `numbers.rs` (numbers, vectors, origins, masses and inertia tensors in
//! attributes), `links.rs` (`<link>`, `<inertial>`), `joints.rs` (`<joint>`, `<axis>`,
//! `<limit>`, `<dynamics>`), `mimic.rs` (`<mimic>`), `transmissions.rs` (`<transmission>`
//! gear ratios), `extensions.rs` (the `arkad:` elements), `tree.rs` (the kinematic tree
//! and the [`Model`]) and `write.rs` (export).
//!
//! [`Joint`]: super::Joint
//! [`Drive`]: super::Drive
//! [`DEFAULT_GRAVITY`]: super::DEFAULT_GRAVITY
//! [`Inertia::combined`]: crate::spatial::Inertia::combined

mod extensions;
mod geometry;
mod joints;
mod links;
mod mimic;
mod numbers;
mod read;
mod transmissions;
mod tree;
mod write;

use std::path::Path;

pub use write::to_urdf_string;

use super::{Frame, Model};
use crate::error::{Error, Result};

/// The XML namespace of arkad's URDF extensions (`xmlns:arkad="urn:arkad:urdf"`).
pub const ARKAD_NAMESPACE: &str = "urn:arkad:urdf";

impl Model {
    /// Loads a URDF file; see [`from_urdf_file`].
    pub fn from_urdf(path: impl AsRef<Path>) -> Result<Model> {
        from_urdf_file(path.as_ref())
    }

    /// Parses URDF text; `source_name` names it in errors. See [`from_urdf_str`].
    pub fn from_urdf_str(xml: &str, source_name: &str) -> Result<Model> {
        from_urdf_str(xml, source_name)
    }

    /// The model as URDF text; see [`to_urdf_string`].
    pub fn to_urdf(&self) -> String {
        to_urdf_string(self)
    }
}

/// Loads a URDF file (see the [module documentation](self) for the semantics). An unreadable
/// file is an [`Error::Io`]; errors in the file name it by its path.
pub fn from_urdf_file(path: &Path) -> Result<Model> {
    let xml = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    from_urdf_str(&xml, &path.display().to_string())
}

/// Parses URDF text (see the [module documentation](self) for the semantics); `source_name`
/// (a file name, or a description such as `<built-in panda>`) names it in errors.
pub fn from_urdf_str(xml: &str, source_name: &str) -> Result<Model> {
    let doc = read::parse_document(xml, source_name)?;
    read::Parser::new(&doc, source_name).model(doc.root_element())
}

/// The names of the leaf links of a URDF model: frames on a moving body that no other frame
/// hangs from (see [`Frame::parent_frame`]). These are the end effectors a user may pick.
///
/// Unlike [`Model::leaf_frames`], a link counts as a leaf even when joints hang from its
/// body through other links (the Panda's `panda_hand_tcp`, beside the finger joints).
pub fn urdf_leaf_links(model: &Model) -> Vec<String> {
    leaf_indices(model.frames())
        .into_iter()
        .map(|k| model.frames()[k].name.clone())
        .collect()
}

/// The indices of the frames on a moving body that no frame hangs from.
fn leaf_indices(frames: &[Frame]) -> Vec<usize> {
    let mut has_child = vec![false; frames.len()];
    for f in frames {
        if let Some(p) = f.parent_frame.filter(|&p| p < frames.len()) {
            has_child[p] = true;
        }
    }
    (1..frames.len())
        .filter(|&k| frames[k].parent.is_some() && !has_child[k])
        .collect()
}
