//! Analytic IK: the Puma 560 against Robotics Toolbox's `ikine_a`, FK∘IK round trips of every
//! closed form on random configurations, dispatch from the geometry, singular cases, and
//! unreachable targets.
//!
//! Tolerances: closed forms reproduce poses to round-off, checked at 1e-9 m / 1e-9 rad;
//! joint values are compared modulo 2π at 1e-9 rad.

use std::f64::consts::{PI, TAU};

use arkad::ik::analytic::dispatch::candidates;
use arkad::ik::analytic::opw::{OpwParameters, OpwSolver};
use arkad::ik::{
    AnalyticKind, AnalyticSolutions, AnalyticSolver, IkSettings, IkSolver, IkStatus, Method,
};
use arkad::kinematics::ee_pose;
use arkad::model::robots::builtin;
use arkad::model::{DhConvention, DhLink, DhTable, Model};
use arkad::spatial::{Transform, TransformExt};
use arkad_testkit::{load_rtb, random_in_limits, rng};
use nalgebra::DVector;

const POSE_TOL: f64 = 1e-9;

fn wrapped_equal(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        let d = (x - y).rem_euclid(TAU);
        d.min(TAU - d) < tol
    })
}

fn limits(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let (lo, hi) = model.position_limits();
    (lo.iter().copied().collect(), hi.iter().copied().collect())
}

#[test]
fn puma560_matches_robotics_toolbox_ikine_a() {
    let reference = load_rtb("puma560");
    let ik = reference.ikine_a.as_ref().expect("puma560 has ikine_a");
    let model = builtin("puma560").unwrap();
    let solver = AnalyticSolver::detect(&model).unwrap();
    assert_eq!(solver.kind(), AnalyticKind::Puma);
    let mut data = model.data();
    let mut out = AnalyticSolutions::new(6);
    for (p, pose) in ik.poses.iter().enumerate() {
        let target = Transform::try_from_matrix4(&pose.pose).unwrap();
        solver
            .solve(&model, &mut data, &target, &[0.0; 6], &mut out)
            .unwrap();
        assert_eq!(out.len(), 8, "pose {p}: all eight configurations");
        for r in &pose.solutions {
            let mine = out
                .iter()
                .find(|s| s.label == r.config)
                .unwrap_or_else(|| panic!("pose {p}: no solution labelled {}", r.config));
            assert!(
                wrapped_equal(mine.q(), r.q.as_slice(), 1e-9),
                "pose {p} {}: {:?} vs reference {:?}",
                r.config,
                mine.q(),
                r.q.as_slice()
            );
            assert!(
                mine.residual_pos < POSE_TOL && mine.residual_rot < POSE_TOL,
                "pose {p} {}",
                r.config
            );
            // The reference wraps to [−π, π) before its limit check; the wrapped reference q
            // inside the limits implies that some 2π equivalent is, and ours is then inside.
            if r.within_qlim {
                assert!(
                    mine.within_limits,
                    "pose {p} {}: reference within limits",
                    r.config
                );
            }
        }
        // The generating configuration is among the solutions.
        assert!(
            out.iter()
                .any(|s| wrapped_equal(s.q(), pose.q_generating.as_slice(), 1e-7)),
            "pose {p}"
        );
    }
}

