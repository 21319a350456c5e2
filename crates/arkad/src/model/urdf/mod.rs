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
//!   The master must exist, be movable, not be a mimic itself, and come before the mimic in
//!   the joint order.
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

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use roxmltree::{Document, Node};

use super::dh::inertia_tensor;
use super::{
    Coupling, Drive, Frame, Joint, JointKind, JointLimits, Model, ModelParts, DEFAULT_GRAVITY,
};
use crate::error::{Error, Result};
use crate::spatial::{Inertia, Transform, TransformExt};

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
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = Document::parse_with_options(xml, options).map_err(|e| {
        let line = match e {
            roxmltree::Error::UnexpectedEndOfStream => xml.lines().count().max(1),
            _ => e.pos().row as usize,
        };
        Error::Parse {
            source_name: source_name.to_string(),
            line: Some(line),
            message: format!("malformed XML: {e}"),
        }
    })?;
    let root = doc.root_element();
    let parser = Parser {
        doc: &doc,
        source: source_name,
        ns: root.tag_name().namespace(),
    };
    parser.model(root)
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

// ---------------------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------------------

struct Parser<'a, 'input> {
    doc: &'a Document<'input>,
    source: &'a str,
    /// The namespace of the `<robot>` element: URDF elements are those in it.
    ns: Option<&'a str>,
}

type XmlNode<'a, 'input> = Node<'a, 'input>;

/// One `<link>`.
struct LinkDesc<'a, 'input> {
    name: &'a str,
    node: XmlNode<'a, 'input>,
    /// The inertia in the link frame.
    inertia: Option<Inertia>,
}

/// One `<mimic>`.
struct MimicDesc<'a, 'input> {
    master: &'a str,
    multiplier: f64,
    offset: f64,
    node: XmlNode<'a, 'input>,
}

/// One `<joint>`.
struct JointDesc<'a, 'input> {
    name: &'a str,
    node: XmlNode<'a, 'input>,
    /// `None` for a fixed joint.
    kind: Option<JointKind>,
    parent: usize,
    child: usize,
    origin: Transform,
    axis: Unit<Vector3<f64>>,
    limits: JointLimits,
    damping: f64,
    friction: f64,
    mimic: Option<MimicDesc<'a, 'input>>,
    drive: Option<Drive>,
    joint_frame: Option<(&'a str, XmlNode<'a, 'input>)>,
    coupling: Option<(f64, f64)>,
}

impl<'a, 'input> Parser<'a, 'input> {
    fn line(&self, node: XmlNode<'a, 'input>) -> usize {
        self.doc.text_pos_at(node.range().start).row as usize
    }

    fn err(&self, node: XmlNode<'a, 'input>, message: impl Into<String>) -> Error {
        Error::Parse {
            source_name: self.source.to_string(),
            line: Some(self.line(node)),
            message: message.into(),
        }
    }

    /// A URDF element called `name`.
    fn is(&self, node: XmlNode<'a, 'input>, name: &str) -> bool {
        node.is_element()
            && node.tag_name().name() == name
            && node.tag_name().namespace() == self.ns
    }

    /// The first URDF child element called `name`.
    fn child(&self, node: XmlNode<'a, 'input>, name: &str) -> Option<XmlNode<'a, 'input>> {
        node.children().find(|c| self.is(*c, name))
    }

    /// The first arkad extension child element called `name`.
    fn ext(&self, node: XmlNode<'a, 'input>, name: &str) -> Option<XmlNode<'a, 'input>> {
        node.children().find(|c| {
            c.is_element()
                && c.tag_name().name() == name
                && c.tag_name().namespace() == Some(ARKAD_NAMESPACE)
        })
    }

    fn required(&self, what: &str, node: XmlNode<'a, 'input>, attr: &str) -> Result<&'a str> {
        node.attribute(attr).ok_or_else(|| {
            self.err(
                node,
                format!(
                    "{what}<{}> has no '{attr}' attribute",
                    node.tag_name().name()
                ),
            )
        })
    }

    /// Parses one number of `text` (the value of `attr`, or the element text when `attr` is
    /// empty); infinities only when `allow_inf`.
    fn number(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
        token: &str,
        text: &str,
        allow_inf: bool,
    ) -> Result<f64> {
        let place = if attr.is_empty() {
            format!(
                "<{}>{}</{}>",
                node.tag_name().name(),
                text.trim(),
                node.tag_name().name()
            )
        } else {
            format!("<{} {attr}=\"{text}\">", node.tag_name().name())
        };
        match token.parse::<f64>() {
            Ok(v) if v.is_finite() || (allow_inf && v.is_infinite()) => Ok(v),
            Ok(v) => Err(self.err(
                node,
                format!("{what}{place}: {v} is not allowed (values must be finite)"),
            )),
            Err(_) => Err(self.err(node, format!("{what}{place}: '{token}' is not a number"))),
        }
    }

