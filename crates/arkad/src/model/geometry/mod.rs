//! The shapes of a robot's links: what a URDF `<visual>` or `<collision>` holds, kept on the
//! [`Model`](super::Model) so that viewers, reports and collision checks can draw or test it.
//!
//! # Frames
//!
//! Every pose here is expressed in the frame of the link the element belongs to, the
//! [`Frame`](super::Frame) named after the URDF link ([`LinkGeometry::frame`]):
//! [`Geometry::origin`] is `link_from_geometry`, the URDF `<origin>` of the element. The
//! world pose of a shape is therefore `world_from_frame[frame] · origin`. A mesh's own
//! vertices ([`MeshData`]) are in the mesh file's frame after its unit and up axis (metres,
//! Z up), before the URDF `scale`; [`Geometry::link_points`] applies scale and origin.
//!
//! # Shapes
//!
//! URDF's four (urdfdom `model/link.h`): a box of full edge lengths `size` centred on the
//! origin; a cylinder of `radius` and `length` along the origin's z axis, centred on it; a
//! sphere of `radius` at the origin; a mesh file named by a URI, scaled per axis by `scale`.
//! [`Mesh::path`] is the file the URI resolved to (see [`PackageResolver`](super::PackageResolver)),
//! [`Mesh::data`] its triangles once read (see `model/mesh/`).

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::{Point3, Vector3};

use crate::spatial::Transform;

/// One shape, as a URDF `<geometry>` element describes it.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Shape {
    /// A box of full edge lengths `size` (m) along x, y, z, centred on the origin.
    Box {
        /// Edge lengths (m).
        size: [f64; 3],
    },
    /// A cylinder along z centred on the origin.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length along z (m).
        length: f64,
    },
    /// A sphere centred on the origin.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A triangle mesh read from a file.
    Mesh(Mesh),
}

impl Shape {
    /// The URDF element name: `"box"`, `"cylinder"`, `"sphere"` or `"mesh"`.
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Box { .. } => "box",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Sphere { .. } => "sphere",
            Shape::Mesh(_) => "mesh",
        }
    }

    /// The mesh, when the shape is one.
    pub fn mesh(&self) -> Option<&Mesh> {
        match self {
            Shape::Mesh(m) => Some(m),
            _ => None,
        }
    }
}

/// A mesh file named by a URDF `<mesh filename scale>`.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Mesh {
    /// The `filename` as written (`package://…`, `file://…` or a relative path).
    pub uri: String,
    /// Scale factors along the mesh's x, y, z (URDF default `1 1 1`).
    pub scale: [f64; 3],
    /// The file the URI resolved to; `None` until resolved, or when it could not be.
    pub path: Option<PathBuf>,
    /// The triangles read from `path`; `None` until read, or when reading failed.
    pub data: Option<Arc<MeshData>>,
}

impl Mesh {
    /// A mesh named by `uri` with `scale`, neither resolved nor read.
    pub fn new(uri: impl Into<String>, scale: [f64; 3]) -> Self {
        Self {
            uri: uri.into(),
            scale,
            path: None,
            data: None,
        }
    }
}

/// The triangles of a mesh file, in the file's frame converted to metres and Z up (COLLADA's
/// `<unit>`, `<up_axis>` and node transforms applied), before the URDF scale.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct MeshData {
    /// The parts of the file (one per COLLADA geometry or OBJ group; one for STL).
    pub parts: Vec<MeshPart>,
}

impl MeshData {
    /// The number of triangles of all parts.
    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.triangles.len()).sum()
    }
}

/// One part of a mesh file: vertices, triangles as vertex indices, and the file's own colour.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct MeshPart {
    /// Vertex positions (m, mesh frame).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles, three indices into `vertices` each (every index is in range).
    pub triangles: Vec<[u32; 3]>,
    /// The diffuse colour the file gives this part (a COLLADA effect, an OBJ material), RGBA
    /// in 0..1; `None` when it gives none.
    pub color: Option<[f64; 4]>,
}

impl MeshPart {
    /// A part from vertices and triangles; `None` when an index is out of range.
    pub fn new(
        vertices: Vec<[f64; 3]>,
        triangles: Vec<[u32; 3]>,
        color: Option<[f64; 4]>,
    ) -> Option<Self> {
        let n = vertices.len();
        triangles
            .iter()
            .all(|t| t.iter().all(|&i| (i as usize) < n))
            .then_some(Self {
                vertices,
                triangles,
                color,
            })
    }
}

/// A material: URDF `<material name>` with its `<color rgba>` and `<texture filename>`,
/// resolved from the robot-level `<material>` list when the element only names one.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct Material {
    /// The material's name; `None` for an anonymous material.
    pub name: Option<String>,
    /// Red, green, blue, alpha in 0..1; `None` when neither the element nor the robot-level
    /// material of that name gives a colour.
    pub rgba: Option<[f64; 4]>,
    /// A texture file name, as written.
    pub texture: Option<String>,
}

impl Material {
    /// A material called `name` (if any) of colour `rgba` (if any).
    pub fn new(name: Option<String>, rgba: Option<[f64; 4]>) -> Self {
        Self {
            name,
            rgba,
            texture: None,
        }
    }
}

/// One `<visual>` or `<collision>` element of a link.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Geometry {
    /// The element's `name` attribute, if any.
    pub name: Option<String>,
    /// `link_from_geometry`: the element's `<origin>`, the shape's pose in the link frame.
    pub origin: Transform,
    /// The shape.
    pub shape: Shape,
    /// The material (visual elements only; `None` for collisions and unpainted visuals).
    pub material: Option<Material>,
}

