//! Built-in parallel robots, embedded in the library, and loading of parallel-robot TOML files.
//!
//! They are kept apart from the serial built-ins of [`crate::model::robots`] because they are
//! not [`crate::Model`]s (trees of 1-DOF joints) but models of their own:
//! [`StewartPlatform`] and [`DeltaRobot`]. `arkad robots` lists both tables, with their kind.

use std::path::Path;

use super::delta::DeltaRobot;
use super::stewart::StewartPlatform;
use crate::error::{Error, Result};

/// The kind of a parallel robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParallelKind {
    /// A Stewart-Gough platform (6 legs).
    Stewart,
    /// A delta robot (3 rotary actuators).
    Delta,
}

impl ParallelKind {
    /// `"stewart"` or `"delta"` (the `kind` key of the TOML descriptions).
    pub fn name(self) -> &'static str {
        match self {
            ParallelKind::Stewart => "stewart",
            ParallelKind::Delta => "delta",
        }
    }

    /// Number of actuators.
    pub fn actuators(self) -> usize {
        match self {
            ParallelKind::Stewart => 6,
            ParallelKind::Delta => 3,
        }
    }
}

/// A built-in parallel robot.
#[derive(Debug, Clone, Copy)]
pub struct ParallelBuiltin {
    /// The name the loaders take.
    pub name: &'static str,
    /// Its kind.
    pub kind: ParallelKind,
    /// One-line description.
    pub description: &'static str,
    /// The embedded TOML description.
    pub text: &'static str,
}

/// Every built-in parallel robot (descriptions in `crates/arkad/src/parallel/robots/`).
pub const PARALLEL_BUILTINS: &[ParallelBuiltin] = &[
    ParallelBuiltin {
        name: "stewart-6-6",
        kind: ParallelKind::Stewart,
        description: "6-6 semi-regular hexapod, 0.5 m base, 0.3 m platform, legs 0.30–0.45 m",
        text: include_str!("stewart-6-6.toml"),
    },
    ParallelBuiltin {
        name: "stewart-6-3",
        kind: ParallelKind::Stewart,
        description: "6-3 hexapod (legs meet in pairs), 0.5 m base, legs 0.30–0.45 m",
        text: include_str!("stewart-6-3.toml"),
    },
    ParallelBuiltin {
        name: "delta",
        kind: ParallelKind::Delta,
        description: "Clavel delta, arms 0.35/0.80 m, IRB 360 class",
        text: include_str!("delta.toml"),
    },
];

/// A parallel robot of either kind. Built once per command, so the size difference between the
/// variants does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum ParallelRobot {
    /// A Stewart-Gough platform.
    Stewart(StewartPlatform),
    /// A delta robot.
    Delta(DeltaRobot),
}

impl ParallelRobot {
    /// Its kind.
    pub fn kind(&self) -> ParallelKind {
        match self {
            ParallelRobot::Stewart(_) => ParallelKind::Stewart,
            ParallelRobot::Delta(_) => ParallelKind::Delta,
        }
    }

    /// Its name.
    pub fn name(&self) -> &str {
        match self {
            ParallelRobot::Stewart(s) => s.name(),
            ParallelRobot::Delta(d) => d.name(),
        }
    }
}

/// Looks up a built-in by name (`_` and `-` are interchangeable).
pub fn find(name: &str) -> Option<&'static ParallelBuiltin> {
    let key = name.replace('_', "-");
    PARALLEL_BUILTINS.iter().find(|b| b.name == key)
}

fn parse(text: &str, source_name: &str) -> Result<ParallelRobot> {
    let table: toml::Table = toml::from_str(text).map_err(|e| Error::Parse {
        source_name: source_name.to_string(),
        line: e.span().map(|s| text[..s.start].matches('\n').count() + 1),
        message: e.message().to_string(),
    })?;
    let kind = match table.get("kind").and_then(|v| v.as_str()) {
        Some("stewart") => ParallelKind::Stewart,
        Some("delta") => ParallelKind::Delta,
        Some(other) => {
            return Err(Error::Parse {
                source_name: source_name.to_string(),
                line: None,
                message: format!("kind = \"{other}\": expected \"stewart\" or \"delta\""),
            })
        }
        None if table.contains_key("base_points") => ParallelKind::Stewart,
        None if table.contains_key("base_radius") => ParallelKind::Delta,
        None => {
            return Err(Error::Parse {
                source_name: source_name.to_string(),
                line: None,
                message: "not a parallel robot: expected kind = \"stewart\" (base_points, \
                          platform_points, leg_limits) or kind = \"delta\" (base_radius, \
                          platform_radius, upper_arm, lower_arm)"
                    .into(),
            })
        }
    };
    Ok(match kind {
        ParallelKind::Stewart => {
            ParallelRobot::Stewart(StewartPlatform::from_toml_str(text, source_name)?)
        }
        ParallelKind::Delta => ParallelRobot::Delta(DeltaRobot::from_toml_str(text, source_name)?),
    })
}

/// A built-in parallel robot by name.
///
/// ```
/// use arkad::parallel::robots::{builtin, ParallelKind};
///
/// assert_eq!(builtin("delta").unwrap().kind(), ParallelKind::Delta);
/// assert!(builtin("puma560").is_err());
/// ```
pub fn builtin(name: &str) -> Result<ParallelRobot> {
    let b = find(name).ok_or_else(|| Error::UnknownName {
        kind: "parallel robot",
        name: name.to_string(),
        candidates: PARALLEL_BUILTINS
            .iter()
            .map(|b| b.name.to_string())
            .collect(),
    })?;
    parse(b.text, &format!("<built-in {}>", b.name))
}

/// Resolves what a user typed: a built-in name, or a path to a `.toml` description (its kind
/// from the `kind` key, or from its fields).
pub fn load(robot: &str) -> Result<ParallelRobot> {
    let path = Path::new(robot);
    let is_toml = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if is_toml {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        parse(&text, &path.display().to_string())
    } else {
        builtin(robot)
    }
}

/// A Stewart platform: a built-in name or a `.toml` path ([`load`]); an error for a delta.
///
/// ```
/// let hexapod = arkad::parallel::robots::stewart("stewart-6-6").unwrap();
/// assert_eq!(hexapod.leg_limits(), [0.30, 0.45]);
/// ```
pub fn stewart(robot: &str) -> Result<StewartPlatform> {
    match load(robot)? {
        ParallelRobot::Stewart(s) => Ok(s),
        ParallelRobot::Delta(d) => Err(Error::invalid(
            "robot",
            format!("'{}' is a delta robot, not a Stewart platform", d.name()),
        )),
    }
}

/// A delta robot: a built-in name or a `.toml` path ([`load`]); an error for a Stewart
/// platform.
pub fn delta(robot: &str) -> Result<DeltaRobot> {
    match load(robot)? {
        ParallelRobot::Delta(d) => Ok(d),
        ParallelRobot::Stewart(s) => Err(Error::invalid(
            "robot",
            format!("'{}' is a Stewart platform, not a delta robot", s.name()),
        )),
    }
}
