//! Direct kinematics against Robotics Toolbox (`rtb_*.json`) and against identities.
//!
//! Tolerance 1e-12 absolute on poses: the reference values are float64 products of at most
//! ~8 transforms with entries of order 1 m, so the round-off of either side is ~1e-15; 1e-12
//! leaves room for a different (but exact) association of the products.

use arkad::kinematics::{ee_pose, forward_kinematics};
use arkad::model::robots::{builtin, BUILTINS};
use arkad::model::toml::{from_toml_str, to_toml_string};
use arkad::model::{DhConvention, DhLink, DhTable};
use arkad::spatial::{Inertia, Transform, TransformExt};
use arkad::Model;
use arkad_testkit::reference::RtbRef;
use arkad_testkit::{assert_matrix_close, dh_table, load_rtb, random_in_limits, rng, RTB_ROBOTS};

const TOL: f64 = 1e-12;

fn check_against_reference(model: &Model, r: &RtbRef, table: &DhTable) {
    let mut data = model.data();
    for (s, sample) in r.samples.iter().enumerate() {
        let q = sample.q.as_slice();
        let pose = ee_pose(model, &mut data, q).unwrap();
        assert_matrix_close(
            &format!("{} sample {s} fkine", r.robot),
            &pose.to_matrix4(),
            &sample.fkine,
            TOL,
        );
        // joint_poses: frame i of the convention, base · A1 ⋯ Ai.
        let mut t = table.base;
        for (i, (link, &qi)) in table.links.iter().zip(q).enumerate() {
            t *= link.transform(table.convention, qi);
            let got = data.world_from_frame[model.link_frames()[i]].to_matrix4();
            assert_matrix_close(
                &format!("{} sample {s} frame {}", r.robot, i + 1),
                &got,
                &t.to_matrix4(),
                TOL,
            );
        }
        let direct = table.fkine(q).unwrap();
        assert_matrix_close("DhTable::fkine", &direct.to_matrix4(), &sample.fkine, TOL);
    }
}

#[test]
fn dh_models_match_robotics_toolbox_fkine() {
    for robot in RTB_ROBOTS {
        let r = load_rtb(robot);
        let table = dh_table(&r);
        let model = Model::from_dh(robot, "", table.clone(), None).unwrap();
        assert_eq!(model.nq(), r.n_joints);
        check_against_reference(&model, &r, &table);
        // The built-in, loaded from its embedded TOML, carries the same parameters.
        let b = builtin(robot).unwrap();
        assert_eq!(b.dh().unwrap(), &table, "{robot}: built-in DH table");
        check_against_reference(&b, &r, &table);
    }
}

#[test]
fn every_builtin_round_trips_through_toml() {
    let mut g = rng(7);
    for b in BUILTINS {
        let model = builtin(b.name).unwrap();
        let text = to_toml_string(&model);
        let back =
            from_toml_str(&text, "exported").unwrap_or_else(|e| panic!("{}: {e}\n{text}", b.name));
        assert_eq!(back.nq(), model.nq());
        assert_eq!(back.frames().len(), model.frames().len(), "{}", b.name);
        let (lo, hi) = model.position_limits();
        let (mut d1, mut d2) = (model.data(), back.data());
        for _ in 0..10 {
            let q = random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
            ee_pose(&model, &mut d1, q.as_slice()).unwrap();
            ee_pose(&back, &mut d2, q.as_slice()).unwrap();
            for (f, frame) in model.frames().iter().enumerate() {
                let k = back.frame_index(&frame.name).unwrap();
                assert_matrix_close(
                    &format!("{} frame {}", b.name, frame.name),
                    &d2.world_from_frame[k].to_matrix4(),
                    &d1.world_from_frame[f].to_matrix4(),
                    1e-12,
                );
            }
            assert_matrix_close(
                b.name,
                &d2.world_from_ee.to_matrix4(),
                &d1.world_from_ee.to_matrix4(),
                1e-12,
            );
        }
        for (a, c) in model.body_inertias().iter().zip(back.body_inertias()) {
            assert!(
                (a.mass - c.mass).abs() < 1e-12
                    && (a.com - c.com).norm() < 1e-12
                    && (a.inertia_com - c.inertia_com).norm() < 1e-12,
                "{}: inertia",
                b.name
            );
        }
        for (a, c) in model.joints().iter().zip(back.joints()) {
            assert_eq!(a.drive, c.drive, "{}", b.name);
            assert_eq!(a.limits, c.limits, "{}", b.name);
        }
    }
}

