//! arkad's TOML robot description, in two forms.
//!
//! **DH form** (`[[links]]`), with Robotics Toolbox's field names so that models port
//! directly (see the README for a complete example):
//!
//! ```toml
//! name = "puma560"
//! description = "Puma 560 (Unimation)"   # optional
//! convention = "standard"                # or "modified"
//! gravity = [0.0, 0.0, -9.81]            # optional
//! base = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]   # optional, also `tool`
//! [[links]]
//! joint = "revolute"                     # or "prismatic"
//! a = 0.0
//! alpha = 1.5707963267948966
//! d = 0.67183
//! theta = 0.0                            # constant θ of a prismatic joint
//! beta = 0.0                             # optional Hayati rotation about y (calibrated models)
//! offset = 0.0
//! flip = false
//! qlim = [-2.7925, 2.7925]
//! qdlim = 8.0                            # optional velocity, acceleration, jerk, effort limits
//! qddlim = 20.0
//! qdddlim = 200.0
//! taulim = 97.6
//! m = 0.0                                # optional dynamics: mass,
//! r = [0.0, 0.0, 0.0]                    # centre of mass in DH frame i,
//! I = [[0.0,0,0],[0,0.35,0],[0,0,0]]     # inertia about the centre of mass, frame-i axes,
//! Jm = 2.0e-4                            # motor inertia, gear ratio, viscous and Coulomb
//! G = -62.6111                           # friction (motor side)
//! B = 1.48e-3
//! Tc = [0.395, -0.435]
//! ```
//!
//! **Tree form** (`[[joints]]` and `[[frames]]`), which holds any [`Model`], URDF ones
//! included: the root frame's name, then each joint with its parent frame, the frame of the
//! body it moves (`child`), its placement `xyz`/`rpy` in the parent frame, its axis, the same
//! limit and drive fields as above, an optional `mimic = { joint, multiplier, offset }`, and
//! the body's inertia (`m`, `r`, `I`) in the child frame; each further frame is placed by
//! `xyz`/`rpy` in its parent frame. `ee` names the end-effector frame, `tool` its tool.
//!
//! **Geometry** (either form): one `[[geometry]]` table per visual or collision element of a
//! link (see [`super::Geometry`]), its pose `xyz`/`rpy` in the frame called `link`:
//!
//! ```toml
//! [[geometry]]
//! link = "panda_link1"
//! role = "visual"             # or "collision"
//! type = "mesh"               # "box" (size), "cylinder" (radius, length), "sphere" (radius)
//! uri = "package://example-robot-data/robots/panda_description/meshes/visual/link1.dae"
//! scale = [1.0, 1.0, 1.0]     # optional
//! xyz = [0.0, 0.0, 0.0]       # optional
//! rpy = [0.0, 0.0, 0.0]       # optional
//! name = "shell"              # optional element name
//! material = "white"          # optional (visuals), with its colour:
//! rgba = [1.0, 1.0, 1.0, 1.0]
//! ```

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Matrix3, Matrix4, Unit, Vector3};
use serde::{Deserialize, Serialize};

use super::{
    geometry, Coupling, DhConvention, DhLink, DhTable, Drive, Frame, Geometry, Joint, JointKind,
    JointLimits, LinkGeometry, Material, Mesh, Model, ModelParts, Shape, DEFAULT_GRAVITY,
};
use crate::error::{Error, Result};
use crate::spatial::{euler::rotation_to_rpy, Inertia, Transform, TransformExt};

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    description: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    convention: Option<DhConvention>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gravity: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    base: Option<[[f64; 4]; 4]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tool: Option<[[f64; 4]; 4]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    root: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    ee: Option<String>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    links: Vec<toml::Spanned<LinkEntry>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    joints: Vec<toml::Spanned<JointEntry>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    frames: Vec<toml::Spanned<FrameEntry>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    geometry: Vec<toml::Spanned<GeometryEntry>>,
}

/// Whether a `[[geometry]]` entry is a visual or a collision element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum Role {
    Visual,
    Collision,
}

