//! `ROBOT` as a xacro file, `--xacro-arg`, `info --export urdf` of the expansion, and `-`:
//! a URDF, xacro or TOML description on standard input (issue 17). The expected models are
//! the committed expansions of ROS's xacro 2.1.1 (`tests/data/xacro/`).

use arkad_testkit::paths::data_dir;

use crate::common::{arkad, arkad_stdin, exits_with, json};

fn data(rel: &str) -> String {
    data_dir().join(rel).to_string_lossy().to_string()
}

const PUMA_XACRO: &str = "robots/xacro/unimation_puma560_description/urdf/puma560_robot.urdf.xacro";
const PUMA_EXPANDED: &str = "xacro/expanded/puma560_robot.urdf";
const Q: &str = "0.1,-0.4,0.3,0.2,-0.5,0.6";

/// The end-effector pose of `fk ROBOT --q Q --json` with extra arguments.
fn fk(robot: &str, extra: &[&str], q: &str) -> serde_json::Value {
    let mut args = vec!["fk", robot, "--q", q, "--json"];
    args.extend_from_slice(extra);
    json(&arkad(&args))
}

#[test]
fn a_xacro_robot_is_the_model_of_its_expansion() {
    // Exactly the same numbers: the expansion is the same text as the oracle's.
    assert_eq!(
        fk(&data(PUMA_XACRO), &[], Q),
        fk(&data(PUMA_EXPANDED), &[], Q)
    );
    let info = json(&arkad(&["info", &data(PUMA_XACRO), "--json"]));
    assert_eq!(info["nq"], 6);
}

#[test]
fn export_urdf_writes_the_expansion_and_stdin_reads_it_back() {
    let out = arkad(&["info", &data(PUMA_XACRO), "--export", "urdf"]);
    assert!(out.status.success());
    let expansion = String::from_utf8(out.stdout).unwrap();
    assert!(expansion.contains("<robot name=\"Puma560\"") && !expansion.contains("xacro"));
    // `-` reads it as URDF; the model equals the one of the oracle's expansion.
    let from_stdin = json(&arkad_stdin(&["fk", "-", "--q", Q, "--json"], &expansion));
    assert_eq!(from_stdin, fk(&data(PUMA_EXPANDED), &[], Q));
    // And the xacro source itself on standard input, told apart by content.
    let source = std::fs::read_to_string(data(PUMA_XACRO)).unwrap();
    let from_xacro = json(&arkad_stdin(&["fk", "-", "--q", Q, "--json"], &source));
    assert_eq!(from_xacro, from_stdin);
}

#[test]
fn stdin_reads_toml_too() {
    let toml = arkad(&["info", "puma560", "--export", "toml"]);
    let toml = String::from_utf8(toml.stdout).unwrap();
    let from_stdin = json(&arkad_stdin(&["fk", "-", "--q", Q, "--json"], &toml));
    assert_eq!(from_stdin, fk("puma560", &[], Q));
}

#[test]
fn xacro_args_reach_the_expansion() {
    let robot = data("xacro/arkad_fixtures/urdf/args.urdf.xacro");
    let given = [
        "--xacro-arg",
        "robot_name=given",
        "--xacro-arg",
        "prefix=left_",
        "--xacro-arg",
        "arm_length=0.7",
        "--xacro-arg",
        "with_tool=true",
    ];
    let ours = fk(&robot, &given, "0.3,-0.2");
    let oracle = fk(
        &data("xacro/arkad_fixtures/expanded/args_given.urdf"),
        &[],
        "0.3,-0.2",
    );
    assert_eq!(ours, oracle);
    // Without them, the defaults: one joint.
    assert_eq!(json(&arkad(&["info", &robot, "--json"]))["nq"], 1);
}

#[test]
fn find_resolves_a_package_folder_above_the_file() {
    let robot = data("xacro/arkad_fixtures/urdf/namespaces.urdf.xacro");
    let ours = fk(&robot, &[], "0.3,-0.2");
    let oracle = fk(
        &data("xacro/arkad_fixtures/expanded/namespaces.urdf"),
        &[],
        "0.3,-0.2",
    );
    assert_eq!(ours, oracle);
}

