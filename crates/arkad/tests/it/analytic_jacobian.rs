//! The analytical Jacobian: `T(φ)` of every orientation representation against differences of
//! the rotation, its singularities, and `J_A` against central differences of the end effector's
//! orientation coordinates.
//!
//! Finite differences use h = 1e-6 (truncation ~h², round-off ~1e-16/h), compared to 1e-8.

use std::f64::consts::{FRAC_PI_2, PI};

use arkad::kinematics::{
    analytic_jacobian, ee_analytic_jacobian, ee_jacobian, ee_pose, forward_kinematics, Orientation,
    ReferenceFrame,
};
use arkad::model::robots::builtin;
use arkad::spatial::{log_so3, EulerKind, EulerSequence};
use arkad::Error;
use arkad_testkit::strategies::config;
use arkad_testkit::{assert_matrix_close, random_in_limits, rng};
use nalgebra::{Matrix3, Matrix6xX, Vector3};
use proptest::prelude::*;

const H: f64 = 1e-6;
const FD_TOL: f64 = 1e-8;

/// Every representation: 12 sequences × 2 kinds, roll-pitch-yaw, rotation vector.
fn all() -> Vec<Orientation> {
    let mut v: Vec<Orientation> = EulerSequence::all()
        .into_iter()
        .flat_map(|s| {
            [
                Orientation::Euler(s, EulerKind::Intrinsic),
                Orientation::Euler(s, EulerKind::Extrinsic),
            ]
        })
        .collect();
    v.extend([Orientation::Rpy, Orientation::RotationVector]);
    v
}

/// Wraps a difference of angles into (−π, π].
fn wrap(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI {
        y - 2.0 * PI
    } else {
        y
    }
}

/// ω = T(φ)·φ̇ against `log(R(φ + h·φ̇)·R(φ − h·φ̇)ᵀ)/2h`, and T⁻¹·T = I.
fn check_rate_matrix(o: Orientation, phi: Vector3<f64>, rate: Vector3<f64>) {
    let plus = o.to_rotation(&(phi + rate * H));
    let minus = o.to_rotation(&(phi - rate * H));
    let omega = log_so3(&(plus * minus.inverse())) / (2.0 * H);
    let t = o.rate_matrix(&phi);
    assert_matrix_close(
        &format!("{o}: T(φ)·φ̇ at {phi:?}"),
        &(t * rate),
        &omega,
        FD_TOL,
    );
    let t_inv = o.inverse_rate_matrix(&phi).unwrap();
    assert_matrix_close(
        &format!("{o}: T⁻¹·T"),
        &(t_inv * t),
        &Matrix3::identity(),
        1e-10,
    );
}

#[test]
fn rate_matrices_map_angle_rates_to_angular_velocity() {
    let mut g = rng(4);
    for o in all() {
        for _ in 0..20 {
            let phi = arkad_testkit::random_vector(&mut g, 3, -1.2, 1.2);
            let rate = arkad_testkit::random_vector(&mut g, 3, -1.0, 1.0);
            let mut phi = Vector3::new(phi[0], phi[1], phi[2]);
            if let Orientation::Euler(s, _) = o {
                if s.is_proper() {
                    phi[1] += 1.6; // keep θ away from 0 and π
                }
            }
            check_rate_matrix(o, phi, Vector3::new(rate[0], rate[1], rate[2]));
        }
    }
    // Tiny rotation vectors use the series.
    check_rate_matrix(
        Orientation::RotationVector,
        Vector3::new(1e-6, -2e-6, 3e-7),
        Vector3::new(0.3, 0.1, -0.2),
    );
}

#[test]
fn euler_columns_are_the_rotation_axes() {
    // Siciliano et al. (2009), eq. 3.64 (ZYZ) and the RPY matrix of §3.6 written for
    // [roll, pitch, yaw]: T = [Rz(yaw)·Ry(pitch)·x, Rz(yaw)·y, z].
    let (r, p, y) = (0.3_f64, -0.4_f64, 1.1_f64);
    let t = Orientation::Rpy.rate_matrix(&Vector3::new(r, p, y));
    let (sy, cy) = y.sin_cos();
    let (sp, cp) = p.sin_cos();
    let expected = Matrix3::new(cy * cp, -sy, 0.0, sy * cp, cy, 0.0, -sp, 0.0, 1.0);
    assert_matrix_close("RPY T", &t, &expected, 1e-15);
    let ext = Orientation::Euler(EulerSequence::Xyz, EulerKind::Extrinsic)
        .rate_matrix(&Vector3::new(r, p, y));
    assert_matrix_close("RPY is extrinsic XYZ", &ext, &t, 0.0);
}

