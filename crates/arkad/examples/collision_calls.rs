//! One collision query on the panda's exact meshes, called N times in a loop, for instruction
//! counts under callgrind.
//!
//! ```text
//! cargo build --release -p arkad --example collision_calls
//! valgrind --tool=callgrind target/release/examples/collision_calls distances 2000
//! ```
//!
//! `collision_calls KEY N`: KEY `check` (`in_collision`) or `distances`, the queries of
//! `arkad bench`'s `collision_check` and `collision_distance`, on the same robot (the panda of
//! `tests/data/robots`, chain to `panda_hand_tcp`, fingers locked, its SRDF applied) and the
//! same seeded pool of 256 configurations uniform within the joint limits. Instructions per
//! call are the difference of the totals of two runs with different N divided by the
//! difference of N, which removes loading and setup. It prints a checksum of the results, so
//! the calls cannot be optimised away, and exits 2 on bad arguments.

use std::hint::black_box;

use arkad::collision::{CollisionChecker, CollisionOptions};
use arkad::model::robots::{load_with, LoadOptions};
use rand::{Rng, SeedableRng};

/// Configurations in the pool, as `arkad bench`'s.
const POOL: usize = 256;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(key), Some(n)) = (args.first(), args.get(1)) else {
        eprintln!("usage: collision_calls KEY N");
        std::process::exit(2);
    };
    let Ok(n) = n.parse::<usize>() else {
        eprintln!("N must be a count, got '{n}'");
        std::process::exit(2);
    };
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/robots/example-robot-data/robots/panda_description/urdf/panda.urdf"
    );
    let mut options = LoadOptions::default();
    options.ee = Some("panda_hand_tcp".into());
    options.read_meshes = true;
    let model = match load_with(urdf, &options) {
        Ok(loaded) => loaded.model,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let checker = CollisionChecker::new(&model, &CollisionOptions::new())
        .expect("the panda's collision geometry is valid");
    let (lo, hi) = model.position_limits();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20);
    let pool: Vec<Vec<f64>> = (0..POOL)
        .map(|_| {
            (0..model.nq())
                .map(|k| rng.random_range(lo[k]..=hi[k]))
                .collect()
        })
        .collect();
    let mut d = checker.data();
    let mut sum = 0.0;
    for k in 0..n {
        let q = black_box(&pool[k % POOL]);
        sum += match key.as_str() {
            "check" => checker.in_collision(&mut d, q).map(f64::from),
            "distances" => checker
                .distances(&mut d, q)
                .map(|p| p.iter().map(|p| p.distance).sum()),
            _ => {
                eprintln!("unknown key '{key}' (check, distances)");
                std::process::exit(2);
            }
        }
        .expect("the pool's configurations are valid");
    }
    println!("{key} {n} calls, checksum {sum:e}");
}
