//! `arkad ik --method algebraic`: all 16 solutions of the Manocha & Canny example, the batch
//! contract, degenerate special arms, non-6R models, and the `ik_algebraic` bench key.

use crate::common::*;
use serde_json::Value;

/// Manocha & Canny 1994's hand pose (four decimals; the CLI makes the rotation orthonormal).
const POSE: &str =
    "-0.7601,-0.6416,0.1022,-1.1401,0.1333,0,0.9910,0,-0.6359,0.7669,0.0855,0,0,0,0,1";

fn rows(pose: &str) -> Value {
    let v: Vec<f64> = pose.split(',').map(|s| s.parse().unwrap()).collect();
    serde_json::json!([&v[0..4], &v[4..8], &v[8..12], &v[12..16]])
}

#[test]
fn all_16_solutions_of_the_published_example() {
    let matrix = format!("--matrix={POSE}");
    let v = json(&arkad(&[
        "ik",
        "manocha-canny",
        &matrix,
        "--method",
        "algebraic",
        "--all",
        "--json",
    ]));
    assert_eq!(v["status"], "converged");
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 16);
    for s in sols {
        assert!(s["residual_pos"].as_f64().unwrap() < 1e-9);
        assert!(s["residual_rot"].as_f64().unwrap() < 1e-9);
        assert_eq!(s["q"].as_array().unwrap().len(), 6);
    }
    let text = arkad(&[
        "ik",
        "manocha-canny",
        &matrix,
        "--method",
        "algebraic",
        "--all",
    ]);
    assert!(text.status.success());
    let out = String::from_utf8_lossy(&text.stdout);
    assert!(out.contains("algebraic (solved; "), "{out}");
    assert!(out.contains("16 solutions:"), "{out}");
}

#[test]
fn batch_lines_carry_every_solution() {
    let line = serde_json::json!({ "pose": rows(POSE) }).to_string();
    let input = format!("{line}\n{{\"pose\": 3}}\n{line}\n");
    let out = arkad_stdin(
        &[
            "ik",
            "manocha-canny",
            "--method",
            "algebraic",
            "--all",
            "--batch",
        ],
        &input,
    );
    assert!(out.status.success());
    let lines: Vec<Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    for k in [0, 2] {
        assert_eq!(lines[k]["status"], "converged");
        assert_eq!(lines[k]["solutions"].as_array().unwrap().len(), 16);
        for key in ["q", "residual_pos", "residual_rot", "iterations", "time_us"] {
            assert!(!lines[k][key].is_null(), "{key}");
        }
    }
    assert!(lines[1]["error"].is_string());
}

#[test]
fn special_arms_are_degenerate_and_other_models_are_refused() {
    let out = arkad(&[
        "ik",
        "puma560",
        "--pose",
        "0.4,0.1,0.3,0,1.2,0",
        "--method",
        "algebraic",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "degenerate");
    assert!(stderr_line(&out).contains("degenerate"));
    let out = arkad(&[
        "ik",
        "panda",
        "--pose",
        "0.4,0.1,0.3,0,1.2,0",
        "--method",
        "algebraic",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("6 revolute joints"));
}

#[test]
fn bench_times_the_algebraic_solver() {
    let v = json(&arkad(&[
        "bench",
        "manocha-canny",
        "--iters",
        "100",
        "--reps",
        "2",
        "--ik-targets",
        "20",
        "--json",
    ]));
    assert!(v["ns_per_call"]["ik_algebraic"].as_f64().unwrap() > 0.0);
    let ik = v["ik"].as_array().unwrap();
    let alg = ik.iter().find(|s| s["method"] == "algebraic").unwrap();
    assert_eq!(alg["targets"], 20);
    assert_eq!(alg["solve_rate"], 1.0);
    let puma = json(&arkad(&[
        "bench",
        "puma560",
        "--iters",
        "50",
        "--reps",
        "1",
        "--ik-targets",
        "0",
        "--json",
    ]));
    assert!(puma["ns_per_call"]["ik_algebraic"].is_null());
}
