//! Issue 15, the library part: hostile inputs get a clear error (naming file:line or the
//! argument) or a finite answer, never NaN, and loading is linear. Each test reproduces one
//! input of the issue.

use std::time::Instant;

use arkad::dynamics::{gravity, rnea, DynamicsOptions};
use arkad::io::csv::Table;
use arkad::kinematics::{
    analyze_manipulability, analyze_singularity, compute_ee_jacobian, ee_joint_torques,
    ee_manipulability, wrench_from_torques, SingularitySettings, TaskSpace,
};
use arkad::model::robots::builtin;
use arkad::model::toml::from_toml_str;
use arkad::model::urdf::from_urdf_str;
use arkad::model::{Frame, Model};
use arkad::model::{Joint, JointKind, ModelParts};
use arkad::parallel::{
    delta_fk, delta_ik, robots, DeltaFkStatus, DeltaIkStatus, DeltaRobot, StewartPlatform,
    DELTA_FK_CHECK_TOLERANCE,
};
use arkad::spatial::{Inertia, Transform};
use arkad::trajectory::{
    sample, synchronise, CubicSpline, EndConditions, LawKind, Limits, Move, Point, PolyKind,
    Polynomial, SyncOptions, Trajectory,
};
use nalgebra::{DVector, Matrix3, Vector3, Vector6};

/// A serial chain of `n` revolute joints, each 1 cm above its parent.
fn chain_parts(n: usize) -> ModelParts {
    let mut frames = vec![Frame::new("world", None, Transform::identity())];
    let mut joints = Vec::with_capacity(n);
    for i in 0..n {
        let placement = Transform::translation(0.0, 0.0, 0.01);
        joints.push(Joint::new(
            format!("j{i}"),
            JointKind::Revolute,
            i.checked_sub(1),
            placement,
            Vector3::y_axis(),
            i,
        ));
        let mut f = Frame::new(format!("l{i}"), Some(i), Transform::identity());
        f.parent_frame = Some(i);
        frames.push(f);
    }
    let body = Inertia::new(1.0, Vector3::zeros(), Matrix3::identity() * 0.01);
    ModelParts {
        name: "chain".into(),
        description: String::new(),
        joints,
        link_inertias: vec![body; n],
        frames,
        link_frames: (1..=n).collect(),
        gravity: Vector3::new(0.0, 0.0, -9.81),
        ee_frame: n,
        tool: Transform::identity(),
        dh: None,
    }
}

/// `Model::new` is near-linear: 100 000 joints load (the quadratic checks took minutes). Not
/// timed as a pass criterion (the VM drifts); the time is printed for the report.
#[test]
fn model_new_on_100000_joints_completes() {
    let parts = chain_parts(100_000);
    let start = Instant::now();
    let model = Model::new(parts).unwrap();
    let elapsed = start.elapsed();
    eprintln!("Model::new on 100 000 joints: {elapsed:?}");
    assert_eq!(model.nq(), 100_000);
    // The per-index lookups the CLI makes for every message are linear too.
    assert_eq!(model.dof_names().len(), 100_000);
    assert_eq!(model.dof_joint(99_999).name, "j99999");
    assert_eq!(model.neutral().len(), 100_000);
    // A duplicate name is still found, and named.
    let mut parts = chain_parts(100_000);
    parts.joints[99_999].name = "j5".into();
    let e = Model::new(parts).unwrap_err().to_string();
    assert!(e.contains("joint name 'j5' is used twice"), "{e}");
}

const TREE: &str = r#"name = "two"
root = "world"

[[joints]]
name = "j1"
type = "revolute"
parent = "world"
child = "l1"
xyz = [0.0, 0.0, 0.1]
axis = [0.0, 0.0, 1.0]
m = 1.0
I = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]

[[joints]]
name = "j2"
type = "revolute"
parent = "l1"
child = "l2"
xyz = [0.3, 0.0, 0.0]
axis = [0.0, 1.0, 0.0]
qdlim = 2.0
m = 1.0
I = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]

[[frames]]
name = "tool"
parent = "l2"
xyz = [0.1, 0.0, 0.0]
rpy = [0.0, 0.0, 0.0]
"#;

