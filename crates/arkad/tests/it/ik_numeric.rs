//! Numeric IK: FK∘IK round trips per method with and without joint limits, no false success,
//! convergence of DLS from singular seeds, the orientation-error variants, position-only and
//! 5-DOF tasks, null-space goals of redundant arms, and closed-loop IK along a trajectory.
//!
//! No test is timed: budgets are attempt counts (`max_time: None`), so every run is the same.
//! Tolerances: a converged solve is checked here again by forward kinematics against the
//! solver's stated tolerances (1e-9 m / 1e-9 rad by default, 1e-6 for the linearly converging
//! transpose method).

use arkad::ik::{
    clik, Budget, ClikSettings, ClikVariant, IkSettings, IkSolver, IkStatus, LimitHandling, Method,
    NumericSettings, NumericSolver, OrientationError, SecondaryGoal, Task,
};
use arkad::kinematics::ee_pose;
use arkad::model::robots::builtin;
use arkad::model::Model;
use arkad::spatial::{EulerKind, EulerSequence, Transform, TransformExt};
use arkad_testkit::{random_in_limits, rng};
use nalgebra::{DVector, Vector3};

fn limits(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let (lo, hi) = model.position_limits();
    (lo.iter().copied().collect(), hi.iter().copied().collect())
}

/// Deterministic settings: attempts instead of a clock.
fn settings(method: Method, attempts: usize) -> IkSettings {
    let mut s = IkSettings::with_method(method);
    s.budget = Budget {
        max_time: None,
        max_attempts: attempts,
        max_iterations: usize::MAX,
    };
    s
}

/// The solver's claim re-checked: FK of the returned q meets the tolerances (and the limits
/// when they are enforced).
fn check_converged(model: &Model, solver: &IkSolver<'_>, target: &Transform, what: &str) {
    let s = solver.settings();
    let mut data = model.data();
    let pose = ee_pose(model, &mut data, solver.q()).unwrap();
    let task = s.numeric.task.unwrap_or_else(|| Task::for_model(model));
    let (p, r) = task.residuals(&pose, target);
    assert!(
        p <= s.numeric.position_tolerance && r <= s.numeric.rotation_tolerance,
        "{what}: converged but FK residual {p:e} m, {r:e} rad"
    );
    if s.numeric.limits == LimitHandling::Enforce {
        assert!(
            model.limit_violations(solver.q()).is_empty(),
            "{what}: converged outside the limits at {:?}",
            solver.q()
        );
    }
}

#[test]
fn round_trips_per_method_with_and_without_limits() {
    let cases = (arkad_testkit::cases() as usize / 8).max(4);
    for name in ["panda", "ur5", "iiwa", "puma560"] {
        let model = builtin(name).unwrap();
        let (lo, hi) = limits(&model);
        let mut data = model.data();
        for method in [Method::Dls, Method::Newton, Method::Transpose] {
            for limits_mode in [LimitHandling::Enforce, LimitHandling::Ignore] {
                let mut s = settings(method, 50);
                s.numeric.limits = limits_mode;
                if method == Method::Transpose {
                    s.numeric.position_tolerance = 1e-6;
                    s.numeric.rotation_tolerance = 1e-6;
                }
                let mut solver = IkSolver::new(&model, s).unwrap();
                let mut r = rng(7);
                let mut failed = 0;
                for c in 0..cases {
                    let q = random_in_limits(&mut r, &lo, &hi);
                    let target = ee_pose(&model, &mut data, q.as_slice()).unwrap();
                    // The transpose method converges linearly: start it near the answer.
                    let seed: Option<Vec<f64>> = (method == Method::Transpose).then(|| {
                        q.iter()
                            .zip(lo.iter().zip(&hi))
                            .enumerate()
                            .map(|(k, (v, (l, h)))| {
                                (v + 0.05 * if k % 2 == 0 { 1.0 } else { -1.0 }).clamp(*l, *h)
                            })
                            .collect()
                    });
                    let report = solver.solve(&target, seed.as_deref()).unwrap();
                    let what = format!("{name} {method} {limits_mode:?} case {c} q {q:?}");
                    if method == Method::Transpose && report.status != IkStatus::Converged {
                        failed += 1;
                        continue;
                    }
                    assert_eq!(report.status, IkStatus::Converged, "{what}");
                    check_converged(&model, &solver, &target, &what);
                }
                // The gradient method converges linearly at a rate set by the Jacobian's
                // conditioning: near a singularity (a UR5 wrist at q5 ≈ 0) 5,000 iterations
                // do not reach 1e-6 (about a quarter of the UR5's random targets, fewer on
                // the other arms). It must still solve most targets; DLS and Newton all.
                assert!(
                    failed * 3 <= cases,
                    "{name} transpose {limits_mode:?}: {failed} of {cases} not converged"
                );
            }
        }
    }
}

