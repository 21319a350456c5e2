//! Operational-space paths, Frenet frames, orientation interpolation and the conversion into
//! joint space.
//!
//! Tolerances: closed-form paths (line, arc) 1e-12; the spline path's arc-length
//! parametrisation 1e-9 (Gauss–Legendre on 16 sub-intervals, Newton inversion); derivatives
//! against central differences with step 1e-5 to 1e-5 relative (O(h²) truncation); IK poses
//! 1e-9 (the IK tolerance).

use arkad::kinematics::ee_pose;
use arkad::model::robots::builtin;
use arkad::spatial::slerp;
use arkad::trajectory::Arc;
use arkad::trajectory::BlendedPolyline;
use arkad::trajectory::Limits;
use arkad::trajectory::Line;
use arkad::trajectory::OrientationInterp;
use arkad::trajectory::Path;
use arkad::trajectory::SplinePath;
use arkad::trajectory::{frames_along, frenet};
use arkad::trajectory::{to_joint_space, CartesianTrajectory};
use arkad::trajectory::{DoubleS, Move};
use arkad::Error;
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

fn check_derivatives(path: &impl Path, tol: f64) {
    let len = path.length();
    let h = 1e-5 * len;
    for k in 1..60 {
        let s = len * (k as f64 + 0.31) / 61.0;
        let (a, b, c) = (path.at(s - h), path.at(s), path.at(s + h));
        assert!((b.dp.norm() - 1.0).abs() < 1e-9, "tangent not unit at {s}");
        let dp = (c.p - a.p) / (2.0 * h);
        let ddp = (c.dp - a.dp) / (2.0 * h);
        assert!((dp - b.dp).norm() < tol, "dp/ds at {s}: {dp} vs {}", b.dp);
        assert!(
            (ddp - b.ddp).norm() < tol * (1.0 + b.ddp.norm()),
            "d²p/ds² at {s}"
        );
    }
}

#[test]
fn line() {
    let (p0, p1) = (Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.4, -0.2, 0.3));
    let l = Line::new(p0, p1).unwrap();
    assert!((l.length() - 0.5).abs() < 1e-15);
    assert!((l.at(0.5).p - p1).norm() < 1e-15);
    check_derivatives(&l, 1e-9);
    assert!(matches!(
        Line::new(p0, p0),
        Err(Error::InvalidArgument { .. })
    ));
}

#[test]
fn arc_through_three_points() {
    // Quarter circles of radius 2 about (1, 1, 1) in a tilted plane.
    let c = Vector3::new(1.0, 1.0, 1.0);
    let r = Rotation3::from_euler_angles(0.3, -0.2, 0.7);
    let on = |th: f64| c + r * Vector3::new(2.0 * th.cos(), 2.0 * th.sin(), 0.0);
    let (p1, p2, p3) = (on(0.0), on(0.8), on(2.5));
    let arc = Arc::through(p1, p2, p3).unwrap();
    assert!((arc.centre() - c).norm() < 1e-12);
    assert!((arc.radius() - 2.0).abs() < 1e-12);
    assert!((arc.angle() - 2.5).abs() < 1e-12);
    assert!((arc.at(0.0).p - p1).norm() < 1e-12);
    assert!((arc.at(1.6).p - p2).norm() < 1e-12);
    assert!((arc.at(arc.length()).p - p3).norm() < 1e-12);
    check_derivatives(&arc, 1e-8);
    // Frenet frame: the normal points at the centre, curvature 1/ρ.
    let pt = arc.at(2.0);
    let f = frenet(&pt).unwrap();
    assert!((f.n - (c - pt.p) / 2.0).norm() < 1e-12);
    assert!((pt.ddp.norm() - 0.5).abs() < 1e-12);
    // More than half a turn (the middle point decides the way round).
    let big = Arc::through(on(0.0), on(3.0), on(5.0)).unwrap();
    assert!((big.angle() - 5.0).abs() < 1e-12);
    let e = Arc::through(p1, 0.5 * (p1 + p3), p3).unwrap_err();
    assert!(e.to_string().contains("collinear"), "{e}");
}

