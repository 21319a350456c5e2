//! Unit quaternions: a thin layer over nalgebra's [`UnitQuaternion<f64>`].
//!
//! Convention: `Q = {η, ε}` with scalar part η and vector part ε = (εx, εy, εz), written in
//! the order `(w, x, y, z)` = `(η, εx, εy, εz)`; the rotation by θ about the unit axis `u` is
//! `{cos(θ/2), sin(θ/2)·u}` (Siciliano, Sciavicco, Villani, Oriolo, *Robotics: Modelling,
//! Planning and Control* (2009), §2.6, eq. 2.30–2.35). This is nalgebra's (Hamilton)
//! convention, so its operations apply unchanged:
//!
//! - the product `q0 * q1` is the quaternion of `R(q0)·R(q1)`;
//! - `q.conjugate()` (equal to `q.inverse()` for a unit quaternion) is that of `R(q)ᵀ`;
//! - `q * v` rotates a vector `v`.
//!
//! `q` and `−q` are the same rotation; functions that return a quaternion from other data give
//! the canonical one (see [`quat_canonical`]).
//!
//! ```
//! use arkad::spatial::{quat_from_wxyz, quat_to_rotation, rot_x, rot_z};
//! use std::f64::consts::{FRAC_1_SQRT_2 as H, FRAC_PI_2};
//!
//! let qx = quat_from_wxyz([H, H, 0.0, 0.0]).unwrap(); // Rx(π/2)
//! let qz = quat_from_wxyz([H, 0.0, 0.0, H]).unwrap(); // Rz(π/2)
//! let r = rot_x(FRAC_PI_2) * rot_z(FRAC_PI_2);
//! assert!((quat_to_rotation(&(qx * qz)).matrix() - r.matrix()).amax() < 1e-15);
//! let rt = rot_x(-FRAC_PI_2);
//! assert!((quat_to_rotation(&qx.conjugate()).matrix() - rt.matrix()).amax() < 1e-15);
//! ```

use nalgebra::{Quaternion, Rotation3, UnitQuaternion};

use super::axis_angle::{exp_so3, log_so3, MIN_NORM};
use crate::error::{check_finite, Error, Result};

/// Below this angle between the two quaternions (as unit 4-vectors), [`slerp`] interpolates
/// linearly: the difference from the exact formula is of order Ω³, below 1e-27.
const SLERP_LINEAR_ANGLE: f64 = 1e-9;

/// The unit quaternion of `[w, x, y, z]` = `[η, εx, εy, εz]`, normalised.
///
/// Errors when a component is not finite or the norm is at most 1e-12.
///
/// ```
/// use arkad::spatial::quat_from_wxyz;
///
/// let q = quat_from_wxyz([2.0, 0.0, 0.0, 0.0]).unwrap();
/// assert_eq!(q.w, 1.0);
/// assert!(quat_from_wxyz([f64::NAN, 0.0, 0.0, 1.0]).is_err());
/// assert!(quat_from_wxyz([0.0; 4]).is_err());
/// ```
pub fn quat_from_wxyz(q: [f64; 4]) -> Result<UnitQuaternion<f64>> {
    check_finite("quaternion", &q)?;
    let [w, x, y, z] = q;
    UnitQuaternion::try_new(Quaternion::new(w, x, y, z), MIN_NORM).ok_or_else(|| {
        Error::invalid(
            "quaternion",
            format!(
                "norm {:e} is too small to normalise",
                Quaternion::new(w, x, y, z).norm()
            ),
        )
    })
}

/// The unit quaternion of `[x, y, z, w]` (the ROS / Eigen-storage order), normalised; the
/// same checks as [`quat_from_wxyz`].
pub fn quat_from_xyzw(q: [f64; 4]) -> Result<UnitQuaternion<f64>> {
    let [x, y, z, w] = q;
    quat_from_wxyz([w, x, y, z])
}

/// The canonical sign of a quaternion: the first nonzero component of `(w, x, y, z)` is
/// positive. So η ≥ 0, and when η = 0 the first nonzero component of ε is positive.
pub fn quat_canonical(q: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let leading = [q.w, q.i, q.j, q.k].into_iter().find(|v| *v != 0.0);
    if leading.is_some_and(|v| v < 0.0) {
        UnitQuaternion::new_unchecked(-q.into_inner())
    } else {
        *q
    }
}

/// The components `[w, x, y, z]` of the canonical sign (see [`quat_canonical`]).
///
/// ```
/// use arkad::spatial::{quat_from_wxyz, quat_to_wxyz};
///
/// let q = quat_from_wxyz([-0.5, 0.5, -0.5, 0.5]).unwrap();
/// assert_eq!(quat_to_wxyz(&q), [0.5, -0.5, 0.5, -0.5]);
/// ```
pub fn quat_to_wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let c = quat_canonical(q);
    [c.w, c.i, c.j, c.k].map(|v| v + 0.0)
}

/// The components `[x, y, z, w]` of the canonical sign (see [`quat_canonical`]).
pub fn quat_to_xyzw(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let [w, x, y, z] = quat_to_wxyz(q);
    [x, y, z, w]
}

