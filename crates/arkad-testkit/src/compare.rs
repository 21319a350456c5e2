//! Numerical comparison helpers for nalgebra matrices and vectors.
//!
//! All functions accept any nalgebra `Matrix<f64, R, C, S>` (fixed or dynamic size, owned or
//! a view), and the two arguments may have different dimension types, so a computed
//! `Matrix4<f64>` can be compared directly with a `DMatrix<f64>`. Only the runtime shapes must
//! agree. NaN is never "close": a NaN difference is reported as the maximum.

use nalgebra::{DMatrix, Dim, Matrix, RawStorage};

/// The largest element-wise deviation, its index and the two elements there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Worst {
    /// The (possibly scaled) error: `|got - expected|`, or divided by a scale.
    err: f64,
    row: usize,
    col: usize,
    got: f64,
    expected: f64,
}

fn shape_of<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> (usize, usize) {
    m.shape()
}

/// Element-wise worst error with `err = |a - b| / scale(|b|)`. Equal elements (including equal
/// infinities) have error 0; a NaN error wins immediately.
fn worst<R1, C1, S1, R2, C2, S2>(
    a: &Matrix<f64, R1, C1, S1>,
    b: &Matrix<f64, R2, C2, S2>,
    scale: impl Fn(f64) -> f64,
) -> Worst
where
    R1: Dim,
    C1: Dim,
    S1: RawStorage<f64, R1, C1>,
    R2: Dim,
    C2: Dim,
    S2: RawStorage<f64, R2, C2>,
{
    assert_eq!(
        shape_of(a),
        shape_of(b),
        "cannot compare matrices of different shapes"
    );
    let (nrows, ncols) = a.shape();
    let mut w = Worst {
        err: 0.0,
        row: 0,
        col: 0,
        got: if nrows * ncols > 0 { a[(0, 0)] } else { 0.0 },
        expected: if nrows * ncols > 0 { b[(0, 0)] } else { 0.0 },
    };
    for j in 0..ncols {
        for i in 0..nrows {
            let (x, y) = (a[(i, j)], b[(i, j)]);
            let err = if x == y {
                0.0
            } else {
                (x - y).abs() / scale(y.abs())
            };
            if err.is_nan() || err > w.err {
                w = Worst {
                    err,
                    row: i,
                    col: j,
                    got: x,
                    expected: y,
                };
                if err.is_nan() {
                    return w;
                }
            }
        }
    }
    w
}

/// Largest absolute element-wise difference `max |a_ij - b_ij|`.
///
/// Works for any pair of nalgebra matrices/vectors with the same runtime shape (e.g.
/// `DMatrix` vs `DMatrix`, `Matrix4` vs `DMatrix`, `DVector` vs `DVector`, views). Returns NaN
/// if any difference is NaN (so `max_abs_diff(a, b) <= tol` is false), 0 for empty matrices,
/// and treats equal infinities as equal.
///
/// # Panics
/// If the shapes differ.
pub fn max_abs_diff<R1, C1, S1, R2, C2, S2>(
    a: &Matrix<f64, R1, C1, S1>,
    b: &Matrix<f64, R2, C2, S2>,
) -> f64
where
    R1: Dim,
    C1: Dim,
    S1: RawStorage<f64, R1, C1>,
    R2: Dim,
    C2: Dim,
    S2: RawStorage<f64, R2, C2>,
{
    worst(a, b, |_| 1.0).err
}

/// Like [`max_abs_diff`], but also returns the `(row, column)` where the maximum occurs (the
/// first one in column-major order; `(0, 0)` if the matrices are equal or empty).
pub fn max_abs_diff_at<R1, C1, S1, R2, C2, S2>(
    a: &Matrix<f64, R1, C1, S1>,
    b: &Matrix<f64, R2, C2, S2>,
) -> (f64, (usize, usize))
where
    R1: Dim,
    C1: Dim,
    S1: RawStorage<f64, R1, C1>,
    R2: Dim,
    C2: Dim,
    S2: RawStorage<f64, R2, C2>,
{
    let w = worst(a, b, |_| 1.0);
    (w.err, (w.row, w.col))
}

fn to_dmatrix<R: Dim, C: Dim, S: RawStorage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> DMatrix<f64> {
    let (r, c) = m.shape();
    DMatrix::from_fn(r, c, |i, j| m[(i, j)])
}

#[track_caller]
fn fail_shape(what: &str, got: &DMatrix<f64>, expected: &DMatrix<f64>) -> ! {
    panic!(
        "{what}: shape mismatch: got {}x{}, expected {}x{}\ngot:{got}expected:{expected}",
        got.nrows(),
        got.ncols(),
        expected.nrows(),
        expected.ncols()
    )
}

