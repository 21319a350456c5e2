//! All assemblies of 6-3 Stewart-Gough platforms by elimination to a degree-16 polynomial:
//! random geometries (16 complex roots, the true pose among the real ones, every real one
//! checked by inverse kinematics), mirror pairs, and bad input.

use arkad::parallel::stewart::fk::elimination::SIX_THREE_SOLUTIONS;
use arkad::parallel::{
    pose_from_xyz_rpy, robots, stewart_fk_all, stewart_fk_elimination, stewart_fk_homotopy,
    stewart_ik, AllSolutionsMethod, AllSolutionsSettings, EliminationSettings, HomotopySettings,
    StewartPlatform,
};
use arkad::Error;
use arkad_testkit::{cases, rng, ChaCha8Rng};
use nalgebra::Vector3;
use rand::Rng;

/// A random 6-3 platform: six base points, three platform points each taken by two legs.
fn random_six_three(r: &mut ChaCha8Rng, planar_base: bool) -> StewartPlatform {
    let mut point = |radius: f64, dz: f64| {
        let a = r.random_range(0.0..std::f64::consts::TAU);
        let rho = radius * r.random_range(0.4..1.0);
        Vector3::new(
            rho * a.cos(),
            rho * a.sin(),
            if dz > 0.0 {
                r.random_range(-dz..dz)
            } else {
                0.0
            },
        )
    };
    let b: [Vector3<f64>; 6] =
        std::array::from_fn(|_| point(1.0, if planar_base { 0.0 } else { 0.2 }));
    let q: [Vector3<f64>; 3] = std::array::from_fn(|_| point(0.5, 0.1));
    let p = [q[0], q[0], q[1], q[1], q[2], q[2]];
    StewartPlatform::new("random-6-3", b, p, [0.05, 5.0]).unwrap()
}

#[test]
fn random_six_three_platforms_have_16_complex_assemblies() {
    let mut r = rng(21);
    let settings = EliminationSettings::default();
    let mut real_counts = Vec::new();
    for case in 0..cases().max(8) {
        let platform = random_six_three(&mut r, case % 2 == 0);
        let pose = pose_from_xyz_rpy([
            r.random_range(-0.2..0.2),
            r.random_range(-0.2..0.2),
            r.random_range(0.8..1.2),
            r.random_range(-0.3..0.3),
            r.random_range(-0.3..0.3),
            r.random_range(-0.3..0.3),
        ]);
        let lengths = stewart_ik(&platform, &pose).unwrap().lengths;
        let all = stewart_fk_elimination(&platform, &lengths, &settings).unwrap();
        assert_eq!(all.complex_solutions, SIX_THREE_SOLUTIONS, "case {case}");
        assert_eq!(all.failed, 0, "case {case}");
        assert!(
            all.assemblies
                .iter()
                .any(|a| (a.pose.to_homogeneous() - pose.to_homogeneous()).amax() < 1e-9),
            "case {case}: the pose itself is among the assemblies"
        );
        for a in &all.assemblies {
            let l = stewart_ik(&platform, &a.pose).unwrap().lengths;
            for i in 0..6 {
                assert!((l[i] - lengths[i]).abs() < 1e-11, "case {case}");
            }
        }
        real_counts.push(all.assemblies.len());
    }
    assert!(real_counts.iter().all(|n| (1..=16).contains(n)));
}

