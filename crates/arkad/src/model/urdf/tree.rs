//! From the elements of a `<robot>` to a [`Model`]: reading and indexing the links and
//! joints, finding the root, ordering the joints parents first, merging fixed joints into
//! bodies, resolving couplings, frames and the end effector, and building the model.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use super::joints::JointDesc;
use super::links::LinkDesc;
use super::read::{Parser, XmlNode};
use super::transmissions::urdf_drive;
use crate::error::{Error, Result};
use crate::model::{Coupling, Frame, Joint, LinkGeometry, Model, ModelParts};
use crate::spatial::{Inertia, Transform};

/// The links and joints of a `<robot>` in document order, with their indices by name.
pub(super) struct Elements<'a, 'input> {
    pub(super) links: Vec<LinkDesc<'a, 'input>>,
    pub(super) link_index: HashMap<&'a str, usize>,
    pub(super) joints: Vec<JointDesc<'a, 'input>>,
    pub(super) joint_index: HashMap<&'a str, usize>,
}

/// The model being assembled, indexed by URDF link (`*_of_link`), by URDF joint
/// (`model_index`) or by model joint (the rest).
pub(super) struct Tree {
    /// The body (model joint) carrying each link; `None` for the world.
    body_of_link: Vec<Option<usize>>,
    /// Each link's pose in its body's frame.
    body_from_link: Vec<Transform>,
    /// Each link's frame.
    frame_of_link: Vec<usize>,
    frames: Vec<Frame>,
    /// The movable joints, parents first.
    pub(super) joints: Vec<Joint>,
    /// Each body's lumped inertia, `None` while no link on it has one.
    inertias: Vec<Option<Inertia>>,
    /// Each model joint's reported frame.
    link_frames: Vec<usize>,
    /// Each URDF joint's model joint, `None` for a fixed joint.
    pub(super) model_index: Vec<Option<usize>>,
}

impl<'a, 'input> Parser<'a, 'input> {
    /// The model of the `<robot>` element, in the steps listed in the module documentation.
    pub(super) fn model(&self, robot: XmlNode<'a, 'input>) -> Result<Model> {
        let robot_name = self.robot_name(robot)?;
        let mut elements = self.links(robot, robot_name)?;
        self.joints(robot, &mut elements)?;
        let root = self.root_link(&elements)?;
        let order = self.joint_order(&elements, root)?;
        let ratios = self.gear_ratios(robot)?;
        let mut tree = Tree::assemble(&elements, root, &order, &ratios);
        self.couplings(&elements, &order, &mut tree)?;
        self.joint_frames(&elements, &order, &mut tree)?;
        let ee_frame = self.end_effector(robot, &elements, &tree)?;
        let tool = self.tool(robot)?;
        let gravity = self.gravity(robot)?;
        let payload = self.payload(robot)?;
        let geometry: Vec<LinkGeometry> = elements
            .links
            .iter()
            .enumerate()
            .filter(|(_, l)| !l.visuals.is_empty() || !l.collisions.is_empty())
            .map(|(k, l)| {
                LinkGeometry::new(
                    tree.frame_of_link[k],
                    l.name,
                    l.visuals.clone(),
                    l.collisions.clone(),
                )
            })
            .collect();
        let model = Model::new(ModelParts {
            name: robot_name.to_string(),
            description: format!("{robot_name} (URDF {})", self.source),
            joints: tree.joints,
            link_inertias: tree
                .inertias
                .into_iter()
                .map(Option::unwrap_or_default)
                .collect(),
            frames: tree.frames,
            link_frames: tree.link_frames,
            gravity,
            ee_frame,
            tool: Transform::identity(),
            dh: None,
        })
        .map_err(|e| self.without_line(e))?
        .with_tool(tool)
        .with_geometry(geometry)
        .map_err(|e| self.without_line(e))?;
        match payload {
            Some(p) => model.with_payload(p),
            None => Ok(model),
        }
    }

