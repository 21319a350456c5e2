//! Trajectory entries of `arkad bench` (robot-independent): the time-optimal generator on
//! 7 joints, state to state and rest to rest, over the random cases of `tests/data/peers/README.md`
//! (`v_max ∈ [0.5, 3]`, `a_max ∈ [1, 5]`, `j_max ∈ [2, 20]`, positions in `[−3, 3]`,
//! `|v| ≤ 0.8 v_max`, `|a| ≤ 0.8 a_max`, kept when valid), and synchronised 7-joint double-S
//! laws, with the Ruckig C++ figure of the same README where there is one.

use std::hint::black_box;

use arkad::trajectory::otg::{KinematicState, Otg, OtgInput, OtgTrajectory};
use arkad::trajectory::Limits;
use arkad::trajectory::Move;
use arkad::trajectory::{synchronise, LawKind, SyncOptions};
use rand::{Rng, SeedableRng};

const DOF: usize = 7;

fn cases(rest: bool) -> Vec<OtgInput> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut out = Vec::with_capacity(1000);
    while out.len() < 1000 {
        let mut inp = OtgInput {
            current: KinematicState::default(),
            target: KinematicState::default(),
            ..OtgInput::default()
        };
        for _ in 0..DOF {
            let (vm, am, jm) = (
                rng.random_range(0.5..3.0),
                rng.random_range(1.0..5.0),
                rng.random_range(2.0..20.0),
            );
            inp.max_velocity.push(vm);
            inp.max_acceleration.push(am);
            inp.max_jerk.push(jm);
            for s in [&mut inp.current, &mut inp.target] {
                s.position.push(rng.random_range(-3.0..3.0));
                let f: f64 = if rest { 0.0 } else { 1.0 };
                s.velocity.push(f * rng.random_range(-0.8..0.8) * vm);
                s.acceleration.push(f * rng.random_range(-0.8..0.8) * am);
            }
        }
        if inp.validate().is_ok() {
            out.push(inp);
        }
    }
    out
}

fn time<T>(iters: usize, reps: usize, pool: &[T], f: impl FnMut(&T)) -> f64 {
    super::median_ns(2_000, iters, reps, pool, f)
}

/// `(key, what, ns per call, Ruckig C++ ns per call)`; `iters` is capped at 20,000 per loop
/// (a call takes microseconds).
pub fn results(iters: usize, reps: usize) -> Vec<(&'static str, &'static str, f64, Option<f64>)> {
    let iters = iters.min(20_000);
    let mut otg = Otg::new(DOF);
    let mut traj = OtgTrajectory::new(DOF);
    let mut out = Vec::new();
    for (rest, key, what, peer) in [
        (
            false,
            "otg_7dof",
            "time-optimal jerk-limited state to state, 7 joints",
            8800.0,
        ),
        (
            true,
            "otg_7dof_rest",
            "time-optimal jerk-limited rest to rest, 7 joints",
            2900.0,
        ),
    ] {
        let pool = cases(rest);
        let ns = time(iters, reps, &pool, |inp| {
            black_box(otg.calculate(inp, &mut traj).expect("valid case"));
        });
        out.push((key, what, ns, Some(peer)));
    }
    let pool: Vec<(Vec<Move>, Vec<Limits>)> = cases(true)
        .iter()
        .map(|inp| {
            (
                (0..DOF)
                    .map(|k| Move::rest(inp.current.position[k], inp.target.position[k]))
                    .collect(),
                (0..DOF)
                    .map(|k| {
                        Limits::new(
                            inp.max_velocity[k],
                            inp.max_acceleration[k],
                            inp.max_jerk[k],
                        )
                    })
                    .collect(),
            )
        })
        .collect();
    let ns = time(iters, reps, &pool, |(m, l)| {
        black_box(synchronise(LawKind::DoubleS, m, l, SyncOptions::default()).expect("valid case"));
    });
    out.push((
        "double_s_7dof",
        "synchronised double-S rest to rest, 7 joints",
        ns,
        None,
    ));
    out
}
