//! `<link>` elements and their `<inertial>`.

use nalgebra::Vector3;

use super::geometry::Materials;
use super::read::{Parser, XmlNode};
use crate::error::Result;
use crate::model::Geometry;
use crate::spatial::Inertia;

/// One `<link>`.
pub(super) struct LinkDesc<'a, 'input> {
    pub(super) name: &'a str,
    pub(super) node: XmlNode<'a, 'input>,
    /// The inertia in the link frame.
    pub(super) inertia: Option<Inertia>,
    /// The `<visual>` elements, poses in the link frame.
    pub(super) visuals: Vec<Geometry>,
    /// The `<collision>` elements, poses in the link frame.
    pub(super) collisions: Vec<Geometry>,
}

impl<'a, 'input> Parser<'a, 'input> {
    /// Reads one `<link>`; its visuals may name the robot-level `materials`.
    pub(super) fn link(
        &self,
        node: XmlNode<'a, 'input>,
        materials: &Materials,
    ) -> Result<LinkDesc<'a, 'input>> {
        let name = self.required("", node, "name")?;
        let what = format!("link '{name}': ");
        let inertia = match self.child(node, "inertial") {
            None => None,
            Some(inertial) => Some(self.inertial(&what, inertial)?),
        };
        let (visuals, collisions) = self.link_geometry(&what, node, materials)?;
        Ok(LinkDesc {
            name,
            node,
            inertia,
            visuals,
            collisions,
        })
    }

    /// The inertia of an `<inertial>` element in its link's frame: the `<origin>` places the
    /// centre of mass and rotates the tensor, which is given about the centre of mass in the
    /// inertial frame's axes. `<mass>` and `<inertia>` are required.
    fn inertial(&self, what: &str, inertial: XmlNode<'a, 'input>) -> Result<Inertia> {
        let link_from_inertial = self.origin(what, inertial)?;
        let mass_node = self
            .child(inertial, "mass")
            .ok_or_else(|| self.err(inertial, format!("{what}<inertial> has no <mass> element")))?;
        let mass = self.mass(what, mass_node, "value")?;
        let tensor_node = self.child(inertial, "inertia").ok_or_else(|| {
            self.err(
                inertial,
                format!("{what}<inertial> has no <inertia> element"),
            )
        })?;
        let tensor = self.inertia_tensor(what, tensor_node)?;
        if let Some(why) = crate::model::negative_moment(&tensor) {
            return Err(self.err(tensor_node, format!("{what}<inertia>: {why}")));
        }
        Ok(Inertia::new(mass, Vector3::zeros(), tensor).transformed(&link_from_inertial))
    }
}