#[test]
fn no_false_success_on_random_targets() {
    // Random poses in a 3 m cube around the base, most of them unreachable or unreachable
    // inside the limits; whenever a solver says converged, forward kinematics must agree.
    for name in ["panda", "ur5", "puma560"] {
        let model = builtin(name).unwrap();
        let mut r = rng(5);
        for method in [Method::Dls, Method::Newton] {
            let mut solver = IkSolver::new(&model, settings(method, 5)).unwrap();
            let mut converged = 0;
            for c in 0..24 {
                let v = random_in_limits(&mut r, &[-1.5; 6], &[1.5; 6]);
                let target =
                    Transform::from_xyz_rpy([v[0], v[1], v[2]], [2.0 * v[3], v[4], 2.0 * v[5]]);
                let report = solver.solve(&target, None).unwrap();
                let what = format!("{name} {method} target {c}");
                if report.status == IkStatus::Converged {
                    converged += 1;
                    check_converged(&model, &solver, &target, &what);
                } else {
                    assert!(
                        report.residual_pos > 1e-9 || report.residual_rot > 1e-9,
                        "{what}: {} with a residual within tolerance",
                        report.status
                    );
                }
                assert!(
                    model.limit_violations(solver.q()).is_empty(),
                    "{what}: q outside the limits"
                );
            }
            assert!(converged < 24, "{name}: some targets must be unreachable");
        }
    }
}

#[test]
fn unreachable_targets_are_not_reported_converged() {
    let far = Transform::from_xyz(5.0, 4.0, 3.0);
    for name in ["panda", "iiwa", "ur5"] {
        let model = builtin(name).unwrap();
        for method in [Method::Dls, Method::Newton, Method::Transpose] {
            let mut solver = IkSolver::new(&model, settings(method, 3)).unwrap();
            let report = solver.solve(&far, None).unwrap();
            assert_eq!(report.status, IkStatus::Unreachable, "{name} {method}");
            assert!(model.limit_violations(solver.q()).is_empty());
        }
    }
    // Within the reach sphere but not reachable with this orientation inside the limits: the
    // Panda's hand pointing up at a point just above its base. Any status but a false success.
    let model = builtin("panda").unwrap();
    let target = Transform::from_xyz_rpy([0.0, 0.0, 0.2], [0.0, 0.0, 0.0]);
    let mut solver = IkSolver::new(&model, settings(Method::Dls, 20)).unwrap();
    let report = solver.solve(&target, None).unwrap();
    if report.status.is_converged() {
        check_converged(&model, &solver, &target, "panda near its base");
    } else {
        assert_eq!(report.status, IkStatus::MaxIterations);
    }
}

