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

criterion_group!(benches, fk, jacobian);
criterion_main!(benches);