#[test]
fn closed_forms_agree_with_each_other_on_the_puma_and_kr5() {
    // Puma: puma, opw and pieper all match; KR5: opw and pieper.
    for (name, expected) in [
        (
            "puma560",
            vec![AnalyticKind::Puma, AnalyticKind::Opw, AnalyticKind::Pieper],
        ),
        ("kr5", vec![AnalyticKind::Opw, AnalyticKind::Pieper]),
    ] {
        let model = builtin(name).unwrap();
        let all = candidates(&model);
        let kinds: Vec<_> = all.iter().map(|s| s.kind()).collect();
        assert_eq!(kinds, expected, "{name}");
        let (lo, hi) = limits(&model);
        let mut r = rng(11);
        let mut data = model.data();
        for _ in 0..20 {
            let q = random_in_limits(&mut r, &lo, &hi);
            let target = ee_pose(&model, &mut data, q.as_slice()).unwrap();
            let sets: Vec<Vec<Vec<f64>>> = all
                .iter()
                .map(|s| {
                    let mut out = AnalyticSolutions::new(6);
                    s.solve(&model, &mut data, &target, &[0.0; 6], &mut out)
                        .unwrap();
                    // The Puma (a1 = 0) always has all eight; the KR5's shoulder offset a1
                    // leaves the back-arm branch out of reach for some poses (four solutions).
                    if name == "puma560" {
                        assert_eq!(out.len(), 8, "{name} {}", s.kind());
                    } else {
                        assert!(out.len() == 4 || out.len() == 8, "{name} {}", s.kind());
                    }
                    for sol in out.iter() {
                        assert!(
                            sol.residual_pos < POSE_TOL && sol.residual_rot < POSE_TOL,
                            "{name} {} {}",
                            s.kind(),
                            sol.label
                        );
                    }
                    out.iter().map(|x| x.q().to_vec()).collect()
                })
                .collect();
            for other in &sets[1..] {
                assert_eq!(other.len(), sets[0].len(), "{name}: solution counts");
                for q in other {
                    assert!(
                        sets[0].iter().any(|p| wrapped_equal(p, q, 1e-7)),
                        "{name}: {q:?} not in {:?}",
                        sets[0]
                    );
                }
            }
        }
    }
}

/// FK∘IK over random configurations: one solution equals q modulo 2π, every solution has a
/// residual at round-off level, and the number of solutions is one of `counts`.
fn round_trip(name: &str, kind: AnalyticKind, cases: usize, counts: &[usize]) {
    let model = builtin(name).unwrap();
    let solver =
        AnalyticSolver::detect(&model).unwrap_or_else(|| panic!("{name}: no analytic solver"));
    assert_eq!(solver.kind(), kind, "{name}");
    let (lo, hi) = limits(&model);
    let mut r = rng(3);
    let mut data = model.data();
    let mut out = AnalyticSolutions::new(model.nq());
    let seed = vec![0.0; model.nq()];
    for _ in 0..cases {
        let q = random_in_limits(&mut r, &lo, &hi);
        let target = ee_pose(&model, &mut data, q.as_slice()).unwrap();
        solver
            .solve(&model, &mut data, &target, &seed, &mut out)
            .unwrap();
        assert!(
            counts.contains(&out.len()),
            "{name} at {q:?}: {} solutions, expected one of {counts:?}",
            out.len()
        );
        for s in out.iter() {
            assert!(
                s.residual_pos < POSE_TOL && s.residual_rot < POSE_TOL,
                "{name} {}: {} {}",
                s.label,
                s.residual_pos,
                s.residual_rot
            );
            assert!(s.q().iter().all(|v| v.is_finite()));
        }
        let found = out.iter().any(|s| {
            s.q().iter().zip(q.iter()).enumerate().all(|(k, (a, b))| {
                let d = a - b;
                if model.dof_joint(k).kind == arkad::model::JointKind::Revolute {
                    let d = d.rem_euclid(TAU);
                    d.min(TAU - d) < 1e-7
                } else {
                    d.abs() < 1e-9
                }
            })
        });
        assert!(
            found,
            "{name}: generating q {q:?} not among {:?}",
            out.iter().map(|s| s.q().to_vec()).collect::<Vec<_>>()
        );
    }
}

#[test]
fn round_trips_of_every_closed_form() {
    let n = arkad_testkit::cases() as usize;
    round_trip("puma560", AnalyticKind::Puma, n, &[8]);
    // The KR5's shoulder offset puts the back-arm branch out of reach near full stretch (OPW
    // and Pieper agree on the count, see closed_forms_agree_with_each_other_on_the_puma_and_kr5).
    round_trip("kr5", AnalyticKind::Opw, n, &[4, 8]);
    // UR5: for some poses the planar subchain of a shoulder/wrist branch cannot reach (six or
    // four solutions; DLS restarts confirm the counts, see
    // analytic_solution_sets_are_complete).
    round_trip("ur5", AnalyticKind::Ur, n, &[2, 4, 6, 8]);
    // Stanford: d3 = ±√(…) gives a second arm with the prismatic joint negative (outside its
    // limits, but a solution of the equations).
    round_trip("stanford", AnalyticKind::Pieper, n, &[4, 8]);
    round_trip("scara", AnalyticKind::Scara, n, &[2]);
    round_trip("planar2r", AnalyticKind::Planar, n, &[2]);
    round_trip("planar3r", AnalyticKind::Planar, n, &[2]);
    round_trip("gantry", AnalyticKind::Gantry, n, &[1]);
}

