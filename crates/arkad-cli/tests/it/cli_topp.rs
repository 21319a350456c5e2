//! `arkad traj topp`, `arkad path … --law topp` and `arkad bench --only topp` as scripts use
//! them: the JSON keys, the CSV columns, the `s` column, exit codes 2 (bad input) and 3
//! (infeasible, with the status JSON).

use crate::common::*;

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("arkad-cli-topp-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A three-waypoint puma560 path, with or without an `s` column.
fn points(name: &str, with_s: bool) -> String {
    let p = tmp(name);
    let text = if with_s {
        "s,q1,q2,q3,q4,q5,q6\n0,0,0.2,-0.5,0,0.3,0\n0.2,0.4,0.1,-0.3,0.2,0.2,0.1\n1,0.8,0.3,-0.1,0.4,0.1,0.2\n"
    } else {
        "q1,q2,q3,q4,q5,q6\n0,0.2,-0.5,0,0.3,0\n0.4,0.1,-0.3,0.2,0.2,0.1\n0.8,0.3,-0.1,0.4,0.1,0.2\n"
    };
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

const LIMITS: [&str; 4] = ["--vmax", "2", "--amax", "8"];

#[test]
fn topp_json_keys_and_limits() {
    let pts = points("a.csv", false);
    let mut args = vec!["traj", "topp", "puma560", "--points", &pts, "--grid", "50"];
    args.extend(LIMITS);
    args.extend(["--rigid", "--dt", "0.01", "--json"]);
    let v = json(&arkad(&args));
    assert_eq!(v["status"], "ok");
    assert!(v["infeasible_at"].is_null());
    let duration = v["duration"].as_f64().unwrap();
    assert!(duration > 0.1, "{duration}");
    let (s, sd) = (
        v["grid"]["s"].as_array().unwrap(),
        v["grid"]["sd"].as_array().unwrap(),
    );
    assert_eq!((s.len(), sd.len()), (51, 51), "N + 1 grid points");
    assert_eq!(sd[0].as_f64(), Some(0.0));
    let samples = v["samples"].as_array().unwrap();
    let last = samples.last().unwrap();
    assert!((last["t"].as_f64().unwrap() - duration).abs() < 1e-12);
    for key in ["q", "qd", "qdd", "tau"] {
        assert_eq!(last[key].as_array().unwrap().len(), 6, "{key}");
    }
    // The end waypoint, and the velocity limit held at the samples up to the interpolation's
    // overshoot between grid points (a few % at N = 50).
    assert!((last["q"][0].as_f64().unwrap() - 0.8).abs() < 1e-9);
    let peak = samples
        .iter()
        .flat_map(|r| r["qd"].as_array().unwrap().clone())
        .map(|x| x.as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    assert!(peak > 1.5 && peak < 2.0 * 1.05, "peak |q̇| {peak}");
}

#[test]
fn topp_s_column_changes_the_path() {
    let (a, b) = (points("u.csv", false), points("s.csv", true));
    let run = |p: &str| {
        let mut args = vec![
            "traj", "topp", "puma560", "--points", p, "--rigid", "--json",
        ];
        args.extend(LIMITS);
        json(&arkad(&args))["duration"].as_f64().unwrap()
    };
    let (uniform, given) = (run(&a), run(&b));
    assert!(
        (uniform - given).abs() > 1e-3 * uniform,
        "the s column must be read: {uniform} vs {given}"
    );
}

#[test]
fn topp_csv_columns() {
    let pts = points("c.csv", false);
    let csv = tmp("out.csv");
    let mut args = vec!["traj", "topp", "puma560", "--points", &pts, "--csv"];
    args.push(csv.to_str().unwrap());
    args.extend(LIMITS);
    let out = arkad(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let header = text.lines().next().unwrap();
    let mut want = vec!["t".to_string()];
    for p in ["q", "qd", "qdd", "tau"] {
        want.extend((1..=6).map(|k| format!("{p}{k}")));
    }
    assert_eq!(header, want.join(","));
    let row: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row.len(), 25);
}

#[test]
fn topp_infeasible_is_exit_3_with_the_status() {
    // 1 % of panda's rated torques (87 N·m on the shoulder) cannot hold the arm up at the start.
    let pts = tmp("i.csv");
    std::fs::write(
        &pts,
        "q1,q2,q3,q4,q5,q6,q7\n0,0.5,0,-1.5,0,2,0.8\n0.3,0.6,0.1,-1.4,0.1,1.9,0.7\n",
    )
    .unwrap();
    let pts = pts.to_str().unwrap().to_string();
    let mut args = vec![
        "traj",
        "topp",
        "panda",
        "--points",
        &pts,
        "--rigid",
        "--torque-scale",
        "0.01",
    ];
    args.extend(LIMITS);
    args.push("--json");
    let out = arkad(&args);
    assert_eq!(out.status.code(), Some(3));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "infeasible");
    assert_eq!(v["infeasible_at"]["index"], 0);
    assert_eq!(v["infeasible_at"]["s"].as_f64(), Some(0.0));
    assert!(v["duration"].is_null());
    assert!(v["samples"].as_array().unwrap().is_empty());
    stderr_line(&out);
}

#[test]
fn topp_bad_csv_names_file_and_line() {
    let p = tmp("bad.csv");
    std::fs::write(&p, "q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0\n0.1,x,0,0,0,0\n").unwrap();
    let out = arkad(&["traj", "topp", "puma560", "--points", p.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr_line(&out);
    assert!(e.contains("bad.csv:3"), "{e}");
    // A decreasing s, a missing joint column, a stray column.
    for (name, text, want) in [
        (
            "dec.csv",
            "s,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n0.5,1,0,0,0,0,0\n0.4,2,0,0,0,0,0\n",
            "dec.csv:4",
        ),
        (
            "missing.csv",
            "q1,q2,q3,q4,q5\n0,0,0,0,0\n1,0,0,0,0\n",
            "q6",
        ),
        (
            "stray.csv",
            "t,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n1,1,0,0,0,0,0\n",
            "'t'",
        ),
        ("one.csv", "q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0\n", "two"),
    ] {
        let p = tmp(name);
        std::fs::write(&p, text).unwrap();
        let out = arkad(&["traj", "topp", "puma560", "--points", p.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let e = stderr_line(&out);
        assert!(e.contains(want) && e.contains(name), "{name}: {e}");
    }
    let pts = points("g.csv", false);
    for bad in [["--grid", "0"], ["--vmax", "1,2"], ["--torque-scale", "-1"]] {
        let mut args = vec!["traj", "topp", "puma560", "--points", &pts];
        args.extend(bad);
        let out = arkad(&args);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        stderr_line(&out);
    }
}

#[test]
fn path_law_topp_json() {
    let out = arkad(&[
        "path",
        "line",
        "puma560",
        "--points",
        "0.3566,-0.0808,1.3473;0.42,0.0,1.40",
        "--seed",
        "0.2,0.6,-0.5,0.3,0.7,-0.2",
        "--law",
        "topp",
        "--vmax",
        "0.05",
        "--dt",
        "0.01",
        "--json",
    ]);
    let v = json(&out);
    assert_eq!(v["status"], "ok");
    let samples = v["samples"].as_array().unwrap();
    assert!(samples.len() > 2);
    assert_eq!(samples[0]["tau"].as_array().unwrap().len(), 6);
    // 0.114 m at 0.05 m/s at most.
    assert!(
        v["duration"].as_f64().unwrap() > 0.114 / 0.05,
        "the speed limit binds"
    );
    let out = arkad(&[
        "path",
        "line",
        "puma560",
        "--points",
        "0.3566,-0.0808,1.3473;0.42,0.0,1.40",
        "--law",
        "topp",
        "--jmax",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    stderr_line(&out);
}

#[test]
fn bench_only_topp() {
    let v = json(&arkad(&[
        "bench", "panda", "--only", "topp", "--iters", "3", "--reps", "1", "--json",
    ]));
    assert!(v["topp"]["ns_per_call"].as_f64().unwrap() > 0.0);
    let case = &v["topp"]["case"];
    assert_eq!(case["grid"], 100);
    assert_eq!(case["paths"].as_array().unwrap().len(), 20);
    assert_eq!(case["taulim"].as_array().unwrap().len(), 7);
}