/// An axis-aligned bounding box `[min, max]` (m).
pub type Aabb = [[f64; 3]; 2];

impl Geometry {
    /// A shape at `origin` in the link frame, unnamed and without material.
    pub fn new(origin: Transform, shape: Shape) -> Self {
        Self {
            name: None,
            origin,
            shape,
            material: None,
        }
    }

    /// The mesh's vertices in the link frame, after `scale` then `origin`; empty for
    /// primitives and for meshes not read. One vector per [`MeshPart`].
    pub fn link_points(&self) -> Vec<Vec<Point3<f64>>> {
        let Some((mesh, data)) = self
            .shape
            .mesh()
            .and_then(|m| m.data.as_ref().map(|d| (m, d)))
        else {
            return Vec::new();
        };
        let s = mesh.scale;
        data.parts
            .iter()
            .map(|p| {
                p.vertices
                    .iter()
                    .map(|v| self.origin * Point3::new(v[0] * s[0], v[1] * s[1], v[2] * s[2]))
                    .collect()
            })
            .collect()
    }

    /// The number of triangles of a mesh that was read; `None` for primitives and unread meshes.
    pub fn triangle_count(&self) -> Option<usize> {
        self.shape.mesh()?.data.as_ref().map(|d| d.triangle_count())
    }

    /// The bounding box in the link frame of the shape's points after scale and origin
    /// (exact for primitives, whose extent along each axis is computed in closed form);
    /// `None` for a mesh not read or without vertices.
    pub fn aabb(&self) -> Option<Aabb> {
        let r = self.origin.rotation.matrix();
        let c = self.origin.translation.vector;
        let half: Vector3<f64> = match &self.shape {
            Shape::Box { size } => {
                let h = Vector3::new(size[0], size[1], size[2]) * 0.5;
                r.abs() * h
            }
            Shape::Sphere { radius } => Vector3::repeat(*radius),
            Shape::Cylinder { radius, length } => {
                // A disc of radius r normal to a spans r·√(1 − a_i²) along axis i; the axis
                // adds |a_i|·L/2.
                let a = r.column(2);
                Vector3::from_fn(|i, _| {
                    a[i].abs() * 0.5 * length + radius * (1.0 - a[i] * a[i]).max(0.0).sqrt()
                })
            }
            Shape::Mesh(_) => return points_aabb(self.link_points().iter().flatten()),
        };
        Some([(c - half).into(), (c + half).into()])
    }
}

/// The bounding box of points; `None` when there are none.
pub fn points_aabb<'a>(points: impl IntoIterator<Item = &'a Point3<f64>>) -> Option<Aabb> {
    let mut it = points.into_iter();
    let first = it.next()?;
    let (mut lo, mut hi) = (first.coords, first.coords);
    for p in it {
        lo = lo.inf(&p.coords);
        hi = hi.sup(&p.coords);
    }
    Some([lo.into(), hi.into()])
}

/// The visual and collision elements of one link.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct LinkGeometry {
    /// The index of the link's frame in [`Model::frames`](super::Model::frames); every pose
    /// of the elements is in this frame.
    pub frame: usize,
    /// The link's name (the frame's name).
    pub link: String,
    /// The `<visual>` elements, in file order.
    pub visuals: Vec<Geometry>,
    /// The `<collision>` elements, in file order.
    pub collisions: Vec<Geometry>,
}

impl LinkGeometry {
    /// The elements of the link whose frame is `frame`, called `link`.
    pub fn new(
        frame: usize,
        link: impl Into<String>,
        visuals: Vec<Geometry>,
        collisions: Vec<Geometry>,
    ) -> Self {
        Self {
            frame,
            link: link.into(),
            visuals,
            collisions,
        }
    }

    /// Every element, visuals first.
    pub fn all(&self) -> impl Iterator<Item = &Geometry> {
        self.visuals.iter().chain(&self.collisions)
    }

    /// Every element, visuals first, mutably.
    #[cfg(feature = "meshes")]
    pub(crate) fn all_mut(&mut self) -> impl Iterator<Item = &mut Geometry> {
        self.visuals.iter_mut().chain(self.collisions.iter_mut())
    }
}

/// Why an element cannot be kept: a non-finite origin, a negative or non-finite size.
pub(crate) fn validate(e: &Geometry) -> Result<(), String> {
    let t = &e.origin;
    if !t
        .translation
        .vector
        .iter()
        .chain(t.rotation.matrix().iter())
        .all(|v| v.is_finite())
    {
        return Err("origin is not finite".into());
    }
    let (what, values): (&str, Vec<f64>) = match &e.shape {
        Shape::Box { size } => ("box size", size.to_vec()),
        Shape::Cylinder { radius, length } => {
            ("cylinder radius and length", vec![*radius, *length])
        }
        Shape::Sphere { radius } => ("sphere radius", vec![*radius]),
        Shape::Mesh(m) => ("mesh scale", m.scale.to_vec()),
    };
    if values
        .iter()
        .any(|v| !v.is_finite() || (*v < 0.0 && what != "mesh scale"))
    {
        return Err(format!(
            "{what} {values:?}: must be finite and not negative"
        ));
    }
    if let Some(rgba) = e.material.as_ref().and_then(|m| m.rgba) {
        if rgba.iter().any(|v| !v.is_finite()) {
            return Err(format!("material colour {rgba:?} is not finite"));
        }
    }
    Ok(())
}
