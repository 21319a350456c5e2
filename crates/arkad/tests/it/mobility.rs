//! Mobility: Grübler-Kutzbach and the constraint-Jacobian rank on the textbook cases
//! (Tsai 1999, ch. 1): serial arms, the 6-UPS and 6-SPS hexapods, the delta robot in both
//! forearm designs, a planar four-bar.

use arkad::mechanism::*;
use arkad::model::robots::{builtin, BUILTINS};
use arkad::parallel::pose_from_xyz_rpy;
use arkad::parallel::robots::{delta, stewart};
use nalgebra::Vector3;

#[test]
fn serial_arms_have_one_freedom_per_joint() {
    for b in BUILTINS {
        let model = builtin(b.name).unwrap();
        let q: Vec<f64> = (0..model.nq()).map(|k| 0.3 + 0.2 * k as f64).collect();
        let m = mobility(&serial_mechanism(&model, &q).unwrap()).unwrap();
        assert_eq!(m.dof, model.nq(), "{}", b.name);
        assert_eq!(m.loops, 0, "{}", b.name);
        assert_eq!(m.gruebler(), model.nq() as isize, "{}", b.name);
    }
    let planar = builtin("planar3r").unwrap();
    let m = mobility(&serial_mechanism(&planar, &[0.1, 0.2, 0.3]).unwrap()).unwrap();
    assert_eq!(m.motion_space, 3);
}

#[test]
fn hexapods_have_six_whichever_the_legs() {
    let platform = stewart("stewart-6-6").unwrap();
    let pose = pose_from_xyz_rpy([0.01, -0.02, 0.37, 0.05, -0.03, 0.1]);
    let ups = mobility(&stewart_mechanism(&platform, &pose, StewartLegs::Ups).unwrap()).unwrap();
    assert_eq!((ups.dof, ups.gruebler(), ups.idle_freedoms), (6, 6, 0));
    assert_eq!((ups.bodies, ups.joints, ups.loops), (14, 18, 5));
    let sps = mobility(&stewart_mechanism(&platform, &pose, StewartLegs::Sps).unwrap()).unwrap();
    assert_eq!(sps.gruebler_count, 12);
    assert_eq!(sps.idle_freedoms, 6);
    assert_eq!((sps.dof, sps.gruebler()), (6, 6));
    assert_eq!(sps.null_space, 12, "the loops allow the six leg spins too");
    assert!(!sps.count_fails());
}

#[test]
fn delta_has_three_and_its_parallelograms_defeat_the_count() {
    let robot = delta("delta").unwrap();
    let at = Vector3::new(0.05, -0.03, robot.home().z);
    let pa = mobility(&delta_mechanism(&robot, &at, DeltaLegs::Parallelogram).unwrap()).unwrap();
    assert_eq!(pa.dof, 3);
    assert_eq!((pa.bodies, pa.joints), (17, 21));
    assert_eq!(pa.gruebler(), -9, "6·(17 − 21 − 1) + 21");
    assert!(pa.count_fails());
    let rods = mobility(&delta_mechanism(&robot, &at, DeltaLegs::BallJointRods).unwrap()).unwrap();
    assert_eq!(
        (rods.dof, rods.gruebler_count, rods.idle_freedoms),
        (3, 9, 6)
    );
    assert!(!rods.count_fails());
}

#[test]
fn planar_four_bar_has_one() {
    let m = mobility(&four_bar()).unwrap();
    assert_eq!((m.dof, m.motion_space, m.gruebler()), (1, 3, 1));
    assert_eq!(
        m.constraint_rank, 3,
        "a planar loop gives three independent equations"
    );
}

#[test]
fn the_answer_does_not_depend_on_size() {
    let scaled = |k: f64| {
        let m = four_bar();
        let joints: Vec<MechanismJoint> = m
            .joints()
            .iter()
            .map(|j| {
                MechanismJoint::new(j.name.clone(), j.kind, j.bodies, j.point * k, &j.axes).unwrap()
            })
            .collect();
        Mechanism::new("scaled", m.bodies().to_vec(), joints).unwrap()
    };
    for k in [1e-3, 1.0, 1e3] {
        assert_eq!(mobility(&scaled(k)).unwrap().dof, 1);
    }
}

#[test]
fn descriptions_are_checked() {
    let text = |joint: &str| {
        format!("kind = \"mechanism\"\nname = \"m\"\nbodies = [\"ground\", \"link\"]\n[[joints]]\n{joint}\n")
    };
    let ok = from_mechanism_toml_str(
        &text("type = \"revolute\"\nbodies = [\"ground\", \"link\"]\naxis = [0, 0, 1]"),
        "m.toml",
    )
    .unwrap();
    assert_eq!(mobility(&ok).unwrap().dof, 1);
    for (bad, says) in [
        (
            "type = \"revolute\"\nbodies = [\"ground\", \"arm\"]\naxis = [0, 0, 1]",
            "unknown body 'arm'",
        ),
        (
            "type = \"hinge\"\nbodies = [\"ground\", \"link\"]",
            "type = \"hinge\"",
        ),
        (
            "type = \"revolute\"\nbodies = [\"ground\", \"link\"]",
            "needs 1 axes",
        ),
        (
            "type = \"revolute\"\nbodies = [\"ground\", \"link\"]\naxis = [0, 0, 0]",
            "zero axis",
        ),
        (
            "type = \"universal\"\nbodies = [\"ground\", \"link\"]\naxes = [[1, 0, 0], [2, 0, 0]]",
            "parallel",
        ),
    ] {
        let e = from_mechanism_toml_str(&text(bad), "m.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("m.toml") && e.contains(says), "{e}");
    }
    let lonely = "kind = \"mechanism\"\nname = \"m\"\nbodies = [\"ground\", \"link\"]\n";
    let e = from_mechanism_toml_str(lonely, "m.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("not connected"), "{e}");
}