#[test]
fn representation_singularities_are_errors() {
    let zyz = Orientation::Euler(EulerSequence::Zyz, EulerKind::Intrinsic);
    for (o, phi) in [
        (zyz, Vector3::new(0.3, 0.0, 0.2)),
        (zyz, Vector3::new(0.3, PI, 0.2)),
        (Orientation::Rpy, Vector3::new(0.3, FRAC_PI_2, 0.2)),
        (
            Orientation::Euler(EulerSequence::Zyx, EulerKind::Extrinsic),
            Vector3::new(0.1, -FRAC_PI_2, 0.0),
        ),
        (
            Orientation::RotationVector,
            Vector3::new(0.0, 2.0 * PI, 0.0),
        ),
    ] {
        let e = o.inverse_rate_matrix(&phi).unwrap_err();
        assert!(matches!(e, Error::Singular { .. }), "{o}: {e}");
        let mut out = Matrix6xX::zeros(2);
        let e = analytic_jacobian(o, &phi, &Matrix6xX::zeros(2), &mut out).unwrap_err();
        assert!(e.to_string().starts_with("singular"), "{e}");
    }
    assert!(zyz
        .inverse_rate_matrix(&Vector3::new(0.3, 1e-6, 0.2))
        .is_ok());
}

#[test]
fn parsing_names_every_representation() {
    assert_eq!(
        "zyz".parse::<Orientation>().unwrap(),
        Orientation::Euler(EulerSequence::Zyz, EulerKind::Intrinsic)
    );
    assert_eq!(
        "XYZ-extrinsic".parse::<Orientation>().unwrap(),
        Orientation::Euler(EulerSequence::Xyz, EulerKind::Extrinsic)
    );
    assert_eq!(
        "intrinsic_zyx".parse::<Orientation>().unwrap(),
        Orientation::Euler(EulerSequence::Zyx, EulerKind::Intrinsic)
    );
    assert_eq!(
        "rotvec".parse::<Orientation>().unwrap(),
        Orientation::RotationVector
    );
    assert!("zzz".parse::<Orientation>().is_err());
    for o in all() {
        assert!(!o.to_string().is_empty());
    }
}

/// J_A against central differences of φ(q) for every representation; returns how many were
/// far enough from their singularity to be compared.
fn check_analytic(model_name: &str, q: &[f64]) -> usize {
    let model = builtin(model_name).unwrap();
    let mut data = model.data();
    let n = model.nq();
    let (mut ja, mut jg) = (Matrix6xX::zeros(n), Matrix6xX::zeros(n));
    let mut checked = 0;
    for o in all() {
        forward_kinematics(&model, &mut data, q).unwrap();
        let phi = match ee_analytic_jacobian(&model, &mut data, o, &mut ja) {
            Ok(phi) => phi,
            Err(Error::Singular { .. }) => continue,
            Err(e) => panic!("{e}"),
        };
        ee_jacobian(&model, &data, ReferenceFrame::LocalWorldAligned, &mut jg).unwrap();
        assert_matrix_close(
            "linear rows are geometric",
            &ja.fixed_rows::<3>(0),
            &jg.fixed_rows::<3>(0),
            0.0,
        );
        let mut fd = Matrix6xX::zeros(n);
        for k in 0..n {
            let mut qp = q.to_vec();
            qp[k] += H;
            let mut qm = q.to_vec();
            qm[k] -= H;
            let (pp, pm) = (
                ee_pose(&model, &mut data, &qp).unwrap(),
                ee_pose(&model, &mut data, &qm).unwrap(),
            );
            let (fp, fm) = (o.coordinates(&pp.rotation), o.coordinates(&pm.rotation));
            let d = (pp.translation.vector - pm.translation.vector) / (2.0 * H);
            let a = Vector3::from_fn(|i, _| wrap(fp[i] - fm[i]) / (2.0 * H));
            fd.fixed_view_mut::<3, 1>(0, k).copy_from(&d);
            fd.fixed_view_mut::<3, 1>(3, k).copy_from(&a);
        }
        // Far from the representation singularity the differences are accurate.
        if o.inverse_rate_matrix(&phi).unwrap().amax() < 20.0 {
            assert_matrix_close(&format!("{model_name} {o} J_A at {q:?}"), &ja, &fd, 1e-7);
            checked += 1;
        }
    }
    checked
}

#[test]
fn analytic_jacobians_match_differences_of_the_angles() {
    let mut g = rng(8);
    for name in ["puma560", "panda-mdh", "stanford"] {
        let model = builtin(name).unwrap();
        let (lo, hi) = model.position_limits();
        for _ in 0..3 {
            check_analytic(
                name,
                random_in_limits(&mut g, lo.as_slice(), hi.as_slice()).as_slice(),
            );
        }
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn rate_matrix_identity_holds_for_random_angles(
        a in -3.0f64..3.0, b in 0.1f64..1.4, c in -3.0f64..3.0,
        ra in -1.0f64..1.0, rb in -1.0f64..1.0, rc in -1.0f64..1.0,
    ) {
        for o in all() {
            let mut phi = Vector3::new(a, b, c);
            if let Orientation::Euler(s, _) = o {
                if s.is_proper() {
                    phi[1] += 0.2;
                }
            }
            if o == Orientation::RotationVector {
                phi *= 0.5;
            }
            check_rate_matrix(o, phi, Vector3::new(ra, rb, rc));
        }
    }
}