#[test]
fn dls_converges_from_singular_seeds() {
    // One attempt, no restart: damped least squares must leave the singular seed itself —
    // with the creeping test off, since a target on two limits (panda case 2) is reached by
    // slow steps along them; with the defaults (creeping test and restarts) every case is
    // solved too.
    use std::f64::consts::FRAC_PI_2;
    let cases: [(&str, Vec<f64>); 4] = [
        // UR5 at zero: arm stretched (q3 = 0, elbow singularity) and q5 = 0 (axes 4 and 6
        // parallel, wrist singularity).
        ("ur5", vec![0.0; 6]),
        // Puma straight up (Robotics Toolbox's `qr`: elbow singularity) with q5 = 0 (wrist).
        ("puma560", vec![0.0, FRAC_PI_2, -FRAC_PI_2, 0.0, 0.0, 0.0]),
        // Panda with the elbow at its straightest (q4 at its upper limit) and iiwa stretched
        // straight up (every joint zero: axes 1, 3, 5 and 7 aligned).
        ("panda", vec![0.0, 0.0, 0.0, -0.0698, 0.0, 0.0, 0.0]),
        ("iiwa", vec![0.0; 7]),
    ];
    for (name, singular) in cases {
        let model = builtin(name).unwrap();
        let mut data = model.data();
        let (lo, hi) = limits(&model);
        let mut r = rng(13);
        let mut one = settings(Method::Dls, 1);
        one.numeric.stall_steps = 0;
        let mut solver = IkSolver::new(&model, one).unwrap();
        let mut defaults = IkSolver::new(&model, IkSettings::with_method(Method::Dls)).unwrap();
        for c in 0..8 {
            let dq = random_in_limits(&mut r, &[-0.6; 7][..lo.len()], &[0.6; 7][..lo.len()]);
            let q: Vec<f64> = (0..lo.len())
                .map(|k| (singular[k] + dq[k]).clamp(lo[k], hi[k]))
                .collect();
            let target = ee_pose(&model, &mut data, &q).unwrap();
            let seed: Vec<f64> = (0..lo.len())
                .map(|k| singular[k].clamp(lo[k], hi[k]))
                .collect();
            let report = solver.solve(&target, Some(&seed)).unwrap();
            let what = format!("{name} case {c} from the singular seed to {q:?}");
            assert_eq!(report.status, IkStatus::Converged, "{what}");
            assert_eq!(report.attempts, 1, "{what}");
            check_converged(&model, &solver, &target, &what);
            let report = defaults.solve(&target, Some(&seed)).unwrap();
            assert_eq!(report.status, IkStatus::Converged, "{what}, defaults");
            check_converged(&model, &defaults, &target, &what);
        }
    }
}

#[test]
fn every_orientation_error_converges() {
    let model = builtin("ur5").unwrap();
    let (lo, hi) = limits(&model);
    let mut data = model.data();
    for orientation in [
        OrientationError::RotationVector,
        OrientationError::Quaternion,
        OrientationError::Euler(EulerSequence::Xyz, EulerKind::Extrinsic),
        OrientationError::Euler(EulerSequence::Zyz, EulerKind::Intrinsic),
    ] {
        let mut s = settings(Method::Dls, 50);
        s.numeric.orientation = orientation;
        let mut solver = IkSolver::new(&model, s).unwrap();
        let mut r = rng(17);
        for c in 0..10 {
            let q = random_in_limits(&mut r, &lo, &hi);
            let target = ee_pose(&model, &mut data, q.as_slice()).unwrap();
            let report = solver.solve(&target, None).unwrap();
            let what = format!("{orientation:?} case {c}");
            assert_eq!(report.status, IkStatus::Converged, "{what}");
            check_converged(&model, &solver, &target, &what);
        }
    }
}

#[test]
fn position_only_and_five_dof_tasks() {
    let model = builtin("panda").unwrap();
    let (lo, hi) = limits(&model);
    let mut data = model.data();
    let z = Vector3::z();
    for task in [Task::Position, Task::axis(z).unwrap()] {
        let mut s = settings(Method::Dls, 50);
        s.numeric.task = Some(task);
        let mut solver = IkSolver::new(&model, s).unwrap();
        let mut r = rng(19);
        for c in 0..10 {
            let q = random_in_limits(&mut r, &lo, &hi);
            // The target's orientation is turned about its tool z axis (and, for the
            // position task, tilted): that freedom must not stop convergence.
            let reached = ee_pose(&model, &mut data, q.as_slice()).unwrap();
            let turn = Transform::from_xyz_rpy(
                [0.0; 3],
                match task {
                    Task::Position => [0.7, -0.4, 1.1],
                    _ => [0.0, 0.0, 1.1],
                },
            );
            let target = reached * turn;
            let report = solver.solve(&target, None).unwrap();
            let what = format!("{task:?} case {c}");
            assert_eq!(report.status, IkStatus::Converged, "{what}");
            check_converged(&model, &solver, &target, &what);
            let pose = ee_pose(&model, &mut data, solver.q()).unwrap();
            assert!((pose.translation.vector - target.translation.vector).norm() < 1e-9);
            if let Task::Axis { .. } = task {
                let axis = pose.rotation * z;
                let wanted = target.rotation * z;
                assert!((axis - wanted).norm() < 1e-8, "{what}: tool axis");
            }
        }
    }
}

