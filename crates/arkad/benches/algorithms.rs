//! Criterion benchmarks of the hot paths, per algorithm and robot, over a pool of random
//! configurations within the joint limits (the method of `tests/data/peers/README.md`).

use arkad::kinematics::forward_kinematics;
use arkad::model::robots::builtin;
use arkad::Model;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use std::hint::black_box;

const ROBOTS: [&str; 4] = ["panda", "ur5", "iiwa", "puma560"];

fn pool(model: &Model) -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let (lo, hi) = model.position_limits();
    (0..1000)
        .map(|_| {
            (0..model.nq())
                .map(|k| rng.random_range(lo[k]..hi[k]))
                .collect()
        })
        .collect()
}

fn fk(c: &mut Criterion) {
    let mut group = c.benchmark_group("fk");
    for name in ROBOTS {
        let model = builtin(name).unwrap();
        let mut data = model.data();
        let qs = pool(&model);
        let mut i = 0;
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                i = (i + 1) % qs.len();
                forward_kinematics(&model, &mut data, black_box(&qs[i])).unwrap();
                black_box(&data.world_from_joint);
            })
        });
    }
    group.finish();
}

/// End-effector Jacobian (world-aligned) from q, forward kinematics included; and J with J̇
/// from (q, q̇).
fn jacobian(c: &mut Criterion) {
    use arkad::kinematics::{compute_ee_jacobian, compute_ee_jacobian_dot};
    for (name, with_dot) in [("jacobian", false), ("jacobian_dot", true)] {
        let mut group = c.benchmark_group(name);
        for robot in ROBOTS {
            let model = builtin(robot).unwrap();
            let mut data = model.data();
            let qs = pool(&model);
            let qd: Vec<f64> = (0..model.nq())
                .map(|k| (0.7 * k as f64 + 0.3).sin())
                .collect();
            let mut i = 0;
            group.bench_function(BenchmarkId::from_parameter(robot), |b| {
                b.iter(|| {
                    i = (i + 1) % qs.len();
                    let q = black_box(&qs[i]);
                    if with_dot {
                        black_box(compute_ee_jacobian_dot(&model, &mut data, q, &qd).unwrap());
                    } else {
                        black_box(compute_ee_jacobian(&model, &mut data, q).unwrap());
                    }
                })
            });
        }
        group.finish();
    }
}

/// A pool of dynamics states `(q, q̇, q̈, τ)`: q within the limits, the rest uniform in
/// [−1, 1] (the method of `tests/data/peers/README.md`).
fn states(model: &Model) -> Vec<[Vec<f64>; 4]> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let n = model.nq();
    pool(model)
        .into_iter()
        .map(|q| {
            let mut unit = || (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
            [q, unit(), unit(), unit()]
        })
        .collect()
}

