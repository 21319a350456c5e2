//! Collision checks where results are made: `ik --collision-free` (analytic `--all`,
//! `--batch`, errors), the first colliding sample of `traj topp` (the
//! check `path` shares), and `workspace --collision-free`.

use std::path::PathBuf;

use serde_json::Value;

use crate::common::{arkad, arkad_stdin, exits_with, json};

const PANDA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/data/robots/example-robot-data/robots/panda_description/urdf/panda.urdf"
);
/// Free, the SRDF's default state.
const HOME: &str = "0,-0.785398,0,-2.35619,0,1.5707,0.785398";
/// Folded onto the base: the hand meets link 0 or 1.
const FOLDED: &str = "0,1.7,0,-3.0,0,0,0";

/// `arkad COMMAND PANDA --ee panda_hand_tcp ARGS…` (`args[0]` is the command).
fn panda(args: &[&str]) -> Vec<String> {
    panda_after(&args[..1], &args[1..])
}

/// `arkad WORDS… PANDA --ee panda_hand_tcp ARGS…` (for `path line`, `traj topp`).
fn panda_after(words: &[&str], args: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = words.iter().map(|s| s.to_string()).collect();
    v.extend([PANDA.to_string(), "--ee".into(), "panda_hand_tcp".into()]);
    v.extend(args.iter().map(|s| s.to_string()));
    v
}

fn run(args: &[String]) -> std::process::Output {
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    arkad(&a)
}

/// A fresh directory for the files of one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("arkad-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The end-effector pose at q as `--matrix` text.
fn pose_of(q: &str) -> String {
    let v = json(&run(&panda(&["fk", "--q", q, "--json"])));
    let m = v["pose"].as_array().unwrap();
    m.iter()
        .flat_map(|row| row.as_array().unwrap().iter().map(|x| x.to_string()))
        .collect::<Vec<_>>()
        .join(",")
}

fn in_collision(q: &[f64]) -> bool {
    let text: Vec<String> = q.iter().map(f64::to_string).collect();
    let v = json(&run(&panda(&[
        "collision",
        "--q",
        &text.join(","),
        "--json",
    ])));
    v["in_collision"].as_bool().unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// A seed for the batch line.
const COLLIDING: &str = "0.3,0.9,0.2,-2.9,1.5,0.4,0.3";

#[test]
fn ik_collision_free_batch_marks_every_line() {
    let matrix = pose_of(COLLIDING);
    let m: Vec<f64> = matrix.split(',').map(|x| x.parse().unwrap()).collect();
    let rows: Vec<Vec<f64>> = m.chunks(4).map(<[f64]>::to_vec).collect();
    let seed: Vec<f64> = COLLIDING.split(',').map(|x| x.parse().unwrap()).collect();
    let line = serde_json::json!({"pose": rows, "seed": seed});
    let input = format!("{line}\nnot json\n");
    let mut args = panda(&["ik", "--batch", "--collision-free", "--timeout-ms", "2000"]);
    args.push("--hull".into());
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = arkad_stdin(&a, &input);
    assert!(out.status.success());
    let lines: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["status"], "converged", "{}", lines[0]);
    assert_eq!(lines[0]["collision"], false);
    assert!(lines[1]["error"].is_string());
}

