//! Singularity analysis: rank, lost directions, null motions, boundary/internal classification,
//! the spherical-wrist decomposition of the Puma 560, and the closed forms of planar arms.

use std::f64::consts::PI;

use arkad::kinematics::{
    analyze_singularity, compute_ee_jacobian, planar_determinant, planar_singular_configurations,
    task_determinant, SingularityKind, SingularityReport, SingularitySettings, TaskSpace,
};
use arkad::model::robots::builtin;
use arkad::Model;
use arkad_testkit::strategies::config;
use arkad_testkit::{assert_close, random_in_limits, rng};
use nalgebra::DVector;
use proptest::prelude::*;

fn report(model: &Model, q: &[f64]) -> SingularityReport {
    let mut data = model.data();
    analyze_singularity(model, &mut data, q, &SingularitySettings::default()).unwrap()
}

/// The null motions are orthonormal, `n − rank` of them, and move nothing in the task.
fn check_null_motions(model: &Model, q: &[f64], r: &SingularityReport) {
    let mut data = model.data();
    let j = compute_ee_jacobian(model, &mut data, q).unwrap().clone();
    assert_eq!(
        r.null_motions.len(),
        model.nq() - r.rank,
        "{}: null motions",
        model.name()
    );
    for (a, nu) in r.null_motions.iter().enumerate() {
        let v = &j * nu;
        for row in r.task.indices() {
            assert!(
                v[row].abs() < 1e-10,
                "{}: null motion {a} moves row {row} by {}",
                model.name(),
                v[row]
            );
        }
        for (b, mu) in r.null_motions.iter().enumerate() {
            assert_close(
                "null motions orthonormal",
                nu.dot(mu),
                if a == b { 1.0 } else { 0.0 },
                1e-12,
            );
        }
    }
    for l in &r.lost_directions {
        // A lost direction is orthogonal to every column of the task Jacobian.
        let along = l.direction.transpose() * &j;
        assert!(
            along.amax() < 1e-10,
            "{}: lost direction reached by {along}",
            model.name()
        );
        assert_close("unit lost direction", l.direction.norm(), 1.0, 1e-12);
    }
}

#[test]
fn task_spaces_follow_the_structure() {
    let rows = |name: &str| TaskSpace::from_structure(&builtin(name).unwrap()).to_string();
    assert_eq!(rows("puma560"), "x,y,z,rx,ry,rz");
    assert_eq!(rows("panda-mdh"), "x,y,z,rx,ry,rz");
    assert_eq!(rows("planar2r"), "x,y");
    assert_eq!(rows("planar3r"), "x,y,rz");
    assert_eq!(rows("scara"), "x,y,z,rz");
    assert_eq!(rows("gantry"), "x,y,z");
    assert_eq!("wx, vy".parse::<TaskSpace>().unwrap().to_string(), "y,rx");
    assert_eq!(
        "position".parse::<TaskSpace>().unwrap(),
        TaskSpace::POSITION
    );
    assert!("x,q".parse::<TaskSpace>().is_err());
    assert!(TaskSpace::from_rows([false; 6]).is_err());
}

#[test]
fn planar_arms_have_closed_form_singularities() {
    for name in ["planar2r", "planar3r"] {
        let model = builtin(name).unwrap();
        let mut data = model.data();
        let task = TaskSpace::from_structure(&model);
        let mut g = rng(2);
        let (lo, hi) = model.position_limits();
        for _ in 0..20 {
            let q = random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
            let j = compute_ee_jacobian(&model, &mut data, q.as_slice())
                .unwrap()
                .clone();
            let det = task_determinant(&j, task).unwrap();
            assert_close(
                &format!("{name} det J"),
                planar_determinant(&model, q.as_slice()).unwrap(),
                det,
                1e-14,
            );
        }
        let [stretched, folded] = planar_singular_configurations(&model).unwrap();
        assert_eq!((stretched, folded), (0.0, PI));
        let mut q = vec![0.4; model.nq()];
        q[1] = stretched;
        let r = report(&model, &q);
        assert!(r.is_singular(), "{name} outstretched");
        assert_eq!(r.rank, r.full_rank - 1);
        assert_eq!(
            r.lost_directions[0].kind,
            SingularityKind::Boundary,
            "{name} outstretched"
        );
        assert!(r.determinant.unwrap().abs() < 1e-15);
        check_null_motions(&model, &q, &r);
        q[1] = 1.0;
        assert!(!report(&model, &q).is_singular(), "{name} at q2 = 1");
    }
    assert!(planar_determinant(&builtin("puma560").unwrap(), &[0.0; 6]).is_err());
}

