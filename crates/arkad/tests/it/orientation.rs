//! Orientation representations: Euler angles (12 sequences × intrinsic/extrinsic), roll-pitch-yaw,
//! axis-angle, rotation vectors and quaternions, and the conversions between them.
//!
//! Tolerance: 1e-12 on matrix entries, angles and unit vectors, except where a test says
//! otherwise. Randomised tests run `ARKAD_PROPTEST_CASES` cases (default 256).

use std::f64::consts::{FRAC_PI_2, PI};

use arkad::spatial::{
    axis_angle_to_rotation, euler_to_rotation, exp_so3, log_so3, orthonormalize, quat_canonical,
    quat_from_rotation, quat_from_wxyz, quat_from_xyzw, quat_to_rotation, quat_to_wxyz,
    quat_to_xyzw, rot_x, rot_y, rot_z, rotation_slerp, rotation_to_axis_angle, rotation_to_euler,
    rotation_to_rpy, rpy_to_rotation, slerp, EulerKind, EulerSequence, EulerSolution, Transform,
    TransformExt, GIMBAL_LOCK_TOLERANCE,
};
use arkad::Error;
use nalgebra::{Matrix3, Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;

const TOL: f64 = 1e-12;
const KINDS: [EulerKind; 2] = [EulerKind::Intrinsic, EulerKind::Extrinsic];

fn cases() -> u32 {
    std::env::var("ARKAD_PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

/// Largest entry-wise difference of two rotation matrices.
fn dist(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    (a.matrix() - b.matrix()).amax()
}

/// The difference of two angles modulo 2π, in [0, π].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

/// The rotation angle of a unit quaternion, in [0, π], accurate near 0 (unlike `acos`).
fn quat_angle(q: &UnitQuaternion<f64>) -> f64 {
    2.0 * q.imag().norm().atan2(q.w.abs())
}

/// The elementary rotation about the axis named by a letter.
fn elementary(axis: char, angle: f64) -> Rotation3<f64> {
    match axis {
        'X' => rot_x(angle),
        'Y' => rot_y(angle),
        _ => rot_z(angle),
    }
}

/// The rotation of Euler angles built directly from the definition, by the sequence's name.
fn by_definition(seq: EulerSequence, kind: EulerKind, a: [f64; 3]) -> Rotation3<f64> {
    let f: Vec<_> = seq
        .name()
        .chars()
        .zip(a)
        .map(|(c, x)| elementary(c, x))
        .collect();
    match kind {
        EulerKind::Intrinsic => f[0] * f[1] * f[2],
        EulerKind::Extrinsic => f[2] * f[1] * f[0],
    }
}

/// The middle angle of the primary branch lies in its documented range.
fn primary_middle_in_range(seq: EulerSequence, sol: &EulerSolution) -> bool {
    let b = sol.primary[1];
    if seq.is_proper() {
        (0.0..=PI).contains(&b)
    } else {
        (-FRAC_PI_2..=FRAC_PI_2).contains(&b)
    }
}

/// Checks the invariants of a solution: both branches reproduce `r`, angles in (−π, π], the
/// primary middle angle in range.
fn check_solution(seq: EulerSequence, kind: EulerKind, r: &Rotation3<f64>, sol: &EulerSolution) {
    for (branch, a) in [("primary", sol.primary), ("secondary", sol.secondary)] {
        let e = dist(&euler_to_rotation(seq, kind, a), r);
        assert!(e < TOL, "{seq} {kind:?} {branch} {a:?}: error {e:e}");
        assert!(
            a.iter().all(|x| *x > -PI && *x <= PI),
            "{seq} {kind:?} {a:?}"
        );
    }
    assert!(
        primary_middle_in_range(seq, sol),
        "{seq} {kind:?} {:?}",
        sol.primary
    );
}

fn unit_quaternion() -> impl Strategy<Value = UnitQuaternion<f64>> {
    prop::array::uniform4(-1.0..1.0f64)
        .prop_filter("not too short", |q| {
            q.iter().map(|v| v * v).sum::<f64>() > 0.01
        })
        .prop_map(|[w, x, y, z]| UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)))
}

fn rotation() -> impl Strategy<Value = Rotation3<f64>> {
    unit_quaternion().prop_map(|q| q.to_rotation_matrix())
}

fn angles() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-PI..=PI)
}

