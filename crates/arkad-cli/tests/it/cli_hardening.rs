//! Issue 15 as a hostile user tries it on the command line: bad input exits 2 with one line
//! naming the flag or file:line, "no solution" exits 3, and no answer is NaN or null.

use crate::common::{arkad, json, stderr_line};

fn tmp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("arkad-cli-hardening-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// fk of a 1000-joint chain from a URDF: answers (with 8 GB of ∂M/∂q it could not start).
#[test]
fn fk_of_a_1000_joint_urdf() {
    let mut urdf = String::from("<robot name=\"long\">\n<link name=\"l0\"/>\n");
    for i in 1..=1000 {
        urdf += &format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/>\
             <child link=\"l{i}\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 1 0\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1
        );
    }
    urdf += "</robot>\n";
    let path = tmp("long.urdf", &urdf);
    let q = vec!["0"; 1000].join(",");
    let out = arkad(&["fk", path.to_str().unwrap(), "--q", &q, "--json"]);
    let v = json(&out);
    let z = v["position"][2].as_f64().unwrap();
    assert!((z - 10.0).abs() < 1e-9, "{v}");
}

/// `dynamics --qd 1e200,…` and `--gravity 0,0,-1e308` printed τ = NaN: now exit 2 naming
/// the input.
#[test]
fn dynamics_overflow_is_bad_input() {
    let q = "0,0,0,0,0,0";
    let out = arkad(&[
        "dynamics",
        "puma560",
        "--q",
        q,
        "--qd",
        "1e200,1e200,1e200,1e200,1e200,1e200",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("invalid qd: τ overflows"));
    let out = arkad(&["dynamics", "puma560", "--q", q, "--gravity", "0,0,-1e308"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("gravity"));
}

/// `traj poly5 --q0 1 --q1 1` printed jerk NaN over 1.5e-154 s; double-S and trapezoid said
/// "duration: 0". A zero-length move has duration 0.
#[test]
fn zero_length_moves_have_duration_zero() {
    let zero = ["--q0", "1", "--q1", "1", "--json"];
    for law in [
        &["poly5", "--vmax", "1"][..],
        &["trapezoid", "--vmax", "1", "--amax", "1"],
        &["double-s", "--vmax", "1", "--amax", "1", "--jmax", "1"],
    ] {
        let args: Vec<&str> = ["traj"].iter().chain(law).chain(&zero).copied().collect();
        let v = json(&arkad(&args));
        assert_eq!(v["duration"], 0.0, "{law:?}: {v}");
        assert_eq!(v["samples"][0]["q"][0], 1.0, "{law:?}: {v}");
        assert_eq!(v["samples"][0]["qddd"][0], 0.0, "{law:?}: {v}");
    }
    let out = arkad(&[
        "traj",
        "poly5",
        "--q0",
        "0",
        "--q1",
        "1",
        "--duration",
        "1e-300",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("duration"));
}

/// A header-only spline CSV gave an empty trajectory with exit 0; time-order errors named no
/// file or row.
#[test]
fn spline_files_are_checked_with_file_and_row() {
    let empty = tmp("empty.csv", "t,q1\n");
    let out = arkad(&["traj", "spline", "--points", empty.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr_line(&out);
    assert!(e.contains("empty.csv:1") && e.contains("no points"), "{e}");
    let back = tmp("back.csv", "t,q1\n0,0\n1,1\n0.5,2\n");
    let out = arkad(&["traj", "spline", "--points", back.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr_line(&out);
    assert!(e.contains("back.csv:4:1") && e.contains("not after"), "{e}");
    let huge = tmp("huge.csv", "\u{feff}t,q1\n0,1e308\n1,-1e308\n2,1e308\n");
    let out = arkad(&["traj", "spline", "--points", huge.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr_line(&out);
    assert!(e.contains("huge.csv") && e.contains("overflows"), "{e}");
}

/// `traj … --jmax 1e-12` (hours of motion, 3.4 GB of samples) stops up front naming --dt's
/// size and the cap.
#[test]
fn sample_count_is_capped() {
    let out = arkad(&[
        "traj", "double-s", "--q0", "0", "--q1", "1", "--vmax", "1", "--amax", "1", "--jmax",
        "1e-12",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr_line(&out);
    assert!(e.contains("dt") && e.contains("cap of 256 MiB"), "{e}");
}

/// `parallel delta ik --position 0,0,0.5` returned angles whose FK is at z = −0.789: a point
/// above the base is unreachable.
#[test]
fn delta_ik_above_the_base_is_no_solution() {
    let out = arkad(&["parallel", "delta", "ik", "--position", "0,0,0.5"]);
    assert_eq!(out.status.code(), Some(3));
    assert!(stderr_line(&out).contains("mirror assembly"));
}

/// `otg` with limits of 1e50 returned a duration of 0: limits outside the documented range
/// are bad input naming the key.
#[test]
fn otg_limits_outside_the_range_are_bad_input() {
    let case = tmp(
        "otg.json",
        r#"{"current": {"position": [0]}, "target": {"position": [1]}, "max_velocity": [1e50], "max_acceleration": [1e50], "max_jerk": [1e50]}"#,
    );
    let out = arkad(&["otg", "--input", case.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stderr_line(&out).contains("max_velocity"));
}

/// `manipulability` and `singularity` of the Stanford arm with its prismatic joint at 1e200 m
/// printed nulls with exit 0, `statics --tau 1e308,…` a wrench of nulls: exit 2 naming the
/// input. The Jacobian itself is representable and still printed.
#[test]
fn kinematic_overflow_is_bad_input() {
    for big in ["1e308", "1e200", "-1e308"] {
        let q = format!("0.1,0.2,{big},0.3,0.4,0.5");
        for command in ["manipulability", "singularity"] {
            let out = arkad(&[command, "stanford", "--q", &q, "--json"]);
            assert_eq!(out.status.code(), Some(2), "{command} {big}");
            let e = stderr_line(&out);
            assert!(e.contains("invalid q:") && e.contains("overflows"), "{e}");
        }
        let j = json(&arkad(&["jacobian", "stanford", "--q", &q, "--json"]));
        assert!(!j.to_string().contains("null"), "{j}");
    }
    let q = "0.1,0.2,0.3,0,0.3,0";
    let out = arkad(&[
        "statics",
        "puma560",
        "--q",
        q,
        "--tau",
        "1e308,0,0,0,0,0",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("invalid tau:"));
    let w = "1e300,1e300,1e300,1e300,1e300,1e300";
    let reach = "0.1,0.2,1e100,0.3,0.4,0.5";
    let out = arkad(&["statics", "stanford", "--q", reach, "--wrench", w, "--json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("invalid wrench:"));
    let out = arkad(&[
        "manipulability",
        "puma560",
        "--q",
        q,
        "--tool",
        "1e200,0,0,0,0,0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("invalid tool:"));
}

/// `ik --pose 1e308,…` printed `residual_pos: null` (exit 3) and `parallel stewart ik --pose
/// 1e308,…` a leg length of inf: a target whose squared distance overflows is bad input.
#[test]
fn targets_beyond_the_double_range_are_bad_input() {
    let out = arkad(&["ik", "panda", "--pose", "1e308,0,0,0,0,0", "--json"]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(stderr_line(&out).contains("target translation"));
    let out = arkad(&[
        "parallel",
        "stewart",
        "ik",
        "--pose",
        "1e308,0,0,0,0,0",
        "--json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(stderr_line(&out).contains("pose"));
    // Far but representable: a finite answer (unreachable, exit 3), no null.
    let out = arkad(&["ik", "panda", "--pose", "1e100,0,0,0,0,0", "--json"]);
    assert_eq!(out.status.code(), Some(3));
    assert!(!String::from_utf8_lossy(&out.stdout).contains("null"));
}

/// A COLLADA file that makes mesh-loader panic (the fuzz regression
/// `collada-undefined-source`): one warning line naming the link and the file, no panic
/// message, and the model still loads.
#[test]
fn a_mesh_that_panics_its_reader_is_one_warning_line() {
    let fuzz_input = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fuzz/regressions/mesh/collada-undefined-source"
    ))
    .unwrap();
    // The fuzz input's first byte selects the format; the rest is the file.
    let dae = tmp(
        "panicking.dae",
        std::str::from_utf8(&fuzz_input[1..]).unwrap(),
    );
    let urdf = tmp(
        "panicking-mesh.urdf",
        &format!(
            r#"<robot name="r"><link name="a"><visual><geometry><mesh filename="{}"/></geometry></visual></link><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
            dae.display()
        ),
    );
    let out = arkad(&["info", urdf.to_str().unwrap(), "--geometry"]);
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("link 'a'") && !stderr.contains("panicked"),
        "{stderr}"
    );
}