fn tree_error(from: &str, to: &str) -> String {
    assert!(TREE.contains(from), "{from}");
    from_toml_str(&TREE.replacen(from, to, 1), "two.toml")
        .unwrap_err()
        .to_string()
}

/// Every number of the tree form is checked at load time, the error naming file:line and the
/// element (`xyz = [nan, 0, 0]` gave a pose of nulls).
#[test]
fn tree_toml_numbers_are_checked_with_lines() {
    assert!(from_toml_str(TREE, "two.toml").is_ok());
    let e = tree_error("xyz = [0.3, 0.0, 0.0]", "xyz = [nan, 0.0, 0.0]");
    assert!(
        e.starts_with("two.toml:14:") && e.contains("joint 'j2': xyz[0] = NaN is not finite"),
        "{e}"
    );
    let e = tree_error("rpy = [0.0, 0.0, 0.0]", "rpy = [0.0, inf, 0.0]");
    assert!(
        e.starts_with("two.toml:25:") && e.contains("frame 'tool': rpy[1] = inf is not finite"),
        "{e}"
    );
    let e = tree_error("axis = [0.0, 1.0, 0.0]", "axis = [nan, 1.0, 0.0]");
    assert!(
        e.contains("axis[0] = NaN is not finite") && !e.contains("zero axis"),
        "{e}"
    );
    let e = tree_error("qdlim = 2.0", "qdlim = nan");
    assert!(
        e.contains("velocity limit is NaN") && !e.contains("negative"),
        "{e}"
    );
    let e = tree_error(
        "child = \"l2\"\n",
        "child = \"l2\"\nmimic = { joint = \"j1\", multiplier = nan }\n",
    );
    assert!(
        e.starts_with("two.toml:14:") && e.contains("mimic multiplier = NaN"),
        "{e}"
    );
}

/// The DH form's numbers name file:line and the link too (they named only the file: "DH row
/// 2: element 0 is NaN", "joint 'joint2': negative velocity limit -1").
#[test]
fn dh_toml_numbers_are_checked_with_lines() {
    let text = "name = \"t\"\nconvention = \"standard\"\n\n[[links]]\njoint = \"revolute\"\n\
                a = 0.5\n\n[[links]]\njoint = \"revolute\"\na = 0.3\nqlim = [-1.0, 1.0]\n";
    assert!(from_toml_str(text, "dh.toml").is_ok());
    let dh_error = |from: &str, to: &str| {
        assert!(text.contains(from), "{from}");
        from_toml_str(&text.replacen(from, to, 1), "dh.toml")
            .unwrap_err()
            .to_string()
    };
    for (from, to, says) in [
        ("a = 0.3", "a = nan", "link 2: a = NaN is not finite"),
        (
            "a = 0.3",
            "a = 0.3\nqdlim = -1.0",
            "link 2: qdlim = -1: negative velocity limit",
        ),
        (
            "a = 0.3",
            "a = 0.3\ntaulim = nan",
            "link 2: taulim: the effort limit is NaN",
        ),
        (
            "a = 0.3",
            "a = 0.3\nm = -2.0",
            "link 2: m = -2 must be finite and non-negative",
        ),
        (
            "qlim = [-1.0, 1.0]",
            "qlim = [1.0, -1.0]",
            "link 2: qlim = [1, -1]",
        ),
        (
            "a = 0.3",
            "a = 0.3\nr = [0.0, inf, 0.0]",
            "link 2: r[1] = inf is not finite",
        ),
        (
            "a = 0.3",
            "a = 0.3\nm = 1.0\nI = [[-1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]]",
            "link 2: I: inertia matrix has a negative principal moment",
        ),
        (
            "a = 0.5",
            "a = 0.5\nd = inf",
            "link 1: d = inf is not finite",
        ),
    ] {
        let e = dh_error(from, to);
        let line = if says.starts_with("link 1") {
            "dh.toml:4:"
        } else {
            "dh.toml:8:"
        };
        assert!(e.starts_with(line) && e.contains(says), "{to}: {e}");
    }
}

