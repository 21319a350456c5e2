//! The uses of collision checking: the collision-avoidance objective of redundancy resolution
//! (null-space motion, closed-loop IK, the IK refinement), collision-free IK, the first
//! colliding sample of a trajectory and the collision-free workspace, on the Panda of
//! `tests/data` (exact meshes, its SRDF) and on a planar arm with primitive shapes.

use std::sync::Arc;

use arkad::collision::{
    first_collision, CollisionAvoidance, CollisionChecker, CollisionOptions, MeshMode, Scene,
};
use arkad::ik::{clik, ClikSettings, IkSettings, IkSolver, IkStatus, Method, SecondaryGoal};
use arkad::kinematics::{
    compute_ee_jacobian, ee_pose, null_space_motion, TaskSpace, RANK_TOLERANCE,
};
use arkad::model::robots::chain;
use arkad::model::{Geometry, Shape};
use arkad::nalgebra::{DVector, Vector6};
use arkad::spatial::{Transform, TransformExt};
use arkad::workspace::{
    reachable_workspace, reachable_workspace_collision_free, ReachableSettings,
};
use arkad::Model;
use arkad_testkit::{random_vector, rng};
use serde_json::Value;

use super::collision::{panda, panda_checker};

/// The configurations of the coal reference (`tests/data/reference/collision_panda.json`).
fn reference_configurations() -> Vec<Vec<f64>> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/reference/collision_panda.json");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            s["q"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

/// The smallest pair distance at q.
fn min_distance(checker: &CollisionChecker, q: &[f64]) -> f64 {
    let mut d = checker.data();
    checker.min_distance(&mut d, q).unwrap().distance
}

/// Reference configurations that are free but have a pair closer than `d0`.
fn near_collision(checker: &CollisionChecker, d0: f64) -> Vec<Vec<f64>> {
    let mut d = checker.data();
    reference_configurations()
        .into_iter()
        .filter(|q| {
            let m = checker.min_distance(&mut d, q).unwrap().distance;
            m > 2e-3 && m < 0.6 * d0
        })
        .collect()
}

/// ∂w/∂q of the avoidance potential against central differences, where the potential is
/// smooth: h = 1e-6, compared to 1e-6 (O(h²) plus rounding of the distances, 1e-16/h, scaled
/// by the intrusion; a switch of closest features inside ±h would show as O(d₀)).
#[test]
fn avoidance_gradient_matches_finite_differences() {
    let checker = Arc::new(panda_checker(MeshMode::Exact));
    let avoidance = CollisionAvoidance::new(checker.clone(), 0.1).unwrap();
    let mut d = avoidance.data();
    let mut g = DVector::zeros(7);
    let mut scratch = DVector::zeros(7);
    let mut checked = 0;
    for q in near_collision(&checker, 0.1).iter().take(12) {
        let w = avoidance.gradient(&mut d, q, &mut g).unwrap();
        assert!(w < 0.0, "a pair is inside the activation distance");
        let h = 1e-6;
        let mut fd = DVector::zeros(7);
        for i in 0..7 {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let wp = avoidance.gradient(&mut d, &qp, &mut scratch).unwrap();
            let wm = avoidance.gradient(&mut d, &qm, &mut scratch).unwrap();
            fd[i] = (wp - wm) / (2.0 * h);
        }
        if (&fd - &g).amax() <= 1e-6 {
            checked += 1;
        } else {
            // Only a switch of the closest features makes a difference this large; it must be
            // rare.
            eprintln!("non-smooth at {q:?}: fd {fd:?} vs {g:?}");
        }
    }
    assert!(checked >= 8, "only {checked} configurations matched");
}

