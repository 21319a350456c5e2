//! Linear micro-interpolation of an operational-space trajectory: inverse kinematics only at
//! coarse knots, joint values linearly interpolated in time at the control rate in between
//! (the two-rate scheme of Siciliano et al. 2009, §4.3 end, and Biagiotti & Melchiorri 2008,
//! §8.6: the trajectory generator runs slower than the servo loop).
//!
//! Between two knots the joints move on a straight segment of joint space, so the end effector
//! leaves the true path. With knot period `h` the deviation is the linear-interpolation error of
//! the smooth map `t ↦ x(q(t))`: at most `h²/8 · max‖d²x/dt²‖` plus the error of the knots
//! themselves (the IK tolerance), i.e. O(h²) (Burden & Faires, *Numerical Analysis*, Thm 3.3
//! with n = 1). [`micro_interpolate`] measures it at every control sample;
//! [`spacing_for_tolerance`] chooses a knot period whose measured deviation meets a tolerance.
//!
//! Deviation at control time `t`: `‖p(q̂(t)) − p*(t)‖` (m) and the angle of
//! `R(q̂(t))ᵀ R*(t)` (rad), with `p*`, `R*` the true trajectory at the same instant — the
//! tracking deviation, an upper bound on the distance to the nearest point of the path.

use nalgebra::Translation3;

use super::operational::CartesianTrajectory;
use super::path::Path;
use super::TimingLaw;
use crate::error::{Error, Result};
use crate::ik::{IkSettings, IkSolver, IkStatus};
use crate::kinematics::ee_pose;
use crate::spatial::{log_so3, Transform};
use crate::Model;

/// Bisection steps of [`spacing_for_tolerance`] after the halving has bracketed the tolerance.
pub const TOLERANCE_BISECTION_STEPS: usize = 8;

/// A knot-sampled, linearly interpolated joint trajectory and its Cartesian deviation.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct MicroInterpolation {
    /// The knot period `h` (s); the last segment may be shorter.
    pub knot_spacing: f64,
    /// Knot times (s): `0, h, 2h, …` and the end time.
    pub knot_t: Vec<f64>,
    /// IK solution at each knot.
    pub knot_q: Vec<Vec<f64>>,
    /// Knot indices whose IK did not converge (their best configuration is kept).
    pub ik_failures: Vec<usize>,
    /// The largest position error of a knot pose (m): the IK residual.
    pub knot_position_error: f64,
    /// Control sample times (s).
    pub t: Vec<f64>,
    /// Interpolated joint values at each control sample.
    pub q: Vec<Vec<f64>>,
    /// Position deviation from the true trajectory at each control sample (m).
    pub position_deviation: Vec<f64>,
    /// Orientation deviation at each control sample (rad).
    pub orientation_deviation: Vec<f64>,
    /// Maximum of `position_deviation` (m).
    pub max_position_deviation: f64,
    /// Maximum of `orientation_deviation` (rad).
    pub max_orientation_deviation: f64,
}

/// The knot period chosen for a tolerance and every evaluation that led to it.
#[derive(Clone, Debug, PartialEq)]
pub struct SpacingChoice {
    /// Whether the measured maximum position deviation of `result` meets the tolerance.
    pub met: bool,
    /// The interpolation at the chosen period (the largest measured one that met the
    /// tolerance; when none did, the smallest tried).
    pub result: MicroInterpolation,
    /// `(knot period, max position deviation, max orientation deviation)` of every
    /// evaluation, in order.
    pub evaluations: Vec<(f64, f64, f64)>,
}

/// The true pose of the trajectory at time `t`.
fn pose_at<P: Path, L: TimingLaw>(traj: &CartesianTrajectory<P, L>, t: f64) -> Transform {
    let len = traj.path.length();
    let s = traj.law.eval(t).q.clamp(0.0, len);
    let sigma = if len > 0.0 { s / len } else { 1.0 };
    let p = traj.path.at(s).p;
    Transform::from_parts(
        Translation3::from(p),
        traj.orientation.at(sigma, 0.0, 0.0).rotation,
    )
}

/// Times `0, step, 2·step, …` and `end` (the last kept only when it is not within 1e-12·end
/// of the previous one).
fn grid(end: f64, step: f64) -> Vec<f64> {
    let n = (end / step).floor() as usize;
    let mut ts: Vec<f64> = (0..=n).map(|k| k as f64 * step).collect();
    if end - ts[ts.len() - 1] > 1e-12 * end.max(1.0) {
        ts.push(end);
    }
    ts
}

fn check_step(what: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            what,
            format!("{v} (must be finite and > 0)"),
        ))
    }
}