    /// The numbers of attribute `attr`, exactly `count` of them; `None` when it is absent.
    fn numbers(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
        count: usize,
        allow_inf: bool,
    ) -> Result<Option<Vec<f64>>> {
        let Some(text) = node.attribute(attr) else {
            return Ok(None);
        };
        let values = text
            .split_whitespace()
            .map(|t| self.number(what, node, attr, t, text, allow_inf))
            .collect::<Result<Vec<f64>>>()?;
        if values.len() != count {
            return Err(self.err(
                node,
                format!(
                    "{what}<{} {attr}=\"{text}\">: expected {count} number{}, got {}",
                    node.tag_name().name(),
                    if count == 1 { "" } else { "s" },
                    values.len()
                ),
            ));
        }
        Ok(Some(values))
    }

    fn scalar(&self, what: &str, node: XmlNode<'a, 'input>, attr: &str) -> Result<Option<f64>> {
        Ok(self.numbers(what, node, attr, 1, false)?.map(|v| v[0]))
    }

    fn scalar_or(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
        default: f64,
    ) -> Result<f64> {
        Ok(self.scalar(what, node, attr)?.unwrap_or(default))
    }

    fn vec3(&self, what: &str, node: XmlNode<'a, 'input>, attr: &str) -> Result<Option<[f64; 3]>> {
        Ok(self
            .numbers(what, node, attr, 3, false)?
            .map(|v| [v[0], v[1], v[2]]))
    }

    /// The transform of `xyz` and `rpy` attributes of `node` (zero when absent).
    fn xyz_rpy(&self, what: &str, node: XmlNode<'a, 'input>) -> Result<Transform> {
        let xyz = self.vec3(what, node, "xyz")?.unwrap_or([0.0; 3]);
        let rpy = self.vec3(what, node, "rpy")?.unwrap_or([0.0; 3]);
        Ok(Transform::from_xyz_rpy(xyz, rpy))
    }

    /// The `<origin>` child of `node`, identity when absent.
    fn origin(&self, what: &str, node: XmlNode<'a, 'input>) -> Result<Transform> {
        match self.child(node, "origin") {
            Some(o) => self.xyz_rpy(what, o),
            None => Ok(Transform::identity()),
        }
    }

