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
        "bench", "planar2r", "--iters", "200", "--reps", "3", "--json",
    ]));
    assert_eq!(v["robot"], "planar2r");
    assert!(v["ns_per_call"]["fk"].as_f64().unwrap() > 0.0);
}

/// A scratch path unique to this test process.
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
