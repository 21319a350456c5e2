//! Linear micro-interpolation: IK at knots, joints linear in time between them.
//!
//! Tolerances: knot poses 1e-9 m (the IK tolerance); the convergence order from the ratio of
//! the maximum deviations at knot periods h and h/2, which tends to 4 for an O(h²) error: the
//! test accepts [3.5, 4.5] at h = 0.1 s on a 1 s quintic arc (the h³ term and where the knots
//! fall move it by a few per cent).

use arkad::kinematics::ee_pose;
use arkad::model::robots::builtin;
use arkad::trajectory::Arc;
use arkad::trajectory::CartesianTrajectory;
use arkad::trajectory::OrientationInterp;
use arkad::trajectory::Path;
use arkad::trajectory::{micro_interpolate, spacing_for_tolerance};
use arkad::trajectory::{Point, TimingLaw};
use arkad::trajectory::{PolyKind, Polynomial};
use arkad::{Error, Model};
use nalgebra::{Rotation3, Vector3};

const Q_START: [f64; 6] = [0.2, 0.6, -0.5, 0.3, 0.7, -0.2];

/// A 1 s arc of about 0.2 m on the Puma with a 0.3 rad orientation change, quintic timing.
fn trajectory(model: &Model) -> CartesianTrajectory<Arc, Polynomial> {
    let mut data = model.data();
    let start = ee_pose(model, &mut data, &Q_START).unwrap();
    let p0 = start.translation.vector;
    let p2 = p0 + Vector3::new(0.12, 0.15, -0.06);
    let p1 = 0.5 * (p0 + p2) + Vector3::new(0.0, 0.0, 0.05);
    let arc = Arc::through(p0, p1, p2).unwrap();
    let law = Polynomial::new(
        PolyKind::Quintic,
        Point::at_rest(0.0),
        Point::at_rest(arc.length()),
        1.0,
    )
    .unwrap();
    let end_rot = start.rotation * Rotation3::from_euler_angles(0.1, -0.2, 0.2);
    CartesianTrajectory::new(arc, law, OrientationInterp::new(start.rotation, end_rot)).unwrap()
}

#[test]
fn knots_lie_on_the_path_and_the_deviation_is_second_order() {
    let model = builtin("puma560").unwrap();
    let traj = trajectory(&model);
    let dt = 0.001;
    let mut devs = Vec::new();
    for h in [0.2, 0.1, 0.05] {
        let r = micro_interpolate(&model, &traj, &Q_START, h, dt).unwrap();
        assert!(r.ik_failures.is_empty(), "h = {h}: {:?}", r.ik_failures);
        assert!(
            r.knot_position_error < 1e-9,
            "h = {h}: {}",
            r.knot_position_error
        );
        assert_eq!(r.t.len(), 1001);
        // Control samples that coincide with knots reproduce the path (IK tolerance).
        for (i, &t) in r.t.iter().enumerate() {
            if r.knot_t.iter().any(|&k| (k - t).abs() < 1e-12) {
                assert!(r.position_deviation[i] < 1e-9, "t = {t}");
                assert!(r.orientation_deviation[i] < 1e-9, "t = {t}");
            }
        }
        devs.push((r.max_position_deviation, r.max_orientation_deviation));
    }
    for w in devs.windows(2) {
        let ratio = w[0].0 / w[1].0;
        assert!(
            (3.5..=4.5).contains(&ratio),
            "position ratio {ratio}: {devs:?}"
        );
        let ratio = w[0].1 / w[1].1;
        assert!(
            (3.5..=4.5).contains(&ratio),
            "orientation ratio {ratio}: {devs:?}"
        );
    }
    // At the control period every sample is a knot: only the IK error is left.
    let exact = micro_interpolate(&model, &traj, &Q_START, dt, dt).unwrap();
    assert!(exact.max_position_deviation < 1e-9);
}

#[test]
fn the_tolerance_mode_meets_the_tolerance() {
    let model = builtin("puma560").unwrap();
    let traj = trajectory(&model);
    for tol in [1e-3, 1e-4, 1e-5] {
        let c = spacing_for_tolerance(&model, &traj, &Q_START, tol, 0.002).unwrap();
        assert!(c.met, "{tol}: {:?}", c.evaluations);
        assert!(c.result.max_position_deviation <= tol);
        // Some larger period was tried and failed, so the choice is not trivially small.
        let h = c.result.knot_spacing;
        assert!(
            c.evaluations.iter().any(|&(s, d, _)| s > h && d > tol) || h >= traj.law.duration(),
            "{tol}: {:?}",
            c.evaluations
        );
    }
}

#[test]
fn bad_periods_are_rejected() {
    let model = builtin("puma560").unwrap();
    let traj = trajectory(&model);
    for h in [0.0, -0.1, f64::NAN] {
        assert!(matches!(
            micro_interpolate(&model, &traj, &Q_START, h, 0.01),
            Err(Error::InvalidArgument { .. })
        ));
    }
    assert!(matches!(
        micro_interpolate(&model, &traj, &[0.0; 5], 0.1, 0.01),
        Err(Error::Dimension { .. })
    ));
}
