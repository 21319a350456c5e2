//! Collision checking against Pinocchio 4.1 + coal 3.0.3 (`tests/data/reference/
//! collision_panda.json`, `README-collision.md`: the 1 mm comparison rule), convex hulls
//! against exact meshes, and the properties of distances and their gradient.

use std::collections::BTreeSet;
use std::path::PathBuf;

use arkad::collision::{CollisionChecker, CollisionOptions, MeshMode, Scene};
use arkad::model::robots::{load_with, LoadOptions};
use arkad::model::{Geometry, Shape};
use arkad::nalgebra::{Rotation3, Translation3, Vector3};
use arkad::spatial::Transform;
use arkad::Model;
use serde_json::Value;

fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data")
}

/// The reference's model: panda.urdf reduced to the chain to panda_hand_tcp, fingers locked
/// at 0 (their geometry rides on joint 7), its meshes read and its SRDF (found beside the
/// package's urdf/ folder) applied.
pub(crate) fn panda() -> Model {
    let mut options = LoadOptions::default();
    options.ee = Some("panda_hand_tcp".into());
    options.read_meshes = true;
    let loaded = load_with(panda_urdf().to_str().unwrap(), &options).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    assert!(loaded.srdf.is_some(), "the panda SRDF is found");
    loaded.model
}

fn panda_urdf() -> PathBuf {
    data_dir().join("robots/example-robot-data/robots/panda_description/urdf/panda.urdf")
}

/// The default options: the model carries its meshes and the SRDF's disabled pairs.
fn panda_options() -> CollisionOptions {
    CollisionOptions::new()
}

pub(crate) fn panda_checker(mode: MeshMode) -> CollisionChecker {
    let mut options = panda_options();
    options.mesh_mode = mode;
    CollisionChecker::new(&panda(), &options).unwrap()
}