/// The parallel-robot descriptions name file:line for a bad number too (they named only the
/// file).
#[test]
fn parallel_toml_numbers_are_checked_with_lines() {
    let delta = "kind = \"delta\"\nname = \"d\"\nbase_radius = 0.2\nplatform_radius = 0.045\n\
                 upper_arm = 0.35\nlower_arm = 0.8\nangle_limits = [-0.7, 1.6]\nhome = [0.0, 0.0, -0.75]\n";
    assert!(DeltaRobot::from_toml_str(delta, "d.toml").is_ok());
    for (from, to, line, says) in [
        (
            "upper_arm = 0.35",
            "upper_arm = nan",
            5,
            "invalid upper_arm",
        ),
        (
            "lower_arm = 0.8",
            "lower_arm = -0.8",
            6,
            "invalid lower_arm",
        ),
        ("[-0.7, 1.6]", "[1.6, -0.7]", 7, "invalid angle_limits"),
        ("[0.0, 0.0, -0.75]", "[0.0, inf, -0.75]", 8, "invalid home"),
    ] {
        let e = DeltaRobot::from_toml_str(&delta.replacen(from, to, 1), "d.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!("d.toml:{line}:")) && e.contains(says),
            "{e}"
        );
    }
    // The built-in description, whose arrays list one point per line.
    let stewart = robots::PARALLEL_BUILTINS
        .iter()
        .find(|b| b.name == "stewart-6-6")
        .unwrap()
        .text;
    let lines: Vec<&str> = stewart.lines().collect();
    let line_of = |key: &str| lines.iter().position(|l| l.starts_with(key)).unwrap() + 1;
    let read = |text: String| {
        StewartPlatform::from_toml_str(&text, "s.toml")
            .unwrap_err()
            .to_string()
    };
    let e = read(stewart.replacen("leg_limits = [", "leg_limits = [nan, ", 1));
    let want = format!("s.toml:{}:", line_of("leg_limits"));
    assert!(e.starts_with(&want) && e.contains("leg_limits"), "{e}");
    // The third base point, on its own line (the line after `base_points = [` holds the first).
    let third = lines[line_of("base_points") + 2];
    let bad = third.replacen('[', "[nan, ", 1).replacen(", 0.0]", "]", 1);
    let e = read(stewart.replacen(third, &bad, 1));
    let want = format!("s.toml:{}:", line_of("base_points") + 3);
    assert!(
        e.starts_with(&want) && e.contains("base point 3"),
        "{e}\n{bad}"
    );
}

