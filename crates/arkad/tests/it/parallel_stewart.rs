//! Stewart-Gough platform: inverse kinematics, Newton direct kinematics, Jacobian, statics,
//! singularities, workspace and the TOML description, on the built-ins and on random
//! geometries (seeded; case counts from ARKAD_PROPTEST_CASES).

use arkad::parallel::stewart::fk::newton::NEWTON_TOLERANCE;
use arkad::parallel::{
    leg_forces, platform_wrench, pose_from_xyz_rpy, pose_to_xyz_rpy, robots, stewart_fk_newton,
    stewart_ik, stewart_jacobian, stewart_singularity, stewart_workspace, LegJoint, LimitViolation,
    NewtonFkSettings, NewtonFkStatus, SemiRegular, StewartIkStatus, StewartJointLimits,
    StewartPlatform, WorkspaceSettings,
};
use arkad::spatial::{exp_so3, Transform};
use arkad::Error;
use arkad_testkit::{cases, rng, ChaCha8Rng};
use nalgebra::{Rotation3, Vector3, Vector6};
use rand::Rng;

fn uniform(r: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    r.random_range(lo..hi)
}

/// A general platform: base points in a 1 m disc with some height spread, platform points in
/// a 0.5 m disc, legs allowed 0.05–5 m.
fn random_platform(r: &mut ChaCha8Rng) -> StewartPlatform {
    let mut point = |radius: f64, dz: f64| {
        let a = uniform(r, 0.0, std::f64::consts::TAU);
        let rho = radius * uniform(r, 0.4, 1.0);
        Vector3::new(rho * a.cos(), rho * a.sin(), uniform(r, -dz, dz))
    };
    let b: [Vector3<f64>; 6] = std::array::from_fn(|_| point(1.0, 0.2));
    let p: [Vector3<f64>; 6] = std::array::from_fn(|_| point(0.5, 0.1));
    StewartPlatform::new("random", b, p, [0.05, 5.0]).unwrap()
}

/// A pose `z0` above the base, within ±0.2 m and ±0.3 rad.
fn random_pose(r: &mut ChaCha8Rng, z0: f64) -> Transform {
    pose_from_xyz_rpy([
        uniform(r, -0.2, 0.2),
        uniform(r, -0.2, 0.2),
        z0 + uniform(r, -0.2, 0.2),
        uniform(r, -0.3, 0.3),
        uniform(r, -0.3, 0.3),
        uniform(r, -0.3, 0.3),
    ])
}

/// The pose moved by up to `dx` metres and `dr` radians.
fn perturbed(r: &mut ChaCha8Rng, pose: &Transform, dx: f64, dr: f64) -> Transform {
    let mut p = *pose;
    p.translation.vector += Vector3::new(
        uniform(r, -dx, dx),
        uniform(r, -dx, dx),
        uniform(r, -dx, dx),
    );
    p.rotation = exp_so3(&Vector3::new(
        uniform(r, -dr, dr),
        uniform(r, -dr, dr),
        uniform(r, -dr, dr),
    )) * p.rotation;
    p
}

fn pose_error(a: &Transform, b: &Transform) -> f64 {
    (a.to_homogeneous() - b.to_homogeneous()).amax()
}

#[test]
fn ik_is_the_distance_between_attachment_points() {
    let h = robots::stewart("stewart-6-6").unwrap();
    let mut r = rng(1);
    for _ in 0..cases() {
        let pose = random_pose(&mut r, 0.37);
        let ik = stewart_ik(&h, &pose).unwrap();
        for i in 0..6 {
            let top = pose.rotation * h.platform_points()[i] + pose.translation.vector;
            let expected = (top - h.base_points()[i]).norm();
            assert!((ik.lengths[i] - expected).abs() < 1e-15, "leg {i}");
            assert!((ik.legs[i] - (top - h.base_points()[i])).amax() < 1e-15);
        }
    }
}

