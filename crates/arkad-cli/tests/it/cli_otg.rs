//! `arkad otg` and `arkad bench --otg-problems` (issue 19): the problem files of Ruckig's peer
//! harness are read and timed without a robot; bad files are one-line errors naming file:line.

use serde_json::Value;

use crate::common::{arkad, arkad_stdin, exits_with, json};

fn sample() -> String {
    arkad_testkit::data_dir()
        .join("otg/problems.random.sample.txt")
        .display()
        .to_string()
}

#[test]
fn bench_otg_problems_json_without_robot() {
    let f = sample();
    let out = arkad(&[
        "bench",
        "--otg-problems",
        &f,
        "--otg-problems",
        &f,
        "--reps",
        "3",
        "--json",
    ]);
    let v = json(&out);
    let list = v["otg_problems"].as_array().expect("a list");
    assert_eq!(list.len(), 2, "one entry per --otg-problems");
    for e in list {
        assert_eq!(e["file"].as_str(), Some(f.as_str()));
        assert_eq!(
            e["problems"].as_u64(),
            Some(20),
            "the sample holds 20 problems"
        );
        let ns = e["ns_per_call"].as_f64().expect("a number");
        // Any machine solves a 7-joint problem in well under 10 ms and above 10 ns.
        assert!(ns > 10.0 && ns < 1e7, "ns_per_call {ns}");
    }
}

#[test]
fn bench_otg_problems_text() {
    let out = arkad(&["bench", "--otg-problems", &sample(), "--reps", "1"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("problems.random.sample.txt"), "{text}");
}

#[test]
fn bench_otg_problems_bad_line_names_file_and_line() {
    let path = std::env::temp_dir().join(format!("arkad-otg-bad-{}.txt", std::process::id()));
    let good = std::fs::read_to_string(sample()).unwrap();
    let first = good.lines().next().unwrap();
    std::fs::write(&path, format!("{first}\n{first} 1.0\n")).unwrap();
    let p = path.display().to_string();
    let out = arkad(&["bench", "--otg-problems", &p]);
    let msg = exits_with(&out, 2);
    assert!(msg.contains(&format!("{p}:2")), "{msg}");
    assert!(msg.contains("64 numbers"), "{msg}");
    std::fs::write(&path, first.replacen(' ', " x ", 1)).unwrap();
    let msg = exits_with(&arkad(&["bench", "--otg-problems", &p]), 2);
    assert!(
        msg.contains(&format!("{p}:1")) && msg.contains("number 2"),
        "{msg}"
    );
    std::fs::remove_file(&path).ok();
}

#[test]
fn bench_without_robot_or_problems_is_bad_input() {
    // clap's own usage error (exit 2) names the missing ROBOT.
    let out = arkad(&["bench"]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("<ROBOT>"), "{e}");
}

/// Two joints, the second five times slower to its target than the first alone.
const BASE: &str = r#""current": {"position": [0, 0]}, "target": {"position": [1, 5]}, "max_velocity": [1, 1], "max_acceleration": [2, 2], "max_jerk": [10, 10]"#;

const VELOCITY: &str = r#"{"current": {"position": [0, 0]}, "target": {"velocity": [0.3, -0.3]}, "max_velocity": [1, 1], "max_acceleration": [2, 2], "max_jerk": [10, 10], "control_interface": "velocity"}"#;

fn durations(lines: &[String]) -> Vec<Value> {
    let out = arkad_stdin(&["otg", "--batch"], &(lines.join("\n") + "\n"));
    assert!(out.status.success());
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn otg_json_modes() {
    let lines: Vec<String> = [
        "",
        r#", "synchronization": "time""#,
        r#", "synchronization": "phase""#,
        r#", "synchronization": "none""#,
        r#", "enabled": [true, false]"#,
        r#", "synchronization": "sometimes""#,
        r#", "enabled": [true]"#,
    ]
    .iter()
    .map(|extra| format!("{{{BASE}{extra}}}"))
    .chain([VELOCITY.to_string()])
    .collect();
    let v = durations(&lines);
    let d = |i: usize| {
        v[i]["duration"]
            .as_f64()
            .unwrap_or_else(|| panic!("{}", v[i]))
    };
    // Time, phase and none all last as long as the slow joint (5 m at 1 m/s plus the ramps).
    assert!(d(0) > 5.0 && d(0) < 7.0, "{}", d(0));
    assert_eq!(d(1), d(0), "\"time\" is the default");
    assert!(
        (d(2) - d(0)).abs() <= 1e-12 * d(0),
        "phase: {} vs {}",
        d(2),
        d(0)
    );
    assert!(
        (d(3) - d(0)).abs() <= 1e-12 * d(0),
        "none: {} vs {}",
        d(3),
        d(0)
    );
    // With the slow joint disabled only the 1 m move counts.
    assert!(d(4) < 3.0, "{}", d(4));
    let e = v[5]["error"].as_str().expect("an error");
    assert!(e.contains("sometimes"), "{e}");
    let e = v[6]["error"].as_str().expect("an error");
    assert!(e.contains("enabled"), "{e}");
    // Velocity interface: ±0.3 m/s from rest with a_max 2, j_max 10 is a jerk ramp up to
    // √(0.3·10) < 2 m/s² and back, 2·√(0.3/10) s; no target position needed.
    assert!((d(7) - 2.0 * (0.03f64).sqrt()).abs() < 1e-12, "{}", d(7));
}