#[test]
fn null_space_goals_of_redundant_arms() {
    for name in ["panda", "iiwa"] {
        let model = builtin(name).unwrap();
        let (lo, hi) = limits(&model);
        let mut data = model.data();
        let mid = model.neutral();
        let mut r = rng(23);
        let mut plain = IkSolver::new(&model, settings(Method::Dls, 50)).unwrap();
        let mut posture = {
            let mut s = settings(Method::Dls, 50);
            s.secondary = Some(SecondaryGoal::posture(mid.clone()));
            IkSolver::new(&model, s).unwrap()
        };
        let mut away = {
            let mut s = settings(Method::Dls, 50);
            s.secondary = Some(SecondaryGoal::joint_limits());
            IkSolver::new(&model, s).unwrap()
        };
        let mut manip = {
            let mut s = settings(Method::Dls, 50);
            s.secondary = Some(SecondaryGoal::manipulability());
            IkSolver::new(&model, s).unwrap()
        };
        let (mut d_plain, mut d_posture) = (0.0, 0.0);
        for c in 0..8 {
            let q = random_in_limits(&mut r, &lo, &hi);
            let target = ee_pose(&model, &mut data, q.as_slice()).unwrap();
            // Start far from the preferred posture: at the generating q's neighbourhood.
            let seed: Vec<f64> = q.iter().map(|v| v * 0.98).collect();
            for (solver, label) in [
                (&mut plain, "plain"),
                (&mut posture, "posture"),
                (&mut away, "limits"),
                (&mut manip, "manipulability"),
            ] {
                let report = solver.solve(&target, Some(&seed)).unwrap();
                let what = format!("{name} {label} case {c}");
                assert_eq!(report.status, IkStatus::Converged, "{what}");
                check_converged(&model, solver, &target, &what);
            }
            let dist = |q: &[f64]| (DVector::from_column_slice(q) - &mid).norm();
            // The refinement starts from the plain solution and only moves in the null space.
            assert!(
                dist(posture.q()) <= dist(plain.q()) + 1e-9,
                "{name} case {c}: the posture goal moved away"
            );
            d_plain += dist(plain.q());
            d_posture += dist(posture.q());
        }
        assert!(
            d_posture < 0.95 * d_plain,
            "{name}: the posture goal moves the solutions toward the preferred posture \
             ({d_posture} vs {d_plain})"
        );
    }
}

/// A circle of radius 5 cm in the x-y plane with a slow turn about z, sampled every `dt` for
/// `T` seconds, starting at the pose of `q0`.
fn circle(model: &Model, q0: &[f64], dt: f64, t_end: f64) -> Vec<Transform> {
    let mut data = model.data();
    let start = ee_pose(model, &mut data, q0).unwrap();
    let steps = (t_end / dt).round() as usize;
    (0..=steps)
        .map(|k| {
            let t = k as f64 * dt;
            let a = std::f64::consts::TAU * t / t_end;
            let offset = Transform::from_xyz(0.05 * (a.cos() - 1.0), 0.05 * a.sin(), 0.0);
            let turn = Transform::from_xyz_rpy([0.0; 3], [0.0, 0.0, 0.3 * a.sin()]);
            offset * start * turn
        })
        .collect()
}

