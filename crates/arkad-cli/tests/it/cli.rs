//! The `arkad` binary as scripts use it: exit codes, JSON keys, one line per error.

use std::process::Output;

use crate::common::*;
use serde_json::Value;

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
fn info_reports_the_redundancy_class_for_a_task() {
    let panda = json(&arkad(&["info", "panda", "--json"]));
    assert_eq!(panda["redundancy"]["class"], "kinematically-redundant");
    assert_eq!(panda["redundancy"]["task_space"], "x,y,z,rx,ry,rz");
    let welding = json(&arkad(&["info", "ur5", "--task-dof", "5", "--json"]));
    assert_eq!(welding["redundancy"]["class"], "functionally-redundant");
    assert_eq!(welding["redundancy"]["degree"], 1);
    let planar = json(&arkad(&["info", "planar3r", "--json"]));
    assert_eq!(planar["redundancy"]["class"], "non-redundant");
    let out = arkad(&["info", "ur5", "--task-dof", "7"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("task DOF"));
}

#[test]
fn mobility_counts_serial_parallel_and_described_mechanisms() {
    let dof = |args: &[&str]| json(&arkad(args))["dof"].as_u64().unwrap();
    assert_eq!(dof(&["mobility", "stewart-6-6", "--json"]), 6);
    assert_eq!(
        dof(&["mobility", "stewart-6-6", "--legs", "sps", "--json"]),
        6
    );
    assert_eq!(dof(&["mobility", "panda", "--json"]), 7);
    assert_eq!(dof(&["mobility", "four-bar", "--json"]), 1);
    let delta = json(&arkad(&["mobility", "delta", "--json"]));
    assert_eq!(delta["dof"], 3);
    assert_eq!(delta["gruebler"]["dof"], -9);
    assert_eq!(delta["count_fails"], true);
    let dir = std::env::temp_dir().join(format!("arkad-mobility-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("pendulum.toml");
    std::fs::write(
        &file,
        "kind = \"mechanism\"\nname = \"pendulum\"\nbodies = [\"ground\", \"bob\"]\n\
         [[joints]]\ntype = \"spherical\"\nbodies = [\"ground\", \"bob\"]\n",
    )
    .unwrap();
    assert_eq!(dof(&["mobility", file.to_str().unwrap(), "--json"]), 3);
    let out = arkad(&["mobility", "delta", "--legs", "sps"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("--legs sps"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn workspace_reports_volume_dexterity_and_draws_sections() {
    let dir = std::env::temp_dir().join(format!("arkad-workspace-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("ws.svg");
    let v = json(&arkad(&[
        "workspace",
        "puma560",
        "--samples",
        "20000",
        "--dexterous",
        "--points",
        "30",
        "--svg",
        svg.to_str().unwrap(),
        "--json",
    ]));
    assert!(v["volume"].as_f64().unwrap() > 0.0);
    assert!(v["max_reach"].as_f64().unwrap() < 1.6);
    assert_eq!(v["dexterous"]["orientations"], 24);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("z = "));
    let out = arkad(&["workspace", "puma560", "--resolution", "1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("resolution"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bench_leaves_out_dynamics_of_a_model_without_inertia() {
    let v = json(&arkad(&[
        "bench",
        "kr5",
        "--iters",
        "2",
        "--reps",
        "1",
        "--ik-targets",
        "0",
        "--json",
    ]));
    assert!(v["ns_per_call"]["fk"].as_f64().unwrap() > 0.0);
    assert!(v["ns_per_call"]["fk_batch"].as_f64().unwrap() > 0.0);
    assert!(v["ns_per_call"].get("rnea").is_none());
    assert!(v["ns_per_call"].get("rnea_batch").is_none());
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
    for key in [
        "fk_batch",
        "jacobian_batch",
        "rnea_batch",
        "crba_batch",
        "aba_batch",
    ] {
        assert!(v["ns_per_call"][key].as_f64().unwrap() > 0.0, "{key}");
    }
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

// ---- Differential kinematics and dynamics: eval keys, jacobian, singularity, statics,
// manipulability, dynamics, fd, simulate.

/// Entry-by-entry error relative to max(1, |reference|) (the tolerance of the references'
/// issue: the files hold round-off such as 1e-21 where the true value is 0).
fn scaled_error(got: &Value, expected: &[f64]) -> f64 {
    let got: Vec<f64> = match got {
        Value::Array(a) if a.first().is_some_and(Value::is_array) => a
            .iter()
            .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
            .collect(),
        Value::Array(a) => a.iter().map(|x| x.as_f64().unwrap()).collect(),
        Value::Number(x) => vec![x.as_f64().unwrap()],
        other => panic!("not numbers: {other}"),
    };
    assert_eq!(got.len(), expected.len(), "entry count");
    got.iter()
        .zip(expected)
        .map(|(g, e)| (g - e).abs() / e.abs().max(1.0))
        .fold(0.0, f64::max)
}

/// Row-major entries of a reference matrix.
fn row_major(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

fn request(
    q: &nalgebra::DVector<f64>,
    qd: &nalgebra::DVector<f64>,
    qdd: &nalgebra::DVector<f64>,
    tau: &nalgebra::DVector<f64>,
) -> String {
    serde_json::json!({"q": q.as_slice(), "qd": qd.as_slice(), "qdd": qdd.as_slice(), "tau": tau.as_slice()})
        .to_string()
}

fn eval_lines(args: &[&str], input: &str) -> Vec<Value> {
    let out = arkad_stdin(args, input);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// Tolerance of the reference comparisons through the CLI: 1e-9 relative to max(1, |ref|),
/// as in the library tests (JSON output is shortest round-trip, so it costs nothing).
const REF_TOL: f64 = 1e-9;

#[test]
fn eval_matches_every_pinocchio_sample_with_rigid() {
    for robot in arkad_testkit::PINOCCHIO_ROBOTS {
        let p = arkad_testkit::load_pinocchio(robot);
        let urdf = p.urdf_path().to_string_lossy().to_string();
        let args: Vec<&str> = if robot == "double_pendulum" {
            vec!["eval", &urdf, "--ee", &p.ee_frame, "--rigid"]
        } else {
            vec!["eval", robot, "--rigid"]
        };
        let input: String = p
            .samples
            .iter()
            .map(|s| request(&s.q, &s.qd, &s.qdd, &s.tau) + "\n")
            .collect();
        let replies = eval_lines(&args, &input);
        assert_eq!(replies.len(), p.samples.len());
        let mut worst = 0.0f64;
        for (k, (r, s)) in replies.iter().zip(&p.samples).enumerate() {
            let twist = &s.jacobian * &s.qd;
            let acc = &s.jacobian * &s.qdd + &s.jacobian_dot * &s.qd;
            let checks: [(&str, Vec<f64>); 13] = [
                ("jacobian", row_major(&s.jacobian)),
                ("jacobian_dot", row_major(&s.jacobian_dot)),
                ("manipulability", vec![s.manipulability]),
                ("singular_values", s.singular_values.as_slice().to_vec()),
                ("ee_twist", twist.as_slice().to_vec()),
                ("ee_acceleration", acc.as_slice().to_vec()),
                ("M", row_major(&s.M)),
                ("rnea", s.rnea.as_slice().to_vec()),
                ("g", s.g.as_slice().to_vec()),
                ("h", s.h.as_slice().to_vec()),
                ("C", row_major(&s.C)),
                ("aba", s.aba.as_slice().to_vec()),
                ("friction", vec![0.0; s.q.len()]),
            ];
            for (key, expected) in checks {
                let e = scaled_error(&r[key], &expected);
                assert!(e <= REF_TOL, "{robot} sample {k} {key}: error {e:e}");
                worst = worst.max(e);
            }
        }
        eprintln!("{robot}: worst eval error vs Pinocchio {worst:e}");
    }
}

#[test]
fn eval_matches_every_robotics_toolbox_sample_full_and_rigid() {
    for robot in arkad_testkit::RTB_ROBOTS {
        let r = arkad_testkit::load_rtb(robot);
        let name = robot.replace('_', "-");
        // kr5 has no mass, so its forward dynamics is an error: ask it for kinematics only.
        let input: String = r
            .samples
            .iter()
            .map(|s| match s.M {
                Some(_) => request(&s.q, &s.qd, &s.qdd, &s.tau) + "\n",
                None => serde_json::json!({"q": s.q.as_slice()}).to_string() + "\n",
            })
            .collect();
        let full = eval_lines(&["eval", &name], &input);
        let rigid = eval_lines(&["eval", &name, "--rigid"], &input);
        for (k, s) in r.samples.iter().enumerate() {
            let (f, g) = (&full[k], &rigid[k]);
            assert!(f.get("error").is_none(), "{robot} sample {k}: {f}");
            let mut checks: Vec<(&Value, &str, Vec<f64>)> = vec![
                (f, "jacobian", row_major(&s.jacob0)),
                (f, "manipulability", vec![s.manipulability]),
            ];
            if let (Some(m), Some(m_rigid)) = (&s.M, &s.M_rigid) {
                let v =
                    |x: &Option<nalgebra::DVector<f64>>| x.as_ref().unwrap().as_slice().to_vec();
                checks.extend([
                    (f, "M", row_major(m)),
                    (f, "rnea", v(&s.rne)),
                    (f, "aba", v(&s.accel)),
                    (f, "g", v(&s.gravload)),
                    (f, "C", row_major(s.coriolis.as_ref().unwrap())),
                    (f, "friction", v(&s.friction)),
                    (g, "M", row_major(m_rigid)),
                    (g, "rnea", v(&s.rne_rigid)),
                    (g, "aba", v(&s.accel_rigid)),
                    (g, "g", v(&s.gravload)),
                ]);
            }
            for (reply, key, expected) in checks {
                let e = scaled_error(&reply[key], &expected);
                assert!(e <= REF_TOL, "{robot} sample {k} {key}: error {e:e}");
            }
        }
    }
}

#[test]
fn eval_leaves_out_keys_whose_inputs_are_missing() {
    let lines = eval_lines(
        &["eval", "puma560"],
        "{\"q\":[0,0.5,-1,0,0.5,0]}\n{\"q\":[0,0.5,-1,0,0.5,0],\"qd\":[0.1,0.2,0.3,0.4,0.5,0.6]}\n",
    );
    let keys = |v: &Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(
        keys(&lines[0]),
        [
            "M",
            "ee_pose",
            "g",
            "jacobian",
            "joint_poses",
            "manipulability",
            "singular_values"
        ]
    );
    assert_eq!(
        keys(&lines[1]),
        [
            "C",
            "M",
            "ee_pose",
            "ee_twist",
            "friction",
            "g",
            "h",
            "jacobian",
            "jacobian_dot",
            "joint_poses",
            "manipulability",
            "singular_values"
        ]
    );
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .flat_map(|x| match x {
            Value::Array(r) => r.iter().map(|y| y.as_f64().unwrap()).collect::<Vec<_>>(),
            y => vec![y.as_f64().unwrap()],
        })
        .collect()
}

fn csv_list(v: &nalgebra::DVector<f64>) -> String {
    v.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

#[test]
fn jacobian_prints_every_frame_and_the_analytical_form() {
    let p = arkad_testkit::load_pinocchio("panda");
    let s = &p.samples[0];
    let q = csv_list(&s.q);
    let v = json(&arkad(&["jacobian", "panda", "--q", &q, "--json"]));
    assert_eq!(v["frame"], "aligned");
    assert_eq!(v["columns"].as_array().unwrap().len(), 7);
    assert!(scaled_error(&v["jacobian"], &row_major(&s.jacobian)) <= 1e-10);
    for frame in ["local", "world", "aligned"] {
        let v = json(&arkad(&[
            "jacobian", "panda", "--q", &q, "--frame", frame, "--json",
        ]));
        assert_eq!(v["frame"], frame);
        assert_eq!(v["jacobian"].as_array().unwrap().len(), 6);
    }
    // The analytical Jacobian keeps the linear rows of the geometric one.
    let a = json(&arkad(&[
        "jacobian",
        "panda",
        "--q",
        &q,
        "--analytic",
        "zyz",
        "--json",
    ]));
    assert_eq!(a["angles"].as_array().unwrap().len(), 3);
    assert!(a["analytic"].is_string());
    let (ja, jg) = (numbers(&a["jacobian"]), numbers(&v["jacobian"]));
    for k in 0..21 {
        assert!((ja[k] - jg[k]).abs() < 1e-15, "linear row entry {k}");
    }
    let text = arkad(&["jacobian", "panda", "--q", &q, "--analytic", "rpy"]);
    assert!(text.status.success());
    assert!(String::from_utf8_lossy(&text.stdout).contains("dphi1"));
    for bad in [
        vec!["jacobian", "panda", "--q", &q, "--frame", "sideways"],
        vec!["jacobian", "panda", "--q", &q, "--analytic", "abc"],
        vec![
            "jacobian",
            "panda",
            "--q",
            &q,
            "--analytic",
            "zyz",
            "--frame",
            "local",
        ],
        vec!["jacobian", "panda", "--q", "0,0"],
    ] {
        let out = arkad(&bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        stderr_line(&out);
    }
    // ZYZ is singular when the middle angle is 0: at q = 0 the panda's flange z points down,
    // ZYZ of the hand has θ = π; either way a representation singularity is an error, not inf.
    let out = arkad(&[
        "jacobian",
        "planar2r",
        "--q",
        "0.3,0.2",
        "--analytic",
        "zyz",
    ]);
    assert_eq!(out.status.code(), Some(2));
    stderr_line(&out);
}

#[test]
fn singularity_names_the_kind_and_the_lost_directions() {
    // Puma 560 with q5 = 0: axes 4 and 6 aligned, a wrist singularity.
    let v = json(&arkad(&[
        "singularity",
        "puma560",
        "--q",
        "0.2,0.5,-0.8,0.3,0,0.4",
        "--json",
    ]));
    assert_eq!(v["singular"], true);
    assert_eq!(v["rank"], 5);
    assert_eq!(v["full_rank"], 6);
    let lost = v["lost_directions"].as_array().unwrap();
    assert_eq!(lost.len(), 1);
    assert_eq!(lost[0]["kind"], "internal");
    assert_eq!(lost[0]["direction"].as_array().unwrap().len(), 6);
    assert_eq!(v["null_motions"].as_array().unwrap().len(), 1);
    let names = v["wrist_partition"]["singularities"].as_array().unwrap();
    assert!(names.iter().any(|n| n == "wrist"), "{names:?}");
    // The stretched planar arm loses its radial direction at the workspace boundary.
    let v = json(&arkad(&[
        "singularity",
        "planar2r",
        "--q",
        "0.4,0",
        "--json",
    ]));
    assert_eq!(v["singular"], true);
    assert_eq!(v["lost_directions"][0]["kind"], "boundary");
    // Two joints, two task rows: the planar 2R arm's task is the position in its plane.
    assert_eq!(v["task"], "x,y");
    let v = json(&arkad(&[
        "singularity",
        "planar3r",
        "--q",
        "0.4,0.3,0.2",
        "--json",
    ]));
    assert_eq!(v["task"], "x,y,rz");
    assert_eq!(v["singular"], false);
    assert!(v["determinant"].as_f64().unwrap().abs() > 1e-3);
    // A regular configuration, in the human-readable form.
    let out = arkad(&["singularity", "puma560", "--q", "0.2,0.5,-0.8,0.3,0.6,0.4"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout).to_lowercase();
    assert!(
        text.contains("regular") && !text.contains("lost direction"),
        "{text}"
    );
    let out = arkad(&["singularity", "puma560", "--q", "0.2,0.5,-0.8,0.3,0,0.4"]);
    let text = String::from_utf8_lossy(&out.stdout).to_lowercase();
    assert!(text.contains("wrist") && text.contains("lost"), "{text}");
    let out = arkad(&[
        "singularity",
        "puma560",
        "--q",
        "0,0,0,0,0,0",
        "--task",
        "x,y,q",
    ]);
    assert_eq!(out.status.code(), Some(2));
    stderr_line(&out);
}

#[test]
fn statics_balances_a_wrench_and_recovers_it_from_torques() {
    let q = "0.2,0.5,-0.8,0.3,0.6,0.4";
    let j = json(&arkad(&["jacobian", "puma560", "--q", q, "--json"]));
    let j = numbers(&j["jacobian"]);
    let gamma = [1.0, -2.0, 3.0, 0.1, 0.2, -0.3];
    let v = json(&arkad(&[
        "statics",
        "puma560",
        "--q",
        q,
        "--wrench",
        "1,-2,3,0.1,0.2,-0.3",
        "--json",
    ]));
    let tau = numbers(&v["tau"]);
    for (k, t) in tau.iter().enumerate() {
        let expected: f64 = (0..6).map(|r| j[6 * r + k] * gamma[r]).sum();
        assert!((t - expected).abs() < 1e-12, "tau {k}: {t} vs {expected}");
    }
    let tau_text = tau
        .iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(",");
    let w = json(&arkad(&[
        "statics", "puma560", "--q", q, "--tau", &tau_text, "--json",
    ]));
    assert_eq!(w["rank"], 6);
    for (k, g) in numbers(&w["wrench"]).iter().enumerate() {
        assert!((g - gamma[k]).abs() < 1e-9, "wrench {k}: {g}");
    }
    for bad in [
        vec!["statics", "puma560", "--q", q, "--wrench", "1,2,3"],
        vec!["statics", "puma560", "--q", q, "--tau", "1,2"],
        vec!["statics", "puma560", "--q", q],
    ] {
        let out = arkad(&bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        stderr_line(&out);
    }
}

#[test]
fn manipulability_matches_pinocchio_and_draws_the_ellipses() {
    let p = arkad_testkit::load_pinocchio("ur5");
    let s = &p.samples[3];
    let q = csv_list(&s.q);
    let v = json(&arkad(&["manipulability", "ur5", "--q", &q, "--json"]));
    assert!(scaled_error(&v["manipulability"], &[s.manipulability]) <= 1e-10);
    assert!(scaled_error(&v["singular_values"], s.singular_values.as_slice()) <= 1e-10);
    for part in ["translational", "rotational"] {
        let (vel, force) = (
            numbers(&v[part]["velocity_radii"]),
            numbers(&v[part]["force_radii"]),
        );
        for (a, b) in vel.iter().zip(&force) {
            assert!(
                (a * b - 1.0).abs() < 1e-12,
                "{part}: force radii are reciprocal"
            );
        }
    }
    let path = std::env::temp_dir().join(format!("arkad-cli-ellipses-{}.svg", std::process::id()));
    let out = arkad(&[
        "manipulability",
        "ur5",
        "--q",
        &q,
        "--svg",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.contains("<svg") && svg.contains("</svg>"));
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn dynamics_prints_tau_and_its_parts() {
    let r = arkad_testkit::load_rtb("puma560");
    let s = &r.samples[0];
    let (q, qd, qdd) = (csv_list(&s.q), csv_list(&s.qd), csv_list(&s.qdd));
    let full = json(&arkad(&[
        "dynamics", "puma560", "--q", &q, "--qd", &qd, "--qdd", &qdd, "--json",
    ]));
    let rigid = json(&arkad(&[
        "dynamics", "puma560", "--q", &q, "--qd", &qd, "--qdd", &qdd, "--rigid", "--json",
    ]));
    assert!(scaled_error(&full["tau"], s.rne.as_ref().unwrap().as_slice()) <= REF_TOL);
    assert!(scaled_error(&rigid["tau"], s.rne_rigid.as_ref().unwrap().as_slice()) <= REF_TOL);
    assert!(scaled_error(&full["M"], &row_major(s.M.as_ref().unwrap())) <= REF_TOL);
    assert!(scaled_error(&full["C"], &row_major(s.coriolis.as_ref().unwrap())) <= REF_TOL);
    assert!(scaled_error(&full["g"], s.gravload.as_ref().unwrap().as_slice()) <= REF_TOL);
    // τ_f is the torque the drive spends on friction: minus the toolbox's friction.
    let minus: Vec<f64> = s.friction.as_ref().unwrap().iter().map(|f| -f).collect();
    assert!(scaled_error(&full["friction"], &minus) <= REF_TOL);
    assert!(numbers(&rigid["friction"]).iter().all(|f| *f == 0.0));
    for v in [&full, &rigid] {
        let parts: Vec<Vec<f64>> = ["inertial", "coriolis", "gravity", "friction"]
            .iter()
            .map(|k| numbers(&v[*k]))
            .collect();
        for (k, t) in numbers(&v["tau"]).iter().enumerate() {
            let sum: f64 = parts.iter().map(|p| p[k]).sum();
            assert!((t - sum).abs() < 1e-9 * t.abs().max(1.0), "joint {k}");
        }
    }
    let text = arkad(&["dynamics", "puma560", "--q", &q, "--qd", &qd]);
    assert!(text.status.success());
    let text = String::from_utf8_lossy(&text.stdout);
    for word in [
        "tau", "inertial", "coriolis", "gravity", "friction", "M ", "C ", "g ",
    ] {
        assert!(text.contains(word), "{word} in {text}");
    }
    let out = arkad(&["dynamics", "puma560", "--q", &q, "--qd", "1,2"]);
    assert_eq!(out.status.code(), Some(2));
    stderr_line(&out);
    // A robot without mass has no dynamics to speak of, but no panic either.
    let out = arkad(&["fd", "kr5", "--q", "0,0,0,0,0,0"]);
    assert_eq!(out.status.code(), Some(2));
    stderr_line(&out);
}

#[test]
fn fd_matches_the_toolbox_and_its_derivatives_hold() {
    let r = arkad_testkit::load_rtb("stanford");
    let s = &r.samples[5];
    let (q, qd, tau) = (csv_list(&s.q), csv_list(&s.qd), csv_list(&s.tau));
    let full = json(&arkad(&[
        "fd", "stanford", "--q", &q, "--qd", &qd, "--tau", &tau, "--json",
    ]));
    assert!(scaled_error(&full["qdd"], s.accel.as_ref().unwrap().as_slice()) <= REF_TOL);
    let rigid = json(&arkad(&[
        "fd",
        "stanford",
        "--q",
        &q,
        "--qd",
        &qd,
        "--tau",
        &tau,
        "--rigid",
        "--derivatives",
        "--json",
    ]));
    assert!(scaled_error(&rigid["qdd"], s.accel_rigid.as_ref().unwrap().as_slice()) <= REF_TOL);
    // ∂q̈/∂τ = M⁻¹: times the toolbox's rigid M it is the identity.
    let minv = numbers(&rigid["dqdd_dtau"]);
    let m = s.M_rigid.as_ref().unwrap();
    let n = s.q.len();
    for i in 0..n {
        for j in 0..n {
            let x: f64 = (0..n).map(|k| m[(i, k)] * minv[k * n + j]).sum();
            let expected = if i == j { 1.0 } else { 0.0 };
            assert!((x - expected).abs() < 1e-9, "(M·M⁻¹)[{i}][{j}] = {x}");
        }
    }
    assert_eq!(numbers(&rigid["dqdd_dq"]).len(), n * n);
    assert_eq!(numbers(&rigid["dqdd_dqd"]).len(), n * n);
}

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("arkad-cli-{}-{name}", std::process::id()))
}

/// The rows of a simulation CSV: header, then values.
fn read_csv(path: &std::path::Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn simulate_writes_one_csv_row_per_dt_for_every_integrator() {
    let header = "t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2,energy";
    for integrator in ["euler", "semi-implicit", "rk4", "rk45"] {
        let csv = temp(&format!("{integrator}.csv"));
        let out = arkad(&[
            "simulate",
            "planar2r",
            "--q0",
            "0.3,-0.2",
            "--control",
            "zero",
            "--duration",
            "0.1",
            "--dt",
            "0.01",
            "--integrator",
            integrator,
            "--rigid",
            "--out",
            csv.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let (h, rows) = read_csv(&csv);
        assert_eq!(h, header);
        assert_eq!(rows.len(), 11, "{integrator}: t = 0, 0.01, …, 0.1");
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(r.len(), 10);
            assert!((r[0] - 0.01 * k as f64).abs() < 1e-12, "{integrator}: t");
            assert_eq!(&r[7..9], &[0.0, 0.0], "zero torque");
        }
        // Free fall without friction: the fourth- and fifth-order methods keep the energy
        // to 1e-6 J over 0.1 s; the first-order ones drift by joules.
        let drift = (rows[10][9] - rows[0][9]).abs();
        if integrator.starts_with("rk") {
            assert!(drift < 1e-6, "{integrator}: drift {drift}");
        }
        std::fs::remove_file(&csv).unwrap();
    }
}

#[test]
fn simulate_runs_each_torque_law_with_noise_and_a_plot() {
    let (csv, svg) = (temp("pd.csv"), temp("pd.svg"));
    let json_summary = json(&arkad(&[
        "simulate",
        "planar2r",
        "--q0",
        "0,0",
        "--control",
        "pd",
        "--target",
        "0.5,-0.5",
        "--kp",
        "20000",
        "--kd",
        "4000",
        "--gravity-compensation",
        "--duration",
        "2",
        "--dt",
        "0.01",
        "--integrator",
        "rk4",
        "--out",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(json_summary["status"], "completed");
    assert_eq!(json_summary["samples"], 201);
    let (_, rows) = read_csv(&csv);
    let last = rows.last().unwrap();
    assert!(
        (last[1] - 0.5).abs() < 1e-2 && (last[2] + 0.5).abs() < 1e-2,
        "{last:?}"
    );
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    // Constant torque, with and without noise on the logged torques (seeded).
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "planar2r",
            "--q0",
            "0,0",
            "--control",
            "const",
            "--tau",
            "10,-5",
            "--duration",
            "0.05",
            "--dt",
            "0.01",
        ];
        args.extend_from_slice(extra);
        let out = arkad(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let clean = run(&[]);
    let row: Vec<f64> = clean
        .lines()
        .nth(2)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(&row[7..9], &[10.0, -5.0]);
    let (a, b, c) = (
        run(&["--noise", "0.1", "--seed", "7"]),
        run(&["--noise", "0.1", "--seed", "7"]),
        run(&["--noise", "0.1", "--seed", "8"]),
    );
    assert_eq!(a, b, "the same seed gives the same noise");
    assert_ne!(a, c);
    assert_ne!(a, clean);
    // Computed torque along a reference with the traj/excite header, plus a column to ignore.
    let reference = temp("ref.csv");
    let mut text = String::from("t,q1,q2,qd1,qd2,qdd1,qdd2,qddd1,qddd2\n");
    for k in 0..=100 {
        let t = 0.01 * k as f64;
        let (s, c) = ((2.0 * t).sin(), (2.0 * t).cos());
        text += &format!(
            "{t},{},{},{},{},{},{},0,0\n",
            0.3 * s,
            -0.2 * s,
            0.6 * c,
            -0.4 * c,
            -1.2 * s,
            0.8 * s
        );
    }
    std::fs::write(&reference, text).unwrap();
    let out = arkad(&[
        "simulate",
        "planar2r",
        "--q0",
        "0,0",
        "--qd0",
        "0.6,-0.4",
        "--control",
        "ctc",
        "--reference",
        reference.to_str().unwrap(),
        "--kp",
        "100",
        "--kd",
        "20",
        "--duration",
        "1",
        "--dt",
        "0.01",
        "--integrator",
        "rk45",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (_, rows) = read_csv(&csv);
    let last = rows.last().unwrap();
    // The reference is interpolated linearly between 10 ms samples: error ~ h²/8·|q̈| ≈ 2e-5.
    assert!((last[1] - 0.3 * 2f64.sin()).abs() < 1e-4, "{last:?}");
    for f in [&csv, &svg, &reference] {
        std::fs::remove_file(f).unwrap();
    }
    for bad in [
        vec!["simulate", "planar2r", "--q0", "0,0", "--control", "const"],
        vec![
            "simulate",
            "planar2r",
            "--q0",
            "0,0",
            "--integrator",
            "leapfrog",
        ],
        vec!["simulate", "planar2r", "--q0", "0,0", "--dt", "-1"],
        vec![
            "simulate",
            "planar2r",
            "--q0",
            "0,0",
            "--control",
            "ctc",
            "--kp",
            "1",
            "--kd",
            "1",
        ],
        vec!["simulate", "planar2r", "--q0", "0,0", "--noise", "-1"],
    ] {
        let out = arkad(&bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        stderr_line(&out);
    }
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("arkad-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn fails_with(out: &Output, code: i32) -> String {
    assert_eq!(
        out.status.code(),
        Some(code),
        "stdout {} stderr {}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    stderr_line(out)
}

#[test]
fn parallel_stewart_ik_and_fk_follow_the_json_contract() {
    let pose = "0.01,-0.02,0.34,0.05,-0.03,0.1";
    let ik = json(&arkad(&[
        "parallel",
        "stewart",
        "ik",
        "--model",
        "stewart-6-6",
        "--pose",
        pose,
        "--json",
    ]));
    let lengths = floats(&ik["lengths"]);
    assert_eq!(lengths.len(), 6);
    let text: Vec<String> = lengths.iter().map(|l| format!("{l:.17}")).collect();
    let fk = json(&arkad(&[
        "parallel",
        "stewart",
        "fk",
        "--model",
        "stewart-6-6",
        "--lengths",
        &text.join(","),
        "--guess",
        "0,0,0.33,0,0,0",
        "--json",
    ]));
    assert!(fk["iterations"].as_u64().unwrap() >= 1);
    let m = fk["pose"].as_array().unwrap();
    assert_eq!(m.len(), 4);
    // Translation recovered to Newton's tolerance (the lengths were printed to 17 digits).
    for (k, x) in [0.01, -0.02, 0.34].iter().enumerate() {
        let got = m[k][3].as_f64().unwrap();
        assert!((got - x).abs() < 1e-9, "{got} vs {x}");
    }
    assert_eq!(floats(&m[3]), vec![0.0, 0.0, 0.0, 1.0]);
}

#[test]
fn parallel_stewart_fk_all_lists_every_assembly() {
    let model = "stewart-6-3";
    let ik = json(&arkad(&[
        "parallel",
        "stewart",
        "ik",
        "--model",
        model,
        "--pose",
        "0,0,0.35,0,0,0",
        "--json",
    ]));
    let text: Vec<String> = floats(&ik["lengths"])
        .iter()
        .map(|l| format!("{l:.17}"))
        .collect();
    let all = json(&arkad(&[
        "parallel",
        "stewart",
        "fk",
        "--model",
        model,
        "--lengths",
        &text.join(","),
        "--all",
        "--json",
    ]));
    assert_eq!(all["complex_solutions"].as_u64(), Some(16));
    let solutions = all["solutions"].as_array().unwrap();
    assert!(!solutions.is_empty());
    for s in solutions {
        assert_eq!(s["pose"].as_array().unwrap().len(), 4);
        assert!(s["within_limits"].is_boolean());
    }
    // The pose the lengths came from is among them.
    assert!(solutions.iter().any(|s| {
        let z = s["pose"][2][3].as_f64().unwrap();
        (z - 0.35).abs() < 1e-9 && s["within_limits"] == Value::Bool(true)
    }));
}

#[test]
fn parallel_unreachable_input_exits_3_with_one_line() {
    let out = arkad(&[
        "parallel",
        "stewart",
        "ik",
        "--pose",
        "0,0,1.5,0,0,0",
        "--json",
    ]);
    fails_with(&out, 3);
    let out = arkad(&[
        "parallel",
        "stewart",
        "fk",
        "--lengths",
        "0.1,0.1,0.1,0.1,0.1,0.1",
    ]);
    fails_with(&out, 3);
    let out = arkad(&["parallel", "delta", "ik", "--position", "0,0,-5", "--json"]);
    fails_with(&out, 3);
    // Bad input is 2.
    let out = arkad(&["parallel", "stewart", "ik", "--pose", "0,0,0.3"]);
    fails_with(&out, 2);
    let out = arkad(&[
        "parallel", "delta", "fk", "--model", "nope", "--angles", "0,0,0",
    ]);
    fails_with(&out, 2);
}

#[test]
fn parallel_delta_ik_and_fk_round_trip() {
    let ik = json(&arkad(&[
        "parallel",
        "delta",
        "ik",
        "--model",
        "delta",
        "--position",
        "0.03,-0.02,-0.75",
        "--json",
    ]));
    let angles = floats(&ik["angles"]);
    assert_eq!(angles.len(), 3);
    let text: Vec<String> = angles.iter().map(|a| format!("{a:.17}")).collect();
    let fk = json(&arkad(&[
        "parallel",
        "delta",
        "fk",
        "--model",
        "delta",
        "--angles",
        &text.join(","),
        "--json",
    ]));
    let p = floats(&fk["position"]);
    for (got, want) in p.iter().zip([0.03, -0.02, -0.75]) {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
}

#[test]
fn parallel_jacobian_workspace_svg_and_toml_models() {
    let j = json(&arkad(&[
        "parallel",
        "stewart",
        "jacobian",
        "--pose",
        "0,0,0.34,0,0,0",
        "--wrench",
        "0,0,100,0,0,0",
        "--json",
    ]));
    assert_eq!(j["jacobian"].as_array().unwrap().len(), 6);
    for key in ["det", "sigma_min", "inverse_condition", "singular"] {
        assert!(j.get(key).is_some(), "missing {key}: {j}");
    }
    // Holding a 100 N weight up, every leg pushes.
    let f = floats(&j["leg_forces"]);
    assert_eq!(f.len(), 6);
    assert!(f.iter().all(|x| *x > 0.0), "{f:?}");
    let w = json(&arkad(&[
        "parallel",
        "stewart",
        "workspace",
        "--resolution",
        "12",
        "--json",
    ]));
    assert!(w["volume"].as_f64().unwrap() > 0.0);
    let w = json(&arkad(&[
        "parallel",
        "delta",
        "workspace",
        "--resolution",
        "12",
        "--json",
    ]));
    assert!(w["volume"].as_f64().unwrap() > 0.0);
    let svg = scratch("hexapod.svg");
    let out = arkad(&[
        "parallel",
        "stewart",
        "ik",
        "--pose",
        "0,0,0.34,0,0,0.1",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    // A TOML description works as --model.
    let toml = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../arkad/src/parallel/robots/stewart-6-6.toml"
    );
    let a = json(&arkad(&[
        "parallel",
        "stewart",
        "ik",
        "--model",
        toml,
        "--pose",
        "0,0,0.34,0,0,0",
        "--json",
    ]));
    let b = json(&arkad(&[
        "parallel",
        "stewart",
        "ik",
        "--pose",
        "0,0,0.34,0,0,0",
        "--json",
    ]));
    assert_eq!(a["lengths"], b["lengths"]);
    // `arkad robots` lists the parallel built-ins with their kind.
    let list = String::from_utf8(arkad(&["robots"]).stdout).unwrap();
    for name in ["stewart-6-6", "stewart-6-3", "delta"] {
        assert!(list.contains(name), "{list}");
    }
}

/// The README loop: excite → simulate (computed torque, noisy torques) → identify, on the
/// two-link arm so that it runs in seconds.

#[test]
fn excite_simulate_identify_runs_the_whole_loop() {
    let (excite, log, valid) = (
        scratch("excite.csv"),
        scratch("log.csv"),
        scratch("valid.csv"),
    );
    let e = json(&arkad(&[
        "excite",
        "planar2r",
        "--duration",
        "4",
        "--harmonics",
        "3",
        "--iterations",
        "60",
        "--seed",
        "3",
        "--dt",
        "0.002",
        "--out",
        excite.to_str().unwrap(),
        "--json",
    ]));
    assert!(e["condition_number"].as_f64().unwrap() >= 1.0);
    assert_eq!(e["limits_ok"], Value::Bool(true));
    let csv = std::fs::read_to_string(&excite).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("t,q1,q2,qd1,qd2,qdd1,qdd2"));
    // Starts at rest.
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(first[3..].iter().all(|v| v.abs() < 1e-9), "{first:?}");
    // The same seed gives the same trajectory.
    let again = scratch("excite2.csv");
    let out = arkad(&[
        "excite",
        "planar2r",
        "--duration",
        "4",
        "--harmonics",
        "3",
        "--iterations",
        "60",
        "--seed",
        "3",
        "--dt",
        "0.002",
        "--out",
        again.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("condition number"));
    assert_eq!(csv, std::fs::read_to_string(&again).unwrap());

    for (path, seed) in [(&log, "1"), (&valid, "2")] {
        let out = arkad(&[
            "simulate",
            "planar2r",
            "--control",
            "ctc",
            "--reference",
            excite.to_str().unwrap(),
            "--noise",
            "0.05",
            "--seed",
            seed,
            "--dt",
            "0.002",
            "--out",
            path.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let report = scratch("report");
    let model = scratch("identified.toml");
    let v = json(&arkad(&[
        "identify",
        "planar2r",
        "--data",
        log.to_str().unwrap(),
        "--validate",
        valid.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--out",
        model.to_str().unwrap(),
        "--json",
    ]));
    let n_base = v["n_base"].as_u64().unwrap() as usize;
    let params = v["parameters"].as_array().unwrap();
    assert_eq!(params.len(), n_base);
    for p in params {
        for key in ["name", "expression", "value", "std"] {
            assert!(p.get(key).is_some(), "missing {key}: {p}");
        }
    }
    // Noise σ = 0.05 N·m: the residual and the prediction of a second run sit at the noise.
    for key in ["rms_residual", "rms_validation"] {
        let r = floats(&v[key]);
        assert_eq!(r.len(), 2);
        assert!(r.iter().all(|x| *x > 0.04 && *x < 0.065), "{key}: {r:?}");
    }
    for file in [
        "summary.txt",
        "summary.json",
        "torques_identification.svg",
        "torques_validation.svg",
    ] {
        assert!(report.join(file).exists(), "{file}");
    }
    // The identified model loads like any other and reproduces the original's torques at a
    // state the trajectory passes near (to a few noise levels: its parameters carry the noise).
    let info = arkad(&["info", model.to_str().unwrap()]);
    assert!(
        info.status.success(),
        "{}",
        String::from_utf8_lossy(&info.stderr)
    );
    let state = [
        "--q", "0.3,-0.4", "--qd", "0.2,0.3", "--qdd", "0.5,-0.5", "--json",
    ];
    let tau = |robot: &str| {
        let mut a = vec!["dynamics", robot];
        a.extend(state);
        floats(&json(&arkad(&a))["tau"])
    };
    for (a, b) in tau("planar2r").iter().zip(tau(model.to_str().unwrap())) {
        assert!((a - b).abs() < 0.05, "{a} vs {b}");
    }
    // --prior names a description whose parameters are the damped method's prior.
    let prior = scratch("prior.toml");
    let out = arkad(&[
        "info",
        "planar2r",
        "--export",
        "toml",
        "--out",
        prior.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let with_prior = json(&arkad(&[
        "identify",
        "planar2r",
        "--data",
        log.to_str().unwrap(),
        "--method",
        "damped",
        "--prior",
        prior.to_str().unwrap(),
        "--lambda",
        "lcurve",
        "--json",
    ]));
    assert!(with_prior["lambda"].as_f64().unwrap() >= 0.0);
    let out = arkad(&[
        "identify",
        "planar2r",
        "--data",
        log.to_str().unwrap(),
        "--prior",
        "puma560",
    ]);
    assert!(fails_with(&out, 2).contains("--prior"));

    // The other methods and --rigid.
    for method in ["wls", "damped", "consistent"] {
        let v = json(&arkad(&[
            "identify",
            "planar2r",
            "--data",
            log.to_str().unwrap(),
            "--method",
            method,
            "--json",
        ]));
        assert_eq!(v["method"], Value::String(method.into()));
        let r = floats(&v["rms_residual"]);
        assert!(r.iter().all(|x| *x < 0.065), "{method}: {r:?}");
    }
    let rigid = json(&arkad(&[
        "identify",
        "planar2r",
        "--data",
        log.to_str().unwrap(),
        "--rigid",
        "--json",
    ]));
    assert!((rigid["n_base"].as_u64().unwrap() as usize) < n_base);
    let human = arkad(&["identify", "planar2r", "--data", log.to_str().unwrap()]);
    assert!(human.status.success());
    let text = String::from_utf8_lossy(&human.stdout);
    assert!(
        text.contains("rms residual") && text.contains("Izz2"),
        "{text}"
    );
}

#[test]
fn identify_rejects_bad_logs_and_flags_with_one_line() {
    let bad = scratch("bad.csv");
    std::fs::write(&bad, "t,q1,q2,tau1\n0,0,0,0\n").unwrap();
    let out = arkad(&["identify", "planar2r", "--data", bad.to_str().unwrap()]);
    assert!(fails_with(&out, 2).contains("tau2"));
    let nan = scratch("nan.csv");
    std::fs::write(
        &nan,
        "t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n0,0,0,0,0,0,0,NaN,0\n",
    )
    .unwrap();
    let out = arkad(&["identify", "planar2r", "--data", nan.to_str().unwrap()]);
    fails_with(&out, 2);
    // A log that does not excite the parameters: the condition check refuses it.
    let still = scratch("still.csv");
    let mut text = String::from("t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n");
    for k in 0..200 {
        text.push_str(&format!("{},0.1,0.2,0,0,0,0,1,2\n", k as f64 * 0.01));
    }
    std::fs::write(&still, text).unwrap();
    let out = arkad(&[
        "identify",
        "planar2r",
        "--data",
        still.to_str().unwrap(),
        "--rigid",
    ]);
    fails_with(&out, 2);
    let out = arkad(&[
        "identify",
        "planar2r",
        "--data",
        still.to_str().unwrap(),
        "--lambda",
        "0.1",
    ]);
    assert!(fails_with(&out, 2).contains("--lambda"));
    let out = arkad(&[
        "identify",
        "planar2r",
        "--data",
        still.to_str().unwrap(),
        "--out",
        "model.txt",
    ]);
    fails_with(&out, 2);
    let out = arkad(&["excite", "planar2r", "--harmonics", "1"]);
    fails_with(&out, 2);
    let out = arkad(&["excite", "planar2r", "--json"]);
    assert!(fails_with(&out, 2).contains("--out"));
}