/// A TOML mimic may name a master listed after it (element order carries no meaning); a
/// master that does not exist is named as such.
#[test]
fn tree_toml_mimic_of_a_later_joint_is_accepted() {
    let text = TREE.replacen(
        "child = \"l1\"\n",
        "child = \"l1\"\nmimic = { joint = \"j2\", multiplier = -2.0 }\n",
        1,
    );
    let model = from_toml_str(&text, "two.toml").unwrap();
    assert_eq!(model.nq(), 1);
    assert_eq!(model.dof_names(), ["j2"]);
    assert_eq!(model.joints()[0].coupling.multiplier, -2.0);
    let e = from_toml_str(
        &text.replacen("joint = \"j2\"", "joint = \"j9\"", 1),
        "two.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("mimics joint 'j9', which does not exist"), "{e}");
}

/// An inertia with a negative principal moment is rejected (file:line, link); one breaking
/// the triangle inequality loads with a warning.
#[test]
fn inertias_are_checked_for_physical_moments() {
    let e = tree_error(
        "I = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]\n\n[[frames]]",
        "I = [[0.01, 0.0, 0.0], [0.0, -0.01, 0.0], [0.0, 0.0, 0.01]]\n\n[[frames]]",
    );
    assert!(
        e.starts_with("two.toml:14:") && e.contains("negative principal moment"),
        "{e}"
    );
    let thin = TREE.replacen(
        "I = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.01]]\n\n[[frames]]",
        "I = [[0.01, 0.0, 0.0], [0.0, 0.01, 0.0], [0.0, 0.0, 0.05]]\n\n[[frames]]",
        1,
    );
    let model = from_toml_str(&thin, "two.toml").unwrap();
    assert_eq!(model.warnings().len(), 1, "{:?}", model.warnings());
    assert!(model.warnings()[0].contains("joint 'j2'") && model.warnings()[0].contains("triangle"));
    assert!(from_toml_str(TREE, "two.toml")
        .unwrap()
        .warnings()
        .is_empty());
    let urdf = r#"<robot name="r">
<link name="a"/>
<link name="b">
  <inertial>
    <mass value="1"/>
    <inertia ixx="0.1" iyy="0.1" izz="-0.1" ixy="0" ixz="0" iyz="0"/>
  </inertial>
</link>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;
    let e = from_urdf_str(urdf, "r.urdf").unwrap_err().to_string();
    assert!(
        e.starts_with("r.urdf:6:")
            && e.contains("link 'b'")
            && e.contains("negative principal moment"),
        "{e}"
    );
}

/// A CSV with a UTF-8 byte-order mark, as spreadsheet programs write it, reads as without.
#[test]
fn csv_with_a_byte_order_mark_is_accepted() {
    let t = Table::from_text("\u{feff}t,q1\n0,1\n1,2\n", "bom.csv").unwrap();
    assert_eq!(t.header(), ["t", "q1"]);
    assert_eq!(t.column("t").unwrap(), 0);
    assert_eq!(t.len(), 2);
    assert_eq!(t.line(1), 3);
}

/// Inputs whose dynamics overflow are an error naming the input, not a τ of NaN.
#[test]
fn dynamics_overflow_names_the_input() {
    let model = builtin("puma560").unwrap();
    let mut data = model.data();
    let q = model.neutral();
    let (qd, qdd) = (vec![1e200; 6], vec![0.0; 6]);
    let e = rnea(
        &model,
        &mut data,
        q.as_slice(),
        &qd,
        &qdd,
        &DynamicsOptions::FULL,
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("invalid qd: τ overflows"), "{e}");
    // Moderate inputs stay finite answers.
    let tau = rnea(
        &model,
        &mut data,
        q.as_slice(),
        &[1e3; 6],
        &qdd,
        &DynamicsOptions::FULL,
    )
    .unwrap();
    assert!(tau.iter().all(|t| t.is_finite()));
    let heavy = model.with_gravity(Vector3::new(0.0, 0.0, -1e308)).unwrap();
    let e = gravity(&heavy, &mut data, q.as_slice())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("invalid gravity:"), "{e}");
}

/// A zero-length move is a valid move of duration 0 (poly5 printed jerk NaN over 1.5e-154 s);
/// durations too short for the double range and splines through 1e308 are errors.
#[test]
fn trajectories_are_finite_or_refused() {
    let still = [Move {
        q0: 1.0,
        q1: 1.0,
        v0: 0.0,
        v1: 0.0,
    }];
    let lim = [Limits::new(1.0, 1.0, 1.0)];
    for kind in [LawKind::Cubic, LawKind::Quintic, LawKind::Septic] {
        let traj = synchronise(kind, &still, &lim, SyncOptions::default()).unwrap();
        assert_eq!(traj.duration(), 0.0, "{kind:?}");
        let s = sample(&traj, 0.001).unwrap();
        assert_eq!(s.t, [0.0]);
        let p = s.points[0][0];
        assert_eq!((p.q, p.qd, p.qdd, p.qddd), (1.0, 0.0, 0.0, 0.0));
    }
    // Trapezoid and double-S rejected the zero-length move with "duration: 0".
    for kind in [LawKind::Trapezoidal, LawKind::DoubleS] {
        let traj = synchronise(kind, &still, &lim, SyncOptions::default()).unwrap();
        assert_eq!(traj.duration(), 0.0, "{kind:?}");
        let s = sample(&traj, 0.001).unwrap();
        let p = s.points[0][0];
        assert_eq!((p.q, p.qd, p.qdd, p.qddd), (1.0, 0.0, 0.0, 0.0), "{kind:?}");
    }
    let point = |q: f64| Point {
        q,
        qd: 0.0,
        qdd: 0.0,
        qddd: 0.0,
    };
    let e = Polynomial::new(PolyKind::Quintic, point(0.0), point(1.0), 1e-300).unwrap_err();
    assert!(e.to_string().starts_with("invalid duration:"), "{e}");
    assert!(Polynomial::new(PolyKind::Quintic, point(0.0), point(1.0), 1e-3).is_ok());
    let e = CubicSpline::new(
        &[0.0, 1.0, 2.0],
        &[1e308, -1e308, 1e308],
        EndConditions::Natural,
    )
    .unwrap_err();
    assert!(e.to_string().contains("overflows the double range"), "{e}");
}

