//! Trajectory planning: timing laws, multi-point joint trajectories, operational-space paths
//! and time-optimal jerk-limited motion.
//!
//! A trajectory is a path and a timing law (Siciliano et al. 2009, *Robotics: Modelling,
//! Planning and Control*, ch. 4; Biagiotti & Melchiorri 2008, *Trajectory Planning for
//! Automatic Machines and Robots*, "B&M" below). Every type here can be evaluated at any time
//! `t` — position, velocity, acceleration and jerk — sampled at a step `Δt`.
//!
//! | module | what |
//! |---|---|
//! | `polynomial.rs` | cubic, quintic and 7th-order point-to-point laws |
//! | `trapezoidal.rs` | trapezoidal velocity: from duration and acceleration or velocity, or minimum time |
//! | `double_s.rs` | double-S (jerk-limited) with boundary velocities, minimum time or stretched |
//! | `piecewise.rs` | the constant-jerk segments trapezoidal and double-S laws are made of |
//! | `sync.rs` | n joints finishing together (time or phase synchronisation) |
//! | `multipoint.rs` | cubic segments through via points, imposed or computed velocities |
//! | `spline.rs` | cubic splines (natural, clamped, virtual points), O(N) |
//! | `knots.rs` | time allocation of the knots: uniform, chord length, centripetal |
//! | `path.rs`, `line.rs`, `arc.rs`, `spline_path.rs` | operational-space paths by arc length |
//! | `composite.rs` | segments through via points with circular blends |
//! | `frenet.rs` | Frenet frames, rotation-minimising where undefined |
//! | `orientation.rs` | orientation interpolation (axis-angle, = slerp) |
//! | `operational.rs` | path + timing law + orientation, sampled; joint space by IK with violations |
//! | `micro_interpolation.rs` | IK at coarse knots, joints linear in time between them; deviation and knot period for a tolerance |
//! | [`otg`] | time-optimal state-to-state jerk-limited motion of n joints (the Ruckig problem) |
//! | [`topp`] | time-optimal parameterisation of a joint path under velocity, acceleration and torque limits (TOPP-RA) |
//! | `sample.rs` | sampling at a step Δt, CSV |
//!
//! Conventions: time in s; joint values in rad or m; outside `[0, T]` a law holds its boundary
//! state (positions continue with the boundary velocity only where a type says so).

pub(crate) mod arc;
pub(crate) mod composite;
pub(crate) mod double_s;
pub(crate) mod frenet;
pub(crate) mod knots;
pub(crate) mod line;
pub(crate) mod micro_interpolation;
pub(crate) mod multipoint;
pub(crate) mod operational;
pub(crate) mod orientation;
pub mod otg;
pub(crate) mod path;
pub(crate) mod piecewise;
pub(crate) mod polynomial;
pub(crate) mod sample;
pub(crate) mod spline;
pub(crate) mod spline_path;
pub(crate) mod sync;
pub mod topp;
pub(crate) mod trapezoidal;
pub use arc::Arc;
pub use composite::{BlendedPolyline, Piece};
pub use double_s::{DoubleS, Move, Reversal};
pub use frenet::{frames_along, frenet, Frame, MIN_CURVATURE};
pub use knots::{allocate, TimeAllocation};
pub use line::Line;
pub use micro_interpolation::{
    micro_interpolate, spacing_for_tolerance, MicroInterpolation, SpacingChoice,
    TOLERANCE_BISECTION_STEPS,
};
pub use multipoint::{computed_velocities, CubicSegments};
pub use operational::{to_joint_space, CartesianSample, CartesianTrajectory, JointPath, Violation};
pub use orientation::{OrientationInterp, OrientationPoint};
pub use path::{Path, PathPoint};
pub use piecewise::{Piecewise, MAX_PIECES};
pub use polynomial::{PolyKind, Polynomial};
pub use sample::{sample, Samples, MAX_SAMPLE_BYTES};
pub use spline::{global_polynomial, CubicSpline, EndConditions};
pub use spline_path::SplinePath;
pub use sync::{synchronise, JointLaw, LawKind, SyncOptions};
pub use trapezoidal::Trapezoidal;

/// Position, velocity, acceleration and jerk of one coordinate at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Point {
    /// Position (rad or m).
    pub q: f64,
    /// Velocity.
    pub qd: f64,
    /// Acceleration.
    pub qdd: f64,
    /// Jerk.
    pub qddd: f64,
}

impl Point {
    /// A point at rest at `q`.
    pub fn at_rest(q: f64) -> Self {
        Self {
            q,
            ..Self::default()
        }
    }
}

