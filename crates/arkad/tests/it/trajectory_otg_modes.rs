//! Ruckig's modes in the OTG (issue 19): no synchronisation, phase synchronisation, the
//! velocity interface and per-joint enable, each against Ruckig (the `rsruckig` port, a test
//! oracle only) on random 7-joint cases: the same duration to 1e-9 relative (the issue's
//! figure; the solvers agree to round-off), the final state within 1e-8, no limit exceeded by
//! more than 1e-9 beyond what the initial state forces.
//!
//! `ARKAD_OTG_MODE_CASES` sets the count per mode (default 300); the release check is
//! `ARKAD_OTG_MODE_CASES=10000 cargo test --release -p arkad --test it trajectory_otg_modes::`.

use arkad::trajectory::otg::{
    ControlInterface, JerkProfile, Otg, OtgInput, OtgStatus, OtgTrajectory, Synchronization,
};
use rand::{Rng, SeedableRng};
use rsruckig::prelude as rk;
use rsruckig::prelude::{
    IgnoreErrorHandler, InputParameter, Ruckig, ThrowErrorHandler, Trajectory,
};

const DOF: usize = 7;
const DURATION_TOL: f64 = 1e-9;
const FINAL_TOL: f64 = 1e-8;
const LIMIT_TOL: f64 = 1e-9;

fn cases() -> usize {
    std::env::var("ARKAD_OTG_MODE_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300)
}

/// The random cases of `tests/data/peers/README.md` (the same ranges as `trajectory_otg`).
fn random_input(rng: &mut impl Rng) -> OtgInput {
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
            s.velocity.push(rng.random_range(-0.8..0.8) * vm);
            s.acceleration.push(rng.random_range(-0.8..0.8) * am);
        }
    }
    inp
}

/// The same problem as Ruckig's input (its defaults are arkad's: time synchronisation, the
/// position interface, every joint enabled).
pub(crate) fn ruckig_input(inp: &OtgInput) -> InputParameter<DOF> {
    let mut r = InputParameter::new(None);
    for k in 0..DOF {
        r.current_position[k] = inp.current.position[k];
        r.current_velocity[k] = inp.current.velocity[k];
        r.current_acceleration[k] = inp.current.acceleration[k];
        r.target_position[k] = inp.target.position[k];
        r.target_velocity[k] = inp.target.velocity[k];
        r.target_acceleration[k] = inp.target.acceleration[k];
        r.max_velocity[k] = inp.max_velocity[k];
        r.max_acceleration[k] = inp.max_acceleration[k];
        r.max_jerk[k] = inp.max_jerk[k];
        r.enabled[k] = inp.is_enabled(k);
    }
    r.minimum_duration = inp.minimum_duration;
    r.synchronization = match inp.synchronization {
        Synchronization::Time => rk::Synchronization::Time,
        Synchronization::Phase => rk::Synchronization::Phase,
        Synchronization::None => rk::Synchronization::None,
    };
    r.control_interface = match inp.control_interface {
        ControlInterface::Position => rk::ControlInterface::Position,
        ControlInterface::Velocity => rk::ControlInterface::Velocity,
    };
    r
}

/// Ruckig's trajectory, or `None` when its validation rejects the input.
fn ruckig(inp: &OtgInput) -> Option<Trajectory<DOF>> {
    let r = ruckig_input(inp);
    Ruckig::<DOF, ThrowErrorHandler>::new(None, 0.001)
        .validate_input(&r, false, true)
        .ok()?;
    let mut otg = Ruckig::<DOF, IgnoreErrorHandler>::new(None, 0.001);
    let mut traj = Trajectory::new(None);
    match otg.calculate(&r, &mut traj) {
        Ok(rk::RuckigResult::Working) | Ok(rk::RuckigResult::Finished) => Some(traj),
        _ => None,
    }
}

fn ruckig_positions(traj: &Trajectory<DOF>, t: f64) -> [f64; DOF] {
    let mut p = rk::DataArrayOrVec::<f64, DOF>::new(None, 0.0);
    traj.at_time(
        t,
        &mut Some(&mut p),
        &mut None,
        &mut None,
        &mut None,
        &mut None,
    );
    std::array::from_fn(|k| p[k])
}

