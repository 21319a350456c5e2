//! All assemblies of general Stewart-Gough platforms by polynomial continuation: Dietmaier's
//! platform with 40 real assemblies, random platforms (40 finite complex solutions, every
//! real one checked by inverse kinematics), and agreement with elimination on a 6-3 platform.

use arkad::parallel::stewart::fk::homotopy::{start_solutions, GENERIC_SOLUTIONS};
use arkad::parallel::{
    pose_from_xyz_rpy, robots, stewart_fk_elimination, stewart_fk_homotopy, stewart_ik,
    EliminationSettings, HomotopySettings, StewartAssemblies, StewartPlatform,
};
use arkad::spatial::Transform;
use arkad_testkit::parallel::dietmaier;
use arkad_testkit::{rng, ChaCha8Rng};
use nalgebra::Vector3;
use rand::Rng;

/// IK of every real solution reproduces the leg lengths to 1e-11 m, and no two solutions are
/// the same pose.
fn check_real_solutions(platform: &StewartPlatform, lengths: &[f64; 6], all: &StewartAssemblies) {
    for (k, a) in all.assemblies.iter().enumerate() {
        let l = stewart_ik(platform, &a.pose).unwrap().lengths;
        for i in 0..6 {
            assert!(
                (l[i] - lengths[i]).abs() < 1e-11,
                "solution {k}, leg {i}: {} vs {}",
                l[i],
                lengths[i]
            );
        }
        for b in &all.assemblies[..k] {
            assert!(
                (a.pose.to_homogeneous() - b.pose.to_homogeneous()).amax() > 1e-6,
                "duplicate solution {k}"
            );
        }
    }
}

fn contains(all: &StewartAssemblies, pose: &Transform, tol: f64) -> bool {
    all.assemblies
        .iter()
        .any(|a| (a.pose.to_homogeneous() - pose.to_homogeneous()).amax() < tol)
}

#[test]
fn start_system_has_all_40_solutions() {
    assert_eq!(start_solutions(), GENERIC_SOLUTIONS);
}

#[test]
fn dietmaier_platform_has_40_real_assemblies() {
    let (platform, lengths) = dietmaier();
    let all = stewart_fk_homotopy(&platform, &lengths, &HomotopySettings::default()).unwrap();
    assert_eq!(all.complex_solutions, 40);
    assert_eq!(all.assemblies.len(), 40, "every one of the 40 is real");
    assert_eq!(all.failed, 0);
    check_real_solutions(&platform, &lengths, &all);
    // Another γ sends the paths elsewhere and finds the same 40.
    let other = stewart_fk_homotopy(
        &platform,
        &lengths,
        &HomotopySettings {
            gamma_seed: 7,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(other.assemblies.len(), 40);
    for a in &other.assemblies {
        assert!(contains(&all, &a.pose, 1e-9));
    }
}

fn random_platform(r: &mut ChaCha8Rng) -> StewartPlatform {
    let mut point = |radius: f64, dz: f64| {
        let a = r.random_range(0.0..std::f64::consts::TAU);
        let rho = radius * r.random_range(0.3..1.0);
        Vector3::new(rho * a.cos(), rho * a.sin(), r.random_range(-dz..dz))
    };
    let b: [Vector3<f64>; 6] = std::array::from_fn(|_| point(1.0, 0.3));
    let p: [Vector3<f64>; 6] = std::array::from_fn(|_| point(0.6, 0.2));
    StewartPlatform::new("random", b, p, [0.05, 5.0]).unwrap()
}

#[test]
fn random_platforms_have_40_finite_solutions() {
    // Three random general platforms with lengths from a random pose: 40 finite complex
    // solutions, the pose among the real ones, every real one reproducing the lengths.
    let mut r = rng(11);
    for case in 0..3 {
        let platform = random_platform(&mut r);
        let pose = pose_from_xyz_rpy([
            r.random_range(-0.2..0.2),
            r.random_range(-0.2..0.2),
            r.random_range(0.8..1.2),
            r.random_range(-0.3..0.3),
            r.random_range(-0.3..0.3),
            r.random_range(-0.3..0.3),
        ]);
        let lengths = stewart_ik(&platform, &pose).unwrap().lengths;
        let all = stewart_fk_homotopy(&platform, &lengths, &HomotopySettings::default()).unwrap();
        assert_eq!(all.complex_solutions, 40, "case {case}");
        // The system has real coefficients: non-real solutions come in conjugate pairs, so
        // the real ones number 40 minus an even count.
        assert_eq!(
            all.assemblies.len() % 2,
            0,
            "case {case}: {} real",
            all.assemblies.len()
        );
        assert_eq!(all.failed, 0, "case {case}");
        assert!(
            contains(&all, &pose, 1e-9),
            "case {case}: the pose itself is found"
        );
        check_real_solutions(&platform, &lengths, &all);
    }
}

#[test]
fn continuation_agrees_with_elimination_on_a_six_three_platform() {
    // A 6-3 platform has only 16 assemblies: the other 24 paths end at degenerate points and
    // are discarded; the 16 that remain are the eliminant's roots.
    let platform = robots::stewart("stewart-6-3").unwrap();
    let pose = pose_from_xyz_rpy([0.01, 0.02, 0.36, 0.05, 0.0, -0.1]);
    let lengths = stewart_ik(&platform, &pose).unwrap().lengths;
    let hom = stewart_fk_homotopy(&platform, &lengths, &HomotopySettings::default()).unwrap();
    let elim =
        stewart_fk_elimination(&platform, &lengths, &EliminationSettings::default()).unwrap();
    assert_eq!(hom.complex_solutions, 16);
    assert_eq!(elim.complex_solutions, 16);
    assert_eq!(hom.assemblies.len(), elim.assemblies.len());
    for a in &hom.assemblies {
        assert!(contains(&elim, &a.pose, 1e-9));
    }
}

#[test]
fn bad_lengths_are_errors() {
    let (platform, _) = dietmaier();
    assert!(stewart_fk_homotopy(
        &platform,
        &[1.0, 1.0, 1.0, 1.0, 1.0, 0.0],
        &HomotopySettings::default()
    )
    .is_err());
    assert!(stewart_fk_homotopy(
        &platform,
        &[1.0, 1.0, 1.0, f64::INFINITY, 1.0, 1.0],
        &HomotopySettings::default()
    )
    .is_err());
}
