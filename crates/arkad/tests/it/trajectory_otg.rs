//! The time-optimal state-to-state generator against Ruckig (the `rsruckig` port, a test
//! oracle only): same duration to 1e-8 relative, final state within 1e-8, no limit exceeded
//! by more than 1e-9 beyond what the initial state forces.
//!
//! The random cases follow `tests/data/peers/README.md`: 7 joints, `v_max ∈ [0.5, 3]`,
//! `a_max ∈ [1, 5]`, `j_max ∈ [2, 20]`, positions in `[-3, 3]`, `|v| ≤ 0.8 v_max` and
//! `|a| ≤ 0.8 a_max` for both states, kept when Ruckig's own input validation accepts them.
//! `ARKAD_OTG_CASES` sets the count (default 3,000 state-to-state and 1,000 rest-to-rest;
//! run `ARKAD_OTG_CASES=100000 cargo test --release -p arkad --test it trajectory_otg::` before a
//! release).

use super::trajectory_otg_modes::ruckig_input;
use arkad::trajectory::otg::{KinematicState, Otg, OtgInput, OtgStatus, OtgTrajectory};
use rand::{Rng, SeedableRng};
use rsruckig::prelude::*;

const DOF: usize = 7;
/// Relative agreement of the durations with Ruckig.
const DURATION_TOL: f64 = 1e-8;
/// Final state error.
const FINAL_TOL: f64 = 1e-8;
/// Allowed excess over a limit (beyond what the initial state forces).
const LIMIT_TOL: f64 = 1e-9;

fn cases(default: usize) -> usize {
    std::env::var("ARKAD_OTG_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn random_input(rng: &mut impl Rng, rest: bool) -> OtgInput {
    let mut inp = OtgInput::default();
    for _ in 0..DOF {
        let vm = rng.random_range(0.5..3.0);
        let am = rng.random_range(1.0..5.0);
        let jm = rng.random_range(2.0..20.0);
        inp.max_velocity.push(vm);
        inp.max_acceleration.push(am);
        inp.max_jerk.push(jm);
        for s in [&mut inp.current, &mut inp.target] {
            s.position.push(rng.random_range(-3.0..3.0));
            if rest {
                s.velocity.push(0.0);
                s.acceleration.push(0.0);
            } else {
                s.velocity.push(rng.random_range(-0.8..0.8) * vm);
                s.acceleration.push(rng.random_range(-0.8..0.8) * am);
            }
        }
    }
    inp
}

/// Ruckig's duration, or `None` when its validation rejects the input.
fn ruckig_duration(inp: &OtgInput) -> Option<f64> {
    let r = ruckig_input(inp);
    // Validation needs the throwing handler: the ignoring one accepts everything.
    Ruckig::<DOF, ThrowErrorHandler>::new(None, 0.001)
        .validate_input(&r, false, true)
        .ok()?;
    let mut otg = Ruckig::<DOF, IgnoreErrorHandler>::new(None, 0.001);
    let mut traj = Trajectory::new(None);
    match otg.calculate(&r, &mut traj) {
        Ok(RuckigResult::Working) | Ok(RuckigResult::Finished) => Some(traj.get_duration()),
        _ => None,
    }
}

/// The bounds the initial state forces on joint k: its current |a| and the peak velocity its
/// current acceleration drives it to.
fn forced_bounds(inp: &OtgInput, k: usize) -> (f64, f64) {
    let (v, a, j) = (
        inp.current.velocity[k],
        inp.current.acceleration[k],
        inp.max_jerk[k],
    );
    let peak = (v + a * a.abs() / (2.0 * j)).abs().max(v.abs());
    (
        inp.max_velocity[k].max(peak),
        inp.max_acceleration[k].max(a.abs()),
    )
}

/// Checks arkad's trajectory: final state, limits sampled densely, and returns the duration.
fn check_trajectory(inp: &OtgInput, traj: &OtgTrajectory, label: &str) {
    let t_end = traj.duration;
    for k in 0..DOF {
        let p = &traj.profiles[k];
        assert!(
            (p.duration() - t_end).abs() <= 1e-9 * (1.0 + t_end),
            "{label}: joint {k} profile lasts {} but the trajectory {t_end}",
            p.duration()
        );
        let [q, v, a, _] = p.eval(t_end);
        let err = [
            q - inp.target.position[k],
            v - inp.target.velocity[k],
            a - inp.target.acceleration[k],
        ];
        assert!(
            err.iter().all(|e| e.abs() <= FINAL_TOL),
            "{label}: joint {k} final state error {err:?}\n{inp:?}"
        );
        let (vb, ab) = forced_bounds(inp, k);
        let jb = inp.max_jerk[k];
        let samples = 400;
        for s in 0..=samples {
            let t = t_end * s as f64 / samples as f64;
            let [_, v, a, jk] = p.eval(t);
            assert!(
                v.abs() <= vb + LIMIT_TOL && a.abs() <= ab + LIMIT_TOL && jk.abs() <= jb + LIMIT_TOL,
                "{label}: joint {k} at t={t}: v {v} (bound {vb}), a {a} (bound {ab}), j {jk}\n{inp:?}"
            );
        }
        // Extremes inside segments: velocity peaks where a = 0, acceleration at the ends.
        for i in 0..p.len() {
            let (t0, tau, _) = p.segment(i);
            for t in [t0, t0 + tau] {
                let [_, v, a, _] = p.eval(t);
                assert!(
                    v.abs() <= vb + LIMIT_TOL && a.abs() <= ab + LIMIT_TOL,
                    "{label}: joint {k} segment {i}: v {v} a {a}\n{inp:?}"
                );
            }
        }
    }
}

fn run_suite(seed: u64, n: usize, rest: bool) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut otg = Otg::new(DOF);
    let mut traj = OtgTrajectory::new(DOF);
    let mut tested = 0;
    let mut worst = 0.0f64;
    while tested < n {
        let mut inp = random_input(&mut rng, rest);
        let Some(mut t_ref) = ruckig_duration(&inp) else {
            continue;
        };
        // Every third case asks for a minimum duration around the optimum (Ruckig's
        // `minimum_duration`): the result may land in a gap and then end at its far side.
        if tested % 3 == 2 {
            inp.minimum_duration = Some(t_ref * rng.random_range(0.8..2.0));
            let Some(t) = ruckig_duration(&inp) else {
                continue;
            };
            t_ref = t;
        }
        tested += 1;
        let label = format!("seed {seed} case {tested}");
        let status = otg
            .calculate(&inp, &mut traj)
            .unwrap_or_else(|e| panic!("{label}: {e}\n{inp:?}"));
        assert_eq!(status, OtgStatus::Solved, "{label}\n{inp:?}");
        let rel = (traj.duration - t_ref).abs() / t_ref.max(1e-12);
        worst = worst.max(rel);
        assert!(
            rel <= DURATION_TOL,
            "{label}: duration {} vs Ruckig {t_ref} (rel {rel:e})\nmins {:?}\n{inp:?}",
            traj.duration,
            traj.independent_min_durations
        );
        check_trajectory(&inp, &traj, &label);
    }
    eprintln!(
        "{n} cases ({}): worst relative duration difference {worst:e}",
        if rest {
            "rest to rest"
        } else {
            "state to state"
        }
    );
}

