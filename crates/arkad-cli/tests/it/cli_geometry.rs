//! `arkad info --geometry`, `--package-path`, `--srdf`, `--group`, `--state` (issue 17).

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::common::{arkad, exits_with, json};

fn panda_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/robots/example-robot-data/robots/panda_description")
}

fn panda() -> String {
    panda_dir().join("urdf/panda.urdf").display().to_string()
}

/// A copy of the Panda URDF alone in a scratch folder: no package above it, no SRDF beside it.
fn lonely_panda(name: &str) -> String {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("panda.urdf");
    std::fs::copy(panda_dir().join("urdf/panda.urdf"), &file).unwrap();
    file.display().to_string()
}

const KEYS: [&str; 10] = [
    "type",
    "size",
    "radius",
    "length",
    "uri",
    "path",
    "scale",
    "origin",
    "triangles",
    "aabb",
];

#[test]
fn info_geometry_json_lists_every_element_with_its_mesh() {
    let v = json(&arkad(&["info", &panda(), "--geometry", "--json"]));
    assert_eq!(v["warnings"], Value::Array(vec![]));
    let links = v["links"].as_array().unwrap();
    assert_eq!(links.len(), 11, "links with geometry");
    let mut meshes = 0;
    for l in links {
        assert!(l["name"].is_string());
        for e in l["visuals"]
            .as_array()
            .unwrap()
            .iter()
            .chain(l["collisions"].as_array().unwrap())
        {
            let keys: Vec<&str> = e.as_object().unwrap().keys().map(String::as_str).collect();
            let mut want = KEYS.to_vec();
            want.sort_unstable();
            assert_eq!(keys, want, "{e}");
            assert_eq!(e["origin"].as_array().unwrap().len(), 4);
            let aabb = e["aabb"].as_array().unwrap();
            assert_eq!(aabb.len(), 2);
            match e["type"].as_str().unwrap() {
                "mesh" => {
                    meshes += 1;
                    assert!(e["path"]
                        .as_str()
                        .unwrap()
                        .ends_with(e["uri"].as_str().unwrap().rsplit('/').next().unwrap()));
                    assert!(e["triangles"].as_u64().unwrap() > 10);
                    assert!(e["size"].is_null() && e["radius"].is_null());
                }
                "box" => {
                    assert!(e["size"].is_array() && e["uri"].is_null() && e["triangles"].is_null())
                }
                "sphere" => assert!(e["radius"].is_number() && e["length"].is_null()),
                "cylinder" => assert!(e["radius"].is_number() && e["length"].is_number()),
                other => panic!("type {other}"),
            }
        }
    }
    assert_eq!(meshes, 20);
}

#[test]
fn unresolved_meshes_are_warnings_and_package_path_resolves_them() {
    let file = lonely_panda("lonely_panda");
    let v = json(&arkad(&["info", &file, "--geometry", "--json"]));
    let warnings = v["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 20);
    let w = warnings[0].as_str().unwrap();
    assert!(
        w.starts_with("link 'panda_link0': mesh 'package://example-robot-data/")
            && w.contains("tried: "),
        "{w}"
    );
    assert!(v["links"][0]["visuals"][0]["path"].is_null());
    // Kinematics still load.
    json(&arkad(&[
        "fk",
        &file,
        "--ee",
        "panda_link8",
        "--q",
        "0,0,0,0,0,0,0",
        "--json",
    ]));
    // The package is the folder two levels above panda_description.
    let erd = panda_dir().join("../..").canonicalize().unwrap();
    let pair = format!("example-robot-data={}", erd.display());
    let v = json(&arkad(&[
        "info",
        &file,
        "--geometry",
        "--json",
        "--package-path",
        &pair,
    ]));
    assert_eq!(v["warnings"], Value::Array(vec![]));
    assert!(v["links"][0]["visuals"][0]["path"]
        .as_str()
        .unwrap()
        .starts_with(&erd.display().to_string()));
    let e = exits_with(
        &arkad(&["info", &file, "--geometry", "--package-path", "nodir"]),
        2,
    );
    assert!(
        e.contains("--package-path") && e.contains("NAME=DIR"),
        "{e}"
    );
}

#[test]
fn srdf_is_found_beside_the_package_and_listed() {
    let v = json(&arkad(&[
        "info",
        &panda(),
        "--ee",
        "panda_hand_tcp",
        "--json",
    ]));
    let s = &v["srdf"];
    assert!(s["source"].as_str().unwrap().ends_with("srdf/panda.srdf"));
    let groups: Vec<&str> = s["groups"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["name"].as_str().unwrap())
        .collect();
    assert_eq!(groups, ["arm", "hand", "arm_and_hand"]);
    assert_eq!(s["group_states"][0]["name"], "default");
    assert_eq!(s["end_effectors"][0]["parent_link"], "panda_hand_tcp");
    assert_eq!(s["disabled_collisions"].as_array().unwrap().len(), 35);
    // The lonely copy has none, unless given.
    let file = lonely_panda("lonely_panda_srdf");
    let v = json(&arkad(&["info", &file, "--ee", "panda_link8", "--json"]));
    assert!(v["srdf"].is_null());
    let srdf = panda_dir().join("srdf/panda.srdf").display().to_string();
    let v = json(&arkad(&[
        "info",
        &file,
        "--ee",
        "panda_link8",
        "--json",
        "--srdf",
        &srdf,
    ]));
    assert_eq!(
        v["srdf"]["disabled_collisions"].as_array().unwrap().len(),
        35
    );
}

#[test]
fn group_and_state_stand_for_ee_and_q() {
    let by_group = json(&arkad(&[
        "fk",
        &panda(),
        "--group",
        "arm",
        "--state",
        "default",
        "--json",
    ]));
    let q = "0,-0.785398,0,-2.35619,0,1.5707,0.785398";
    let by_ee = json(&arkad(&[
        "fk",
        &panda(),
        "--ee",
        "panda_link7",
        "--q",
        q,
        "--json",
    ]));
    assert_eq!(by_group, by_ee);
    let e = exits_with(
        &arkad(&["fk", &panda(), "--group", "legs", "--state", "default"]),
        2,
    );
    assert!(e.contains("legs") && e.contains("arm_and_hand"), "{e}");
    let e = exits_with(
        &arkad(&["fk", &panda(), "--group", "arm", "--state", "home"]),
        2,
    );
    assert!(e.contains("home") && e.contains("default"), "{e}");
    // Dynamics take --state too.
    json(&arkad(&[
        "dynamics",
        &panda(),
        "--group",
        "arm",
        "--state",
        "default",
        "--json",
    ]));
}

#[test]
fn a_bad_srdf_is_a_file_line_error() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_srdf");
    std::fs::create_dir_all(&dir).unwrap();
    let srdf = dir.join("bad.srdf");
    std::fs::write(
        &srdf,
        "<robot name=\"panda\">\n<group name=\"arm\">\n<chain base_link=\"panda_link0\" tip_link=\"panda_link99\"/>\n</group>\n</robot>\n",
    )
    .unwrap();
    let e = exits_with(
        &arkad(&[
            "info",
            &panda(),
            "--ee",
            "panda_link8",
            "--srdf",
            srdf.to_str().unwrap(),
        ]),
        2,
    );
    assert!(
        e.contains("bad.srdf:3:") && e.contains("panda_link99"),
        "{e}"
    );
}
