//! The algebraic IK solve, called N times in a loop, for instruction counts under callgrind.
//!
//! ```text
//! cargo build --release -p arkad --example algebraic_calls
//! valgrind --tool=callgrind target/release/examples/algebraic_calls 200
//! ```
//!
//! `algebraic_calls N`: N solves on `manocha-canny`, cycling over 200 targets (the forward
//! kinematics of seeded configurations uniform within the joint limits). Instructions per
//! solve are the difference of the totals of two runs with different N divided by the
//! difference of N, which removes loading and setup. It prints the number of solutions found,
//! so the solves cannot be optimised away, and exits 2 on a bad argument.

use std::hint::black_box;

use arkad::ik::algebraic::{AlgebraicSolutions, AlgebraicSolver};
use arkad::kinematics::ee_pose;
use arkad::model::robots;

/// Targets the solves cycle over.
const POOL: usize = 200;

fn main() {
    let arg = std::env::args().nth(1).unwrap_or_default();
    let Ok(n) = arg.parse::<usize>() else {
        eprintln!("usage: algebraic_calls N");
        std::process::exit(2);
    };
    let model = robots::builtin("manocha-canny").expect("built-in");
    let mut data = model.data();
    let targets: Vec<_> = model
        .random_configurations(POOL, 1)
        .iter()
        .map(|q| ee_pose(&model, &mut data, q).expect("valid configuration"))
        .collect();
    let solver = AlgebraicSolver::new(&model).expect("a 6R arm");
    let mut out = AlgebraicSolutions::new();
    let seed = [0.0; 6];
    let mut found = 0;
    for k in 0..n {
        solver
            .solve(
                &model,
                &mut data,
                black_box(&targets[k % POOL]),
                &seed,
                &mut out,
            )
            .expect("valid targets");
        found += black_box(&out).len();
    }
    println!("{found} solutions in {n} solves");
}
