//! `arkad calibrate` as a user runs it: simulate data, calibrate, write the TOML, read it back
//! with `arkad eval`; the JSON keys, the exit codes and the one-line errors.
//!
//! Tolerance: `arkad eval` on the written TOML reproduces the calibrated model's forward
//! kinematics (rebuilt from the JSON errors, which serde_json prints exactly) to 1e-12.

use crate::common::*;
use arkad::calibration::read_measurements_file;
use arkad::calibration::CalibrationModel;
use arkad::kinematics::ee_pose;
use arkad::model::robots::builtin;
use arkad::spatial::{Transform, TransformExt};
use serde_json::Value;

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("arkad-cli-calibrate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const TOOL: &str = "0.03,-0.02,0.12,0.1,0,0.2";

#[test]
fn simulate_calibrate_and_evaluate_the_written_robot() {
    let (data, truth, out) = (tmp("poses.csv"), tmp("truth.toml"), tmp("calibrated.toml"));
    let check = tmp("check.csv");
    let s = |p: &std::path::Path| p.display().to_string();
    let sim = json(&arkad(&[
        "calibrate",
        "puma560",
        "--tool",
        TOOL,
        "--simulate",
        "50",
        "--data",
        &s(&data),
        "--validate",
        &s(&check),
        "--out",
        &s(&truth),
        "--json",
    ]));
    assert_eq!(sim["poses"].as_u64(), Some(50));
    assert_eq!(sim["errors"].as_array().unwrap().len(), 36);
    let v = json(&arkad(&[
        "calibrate",
        "puma560",
        "--tool",
        TOOL,
        "--data",
        &s(&data),
        "--out",
        &s(&out),
        "--select",
        "12",
        "--validate",
        &s(&check),
        "--json",
    ]));
    // Validation on other poses of the same robot: down to the noise (√3·50 µm RMS).
    let val = &v["validation"];
    assert_eq!(val["poses"].as_u64(), Some(50));
    assert!(
        val["rms_position_after"].as_f64().unwrap() < 1.2e-4,
        "{val}"
    );
    assert!(val["rms_position_before"].as_f64().unwrap() > 1e-3, "{val}");
    assert_eq!(v["status"], "converged");
    assert_eq!(v["kind"], "pose");
    let after = v["rms_position_after"].as_f64().unwrap();
    assert!(after < 2e-4 && v["rms_position_before"].as_f64().unwrap() > 10.0 * after);
    assert!(v["observability_index"].as_f64().unwrap() > 0.0);
    let lost: Vec<&str> = v["unidentifiable"]
        .as_array()
        .unwrap()
        .iter()
        .map(|u| u["name"].as_str().unwrap())
        .collect();
    assert!(
        lost.contains(&"link1.theta") && lost.contains(&"link1.d"),
        "{lost:?}"
    );
    let sel = &v["selection"];
    assert_eq!(sel["rows"].as_array().unwrap().len(), 12);
    assert!(sel["observability_index"].as_f64() >= sel["first_rows_observability_index"].as_f64());
    // The written robot, evaluated by `arkad eval`, is the calibrated model.
    let nominal = builtin("puma560")
        .unwrap()
        .with_tool(Transform::from_xyz_rpy(
            [0.03, -0.02, 0.12],
            [0.1, 0.0, 0.2],
        ));
    let cal = CalibrationModel::new(&nominal).unwrap();
    let errors: Vec<f64> = v["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["error"].as_f64().unwrap())
        .collect();
    let model = cal.model(&errors).unwrap();
    let mut d = model.data();
    let (measured, _) = read_measurements_file(&data, 6).unwrap();
    let input: String = measured
        .iter()
        .take(5)
        .map(|m| format!("{}\n", serde_json::json!({ "q": m.q })))
        .collect();
    let reply = arkad_stdin(&["eval", &s(&out)], &input);
    assert!(reply.status.success());
    for (line, m) in String::from_utf8(reply.stdout)
        .unwrap()
        .lines()
        .zip(&measured)
    {
        let e: Value = serde_json::from_str(line).unwrap();
        let t = ee_pose(&model, &mut d, &m.q).unwrap().to_rows();
        for i in 0..4 {
            for j in 0..4 {
                let x = e["ee_pose"][i][j].as_f64().unwrap();
                assert!((x - t[i][j]).abs() < 1e-12, "{i},{j}: {x} vs {}", t[i][j]);
            }
        }
    }
    // Positions only: the tool orientation is reported as not seen.
    let v = json(&arkad(&[
        "calibrate",
        "puma560",
        "--tool",
        TOOL,
        "--data",
        &s(&data),
        "--positions-only",
        "--json",
    ]));
    assert_eq!(v["kind"], "position");
    assert!(v["rms_orientation_after"].is_null());
    let tool_yaw = v["unidentifiable"]
        .as_array()
        .unwrap()
        .iter()
        .find(|u| u["name"] == "tool.yaw")
        .unwrap();
    assert!(tool_yaw["reason"]
        .as_str()
        .unwrap()
        .contains("tool orientation"));
}

#[test]
fn bad_data_gives_one_line_with_file_and_line() {
    let bad = tmp("bad.csv");
    let s = bad.display().to_string();
    std::fs::write(&bad, "q1,q2,x,y,z\n").unwrap();
    let out = arkad(&["calibrate", "puma560", "--data", &s]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains(&format!("{s}:1:")));
    std::fs::write(
        &bad,
        "q1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,1,2,3\n0,0,0,0,0,x,1,2,3\n",
    )
    .unwrap();
    let out = arkad(&["calibrate", "puma560", "--data", &s]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains(&format!("{s}:3:")));
    let out = arkad(&["calibrate", "ur5", "--data", &s]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("no DH table"));
}