fn reference() -> Value {
    let text = std::fs::read_to_string(data_dir().join("reference/collision_panda.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn key(a: &str, b: &str) -> (String, String) {
    if a < b {
        (a.into(), b.into())
    } else {
        (b.into(), a.into())
    }
}

#[test]
fn pairs_follow_pinocchios_rule() {
    let checker = panda_checker(MeshMode::Exact);
    let ours: BTreeSet<_> = (0..checker.pair_count())
        .map(|k| {
            let (a, b) = checker.pair_names(k);
            key(a, b)
        })
        .collect();
    let theirs: BTreeSet<_> = reference()["pairs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| key(p[0].as_str().unwrap(), p[1].as_str().unwrap()))
        .collect();
    assert_eq!(ours, theirs);
}

/// Every decided pair of every sample: free ones free with coal's distance to 1e-6 m,
/// colliding ones colliding; `in_collision` and `colliding_pairs` agree with `distances`.
#[test]
fn matches_coal_on_decided_pairs() {
    let checker = panda_checker(MeshMode::Exact);
    let mut d = checker.data();
    let names: Vec<_> = (0..checker.pair_count())
        .map(|k| {
            let (a, b) = checker.pair_names(k);
            key(a, b)
        })
        .collect();
    let (mut decided_free, mut decided_colliding, mut worst) = (0, 0, 0.0f64);
    for (s, sample) in reference()["samples"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let q = floats(&sample["q"]);
        let ours = checker.distances(&mut d, &q).unwrap().to_vec();
        for p in sample["pairs"].as_array().unwrap() {
            let k = names
                .iter()
                .position(|n| *n == key(p["a"].as_str().unwrap(), p["b"].as_str().unwrap()))
                .unwrap();
            let (collision, distance) = (
                p["collision"].as_bool().unwrap(),
                p["distance"].as_f64().unwrap(),
            );
            let contained = p.get("contained").and_then(Value::as_bool).unwrap_or(false);
            let depth = p["depth"].as_f64().unwrap();
            if !collision && !contained && distance >= 1e-3 {
                decided_free += 1;
                assert!(
                    !ours[k].collision,
                    "sample {s} pair {:?}: free in coal",
                    names[k]
                );
                let err = (ours[k].distance - distance).abs();
                worst = worst.max(err);
                assert!(
                    err <= 1e-6,
                    "sample {s} pair {:?}: {} vs {distance}",
                    names[k],
                    ours[k].distance
                );
                let gap = (ours[k].point_b - ours[k].point_a).norm();
                assert!((gap - ours[k].distance).abs() <= 1e-12);
            }
            if collision && depth >= 1e-3 {
                decided_colliding += 1;
                assert!(
                    ours[k].collision,
                    "sample {s} pair {:?}: colliding in coal",
                    names[k]
                );
                assert!(ours[k].distance <= 0.0);
            }
        }
        let any = ours.iter().any(|p| p.collision);
        assert_eq!(checker.in_collision(&mut d, &q).unwrap(), any, "sample {s}");
        let colliding = checker.colliding_pairs(&mut d, &q).unwrap().to_vec();
        let expected: Vec<usize> = (0..ours.len()).filter(|&k| ours[k].collision).collect();
        assert_eq!(colliding, expected, "sample {s}");
    }
    eprintln!("decided free {decided_free}, decided colliding {decided_colliding}, worst distance error {worst:.3e} m");
    assert!(decided_free > 7000 && decided_colliding >= 70);
}

/// A hull contains its mesh: never more distance, never a missed collision.
#[test]
fn convex_hulls_are_conservative() {
    let exact = panda_checker(MeshMode::Exact);
    let hull = panda_checker(MeshMode::ConvexHull);
    let (mut de, mut dh) = (exact.data(), hull.data());
    for sample in reference()["samples"].as_array().unwrap() {
        let q = floats(&sample["q"]);
        let e = exact.distances(&mut de, &q).unwrap();
        let h = hull.distances(&mut dh, &q).unwrap();
        for (k, (e, h)) in e.iter().zip(h).enumerate() {
            // GJK on the hull converges to 1e-10 or so; the mesh distance is exact.
            assert!(
                h.distance <= e.distance + 1e-9,
                "pair {k}: hull {} > exact {}",
                h.distance,
                e.distance
            );
            assert!(
                !e.collision || h.collision,
                "pair {k}: hull misses a collision"
            );
        }
    }
}

/// Distance does not depend on the order of a pair, and moving the whole world rigidly
/// (joint 1 turns every link above it about the world z axis; the obstacle turns with it)
/// changes no distance between moving parts.
#[test]
fn distances_are_symmetric_and_rigid_invariant() {
    let model = panda();
    let obstacle = |yaw: f64| {
        let origin = Transform::from_parts(
            Translation3::from(
                Rotation3::from_axis_angle(&Vector3::z_axis(), yaw) * Vector3::new(0.45, 0.1, 0.5),
            ),
            Rotation3::from_euler_angles(0.3, -0.2, yaw + 0.5),
        );
        Scene::new().with_obstacle(
            "box",
            Geometry::new(
                origin,
                Shape::Box {
                    size: [0.1, 0.2, 0.15],
                },
            ),
        )
    };
    let checker = |yaw: f64, swap: bool| {
        let mut o = panda_options();
        o.scene = obstacle(yaw);
        let base = CollisionChecker::new(&model, &o).unwrap();
        let mut pairs: Vec<(String, String)> = (0..base.pair_count())
            .map(|k| {
                let (a, b) = base.pair_names(k);
                if swap {
                    (b.into(), a.into())
                } else {
                    (a.into(), b.into())
                }
            })
            .collect();
        pairs.retain(|(a, b)| a != "panda_link0" && b != "panda_link0");
        o.pairs = Some(pairs);
        CollisionChecker::new(&model, &o).unwrap()
    };
    let (c0, c_swapped) = (checker(0.0, false), checker(0.0, true));
    let (mut d0, mut ds) = (c0.data(), c_swapped.data());
    for sample in reference()["samples"].as_array().unwrap().iter().step_by(7) {
        let q = floats(&sample["q"]);
        let a = c0.distances(&mut d0, &q).unwrap().to_vec();
        let b = c_swapped.distances(&mut ds, &q).unwrap();
        for (x, y) in a.iter().zip(b) {
            assert_eq!(x.collision, y.collision);
            // The same two shapes queried the other way round: rounding only.
            assert!(
                (x.distance - y.distance).abs() <= 1e-9,
                "{} vs {}",
                x.distance,
                y.distance
            );
        }
        let yaw = 0.7;
        let turned = checker(yaw, false);
        let mut dt = turned.data();
        let mut qt = q.clone();
        qt[0] += yaw;
        if qt[0] > 2.8973 {
            continue;
        }
        let t = turned.distances(&mut dt, &qt).unwrap();
        for (x, y) in a.iter().zip(t) {
            assert_eq!(x.collision, y.collision);
            assert!(
                (x.distance - y.distance).abs() <= 1e-9,
                "{} vs {}",
                x.distance,
                y.distance
            );
        }
    }
}

/// The gradient of the minimum distance against central differences, on samples whose
/// closest pair is well separated from the next (the minimum is smooth there).
#[test]
fn min_distance_gradient_matches_finite_differences() {
    let checker = panda_checker(MeshMode::Exact);
    let mut d = checker.data();
    let mut checked = 0;
    for sample in reference()["samples"].as_array().unwrap().iter().take(40) {
        let q = floats(&sample["q"]);
        let m = checker.min_distance(&mut d, &q).unwrap();
        let (d0, pair, g) = (m.distance, m.pair, m.gradient.clone());
        let pairs = checker.distances(&mut d, &q).unwrap();
        let second = pairs
            .iter()
            .enumerate()
            .filter(|(k, _)| Some(*k) != pair)
            .map(|(_, p)| p.distance)
            .fold(f64::INFINITY, f64::min);
        if d0 < 1e-2 || second - d0 < 1e-2 {
            continue;
        }
        let h = 1e-6;
        for i in 0..q.len() {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let fp = checker.min_distance(&mut d, &qp).unwrap().distance;
            let fm = checker.min_distance(&mut d, &qm).unwrap().distance;
            let fd = (fp - fm) / (2.0 * h);
            // Central differences on a piecewise-smooth function: O(h²) plus rounding of
            // 1e-16/h; a switch of the closest feature inside ±h would show as O(1).
            assert!((fd - g[i]).abs() <= 1e-6, "joint {i}: fd {fd} vs {}", g[i]);
        }
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} samples checked");
}

#[test]
fn scene_files_are_read_and_checked() {
    let text = r#"
[[obstacle]]
name = "table"
shape = "box"
size = [1.0, 1.0, 0.05]
xyz = [0.6, 0.0, 0.2]

[[obstacle]]
name = "post"
shape = "cylinder"
radius = 0.05
length = 1.0
xyz = [-0.5, 0.5, 0.5]
"#;
    let scene = Scene::from_toml_str(text, "scene.toml", None).unwrap();
    assert_eq!(scene.obstacles.len(), 2);
    let mut o = panda_options();
    o.scene = scene;
    let checker = CollisionChecker::new(&panda(), &o).unwrap();
    let mut d = checker.data();
    // Arm stretched forward and down into the table top at z = 0.2.
    let down = [0.0, 1.2, 0.0, -0.5, 0.0, 1.8, 0.0];
    let hits = checker.colliding_pairs(&mut d, &down).unwrap().to_vec();
    assert!(
        hits.iter().any(|&k| checker.pair_names(k).1 == "table"),
        "{hits:?}"
    );
    let bad = "[[obstacle]]\nname = \"x\"\nshape = \"box\"\nsize = [1, -1, 1]\n";
    let e = Scene::from_toml_str(bad, "s.toml", None)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("s.toml:1: obstacle 'x'"), "{e}");
    let unknown = "[[obstacle]]\nname = \"x\"\nshape = \"box\"\nsize = [1, 1, 1]\ncolour = 3\n";
    let e = Scene::from_toml_str(unknown, "s.toml", None)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("s.toml:5:"), "{e}");
}
