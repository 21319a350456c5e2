//! `<visual>`, `<collision>`, their `<geometry>` and `<material>`, and the robot-level
//! `<material>` list that visuals may name (urdfdom `parseVisual`, `parseCollision`,
//! `parseMaterial`).

use std::collections::HashMap;

use super::read::{Parser, XmlNode};
use crate::error::Result;
use crate::model::{Geometry, Material, Mesh, Shape};

/// The robot-level materials by name.
pub(super) type Materials = HashMap<String, Material>;

impl<'a, 'input> Parser<'a, 'input> {
    /// The `<material>` children of `<robot>`, by name; a name given twice keeps the first,
    /// as urdfdom does.
    pub(super) fn robot_materials(&self, robot: XmlNode<'a, 'input>) -> Result<Materials> {
        let mut out = Materials::new();
        for node in self.children(robot, "material") {
            let m = self.material("material: ", node, &Materials::new())?;
            if let Some(name) = m.name.clone() {
                out.entry(name).or_insert(m);
            }
        }
        Ok(out)
    }

    /// A `<material name>` with its `<color rgba>` and `<texture filename>`; when it gives
    /// neither, the robot-level material of that name supplies them.
    fn material(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        robot: &Materials,
    ) -> Result<Material> {
        let name = node
            .attribute("name")
            .filter(|n| !n.is_empty())
            .map(str::to_string);
        let rgba = match self.child(node, "color") {
            Some(c) => {
                match self.numbers(what, c, "rgba", 4, super::numbers::Infinite::Rejected)? {
                    Some(v) => Some([v[0], v[1], v[2], v[3]]),
                    None => return Err(self.missing(what, c, "rgba")),
                }
            }
            None => None,
        };
        let texture = self
            .child(node, "texture")
            .and_then(|t| t.attribute("filename"))
            .map(str::to_string);
        let mut m = Material {
            name,
            rgba,
            texture,
        };
        if m.rgba.is_none() && m.texture.is_none() {
            if let Some(named) = m.name.as_ref().and_then(|n| robot.get(n)) {
                m.rgba = named.rgba;
                m.texture.clone_from(&named.texture);
            }
        }
        Ok(m)
    }

    /// The `<visual>` and `<collision>` elements of link `node`, in file order. An element
    /// without `<geometry>` is an error, as in urdfdom.
    pub(super) fn link_geometry(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        materials: &Materials,
    ) -> Result<(Vec<Geometry>, Vec<Geometry>)> {
        let mut visuals = Vec::new();
        for v in self.children(node, "visual") {
            let mut g = self.geometry_element(what, v)?;
            if let Some(m) = self.child(v, "material") {
                g.material = Some(self.material(what, m, materials)?);
            }
            visuals.push(g);
        }
        let collisions = self
            .children(node, "collision")
            .map(|c| self.geometry_element(what, c))
            .collect::<Result<Vec<_>>>()?;
        Ok((visuals, collisions))
    }

    /// One `<visual>` or `<collision>`: its name, `<origin>` and `<geometry>`.
    fn geometry_element(&self, what: &str, node: XmlNode<'a, 'input>) -> Result<Geometry> {
        let origin = self.origin(what, node)?;
        let geometry = self.child(node, "geometry").ok_or_else(|| {
            self.err(
                node,
                format!(
                    "{what}<{}> has no <geometry> element",
                    node.tag_name().name()
                ),
            )
        })?;
        let mut g = Geometry::new(origin, self.shape(what, geometry)?);
        g.name = node.attribute("name").map(str::to_string);
        Ok(g)
    }

    /// The one shape inside `<geometry>`.
    fn shape(&self, what: &str, geometry: XmlNode<'a, 'input>) -> Result<Shape> {
        let Some(node) = geometry.children().find(|c| c.is_element()) else {
            return Err(self.err(geometry, format!("{what}<geometry> is empty")));
        };
        let non_negative = |attr: &str| -> Result<f64> {
            let v = self.required_scalar(what, node, attr)?;
            if v < 0.0 {
                return Err(self.err(
                    node,
                    format!(
                        "{what}<{} {attr}=\"{v}\">: must not be negative",
                        node.tag_name().name()
                    ),
                ));
            }
            Ok(v)
        };
        Ok(match node.tag_name().name() {
            "box" => {
                let size = self
                    .vec3(what, node, "size")?
                    .ok_or_else(|| self.missing(what, node, "size"))?;
                if size.iter().any(|v| *v < 0.0) {
                    return Err(self.err(
                        node,
                        format!("{what}<box size>: {size:?} must not be negative"),
                    ));
                }
                Shape::Box { size }
            }
            "cylinder" => Shape::Cylinder {
                radius: non_negative("radius")?,
                length: non_negative("length")?,
            },
            "sphere" => Shape::Sphere {
                radius: non_negative("radius")?,
            },
            "mesh" => {
                let uri = self.required(what, node, "filename")?;
                let scale = self.vec3(what, node, "scale")?.unwrap_or([1.0; 3]);
                Shape::Mesh(Mesh::new(uri, scale))
            }
            other => {
                return Err(self.err(
                    node,
                    format!("{what}<geometry> holds <{other}>, not box, cylinder, sphere or mesh"),
                ))
            }
        })
    }
}
