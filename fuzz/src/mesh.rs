//! The mesh readers of link geometry (issue 17): STL, COLLADA and OBJ bytes through
//! `model::mesh::read_mesh_bytes`.

use arkad::model::mesh::{read_mesh_bytes, MeshFormat};

/// One selector byte (its value modulo 3: STL, COLLADA, OBJ), then the file's bytes. A mesh
/// that reads has at least one triangle, every index within its part's vertices and every
/// coordinate finite: what the viewer and the collision checks rely on. A panic of the
/// underlying reader is caught by `read_mesh_bytes` and comes back as an error (under
/// libFuzzer, whose panic hook aborts, it still shows as a crash: an upstream bug to report).
pub fn mesh(data: &[u8]) {
    let Some((&selector, bytes)) = data.split_first() else {
        return;
    };
    let format = match selector % 3 {
        0 => MeshFormat::Stl,
        1 => MeshFormat::Collada,
        _ => MeshFormat::Obj,
    };
    let Ok(mesh) = read_mesh_bytes(bytes, format, None) else {
        return;
    };
    assert!(mesh.triangle_count() > 0, "an accepted mesh has triangles");
    for part in &mesh.parts {
        let n = part.vertices.len();
        for t in &part.triangles {
            assert!(
                t.iter().all(|&i| (i as usize) < n),
                "index beyond {n} vertices: {t:?}"
            );
        }
        for v in &part.vertices {
            crate::assert_finite("mesh vertex", v);
        }
    }
}
