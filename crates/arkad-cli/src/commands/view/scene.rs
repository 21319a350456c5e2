//! The robot's shapes as `arkad view` sends them: each link's visual and collision elements
//! (the library's [`Model::geometry`]), the ids of the mesh files that were read, and the
//! binary form of a mesh.
//!
//! The page receives arkad's own parsed triangles rather than the STL, COLLADA or OBJ files:
//! one parser (the library's, with its unit, up-axis and node-transform handling) decides what
//! every program shows, the page needs no mesh loaders, and nothing but the meshes the model
//! already holds can be sent — the server never opens a file on a client's behalf. A mesh is
//! named by the index the server gives it ([`Scene::mesh_bytes`]); any other name is unknown.
//!
//! # Mesh encoding
//!
//! Little-endian, every field 4 bytes, so the page reads it with typed arrays in place:
//!
//! | field | type |
//! |---|---|
//! | magic `ARKM`, version 1, part count | 4 bytes, `u32`, `u32` |
//! | per part: vertex count, triangle count, has-colour flag (0 or 1) | `u32` × 3 |
//! | its RGBA colour in 0..1 (zeros without one) | `f32` × 4 |
//! | its vertices x, y, z (m, mesh frame, before the URDF scale) | `f32` × 3 per vertex |
//! | its triangles as vertex indices | `u32` × 3 per triangle |

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use arkad::model::{Geometry, MeshData, Shape};
use arkad::spatial::TransformExt;
use arkad::{Data, Model};
use nalgebra::Vector3;
use serde_json::{json, Value};

/// The first bytes of an encoded mesh.
pub const MESH_MAGIC: &[u8; 4] = b"ARKM";

/// The version of the encoding.
pub const MESH_VERSION: u32 = 1;

/// The path prefix of the mesh route: `/api/mesh/ID`.
pub const MESH_ROUTE: &str = "/api/mesh/";

/// The shapes of one robot, prepared once for the page.
pub struct Scene {
    /// The meshes the model holds triangles for, one per resolved file; the index is the id.
    meshes: Vec<Arc<MeshData>>,
    /// `{"links", "unresolved", "visuals"}` of `GET /api/model`.
    json: Value,
    /// The frame of each entry of `links`, in order.
    frames: Vec<usize>,
    /// For each link with a visual mesh that was not read: its frame and its child frames,
    /// between which the page draws sticks instead.
    fallback: Vec<(usize, Vec<usize>)>,
}

/// Whether the element is a mesh without triangles (not found, or not read).
fn unresolved(e: &Geometry) -> bool {
    e.shape.mesh().is_some_and(|m| m.data.is_none())
}

/// The JSON of one element; `id` is the mesh's id when its triangles were read.
fn element_json(e: &Geometry, id: Option<usize>) -> Value {
    let (size, radius, length) = match &e.shape {
        Shape::Box { size } => (Some(*size), None, None),
        Shape::Cylinder { radius, length } => (None, Some(*radius), Some(*length)),
        Shape::Sphere { radius } => (None, Some(*radius), None),
        _ => (None, None, None),
    };
    let mesh = e.shape.mesh();
    json!({
        "name": e.name,
        "type": e.shape.kind(),
        "size": size,
        "radius": radius,
        "length": length,
        "uri": mesh.map(|m| m.uri.as_str()),
        "scale": mesh.map(|m| m.scale),
        "mesh": id,
        "origin": e.origin.to_rows(),
        "rgba": e.material.as_ref().and_then(|m| m.rgba),
        "aabb": e.aabb(),
    })
}