#[test]
fn newton_round_trips_on_random_geometries() {
    // FK∘IK: from a guess 5 mm and ~1.7° away, Newton converges in a few iterations to the
    // pose, to 1e-11 (rotation entries and metres); IK∘FK reproduces the lengths to the
    // tolerance. Poses near a singularity (inverse condition below 0.01) are skipped: there
    // two assemblies are close and the guess may lie in the other's basin.
    let settings = NewtonFkSettings::default();
    let mut r = rng(2);
    let (mut worst_iterations, mut tested) = (0, 0);
    for k in 0..cases() {
        let h = if k % 4 == 0 {
            robots::stewart("stewart-6-6").unwrap()
        } else {
            random_platform(&mut r)
        };
        let z0 = if k % 4 == 0 { 0.37 } else { 1.0 };
        let pose = random_pose(&mut r, z0);
        let lengths = stewart_ik(&h, &pose).unwrap().lengths;
        if stewart_singularity(&h, &pose).unwrap().inverse_condition < 1e-2 {
            continue;
        }
        tested += 1;
        let guess = perturbed(&mut r, &pose, 0.005, 0.03);
        let fk = stewart_fk_newton(&h, &lengths, &guess, &settings).unwrap();
        assert_eq!(fk.status, NewtonFkStatus::Converged, "case {k}: {fk:?}");
        assert!(
            pose_error(&fk.pose, &pose) < 1e-11,
            "case {k}: error {:e}, inverse condition {:e}",
            pose_error(&fk.pose, &pose),
            stewart_singularity(&h, &pose).unwrap().inverse_condition
        );
        let back = stewart_ik(&h, &fk.pose).unwrap().lengths;
        for i in 0..6 {
            assert!((back[i] - lengths[i]).abs() <= NEWTON_TOLERANCE * h.scale().max(1.0));
        }
        worst_iterations = worst_iterations.max(fk.iterations);
    }
    assert!(
        worst_iterations <= 6,
        "at most 6 iterations from a nearby guess, took {worst_iterations}"
    );
    assert!(
        2 * tested >= cases(),
        "only {tested} poses away from singularities"
    );
}

