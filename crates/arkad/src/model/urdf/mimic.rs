//! `<mimic>`: reading the element, and resolving it to a [`Coupling`] on its master's
//! configuration index once the joint order is known.

use super::read::{Parser, XmlNode};
use super::tree::{Elements, Tree};
use crate::error::Result;
use crate::model::Coupling;

/// One `<mimic joint multiplier offset>`.
pub(super) struct MimicDesc<'a, 'input> {
    /// The name of the master joint.
    pub(super) master: &'a str,
    pub(super) multiplier: f64,
    pub(super) offset: f64,
    pub(super) node: XmlNode<'a, 'input>,
}

impl<'a, 'input> Parser<'a, 'input> {
    /// The `<mimic>` child of joint `node` (multiplier 1 and offset 0 by default).
    pub(super) fn mimic(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
    ) -> Result<Option<MimicDesc<'a, 'input>>> {
        let Some(mimic) = self.child(node, "mimic") else {
            return Ok(None);
        };
        Ok(Some(MimicDesc {
            master: self.required(what, mimic, "joint")?,
            multiplier: self.scalar_or(what, mimic, "multiplier", 1.0)?,
            offset: self.scalar_or(what, mimic, "offset", 0.0)?,
            node: mimic,
        }))
    }

    /// The coupling of a mimic joint on the configuration index of its master, whose coupling
    /// in `tree` is already set. The master must exist, be movable and not be a mimic itself;
    /// it may come before or after the mimic.
    pub(super) fn mimic_coupling(
        &self,
        what: &str,
        m: &MimicDesc<'a, 'input>,
        elements: &Elements<'a, 'input>,
        tree: &Tree,
    ) -> Result<Coupling> {
        let Some(&mj) = elements.joint_index.get(m.master) else {
            return Err(self.err(
                m.node,
                format!("{what}mimics joint '{}', which does not exist", m.master),
            ));
        };
        let Some(mi) = tree.model_index[mj] else {
            return Err(self.err(
                m.node,
                format!("{what}mimics joint '{}', which is fixed", m.master),
            ));
        };
        if elements.joints[mj].mimic.is_some() {
            return Err(self.err(
                m.node,
                format!(
                    "{what}mimics joint '{}', which is itself a mimic joint",
                    m.master
                ),
            ));
        }
        Ok(Coupling {
            index: tree.joints[mi].coupling.index,
            multiplier: m.multiplier,
            offset: m.offset,
        })
    }
}