/// The canonical unit quaternion of a rotation matrix, by Shepperd's method.
///
/// With `t = tr R`, the squares `4η² = 1 + t` and `4εᵢ² = 1 + 2Rᵢᵢ − t` are formed, the
/// largest is square-rooted, and the other three components come from the off-diagonal sums
/// and differences (`4ηεx = R₂₁ − R₁₂`, `4εxεy = R₁₀ + R₀₁`, …) divided by four times the
/// largest component, which is never below 2. S. W. Shepperd, "Quaternion from rotation matrix",
/// *Journal of Guidance and Control* 1(3), 223–224 (1978).
///
/// ```
/// use arkad::spatial::{quat_from_rotation, quat_to_wxyz, rot_z};
///
/// let q = quat_from_rotation(&rot_z(1.0));
/// let [w, x, y, z] = quat_to_wxyz(&q);
/// assert!((w - 0.5f64.cos()).abs() < 1e-15 && x == 0.0 && y == 0.0);
/// assert!((z - 0.5f64.sin()).abs() < 1e-15);
/// ```
pub fn quat_from_rotation(r: &Rotation3<f64>) -> UnitQuaternion<f64> {
    let m = r.matrix();
    let t = m.trace();
    let squares = [
        1.0 + t,
        1.0 + 2.0 * m[(0, 0)] - t,
        1.0 + 2.0 * m[(1, 1)] - t,
        1.0 + 2.0 * m[(2, 2)] - t,
    ];
    let k = (1..4).fold(0, |k, i| if squares[i] > squares[k] { i } else { k });
    // s = 2·|q_k|, so q_k = s²/(2s) and every other component is (pair sum or difference)/(2s).
    let s = squares[k].sqrt();
    let (w_x, w_y, w_z) = (
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    );
    let (x_y, x_z, y_z) = (
        m[(1, 0)] + m[(0, 1)],
        m[(0, 2)] + m[(2, 0)],
        m[(2, 1)] + m[(1, 2)],
    );
    let [w, x, y, z] = match k {
        0 => [s * s, w_x, w_y, w_z],
        1 => [w_x, s * s, x_y, x_z],
        2 => [w_y, x_y, s * s, y_z],
        _ => [w_z, x_z, y_z, s * s],
    }
    .map(|v| v / (2.0 * s));
    quat_canonical(&UnitQuaternion::new_normalize(Quaternion::new(w, x, y, z)))
}

/// The rotation matrix of a unit quaternion (Siciliano et al. 2009, eq. 2.33).
pub fn quat_to_rotation(q: &UnitQuaternion<f64>) -> Rotation3<f64> {
    q.to_rotation_matrix()
}

/// Spherical linear interpolation from `q0` (t = 0) to `q1` (t = 1) along the shorter arc:
/// `q1` is negated first when `q0·q1 < 0`, so the rotation angle swept is at most π. Values of
/// `t` outside `[0, 1]` extrapolate along the same great circle.
///
/// ```
/// use arkad::spatial::{quat_from_rotation, rot_z, slerp};
/// use nalgebra::UnitQuaternion;
///
/// let q0 = UnitQuaternion::identity();
/// let q1 = quat_from_rotation(&rot_z(1.0));
/// let q = slerp(&q0, &q1, 0.25);
/// assert!((q.angle() - 0.25).abs() < 1e-14);
/// ```
pub fn slerp(q0: &UnitQuaternion<f64>, q1: &UnitQuaternion<f64>, t: f64) -> UnitQuaternion<f64> {
    let a = q0.coords;
    let b = if a.dot(&q1.coords) < 0.0 {
        -q1.coords
    } else {
        q1.coords
    };
    // The angle between the 4-vectors, accurate for all separations (unlike acos of the dot).
    let omega = 2.0 * (a - b).norm().atan2((a + b).norm());
    let (wa, wb) = if omega < SLERP_LINEAR_ANGLE {
        (1.0 - t, t)
    } else {
        let s = omega.sin();
        (((1.0 - t) * omega).sin() / s, (t * omega).sin() / s)
    };
    UnitQuaternion::new_normalize(Quaternion::from(a * wa + b * wb))
}

/// Geodesic interpolation of rotation matrices, `R0·exp(t·log(R0ᵀ·R1))`: the same path as
/// [`slerp`] of their quaternions (the shorter arc; at a relative angle of exactly π, the axis
/// chosen by [`rotation_to_axis_angle`](super::rotation_to_axis_angle)).
///
/// ```
/// use arkad::spatial::{rot_x, rotation_slerp};
///
/// let r = rotation_slerp(&rot_x(0.2), &rot_x(1.0), 0.5);
/// assert!((r.matrix() - rot_x(0.6).matrix()).amax() < 1e-15);
/// ```
pub fn rotation_slerp(r0: &Rotation3<f64>, r1: &Rotation3<f64>, t: f64) -> Rotation3<f64> {
    r0 * exp_so3(&(log_so3(&(r0.inverse() * r1)) * t))
}