/// One `[[geometry]]` table: a visual or collision element of the link `link`.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GeometryEntry {
    link: String,
    role: Role,
    #[serde(rename = "type")]
    kind: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    size: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    length: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    uri: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    scale: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    material: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rgba: Option<[f64; 4]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    texture: Option<String>,
}

impl GeometryEntry {
    /// The element, or why the entry does not describe one.
    fn element(&self) -> std::result::Result<(Role, Geometry), String> {
        let what = format!("geometry of link '{}'", self.link);
        finite(&what, "xyz", &self.xyz)?;
        finite(&what, "rpy", &self.rpy)?;
        let need = |v: Option<f64>, field: &str| {
            v.ok_or_else(|| format!("{what}: a {} needs `{field}`", self.kind))
        };
        let shape = match self.kind.as_str() {
            "box" => Shape::Box {
                size: self
                    .size
                    .ok_or_else(|| format!("{what}: a box needs `size`"))?,
            },
            "cylinder" => Shape::Cylinder {
                radius: need(self.radius, "radius")?,
                length: need(self.length, "length")?,
            },
            "sphere" => Shape::Sphere {
                radius: need(self.radius, "radius")?,
            },
            "mesh" => Shape::Mesh(Mesh::new(
                self.uri
                    .clone()
                    .ok_or_else(|| format!("{what}: a mesh needs `uri`"))?,
                self.scale.unwrap_or([1.0; 3]),
            )),
            other => {
                return Err(format!(
                    "{what}: type '{other}' is not box, cylinder, sphere or mesh"
                ))
            }
        };
        let mut g = Geometry::new(Transform::from_xyz_rpy(self.xyz, self.rpy), shape);
        g.name.clone_from(&self.name);
        if self.material.is_some() || self.rgba.is_some() || self.texture.is_some() {
            let mut m = Material::new(self.material.clone(), self.rgba);
            m.texture.clone_from(&self.texture);
            g.material = Some(m);
        }
        geometry::validate(&g).map_err(|m| format!("{what}: {m}"))?;
        Ok((self.role, g))
    }

    /// The entry of an element of `link`.
    fn from_element(link: &str, role: Role, g: &Geometry) -> Self {
        let (xyz, rpy) = xyz_rpy(&g.origin);
        let mut e = GeometryEntry {
            link: link.to_string(),
            role,
            kind: g.shape.kind().to_string(),
            name: g.name.clone(),
            xyz,
            rpy,
            size: None,
            radius: None,
            length: None,
            uri: None,
            scale: None,
            material: g.material.as_ref().and_then(|m| m.name.clone()),
            rgba: g.material.as_ref().and_then(|m| m.rgba),
            texture: g.material.as_ref().and_then(|m| m.texture.clone()),
        };
        match &g.shape {
            Shape::Box { size } => e.size = Some(*size),
            Shape::Cylinder { radius, length } => {
                e.radius = Some(*radius);
                e.length = Some(*length);
            }
            Shape::Sphere { radius } => e.radius = Some(*radius),
            Shape::Mesh(m) => {
                e.uri = Some(m.uri.clone());
                e.scale = (m.scale != [1.0; 3]).then_some(m.scale);
            }
        }
        e
    }
}

/// The model with the `[[geometry]]` entries of `file` on the frames they name (errors at
/// the entry's line).
fn with_geometry(
    model: Model,
    entries: &[toml::Spanned<GeometryEntry>],
    source: &str,
    text: &str,
) -> Result<Model> {
    if entries.is_empty() {
        return Ok(model);
    }
    let mut by_frame: std::collections::BTreeMap<usize, LinkGeometry> = Default::default();
    for spanned in entries {
        let (e, span) = (spanned.get_ref(), spanned.span());
        let line = text.get(..span.start).map(|t| t.matches('\n').count() + 1);
        let err = |m: String| parse_error(source, line, m);
        let frame = model.frame_index(&e.link).map_err(|_| {
            err(format!(
                "geometry: link '{}' is not a frame of the model",
                e.link
            ))
        })?;
        let (role, g) = e.element().map_err(err)?;
        let entry = by_frame
            .entry(frame)
            .or_insert_with(|| LinkGeometry::new(frame, e.link.clone(), Vec::new(), Vec::new()));
        match role {
            Role::Visual => entry.visuals.push(g),
            Role::Collision => entry.collisions.push(g),
        }
    }
    model
        .with_geometry(by_frame.into_values().collect())
        .map_err(|e| parse_error(source, None, e.to_string()))
}

