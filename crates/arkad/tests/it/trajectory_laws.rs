//! Point-to-point timing laws: trapezoidal, double-S and multi-joint synchronisation.
//!
//! Tolerances: boundary conditions 1e-12 (closed forms; the double-S cruise velocity is a root
//! bisected to round-off); limits 1e-9 relative when sampled densely; analytical derivatives
//! against central differences with step 1e-6 to 1e-6 (the O(h²) error of a cubic's difference
//! quotient is below 1e-9 here, the rest is round-off of q/h ~ 1e-10). Rest-to-rest double-S
//! minimum times, and with reversal allowed those from moving boundary states, are compared with
//! Ruckig (rsruckig, a test oracle) to 1e-9 relative; synchronised durations to 1e-8 (Ruckig's
//! own root-finding tolerance dominates).

use arkad::trajectory::Trapezoidal;
use arkad::trajectory::{synchronise, JointLaw, LawKind, SyncOptions};
use arkad::trajectory::{DoubleS, Move};
use arkad::trajectory::{Limits, TimingLaw, Trajectory};
use arkad::Error;
use proptest::prelude::*;
use rsruckig::prelude::*;

const BC_TOL: f64 = 1e-12;

/// Checks boundary states, limits and continuity of a law (dense sampling, plus both sides of
/// every sample for jumps): position and velocity continuous, acceleration continuous when
/// `c2`, jerk bounded by the limit.
fn check_law(law: &impl TimingLaw, m: Move, lim: Limits, c2: bool, label: &str) {
    let t_end = law.duration();
    let p0 = law.eval(0.0);
    let p1 = law.eval(t_end);
    let scale = 1.0 + m.q0.abs().max(m.q1.abs());
    assert!(
        (p0.q - m.q0).abs() <= BC_TOL * scale,
        "{label}: q(0) = {} vs {}",
        p0.q,
        m.q0
    );
    assert!(
        (p0.qd - m.v0).abs() <= BC_TOL * scale,
        "{label}: v(0) = {}",
        p0.qd
    );
    assert!(
        (p1.q - m.q1).abs() <= BC_TOL * scale,
        "{label}: q(T) = {} vs {}",
        p1.q,
        m.q1
    );
    assert!(
        (p1.qd - m.v1).abs() <= BC_TOL * scale,
        "{label}: v(T) = {}",
        p1.qd
    );
    // Just before T the segment formulas themselves must land on the end state.
    let pe = law.eval(t_end * (1.0 - 1e-13));
    assert!(
        (pe.q - m.q1).abs() <= 1e-10 * scale,
        "{label}: q(T-) = {} vs {}",
        pe.q,
        m.q1
    );
    let n = 2000;
    let tol = 1.0 + 1e-9;
    let mut prev = law.eval(0.0);
    let dt = t_end / n as f64;
    for k in 1..=n {
        let t = t_end * k as f64 / n as f64;
        let p = law.eval(t);
        assert!(
            p.qd.abs() <= lim.velocity * tol,
            "{label}: |v| = {} at {t}",
            p.qd
        );
        assert!(
            p.qdd.abs() <= lim.acceleration * tol,
            "{label}: |a| = {} at {t}",
            p.qdd
        );
        assert!(
            p.qddd.abs() <= lim.jerk * tol,
            "{label}: |j| = {} at {t}",
            p.qddd
        );
        // Continuity: a step of dt changes q by at most v_max dt, v by a_max dt, a by j_max dt.
        assert!(
            (p.q - prev.q).abs() <= lim.velocity * dt * tol + 1e-12,
            "{label}: q jumps at {t}"
        );
        assert!(
            (p.qd - prev.qd).abs() <= lim.acceleration * dt * tol + 1e-12,
            "{label}: v jumps at {t}"
        );
        if c2 {
            assert!(
                (p.qdd - prev.qdd).abs() <= lim.jerk * dt * tol + 1e-12,
                "{label}: a jumps at {t}"
            );
        }
        prev = p;
    }
}

