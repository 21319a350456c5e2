//! Environment obstacles, from a TOML scene file (feature `toml`) or built in code.
//!
//! ```toml
//! # Every obstacle is fixed in the world frame. Lengths in metres, angles in radians.
//! [[obstacle]]
//! name = "table"            # unique; names the obstacle in the checker's answers
//! shape = "box"             # "box", "sphere", "cylinder" or "mesh"
//! size = [1.2, 0.8, 0.05]   # box: full edge lengths along x, y, z
//! xyz = [0.6, 0.0, -0.03]   # position of the shape's centre (default 0 0 0)
//! rpy = [0.0, 0.0, 0.0]     # roll, pitch, yaw: R = Rz(yaw)·Ry(pitch)·Rx(roll) (default 0)
//!
//! [[obstacle]]
//! name = "post"
//! shape = "cylinder"        # along its own z axis, centred, as in URDF
//! radius = 0.05
//! length = 1.0
//! xyz = [0.5, 0.5, 0.5]
//!
//! [[obstacle]]
//! name = "ball"
//! shape = "sphere"
//! radius = 0.1
//! xyz = [0.4, -0.3, 0.6]
//!
//! [[obstacle]]
//! name = "fixture"
//! shape = "mesh"
//! file = "fixture.stl"      # STL, COLLADA or OBJ, relative to the scene file's folder
//! scale = [0.001, 0.001, 0.001]   # default 1 1 1
//! ```
//!
//! Unknown keys, a missing size and negative or non-finite numbers are errors naming the
//! file, the line and the obstacle.

#[cfg(feature = "toml")]
use std::path::{Path, PathBuf};

#[cfg(feature = "toml")]
use nalgebra::{Translation3, Vector3};
#[cfg(feature = "toml")]
use serde::Deserialize;

#[cfg(feature = "toml")]
use crate::error::{Error, Result};
use crate::model::Geometry;
#[cfg(feature = "toml")]
use crate::model::{Mesh, Shape};
#[cfg(feature = "toml")]
use crate::spatial::{rpy_to_rotation, Transform};

/// One obstacle of a scene: a shape at a world pose.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Obstacle {
    /// Its unique name.
    pub name: String,
    /// The shape, its `origin` being `world_from_shape`.
    pub geometry: Geometry,
}

/// The obstacles of a scene file, in file order.
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub struct Scene {
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
}

#[cfg(feature = "toml")]
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    #[serde(default)]
    obstacle: Vec<ObstacleEntry>,
}

#[cfg(feature = "toml")]
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleEntry {
    name: String,
    shape: String,
    size: Option<[f64; 3]>,
    radius: Option<f64>,
    length: Option<f64>,
    file: Option<PathBuf>,
    scale: Option<[f64; 3]>,
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

impl Scene {
    /// A scene with no obstacles.
    pub fn new() -> Self {
        Self::default()
    }

    /// The same scene with one more obstacle, `geometry.origin` being its world pose.
    pub fn with_obstacle(mut self, name: impl Into<String>, geometry: Geometry) -> Self {
        self.obstacles.push(Obstacle {
            name: name.into(),
            geometry,
        });
        self
    }

    /// The scene file at `path`.
    #[cfg(feature = "toml")]
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, &path.display().to_string(), path.parent())
    }

    #[cfg(feature = "toml")]
    /// A scene from TOML text; `source_name` names it in errors, mesh files are relative to
    /// `dir` (the current directory when `None`).
    pub fn from_toml_str(text: &str, source_name: &str, dir: Option<&Path>) -> Result<Self> {
        let line_of = |offset: usize| 1 + text[..offset.min(text.len())].matches('\n').count();
        let file: SceneFile = toml::from_str(text).map_err(|e| Error::Parse {
            source_name: source_name.to_string(),
            line: e.span().map(|s| line_of(s.start)),
            message: e.message().to_string(),
        })?;
        let mut obstacles: Vec<Obstacle> = Vec::with_capacity(file.obstacle.len());
        for (k, o) in file.obstacle.into_iter().enumerate() {
            let fail = |message: String| Error::Parse {
                source_name: source_name.to_string(),
                line: obstacle_line(text, k),
                message: format!("obstacle '{}': {message}", o.name),
            };
            if obstacles.iter().any(|p| p.name == o.name) {
                return Err(fail("name used twice".into()));
            }
            let geometry = o.geometry(dir).map_err(fail)?;
            crate::model::geometry::validate(&geometry).map_err(fail)?;
            obstacles.push(Obstacle {
                name: o.name,
                geometry,
            });
        }
        Ok(Self { obstacles })
    }
}

#[cfg(feature = "toml")]
/// The line of the `k`-th `[[obstacle]]` header.
fn obstacle_line(text: &str, k: usize) -> Option<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with("[[obstacle]]"))
        .nth(k)
        .map(|(i, _)| i + 1)
}

#[cfg(feature = "toml")]
impl ObstacleEntry {
    /// The shape at its world pose; `Err` names what is missing or wrong.
    fn geometry(&self, dir: Option<&Path>) -> std::result::Result<Geometry, String> {
        if !self.xyz.iter().chain(&self.rpy).all(|v| v.is_finite()) {
            return Err("xyz and rpy must be finite".into());
        }
        let need = |v: Option<f64>, key: &str| {
            v.filter(|x| x.is_finite() && *x > 0.0)
                .ok_or_else(|| format!("{} needs a positive '{key}'", self.shape))
        };
        let shape = match self.shape.as_str() {
            "box" => Shape::Box {
                size: self
                    .size
                    .filter(|s| s.iter().all(|x| x.is_finite() && *x > 0.0))
                    .ok_or("box needs 'size', three positive edge lengths")?,
            },
            "sphere" => Shape::Sphere {
                radius: need(self.radius, "radius")?,
            },
            "cylinder" => Shape::Cylinder {
                radius: need(self.radius, "radius")?,
                length: need(self.length, "length")?,
            },
            "mesh" => {
                let file = self.file.as_ref().ok_or("mesh needs 'file'")?;
                let path = dir.map_or_else(|| file.clone(), |d| d.join(file));
                let mut mesh =
                    Mesh::new(file.display().to_string(), self.scale.unwrap_or([1.0; 3]));
                mesh.data = Some(std::sync::Arc::new(read_mesh(&path)?));
                mesh.path = Some(path);
                Shape::Mesh(mesh)
            }
            other => {
                return Err(format!(
                    "shape '{other}' is not one of box, sphere, cylinder, mesh"
                ))
            }
        };
        let origin = Transform::from_parts(
            Translation3::from(Vector3::from(self.xyz)),
            rpy_to_rotation(self.rpy[0], self.rpy[1], self.rpy[2]),
        );
        Ok(Geometry::new(origin, shape))
    }
}

/// The triangles of an obstacle's mesh file, by the model's reader (STL, COLLADA, OBJ).
#[cfg(all(feature = "toml", feature = "meshes"))]
fn read_mesh(path: &Path) -> std::result::Result<crate::model::MeshData, String> {
    crate::model::mesh::read_mesh_file(path).map_err(|e| format!("mesh {}: {e}", path.display()))
}

/// Without the `meshes` feature no mesh file is read.
#[cfg(all(feature = "toml", not(feature = "meshes")))]
fn read_mesh(path: &Path) -> std::result::Result<crate::model::MeshData, String> {
    Err(format!(
        "mesh {}: mesh files are read only with the `meshes` feature",
        path.display()
    ))
}
