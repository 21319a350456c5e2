//! SRDF, the semantic robot description of MoveIt (`srdfdom`): planning groups, their named
//! states, end effectors and the link pairs collision checking may skip, kept on the
//! [`Model`] ([`Model::semantics`]).
//!
//! Read: `<group name>` with `<chain base_link tip_link>`, `<joint name>`, `<link name>` and
//! `<group name>` (a subgroup) children; `<group_state name group>` with `<joint name value>`
//! (one value per joint; multi-DOF joints are not part of arkad's models);
//! `<end_effector name parent_link group parent_group>`; `<disable_collisions link1 link2
//! reason>`. Other elements (`virtual_joint`, `passive_joint`, sphere approximations) are
//! ignored, as arkad has no use for them. Names must refer to the model: an unknown link or
//! joint is an error at the SRDF's file:line.
//!
//! [`Model::group_tip`] gives the link a group ends at, for `--group` in place of `--ee`.

use std::path::{Path, PathBuf};

use roxmltree::{Document, Node};

use super::Model;
use crate::error::{Error, Result};

/// A planning group.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct Group {
    /// Its name.
    pub name: String,
    /// The `(base_link, tip_link)` of each `<chain>`.
    pub chains: Vec<(String, String)>,
    /// The joints listed by `<joint>`.
    pub joints: Vec<String>,
    /// The links listed by `<link>`.
    pub links: Vec<String>,
    /// The subgroups listed by `<group>`.
    pub subgroups: Vec<String>,
}

/// A named configuration of a group.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct GroupState {
    /// Its name.
    pub name: String,
    /// The group it is a state of.
    pub group: String,
    /// `(joint, value)` pairs (rad or m), in file order.
    pub values: Vec<(String, f64)>,
}

/// An end effector: a group attached to a link of another.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct EndEffector {
    /// Its name.
    pub name: String,
    /// The link it is attached to.
    pub parent_link: String,
    /// The group that forms it.
    pub group: String,
    /// The group it is attached to, if given.
    pub parent_group: Option<String>,
}

/// A pair of links collision checking may skip, with the reason given.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DisabledPair {
    /// The first link.
    pub link1: String,
    /// The second link.
    pub link2: String,
    /// The `reason` attribute (`Adjacent`, `Never`, …), empty when absent.
    pub reason: String,
}

/// What an SRDF says about a robot.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct Semantics {
    /// The file it was read from (or a name such as `<string>`).
    pub source: String,
    /// Planning groups, in file order.
    pub groups: Vec<Group>,
    /// Named group states, in file order.
    pub group_states: Vec<GroupState>,
    /// End effectors, in file order.
    pub end_effectors: Vec<EndEffector>,
    /// Link pairs collision checking may skip, in file order.
    pub disabled_collisions: Vec<DisabledPair>,
}

impl Semantics {
    /// The group called `name`.
    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// The group state called `name`.
    pub fn group_state(&self, name: &str) -> Option<&GroupState> {
        self.group_states.iter().find(|s| s.name == name)
    }

    /// Whether collision checking may skip the pair `(a, b)` (in either order).
    pub fn collision_disabled(&self, a: &str, b: &str) -> bool {
        self.disabled_collisions
            .iter()
            .any(|p| (p.link1 == a && p.link2 == b) || (p.link1 == b && p.link2 == a))
    }
}

/// Reads SRDF text for `model` (names are checked against it); `source_name` names it in
/// errors.
pub fn from_srdf_str(text: &str, source_name: &str, model: &Model) -> Result<Semantics> {
    let doc = Document::parse(text).map_err(|e| Error::Parse {
        source_name: source_name.to_string(),
        line: Some(e.pos().row as usize),
        message: format!("malformed XML: {e}"),
    })?;
    let reader = Reader {
        doc: &doc,
        source: source_name,
        model,
    };
    reader.semantics(doc.root_element())
}

/// Reads an SRDF file for `model`.
pub fn from_srdf_file(path: &Path, model: &Model) -> Result<Semantics> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    from_srdf_str(&text, &path.display().to_string(), model)
}

/// The SRDF found beside a description package: `srdf/NAME.srdf` next to the `urdf/` folder
/// holding `description_file`, NAME being the file's stem (up to its first dot, so
/// `panda.urdf.xacro` gives `panda`), then `robot_name`.
pub fn find_srdf(description_file: &Path, robot_name: &str) -> Option<PathBuf> {
    let dir = description_file.parent()?;
    if dir.file_name()? != "urdf" {
        return None;
    }
    let srdf = dir.parent()?.join("srdf");
    let file_name = description_file.file_name()?.to_str()?;
    let stem = file_name.split('.').next().unwrap_or(file_name);
    [stem, robot_name]
        .into_iter()
        .map(|n| srdf.join(format!("{n}.srdf")))
        .find(|p| p.is_file())
}

