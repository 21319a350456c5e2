//! Issue 15, the command line: no input ends a JSON-lines stream early or is answered with
//! `null`; an output path that cannot be written is bad input naming the flag and the path;
//! messages name the flag that was wrong; size arguments beyond their caps stop up front.

use std::path::PathBuf;

use serde_json::Value;

use crate::common::*;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("arkad-hardening-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The answer lines of a stream run that exited 0.
fn answers(args: &[&str], input: &[u8]) -> Vec<Value> {
    let out = arkad_stdin_bytes(args, input);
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

fn error_of(v: &Value) -> &str {
    v["error"]
        .as_str()
        .unwrap_or_else(|| panic!("not an error record: {v}"))
}

#[test]
fn every_stream_answers_non_utf8_and_empty_lines_with_an_error_record() {
    let streams: [(&[&str], &str); 3] = [
        (&["eval", "planar2r"], r#"{"q": [0.1, 0.2]}"#),
        (
            &["ik", "planar2r", "--batch"],
            r#"{"pose": [[1,0,0,0.5],[0,1,0,0.3],[0,0,1,0],[0,0,0,1]]}"#,
        ),
        (
            &["otg", "--batch"],
            r#"{"current": {"position": [0]}, "target": {"position": [1]}, "max_velocity": [1], "max_acceleration": [2], "max_jerk": [10]}"#,
        ),
    ];
    for (args, good) in streams {
        // A good line, Latin-1 bytes, an empty line, white space with CRLF, a good line
        // without a final newline.
        let mut input = format!("{good}\n").into_bytes();
        input.extend_from_slice(b"{\"q\": \"caf\xe9\"}\n\n  \r\n");
        input.extend_from_slice(good.as_bytes());
        let a = answers(args, &input);
        assert_eq!(a.len(), 5, "{args:?}: one answer per line: {a:?}");
        for k in [0, 4] {
            assert!(a[k].get("error").is_none(), "{args:?} line {k}: {}", a[k]);
        }
        assert!(error_of(&a[1]).contains("not UTF-8"), "{args:?}: {}", a[1]);
        for k in [2, 3] {
            assert!(error_of(&a[k]).contains("empty line"), "{args:?}: {}", a[k]);
        }
    }
}

#[test]
fn eval_names_an_unknown_key() {
    let a = answers(
        &["eval", "planar2r"],
        br#"{"q": [0.1, 0.2], "qdd_": [1, 2]}"#,
    );
    let e = error_of(&a[0]);
    assert!(e.contains("unknown key \"qdd_\""), "{e}");
}

#[test]
fn eval_never_answers_null() {
    // qd = 1e155: the Coriolis terms square it past f64::MAX.
    let a = answers(
        &["eval", "puma560"],
        b"{\"q\": [0,0,0,0,0,0], \"qd\": [1e155,1e155,1e155,1e155,1e155,1e155]}\n\
          {\"q\": [0,0,0,0,0,0], \"qd\": [1,1,1,1,1,1], \"qdd\": [1e308,1e308,1e308,1e308,1e308,1e308]}\n\
          {\"q\": [0,0,0,0,0,0], \"qd\": [1,1,1,1,1,1]}\n",
    );
    assert_eq!(a.len(), 3);
    let e = error_of(&a[0]);
    assert!(e.contains("overflows") && e.contains("qd"), "{e}");
    let e = error_of(&a[1]);
    assert!(e.contains("qdd"), "{e}");
    assert!(a[2].get("error").is_none());
    for v in &a {
        assert!(!v.to_string().contains("null"), "{v}");
    }
}

#[test]
fn an_unwritable_output_path_is_bad_input_naming_flag_and_path() {
    let missing = "/nonexistent-arkad-dir/x.svg";
    let dir = std::env::temp_dir();
    let dir = dir.to_str().unwrap();
    let report_file = tmp("a-file");
    std::fs::write(&report_file, "x").unwrap();
    let under_a_file = format!("{}/sub", report_file.display());
    let case = tmp("otg-case.json");
    std::fs::write(
        &case,
        r#"{"current": {"position": [0]}, "target": {"position": [1]}, "max_velocity": [1], "max_acceleration": [2], "max_jerk": [10]}"#,
    )
    .unwrap();
    let runs: Vec<(Vec<&str>, &str, &str)> = vec![
        (
            vec![
                "manipulability",
                "planar2r",
                "--q",
                "0.1,0.2",
                "--svg",
                missing,
            ],
            "--svg",
            missing,
        ),
        (
            vec!["workspace", "planar2r", "--samples", "100", "--svg", dir],
            "--svg",
            dir,
        ),
        (
            vec![
                "simulate",
                "planar2r",
                "--duration",
                "0.01",
                "--out",
                missing,
            ],
            "--out",
            missing,
        ),
        (
            vec!["simulate", "planar2r", "--duration", "0.01", "--svg", dir],
            "--svg",
            dir,
        ),
        (vec!["excite", "planar2r", "--out", dir], "--out", dir),
        (
            vec!["info", "planar2r", "--export", "toml", "--out", missing],
            "--out",
            missing,
        ),
        (
            vec!["otg", "--input", case.to_str().unwrap(), "--svg", missing],
            "--svg",
            missing,
        ),
        (
            vec![
                "path",
                "line",
                "planar2r",
                "--points",
                "0.5,0.3,0;0.6,0.3,0",
                "--csv",
                dir,
            ],
            "--csv",
            dir,
        ),
        (
            vec!["calibrate", "puma560", "--simulate", "10", "--data", dir],
            "--data",
            dir,
        ),
        (
            vec!["calibrate", "puma560", "--data", "x.csv", "--out", missing],
            "--out",
            missing,
        ),
        (
            vec![
                "identify",
                "planar2r",
                "--data",
                "x.csv",
                "--report",
                under_a_file.as_str(),
            ],
            "--report",
            under_a_file.as_str(),
        ),
        (
            vec![
                "parallel", "delta", "fk", "--angles", "0,0,0", "--svg", missing,
            ],
            "--svg",
            missing,
        ),
        (
            vec![
                "traj",
                "poly5",
                "--q0",
                "0",
                "--q1",
                "1",
                "--duration",
                "1",
                "--csv",
                dir,
            ],
            "--csv",
            dir,
        ),
        (
            vec![
                "traj",
                "trapezoid",
                "--q0",
                "0",
                "--q1",
                "1",
                "--vmax",
                "1",
                "--amax",
                "2",
                "--svg",
                missing,
            ],
            "--svg",
            missing,
        ),
        (
            vec!["traj", "spline", "--points", "x.csv", "--svg", missing],
            "--svg",
            missing,
        ),
        (
            vec![
                "traj", "topp", "planar2r", "--points", "x.csv", "--csv", dir,
            ],
            "--csv",
            dir,
        ),
        (
            vec![
                "traj", "topp", "planar2r", "--points", "x.csv", "--svg", missing,
            ],
            "--svg",
            missing,
        ),
        (
            vec!["report", "planar2r", "--out", report_file.to_str().unwrap()],
            "--out",
            report_file.to_str().unwrap(),
        ),
    ];
    for (args, flag, path) in runs {
        let line = exits_with(&arkad(&args), 2);
        assert!(line.contains(&format!("{flag} {path}")), "{args:?}: {line}");
    }
    assert!(!std::path::Path::new("x.csv").exists());
}

#[test]
fn messages_name_the_flag_that_was_wrong() {
    let seed = exits_with(
        &arkad(&["ik", "planar2r", "--pose", "0.5,0.3,0,0,0,0", "--seed", "0"]),
        2,
    );
    assert!(seed.contains("--seed:") && !seed.contains("--q:"), "{seed}");
    let q0 = exits_with(&arkad(&["simulate", "planar2r", "--q0", "0"]), 2);
    assert!(q0.contains("--q0:"), "{q0}");
    let q0 = exits_with(&arkad(&["simulate", "planar2r", "--q0", "0,x"]), 2);
    assert!(q0.contains("--q0:"), "{q0}");
    let seed = exits_with(
        &arkad(&[
            "path",
            "line",
            "planar2r",
            "--points",
            "0.5,0.3,0;0.6,0.3,0",
            "--seed",
            "1",
        ]),
        2,
    );
    assert!(seed.contains("--seed:"), "{seed}");
}

#[test]
fn too_few_rows_name_the_file_and_how_many_are_needed() {
    // Two samples of a 2-joint arm: 4 equations for its 13 base parameters (7 samples).
    let log = tmp("short-log.csv");
    std::fs::write(
        &log,
        "t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n0,0,0,1,1,0,0,1,1\n0.1,0.1,0.1,1,1,0,0,1,1\n",
    )
    .unwrap();
    let line = exits_with(
        &arkad(&["identify", "planar2r", "--data", log.to_str().unwrap()]),
        2,
    );
    assert!(
        line.contains(log.to_str().unwrap()) && line.contains("at least 7 samples"),
        "{line}"
    );
    // Three poses of the Puma: 18 equations for 18 identifiable parameters (4 needed).
    let poses = tmp("three-poses.csv");
    let p = poses.to_str().unwrap();
    assert!(
        arkad(&["calibrate", "puma560", "--simulate", "3", "--data", p])
            .status
            .success()
    );
    let line = exits_with(&arkad(&["calibrate", "puma560", "--data", p]), 2);
    assert!(
        line.contains(&format!("--data {p}")) && line.contains("at least 4 measurements"),
        "{line}"
    );
}

#[test]
fn size_arguments_beyond_their_caps_stop_up_front() {
    let out = tmp("report");
    let out = out.to_str().unwrap();
    let runs: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "report",
                "planar2r",
                "--out",
                out,
                "--samples",
                "100000000000",
            ],
            "--samples 100000000000",
        ),
        (
            vec![
                "report",
                "planar2r",
                "--out",
                out,
                "--bench-iters",
                "100000000000000",
            ],
            "--bench-iters 100000000000000",
        ),
        (
            vec!["workspace", "planar2r", "--samples", "1000000000000"],
            "--samples 1000000000000",
        ),
        (
            vec![
                "workspace",
                "planar2r",
                "--dexterous",
                "--points",
                "1000000000",
            ],
            "--points 1000000000",
        ),
        (
            vec![
                "calibrate",
                "puma560",
                "--simulate",
                "10000000000",
                "--data",
                "x.csv",
            ],
            "--simulate 10000000000",
        ),
        (
            vec!["bench", "planar2r", "--iters", "100000000000000"],
            "--iters 100000000000000",
        ),
        (
            vec!["bench", "planar2r", "--ik-targets", "100000000000"],
            "--ik-targets 100000000000",
        ),
        (
            vec!["excite", "planar2r", "--dt", "1e-9"],
            "--dt 0.000000001",
        ),
        (
            vec![
                "simulate",
                "planar2r",
                "--q0",
                "0,0",
                "--dt",
                "1e-9",
                "--duration",
                "100",
            ],
            "--dt 0.000000001",
        ),
    ];
    for (args, named) in runs {
        let started = std::time::Instant::now();
        let line = exits_with(&arkad(&args), 2);
        assert!(
            line.contains(named) && line.contains("above the cap of"),
            "{args:?}: {line}"
        );
        // Up front: no sampling, no timing loop ran (a debug build starts in well under 10 s).
        assert!(started.elapsed().as_secs() < 10, "{args:?}");
    }
    assert!(!std::path::Path::new("x.csv").exists());
    // A stream answers the line instead of stopping.
    let a = answers(
        &["otg", "--batch", "--dt", "1e-12"],
        br#"{"current": {"position": [0]}, "target": {"position": [1]}, "max_velocity": [1], "max_acceleration": [2], "max_jerk": [10]}"#,
    );
    let e = error_of(&a[0]);
    assert!(
        e.contains("--dt") && e.contains("above the cap of 1e7"),
        "{e}"
    );
}

#[test]
fn path_dt_too_small_names_the_flag_the_sample_count_and_the_cap() {
    // A 0.1 m line at the default law takes about a second: 1e-9 s steps are ~10⁹ samples.
    let line = exits_with(
        &arkad(&[
            "path",
            "line",
            "planar2r",
            "--points",
            "0.5,0.3,0;0.6,0.3,0",
            "--vmax",
            "0.1",
            "--amax",
            "1",
            "--dt",
            "1e-9",
        ]),
        2,
    );
    assert!(
        line.contains("--dt 0.000000001 over") && line.contains("samples, above the cap of 1e7"),
        "{line}"
    );
}