#[test]
fn clik_tracks_a_circle() {
    let dt = 1e-3;
    for (name, q0) in [
        ("ur5", vec![0.3, -1.2, 1.4, -1.6, -1.5, 0.2]),
        ("panda", vec![0.1, -0.3, 0.2, -2.0, 0.1, 1.8, 0.6]),
    ] {
        let model = builtin(name).unwrap();
        let mut data = model.data();
        let poses = circle(&model, &q0, dt, 2.0);
        let report = clik(
            &model,
            &mut data,
            &q0,
            &poses,
            None,
            dt,
            &ClikSettings::default(),
        )
        .unwrap();
        assert_eq!(report.q.len(), poses.len());
        // Feed-forward from finite differences plus K = 50/s feedback: the Euler step's
        // O(Δt²·ẍ) per-sample error stays below 1e-5 m / 1e-4 rad on this 5 cm circle.
        assert!(
            report.max_position_error() < 1e-5 && report.max_rotation_error() < 1e-4,
            "{name} pseudo-inverse: {} m, {} rad",
            report.max_position_error(),
            report.max_rotation_error()
        );
        // The transpose law has no feed-forward: a lag proportional to the speed over K.
        let transpose = ClikSettings {
            variant: ClikVariant::Transpose,
            gain: [500.0; 6],
            ..ClikSettings::default()
        };
        let t = clik(&model, &mut data, &q0, &poses, None, dt, &transpose).unwrap();
        assert!(
            t.max_position_error() < 2e-2 && t.max_rotation_error() < 5e-2,
            "{name} transpose: {} m, {} rad",
            t.max_position_error(),
            t.max_rotation_error()
        );
        assert!(t.max_position_error() > report.max_position_error());
        for q in report.q.iter().chain(&t.q) {
            assert!(model.limit_violations(q.as_slice()).is_empty());
        }
    }
}

#[test]
fn clik_rejects_an_unstable_gain_and_bad_input() {
    let model = builtin("ur5").unwrap();
    let mut data = model.data();
    let q0 = [0.3, -1.2, 1.4, -1.6, -1.5, 0.2];
    let poses = circle(&model, &q0, 1e-2, 0.1);
    let unstable = ClikSettings {
        gain: [250.0; 6],
        ..ClikSettings::default()
    };
    assert!(clik(&model, &mut data, &q0, &poses, None, 1e-2, &unstable).is_err());
    assert!(clik(
        &model,
        &mut data,
        &q0[..5],
        &poses,
        None,
        1e-2,
        &ClikSettings::default()
    )
    .is_err());
    assert!(clik(
        &model,
        &mut data,
        &q0,
        &[],
        None,
        1e-2,
        &ClikSettings::default()
    )
    .is_err());
}

#[test]
fn error_weights_k_are_honoured() {
    // K = diag(weights) in every method (the course's K of the transpose method): weighted
    // problems converge to the same tolerances; all-zero weights are rejected.
    let model = builtin("ur5").unwrap();
    let (lo, hi) = limits(&model);
    let mut data = model.data();
    let mut r = rng(31);
    for (method, weights) in [
        (Method::Dls, [1.0, 1.0, 1.0, 0.1, 0.1, 0.1]),
        (Method::Newton, [4.0, 4.0, 4.0, 1.0, 1.0, 1.0]),
        (Method::Transpose, [10.0, 10.0, 10.0, 1.0, 1.0, 1.0]),
    ] {
        let mut s = settings(method, 20);
        s.numeric.weights = weights;
        if method == Method::Transpose {
            s.numeric.position_tolerance = 1e-6;
            s.numeric.rotation_tolerance = 1e-6;
        }
        let mut solver = IkSolver::new(&model, s).unwrap();
        for c in 0..5 {
            let q = random_in_limits(&mut r, &lo, &hi);
            let target = ee_pose(&model, &mut data, q.as_slice()).unwrap();
            let seed: Vec<f64> = q.iter().map(|v| v + 0.03).collect();
            let report = solver.solve(&target, Some(&seed)).unwrap();
            let what = format!("{method} {weights:?} case {c}");
            assert_eq!(report.status, IkStatus::Converged, "{what}");
            check_converged(&model, &solver, &target, &what);
        }
    }
    let mut bad = settings(Method::Dls, 1);
    bad.numeric.weights = [0.0; 6];
    assert!(IkSolver::new(&model, bad).is_err());
}