/// A dynamics call on one pool state.
type DynamicsCase = (&'static str, fn(&Model, &mut arkad::Data, &[Vec<f64>; 4]));

/// The dynamics algorithms on the rigid-body model (what Pinocchio computes): RNEA, g(q),
/// h(q, q̇), CRBA (the full symmetric M; Pinocchio's `crba` fills the upper triangle only),
/// C(q, q̇), ABA, M⁻¹ and the analytic derivatives.
fn dynamics(c: &mut Criterion) {
    use arkad::dynamics::*;
    const R: DynamicsOptions = DynamicsOptions::RIGID;
    let cases: [DynamicsCase; 9] = [
        ("rnea", |m, d, [q, qd, qdd, _]| {
            black_box(rnea(m, d, q, qd, qdd, &R).unwrap());
        }),
        ("gravity", |m, d, [q, ..]| {
            black_box(gravity(m, d, q).unwrap());
        }),
        ("nle", |m, d, [q, qd, ..]| {
            black_box(nonlinear_effects(m, d, q, qd).unwrap());
        }),
        ("crba", |m, d, [q, ..]| {
            black_box(crba(m, d, q, &R).unwrap());
        }),
        ("coriolis", |m, d, [q, qd, ..]| {
            black_box(coriolis(m, d, q, qd).unwrap());
        }),
        ("aba", |m, d, [q, qd, _, tau]| {
            black_box(aba(m, d, q, qd, tau, &R).unwrap());
        }),
        ("minv", |m, d, [q, ..]| {
            black_box(minv(m, d, q, &R).unwrap());
        }),
        ("rnea_derivatives", |m, d, [q, qd, qdd, _]| {
            black_box(rnea_derivatives(m, d, q, qd, qdd, &R).unwrap().dtau_dq);
        }),
        ("aba_derivatives", |m, d, [q, qd, _, tau]| {
            black_box(aba_derivatives(m, d, q, qd, tau, &R).unwrap().dqdd_dq);
        }),
    ];
    for (name, f) in cases {
        let mut group = c.benchmark_group(name);
        for robot in ROBOTS {
            let model = builtin(robot).unwrap();
            let mut data = model.data();
            let xs = states(&model);
            let mut i = 0;
            group.bench_function(BenchmarkId::from_parameter(robot), |b| {
                b.iter(|| {
                    i = (i + 1) % xs.len();
                    f(&model, &mut data, black_box(&xs[i]));
                })
            });
        }
        group.finish();
    }
}

/// IK: damped least squares from the middle of the limits to the poses of the pool (limits
/// enforced, default 5 ms budget); every analytic solution with residuals; and the OPW closed
/// form alone on the KUKA KR6 R700 sixx parameters (rs-opw-kinematics' benchmark robot).
fn ik(c: &mut Criterion) {
    use arkad::ik::analytic::opw::{OpwParameters, OpwSolver};
    use arkad::ik::{AnalyticSolutions, AnalyticSolver, IkSettings, IkSolver};
    use arkad::kinematics::ee_pose;
    use arkad::spatial::Transform;
    let targets = |model: &Model| -> Vec<Transform> {
        let mut data = model.data();
        pool(model)
            .iter()
            .map(|q| ee_pose(model, &mut data, q).unwrap())
            .collect()
    };
    let mut group = c.benchmark_group("ik_dls");
    for name in ["panda", "ur5", "iiwa"] {
        let model = builtin(name).unwrap();
        let poses = targets(&model);
        let seed: Vec<f64> = model.neutral().iter().copied().collect();
        let mut solver =
            IkSolver::new(&model, IkSettings::with_method(arkad::ik::Method::Dls)).unwrap();
        let mut i = 0;
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                i = (i + 1) % poses.len();
                black_box(solver.solve(black_box(&poses[i]), Some(&seed)).unwrap());
            })
        });
    }
    group.finish();
    let mut group = c.benchmark_group("ik_analytic");
    for name in ["puma560", "kr5", "ur5"] {
        let model = builtin(name).unwrap();
        let poses = targets(&model);
        let solver = AnalyticSolver::detect(&model).unwrap();
        let mut data = model.data();
        let mut out = AnalyticSolutions::new(6);
        let mut i = 0;
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                i = (i + 1) % poses.len();
                solver
                    .solve(&model, &mut data, black_box(&poses[i]), &[0.0; 6], &mut out)
                    .unwrap();
                black_box(&out);
            })
        });
    }
    group.finish();
    let mut group = c.benchmark_group("ik_algebraic");
    let model = builtin("manocha-canny").unwrap();
    let poses = targets(&model);
    let solver = arkad::ik::algebraic::AlgebraicSolver::new(&model).unwrap();
    let mut data = model.data();
    let mut out = arkad::ik::algebraic::AlgebraicSolutions::new();
    let mut i = 0;
    group.bench_function(BenchmarkId::from_parameter("manocha-canny"), |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            solver
                .solve(&model, &mut data, black_box(&poses[i]), &[0.0; 6], &mut out)
                .unwrap();
            black_box(&out);
        })
    });
    group.finish();
    let opw = OpwSolver::new(
        OpwParameters::kuka_kr6_r700_sixx(),
        Transform::identity(),
        Transform::identity(),
    )
    .unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let poses: Vec<Transform> = (0..1000)
        .map(|_| {
            let q: [f64; 6] = std::array::from_fn(|_| rng.random_range(-2.5..2.5));
            opw.forward(&q)
        })
        .collect();
    let mut out = AnalyticSolutions::new(6);
    let mut i = 0;
    c.bench_function("ik_opw_raw/kr6_r700_sixx", |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            opw.inverse(black_box(&poses[i]), &[0.0; 6], &mut out)
                .unwrap();
            black_box(&out);
        })
    });
}

