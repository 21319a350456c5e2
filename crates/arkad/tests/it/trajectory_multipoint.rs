//! Multi-point joint trajectories: cubic via-point segments and cubic splines.
//!
//! Tolerances: interpolation and end conditions 1e-12 (relative to the data scale: the
//! tridiagonal solve is backward stable and the systems are diagonally dominant); continuity
//! across knots 1e-9 (evaluating both sides at t ± 1e-12·T); derivatives against central
//! differences with step 1e-6 to 1e-5.

use arkad::trajectory::TimingLaw;
use arkad::trajectory::{allocate, TimeAllocation};
use arkad::trajectory::{computed_velocities, CubicSegments};
use arkad::trajectory::{global_polynomial, CubicSpline, EndConditions};
use arkad::Error;
use proptest::prelude::*;

const TOL: f64 = 1e-12;

/// Value just left and right of `t`.
fn sides(
    law: &impl TimingLaw,
    t: f64,
    span: f64,
) -> (arkad::trajectory::Point, arkad::trajectory::Point) {
    let e = 1e-12 * span;
    (law.eval(t - e), law.eval(t + e))
}

fn check_interpolates(law: &impl TimingLaw, t: &[f64], q: &[f64]) {
    let scale = 1.0 + q.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for (tk, qk) in t.iter().zip(q) {
        let p = law.eval(*tk);
        assert!((p.q - qk).abs() <= TOL * scale, "q({tk}) = {} vs {qk}", p.q);
    }
}

fn check_fd(law: &impl TimingLaw, t0: f64) {
    let h = 1e-6;
    let span = law.duration();
    for k in 0..40 {
        let t = t0 + span * (k as f64 + 0.43) / 40.0;
        let (a, b, c) = (law.eval(t - h), law.eval(t), law.eval(t + h));
        assert!(((c.q - a.q) / (2.0 * h) - b.qd).abs() <= 1e-5 * (1.0 + b.qd.abs()));
        assert!(((c.qd - a.qd) / (2.0 * h) - b.qdd).abs() <= 1e-5 * (1.0 + b.qdd.abs()));
    }
}

#[test]
fn computed_velocity_rule() {
    let t = [0.0, 1.0, 2.0, 4.0, 5.0];
    let q = [0.0, 2.0, 3.0, 1.0, 1.0];
    let v = computed_velocities(&t, &q, 0.5, -0.5).unwrap();
    // Slopes 2, 1, −1, 0: mean, sign change → 0, zero slope → 0.
    assert_eq!(v, vec![0.5, 1.5, 0.0, 0.0, -0.5]);
    let law = CubicSegments::with_computed_velocities(&t, &q, 0.5, -0.5).unwrap();
    check_interpolates(&law, &t, &q);
    for (tk, vk) in t.iter().zip(&v) {
        let (l, r) = sides(&law, *tk, 5.0);
        assert!((l.qd - vk).abs() < 1e-9 || *tk == 0.0);
        assert!((r.qd - vk).abs() < 1e-9 || *tk == 5.0);
        assert!((l.q - r.q).abs() < 1e-9);
    }
    check_fd(&law, 0.0);
    let imposed = CubicSegments::with_velocities(&t, &q, &[0.0, 1.0, -1.0, 0.0, 0.0]).unwrap();
    check_interpolates(&imposed, &t, &q);
    let (l, r) = sides(&imposed, 2.0, 5.0);
    assert!((l.qd + 1.0).abs() < 1e-9 && (r.qd + 1.0).abs() < 1e-9);
}

fn check_spline(s: &CubicSpline, t: &[f64], q: &[f64]) {
    check_interpolates(s, t, q);
    let span = t[t.len() - 1] - t[0];
    let scale = 1.0 + q.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for &tk in &s.times()[1..s.times().len() - 1] {
        let (l, r) = sides(s, tk, span);
        assert!((l.q - r.q).abs() <= 1e-9 * scale);
        // Over the 2e-12·span between the two sides, q̇ and q̈ change by up to q̈·2e and q⃛·2e.
        let e = 2e-12 * span;
        let tv = 1e-9 * scale + 2.0 * e * (l.qdd.abs() + r.qdd.abs());
        let ta = 1e-9 * scale + 2.0 * e * (l.qddd.abs() + r.qddd.abs());
        assert!((l.qd - r.qd).abs() <= tv, "velocity jump at {tk}");
        assert!((l.qdd - r.qdd).abs() <= ta, "acceleration jump at {tk}");
    }
    check_fd(s, t[0]);
}

#[test]
fn spline_end_conditions() {
    let t = [0.0, 0.7, 1.5, 2.0, 3.2];
    let q = [0.1, 1.0, -0.5, 0.3, 0.8];
    let nat = CubicSpline::new(&t, &q, EndConditions::Natural).unwrap();
    check_spline(&nat, &t, &q);
    assert!(nat.eval(0.0).qdd.abs() < TOL && nat.eval(3.2).qdd.abs() < TOL);
    let cl = CubicSpline::new(&t, &q, EndConditions::Clamped { v0: 0.4, v1: -0.2 }).unwrap();
    check_spline(&cl, &t, &q);
    assert!((cl.eval(0.0).qd - 0.4).abs() < TOL && (cl.eval(3.2).qd + 0.2).abs() < TOL);
    for pts in [2usize, 3, 5] {
        let (t, q) = (&t[..pts], &q[..pts]);
        let bc = EndConditions::Virtual {
            v0: 0.4,
            v1: -0.2,
            a0: 1.0,
            a1: -2.0,
        };
        let vi = CubicSpline::new(t, q, bc).unwrap();
        assert_eq!(vi.times().len(), pts + 2);
        check_spline(&vi, t, q);
        let (b, e) = (vi.eval(t[0]), vi.eval(t[pts - 1]));
        assert!(
            (b.qd - 0.4).abs() < TOL && (e.qd + 0.2).abs() < TOL,
            "{pts}: {b:?} {e:?}"
        );
        assert!(
            (b.qdd - 1.0).abs() < TOL && (e.qdd + 2.0).abs() < TOL,
            "{pts}: {b:?} {e:?}"
        );
    }
}

