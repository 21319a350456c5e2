//! Homogeneous transforms.
//!
//! A [`Transform`] is nalgebra's `IsometryMatrix3<f64>`: composition is `*`, the inverse uses
//! `Rᵀ` and `−Rᵀp` (nalgebra's `inverse`), points and vectors are mapped by
//! `transform_point` / `transform_vector`.
//!
//! Crates such as `k`, `urdf-rs` users and `rapier` hold poses as nalgebra's quaternion-based
//! `Isometry3<f64>`; [`TransformExt::to_isometry3`] and [`TransformExt::from_isometry3`] convert.
//! They are trait methods rather than `From` impls because [`Transform`] is an alias of a
//! nalgebra type, and the orphan rule forbids implementing a foreign trait between two foreign
//! types.

use nalgebra::{Isometry3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::error::{Error, Result};

/// A rigid transform: rotation matrix plus translation.
pub type Transform = nalgebra::IsometryMatrix3<f64>;

/// Construction and conversion helpers on [`Transform`].
pub trait TransformExt: Sized {
    /// Pure translation.
    fn from_xyz(x: f64, y: f64, z: f64) -> Self;
    /// Pure rotation.
    fn from_rotation(r: Rotation3<f64>) -> Self;
    /// Translation `xyz` then roll-pitch-yaw rotation `Rz(yaw)·Ry(pitch)·Rx(roll)`
    /// (the URDF `<origin xyz rpy>` convention).
    fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self;
    /// The 4×4 homogeneous matrix `[[R, p], [0, 0, 0, 1]]`.
    fn to_matrix4(&self) -> Matrix4<f64>;
    /// Reads a 4×4 homogeneous matrix, checking the bottom row and re-orthonormalising the
    /// rotation block (an error when it is far from a rotation, see
    /// [`orthonormalize`]).
    fn try_from_matrix4(m: &Matrix4<f64>) -> Result<Self>;
    /// The 4×4 matrix as row-major nested arrays.
    fn to_rows(&self) -> [[f64; 4]; 4];
    /// The same pose as nalgebra's quaternion-based `Isometry3<f64>`.
    ///
    /// The rotation matrix becomes the unit quaternion of the same rotation (nalgebra's
    /// `UnitQuaternion::from_rotation_matrix`); a matrix off orthonormality by round-off gives
    /// the normalised quaternion closest to it, so the round trip through
    /// [`from_isometry3`](TransformExt::from_isometry3) agrees to about 1e-15.
    ///
    /// ```
    /// use arkad::spatial::{Transform, TransformExt};
    ///
    /// let t = Transform::from_xyz_rpy([0.1, 0.2, 0.3], [0.4, -0.5, 0.6]);
    /// let iso = t.to_isometry3();
    /// let p = nalgebra::Point3::new(1.0, 2.0, 3.0);
    /// assert!((t.transform_point(&p) - iso.transform_point(&p)).norm() < 1e-12);
    /// ```
    fn to_isometry3(&self) -> Isometry3<f64>;
    /// A transform from nalgebra's quaternion-based `Isometry3<f64>`.
    ///
    /// The unit quaternion becomes its rotation matrix, which is orthonormal to round-off
    /// because nalgebra keeps the quaternion normalised.
    ///
    /// ```
    /// use arkad::spatial::{Transform, TransformExt};
    /// use nalgebra::{Isometry3, Vector3};
    ///
    /// let iso = Isometry3::new(Vector3::new(0.5, 0.0, 0.2), Vector3::new(0.0, 0.0, 1.0));
    /// let t = Transform::from_isometry3(&iso);
    /// assert!((t.translation.vector - iso.translation.vector).norm() == 0.0);
    /// assert!((t.rotation.angle() - 1.0).abs() < 1e-12);
    /// ```
    fn from_isometry3(iso: &Isometry3<f64>) -> Self;
}

impl TransformExt for Transform {
    fn from_xyz(x: f64, y: f64, z: f64) -> Self {
        Transform::from_parts(Translation3::new(x, y, z), Rotation3::identity())
    }

    fn from_rotation(r: Rotation3<f64>) -> Self {
        Transform::from_parts(Translation3::identity(), r)
    }

    fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let r = super::rot_z(rpy[2]) * super::rot_y(rpy[1]) * super::rot_x(rpy[0]);
        Transform::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), r)
    }

    fn to_matrix4(&self) -> Matrix4<f64> {
        self.to_homogeneous()
    }

    fn try_from_matrix4(m: &Matrix4<f64>) -> Result<Self> {
        if m.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid("transform", "contains a non-finite value"));
        }
        let bottom = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
        if bottom
            .iter()
            .zip([0.0, 0.0, 0.0, 1.0])
            .any(|(a, b)| (a - b).abs() > 1e-9)
        {
            return Err(Error::invalid(
                "transform",
                format!("bottom row must be [0, 0, 0, 1], got {bottom:?}"),
            ));
        }
        let r = orthonormalize(&m.fixed_view::<3, 3>(0, 0).into_owned())?;
        Ok(Transform::from_parts(
            Translation3::from(Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)])),
            r,
        ))
    }

    fn to_rows(&self) -> [[f64; 4]; 4] {
        let m = self.to_homogeneous();
        let mut rows = [[0.0; 4]; 4];
        for (i, row) in rows.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = m[(i, j)];
            }
        }
        rows
    }

    fn to_isometry3(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            self.translation,
            UnitQuaternion::from_rotation_matrix(&self.rotation),
        )
    }

    fn from_isometry3(iso: &Isometry3<f64>) -> Self {
        Transform::from_parts(iso.translation, iso.rotation.to_rotation_matrix())
    }
}