#[track_caller]
fn check_close(what: &str, got: DMatrix<f64>, expected: DMatrix<f64>, tol: f64, relative: bool) {
    if got.shape() != expected.shape() {
        fail_shape(what, &got, &expected);
    }
    let w = if relative {
        worst(&got, &expected, |e| e.max(1.0))
    } else {
        worst(&got, &expected, |_| 1.0)
    };
    if w.err <= tol {
        return;
    }
    let kind = if relative {
        "scaled error |got - expected| / max(1, |expected|)"
    } else {
        "max |got - expected|"
    };
    let diff = &got - &expected;
    panic!(
        "{what}: not close: {kind} = {err:e} > tol {tol:e} at (row {i}, col {j}): \
         got {g:e}, expected {e:e}, difference {d:e}\n\
         got ({r}x{c}):{got}expected:{expected}got - expected:{diff}",
        err = w.err,
        i = w.row,
        j = w.col,
        g = w.got,
        e = w.expected,
        d = w.got - w.expected,
        r = got.nrows(),
        c = got.ncols(),
    );
}

/// Asserts that `got` and `expected` have the same shape and `max |got_ij - expected_ij| <= tol`.
///
/// On failure, panics with `what`, the maximum difference, its (row, column), the two values
/// there, and the `got`, `expected` and difference matrices. NaN anywhere in the difference
/// fails. Accepts any nalgebra matrices/vectors (see [`max_abs_diff`]); the panic location is
/// the caller's.
///
/// ```
/// use arkad_testkit::assert_matrix_close;
/// use nalgebra::{DMatrix, Matrix2};
/// let got = Matrix2::new(1.0, 2.0, 3.0, 4.0 + 1e-13);
/// let expected = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
/// assert_matrix_close("M", &got, &expected, 1e-12);
/// ```
#[track_caller]
pub fn assert_matrix_close<R1, C1, S1, R2, C2, S2>(
    what: &str,
    got: &Matrix<f64, R1, C1, S1>,
    expected: &Matrix<f64, R2, C2, S2>,
    tol: f64,
) where
    R1: Dim,
    C1: Dim,
    S1: RawStorage<f64, R1, C1>,
    R2: Dim,
    C2: Dim,
    S2: RawStorage<f64, R2, C2>,
{
    check_close(what, to_dmatrix(got), to_dmatrix(expected), tol, false);
}

/// Like [`assert_matrix_close`], with a tolerance relative to the magnitude of each expected
/// element: passes if `|got_ij - expected_ij| <= tol * max(1, |expected_ij|)` for all i, j.
/// Useful for quantities that can be large (e.g. accelerations of light links).
#[track_caller]
pub fn assert_matrix_close_rel<R1, C1, S1, R2, C2, S2>(
    what: &str,
    got: &Matrix<f64, R1, C1, S1>,
    expected: &Matrix<f64, R2, C2, S2>,
    tol: f64,
) where
    R1: Dim,
    C1: Dim,
    S1: RawStorage<f64, R1, C1>,
    R2: Dim,
    C2: Dim,
    S2: RawStorage<f64, R2, C2>,
{
    check_close(what, to_dmatrix(got), to_dmatrix(expected), tol, true);
}

