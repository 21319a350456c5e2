//! `deserialize_with` helpers that turn the reference files' row-major nested lists into
//! nalgebra types.
//!
//! In the JSON files a matrix is a list of rows: `[[a00, a01], [a10, a11]]`, so `m[i][j]` is
//! row `i`, column `j`. nalgebra stores matrices column-major, so a flat copy of the nested
//! data would silently transpose them. Every helper here builds the matrix element by element
//! with `from_fn(|i, j| rows[i][j])`, which is independent of the storage order, and checks
//! that the rows are rectangular and (for fixed-size types) have the right shape.
//!
//! Use them on fields with `#[serde(deserialize_with = "...")]`:
//!
//! ```
//! use arkad_testkit::serde_nested;
//! use nalgebra::{DMatrix, Matrix4};
//!
//! #[derive(serde::Deserialize)]
//! struct Entry {
//!     #[serde(deserialize_with = "serde_nested::dmatrix")]
//!     m: DMatrix<f64>,
//!     #[serde(deserialize_with = "serde_nested::matrix4")]
//!     pose: Matrix4<f64>,
//! }
//!
//! let e: Entry = serde_json::from_str(
//!     r#"{"m": [[1, 2, 3], [4, 5, 6]],
//!         "pose": [[1, 0, 0, 7], [0, 1, 0, 8], [0, 0, 1, 9], [0, 0, 0, 1]]}"#,
//! )
//! .unwrap();
//! assert_eq!((e.m.nrows(), e.m.ncols()), (2, 3));
//! assert_eq!(e.m[(0, 2)], 3.0); // row 0, column 2
//! assert_eq!(e.m[(1, 0)], 4.0);
//! assert_eq!(e.pose[(0, 3)], 7.0); // translation is column 3
//! ```

use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, Vector3};
use serde::de::Error as _;
use serde::{Deserialize, Deserializer};

/// Converts row-major nested rows into a `DMatrix`, checking that the rows are rectangular.
///
/// An empty list gives a 0×0 matrix.
pub fn rows_to_dmatrix(rows: &[Vec<f64>]) -> Result<DMatrix<f64>, String> {
    let nrows = rows.len();
    let ncols = rows.first().map_or(0, Vec::len);
    if let Some((i, row)) = rows.iter().enumerate().find(|(_, r)| r.len() != ncols) {
        return Err(format!(
            "ragged nested-list matrix: row 0 has {ncols} entries but row {i} has {}",
            row.len()
        ));
    }
    Ok(DMatrix::from_fn(nrows, ncols, |i, j| rows[i][j]))
}

fn rows_to_fixed<const R: usize, const C: usize>(
    rows: &[Vec<f64>],
) -> Result<nalgebra::SMatrix<f64, R, C>, String> {
    let shape_ok = rows.len() == R && rows.iter().all(|r| r.len() == C);
    if !shape_ok {
        let lens: Vec<usize> = rows.iter().map(Vec::len).collect();
        return Err(format!(
            "expected a {R}x{C} nested-list matrix, got {} rows with lengths {lens:?}",
            rows.len()
        ));
    }
    Ok(nalgebra::SMatrix::<f64, R, C>::from_fn(|i, j| rows[i][j]))
}

fn vec_to_fixed<const N: usize>(v: &[f64]) -> Result<nalgebra::SVector<f64, N>, String> {
    if v.len() != N {
        return Err(format!("expected a list of {N} numbers, got {}", v.len()));
    }
    Ok(nalgebra::SVector::<f64, N>::from_column_slice(v))
}

/// Deserializes a row-major nested list (`[[row0...], [row1...], ...]`) into a `DMatrix<f64>`.
pub fn dmatrix<'de, D: Deserializer<'de>>(d: D) -> Result<DMatrix<f64>, D::Error> {
    let rows = Vec::<Vec<f64>>::deserialize(d)?;
    rows_to_dmatrix(&rows).map_err(D::Error::custom)
}

/// Like [`dmatrix`] for an optional field: a missing field (with `#[serde(default)]`) or
/// `null` gives `None`.
pub fn opt_dmatrix<'de, D: Deserializer<'de>>(d: D) -> Result<Option<DMatrix<f64>>, D::Error> {
    match Option::<Vec<Vec<f64>>>::deserialize(d)? {
        None => Ok(None),
        Some(rows) => rows_to_dmatrix(&rows).map(Some).map_err(D::Error::custom),
    }
}

/// Deserializes a flat list of numbers into a `DVector<f64>`.
pub fn dvector<'de, D: Deserializer<'de>>(d: D) -> Result<DVector<f64>, D::Error> {
    Ok(DVector::from_vec(Vec::<f64>::deserialize(d)?))
}

/// Like [`dvector`] for an optional field: a missing field (with `#[serde(default)]`) or
/// `null` gives `None`.
pub fn opt_dvector<'de, D: Deserializer<'de>>(d: D) -> Result<Option<DVector<f64>>, D::Error> {
    Ok(Option::<Vec<f64>>::deserialize(d)?.map(DVector::from_vec))
}

/// Deserializes a 3-element list into a `Vector3<f64>`.
pub fn vector3<'de, D: Deserializer<'de>>(d: D) -> Result<Vector3<f64>, D::Error> {
    let v = Vec::<f64>::deserialize(d)?;
    vec_to_fixed::<3>(&v).map_err(D::Error::custom)
}

