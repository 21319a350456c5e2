//! Geometric Jacobians and their time derivatives against Pinocchio (`jacobian`,
//! `jacobian_dot` of `pinocchio_*.json`, LOCAL_WORLD_ALIGNED at the end effector), Robotics
//! Toolbox (`jacob0` of `rtb_*.json`), central finite differences of the direct kinematics,
//! and identities between the reference frames.
//!
//! Tolerances: 1e-10 against the references (float64 on both sides, entries of order 1);
//! finite differences with step h = 1e-6 have truncation error ~h² and round-off ~1e-16/h, so
//! they are compared to 1e-8.

use arkad::kinematics::{
    com_jacobian, compute_ee_jacobian, compute_ee_jacobian_dot, ee_jacobian, ee_jacobian_dot,
    ee_pose, forward_kinematics, frame_jacobian, frame_jacobian_dot, link_com_jacobian,
    point_jacobian, update_frames, JacobianExt, ReferenceFrame,
};
use arkad::model::robots::builtin;
use arkad::model::{Frame, Joint, JointKind, ModelParts};
use arkad::spatial::{log_so3, Inertia, Transform, TransformExt};
use arkad::{Data, Model};
use arkad_testkit::strategies::config;
use arkad_testkit::{
    assert_matrix_close, load_pinocchio, load_rtb, random_in_limits, random_vector, rng,
    PINOCCHIO_ROBOTS, RTB_ROBOTS,
};
use nalgebra::{DVector, Matrix3, Matrix3xX, Matrix6xX, Point3, Vector3, Vector6};
use proptest::prelude::*;

const REF_TOL: f64 = 1e-10;
const FD_TOL: f64 = 1e-8;
const H: f64 = 1e-6;
const FRAMES: [ReferenceFrame; 3] = [
    ReferenceFrame::LocalWorldAligned,
    ReferenceFrame::Local,
    ReferenceFrame::World,
];

/// The built-in model of a reference robot (`panda_mdh` is `panda-mdh`).
fn model_of(robot: &str) -> Model {
    builtin(robot).unwrap_or_else(|e| panic!("{robot}: {e}"))
}

#[test]
fn dh_jacobians_match_robotics_toolbox_jacob0() {
    let mut worst = 0.0f64;
    for robot in RTB_ROBOTS {
        let r = load_rtb(robot);
        let model = model_of(robot);
        let mut data = model.data();
        for (s, sample) in r.samples.iter().enumerate() {
            let j = compute_ee_jacobian(&model, &mut data, sample.q.as_slice()).unwrap();
            worst = worst.max((j - &sample.jacob0).amax());
            assert_matrix_close(
                &format!("{robot} sample {s} jacob0"),
                j,
                &sample.jacob0,
                REF_TOL,
            );
        }
    }
    eprintln!("max |J − jacob0| over the RTB robots: {worst:e}");
}

#[test]
fn urdf_jacobians_match_pinocchio() {
    let (mut worst_j, mut worst_jd) = (0.0f64, 0.0f64);
    for robot in PINOCCHIO_ROBOTS {
        let p = load_pinocchio(robot);
        let model = match robot {
            "double_pendulum" => match arkad::model::robots::load(
                &p.urdf_path().to_string_lossy(),
                Some(&p.ee_frame),
            ) {
                Ok(l) => l.model,
                Err(e) => panic!("{robot}: {e}"),
            },
            _ => model_of(robot),
        };
        let mut data = model.data();
        for (s, sample) in p.samples.iter().enumerate() {
            let (q, qd) = (sample.q.as_slice(), sample.qd.as_slice());
            compute_ee_jacobian_dot(&model, &mut data, q, qd).unwrap();
            worst_j = worst_j.max((&data.jacobian.ee - &sample.jacobian).amax());
            worst_jd = worst_jd.max((&data.jacobian.ee_dot - &sample.jacobian_dot).amax());
            assert_matrix_close(
                &format!("{robot} sample {s} jacobian"),
                &data.jacobian.ee,
                &sample.jacobian,
                REF_TOL,
            );
            assert_matrix_close(
                &format!("{robot} sample {s} jacobian_dot"),
                &data.jacobian.ee_dot,
                &sample.jacobian_dot,
                REF_TOL,
            );
            let j = compute_ee_jacobian(&model, &mut data, q).unwrap();
            assert_matrix_close(
                &format!("{robot} sample {s} jacobian alone"),
                j,
                &sample.jacobian,
                REF_TOL,
            );
        }
    }
    eprintln!("max |J − Pinocchio| = {worst_j:e}, max |J̇ − Pinocchio| = {worst_jd:e}");
}

