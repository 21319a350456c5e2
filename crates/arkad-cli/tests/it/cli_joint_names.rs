//! `--names` on the CSV writers and the JSON outputs, CSV readers that take the joint columns
//! by number (`q1…`) or by name (`q:NAME`, any order), and `--state` where `--q` is accepted
//! (issue 17, "Inputs the way ROS hands them over").
//!
//! A named file must hold the same numbers as the numbered one: the comparisons are exact
//! (the same computation on the same inputs; only the headings and the column order differ).

use std::path::PathBuf;

use arkad_testkit::paths::data_dir;
use serde_json::Value;

use crate::common::{arkad, exits_with, json};

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("joint-names-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn s(p: &std::path::Path) -> String {
    p.display().to_string()
}

fn panda() -> String {
    s(&data_dir().join("robots/example-robot-data/robots/panda_description/urdf/panda.urdf"))
}

/// The joint names of `robot`, as `arkad info --json` lists them.
fn names(robot: &str) -> Vec<String> {
    json(&arkad(&["info", robot, "--json"]))["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["name"].as_str().unwrap().to_string())
        .collect()
}

/// `heading` (`q3`, `tau1`, `t`, …) as `--names` writes it for the joints `names`.
fn named_heading(heading: &str, names: &[String]) -> String {
    let digits = heading.trim_start_matches(|c: char| c.is_ascii_alphabetic());
    let prefix = &heading[..heading.len() - digits.len()];
    match digits.parse::<usize>() {
        Ok(k) if ["q", "qd", "qdd", "qddd", "tau"].contains(&prefix) && !digits.is_empty() => {
            format!("{prefix}:{}", names[k - 1])
        }
        _ => heading.to_string(),
    }
}

/// Runs `args` twice, writing `file` without and with `--names`: the rows must be the same and
/// the named header the numbered one with each joint heading named.
fn check_writer(args: &[&str], file: &PathBuf, names: &[String]) -> String {
    let run = |extra: &[&str]| {
        let mut a = args.to_vec();
        a.extend_from_slice(extra);
        let out = arkad(&a);
        assert!(
            out.status.success(),
            "{a:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read_to_string(file).unwrap()
    };
    let numbered = run(&[]);
    let named = run(&["--names"]);
    let (h1, rows1) = numbered.split_once('\n').unwrap();
    let (h2, rows2) = named.split_once('\n').unwrap();
    assert_eq!(rows1, rows2, "{args:?}: the same numbers");
    let want: Vec<String> = h1.split(',').map(|h| named_heading(h, names)).collect();
    assert_eq!(h2, want.join(","), "{args:?}");
    assert!(h2.contains(&format!("q:{}", names[0])), "{h2}");
    named
}

/// `text` with its named joint columns (headings with a `:`) in reverse order among
/// themselves; the other columns keep their places.
fn shuffle_named_columns(text: &str) -> String {
    let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
    let named: Vec<usize> = (0..rows[0].len())
        .filter(|&c| rows[0][c].contains(':'))
        .collect();
    assert!(named.len() > 1, "{}", rows[0].join(","));
    let mut out = String::new();
    for row in &rows {
        let mut r = row.clone();
        for (i, &c) in named.iter().enumerate() {
            r[c] = row[named[named.len() - 1 - i]];
        }
        out.push_str(&r.join(","));
        out.push('\n');
    }
    out
}

fn write(name: &str, text: &str) -> String {
    let p = scratch(name);
    std::fs::write(&p, text).unwrap();
    s(&p)
}

const PUMA_POINTS: &str =
    "q1,q2,q3,q4,q5,q6\n0,0.2,-0.5,0,0.3,0\n0.4,0.1,-0.3,0.2,0.2,0.1\n0.8,0.3,-0.1,0.4,0.1,0.2\n";

#[test]
fn names_head_the_joint_columns_of_every_csv_writer() {
    let puma = names("puma560");
    let planar = names("planar2r");
    let pts = write("w_points.csv", PUMA_POINTS);
    let out = scratch("w_topp.csv");
    check_writer(
        &[
            "traj",
            "topp",
            "puma560",
            "--points",
            &pts,
            "--grid",
            "20",
            "--vmax",
            "2",
            "--amax",
            "8",
            "--dt",
            "0.05",
            "--csv",
            &s(&out),
        ],
        &out,
        &puma,
    );
    let out = scratch("w_path_topp.csv");
    check_writer(
        &[
            "path",
            "line",
            "puma560",
            "--points",
            "0.3566,-0.0808,1.3473;0.40,-0.03,1.36",
            "--law",
            "topp",
            "--vmax",
            "0.05",
            "--seed",
            "0.2,0.6,-0.5,0.3,0.7,-0.2",
            "--dt",
            "0.05",
            "--csv",
            &s(&out),
        ],
        &out,
        &puma,
    );
    let path = [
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
        "--dt",
        "0.05",
    ];
    let out = scratch("w_path.csv");
    let out_s = s(&out);
    let args: Vec<&str> = path
        .iter()
        .copied()
        .chain(["--csv", out_s.as_str()])
        .collect();
    check_writer(&args, &out, &puma);
    let out = scratch("w_micro.csv");
    let out_s = s(&out);
    let args: Vec<&str> = path
        .iter()
        .copied()
        .chain([
            "--micro-interpolation",
            "--knot-spacing",
            "0.2",
            "--csv",
            &out_s,
        ])
        .collect();
    check_writer(&args, &out, &puma);
    let out = scratch("w_sim.csv");
    check_writer(
        &[
            "simulate",
            "planar2r",
            "--q0",
            "0.1,0.2",
            "--duration",
            "0.05",
            "--dt",
            "0.01",
            "--out",
            &s(&out),
        ],
        &out,
        &planar,
    );
    let out = scratch("w_excite.csv");
    check_writer(
        &[
            "excite",
            "planar2r",
            "--duration",
            "4",
            "--harmonics",
            "2",
            "--iterations",
            "5",
            "--dt",
            "0.1",
            "--out",
            &s(&out),
        ],
        &out,
        &planar,
    );
    let (data, check) = (scratch("w_poses.csv"), scratch("w_check.csv"));
    let named = check_writer(
        &[
            "calibrate",
            "puma560",
            "--simulate",
            "4",
            "--data",
            &s(&data),
            "--validate",
            &s(&check),
        ],
        &data,
        &puma,
    );
    assert!(named.starts_with(&format!("q:{},", puma[0])), "{named}");
    let check = std::fs::read_to_string(&check).unwrap();
    assert!(check.starts_with(&format!("q:{},", puma[0])), "{check}");
}

#[test]
fn traj_spline_carries_the_names_of_its_points_file() {
    let numbered = write("sp1.csv", "t,q1,q2\n0,0,1\n1,0.5,0.2\n2,1,0\n");
    let named = write("sp2.csv", "t,q:hip,q:knee\n0,0,1\n1,0.5,0.2\n2,1,0\n");
    let (a, b) = (scratch("sp1_out.csv"), scratch("sp2_out.csv"));
    for (pts, out, extra) in [(&numbered, &a, None), (&named, &b, Some("--names"))] {
        let mut args = vec!["traj", "spline", "--points", pts, "--dt", "0.5"];
        args.extend(extra);
        let o = s(out);
        args.extend(["--csv", o.as_str()]);
        assert!(arkad(&args).status.success(), "{args:?}");
    }
    let (a, b) = (
        std::fs::read_to_string(a).unwrap(),
        std::fs::read_to_string(b).unwrap(),
    );
    let joints = ["hip".to_string(), "knee".to_string()];
    let want: Vec<String> = a
        .lines()
        .next()
        .unwrap()
        .split(',')
        .map(|h| named_heading(h, &joints))
        .collect();
    assert_eq!(b.lines().next().unwrap(), want.join(","));
    assert_eq!(a.split_once('\n').unwrap().1, b.split_once('\n').unwrap().1);
    // The JSON keys its joint arrays by those names.
    let v = json(&arkad(&[
        "traj", "spline", "--points", &named, "--dt", "0.5", "--json", "--names",
    ]));
    assert!(v["samples"][1]["qd"]["knee"].is_number(), "{v}");
    // Without names in the file, --names has none to give.
    let e = exits_with(
        &arkad(&["traj", "spline", "--points", &numbered, "--names"]),
        2,
    );
    assert!(e.contains("--names") && e.contains("q:NAME"), "{e}");
}

#[test]
fn named_columns_are_read_in_any_order() {
    let puma = names("puma560");
    // traj topp: the waypoints.
    let numbered = write("r_points.csv", PUMA_POINTS);
    let renamed: Vec<String> = PUMA_POINTS
        .lines()
        .next()
        .unwrap()
        .split(',')
        .map(|h| named_heading(h, &puma))
        .collect();
    let named_text =
        PUMA_POINTS.replacen(PUMA_POINTS.lines().next().unwrap(), &renamed.join(","), 1);
    let named = write("r_points_named.csv", &shuffle_named_columns(&named_text));
    let topp = |pts: &str| {
        json(&arkad(&[
            "traj", "topp", "puma560", "--points", pts, "--grid", "20", "--vmax", "2", "--amax",
            "8", "--dt", "0.05", "--json",
        ]))
    };
    assert_eq!(topp(&numbered), topp(&named));

    // simulate --control ctc: the reference written by excite.
    let (excite, excite_named) = (scratch("r_excite.csv"), scratch("r_excite_named.csv"));
    for (file, extra) in [(&excite, None), (&excite_named, Some("--names"))] {
        let f = s(file);
        let mut args = vec![
            "excite",
            "planar2r",
            "--duration",
            "2",
            "--harmonics",
            "2",
            "--iterations",
            "5",
            "--dt",
            "0.01",
            "--out",
            &f,
        ];
        args.extend(extra);
        assert!(arkad(&args).status.success());
    }
    let shuffled = write(
        "r_excite_shuffled.csv",
        &shuffle_named_columns(&std::fs::read_to_string(&excite_named).unwrap()),
    );
    let simulate = |reference: &str, out: &str, names: bool| {
        let mut args = vec![
            "simulate",
            "planar2r",
            "--control",
            "ctc",
            "--reference",
            reference,
            "--dt",
            "0.01",
            "--out",
            out,
        ];
        if names {
            args.push("--names");
        }
        assert!(arkad(&args).status.success(), "{args:?}");
        std::fs::read_to_string(out).unwrap()
    };
    let (log, log_named) = (s(&scratch("r_log.csv")), s(&scratch("r_log_named.csv")));
    let a = simulate(&s(&excite), &log, false);
    let b = simulate(&shuffled, &log_named, true);
    assert_eq!(a.split_once('\n').unwrap().1, b.split_once('\n').unwrap().1);

    // identify: the log written by simulate, named and shuffled.
    let log_shuffled = write(
        "r_log_shuffled.csv",
        &shuffle_named_columns(&std::fs::read_to_string(&log_named).unwrap()),
    );
    let identify = |log: &str| {
        json(&arkad(&[
            "identify", "planar2r", "--data", log, "--rigid", "--json",
        ]))
    };
    assert_eq!(identify(&log), identify(&log_shuffled));

    // calibrate: the measurements written by --simulate, joint columns shuffled.
    let (data, data_named) = (scratch("r_poses.csv"), scratch("r_poses_named.csv"));
    for (file, extra) in [(&data, None), (&data_named, Some("--names"))] {
        let f = s(file);
        let mut args = vec!["calibrate", "puma560", "--simulate", "30", "--data", &f];
        args.extend(extra);
        assert!(arkad(&args).status.success());
    }
    let data_shuffled = write(
        "r_poses_shuffled.csv",
        &shuffle_named_columns(&std::fs::read_to_string(&data_named).unwrap()),
    );
    let calibrate = |data: &str| json(&arkad(&["calibrate", "puma560", "--data", data, "--json"]));
    assert_eq!(calibrate(&s(&data)), calibrate(&data_shuffled));
}

#[test]
fn unknown_or_missing_joint_names_are_file_line_errors() {
    let puma = names("puma560");
    let planar = names("planar2r");
    // The header is on line 2, after a comment; the bad heading is named.
    let bad_points = write(
        "e_points.csv",
        &format!(
            "# waypoints\nq:{},q:elbow,q3,q4,q5,q6\n0,0,0,0,0,0\n1,1,1,1,1,1\n",
            puma[0]
        ),
    );
    let bad_reference = write(
        "e_reference.csv",
        &format!(
            "# reference\nt,q:{0},q:elbow,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n",
            planar[0]
        ),
    );
    let bad_log = write(
        "e_log.csv",
        &format!(
            "# log\nt,q1,q2,tau:{0},tau:elbow\n0,0,0,0,0\n1,0,0,0,0\n",
            planar[0]
        ),
    );
    let bad_poses = write(
        "e_poses.csv",
        "# poses\nq1,q2,q3,q4,q5,q:elbow,x,y,z\n0,0,0,0,0,0,1,2,3\n",
    );
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["traj", "topp", "puma560", "--points", &bad_points],
            &bad_points,
        ),
        (
            vec![
                "simulate",
                "planar2r",
                "--control",
                "ctc",
                "--reference",
                &bad_reference,
            ],
            &bad_reference,
        ),
        (vec!["identify", "planar2r", "--data", &bad_log], &bad_log),
        (
            vec!["calibrate", "puma560", "--data", &bad_poses],
            &bad_poses,
        ),
    ];
    for (args, file) in cases {
        let e = exits_with(&arkad(&args), 2);
        assert!(
            e.contains(&format!("{file}:2")) && e.contains("unknown joint 'elbow'"),
            "{args:?}: {e}"
        );
    }
    // A prefix that names some joints but not all names the missing ones.
    let partial = write(
        "e_partial.csv",
        &format!("q:{},q:{}\n0,0\n1,1\n", puma[0], puma[1]),
    );
    let e = exits_with(
        &arkad(&["traj", "topp", "puma560", "--points", &partial]),
        2,
    );
    assert!(
        e.contains(&format!("{partial}:1")) && e.contains(&puma[5]),
        "{e}"
    );
    // A joint headed twice, by name and by number.
    let twice = write(
        "e_twice.csv",
        &format!("q:{},q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n", puma[0]),
    );
    let e = exits_with(&arkad(&["traj", "topp", "puma560", "--points", &twice]), 2);
    assert!(e.contains("heads the same joint"), "{e}");
}