// ---------------------------------------------------------------------------------------------
// Euler sequences
// ---------------------------------------------------------------------------------------------

#[test]
fn sequence_metadata() {
    let all = EulerSequence::all();
    for (i, s) in all.iter().enumerate() {
        assert!(all[..i].iter().all(|t| t != s), "{s} repeated");
        let letters: Vec<usize> = s.name().chars().map(|c| "XYZ".find(c).unwrap()).collect();
        assert_eq!(letters, s.axes(), "{s}");
        assert_eq!(s.is_proper(), s.axes()[0] == s.axes()[2]);
        assert!(s.axes()[0] != s.axes()[1] && s.axes()[1] != s.axes()[2]);
        assert_eq!(s.reversed().reversed(), *s);
        let mut rev = s.axes();
        rev.reverse();
        assert_eq!(s.reversed().axes(), rev);
        assert_eq!(s.to_string(), s.name());
        for text in [
            s.name().to_string(),
            s.name().to_lowercase(),
            format!(" {} ", s.name()),
        ] {
            assert_eq!(text.parse::<EulerSequence>().unwrap(), *s, "{text:?}");
        }
    }
    assert_eq!(all.iter().filter(|s| s.is_proper()).count(), 6);
    assert_eq!("zYx".parse::<EulerSequence>().unwrap(), EulerSequence::Zyx);
}

#[test]
fn unknown_sequence_strings_are_errors() {
    for text in ["", "xy", "xyzx", "xxy", "zzz", "abc", "x-y-z", "ZYZ'"] {
        let e = text.parse::<EulerSequence>().unwrap_err();
        assert!(
            matches!(e, Error::InvalidArgument { .. }),
            "{text:?}: {e:?}"
        );
    }
}

#[test]
fn euler_matches_elementary_products() {
    let a = [0.3, -1.1, 2.5];
    assert!(
        dist(
            &euler_to_rotation(EulerSequence::Zyz, EulerKind::Intrinsic, a),
            &(rot_z(a[0]) * rot_y(a[1]) * rot_z(a[2]))
        ) < 1e-15
    );
    assert!(
        dist(
            &euler_to_rotation(EulerSequence::Xyz, EulerKind::Extrinsic, a),
            &(rot_z(a[2]) * rot_y(a[1]) * rot_x(a[0]))
        ) < 1e-15
    );
}

