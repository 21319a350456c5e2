//! The model's collision elements as parry shapes, and the conversions at the boundary
//! between arkad's nalgebra poses and parry's glam ones.
//!
//! parry's cylinder lies along its local y axis, URDF's along z: a cylinder's shape pose is
//! the element's origin followed by a quarter turn about x, which carries y onto z.

use nalgebra::{Point3, UnitQuaternion};
use parry3d_f64::math::{Pose, Rot3, Vector};
use parry3d_f64::shape::SharedShape;

use crate::model::{Geometry, Shape};
use crate::spatial::Transform;

/// How the checker represents a mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum MeshMode {
    /// The mesh's own triangles in a bounding-volume hierarchy, tested as a surface (coal's
    /// representation, the reference's).
    #[default]
    Exact,
    /// The convex hull of the mesh's vertices: a solid containing the mesh, so it never
    /// reports more distance and never misses a collision, at the cost of false alarms where
    /// the mesh is concave.
    ConvexHull,
}

impl MeshMode {
    /// The name used on the command line and in JSON: `"exact"` or `"hull"`.
    pub fn name(self) -> &'static str {
        match self {
            MeshMode::Exact => "exact",
            MeshMode::ConvexHull => "hull",
        }
    }
}

/// `pose` (nalgebra) as a parry pose.
pub(crate) fn to_pose(pose: &Transform) -> Pose {
    let q = UnitQuaternion::from_rotation_matrix(&pose.rotation);
    let t = pose.translation.vector;
    Pose::from_parts(
        Vector::new(t.x, t.y, t.z),
        Rot3::from_xyzw(q.i, q.j, q.k, q.w).normalize(),
    )
}

/// A parry point as nalgebra's.
pub(crate) fn to_point(v: Vector) -> Point3<f64> {
    Point3::new(v.x, v.y, v.z)
}

/// The parry shape of one collision element and its pose in the link frame; `Err` says why
/// the element cannot be used (a mesh that was not read, a degenerate hull).
pub(crate) fn element_shape(e: &Geometry, mode: MeshMode) -> Result<(SharedShape, Pose), String> {
    let origin = to_pose(&e.origin);
    let shape = match &e.shape {
        Shape::Box { size } => box_shape(size)?,
        Shape::Sphere { radius } => SharedShape::ball(*radius),
        Shape::Cylinder { radius, length } => {
            let y_to_z = Pose::from_rotation(Rot3::from_rotation_x(std::f64::consts::FRAC_PI_2));
            return Ok((
                SharedShape::cylinder(length / 2.0, *radius),
                origin * y_to_z,
            ));
        }
        Shape::Mesh(m) => {
            let (vertices, triangles) = mesh_triangles(m)?;
            mesh_shape(vertices, triangles, mode)?
        }
    };
    Ok((shape, origin))
}

/// A box as the convex polyhedron of its corners rather than parry's `Cuboid`: parry's
/// cuboid–triangle closest points come from separating axes, which are exact for face
/// contacts only (1.7e-5 m off on a panda finger against its base mesh), whereas a polyhedron
/// goes through GJK, exact to its 1e-15 tolerance.
fn box_shape(size: &[f64; 3]) -> Result<SharedShape, String> {
    let h = size.map(|s| s / 2.0);
    let corners: Vec<Vector> = (0..8)
        .map(|k| {
            let sign = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
            Vector::new(sign(1) * h[0], sign(2) * h[1], sign(4) * h[2])
        })
        .collect();
    SharedShape::convex_hull(&corners).ok_or_else(|| format!("box {size:?} is flat"))
}

/// A parry shape from vertices (already scaled) and triangles.
pub(crate) fn mesh_shape(
    vertices: Vec<Vector>,
    triangles: Vec<[u32; 3]>,
    mode: MeshMode,
) -> Result<SharedShape, String> {
    if triangles.is_empty() {
        return Err("mesh has no triangles".into());
    }
    match mode {
        MeshMode::Exact => SharedShape::trimesh(vertices, triangles).map_err(|e| format!("{e}")),
        MeshMode::ConvexHull => SharedShape::convex_hull(&vertices)
            .ok_or_else(|| "mesh has no 3-D convex hull (flat or degenerate)".into()),
    }
}

/// The mesh's scaled vertices and triangles, from the triangles the model read
/// ([`Model::with_meshes`](crate::Model::with_meshes); a scene reads its own).
fn mesh_triangles(m: &crate::model::Mesh) -> Result<(Vec<Vector>, Vec<[u32; 3]>), String> {
    let data = m.data.as_ref().ok_or_else(|| {
        format!(
            "mesh '{}' was not read (load the model with its meshes)",
            m.uri
        )
    })?;
    let s = m.scale;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for part in &data.parts {
        let base = vertices.len() as u32;
        vertices.extend(
            part.vertices
                .iter()
                .map(|v| Vector::new(v[0] * s[0], v[1] * s[1], v[2] * s[2])),
        );
        triangles.extend(part.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    Ok((vertices, triangles))
}