/// The issue's property: a null-space avoidance run on the Panda, `q̇ = J†v + (I − J†J)·k₀∇w`,
/// moves the joints so that the end-effector twist is the same as without the avoidance term
/// (to 1e-10, rounding of the SVD projector), while the minimum distance grows.
#[test]
fn null_space_avoidance_keeps_the_twist_while_the_distance_grows() {
    let model = panda();
    let checker = Arc::new(panda_checker(MeshMode::Exact));
    let d0 = 0.06;
    let avoidance = CollisionAvoidance::new(checker.clone(), d0).unwrap();
    let starts = near_collision(&checker, d0);
    assert!(starts.len() >= 3, "{} near-collision samples", starts.len());
    let mut g = rng(20);
    let mut ad = avoidance.data();
    let mut data = model.data();
    let (mut grad, mut with, mut without) =
        (DVector::zeros(7), DVector::zeros(7), DVector::zeros(7));
    let zero = DVector::zeros(7);
    let (gain, dt) = (40.0, 0.01);
    for (run, start) in starts.iter().take(3).enumerate() {
        let mut q = DVector::from_column_slice(start);
        let initial = min_distance(&checker, start);
        // Run 0 holds the end effector still; the others also move it with a small twist.
        let v = if run == 0 {
            Vector6::zeros()
        } else {
            Vector6::from_column_slice(random_vector(&mut g, 6, -0.02, 0.02).as_slice())
        };
        for _ in 0..60 {
            let j = compute_ee_jacobian(&model, &mut data, q.as_slice())
                .unwrap()
                .clone();
            data.jacobian.svd.compute(&j, TaskSpace::FULL).unwrap();
            avoidance
                .gradient(&mut ad, q.as_slice(), &mut grad)
                .unwrap();
            grad *= gain;
            let svd = &data.jacobian.svd;
            null_space_motion(svd, &v, &grad, RANK_TOLERANCE, &mut with).unwrap();
            null_space_motion(svd, &v, &zero, RANK_TOLERANCE, &mut without).unwrap();
            let difference = (&j * &with - &j * &without).amax();
            assert!(
                difference <= 1e-10,
                "run {run}: the avoidance term changes the twist by {difference:e}"
            );
            q.axpy(dt, &with, 1.0);
        }
        // The distance grows where the pose is held (the other runs move the end effector,
        // which may bring parts closer whatever the null space does).
        let last = min_distance(&checker, q.as_slice());
        assert!(
            run > 0 || last > initial,
            "run {run}: the minimum distance went from {initial} to {last}"
        );
    }
}

/// Closed-loop IK holding a pose from a near-collision start: with the avoidance goal the pose
/// is still tracked (the term acts in the null space) and the arm ends farther from collision
/// than the same loop without it.
#[test]
fn clik_with_collision_avoidance_holds_the_pose_and_moves_apart() {
    let model = panda();
    let checker = Arc::new(panda_checker(MeshMode::Exact));
    let d0 = 0.06;
    let start = near_collision(&checker, d0).remove(0);
    let mut data = model.data();
    let pose = ee_pose(&model, &mut data, &start).unwrap();
    let poses = vec![pose; 80];
    let plain = ClikSettings::default();
    let mut avoiding = ClikSettings::default();
    let goal =
        SecondaryGoal::collision_avoidance(CollisionAvoidance::new(checker.clone(), d0).unwrap());
    avoiding.secondary = Some(goal);
    let dt = 0.01;
    let a = clik(&model, &mut data, &start, &poses, None, dt, &avoiding).unwrap();
    let b = clik(&model, &mut data, &start, &poses, None, dt, &plain).unwrap();
    assert!(a.max_position_error() < 1e-3, "{}", a.max_position_error());
    assert!(a.max_rotation_error() < 1e-3, "{}", a.max_rotation_error());
    let end_a = min_distance(&checker, a.q.last().unwrap().as_slice());
    let end_b = min_distance(&checker, b.q.last().unwrap().as_slice());
    let initial = min_distance(&checker, &start);
    assert!(
        end_a > initial && end_a > end_b,
        "{initial} → {end_a} (without: {end_b})"
    );
}

