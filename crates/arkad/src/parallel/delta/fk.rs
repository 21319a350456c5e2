//! Direct kinematics of the delta robot in closed form: the intersection of three spheres.
//!
//! With the actuator angles known, each platform joint lies on a sphere of radius `b` (the
//! lower arm) about its elbow, so the platform centre `p` lies on the sphere of radius `b`
//! about `cᵢ = Eᵢ(θᵢ) − Rz(φᵢ)·(r, 0, 0)`. Three equal spheres meet in the two points
//! (trilateration in the frame of the centres: `eₓ` towards `c₂`, `e_y` in their plane,
//! `e_z = eₓ × e_y`; `d = ‖c₂ − c₁‖`, `i = eₓ·(c₃ − c₁)`, `j = e_y·(c₃ − c₁)`):
//!
//! ```text
//! x = d/2,   y = (i² + j² − 2ix) / (2j),   z = ±√(b² − x² − y²),
//! p = c₁ + x eₓ + y e_y + z e_z
//! ```
//!
//! (Williams, "The Delta parallel robot: kinematics solutions", 2016, §4; Zsombor-Murray
//! 2004). The two points are mirror images in the plane of the centres; the physically valid
//! branch is the one **below** it (the platform hangs under the elbows), the lower in base z.
//! No assembly exists when `b² < x² + y²`.
//!
//! # Conditioning
//!
//! The spheres' normals at `p` are the lower-arm directions `(p − cᵢ)/b`; when they are
//! nearly coplanar (the platform near the plane of the centres, `z → 0`) the intersection is
//! ill-conditioned: an error `ε` in the centres moves `p` by about `κ·ε`, with `κ` the
//! condition number of the matrix of those directions, the same matrix whose singularity is
//! the robot's parallel singularity ([`super::jacobian`]). [`DeltaFk::conditioning`]
//! reports `κ`; round trips hold to `κ·1e-16·b`.
//!
//! # The check by the inverse map
//!
//! Before it is returned, every answer is checked by the inverse kinematics: each input
//! angle `θᵢ` must be a root of the arm's closed-form IK equation at `p` (eq. 1 of
//! [`super::ik`], `A cos θ + B sin θ = C`, whose two roots are the elbow-out angle
//! [`super::delta_ik`] returns and the folded one), to [`DELTA_FK_CHECK_TOLERANCE`]
//! relative to the squared size of the robot. The check is made on the equation rather than
//! on the angles the IK solves from it, because comparing angles would amplify rounding by
//! `κ` near the parallel singularity and by `1/√ε` near the serial one (where `acos` loses
//! half the digits), so that a correct answer would fail; the equation's residual is
//! `O(ε)` at any conditioning. An answer that fails (a wrong one, or one that overflowed) is
//! [`DeltaFkStatus::CheckFailed`], never [`DeltaFkStatus::Assembled`].

use nalgebra::{Matrix3, Vector3};

use super::DeltaRobot;
use crate::error::{check_finite, Result};

/// Conditioning `κ` above which the platform is reported as at a (parallel) singularity.
pub const DELTA_SINGULAR_CONDITIONING: f64 = 1e8;

/// Tolerance of the check every answer passes (module docs): the residual of each arm's IK
/// equation at the answer, relative to the squared size of the robot and the position
/// (`(R + r + a + b + ‖p‖)²`). Rounding leaves it near 1e-16 at any conditioning; like the
/// Stewart platform's [`crate::parallel::FK_CHECK_TOLERANCE`], it is looser by far, so that
/// only a wrong answer fails.
pub const DELTA_FK_CHECK_TOLERANCE: f64 = 1e-9;

/// The outcome of [`delta_fk`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DeltaFkStatus {
    /// The platform is assembled, the angles within the actuator range.
    Assembled,
    /// Assembled, but arm `arm`'s angle is outside the actuator range.
    OutOfLimits {
        /// The first such arm, 0–2.
        arm: usize,
        /// Its angle, rad.
        angle: f64,
    },
    /// The three spheres do not meet: no assembly for these angles.
    Unreachable,
    /// The sphere centres coincide or are collinear, or the intersection is tangent
    /// (`conditioning` above [`DELTA_SINGULAR_CONDITIONING`]): a singular configuration.
    Singular,
    /// The answer failed the check by the inverse kinematics (module docs): the IK equation
    /// of arm `arm` at `position` leaves `residual` (relative) for the input angle, above
    /// [`DELTA_FK_CHECK_TOLERANCE`]; `position` is not to be trusted (it may be non-finite,
    /// for dimensions so large that their squares overflow).
    CheckFailed {
        /// The first such arm, 0–2.
        arm: usize,
        /// Its relative residual (NaN when the position overflowed).
        residual: f64,
    },
}

/// Platform position for a set of actuator angles.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct DeltaFk {
    /// The valid branch (below the plane of the sphere centres); NaN when unreachable.
    pub position: Vector3<f64>,
    /// The mirror branch (above that plane).
    pub mirror: Vector3<f64>,
    /// Distance of `position` from the plane of the sphere centres, m.
    pub plane_distance: f64,
    /// Condition number `κ` of the lower-arm directions (module docs); ∞ when singular.
    pub conditioning: f64,
    /// Assembled, out of range, unreachable or singular.
    pub status: DeltaFkStatus,
}

impl DeltaFk {
    /// Whether the platform is assembled within the actuator range.
    pub fn assembled(&self) -> bool {
        self.status == DeltaFkStatus::Assembled
    }
}

