//! Delta robot: closed-form inverse and direct kinematics round trips on random geometries,
//! the conditioning near singularities, the Jacobian against finite differences, statics,
//! the workspace and the TOML description.

use arkad::parallel::delta::fk::DELTA_SINGULAR_CONDITIONING;
use arkad::parallel::{
    delta_fk, delta_ik, delta_jacobian, delta_torques, delta_workspace, robots, DeltaFkStatus,
    DeltaIkStatus, DeltaRobot, WorkspaceSettings,
};
use arkad_testkit::{cases, rng, ChaCha8Rng};
use nalgebra::Vector3;
use rand::Rng;

fn random_delta(r: &mut ChaCha8Rng) -> DeltaRobot {
    let base = r.random_range(0.1..0.4);
    DeltaRobot::new(
        "random",
        base,
        base * r.random_range(0.1..0.6),
        r.random_range(0.2..0.5),
        r.random_range(0.6..1.2),
    )
    .unwrap()
    .with_angle_limits([-std::f64::consts::PI, std::f64::consts::PI])
    .unwrap()
}

#[test]
fn ik_and_fk_round_trip_to_1e12_away_from_singularities() {
    // FK∘IK over random positions of random robots, and IK∘FK over random actuator angles.
    // Away from singularities (conditioning κ < 1e3) both agree to 1e-12 (m, rad).
    let mut r = rng(31);
    let (mut tested, mut worst) = (0, 0.0_f64);
    for _ in 0..cases() * 4 {
        let d = if tested % 3 == 0 {
            robots::delta("delta").unwrap()
        } else {
            random_delta(&mut r)
        };
        let home = *d.home();
        let p = home
            + Vector3::new(
                r.random_range(-0.2..0.2),
                r.random_range(-0.2..0.2),
                r.random_range(-0.15..0.15),
            );
        let ik = delta_ik(&d, &p).unwrap();
        if matches!(ik.status, DeltaIkStatus::Unreachable { .. }) {
            continue;
        }
        let fk = delta_fk(&d, &ik.angles).unwrap();
        if fk.conditioning > 1e3 || fk.status == DeltaFkStatus::Unreachable {
            continue;
        }
        let err = (fk.position - p).amax();
        worst = worst.max(err);
        assert!(err < 1e-12, "FK∘IK {err:e} at {p:?}");
        let back = delta_ik(&d, &fk.position).unwrap();
        for i in 0..3 {
            assert!((back.angles[i] - ik.angles[i]).abs() < 1e-12);
        }
        tested += 1;
    }
    assert!(tested >= cases() as usize, "only {tested} cases tested");
    // And from random angles.
    let d = robots::delta("delta").unwrap();
    for _ in 0..cases() {
        let a = [
            r.random_range(0.0..1.2),
            r.random_range(0.0..1.2),
            r.random_range(0.0..1.2),
        ];
        let fk = delta_fk(&d, &a).unwrap();
        if !fk.assembled() || fk.conditioning > 1e3 {
            continue;
        }
        let ik = delta_ik(&d, &fk.position).unwrap();
        for i in 0..3 {
            assert!(
                (ik.angles[i] - a[i]).abs() < 1e-12,
                "IK∘FK {} vs {}",
                ik.angles[i],
                a[i]
            );
        }
    }
}

#[test]
fn fk_picks_the_branch_below_the_elbows() {
    let d = robots::delta("delta").unwrap();
    let fk = delta_fk(&d, &[0.5, 0.5, 0.5]).unwrap();
    assert!(fk.position.z < fk.mirror.z);
    for i in 0..3 {
        assert!(fk.position.z < d.elbow(i, 0.5).z);
    }
    // Symmetric angles: the platform is straight below the centre.
    assert!(fk.position.x.abs() < 1e-15 && fk.position.y.abs() < 1e-15);
}

#[test]
fn conditioning_grows_near_the_parallel_singularity() {
    // Opening the arms (θ → 0) stretches the lower arms towards the horizontal, where they
    // become coplanar with the plane of the sphere centres: the intersection's conditioning κ
    // grows and is reported, and the distance to the parallel singularity is 1/κ. (The radial
    // offset R + a cos θ − r reaches 0.45 m at θ = 0, just short of b = 0.451 m.)
    let d = DeltaRobot::new("flat", 0.2, 0.05, 0.3, 0.451).unwrap();
    let mut previous = 0.0;
    for theta in [0.8, 0.5, 0.3, 0.15, 0.05, 0.0] {
        let fk = delta_fk(&d, &[theta; 3]).unwrap();
        assert!(fk.assembled(), "θ = {theta}: {fk:?}");
        assert!(
            fk.conditioning > previous,
            "θ = {theta}: κ {} after {previous}",
            fk.conditioning
        );
        previous = fk.conditioning;
        let j = delta_jacobian(&d, &[theta; 3], &fk.position).unwrap();
        assert!((j.parallel_distance * fk.conditioning - 1.0).abs() < 1e-9);
        // The round trip degrades with κ but stays within κ times round-off.
        let back = delta_ik(&d, &fk.position).unwrap();
        assert!((back.angles[0] - theta).abs() < 1e-13 * fk.conditioning.max(10.0));
    }
    assert!(previous > 10.0, "κ = {previous}");
    // Exactly coplanar: the centres lie on a circle of radius b about the axis, so the
    // spheres touch in one point in their plane: singular (or, by round-off, not assembled).
    let flat = DeltaRobot::new("flat", 0.35, 0.0, 0.15, 0.5).unwrap();
    let fk = delta_fk(&flat, &[0.0; 3]).unwrap();
    assert!(
        matches!(
            fk.status,
            DeltaFkStatus::Singular | DeltaFkStatus::Unreachable
        ),
        "{fk:?}"
    );
    assert!(fk.conditioning > DELTA_SINGULAR_CONDITIONING);
}