#[test]
fn clik_null_space_term_keeps_tracking() {
    // q̇₀ = k₀·∇w toward a preferred posture on the redundant Panda: the task is still tracked,
    // and the posture ends nearer the preferred one than without the term.
    let dt = 1e-3;
    let model = builtin("panda").unwrap();
    let mut data = model.data();
    let q0 = vec![0.1, -0.3, 0.2, -2.0, 0.1, 1.8, 0.6];
    let preferred = DVector::from_vec(vec![0.6, -0.1, -0.3, -1.8, 0.4, 1.6, 0.2]);
    let poses = circle(&model, &q0, dt, 2.0);
    let plain = clik(
        &model,
        &mut data,
        &q0,
        &poses,
        None,
        dt,
        &ClikSettings::default(),
    )
    .unwrap();
    let with_goal = ClikSettings {
        secondary: Some(SecondaryGoal {
            gain: 5.0,
            ..SecondaryGoal::posture(preferred.clone())
        }),
        ..ClikSettings::default()
    };
    let goal = clik(&model, &mut data, &q0, &poses, None, dt, &with_goal).unwrap();
    assert!(
        goal.max_position_error() < 1e-5 && goal.max_rotation_error() < 1e-4,
        "{} m, {} rad",
        goal.max_position_error(),
        goal.max_rotation_error()
    );
    let last = |r: &arkad::ik::ClikReport| (r.q.last().unwrap() - &preferred).norm();
    // Only the null-space part of the distance can shrink (here about 0.12 rad of 0.87).
    assert!(
        last(&goal) < last(&plain) - 0.05,
        "{} vs {}",
        last(&goal),
        last(&plain)
    );
}

/// The default settings, with the budget's defaults (no clock), run over `targets` from the
/// middle of the limits: the bits of every returned q and the statuses.
fn default_answers(model: &Model, targets: &[Transform]) -> Vec<(IkStatus, Vec<u64>)> {
    let mut solver = IkSolver::new(model, IkSettings::default()).unwrap();
    targets
        .iter()
        .map(|t| {
            let report = solver.solve(t, None).unwrap();
            (
                report.status,
                solver.q().iter().map(|v| v.to_bits()).collect(),
            )
        })
        .collect()
}

#[test]
fn default_budget_gives_the_same_answer_under_load() {
    // Targets that need restarts (poses of random configurations, far from the middle of the
    // limits) and some no restart reaches: with the default budget — attempts and iterations,
    // no wall clock — the answers are bit-identical repeated, from a fresh solver, and with a
    // thread spinning on the other core.
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    assert_eq!(IkSettings::default().budget.max_time, None);
    let model = builtin("panda").unwrap();
    let mut data = model.data();
    let (lo, hi) = limits(&model);
    let mut r = rng(19);
    let mut targets: Vec<Transform> = (0..40)
        .map(|_| {
            let q = random_in_limits(&mut r, &lo, &hi);
            ee_pose(&model, &mut data, q.as_slice()).unwrap()
        })
        .collect();
    targets.push(Transform::from_xyz_rpy([0.0, 0.0, 0.2], [0.0, 0.0, 0.0]));
    targets.push(Transform::from_xyz_rpy([0.5, 0.5, 0.9], [3.0, 0.0, 0.0]));
    let quiet = default_answers(&model, &targets);
    assert_eq!(quiet, default_answers(&model, &targets));
    let stop = Arc::new(AtomicBool::new(false));
    let spinner = {
        let stop = Arc::clone(&stop);
        std::thread::spawn(move || {
            let mut x = 0u64;
            while !stop.load(Ordering::Relaxed) {
                x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
            }
            x
        })
    };
    let loaded = default_answers(&model, &targets);
    stop.store(true, Ordering::Relaxed);
    spinner.join().unwrap();
    assert_eq!(quiet, loaded, "the answers changed under load");
    let converged = quiet.iter().filter(|(s, _)| s.is_converged()).count();
    assert!(
        converged >= 40,
        "{converged} of {} converged",
        targets.len()
    );
}