/// 7-joint trajectory cases of `tests/data/peers/README.md` (`v_max ∈ [0.5, 3]`, `a_max ∈ [1, 5]`,
/// `j_max ∈ [2, 20]`, positions in `[−3, 3]`, `|v| ≤ 0.8 v_max`, `|a| ≤ 0.8 a_max`), kept when
/// both arkad and Ruckig accept them.
fn otg_cases(rest: bool) -> Vec<arkad::trajectory::otg::OtgInput> {
    use arkad::trajectory::otg::OtgInput;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut out = Vec::new();
    while out.len() < 1000 {
        let mut inp = OtgInput::default();
        for _ in 0..7 {
            let (vm, am, jm) = (
                rng.random_range(0.5..3.0),
                rng.random_range(1.0..5.0),
                rng.random_range(2.0..20.0),
            );
            inp.max_velocity.push(vm);
            inp.max_acceleration.push(am);
            inp.max_jerk.push(jm);
            for s in [&mut inp.current, &mut inp.target] {
                let f: f64 = if rest { 0.0 } else { 1.0 };
                s.position.push(rng.random_range(-3.0..3.0));
                s.velocity.push(f * rng.random_range(-0.8..0.8) * vm);
                s.acceleration.push(f * rng.random_range(-0.8..0.8) * am);
            }
        }
        if inp.validate().is_ok() && ruckig_input(&inp).1 {
            out.push(inp);
        }
    }
    out
}

fn ruckig_input(
    inp: &arkad::trajectory::otg::OtgInput,
) -> (rsruckig::prelude::InputParameter<7>, bool) {
    use rsruckig::prelude::*;
    let mut r = InputParameter::new(None);
    for k in 0..7 {
        r.current_position[k] = inp.current.position[k];
        r.current_velocity[k] = inp.current.velocity[k];
        r.current_acceleration[k] = inp.current.acceleration[k];
        r.target_position[k] = inp.target.position[k];
        r.target_velocity[k] = inp.target.velocity[k];
        r.target_acceleration[k] = inp.target.acceleration[k];
        r.max_velocity[k] = inp.max_velocity[k];
        r.max_acceleration[k] = inp.max_acceleration[k];
        r.max_jerk[k] = inp.max_jerk[k];
    }
    let otg = Ruckig::<7, IgnoreErrorHandler>::new(None, 0.001);
    let ok = otg.validate_input(&r, false, true).is_ok();
    (r, ok)
}