/// The twist of `pose(q + h·dq)` relative to `pose(q − h·dq)` by central differences, in the
/// given reference frame (the frame's origin for the linear part of the aligned and local ones).
fn fd_twist(minus: &Transform, plus: &Transform, reference: ReferenceFrame) -> Vector6<f64> {
    let v = (plus.translation.vector - minus.translation.vector) / (2.0 * H);
    let w = log_so3(&(plus.rotation * minus.rotation.inverse())) / (2.0 * H);
    let mid = minus.translation.vector.lerp(&plus.translation.vector, 0.5);
    let r = minus.rotation.slerp(&plus.rotation, 0.5);
    let (lin, ang) = match reference {
        ReferenceFrame::LocalWorldAligned => (v, w),
        ReferenceFrame::Local => (r.inverse() * v, r.inverse() * w),
        ReferenceFrame::World => (v + mid.cross(&w), w),
    };
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}

/// Column k of `J` from central differences of the pose that `pose_of` returns.
fn fd_jacobian(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    reference: ReferenceFrame,
    pose_of: &dyn Fn(&Data) -> Transform,
) -> Matrix6xX<f64> {
    let mut out = Matrix6xX::zeros(model.nq());
    for k in 0..model.nq() {
        let mut qp = q.to_vec();
        qp[k] += H;
        let mut qm = q.to_vec();
        qm[k] -= H;
        ee_pose(model, data, &qp).unwrap();
        let plus = pose_of(data);
        ee_pose(model, data, &qm).unwrap();
        let minus = pose_of(data);
        out.set_column(k, &fd_twist(&minus, &plus, reference));
    }
    ee_pose(model, data, q).unwrap();
    out
}

/// The geometric Jacobian of every frame in all three reference frames against finite
/// differences of the direct kinematics.
fn check_against_differences(model: &Model, q: &[f64]) {
    let mut data = model.data();
    let mut j = Matrix6xX::zeros(model.nq());
    for reference in FRAMES {
        let fd = fd_jacobian(model, &mut data, q, reference, &|d| d.world_from_ee);
        ee_jacobian(model, &data, reference, &mut j).unwrap();
        assert_matrix_close(
            &format!("{} ee {reference:?} vs differences", model.name()),
            &j,
            &fd,
            FD_TOL,
        );
        for f in 1..model.frames().len() {
            let fd = fd_jacobian(model, &mut data, q, reference, &|d| d.world_from_frame[f]);
            frame_jacobian(model, &data, f, reference, &mut j).unwrap();
            let name = &model.frames()[f].name;
            assert_matrix_close(
                &format!("{} frame {name} {reference:?} vs differences", model.name()),
                &j,
                &fd,
                FD_TOL,
            );
        }
    }
}

#[test]
fn every_builtin_jacobian_matches_finite_differences() {
    let mut g = rng(11);
    for b in arkad::model::robots::BUILTINS {
        let Ok(model) = builtin(b.name) else { continue };
        let (lo, hi) = model.position_limits();
        for _ in 0..3 {
            let q = random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
            check_against_differences(&model, q.as_slice());
        }
    }
}