/// Targets of the tail checks, as `arkad bench --ik-targets` draws them: from
/// `ARKAD_IK_TAIL_TARGETS` (default 1000; the bench uses 10 000).
fn tail_targets() -> usize {
    std::env::var("ARKAD_IK_TAIL_TARGETS")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(1000)
}

#[test]
fn stall_steps_only_shorten_an_attempt() {
    // The creeping test stops an attempt, it never changes its path: an attempt that converges
    // with it converges without it to the same bits in as many iterations, and the attempts it
    // stops end sooner (issue 19: failing attempts are the tail's cost).
    let model = builtin("panda").unwrap();
    let mut data = model.data();
    let seed: Vec<f64> = model.neutral().iter().copied().collect();
    let with = NumericSettings::default();
    assert_eq!(with.stall_steps, 2);
    let without = NumericSettings {
        stall_steps: 0,
        ..with.clone()
    };
    let mut a = NumericSolver::new(&model, &with).unwrap();
    let mut b = NumericSolver::new(&model, &without).unwrap();
    let (mut failed_with, mut failed_without, mut failures) = (0, 0, 0);
    for q in model.random_configurations(200, 3) {
        let target = ee_pose(&model, &mut data, &q).unwrap();
        let ra = a.run(&model, &mut data, &with, &target, &seed);
        let rb = b.run(&model, &mut data, &without, &target, &seed);
        if ra.converged {
            assert!(rb.converged);
            assert_eq!(ra.iterations, rb.iterations);
            assert!(a
                .q()
                .iter()
                .zip(b.q().iter())
                .all(|(x, y)| x.to_bits() == y.to_bits()));
        } else if !rb.converged {
            assert!(ra.iterations <= rb.iterations);
            failed_with += ra.iterations;
            failed_without += rb.iterations;
            failures += 1;
        }
    }
    assert!(failures >= 20, "{failures} failing attempts");
    assert!(
        (failed_with as f64) < 0.75 * failed_without as f64,
        "{failed_with} vs {failed_without} iterations in {failures} failing attempts"
    );
}

#[test]
fn the_tail_of_numeric_ik_in_iterations() {
    // The issue-19 protocol of `arkad bench` (targets from `random_configurations(n, 3)`,
    // solved with the defaults from the middle of the limits), counted in iterations, which
    // do not depend on the machine: every target solved, and bounds on the p99 and the worst
    // case about 25 % above the counts measured on 10 000 targets (panda p99 63 / max 431,
    // ur5 91 / 598, iiwa 27 / 108).
    let n = tail_targets();
    for (robot, p99_bound, max_bound) in [("panda", 80, 550), ("ur5", 115, 750), ("iiwa", 35, 140)]
    {
        let model = builtin(robot).unwrap();
        let mut data = model.data();
        let mut solver = IkSolver::new(&model, IkSettings::with_method(Method::Dls)).unwrap();
        let seed: Vec<f64> = model.neutral().iter().copied().collect();
        let mut iterations = Vec::with_capacity(n);
        for q in model.random_configurations(n, 3) {
            let target = ee_pose(&model, &mut data, &q).unwrap();
            let report = solver.solve(&target, Some(&seed)).unwrap();
            assert_eq!(report.status, IkStatus::Converged, "{robot}: q = {q:?}");
            check_converged(&model, &solver, &target, robot);
            iterations.push(report.iterations);
        }
        iterations.sort_unstable();
        let p99 = iterations[(n * 99 / 100).min(n - 1)];
        let max = iterations[n - 1];
        assert!(
            p99 <= p99_bound && max <= max_bound,
            "{robot}: p99 {p99} (bound {p99_bound}), max {max} (bound {max_bound}) iterations"
        );
    }
}