struct Reader<'a, 'input> {
    doc: &'a Document<'input>,
    source: &'a str,
    model: &'a Model,
}

impl<'a, 'input> Reader<'a, 'input> {
    fn err(&self, node: Node, message: String) -> Error {
        Error::Parse {
            source_name: self.source.to_string(),
            line: Some(self.doc.text_pos_at(node.range().start).row as usize),
            message,
        }
    }

    fn attr(&self, node: Node<'a, 'input>, name: &str) -> Result<&'a str> {
        node.attribute(name).ok_or_else(|| {
            self.err(
                node,
                format!("<{}> has no '{name}' attribute", node.tag_name().name()),
            )
        })
    }

    /// A link name that must be a frame of the model.
    fn link(&self, node: Node<'a, 'input>, attr: &str) -> Result<String> {
        let name = self.attr(node, attr)?;
        self.model.frame_index(name).map_err(|_| {
            self.err(
                node,
                format!(
                    "<{} {attr}=\"{name}\">: the model has no link '{name}'",
                    node.tag_name().name()
                ),
            )
        })?;
        Ok(name.to_string())
    }

    /// A joint name that must be a joint of the model (fixed joints, merged away, are
    /// accepted as the SRDF may list them: `fixed` tells the caller).
    fn joint(&self, node: Node<'a, 'input>) -> Result<(String, bool)> {
        let name = self.attr(node, "name")?;
        Ok((name.to_string(), self.model.joint_index(name).is_ok()))
    }

    fn semantics(&self, robot: Node<'a, 'input>) -> Result<Semantics> {
        if robot.tag_name().name() != "robot" {
            return Err(self.err(
                robot,
                format!(
                    "the root element is <{}>, not <robot>",
                    robot.tag_name().name()
                ),
            ));
        }
        let mut s = Semantics {
            source: self.source.to_string(),
            ..Semantics::default()
        };
        for node in robot.children().filter(Node::is_element) {
            match node.tag_name().name() {
                "group" => s.groups.push(self.group(node)?),
                "group_state" => s.group_states.push(self.group_state(node)?),
                "end_effector" => s.end_effectors.push(EndEffector {
                    name: self.attr(node, "name")?.to_string(),
                    parent_link: self.link(node, "parent_link")?,
                    group: self.attr(node, "group")?.to_string(),
                    parent_group: node.attribute("parent_group").map(str::to_string),
                }),
                "disable_collisions" => s.disabled_collisions.push(DisabledPair {
                    link1: self.link(node, "link1")?,
                    link2: self.link(node, "link2")?,
                    reason: node.attribute("reason").unwrap_or("").to_string(),
                }),
                _ => {}
            }
        }
        self.check_group_references(robot, &s)?;
        Ok(s)
    }

    fn group(&self, node: Node<'a, 'input>) -> Result<Group> {
        let mut g = Group {
            name: self.attr(node, "name")?.to_string(),
            ..Group::default()
        };
        for c in node.children().filter(Node::is_element) {
            match c.tag_name().name() {
                "chain" => g
                    .chains
                    .push((self.link(c, "base_link")?, self.link(c, "tip_link")?)),
                "joint" => g.joints.push(self.joint(c)?.0),
                "link" => g.links.push(self.link(c, "name")?),
                "group" => g.subgroups.push(self.attr(c, "name")?.to_string()),
                _ => {}
            }
        }
        Ok(g)
    }

    fn group_state(&self, node: Node<'a, 'input>) -> Result<GroupState> {
        let mut st = GroupState {
            name: self.attr(node, "name")?.to_string(),
            group: self.attr(node, "group")?.to_string(),
            values: Vec::new(),
        };
        for c in node.children().filter(|c| c.has_tag_name("joint")) {
            let (name, movable) = self.joint(c)?;
            if !movable {
                return Err(self.err(
                    c,
                    format!(
                        "group state '{}': the model has no movable joint '{name}'",
                        st.name
                    ),
                ));
            }
            let text = self.attr(c, "value")?;
            let v: f64 = text
                .split_whitespace()
                .next()
                .and_then(|t| t.parse().ok())
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| self.err(c, format!("group state '{}': joint '{name}': value '{text}' is not a finite number", st.name)))?;
            st.values.push((name, v));
        }
        Ok(st)
    }

    /// Group states, end effectors and subgroups name groups that exist.
    fn check_group_references(&self, robot: Node<'a, 'input>, s: &Semantics) -> Result<()> {
        let known = |n: &str| s.group(n).is_some();
        for node in robot.children().filter(Node::is_element) {
            let refs: Vec<&str> = match node.tag_name().name() {
                "group_state" => node.attribute("group").into_iter().collect(),
                "end_effector" => ["group", "parent_group"]
                    .iter()
                    .filter_map(|a| node.attribute(*a))
                    .collect(),
                "group" => node
                    .children()
                    .filter(|c| c.has_tag_name("group"))
                    .filter_map(|c| c.attribute("name"))
                    .collect(),
                _ => Vec::new(),
            };
            if let Some(bad) = refs.into_iter().find(|r| !known(r)) {
                return Err(self.err(
                    node,
                    format!(
                        "<{}> names group '{bad}', which the SRDF does not define",
                        node.tag_name().name()
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl Model {
    /// The SRDF read for this model, if one was ([`Model::with_semantics`]).
    pub fn semantics(&self) -> Option<&Semantics> {
        self.semantics.as_deref()
    }

    /// The same model with these semantics (replacing any it had).
    pub fn with_semantics(mut self, semantics: Semantics) -> Self {
        self.semantics = Some(std::sync::Arc::new(semantics));
        self
    }

    /// The link a planning group ends at, for use as the end effector: the `tip_link` of its
    /// (last) chain; else the `parent_link` of an end effector whose `parent_group` is this
    /// group; else, of the joints and links the group lists (subgroups included), the link
    /// farthest from the root (a joint counts by its child link). An error names the group
    /// and the groups there are when it does not exist or holds nothing.
    pub fn group_tip(&self, group: &str) -> Result<String> {
        let s = self.semantics().ok_or_else(|| {
            Error::invalid(
                "--group",
                format!("'{}' has no SRDF (give one with --srdf)", self.name),
            )
        })?;
        let g = s.group(group).ok_or_else(|| Error::UnknownName {
            kind: "group",
            name: group.to_string(),
            candidates: s.groups.iter().map(|g| g.name.clone()).collect(),
        })?;
        if let Some((_, tip)) = g.chains.last() {
            return Ok(tip.clone());
        }
        if let Some(ee) = s
            .end_effectors
            .iter()
            .find(|e| e.parent_group.as_deref() == Some(group))
        {
            return Ok(ee.parent_link.clone());
        }
        let mut frames = Vec::new();
        self.group_frames(s, g, &mut frames, 0);
        let depth = |mut k: usize| {
            let mut d = 0;
            while let Some(p) = self.frames()[k].parent_frame {
                k = p;
                d += 1;
            }
            d
        };
        frames
            .into_iter()
            .max_by_key(|&k| depth(k))
            .map(|k| self.frames()[k].name.clone())
            .ok_or_else(|| {
                Error::invalid(
                    "--group",
                    format!("group '{group}' lists no chain, joint or link of the model"),
                )
            })
    }

    /// The frames of a group's joints (their reported links) and links, subgroups included
    /// (to a depth that stops cycles).
    fn group_frames(&self, s: &Semantics, g: &Group, out: &mut Vec<usize>, depth: usize) {
        for j in &g.joints {
            if let Ok(i) = self.joint_index(j) {
                out.push(self.link_frames()[i]);
            }
        }
        out.extend(g.links.iter().filter_map(|l| self.frame_index(l).ok()));
        if depth < 16 {
            for sub in g.subgroups.iter().filter_map(|n| s.group(n)) {
                self.group_frames(s, sub, out, depth + 1);
            }
        }
    }

    /// The configuration of group state `name`: the model's neutral configuration with the
    /// state's values for the joints it names that drive a configuration variable here
    /// (joints of a reduced model's locked part are skipped). An error lists the states.
    pub fn group_state_q(&self, name: &str) -> Result<Vec<f64>> {
        let s = self.semantics().ok_or_else(|| {
            Error::invalid(
                "--state",
                format!("'{}' has no SRDF (give one with --srdf)", self.name),
            )
        })?;
        let st = s.group_state(name).ok_or_else(|| Error::UnknownName {
            kind: "group state",
            name: name.to_string(),
            candidates: s.group_states.iter().map(|g| g.name.clone()).collect(),
        })?;
        let mut q: Vec<f64> = self.neutral().iter().copied().collect();
        let mut set = vec![false; self.nq()];
        for (joint, v) in &st.values {
            if let Some(k) = (0..self.nq()).find(|&k| self.dof_joint(k).name == *joint) {
                q[k] = *v;
                set[k] = true;
            }
        }
        if let Some(k) = set.iter().position(|s| !s) {
            return Err(Error::invalid(
                "--state",
                format!(
                    "group state '{name}' gives no value for joint '{}' of {}",
                    self.dof_joint(k).name,
                    self.name
                ),
            ));
        }
        Ok(q)
    }
}