/// `J̇` against central differences of `J` along `q̇`: `(J(q + h·q̇) − J(q − h·q̇)) / 2h`.
fn check_jacobian_dot(model: &Model, q: &DVector<f64>, qd: &DVector<f64>) {
    let mut data = model.data();
    let n = model.nq();
    let (mut j, mut jd, mut jp, mut jm, mut scratch) = (
        Matrix6xX::zeros(n),
        Matrix6xX::zeros(n),
        Matrix6xX::zeros(n),
        Matrix6xX::zeros(n),
        Matrix6xX::zeros(n),
    );
    let (qp, qm) = (q + qd * H, q - qd * H);
    let frames: Vec<usize> = (0..model.frames().len()).collect();
    for reference in FRAMES {
        for &f in &frames {
            forward_kinematics(model, &mut data, qp.as_slice()).unwrap();
            frame_jacobian(model, &data, f, reference, &mut jp).unwrap();
            forward_kinematics(model, &mut data, qm.as_slice()).unwrap();
            frame_jacobian(model, &data, f, reference, &mut jm).unwrap();
            forward_kinematics(model, &mut data, q.as_slice()).unwrap();
            frame_jacobian_dot(
                model,
                &mut data,
                f,
                reference,
                qd.as_slice(),
                &mut j,
                &mut jd,
            )
            .unwrap();
            frame_jacobian(model, &data, f, reference, &mut scratch).unwrap();
            assert_matrix_close("J beside J̇", &j, &scratch, 1e-15);
            let fd = (&jp - &jm) / (2.0 * H);
            let name = &model.frames()[f].name;
            assert_matrix_close(
                &format!("{} frame {name} J̇ {reference:?}", model.name()),
                &jd,
                &fd,
                FD_TOL,
            );
        }
        forward_kinematics(model, &mut data, qp.as_slice()).unwrap();
        ee_jacobian(model, &data, reference, &mut jp).unwrap();
        forward_kinematics(model, &mut data, qm.as_slice()).unwrap();
        ee_jacobian(model, &data, reference, &mut jm).unwrap();
        forward_kinematics(model, &mut data, q.as_slice()).unwrap();
        ee_jacobian_dot(model, &mut data, reference, qd.as_slice(), &mut j, &mut jd).unwrap();
        assert_matrix_close(
            &format!("{} ee J̇ {reference:?}", model.name()),
            &jd,
            &((&jp - &jm) / (2.0 * H)),
            FD_TOL,
        );
    }
}

#[test]
fn jacobian_dot_matches_differences_of_the_jacobian() {
    let mut g = rng(12);
    for b in arkad::model::robots::BUILTINS {
        let Ok(model) = builtin(b.name) else { continue };
        let (lo, hi) = model.position_limits();
        for _ in 0..3 {
            let q = random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
            let qd = random_vector(&mut g, model.nq(), -2.0, 2.0);
            check_jacobian_dot(&model, &q, &qd);
        }
    }
}

#[test]
fn reference_frames_are_related_by_the_pose() {
    let model = model_of("puma560");
    let mut data = model.data();
    let q = [0.3, -0.7, 0.4, 1.1, -0.5, 0.9];
    let pose = ee_pose(&model, &mut data, &q).unwrap();
    let n = model.nq();
    let (mut a, mut l, mut w) = (
        Matrix6xX::zeros(n),
        Matrix6xX::zeros(n),
        Matrix6xX::zeros(n),
    );
    ee_jacobian(&model, &data, ReferenceFrame::LocalWorldAligned, &mut a).unwrap();
    ee_jacobian(&model, &data, ReferenceFrame::Local, &mut l).unwrap();
    ee_jacobian(&model, &data, ReferenceFrame::World, &mut w).unwrap();
    let r = pose.rotation.matrix();
    assert_matrix_close(
        "local linear",
        &l.linear(),
        &(r.transpose() * a.linear()),
        1e-14,
    );
    assert_matrix_close(
        "local angular",
        &l.angular(),
        &(r.transpose() * a.angular()),
        1e-14,
    );
    let p = arkad::spatial::skew(&pose.translation.vector);
    assert_matrix_close(
        "world linear",
        &w.linear(),
        &(a.linear() + p * a.angular()),
        1e-14,
    );
    assert_matrix_close("world angular", &w.angular(), &a.angular(), 0.0);
    // The spatial Jacobian does not depend on the point: every frame on the last body has it.
    let last = model
        .frames()
        .iter()
        .position(|f| f.parent == Some(n - 1))
        .unwrap();
    let mut wf = Matrix6xX::zeros(n);
    frame_jacobian(&model, &data, last, ReferenceFrame::World, &mut wf).unwrap();
    assert_matrix_close(
        "world Jacobian of another frame on the body",
        &wf,
        &w,
        1e-14,
    );
    "aligned".parse::<ReferenceFrame>().unwrap();
    assert!("sideways".parse::<ReferenceFrame>().is_err());
}