/// Final state (at the profile's own end) and limits of one joint's profile. The velocity
/// limit is checked only for the position interface.
fn check_profile(inp: &OtgInput, k: usize, p: &JerkProfile, label: &str) {
    let t_end = p.duration();
    let [q, v, a, _] = p.eval(t_end);
    let mut err = vec![v - inp.target.velocity[k], a - inp.target.acceleration[k]];
    let position = inp.control_interface == ControlInterface::Position;
    if position {
        err.push(q - inp.target.position[k]);
    }
    assert!(
        err.iter().all(|e| e.abs() <= FINAL_TOL),
        "{label}: joint {k} final state error {err:?}\n{inp:?}"
    );
    let (v0, a0, jm) = (
        inp.current.velocity[k],
        inp.current.acceleration[k],
        inp.max_jerk[k],
    );
    let vb = inp.max_velocity[k].max((v0 + a0 * a0.abs() / (2.0 * jm)).abs().max(v0.abs()));
    let ab = inp.max_acceleration[k].max(a0.abs());
    for i in 0..p.len() {
        let (t0, tau, j) = p.segment(i);
        assert!(j.abs() <= jm * (1.0 + 1e-12), "{label}: joint {k} jerk {j}");
        for s in 0..=20 {
            let [_, v, a, _] = p.eval(t0 + tau * s as f64 / 20.0);
            assert!(
                (!position || v.abs() <= vb + LIMIT_TOL) && a.abs() <= ab + LIMIT_TOL,
                "{label}: joint {k} segment {i}: v {v} (bound {vb}) a {a} (bound {ab})\n{inp:?}"
            );
        }
    }
}

fn same_duration(ours: f64, theirs: f64, label: &str, inp: &OtgInput) -> f64 {
    let rel = (ours - theirs).abs() / theirs.max(1e-12);
    assert!(
        rel <= DURATION_TOL,
        "{label}: duration {ours} vs Ruckig {theirs} (rel {rel:e})\n{inp:?}"
    );
    rel
}

/// Runs `n` cases made by `make` (skipping those Ruckig rejects) and checks each with `check`.
fn suite(
    seed: u64,
    what: &str,
    make: impl Fn(&mut rand_chacha::ChaCha8Rng) -> OtgInput,
    mut check: impl FnMut(&OtgInput, &OtgTrajectory, &Trajectory<DOF>, &str),
) {
    let n = cases();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut otg = Otg::new(DOF);
    let mut traj = OtgTrajectory::new(DOF);
    let (mut tested, mut worst) = (0, 0.0f64);
    while tested < n {
        let inp = make(&mut rng);
        let Some(reference) = ruckig(&inp) else {
            continue;
        };
        tested += 1;
        let label = format!("{what} seed {seed} case {tested}");
        let status = otg
            .calculate(&inp, &mut traj)
            .unwrap_or_else(|e| panic!("{label}: {e}\n{inp:?}"));
        assert_eq!(status, OtgStatus::Solved, "{label}\n{inp:?}");
        worst = worst.max(same_duration(
            traj.duration,
            reference.get_duration(),
            &label,
            &inp,
        ));
        check(&inp, &traj, &reference, &label);
    }
    eprintln!("{what}: {n} cases, worst relative duration difference {worst:e}");
}

#[test]
fn no_synchronization_matches_ruckig() {
    suite(
        11,
        "none",
        |rng| {
            let mut inp = random_input(rng);
            inp.synchronization = Synchronization::None;
            inp
        },
        |inp, traj, reference, label| {
            for k in 0..DOF {
                let own = traj.profiles[k].duration();
                let theirs = reference.get_independent_min_durations()[k];
                same_duration(own, theirs, &format!("{label} joint {k} own"), inp);
                check_profile(inp, k, &traj.profiles[k], label);
            }
        },
    );
}

#[test]
fn velocity_interface_matches_ruckig() {
    suite(
        12,
        "velocity",
        |rng| {
            let mut inp = random_input(rng);
            inp.control_interface = ControlInterface::Velocity;
            // Every fourth case without synchronisation.
            if rng.random_range(0..4) == 0 {
                inp.synchronization = Synchronization::None;
            }
            inp
        },
        |inp, traj, _, label| {
            for k in 0..DOF {
                check_profile(inp, k, &traj.profiles[k], label);
                if inp.synchronization == Synchronization::Time {
                    let d = traj.profiles[k].duration();
                    assert!(
                        (d - traj.duration).abs() <= 1e-9 * (1.0 + d),
                        "{label}: joint {k}"
                    );
                }
            }
        },
    );
}

#[test]
fn per_joint_enable_matches_ruckig() {
    suite(
        13,
        "enabled",
        |rng| {
            let mut inp = random_input(rng);
            inp.enabled = (0..DOF).map(|_| rng.random_range(0..10) >= 3).collect();
            // With every joint disabled Ruckig's zero-duration trajectory reports positions of
            // 0, not the current ones: keep one joint enabled.
            if inp.enabled.iter().all(|&e| !e) {
                inp.enabled[0] = true;
            }
            if rng.random_range(0..3) == 0 {
                inp.control_interface = ControlInterface::Velocity;
            }
            inp
        },
        |inp, traj, reference, label| {
            let t = 0.5 * traj.duration;
            let theirs = ruckig_positions(reference, t);
            for k in 0..DOF {
                if inp.is_enabled(k) {
                    check_profile(inp, k, &traj.profiles[k], label);
                    continue;
                }
                // A disabled joint drifts with its current acceleration, as in Ruckig.
                assert!(
                    traj.profiles[k].is_empty(),
                    "{label}: joint {k} has segments"
                );
                let q = traj.profiles[k].eval(t)[0];
                assert!(
                    (q - theirs[k]).abs() <= 1e-9 * (1.0 + q.abs()),
                    "{label}: disabled joint {k} at {t}: {q} vs Ruckig {}",
                    theirs[k]
                );
            }
        },
    );
}