/// How far a matrix that enters from user input may be from a rotation (Frobenius norm of
/// `RᵀR − I`, and `det R` from +1) before it is rejected rather than re-orthonormalised. Input
/// rounded to 4–6 significant digits is well inside it.
pub const ORTHONORMALITY_TOLERANCE: f64 = 1e-3;

/// The rotation nearest to `m` in the Frobenius norm (polar decomposition through the SVD,
/// `R = U·Vᵀ`), after checking that `m` is close to a rotation (see
/// [`ORTHONORMALITY_TOLERANCE`]).
pub fn orthonormalize(m: &Matrix3<f64>) -> Result<Rotation3<f64>> {
    if m.iter().any(|v| !v.is_finite()) {
        return Err(Error::invalid(
            "rotation matrix",
            "contains a non-finite value",
        ));
    }
    let err = (m.transpose() * m - Matrix3::identity()).norm();
    let det = m.determinant();
    if err > ORTHONORMALITY_TOLERANCE || (det - 1.0).abs() > ORTHONORMALITY_TOLERANCE {
        return Err(Error::invalid(
            "rotation matrix",
            format!("not a rotation (‖RᵀR − I‖ = {err:.3e}, det = {det:.6})"),
        ));
    }
    let svd = m.svd(true, true);
    let (u, v_t) = (svd.u.expect("computed"), svd.v_t.expect("computed"));
    Ok(Rotation3::from_matrix_unchecked(u * v_t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isometry3_round_trip_keeps_the_pose() {
        for (xyz, rpy) in [
            ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
            ([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]),
            // Near a half turn, where a naive quaternion extraction loses accuracy.
            ([1.0, 2.0, -3.0], [std::f64::consts::PI, 1e-9, -1e-9]),
            ([-0.7, 0.0, 0.25], [-2.0, 1.5, 3.0]),
        ] {
            let t = Transform::from_xyz_rpy(xyz, rpy);
            let back = Transform::from_isometry3(&t.to_isometry3());
            let err = (back.to_matrix4() - t.to_matrix4()).amax();
            assert!(
                err < 1e-14,
                "xyz {xyz:?} rpy {rpy:?}: round trip off by {err:e}"
            );
            let iso = t.to_isometry3();
            assert!((iso.to_homogeneous() - t.to_matrix4()).amax() < 1e-14);
        }
    }
}