#[test]
fn newton_reports_failure_as_a_status() {
    let h = robots::stewart("stewart-6-6").unwrap();
    // Lengths no platform can have: one leg far longer than the others.
    let lengths = [0.35, 0.35, 0.35, 0.35, 0.35, 2.0];
    let settings = NewtonFkSettings {
        max_iterations: 10,
        ..Default::default()
    };
    let fk = stewart_fk_newton(&h, &lengths, h.home(), &settings).unwrap();
    assert_ne!(fk.status, NewtonFkStatus::Converged);
    // Bad input is an error.
    assert!(matches!(
        stewart_fk_newton(
            &h,
            &[0.3, 0.3, f64::NAN, 0.3, 0.3, 0.3],
            h.home(),
            &settings
        ),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(stewart_fk_newton(&h, &[0.3, 0.3, -0.3, 0.3, 0.3, 0.3], h.home(), &settings).is_err());
    assert!(NewtonFkSettings {
        max_iterations: 0,
        ..Default::default()
    }
    .validate()
    .is_err());
}

#[test]
fn jacobian_matches_finite_differences() {
    // L(x ⊕ ε·ξ) − L(x ⊖ ε·ξ) ≈ 2ε·J·ξ with the twist ξ applied as t += v, R = exp(ω)·R;
    // central differences with ε = 1e-6 agree to ~ε² ≈ 1e-12, tolerance 1e-9.
    let mut r = rng(3);
    for k in 0..cases() {
        let h = random_platform(&mut r);
        let pose = random_pose(&mut r, 1.0);
        let j = stewart_jacobian(&h, &pose).unwrap();
        let xi = Vector6::from_fn(|_, _| uniform(&mut r, -1.0, 1.0));
        let eps = 1e-6;
        let moved = |s: f64| {
            let mut p = pose;
            p.translation.vector += Vector3::new(xi[0], xi[1], xi[2]) * s;
            p.rotation = exp_so3(&(Vector3::new(xi[3], xi[4], xi[5]) * s)) * p.rotation;
            Vector6::from(stewart_ik(&h, &p).unwrap().lengths)
        };
        let fd = (moved(eps) - moved(-eps)) / (2.0 * eps);
        let err = (fd - j * xi).amax();
        assert!(err < 1e-9, "case {k}: {err:e}");
    }
}

#[test]
fn statics_is_the_transpose_of_the_kinematics() {
    // Virtual work: τ·(J ẋ) = (Jᵀτ)·ẋ for any leg forces and twist; and τ = J⁻ᵀw inverts it.
    let h = robots::stewart("stewart-6-6").unwrap();
    let mut r = rng(4);
    for _ in 0..cases() {
        let pose = random_pose(&mut r, 0.37);
        let j = stewart_jacobian(&h, &pose).unwrap();
        let tau = Vector6::from_fn(|_, _| uniform(&mut r, -100.0, 100.0));
        let xd = Vector6::from_fn(|_, _| uniform(&mut r, -1.0, 1.0));
        let w = platform_wrench(&j, &tau);
        assert!((tau.dot(&(j * xd)) - w.dot(&xd)).abs() < 1e-10);
        let back = leg_forces(&j, &w).unwrap();
        assert!((back - tau).amax() < 1e-9);
    }
    // Holding a 10 kg payload at home: the legs push up with 98.1 N in total vertically.
    let j = stewart_jacobian(&h, h.home()).unwrap();
    let tau = leg_forces(&j, &Vector6::new(0.0, 0.0, 98.1, 0.0, 0.0, 0.0)).unwrap();
    let ik = stewart_ik(&h, h.home()).unwrap();
    let vertical: f64 = (0..6).map(|i| tau[i] * ik.legs[i].z / ik.lengths[i]).sum();
    assert!((vertical - 98.1).abs() < 1e-9);
    assert!(
        tau.iter().all(|&f| f > 0.0),
        "symmetric pose: every leg pushes"
    );
}

#[test]
fn singularities_are_detected() {
    // Identical base and platform hexagons, translated straight up: all six legs are
    // vertical and parallel, J has rank 3.
    let h = robots::stewart("stewart-6-6").unwrap();
    let same =
        StewartPlatform::new("prism", *h.base_points(), *h.base_points(), [0.1, 1.0]).unwrap();
    let m = stewart_singularity(&same, &pose_from_xyz_rpy([0.0, 0.0, 0.4, 0.0, 0.0, 0.0])).unwrap();
    assert!(
        m.singular && m.det.abs() < 1e-15 && m.sigma_min < 1e-12,
        "{m:?}"
    );
    // Fichter's singularity of the semi-regular hexapod: the platform turned ±90° about the
    // vertical axis from the central position (Fichter 1986).
    for yaw in [std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2] {
        let m =
            stewart_singularity(&h, &pose_from_xyz_rpy([0.0, 0.0, 0.3, 0.0, 0.0, yaw])).unwrap();
        assert!(m.singular, "yaw {yaw}: {m:?}");
    }
    // The home pose is well away from it, and the distance shrinks on the way.
    let mut previous = f64::INFINITY;
    for k in 0..=8 {
        let yaw = std::f64::consts::FRAC_PI_2 * k as f64 / 8.0;
        let m =
            stewart_singularity(&h, &pose_from_xyz_rpy([0.0, 0.0, 0.3, 0.0, 0.0, yaw])).unwrap();
        assert!(m.inverse_condition <= previous + 1e-12);
        previous = m.inverse_condition;
    }
}

#[test]
fn limits_are_a_status() {
    let h = robots::stewart("stewart-6-6").unwrap();
    let ik = stewart_ik(&h, h.home()).unwrap();
    assert!(ik.within_limits());
    let high = stewart_ik(&h, &pose_from_xyz_rpy([0.0, 0.0, 0.6, 0.0, 0.0, 0.0])).unwrap();
    assert!(matches!(
        high.status,
        StewartIkStatus::OutOfLimits(LimitViolation::LegLength { leg: 0, .. })
    ));
    // With 17° cones, the home pose's legs (tilted ~26°) are beyond the universal joints' limit.
    let narrow = h
        .clone()
        .with_joint_limits(StewartJointLimits {
            universal: Some(0.3),
            spherical: None,
        })
        .unwrap();
    let tilted = stewart_ik(&narrow, h.home()).unwrap();
    assert!(
        matches!(
            tilted.status,
            StewartIkStatus::OutOfLimits(LimitViolation::JointAngle {
                joint: LegJoint::Universal,
                ..
            })
        ),
        "{:?}",
        tilted.status
    );
    let message = high.status;
    if let StewartIkStatus::OutOfLimits(v) = message {
        assert!(v.to_string().contains("leg 1 needs length"), "{v}");
    }
}

#[test]
fn semi_regular_builder_and_six_three_detection() {
    let g = SemiRegular {
        base_radius: 0.25,
        base_half_angle: 12f64.to_radians(),
        platform_radius: 0.15,
        platform_half_angle: 8f64.to_radians(),
        base_height: 0.0,
        platform_height: 0.0,
        leg_limits: [0.30, 0.45],
    };
    let six = StewartPlatform::semi_regular("a", &g).unwrap();
    let builtin = robots::stewart("stewart-6-6").unwrap();
    for i in 0..6 {
        assert!((six.base_points()[i] - builtin.base_points()[i]).amax() < 1e-6);
        assert!((six.platform_points()[i] - builtin.platform_points()[i]).amax() < 1e-6);
    }
    assert!(six.shared_platform_points().is_none());
    let three = StewartPlatform::semi_regular(
        "b",
        &SemiRegular {
            platform_half_angle: 0.0,
            ..g
        },
    )
    .unwrap();
    assert_eq!(
        three.shared_platform_points(),
        Some([[0, 5], [1, 2], [3, 4]])
    );
    assert!(robots::stewart("stewart-6-3")
        .unwrap()
        .shared_platform_points()
        .is_some());
    assert!(StewartPlatform::semi_regular(
        "c",
        &SemiRegular {
            base_half_angle: 1.2,
            ..g
        }
    )
    .is_err());
}

#[test]
fn workspace_is_the_set_of_reachable_positions() {
    let h = robots::stewart("stewart-6-6").unwrap();
    let r = Rotation3::identity();
    let w = stewart_workspace(
        &h,
        &r,
        &WorkspaceSettings {
            resolution: 24,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(w.volume > 0.0);
    // Every sample agrees with inverse kinematics, and the home position is inside.
    let n = w.resolution;
    for (ix, iy, iz) in [
        (3, 5, 7),
        (n / 2, n / 2, n / 2),
        (1, n - 2, n / 3),
        (n - 1, 0, n - 1),
    ] {
        let p = w.point(ix, iy, iz);
        let ik = stewart_ik(&h, &Transform::from_parts(p.into(), r)).unwrap();
        assert_eq!(
            ik.within_limits(),
            w.is_reachable(ix, iy, iz),
            "cell {ix} {iy} {iz}"
        );
    }
    let home = h.home().translation.vector;
    let b = w.reachable_bounds().unwrap();
    assert!((0..3).all(|k| b[k][0] < home[k] && home[k] < b[k][1]));
    // The volume converges: 24 and 48 cells per axis agree to a few percent.
    let fine = stewart_workspace(
        &h,
        &r,
        &WorkspaceSettings {
            resolution: 48,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        (fine.volume - w.volume).abs() < 0.05 * fine.volume,
        "{} vs {}",
        fine.volume,
        w.volume
    );
    // A tilted platform has a smaller workspace.
    let tilted = stewart_workspace(
        &h,
        &Rotation3::from_euler_angles(0.2, 0.0, 0.0),
        &WorkspaceSettings {
            resolution: 24,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(tilted.volume < w.volume);
    assert!(WorkspaceSettings {
        resolution: 1,
        ..Default::default()
    }
    .validate()
    .is_err());
}

#[test]
fn toml_description_round_trips_and_reports_errors() {
    for name in ["stewart-6-6", "stewart-6-3"] {
        let h = robots::stewart(name).unwrap();
        let text = h.to_toml();
        let back = StewartPlatform::from_toml_str(&text, "<round trip>").unwrap();
        assert_eq!(back.base_points(), h.base_points());
        assert_eq!(back.platform_points(), h.platform_points());
        assert_eq!(back.leg_limits(), h.leg_limits());
        assert_eq!(back.joint_limits(), h.joint_limits());
        assert!(pose_error(back.home(), h.home()) < 1e-15);
        assert!((pose_to_xyz_rpy(h.home())[2] - 0.33).abs() < 0.01);
    }
    let missing = "name = \"x\"\nbase_points = [[0,0,0]]\nplatform_points = []\n";
    let e = StewartPlatform::from_toml_str(missing, "m.toml").unwrap_err();
    assert!(e.to_string().contains("leg_limits"), "{e}");
    let five = "name = \"x\"\nleg_limits = [0.1, 1.0]\nbase_points = [[1,0,0],[0,1,0],[-1,0,0],[0,-1,0],[1,1,0]]\nplatform_points = [[1,0,0],[0,1,0],[-1,0,0],[0,-1,0],[1,1,0],[2,2,0]]\n";
    let e = StewartPlatform::from_toml_str(five, "five.toml").unwrap_err();
    assert!(
        e.to_string()
            .contains("base_points: expected 6 points, got 5"),
        "{e}"
    );
    let typo = "name = \"x\"\nleg_limit = [0.1, 1.0]\n";
    let e = StewartPlatform::from_toml_str(typo, "typo.toml").unwrap_err();
    assert!(e.to_string().starts_with("typo.toml:2"), "{e}");
    let delta = robots::builtin("delta").unwrap();
    assert!(matches!(delta, robots::ParallelRobot::Delta(_)));
    assert!(robots::stewart("delta").is_err());
    assert!(robots::stewart("no-such-robot").is_err());
}

/// Issue 15: every direct-kinematics answer is checked by the inverse kinematics before it
/// is returned. A Newton tolerance of 1 cm accepts a guess 5 mm off by the residual alone;
/// the IK check (relative 1e-9 on each leg) must refuse it. Every assembly of the
/// all-solutions methods passes the same check.
#[test]
fn every_stewart_fk_answer_is_confirmed_by_the_ik() {
    use arkad::parallel::{
        pose_from_xyz_rpy, robots, stewart_fk_all, stewart_fk_newton, stewart_ik,
        AllSolutionsSettings, NewtonFkSettings, NewtonFkStatus, FK_CHECK_TOLERANCE,
    };
    let hexapod = robots::stewart("stewart-6-6").unwrap();
    let pose = pose_from_xyz_rpy([0.02, -0.01, 0.39, 0.05, -0.03, 0.1]);
    let lengths = stewart_ik(&hexapod, &pose).unwrap().lengths;
    let guess = pose_from_xyz_rpy([0.025, -0.01, 0.39, 0.05, -0.03, 0.1]);
    let loose = NewtonFkSettings {
        tolerance: 1e-2,
        ..NewtonFkSettings::default()
    };
    let fk = stewart_fk_newton(&hexapod, &lengths, &guess, &loose).unwrap();
    assert!(fk.residual > 1e-6, "the guess is off: {}", fk.residual);
    assert_eq!(fk.status, NewtonFkStatus::NotConverged);
    let fk = stewart_fk_newton(&hexapod, &lengths, &guess, &NewtonFkSettings::default()).unwrap();
    assert_eq!(fk.status, NewtonFkStatus::Converged);
    for name in ["stewart-6-6", "stewart-6-3"] {
        let hexapod = robots::stewart(name).unwrap();
        let lengths = stewart_ik(&hexapod, &pose).unwrap().lengths;
        let all = stewart_fk_all(&hexapod, &lengths, &AllSolutionsSettings::default()).unwrap();
        assert!(!all.assemblies.is_empty(), "{name}");
        for a in &all.assemblies {
            let got = stewart_ik(&hexapod, &a.pose).unwrap().lengths;
            for (g, w) in got.iter().zip(&lengths) {
                assert!(
                    (g - w).abs() <= FK_CHECK_TOLERANCE * w,
                    "{name}: {g} vs {w}"
                );
            }
        }
    }
}
