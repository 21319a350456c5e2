//! One batched kernel over N configurations, for instruction counts under callgrind (the
//! batched counterpart of `kernel_calls`).
//!
//! ```text
//! cargo build --release -p arkad --example batch_calls
//! valgrind --tool=callgrind target/release/examples/batch_calls panda fk 20000
//! ```
//!
//! `batch_calls ROBOT KEY N [ISA]`: ROBOT a built-in robot, KEY one of `fk`, `jacobian`,
//! `rnea`, `crba`, `aba` (the batched keys of `arkad bench`, rigid-body dynamics), N the
//! number of configurations, computed in calls of 100 as `arkad bench` does; ISA `portable`,
//! `avx2` or `avx512` (default: the best this machine has). The configurations cycle over a
//! seeded pool of 1,000 states, drawn as `kernel_calls` draws them. Instructions per
//! configuration are the difference of the totals of two runs with different N divided by the
//! difference of N. It prints a checksum of the results and exits 2 on bad arguments.

use std::hint::black_box;

use arkad::batch::{self, BatchData, Isa};
use arkad::dynamics::DynamicsOptions;
use arkad::kinematics::ReferenceFrame;
use arkad::model::robots;
use rand::{Rng, SeedableRng};

/// States in the pool the calls cycle over.
const POOL: usize = 1000;
/// Configurations per call.
const GROUP: usize = 100;

fn fail(why: &str) -> ! {
    eprintln!("{why}");
    std::process::exit(2);
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(robot), Some(key), Some(n)) = (args.first(), args.get(1), args.get(2)) else {
        fail("usage: batch_calls ROBOT KEY N [ISA]");
    };
    let n: usize = n
        .parse()
        .unwrap_or_else(|_| fail(&format!("N must be a count, got '{n}'")));
    let model = robots::builtin(robot).unwrap_or_else(|e| fail(&e.to_string()));
    let isa = match args.get(3).map(String::as_str) {
        None => Isa::detect(),
        Some("portable") => Isa::Portable,
        Some("avx2") => Isa::Avx2,
        Some("avx512") => Isa::Avx512,
        Some(other) => fail(&format!("unknown ISA '{other}' (portable, avx2, avx512)")),
    };
    let mut b = BatchData::with_isa(&model, isa).unwrap_or_else(|e| fail(&e.to_string()));
    b.reserve_all();
    let nq = model.nq();
    let q: Vec<f64> = model.random_configurations(POOL, 1).concat();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let mut unit = || -> Vec<f64> {
        (0..POOL * nq)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect()
    };
    let (qd, third) = (unit(), unit());
    let width = match key.as_str() {
        "fk" => 16,
        "jacobian" => 6 * nq,
        "crba" => nq * nq,
        "rnea" | "aba" => nq,
        _ => fail(&format!(
            "unknown key '{key}' (fk, jacobian, rnea, crba, aba)"
        )),
    };
    let mut out = vec![0.0; GROUP * width];
    let r = DynamicsOptions::RIGID;
    let mut sum = 0.0;
    let mut done = 0;
    while done < n {
        let first = done % (POOL / GROUP * GROUP);
        let m = GROUP.min(n - done);
        let rows = first * nq..(first + m) * nq;
        let (q, qd, third) = (black_box(&q[rows.clone()]), &qd[rows.clone()], &third[rows]);
        let o = &mut out[..m * width];
        match key.as_str() {
            "fk" => batch::fk(&model, &mut b, q, o),
            "jacobian" => batch::jacobian(&model, &mut b, q, ReferenceFrame::LocalWorldAligned, o),
            "rnea" => batch::rnea(&model, &mut b, [q, qd, third], &r, o),
            "crba" => batch::crba(&model, &mut b, q, &r, o),
            _ => batch::aba(&model, &mut b, [q, qd, third], &r, o),
        }
        .expect("the pool's states are valid");
        sum += black_box(o)[0];
        done += m;
    }
    println!(
        "{robot} {key} {n} configurations on {}, checksum {sum:e}",
        isa.name()
    );
}
