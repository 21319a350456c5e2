//! `<joint>` elements: type, parent and child links, origin, axis, `<limit>` and
//! `<dynamics>`. `<mimic>` is read in `mimic.rs`, the `arkad:` children in `extensions.rs`.

use std::collections::HashMap;

use nalgebra::{Unit, Vector3};

use super::mimic::MimicDesc;
use super::numbers::Infinite;
use super::read::{Parser, XmlNode};
use crate::error::Result;
use crate::model::{Drive, JointKind, JointLimits};
use crate::spatial::Transform;

/// One `<joint>`.
pub(super) struct JointDesc<'a, 'input> {
    pub(super) name: &'a str,
    pub(super) node: XmlNode<'a, 'input>,
    /// `None` for a fixed joint.
    pub(super) kind: Option<JointKind>,
    /// The index of the parent link.
    pub(super) parent: usize,
    /// The index of the child link.
    pub(super) child: usize,
    pub(super) origin: Transform,
    pub(super) axis: Unit<Vector3<f64>>,
    pub(super) limits: JointLimits,
    /// `<dynamics damping>`, joint side.
    pub(super) damping: f64,
    /// `<dynamics friction>`, joint side.
    pub(super) friction: f64,
    pub(super) mimic: Option<MimicDesc<'a, 'input>>,
    /// `<arkad:drive>`, which replaces what `<dynamics>` and `<transmission>` give.
    pub(super) drive: Option<Drive>,
    /// `<arkad:joint_frame link>`: the link's name and the element, for errors.
    pub(super) joint_frame: Option<(&'a str, XmlNode<'a, 'input>)>,
    /// `<arkad:coupling>`: multiplier and offset.
    pub(super) coupling: Option<(f64, f64)>,
}

impl<'a, 'input> Parser<'a, 'input> {
    /// Reads one `<joint>`; `link_index` maps link names to their indices. A fixed joint's
    /// axis, limits and other children are not read, as they mean nothing for it.
    pub(super) fn joint(
        &self,
        node: XmlNode<'a, 'input>,
        link_index: &HashMap<&'a str, usize>,
    ) -> Result<JointDesc<'a, 'input>> {
        let name = self.required("", node, "name")?;
        let what = format!("joint '{name}': ");
        let (kind, continuous) = self.joint_type(&what, node)?;
        let parent = self.joint_link(&what, node, "parent", link_index)?;
        let child = self.joint_link(&what, node, "child", link_index)?;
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
            desc.axis = self.axis(&what, axis_node)?;
        }
        desc.limits = self.limits(&what, node, continuous)?;
        if let Some(dynamics) = self.child(node, "dynamics") {
            desc.damping = self.scalar_or(&what, dynamics, "damping", 0.0)?;
            desc.friction = self.scalar_or(&what, dynamics, "friction", 0.0)?;
        }
        desc.mimic = self.mimic(&what, node)?;
        desc.drive = self.drive(&what, node)?;
        desc.joint_frame = self.joint_frame(&what, node)?;
        desc.coupling = self.own_coupling(&what, node)?;
        Ok(desc)
    }

    /// The joint's kind (`None` when fixed) and whether it is `continuous`.
    fn joint_type(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
    ) -> Result<(Option<JointKind>, bool)> {
        match self.required(what, node, "type")? {
            "revolute" => Ok((Some(JointKind::Revolute), false)),
            "continuous" => Ok((Some(JointKind::Revolute), true)),
            "prismatic" => Ok((Some(JointKind::Prismatic), false)),
            "fixed" => Ok((None, false)),
            type_name @ ("floating" | "planar") => Err(self.err(
                node,
                format!(
                    "{what}type '{type_name}' is not supported (arkad models fixed-base robots \
                     with revolute, continuous, prismatic and fixed joints)"
                ),
            )),
            other => Err(self.err(node, format!("{what}unknown joint type '{other}'"))),
        }
    }

    /// The index of the link named by the joint's `<parent>` or `<child>` (`tag`).
    fn joint_link(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        tag: &str,
        link_index: &HashMap<&'a str, usize>,
    ) -> Result<usize> {
        let el = self
            .child(node, tag)
            .ok_or_else(|| self.err(node, format!("{what}no <{tag}> element")))?;
        let link = self.required(what, el, "link")?;
        link_index
            .get(link)
            .copied()
            .ok_or_else(|| self.err(el, format!("{what}{tag} link '{link}' does not exist")))
    }

    /// `<axis xyz>`, normalised (`1 0 0` when the attribute is absent); a zero axis is an
    /// error.
    fn axis(&self, what: &str, axis_node: XmlNode<'a, 'input>) -> Result<Unit<Vector3<f64>>> {
        let xyz = self
            .vec3(what, axis_node, "xyz")?
            .unwrap_or([1.0, 0.0, 0.0]);
        let v = Vector3::from(xyz);
        let norm = v.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(self.err(axis_node, format!("{what}the axis {v:?} has zero length")));
        }
        Ok(Unit::new_unchecked(v / norm))
    }

    /// The limits of `<limit>` and `<arkad:limit>`; none of effort, velocity, acceleration
    /// and jerk may be negative.
    fn limits(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        continuous: bool,
    ) -> Result<JointLimits> {
        let mut limits = JointLimits::default();
        if let Some(limit) = self.child(node, "limit") {
            self.urdf_limit(what, limit, continuous, &mut limits)?;
        }
        self.arkad_limit(what, node, &mut limits)?;
        for (attr, v) in [
            ("effort", limits.effort),
            ("velocity", limits.velocity),
            ("acceleration", limits.acceleration),
            ("jerk", limits.jerk),
        ] {
            if let Some(v) = v.filter(|v| *v < 0.0) {
                return Err(self.err(node, format!("{what}negative {attr} limit {v}")));
            }
        }
        Ok(limits)
    }

    /// `<limit lower upper effort velocity>` into `limits`. `lower = upper = 0` (both absent,
    /// or written so) means no position limits, as for a continuous joint.
    fn urdf_limit(
        &self,
        what: &str,
        limit: XmlNode<'a, 'input>,
        continuous: bool,
        limits: &mut JointLimits,
    ) -> Result<()> {
        let get = |attr: &str| self.scalar_with(what, limit, attr, Infinite::Allowed);
        let lower = get("lower")?.unwrap_or(0.0);
        let upper = get("upper")?.unwrap_or(0.0);
        limits.effort = get("effort")?;
        limits.velocity = get("velocity")?;
        let unlimited = continuous || (lower == 0.0 && upper == 0.0);
        if !unlimited {
            if lower > upper {
                return Err(self.err(
                    limit,
                    format!("{what}lower limit {lower} is above the upper limit {upper}"),
                ));
            }
            limits.lower = lower;
            limits.upper = upper;
        }
        Ok(())
    }
}