/// IK at knots every `knot_spacing` seconds (seeded by `seed`, then by the previous knot so the
/// branch stays continuous), joint values linearly interpolated in time at every `control_dt`,
/// and the Cartesian deviation from the true trajectory at each control sample.
///
/// Errors: a non-positive or non-finite period, a seed of the wrong length, or more than 10⁷
/// samples. A knot whose IK does not converge is listed in
/// [`MicroInterpolation::ik_failures`].
pub fn micro_interpolate<P: Path, L: TimingLaw>(
    model: &Model,
    traj: &CartesianTrajectory<P, L>,
    seed: &[f64],
    knot_spacing: f64,
    control_dt: f64,
) -> Result<MicroInterpolation> {
    check_step("knot spacing", knot_spacing)?;
    check_step("control dt", control_dt)?;
    model.check_q("seed", seed)?;
    let end = traj.law.duration();
    if end / control_dt.min(knot_spacing) > 1e7 {
        return Err(Error::invalid("control dt", "more than 10⁷ samples"));
    }
    let mut solver = IkSolver::new(model, IkSettings::default())?;
    let mut data = model.data();
    let knot_t = grid(end, knot_spacing);
    let mut knot_q = Vec::with_capacity(knot_t.len());
    let mut ik_failures = Vec::new();
    let mut knot_position_error: f64 = 0.0;
    let mut prev = seed.to_vec();
    for (k, &t) in knot_t.iter().enumerate() {
        let target = pose_at(traj, t);
        let report = solver.solve(&target, Some(&prev))?;
        if report.status != IkStatus::Converged {
            ik_failures.push(k);
        }
        prev = solver.q().to_vec();
        let reached = ee_pose(model, &mut data, &prev)?;
        knot_position_error = knot_position_error
            .max((reached.translation.vector - target.translation.vector).norm());
        knot_q.push(prev.clone());
    }
    let t = grid(end, control_dt);
    let n = model.nq();
    let mut q = Vec::with_capacity(t.len());
    let mut position_deviation = Vec::with_capacity(t.len());
    let mut orientation_deviation = Vec::with_capacity(t.len());
    let mut seg = 0;
    let mut qi = vec![0.0; n];
    for &ti in &t {
        while seg + 2 < knot_t.len() && ti > knot_t[seg + 1] {
            seg += 1;
        }
        let (ta, tb) = (knot_t[seg], knot_t[(seg + 1).min(knot_t.len() - 1)]);
        let lambda = if tb > ta {
            ((ti - ta) / (tb - ta)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (qa, qb) = (&knot_q[seg], &knot_q[(seg + 1).min(knot_q.len() - 1)]);
        for j in 0..n {
            qi[j] = qa[j] + lambda * (qb[j] - qa[j]);
        }
        let reached = ee_pose(model, &mut data, &qi)?;
        let target = pose_at(traj, ti);
        position_deviation.push((reached.translation.vector - target.translation.vector).norm());
        // The norm of the log, not `angle()`: acos loses half the digits near the identity.
        orientation_deviation.push(log_so3(&(reached.rotation.inverse() * target.rotation)).norm());
        q.push(qi.clone());
    }
    let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    Ok(MicroInterpolation {
        knot_spacing,
        max_position_deviation: max(&position_deviation),
        max_orientation_deviation: max(&orientation_deviation),
        knot_t,
        knot_q,
        ik_failures,
        knot_position_error,
        t,
        q,
        position_deviation,
        orientation_deviation,
    })
}

/// The largest knot period (s) whose measured maximum position deviation is at most
/// `tolerance` (m), searched by halving from the whole duration down to `control_dt`, then by
/// [`TOLERANCE_BISECTION_STEPS`] bisections between the last period that failed and the first
/// that met it. The deviation is not strictly monotone in the period (knots fall differently on
/// the path), so the result is a period that was measured to meet the tolerance, not a proof
/// that no larger one does. At `control_dt` every control sample is a knot, so the tolerance
/// fails there only when IK does ([`SpacingChoice::met`] = false).
pub fn spacing_for_tolerance<P: Path, L: TimingLaw>(
    model: &Model,
    traj: &CartesianTrajectory<P, L>,
    seed: &[f64],
    tolerance: f64,
    control_dt: f64,
) -> Result<SpacingChoice> {
    check_step("tolerance", tolerance)?;
    check_step("control dt", control_dt)?;
    let mut evaluations = Vec::new();
    let mut eval = |h: f64| -> Result<MicroInterpolation> {
        let r = micro_interpolate(model, traj, seed, h, control_dt)?;
        evaluations.push((h, r.max_position_deviation, r.max_orientation_deviation));
        Ok(r)
    };
    let meets = |r: &MicroInterpolation| r.max_position_deviation <= tolerance;
    let mut h = traj.law.duration().max(control_dt);
    let mut r = eval(h)?;
    let mut h_fail = None;
    while !meets(&r) && h > control_dt {
        h_fail = Some(h);
        h = (0.5 * h).max(control_dt);
        r = eval(h)?;
    }
    if !meets(&r) {
        return Ok(SpacingChoice {
            met: false,
            result: r,
            evaluations,
        });
    }
    let mut best = r;
    if let Some(mut fail) = h_fail {
        let mut pass = h;
        for _ in 0..TOLERANCE_BISECTION_STEPS {
            let mid = 0.5 * (pass + fail);
            let r = eval(mid)?;
            if meets(&r) {
                pass = mid;
                best = r;
            } else {
                fail = mid;
            }
        }
    }
    Ok(SpacingChoice {
        met: true,
        result: best,
        evaluations,
    })
}