/// A collinear case: every boundary vector a multiple of one direction whose entries are
/// powers of two, the start at the origin, so that the products are exact and Ruckig's
/// one-epsilon collinearity test sees them as collinear.
fn collinear_input(rng: &mut rand_chacha::ChaCha8Rng) -> OtgInput {
    let mut inp = random_input(rng);
    let dir: Vec<f64> = (0..DOF)
        .map(|_| {
            let m = rng.random_range(-2..=1);
            let s = if rng.random_range(0..2) == 0 {
                -1.0
            } else {
                1.0
            };
            s * 2f64.powi(m)
        })
        .collect();
    let scale = [
        rng.random_range(-1.5..1.5),
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.5..0.5),
        rng.random_range(-0.3..0.3),
        rng.random_range(-0.5..0.5),
    ];
    for k in 0..DOF {
        inp.current.position[k] = 0.0;
        inp.target.position[k] = scale[0] * dir[k];
        inp.current.velocity[k] = scale[1] * dir[k];
        inp.current.acceleration[k] = scale[2] * dir[k];
        inp.target.velocity[k] = scale[3] * dir[k];
        inp.target.acceleration[k] = scale[4] * dir[k];
    }
    // Half the cases at rest at both ends.
    if rng.random_range(0..2) == 0 {
        for s in [&mut inp.current, &mut inp.target] {
            s.velocity.iter_mut().for_each(|x| *x = 0.0);
            s.acceleration.iter_mut().for_each(|x| *x = 0.0);
        }
    }
    inp.synchronization = Synchronization::Phase;
    inp
}

/// Whether the positions at `t` lie on the line through the start along the displacement.
fn on_line(inp: &OtgInput, q: &[f64]) -> bool {
    let d: Vec<f64> = (0..DOF)
        .map(|k| inp.target.position[k] - inp.current.position[k])
        .collect();
    let x: Vec<f64> = (0..DOF).map(|k| q[k] - inp.current.position[k]).collect();
    let dd: f64 = d.iter().map(|a| a * a).sum();
    let s = x.iter().zip(&d).map(|(a, b)| a * b).sum::<f64>() / dd.max(1e-300);
    x.iter().zip(&d).all(|(a, b)| (a - s * b).abs() <= 1e-9)
}

#[test]
fn phase_synchronization_matches_ruckig() {
    let (mut straight, mut agree, mut total) = (0usize, 0usize, 0usize);
    suite(
        14,
        "phase",
        collinear_input,
        |inp, traj, reference, label| {
            let mut ours_straight = true;
            let mut theirs_straight = true;
            for f in [0.2, 0.5, 0.8] {
                let t = f * traj.duration;
                let mut q = [0.0; DOF];
                for k in 0..DOF {
                    q[k] = traj.profiles[k].eval(t)[0];
                }
                ours_straight &= on_line(inp, &q);
                theirs_straight &= on_line(inp, &ruckig_positions(reference, t));
            }
            for k in 0..DOF {
                check_profile(inp, k, &traj.profiles[k], label);
            }
            // Ruckig also requires every joint's brake phase to match the limiting joint's: compare
            // the cases without any brake.
            if traj.brake_durations.iter().all(|&b| b == 0.0) {
                total += 1;
                straight += usize::from(ours_straight);
                if ours_straight == theirs_straight {
                    agree += 1;
                } else {
                    eprintln!("{label}: arkad straight {ours_straight}, Ruckig {theirs_straight}");
                }
            }
        },
    );
    eprintln!("phase: {straight} of {total} straight; straight-or-not as Ruckig in {agree}");
    // Whether a scaled profile keeps a joint's limits is decided with a tolerance in both
    // solvers: at the boundary they may differ (1 case of 9965 in the 10,000-case run).
    assert!(
        agree * 1000 >= total * 999,
        "arkad and Ruckig disagree on straight-line motion in {} of {total}",
        total - agree
    );
    // Many collinear cases are not straight in Ruckig either (a scaled profile would break a
    // joint's own limit): 137 of 300 were straight in the default run; the straight-line
    // path must at least be exercised.
    assert!(straight * 4 >= total, "only {straight} of {total} straight");
}

#[test]
fn phase_falls_back_to_time_when_not_collinear() {
    suite(
        15,
        "phase-general",
        |rng| {
            let mut inp = random_input(rng);
            inp.synchronization = Synchronization::Phase;
            inp
        },
        |inp, traj, _, label| {
            for k in 0..DOF {
                check_profile(inp, k, &traj.profiles[k], label);
            }
        },
    );
}