    /// Six inertia entries `ixx ixy ixz iyy iyz izz` of `node`, all required.
    fn inertia_tensor(&self, what: &str, node: XmlNode<'a, 'input>) -> Result<Matrix3<f64>> {
        let mut v = [0.0; 6];
        for (slot, attr) in v.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
            self.required(what, node, attr)?;
            *slot = self.scalar(what, node, attr)?.expect("present");
        }
        let [ixx, ixy, ixz, iyy, iyz, izz] = v;
        Ok(inertia_tensor(ixx, iyy, izz, ixy, iyz, ixz))
    }

    fn mass(&self, what: &str, node: XmlNode<'a, 'input>, attr: &str) -> Result<f64> {
        self.required(what, node, attr)?;
        let m = self.scalar(what, node, attr)?.expect("present");
        if m < 0.0 {
            return Err(self.err(node, format!("{what}negative mass {m}")));
        }
        Ok(m)
    }

    fn link(&self, node: XmlNode<'a, 'input>) -> Result<LinkDesc<'a, 'input>> {
        let name = self.required("", node, "name")?;
        let what = format!("link '{name}': ");
        let inertia = match self.child(node, "inertial") {
            None => None,
            Some(inertial) => {
                let link_from_inertial = self.origin(&what, inertial)?;
                let mass_node = self.child(inertial, "mass").ok_or_else(|| {
                    self.err(inertial, format!("{what}<inertial> has no <mass> element"))
                })?;
                let mass = self.mass(&what, mass_node, "value")?;
                let tensor_node = self.child(inertial, "inertia").ok_or_else(|| {
                    self.err(
                        inertial,
                        format!("{what}<inertial> has no <inertia> element"),
                    )
                })?;
                let tensor = self.inertia_tensor(&what, tensor_node)?;
                Some(Inertia::new(mass, Vector3::zeros(), tensor).transformed(&link_from_inertial))
            }
        };
        Ok(LinkDesc {
            name,
            node,
            inertia,
        })
    }

    fn joint(
        &self,
        node: XmlNode<'a, 'input>,
        link_index: &HashMap<&'a str, usize>,
    ) -> Result<JointDesc<'a, 'input>> {
        let name = self.required("", node, "name")?;
        let what = format!("joint '{name}': ");
        let type_name = self.required(&what, node, "type")?;
        let (kind, continuous) = match type_name {
            "revolute" => (Some(JointKind::Revolute), false),
            "continuous" => (Some(JointKind::Revolute), true),
            "prismatic" => (Some(JointKind::Prismatic), false),
            "fixed" => (None, false),
            "floating" | "planar" => {
                return Err(self.err(
                    node,
                    format!(
                        "{what}type '{type_name}' is not supported (arkad models fixed-base robots \
                         with revolute, continuous, prismatic and fixed joints)"
                    ),
                ))
            }
            other => return Err(self.err(node, format!("{what}unknown joint type '{other}'"))),
        };
        let link_of = |tag: &str| -> Result<usize> {
            let el = self
                .child(node, tag)
                .ok_or_else(|| self.err(node, format!("{what}no <{tag}> element")))?;
            let link = self.required(&what, el, "link")?;
            link_index
                .get(link)
                .copied()
                .ok_or_else(|| self.err(el, format!("{what}{tag} link '{link}' does not exist")))
        };
        let parent = link_of("parent")?;
        let child = link_of("child")?;
        let origin = self.origin(&what, node)?;
        let mut desc = JointDesc {
            name,
            node,
            kind,
            parent,
            child,
            origin,
            axis: Vector3::x_axis(),
            limits: JointLimits::default(),
            damping: 0.0,
            friction: 0.0,
            mimic: None,
            drive: None,
            joint_frame: None,
            coupling: None,
        };
        if kind.is_none() {
            return Ok(desc);
        }
        if let Some(axis_node) = self.child(node, "axis") {
            let xyz = self
                .vec3(&what, axis_node, "xyz")?
                .unwrap_or([1.0, 0.0, 0.0]);
            let v = Vector3::from(xyz);
            let norm = v.norm();
            if !(norm > 0.0 && norm.is_finite()) {
                return Err(self.err(axis_node, format!("{what}the axis {v:?} has zero length")));
            }
            desc.axis = Unit::new_unchecked(v / norm);
        }
        if let Some(limit) = self.child(node, "limit") {
            let get = |attr: &str| -> Result<Option<f64>> {
                Ok(self.numbers(&what, limit, attr, 1, true)?.map(|v| v[0]))
            };
            let lower = get("lower")?.unwrap_or(0.0);
            let upper = get("upper")?.unwrap_or(0.0);
            desc.limits.effort = get("effort")?;
            desc.limits.velocity = get("velocity")?;
            // lower = upper = 0 (both absent, or written so) means no position limits.
            let unlimited = continuous || (lower == 0.0 && upper == 0.0);
            if !unlimited {
                if lower > upper {
                    return Err(self.err(
                        limit,
                        format!("{what}lower limit {lower} is above the upper limit {upper}"),
                    ));
                }
                desc.limits.lower = lower;
                desc.limits.upper = upper;
            }
        }
        if let Some(ext) = self.ext(node, "limit") {
            let get = |attr: &str| -> Result<Option<f64>> {
                Ok(self.numbers(&what, ext, attr, 1, true)?.map(|v| v[0]))
            };
            desc.limits.acceleration = get("acceleration")?;
            desc.limits.jerk = get("jerk")?;
        }
        let l = &desc.limits;
        for (attr, v) in [
            ("effort", l.effort),
            ("velocity", l.velocity),
            ("acceleration", l.acceleration),
            ("jerk", l.jerk),
        ] {
            if let Some(v) = v.filter(|v| *v < 0.0) {
                return Err(self.err(node, format!("{what}negative {attr} limit {v}")));
            }
        }
        if let Some(dynamics) = self.child(node, "dynamics") {
            desc.damping = self.scalar_or(&what, dynamics, "damping", 0.0)?;
            desc.friction = self.scalar_or(&what, dynamics, "friction", 0.0)?;
        }
        if let Some(mimic) = self.child(node, "mimic") {
            desc.mimic = Some(MimicDesc {
                master: self.required(&what, mimic, "joint")?,
                multiplier: self.scalar_or(&what, mimic, "multiplier", 1.0)?,
                offset: self.scalar_or(&what, mimic, "offset", 0.0)?,
                node: mimic,
            });
        }
        if let Some(d) = self.ext(node, "drive") {
            let drive = Drive {
                motor_inertia: self.scalar_or(&what, d, "motor_inertia", 0.0)?,
                gear_ratio: self.scalar_or(&what, d, "gear_ratio", 1.0)?,
                viscous: self.scalar_or(&what, d, "viscous", 0.0)?,
                coulomb: [
                    self.scalar_or(&what, d, "coulomb_pos", 0.0)?,
                    self.scalar_or(&what, d, "coulomb_neg", 0.0)?,
                ],
            };
            if drive.motor_inertia < 0.0 {
                return Err(self.err(
                    d,
                    format!("{what}negative motor inertia {}", drive.motor_inertia),
                ));
            }
            desc.drive = Some(drive);
        }
        if let Some(f) = self.ext(node, "joint_frame") {
            desc.joint_frame = Some((self.required(&what, f, "link")?, f));
        }
        if let Some(c) = self.ext(node, "coupling") {
            desc.coupling = Some((
                self.scalar_or(&what, c, "multiplier", 1.0)?,
                self.scalar_or(&what, c, "offset", 0.0)?,
            ));
        }
        Ok(desc)
    }

    /// Gear ratios by joint name from the `<transmission>` elements.
    fn gear_ratios(&self, robot: XmlNode<'a, 'input>) -> Result<HashMap<&'a str, f64>> {
        let mut ratios = HashMap::new();
        for tr in robot.children().filter(|c| self.is(*c, "transmission")) {
            let what = match tr.attribute("name") {
                Some(n) => format!("transmission '{n}': "),
                None => "transmission: ".to_string(),
            };
            let reduction = |el: XmlNode<'a, 'input>| -> Result<Option<f64>> {
                let Some(r) = self.child(el, "mechanicalReduction") else {
                    return Ok(None);
                };
                let text = r.text().unwrap_or("");
                let g = self.number(&what, r, "", text.trim(), text, false)?;
                if g == 0.0 {
                    return Err(self.err(r, format!("{what}a mechanical reduction of 0")));
                }
                Ok(Some(g))
            };
            let actuator = match self.child(tr, "actuator") {
                Some(a) => reduction(a)?,
                None => None,
            };
            let direct = reduction(tr)?;
            for j in tr.children().filter(|c| self.is(*c, "joint")) {
                let name = self.required(&what, j, "name")?;
                if let Some(g) = reduction(j)?.or(actuator).or(direct) {
                    ratios.insert(name, g);
                }
            }
        }
        Ok(ratios)
    }

    fn model(&self, robot: XmlNode<'a, 'input>) -> Result<Model> {
        if robot.tag_name().name() != "robot" {
            return Err(self.err(
                robot,
                format!(
                    "the root element is <{}>, not <robot>",
                    robot.tag_name().name()
                ),
            ));
        }
        let robot_name = self.required("", robot, "name")?;

        // Links.
        let mut links: Vec<LinkDesc> = Vec::new();
        let mut link_index: HashMap<&str, usize> = HashMap::new();
        for node in robot.children().filter(|c| self.is(*c, "link")) {
            let link = self.link(node)?;
            if let Some(&first) = link_index.get(link.name) {
                return Err(self.err(
                    node,
                    format!(
                        "link name '{}' is used twice (first on line {})",
                        link.name,
                        self.line(links[first].node)
                    ),
                ));
            }
            link_index.insert(link.name, links.len());
            links.push(link);
        }
        if links.is_empty() {
            return Err(self.err(robot, format!("robot '{robot_name}' has no links")));
        }

        // Joints.
        let mut joints: Vec<JointDesc> = Vec::new();
        let mut joint_index: HashMap<&str, usize> = HashMap::new();
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        for node in robot.children().filter(|c| self.is(*c, "joint")) {
            let joint = self.joint(node, &link_index)?;
            if let Some(&first) = joint_index.get(joint.name) {
                return Err(self.err(
                    node,
                    format!(
                        "joint name '{}' is used twice (first on line {})",
                        joint.name,
                        self.line(joints[first].node)
                    ),
                ));
            }
            if joint.parent == joint.child {
                return Err(self.err(
                    node,
                    format!(
                        "joint '{}': link '{}' is its own parent",
                        joint.name, links[joint.child].name
                    ),
                ));
            }
            if let Some(other) = parent_joint[joint.child] {
                return Err(self.err(
                    node,
                    format!(
                        "joint '{}': link '{}' is already the child of joint '{}' (line {})",
                        joint.name,
                        links[joint.child].name,
                        joints[other].name,
                        self.line(joints[other].node)
                    ),
                ));
            }
            parent_joint[joint.child] = Some(joints.len());
            joint_index.insert(joint.name, joints.len());
            joints.push(joint);
        }

        // The root link.
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => {
                return Err(self.err(
                    joints[0].node,
                    "no root link: every link is the child of a joint, so the joints form a cycle",
                ))
            }
            [_, second, ..] => {
                let names: Vec<&str> = roots.iter().map(|&r| links[r].name).collect();
                return Err(self.err(
                    links[*second].node,
                    format!(
                        "several root links ({}): every link but the root must be the child of a joint",
                        names.join(", ")
                    ),
                ));
            }
        };

        // Parents first, otherwise document order.
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
        for (j, joint) in joints.iter().enumerate() {
            children[joint.parent].push(j);
        }
        let mut order = Vec::with_capacity(joints.len());
        let mut ready: BinaryHeap<Reverse<usize>> =
            children[root].iter().map(|&j| Reverse(j)).collect();
        while let Some(Reverse(j)) = ready.pop() {
            order.push(j);
            ready.extend(children[joints[j].child].iter().map(|&c| Reverse(c)));
        }
        if order.len() < joints.len() {
            let j = (0..joints.len())
                .find(|j| !order.contains(j))
                .expect("some joint is unreached");
            return Err(self.err(
                joints[j].node,
                format!(
                    "joint '{}' is not connected to the root link '{}': the joints form a cycle",
                    joints[j].name, links[root].name
                ),
            ));
        }

        let ratios = self.gear_ratios(robot)?;

        // Bodies, frames and inertias.
        let mut body_of_link: Vec<Option<usize>> = vec![None; links.len()];
        let mut body_from_link = vec![Transform::identity(); links.len()];
        let mut frame_of_link = vec![0usize; links.len()];
        let mut frames = vec![Frame::new(links[root].name, None, Transform::identity())];
        let mut model_joints: Vec<Joint> = Vec::new();
        let mut inertias: Vec<Option<Inertia>> = Vec::new();
        let mut link_frames: Vec<usize> = Vec::new();
        let mut model_index: Vec<Option<usize>> = vec![None; joints.len()];
        for &j in &order {
            let desc = &joints[j];
            let (p, c) = (desc.parent, desc.child);
            let body_from_joint = body_from_link[p] * desc.origin;
            match desc.kind {
                None => {
                    body_of_link[c] = body_of_link[p];
                    body_from_link[c] = body_from_joint;
                }
                Some(kind) => {
                    let i = model_joints.len();
                    let mut joint = Joint::new(
                        desc.name,
                        kind,
                        body_of_link[p],
                        body_from_joint,
                        desc.axis,
                        0,
                    );
                    joint.limits = desc.limits;
                    joint.drive = match desc.drive {
                        Some(d) => d,
                        None => {
                            let g = ratios.get(desc.name).copied().unwrap_or(1.0);
                            let tc = if desc.friction == 0.0 {
                                0.0
                            } else {
                                desc.friction / g.abs()
                            };
                            Drive {
                                motor_inertia: 0.0,
                                gear_ratio: g,
                                viscous: desc.damping / (g * g),
                                coulomb: [tc, -tc],
                            }
                        }
                    };
                    model_joints.push(joint);
                    inertias.push(None);
                    link_frames.push(frames.len());
                    model_index[j] = Some(i);
                    body_of_link[c] = Some(i);
                    body_from_link[c] = Transform::identity();
                }
            }
            frame_of_link[c] = frames.len();
            frames.push(Frame {
                name: links[c].name.to_string(),
                parent: body_of_link[c],
                joint_from_frame: body_from_link[c],
                parent_frame: Some(frame_of_link[p]),
            });
            if let (Some(b), Some(inertia)) = (body_of_link[c], &links[c].inertia) {
                let contribution = inertia.transformed(&body_from_link[c]);
                inertias[b] = Some(match &inertias[b] {
                    Some(sum) => sum.combined(&contribution),
                    None => contribution,
                });
            }
        }

        // Configuration indices and mimic couplings.
        let mut next = 0;
        for &j in &order {
            let (Some(i), desc) = (model_index[j], &joints[j]) else {
                continue;
            };
            let what = format!("joint '{}': ", desc.name);
            model_joints[i].coupling = match &desc.mimic {
                None => {
                    let (multiplier, offset) = desc.coupling.unwrap_or((1.0, 0.0));
                    next += 1;
                    Coupling {
                        index: next - 1,
                        multiplier,
                        offset,
                    }
                }
                Some(m) => {
                    let Some(&mj) = joint_index.get(m.master) else {
                        return Err(self.err(
                            m.node,
                            format!("{what}mimics joint '{}', which does not exist", m.master),
                        ));
                    };
                    let master = &joints[mj];
                    let Some(mi) = model_index[mj] else {
                        return Err(self.err(
                            m.node,
                            format!("{what}mimics joint '{}', which is fixed", m.master),
                        ));
                    };
                    if master.mimic.is_some() {
                        return Err(self.err(
                            m.node,
                            format!(
                                "{what}mimics joint '{}', which is itself a mimic joint",
                                m.master
                            ),
                        ));
                    }
                    if mi > i {
                        return Err(self.err(
                            m.node,
                            format!(
                                "{what}mimics joint '{}', which comes after it in the joint order \
                                 (parents first, then file order): list the master first",
                                m.master
                            ),
                        ));
                    }
                    Coupling {
                        index: model_joints[mi].coupling.index,
                        multiplier: m.multiplier,
                        offset: m.offset,
                    }
                }
            };
        }

        let frame_named = |name: &str, node: XmlNode<'a, 'input>, what: &str| -> Result<usize> {
            link_index
                .get(name)
                .map(|&l| frame_of_link[l])
                .ok_or_else(|| self.err(node, format!("{what}link '{name}' does not exist")))
        };
        for &j in &order {
            if let (Some(i), Some((name, node))) = (model_index[j], joints[j].joint_frame) {
                link_frames[i] = frame_named(
                    name,
                    node,
                    &format!("joint '{}': <arkad:joint_frame>: ", joints[j].name),
                )?;
            }
        }

        // End effector: the leaf ending the longest chain of links, unless the file names one.
        let ee_frame = match self.ext(robot, "end_effector") {
            Some(node) => frame_named(
                self.required("", node, "link")?,
                node,
                "<arkad:end_effector>: ",
            )?,
            None => {
                let mut depth = vec![0usize; frames.len()];
                for k in 1..frames.len() {
                    depth[k] = frames[k].parent_frame.map_or(0, |p| depth[p] + 1);
                }
                let leaves = leaf_indices(&frames);
                let best = leaves.iter().map(|&k| depth[k]).max();
                leaves
                    .into_iter()
                    .find(|&k| Some(depth[k]) == best)
                    .unwrap_or(frames.len() - 1)
            }
        };

        let tool = match self.ext(robot, "tool") {
            Some(node) => self.xyz_rpy("<arkad:tool>: ", node)?,
            None => Transform::identity(),
        };
        let gravity = match self.ext(robot, "gravity") {
            Some(node) => Vector3::from(
                self.vec3("<arkad:gravity>: ", node, "xyz")?
                    .unwrap_or(DEFAULT_GRAVITY),
            ),
            None => Vector3::from(DEFAULT_GRAVITY),
        };
        let payload = match self.ext(robot, "payload") {
            Some(node) => {
                let what = "<arkad:payload>: ";
                let mass = self.mass(what, node, "mass")?;
                let com = Vector3::from(self.vec3(what, node, "xyz")?.unwrap_or([0.0; 3]));
                Some(Inertia::new(mass, com, self.inertia_tensor(what, node)?))
            }
            None => None,
        };

        let model = Model::new(ModelParts {
            name: robot_name.to_string(),
            description: format!("{robot_name} (URDF {})", self.source),
            joints: model_joints,
            link_inertias: inertias
                .into_iter()
                .map(Option::unwrap_or_default)
                .collect(),
            frames,
            link_frames,
            gravity,
            ee_frame,
            tool: Transform::identity(),
            dh: None,
        })
        .map_err(|e| match e {
            Error::Model(message) => Error::Parse {
                source_name: self.source.to_string(),
                line: None,
                message,
            },
            other => other,
        })?;
        let model = model.with_tool(tool);
        match payload {
            Some(p) => model.with_payload(p),
            None => Ok(model),
        }
    }
}