/// Limit, inertia and drive fields shared by both forms.
#[derive(Debug, Default, Serialize, Deserialize)]
#[allow(non_snake_case)]
struct Common {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    qlim: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    qdlim: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    qddlim: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    qdddlim: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    taulim: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    r: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    I: Option<[[f64; 3]; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    Jm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    G: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    B: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    Tc: Option<[f64; 2]>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkEntry {
    joint: JointKind,
    #[serde(default)]
    a: f64,
    #[serde(default)]
    alpha: f64,
    #[serde(default)]
    d: f64,
    #[serde(default)]
    theta: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    beta: f64,
    #[serde(default)]
    offset: f64,
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    flip: bool,
    #[serde(flatten)]
    common: Common,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MimicEntry {
    joint: String,
    #[serde(default = "one")]
    multiplier: f64,
    #[serde(default)]
    offset: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointEntry {
    name: String,
    #[serde(rename = "type")]
    kind: JointKind,
    parent: String,
    child: String,
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
    axis: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mimic: Option<MimicEntry>,
    #[serde(flatten)]
    common: Common,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FrameEntry {
    name: String,
    parent: String,
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

impl Common {
    fn limits(&self) -> JointLimits {
        let [lower, upper] = self.qlim.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
        JointLimits {
            lower,
            upper,
            velocity: self.qdlim,
            acceleration: self.qddlim,
            jerk: self.qdddlim,
            effort: self.taulim,
        }
    }

    fn inertia(&self) -> Inertia {
        Inertia::new(
            self.m.unwrap_or(0.0),
            Vector3::from(self.r.unwrap_or_default()),
            Matrix3::from_row_slice(&self.I.unwrap_or_default().concat()),
        )
    }

    fn drive(&self) -> Drive {
        let d = Drive::default();
        Drive {
            motor_inertia: self.Jm.unwrap_or(d.motor_inertia),
            gear_ratio: self.G.unwrap_or(d.gear_ratio),
            viscous: self.B.unwrap_or(d.viscous),
            coulomb: self.Tc.unwrap_or(d.coulomb),
        }
    }

    fn from_parts(l: &JointLimits, b: &Inertia, d: &Drive) -> Self {
        let rows = |m: &Matrix3<f64>| [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)]));
        let massless = b.is_zero() && b.com == Vector3::zeros();
        Common {
            qlim: l.is_bounded().then_some([l.lower, l.upper]),
            qdlim: l.velocity,
            qddlim: l.acceleration,
            qdddlim: l.jerk,
            taulim: l.effort,
            m: (!massless).then_some(b.mass),
            r: (!massless).then_some(b.com.into()),
            I: (!massless).then(|| rows(&b.inertia_com)),
            Jm: (d.motor_inertia != 0.0).then_some(d.motor_inertia),
            G: (d.gear_ratio != 1.0).then_some(d.gear_ratio),
            B: (d.viscous != 0.0).then_some(d.viscous),
            Tc: (d.coulomb != [0.0, 0.0]).then_some(d.coulomb),
        }
    }
}

fn matrix4(rows: &[[f64; 4]; 4], what: &str, source: &str) -> Result<Transform> {
    let m = Matrix4::from_row_slice(&rows.concat());
    Transform::try_from_matrix4(&m).map_err(|e| parse_error(source, None, format!("{what}: {e}")))
}

fn parse_error(source: &str, line: Option<usize>, message: String) -> Error {
    Error::Parse {
        source_name: source.to_string(),
        line,
        message,
    }
}

/// Reads a robot description in either TOML form. `source_name` names the input in errors.
pub fn from_toml_str(text: &str, source_name: &str) -> Result<Model> {
    let mut file: RobotFile = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| text[..s.start].matches('\n').count() + 1);
        parse_error(source_name, line, e.message().to_string())
    })?;
    let gravity = file.gravity.map(Vector3::from);
    let tool = file
        .tool
        .as_ref()
        .map(|t| matrix4(t, "tool", source_name))
        .transpose()?;
    match (file.links.is_empty(), file.joints.is_empty()) {
        (false, true) => {
            let convention = file.convention.ok_or_else(|| {
                parse_error(
                    source_name,
                    None,
                    "a [[links]] table needs `convention`".into(),
                )
            })?;
            for (i, spanned) in file.links.iter().enumerate() {
                check_link_numbers(spanned.get_ref(), &format!("link {}", i + 1))
                    .map_err(|m| parse_error(source_name, line_at(text, spanned.span()), m))?;
            }
            let mut table = DhTable::new(
                convention,
                file.links
                    .iter()
                    .map(toml::Spanned::get_ref)
                    .map(|l| DhLink {
                        kind: l.joint,
                        a: l.a,
                        alpha: l.alpha,
                        d: l.d,
                        theta: l.theta,
                        beta: l.beta,
                        offset: l.offset,
                        flip: l.flip,
                        limits: l.common.limits(),
                        inertia: l.common.inertia(),
                        drive: l.common.drive(),
                    })
                    .collect(),
            );
            if let Some(b) = &file.base {
                table.base = matrix4(b, "base", source_name)?;
            }
            table.tool = tool.unwrap_or_else(Transform::identity);
            let model = Model::from_dh(file.name, file.description, table, gravity)
                .map_err(|e| parse_error(source_name, None, e.to_string()))?;
            let model = match &file.ee {
                Some(ee) => model.with_ee_frame(ee)?,
                None => model,
            };
            with_geometry(model, &file.geometry, source_name, text)
        }
        (true, false) => {
            let geometry = std::mem::take(&mut file.geometry);
            let model = tree_model(file, gravity, tool, source_name, text)?;
            with_geometry(model, &geometry, source_name, text)
        }
        _ => Err(parse_error(
            source_name,
            None,
            "give either [[links]] (DH form) or [[joints]] (tree form)".into(),
        )),
    }
}

