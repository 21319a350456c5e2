//! The benchmarks behind `arkad bench` and the timing section of `arkad report`: one timer and
//! the timed cases of each robot kind. Nothing here prints; the command and the report do.
//!
//! Method (the one `tests/data/peers/README.md` uses for its peer figures): a seeded pool of random inputs,
//! a warm-up, then `reps` timed loops of `iters` calls cycling through the pool; the figure is
//! the median loop's time per call.

use std::hint::black_box;
use std::time::Instant;

pub mod batch;
pub mod collision;
pub mod dynamics;
pub mod ik;
pub mod otg;
pub mod parallel;
pub mod regressor;
pub mod serial;
pub mod topp;
pub mod trajectory;

/// Median ns per call of `f` over `pool`: `warmup` calls, then `reps` timed loops of `iters`
/// calls cycling through the pool. Shared by the serial, parallel and trajectory benches.
pub fn median_ns<T>(
    warmup: usize,
    iters: usize,
    reps: usize,
    pool: &[T],
    mut f: impl FnMut(&T),
) -> f64 {
    for x in pool.iter().cycle().take(iters.min(warmup)) {
        f(black_box(x));
    }
    let mut loops: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let start = Instant::now();
            for x in pool.iter().cycle().take(iters) {
                f(black_box(x));
            }
            start.elapsed().as_nanos() as f64 / iters as f64
        })
        .collect();
    loops.sort_by(f64::total_cmp);
    loops[loops.len() / 2]
}