#[test]
fn names_key_the_joint_arrays_of_the_json_outputs() {
    let robot = panda();
    let arm = ["--group", "arm"];
    let keyed = |args: &[&str], key: &str| {
        let mut a = args.to_vec();
        a.extend(arm);
        a.push("--json");
        let plain = json(&arkad(&a));
        a.push("--names");
        let named = json(&arkad(&a));
        let list = plain[key]
            .as_array()
            .unwrap_or_else(|| panic!("{key}: {plain}"));
        let map = named[key]
            .as_object()
            .unwrap_or_else(|| panic!("{key}: {named}"));
        assert_eq!(list.len(), 7);
        assert_eq!(map["panda_joint4"], list[3], "{args:?} {key}");
        named
    };
    let v = keyed(&["dynamics", &robot, "--state", "default"], "tau");
    for key in ["inertial", "coriolis", "gravity", "friction", "g"] {
        assert!(v[key].is_object(), "{key}: {v}");
    }
    assert!(v["M"].is_array(), "matrices stay lists");
    keyed(&["fd", &robot, "--state", "default"], "qdd");
    keyed(
        &[
            "statics",
            &robot,
            "--state",
            "default",
            "--wrench",
            "0,0,10,0,0,0",
        ],
        "tau",
    );
    let v = json(&arkad(&[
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
        "--dt",
        "0.1",
        "--json",
        "--names",
    ]));
    let puma = names("puma560");
    let sample = &v["samples"][0];
    for key in ["q", "qd", "qdd"] {
        assert!(sample[key][&puma[5]].is_number(), "{key}: {sample}");
    }
    assert!(sample["p"].is_array(), "Cartesian vectors stay lists");
    let pts = write("j_points.csv", PUMA_POINTS);
    let v = json(&arkad(&[
        "traj", "topp", "puma560", "--points", &pts, "--grid", "20", "--vmax", "2", "--amax", "8",
        "--dt", "0.1", "--json", "--names",
    ]));
    let last = v["samples"].as_array().unwrap().last().unwrap();
    for key in ["q", "qd", "qdd", "tau"] {
        assert!(last[key][&puma[0]].is_number(), "{key}: {last}");
    }
}