/// Analytical velocity and acceleration against central differences away from the knots.
fn check_derivatives(law: &impl TimingLaw, label: &str) {
    let t_end = law.duration();
    let h = 1e-6;
    for k in 1..50 {
        let t = t_end * (k as f64 + 0.37) / 50.0;
        if t + h > t_end {
            continue;
        }
        let (a, b, c) = (law.eval(t - h), law.eval(t), law.eval(t + h));
        let v = (c.q - a.q) / (2.0 * h);
        let acc = (c.qd - a.qd) / (2.0 * h);
        let jerk = (c.qdd - a.qdd) / (2.0 * h);
        // A knot inside [t − h, t + h] makes the difference meaningless for the derivative that
        // jumps there; skip those samples.
        if (a.qddd - c.qddd).abs() > 0.0 {
            continue;
        }
        assert!(
            (v - b.qd).abs() <= 1e-6 * (1.0 + b.qd.abs()),
            "{label}: v {v} vs {}",
            b.qd
        );
        assert!(
            (acc - b.qdd).abs() <= 1e-6 * (1.0 + b.qdd.abs()),
            "{label}: a {acc} vs {}",
            b.qdd
        );
        assert!(
            (jerk - b.qddd).abs() <= 1e-5 * (1.0 + b.qddd.abs()),
            "{label}: j {jerk} vs {}",
            b.qddd
        );
    }
}

fn infeasible_bound(e: Error) -> String {
    match e {
        Error::Infeasible { bound, .. } => bound,
        other => panic!("expected Infeasible, got {other:?}"),
    }
}

#[test]
fn trapezoid_from_duration_and_acceleration() {
    let law = Trapezoidal::with_duration_acceleration(0.2, 1.7, 2.0, 3.0).unwrap();
    let lim = Limits::new(law.cruise_velocity().abs(), 3.0, f64::INFINITY);
    check_law(&law, Move::rest(0.2, 1.7), lim, false, "T,a");
    assert!((law.duration() - 2.0).abs() < 1e-15);
    // Siciliano eq. 4.8: t_c = T/2 − ½√((T²a − 4h)/a).
    let tc = 1.0 - 0.5 * ((4.0 * 3.0 - 4.0 * 1.5) / 3.0f64).sqrt();
    assert!((law.blend_time() - tc).abs() < 1e-15);
    // The bound 4|Δq|/T² = 1.5: just at it the law is triangular, below it infeasible.
    let tri = Trapezoidal::with_duration_acceleration(0.2, 1.7, 2.0, 1.5).unwrap();
    assert!(tri.is_triangular());
    let e = Trapezoidal::with_duration_acceleration(0.2, 1.7, 2.0, 1.49).unwrap_err();
    assert_eq!(infeasible_bound(e.clone()), "acceleration");
    assert!(e.to_string().contains("4|Δq|/T²"), "{e}");
}

#[test]
fn trapezoid_from_duration_and_velocity() {
    // |Δq|/T = 0.75 < v ≤ 1.5.
    for v in [0.8, 1.0, 1.5] {
        let law = Trapezoidal::with_duration_velocity(1.7, 0.2, 2.0, v).unwrap();
        assert!((law.cruise_velocity() + v).abs() < 1e-14);
        let lim = Limits::new(v, law.acceleration(), f64::INFINITY);
        check_law(&law, Move::rest(1.7, 0.2), lim, false, "T,v");
        check_derivatives(&law, "T,v");
    }
    assert!(Trapezoidal::with_duration_velocity(1.7, 0.2, 2.0, 1.5)
        .unwrap()
        .is_triangular());
    assert_eq!(
        infeasible_bound(Trapezoidal::with_duration_velocity(1.7, 0.2, 2.0, 0.75).unwrap_err()),
        "velocity"
    );
    assert_eq!(
        infeasible_bound(Trapezoidal::with_duration_velocity(1.7, 0.2, 2.0, 1.6).unwrap_err()),
        "velocity"
    );
}

#[test]
fn trapezoid_min_time_and_triangular_case() {
    // h = 2 ≥ v²/a = 0.5: reaches v_max; T = h/v + v/a = 2.5.
    let law = Trapezoidal::min_time(0.0, 2.0, 1.0, 2.0).unwrap();
    assert!((law.duration() - 2.5).abs() < 1e-15);
    assert!(!law.is_triangular());
    check_law(
        &law,
        Move::rest(0.0, 2.0),
        Limits::new(1.0, 2.0, f64::INFINITY),
        false,
        "min",
    );
    // h = 0.2 < 0.5: triangular, T = 2√(h/a), peak √(h a).
    let law = Trapezoidal::min_time(0.0, -0.2, 1.0, 2.0).unwrap();
    assert!(law.is_triangular());
    assert!((law.duration() - 2.0 * 0.1f64.sqrt()).abs() < 1e-15);
    assert!((law.cruise_velocity() + 0.4f64.sqrt()).abs() < 1e-15);
    check_law(
        &law,
        Move::rest(0.0, -0.2),
        Limits::new(1.0, 2.0, f64::INFINITY),
        false,
        "tri",
    );
}