#[test]
fn same_data_twice_gives_the_same_answer() {
    let model = builtin("panda").unwrap();
    let mut data = model.data();
    let q = [0.1, -0.4, 0.3, -2.0, 0.2, 1.5, -0.7];
    let a = ee_pose(&model, &mut data, &q).unwrap();
    ee_pose(&model, &mut data, &[0.0; 7]).unwrap();
    let b = ee_pose(&model, &mut data, &q).unwrap();
    assert_eq!(a, b);
}

#[test]
fn gantry_moves_along_the_world_axes() {
    let model = builtin("gantry").unwrap();
    let mut data = model.data();
    let home = ee_pose(&model, &mut data, &[0.0; 3]).unwrap();
    let moved = ee_pose(&model, &mut data, &[0.3, 0.2, 0.1]).unwrap();
    let d = moved.translation.vector - home.translation.vector;
    assert!(
        (d - nalgebra::Vector3::new(0.3, 0.2, -0.1)).norm() < 1e-14,
        "{d}"
    );
    assert!((home.translation.z - 1.0).abs() < 1e-14);
}

#[test]
fn planar_arms_reach_the_sum_of_their_links() {
    for (name, reach) in [("planar2r", 2.0), ("planar3r", 1.5)] {
        let model = builtin(name).unwrap();
        let mut data = model.data();
        let p = ee_pose(&model, &mut data, &vec![0.0; model.nq()]).unwrap();
        assert!((p.translation.x - reach).abs() < 1e-14 && p.translation.y.abs() < 1e-14);
        let mut q = vec![0.0; model.nq()];
        q[0] = std::f64::consts::FRAC_PI_2;
        let p = ee_pose(&model, &mut data, &q).unwrap();
        assert!((p.translation.y - reach).abs() < 1e-14 && p.translation.x.abs() < 1e-14);
    }
}

#[test]
fn scara_stroke_moves_the_tool_down() {
    let model = builtin("scara").unwrap();
    let mut data = model.data();
    let a = ee_pose(&model, &mut data, &[0.3, -0.5, 0.0, 1.0]).unwrap();
    let b = ee_pose(&model, &mut data, &[0.3, -0.5, 0.1, 1.0]).unwrap();
    let d = b.translation.vector - a.translation.vector;
    assert!(
        (d - nalgebra::Vector3::new(0.0, 0.0, -0.1)).norm() < 1e-14,
        "{d}"
    );
    // The tool axis points down and the reach is 0.6 m at q = 0.
    let home = ee_pose(&model, &mut data, &[0.0; 4]).unwrap();
    assert!((home.translation.x - 0.6).abs() < 1e-14);
    assert!((home.rotation * nalgebra::Vector3::z() + nalgebra::Vector3::z()).norm() < 1e-14);
}

#[test]
fn flipped_prismatic_and_offsets_follow_the_dh_formula() {
    let mut rows = vec![
        DhLink::revolute(0.2, 0.5, 0.1, 0.3),
        DhLink::prismatic(0.1, -0.4, 0.7, 0.05),
        DhLink::revolute(0.0, 1.2, -0.3, -0.2),
    ];
    rows[1].flip = true;
    rows[2].flip = true;
    for convention in [DhConvention::Standard, DhConvention::Modified] {
        let mut table = DhTable::new(convention, rows.clone());
        table.base = Transform::from_xyz_rpy([0.1, 0.2, 0.3], [0.3, -0.2, 0.1]);
        table.tool = Transform::from_xyz_rpy([0.0, 0.0, 0.1], [0.0, 0.0, 0.5]);
        let model = Model::from_dh("t", "", table.clone(), None).unwrap();
        let mut data = model.data();
        let q = [0.4, 0.25, -1.1];
        let got = ee_pose(&model, &mut data, &q).unwrap();
        // The formula written out with the flips applied by hand.
        let mut t = table.base;
        for (l, &qi) in table.links.iter().zip(&q) {
            let mut unflipped = l.clone();
            unflipped.flip = false;
            t *= unflipped.transform(convention, if l.flip { -qi } else { qi });
        }
        t *= table.tool;
        assert_matrix_close("flipped", &got.to_matrix4(), &t.to_matrix4(), 1e-14);
    }
}