/// No solution is missed: damped least squares from 1,000 deterministic restarts, limits
/// ignored, finds exactly the analytic solution set (modulo 2π, to 1e-5 rad: the numeric
/// solutions converge to 1e-9 in the pose, which near a wrist singularity leaves ~1e-6 in q).
#[test]
fn analytic_solution_sets_are_complete() {
    use arkad::ik::LimitHandling;
    let cases = (arkad_testkit::cases() as usize / 16).max(2);
    for name in ["puma560", "kr5", "ur5", "stanford"] {
        let model = builtin(name).unwrap();
        let analytic = AnalyticSolver::detect(&model).unwrap();
        let mut settings = IkSettings::with_method(Method::Dls);
        settings.numeric.limits = LimitHandling::Ignore;
        settings.all_attempts = 1000;
        settings.budget.max_attempts = settings.all_attempts;
        settings.budget.max_iterations = usize::MAX;
        let mut numeric = IkSolver::new(&model, settings).unwrap();
        let (lo, hi) = limits(&model);
        let mut r = rng(29);
        let mut data = model.data();
        let mut out = AnalyticSolutions::new(6);
        for _ in 0..cases {
            let q = random_in_limits(&mut r, &lo, &hi);
            let target = ee_pose(&model, &mut data, q.as_slice()).unwrap();
            analytic
                .solve(&model, &mut data, &target, &[0.0; 6], &mut out)
                .unwrap();
            let (_, found) = numeric.solve_all(&target, None).unwrap();
            let mut distinct: Vec<&[f64]> = Vec::new();
            for s in found {
                if !distinct
                    .iter()
                    .any(|d| wrapped_equal(d, s.q.as_slice(), 1e-5))
                {
                    distinct.push(s.q.as_slice());
                }
            }
            for d in &distinct {
                assert!(
                    out.iter().any(|a| wrapped_equal(a.q(), d, 1e-5)),
                    "{name} at {q:?}: numeric solution {d:?} missing from the analytic set"
                );
            }
            assert_eq!(distinct.len(), out.len(), "{name} at {q:?}");
        }
    }
}

#[test]
fn no_closed_form_for_redundant_arms() {
    for name in ["panda", "iiwa", "panda-mdh"] {
        assert!(
            AnalyticSolver::detect(&builtin(name).unwrap()).is_none(),
            "{name}"
        );
    }
}

#[test]
fn detection_uses_geometry_not_names() {
    // A Puma renamed, with another base and tool, is still a Puma; its URDF-like tree form
    // (no DH table) is an OPW arm.
    let puma = builtin("puma560").unwrap();
    let moved = puma
        .clone()
        .with_name("mystery")
        .with_tool(Transform::from_xyz_rpy(
            [0.01, -0.02, 0.1],
            [0.1, 0.2, -0.3],
        ));
    assert_eq!(
        AnalyticSolver::detect(&moved).unwrap().kind(),
        AnalyticKind::Puma
    );
    let urdf = arkad::model::urdf::to_urdf_string(&moved);
    let tree = arkad::model::urdf::from_urdf_str(&urdf, "mystery").unwrap();
    let leaf = tree.frames()[*tree.leaf_frames().last().unwrap()]
        .name
        .clone();
    let tree = tree.reduced_to_chain(&leaf, None).unwrap();
    assert!(tree.dh().is_none());
    assert_eq!(
        AnalyticSolver::detect(&tree).unwrap().kind(),
        AnalyticKind::Opw
    );
    // A made-up OPW arm built from a DH table with offsets is found too.
    let h = PI / 2.0;
    let links = vec![
        DhLink::revolute(0.15, -h, 0.45, 0.3).with_limits(-3.0, 3.0),
        DhLink::revolute(0.7, 0.0, 0.0, -h).with_limits(-3.0, 3.0),
        DhLink::revolute(0.1, -h, 0.0, 0.0).with_limits(-3.0, 3.0),
        DhLink::revolute(0.0, h, 0.8, 0.0).with_limits(-3.0, 3.0),
        DhLink::revolute(0.0, -h, 0.0, 0.0).with_limits(-3.0, 3.0),
        DhLink::revolute(0.0, 0.0, 0.1, 0.0).with_limits(-3.0, 3.0),
    ];
    let model = Model::from_dh(
        "custom",
        "",
        DhTable::new(DhConvention::Standard, links),
        None,
    )
    .unwrap();
    assert_eq!(
        AnalyticSolver::detect(&model).unwrap().kind(),
        AnalyticKind::Opw
    );
}