impl Scene {
    /// The scene of `model`: every link's elements, a mesh id per distinct file read.
    pub fn new(model: &Model) -> Self {
        let mut meshes: Vec<Arc<MeshData>> = Vec::new();
        let mut ids: HashMap<PathBuf, usize> = HashMap::new();
        let mut id_of = |e: &Geometry| -> Option<usize> {
            let mesh = e.shape.mesh()?;
            let data = mesh.data.as_ref()?;
            let key = mesh.path.clone().unwrap_or_else(|| mesh.uri.clone().into());
            Some(*ids.entry(key).or_insert_with(|| {
                meshes.push(Arc::clone(data));
                meshes.len() - 1
            }))
        };
        let mut links = Vec::new();
        let mut frames = Vec::new();
        let mut fallback = Vec::new();
        let mut unresolved_links = Vec::new();
        let mut visuals = 0;
        for g in model.geometry() {
            let list = |elements: &[Geometry],
                        id_of: &mut dyn FnMut(&Geometry) -> Option<usize>| {
                elements
                    .iter()
                    .map(|e| element_json(e, id_of(e)))
                    .collect::<Vec<_>>()
            };
            links.push(json!({
                "link": g.link,
                "visuals": list(&g.visuals, &mut id_of),
                "collisions": list(&g.collisions, &mut id_of),
            }));
            frames.push(g.frame);
            visuals += g.visuals.len();
            if g.visuals.iter().any(unresolved) {
                unresolved_links.push(g.link.clone());
                let children = (0..model.frames().len())
                    .filter(|&f| model.frames()[f].parent_frame == Some(g.frame))
                    .collect();
                fallback.push((g.frame, children));
            }
        }
        Self {
            json: json!({
                "links": links,
                "unresolved": unresolved_links,
                "visuals": visuals,
                "meshes": meshes.len(),
            }),
            meshes,
            frames,
            fallback,
        }
    }

    /// The `"geometry"` of `GET /api/model`.
    pub fn json(&self) -> &Value {
        &self.json
    }

    /// `world_from_link` of every entry of `links`, 4×4 row-major, from the poses of the last
    /// `update_frames`.
    pub fn link_poses(&self, data: &Data) -> Vec<[[f64; 4]; 4]> {
        self.frames
            .iter()
            .map(|&f| data.world_from_frame[f].to_rows())
            .collect()
    }

    /// The sticks drawn for the links whose meshes were not read: from each such link's
    /// origin to the origin of each link hanging from it (world, m).
    pub fn fallback_sticks(&self, data: &Data) -> Vec<[[f64; 3]; 2]> {
        let origin = |f: usize| -> [f64; 3] {
            let v: Vector3<f64> = data.world_from_frame[f].translation.vector;
            [v.x, v.y, v.z]
        };
        self.fallback
            .iter()
            .flat_map(|(f, children)| children.iter().map(|&c| [origin(*f), origin(c)]))
            .collect()
    }

    /// The mesh named `id` (its decimal index, as [`Scene::json`] gives it, nothing else: no
    /// sign, no leading zero, no path); `None` for any other name.
    pub fn mesh(&self, id: &str) -> Option<Arc<MeshData>> {
        let canonical = !id.is_empty()
            && id.len() <= 9
            && id.bytes().all(|b| b.is_ascii_digit())
            && (id == "0" || !id.starts_with('0'));
        if !canonical {
            return None;
        }
        id.parse::<usize>()
            .ok()
            .and_then(|k| self.meshes.get(k))
            .cloned()
    }
}

/// The binary form of a mesh (see the module documentation).
pub fn mesh_bytes(mesh: &MeshData) -> Vec<u8> {
    let size: usize = mesh
        .parts
        .iter()
        .map(|p| 28 + 12 * p.vertices.len() + 12 * p.triangles.len())
        .sum();
    let mut out = Vec::with_capacity(12 + size);
    let u32_le = |out: &mut Vec<u8>, v: usize| {
        out.extend_from_slice(&u32::try_from(v).unwrap_or(u32::MAX).to_le_bytes());
    };
    out.extend_from_slice(MESH_MAGIC);
    out.extend_from_slice(&MESH_VERSION.to_le_bytes());
    u32_le(&mut out, mesh.parts.len());
    for p in &mesh.parts {
        u32_le(&mut out, p.vertices.len());
        u32_le(&mut out, p.triangles.len());
        u32_le(&mut out, usize::from(p.color.is_some()));
        for c in p.color.unwrap_or([0.0; 4]) {
            out.extend_from_slice(&(c as f32).to_le_bytes());
        }
        for v in p.vertices.iter().flatten() {
            out.extend_from_slice(&(*v as f32).to_le_bytes());
        }
        for i in p.triangles.iter().flatten() {
            out.extend_from_slice(&i.to_le_bytes());
        }
    }
    out
}

/// Models for the tests of this module and of the routes.
#[cfg(test)]
pub(crate) mod fixtures {
    use super::*;
    use arkad::model::{LinkGeometry, Material, Mesh, MeshPart};
    use arkad::spatial::Transform;