fn tree_model(
    file: RobotFile,
    gravity: Option<Vector3<f64>>,
    tool: Option<Transform>,
    source: &str,
    text: &str,
) -> Result<Model> {
    let err = |m: String| parse_error(source, None, m);
    let err_at =
        |span: std::ops::Range<usize>, m: String| parse_error(source, line_at(text, span), m);
    let root = file.root.clone().unwrap_or_else(|| "world".into());
    let mut frames = vec![Frame::new(root.clone(), None, Transform::identity())];
    let mut by_name: HashMap<String, usize> = HashMap::from([(root, 0)]);
    let mut joints: Vec<Joint> = Vec::new();
    let mut inertias = Vec::new();
    let mut link_frames = Vec::new();
    // Configuration indices of the joints that are not mimics, in file order, so that a mimic
    // may name a master listed after it (element order carries no meaning).
    let mut masters: HashMap<&str, Option<usize>> = HashMap::with_capacity(file.joints.len());
    let mut dofs = 0;
    for j in file.joints.iter().map(toml::Spanned::get_ref) {
        let index = j.mimic.is_none().then(|| {
            dofs += 1;
            dofs - 1
        });
        masters.entry(j.name.as_str()).or_insert(index);
    }
    let frame_of = |by_name: &HashMap<String, usize>, name: &str, what: &str| {
        by_name.get(name).copied().ok_or_else(|| {
            err(format!(
                "{what}: unknown parent frame '{name}' (frames must be listed after their parents)"
            ))
        })
    };
    for spanned in &file.joints {
        let (j, span) = (spanned.get_ref(), spanned.span());
        let err = |m: String| err_at(span.clone(), m);
        let what = format!("joint '{}'", j.name);
        let pf = frame_of(&by_name, &j.parent, &what).map_err(|e| err(message(e)))?;
        let parent = &frames[pf];
        check_joint_numbers(j, &what).map_err(err)?;
        if let Some(why) = super::negative_moment(&j.common.inertia().inertia_com) {
            return Err(err(format!("{what}: I: {why}")));
        }
        let axis = Unit::try_new(Vector3::from(j.axis), 1e-12)
            .ok_or_else(|| err(format!("{what}: zero axis {:?}", j.axis)))?;
        let placement = parent.joint_from_frame * Transform::from_xyz_rpy(j.xyz, j.rpy);
        let index = match &j.mimic {
            None => masters[j.name.as_str()].unwrap_or(0),
            Some(m) => match masters.get(m.joint.as_str()) {
                Some(Some(k)) => *k,
                Some(None) => {
                    return Err(err(format!(
                        "{what}: mimics joint '{}', which is itself a mimic joint",
                        m.joint
                    )))
                }
                None => {
                    return Err(err(format!(
                        "{what}: mimics joint '{}', which does not exist",
                        m.joint
                    )))
                }
            },
        };
        let mut joint = Joint::new(
            j.name.clone(),
            j.kind,
            parent.parent,
            placement,
            axis,
            index,
        );
        if let Some(m) = &j.mimic {
            joint.coupling = Coupling {
                index,
                multiplier: m.multiplier,
                offset: m.offset,
            };
        }
        joint.limits = j.common.limits();
        joint.drive = j.common.drive();
        let mut child = Frame::new(j.child.clone(), Some(joints.len()), Transform::identity());
        child.parent_frame = Some(pf);
        if by_name.insert(j.child.clone(), frames.len()).is_some() {
            return Err(err(format!("{what}: frame '{}' is defined twice", j.child)));
        }
        link_frames.push(frames.len());
        frames.push(child);
        joints.push(joint);
        inertias.push(j.common.inertia());
    }
    for spanned in &file.frames {
        let (f, span) = (spanned.get_ref(), spanned.span());
        let err = |m: String| err_at(span.clone(), m);
        let what = format!("frame '{}'", f.name);
        finite(&what, "xyz", &f.xyz).map_err(err)?;
        finite(&what, "rpy", &f.rpy).map_err(err)?;
        let pf = frame_of(&by_name, &f.parent, &what).map_err(|e| err(message(e)))?;
        let parent = &frames[pf];
        let mut frame = Frame::new(
            f.name.clone(),
            parent.parent,
            parent.joint_from_frame * Transform::from_xyz_rpy(f.xyz, f.rpy),
        );
        frame.parent_frame = Some(pf);
        if by_name.insert(f.name.clone(), frames.len()).is_some() {
            return Err(err(format!("frame '{}' is defined twice", f.name)));
        }
        frames.push(frame);
    }
    let ee_frame = match &file.ee {
        Some(ee) => frame_of(&by_name, ee, "ee")?,
        None => frames.len() - 1,
    };
    Model::new(ModelParts {
        name: file.name,
        description: file.description,
        joints,
        link_inertias: inertias,
        frames,
        link_frames,
        gravity: gravity.unwrap_or(Vector3::from(DEFAULT_GRAVITY)),
        ee_frame,
        tool: tool.unwrap_or_else(Transform::identity),
        dh: None,
    })
    .map_err(|e| err(e.to_string()))
}

