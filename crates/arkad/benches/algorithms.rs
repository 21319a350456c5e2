//! Criterion benchmarks of the hot paths, per algorithm and robot, over a pool of random
//! configurations within the joint limits (the method of `../shared/peers`).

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
/// [−1, 1] (the method of `../shared/peers`).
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

criterion_group!(benches, fk, jacobian, dynamics);
criterion_main!(benches);