#[test]
fn spline_path_by_arc_length() {
    let pts = [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1.0, 0.5, 0.0),
        Vector3::new(2.0, 0.0, 0.5),
        Vector3::new(2.5, -1.0, 0.5),
        Vector3::new(3.0, -1.0, 1.5),
    ];
    let sp = SplinePath::through(&pts).unwrap();
    check_derivatives(&sp, 1e-6);
    // Passes through the points, in order, at increasing arc lengths.
    let n = 20000;
    let mut last_s = -1.0;
    for p in &pts {
        let (best_s, best) = (0..=n)
            .map(|k| {
                let s = sp.length() * k as f64 / n as f64;
                (s, (sp.at(s).p - p).norm())
            })
            .fold((0.0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        assert!(best < 2e-4, "misses {p}: {best}");
        assert!(best_s > last_s);
        last_s = best_s;
    }
    assert!((sp.at(0.0).p - pts[0]).norm() < 1e-12);
    assert!((sp.at(sp.length()).p - pts[4]).norm() < 1e-9);
    // The arc length is the integral of ‖dp‖: a polyline through fine samples is just shorter.
    let poly: f64 = (0..n)
        .map(|k| {
            let (a, b) = (
                sp.length() * k as f64 / n as f64,
                sp.length() * (k + 1) as f64 / n as f64,
            );
            (sp.at(b).p - sp.at(a).p).norm()
        })
        .sum();
    assert!(
        poly <= sp.length() + 1e-9 && sp.length() - poly < 1e-6,
        "{poly} vs {}",
        sp.length()
    );
    assert!(matches!(
        SplinePath::through(&[pts[0], pts[0]]),
        Err(Error::InvalidArgument { .. })
    ));
}

#[test]
fn frames_are_orthonormal_and_rotation_minimising_on_straight_parts() {
    let l = Line::new(Vector3::zeros(), Vector3::new(1.0, 2.0, 2.0)).unwrap();
    let s: Vec<f64> = (0..=50).map(|k| l.length() * k as f64 / 50.0).collect();
    let frames = frames_along(&l, &s);
    for f in &frames {
        assert!(!f.frenet);
        assert!((f.t.norm() - 1.0).abs() < 1e-12 && (f.n.norm() - 1.0).abs() < 1e-12);
        assert!(f.t.dot(&f.n).abs() < 1e-12 && (f.b - f.t.cross(&f.n)).norm() < 1e-12);
        // Along a line a rotation-minimising frame does not turn.
        assert!((f.n - frames[0].n).norm() < 1e-12);
    }
    // A path with an inflection (an S through the points): Frenet where curved, and the frame
    // never loses orthonormality.
    let sp = SplinePath::through(&[
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1.0, 1.0, 0.0),
        Vector3::new(2.0, 0.0, 0.0),
        Vector3::new(3.0, -1.0, 0.0),
        Vector3::new(4.0, 0.0, 0.0),
    ])
    .unwrap();
    let s: Vec<f64> = (0..=400).map(|k| sp.length() * k as f64 / 400.0).collect();
    let frames = frames_along(&sp, &s);
    assert!(frames.iter().any(|f| f.frenet));
    for f in &frames {
        assert!(f.t.dot(&f.n).abs() < 1e-9 && (f.n.norm() - 1.0).abs() < 1e-9);
        // Planar path: the binormal is ±z.
        assert!((f.b.z.abs() - 1.0).abs() < 1e-9);
    }
}

#[test]
fn orientation_interpolation_is_slerp() {
    let r0 = Rotation3::from_euler_angles(0.1, 0.4, -0.3);
    let r1 = Rotation3::from_euler_angles(-0.6, 0.2, 1.1);
    let o = OrientationInterp::new(r0, r1);
    let (q0, q1) = (
        UnitQuaternion::from_rotation_matrix(&r0),
        UnitQuaternion::from_rotation_matrix(&r1),
    );
    for k in 0..=10 {
        let sig = k as f64 / 10.0;
        let r = o.at(sig, 0.0, 0.0).rotation;
        let q = slerp(&q0, &q1, sig);
        assert!((r.matrix() - q.to_rotation_matrix().matrix()).norm() < 1e-12);
    }
    // ω against the derivative of R: Ṙ Rᵀ = [ω]× (σ̇ = 0.7).
    let (sig, sd, h) = (0.4, 0.7, 1e-6);
    let p = o.at(sig, sd, 0.0);
    let (a, b) = (
        o.at(sig - sd * h, 0.0, 0.0).rotation,
        o.at(sig + sd * h, 0.0, 0.0).rotation,
    );
    let rdot = (b.matrix() - a.matrix()) / (2.0 * h);
    let w = rdot * p.rotation.matrix().transpose();
    let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
    assert!((omega - p.omega).norm() < 1e-8, "{omega} vs {}", p.omega);
}