/// The message of a parse error, to be restated at a line.
fn message(e: Error) -> String {
    match e {
        Error::Parse { message, .. } => message,
        other => other.to_string(),
    }
}

/// `Err` naming the element and field unless every value is finite.
fn finite(what: &str, field: &str, values: &[f64]) -> std::result::Result<(), String> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!(
            "{what}: {field}[{i}] = {} is not finite",
            values[i]
        )),
    }
}

/// `Err` naming the element and field unless the single number `v` is finite.
fn finite_scalar(what: &str, field: &str, v: f64) -> std::result::Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(format!("{what}: {field} = {v} is not finite"))
    }
}

/// `e` as a parse error of `source_name` at the line of the key its
/// [`Error::InvalidArgument`] names (`span_of` finds that key's span in `text`): how the
/// parallel-robot files name file:line for a bad number.
pub(crate) fn at_line_of_key(
    e: Error,
    text: &str,
    source_name: &str,
    span_of: impl Fn(&str) -> Option<std::ops::Range<usize>>,
) -> Error {
    let line = match &e {
        Error::InvalidArgument { what, .. } => span_of(what).and_then(|span| line_at(text, span)),
        _ => None,
    };
    Error::Parse {
        source_name: source_name.to_string(),
        line,
        message: e.to_string(),
    }
}

