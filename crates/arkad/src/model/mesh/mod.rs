//! Reading the mesh files that link geometry names: STL (binary and ASCII), COLLADA `.dae`
//! and Wavefront OBJ, through the `mesh-loader` crate, into [`MeshData`] in metres with Z up.
//!
//! `mesh-loader` applies COLLADA's node transforms, but neither `<up_axis>` nor, correctly,
//! `<unit meter>` (it leaves node translations unscaled): `collada.rs` applies both; it may panic on malformed input, so each call runs under
//! [`std::panic::catch_unwind`] and a panic becomes an error like any other. Every index is
//! checked against the vertex count and every coordinate for finiteness before the data is
//! kept, so what a reader returns is safe to draw or test. [`Model::with_meshes`] resolves
//! and reads every mesh of a model and reports what it could not, as warnings.

mod collada;

use std::collections::HashMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::{MeshData, MeshPart, Model, PackageResolver, Shape};

/// The mesh formats arkad reads, told apart by the file extension (case-insensitive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum MeshFormat {
    /// STL, binary or ASCII.
    Stl,
    /// COLLADA (`.dae`).
    Collada,
    /// Wavefront OBJ (materials from its `.mtl` files when they are beside it).
    Obj,
}

impl MeshFormat {
    /// The format of a file named `path`; `None` for another extension.
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "stl" => Some(Self::Stl),
            "dae" => Some(Self::Collada),
            "obj" => Some(Self::Obj),
            _ => None,
        }
    }
}

/// Reads a mesh file; the error says why in one line (without the path, which the caller
/// names).
pub fn read_mesh_file(path: &Path) -> Result<MeshData, String> {
    let format = MeshFormat::from_path(path)
        .ok_or_else(|| "unsupported mesh format (arkad reads .stl, .dae and .obj)".to_string())?;
    let bytes = std::fs::read(path).map_err(|e| e.to_string())?;
    read_mesh_bytes(&bytes, format, Some(path))
}

/// Reads mesh `bytes` of `format`; `path` (if any) is where an OBJ's `.mtl` files are
/// looked for. Never panics: a panic of the reader is caught and returned as an error.
pub fn read_mesh_bytes(
    bytes: &[u8],
    format: MeshFormat,
    path: Option<&Path>,
) -> Result<MeshData, String> {
    let name = path.map_or_else(
        || {
            PathBuf::from(match format {
                MeshFormat::Stl => "mesh.stl",
                MeshFormat::Collada => "mesh.dae",
                MeshFormat::Obj => "mesh.obj",
            })
        },
        Path::to_path_buf,
    );
    let (unit, patched) = match format {
        MeshFormat::Collada => collada::unit(bytes)?,
        _ => (1.0, None),
    };
    let loader = mesh_loader::Loader::default().stl_parse_color(false);
    let scene = catch_unwind(AssertUnwindSafe(|| match format {
        MeshFormat::Stl => loader.load_stl_from_slice(bytes, &name),
        MeshFormat::Collada => {
            loader.load_collada_from_slice(patched.as_deref().unwrap_or(bytes), &name)
        }
        // Only the .mtl files beside the OBJ are read, never arbitrary paths.
        MeshFormat::Obj => loader.load_obj_from_slice(bytes, &name),
    }))
    .map_err(|panic| {
        format!(
            "the mesh reader failed on malformed input ({})",
            panic_message(&*panic)
        )
    })?
    .map_err(|e| e.to_string())?;
    let up = match format {
        MeshFormat::Collada => collada::up_axis(bytes)?,
        _ => collada::UpAxis::Z,
    };
    let mut parts = Vec::with_capacity(scene.meshes.len());
    for (k, m) in scene.meshes.iter().enumerate() {
        let vertices: Vec<[f64; 3]> = m
            .vertices
            .iter()
            .map(|v| up.to_z_up([v[0], v[1], v[2]].map(|c| unit * f64::from(c))))
            .collect();
        if vertices.iter().flatten().any(|v| !v.is_finite()) {
            return Err(format!(
                "part {k} ('{}') has a coordinate that is not finite",
                m.name
            ));
        }
        let color = scene
            .materials
            .get(k)
            .and_then(|mat| mat.color.diffuse)
            .map(|c| c.map(f64::from))
            .filter(|c| c.iter().all(|v| v.is_finite()));
        let part = MeshPart::new(vertices, m.faces.clone(), color).ok_or_else(|| {
            format!(
                "part {k} ('{}') has a triangle index beyond its {} vertices",
                m.name,
                m.vertices.len()
            )
        })?;
        parts.push(part);
    }
    let data = MeshData { parts };
    if data.triangle_count() == 0 {
        return Err("the file holds no triangles".into());
    }
    Ok(data)
}

/// The text of a caught panic, when it is a string.
fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic".into())
}

/// What [`Model::with_meshes`] could not do, one line each.
#[derive(Debug, Clone, Default, PartialEq)]
#[non_exhaustive]
pub struct MeshReport {
    /// Mesh elements read (a file named by several elements counts for each).
    pub loaded: usize,
    /// Warnings: an unresolved URI (naming the link and every path tried), a file that could
    /// not be read (naming the file and why).
    pub warnings: Vec<String>,
}

impl Model {
    /// The same model with every mesh URI resolved by `resolver` and every resolved file read
    /// (each file once, however many elements name it). A URI that does not resolve, or a file
    /// that cannot be read, leaves that mesh without path or data and adds a warning:
    /// kinematics and dynamics never depend on it.
    pub fn with_meshes(self, resolver: &PackageResolver) -> (Model, MeshReport) {
        let mut report = MeshReport::default();
        let mut cache: HashMap<PathBuf, Result<Arc<MeshData>, String>> = HashMap::new();
        let model = self.map_geometry(|g, link| {
            let Shape::Mesh(mesh) = &mut g.shape else {
                return;
            };
            match resolver.resolve(&mesh.uri) {
                Err(u) => {
                    mesh.path = None;
                    mesh.data = None;
                    let tried: Vec<String> =
                        u.tried.iter().map(|p| p.display().to_string()).collect();
                    report.warnings.push(format!(
                        "link '{link}': mesh '{}' not found (tried: {})",
                        mesh.uri,
                        if tried.is_empty() {
                            "no package directory of that name".to_string()
                        } else {
                            tried.join(", ")
                        }
                    ));
                }
                Ok(path) => {
                    let data = cache
                        .entry(path.clone())
                        .or_insert_with(|| read_mesh_file(&path).map(Arc::new))
                        .clone();
                    match data {
                        Ok(d) => {
                            mesh.data = Some(d);
                            report.loaded += 1;
                        }
                        Err(why) => {
                            mesh.data = None;
                            report
                                .warnings
                                .push(format!("link '{link}': mesh {}: {why}", path.display()));
                        }
                    }
                    mesh.path = Some(path);
                }
            }
        });
        (model, report)
    }
}