#[test]
fn acceleration_is_j_qdd_plus_jdot_qd() {
    // Along q(t) = q + t·q̇ + t²/2·q̈ the end-effector origin accelerates by J·q̈ + J̇·q̇.
    let model = model_of("stanford");
    let mut data = model.data();
    let mut g = rng(3);
    let (lo, hi) = model.position_limits();
    let q = random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
    let qd = random_vector(&mut g, 6, -1.0, 1.0);
    let qdd = random_vector(&mut g, 6, -1.0, 1.0);
    compute_ee_jacobian_dot(&model, &mut data, q.as_slice(), qd.as_slice()).unwrap();
    let acc = &data.jacobian.ee * &qdd + &data.jacobian.ee_dot * &qd;
    let h = 1e-4;
    let at = |t: f64, data: &mut Data| {
        let qt = &q + &qd * t + &qdd * (0.5 * t * t);
        ee_pose(&model, data, qt.as_slice())
            .unwrap()
            .translation
            .vector
    };
    let fd = (at(h, &mut data) - at(0.0, &mut data) * 2.0 + at(-h, &mut data)) / (h * h);
    assert_matrix_close("EE acceleration", &acc.fixed_rows::<3>(0), &fd, 1e-6);
}

/// A small tree with a mimic joint: joint 2 follows `2·q[0] + 0.1`, and a prismatic joint.
fn mimic_model() -> Model {
    let x = Vector3::x_axis();
    let z = Vector3::z_axis();
    let mut j0 = Joint::new(
        "a",
        JointKind::Revolute,
        None,
        Transform::from_xyz(0.0, 0.0, 0.3),
        z,
        0,
    );
    j0.limits.lower = -1.0;
    j0.limits.upper = 1.0;
    let j1 = Joint::new(
        "b",
        JointKind::Prismatic,
        Some(0),
        Transform::from_xyz_rpy([0.2, 0.0, 0.0], [0.3, 0.0, 0.0]),
        x,
        1,
    );
    let mut j2 = Joint::new(
        "c",
        JointKind::Revolute,
        Some(1),
        Transform::from_xyz_rpy([0.0, 0.4, 0.1], [0.0, 0.5, 0.0]),
        Vector3::y_axis(),
        0,
    );
    j2.coupling.multiplier = 2.0;
    j2.coupling.offset = 0.1;
    let inertia =
        |m: f64, c: [f64; 3]| Inertia::new(m, Vector3::from(c), Matrix3::identity() * 0.01);
    Model::new(ModelParts {
        name: "mimic".into(),
        description: String::new(),
        joints: vec![j0, j1, j2],
        link_inertias: vec![
            inertia(1.0, [0.1, 0.0, 0.0]),
            inertia(2.0, [0.0, 0.1, 0.2]),
            inertia(0.5, [0.3, 0.0, 0.1]),
        ],
        frames: vec![
            Frame::new("world", None, Transform::identity()),
            Frame::new("l0", Some(0), Transform::identity()),
            Frame::new("l1", Some(1), Transform::identity()),
            Frame::new(
                "tip",
                Some(2),
                Transform::from_xyz_rpy([0.25, -0.1, 0.05], [0.1, 0.2, 0.3]),
            ),
        ],
        link_frames: vec![1, 2, 3],
        gravity: Vector3::new(0.0, 0.0, -9.81),
        ee_frame: 3,
        tool: Transform::from_xyz(0.0, 0.0, 0.1),
        dh: None,
    })
    .unwrap()
}

#[test]
fn mimic_joints_add_their_columns_with_the_multiplier() {
    let model = mimic_model();
    assert_eq!(model.nq(), 2);
    let q = DVector::from_vec(vec![0.4, 0.15]);
    check_against_differences(&model, q.as_slice());
    check_jacobian_dot(&model, &q, &DVector::from_vec(vec![0.7, -1.3]));
}