#[test]
fn trapezoid_with_boundary_velocities() {
    let m = Move {
        q0: 0.0,
        q1: 3.0,
        v0: 0.5,
        v1: -0.3,
    };
    let lim = Limits::new(1.2, 2.0, f64::INFINITY);
    let law = Trapezoidal::min_time_moving(m, 1.2, 2.0).unwrap();
    check_law(&law, m, lim, false, "moving");
    // Acceleration to 1.2 (0.35 s), deceleration to −0.3 (0.75 s), cruise covering the rest.
    let d = (0.5 + 1.2) / 2.0 * 0.35 + (1.2 - 0.3) / 2.0 * 0.75;
    assert!((law.duration() - (0.35 + 0.75 + (3.0 - d) / 1.2)).abs() < 1e-12);
    let slow = Trapezoidal::with_duration_moving(m, 1.2, 2.0, 5.0).unwrap();
    assert!((slow.duration() - 5.0).abs() < 1e-12);
    check_law(&slow, m, lim, false, "moving stretched");
}

#[test]
fn invalid_input_is_a_typed_error() {
    let lim = Limits::new(1.0, 1.0, 1.0);
    assert!(matches!(
        Trapezoidal::min_time(0.0, 1.0, 0.0, 1.0),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        Trapezoidal::min_time(f64::NAN, 1.0, 1.0, 1.0),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        Trapezoidal::with_duration_acceleration(0.0, 1.0, -1.0, 1.0),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        DoubleS::min_time(Move::rest(0.0, 1.0), Limits::new(1.0, -1.0, 1.0)),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        DoubleS::min_time(Move::rest(0.0, f64::INFINITY), lim),
        Err(Error::InvalidArgument { .. })
    ));
    let e = DoubleS::with_duration(Move::rest(0.0, 1.0), lim, 0.5).unwrap_err();
    assert_eq!(infeasible_bound(e), "duration");
    let e = DoubleS::min_time(
        Move {
            q0: 0.0,
            q1: 1.0,
            v0: 2.0,
            v1: 0.0,
        },
        lim,
    )
    .unwrap_err();
    assert_eq!(infeasible_bound(e), "velocity");
}

/// B&M example 3.9: q0 = 0, q1 = 10, v0 = 1, v1 = 0, v_max = 5, a_max = 10, j_max = 30
/// gives T_a = 0.7333, T_v = 1.1433, T_d = 0.8333, T = 2.7100 (four digits in the book).
#[test]
fn double_s_book_example() {
    let m = Move {
        q0: 0.0,
        q1: 10.0,
        v0: 1.0,
        v1: 0.0,
    };
    let lim = Limits::new(5.0, 10.0, 30.0);
    let law = DoubleS::min_time(m, lim).unwrap();
    assert!(
        (law.duration() - 2.7100).abs() < 6e-5,
        "T = {}",
        law.duration()
    );
    assert!((law.cruise_velocity() - 5.0).abs() < 1e-15);
    check_law(&law, m, lim, true, "B&M 3.9");
    check_derivatives(&law, "B&M 3.9");
}

