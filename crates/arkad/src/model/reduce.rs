//! Reduced models: lock some joints at given values, as Pinocchio's `buildReducedModel` does.
//!
//! A locked joint's body rides rigidly on the nearest kept ancestor (or on the world, where
//! its mass then no longer matters): its inertia is merged into that body, its frames and
//! child joints are re-attached with the fixed transform the locked values give. Link
//! geometry stays on its link's frame, so it moves with the frame onto that body.

use super::{Coupling, Frame, Model, ModelParts};
use crate::error::{Error, Result};
use crate::spatial::{Inertia, Transform};

impl Model {
    /// The model with the joints in `locked` (joint indices) frozen at their values in
    /// `q_ref` (a full configuration of this model). Configuration indices are renumbered in
    /// joint order. A kept mimic joint whose master is locked is locked too.
    pub fn with_locked_joints(&self, locked: &[usize], q_ref: &[f64]) -> Result<Model> {
        self.check_q("reference configuration", q_ref)?;
        let n = self.njoints();
        if let Some(&bad) = locked.iter().find(|&&j| j >= n) {
            return Err(Error::invalid(
                "locked joints",
                format!("joint index {bad} of {n}"),
            ));
        }
        let mut is_locked: Vec<bool> = (0..n).map(|j| locked.contains(&j)).collect();
        // A coordinate is locked with its master (the first joint it drives); its mimics follow.
        let master_locked: Vec<bool> = (0..self.nq())
            .map(|k| {
                let master = self.joints().iter().position(|jt| jt.coupling.index == k);
                is_locked[master.expect("validated: every index drives a joint")]
            })
            .collect();
        for (j, jt) in self.joints().iter().enumerate() {
            is_locked[j] |= master_locked[jt.coupling.index];
        }
        // anchor[j]: the kept joint (None: the world) whose body carries body j, and
        // anchor_from_body[j] the fixed transform from that body to body j.
        let mut anchor: Vec<Option<usize>> = vec![None; n];
        let mut anchor_from_body = vec![Transform::identity(); n];
        let mut new_index: Vec<Option<usize>> = vec![None; n];
        let mut dof_map: Vec<Option<usize>> = vec![None; self.nq()];
        let mut joints = Vec::new();
        let mut inertias: Vec<Inertia> = Vec::new();
        for (j, joint) in self.joints().iter().enumerate() {
            let (base_anchor, base_tf) = match joint.parent {
                Some(p) => (anchor[p], anchor_from_body[p]),
                None => (None, Transform::identity()),
            };
            if is_locked[j] {
                anchor[j] = base_anchor;
                anchor_from_body[j] = base_tf * joint.parent_from_child(joint.value(q_ref));
                if let Some(a) = base_anchor {
                    let a = new_index[a].expect("anchors are kept joints");
                    inertias[a] = inertias[a]
                        .combined(&self.link_inertias()[j].transformed(&anchor_from_body[j]));
                }
            } else {
                let next = dof_map.iter().flatten().count();
                let index = *dof_map[joint.coupling.index].get_or_insert(next);
                let mut kept = joint.clone();
                kept.parent = base_anchor.map(|a| new_index[a].expect("kept"));
                kept.parent_from_joint = base_tf * joint.parent_from_joint;
                kept.coupling = Coupling {
                    index,
                    ..joint.coupling
                };
                anchor[j] = Some(j);
                new_index[j] = Some(joints.len());
                joints.push(kept);
                inertias.push(self.link_inertias()[j]);
            }
        }
        let frames: Vec<Frame> = self
            .frames()
            .iter()
            .map(|f| match f.parent {
                Some(j) => Frame {
                    parent: anchor[j].map(|a| new_index[a].expect("kept")),
                    joint_from_frame: anchor_from_body[j] * f.joint_from_frame,
                    ..f.clone()
                },
                None => f.clone(),
            })
            .collect();
        let link_frames = (0..n)
            .filter(|&j| !is_locked[j])
            .map(|j| self.link_frames()[j])
            .collect();
        let mut model = Model::new(ModelParts {
            name: self.name().to_string(),
            description: self.description().to_string(),
            joints,
            link_inertias: inertias,
            frames,
            link_frames,
            gravity: *self.gravity(),
            ee_frame: self.ee_frame(),
            tool: *self.tool(),
            dh: if is_locked.iter().any(|&l| l) {
                None
            } else {
                self.dh().cloned()
            },
        })?;
        if let Some(p) = self.payload() {
            model = model.with_payload(*p)?;
        }
        // Frames keep their indices and are re-attached above, so each link's geometry,
        // expressed in its own frame, rides on the body that frame is now fixed to.
        #[cfg_attr(not(feature = "urdf"), allow(unused_mut))]
        let mut model = model.with_geometry(self.geometry().to_vec())?;
        #[cfg(feature = "urdf")]
        model.semantics.clone_from(&self.semantics);
        Ok(model)
    }

    /// The model of the chain from the root to frame `ee` (which becomes the end effector),
    /// every joint off that chain locked at its value in `q_ref` (zeros when `None`).
    pub fn reduced_to_chain(&self, ee: &str, q_ref: Option<&[f64]>) -> Result<Model> {
        let ee_index = self.frame_index(ee)?;
        let chain = self.chain_to_frame(ee_index);
        let locked: Vec<usize> = (0..self.njoints()).filter(|j| !chain.contains(j)).collect();
        let zeros = vec![0.0; self.nq()];
        let mut reduced = self.with_locked_joints(&locked, q_ref.unwrap_or(&zeros))?;
        reduced.set_ee_frame(ee_index);
        Ok(reduced)
    }
}