#[test]
fn wrong_joint_count_and_nan_are_errors() {
    let model = builtin("puma560").unwrap();
    let mut data = model.data();
    let e = forward_kinematics(&model, &mut data, &[0.0; 5]).unwrap_err();
    assert_eq!(e.to_string(), "q: expected 6 values, got 5");
    let e =
        forward_kinematics(&model, &mut data, &[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0]).unwrap_err();
    assert!(e.to_string().contains("element 1 is NaN"), "{e}");
}

#[test]
fn locking_a_joint_keeps_the_kinematics_at_its_value() {
    let full = builtin("puma560").unwrap();
    let q = [0.3, -0.2, 0.5, 1.1, -0.4, 0.9];
    let locked = full.with_locked_joints(&[2], &q).unwrap();
    assert_eq!(locked.nq(), 5);
    assert_eq!(
        locked.dof_names(),
        ["joint1", "joint2", "joint4", "joint5", "joint6"]
    );
    let (mut d_full, mut d_locked) = (full.data(), locked.data());
    let a = ee_pose(&full, &mut d_full, &q).unwrap();
    let b = ee_pose(&locked, &mut d_locked, &[q[0], q[1], q[3], q[4], q[5]]).unwrap();
    assert_matrix_close("locked joint 3", &b.to_matrix4(), &a.to_matrix4(), 1e-14);
    // The locked body's mass now rides on body 2, and the total is unchanged.
    assert!((locked.total_mass() - full.total_mass()).abs() < 1e-12);
}

#[test]
fn malformed_toml_names_the_file_and_line() {
    let text =
        "name = \"x\"\nconvention = \"standard\"\n[[links]]\njoint = \"revolute\"\nlength = 1.0\n";
    let e = from_toml_str(text, "arm.toml").unwrap_err().to_string();
    // toml reports an unknown key at the table that holds it: the [[links]] entry on line 3.
    assert!(e.starts_with("arm.toml:3:"), "{e}");
    assert!(e.contains("length"), "{e}");
    let e = from_toml_str(
        "name = \"x\"\nconvention = \"sideways\"\n[[links]]\njoint = \"revolute\"\n",
        "arm.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("arm.toml:2:"), "{e}");
    let bad_tool = "name = \"x\"\nconvention = \"standard\"\ntool = [[1,0,0,0],[0,2,0,0],[0,0,1,0],[0,0,0,1]]\n[[links]]\njoint = \"revolute\"\n";
    let e = from_toml_str(bad_tool, "arm.toml").unwrap_err().to_string();
    assert!(e.contains("tool") && e.contains("not a rotation"), "{e}");
}

#[test]
fn tool_and_payload_are_settable_on_every_model() {
    let tool = Transform::from_xyz_rpy([0.0, 0.0, 0.1], [0.0, 0.0, 0.3]);
    for name in ["puma560", "panda", "scara"] {
        let model = builtin(name).unwrap();
        let tooled = model.clone().with_tool(tool);
        let q = model.neutral();
        let (mut d1, mut d2) = (model.data(), tooled.data());
        let a = ee_pose(&model, &mut d1, q.as_slice()).unwrap();
        let b = ee_pose(&tooled, &mut d2, q.as_slice()).unwrap();
        assert_matrix_close(name, &b.to_matrix4(), &(a * tool).to_matrix4(), 1e-14);
        let loaded = tooled
            .with_payload(Inertia::new(
                2.0,
                nalgebra::Vector3::new(0.0, 0.0, 0.05),
                nalgebra::Matrix3::zeros(),
            ))
            .unwrap();
        assert!((loaded.total_mass() - model.total_mass() - 2.0).abs() < 1e-12);
    }
}
