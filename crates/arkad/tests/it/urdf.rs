//! URDF loading and export, checked against Pinocchio's reference values
//! (`tests/data/reference/pinocchio_*.json`) and by round trips.

use std::path::PathBuf;

use arkad::kinematics::{forward_kinematics, update_frames};
use arkad::model::urdf::{from_urdf_file, from_urdf_str, to_urdf_string, urdf_leaf_links};
use arkad::model::{DhConvention, DhLink, DhTable, Drive, JointKind, JointLimits};
use arkad::spatial::{rot_x, rot_y, rot_z, Inertia, Transform, TransformExt};
use arkad::{Error, Model};
use arkad_testkit::data_dir;
use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

const ROBOTS: [&str; 4] = ["panda", "ur5", "iiwa", "double_pendulum"];

// ---------------------------------------------------------------------------------------
// Reference data
// ---------------------------------------------------------------------------------------

fn urdf_path(robot: &str) -> PathBuf {
    data_dir().join("robots/urdf").join(format!("{robot}.urdf"))
}

#[derive(Deserialize)]
struct RefJoint {
    name: String,
    lower: f64,
    upper: f64,
    effort: f64,
    velocity: f64,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct RefSample {
    q: Vec<f64>,
    ee_pose: Vec<Vec<f64>>,
    joint_poses: Vec<Vec<Vec<f64>>>,
    M: Vec<Vec<f64>>,
    g: Vec<f64>,
}

#[derive(Deserialize)]
struct Reference {
    urdf: String,
    ee_frame: String,
    joint_names: Vec<String>,
    joints: Vec<RefJoint>,
    gravity: [f64; 3],
    samples: Vec<RefSample>,
}

fn reference(robot: &str) -> Reference {
    let path = data_dir()
        .join("reference")
        .join(format!("pinocchio_{robot}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn matrix4(rows: &[Vec<f64>]) -> Matrix4<f64> {
    assert_eq!(rows.len(), 4);
    Matrix4::from_fn(|i, j| rows[i][j])
}

/// The model of the chain the reference was computed for.
fn reference_model(robot: &str) -> (Reference, Model) {
    let r = reference(robot);
    let full = from_urdf_file(&data_dir().join(&r.urdf)).expect("the reference URDF loads");
    let model = full
        .reduced_to_chain(&r.ee_frame, None)
        .expect("the EE frame exists");
    (r, model)
}

fn max_abs_diff(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).abs().max()
}

// ---------------------------------------------------------------------------------------
// Against Pinocchio
// ---------------------------------------------------------------------------------------

#[test]
fn poses_match_pinocchio() {
    for robot in ROBOTS {
        let (r, model) = reference_model(robot);
        assert_eq!(
            model.dof_names(),
            r.joint_names,
            "{robot}: configuration order"
        );
        assert_eq!(model.frames()[model.ee_frame()].name, r.ee_frame);
        let mut data = model.data();
        for (s, sample) in r.samples.iter().enumerate() {
            forward_kinematics(&model, &mut data, &sample.q).unwrap();
            update_frames(&model, &mut data);
            let err = max_abs_diff(&data.world_from_ee.to_matrix4(), &matrix4(&sample.ee_pose));
            assert!(err < 1e-12, "{robot} sample {s}: EE pose off by {err:e}");
            assert_eq!(model.link_frames().len(), sample.joint_poses.len());
            for (i, expected) in sample.joint_poses.iter().enumerate() {
                let got = data.world_from_frame[model.link_frames()[i]].to_matrix4();
                let err = max_abs_diff(&got, &matrix4(expected));
                assert!(
                    err < 1e-12,
                    "{robot} sample {s}: pose of joint {i} off by {err:e}"
                );
            }
        }
    }
}

#[test]
fn limits_match_the_files() {
    for robot in ROBOTS {
        let (r, model) = reference_model(robot);
        assert_eq!(model.gravity().as_slice(), &r.gravity);
        for rj in &r.joints {
            let j = &model.joints()[model.joint_index(&rj.name).unwrap()];
            let l = &j.limits;
            if rj.lower == 0.0 && rj.upper == 0.0 {
                // lower = upper = 0 (the double pendulum) is read as "no position limits".
                assert_eq!(
                    (l.lower, l.upper),
                    (f64::NEG_INFINITY, f64::INFINITY),
                    "{robot} {}",
                    rj.name
                );
            } else {
                assert_eq!(
                    (l.lower, l.upper),
                    (rj.lower, rj.upper),
                    "{robot} {}",
                    rj.name
                );
            }
            assert_eq!(l.effort, Some(rj.effort), "{robot} {}", rj.name);
            assert_eq!(l.velocity, Some(rj.velocity), "{robot} {}", rj.name);
        }
    }
}

/// Joint-space inertia and gravity torque from the body inertias, through the Jacobian of
/// each body: `M = Σ m·Jvᵀ·Jv + Jωᵀ·I·Jω`, `g = −Σ m·Jvᵀ·g₀` (an independent check of the
/// inertias, since arkad's dynamics are not part of this test).
fn mass_matrix_and_gravity(model: &Model, q: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
    let mut data = model.data();
    forward_kinematics(model, &mut data, q).unwrap();
    let n = model.nq();
    let mut m: DMatrix<f64> = DMatrix::zeros(n, n);
    let mut g: DVector<f64> = DVector::zeros(n);
    for (b, body) in model.body_inertias().iter().enumerate() {
        let pose = &data.world_from_joint[b];
        let com = pose.transform_point(&body.com.into()).coords;
        let r = pose.rotation.matrix();
        let inertia = r * body.inertia_com * r.transpose();
        let mut jv: DMatrix<f64> = DMatrix::zeros(3, n);
        let mut jw: DMatrix<f64> = DMatrix::zeros(3, n);
        let mut k = Some(b);
        while let Some(j) = k {
            let joint = &model.joints()[j];
            let axis = data.world_from_joint[j].rotation * joint.axis().into_inner();
            let origin = data.world_from_joint[j].translation.vector;
            let c = joint.coupling;
            let (v, w) = match joint.kind {
                JointKind::Revolute => (axis.cross(&(com - origin)), axis),
                JointKind::Prismatic => (axis, Vector3::zeros()),
            };
            for row in 0..3 {
                jv[(row, c.index)] += c.multiplier * v[row];
                jw[(row, c.index)] += c.multiplier * w[row];
            }
            k = joint.parent;
        }
        let inertia: DMatrix<f64> = DMatrix::from_column_slice(3, 3, inertia.as_slice());
        m += body.mass * jv.transpose() * &jv + jw.transpose() * inertia * &jw;
        let g0 = DVector::from_column_slice(model.gravity().as_slice());
        g -= body.mass * jv.transpose() * g0;
    }
    (m, g)
}

#[test]
fn inertias_give_pinocchio_mass_matrix_and_gravity_torque() {
    for robot in ROBOTS {
        let (r, model) = reference_model(robot);
        for (s, sample) in r.samples.iter().enumerate() {
            let (m, g) = mass_matrix_and_gravity(&model, &sample.q);
            let n = model.nq();
            for i in 0..n {
                for j in 0..n {
                    let err = (m[(i, j)] - sample.M[i][j]).abs();
                    assert!(
                        err < 1e-10,
                        "{robot} sample {s}: M[{i}][{j}] off by {err:e}"
                    );
                }
                let err = (g[i] - sample.g[i]).abs();
                assert!(err < 1e-9, "{robot} sample {s}: g[{i}] off by {err:e}");
            }
        }
    }
}

#[test]
fn panda_hand_and_fingers_are_lumped_into_joint7() {
    let (_, model) = reference_model("panda");
    let chain_links = [
        4.970684, 0.646926, 3.228604, 3.587895, 1.225946, 1.666555, 0.735522,
    ];
    let hand_and_fingers = 0.73 + 0.015 + 0.015;
    let expected: f64 = chain_links.iter().sum::<f64>() + hand_and_fingers;
    assert!(
        (model.total_mass() - expected).abs() < 1e-12,
        "{} vs {expected}",
        model.total_mass()
    );
    let b7 = &model.body_inertias()[6];
    assert!((b7.mass - 1.495522).abs() < 1e-12, "{}", b7.mass);
    // Centre of mass: link 7's, the hand's at Tz(0.107)·Rz(−π/4) and the fingers' 0.0584 m
    // further along z.
    let hand = Transform::from_xyz(0.0, 0.0, 0.107)
        * Transform::from_rotation(rot_z(-std::f64::consts::FRAC_PI_4));
    let c_hand: Vector3<f64> = hand.transform_point(&[-0.01, 0.0, 0.03].into()).coords;
    let c_fingers: Vector3<f64> = hand.transform_point(&[0.0, 0.0, 0.0584].into()).coords;
    let c7 = Vector3::new(1.0517e-02, -4.252e-03, 6.1597e-02);
    let com: Vector3<f64> = (0.735522 * c7 + 0.73 * c_hand + 0.03 * c_fingers) / 1.495522;
    assert!(
        (b7.com - com).abs().max() < 1e-12,
        "{:?} vs {com:?}",
        b7.com
    );
    // The base link is fixed to the world: it adds nothing.
    let full = from_urdf_file(&urdf_path("panda")).unwrap();
    assert!((full.total_mass() - expected).abs() < 1e-12);
}

#[test]
fn default_end_effector_and_leaf_links() {
    let panda = from_urdf_file(&urdf_path("panda")).unwrap();
    assert_eq!(
        panda.nq(),
        8,
        "seven arm joints and one finger (the other mimics it)"
    );
    assert_eq!(panda.njoints(), 9);
    assert_eq!(
        urdf_leaf_links(&panda),
        ["panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"]
    );
    assert_eq!(panda.frames()[panda.ee_frame()].name, "panda_hand_tcp");
    assert_eq!(panda.name(), "panda");
    for robot in ["iiwa", "double_pendulum"] {
        let m = from_urdf_file(&urdf_path(robot)).unwrap();
        let r = reference(robot);
        assert_eq!(
            m.frames()[m.ee_frame()].name,
            r.ee_frame,
            "{robot}: a serial chain ends at its last link"
        );
        assert_eq!(urdf_leaf_links(&m), [r.ee_frame.as_str()]);
    }
    let ur5 = from_urdf_file(&urdf_path("ur5")).unwrap();
    assert_eq!(
        ur5.frames()[0].name,
        "world",
        "the root link is the world frame"
    );
    assert_eq!(
        urdf_leaf_links(&ur5),
        ["ee_link", "tool0"],
        "'base' is fixed to the world"
    );
    assert_eq!(ur5.frames()[ur5.ee_frame()].name, "ee_link");
}

#[test]
fn damping_is_stored_motor_side() {
    let iiwa = from_urdf_file(&urdf_path("iiwa")).unwrap();
    for j in iiwa.joints() {
        assert_eq!(
            j.drive,
            Drive {
                viscous: 0.5,
                ..Drive::default()
            }
        );
    }
    let xml = r#"<robot name="geared">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="arm"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
    <dynamics damping="0.4" friction="0.6"/>
  </joint>
  <transmission name="t">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="m"><mechanicalReduction>-2</mechanicalReduction></actuator>
  </transmission>
</robot>"#;
    let m = from_urdf_str(xml, "geared.urdf").unwrap();
    let d = m.joints()[0].drive;
    assert_eq!(d.gear_ratio, -2.0);
    assert_eq!(d.motor_inertia, 0.0);
    assert!(
        (d.viscous - 0.1).abs() < 1e-15 && (d.gear_ratio.powi(2) * d.viscous - 0.4).abs() < 1e-15
    );
    assert!((d.coulomb[0] - 0.3).abs() < 1e-15 && (d.coulomb[1] + 0.3).abs() < 1e-15);
    assert!((d.gear_ratio.abs() * d.coulomb[0] - 0.6).abs() < 1e-15);
    // The joint-level <mechanicalReduction> of the other ROS format takes precedence.
    let xml2 = xml.replace(
        "<hardwareInterface>EffortJointInterface</hardwareInterface>",
        "<mechanicalReduction>4</mechanicalReduction>",
    );
    assert_eq!(
        from_urdf_str(&xml2, "geared.urdf").unwrap().joints()[0]
            .drive
            .gear_ratio,
        4.0
    );
}

#[test]
fn inertial_origin_rotates_the_inertia_into_the_link_frame() {
    let xml = r#"<robot name="r">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 1.1"/>
      <mass value="2"/>
      <inertia ixx="0.1" ixy="0.01" ixz="0.02" iyy="0.2" iyz="0.03" izz="0.3"/>
    </inertial>
  </link>
  <link name="tip">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="j" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 2"/></joint>
  <joint name="f" type="fixed"><origin xyz="0 0 1" rpy="0 0.5 0"/><parent link="arm"/><child link="tip"/></joint>
</robot>"#;
    let m = from_urdf_str(xml, "r.urdf").unwrap();
    assert_eq!(m.joints()[0].axis().into_inner(), Vector3::z());
    assert_eq!(m.joints()[0].limits, JointLimits::default());
    let r = rot_z(1.1) * rot_y(-0.2) * rot_x(0.3);
    let i = Matrix3::new(0.1, 0.01, 0.02, 0.01, 0.2, 0.03, 0.02, 0.03, 0.3);
    let arm = Inertia::new(
        2.0,
        Vector3::new(0.1, 0.2, 0.3),
        r.matrix() * i * r.matrix().transpose(),
    );
    let tip = Inertia::new(1.0, Vector3::new(0.0, 0.0, 1.0), Matrix3::identity() * 0.01);
    let expected = arm.combined(&tip);
    let got = &m.body_inertias()[0];
    assert!((got.mass - 3.0).abs() < 1e-15);
    assert!((got.com - expected.com).abs().max() < 1e-15);
    assert!((got.inertia_com - expected.inertia_com).abs().max() < 1e-15);
}

#[test]
fn mimic_joint_follows_its_master() {
    let xml = r#"<robot name="gripper">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="master" type="prismatic">
    <parent link="base"/><child link="a"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.2"/>
  </joint>
  <joint name="follower" type="prismatic">
    <origin xyz="0 0 0.1"/>
    <parent link="base"/><child link="b"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.08" effort="10" velocity="0.2"/>
    <mimic joint="master" multiplier="2" offset="0.01"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="a"/><child link="c"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1"/>
  </joint>
</robot>"#;
    let m = from_urdf_str(xml, "gripper.urdf").unwrap();
    assert_eq!(m.nq(), 2);
    assert_eq!(m.njoints(), 3);
    assert_eq!(m.dof_names(), ["master", "wrist"]);
    let follower = &m.joints()[m.joint_index("follower").unwrap()];
    assert_eq!(follower.coupling.index, 0);
    assert_eq!(
        (follower.coupling.multiplier, follower.coupling.offset),
        (2.0, 0.01)
    );
    let mut data = m.data();
    let q = [0.015, 0.3];
    forward_kinematics(&m, &mut data, &q).unwrap();
    update_frames(&m, &mut data);
    let b = data.world_from_frame[m.frame_index("b").unwrap()];
    let expected = Vector3::new(0.0, -(2.0 * 0.015 + 0.01), 0.1);
    assert!((b.translation.vector - expected).abs().max() < 1e-15);
    // It survives the round trip.
    let back = from_urdf_str(&to_urdf_string(&m), "gripper-export.urdf").unwrap();
    assert_eq!(back.nq(), 2);
    assert_eq!(
        back.joints()[back.joint_index("follower").unwrap()].coupling,
        follower.coupling
    );
}

// ---------------------------------------------------------------------------------------
// Round trips
// ---------------------------------------------------------------------------------------

fn random_q(model: &Model, rng: &mut ChaCha8Rng) -> Vec<f64> {
    arkad_testkit::random::random_configuration(rng, model)
        .as_slice()
        .to_vec()
}

fn assert_close_inertia(what: &str, a: &Inertia, b: &Inertia) {
    assert!(
        (a.mass - b.mass).abs() < 1e-12,
        "{what}: mass {} vs {}",
        a.mass,
        b.mass
    );
    assert!(
        (a.com - b.com).abs().max() < 1e-12,
        "{what}: com {:?} vs {:?}",
        a.com,
        b.com
    );
    let err = (a.inertia_com - b.inertia_com).abs().max();
    assert!(err < 1e-12, "{what}: inertia off by {err:e}");
}

/// Exports `model`, reads it back and checks that nothing observable changed.
fn assert_round_trip(model: &Model) -> Model {
    let text = to_urdf_string(model);
    let back = from_urdf_str(&text, "export.urdf").unwrap_or_else(|e| panic!("{e}\n{text}"));
    let what = model.name();
    assert_eq!(back.name(), model.name());
    assert_eq!(back.nq(), model.nq(), "{what}");
    assert_eq!(back.dof_names(), model.dof_names(), "{what}");
    assert_eq!(back.njoints(), model.njoints(), "{what}");
    assert_eq!(
        back.frames()[back.ee_frame()].name,
        model.frames()[model.ee_frame()].name,
        "{what}"
    );
    assert_eq!(back.gravity(), model.gravity());
    assert!(
        (back.tool().to_matrix4() - model.tool().to_matrix4())
            .abs()
            .max()
            < 1e-15
    );
    match (model.payload(), back.payload()) {
        (None, None) => {}
        (Some(a), Some(b)) => assert_close_inertia("payload", a, b),
        _ => panic!("{what}: payload lost"),
    }
    for (i, j) in model.joints().iter().enumerate() {
        let k = back.joint_index(&j.name).unwrap();
        assert_eq!(k, i, "{what}: joint order");
        let b = &back.joints()[k];
        assert_eq!(b.kind, j.kind, "{what} {}", j.name);
        assert!((b.axis().into_inner() - j.axis().into_inner()).abs().max() < 1e-15);
        assert_eq!(b.limits, j.limits, "{what} {}", j.name);
        assert_eq!(b.coupling, j.coupling, "{what} {}", j.name);
        assert_eq!(b.drive, j.drive, "{what} {}", j.name);
        let (da, db) = (j.drive, b.drive);
        assert!(
            (db.gear_ratio.powi(2) * db.viscous - da.gear_ratio.powi(2) * da.viscous).abs() < 1e-12
        );
        assert_close_inertia(
            &format!("{what} body {}", j.name),
            &back.body_inertias()[k],
            &model.body_inertias()[i],
        );
        assert_eq!(
            back.frames()[back.link_frames()[k]].name,
            model.frames()[model.link_frames()[i]].name,
            "{what}: frame of joint {}",
            j.name
        );
    }
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut da, mut db) = (model.data(), back.data());
    let map: Vec<usize> = model
        .frames()
        .iter()
        .map(|f| back.frame_index(&f.name).unwrap())
        .collect();
    for _ in 0..10 {
        let q = random_q(model, &mut rng);
        forward_kinematics(model, &mut da, &q).unwrap();
        update_frames(model, &mut da);
        forward_kinematics(&back, &mut db, &q).unwrap();
        update_frames(&back, &mut db);
        for (k, f) in model.frames().iter().enumerate() {
            let err = max_abs_diff(
                &da.world_from_frame[k].to_matrix4(),
                &db.world_from_frame[map[k]].to_matrix4(),
            );
            assert!(err < 1e-12, "{what}: frame {} off by {err:e}", f.name);
        }
        let err = max_abs_diff(
            &da.world_from_ee.to_matrix4(),
            &db.world_from_ee.to_matrix4(),
        );
        assert!(err < 1e-12, "{what}: EE off by {err:e}");
    }
    back
}

#[test]
fn reference_urdfs_round_trip() {
    for robot in ROBOTS {
        let full = from_urdf_file(&urdf_path(robot)).unwrap();
        let back = assert_round_trip(&full);
        let names = |m: &Model| {
            m.frames()
                .iter()
                .map(|f| f.name.clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(
            names(&back),
            names(&full),
            "{robot}: the links and their order are kept"
        );
        assert_eq!(urdf_leaf_links(&back), urdf_leaf_links(&full));
        // A second export changes nothing but rounding.
        assert_round_trip(&back);
        let (_, reduced) = reference_model(robot);
        assert_round_trip(&reduced);
    }
}

fn dh_table(convention: DhConvention) -> DhTable {
    let inertia = |m: f64, c: [f64; 3]| {
        Inertia::new(
            m,
            Vector3::from(c),
            Matrix3::new(0.02, 0.001, -0.002, 0.001, 0.03, 0.003, -0.002, 0.003, 0.01),
        )
    };
    let row1 = DhLink {
        inertia: inertia(2.0, [0.01, -0.02, 0.05]),
        drive: Drive {
            motor_inertia: 2e-4,
            gear_ratio: -62.6,
            viscous: 1.48e-3,
            coulomb: [0.395, -0.435],
        },
        ..DhLink::revolute(0.1, std::f64::consts::FRAC_PI_2, 0.3, 0.2).with_limits(-2.5, 2.5)
    };
    let mut row2 = DhLink {
        inertia: inertia(1.5, [0.0, 0.1, -0.2]),
        ..DhLink::prismatic(
            0.05,
            -std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
            0.1,
        )
        .with_limits(0.0, 0.5)
    };
    row2.limits.velocity = Some(0.7);
    row2.limits.acceleration = Some(3.0);
    row2.limits.jerk = Some(40.0);
    row2.limits.effort = Some(100.0);
    let row3 = DhLink {
        flip: true,
        inertia: inertia(0.5, [0.02, 0.0, 0.01]),
        ..DhLink::revolute(0.2, 0.0, 0.05, -0.3)
    };
    DhTable {
        base: Transform::from_xyz_rpy([0.1, -0.2, 0.5], [0.0, 0.0, 0.7]),
        tool: Transform::from_xyz_rpy([0.0, 0.0, 0.12], [0.1, 0.2, -0.3]),
        ..DhTable::new(convention, vec![row1, row2, row3])
    }
}

#[test]
fn dh_models_round_trip() {
    for convention in [DhConvention::Standard, DhConvention::Modified] {
        let model = Model::from_dh(
            format!("dh_{}", convention.name()),
            "test arm",
            dh_table(convention),
            None,
        )
        .unwrap();
        let back = assert_round_trip(&model);
        assert!(back.dh().is_none());
        for (k, f) in model.frames().iter().enumerate() {
            let b = &back.frames()[back.frame_index(&f.name).unwrap()];
            assert_eq!(b.parent, f.parent, "frame {k} stays on its body");
        }
        // Tool, payload and gravity are carried by arkad's extension elements.
        let loaded = model
            .with_tool(Transform::from_xyz(0.0, 0.05, 0.2))
            .with_payload(Inertia::new(
                0.8,
                Vector3::new(0.0, 0.01, 0.03),
                Matrix3::identity() * 1e-3,
            ))
            .unwrap()
            .with_gravity(Vector3::new(0.0, -9.81, 0.0))
            .unwrap();
        assert_round_trip(&loaded);
    }
}

#[test]
fn export_read_as_plain_urdf_keeps_kinematics_and_joint_side_friction() {
    let model = Model::from_dh("dh", "", dh_table(DhConvention::Standard), None).unwrap();
    let text = model.to_urdf();
    let plain: String = text
        .lines()
        .filter(|l| !l.contains("<arkad:"))
        .map(|l| format!("{l}\n"))
        .collect();
    let back = Model::from_urdf_str(&plain, "plain.urdf").unwrap();
    assert_eq!(
        back.frames()[back.ee_frame()].name,
        "link3",
        "the deepest leaf"
    );
    for (j, b) in model.joints().iter().zip(back.joints()) {
        let (d, p) = (j.drive, b.drive);
        assert_eq!((p.gear_ratio, p.motor_inertia), (1.0, 0.0));
        let g = d.gear_ratio;
        assert!((p.viscous - g * g * d.viscous).abs() < 1e-12);
        let tc = g.abs() * 0.5 * (d.coulomb[0] - d.coulomb[1]);
        assert!((p.coulomb[0] - tc).abs() < 1e-12 && (p.coulomb[1] + tc).abs() < 1e-12);
    }
    let q = [0.3, 0.2, -1.0];
    let (mut da, mut db) = (model.data(), back.data());
    forward_kinematics(&model, &mut da, &q).unwrap();
    update_frames(&model, &mut da);
    forward_kinematics(&back, &mut db, &q).unwrap();
    update_frames(&back, &mut db);
    for (k, f) in model.frames().iter().enumerate() {
        let kb = back.frame_index(&f.name).unwrap();
        let err = max_abs_diff(
            &da.world_from_frame[k].to_matrix4(),
            &db.world_from_frame[kb].to_matrix4(),
        );
        assert!(err < 1e-12, "frame {}: {err:e}", f.name);
    }
}

// ---------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------

fn parse_error(xml: &str, name: &str) -> String {
    match from_urdf_str(xml, name) {
        Ok(_) => panic!("{name} should not load"),
        Err(e) => {
            assert!(matches!(e, Error::Parse { .. }), "{e:?}");
            e.to_string()
        }
    }
}

fn assert_mentions(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "'{message}' should mention '{p}'");
    }
}

const GOOD_HEAD: &str = r#"<robot name="r">
  <link name="base"/>
  <link name="arm"/>
"#;

#[test]
fn malformed_xml_gives_the_line() {
    let xml = "<robot name=\"r\">\n  <link name=\"base\">\n  </lnk>\n</robot>\n";
    let m = parse_error(xml, "broken.urdf");
    assert_mentions(&m, &["broken.urdf:3", "malformed XML"]);
}

#[test]
fn unknown_parent_link_is_named() {
    let xml = format!(
        "{GOOD_HEAD}  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"nolink\"/>\n    <child link=\"arm\"/>\n  </joint>\n</robot>"
    );
    let m = parse_error(&xml, "parent.urdf");
    assert_mentions(&m, &["parent.urdf:5", "'nolink'", "joint 'j'"]);
}

#[test]
fn bad_number_is_reported() {
    let xml = format!(
        "{GOOD_HEAD}  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"base\"/><child link=\"arm\"/>\n    <origin xyz=\"1.0 abc 0\"/>\n  </joint>\n</robot>"
    );
    let m = parse_error(&xml, "number.urdf");
    assert_mentions(
        &m,
        &["number.urdf:6", "'abc' is not a number", "joint 'j'", "xyz"],
    );
    let short = xml.replace("1.0 abc 0", "1.0 2.0");
    assert_mentions(
        &parse_error(&short, "number.urdf"),
        &["number.urdf:6", "expected 3 numbers"],
    );
    let mass = "<robot name=\"r\">\n<link name=\"base\"/>\n<link name=\"arm\">\n<inertial>\n<mass value=\"1.0 abc\"/>\n<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>\n</inertial>\n</link>\n</robot>";
    assert_mentions(
        &parse_error(mass, "mass.urdf"),
        &["mass.urdf:5", "link 'arm'"],
    );
}

#[test]
fn floating_joint_is_rejected() {
    let xml = format!(
        "{GOOD_HEAD}  <joint name=\"free\" type=\"floating\">\n    <parent link=\"base\"/><child link=\"arm\"/>\n  </joint>\n</robot>"
    );
    let m = parse_error(&xml, "floating.urdf");
    assert_mentions(&m, &["floating.urdf:4", "joint 'free'", "floating"]);
    let planar = xml.replace("floating", "planar");
    assert_mentions(
        &parse_error(&planar, "planar.urdf"),
        &["planar.urdf:4", "planar"],
    );
}

#[test]
fn missing_file_is_an_io_error() {
    let path = data_dir().join("robots/urdf/no_such_robot.urdf");
    match from_urdf_file(&path) {
        Err(e @ Error::Io { .. }) => assert!(e.to_string().contains("no_such_robot.urdf"), "{e}"),
        other => panic!("expected an Io error, got {other:?}"),
    }
}

#[test]
fn bad_mimics_are_rejected() {
    let xml = format!(
        "{GOOD_HEAD}  <link name=\"c\"/>\n  <joint name=\"j\" type=\"continuous\">\n    <parent link=\"base\"/><child link=\"arm\"/>\n  </joint>\n  <joint name=\"k\" type=\"continuous\">\n    <parent link=\"arm\"/><child link=\"c\"/>\n    <mimic joint=\"ghost\"/>\n  </joint>\n</robot>"
    );
    let m = parse_error(&xml, "mimic.urdf");
    assert_mentions(
        &m,
        &["mimic.urdf:10", "joint 'k'", "'ghost'", "does not exist"],
    );
    // A mimic of a mimic.
    let chain = xml
        .replace("<mimic joint=\"ghost\"/>", "<mimic joint=\"j\"/>")
        .replace(
            "<parent link=\"base\"/><child link=\"arm\"/>",
            "<parent link=\"base\"/><child link=\"arm\"/><mimic joint=\"k\"/>",
        );
    assert_mentions(
        &parse_error(&chain, "mimic2.urdf"),
        &["mimic2.urdf:6", "joint 'j'", "itself a mimic"],
    );
}

#[test]
fn structural_errors_are_reported() {
    // Duplicated link name.
    let dup = "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"a\"/>\n</robot>";
    assert_mentions(
        &parse_error(dup, "dup.urdf"),
        &["dup.urdf:3", "'a'", "twice"],
    );
    // Two roots.
    let roots = "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n</robot>";
    assert_mentions(&parse_error(roots, "roots.urdf"), &["roots.urdf:3", "root"]);
    // A cycle apart from the root.
    let cycle = "<robot name=\"r\">\n<link name=\"w\"/>\n<link name=\"a\"/>\n<link name=\"b\"/>\n\
        <joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n\
        <joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n</robot>";
    assert_mentions(
        &parse_error(cycle, "cycle.urdf"),
        &["cycle.urdf:5", "cycle"],
    );
    // Missing joint type and missing child.
    let no_type = format!("{GOOD_HEAD}<joint name=\"j\">\n<parent link=\"base\"/><child link=\"arm\"/></joint>\n</robot>");
    assert_mentions(
        &parse_error(&no_type, "type.urdf"),
        &["type.urdf:4", "'type'"],
    );
    let no_child = format!(
        "{GOOD_HEAD}<joint name=\"j\" type=\"fixed\">\n<parent link=\"base\"/></joint>\n</robot>"
    );
    assert_mentions(
        &parse_error(&no_child, "child.urdf"),
        &["child.urdf:4", "<child>"],
    );
    // Zero axis and inverted limits.
    let axis = format!(
        "{GOOD_HEAD}<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>\n<axis xyz=\"0 0 0\"/></joint>\n</robot>"
    );
    assert_mentions(
        &parse_error(&axis, "axis.urdf"),
        &["axis.urdf:5", "zero length"],
    );
    let limits = format!(
        "{GOOD_HEAD}<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>\n<limit lower=\"1\" upper=\"-1\"/></joint>\n</robot>"
    );
    assert_mentions(
        &parse_error(&limits, "limits.urdf"),
        &["limits.urdf:5", "lower limit"],
    );
}