#[test]
fn state_stands_for_q_in_mobility_and_collision() {
    let robot = panda();
    let q = "0,-0.785398,0,-2.35619,0,1.5707,0.785398";
    let by_state = json(&arkad(&[
        "mobility", &robot, "--group", "arm", "--state", "default", "--json",
    ]));
    let by_q = json(&arkad(&[
        "mobility", &robot, "--group", "arm", "--q", q, "--json",
    ]));
    assert_eq!(by_state, by_q);
    assert_eq!(by_state["dof"], 7);
    let e = exits_with(
        &arkad(&["mobility", &robot, "--group", "arm", "--state", "home"]),
        2,
    );
    assert!(e.contains("home"), "{e}");
    let e = exits_with(&arkad(&["mobility", "delta", "--state", "default"]), 2);
    assert!(e.contains("--state"), "{e}");
    // mobility reads a xacro package as every command does.
    let xacro = s(&data_dir()
        .join("robots/xacro/unimation_puma560_description/urdf/puma560_robot.urdf.xacro"));
    let package = s(&data_dir().join("robots/xacro/unimation_puma560_description"));
    let pair = format!("unimation_puma560_description={package}");
    let v = json(&arkad(&[
        "mobility",
        &xacro,
        "--package-path",
        &pair,
        "--json",
    ]));
    assert_eq!(v["dof"], 6);

    let by_state = json(&arkad(&[
        "collision",
        &robot,
        "--group",
        "arm",
        "--state",
        "default",
        "--json",
    ]));
    let by_q = json(&arkad(&[
        "collision",
        &robot,
        "--group",
        "arm",
        "--q",
        q,
        "--json",
    ]));
    assert_eq!(by_state, by_q);
    assert!(by_state["pairs"].as_array().is_some_and(|p| !p.is_empty()));
    // --batch takes q keyed by joint name, as every JSON input does.
    let values: Vec<f64> = q.split(',').map(|v| v.parse().unwrap()).collect();
    let keyed: serde_json::Map<String, Value> = (1..=7)
        .map(|k| (format!("panda_joint{k}"), serde_json::json!(values[k - 1])))
        .collect();
    let lines = format!(
        "{}\n{}\n",
        serde_json::json!({ "q": values }),
        serde_json::json!({ "q": keyed })
    );
    let out =
        crate::common::arkad_stdin(&["collision", &robot, "--group", "arm", "--batch"], &lines);
    let answers: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(answers.len(), 2);
    assert_eq!(answers[0], answers[1]);
    assert_eq!(answers[0], by_q);
    let e = exits_with(&arkad(&["collision", "-", "--batch"]), 2);
    assert!(e.contains("standard input"), "{e}");
}