    /// The `name` of the root element, which must be `<robot>`.
    fn robot_name(&self, robot: XmlNode<'a, 'input>) -> Result<&'a str> {
        if robot.tag_name().name() != "robot" {
            return Err(self.err(
                robot,
                format!(
                    "the root element is <{}>, not <robot>",
                    robot.tag_name().name()
                ),
            ));
        }
        self.required("", robot, "name")
    }

    /// A model error found by [`Model::new`] as a parse error of this source, with no line
    /// (it concerns the whole model).
    fn without_line(&self, e: Error) -> Error {
        match e {
            Error::Model(message) => Error::Parse {
                source_name: self.source.to_string(),
                line: None,
                message,
            },
            other => other,
        }
    }

    /// The `<link>`s with their indices by name, and no joints yet; names are unique and
    /// there is at least one.
    fn links(&self, robot: XmlNode<'a, 'input>, robot_name: &str) -> Result<Elements<'a, 'input>> {
        let mut links: Vec<LinkDesc> = Vec::new();
        let mut link_index: HashMap<&str, usize> = HashMap::new();
        let materials = self.robot_materials(robot)?;
        for node in self.children(robot, "link") {
            let link = self.link(node, &materials)?;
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
        Ok(Elements {
            links,
            link_index,
            joints: Vec::new(),
            joint_index: HashMap::new(),
        })
    }

    /// The `<joint>`s into `elements`, with their indices by name; names are unique, and
    /// each link is the child of at most one joint, which is not also its parent.
    fn joints(
        &self,
        robot: XmlNode<'a, 'input>,
        elements: &mut Elements<'a, 'input>,
    ) -> Result<()> {
        let Elements {
            links,
            link_index,
            joints,
            joint_index,
        } = elements;
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        for node in self.children(robot, "joint") {
            let joint = self.joint(node, link_index)?;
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
        Ok(())
    }

    /// The one link that is no joint's child.
    fn root_link(&self, elements: &Elements<'a, 'input>) -> Result<usize> {
        let (links, joints) = (&elements.links, &elements.joints);
        let mut is_child = vec![false; links.len()];
        for joint in joints {
            is_child[joint.child] = true;
        }
        let roots: Vec<usize> = (0..links.len()).filter(|&l| !is_child[l]).collect();
        match roots.as_slice() {
            [r] => Ok(*r),
            // Every link is a child, so there is at least one joint.
            [] => Err(self.err(
                joints[0].node,
                "no root link: every link is the child of a joint, so the joints form a cycle",
            )),
            [_, second, ..] => {
                let names: Vec<&str> = roots.iter().map(|&r| links[r].name).collect();
                Err(self.err(
                    links[*second].node,
                    format!(
                        "several root links ({}): every link but the root must be the child of a joint",
                        names.join(", ")
                    ),
                ))
            }
        }
    }

    /// The joints parents first and otherwise in document order (the smallest topological
    /// order by position in the file); a joint not reached from `root` is on a cycle.
    fn joint_order(&self, elements: &Elements<'a, 'input>, root: usize) -> Result<Vec<usize>> {
        let (links, joints) = (&elements.links, &elements.joints);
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
        let mut ordered = vec![false; joints.len()];
        for &j in &order {
            ordered[j] = true;
        }
        match (0..joints.len()).find(|&j| !ordered[j]) {
            None => Ok(order),
            Some(j) => Err(self.err(
                joints[j].node,
                format!(
                    "joint '{}' is not connected to the root link '{}': the joints form a cycle",
                    joints[j].name, links[root].name
                ),
            )),
        }
    }

    /// Configuration indices, in joint order, for the non-mimic joints (with their own
    /// `<arkad:coupling>`), and the mimic joints' couplings on their masters.
    fn couplings(
        &self,
        elements: &Elements<'a, 'input>,
        order: &[usize],
        tree: &mut Tree,
    ) -> Result<()> {
        // The masters first, in joint order, so that a mimic may come before its master
        // (element order carries no meaning).
        let mut next = 0;
        for &j in order {
            let (Some(i), desc) = (tree.model_index[j], &elements.joints[j]) else {
                continue;
            };
            if desc.mimic.is_none() {
                let (multiplier, offset) = desc.coupling.unwrap_or((1.0, 0.0));
                next += 1;
                tree.joints[i].coupling = Coupling {
                    index: next - 1,
                    multiplier,
                    offset,
                };
            }
        }
        for &j in order {
            let (Some(i), desc) = (tree.model_index[j], &elements.joints[j]) else {
                continue;
            };
            if let Some(m) = &desc.mimic {
                let what = format!("joint '{}': ", desc.name);
                tree.joints[i].coupling = self.mimic_coupling(&what, m, elements, tree)?;
            }
        }
        Ok(())
    }

    /// The reported frames named by `<arkad:joint_frame>`.
    fn joint_frames(
        &self,
        elements: &Elements<'a, 'input>,
        order: &[usize],
        tree: &mut Tree,
    ) -> Result<()> {
        for &j in order {
            let desc = &elements.joints[j];
            if let (Some(i), Some((name, node))) = (tree.model_index[j], desc.joint_frame) {
                let what = format!("joint '{}': <arkad:joint_frame>: ", desc.name);
                tree.link_frames[i] = self.frame_named(name, node, &what, elements, tree)?;
            }
        }
        Ok(())
    }

    /// The end-effector frame: the link `<arkad:end_effector>` names, else the leaf ending
    /// the longest chain of links (ties to the first).
    fn end_effector(
        &self,
        robot: XmlNode<'a, 'input>,
        elements: &Elements<'a, 'input>,
        tree: &Tree,
    ) -> Result<usize> {
        if let Some(node) = self.ext(robot, "end_effector") {
            let name = self.required("", node, "link")?;
            return self.frame_named(name, node, "<arkad:end_effector>: ", elements, tree);
        }
        let frames = &tree.frames;
        let mut depth = vec![0usize; frames.len()];
        for k in 1..frames.len() {
            depth[k] = frames[k].parent_frame.map_or(0, |p| depth[p] + 1);
        }
        let leaves = super::leaf_indices(frames);
        let best = leaves.iter().map(|&k| depth[k]).max();
        Ok(leaves
            .into_iter()
            .find(|&k| Some(depth[k]) == best)
            .unwrap_or(frames.len() - 1))
    }

    /// The frame of the link called `name`, named in the element `node`.
    fn frame_named(
        &self,
        name: &str,
        node: XmlNode<'a, 'input>,
        what: &str,
        elements: &Elements<'a, 'input>,
        tree: &Tree,
    ) -> Result<usize> {
        elements
            .link_index
            .get(name)
            .map(|&l| tree.frame_of_link[l])
            .ok_or_else(|| self.err(node, format!("{what}link '{name}' does not exist")))
    }
}

impl Tree {
    /// Bodies, frames and inertias from the joints in `order`: a movable joint starts a body;
    /// a link on a fixed joint rides on its parent's body (or the world); every link becomes a
    /// frame; the inertias of a body's links are lumped in the body frame. Couplings are left
    /// for [`Parser::couplings`].
    fn assemble(
        elements: &Elements,
        root: usize,
        order: &[usize],
        ratios: &HashMap<&str, f64>,
    ) -> Self {
        let nl = elements.links.len();
        let mut tree = Tree {
            body_of_link: vec![None; nl],
            body_from_link: vec![Transform::identity(); nl],
            frame_of_link: vec![0; nl],
            frames: vec![Frame::new(
                elements.links[root].name,
                None,
                Transform::identity(),
            )],
            joints: Vec::new(),
            inertias: Vec::new(),
            link_frames: Vec::new(),
            model_index: vec![None; elements.joints.len()],
        };
        for &j in order {
            let desc = &elements.joints[j];
            tree.add_joint(j, desc, ratios);
            tree.add_link_frame(desc, &elements.links[desc.child]);
        }
        tree
    }

    /// Places URDF joint `j`'s child link: on a new body for a movable joint, on its parent's
    /// body for a fixed one.
    fn add_joint(&mut self, j: usize, desc: &JointDesc, ratios: &HashMap<&str, f64>) {
        let (p, c) = (desc.parent, desc.child);
        let body_from_joint = self.body_from_link[p] * desc.origin;
        let Some(kind) = desc.kind else {
            self.body_of_link[c] = self.body_of_link[p];
            self.body_from_link[c] = body_from_joint;
            return;
        };
        let i = self.joints.len();
        let mut joint = Joint::new(
            desc.name,
            kind,
            self.body_of_link[p],
            body_from_joint,
            desc.axis,
            0,
        );
        joint.limits = desc.limits;
        joint.drive = desc.drive.unwrap_or_else(|| urdf_drive(desc, ratios));
        self.joints.push(joint);
        self.inertias.push(None);
        self.link_frames.push(self.frames.len());
        self.model_index[j] = Some(i);
        self.body_of_link[c] = Some(i);
        self.body_from_link[c] = Transform::identity();
    }

    /// The frame of the child link of `desc`, and its inertia lumped into its body's.
    fn add_link_frame(&mut self, desc: &JointDesc, link: &LinkDesc) {
        let (p, c) = (desc.parent, desc.child);
        self.frame_of_link[c] = self.frames.len();
        self.frames.push(Frame {
            name: link.name.to_string(),
            parent: self.body_of_link[c],
            joint_from_frame: self.body_from_link[c],
            parent_frame: Some(self.frame_of_link[p]),
        });
        if let (Some(b), Some(inertia)) = (self.body_of_link[c], &link.inertia) {
            let contribution = inertia.transformed(&self.body_from_link[c]);
            self.inertias[b] = Some(match &self.inertias[b] {
                Some(sum) => sum.combined(&contribution),
                None => contribution,
            });
        }
    }
}