/// The condition number of the matrix whose rows are the unit lower-arm directions.
pub(crate) fn arm_conditioning(robot: &DeltaRobot, angles: &[f64; 3], p: &Vector3<f64>) -> f64 {
    let rows: [Vector3<f64>; 3] = std::array::from_fn(|i| {
        (robot.platform_joint(i, p) - robot.elbow(i, angles[i])).normalize()
    });
    let m = Matrix3::from_rows(&[
        rows[0].transpose(),
        rows[1].transpose(),
        rows[2].transpose(),
    ]);
    let s = m.singular_values();
    if s.min() > 0.0 {
        s.max() / s.min()
    } else {
        f64::INFINITY
    }
}

/// Direct kinematics: the platform position for actuator angles `angles` (rad), the valid
/// branch, with the conditioning (module docs). Allocation-free.
///
/// Errors: non-finite angles.
///
/// ```
/// use arkad::parallel::{delta_fk, delta_ik, robots};
/// use nalgebra::Vector3;
///
/// let delta = robots::delta("delta").unwrap();
/// let p = Vector3::new(0.1, -0.05, -0.8);
/// let fk = delta_fk(&delta, &delta_ik(&delta, &p).unwrap().angles).unwrap();
/// assert!(fk.assembled());
/// assert!((fk.position - p).amax() < 1e-12);
/// ```
pub fn delta_fk(robot: &DeltaRobot, angles: &[f64; 3]) -> Result<DeltaFk> {
    check_finite("actuator angles", angles)?;
    let nan = Vector3::repeat(f64::NAN);
    let b = robot.lower_arm();
    let c: [Vector3<f64>; 3] = std::array::from_fn(|i| {
        robot.elbow(i, angles[i]) - (robot.platform_joint(i, &Vector3::zeros()))
    });
    let singular = DeltaFk {
        position: nan,
        mirror: nan,
        plane_distance: f64::NAN,
        conditioning: f64::INFINITY,
        status: DeltaFkStatus::Singular,
    };
    let d = (c[1] - c[0]).norm();
    let scale = robot.upper_arm() + robot.lower_arm() + robot.base_radius();
    if d <= 1e-12 * scale {
        return Ok(singular);
    }
    let ex = (c[1] - c[0]) / d;
    let c31 = c[2] - c[0];
    let i = ex.dot(&c31);
    let ey_raw = c31 - ex * i;
    let j = ey_raw.norm();
    if j <= 1e-12 * scale {
        return Ok(singular);
    }
    let ey = ey_raw / j;
    let ez = ex.cross(&ey);
    let x = 0.5 * d;
    let y = (i * i + j * j - 2.0 * i * x) / (2.0 * j);
    let z2 = b * b - x * x - y * y;
    if z2 < 0.0 {
        return Ok(DeltaFk {
            status: DeltaFkStatus::Unreachable,
            ..singular
        });
    }
    let z = z2.sqrt();
    let base = c[0] + ex * x + ey * y;
    let (p1, p2) = (base + ez * z, base - ez * z);
    let (position, mirror) = if p1.z <= p2.z { (p1, p2) } else { (p2, p1) };
    if let Some((arm, residual)) = failed_ik_check(robot, angles, &position) {
        return Ok(DeltaFk {
            position,
            mirror,
            plane_distance: z,
            status: DeltaFkStatus::CheckFailed { arm, residual },
            ..singular
        });
    }
    let conditioning = arm_conditioning(robot, angles, &position);
    let [lo, hi] = robot.angle_limits();
    let status = if !(conditioning <= DELTA_SINGULAR_CONDITIONING) {
        DeltaFkStatus::Singular
    } else if let Some(arm) = angles.iter().position(|t| !(lo..=hi).contains(t)) {
        DeltaFkStatus::OutOfLimits {
            arm,
            angle: angles[arm],
        }
    } else {
        DeltaFkStatus::Assembled
    };
    Ok(DeltaFk {
        position,
        mirror,
        plane_distance: z,
        conditioning,
        status,
    })
}

/// The check by the inverse map (module docs): the first arm whose IK equation (eq. 1 of
/// [`super::ik`]) at `p` is not solved by its input angle to [`DELTA_FK_CHECK_TOLERANCE`],
/// with its relative residual; `None` when all three are.
fn failed_ik_check(
    robot: &DeltaRobot,
    angles: &[f64; 3],
    p: &Vector3<f64>,
) -> Option<(usize, f64)> {
    let size = robot.base_radius()
        + robot.platform_radius()
        + robot.upper_arm()
        + robot.lower_arm()
        + p.norm();
    DeltaRobot::directions()
        .iter()
        .enumerate()
        .find_map(|(i, (c, s))| {
            // Rz(−φᵢ)·p, as the IK does.
            let x = c * p.x + s * p.y;
            let y = -s * p.x + c * p.y;
            let residual =
                super::ik::arm_equation_residual(robot, x, y, p.z, angles[i]) / (size * size);
            (!(residual <= DELTA_FK_CHECK_TOLERANCE)).then_some((i, residual))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check accepts the answer and rejects a position moved off it: it is not vacuous.
    #[test]
    fn the_ik_check_rejects_a_wrong_position() {
        let d = DeltaRobot::new("d", 0.2, 0.045, 0.35, 0.8).unwrap();
        let angles = [0.3, 0.5, 0.4];
        let fk = delta_fk(&d, &angles).unwrap();
        assert!(fk.assembled(), "{fk:?}");
        assert_eq!(failed_ik_check(&d, &angles, &fk.position), None);
        // The mirror branch is assembled by the same angles: it passes too.
        assert_eq!(failed_ik_check(&d, &angles, &fk.mirror), None);
        let off = fk.position + Vector3::new(0.0, 1e-5, 0.0);
        let (arm, residual) = failed_ik_check(&d, &angles, &off).unwrap();
        assert!(
            arm < 3 && residual > DELTA_FK_CHECK_TOLERANCE,
            "{arm} {residual:e}"
        );
    }
}
