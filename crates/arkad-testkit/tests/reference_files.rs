//! Every committed reference file parses with the test kit's loaders, and the loaders' robot
//! lists name exactly the committed files (a new file from `tools/reference/generate.py` must be
//! added to them).

use std::collections::BTreeSet;

use arkad_testkit::{
    data_dir, load_pinocchio_file, load_rtb_file, reference_dir, PINOCCHIO_ROBOTS, RTB_ROBOTS,
};

/// The robot names of `reference_dir()/<prefix><robot>.json`.
fn committed(prefix: &str) -> BTreeSet<String> {
    let dir = reference_dir();
    let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    entries
        .map(|e| {
            e.expect("a directory entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .filter_map(|name| {
            name.strip_prefix(prefix)
                .and_then(|rest| rest.strip_suffix(".json"))
                .map(str::to_owned)
        })
        .collect()
}

#[test]
fn every_pinocchio_file_parses_and_is_listed() {
    let files = committed("pinocchio_");
    let listed: BTreeSet<String> = PINOCCHIO_ROBOTS.iter().map(|r| r.to_string()).collect();
    assert_eq!(files, listed, "pinocchio_*.json files vs PINOCCHIO_ROBOTS");
    for robot in &files {
        let r = load_pinocchio_file(&reference_dir().join(format!("pinocchio_{robot}.json")));
        assert_eq!(&r.robot, robot);
        assert!(
            r.urdf_path().is_file(),
            "{robot}: {}",
            r.urdf_path().display()
        );
        assert!(!r.samples.is_empty(), "{robot}: no samples");
    }
}

#[test]
fn every_rtb_file_parses_and_is_listed() {
    let files = committed("rtb_");
    let listed: BTreeSet<String> = RTB_ROBOTS.iter().map(|r| r.to_string()).collect();
    assert_eq!(files, listed, "rtb_*.json files vs RTB_ROBOTS");
    for robot in &files {
        let r = load_rtb_file(&reference_dir().join(format!("rtb_{robot}.json")));
        assert_eq!(&r.robot, robot);
        assert!(!r.samples.is_empty(), "{robot}: no samples");
    }
}

#[test]
fn the_collision_file_parses_and_names_vendored_files() {
    let path = reference_dir().join("collision_panda.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let v: serde_json::Value = serde_json::from_str(&text).expect("collision_panda.json parses");
    // Its paths are relative to shared/robots, vendored as tests/data/robots.
    let robots = data_dir().join("robots");
    for key in ["urdf", "srdf"] {
        let rel = v[key].as_str().unwrap_or_else(|| panic!("no {key} field"));
        assert!(
            robots.join(rel).is_file(),
            "{key}: {rel} not in {}",
            robots.display()
        );
    }
    assert!(v["samples"].as_array().is_some_and(|s| !s.is_empty()));
}