#[test]
fn planar_base_gives_mirror_pairs() {
    // With the base points in z = 0, reflecting an assembly in the base plane gives another:
    // the real assemblies pair up as (x, y, z) ↔ (x, y, −z).
    let platform = robots::stewart("stewart-6-3").unwrap();
    let pose = pose_from_xyz_rpy([0.02, -0.01, 0.34, 0.04, -0.06, 0.2]);
    let lengths = stewart_ik(&platform, &pose).unwrap().lengths;
    let all = stewart_fk_elimination(&platform, &lengths, &EliminationSettings::default()).unwrap();
    assert_eq!(all.assemblies.len() % 2, 0);
    for a in &all.assemblies {
        let t = a.pose.translation.vector;
        assert!(all.assemblies.iter().any(|b| {
            let u = b.pose.translation.vector;
            (u.x - t.x).abs() < 1e-9 && (u.y - t.y).abs() < 1e-9 && (u.z + t.z).abs() < 1e-9
        }));
    }
    // Only the assemblies above the base are within the joint limits; the given pose is first.
    assert!(all
        .assemblies
        .iter()
        .filter(|a| a.within_limits)
        .all(|a| a.pose.translation.z > 0.0));
    assert!(all.assemblies[0].within_limits);
    assert!((all.assemblies[0].pose.to_homogeneous() - pose.to_homogeneous()).amax() < 1e-9);
}

#[test]
fn symmetric_poses_with_multiple_roots_keep_every_assembly() {
    // At the symmetric home pose of the semi-regular 6-3 platform, three assemblies share each
    // of several values of t₀: the eliminant has triple roots, which the root finder returns
    // spread ~1e-4 off the real axis. All 16 assemblies are real there (continuation agrees),
    // the home pose among them.
    let platform = robots::stewart("stewart-6-3").unwrap();
    let lengths = stewart_ik(&platform, platform.home()).unwrap().lengths;
    let elim =
        stewart_fk_elimination(&platform, &lengths, &EliminationSettings::default()).unwrap();
    let hom = stewart_fk_homotopy(&platform, &lengths, &HomotopySettings::default()).unwrap();
    assert_eq!(hom.assemblies.len(), 16);
    assert_eq!(elim.assemblies.len(), 16, "failed {}", elim.failed);
    assert_eq!(elim.failed, 0);
    for a in &hom.assemblies {
        assert!(elim
            .assemblies
            .iter()
            .any(|b| (a.pose.to_homogeneous() - b.pose.to_homogeneous()).amax() < 1e-9));
    }
    assert!(
        (elim.assemblies[0].pose.to_homogeneous() - platform.home().to_homogeneous()).amax() < 1e-9
    );
}

#[test]
fn all_solutions_dispatch_uses_elimination_for_six_three() {
    let platform = robots::stewart("stewart-6-3").unwrap();
    let lengths = stewart_ik(&platform, platform.home()).unwrap().lengths;
    let all = stewart_fk_all(&platform, &lengths, &AllSolutionsSettings::default()).unwrap();
    assert_eq!(all.method, AllSolutionsMethod::Elimination);
    assert_eq!(all.paths, 16);
}

#[test]
fn lengths_without_assembly_give_no_real_solution() {
    let platform = robots::stewart("stewart-6-3").unwrap();
    // Legs 2 and 3 share a platform point but their base points are 0.2 m apart further than
    // the legs can span together: the two spheres do not meet.
    let all = stewart_fk_elimination(
        &platform,
        &[0.35, 0.05, 0.05, 0.35, 0.35, 0.35],
        &EliminationSettings::default(),
    )
    .unwrap();
    assert!(all.assemblies.is_empty());
}

#[test]
fn bad_input_is_an_error() {
    let six = robots::stewart("stewart-6-6").unwrap();
    let lengths = stewart_ik(&six, six.home()).unwrap().lengths;
    assert!(matches!(
        stewart_fk_elimination(&six, &lengths, &EliminationSettings::default()),
        Err(Error::Model(_))
    ));
    let three = robots::stewart("stewart-6-3").unwrap();
    assert!(stewart_fk_elimination(
        &three,
        &[0.3, 0.3, 0.3, 0.3, 0.3, f64::NAN],
        &EliminationSettings::default()
    )
    .is_err());
    assert!(EliminationSettings {
        real_tolerance: 0.0,
        ..Default::default()
    }
    .validate()
    .is_err());
}
