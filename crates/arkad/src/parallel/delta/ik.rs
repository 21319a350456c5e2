//! Inverse kinematics of the delta robot in closed form, arm by arm.
//!
//! In the plane of arm `i` (coordinates rotated by `−φᵢ`, so that the arm lies along +x) let
//! the platform position be `(x, y, z)`. The lower arm joins the elbow
//! `E = (R + a cos θ, 0, −a sin θ)` to the platform joint `(x + r, y, z)`, so
//! `‖E − (x + r, y, z)‖² = b²` reads, with `u = R − r − x`,
//!
//! ```text
//! A cos θ + B sin θ = C,    A = 2au,  B = 2az,  C = b² − a² − u² − y² − z²          (1)
//! θ = atan2(B, A) ± acos(C / √(A² + B²))
//! ```
//!
//! (the circle of the elbow meets the sphere of the lower arm; R. L. Williams II, "The Delta
//! parallel robot: kinematics solutions", 2016, §3). The arm reaches the position iff
//! `|C| ≤ √(A² + B²)`. Of the two angles, the physically valid branch is the one with the
//! elbow **outside** — the larger `R + a cos θ` — which is how delta robots are assembled;
//! the other folds the upper arm in under the base. Where `|C| = √(A² + B²)` the two
//! branches merge: the lower arm lies in the plane of the upper arm's motion (a serial
//! singularity, see [`super::jacobian`]), and `acos` loses half the digits there.

use nalgebra::Vector3;

use super::DeltaRobot;
use crate::error::{check_finite, Result};

/// Whether a position can be reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DeltaIkStatus {
    /// Every arm reaches it within the actuator range.
    Reachable,
    /// Every arm reaches it, but arm `arm` only at `angle`, outside the actuator range.
    OutOfLimits {
        /// The first such arm, 0–2.
        arm: usize,
        /// Its angle, rad.
        angle: f64,
    },
    /// Arm `arm` cannot reach it: the lower arm would have to be longer or shorter.
    Unreachable {
        /// The first such arm, 0–2.
        arm: usize,
    },
    /// Every arm reaches it, but only in the mirror assembly (a point above the base): the
    /// forward kinematics of the angles, the check every answer passes, puts the platform at
    /// `reached` instead, where the robot is assembled.
    MirrorAssembly {
        /// Where the angles put the platform (m).
        reached: Vector3<f64>,
    },
}

/// The actuator angles for a platform position.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct DeltaIk {
    /// `θᵢ`, rad, in `(−π, π]`; NaN for an arm that cannot reach.
    pub angles: [f64; 3],
    /// Reachable, out of the actuator range, or unreachable.
    pub status: DeltaIkStatus,
}

impl DeltaIk {
    /// Whether the position is reachable within the actuator range.
    pub fn reachable(&self) -> bool {
        self.status == DeltaIkStatus::Reachable
    }
}

/// The residual `A cos θ + B sin θ − C` of eq. 1 (module docs) for arm angle `theta`, with
/// `(x, y, z)` in the arm's plane coordinates: zero when `theta` is one of the arm's two IK
/// roots. The direct kinematics checks its answers with it.
pub(crate) fn arm_equation_residual(robot: &DeltaRobot, x: f64, y: f64, z: f64, theta: f64) -> f64 {
    let (ca, cb, cc) = arm_coefficients(robot, x, y, z);
    (ca * theta.cos() + cb * theta.sin() - cc).abs()
}

/// `(A, B, C)` of eq. 1 (module docs) for the arm-plane coordinates `(x, y, z)`.
fn arm_coefficients(robot: &DeltaRobot, x: f64, y: f64, z: f64) -> (f64, f64, f64) {
    let (a, b) = (robot.upper_arm(), robot.lower_arm());
    let u = robot.base_radius() - robot.platform_radius() - x;
    (
        2.0 * a * u,
        2.0 * a * z,
        b * b - a * a - u * u - y * y - z * z,
    )
}

/// The angle of one arm (elbow-out branch), or `None` if it cannot reach; `(x, y, z)` in
/// the arm's plane coordinates (module docs, eq. 1).
pub(crate) fn arm_angle(robot: &DeltaRobot, x: f64, y: f64, z: f64) -> Option<f64> {
    let (ca, cb, cc) = arm_coefficients(robot, x, y, z);
    let rho = ca.hypot(cb);
    if !(cc.abs() <= rho) || rho == 0.0 {
        return None;
    }
    let psi = cb.atan2(ca);
    let delta = (cc / rho).clamp(-1.0, 1.0).acos();
    let wrap = |t: f64| {
        let w = (t + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        if w <= -std::f64::consts::PI {
            w + std::f64::consts::TAU
        } else {
            w
        }
    };
    let (t1, t2) = (wrap(psi + delta), wrap(psi - delta));
    Some(
        if t1.cos() > t2.cos() || (t1.cos() == t2.cos() && t1.abs() <= t2.abs()) {
            t1
        } else {
            t2
        },
    )
}

/// Inverse kinematics: the three actuator angles for platform position `position` (base
/// frame, m), elbow-out branch, with the reachability as a status. Allocation-free.
///
/// Errors: a non-finite position.
///
/// ```
/// use arkad::parallel::{delta_ik, robots};
/// use nalgebra::Vector3;
///
/// let delta = robots::delta("delta").unwrap();
/// let ik = delta_ik(&delta, &Vector3::new(0.0, 0.0, -0.75)).unwrap();
/// assert!(ik.reachable());
/// // Straight below the centre, the three arms are symmetric.
/// assert!((ik.angles[0] - ik.angles[1]).abs() < 1e-12 && (ik.angles[0] - ik.angles[2]).abs() < 1e-12);
/// ```
pub fn delta_ik(robot: &DeltaRobot, position: &Vector3<f64>) -> Result<DeltaIk> {
    check_finite("position", position.as_slice())?;
    let mut angles = [f64::NAN; 3];
    let mut status = DeltaIkStatus::Reachable;
    let [lo, hi] = robot.angle_limits();
    for (i, (c, s)) in DeltaRobot::directions().iter().enumerate() {
        // Rz(−φᵢ)·p
        let x = c * position.x + s * position.y;
        let y = -s * position.x + c * position.y;
        match arm_angle(robot, x, y, position.z) {
            Some(t) => {
                angles[i] = t;
                if status == DeltaIkStatus::Reachable && !(lo..=hi).contains(&t) {
                    status = DeltaIkStatus::OutOfLimits { arm: i, angle: t };
                }
            }
            None => {
                if !matches!(status, DeltaIkStatus::Unreachable { .. }) {
                    status = DeltaIkStatus::Unreachable { arm: i };
                }
            }
        }
    }
    if !matches!(status, DeltaIkStatus::Unreachable { .. }) {
        // The opposite map: the answer must put the platform back at `position`.
        let fk = super::fk::delta_fk(robot, &angles)?;
        let scale = robot.upper_arm() + robot.lower_arm() + robot.base_radius();
        if fk.position.iter().all(|v| v.is_finite())
            && (fk.position - position).amax() > ROUND_TRIP_TOLERANCE * scale
        {
            status = DeltaIkStatus::MirrorAssembly {
                reached: fk.position,
            };
        }
    }
    Ok(DeltaIk { angles, status })
}

/// How far (relative to the robot's size) the forward kinematics of an IK answer may land from
/// the target: rounding, with `acos` losing half the digits near the serial singularity,
/// stays near 1e-8; the mirror assembly is off by twice the height above the base.
const ROUND_TRIP_TOLERANCE: f64 = 1e-6;