#[test]
fn a_folded_arm_is_internal_when_the_tip_reaches_the_base_axis() {
    // Equal links folded back put the tip on axis 1, inside the disc the arm reaches: rotating
    // joint 1 moves nothing at any order.
    let model = builtin("planar2r").unwrap();
    let r = report(&model, &[0.3, PI]);
    assert!(r.is_singular());
    assert_eq!(r.rank, 1);
    assert!(
        r.lost_directions
            .iter()
            .all(|l| l.kind == SingularityKind::Internal),
        "{r:?}"
    );
    check_null_motions(&model, &[0.3, PI], &r);
    // The 3R arm folded at joint 2 with the third link out is on the workspace boundary of
    // (x, y, φ): the wrist point is at its minimum distance.
    let model = builtin("planar3r").unwrap();
    let r = report(&model, &[0.3, PI, 0.7]);
    assert!(r.is_singular());
    check_null_motions(&model, &[0.3, PI, 0.7], &r);
}

#[test]
fn fewer_joints_than_task_rows_is_not_always_singular() {
    let model = builtin("planar2r").unwrap();
    let mut data = model.data();
    let settings = SingularitySettings {
        task: Some(TaskSpace::FULL),
        ..SingularitySettings::default()
    };
    let r = analyze_singularity(&model, &mut data, &[0.3, 1.0], &settings).unwrap();
    assert_eq!((r.rank, r.full_rank), (2, 2));
    assert!(!r.is_singular());
    assert!(r.determinant.is_none());
    let bad = SingularitySettings {
        rank_tolerance: -1.0,
        ..SingularitySettings::default()
    };
    assert!(analyze_singularity(&model, &mut data, &[0.3, 1.0], &bad).is_err());
}

/// Puma 560 parameters from its DH table: (a2, a3, d4).
fn puma() -> (Model, f64, f64, f64) {
    let model = builtin("puma560").unwrap();
    let l = &model.dh().unwrap().links;
    let (a2, a3, d4) = (l[1].a, l[2].a, l[3].d);
    (model, a2, a3, d4)
}

#[test]
fn puma_wrist_singularity_is_internal_with_axes_4_and_6_aligned() {
    let (model, ..) = puma();
    let q = [0.2, 0.5, -0.8, 0.4, 0.0, -0.3];
    let r = report(&model, &q);
    assert!(r.is_singular());
    let w = r.wrist_partition.as_ref().expect("spherical wrist");
    assert_eq!(w.names(), ["wrist"]);
    assert_eq!(r.aligned_axes, [(3, 5)]);
    assert_eq!(r.lost_directions.len(), 1);
    assert_eq!(r.lost_directions[0].kind, SingularityKind::Internal);
    // The null motion is the counter-rotation of joints 4 and 6.
    let nu = &r.null_motions[0] * r.null_motions[0][3].signum();
    let expected = DVector::from_vec(vec![0.0, 0.0, 0.0, 1.0, 0.0, -1.0]) / 2f64.sqrt();
    assert!((nu - expected).amax() < 1e-12, "{}", r.null_motions[0]);
    check_null_motions(&model, &q, &r);
    // |det J| = |det J11|·|det J22| (Siciliano et al. 2009, eq. 3.43) at a regular configuration.
    let q = [0.2, 0.5, -0.8, 0.4, 0.6, -0.3];
    let r = report(&model, &q);
    assert!(!r.is_singular() && r.lost_directions.is_empty() && r.aligned_axes.is_empty());
    let w = r.wrist_partition.unwrap();
    let product: f64 = w
        .arm_singular_values
        .iter()
        .chain(w.wrist_singular_values.iter())
        .product();
    assert_close(
        "|det J| = |det J11|·|det J22|",
        r.determinant.unwrap().abs(),
        product,
        1e-14,
    );
}