// ---------------------------------------------------------------------------------------
// Export
// ---------------------------------------------------------------------------------------

/// A float written so that it reads back to the same value (`inf` for infinities; `-0` as 0).
fn num(v: f64) -> String {
    if v == 0.0 {
        "0.0".to_string()
    } else {
        format!("{v:?}")
    }
}

fn nums(v: &[f64]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(" ")
}

fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

fn is_identity(t: &Transform) -> bool {
    t.translation.vector == Vector3::zeros() && *t.rotation.matrix() == Matrix3::identity()
}

/// Roll, pitch, yaw with `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
fn rpy_from_rotation(r: &Rotation3<f64>) -> [f64; 3] {
    crate::spatial::euler::rotation_to_rpy(r).primary
}

fn xyz_rpy_attrs(t: &Transform) -> String {
    let p = t.translation.vector;
    format!(
        "xyz=\"{}\" rpy=\"{}\"",
        nums(&[p.x, p.y, p.z]),
        nums(&rpy_from_rotation(&t.rotation))
    )
}

fn inertia_attrs(i: &Matrix3<f64>) -> String {
    format!(
        "ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"",
        num(i[(0, 0)]),
        num(i[(0, 1)]),
        num(i[(0, 2)]),
        num(i[(1, 1)]),
        num(i[(1, 2)]),
        num(i[(2, 2)])
    )
}