#[test]
fn double_s_degenerate_cases() {
    let lim = Limits::new(5.0, 10.0, 30.0);
    // Maximum velocity not reached (B&M example 3.10: v_max = 10 gives T = 2.2494).
    let m = Move {
        q0: 0.0,
        q1: 10.0,
        v0: 1.0,
        v1: 0.0,
    };
    let fast = Limits::new(10.0, 10.0, 30.0);
    let law = DoubleS::min_time(m, fast).unwrap();
    assert!(law.cruise_velocity() < 10.0);
    assert!(
        (law.duration() - 2.2494).abs() < 6e-5,
        "T = {}",
        law.duration()
    );
    check_law(&law, m, fast, true, "no vmax");
    // Neither velocity nor acceleration limit reached: a short rest-to-rest move.
    let m = Move::rest(0.0, 0.05);
    let law = DoubleS::min_time(m, lim).unwrap();
    assert!(law.peak_acceleration() < 10.0 && law.peak_velocity() < 5.0);
    // Pure jerk pulses: h = 2 j T_j³ with T = 4 T_j.
    let tj = (0.05f64 / 60.0).cbrt();
    assert!(
        (law.duration() - 4.0 * tj).abs() < 1e-14,
        "T = {}",
        law.duration()
    );
    check_law(&law, m, lim, true, "pulses");
    // Velocity limit reached but not the acceleration limit.
    let slow = Limits::new(0.5, 10.0, 30.0);
    let law = DoubleS::min_time(Move::rest(0.0, 4.0), slow).unwrap();
    assert!(law.peak_acceleration() < 10.0);
    assert!((law.cruise_velocity() - 0.5).abs() < 1e-15);
    check_law(&law, Move::rest(0.0, 4.0), slow, true, "no amax");
    // Zero displacement with opposite boundary velocities: no cruise, feasible.
    let m = Move {
        q0: 1.0,
        q1: 1.0,
        v0: -1.0,
        v1: 1.0,
    };
    let law = DoubleS::min_time(m, lim).unwrap();
    check_law(&law, m, lim, true, "reversal");
}

#[test]
fn double_s_too_short_for_boundary_velocities_is_infeasible() {
    // Stopping from 4 with a_max 10, j_max 30 takes 4/10 + 1/3 s over 1.4667 rad: h = 1 is too short.
    let lim = Limits::new(5.0, 10.0, 30.0);
    let m = Move {
        q0: 0.0,
        q1: 1.0,
        v0: 4.0,
        v1: 0.0,
    };
    let e = DoubleS::min_time(m, lim).unwrap_err();
    assert_eq!(infeasible_bound(e.clone()), "displacement");
    assert!(e.to_string().contains("overshoot"), "{e}");
    // Just long enough: feasible with no cruise at the boundary velocity.
    let need = 4.0 / 2.0 * (4.0 / 10.0 + 10.0 / 30.0);
    let m = Move {
        q1: need * (1.0 + 1e-9),
        ..m
    };
    check_law(&DoubleS::min_time(m, lim).unwrap(), m, lim, true, "just");
}

#[test]
fn double_s_stretched() {
    let lim = Limits::new(2.0, 3.0, 10.0);
    let m = Move::rest(-1.0, 2.0);
    let tmin = DoubleS::min_time(m, lim).unwrap().duration();
    let mut last_v = f64::INFINITY;
    for f in [1.0, 1.01, 1.5, 3.0, 20.0] {
        let law = DoubleS::with_duration(m, lim, f * tmin).unwrap();
        assert!(
            (law.duration() - f * tmin).abs() <= 1e-12 * f * tmin,
            "{f}: {}",
            law.duration()
        );
        check_law(&law, m, lim, true, "stretch");
        // Longer durations, lower cruise velocity.
        assert!(law.cruise_velocity() <= last_v);
        last_v = law.cruise_velocity();
    }
    // Boundary velocities: the reachable durations end where the joint can no longer stop in
    // time; beyond, infeasible.
    let m = Move {
        q0: 0.0,
        q1: 1.0,
        v0: 1.5,
        v1: 1.5,
    };
    let set = DoubleS::feasible_durations(m, lim).unwrap();
    assert_eq!(set.len(), 1);
    let (a, b) = set[0];
    assert!(b.is_finite() && b > a, "{set:?}");
    let law = DoubleS::with_duration(m, lim, 0.5 * (a + b)).unwrap();
    check_law(&law, m, lim, true, "moving stretch");
    assert_eq!(
        infeasible_bound(DoubleS::with_duration(m, lim, b * 1.01).unwrap_err()),
        "duration"
    );
}