/// Asserts `|got - expected| <= tol` for scalars (NaN fails; equal infinities pass).
#[track_caller]
pub fn assert_close(what: &str, got: f64, expected: f64, tol: f64) {
    let err = if got == expected {
        0.0
    } else {
        (got - expected).abs()
    };
    if err.is_nan() || err > tol {
        panic!(
            "{what}: not close: got {got:e}, expected {expected:e}, |difference| = {err:e} > tol {tol:e}"
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DVector, Matrix4, Vector3};

    fn panic_message(f: impl FnOnce() + std::panic::UnwindSafe) -> String {
        let err = std::panic::catch_unwind(f).expect_err("expected a panic");
        err.downcast_ref::<String>()
            .cloned()
            .or_else(|| err.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default()
    }

    #[test]
    fn max_abs_diff_basic() {
        let a = DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let mut b = a.clone();
        assert_eq!(max_abs_diff(&a, &b), 0.0);
        b[(1, 2)] += 0.5;
        b[(0, 1)] -= 0.25;
        assert_eq!(max_abs_diff(&a, &b), 0.5);
        assert_eq!(max_abs_diff_at(&a, &b), (0.5, (1, 2)));
        assert_eq!(
            max_abs_diff(&DMatrix::<f64>::zeros(0, 0), &DMatrix::zeros(0, 0)),
            0.0
        );
    }

    #[test]
    fn max_abs_diff_mixed_types_and_views() {
        let m4 = Matrix4::<f64>::identity();
        let d = DMatrix::<f64>::identity(4, 4);
        assert_eq!(max_abs_diff(&m4, &d), 0.0);
        let v = DVector::from_vec(vec![1.0, 2.0, 3.0]);
        assert_eq!(max_abs_diff(&v, &Vector3::new(1.0, 2.0, 3.5)), 0.5);
        // A view: the translation column of a pose.
        let mut t = Matrix4::<f64>::identity();
        t[(1, 3)] = 2.0;
        assert_eq!(
            max_abs_diff(&t.fixed_view::<3, 1>(0, 3), &Vector3::new(0.0, 2.0, 0.0)),
            0.0
        );
    }

    #[test]
    fn nan_is_never_close_and_infinities_match() {
        let a = DVector::from_vec(vec![0.0, f64::NAN, 5.0]);
        let b = DVector::from_vec(vec![1.0, 0.0, 0.0]);
        let (d, at) = max_abs_diff_at(&a, &b);
        assert!(d.is_nan());
        assert_eq!(at, (1, 0));
        let inf = DVector::from_vec(vec![f64::INFINITY, f64::NEG_INFINITY]);
        assert_eq!(max_abs_diff(&inf, &inf), 0.0);
        let msg = panic_message(|| assert_matrix_close("nan", &a, &b, 1.0));
        assert!(msg.contains("NaN"), "{msg}");
    }

    #[test]
    #[should_panic(expected = "different shapes")]
    fn max_abs_diff_shape_mismatch_panics() {
        max_abs_diff(&DMatrix::<f64>::zeros(2, 3), &DMatrix::<f64>::zeros(3, 2));
    }

    #[test]
    fn assert_matrix_close_passes_within_tol() {
        let a = Matrix4::<f64>::identity();
        let mut b = DMatrix::<f64>::identity(4, 4);
        b[(2, 1)] = 1e-10;
        assert_matrix_close("pose", &a, &b, 1e-9);
        assert_matrix_close_rel("pose", &a, &b, 1e-9);
    }

    #[test]
    fn assert_matrix_close_message_has_diff_index_and_matrices() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
        let mut b = a.clone();
        b[(1, 0)] = 3.125;
        let msg = panic_message(|| assert_matrix_close("the M matrix", &a, &b, 1e-9));
        assert!(msg.contains("the M matrix"), "{msg}");
        assert!(msg.contains("1.25e-1"), "{msg}");
        assert!(msg.contains("row 1, col 0"), "{msg}");
        assert!(msg.contains("got (2x2)"), "{msg}");
        assert!(msg.contains("expected:"), "{msg}");
        assert!(msg.contains("3.125"), "{msg}");
        let msg = panic_message(|| {
            assert_matrix_close(
                "shape",
                &DMatrix::<f64>::zeros(2, 3),
                &DMatrix::<f64>::zeros(3, 2),
                1.0,
            )
        });
        assert!(
            msg.contains("shape mismatch: got 2x3, expected 3x2"),
            "{msg}"
        );
    }

    #[test]
    fn relative_tolerance_scales_with_magnitude() {
        let a = DVector::from_vec(vec![1000.0, 0.5]);
        let b = DVector::from_vec(vec![1000.0 + 1e-7, 0.5 + 1e-10]);
        assert_matrix_close_rel("big", &a, &b, 1e-9);
        let msg = panic_message(|| assert_matrix_close("big", &a, &b, 1e-9));
        assert!(msg.contains("row 0, col 0"), "{msg}");
        let c = DVector::from_vec(vec![1000.0, 0.5 + 1e-6]);
        let msg = panic_message(|| assert_matrix_close_rel("small", &a, &c, 1e-9));
        assert!(msg.contains("row 1, col 0"), "{msg}");
    }

    #[test]
    fn scalar_assert_close() {
        assert_close("x", 1.0, 1.0 + 1e-12, 1e-9);
        assert_close("inf", f64::INFINITY, f64::INFINITY, 0.0);
        let msg = panic_message(|| assert_close("x", 1.0, 2.0, 1e-9));
        assert!(msg.contains("x: not close"), "{msg}");
        let msg = panic_message(|| assert_close("nan", f64::NAN, 0.0, 1.0));
        assert!(msg.contains("NaN"), "{msg}");
    }
}