fn unique(base: String, taken: &mut HashSet<String>) -> String {
    let mut name = base.clone();
    let mut k = 2;
    while taken.contains(&name) {
        name = format!("{base}_{k}");
        k += 1;
    }
    taken.insert(name.clone());
    name
}

/// Writes `model` as URDF with arkad extensions (see the [module documentation](self)), such
/// that [`from_urdf_str`] gives back the same kinematics and dynamics: every named frame's
/// world pose, the end-effector frame, tool and payload, body inertias, drives, limits and
/// mimic couplings (to rounding, ~1e-16, from the roll-pitch-yaw angles). Links are written
/// in frame order where the tree allows, so a loaded URDF keeps its frame order. Plain URDF
/// tools see the same kinematics and rigid-body dynamics, joint-side friction, and no motor
/// inertia, tool or payload.
pub fn to_urdf_string(model: &Model) -> String {
    let mut ex = Exporter::new(model);
    let _ = writeln!(ex.out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        ex.out,
        "<!-- Written by arkad. The arkad:* elements are arkad extensions (motor-side drives, \
         tool, payload, end effector); other URDF tools ignore them. -->"
    );
    let _ = writeln!(
        ex.out,
        "<robot name=\"{}\" xmlns:arkad=\"{ARKAD_NAMESPACE}\">",
        escape(model.name())
    );
    let _ = writeln!(ex.out, "  <link name=\"{}\"/>", escape(&ex.link_name[0]));
    for k in 1..ex.nf {
        ex.ensure(k);
    }
    ex.joints_through(model.njoints());
    let out = &mut ex.out;
    let _ = writeln!(
        out,
        "  <arkad:end_effector link=\"{}\"/>",
        escape(&model.frames()[model.ee_frame()].name)
    );
    if !is_identity(model.tool()) {
        let _ = writeln!(out, "  <arkad:tool {}/>", xyz_rpy_attrs(model.tool()));
    }
    if let Some(p) = model.payload() {
        let _ = writeln!(
            out,
            "  <arkad:payload mass=\"{}\" xyz=\"{}\" {}/>",
            num(p.mass),
            nums(p.com.as_slice()),
            inertia_attrs(&p.inertia_com)
        );
    }
    if *model.gravity() != Vector3::from(DEFAULT_GRAVITY) {
        let _ = writeln!(
            out,
            "  <arkad:gravity xyz=\"{}\"/>",
            nums(model.gravity().as_slice())
        );
    }
    let _ = writeln!(out, "</robot>");
    ex.out
}

