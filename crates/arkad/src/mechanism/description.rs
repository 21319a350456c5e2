//! The TOML description of a general mechanism at one configuration.
//!
//! ```toml
//! kind = "mechanism"
//! name = "four-bar"
//! bodies = ["ground", "crank", "coupler", "rocker"]   # the first one is fixed
//!
//! [[joints]]
//! name = "A"                      # optional
//! type = "revolute"               # revolute, prismatic, cylindrical, universal, spherical, fixed
//! bodies = ["ground", "crank"]    # the motion is that of the second relative to the first
//! point = [0.0, 0.0, 0.0]         # on the axis; the centre of a universal or spherical joint (m)
//! axis = [0.0, 0.0, 1.0]          # revolute, prismatic, cylindrical
//! # axes = [[1, 0, 0], [0, 1, 0]] # universal: the axis fixed in the first body, then the other
//! ```
//!
//! Positions and axes are in world coordinates at the configuration to analyse.

use std::path::Path;

use nalgebra::Vector3;
use serde::Deserialize;

use super::{Mechanism, MechanismJoint, MechanismJointKind};
use crate::error::{Error, Result};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    kind: String,
    name: String,
    bodies: Vec<String>,
    #[serde(default)]
    joints: Vec<toml::Spanned<JointEntry>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointEntry {
    name: Option<String>,
    #[serde(rename = "type")]
    kind: String,
    bodies: [String; 2],
    #[serde(default)]
    point: [f64; 3],
    axis: Option<[f64; 3]>,
    axes: Option<Vec<[f64; 3]>>,
}

/// Reads a mechanism description; `source_name` names it in errors.
///
/// ```
/// let text = r#"
/// kind = "mechanism"
/// name = "slider-crank"
/// bodies = ["ground", "crank", "rod", "slider"]
/// [[joints]]
/// type = "revolute"
/// bodies = ["ground", "crank"]
/// axis = [0, 0, 1]
/// [[joints]]
/// type = "revolute"
/// bodies = ["crank", "rod"]
/// point = [0.1, 0.0, 0.0]
/// axis = [0, 0, 1]
/// [[joints]]
/// type = "revolute"
/// bodies = ["rod", "slider"]
/// point = [0.4, 0.05, 0.0]
/// axis = [0, 0, 1]
/// [[joints]]
/// type = "prismatic"
/// bodies = ["slider", "ground"]
/// point = [0.4, 0.05, 0.0]
/// axis = [1, 0, 0]
/// "#;
/// let m = arkad::mechanism::from_mechanism_toml_str(text, "slider-crank.toml").unwrap();
/// assert_eq!(arkad::mechanism::mobility(&m).unwrap().dof, 1);
/// ```
pub fn from_mechanism_toml_str(text: &str, source_name: &str) -> Result<Mechanism> {
    let parse_error = |line: Option<usize>, message: String| Error::Parse {
        source_name: source_name.to_string(),
        line,
        message,
    };
    let file: File = toml::from_str(text).map_err(|e| {
        parse_error(
            e.span().map(|s| text[..s.start].matches('\n').count() + 1),
            e.message().to_string(),
        )
    })?;
    if file.kind != "mechanism" {
        return Err(parse_error(
            None,
            format!("kind = \"{}\": expected \"mechanism\"", file.kind),
        ));
    }
    let body = |name: &str| {
        file.bodies.iter().position(|b| b == name).ok_or_else(|| {
            parse_error(
                None,
                format!("unknown body '{name}' (bodies: {})", file.bodies.join(", ")),
            )
        })
    };
    let mut joints = Vec::with_capacity(file.joints.len());
    for (k, spanned) in file.joints.iter().enumerate() {
        let j = spanned.get_ref();
        // Every error about this entry names its line.
        let line = text
            .get(..spanned.span().start)
            .map(|t| t.matches('\n').count() + 1);
        let parse_error = |_: Option<usize>, message: String| parse_error(line, message);
        let body = |name: &str| body(name).map_err(|e| parse_error(None, message(e)));
        let name = j.name.clone().unwrap_or_else(|| format!("joint {}", k + 1));
        let kind = match j.kind.as_str() {
            "revolute" => MechanismJointKind::Revolute,
            "prismatic" => MechanismJointKind::Prismatic,
            "cylindrical" => MechanismJointKind::Cylindrical,
            "universal" => MechanismJointKind::Universal,
            "spherical" => MechanismJointKind::Spherical,
            "fixed" => MechanismJointKind::Fixed,
            other => {
                return Err(parse_error(
                    None,
                    format!(
                        "joint '{name}': type = \"{other}\" (expected revolute, prismatic, \
                         cylindrical, universal, spherical or fixed)"
                    ),
                ))
            }
        };
        let axes: Vec<Vector3<f64>> = match (&j.axis, &j.axes) {
            (Some(a), None) => vec![Vector3::from(*a)],
            (None, Some(list)) => list.iter().map(|a| Vector3::from(*a)).collect(),
            (None, None) => Vec::new(),
            (Some(_), Some(_)) => {
                return Err(parse_error(
                    None,
                    format!("joint '{name}': give either axis or axes, not both"),
                ))
            }
        };
        let bodies = [body(&j.bodies[0])?, body(&j.bodies[1])?];
        let joint = MechanismJoint::new(name, kind, bodies, Vector3::from(j.point), &axes)
            .map_err(|e| parse_error(None, e.to_string()))?;
        joints.push(joint);
    }
    Mechanism::new(file.name, file.bodies, joints).map_err(|e| parse_error(None, e.to_string()))
}

/// The message of a parse error, to be restated at another line.
fn message(e: Error) -> String {
    match e {
        Error::Parse { message, .. } => message,
        other => other.to_string(),
    }
}

/// Reads a mechanism description file.
pub fn from_mechanism_toml_file(path: &Path) -> Result<Mechanism> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    from_mechanism_toml_str(&text, &path.display().to_string())
}