#[test]
fn invalid_knots_are_typed_errors() {
    let q = [0.0, 1.0, 2.0];
    for t in [[0.0, 2.0, 1.0], [0.0, 1.0, 1.0], [0.0, f64::NAN, 2.0]] {
        assert!(matches!(
            CubicSpline::new(&t, &q, EndConditions::Natural),
            Err(Error::InvalidArgument { .. })
        ));
        assert!(matches!(
            CubicSegments::with_computed_velocities(&t, &q, 0.0, 0.0),
            Err(Error::InvalidArgument { .. })
        ));
    }
    assert!(matches!(
        CubicSpline::new(&[0.0, 1.0], &[0.0], EndConditions::Natural),
        Err(Error::Dimension { .. })
    ));
    assert!(matches!(
        allocate(&[vec![0.0], vec![0.0]], TimeAllocation::Chord, 1.0),
        Err(Error::InvalidArgument { .. })
    ));
}

#[test]
fn time_allocation() {
    let pts = vec![vec![0.0, 0.0], vec![3.0, 4.0], vec![3.0, 5.0]];
    assert_eq!(
        allocate(&pts, TimeAllocation::Uniform, 2.0).unwrap(),
        vec![0.0, 1.0, 2.0]
    );
    let c = allocate(&pts, TimeAllocation::Chord, 6.0).unwrap();
    assert!((c[1] - 5.0).abs() < TOL && c[2] == 6.0);
    let p = allocate(&pts, TimeAllocation::Centripetal, 1.0).unwrap();
    let s5 = 5f64.sqrt();
    assert!((p[1] - s5 / (s5 + 1.0)).abs() < TOL);
}

/// Through step-like points (a move, a dwell, a move) the polynomial of degree N+3 with the
/// same end conditions wiggles on the dwells about twice as much as the spline (excess total
/// variation 2.3 against 1.1).
#[test]
fn global_polynomial_oscillates() {
    let t: Vec<f64> = (0..12).map(|k| k as f64).collect();
    let q = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0];
    let c = global_polynomial(&t, &q, (0.0, 0.0), (0.0, 0.0)).unwrap();
    let poly = |x: f64| c.iter().rev().fold(0.0, |acc, ck| acc * (x / 11.0) + ck);
    for (tk, qk) in t.iter().zip(&q) {
        // The monomial basis of degree 15 is ill conditioned (≈1e11): 1e-4 at the points.
        assert!(
            (poly(*tk) - qk).abs() < 1e-4,
            "polynomial misses the point at {tk}"
        );
    }
    let bc = EndConditions::Virtual {
        v0: 0.0,
        v1: 0.0,
        a0: 0.0,
        a1: 0.0,
    };
    let spline = CubicSpline::new(&t, &q, bc).unwrap();
    // Total variation ∫|q̇|dt: 2 for the monotone data; oscillation adds to it.
    let (mut tv_poly, mut tv_spline) = (0.0f64, 0.0f64);
    let (mut prev_p, mut prev_s) = (poly(0.0), spline.eval(0.0).q);
    for k in 1..=4400 {
        let x = 11.0 * k as f64 / 4400.0;
        let (p, sp) = (poly(x), spline.eval(x).q);
        tv_poly += (p - prev_p).abs();
        tv_spline += (sp - prev_s).abs();
        (prev_p, prev_s) = (p, sp);
    }
    println!("total variation (data: 2): polynomial {tv_poly}, spline {tv_spline}");
    assert!(
        tv_poly - 2.0 > 1.8 * (tv_spline - 2.0),
        "polynomial {tv_poly}, spline {tv_spline}"
    );
}

proptest! {
    #![proptest_config(arkad_testkit::strategies::config())]

    #[test]
    fn random_splines(dts in proptest::collection::vec(0.1..2.0f64, 1..12), seed in proptest::collection::vec(-2.0..2.0f64, 13),
                      v0 in -1.0..1.0f64, v1 in -1.0..1.0f64, a0 in -1.0..1.0f64, a1 in -1.0..1.0f64) {
        let mut t = vec![0.0];
        for d in &dts { t.push(t.last().unwrap() + d); }
        let q: Vec<f64> = seed[..t.len()].to_vec();
        for bc in [EndConditions::Natural, EndConditions::Clamped { v0, v1 }, EndConditions::Virtual { v0, v1, a0, a1 }] {
            let s = CubicSpline::new(&t, &q, bc).unwrap();
            check_spline(&s, &t, &q);
        }
        let seg = CubicSegments::with_computed_velocities(&t, &q, v0, v1).unwrap();
        check_interpolates(&seg, &t, &q);
    }
}