/// The state of [`to_urdf_string`]. Links are numbered: ids below `nf` are the model's
/// frames, id `nf + i` is the link made for body `i` when no frame sits at its origin.
struct Exporter<'m> {
    model: &'m Model,
    nf: usize,
    /// Each body's link id.
    body_link: Vec<usize>,
    /// For each frame, the joint whose body link it is.
    body_of_frame: Vec<Option<usize>>,
    link_name: Vec<String>,
    /// The URDF parent link of each frame written on a fixed joint.
    fixed_parent: Vec<usize>,
    /// The URDF parent link of each joint.
    joint_parent: Vec<usize>,
    emitted: Vec<bool>,
    /// Joints below this index are written.
    next_joint: usize,
    taken_joints: HashSet<String>,
    out: String,
}

impl<'m> Exporter<'m> {
    fn new(model: &'m Model) -> Self {
        let frames = model.frames();
        let joints = model.joints();
        let (nf, n) = (frames.len(), joints.len());
        // Each body's link: a frame at the body origin if there is one, else a new link.
        let body_frame: Vec<Option<usize>> = (0..n)
            .map(|i| {
                let at_origin = |k: usize| {
                    frames[k].parent == Some(i) && is_identity(&frames[k].joint_from_frame)
                };
                let lf = model.link_frames()[i];
                if at_origin(lf) {
                    Some(lf)
                } else {
                    (1..nf).find(|&k| at_origin(k))
                }
            })
            .collect();
        let mut taken_links: HashSet<String> = frames.iter().map(|f| f.name.clone()).collect();
        let mut link_name: Vec<String> = frames.iter().map(|f| f.name.clone()).collect();
        let mut body_of_frame = vec![None; nf];
        for (i, bf) in body_frame.iter().enumerate() {
            let name = match bf {
                Some(k) => {
                    body_of_frame[*k] = Some(i);
                    frames[*k].name.clone()
                }
                None => unique(format!("body{}", i + 1), &mut taken_links),
            };
            link_name.push(name);
        }
        let body_link: Vec<usize> = (0..n).map(|i| body_frame[i].unwrap_or(nf + i)).collect();
        let carrier = |b: Option<usize>| b.map_or(0, |i| body_link[i]);
        // A frame hangs from its parent_frame when that is on the same body (and cannot close
        // a loop), otherwise from its body's link; a body link from its parent_frame when
        // that is on the parent body, otherwise from the parent body's link.
        let fixed_parent: Vec<usize> = (0..nf)
            .map(|k| {
                let b = frames[k].parent;
                frames[k]
                    .parent_frame
                    .filter(|&p| {
                        p < nf
                            && p != k
                            && frames[p].parent == b
                            && (p < k || p == 0 || body_of_frame[p].is_some())
                    })
                    .unwrap_or_else(|| carrier(b))
            })
            .collect();
        let joint_parent: Vec<usize> = (0..n)
            .map(|i| {
                let pb = joints[i].parent;
                body_frame[i]
                    .and_then(|k| frames[k].parent_frame)
                    .filter(|&p| p < nf && frames[p].parent == pb)
                    .unwrap_or_else(|| carrier(pb))
            })
            .collect();
        let mut emitted = vec![false; nf + n];
        emitted[0] = true;
        Self {
            model,
            nf,
            body_link,
            body_of_frame,
            link_name,
            fixed_parent,
            joint_parent,
            emitted,
            next_joint: 0,
            taken_joints: joints.iter().map(|j| j.name.clone()).collect(),
            out: String::new(),
        }
    }