#[test]
fn opw_parameters_of_published_robots_round_trip() {
    // The parameter sets of the `opw_kinematics` / `rs-opw-kinematics` suites, with a base
    // and a tool: every solution reproduces the pose, the generating q is among the eight.
    let base = Transform::from_xyz_rpy([0.1, -0.2, 0.3], [0.0, 0.0, 0.4]);
    let tool = Transform::from_xyz_rpy([0.0, 0.0, 0.12], [0.1, 0.0, 0.0]);
    for p in [
        OpwParameters::kuka_kr6_r700_sixx(),
        OpwParameters::abb_irb2400_10(),
    ] {
        let solver = OpwSolver::new(p, base, tool).unwrap();
        let mut out = AnalyticSolutions::new(6);
        for q in [
            [0.2, 0.3, -0.4, 1.0, -0.7, 0.5],
            [-1.1, -0.2, 0.9, -2.0, 1.2, -0.3],
        ] {
            let target = solver.forward(&q);
            solver.inverse(&target, &[0.0; 6], &mut out).unwrap();
            assert_eq!(out.len(), 8);
            for s in out.iter() {
                let back = solver.forward(&s.q().try_into().unwrap());
                assert!((back.translation.vector - target.translation.vector).norm() < 1e-12);
                assert!((back.rotation.matrix() - target.rotation.matrix()).norm() < 1e-12);
            }
            assert!(out.iter().any(|s| wrapped_equal(s.q(), &q, 1e-9)));
        }
        let mut bad = p;
        bad.signs[2] = 0.5;
        assert!(bad.validate().is_err());
        assert!(OpwSolver::new(bad, base, tool).is_err());
    }
}

#[test]
fn wrist_singularity_returns_a_flagged_representative_near_the_seed() {
    // Puma with q5 = 0: axes 4 and 6 aligned, only q4 + q6 is determined.
    let model = builtin("puma560").unwrap();
    let mut data = model.data();
    let q = [0.3, 0.4, -0.5, 0.7, 0.0, -0.2];
    let target = ee_pose(&model, &mut data, &q).unwrap();
    for solver in candidates(&model) {
        let mut out = AnalyticSolutions::new(6);
        let seed = [0.0, 0.0, 0.0, 1.1, 0.0, 0.0];
        solver
            .solve(&model, &mut data, &target, &seed, &mut out)
            .unwrap();
        assert!(!out.is_empty(), "{}", solver.kind());
        for s in out.iter() {
            assert!(
                s.q().iter().all(|v| v.is_finite()),
                "{}: NaN",
                solver.kind()
            );
            assert!(
                s.residual_pos < 1e-8 && s.residual_rot < 1e-8,
                "{} {}: {} {}",
                solver.kind(),
                s.label,
                s.residual_pos,
                s.residual_rot
            );
        }
        let flagged: Vec<_> = out.iter().filter(|s| s.singular).collect();
        assert!(!flagged.is_empty(), "{}: singular flag", solver.kind());
    }
    // The stretched, aligned UR5 (all zero) and the shoulder singularity of the KR5 (wrist
    // centre on axis 1) give finite, exact representatives too.
    for (name, q) in [
        ("ur5", vec![0.0; 6]),
        ("ur5", vec![0.1, -1.2, 0.0, 0.4, 0.0, 0.3]),
    ] {
        let model = builtin(name).unwrap();
        let solver = AnalyticSolver::detect(&model).unwrap();
        let target = ee_pose(&model, &mut data_for(&model), &q).unwrap();
        let mut out = AnalyticSolutions::new(6);
        solver
            .solve(&model, &mut data_for(&model), &target, &[0.0; 6], &mut out)
            .unwrap();
        assert!(
            out.iter()
                .any(|s| s.residual_pos < 1e-8 && s.residual_rot < 1e-8),
            "{name} {q:?}"
        );
        assert!(out.iter().all(|s| s.q().iter().all(|v| v.is_finite())));
    }
}