#[test]
fn puma_elbow_singularity_is_a_boundary() {
    // The wrist centre is in the plane of axes 2 and 3 when a3·sin q3 + d4·cos q3 = 0.
    let (model, _, a3, d4) = puma();
    let q = [0.2, 0.5, (-d4).atan2(a3), 0.4, 0.6, -0.3];
    let r = report(&model, &q);
    assert!(r.is_singular());
    assert_eq!(r.wrist_partition.as_ref().unwrap().names(), ["elbow"]);
    assert_eq!(r.lost_directions[0].kind, SingularityKind::Boundary);
    check_null_motions(&model, &q, &r);
}

#[test]
fn puma_shoulder_singularity_puts_the_wrist_above_the_shoulder() {
    // The wrist centre's reach in the arm plane, a2·cos q2 + a3·cos(q2+q3) − d4·sin(q2+q3),
    // vanishes: only the shoulder offset separates it from axis 1.
    let (model, a2, a3, d4) = puma();
    let q = [0.2, (a2 + a3).atan2(d4), 0.0, 0.4, 0.6, -0.3];
    let r = report(&model, &q);
    assert!(r.is_singular());
    assert_eq!(r.wrist_partition.as_ref().unwrap().names(), ["shoulder"]);
    check_null_motions(&model, &q, &r);
    // With the shoulder offset the wrist cannot get closer to axis 1 than d3: the singular
    // surface bounds the wrist workspace from inside.
    assert_eq!(r.lost_directions[0].kind, SingularityKind::Boundary);
}

#[test]
fn scara_and_gantry() {
    let scara = builtin("scara").unwrap();
    let r = report(&scara, &[0.3, 0.0, 0.1, 0.2]);
    assert!(r.is_singular());
    assert_eq!(r.lost_directions[0].kind, SingularityKind::Boundary);
    assert!(!report(&scara, &[0.3, 1.0, 0.1, 0.2]).is_singular());
    let gantry = builtin("gantry").unwrap();
    let r = report(&gantry, &[0.3, 0.2, 0.1]);
    assert!(!r.is_singular());
    assert_close("gantry condition number", r.condition_number, 1.0, 1e-14);
    assert_eq!(r.aligned_axes, []);
}

#[test]
fn redundant_arms_have_a_self_motion() {
    let model = builtin("panda-mdh").unwrap();
    let q = [0.1, -0.3, 0.2, -2.0, 0.3, 1.6, 0.5];
    let r = report(&model, &q);
    assert!(!r.is_singular());
    assert_eq!(r.null_motions.len(), 1);
    check_null_motions(&model, &q, &r);
}

#[test]
fn report_fields_are_consistent() {
    let (model, ..) = puma();
    let mut data = model.data();
    let q = [0.1, 0.7, -1.1, 0.3, 0.9, 0.2];
    let r = analyze_singularity(&model, &mut data, &q, &SingularitySettings::default()).unwrap();
    let s = &r.singular_values;
    assert!(s.windows(2).all(|w| w[0] >= w[1]));
    assert_close("condition number", r.condition_number, s[0] / s[5], 1e-12);
    assert_eq!(r.smallest_singular_value, s[5]);
    // The singular values agree with nalgebra's SVD of the same matrix.
    let j = compute_ee_jacobian(&model, &mut data, &q).unwrap();
    let mut reference: Vec<f64> = nalgebra::DMatrix::from_fn(6, 6, |i, k| j[(i, k)])
        .singular_values()
        .iter()
        .copied()
        .collect();
    reference.sort_by(|a, b| b.total_cmp(a));
    for (a, b) in s.iter().zip(&reference) {
        assert_close("singular value", *a, *b, 1e-13);
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn null_motions_and_lost_directions_hold_at_random_configurations(
        q in arkad_testkit::strategies::vector_in(6, -2.5, 2.5),
        stretch in prop::bool::ANY,
    ) {
        let (model, _, a3, d4) = puma();
        let mut q = q;
        if stretch {
            q[2] = (-d4).atan2(a3);
        }
        let r = report(&model, q.as_slice());
        check_null_motions(&model, q.as_slice(), &r);
        if stretch {
            prop_assert!(r.wrist_partition.unwrap().elbow);
        }
    }
}
