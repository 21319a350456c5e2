//! The dynamics entries of `arkad bench` and of the report's timing section, on the rigid-body
//! model (what Pinocchio computes), each over a pool of `[q; qd; qdd; tau]` states.

use arkad::dynamics::{
    aba, aba_derivatives, coriolis, crba, gravity, minv, nonlinear_effects, rnea, rnea_derivatives,
    DynamicsOptions,
};
use arkad::{Data, Model};
use rand::{Rng, SeedableRng};

/// One pool entry of the dynamics benchmarks: `[q; qd; qdd; tau]`.
pub fn states(model: &Model, pool: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    pool.iter()
        .map(|q| {
            q.iter()
                .copied()
                .chain((0..3 * model.nq()).map(|_| rng.random_range(-1.0..1.0)))
                .collect()
        })
        .collect()
}

/// A benchmarked call on a `[q; qd; qdd; tau]` entry.
pub type Case = (&'static str, &'static str, fn(&Model, &mut Data, &[f64]));

fn split<'a>(model: &Model, x: &'a [f64]) -> [&'a [f64]; 4] {
    let n = model.nq();
    [&x[..n], &x[n..2 * n], &x[2 * n..3 * n], &x[3 * n..]]
}

const OK: &str = "pool states are valid";

/// The dynamics keys of `arkad bench`.
pub fn cases() -> Vec<Case> {
    const R: DynamicsOptions = DynamicsOptions::RIGID;
    vec![
        (
            "rnea",
            "inverse dynamics, body-frame Newton-Euler",
            |m, d, x| {
                let [q, qd, qdd, _] = split(m, x);
                std::hint::black_box(rnea(m, d, q, qd, qdd, &R).expect(OK));
            },
        ),
        ("nle", "nonlinear effects h = C·qd + g", |m, d, x| {
            let [q, qd, _, _] = split(m, x);
            std::hint::black_box(nonlinear_effects(m, d, q, qd).expect(OK));
        }),
        ("gravity", "gravity torque g(q)", |m, d, x| {
            std::hint::black_box(gravity(m, d, split(m, x)[0]).expect(OK));
        }),
        (
            "crba",
            "joint-space inertia M, full symmetric matrix (Pinocchio's: upper triangle)",
            |m, d, x| {
                std::hint::black_box(crba(m, d, split(m, x)[0], &R).expect(OK));
            },
        ),
        (
            "coriolis",
            "Coriolis matrix C(q, qd), recursive",
            |m, d, x| {
                let [q, qd, _, _] = split(m, x);
                std::hint::black_box(coriolis(m, d, q, qd).expect(OK));
            },
        ),
        ("aba", "forward dynamics, articulated bodies", |m, d, x| {
            let [q, qd, _, tau] = split(m, x);
            std::hint::black_box(aba(m, d, q, qd, tau, &R).expect(OK));
        }),
        (
            "minv",
            "inverse of M, articulated-body recursion",
            |m, d, x| {
                std::hint::black_box(minv(m, d, split(m, x)[0], &R).expect(OK));
            },
        ),
        (
            "rnea_derivatives",
            "dtau/dq, dtau/dqd (and tau, M, C)",
            |m, d, x| {
                let [q, qd, qdd, _] = split(m, x);
                std::hint::black_box(rnea_derivatives(m, d, q, qd, qdd, &R).expect(OK).dtau_dq);
            },
        ),
        (
            "aba_derivatives",
            "dqdd/dq, dqdd/dqd, dqdd/dtau = M⁻¹ (and qdd)",
            |m, d, x| {
                let [q, qd, _, tau] = split(m, x);
                std::hint::black_box(aba_derivatives(m, d, q, qd, tau, &R).expect(OK).dqdd_dq);
            },
        ),
    ]
}