/// Rest-to-rest double-S minimum time equals Ruckig's time-optimal duration.
#[test]
fn double_s_rest_to_rest_matches_ruckig() {
    let mut rng = arkad_testkit::random::rng(7);
    use rand::Rng;
    let cases = std::env::var("ARKAD_OTG_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(500usize);
    for _ in 0..cases {
        let lim = Limits::new(
            rng.random_range(0.5..3.0),
            rng.random_range(1.0..5.0),
            rng.random_range(2.0..20.0),
        );
        let m = Move::rest(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
        let law = DoubleS::min_time(m, lim).unwrap();
        let mut inp = InputParameter::<1>::new(None);
        inp.current_position[0] = m.q0;
        inp.target_position[0] = m.q1;
        inp.max_velocity[0] = lim.velocity;
        inp.max_acceleration[0] = lim.acceleration;
        inp.max_jerk[0] = lim.jerk;
        let mut otg = Ruckig::<1, IgnoreErrorHandler>::new(None, 0.001);
        let mut traj = rsruckig::prelude::Trajectory::new(None);
        otg.calculate(&inp, &mut traj).unwrap();
        let tr = traj.get_duration();
        assert!(
            (law.duration() - tr).abs() <= 1e-9 * tr,
            "{m:?} {lim:?}: {} vs ruckig {tr}",
            law.duration()
        );
    }
}

fn arb_limits() -> impl Strategy<Value = Limits> {
    (0.5..3.0f64, 1.0..5.0f64, 2.0..20.0f64).prop_map(|(v, a, j)| Limits::new(v, a, j))
}

proptest! {
    #![proptest_config(arkad_testkit::strategies::config())]

    #[test]
    fn double_s_random(q0 in -3.0..3.0f64, q1 in -3.0..3.0f64, f0 in -0.9..0.9f64, f1 in -0.9..0.9f64,
                       lim in arb_limits(), stretch in 1.0..4.0f64) {
        let m = Move { q0, q1, v0: f0 * lim.velocity, v1: f1 * lim.velocity };
        match DoubleS::min_time(m, lim) {
            Ok(law) => {
                check_law(&law, m, lim, true, "random");
                check_derivatives(&law, "random");
                let set = DoubleS::feasible_durations(m, lim).unwrap();
                prop_assert!((set[0].0 - law.duration()).abs() <= 1e-12 * law.duration().max(1.0));
                let t = stretch * law.duration();
                match DoubleS::with_duration(m, lim, t) {
                    Ok(s) => {
                        prop_assert!((s.duration() - t).abs() <= 1e-9 * t);
                        check_law(&s, m, lim, true, "random stretched");
                    }
                    Err(e) => prop_assert_eq!(infeasible_bound(e), "duration".to_string()),
                }
            }
            Err(e) => prop_assert_eq!(infeasible_bound(e), "displacement".to_string()),
        }
    }

    #[test]
    fn trapezoid_random(q0 in -3.0..3.0f64, q1 in -3.0..3.0f64, lim in arb_limits(), stretch in 1.0..4.0f64) {
        let law = Trapezoidal::min_time(q0, q1, lim.velocity, lim.acceleration).unwrap();
        let l2 = Limits::new(lim.velocity, lim.acceleration, f64::INFINITY);
        check_law(&law, Move::rest(q0, q1), l2, false, "trap");
        if q0 != q1 {
            let s = Trapezoidal::with_duration_acceleration(q0, q1, stretch * law.duration(), lim.acceleration).unwrap();
            check_law(&s, Move::rest(q0, q1), l2, false, "trap stretched");
        }
    }

    #[test]
    fn synchronised_joints_finish_together(q0 in proptest::collection::vec(-3.0..3.0f64, 4),
                                           q1 in proptest::collection::vec(-3.0..3.0f64, 4),
                                           lims in proptest::collection::vec(arb_limits(), 4),
                                           phase in any::<bool>()) {
        let moves: Vec<Move> = q0.iter().zip(&q1).map(|(&a, &b)| Move::rest(a, b)).collect();
        for kind in [LawKind::DoubleS, LawKind::Trapezoidal, LawKind::Quintic] {
            let traj = synchronise(kind, &moves, &lims, SyncOptions { duration: None, phase, ..SyncOptions::default() }).unwrap();
            let t = traj.duration();
            let slowest = moves.iter().zip(&lims).map(|(m, l)| match kind {
                LawKind::DoubleS => DoubleS::min_time(*m, *l).unwrap().duration(),
                LawKind::Trapezoidal => Trapezoidal::min_time(m.q0, m.q1, l.velocity, l.acceleration).unwrap().duration(),
                _ => 0.0,
            }).fold(0.0, f64::max);
            if kind != LawKind::Quintic && !phase {
                prop_assert!((t - slowest).abs() <= 1e-12 * t.max(1.0));
            }
            for ((law, m), l) in traj.laws.iter().zip(&moves).zip(&lims) {
                prop_assert!((law.duration() - t).abs() <= 1e-9 * t.max(1.0) || m.q0 == m.q1);
                let lim = match kind { LawKind::Trapezoidal => Limits::new(l.velocity, l.acceleration, f64::INFINITY), _ => *l };
                let c2 = kind != LawKind::Trapezoidal;
                if m.q0 != m.q1 {
                    check_law(law, *m, lim, c2, "sync");
                }
            }
            if phase {
                // One normalised law: (q_i(t) − q0_i)/Δq_i equal for all moving joints.
                for s in 1..20 {
                    let tt = t * s as f64 / 20.0;
                    let sig: Vec<f64> = traj.laws.iter().zip(&moves).filter(|(_, m)| (m.q1 - m.q0).abs() > 1e-3)
                        .map(|(l, m)| (l.eval(tt).q - m.q0) / (m.q1 - m.q0)).collect();
                    for w in sig.windows(2) {
                        prop_assert!((w[0] - w[1]).abs() < 1e-9, "{sig:?}");
                    }
                }
            }
        }
    }
}

/// With boundary velocities a joint's durations are bounded: the common duration can exceed
/// every joint's own minimum, and an empty intersection is reported.
#[test]
fn synchronisation_with_bounded_duration_sets() {
    let lim = Limits::new(2.0, 3.0, 10.0);
    // Joint 1 must keep moving (bounded set); joint 2 is a long rest-to-rest move.
    let m1 = Move {
        q0: 0.0,
        q1: 1.0,
        v0: 1.5,
        v1: 1.5,
    };
    let set1 = DoubleS::feasible_durations(m1, lim).unwrap();
    let m2_ok = Move::rest(0.0, 0.1);
    let traj = synchronise(
        LawKind::DoubleS,
        &[m1, m2_ok],
        &[lim, lim],
        SyncOptions::default(),
    )
    .unwrap();
    let t = traj.duration();
    let t2 = DoubleS::min_time(m2_ok, lim).unwrap().duration();
    assert!((t - set1[0].0.max(t2)).abs() <= 1e-12 && t <= set1[0].1);
    for (law, m) in traj.laws.iter().zip([m1, m2_ok]) {
        assert!(matches!(law, JointLaw::DoubleS(_)));
        check_law(law, m, lim, true, "sync moving");
        assert!((law.duration() - t).abs() < 1e-9);
    }
    let m2_long = Move::rest(0.0, 1.0);
    let e = synchronise(
        LawKind::DoubleS,
        &[m1, m2_long],
        &[lim, lim],
        SyncOptions::default(),
    )
    .unwrap_err();
    assert_eq!(infeasible_bound(e), "duration");
    // A prescribed duration is met by every joint.
    let traj = synchronise(
        LawKind::DoubleS,
        &[m2_ok, Move::rest(0.0, 20.0)],
        &[lim, lim],
        SyncOptions {
            duration: Some(30.0),
            ..SyncOptions::default()
        },
    )
    .unwrap();
    for law in &traj.laws {
        assert!((law.duration() - 30.0).abs() < 1e-9);
    }
}

fn ruckig_duration<const N: usize>(moves: &[Move], lims: &[Limits]) -> f64 {
    let mut inp = InputParameter::<N>::new(None);
    for k in 0..N {
        inp.current_position[k] = moves[k].q0;
        inp.current_velocity[k] = moves[k].v0;
        inp.target_position[k] = moves[k].q1;
        inp.target_velocity[k] = moves[k].v1;
        inp.max_velocity[k] = lims[k].velocity;
        inp.max_acceleration[k] = lims[k].acceleration;
        inp.max_jerk[k] = lims[k].jerk;
    }
    let mut otg = Ruckig::<N, IgnoreErrorHandler>::new(None, 0.001);
    let mut traj = rsruckig::prelude::Trajectory::new(None);
    otg.calculate(&inp, &mut traj).unwrap();
    traj.get_duration()
}

fn otg_cases() -> usize {
    std::env::var("ARKAD_OTG_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(500usize)
}

/// From moving boundary states (zero boundary accelerations), reversal allowed, the double-S
/// minimum time equals Ruckig's time-optimal duration to 1e-9 relative — the moves too short
/// to stop in included, which then pass the target and come back — and the forward law is
/// chosen whenever one exists.
#[test]
fn double_s_with_reversal_matches_ruckig() {
    use arkad::trajectory::Reversal;
    use rand::Rng;
    let mut rng = arkad_testkit::random::rng(11);
    let mut reversing = 0;
    for _ in 0..otg_cases() {
        let lim = Limits::new(
            rng.random_range(0.5..3.0),
            rng.random_range(1.0..5.0),
            rng.random_range(2.0..20.0),
        );
        let m = Move {
            q0: rng.random_range(-1.0..1.0),
            q1: rng.random_range(-1.0..1.0),
            v0: rng.random_range(-0.95..0.95) * lim.velocity,
            v1: rng.random_range(-0.95..0.95) * lim.velocity,
        };
        let law = DoubleS::plan(m, lim, None, Reversal::Allowed).unwrap();
        let t = law.duration();
        match DoubleS::min_time(m, lim) {
            Ok(f) => assert!((f.duration() - t).abs() <= 1e-12 * t, "forward law first"),
            Err(e) => {
                assert_eq!(infeasible_bound(e), "displacement");
                reversing += 1;
            }
        }
        let tr = ruckig_duration::<1>(&[m], &[lim]);
        assert!(
            (t - tr).abs() <= 1e-9 * tr,
            "{m:?} {lim:?}: {t} vs ruckig {tr}"
        );
        check_law(&law, m, lim, true, "reversal");
    }
    assert!(reversing > 0, "no case needed a reversal");
}

/// Synchronised double-S joints with boundary velocities, reversal allowed: the common
/// duration equals Ruckig's time-synchronised one (1e-8 relative; both are exact over all
/// jerk-limited motions), it exceeds every joint's own minimum when one sits in a gap, and every
/// joint meets its boundary states and limits at it. A prescribed duration inside every joint's
/// feasible set is met exactly.
#[test]
fn synchronised_double_s_with_reversal_matches_ruckig() {
    use arkad::trajectory::Reversal;
    use rand::Rng;
    let mut rng = arkad_testkit::random::rng(12);
    let mut beyond_own_minimum = 0;
    for _ in 0..otg_cases() / 5 {
        let lims: Vec<Limits> = (0..3)
            .map(|_| {
                Limits::new(
                    rng.random_range(0.5..3.0),
                    rng.random_range(1.0..5.0),
                    rng.random_range(2.0..20.0),
                )
            })
            .collect();
        let moves: Vec<Move> = lims
            .iter()
            .map(|l| Move {
                q0: rng.random_range(-1.0..1.0),
                q1: rng.random_range(-1.0..1.0),
                v0: rng.random_range(-0.9..0.9) * l.velocity,
                v1: rng.random_range(-0.9..0.9) * l.velocity,
            })
            .collect();
        let opts = SyncOptions {
            reversal: Reversal::Allowed,
            ..SyncOptions::default()
        };
        let traj = synchronise(LawKind::DoubleS, &moves, &lims, opts)
            .unwrap_or_else(|e| panic!("{moves:?} {lims:?}: {e}"));
        let t = traj.duration();
        let tr = ruckig_duration::<3>(&moves, &lims);
        assert!(
            (t - tr).abs() <= 1e-8 * tr,
            "{moves:?} {lims:?}: {t} vs ruckig {tr}"
        );
        let own = moves
            .iter()
            .zip(&lims)
            .map(|(m, l)| {
                DoubleS::plan(*m, *l, None, Reversal::Allowed)
                    .unwrap()
                    .duration()
            })
            .fold(0.0, f64::max);
        if t > own * (1.0 + 1e-9) {
            beyond_own_minimum += 1;
        }
        for ((law, m), l) in traj.laws.iter().zip(&moves).zip(&lims) {
            assert!((law.duration() - t).abs() <= 1e-9 * t);
            check_law(law, *m, *l, true, "sync reversal");
        }
        let longer = SyncOptions {
            duration: Some(3.0 * t),
            ..opts
        };
        if let Ok(traj) = synchronise(LawKind::DoubleS, &moves, &lims, longer) {
            for ((law, m), l) in traj.laws.iter().zip(&moves).zip(&lims) {
                assert!((law.duration() - 3.0 * t).abs() <= 1e-9 * t);
                check_law(law, *m, *l, true, "sync reversal, prescribed");
            }
        }
    }
    assert!(beyond_own_minimum > 0, "no case exercised a gap");
}