    /// The pose of link `id` in its body's frame.
    fn pose_in_body(&self, id: usize) -> Transform {
        if id < self.nf {
            self.model.frames()[id].joint_from_frame
        } else {
            Transform::identity()
        }
    }

    /// `parent_from_child` from both poses in the body frame.
    fn relative(&self, parent: usize, body_from_child: &Transform) -> Transform {
        let body_from_parent = self.pose_in_body(parent);
        if is_identity(&body_from_parent) {
            *body_from_child
        } else {
            body_from_parent.inverse() * body_from_child
        }
    }

    /// Writes link `id` and everything it hangs from: the fixed joints down to it, and the
    /// movable joints (in model order) up to the one whose body carries it.
    fn ensure(&mut self, id: usize) {
        let mut chain = Vec::new();
        let mut cur = id;
        while !self.emitted[cur] {
            let body = if cur < self.nf {
                self.body_of_frame[cur]
            } else {
                Some(cur - self.nf)
            };
            if let Some(i) = body {
                self.joints_through(i + 1);
                break;
            }
            chain.push(cur);
            cur = self.fixed_parent[cur];
        }
        for &k in chain.iter().rev() {
            if !self.emitted[k] {
                self.write_fixed(k);
                self.emitted[k] = true;
            }
        }
    }

    /// Writes the movable joints below index `end`.
    fn joints_through(&mut self, end: usize) {
        while self.next_joint < end {
            let i = self.next_joint;
            self.next_joint += 1;
            self.ensure(self.joint_parent[i]);
            self.write_joint(i);
            self.emitted[self.body_link[i]] = true;
        }
    }

    fn write_fixed(&mut self, k: usize) {
        let frame = &self.model.frames()[k];
        let parent = self.fixed_parent[k];
        let name = unique(
            format!("{}_fixed_joint", frame.name),
            &mut self.taken_joints,
        );
        let origin = xyz_rpy_attrs(&self.relative(parent, &frame.joint_from_frame));
        let out = &mut self.out;
        let _ = writeln!(out, "  <link name=\"{}\"/>", escape(&self.link_name[k]));
        let _ = writeln!(out, "  <joint name=\"{}\" type=\"fixed\">", escape(&name));
        let _ = writeln!(out, "    <origin {origin}/>");
        let _ = writeln!(
            out,
            "    <parent link=\"{}\"/>",
            escape(&self.link_name[parent])
        );
        let _ = writeln!(out, "    <child link=\"{}\"/>", escape(&self.link_name[k]));
        let _ = writeln!(out, "  </joint>");
    }