#[test]
fn bad_xacro_input_is_one_line_and_exit_2() {
    let robot = data(PUMA_XACRO);
    let e = exits_with(&arkad(&["info", "puma560", "--xacro-arg", "a=1"]), 2);
    assert!(
        e.contains("--xacro-arg") && e.contains("not a xacro"),
        "{e}"
    );
    let e = exits_with(&arkad(&["info", &robot, "--xacro-arg", "novalue"]), 2);
    assert!(e.contains("NAME=VALUE"), "{e}");
    let broken = "<robot name=\"r\" xmlns:xacro=\"http://ros.org/wiki/xacro\">\n<link name=\"$(env HOME)\"/>\n</robot>";
    let e = exits_with(&arkad_stdin(&["info", "-"], broken), 2);
    assert!(e.contains("<stdin>:2") && e.contains("env"), "{e}");
    let e = exits_with(&arkad_stdin(&["info", "-"], ""), 2);
    assert!(e.contains("empty"), "{e}");
}

#[test]
fn commands_reading_stdin_refuse_it_as_the_robot() {
    for args in [&["eval", "-"][..], &["ik", "-", "--batch"][..]] {
        // (Refused before standard input is read: nothing is written to it.)
        let e = exits_with(&arkad(args), 2);
        assert!(e.contains("standard input"), "{args:?}: {e}");
    }
}

#[test]
fn joint_vectors_may_be_keyed_by_joint_name() {
    let names: Vec<String> = (1..=7).map(|k| format!("panda_joint{k}")).collect();
    let q = [0.1, -0.4, 0.3, -1.2, -0.5, 0.9, 0.6];
    let by_name: serde_json::Map<String, serde_json::Value> = names
        .iter()
        .cloned()
        .zip(q.iter().map(|v| serde_json::json!(v)))
        .collect();
    let lines = format!(
        "{}\n{}\n{}\n{}\n",
        serde_json::json!({"q": q, "qd": q}),
        serde_json::json!({"q": by_name, "qd": by_name}),
        serde_json::json!({"q": {"panda_joint1": 0.0, "elbow": 1.0}}),
        serde_json::json!({"q": {"panda_joint1": 0.0}}),
    );
    let out = arkad_stdin(&["eval", "panda"], &lines);
    let answers: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(answers[0], answers[1], "a keyed q is the same q");
    let e = answers[2]["error"].as_str().unwrap();
    assert!(e.contains("unknown joint name \"elbow\""), "{e}");
    let e = answers[3]["error"].as_str().unwrap();
    assert!(
        e.contains("missing joint names") && e.contains("\"panda_joint7\""),
        "{e}"
    );
    // --names keys the per-joint answers by name.
    let line = format!("{}\n", serde_json::json!({"q": q, "qd": q}));
    let out = arkad_stdin(&["eval", "panda", "--names"], &line);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_ne!(answers[0]["g"][2], serde_json::json!(0.0));
    assert_eq!(v["g"]["panda_joint3"], answers[0]["g"][2]);
    assert_eq!(v["h"].as_object().unwrap().len(), 7);
    assert_eq!(v["jacobian"], answers[0]["jacobian"], "matrices stay lists");
    // ik --batch: a keyed seed, a keyed answer.
    let pose = fk("panda", &[], "0.1,-0.4,0.3,-1.2,-0.5,0.9,0.6")["pose"].clone();
    let line = serde_json::json!({"pose": pose, "seed": by_name});
    let out = arkad_stdin(
        &["ik", "panda", "--batch", "--names", "--method", "dls"],
        &format!("{line}\n"),
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "converged", "{v}");
    assert!(
        (v["q"]["panda_joint1"].as_f64().unwrap() - 0.1).abs() < 1e-6,
        "{v}"
    );
}

#[test]
fn a_xacro_package_loads_with_package_path() {
    // kr3r540.xacro includes `$(find kuka_kr3_support)/…`, a package whose folder is named
    // kuka_kr3: only --package-path says where it is (kuka_resources is found beside it).
    let robot = data("robots/xacro/kuka_description/kuka_kr3/urdf/kr3r540.xacro");
    let q = "0.1,-0.4,0.3,0.2,-0.5,0.6";
    let e = exits_with(&arkad(&["fk", &robot, "--q", q]), 2);
    assert!(e.contains("kuka_kr3_support"), "{e}");
    let pair = format!(
        "kuka_kr3_support={}",
        data("robots/xacro/kuka_description/kuka_kr3")
    );
    assert_eq!(
        fk(&robot, &["--package-path", &pair], q),
        fk(&data("xacro/expanded/kr3r540.urdf"), &[], q)
    );
}