/// A numeric IK from a colliding seed whose pose is the target: without a checker the first
/// attempt returns the seed itself; with one, a restart finds a free solution of the same pose.
#[test]
fn collision_free_ik_skips_colliding_solutions() {
    let model = panda();
    let checker = panda_checker(MeshMode::Exact);
    let mut d = checker.data();
    let mut g = rng(7);
    let seed = (0..20_000)
        .map(|_| {
            let mut q = vec![0.0; 7];
            model.sample_configuration(&mut g, &mut q).unwrap();
            q
        })
        .find(|q| checker.in_collision(&mut d, q).unwrap())
        .expect("a colliding configuration among the samples");
    let mut data = model.data();
    let target = ee_pose(&model, &mut data, &seed).unwrap();
    let mut settings = IkSettings::with_method(Method::Dls);
    settings.budget.max_time = None;
    settings.budget.max_attempts = 200;
    let mut plain = IkSolver::new(&model, settings.clone()).unwrap();
    let report = plain.solve(&target, Some(&seed)).unwrap();
    assert_eq!(report.status, IkStatus::Converged);
    assert_eq!(report.collision, None);
    assert!(checker.in_collision(&mut d, plain.q()).unwrap());

    let mut solver = IkSolver::new(&model, settings).unwrap();
    solver.set_collision_checker(&checker).unwrap();
    let report = solver.solve(&target, Some(&seed)).unwrap();
    assert_eq!(report.status, IkStatus::Converged, "{report:?}");
    assert!(report.attempts > 1);
    assert_eq!(report.collision, Some(false));
    assert!(!checker.in_collision(&mut d, solver.q()).unwrap());
    let reached = ee_pose(&model, &mut data, solver.q()).unwrap();
    assert!((reached.translation.vector - target.translation.vector).norm() < 1e-8);

    // A target every solution of which collides (a wall through the whole workspace but
    // for a gap at the base) ends in collision, with the pair.
    let mut options = CollisionOptions::new();
    let wall = Geometry::new(
        Transform::from_xyz_rpy([0.0, 0.0, 0.8], [0.0; 3]),
        Shape::Box {
            size: [4.0, 4.0, 0.9],
        },
    );
    options.scene = Scene::new().with_obstacle("ceiling", wall);
    let boxed = CollisionChecker::new(&model, &options).unwrap();
    let mut s = IkSettings::with_method(Method::Dls);
    s.budget.max_time = None;
    s.budget.max_attempts = 20;
    let mut solver = IkSolver::new(&model, s).unwrap();
    solver.set_collision_checker(&boxed).unwrap();
    let high = ee_pose(&model, &mut data, model.neutral().as_slice()).unwrap();
    let report = solver.solve(&high, None).unwrap();
    assert_eq!(report.status, IkStatus::InCollision, "{report:?}");
    assert_eq!(report.collision, Some(true));
    let (a, b) = boxed.pair_names(report.collision_pair.unwrap());
    assert!(a == "ceiling" || b == "ceiling", "{a}–{b}");
}

/// A planar 2R arm of two boxes (an analytic structure) and a ball beside the elbow of one
/// of the two solutions: `solve_all` marks that one, `solve` returns the other.
#[test]
fn analytic_solutions_are_marked() {
    let urdf = r#"<robot name="two_boxes">
  <link name="base"/>
  <link name="upper"><collision><origin xyz="0.5 0 0"/><geometry><box size="0.9 0.05 0.05"/></geometry></collision></link>
  <link name="fore"><collision><origin xyz="0.5 0 0"/><geometry><box size="0.9 0.05 0.05"/></geometry></collision></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="1 0 0"/></joint>
</robot>"#;
    let full = Model::from_urdf_str(urdf, "two_boxes.urdf").unwrap();
    let model = chain(full, Some("tip"), None).unwrap().model;
    let mut data = model.data();
    // Elbow at (cos 0.3, sin 0.3) for q = (0.3, 1.0); the other solution's elbow is mirrored
    // about the line to the target.
    let q_blocked = [0.3, 1.0];
    let target = ee_pose(&model, &mut data, &q_blocked).unwrap();
    let elbow = Transform::from_xyz_rpy([0.3f64.cos(), 0.3f64.sin(), 0.0], [0.0; 3]);
    let mut options = CollisionOptions::new();
    options.scene =
        Scene::new().with_obstacle("ball", Geometry::new(elbow, Shape::Sphere { radius: 0.1 }));
    let checker = CollisionChecker::new(&model, &options).unwrap();
    let mut solver = IkSolver::new(&model, IkSettings::default()).unwrap();
    assert!(solver.analytic().is_some(), "the planar solver applies");
    solver.set_collision_checker(&checker).unwrap();
    let (report, solutions) = solver.solve_all(&target, Some(&q_blocked)).unwrap();
    let solutions = solutions.to_vec();
    assert_eq!(report.status, IkStatus::Converged);
    assert_eq!(report.collision, Some(false));
    let mut d = checker.data();
    let mut marked = 0;
    for s in &solutions {
        let collides = checker.in_collision(&mut d, s.q.as_slice()).unwrap();
        assert_eq!(s.collision, Some(collides), "{:?}", s.q);
        if collides {
            marked += 1;
            let (a, b) = checker.pair_names(s.collision_pair.unwrap());
            assert_eq!((a, b), ("upper", "ball"));
        }
    }
    assert_eq!((solutions.len(), marked), (2, 1));
    // The seed is the blocked solution, yet the free one is returned.
    let q = solver.q().to_vec();
    assert!((q[0] - 0.3).abs() > 0.1, "{q:?}");
    assert!(!checker.in_collision(&mut d, &q).unwrap());
}