#[test]
fn unreachable_and_out_of_range_are_statuses() {
    let d = robots::delta("delta").unwrap();
    let far = delta_ik(&d, &Vector3::new(0.0, 0.0, -2.0)).unwrap();
    assert!(matches!(far.status, DeltaIkStatus::Unreachable { arm: 0 }));
    assert!(far.angles.iter().all(|a| a.is_nan()));
    let side = delta_ik(&d, &Vector3::new(1.2, 0.0, -0.6)).unwrap();
    assert!(!side.reachable());
    // Above the base the arms would have to point up beyond −40°.
    let high = delta_ik(&d, &Vector3::new(0.0, 0.0, -0.2)).unwrap();
    assert!(
        matches!(
            high.status,
            DeltaIkStatus::OutOfLimits { .. } | DeltaIkStatus::Unreachable { .. }
        ),
        "{high:?}"
    );
    let fk = delta_fk(&d, &[0.4, 0.4, 2.0]).unwrap();
    assert!(
        matches!(fk.status, DeltaFkStatus::OutOfLimits { arm: 2, .. }),
        "{fk:?}"
    );
    let apart = delta_fk(&d, &[-1.5, 1.5, 1.5]).unwrap();
    assert!(!apart.assembled());
    assert!(delta_ik(&d, &Vector3::new(f64::NAN, 0.0, -0.7)).is_err());
    assert!(delta_fk(&d, &[0.0, f64::INFINITY, 0.0]).is_err());
}

#[test]
fn jacobian_matches_finite_differences_and_statics() {
    let mut r = rng(32);
    for _ in 0..cases() {
        let d = random_delta(&mut r);
        let a = [
            r.random_range(0.2..1.0),
            r.random_range(0.2..1.0),
            r.random_range(0.2..1.0),
        ];
        let fk = delta_fk(&d, &a).unwrap();
        if !fk.assembled() || fk.conditioning > 1e3 {
            continue;
        }
        let j = delta_jacobian(&d, &a, &fk.position).unwrap();
        let jm = j.jacobian.unwrap();
        let eps = 1e-6;
        for k in 0..3 {
            let (mut up, mut down) = (a, a);
            up[k] += eps;
            down[k] -= eps;
            let fd = (delta_fk(&d, &up).unwrap().position - delta_fk(&d, &down).unwrap().position)
                / (2.0 * eps);
            assert!(
                (fd - jm.column(k)).amax() < 1e-8 * fk.conditioning,
                "column {k}"
            );
        }
        // Virtual work: τ·θ̇ = f·ṗ.
        let f = Vector3::new(1.0, -2.0, 9.81);
        let qd = Vector3::new(0.3, -0.1, 0.2);
        assert!((delta_torques(&jm, &f).dot(&qd) - f.dot(&(jm * qd))).abs() < 1e-12);
        assert!(!j.parallel_singular && !j.serial_singular);
    }
}

#[test]
fn workspace_volume_converges_and_has_the_robots_symmetry() {
    let d = robots::delta("delta").unwrap();
    let coarse = delta_workspace(
        &d,
        &WorkspaceSettings {
            resolution: 20,
            ..Default::default()
        },
    )
    .unwrap();
    let fine = delta_workspace(
        &d,
        &WorkspaceSettings {
            resolution: 40,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        (coarse.volume - fine.volume).abs() < 0.05 * fine.volume,
        "{} vs {}",
        coarse.volume,
        fine.volume
    );
    // Every sample agrees with IK; the home position is inside.
    let n = fine.resolution;
    for (ix, iy, iz) in [
        (n / 2, n / 2, n / 2),
        (5, 30, 20),
        (0, 0, 0),
        (n - 1, n / 2, 10),
    ] {
        let p = fine.point(ix, iy, iz);
        assert_eq!(
            delta_ik(&d, &p).unwrap().reachable(),
            fine.is_reachable(ix, iy, iz)
        );
    }
    assert!(delta_ik(&d, d.home()).unwrap().reachable());
    // 120° symmetry: a reachable point rotated by 120° about z is reachable.
    let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::TAU / 3.0);
    let mut r = rng(33);
    for _ in 0..200 {
        let p = Vector3::new(
            r.random_range(-0.6..0.6),
            r.random_range(-0.6..0.6),
            r.random_range(-1.1..-0.4),
        );
        let a = delta_ik(&d, &p).unwrap().reachable();
        let b = delta_ik(&d, &(rot * p)).unwrap().reachable();
        assert_eq!(a, b, "{p:?}");
    }
}

#[test]
fn toml_description_round_trips() {
    let d = robots::delta("delta").unwrap();
    let back = DeltaRobot::from_toml_str(&d.to_toml(), "<round trip>").unwrap();
    assert_eq!(back, d);
    assert_eq!(d.angle_limits(), [-0.7, 1.6]);
    let e = DeltaRobot::from_toml_str("kind = \"delta\"\nname = \"x\"\nbase_radius = -1\nplatform_radius = 0.1\nupper_arm = 0.3\nlower_arm = 0.8\n", "bad.toml").unwrap_err();
    assert!(e.to_string().contains("base_radius"), "{e}");
    assert!(DeltaRobot::from_toml_str("kind = \"stewart\"\nname = \"x\"\nbase_radius = 1\nplatform_radius = 0.1\nupper_arm = 0.3\nlower_arm = 0.8\n", "k.toml").is_err());
    assert!(robots::delta("stewart-6-6").is_err());
}