#[test]
fn state_to_state_matches_ruckig() {
    run_suite(42, cases(3000), false);
}

#[test]
fn rest_to_rest_matches_ruckig() {
    run_suite(7, cases(1000) / 3 + 1, true);
}

#[test]
fn one_joint_simple_move() {
    let mut otg = Otg::new(1);
    let mut traj = OtgTrajectory::new(1);
    let inp = OtgInput {
        current: KinematicState::at_rest(vec![0.0]),
        target: KinematicState::at_rest(vec![10.0]),
        max_velocity: vec![5.0],
        max_acceleration: vec![10.0],
        max_jerk: vec![20.0],
        minimum_duration: None,
        ..OtgInput::default()
    };
    otg.calculate(&inp, &mut traj).unwrap();
    assert_eq!(Some(traj.duration), ruckig_duration_n1(&inp));
}

fn ruckig_duration_n1(inp: &OtgInput) -> Option<f64> {
    let mut r = InputParameter::<1>::new(None);
    r.current_position[0] = inp.current.position[0];
    r.target_position[0] = inp.target.position[0];
    r.max_velocity[0] = inp.max_velocity[0];
    r.max_acceleration[0] = inp.max_acceleration[0];
    r.max_jerk[0] = inp.max_jerk[0];
    let mut otg = Ruckig::<1, IgnoreErrorHandler>::new(None, 0.001);
    let mut traj = Trajectory::new(None);
    otg.calculate(&r, &mut traj).ok()?;
    Some(traj.get_duration())
}

/// One rest-to-rest move of every joint by `distance·(1 + k/10)` under `limits` (v, a, j per
/// joint): the failures against Ruckig's duration (1e-8 relative) and the target (1e-8
/// relative to the displacement's scale, velocity and acceleration to their limits').
fn edge_failures(limits: &[(f64, f64, f64)], distance: f64) -> Vec<String> {
    edge_check(limits, distance, false)
}