/// The IK refinement with the avoidance goal keeps the pose and ends no closer to collision
/// than the plain solution (the refinement only accepts steps that increase w).
#[test]
fn ik_refinement_with_collision_avoidance() {
    let model = panda();
    let checker = Arc::new(panda_checker(MeshMode::Exact));
    let d0 = 0.06;
    let start = near_collision(&checker, d0).remove(0);
    let mut data = model.data();
    let target = ee_pose(&model, &mut data, &start).unwrap();
    let mut settings = IkSettings::with_method(Method::Dls);
    settings.budget.max_time = None;
    settings.secondary = Some(SecondaryGoal::collision_avoidance(
        CollisionAvoidance::new(checker.clone(), d0).unwrap(),
    ));
    let mut solver = IkSolver::new(&model, settings).unwrap();
    let report = solver.solve(&target, Some(&start)).unwrap();
    assert_eq!(report.status, IkStatus::Converged);
    let refined = min_distance(&checker, solver.q());
    let initial = min_distance(&checker, &start);
    assert!(refined > initial, "{initial} → {refined}");
    // A checker of another model is refused.
    let other = arkad::model::robots::builtin("panda-mdh").unwrap();
    let goal = SecondaryGoal::collision_avoidance(CollisionAvoidance::new(checker, d0).unwrap());
    let s = IkSettings {
        secondary: Some(goal),
        ..IkSettings::default()
    };
    assert!(IkSolver::new(&other, s).is_err());
}

/// The first colliding sample of a straight joint-space move from a free to a colliding
/// configuration is the first sample the checker finds colliding, and an all-free move has
/// none.
#[test]
fn first_collision_of_a_sampled_move() {
    let model = panda();
    let checker = panda_checker(MeshMode::ConvexHull);
    let mut d = checker.data();
    let mut g = rng(3);
    let mut sample = || {
        let mut q = vec![0.0; 7];
        model.sample_configuration(&mut g, &mut q).unwrap();
        q
    };
    let free = model.neutral().as_slice().to_vec();
    assert!(!checker.in_collision(&mut d, &free).unwrap());
    let hit = loop {
        let q = sample();
        if checker.in_collision(&mut d, &q).unwrap() {
            break q;
        }
    };
    let samples: Vec<Vec<f64>> = (0..=50)
        .map(|k| {
            let s = k as f64 / 50.0;
            free.iter()
                .zip(&hit)
                .map(|(a, b)| a + s * (b - a))
                .collect()
        })
        .collect();
    let found = first_collision(&checker, &mut d, &samples)
        .unwrap()
        .unwrap();
    let expected = samples
        .iter()
        .position(|q| checker.in_collision(&mut d, q).unwrap())
        .unwrap();
    assert_eq!(found.sample, expected);
    let pairs = checker.colliding_pairs(&mut d, &samples[expected]).unwrap();
    assert!(pairs.contains(&found.pair));
    assert_eq!(
        first_collision(&checker, &mut d, &samples[..expected]).unwrap(),
        None
    );
    let err = first_collision(&checker, &mut d, &[vec![0.0; 3]]).unwrap_err();
    assert!(err.to_string().contains("sample 0"), "{err}");
}

/// The collision-free workspace keeps a subset of the same samples: as many fewer as were
/// dropped, and every colliding one is dropped.
#[test]
fn collision_free_workspace_drops_colliding_samples() {
    let model = panda();
    let checker = panda_checker(MeshMode::ConvexHull);
    let settings = ReachableSettings {
        samples: 3000,
        resolution: 10,
        seed: 5,
    };
    let all = reachable_workspace(&model, &settings, &|_| ()).unwrap();
    let free = reachable_workspace_collision_free(&model, &checker, &settings, &|_| ()).unwrap();
    assert_eq!(all.dropped, 0);
    assert!(free.dropped > 0, "some samples of a Panda collide");
    assert_eq!(free.samples + free.dropped, all.samples);
    assert!(free.max_reach <= all.max_reach);
    // The same count from the checker directly, on the same draws: fewer samples than one
    // chunk, whose generator is seeded with the seed itself (`workspace/reachable.rs`).
    let mut g = rng(5);
    let mut d = checker.data();
    let mut q = vec![0.0; 7];
    let colliding = (0..settings.samples)
        .filter(|_| {
            model.sample_configuration(&mut g, &mut q).unwrap();
            checker.in_collision(&mut d, &q).unwrap()
        })
        .count();
    assert_eq!(free.dropped, colliding);
    let other = arkad::model::robots::builtin("panda-mdh").unwrap();
    assert!(reachable_workspace_collision_free(&other, &checker, &settings, &|_| ()).is_err());
}