/// The 1-based line where an entry starts (`span` from [`toml::Spanned`]), so that its
/// errors name file:line.
pub(crate) fn line_at(text: &str, span: std::ops::Range<usize>) -> Option<usize> {
    text.get(..span.start).map(|t| t.matches('\n').count() + 1)
}

/// The numbers of a tree-form joint that [`Model::new`] does not see as given: placement,
/// axis and mimic coupling must be finite; and the limit, drive and inertia numbers
/// ([`check_common_numbers`]), which `Model::new` checks again, but without a line.
fn check_joint_numbers(j: &JointEntry, what: &str) -> std::result::Result<(), String> {
    finite(what, "xyz", &j.xyz)?;
    finite(what, "rpy", &j.rpy)?;
    finite(what, "axis", &j.axis)?;
    if let Some(m) = &j.mimic {
        finite_scalar(what, "mimic multiplier", m.multiplier)?;
        finite_scalar(what, "mimic offset", m.offset)?;
    }
    check_common_numbers(&j.common, what)
}

/// The numbers of a DH-form link, checked at its `[[links]]` entry so that the error names
/// file:line and the link: the DH parameters must be finite, and the limit, drive and
/// inertia numbers valid ([`check_common_numbers`]).
fn check_link_numbers(l: &LinkEntry, what: &str) -> std::result::Result<(), String> {
    for (field, v) in [
        ("a", l.a),
        ("alpha", l.alpha),
        ("d", l.d),
        ("theta", l.theta),
        ("beta", l.beta),
        ("offset", l.offset),
    ] {
        finite_scalar(what, field, v)?;
    }
    check_common_numbers(&l.common, what)?;
    match super::negative_moment(&l.common.inertia().inertia_com) {
        Some(why) => Err(format!("{what}: I: {why}")),
        None => Ok(()),
    }
}

/// The limit, drive and inertia numbers both forms share: position limits not NaN (±inf
/// is "none") and in order; the velocity, acceleration, jerk and effort limits magnitudes
/// (not NaN, not negative); mass finite and non-negative; centre of mass, inertia and drive
/// finite.
fn check_common_numbers(c: &Common, what: &str) -> std::result::Result<(), String> {
    if let Some([lower, upper]) = c.qlim {
        if lower.is_nan() || upper.is_nan() || lower > upper {
            return Err(format!(
                "{what}: qlim = [{lower}, {upper}] must be two numbers, lower ≤ upper"
            ));
        }
    }
    for (field, kind, v) in [
        ("qdlim", "velocity", c.qdlim),
        ("qddlim", "acceleration", c.qddlim),
        ("qdddlim", "jerk", c.qdddlim),
        ("taulim", "effort", c.taulim),
    ] {
        match v {
            Some(v) if v.is_nan() => {
                return Err(format!("{what}: {field}: the {kind} limit is NaN"))
            }
            Some(v) if v < 0.0 => {
                return Err(format!(
                    "{what}: {field} = {v}: negative {kind} limit (a limit is a magnitude)"
                ))
            }
            _ => {}
        }
    }
    if let Some(m) = c.m {
        if !(m.is_finite() && m >= 0.0) {
            return Err(format!("{what}: m = {m} must be finite and non-negative"));
        }
    }
    finite(what, "r", &c.r.unwrap_or_default())?;
    finite(what, "I", &c.I.unwrap_or_default().concat())?;
    finite_scalar(what, "Jm", c.Jm.unwrap_or(0.0))?;
    finite_scalar(what, "G", c.G.unwrap_or(1.0))?;
    finite_scalar(what, "B", c.B.unwrap_or(0.0))?;
    finite(what, "Tc", &c.Tc.unwrap_or_default())
}

/// Reads a robot description from a TOML file.
pub fn from_toml_file(path: &Path) -> Result<Model> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    from_toml_str(&text, &path.display().to_string())
}

fn rows4(t: &Transform) -> [[f64; 4]; 4] {
    t.to_rows()
}

