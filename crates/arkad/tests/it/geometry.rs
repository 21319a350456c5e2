//! Link geometry (issue 17): URDF `<visual>`/`<collision>` on the model, through reduction
//! and both exports; URI resolution; mesh files.

use std::path::{Path, PathBuf};

use arkad::model::mesh::{read_mesh_bytes, read_mesh_file, MeshFormat};
use arkad::model::toml::{from_toml_str, to_toml_string};
use arkad::model::urdf::{from_urdf_file, from_urdf_str, to_urdf_string};
use arkad::model::{Geometry, LinkGeometry, PackageResolver, Shape};
use arkad::Model;
use arkad_testkit::paths::data_dir;

/// A URDF with every primitive, a mesh, named and inline materials, and a fixed child link.
const PRIMITIVES: &str = r#"<robot name="shapes">
  <material name="blue"><color rgba="0 0 1 1"/></material>
  <link name="base">
    <visual name="plate"><origin xyz="0 0 0.05"/><geometry><box size="0.4 0.2 0.1"/></geometry>
      <material name="blue"/></visual>
    <collision><geometry><box size="0.4 0.2 0.1"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><origin xyz="0 0 0.25" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.5"/></geometry>
      <material name="red"><color rgba="1 0 0 0.5"/></material></visual>
    <collision><origin xyz="0 0 0.5"/><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <link name="tip">
    <visual><geometry><mesh filename="package://shapes_pkg/tetra.stl" scale="2 2 2"/></geometry></visual>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="tip_fixed" type="fixed"><parent link="arm"/><child link="tip"/><origin xyz="0 0 0.5"/></joint>
</robot>"#;

