//! `arkad traj`, `arkad otg` and `arkad path` as scripts use them: the JSON keys, the CSV
//! header, exit codes and one-line errors.

use crate::common::*;
use serde_json::Value;

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("arkad-cli-traj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn traj_json_has_duration_and_array_samples() {
    for law in ["poly3", "poly5", "poly7", "trapezoid", "double-s"] {
        let out = arkad(&[
            "traj", law, "--q0", "0", "--q1", "1.5", "--vmax", "1", "--amax", "2", "--jmax", "10",
            "--dt", "0.01", "--json",
        ]);
        let v = json(&out);
        let t = v["duration"].as_f64().unwrap();
        let samples = v["samples"].as_array().unwrap();
        let last = samples.last().unwrap();
        assert!((last["t"].as_f64().unwrap() - t).abs() < 1e-12, "{law}");
        for key in ["q", "qd", "qdd", "qddd"] {
            assert_eq!(
                last[key].as_array().unwrap().len(),
                1,
                "{law} {key} is an array per joint"
            );
        }
        assert!(
            (last["q"][0].as_f64().unwrap() - 1.5).abs() < 1e-12,
            "{law}"
        );
    }
}

#[test]
fn traj_csv_header_and_simulate_reads_it() {
    let csv = tmp("ref.csv");
    let out = arkad(&[
        "traj",
        "double-s",
        "--q0",
        "0,0,0",
        "--q1",
        "0.5,-0.2,0.1",
        "--vmax",
        "1",
        "--amax",
        "2",
        "--jmax",
        "20",
        "--dt",
        "0.01",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "t,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,qddd1,qddd2,qddd3"
    );
    let out = arkad(&[
        "simulate",
        "gantry",
        "--q0",
        "0,0,0",
        "--control",
        "ctc",
        "--reference",
        csv.to_str().unwrap(),
        "--kp",
        "100",
        "--kd",
        "20",
        "--duration",
        "0.5",
        "--dt",
        "0.01",
    ]);
    assert!(
        out.status.success(),
        "simulate: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn traj_infeasible_duration_is_one_line_exit_2() {
    let out = arkad(&[
        "traj",
        "trapezoid",
        "--q0",
        "0",
        "--q1",
        "1",
        "--duration",
        "1",
        "--amax",
        "3",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("acceleration") && err.contains("4|Δq|/T²"),
        "{err}"
    );
    let out = arkad(&[
        "traj",
        "double-s",
        "--q0",
        "0",
        "--q1",
        "1",
        "--vmax",
        "1",
        "--amax",
        "1",
        "--jmax",
        "1",
        "--duration",
        "0.5",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("duration"));
    let out = arkad(&[
        "traj", "double-s", "--q0", "0,1", "--q1", "1", "--vmax", "1", "--amax", "1", "--jmax", "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn traj_spline_from_csv() {
    let pts = tmp("pts.csv");
    std::fs::write(&pts, "q1,q2\n0,0\n1,2\n0.5,1\n2,0\n").unwrap();
    for bc in ["natural", "clamped", "virtual", "heuristic"] {
        let out = arkad(&[
            "traj",
            "spline",
            "--points",
            pts.to_str().unwrap(),
            "--bc",
            bc,
            "--times",
            "chord",
            "--duration",
            "3",
            "--dt",
            "0.1",
            "--json",
        ]);
        let v = json(&out);
        assert!((v["duration"].as_f64().unwrap() - 3.0).abs() < 1e-12);
        let last = v["samples"].as_array().unwrap().last().unwrap().clone();
        assert!((last["q"][0].as_f64().unwrap() - 2.0).abs() < 1e-12, "{bc}");
    }
    let svg = tmp("cmp.svg");
    let out = arkad(&[
        "traj",
        "spline",
        "--points",
        pts.to_str().unwrap(),
        "--bc",
        "virtual",
        "--times",
        "uniform",
        "--duration",
        "3",
        "--compare-polynomial",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(std::fs::read_to_string(&svg)
        .unwrap()
        .contains("degree N+3"));
    let out = arkad(&["traj", "spline", "--points", pts.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::write(&pts, "t,q1\n0,0\n2,1\n1,2\n").unwrap();
    let out = arkad(&["traj", "spline", "--points", pts.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("times must increase strictly"));
}

#[test]
fn otg_batch_lines() {
    let input = concat!(
        r#"{"current": {"position": [0, 1]}, "target": {"position": [1, 0], "velocity": [0.2, 0]}, "max_velocity": [1, 1], "max_acceleration": [2, 2], "max_jerk": [10, 10]}"#,
        "\n",
        r#"{"current": {"position": [0]}, "target": {"position": [1]}, "max_velocity": [-1], "max_acceleration": [2], "max_jerk": [10]}"#,
        "\n",
        "not json\n",
    );
    let out = arkad_stdin(&["otg", "--batch"], input);
    assert!(out.status.success());
    let lines: Vec<Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    assert!(lines[0]["duration"].as_f64().unwrap() > 0.0);
    let e = lines[1]["error"].as_str().unwrap();
    assert!(e.contains("joint 1") && e.contains("max_velocity"), "{e}");
    assert!(lines[2]["error"].is_string());
    let out = arkad_stdin(
        &["otg", "--batch", "--dt", "0.1"],
        input.lines().next().unwrap(),
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["samples"].as_array().unwrap().len() > 2);
}

#[test]
fn otg_input_file_and_svg() {
    let case = tmp("case.json");
    let svg = tmp("otg.svg");
    std::fs::write(
        &case,
        r#"{"current": {"position": [0], "velocity": [0.5], "acceleration": [1]}, "target": {"position": [1]}, "max_velocity": [1], "max_acceleration": [2], "max_jerk": [10]}"#,
    )
    .unwrap();
    let v = json(&arkad(&[
        "otg",
        "--input",
        case.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]));
    assert!(v["duration"].as_f64().unwrap() > 0.0);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
}

#[test]
fn path_arc_with_ik() {
    let csv = tmp("path.csv");
    let out = arkad(&[
        "path",
        "arc",
        "puma560",
        "--points",
        "0.3566,-0.0808,1.3473;0.40,-0.03,1.36;0.42,0.0,1.30",
        "--rpy-start",
        "0.16,-0.78,0.24",
        "--rpy-end",
        "0.3,-0.6,0.2",
        "--law",
        "double-s",
        "--vmax",
        "0.2",
        "--amax",
        "0.5",
        "--jmax",
        "2",
        "--seed",
        "0.2,0.6,-0.5,0.3,0.7,-0.2",
        "--dt",
        "0.05",
        "--json",
    ]);
    let v = json(&out);
    let samples = v["samples"].as_array().unwrap();
    let last = samples.last().unwrap();
    let p = last["p"].as_array().unwrap();
    assert!((p[0].as_f64().unwrap() - 0.42).abs() < 1e-12);
    assert_eq!(last["q"].as_array().unwrap().len(), 6);
    assert!(last["frenet"]["defined"].as_bool().unwrap());
    let out = arkad(&[
        "path",
        "line",
        "puma560",
        "--points",
        "0.3566,-0.0808,1.3473;0.40,-0.03,1.36",
        "--vmax",
        "0.2",
        "--amax",
        "0.5",
        "--jmax",
        "2",
        "--seed",
        "0.2,0.6,-0.5,0.3,0.7,-0.2",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let header = std::fs::read_to_string(&csv)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string();
    assert!(
        header.starts_with("t,s,sd,sdd,x,y,z,") && header.ends_with("qdd6"),
        "{header}"
    );
    let out = arkad(&[
        "path",
        "arc",
        "puma560",
        "--points",
        "0,0,1;0,0,1.1;0,0,1.2",
        "--vmax",
        "1",
        "--amax",
        "1",
        "--jmax",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("collinear"));
}

/// A joint that must keep moving and a long rest-to-rest move have no common double-S
/// duration without reversal (exit 2, one line); `--allow-reversal` synchronises them, every
/// joint ending at its target state together.
#[test]
fn traj_allow_reversal_synchronises_moving_joints() {
    let base = [
        "traj", "double-s", "--q0", "0,0", "--q1", "1,1", "--v0", "1.5,0", "--v1", "1.5,0",
        "--vmax", "2", "--amax", "3", "--jmax", "10", "--dt", "0.001",
    ];
    let out = arkad(&base);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("no common value"), "{err}");
    let mut args = base.to_vec();
    args.extend(["--allow-reversal", "--json"]);
    let v = json(&arkad(&args));
    let t = v["duration"].as_f64().unwrap();
    let last = v["samples"].as_array().unwrap().last().unwrap();
    assert!((last["t"].as_f64().unwrap() - t).abs() < 1e-12);
    for (k, (q, qd)) in [(1.0, 1.5), (1.0, 0.0)].into_iter().enumerate() {
        assert!((last["q"][k].as_f64().unwrap() - q).abs() < 1e-9, "{last}");
        assert!(
            (last["qd"][k].as_f64().unwrap() - qd).abs() < 1e-9,
            "{last}"
        );
    }
    // Joint 1 reverses: its velocity changes sign on the way.
    let slowest = v["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["qd"][0].as_f64().unwrap())
        .fold(f64::MAX, f64::min);
    assert!(slowest < -1e-3, "lowest velocity {slowest}");
}

const MICRO_ARC: [&str; 13] = [
    "path",
    "arc",
    "puma560",
    "--points",
    "0.3566,-0.0808,1.3473;0.42,0.0,1.40;0.47,0.07,1.29",
    "--seed",
    "0.2,0.6,-0.5,0.3,0.7,-0.2",
    "--law",
    "poly5",
    "--duration",
    "1",
    "--dt",
    "0.002",
];

#[test]
fn path_micro_interpolation_reports_the_deviation_per_knot_period() {
    let mut args = MICRO_ARC.to_vec();
    args.extend(["--micro-interpolation", "--knot-spacing", "0.1", "--json"]);
    let v = json(&arkad(&args));
    assert_eq!(v["knot_spacing"].as_f64(), Some(0.1));
    assert_eq!(v["knots"].as_u64(), Some(11));
    assert!(v["knot_position_error"].as_f64().unwrap() < 1e-9);
    let sweep = v["sweep"].as_array().unwrap();
    assert!(sweep.len() >= 4);
    // Halving the period divides the deviation by about 4 once the period is small.
    let dev = |i: usize| sweep[i]["max_position_deviation"].as_f64().unwrap();
    let n = sweep.len();
    let ratio = dev(n - 2) / dev(n - 1);
    assert!((3.5..4.5).contains(&ratio), "{ratio}");

    let mut args = MICRO_ARC.to_vec();
    args.extend(["--micro-interpolation", "--tolerance", "1e-4", "--json"]);
    let v = json(&arkad(&args));
    assert_eq!(v["met"].as_bool(), Some(true));
    assert!(v["max_position_deviation"].as_f64().unwrap() <= 1e-4);

    let mut args = MICRO_ARC.to_vec();
    args.push("--micro-interpolation");
    let out = arkad(&args);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("--knot-spacing"));
}
