//! Angle and axis, and rotation vectors: the exponential and logarithm maps of SO(3).
//!
//! `R(u, θ) = I + sin θ·S(u) + (1 − cos θ)·S(u)²` (Rodrigues' formula; Siciliano, Sciavicco,
//! Villani, Oriolo, *Robotics: Modelling, Planning and Control* (2009), §2.5, eq. 2.25–2.29).
//! A rotation vector is `ω = θ·u`, and `R = exp(S(ω))`.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use super::rotation::{skew, vee};
use crate::error::{check_finite, Error, Result};

/// Directions (rotation axes, quaternions) with a norm at or below this are rejected: their
/// direction is not meaningful.
pub(crate) const MIN_NORM: f64 = 1e-12;

/// Below this angle (rad) the series expansions of `sin θ/θ`, `(1 − cos θ)/θ²` and `θ/sin θ`
/// are used; their truncation error there is below 1e-27.
const SERIES_ANGLE: f64 = 1e-4;

/// A rotation as a unit axis and an angle about it (right-handed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisAngle {
    /// The unit rotation axis.
    pub axis: Unit<Vector3<f64>>,
    /// The angle in radians; [`rotation_to_axis_angle`] returns it in `[0, π]`.
    pub angle: f64,
}

impl AxisAngle {
    /// The rotation matrix `R(axis, angle)`.
    pub fn to_rotation(&self) -> Rotation3<f64> {
        Rotation3::from_axis_angle(&self.axis, self.angle)
    }

    /// The rotation vector `angle · axis`.
    pub fn rotation_vector(&self) -> Vector3<f64> {
        self.axis.into_inner() * self.angle
    }
}

/// The rotation by `angle` about `axis` (normalised first).
///
/// Errors when the axis or the angle is not finite or the axis norm is at most 1e-12.
///
/// ```
/// use arkad::spatial::{axis_angle_to_rotation, rot_z};
/// use nalgebra::Vector3;
///
/// let r = axis_angle_to_rotation(&Vector3::new(0.0, 0.0, 2.0), 0.5).unwrap();
/// assert!((r.matrix() - rot_z(0.5).matrix()).amax() < 1e-15);
/// assert!(axis_angle_to_rotation(&Vector3::zeros(), 0.5).is_err());
/// ```
pub fn axis_angle_to_rotation(axis: &Vector3<f64>, angle: f64) -> Result<Rotation3<f64>> {
    check_finite("rotation axis", axis.as_slice())?;
    check_finite("rotation angle", &[angle])?;
    let unit = Unit::try_new(*axis, MIN_NORM).ok_or_else(|| {
        Error::invalid(
            "rotation axis",
            format!("norm {:e} is too small to define a direction", axis.norm()),
        )
    })?;
    Ok(Rotation3::from_axis_angle(&unit, angle))
}

/// The axis and angle of a rotation matrix, with the angle in `[0, π]` (Siciliano et al. 2009,
/// eq. 2.27–2.28, made robust at both ends).
///
/// The angle is `atan2(‖vee(R)‖, (tr R − 1)/2)`, accurate over the whole range. For θ ≤ π/2
/// the axis is `vee(R)/sin θ`; at θ = 0 it is undefined and the z axis is returned by
/// convention. For θ > π/2 the axis is read from the symmetric part,
/// `(R + Rᵀ)/2 − cos θ·I = (1 − cos θ)·u·uᵀ`, taking its column with the largest diagonal
/// entry, and its sign from `vee(R) = sin θ·u`. At θ = π exactly, where `vee(R)` vanishes and
/// both signs describe the same rotation, the component of largest magnitude is positive.
///
/// ```
/// use arkad::spatial::{rot_x, rotation_to_axis_angle};
/// use std::f64::consts::PI;
///
/// let aa = rotation_to_axis_angle(&rot_x(PI));
/// assert!((aa.angle - PI).abs() < 1e-15);
/// assert!((aa.axis.x - 1.0).abs() < 1e-15);
/// ```
pub fn rotation_to_axis_angle(r: &Rotation3<f64>) -> AxisAngle {
    let m = r.matrix();
    let v = vee(m);
    let c = 0.5 * (m.trace() - 1.0);
    let angle = v.norm().atan2(c);
    let axis = if c >= 0.0 {
        Unit::try_new(v, 0.0).unwrap_or_else(Vector3::z_axis)
    } else {
        let b = m.symmetric_part() - Matrix3::identity() * c;
        let u = b.column(b.diagonal().imax()).into_owned();
        Unit::new_normalize(if u.dot(&v) < 0.0 { -u } else { u })
    };
    AxisAngle { axis, angle }
}

/// The exponential map of SO(3): the rotation `exp(S(ω))` of the rotation vector `ω`, by
/// Rodrigues' formula `I + (sin θ/θ)·S(ω) + ((1 − cos θ)/θ²)·S(ω)²`, θ = ‖ω‖, with Taylor
/// series for small θ.
///
/// ```
/// use arkad::spatial::{exp_so3, rot_y};
/// use nalgebra::Vector3;
///
/// let r = exp_so3(&Vector3::new(0.0, -0.7, 0.0));
/// assert!((r.matrix() - rot_y(-0.7).matrix()).amax() < 1e-15);
/// ```
pub fn exp_so3(w: &Vector3<f64>) -> Rotation3<f64> {
    let theta = w.norm();
    let (a, b) = if theta < SERIES_ANGLE {
        let t2 = theta * theta;
        (
            1.0 - t2 / 6.0 + t2 * t2 / 120.0,
            0.5 - t2 / 24.0 + t2 * t2 / 720.0,
        )
    } else {
        // (1 − cos θ)/θ² = ½·(sin(θ/2)/(θ/2))², free of cancellation.
        let h = 0.5 * theta;
        let sinc_h = h.sin() / h;
        (theta.sin() / theta, 0.5 * sinc_h * sinc_h)
    };
    let s = skew(w);
    Rotation3::from_matrix_unchecked(Matrix3::identity() + s * a + s * s * b)
}

/// The logarithm map of SO(3): the rotation vector `ω = θ·u` of a rotation, with θ ∈ [0, π]
/// (the inverse of [`exp_so3`] for ‖ω‖ < π).
///
/// For θ < π/2 it is `(θ/sin θ)·vee(R)`, with a Taylor series for small θ; otherwise the axis
/// comes from [`rotation_to_axis_angle`], which is robust near π.
///
/// ```
/// use arkad::spatial::{exp_so3, log_so3};
/// use nalgebra::Vector3;
///
/// let w = Vector3::new(1e-9, -2e-9, 3e-9);
/// assert!((log_so3(&exp_so3(&w)) - w).norm() < 1e-12 * w.norm());
/// ```
pub fn log_so3(r: &Rotation3<f64>) -> Vector3<f64> {
    let m = r.matrix();
    let c = 0.5 * (m.trace() - 1.0);
    if c <= 0.0 {
        return rotation_to_axis_angle(r).rotation_vector();
    }
    let v = vee(m);
    let s = v.norm();
    let theta = s.atan2(c);
    let factor = if theta < SERIES_ANGLE {
        let t2 = theta * theta;
        1.0 + t2 / 6.0 + 7.0 * t2 * t2 / 360.0
    } else {
        theta / s
    };
    v * factor
}
