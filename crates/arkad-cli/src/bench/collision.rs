//! The collision entries of `arkad bench`: `collision_check` (`in_collision`, stopping at the
//! first hit) and `collision_distance` (`distances`, every pair), on a seeded pool of
//! configurations uniform within the joint limits, for a robot with collision geometry.

use arkad::collision::CollisionChecker;
use rand::{Rng, SeedableRng};

use super::median_ns;

/// Configurations in the pool.
const POOL: usize = 256;

/// `(key, what, median ns per call)` of the two entries; `iters` is capped at 20,000 per
/// loop (a call takes microseconds).
pub fn measure(
    checker: &CollisionChecker,
    iters: usize,
    reps: usize,
) -> Vec<(&'static str, &'static str, f64)> {
    let model = checker.model();
    let (lo, hi) = model.position_limits();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20);
    let pool: Vec<Vec<f64>> = (0..POOL)
        .map(|_| {
            (0..model.nq())
                .map(|k| rng.random_range(lo[k]..=hi[k]))
                .collect()
        })
        .collect();
    let iters = iters.min(20_000);
    let mut d = checker.data();
    let check = median_ns(iters / 10, iters, reps, &pool, |q| {
        let _ = std::hint::black_box(checker.in_collision(&mut d, q));
    });
    let distance = median_ns(iters / 10, iters, reps, &pool, |q| {
        let _ = std::hint::black_box(checker.distances(&mut d, q).map(|p| p.len()));
    });
    vec![
        (
            "collision_check",
            "in_collision, self and scene pairs, first hit",
            check,
        ),
        (
            "collision_distance",
            "distances and witness points of every pair",
            distance,
        ),
    ]
}