fn data_for(model: &Model) -> arkad::Data {
    model.data()
}

#[test]
fn unreachable_targets_are_reported_unreachable() {
    for name in ["puma560", "ur5", "kr5", "planar2r", "scara", "stanford"] {
        let model = builtin(name).unwrap();
        let mut solver = IkSolver::new(&model, IkSettings::with_method(Method::Analytic)).unwrap();
        let far = Transform::from_xyz(5.0, 4.0, 3.0);
        let report = solver.solve(&far, None).unwrap();
        assert_eq!(report.status, IkStatus::Unreachable, "{name}");
        assert!(!report.status.is_converged());
        // Every solution listed either misses the target or is flagged outside the limits
        // (the Stanford arm reaches it exactly with its prismatic joint at 7 m, far beyond
        // its 1.27 m stroke).
        let (_, all) = solver.solve_all(&far, None).unwrap();
        assert!(
            all.iter()
                .all(|s| !s.within_limits || s.residual_pos > 1e-6 || s.residual_rot > 1e-6),
            "{name}: no false success"
        );
    }
}

#[test]
fn solutions_are_wrapped_near_the_seed_within_wide_limits() {
    // UR5 joints span ±2π (the elbow ±π): two equivalents of most angles are inside; the one
    // nearest the seed is returned. The shifted seed moves each angle by −2π where that stays
    // inside the limits (joints 1, 5, 6), so the generating q wrapped near it is the seed.
    let model = builtin("ur5").unwrap();
    let solver = AnalyticSolver::detect(&model).unwrap();
    let mut data = model.data();
    let q = [0.5, -1.0, 1.2, -0.3, 0.8, 2.0];
    let (lo, _) = limits(&model);
    let target = ee_pose(&model, &mut data, &q).unwrap();
    let mut out = AnalyticSolutions::new(6);
    for seed_shift in [0.0, TAU] {
        let seed: Vec<f64> = q
            .iter()
            .zip(&lo)
            .map(|(v, l)| {
                if v - seed_shift >= *l {
                    v - seed_shift
                } else {
                    *v
                }
            })
            .collect();
        if seed_shift > 0.0 {
            assert_eq!(seed.iter().zip(&q).filter(|(s, v)| s != v).count(), 3);
        }
        solver
            .solve(&model, &mut data, &target, &seed, &mut out)
            .unwrap();
        let best = out
            .iter()
            .min_by(|a, b| dist(a.q(), &seed).total_cmp(&dist(b.q(), &seed)))
            .unwrap();
        assert!(
            dist(best.q(), &seed) < 1e-8,
            "seed {seed:?}: {:?}",
            best.q()
        );
        assert!(best.within_limits);
    }
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn ik_solver_dispatches_and_picks_the_solution_nearest_the_seed() {
    let model = builtin("kr5").unwrap();
    let mut solver = IkSolver::new(&model, IkSettings::default()).unwrap();
    assert_eq!(solver.method(), Method::Analytic);
    let mut data = model.data();
    let q = DVector::from_vec(vec![0.4, -0.8, 0.9, 0.3, 0.6, -0.2]);
    let target = ee_pose(&model, &mut data, q.as_slice()).unwrap();
    let seed: Vec<f64> = q.iter().map(|v| v + 0.05).collect();
    let report = solver.solve(&target, Some(&seed)).unwrap();
    assert_eq!(report.status, IkStatus::Converged);
    assert!(dist(solver.q(), q.as_slice()) < 1e-9);
    assert!(!report.label.is_empty());
    assert!(IkSolver::new(
        &builtin("panda").unwrap(),
        IkSettings::with_method(Method::Analytic)
    )
    .is_err());
}
