//! One single-call kernel, called N times in a loop, for instruction counts under callgrind.
//!
//! ```text
//! cargo build --release -p arkad --example kernel_calls
//! valgrind --tool=callgrind target/release/examples/kernel_calls panda fk 20000
//! ```
//!
//! `kernel_calls ROBOT KEY N`: ROBOT a built-in robot, KEY one of the single-call keys of
//! `arkad bench` (fk, jacobian, rnea, nle, gravity, crba, aba, minv; the rigid-body dynamics,
//! as Pinocchio computes), N the number of calls. The calls cycle over a seeded pool of 1,000
//! states — q uniform within the joint limits, q̇, q̈, τ uniform in [−1, 1], the inputs of
//! Pinocchio's peer harness. Instructions per call are the difference of the totals of two
//! runs with different N divided by the difference of N, which removes loading and setup.
//! It prints a checksum of the results, so the calls cannot be optimised away, and exits 2 on
//! bad arguments.

use std::hint::black_box;

use arkad::dynamics::{aba, crba, gravity, minv, nonlinear_effects, rnea, DynamicsOptions};
use arkad::kinematics::{compute_ee_jacobian, forward_kinematics};
use arkad::model::robots;
use rand::{Rng, SeedableRng};

/// States in the pool the calls cycle over.
const POOL: usize = 1000;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(robot), Some(key), Some(n)) = (args.first(), args.get(1), args.get(2)) else {
        eprintln!("usage: kernel_calls ROBOT KEY N");
        std::process::exit(2);
    };
    let Ok(n) = n.parse::<usize>() else {
        eprintln!("N must be a count, got '{n}'");
        std::process::exit(2);
    };
    let model = match robots::builtin(robot) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let nq = model.nq();
    let qs = model.random_configurations(POOL, 1);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let mut unit = || -> Vec<f64> { (0..nq).map(|_| rng.random_range(-1.0..1.0)).collect() };
    let states: Vec<[Vec<f64>; 3]> = (0..POOL).map(|_| [unit(), unit(), unit()]).collect();
    let mut data = model.data();
    data.reserve_all();
    let r = DynamicsOptions::RIGID;
    let mut sum = 0.0;
    for k in 0..n {
        let (q, [qd, qdd, tau]) = (black_box(&qs[k % POOL]), black_box(&states[k % POOL]));
        sum += match key.as_str() {
            "fk" => forward_kinematics(&model, &mut data, q)
                .map(|_| data.world_from_joint[nq - 1].translation.x),
            "jacobian" => compute_ee_jacobian(&model, &mut data, q).map(|j| j[0]),
            "rnea" => rnea(&model, &mut data, q, qd, qdd, &r).map(|t| t[0]),
            "nle" => nonlinear_effects(&model, &mut data, q, qd).map(|t| t[0]),
            "gravity" => gravity(&model, &mut data, q).map(|t| t[0]),
            "crba" => crba(&model, &mut data, q, &r).map(|m| m[0]),
            "aba" => aba(&model, &mut data, q, qd, tau, &r).map(|a| a[0]),
            "minv" => minv(&model, &mut data, q, &r).map(|m| m[0]),
            _ => {
                eprintln!(
                    "unknown key '{key}' (fk, jacobian, rnea, nle, gravity, crba, aba, minv)"
                );
                std::process::exit(2);
            }
        }
        .expect("the pool's states are valid");
    }
    println!("{robot} {key} {n} calls, checksum {sum:e}");
}