/// Sampling stops up front, naming dt, the implied size and the cap, instead of filling GBs
/// (`--jmax 1e-12` made a move of hours, 3.4 GB of samples at 1 ms).
#[test]
fn sampling_is_capped() {
    let slow = [Move {
        q0: 0.0,
        q1: 1.0,
        v0: 0.0,
        v1: 0.0,
    }];
    let lim = [Limits::new(1.0, 1.0, 1e-12)];
    let traj = synchronise(LawKind::DoubleS, &slow, &lim, SyncOptions::default()).unwrap();
    assert!(traj.duration() > 1e4);
    let e = sample(&traj, 0.001).unwrap_err().to_string();
    assert!(
        e.starts_with("invalid dt:") && e.contains("cap of 256 MiB"),
        "{e}"
    );
    assert!(sample(&traj, 10.0).is_ok());
}

/// A point above the base is reached only by the mirror assembly: delta IK checks its answer
/// by FK and says so (it returned angles that put the platform at z = −0.789).
#[test]
fn delta_ik_answers_pass_the_forward_check() {
    let d = robots::delta("delta").unwrap();
    let above = delta_ik(&d, &Vector3::new(0.0, 0.0, 0.5)).unwrap();
    match above.status {
        DeltaIkStatus::MirrorAssembly { reached } => assert!(reached.z < 0.0),
        other => panic!("{other:?}"),
    }
    assert!(!above.reachable());
    let below = Vector3::new(0.05, -0.02, -0.75);
    let ik = delta_ik(&d, &below).unwrap();
    assert!(ik.reachable());
    let fk = delta_fk(&d, &ik.angles).unwrap();
    assert!((fk.position - below).amax() < 1e-9);
}

/// Delta FK is checked by the inverse map too (the check itself, and that it rejects a wrong
/// position, is the unit test of `parallel/delta/fk.rs`): every answer reported assembled
/// gives its input angles back through the IK, to 1e-12 rad (the round-trip bound of
/// parallel_delta.rs away from singularities) and far below the check's tolerance; a robot
/// whose squared dimensions overflow is never reported assembled.
#[test]
fn delta_fk_answers_pass_the_inverse_check() {
    let huge = DeltaRobot::new("huge", 0.2, 0.045, 0.35, 1e200).unwrap();
    let fk = delta_fk(&huge, &[0.3, 0.3, 0.3]).unwrap();
    assert!(!fk.assembled(), "{fk:?}");
    let d = robots::delta("delta").unwrap();
    let mut assembled = 0;
    for a in 0..8 {
        for b in 0..8 {
            let angles = [0.15 * a as f64, 0.2 * b as f64 - 0.3, 0.5];
            let fk = delta_fk(&d, &angles).unwrap();
            assert!(
                !matches!(fk.status, DeltaFkStatus::CheckFailed { .. }),
                "{angles:?}: {fk:?}"
            );
            if !fk.assembled() || fk.conditioning > 1e3 {
                continue;
            }
            assembled += 1;
            let back = delta_ik(&d, &fk.position).unwrap();
            for (got, want) in back.angles.iter().zip(angles) {
                assert!((got - want).abs() < 1e-12, "{got} vs {want}");
            }
        }
    }
    assert!(assembled > 20, "{assembled}");
    const { assert!(DELTA_FK_CHECK_TOLERANCE <= 1e-9) };
}