#[test]
fn cartesian_trajectory_and_joint_space() {
    let model = builtin("puma560").unwrap();
    let mut data = model.data();
    let q_start = [0.2, 0.6, -0.5, 0.3, 0.7, -0.2];
    let start = ee_pose(&model, &mut data, &q_start).unwrap();
    let p0 = start.translation.vector;
    let p2 = p0 + Vector3::new(0.05, 0.08, -0.04);
    let p1 = 0.5 * (p0 + p2) + Vector3::new(0.0, 0.0, 0.03);
    let arc = Arc::through(p0, p1, p2).unwrap();
    let lim = Limits::new(0.2, 0.5, 2.0);
    let law = DoubleS::min_time(Move::rest(0.0, arc.length()), lim).unwrap();
    let end_rot = start.rotation * Rotation3::from_euler_angles(0.1, -0.1, 0.2);
    let traj = CartesianTrajectory::new(arc, law, OrientationInterp::new(start.rotation, end_rot))
        .unwrap();
    let samples = traj.sample(0.01).unwrap();
    let last = samples.last().unwrap();
    assert!((last.p - p2).norm() < 1e-12);
    assert!((last.orientation.rotation.matrix() - end_rot.matrix()).norm() < 1e-12);
    for w in samples.windows(3) {
        let dt = w[2].t - w[0].t;
        if (w[1].t - w[0].t - 0.01).abs() > 1e-12 || (w[2].t - w[1].t - 0.01).abs() > 1e-12 {
            continue;
        }
        let v = (w[2].p - w[0].p) / dt;
        // Central difference over ±0.01 s: error up to j_max·dt²/6 ≈ 3.3e-5 m/s (plus curvature).
        assert!((v - w[1].v).norm() < 1e-4, "{v} vs {}", w[1].v);
        assert!(w[1].v.norm() <= 0.2 * (1.0 + 1e-9));
    }
    let joints = to_joint_space(&model, &samples, &q_start).unwrap();
    assert!(
        joints.violations.iter().all(|v| v.kind != "ik"),
        "{:?}",
        joints.violations
    );
    for (s, q) in samples.iter().zip(&joints.q) {
        let pose = ee_pose(&model, &mut data, q).unwrap();
        assert!((pose.translation.vector - s.p).norm() < 1e-9);
        assert!((pose.rotation.matrix() - s.orientation.rotation.matrix()).norm() < 1e-9);
    }
    // The branch is kept: consecutive configurations are close.
    for w in joints.q.windows(2) {
        let d: f64 = w[0]
            .iter()
            .zip(&w[1])
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(d < 0.1, "jump of {d} rad between samples");
    }
}

#[test]
fn blended_polyline() {
    let pts = [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(1.0, 1.0, 0.5),
        Vector3::new(2.0, 1.0, 0.5),
        Vector3::new(3.0, 1.0, 0.5),
    ];
    let rho = 0.2;
    let path = BlendedPolyline::new(&pts, rho).unwrap();
    // line, arc, line, arc, line, line: the collinear via point needs no blend.
    assert_eq!(path.pieces().len(), 6);
    assert!((path.at(0.0).p - pts[0]).norm() < 1e-15);
    assert!((path.at(path.length()).p - pts[4]).norm() < 1e-12);
    // C¹: position and tangent continuous at every junction.
    let mut s0 = 0.0;
    for piece in path.pieces() {
        let len = match piece {
            arkad::trajectory::Piece::Line(l) => l.length(),
            arkad::trajectory::Piece::Arc(a) => {
                assert!((a.radius() - rho).abs() < 1e-12);
                a.length()
            }
        };
        s0 += len;
        if s0 < path.length() - 1e-9 {
            let (l, r) = (path.at(s0 - 1e-9), path.at(s0 + 1e-9));
            assert!(
                (l.p - r.p).norm() < 1e-8 && (l.dp - r.dp).norm() < 1e-7,
                "junction at {s0}"
            );
        }
    }
    // Within ρ(1/cos(θ/2) − 1) of each corner.
    for (k, theta) in [
        (1usize, std::f64::consts::FRAC_PI_2),
        (2, std::f64::consts::FRAC_PI_2),
    ] {
        let bound = rho * (1.0 / (theta / 2.0).cos() - 1.0);
        let best = (0..=20000)
            .map(|i| (path.at(path.length() * i as f64 / 20000.0).p - pts[k]).norm())
            .fold(f64::INFINITY, f64::min);
        assert!((best - bound).abs() < 1e-4, "corner {k}: {best} vs {bound}");
    }
    assert!(matches!(
        BlendedPolyline::new(&pts, 0.8),
        Err(Error::InvalidArgument { .. })
    ));
}