/// Time-optimal jerk-limited motion of 7 joints: arkad's generator and rsruckig (the Rust
/// port of Ruckig) on the same cases; and synchronised double-S laws rest to rest.
fn trajectory(c: &mut Criterion) {
    use arkad::trajectory::otg::{Otg, OtgTrajectory};
    use arkad::trajectory::Limits;
    use arkad::trajectory::Move;
    use arkad::trajectory::{synchronise, LawKind, SyncOptions};
    use rsruckig::prelude::*;
    let mut group = c.benchmark_group("trajectory");
    for (rest, label) in [(false, "state_to_state"), (true, "rest_to_rest")] {
        let cases = otg_cases(rest);
        let mut otg = Otg::new(7);
        let mut traj = OtgTrajectory::new(7);
        let mut i = 0;
        group.bench_function(BenchmarkId::new("otg_7dof", label), |b| {
            b.iter(|| {
                i = (i + 1) % cases.len();
                black_box(otg.calculate(black_box(&cases[i]), &mut traj).unwrap())
            })
        });
        let inputs: Vec<_> = cases.iter().map(|c| ruckig_input(c).0).collect();
        let mut ruckig = Ruckig::<7, IgnoreErrorHandler>::new(None, 0.001);
        let mut rtraj = Trajectory::new(None);
        let mut i = 0;
        group.bench_function(BenchmarkId::new("rsruckig_7dof", label), |b| {
            b.iter(|| {
                i = (i + 1) % inputs.len();
                black_box(ruckig.calculate(black_box(&inputs[i]), &mut rtraj).unwrap())
            })
        });
    }
    let cases: Vec<(Vec<Move>, Vec<Limits>)> = otg_cases(true)
        .iter()
        .map(|c| {
            (
                (0..7)
                    .map(|k| Move::rest(c.current.position[k], c.target.position[k]))
                    .collect(),
                (0..7)
                    .map(|k| Limits::new(c.max_velocity[k], c.max_acceleration[k], c.max_jerk[k]))
                    .collect(),
            )
        })
        .collect();
    let mut i = 0;
    group.bench_function(
        BenchmarkId::new("double_s_sync_7dof", "rest_to_rest"),
        |b| {
            b.iter(|| {
                i = (i + 1) % cases.len();
                let (m, l) = &cases[i];
                black_box(synchronise(LawKind::DoubleS, m, l, SyncOptions::default()).unwrap())
            })
        },
    );
    group.finish();
}

/// Kinematic calibration of the Puma: the identification Jacobian of one pose, and a whole
/// Levenberg-Marquardt calibration from 60 simulated poses.
fn calibration(c: &mut Criterion) {
    use arkad::calibration::{
        calibrate, identification_jacobian, CalibrationModel, CalibrationSettings, MeasurementKind,
    };
    use arkad::calibration::{random_configurations, random_errors, simulate_measurements};
    let model = builtin("puma560").unwrap();
    let cal = CalibrationModel::new(&model).unwrap();
    let truth = random_errors(&cal, 1e-3, 0.1f64.to_radians(), 2);
    let qs = random_configurations(&model, 60, 1);
    let data =
        simulate_measurements(&cal, &truth, &qs, MeasurementKind::Pose, 5e-5, 1e-4, 3).unwrap();
    let mut group = c.benchmark_group("calibration");
    let mut i = 0;
    group.bench_function("identification_jacobian/puma560", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            black_box(
                identification_jacobian(&cal, &truth, black_box(&qs[i]), MeasurementKind::Pose)
                    .unwrap(),
            );
        })
    });
    let settings = CalibrationSettings::default();
    group.bench_function("calibrate_60_poses/puma560", |b| {
        b.iter(|| {
            black_box(calibrate(
                &cal,
                black_box(&data),
                MeasurementKind::Pose,
                &settings,
            ))
        })
    });
    group.finish();
}

/// Time-optimal path parameterisation (TOPP-RA) of a 7-joint panda path, N = 100 grid
/// intervals, under joint velocity, acceleration and torque limits (60 % of the rated
/// torques, so that they bind); the `topp` key of `arkad bench`.
fn topp(c: &mut Criterion) {
    use arkad::dynamics::DynamicsOptions;
    use arkad::trajectory::topp::{topp, JointPath, ToppConstraints, ToppSettings, ToppWorkspace};
    let model = builtin("panda").unwrap();
    let mut data = model.data();
    let waypoints: Vec<Vec<f64>> = pool(&model).into_iter().take(5).collect();
    let path = JointPath::through_waypoints(&waypoints, None).unwrap();
    let mut cons = ToppConstraints::from_model(&model, DynamicsOptions::RIGID, 0.6).unwrap();
    cons.acceleration = Some(vec![15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]);
    let settings = ToppSettings::default();
    let mut ws = ToppWorkspace::new(&model, settings.intervals);
    c.bench_function("topp/panda_n100_torque", |b| {
        b.iter(|| black_box(topp(&model, &mut data, &path, &cons, &settings, &mut ws).unwrap()))
    });
}

criterion_group!(
    benches,
    fk,
    jacobian,
    dynamics,
    ik,
    trajectory,
    calibration,
    topp
);
criterion_main!(benches);