/// Prismatic joints near the top of the double range (the Stanford arm's at 1e200 m) gave
/// finite poses and Jacobians, but manipulability and singularity analyses of nulls (the SVD
/// overflows), and huge wrenches or torques gave statics of nulls: now each is an error
/// naming the input, or a finite answer.
#[test]
fn kinematic_analyses_never_return_nan() {
    let model = builtin("stanford").unwrap();
    let mut data = model.data();
    for big in [1e308, 1e200, -1e308, 1e155] {
        let q = [0.1, 0.2, big, 0.3, 0.4, 0.5];
        // The Jacobian itself is representable (entries up to ~1e307).
        let j = compute_ee_jacobian(&model, &mut data, &q).unwrap();
        assert!(j.iter().all(|v| v.is_finite()));
        let named_q = |e: arkad::Error| {
            let e = e.to_string();
            assert!(
                e.starts_with("invalid q:") && e.contains("overflows"),
                "{e}"
            );
        };
        named_q(analyze_manipulability(&model, &mut data, &q, TaskSpace::FULL).unwrap_err());
        named_q(ee_manipulability(&model, &mut data, &q, TaskSpace::FULL).unwrap_err());
        named_q(
            analyze_singularity(&model, &mut data, &q, &SingularitySettings::default())
                .unwrap_err(),
        );
        let tau = DVector::from_element(6, 1.0);
        named_q(wrench_from_torques(&model, &mut data, &q, &tau, TaskSpace::FULL).unwrap_err());
    }
    // Denormal joint values are ordinary small numbers.
    let q = [5e-324; 6];
    assert!(analyze_singularity(&model, &mut data, &q, &SingularitySettings::default()).is_ok());
    // Huge wrenches and torques on a finite configuration: the overflow names them.
    let puma = builtin("puma560").unwrap();
    let mut data = puma.data();
    let q = [0.1, 0.2, 0.3, 0.0, 0.3, 0.0];
    let mut out = DVector::zeros(6);
    // Puma's τ = Jᵀ·γ of 1e308 N stays finite (J's entries are below 1): an answer.
    ee_joint_torques(&puma, &mut data, &q, &Vector6::repeat(1e308), &mut out).unwrap();
    assert!(out.iter().all(|v| v.is_finite()));
    // The Stanford arm reaching 1e100 m with 1e300 N: τ overflows, the wrench is named.
    let mut stanford_data = model.data();
    let reach = [0.1, 0.2, 1e100, 0.3, 0.4, 0.5];
    let e = ee_joint_torques(
        &model,
        &mut stanford_data,
        &reach,
        &Vector6::repeat(1e300),
        &mut out,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("invalid wrench:") && e.contains("overflows"),
        "{e}"
    );
    for t in [1e308, 1e200] {
        let mut tau = DVector::zeros(6);
        tau[0] = t;
        let e = wrench_from_torques(&puma, &mut data, &q, &tau, TaskSpace::FULL)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("invalid tau:"), "{e}");
    }
    // Ordinary values are unchanged.
    ee_joint_torques(&puma, &mut data, &q, &Vector6::repeat(1.0), &mut out).unwrap();
    assert!(out.iter().all(|v| v.is_finite()));
}

/// A URDF mimic may come before its master (element order carries no meaning): the
/// configuration variable is the master's.
#[test]
fn urdf_mimic_before_its_master_is_accepted() {
    let urdf = r#"<robot name="g">
<link name="base"/><link name="left"/><link name="right"/>
<joint name="left_finger" type="prismatic"><parent link="base"/><child link="left"/>
  <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/>
  <mimic joint="right_finger" multiplier="-1"/></joint>
<joint name="right_finger" type="prismatic"><parent link="base"/><child link="right"/>
  <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
</robot>"#;
    let model = from_urdf_str(urdf, "g.urdf").unwrap();
    assert_eq!(model.nq(), 1);
    assert_eq!(model.dof_names(), ["right_finger"]);
    let left = &model.joints()[model.joint_index("left_finger").unwrap()];
    assert_eq!(left.coupling.multiplier, -1.0);
}