/// The failures of [`edge_failures`]; with `allow_failed`, an `OtgStatus::Failed` answer is
/// not one (the solver said it could not), only a `Solved` answer that is wrong.
fn edge_check(limits: &[(f64, f64, f64)], distance: f64, allow_failed: bool) -> Vec<String> {
    let mut inp = OtgInput::default();
    for k in 0..DOF {
        let (v, a, j) = limits[k % limits.len()];
        inp.max_velocity.push(v);
        inp.max_acceleration.push(a);
        inp.max_jerk.push(j);
        inp.current.position.push(0.0);
        inp.target.position.push(distance * (1.0 + 0.1 * k as f64));
        for s in [&mut inp.current, &mut inp.target] {
            s.velocity.push(0.0);
            s.acceleration.push(0.0);
        }
    }
    let mut otg = Otg::new(DOF);
    let mut traj = OtgTrajectory::new(DOF);
    let label = format!("limits {limits:?}, distance {distance}");
    match otg.calculate(&inp, &mut traj) {
        Ok(OtgStatus::Solved) => {}
        Ok(OtgStatus::Failed { .. }) if allow_failed => return Vec::new(),
        other => return vec![format!("{label}: {other:?}")],
    }
    let mut failures = Vec::new();
    if let Some(t_ref) = ruckig_duration(&inp) {
        let rel = (traj.duration - t_ref).abs() / t_ref;
        if !(rel <= DURATION_TOL) {
            failures.push(format!(
                "{label}: duration {} vs Ruckig {t_ref}",
                traj.duration
            ));
        }
    }
    // Sampling at a double time: the duration is known to one ulp, so the state read at it
    // can be off by the limits times that ulp (jerk 1e6 m/s³ over an ulp of 1000 s is 1e-7
    // m/s²). The strict check ignores this; `allow_failed` (what a user can rely on) adds it.
    let dt = if allow_failed {
        4.0 * f64::EPSILON * traj.duration
    } else {
        0.0
    };
    for k in 0..DOF {
        let [q, v, a, _] = traj.profiles[k].eval(traj.duration);
        let want = inp.target.position[k];
        let (vm, am, jm) = (
            inp.max_velocity[k],
            inp.max_acceleration[k],
            inp.max_jerk[k],
        );
        if !((q - want).abs() <= FINAL_TOL * want.abs().max(1.0) + vm * dt
            && v.abs() <= FINAL_TOL * vm.max(1.0) + am * dt
            && a.abs() <= FINAL_TOL * am.max(1.0) + jm * dt)
        {
            failures.push(format!(
                "{label}: joint {k} ({:?}) ends at q {q} (target {want}), v {v}, a {a}",
                limits[k % limits.len()]
            ));
        }
    }
    failures
}

/// At the edges of `OTG_LIMIT_RANGE`, with every limit at the same edge (1e-6 or 1e6 for
/// velocity, acceleration and jerk alike), the durations agree with Ruckig to 1e-8 relative
/// and the final state is met to 1e-8 relative, over displacements of 1e-3 to 1e3.
#[test]
fn limits_at_the_edges_of_the_range_keep_their_accuracy() {
    let [lo, hi] = arkad::trajectory::otg::OTG_LIMIT_RANGE;
    for edge in [lo, hi] {
        for distance in [1e-3, 1.0, 1e3] {
            let f = edge_failures(&[(edge, edge, edge)], distance);
            assert!(f.is_empty(), "{f:#?}");
        }
    }
}

/// The limits mixed across the range (v at 1e-6 with j at 1e6, …): where the profile loses
/// its digits the answer is `Failed`, never a `Solved` trajectory that misses its target or
/// differs from Ruckig's duration (the final-state check of `Otg::calculate`).
#[test]
fn mixed_limits_across_the_range_never_give_a_wrong_solved_answer() {
    let [lo, hi] = arkad::trajectory::otg::OTG_LIMIT_RANGE;
    let scales = [lo, 1.0, hi];
    let mut failures = Vec::new();
    for v in scales {
        for a in scales {
            for j in scales {
                for distance in [1e-3, 1.0, 1e3] {
                    failures.extend(edge_check(&[(v, a, j)], distance, true));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The limits mixed across the range (v at 1e-6 with j at 1e6, …), rest to rest: the
/// durations agree with Ruckig to 1e-8 relative and the final state, read at the trajectory's
/// duration, is met to 1e-8 relative (once lost: a jerk phase of a/j = 1e-12 s inside a move
/// of 1e3 s; the closed form of `otg::rest` keeps the digits, and the duration is the longest
/// profile's, so the state at the end is every profile's exact end).
#[test]
fn mixed_limits_across_the_range_keep_their_accuracy() {
    let [lo, hi] = arkad::trajectory::otg::OTG_LIMIT_RANGE;
    let scales = [lo, 1.0, hi];
    let mut failures = Vec::new();
    for v in scales {
        for a in scales {
            for j in scales {
                for distance in [1e-3, 1.0, 1e3] {
                    failures.extend(edge_failures(&[(v, a, j)], distance));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures: {failures:#?}",
        failures.len()
    );
}