/// Angles exactly at and very close to the singular middle angle.
#[test]
fn euler_near_singularity() {
    for seq in EulerSequence::all() {
        let singular: &[f64] = if seq.is_proper() {
            &[0.0, PI]
        } else {
            &[FRAC_PI_2, -FRAC_PI_2]
        };
        for kind in KINDS {
            for &s in singular {
                // Step towards the inside of the primary range.
                let inward = if s > 0.0 { -1.0 } else { 1.0 };
                for delta in [0.0, 1e-15, 1e-13, 1e-10, 1e-8, 1e-6, 1e-3] {
                    let a = [0.7, s + inward * delta, -2.9];
                    let r = euler_to_rotation(seq, kind, a);
                    let sol = rotation_to_euler(seq, kind, &r);
                    check_solution(seq, kind, &r, &sol);
                    if delta <= 1e-13 {
                        assert!(sol.gimbal_lock, "{seq} {kind:?} {a:?}");
                    }
                    if delta >= 1e-10 {
                        assert!(!sol.gimbal_lock, "{seq} {kind:?} {a:?}");
                        assert!(sol
                            .primary
                            .iter()
                            .zip(a)
                            .all(|(x, y)| angle_diff(*x, y) < 1e-6));
                    }
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// All 24 (sequence × kind): angles → R → angles → R, both branches.
    #[test]
    fn euler_round_trip(a in angles()) {
        for seq in EulerSequence::all() {
            for kind in KINDS {
                let r = euler_to_rotation(seq, kind, a);
                prop_assert!(dist(&r, &by_definition(seq, kind, a)) < 1e-15);
                let sol = rotation_to_euler(seq, kind, &r);
                check_solution(seq, kind, &r, &sol);
                // Away from the singularity the input is one of the two branches (the angles
                // are then conditioned to about 1e-16 / 1e-3).
                let (s, c) = a[1].sin_cos();
                let margin = if seq.is_proper() { s.abs() } else { c.abs() };
                if margin > 1e-3 {
                    prop_assert!(!sol.gimbal_lock);
                    let matches = |b: [f64; 3]| b.iter().zip(a).all(|(x, y)| angle_diff(*x, y) < 1e-10);
                    prop_assert!(
                        matches(sol.primary) || matches(sol.secondary),
                        "{} {:?} {:?} -> {:?}", seq, kind, a, sol
                    );
                    prop_assert!(!matches(sol.primary) || !matches(sol.secondary));
                }
            }
        }
    }

    /// Middle angle exactly singular: gimbal lock flagged, one solution that reproduces R,
    /// with the angle of the rightmost factor set to zero.
    #[test]
    fn euler_round_trip_at_singularity(outer in prop::array::uniform2(-PI..=PI), which in 0..2usize) {
        for seq in EulerSequence::all() {
            let middle = match (seq.is_proper(), which) {
                (true, 0) => 0.0,
                (true, _) => PI,
                (false, 0) => FRAC_PI_2,
                (false, _) => -FRAC_PI_2,
            };
            for kind in KINDS {
                let a = [outer[0], middle, outer[1]];
                let r = euler_to_rotation(seq, kind, a);
                let sol = rotation_to_euler(seq, kind, &r);
                check_solution(seq, kind, &r, &sol);
                prop_assert!(sol.gimbal_lock, "{} {:?} {:?}", seq, kind, a);
                prop_assert_eq!(sol.primary, sol.secondary);
                let zeroed = if kind == EulerKind::Intrinsic { 2 } else { 0 };
                prop_assert_eq!(sol.primary[zeroed], 0.0);
                prop_assert_eq!(sol.primary[1], middle);
            }
        }
    }

    /// Extrinsic angles are intrinsic angles of the reversed sequence, reversed.
    #[test]
    fn extrinsic_is_reversed_intrinsic(a in angles(), r in rotation()) {
        for seq in EulerSequence::all() {
            let ext = euler_to_rotation(seq, EulerKind::Extrinsic, a);
            let int = euler_to_rotation(seq.reversed(), EulerKind::Intrinsic, [a[2], a[1], a[0]]);
            prop_assert!(dist(&ext, &int) < 1e-15);
            let e = rotation_to_euler(seq, EulerKind::Extrinsic, &r);
            let i = rotation_to_euler(seq.reversed(), EulerKind::Intrinsic, &r);
            let rev = |[x, y, z]: [f64; 3]| [z, y, x];
            prop_assert_eq!(e.primary, rev(i.primary));
            prop_assert_eq!(e.secondary, rev(i.secondary));
            prop_assert_eq!(e.gimbal_lock, i.gimbal_lock);
        }
    }

    /// Roll-pitch-yaw is extrinsic XYZ (= intrinsic ZYX with the angles reversed) and the URDF
    /// `<origin rpy>` rotation.
    #[test]
    fn rpy_is_extrinsic_xyz(a in angles()) {
        let [roll, pitch, yaw] = a;
        let r = rpy_to_rotation(roll, pitch, yaw);
        prop_assert!(dist(&r, &euler_to_rotation(EulerSequence::Xyz, EulerKind::Extrinsic, a)) < 1e-15);
        prop_assert!(dist(&r, &euler_to_rotation(EulerSequence::Zyx, EulerKind::Intrinsic, [yaw, pitch, roll])) < 1e-15);
        prop_assert!(dist(&r, &Transform::from_xyz_rpy([0.0; 3], a).rotation) < 1e-15);
        let sol = rotation_to_rpy(&r);
        prop_assert_eq!(sol, rotation_to_euler(EulerSequence::Xyz, EulerKind::Extrinsic, &r));
        for b in [sol.primary, sol.secondary] {
            prop_assert!(dist(&rpy_to_rotation(b[0], b[1], b[2]), &r) < TOL);
        }
        prop_assert!(sol.primary[1].abs() <= FRAC_PI_2);
        if pitch.abs() <= FRAC_PI_2 && pitch.cos() > 1e-3 {
            prop_assert!(sol.primary.iter().zip(a).all(|(x, y)| angle_diff(*x, y) < 1e-10));
        }
    }

    /// Every representation converts to every other consistently:
    /// Euler → R → quaternion → R → axis-angle → R → rotation vector → R.
    #[test]
    fn representations_agree(a in angles(), seq_index in 0..12usize, kind_index in 0..2usize) {
        let (seq, kind) = (EulerSequence::all()[seq_index], KINDS[kind_index]);
        let r0 = euler_to_rotation(seq, kind, a);
        let q = quat_from_rotation(&r0);
        let r1 = quat_to_rotation(&q);
        let aa = rotation_to_axis_angle(&r1);
        let r2 = axis_angle_to_rotation(&aa.axis, aa.angle).unwrap();
        let w = log_so3(&r2);
        let r3 = exp_so3(&w);
        for r in [&r1, &r2, &aa.to_rotation(), &r3] {
            prop_assert!(dist(r, &r0) < TOL);
        }
        let sol = rotation_to_euler(seq, kind, &r3);
        prop_assert!(dist(&euler_to_rotation(seq, kind, sol.primary), &r0) < TOL);
        // Cross-checks between the parameters themselves.
        prop_assert!((quat_angle(&q) - aa.angle).abs() < TOL);
        prop_assert!((w.norm() - aa.angle).abs() < TOL);
        if aa.angle < PI - 1e-6 {
            prop_assert!((w - aa.rotation_vector()).amax() < TOL);
            let (s, c) = (0.5 * aa.angle).sin_cos();
            let expected = [c, s * aa.axis.x, s * aa.axis.y, s * aa.axis.z];
            let got = quat_to_wxyz(&q);
            prop_assert!(got.iter().zip(expected).all(|(x, y)| (x - y).abs() < TOL), "{:?} {:?}", got, expected);
        }
    }
}

#[test]
fn rpy_gimbal_lock_sets_roll_to_zero() {
    let (roll, yaw) = (0.4, -1.3);
    // Rz(y)·Ry(±π/2)·Rx(r) = Rz(y ∓ r)·Ry(±π/2).
    for (pitch, yaw_lock) in [(FRAC_PI_2, yaw - roll), (-FRAC_PI_2, yaw + roll)] {
        let sol = rotation_to_rpy(&rpy_to_rotation(roll, pitch, yaw));
        assert!(sol.gimbal_lock);
        assert_eq!(sol.primary[0], 0.0);
        assert!((sol.primary[1] - pitch).abs() < TOL);
        assert!(angle_diff(sol.primary[2], yaw_lock) < TOL, "{sol:?}");
    }
    assert_eq!(GIMBAL_LOCK_TOLERANCE, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Axis-angle and rotation vectors
// ---------------------------------------------------------------------------------------------

/// Axes with negative components and no particular alignment.
fn test_axes() -> Vec<Unit<Vector3<f64>>> {
    [
        [1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, -1.0],
        [1.0, -2.0, 3.0],
        [-1.0, -1.0, -1.0],
        [-0.3, 0.1, -0.9],
        [0.0, -1.0, 1.0],
        [-1e-3, 1.0, 2e-3],
    ]
    .iter()
    .map(|v| Unit::new_normalize(Vector3::from(*v)))
    .collect()
}

#[test]
fn axis_angle_at_zero() {
    let aa = rotation_to_axis_angle(&Rotation3::identity());
    assert_eq!(aa.angle, 0.0);
    assert_eq!(aa.axis, Vector3::z_axis());
    assert_eq!(log_so3(&Rotation3::identity()), Vector3::zeros());
    assert_eq!(exp_so3(&Vector3::zeros()), Rotation3::identity());
    for u in test_axes() {
        let r = axis_angle_to_rotation(&u, 0.0).unwrap();
        assert!(dist(&r, &Rotation3::identity()) < 1e-16);
    }
}

#[test]
fn axis_angle_at_pi() {
    for u in test_axes() {
        // Through Rodrigues' formula: sin π ≈ 1.2e-16 leaves a skew part of that size.
        let r = axis_angle_to_rotation(&u, PI).unwrap();
        let aa = rotation_to_axis_angle(&r);
        assert!((aa.angle - PI).abs() < TOL, "{u:?}: {}", aa.angle);
        assert!(
            (aa.axis.dot(&u).abs() - 1.0).abs() < TOL,
            "{u:?}: {:?}",
            aa.axis
        );
        assert!(dist(&aa.to_rotation(), &r) < TOL);
        assert!((log_so3(&r).norm() - PI).abs() < TOL);
        assert!(dist(&exp_so3(&log_so3(&r)), &r) < TOL);

        // Exactly 2uuᵀ − I: no skew part, so the sign rule applies (largest component > 0).
        let exact = Rotation3::from_matrix_unchecked(
            u.into_inner() * u.transpose() * 2.0 - Matrix3::identity(),
        );
        let aa = rotation_to_axis_angle(&exact);
        assert_eq!(aa.angle, PI);
        let largest = u.iamax();
        let expected = if u[largest] > 0.0 {
            u.into_inner()
        } else {
            -u.into_inner()
        };
        assert!(
            (aa.axis.into_inner() - expected).amax() < TOL,
            "{u:?}: {:?}",
            aa.axis
        );
        assert!(dist(&aa.to_rotation(), &exact) < TOL);
    }
    assert_eq!(rotation_to_axis_angle(&rot_x(PI)).axis, Vector3::x_axis());
    let flip_y =
        Rotation3::from_matrix_unchecked(Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, -1.0)));
    assert_eq!(rotation_to_axis_angle(&flip_y).axis, Vector3::y_axis());
}

#[test]
fn axis_angle_near_pi() {
    for u in test_axes() {
        for delta in [1e-3, 1e-6, 1e-9, 1e-12, 1e-15] {
            let theta = PI - delta;
            let r = axis_angle_to_rotation(&u, theta).unwrap();
            let aa = rotation_to_axis_angle(&r);
            assert!(
                (aa.angle - theta).abs() < TOL,
                "{u:?} {delta}: {}",
                aa.angle
            );
            assert!(dist(&aa.to_rotation(), &r) < TOL);
            let w = log_so3(&r);
            assert!(dist(&exp_so3(&w), &r) < TOL);
            // The skew part sin δ·u fixes the sign once it is well above rounding.
            if delta >= 1e-9 {
                assert!(
                    (aa.axis.into_inner() - u.into_inner()).amax() < TOL,
                    "{u:?} {delta}"
                );
                assert!((w - u.into_inner() * theta).amax() < TOL);
            }
        }
    }
}

#[test]
fn exp_log_small_angles() {
    let dir = Vector3::new(0.3, -0.5, 0.8).normalize();
    for k in 4..=16 {
        let w = dir * 10f64.powi(-k);
        let r = exp_so3(&w);
        // Against the series of the matrix exponential to third order (exact to rounding here).
        let s = arkad::spatial::skew(&w);
        let series = Matrix3::identity() + s + s * s / 2.0 + s * s * s / 6.0;
        assert!((r.matrix() - series).amax() < 1e-16, "10^-{k}");
        let back = log_so3(&r);
        assert!((back - w).norm() <= 1e-12 * w.norm(), "10^-{k}: {back:?}");
        assert!(((r.matrix().transpose() * r.matrix()) - Matrix3::identity()).amax() < 1e-15);
    }
    // Either side of the series threshold agrees with nalgebra's Rodrigues formula.
    for theta in [0.99e-4, 1e-4, 1.01e-4, 1e-2, 1.0, 3.0] {
        let w = dir * theta;
        assert!(dist(&exp_so3(&w), &Rotation3::new(w)) < 1e-15, "{theta}");
        assert!((log_so3(&exp_so3(&w)) - w).norm() < 1e-15, "{theta}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn exp_log_round_trip(v in prop::array::uniform3(-1.0..1.0f64), scale in 0.0..(PI - 1e-6)) {
        let v = Vector3::from(v);
        prop_assume!(v.norm() > 1e-3);
        let w = v.normalize() * scale;
        let r = exp_so3(&w);
        prop_assert!((log_so3(&r) - w).amax() < TOL);
        prop_assert!(dist(&r, &axis_angle_to_rotation(&w, scale).unwrap()) < TOL);
    }

    #[test]
    fn log_exp_round_trip(r in rotation()) {
        let w = log_so3(&r);
        prop_assert!(w.norm() <= PI + TOL);
        prop_assert!(dist(&exp_so3(&w), &r) < TOL);
        let aa = rotation_to_axis_angle(&r);
        prop_assert!((0.0..=PI).contains(&aa.angle));
        prop_assert!((aa.axis.norm() - 1.0).abs() < TOL);
    }
}

// ---------------------------------------------------------------------------------------------
// Quaternions
// ---------------------------------------------------------------------------------------------

#[test]
fn quaternion_convention() {
    let u = Unit::new_normalize(Vector3::new(-1.0, 2.0, 0.5));
    let theta: f64 = 2.2;
    let (s, c) = (0.5 * theta).sin_cos();
    let wxyz = [c, s * u.x, s * u.y, s * u.z];
    let q = quat_from_wxyz(wxyz).unwrap();
    let r = axis_angle_to_rotation(&u, theta).unwrap();
    assert!(dist(&quat_to_rotation(&q), &r) < TOL);
    assert_eq!(
        quat_from_xyzw([wxyz[1], wxyz[2], wxyz[3], wxyz[0]]).unwrap(),
        q
    );
    assert_eq!(quat_to_xyzw(&q), [q.i, q.j, q.k, q.w]);
    // nalgebra agrees: same components and same rotation of a vector.
    let qn = UnitQuaternion::from_axis_angle(&u, theta);
    assert!((q.coords - qn.coords).amax() < TOL);
    let v = Vector3::new(0.3, -0.2, 0.9);
    assert!((q * v - r * v).amax() < TOL);
    // Normalisation.
    let q2 = quat_from_wxyz(wxyz.map(|x| 3.0 * x)).unwrap();
    assert!((q2.coords - q.coords).amax() < 1e-15);
}

#[test]
fn quaternion_canonical_sign() {
    let cases: [([f64; 4], [f64; 4]); 6] = [
        ([-0.5, 0.5, -0.5, 0.5], [0.5, -0.5, 0.5, -0.5]),
        ([0.0, -1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]),
        ([0.0, 0.0, -0.6, 0.8], [0.0, 0.0, 0.6, -0.8]),
        ([-0.0, 0.0, 0.0, -1.0], [0.0, 0.0, 0.0, 1.0]),
        ([0.0, 0.6, -0.8, 0.0], [0.0, 0.6, -0.8, 0.0]),
        ([-1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]),
    ];
    for (input, expected) in cases {
        let q = quat_from_wxyz(input).unwrap();
        let got = quat_to_wxyz(&q);
        assert_eq!(got, expected, "{input:?}");
        assert!(
            got.iter().all(|v| v.is_sign_positive() || *v < 0.0),
            "no -0 in {got:?}"
        );
        assert_eq!(
            quat_to_wxyz(&UnitQuaternion::new_unchecked(-q.into_inner())),
            expected
        );
    }
    // Rotations by π have η = 0: the vector part's first nonzero component is positive.
    let diag =
        |d: [f64; 3]| Rotation3::from_matrix_unchecked(Matrix3::from_diagonal(&Vector3::from(d)));
    assert_eq!(
        quat_to_wxyz(&quat_from_rotation(&diag([1.0, -1.0, -1.0]))),
        [0.0, 1.0, 0.0, 0.0]
    );
    assert_eq!(
        quat_to_wxyz(&quat_from_rotation(&diag([-1.0, 1.0, -1.0]))),
        [0.0, 0.0, 1.0, 0.0]
    );
    assert_eq!(
        quat_to_wxyz(&quat_from_rotation(&diag([-1.0, -1.0, 1.0]))),
        [0.0, 0.0, 0.0, 1.0]
    );
}

/// Rotations that select each of Shepperd's four branches, including the rotations by π.
#[test]
fn shepperd_branches() {
    let mut rotations = vec![Rotation3::identity(), rot_x(0.1), rot_z(-2.0)];
    for u in test_axes() {
        for theta in [PI, PI - 1e-9, PI - 0.3, 2.0] {
            rotations.push(axis_angle_to_rotation(&u, theta).unwrap());
        }
    }
    for r in rotations {
        let q = quat_from_rotation(&r);
        assert!(q.w >= 0.0);
        assert!((q.norm() - 1.0).abs() < 1e-15);
        assert!(dist(&quat_to_rotation(&q), &r) < TOL, "{r:?}");
        let qn = quat_canonical(&UnitQuaternion::from_rotation_matrix(&r));
        assert!((q.coords - qn.coords).amax() < TOL, "{q:?} vs {qn:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// Shepperd's method agrees with nalgebra's `from_rotation_matrix` (up to the sign) and
    /// returns the canonical sign.
    #[test]
    fn shepperd_matches_nalgebra(q in unit_quaternion()) {
        let r = q.to_rotation_matrix();
        let ours = quat_from_rotation(&r);
        let theirs = UnitQuaternion::from_rotation_matrix(&r);
        prop_assert!(ours.w >= 0.0);
        let sign = if ours.coords.dot(&theirs.coords) < 0.0 { -1.0 } else { 1.0 };
        prop_assert!((ours.coords - theirs.coords * sign).amax() < TOL);
        prop_assert!((ours.coords - quat_canonical(&q).coords).amax() < TOL);
        prop_assert!(dist(&quat_to_rotation(&ours), &r) < TOL);
        let c = quat_to_wxyz(&q);
        prop_assert!(c[0] >= 0.0);
        prop_assert_eq!(c, quat_to_wxyz(&UnitQuaternion::new_unchecked(-q.into_inner())));
    }

    /// nalgebra's product and conjugate are those of the rotation matrices.
    #[test]
    fn product_and_conjugate(q0 in unit_quaternion(), q1 in unit_quaternion()) {
        let (r0, r1) = (quat_to_rotation(&q0), quat_to_rotation(&q1));
        prop_assert!(dist(&quat_to_rotation(&(q0 * q1)), &(r0 * r1)) < TOL);
        prop_assert!(dist(&quat_to_rotation(&q0.conjugate()), &r0.transpose()) < TOL);
        prop_assert!(dist(&quat_to_rotation(&(q0 * q0.conjugate())), &Rotation3::identity()) < TOL);
    }

    /// Slerp: endpoints, the angle swept is proportional to t along the shorter arc, and the
    /// result does not depend on the sign of either quaternion.
    #[test]
    fn slerp_properties(q0 in unit_quaternion(), q1 in unit_quaternion(), t in 0.0..=1.0f64) {
        let total = quat_angle(&(q0.inverse() * q1));
        prop_assert!(total <= PI);
        prop_assert!((slerp(&q0, &q1, 0.0).coords - q0.coords).amax() < TOL);
        prop_assert!(dist(&quat_to_rotation(&slerp(&q0, &q1, 1.0)), &quat_to_rotation(&q1)) < TOL);
        let q = slerp(&q0, &q1, t);
        prop_assert!((quat_angle(&(q0.inverse() * q)) - t * total).abs() < TOL);
        prop_assert!((quat_angle(&(q.inverse() * q1)) - (1.0 - t) * total).abs() < TOL);
        let neg = UnitQuaternion::new_unchecked(-q1.into_inner());
        prop_assert!((slerp(&q0, &neg, t).coords - q.coords).amax() < TOL);
        // The geodesic on rotation matrices is the same path (unambiguous below π).
        if total < PI - 1e-6 {
            let r = rotation_slerp(&quat_to_rotation(&q0), &quat_to_rotation(&q1), t);
            prop_assert!(dist(&r, &quat_to_rotation(&q)) < TOL);
        }
    }
}

#[test]
fn slerp_midpoint_and_short_path() {
    let q0 = UnitQuaternion::identity();
    // Rz(3): given with η < 0 so that the naive interpolation would take the long way.
    let q1 = UnitQuaternion::new_unchecked(-quat_from_rotation(&rot_z(3.0)).into_inner());
    assert!(q1.w < 0.0);
    let mid = slerp(&q0, &q1, 0.5);
    assert!(dist(&quat_to_rotation(&mid), &rot_z(1.5)) < TOL);
    // Rz(−3) → Rz(3) goes the short way through Rz(π), not through the identity.
    let (a, b) = (
        quat_from_rotation(&rot_z(-3.0)),
        quat_from_rotation(&rot_z(3.0)),
    );
    assert!(dist(&quat_to_rotation(&slerp(&a, &b, 0.5)), &rot_z(PI)) < TOL);
    let r = rotation_slerp(&rot_z(-3.0), &rot_z(3.0), 0.5);
    assert!(dist(&r, &rot_z(PI)) < TOL);
    // Equal and nearly equal endpoints.
    let q = quat_from_rotation(&rot_y(0.4));
    assert!((slerp(&q, &q, 0.3).coords - q.coords).amax() < 1e-16);
    let q2 = quat_from_rotation(&rot_y(0.4 + 1e-12));
    assert!(
        dist(
            &quat_to_rotation(&slerp(&q, &q2, 0.5)),
            &rot_y(0.4 + 0.5e-12)
        ) < 1e-15
    );
}

// ---------------------------------------------------------------------------------------------
// Input checking
// ---------------------------------------------------------------------------------------------

#[test]
fn bad_input_is_an_error() {
    fn invalid<T>(r: arkad::Result<T>) -> bool {
        matches!(r, Err(Error::InvalidArgument { .. }))
    }
    for axis in [
        Vector3::zeros(),
        Vector3::new(1e-13, 0.0, 0.0),
        Vector3::new(f64::NAN, 0.0, 1.0),
        Vector3::new(0.0, f64::INFINITY, 0.0),
    ] {
        assert!(invalid(axis_angle_to_rotation(&axis, 0.5)), "{axis:?}");
    }
    assert!(invalid(axis_angle_to_rotation(&Vector3::x(), f64::NAN)));
    assert!(invalid(axis_angle_to_rotation(
        &Vector3::x(),
        f64::INFINITY
    )));
    for q in [
        [0.0; 4],
        [f64::NAN, 0.0, 0.0, 1.0],
        [1.0, f64::NEG_INFINITY, 0.0, 0.0],
        [1e-13, 0.0, 0.0, 0.0],
    ] {
        assert!(invalid(quat_from_wxyz(q)), "{q:?}");
        assert!(invalid(quat_from_xyzw(q)), "{q:?}");
    }
    assert!(invalid("xyy".parse::<EulerSequence>()));
}

#[test]
fn orthonormalize_repairs_a_nearly_orthonormal_matrix() {
    let r = rpy_to_rotation(0.3, -0.4, 2.0);
    let noisy = r.matrix() + Matrix3::from_fn(|i, j| 1e-6 * ((i * 3 + j) as f64 - 4.0));
    let fixed = orthonormalize(&noisy).unwrap();
    assert!(dist(&fixed, &r) < 1e-5);
    assert!((fixed.matrix().transpose() * fixed.matrix() - Matrix3::identity()).amax() < 1e-15);
    assert!((fixed.matrix().determinant() - 1.0).abs() < 1e-15);
    assert!(orthonormalize(&(r.matrix() * 2.0)).is_err());
    assert!(orthonormalize(&(-r.matrix())).is_err());
}