/// A timing law of one coordinate: `q(t)` on `[0, T]`.
pub trait TimingLaw {
    /// The duration `T` (s).
    fn duration(&self) -> f64;
    /// The point at time `t`, clamped to `[0, T]`.
    fn eval(&self, t: f64) -> Point;
}

/// A multi-joint trajectory: one [`Point`] per joint at any time.
pub trait Trajectory {
    /// Number of joints.
    fn dofs(&self) -> usize;
    /// Duration (s).
    fn duration(&self) -> f64;
    /// Writes the point of every joint at time `t` into `out` (length [`Self::dofs`]).
    fn eval_into(&self, t: f64, out: &mut [Point]);
}

/// n joints, each following its own timing law (after synchronisation all of one duration).
#[derive(Clone, Debug, PartialEq)]
pub struct JointLaws<L> {
    /// One law per joint.
    pub laws: Vec<L>,
}

impl<L: TimingLaw> Trajectory for JointLaws<L> {
    fn dofs(&self) -> usize {
        self.laws.len()
    }

    fn duration(&self) -> f64 {
        self.laws
            .iter()
            .map(TimingLaw::duration)
            .fold(0.0, f64::max)
    }

    fn eval_into(&self, t: f64, out: &mut [Point]) {
        for (o, l) in out.iter_mut().zip(&self.laws) {
            *o = l.eval(t);
        }
    }
}

impl Trajectory for otg::OtgTrajectory {
    fn dofs(&self) -> usize {
        self.profiles.len()
    }

    fn duration(&self) -> f64 {
        self.duration
    }

    fn eval_into(&self, t: f64, out: &mut [Point]) {
        let t = t.clamp(0.0, self.duration);
        for (o, p) in out.iter_mut().zip(&self.profiles) {
            let [q, qd, qdd, qddd] = p.eval(t);
            *o = Point { q, qd, qdd, qddd };
        }
    }
}

/// Checks that a value is finite and positive.
pub(crate) fn check_positive(what: &str, v: f64) -> crate::Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(crate::Error::invalid(
            what,
            format!("{v} (must be finite and > 0)"),
        ))
    }
}

/// Checks that a law built from finite data can be evaluated: at its knots `times` and the
/// middle of each interval every position, velocity, acceleration and jerk is finite. Values
/// near the top of the double range (a spline through ±1e308) overflow in the coefficients
/// even though every input is finite; the answer would be NaN.
pub(crate) fn check_representable(
    law: &impl TimingLaw,
    times: &[f64],
    what: &str,
) -> crate::Result<()> {
    let finite = |p: Point| [p.q, p.qd, p.qdd, p.qddd].iter().all(|v| v.is_finite());
    let mids = times.windows(2).map(|w| 0.5 * (w[0] + w[1]));
    match times
        .iter()
        .copied()
        .chain(mids)
        .find(|&t| !finite(law.eval(t)))
    {
        None => Ok(()),
        Some(t) => Err(crate::Error::invalid(
            what,
            format!(
                "the trajectory overflows the double range at t = {t} (its values or their \
                 derivatives are not finite): scale the values down"
            ),
        )),
    }
}

/// Checks that a value is finite.
pub(crate) fn check_finite1(what: &str, v: f64) -> crate::Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(crate::Error::invalid(what, format!("{v} (must be finite)")))
    }
}

/// Kinematic limits of one coordinate; `f64::INFINITY` means "no limit".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// `|q̇| ≤ velocity`.
    pub velocity: f64,
    /// `|q̈| ≤ acceleration`.
    pub acceleration: f64,
    /// `|q⃛| ≤ jerk`.
    pub jerk: f64,
}

impl Default for Limits {
    /// No limit at all.
    fn default() -> Self {
        Self {
            velocity: f64::INFINITY,
            acceleration: f64::INFINITY,
            jerk: f64::INFINITY,
        }
    }
}

impl Limits {
    /// Limits on velocity, acceleration and jerk.
    pub fn new(velocity: f64, acceleration: f64, jerk: f64) -> Self {
        Self {
            velocity,
            acceleration,
            jerk,
        }
    }

    /// Checks that every limit is positive (infinite means none).
    pub fn validate(&self) -> crate::Result<()> {
        for (name, v) in [
            ("velocity limit", self.velocity),
            ("acceleration limit", self.acceleration),
            ("jerk limit", self.jerk),
        ] {
            if v.is_nan() || v <= 0.0 {
                return Err(crate::Error::invalid(name, format!("{v} (must be > 0)")));
            }
        }
        Ok(())
    }
}