    fn write_joint(&mut self, i: usize) {
        let model = self.model;
        let joint = &model.joints()[i];
        let parent = self.joint_parent[i];
        let child = self.body_link[i];
        let origin = xyz_rpy_attrs(&self.relative(parent, &joint.parent_from_joint));
        let out = &mut self.out;
        let b = &model.link_inertias()[i];
        if b.is_zero() && b.com == Vector3::zeros() {
            let _ = writeln!(out, "  <link name=\"{}\"/>", escape(&self.link_name[child]));
        } else {
            let _ = writeln!(out, "  <link name=\"{}\">", escape(&self.link_name[child]));
            let _ = writeln!(out, "    <inertial>");
            let _ = writeln!(
                out,
                "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>",
                nums(b.com.as_slice())
            );
            let _ = writeln!(out, "      <mass value=\"{}\"/>", num(b.mass));
            let _ = writeln!(out, "      <inertia {}/>", inertia_attrs(&b.inertia_com));
            let _ = writeln!(out, "    </inertial>");
            let _ = writeln!(out, "  </link>");
        }
        let l = &joint.limits;
        let continuous = joint.kind == JointKind::Revolute
            && l.lower == f64::NEG_INFINITY
            && l.upper == f64::INFINITY;
        let type_name = if continuous {
            "continuous"
        } else {
            joint.kind.name()
        };
        let _ = writeln!(
            out,
            "  <joint name=\"{}\" type=\"{type_name}\">",
            escape(&joint.name)
        );
        let _ = writeln!(out, "    <origin {origin}/>");
        let _ = writeln!(
            out,
            "    <parent link=\"{}\"/>",
            escape(&self.link_name[parent])
        );
        let _ = writeln!(
            out,
            "    <child link=\"{}\"/>",
            escape(&self.link_name[child])
        );
        let _ = writeln!(out, "    <axis xyz=\"{}\"/>", nums(joint.axis().as_slice()));
        let mut limit = String::new();
        if !continuous {
            let _ = write!(
                limit,
                " lower=\"{}\" upper=\"{}\"",
                num(l.lower),
                num(l.upper)
            );
        }
        if let Some(e) = l.effort {
            let _ = write!(limit, " effort=\"{}\"", num(e));
        }
        if let Some(v) = l.velocity {
            let _ = write!(limit, " velocity=\"{}\"", num(v));
        }
        if !limit.is_empty() {
            let _ = writeln!(out, "    <limit{limit}/>");
        }
        let d = &joint.drive;
        let damping = d.gear_ratio * d.gear_ratio * d.viscous;
        let friction = d.gear_ratio.abs() * 0.5 * (d.coulomb[0] - d.coulomb[1]);
        if damping != 0.0 || friction != 0.0 {
            let _ = writeln!(
                out,
                "    <dynamics damping=\"{}\" friction=\"{}\"/>",
                num(damping),
                num(friction)
            );
        }
        let c = &joint.coupling;
        let master = model.dof_joint(c.index);
        if master.name != joint.name {
            let _ = writeln!(
                out,
                "    <mimic joint=\"{}\" multiplier=\"{}\" offset=\"{}\"/>",
                escape(&master.name),
                num(c.multiplier),
                num(c.offset)
            );
        } else if c.multiplier != 1.0 || c.offset != 0.0 {
            let _ = writeln!(
                out,
                "    <arkad:coupling multiplier=\"{}\" offset=\"{}\"/>",
                num(c.multiplier),
                num(c.offset)
            );
        }
        if *d != Drive::default() {
            let _ = writeln!(
                out,
                "    <arkad:drive motor_inertia=\"{}\" gear_ratio=\"{}\" viscous=\"{}\" coulomb_pos=\"{}\" coulomb_neg=\"{}\"/>",
                num(d.motor_inertia),
                num(d.gear_ratio),
                num(d.viscous),
                num(d.coulomb[0]),
                num(d.coulomb[1])
            );
        }
        let mut ext = String::new();
        if let Some(a) = l.acceleration {
            let _ = write!(ext, " acceleration=\"{}\"", num(a));
        }
        if let Some(j) = l.jerk {
            let _ = write!(ext, " jerk=\"{}\"", num(j));
        }
        if !ext.is_empty() {
            let _ = writeln!(out, "    <arkad:limit{ext}/>");
        }
        let lf = model.link_frames()[i];
        if lf != child {
            let _ = writeln!(
                out,
                "    <arkad:joint_frame link=\"{}\"/>",
                escape(&model.frames()[lf].name)
            );
        }
        let _ = writeln!(out, "  </joint>");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::{rot_x, rot_y, rot_z};

    #[test]
    fn rpy_round_trips_including_gimbal_lock() {
        let angles = [
            -3.0,
            -std::f64::consts::FRAC_PI_2,
            -1.2,
            -0.3,
            0.0,
            0.4,
            std::f64::consts::FRAC_PI_2,
            2.5,
            3.1,
        ];
        for &r in &angles {
            for &p in &angles {
                for &y in &angles {
                    for dp in [0.0, 1e-9, -1e-12, 6e-17] {
                        let rot = rot_z(y) * rot_y(p + dp) * rot_x(r);
                        let [rr, pp, yy] = rpy_from_rotation(&rot);
                        let back = rot_z(yy) * rot_y(pp) * rot_x(rr);
                        let err = (back.matrix() - rot.matrix()).abs().max();
                        assert!(err < 1e-15, "rpy ({r}, {p}+{dp}, {y}): error {err:e}");
                    }
                }
            }
        }
    }
}
