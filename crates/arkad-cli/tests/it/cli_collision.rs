//! `arkad collision`: the issue's JSON, the batch stream, and its errors.

use crate::common::{arkad, arkad_stdin, exits_with, json};

const PANDA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/data/robots/example-robot-data/robots/panda_description/urdf/panda.urdf"
);
/// The SRDF's default state: free, the closest pair a few centimetres apart.
const HOME: &str = "0,-0.785398,0,-2.35619,0,1.5707,0.785398";

#[test]
fn answers_the_issue_json_with_the_srdf_pairs() {
    let v = json(&arkad(&[
        "collision",
        PANDA,
        "--ee",
        "panda_hand_tcp",
        "--q",
        HOME,
        "--json",
    ]));
    assert_eq!(v["in_collision"], false);
    let pairs = v["pairs"].as_array().unwrap();
    // The reference's 20 link pairs (the SRDF beside the URDF was found).
    assert_eq!(pairs.len(), 20);
    let mut min = f64::INFINITY;
    for p in pairs {
        for k in ["a", "b", "collision", "distance", "point_a", "point_b"] {
            assert!(p.get(k).is_some(), "{k} missing in {p}");
        }
        let d = p["distance"].as_f64().unwrap();
        let a: Vec<f64> = p["point_a"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let b: Vec<f64> = p["point_b"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let gap = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
        assert!((gap - d).abs() < 1e-12);
        min = min.min(d);
    }
    assert_eq!(v["min_distance"].as_f64().unwrap(), min);
    assert_eq!(v.as_object().unwrap().len(), 3);
}

#[test]
fn batch_answers_every_line() {
    let input =
        format!("{{\"q\":[{HOME}]}}\n{{\"q\":[1,2]}}\nnot json\n{{\"q\":[0,1.7,0,-3.0,0,0,0]}}\n");
    let out = arkad_stdin(
        &["collision", PANDA, "--ee", "panda_hand_tcp", "--batch"],
        &input,
    );
    assert!(out.status.success());
    let lines: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[0]["in_collision"], false);
    assert!(
        lines[1]["error"].as_str().unwrap().contains("expected 7"),
        "{}",
        lines[1]
    );
    assert!(lines[2]["error"].is_string());
    // Folded onto the base: the hand meets link 0 or 1.
    assert_eq!(lines[3]["in_collision"], true, "{}", lines[3]);
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let e = exits_with(
        &arkad(&["collision", PANDA, "--ee", "panda_hand_tcp", "--q", "1,2"]),
        2,
    );
    assert!(e.contains("--q"), "{e}");
    let e = exits_with(
        &arkad(&[
            "collision",
            PANDA,
            "--ee",
            "panda_hand_tcp",
            "--q",
            HOME,
            "--scene",
            "/nonexistent.toml",
        ]),
        2,
    );
    assert!(e.contains("--scene"), "{e}");
    let e = exits_with(&arkad(&["collision", "puma560", "--q", "0,0,0,0,0,0"]), 2);
    assert!(e.contains("no collision geometry"), "{e}");
}