#[test]
fn com_jacobians_match_differences_of_the_centres_of_mass() {
    for model in [mimic_model(), model_of("puma560"), model_of("stanford")] {
        let mut data = model.data();
        let n = model.nq();
        let (lo, hi) = model.position_limits();
        let q = random_in_limits(&mut rng(5), lo.as_slice(), hi.as_slice());
        let coms = |data: &mut Data, q: &DVector<f64>| {
            forward_kinematics(&model, data, q.as_slice()).unwrap();
            let c: Vec<Vector3<f64>> = model
                .body_inertias()
                .iter()
                .enumerate()
                .map(|(b, i)| (data.world_from_joint[b] * Point3::from(i.com)).coords)
                .collect();
            let total: Vector3<f64> = model
                .body_inertias()
                .iter()
                .zip(&c)
                .map(|(i, c)| c * i.mass)
                .sum();
            (c, total / model.total_mass())
        };
        let mut fd_links = vec![Matrix3xX::zeros(n); model.njoints()];
        let mut fd_total = Matrix3xX::zeros(n);
        for k in 0..n {
            let mut e = DVector::zeros(n);
            e[k] = H;
            let (cp, tp) = coms(&mut data, &(&q + &e));
            let (cm, tm) = coms(&mut data, &(&q - &e));
            for b in 0..model.njoints() {
                fd_links[b].set_column(k, &((cp[b] - cm[b]) / (2.0 * H)));
            }
            fd_total.set_column(k, &((tp - tm) / (2.0 * H)));
        }
        forward_kinematics(&model, &mut data, q.as_slice()).unwrap();
        let mut j = Matrix6xX::zeros(n);
        for (b, fd) in fd_links.iter().enumerate() {
            link_com_jacobian(&model, &data, b, &mut j);
            assert_matrix_close(
                &format!("{} link {b} COM Jacobian", model.name()),
                &j.linear(),
                fd,
                FD_TOL,
            );
            let mut body = Matrix6xX::zeros(n);
            point_jacobian(
                &model,
                &data,
                b,
                &data.world_from_joint[b].translation.vector,
                &mut body,
            );
            assert_matrix_close(
                "angular rows of a link Jacobian",
                &j.angular(),
                &body.angular(),
                0.0,
            );
        }
        let mut jc = Matrix3xX::zeros(n);
        com_jacobian(&model, &data, &mut jc).unwrap();
        assert_matrix_close(
            &format!("{} COM Jacobian", model.name()),
            &jc,
            &fd_total,
            FD_TOL,
        );
    }
}

#[test]
fn wrong_sizes_are_errors() {
    let model = model_of("puma560");
    let mut data = model.data();
    forward_kinematics(&model, &mut data, &[0.0; 6]).unwrap();
    let mut j = Matrix6xX::zeros(5);
    let e = ee_jacobian(&model, &data, ReferenceFrame::Local, &mut j).unwrap_err();
    assert_eq!(e.to_string(), "Jacobian columns: expected 6 values, got 5");
    let mut j = Matrix6xX::zeros(6);
    assert!(frame_jacobian(&model, &data, 99, ReferenceFrame::Local, &mut j).is_err());
    let e = compute_ee_jacobian_dot(&model, &mut data, &[0.0; 6], &[0.0; 5]).unwrap_err();
    assert_eq!(e.to_string(), "qd: expected 6 values, got 5");
    assert!(compute_ee_jacobian(&model, &mut data, &[f64::NAN; 6]).is_err());
    // A frame fixed in the world has a zero Jacobian.
    update_frames(&model, &mut data);
    frame_jacobian(&model, &data, 0, ReferenceFrame::World, &mut j).unwrap();
    assert_eq!(j.amax(), 0.0);
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn panda_mdh_jacobian_and_derivative_match_differences(
        q in arkad_testkit::strategies::vector_in_limits(
            model_of("panda-mdh").position_limits().0.as_slice(),
            model_of("panda-mdh").position_limits().1.as_slice()),
        qd in arkad_testkit::strategies::vector_in(7, -2.0, 2.0),
    ) {
        let model = model_of("panda-mdh");
        check_against_differences(&model, q.as_slice());
        check_jacobian_dot(&model, &q, &qd);
    }
}
