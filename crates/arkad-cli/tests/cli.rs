//! The `arkad` binary as scripts use it: exit codes, JSON keys, one line per error.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn arkad(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_arkad"))
        .args(args)
        .output()
        .expect("arkad runs")
}

fn arkad_stdin(args: &[&str], input: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_arkad"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("arkad runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

fn json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn stderr_line(out: &Output) -> String {
    let e = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(
        e.trim_end().lines().count(),
        1,
        "one readable line, got: {e}"
    );
    assert!(
        !e.contains("panicked") && !e.contains("RUST_BACKTRACE"),
        "{e}"
    );
    e
}

#[test]
fn fk_json_has_every_representation() {
    let v = json(&arkad(&[
        "fk",
        "puma560",
        "--q",
        "0,0.7854,-3.1416,0,0.7854,0",
        "--json",
    ]));
    for key in [
        "pose",
        "position",
        "rpy",
        "quaternion_wxyz",
        "axis_angle",
        "warnings",
    ] {
        assert!(v.get(key).is_some(), "missing {key}: {v}");
    }
    assert_eq!(v["pose"].as_array().unwrap().len(), 4);
    assert_eq!(v["axis_angle"]["axis"].as_array().unwrap().len(), 3);
    let x = v["position"][0].as_f64().unwrap();
    assert!((x - 0.596301).abs() < 1e-5, "{x}");
}

#[test]
fn fk_accepts_negative_values_and_degrees() {
    let rad = json(&arkad(&["fk", "ur5", "--q", "-0.5,0.2,0,0,0,0", "--json"]));
    let deg = json(&arkad(&[
        "fk",
        "ur5",
        "--q",
        "-28.64788975654116,11.459155902616464,0,0,0,0",
        "--deg",
        "--json",
    ]));
    for i in 0..3 {
        let (a, b) = (
            rad["position"][i].as_f64().unwrap(),
            deg["position"][i].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 1e-12);
    }
    let (r, d) = (
        rad["rpy"][2].as_f64().unwrap(),
        deg["rpy"][2].as_f64().unwrap(),
    );
    assert!(
        (r.to_degrees() - d).abs() < 1e-9,
        "rpy printed in degrees with --deg"
    );
}

#[test]
fn out_of_limits_is_a_warning_not_an_error() {
    let v = json(&arkad(&["fk", "puma560", "--q", "3,0,0,0,0,0", "--json"]));
    let w = v["warnings"].as_array().unwrap();
    assert_eq!(w.len(), 1);
    assert!(w[0].as_str().unwrap().contains("joint1"));
}

#[test]
fn bad_input_exits_2_with_one_line() {
    for args in [
        vec!["fk", "nosuchrobot", "--q", "0"],
        vec!["fk", "puma560", "--q", "0,0"],
        vec!["fk", "puma560", "--q", "0,0,0,0,0,x"],
        vec!["fk", "puma560", "--ee", "link3", "--q", "0,0,0,0,0,0"],
        vec!["fk", "panda", "--ee", "nosuchframe", "--q", "0,0,0,0,0,0,0"],
        vec!["fk", "/nonexistent/robot.urdf", "--q", "0"],
        vec![
            "fk",
            "puma560",
            "--q",
            "0,0,0,0,0,0",
            "--payload",
            "-1,0,0,0",
        ],
    ] {
        let out = arkad(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let line = stderr_line(&out);
        assert!(line.starts_with("error: "), "{args:?}: {line}");
    }
}

#[test]
fn malformed_urdf_names_the_file_and_line() {
    let dir = std::env::temp_dir().join(format!("arkad-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("broken.urdf");
    std::fs::write(&path, "<robot name=\"r\">\n  <link name=\"a\"/>\n  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/>\n    <child link=\"missing\"/>\n  </joint>\n</robot>\n").unwrap();
    let out = arkad(&["fk", path.to_str().unwrap(), "--q", "0"]);
    assert_eq!(out.status.code(), Some(2));
    let line = stderr_line(&out);
    assert!(line.contains("broken.urdf:"), "{line}");
    assert!(line.contains("missing"), "{line}");
}

#[test]
fn branching_urdf_without_ee_lists_the_leaves() {
    let dir = std::env::temp_dir().join(format!("arkad-cli-tree-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tree.urdf");
    let joint = |name: &str, parent: &str, child: &str| {
        format!("<joint name=\"{name}\" type=\"continuous\"><parent link=\"{parent}\"/><child link=\"{child}\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 0 1\"/></joint>")
    };
    let xml = format!(
        "<robot name=\"tree\"><link name=\"base\"/><link name=\"a\"/><link name=\"left\"/><link name=\"right\"/>{}{}{}</robot>",
        joint("j0", "base", "a"),
        joint("jl", "a", "left"),
        joint("jr", "a", "right")
    );
    std::fs::write(&path, xml).unwrap();
    let p = path.to_str().unwrap();
    let out = arkad(&["fk", p, "--q", "0,0"]);
    assert_eq!(out.status.code(), Some(2));
    let line = stderr_line(&out);
    assert!(line.contains("left") && line.contains("right"), "{line}");
    let v = json(&arkad(&["fk", p, "--ee", "right", "--q", "0,0", "--json"]));
    assert!((v["position"][0].as_f64().unwrap() - 0.2).abs() < 1e-15);
}

#[test]
fn eval_answers_every_line_in_order() {
    let out = arkad_stdin(&["eval", "panda"], "{\"q\":[0,0,0,-1.5,0,1.5,0]}\n{\"q\":[1,2]}\nnot json\n{\"q\":[0,0,0,-1.5,0,1.5,0],\"qd\":[0,0,0,0,0,0,0]}\n");
    assert!(out.status.success());
    let lines: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 4);
    assert_eq!(lines[0]["joint_poses"].as_array().unwrap().len(), 7);
    assert_eq!(lines[0]["ee_pose"].as_array().unwrap().len(), 4);
    assert!(lines[1]["error"]
        .as_str()
        .unwrap()
        .contains("expected 7 values, got 2"));
    assert!(lines[2]["error"].is_string());
    assert_eq!(lines[3]["ee_pose"], lines[0]["ee_pose"]);
}

#[test]
fn info_exports_reload_with_the_same_kinematics() {
    let dir = std::env::temp_dir().join(format!("arkad-cli-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let q = "0.1,-0.4,0.3,-2.0,0.2,1.5,-0.7";
    let original = json(&arkad(&["fk", "panda", "--q", q, "--json"]));
    for (robot, fmt, qq) in [
        ("panda", "toml", q),
        ("panda", "urdf", q),
        ("puma560", "urdf", "0.1,0.2,0.3,0.4,0.5,0.6"),
        ("puma560", "toml", "0.1,0.2,0.3,0.4,0.5,0.6"),
    ] {
        let path = dir.join(format!("{robot}.{fmt}"));
        let out = arkad(&[
            "info",
            robot,
            "--export",
            fmt,
            "--out",
            path.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let a = json(&arkad(&["fk", robot, "--q", qq, "--json"]));
        let b = json(&arkad(&["fk", path.to_str().unwrap(), "--q", qq, "--json"]));
        for i in 0..4 {
            for j in 0..4 {
                let (x, y) = (
                    a["pose"][i][j].as_f64().unwrap(),
                    b["pose"][i][j].as_f64().unwrap(),
                );
                assert!((x - y).abs() < 1e-12, "{robot} via {fmt}: {x} vs {y}");
            }
        }
    }
    assert!(original["pose"].is_array());
}

#[test]
fn robots_and_info_list_the_models() {
    let v = json(&arkad(&["robots", "--json"]));
    let names: Vec<&str> = v["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    for n in [
        "puma560",
        "stanford",
        "panda-mdh",
        "kr5",
        "panda",
        "ur5",
        "iiwa",
        "scara",
        "gantry",
        "planar2r",
        "planar3r",
    ] {
        assert!(names.contains(&n), "{n}");
    }
    let info = json(&arkad(&["info", "panda", "--json"]));
    assert_eq!(info["nq"], 7);
    assert_eq!(info["ee_frame"], "panda_hand_tcp");
    let text = arkad(&["info", "puma560"]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("DH table"));
}

#[test]
fn bench_json_has_the_project_keys() {
    let v = json(&arkad(&[
        "bench",
        "planar2r",
        "--iters",
        "200",
        "--reps",
        "3",
        "--ik-targets",
        "40",
        "--json",
    ]));
    assert_eq!(v["robot"], "planar2r");
    assert!(v["ns_per_call"]["fk"].as_f64().unwrap() > 0.0);
    assert!(v["ns_per_call"]["ik_analytic"].as_f64().unwrap() > 0.0);
    let ik = v["ik"].as_array().unwrap();
    assert_eq!(ik[0]["method"], "dls");
    assert_eq!(ik[1]["method"], "analytic");
    for s in ik {
        assert_eq!(s["targets"], 40);
        for key in ["solve_rate", "mean_us", "median_us", "p99_us"] {
            assert!(s[key].as_f64().is_some(), "{key}");
        }
    }
}

#[test]
fn ik_prints_every_puma_solution_and_exits_3_without_one() {
    let v = json(&arkad(&[
        "ik",
        "puma560",
        "--pose",
        "0.5,0.2,0.6,0,3.0,0",
        "--all",
        "--json",
    ]));
    assert_eq!(v["status"], "converged");
    for key in ["q", "residual_pos", "residual_rot", "iterations", "time_us"] {
        assert!(!v[key].is_null(), "{key}");
    }
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 8);
    let mut labels: Vec<&str> = sols.iter().map(|s| s["label"].as_str().unwrap()).collect();
    labels.sort();
    assert_eq!(
        labels,
        ["ldf", "ldn", "luf", "lun", "rdf", "rdn", "ruf", "run"]
    );
    for s in sols {
        assert!(s["within_limits"].is_boolean());
        assert!(s["residual_pos"].as_f64().unwrap() < 1e-12);
        assert!(s["residual_rot"].as_f64().unwrap() < 1e-12);
        assert_eq!(s["q"].as_array().unwrap().len(), 6);
    }
    // The same target as a matrix, numerically, in degrees.
    let text = arkad(&[
        "ik",
        "ur5",
        "--pose",
        "0.3,0.2,0.4,180,0,30",
        "--deg",
        "--method",
        "dls",
        "--seed",
        "0,-90,90,-90,-90,0",
    ]);
    assert!(
        text.status.success(),
        "{}",
        String::from_utf8_lossy(&text.stderr)
    );
    assert!(String::from_utf8_lossy(&text.stdout).contains("converged"));
    let far = arkad(&["ik", "ur5", "--pose", "5,0,0,0,0,0", "--method", "newton"]);
    assert_eq!(far.status.code(), Some(3));
    assert!(stderr_line(&far).contains("unreachable"));
    let bad = arkad(&["ik", "ur5", "--pose", "1,2,3"]);
    assert_eq!(bad.status.code(), Some(2));
    stderr_line(&bad);
    let bad = arkad(&[
        "ik",
        "panda",
        "--pose",
        "0.3,0,0.5,0,0,0",
        "--method",
        "analytic",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    stderr_line(&bad);
    // Planar 2R with 1 m links: (0.5, 0.3) has the elbow-up and elbow-down solutions.
    let m = json(&arkad(&[
        "ik",
        "planar2r",
        "--matrix",
        "1,0,0,0.5, 0,1,0,0.3, 0,0,1,0, 0,0,0,1",
        "--all",
        "--json",
    ]));
    assert_eq!(m["status"], "converged");
    assert_eq!(m["solutions"].as_array().unwrap().len(), 2);
    assert_eq!(m["residual_rot"].as_f64(), Some(0.0));
}

#[test]
fn ik_batch_answers_every_line_with_its_status() {
    let reachable = "{\"pose\": [[1,0,0,0.4],[0,-1,0,0.1],[0,0,-1,0.3],[0,0,0,1]]}";
    let seeded = "{\"pose\": [[1,0,0,0.4],[0,-1,0,0.1],[0,0,-1,0.3],[0,0,0,1]], \"seed\": [0,0,0,-1.5,0,1.5,0]}";
    let far = "{\"pose\": [[1,0,0,4],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}";
    let input = format!("{reachable}\n{seeded}\n{far}\nnot json\n{{\"pose\": [[1,0,0,0]]}}\n");
    for all in [false, true] {
        let mut args = vec!["ik", "panda", "--ee", "panda_hand_tcp", "--batch"];
        if all {
            args.push("--all");
        }
        let out = arkad_stdin(&args, &input);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let lines: Vec<Value> = String::from_utf8_lossy(&out.stdout)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        assert_eq!(lines.len(), 5);
        for v in &lines[..2] {
            assert_eq!(v["status"], "converged", "{v}");
            assert_eq!(v["q"].as_array().unwrap().len(), 7);
            for key in ["residual_pos", "residual_rot", "iterations", "time_us"] {
                assert!(v[key].as_f64().is_some(), "{key}");
            }
            if all {
                let sols = v["solutions"].as_array().unwrap();
                assert!(!sols.is_empty());
                for s in sols {
                    for key in [
                        "q",
                        "label",
                        "within_limits",
                        "residual_pos",
                        "residual_rot",
                    ] {
                        assert!(!s[key].is_null(), "{key}");
                    }
                }
            } else {
                assert!(v.get("solutions").is_none());
            }
        }
        assert_eq!(lines[2]["status"], "unreachable");
        assert!(lines[3]["error"].is_string());
        assert!(lines[4]["error"].is_string());
    }
}