fn shapes() -> Model {
    from_urdf_str(PRIMITIVES, "shapes.urdf").unwrap()
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// Equal geometry up to `tol` on every number (origins, sizes, colours), same URIs and names.
fn assert_same_geometry(a: &Model, b: &Model, tol: f64) {
    let (ga, gb) = (a.geometry(), b.geometry());
    assert_eq!(ga.len(), gb.len(), "links with geometry");
    for la in ga {
        let lb = b
            .link_geometry(&la.link)
            .unwrap_or_else(|| panic!("{} lost", la.link));
        for (ea, eb) in [(&la.visuals, &lb.visuals), (&la.collisions, &lb.collisions)] {
            assert_eq!(ea.len(), eb.len(), "{}", la.link);
            for (x, y) in ea.iter().zip(eb) {
                same_element(x, y, tol, &la.link);
            }
        }
    }
}

fn same_element(x: &Geometry, y: &Geometry, tol: f64, link: &str) {
    let ox = x.origin.to_homogeneous();
    let oy = y.origin.to_homogeneous();
    assert!((ox - oy).abs().max() <= tol, "{link}: origin {ox} vs {oy}");
    assert_eq!(x.name, y.name, "{link}");
    assert_eq!(x.shape.kind(), y.shape.kind(), "{link}");
    match (&x.shape, &y.shape) {
        (Shape::Mesh(m), Shape::Mesh(n)) => {
            assert_eq!(m.uri, n.uri);
            assert!(close(&m.scale, &n.scale, tol));
        }
        (p, q) => assert_eq!(p, q, "{link}"),
    }
    assert_eq!(
        x.material.as_ref().map(|m| (&m.name, m.rgba)),
        y.material.as_ref().map(|m| (&m.name, m.rgba)),
        "{link}"
    );
}

#[test]
fn urdf_geometry_is_read_with_materials_resolved() {
    let m = shapes();
    let base = m.link_geometry("base").unwrap();
    assert_eq!(base.frame, 0);
    assert_eq!(base.visuals.len(), 1);
    let plate = &base.visuals[0];
    assert_eq!(plate.name.as_deref(), Some("plate"));
    assert_eq!(
        plate.shape,
        Shape::Box {
            size: [0.4, 0.2, 0.1]
        }
    );
    // The visual names "blue" only: the robot-level material gives its colour.
    let mat = plate.material.as_ref().unwrap();
    assert_eq!(mat.name.as_deref(), Some("blue"));
    assert_eq!(mat.rgba, Some([0.0, 0.0, 1.0, 1.0]));
    assert_eq!(plate.aabb().unwrap(), [[-0.2, -0.1, 0.0], [0.2, 0.1, 0.1]]);
    let arm = m.link_geometry("arm").unwrap();
    assert_eq!(
        arm.visuals[0].material.as_ref().unwrap().rgba,
        Some([1.0, 0.0, 0.0, 0.5])
    );
    // The cylinder lies along y after rpy (π/2, 0, 0): radius in x and z, half length in y.
    let [lo, hi] = arm.visuals[0].aabb().unwrap();
    assert!(close(&lo, &[-0.05, -0.25, 0.2], 1e-12), "{lo:?}");
    assert!(close(&hi, &[0.05, 0.25, 0.3], 1e-12), "{hi:?}");
    assert_eq!(arm.collisions[0].shape, Shape::Sphere { radius: 0.07 });
    let tip = m.link_geometry("tip").unwrap();
    let mesh = tip.visuals[0].shape.mesh().unwrap();
    assert_eq!(mesh.uri, "package://shapes_pkg/tetra.stl");
    assert_eq!(mesh.scale, [2.0; 3]);
    assert!(mesh.path.is_none() && mesh.data.is_none());
    // The tip link rides on the arm's body through the fixed joint; its frame is its own.
    assert_eq!(m.frames()[tip.frame].name, "tip");
}

#[test]
fn malformed_geometry_is_a_file_line_error() {
    for (bad, needle) in [
        (
            r#"<box size="0.4 0.2 0.1"/>"#,
            r#"<box size="0.4 abc 0.1"/>"#,
        ),
        (r#"<sphere radius="0.07"/>"#, r#"<sphere radius="-1"/>"#),
        (
            r#"<cylinder radius="0.05" length="0.5"/>"#,
            r#"<cylinder radius="0.05"/>"#,
        ),
        (r#"<color rgba="1 0 0 0.5"/>"#, r#"<color rgba="1 0 0"/>"#),
    ] {
        let text = PRIMITIVES.replacen(bad, needle, 1);
        let e = from_urdf_str(&text, "shapes.urdf").unwrap_err().to_string();
        let line = text.lines().position(|l| l.contains(needle)).unwrap() + 1;
        assert!(
            e.starts_with(&format!("shapes.urdf:{line}:")),
            "{needle}: {e}"
        );
        assert!(e.contains("link '"), "{e}");
    }
}

#[test]
fn geometry_survives_urdf_and_toml_export() {
    let panda =
        data_dir().join("robots/example-robot-data/robots/panda_description/urdf/panda.urdf");
    for model in [shapes(), from_urdf_file(&panda).unwrap()] {
        let urdf = from_urdf_str(&to_urdf_string(&model), "export.urdf").unwrap();
        assert_same_geometry(&model, &urdf, 1e-12);
        let toml = from_toml_str(&to_toml_string(&model), "export.toml").unwrap();
        assert_same_geometry(&model, &toml, 1e-12);
        // And once more: the exports are fixed points.
        let again = from_toml_str(&to_toml_string(&toml), "again.toml").unwrap();
        assert_same_geometry(&model, &again, 1e-12);
    }
}

#[test]
fn toml_geometry_errors_name_the_line() {
    let model = shapes();
    let text = to_toml_string(&model).replacen("type = \"sphere\"", "type = \"cone\"", 1);
    let e = from_toml_str(&text, "s.toml").unwrap_err().to_string();
    assert!(
        e.starts_with("s.toml:") && e.contains("'cone' is not box"),
        "{e}"
    );
    let text = to_toml_string(&model).replacen("link = \"arm\"", "link = \"nowhere\"", 1);
    let e = from_toml_str(&text, "s.toml").unwrap_err().to_string();
    assert!(e.contains("link 'nowhere' is not a frame"), "{e}");
}

/// World pose of each element's origin in a model at `q`.
fn world_origins(model: &Model, q: &[f64]) -> Vec<(String, nalgebra::Matrix4<f64>)> {
    let mut data = model.data();
    arkad::kinematics::forward_kinematics(model, &mut data, q).unwrap();
    arkad::kinematics::update_frames(model, &mut data);
    let mut out = Vec::new();
    for g in model.geometry() {
        for e in g.all() {
            let w = data.world_from_frame[g.frame] * e.origin;
            out.push((g.link.clone(), w.to_homogeneous()));
        }
    }
    out
}

#[test]
fn reduction_keeps_locked_bodies_geometry_on_their_carrier() {
    let panda =
        data_dir().join("robots/example-robot-data/robots/panda_description/urdf/panda.urdf");
    let full = from_urdf_file(&panda).unwrap();
    let q_full: Vec<f64> = (0..full.nq())
        .map(|k| 0.1 * (k as f64 + 1.0) - 0.3)
        .collect();
    let chain = full.reduced_to_chain("panda_link8", Some(&q_full)).unwrap();
    assert!(chain.nq() < full.nq());
    // The finger bodies are locked; their visuals now ride on link 7's body, where the
    // locked finger values put them.
    let finger = chain.link_geometry("panda_leftfinger").unwrap();
    assert_eq!(
        chain.frames()[finger.frame].parent,
        Some(chain.joint_index("panda_joint7").unwrap())
    );
    let q_chain: Vec<f64> = (0..chain.nq()).map(|k| q_full[k]).collect();
    let a = world_origins(&full, &q_full);
    let b = world_origins(&chain, &q_chain);
    assert_eq!(a.len(), b.len());
    for ((la, ma), (lb, mb)) in a.iter().zip(&b) {
        assert_eq!(la, lb);
        assert!((ma - mb).abs().max() < 1e-12, "{la}");
    }
}

/// A scratch directory under the target folder, emptied first.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn touch(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

#[test]
fn package_uris_resolve_in_the_documented_order() {
    let root = scratch("package_order");
    let explicit = root.join("explicit/pkg");
    let env = root.join("env/pkg");
    let ros = root.join("ros/some_folder");
    let ament = root.join("ament");
    let desc = root.join("ws/pkg/urdf/robot.urdf");
    for d in [
        &explicit,
        &env,
        &ros,
        &ament.join("share/pkg"),
        &root.join("ws/pkg"),
    ] {
        touch(&d.join("m.stl"), "solid x\nendsolid x\n");
    }
    touch(
        &ros.join("package.xml"),
        "<package><name>pkg</name></package>",
    );
    touch(&desc, "<robot/>");
    let all = PackageResolver::from_variables(
        Some(&format!("other=/nowhere:pkg={}", env.display())),
        Some(root.join("ros").to_str().unwrap()),
        Some(ament.to_str().unwrap()),
    )
    .unwrap()
    .with_package("pkg", &explicit)
    .with_description_file(&desc);
    assert_eq!(
        all.resolve("package://pkg/m.stl").unwrap(),
        explicit.join("m.stl")
    );
    assert_eq!(all.find_package("pkg").unwrap(), explicit);
    std::fs::remove_file(explicit.join("m.stl")).unwrap();
    assert_eq!(
        all.resolve("package://pkg/m.stl").unwrap(),
        env.join("m.stl")
    );
    std::fs::remove_file(env.join("m.stl")).unwrap();
    assert_eq!(
        all.resolve("package://pkg/m.stl").unwrap(),
        ros.join("m.stl")
    );
    std::fs::remove_file(ros.join("m.stl")).unwrap();
    assert_eq!(
        all.resolve("package://pkg/m.stl").unwrap(),
        ament.join("share/pkg/m.stl")
    );
    std::fs::remove_file(ament.join("share/pkg/m.stl")).unwrap();
    // Last: a directory named after the package above the description file.
    assert_eq!(
        all.resolve("package://pkg/m.stl").unwrap(),
        root.join("ws/pkg/m.stl")
    );
    std::fs::remove_file(root.join("ws/pkg/m.stl")).unwrap();
    let u = all.resolve("package://pkg/m.stl").unwrap_err();
    for p in [
        &explicit,
        &env,
        &ros,
        &ament.join("share/pkg"),
        &root.join("ws/pkg"),
    ] {
        assert!(
            u.tried.contains(&p.join("m.stl")),
            "{p:?} not in {:?}",
            u.tried
        );
    }
    // file:// and relative paths are against the description file's directory.
    touch(&root.join("ws/pkg/urdf/near.stl"), "solid x\nendsolid x\n");
    assert_eq!(
        all.resolve("near.stl").unwrap(),
        root.join("ws/pkg/urdf/near.stl")
    );
    assert_eq!(
        all.resolve("file://near.stl").unwrap(),
        root.join("ws/pkg/urdf/near.stl")
    );
    let abs = root.join("ws/pkg/urdf/near.stl");
    assert_eq!(
        all.resolve(&format!("file://{}", abs.display())).unwrap(),
        abs
    );
    let e = PackageResolver::from_variables(Some("no_equals_sign"), None, None).unwrap_err();
    assert!(e.to_string().contains("ARKAD_PACKAGE_PATH"), "{e}");
}

#[test]
fn mesh_formats_read_to_the_same_tetrahedron() {
    let dir = data_dir().join("meshes");
    for f in ["tetra_binary.stl", "tetra_ascii.stl", "tetra.obj"] {
        let d = read_mesh_file(&dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_eq!(d.triangle_count(), 4, "{f}");
        let pts: Vec<[f64; 3]> = d
            .parts
            .iter()
            .flat_map(|p| p.vertices.iter().copied())
            .collect();
        for v in [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]] {
            assert!(pts.iter().any(|p| close(p, &v, 1e-6)), "{f}: {v:?} missing");
        }
    }
}

#[test]
fn collada_units_node_transforms_and_up_axis_are_applied() {
    let dir = data_dir().join("meshes");
    // Vertices (0,0,0), (100,0,0), (0,100,0) cm under a node translated by (0,10,0) cm.
    let z = read_mesh_file(&dir.join("triangle_z_up.dae")).unwrap();
    let y = read_mesh_file(&dir.join("triangle_y_up.dae")).unwrap();
    let sorted = |d: &arkad::model::MeshData| {
        let mut v = d.parts[0].vertices.clone();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v
    };
    let expect_z = [[0.0, 0.1, 0.0], [0.0, 1.1, 0.0], [1.0, 0.1, 0.0]];
    for (p, e) in sorted(&z).iter().zip(&expect_z) {
        assert!(close(p, e, 1e-6), "Z_UP {p:?} vs {e:?}");
    }
    // Y up: the file's y is arkad's z, its z arkad's −y.
    let expect_y = [[0.0, 0.0, 0.1], [0.0, 0.0, 1.1], [1.0, 0.0, 0.1]];
    for (p, e) in sorted(&y).iter().zip(&expect_y) {
        assert!(close(p, e, 1e-6), "Y_UP {p:?} vs {e:?}");
    }
    // The file's own material colour is kept for the viewer.
    assert_eq!(z.parts[0].color, Some([1.0, 0.0, 0.0, 1.0]));
}

#[test]
fn corrupt_meshes_are_errors_not_panics() {
    let dir = data_dir().join("meshes");
    for f in ["corrupt.stl", "corrupt.dae"] {
        assert!(read_mesh_file(&dir.join(f)).is_err(), "{f}");
    }
    for bytes in [
        &b""[..],
        b"solid",
        b"<COLLADA>",
        b"v 1 2\nf 1 2 9\n",
        &[0xff; 90],
    ] {
        for format in [MeshFormat::Stl, MeshFormat::Collada, MeshFormat::Obj] {
            // Any outcome but a panic: the reader's panics are caught.
            let _ = read_mesh_bytes(bytes, format, None);
        }
    }
    let e = read_mesh_file(&dir.join("missing.ply")).unwrap_err();
    assert!(e.contains("unsupported mesh format"), "{e}");
}

#[test]
fn panda_loads_every_mesh_and_unresolved_ones_are_warnings() {
    let panda =
        data_dir().join("robots/example-robot-data/robots/panda_description/urdf/panda.urdf");
    let model = from_urdf_file(&panda).unwrap();
    let resolver = PackageResolver::new().with_description_file(&panda);
    let (loaded, report) = model.clone().with_meshes(&resolver);
    assert!(report.warnings.is_empty(), "{:?}", report.warnings);
    let meshes: Vec<&Geometry> = loaded
        .geometry()
        .iter()
        .flat_map(LinkGeometry::all)
        .filter(|g| g.shape.mesh().is_some())
        .collect();
    // A visual and a collision mesh for each of the 10 links with meshes (the fingers' collision
    // shapes are primitives but one visual each; 20 `<mesh>` elements in all).
    assert_eq!(meshes.len(), 20);
    assert_eq!(report.loaded, meshes.len());
    for g in &meshes {
        assert!(g.triangle_count().unwrap() > 10);
        let [lo, hi] = g.aabb().unwrap();
        // Each Panda part is a few decimetres across, in metres.
        assert!(
            (0..3).all(|i| hi[i] - lo[i] > 0.01 && hi[i] - lo[i] < 0.5),
            "{lo:?} {hi:?}"
        );
    }
    // The DAE visuals carry their own colours.
    let link1 = loaded.link_geometry("panda_link1").unwrap();
    let data = link1.visuals[0]
        .shape
        .mesh()
        .unwrap()
        .data
        .as_ref()
        .unwrap();
    assert!(data.parts.iter().any(|p| p.color.is_some()));
    // Without the package directory above it, every mesh is a warning naming link and paths.
    let (_, report) = model.with_meshes(&PackageResolver::new());
    assert_eq!(report.loaded, 0);
    assert!(
        report
            .warnings
            .iter()
            .any(|w| w.starts_with("link 'panda_link0': mesh 'package://example-robot-data/")),
        "{:?}",
        report.warnings
    );
    // A corrupt file is a warning with the file and the reason.
    let text = PRIMITIVES.replace("package://shapes_pkg/tetra.stl", "corrupt.stl");
    let m = from_urdf_str(&text, "shapes.urdf").unwrap();
    let r = PackageResolver::new().with_description_file(data_dir().join("meshes/shapes.urdf"));
    let (m, report) = m.with_meshes(&r);
    assert_eq!(report.warnings.len(), 1, "{:?}", report.warnings);
    assert!(
        report.warnings[0].starts_with("link 'tip': mesh ")
            && report.warnings[0].contains("corrupt.stl: "),
        "{:?}",
        report.warnings
    );
    assert!(m.link_geometry("tip").unwrap().visuals[0]
        .shape
        .mesh()
        .unwrap()
        .path
        .is_some());
    // The scaled tetrahedron: scale 2 applies before the origin.
    let text = PRIMITIVES.replace("package://shapes_pkg/tetra.stl", "tetra_ascii.stl");
    let (m, _) = from_urdf_str(&text, "shapes.urdf").unwrap().with_meshes(&r);
    let aabb = m.link_geometry("tip").unwrap().visuals[0].aabb().unwrap();
    assert!(close(&aabb[1], &[2.0, 4.0, 6.0], 1e-6), "{aabb:?}");
}
