//! The `topp` entry of `arkad bench`: the time-optimal parameterisation (TOPP-RA) of 7-joint
//! panda paths, N = 100 grid intervals, under joint velocity, acceleration and torque limits.
//!
//! The pool: `PATHS` paths of 5 waypoints drawn uniformly in the middle 80 % of each joint's
//! range (seeded ChaCha8), `s_k = k/4`; Franka's velocity limits (the model's), its datasheet
//! accelerations `ACCELERATION`, and 60 % of the rated torques, so that the torques bind. The
//! same paths and limits are what `tools/toppra/timing.py` times toppra 0.6.10 on (it reads
//! them from `arkad bench panda --only topp --json`).

use std::hint::black_box;

use arkad::dynamics::DynamicsOptions;
use arkad::model::robots::builtin;
use arkad::trajectory::topp::{topp, JointPath, ToppConstraints, ToppSettings, ToppWorkspace};
use rand::{Rng, SeedableRng};
use serde_json::{json, Value};

use crate::CliError;

/// Paths in the pool.
const PATHS: usize = 20;
/// Waypoints per path.
const WAYPOINTS: usize = 5;
/// Franka Emika panda joint acceleration limits (rad/s², datasheet).
pub const ACCELERATION: [f64; 7] = [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0];
/// Fraction of the rated torques.
pub const TORQUE_SCALE: f64 = 0.6;
/// Grid intervals.
pub const GRID: usize = 100;

/// The waypoints of the pool (one `Vec` of rows per path).
pub fn pool() -> Result<Vec<Vec<Vec<f64>>>, CliError> {
    let model = builtin("panda")?;
    let (lo, hi) = model.position_limits();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    Ok((0..PATHS)
        .map(|_| {
            (0..WAYPOINTS)
                .map(|_| {
                    (0..model.nq())
                        .map(|k| {
                            let (a, b) = (lo[k], hi[k]);
                            let m = 0.1 * (b - a);
                            rng.random_range(a + m..b - m)
                        })
                        .collect()
                })
                .collect()
        })
        .collect())
}

/// Median ns per call over the pool and the JSON that describes the case (limits and
/// waypoints, for the toppra timing script); `iters` is capped at 2,000 per loop (a call
/// takes tens of microseconds).
pub fn measure(iters: usize, reps: usize) -> Result<(f64, Value), CliError> {
    let model = builtin("panda")?;
    let mut data = model.data();
    let pool = pool()?;
    let paths: Vec<JointPath> = pool
        .iter()
        .map(|w| JointPath::through_waypoints(w, None))
        .collect::<Result<_, _>>()?;
    let mut cons = ToppConstraints::from_model(&model, DynamicsOptions::RIGID, TORQUE_SCALE)?;
    cons.acceleration = Some(ACCELERATION.to_vec());
    let settings = ToppSettings {
        intervals: GRID,
        ..ToppSettings::default()
    };
    let mut ws = ToppWorkspace::new(&model, GRID);
    // Every call must succeed as a solve (a status, not an error) for the figure to mean
    // anything: check the pool once before timing it.
    let mut feasible = 0;
    for p in &paths {
        feasible += usize::from(
            topp(&model, &mut data, p, &cons, &settings, &mut ws)?
                .status
                .is_ok(),
        );
    }
    let ns = super::median_ns(200, iters.min(2_000), reps, &paths, |p| {
        let _ = black_box(topp(&model, &mut data, p, &cons, &settings, &mut ws));
    });
    let case = json!({
        "robot": "panda",
        "grid": GRID,
        "vlim": cons.velocity,
        "alim": cons.acceleration,
        "taulim": cons.torque.as_ref().map(|t| &t.limits),
        "feasible": feasible,
        "paths": pool,
    });
    Ok((ns, case))
}