/// Deserializes a row-major 3×3 nested list into a `Matrix3<f64>`.
pub fn matrix3<'de, D: Deserializer<'de>>(d: D) -> Result<Matrix3<f64>, D::Error> {
    let rows = Vec::<Vec<f64>>::deserialize(d)?;
    rows_to_fixed::<3, 3>(&rows).map_err(D::Error::custom)
}

/// Deserializes a row-major 4×4 nested list (e.g. a homogeneous pose `[[R, p], [0 0 0 1]]`)
/// into a `Matrix4<f64>`.
pub fn matrix4<'de, D: Deserializer<'de>>(d: D) -> Result<Matrix4<f64>, D::Error> {
    let rows = Vec::<Vec<f64>>::deserialize(d)?;
    rows_to_fixed::<4, 4>(&rows).map_err(D::Error::custom)
}

/// Deserializes a list of row-major 4×4 nested lists into a `Vec<Matrix4<f64>>`.
pub fn matrix4_vec<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Matrix4<f64>>, D::Error> {
    let mats = Vec::<Vec<Vec<f64>>>::deserialize(d)?;
    mats.iter()
        .enumerate()
        .map(|(k, rows)| rows_to_fixed::<4, 4>(rows).map_err(|e| format!("matrix {k}: {e}")))
        .collect::<Result<_, _>>()
        .map_err(D::Error::custom)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize)]
    struct All {
        #[serde(deserialize_with = "dmatrix")]
        d: DMatrix<f64>,
        #[serde(default, deserialize_with = "opt_dmatrix")]
        od: Option<DMatrix<f64>>,
        #[serde(default, deserialize_with = "opt_dmatrix")]
        od_missing: Option<DMatrix<f64>>,
        #[serde(deserialize_with = "dvector")]
        v: DVector<f64>,
        #[serde(default, deserialize_with = "opt_dvector")]
        ov_null: Option<DVector<f64>>,
        #[serde(deserialize_with = "vector3")]
        v3: Vector3<f64>,
        #[serde(deserialize_with = "matrix3")]
        m3: Matrix3<f64>,
        #[serde(deserialize_with = "matrix4")]
        m4: Matrix4<f64>,
        #[serde(deserialize_with = "matrix4_vec")]
        m4s: Vec<Matrix4<f64>>,
    }

    const ALL: &str = r#"{
        "d": [[1, 2, 3], [4, 5, 6]],
        "od": [[1.5], [2.5]],
        "v": [1, 2, 3, 4],
        "ov_null": null,
        "v3": [0, 0, -9.81],
        "m3": [[1, 2, 3], [4, 5, 6], [7, 8, 9]],
        "m4": [[11, 12, 13, 14], [21, 22, 23, 24], [31, 32, 33, 34], [41, 42, 43, 44]],
        "m4s": [[[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]]
    }"#;

    #[test]
    fn nested_lists_are_row_major() {
        let a: All = serde_json::from_str(ALL).unwrap();
        assert_eq!(a.d.shape(), (2, 3));
        assert_eq!(
            a.d,
            DMatrix::from_row_slice(2, 3, &[1., 2., 3., 4., 5., 6.])
        );
        assert_eq!(a.d[(0, 2)], 3.0);
        assert_eq!(a.d[(1, 0)], 4.0);
        assert_eq!(a.od.unwrap().shape(), (2, 1));
        assert!(a.od_missing.is_none());
        assert!(a.ov_null.is_none());
        assert_eq!(a.v.len(), 4);
        assert_eq!(a.v[3], 4.0);
        assert_eq!(a.v3, Vector3::new(0.0, 0.0, -9.81));
        assert_eq!(a.m3[(0, 1)], 2.0);
        assert_eq!(a.m3[(1, 0)], 4.0);
        assert_eq!(a.m3[(2, 0)], 7.0);
        for i in 0..4 {
            for j in 0..4 {
                // Entry "ij" encodes (row i+1, column j+1).
                assert_eq!(a.m4[(i, j)], (10 * (i + 1) + (j + 1)) as f64);
            }
        }
        assert_eq!(a.m4s.len(), 1);
        assert_eq!(
            a.m4s[0].fixed_view::<3, 1>(0, 3),
            Vector3::new(1.0, 2.0, 3.0)
        );
    }

    #[test]
    fn empty_matrix_is_0x0() {
        assert_eq!(rows_to_dmatrix(&[]).unwrap().shape(), (0, 0));
    }

    #[test]
    fn ragged_rows_are_rejected() {
        let err = rows_to_dmatrix(&[vec![1.0, 2.0], vec![3.0]]).unwrap_err();
        assert!(err.contains("ragged"), "{err}");
        #[derive(Debug, Deserialize)]
        #[allow(dead_code)]
        struct D {
            #[serde(deserialize_with = "dmatrix")]
            d: DMatrix<f64>,
        }
        assert!(serde_json::from_str::<D>(r#"{"d": [[1, 2], [3]]}"#).is_err());
    }

    #[test]
    fn wrong_fixed_shapes_are_rejected() {
        #[derive(Debug, Deserialize)]
        #[allow(dead_code)]
        struct M4 {
            #[serde(deserialize_with = "matrix4")]
            m: Matrix4<f64>,
        }
        #[derive(Debug, Deserialize)]
        #[allow(dead_code)]
        struct V3 {
            #[serde(deserialize_with = "vector3")]
            v: Vector3<f64>,
        }
        let e = serde_json::from_str::<M4>(r#"{"m": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("4x4"), "{e}");
        let e = serde_json::from_str::<M4>(
            r#"{"m": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1]]}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("4x4"), "{e}");
        assert!(serde_json::from_str::<V3>(r#"{"v": [1, 2]}"#).is_err());
    }
}