fn xyz_rpy(t: &Transform) -> ([f64; 3], [f64; 3]) {
    let rpy = rotation_to_rpy(&t.rotation).primary;
    (t.translation.vector.into(), rpy)
}

/// Writes a model as TOML: the DH form for models built from a DH table, the tree form for
/// any other. Reading the text back gives the same kinematics and dynamics (the payload is not
/// part of the description and is left out).
pub fn to_toml_string(model: &Model) -> String {
    let identity = |t: &Transform| *t == Transform::identity();
    let mut file = RobotFile {
        name: model.name().to_string(),
        description: model.description().to_string(),
        convention: None,
        gravity: Some((*model.gravity()).into()),
        base: None,
        tool: (!identity(model.tool())).then(|| rows4(model.tool())),
        root: None,
        ee: None,
        links: Vec::new(),
        joints: Vec::new(),
        frames: Vec::new(),
        geometry: Vec::new(),
    };
    for g in model.geometry() {
        let link = &model.frames()[g.frame].name;
        for (role, list) in [(Role::Visual, &g.visuals), (Role::Collision, &g.collisions)] {
            for e in list {
                file.geometry.push(toml::Spanned::new(
                    0..0,
                    GeometryEntry::from_element(link, role, e),
                ));
            }
        }
    }
    if let Some(dh) = model.dh() {
        file.convention = Some(dh.convention);
        file.base = (!identity(&dh.base)).then(|| rows4(&dh.base));
        let n = dh.links.len();
        if model.ee_frame() != model.link_frames()[n - 1] {
            file.ee = Some(model.frames()[model.ee_frame()].name.clone());
        }
        file.links = dh
            .links
            .iter()
            .map(|l| LinkEntry {
                joint: l.kind,
                a: l.a,
                alpha: l.alpha,
                d: l.d,
                theta: l.theta,
                beta: l.beta,
                offset: l.offset,
                flip: l.flip,
                common: Common::from_parts(&l.limits, &l.inertia, &l.drive),
            })
            .map(|entry| toml::Spanned::new(0..0, entry))
            .collect();
    } else {
        tree_entries(model, &mut file);
    }
    toml::to_string(&file).expect("the description serialises")
}

fn tree_entries(model: &Model, file: &mut RobotFile) {
    let frames = model.frames();
    file.root = Some(frames[0].name.clone());
    file.ee = Some(frames[model.ee_frame()].name.clone());
    // Each body's frame: its link frame when that sits at the joint frame, else a new name.
    let body_frame: Vec<String> = model
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let f = &frames[model.link_frames()[i]];
            if f.joint_from_frame == Transform::identity() {
                f.name.clone()
            } else {
                format!("{}_body", j.name)
            }
        })
        .collect();
    let root_name = frames[0].name.clone();
    for (i, j) in model.joints().iter().enumerate() {
        let parent = j
            .parent
            .map_or(root_name.clone(), |p| body_frame[p].clone());
        let (xyz, rpy) = xyz_rpy(&j.parent_from_joint);
        let master = model.dof_joint(j.coupling.index);
        let mimic = (master.name != j.name).then(|| MimicEntry {
            joint: master.name.clone(),
            multiplier: j.coupling.multiplier,
            offset: j.coupling.offset,
        });
        file.joints.push(toml::Spanned::new(
            0..0,
            JointEntry {
                name: j.name.clone(),
                kind: j.kind,
                parent,
                child: body_frame[i].clone(),
                xyz,
                rpy,
                axis: (*j.axis().as_ref()).into(),
                mimic,
                common: Common::from_parts(&j.limits, &model.link_inertias()[i], &j.drive),
            },
        ));
    }
    let body_frames: std::collections::HashSet<&String> = body_frame.iter().collect();
    for f in frames.iter().skip(1) {
        if body_frames.contains(&f.name) {
            continue;
        }
        let parent = f
            .parent
            .map_or(root_name.clone(), |p| body_frame[p].clone());
        let (xyz, rpy) = xyz_rpy(&f.joint_from_frame);
        file.frames.push(toml::Spanned::new(
            0..0,
            FrameEntry {
                name: f.name.clone(),
                parent,
                xyz,
                rpy,
            },
        ));
    }
}
