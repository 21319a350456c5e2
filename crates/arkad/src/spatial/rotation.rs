//! Elementary rotations and the skew-symmetric (hat) operator.
//!
//! Siciliano, Sciavicco, Villani, Oriolo, *Robotics: Modelling, Planning and Control* (2009),
//! §2.2 (elementary rotations, eq. 2.6–2.8) and §3.1.1 (skew-symmetric operator, eq. 3.6).

use nalgebra::{Matrix3, Rotation3, Vector3};

/// Rotation by `angle` about the x axis, Rx(angle).
pub fn rot_x(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c))
}

/// Rotation by `angle` about the y axis, Ry(angle).
pub fn rot_y(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c))
}

/// Rotation by `angle` about the z axis, Rz(angle).
pub fn rot_z(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0))
}

/// The skew-symmetric matrix S(ω) with S(ω)·v = ω × v.
pub fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// The inverse of [`skew`]: the vector ω of a skew-symmetric matrix.
///
/// Reads the skew-symmetric part `(S − Sᵀ)/2`, so a matrix that is only nearly skew-symmetric
/// gives the vector of its nearest skew-symmetric matrix.
pub fn vee(s: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (s[(2, 1)] - s[(1, 2)]),
        0.5 * (s[(0, 2)] - s[(2, 0)]),
        0.5 * (s[(1, 0)] - s[(0, 1)]),
    )
}