/// A planar 2R arm of two boxes and a ball at the elbow of one of its two solutions: `--all`
/// marks that one with the pair, the reply is the free one; with the ball at the target
/// itself every solution collides: `in_collision`, exit 3.
#[test]
fn ik_all_marks_analytic_solutions() {
    let dir = scratch("ik-marks");
    let urdf = dir.join("two_boxes.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="two_boxes">
  <link name="base"/>
  <link name="upper"><collision><origin xyz="0.5 0 0"/><geometry><box size="0.9 0.05 0.05"/></geometry></collision></link>
  <link name="fore"><collision><origin xyz="0.5 0 0"/><geometry><box size="0.9 0.05 0.05"/></geometry></collision></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="1 0 0"/></joint>
</robot>"#,
    )
    .unwrap();
    let scene = |name: &str, xyz: [f64; 3]| {
        let p = dir.join(name);
        std::fs::write(
            &p,
            format!(
                "[[obstacle]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.1\nxyz = [{}, {}, {}]\n",
                xyz[0], xyz[1], xyz[2]
            ),
        )
        .unwrap();
        p
    };
    // The target of q = (0.3, 1.0); the ball just beyond that solution's elbow.
    let (q1, q2) = (0.3f64, 1.0f64);
    let tip = [q1.cos() + (q1 + q2).cos(), q1.sin() + (q1 + q2).sin()];
    let elbow = scene("elbow.toml", [q1.cos(), q1.sin(), 0.0]);
    let pose = format!("{},{},0,0,0,{}", tip[0], tip[1], q1 + q2);
    let urdf = urdf.to_str().unwrap();
    let v = json(&arkad(&[
        "ik",
        urdf,
        "--ee",
        "tip",
        "--pose",
        &pose,
        "--seed",
        "0.3,1.0",
        "--all",
        "--collision-free",
        "--scene",
        elbow.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(v["status"], "converged", "{v}");
    assert_eq!(v["collision"], false);
    let solutions = v["solutions"].as_array().unwrap();
    assert_eq!(solutions.len(), 2, "{v}");
    let blocked: Vec<&Value> = solutions
        .iter()
        .filter(|s| s["collision"] == true)
        .collect();
    assert_eq!(blocked.len(), 1, "{v}");
    assert_eq!(
        blocked[0]["collision_pair"],
        serde_json::json!(["upper", "ball"])
    );
    assert!((floats(&blocked[0]["q"])[0] - q1).abs() < 1e-9);
    assert!((floats(&v["q"])[0] - q1).abs() > 0.1);
    let free: Vec<&Value> = solutions
        .iter()
        .filter(|s| s["collision"] == false)
        .collect();
    assert_eq!(free[0]["collision_pair"], Value::Null);

    let at_tip = scene("tip.toml", [tip[0], tip[1], 0.0]);
    let out = arkad(&[
        "ik",
        urdf,
        "--ee",
        "tip",
        "--pose",
        &pose,
        "--collision-free",
        "--scene",
        at_tip.to_str().unwrap(),
    ]);
    let e = exits_with(&out, 3);
    assert!(e.contains("collides") && e.contains("ball"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn ik_collision_errors_are_one_line_exit_2() {
    let e = exits_with(
        &arkad(&[
            "ik",
            "puma560",
            "--pose",
            "0.5,0.1,0.3,0,0,0",
            "--collision-free",
        ]),
        2,
    );
    assert!(e.contains("no collision geometry"), "{e}");
    let e = exits_with(
        &arkad(&["ik", "puma560", "--pose", "0.5,0.1,0.3,0,0,0", "--hull"]),
        2,
    );
    assert!(e.contains("--collision-free"), "{e}");
}

#[test]
fn traj_topp_reports_the_first_colliding_sample() {
    let dir = scratch("topp-fold");
    let points = dir.join("points.csv");
    let home: Vec<f64> = HOME.split(',').map(|x| x.parse().unwrap()).collect();
    let folded: Vec<f64> = FOLDED.split(',').map(|x| x.parse().unwrap()).collect();
    let mut text = String::from("q1,q2,q3,q4,q5,q6,q7\n");
    for k in 0..=4 {
        let s = k as f64 / 4.0;
        let row: Vec<String> = home
            .iter()
            .zip(&folded)
            .map(|(a, b)| (a + s * (b - a)).to_string())
            .collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    std::fs::write(&points, text).unwrap();
    let mut args = panda_after(&["traj", "topp"], &["--json", "--dt", "0.01", "--hull"]);
    args.extend(["--points".to_string(), points.to_str().unwrap().to_string()]);
    let v = json(&run(&args));
    assert_eq!(v["status"], "ok", "{}", v["status"]);
    assert_eq!(v["collision_checked"], true);
    let hit = &v["first_collision"];
    assert!(hit.is_object(), "{hit}");
    let k = hit["sample"].as_u64().unwrap() as usize;
    assert!(k > 0);
    let q = floats(&v["samples"][k]["q"]);
    assert!(in_collision(&q));
    assert!(!in_collision(&floats(&v["samples"][k - 1]["q"])));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn workspace_collision_free_drops_samples() {
    let v = json(&run(&panda(&[
        "workspace",
        "--samples",
        "2000",
        "--resolution",
        "10",
        "--collision-free",
        "--hull",
        "--json",
    ])));
    assert_eq!(v["collision_free"], true);
    let dropped = v["dropped_samples"].as_u64().unwrap();
    assert!(dropped > 0, "{v}");
    assert_eq!(v["samples"].as_u64().unwrap() + dropped, 2000);
    let plain = json(&run(&panda(&[
        "workspace",
        "--samples",
        "2000",
        "--resolution",
        "10",
        "--json",
    ])));
    assert!(plain.get("dropped_samples").is_none());
    assert_eq!(plain["samples"], 2000);
    let e = exits_with(&arkad(&["workspace", "puma560", "--scene", "x.toml"]), 2);
    assert!(e.contains("--collision-free"), "{e}");
}

/// `arkad collision PANDA --q Q --json ARGS…`'s verdict.
fn in_collision_with(q: &[f64], args: &[&str]) -> bool {
    let text: Vec<String> = q.iter().map(f64::to_string).collect();
    let joined = text.join(",");
    let mut all = vec!["collision", "--q", joined.as_str(), "--json"];
    all.extend_from_slice(args);
    let v = json(&run(&panda(&all)));
    v["in_collision"].as_bool().unwrap()
}

/// Checks `"first_collision"` of a sampled answer `v` with samples `v["samples"][k]["q"]`,
/// `["t"]`: the four keys, sample k the first one `arkad collision ARGS…` finds colliding
/// (k − 1 free), its time, and the pair one of the colliding pairs there. Returns the pair.
fn check_first_collision(v: &Value, args: &[&str]) -> (String, String) {
    assert_eq!(v["collision_checked"], true, "{}", v["first_collision"]);
    let hit = &v["first_collision"];
    let mut keys: Vec<&str> = hit
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    keys.sort_unstable();
    assert_eq!(keys, ["a", "b", "sample", "t"]);
    let k = hit["sample"].as_u64().unwrap() as usize;
    assert!(k > 0, "the first sample already collides: {hit}");
    let sample = &v["samples"][k];
    assert_eq!(hit["t"], sample["t"]);
    let q = floats(&sample["q"]);
    assert!(in_collision_with(&q, args), "sample {k} is free: {hit}");
    assert!(!in_collision_with(&floats(&v["samples"][k - 1]["q"]), args));
    let text: Vec<String> = q.iter().map(f64::to_string).collect();
    let joined = text.join(",");
    let mut all = vec!["collision", "--q", joined.as_str(), "--json"];
    all.extend_from_slice(args);
    let there = json(&run(&panda(&all)));
    let (a, b) = (hit["a"].as_str().unwrap(), hit["b"].as_str().unwrap());
    assert!(
        there["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p["a"] == a && p["b"] == b && p["collision"] == true),
        "{a} – {b} does not collide at sample {k}"
    );
    (a.to_string(), b.to_string())
}

/// A straight move of the tool centre point from HOME's, 0.3 m along y at HOME's
/// orientation: free of self-collision; with a ball on the line, the hand meets it.
#[test]
fn path_reports_the_first_colliding_sample() {
    let line = |extra: &[&str]| {
        let mut args = panda_after(
            &["path", "line"],
            &[
                "--seed",
                HOME,
                "--points",
                "0.30687,0,0.48688;0.30687,0.3,0.48688",
                "--vmax",
                "0.5",
                "--amax",
                "2",
                "--jmax",
                "20",
                "--dt",
                "0.02",
                "--json",
            ],
        );
        args.extend(extra.iter().map(|s| s.to_string()));
        json(&run(&args))
    };
    let free = line(&[]);
    assert_eq!(free["collision_checked"], true);
    assert_eq!(free["first_collision"], Value::Null);
    assert!(free["samples"].as_array().unwrap().len() > 10);

    let dir = scratch("path-ball");
    let scene = dir.join("ball.toml");
    std::fs::write(
        &scene,
        "[[obstacle]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.03\nxyz = [0.30687, 0.25, 0.48688]\n",
    )
    .unwrap();
    let scene = scene.to_str().unwrap();
    let hit = line(&["--scene", scene]);
    let (a, b) = check_first_collision(&hit, &["--scene", scene]);
    assert_eq!(b, "ball", "{a} – {b}");
    // The same joint motion: the ball only adds pairs.
    assert_eq!(hit["samples"], free["samples"]);
    std::fs::remove_dir_all(&dir).ok();
}

/// `traj topp` on exact meshes: a move that folds the arm onto its base reports the first
/// colliding sample and pair; a small move around HOME reports none.
#[test]
fn traj_topp_first_collision_on_exact_meshes() {
    let dir = scratch("topp-exact");
    let home: Vec<f64> = HOME.split(',').map(|x| x.parse().unwrap()).collect();
    let folded: Vec<f64> = FOLDED.split(',').map(|x| x.parse().unwrap()).collect();
    let topp = |name: &str, to: &[f64]| {
        let points = dir.join(name);
        let mut text = String::from("q1,q2,q3,q4,q5,q6,q7\n");
        for k in 0..=4 {
            let s = k as f64 / 4.0;
            let row: Vec<String> = home
                .iter()
                .zip(to)
                .map(|(a, b)| (a + s * (b - a)).to_string())
                .collect();
            text.push_str(&row.join(","));
            text.push('\n');
        }
        std::fs::write(&points, text).unwrap();
        let mut args = panda_after(&["traj", "topp"], &["--json", "--dt", "0.01"]);
        args.extend(["--points".to_string(), points.to_str().unwrap().to_string()]);
        let v = json(&run(&args));
        assert_eq!(v["status"], "ok", "{}", v["status"]);
        v
    };
    let near: Vec<f64> = home
        .iter()
        .enumerate()
        .map(|(i, x)| if i == 0 { x + 0.5 } else { *x })
        .collect();
    let free = topp("near.csv", &near);
    assert_eq!(free["collision_checked"], true);
    assert_eq!(free["first_collision"], Value::Null);
    let fold = topp("fold.csv", &folded);
    check_first_collision(&fold, &[]);
    std::fs::remove_dir_all(&dir).ok();
}

/// Σ max(0, d₀ − d)² over the pairs of `arkad collision` at `q` (the penalty the collision
/// secondary goal decreases, `arkad::collision::CollisionAvoidance`), and the minimum distance.
fn penalty(q: &[f64], d0: f64) -> (f64, f64) {
    let text: Vec<String> = q.iter().map(f64::to_string).collect();
    let v = json(&run(&panda(&[
        "collision",
        "--q",
        &text.join(","),
        "--json",
    ])));
    let sum = v["pairs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (d0 - p["distance"].as_f64().unwrap()).max(0.0).powi(2))
        .sum();
    (sum, v["min_distance"].as_f64().unwrap())
}

/// A configuration of the coal reference whose closest pair is 14 mm apart (sample 84).
const CLOSE: &str = "1.4392,0.3509,0.5467,-2.6965,0.4720,0.7404,-1.1907";

/// `ik --secondary collision`: from a seed that solves the pose with a pair 14 mm apart, the
/// null-space refinement returns a solution of the same pose (to the solver's tolerance) whose
/// pairs are farther apart — the penalty Σ max(0, d₀ − d)² strictly smaller, the minimum
/// distance larger — for the default d₀ (5 cm) and for `--d0 0.1`. The refinement keeps a step
/// only when the penalty falls, so "no worse" is guaranteed and "better" shows it acted.
#[test]
fn ik_secondary_collision_moves_pairs_apart() {
    let matrix = pose_of(CLOSE);
    let target: Vec<f64> = matrix.split(',').map(|x| x.parse().unwrap()).collect();
    let seed: Vec<f64> = CLOSE.split(',').map(|x| x.parse().unwrap()).collect();
    let plain = json(&run(&panda(&[
        "ik", "--matrix", &matrix, "--seed", CLOSE, "--json",
    ])));
    assert_eq!(plain["status"], "converged");
    let q_plain = floats(&plain["q"]);
    for (d0, extra) in [(0.05, None), (0.1, Some("0.1"))] {
        let mut args = panda(&[
            "ik",
            "--matrix",
            &matrix,
            "--seed",
            CLOSE,
            "--secondary",
            "collision",
            "--json",
        ]);
        if let Some(d) = extra {
            args.extend(["--d0".to_string(), d.to_string()]);
        }
        let v = json(&run(&args));
        assert_eq!(v["status"], "converged", "{v}");
        let q = floats(&v["q"]);
        assert!(v["residual_pos"].as_f64().unwrap() <= 1e-6, "{v}");
        assert!(v["residual_rot"].as_f64().unwrap() <= 1e-6, "{v}");
        // The pose is reached: arkad fk of the answer is the target to 1e-6.
        let text: Vec<String> = q.iter().map(f64::to_string).collect();
        let reached: Vec<f64> = pose_of(&text.join(","))
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        let err = reached
            .iter()
            .zip(&target)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err <= 1e-6, "d0 {d0}: pose error {err}");
        let (before, min_before) = penalty(&q_plain, d0);
        let (after, min_after) = penalty(&q, d0);
        assert!(before > 0.0, "the seed has a pair within d0 = {d0}");
        assert!(after < before, "d0 {d0}: penalty {before} -> {after}");
        assert!(
            min_after > min_before,
            "d0 {d0}: {min_before} -> {min_after}"
        );
        assert!(q.iter().zip(&seed).any(|(a, b)| (a - b).abs() > 1e-3));
    }
}

/// `ik --all --collision-free` on the panda (numeric restarts): every solution listed is
/// marked, the marks are `arkad collision`'s verdicts, and the reply is a free solution;
/// from a seed folded onto the base every solution found collides: `in_collision`, exit 3.
#[test]
fn ik_all_collision_free_on_panda_marks_verified_solutions() {
    let matrix = pose_of(CLOSE);
    let v = json(&run(&panda(&[
        "ik",
        "--matrix",
        &matrix,
        "--seed",
        CLOSE,
        "--all",
        "--collision-free",
        "--json",
    ])));
    assert_eq!(v["status"], "converged");
    assert_eq!(v["collision"], false);
    assert!(!in_collision(&floats(&v["q"])));
    let solutions = v["solutions"].as_array().unwrap();
    assert!(solutions.len() >= 2, "{v}");
    for s in solutions {
        let q = floats(&s["q"]);
        assert_eq!(s["collision"].as_bool().unwrap(), in_collision(&q), "{s}");
        if s["collision"] == false {
            assert_eq!(s["collision_pair"], Value::Null);
        }
    }
    let folded = pose_of(FOLDED);
    let out = run(&panda(&[
        "ik",
        "--matrix",
        &folded,
        "--seed",
        FOLDED,
        "--all",
        "--collision-free",
        "--json",
    ]));
    assert_eq!(out.status.code(), Some(3));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "in_collision");
    assert_eq!(v["collision"], true);
    let pair = v["collision_pair"].as_array().unwrap();
    assert!(in_collision(&floats(&v["q"])));
    assert_eq!(pair.len(), 2);
}