    pub(crate) fn part() -> Arc<MeshData> {
        let mut data = MeshData::default();
        data.parts.push(
            MeshPart::new(
                vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                vec![[0, 1, 2]],
                Some([0.5, 0.25, 1.0, 1.0]),
            )
            .unwrap(),
        );
        Arc::new(data)
    }

    /// A two-link arm: `base` with a read mesh used twice (visual and collision) and a box,
    /// `arm` with a mesh that did not resolve.
    pub(crate) fn model_with_meshes() -> Model {
        let model = arkad::model::robots::builtin("planar2r").unwrap();
        let frame = |name: &str| model.frames().iter().position(|f| f.name == name).unwrap();
        let mut read = Mesh::new("package://p/base.stl", [1.0, 2.0, 1.0]);
        read.path = Some("/p/base.stl".into());
        read.data = Some(part());
        let mut painted = Geometry::new(Transform::identity(), Shape::Mesh(read.clone()));
        painted.material = Some(Material::new(
            Some("red".into()),
            Some([1.0, 0.0, 0.0, 1.0]),
        ));
        let boxed = Geometry::new(
            Transform::identity(),
            Shape::Box {
                size: [1.0, 2.0, 3.0],
            },
        );
        let missing = Geometry::new(
            Transform::identity(),
            Shape::Mesh(Mesh::new("package://p/arm.dae", [1.0; 3])),
        );
        let names: Vec<String> = model.frames().iter().map(|f| f.name.clone()).collect();
        let (first, second) = (&names[1], &names[2]);
        let geometry = vec![
            LinkGeometry::new(
                frame(first),
                first.clone(),
                vec![painted, boxed],
                vec![Geometry::new(Transform::identity(), Shape::Mesh(read))],
            ),
            LinkGeometry::new(frame(second), second.clone(), vec![missing], vec![]),
        ];
        model.with_geometry(geometry).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::fixtures::{model_with_meshes, part};
    use super::*;

    #[test]
    fn one_id_per_file_and_unread_meshes_are_listed() {
        let model = model_with_meshes();
        let scene = Scene::new(&model);
        let j = scene.json();
        assert_eq!(j["meshes"], 1);
        assert_eq!(j["visuals"], 3);
        let links = j["links"].as_array().unwrap();
        assert_eq!(links[0]["visuals"][0]["mesh"], 0);
        assert_eq!(links[0]["collisions"][0]["mesh"], 0);
        assert_eq!(links[0]["visuals"][0]["rgba"], json!([1.0, 0.0, 0.0, 1.0]));
        assert_eq!(links[0]["visuals"][1]["type"], "box");
        assert_eq!(links[0]["visuals"][1]["mesh"], Value::Null);
        assert_eq!(links[1]["visuals"][0]["mesh"], Value::Null);
        assert_eq!(j["unresolved"], json!([model.geometry()[1].link]));
    }

    #[test]
    fn only_canonical_ids_name_a_mesh() {
        let scene = Scene::new(&model_with_meshes());
        assert!(scene.mesh("0").is_some());
        for bad in [
            "",
            "1",
            "00",
            "01",
            "+0",
            "-0",
            " 0",
            "0 ",
            "0/",
            "../0",
            "%30",
            "0x0",
            "99999999999",
        ] {
            assert!(scene.mesh(bad).is_none(), "{bad:?}");
        }
    }

    #[test]
    fn the_encoding_holds_every_vertex_index_and_colour() {
        let bytes = mesh_bytes(&part());
        let word = |k: usize| u32::from_le_bytes(bytes[4 * k..4 * k + 4].try_into().unwrap());
        let float = |k: usize| f32::from_le_bytes(bytes[4 * k..4 * k + 4].try_into().unwrap());
        assert_eq!(&bytes[..4], MESH_MAGIC);
        assert_eq!(
            [word(1), word(2), word(3), word(4), word(5)],
            [1, 1, 3, 1, 1]
        );
        assert_eq!(
            [float(6), float(7), float(8), float(9)],
            [0.5, 0.25, 1.0, 1.0]
        );
        assert_eq!(float(13), 1.0); // x of the second vertex
        assert_eq!([word(19), word(20), word(21)], [0, 1, 2]);
        assert_eq!(bytes.len(), 4 * 22);
    }
}
