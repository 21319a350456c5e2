//! Arguments in, arrays out: any array-like becomes a C-contiguous float64 view with its shape
//! checked, and every result is a new float64 array the caller owns.

use nalgebra::{DMatrix, Matrix4, Matrix6xX};
use numpy::ndarray::{Array2, Dimension, IntoDimension};
use numpy::{
    dtype, IntoPyArray, PyArray, PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods,
    PyReadonlyArrayDyn, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

use arkad::spatial::{Transform, TransformExt};

/// `numpy.ascontiguousarray`, looked up once.
static ASCONTIGUOUS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// An argument's float64 values, in a C-contiguous array.
enum Values<'py> {
    /// The array, read in place: for arguments that are only read while the GIL is held.
    Held(Bound<'py, PyArrayDyn<f64>>),
    /// A read-only borrow registered with NumPy's borrow tracking: for arguments read with
    /// the GIL released (the batch calls).
    Borrowed(PyReadonlyArrayDyn<'py, f64>),
}

/// A float64, C-contiguous array holding an argument's values.
pub(crate) struct Arg<'py> {
    values: Values<'py>,
    name: &'static str,
}

impl<'py> Arg<'py> {
    /// Converts `obj` (a NumPy array of any dtype and layout, a list, a tuple…) to float64.
    /// An array that already is float64 and C-contiguous is used without conversion or copy.
    /// Its values are read in place, so they must only be read while the GIL is held (the
    /// single calls); [`Arg::shared`] is for reading them with the GIL released.
    pub(crate) fn new(obj: &Bound<'py, PyAny>, name: &'static str) -> PyResult<Self> {
        let values = Values::Held(Self::contiguous(obj, name)?);
        Ok(Self { values, name })
    }

    /// [`Arg::new`] for arguments read with the GIL released: the values are borrowed through
    /// NumPy's borrow tracking (which costs more than the single calls can afford).
    pub(crate) fn shared(obj: &Bound<'py, PyAny>, name: &'static str) -> PyResult<Self> {
        let array = Self::contiguous(obj, name)?;
        let borrowed = array
            .try_readonly()
            .map_err(|_| PyValueError::new_err(format!("{name}: the array is being written")))?;
        Ok(Self {
            values: Values::Borrowed(borrowed),
            name,
        })
    }

    /// `obj` itself if it is a C-contiguous float64 array, else `numpy.ascontiguousarray`'s
    /// float64 conversion of it.
    fn contiguous(
        obj: &Bound<'py, PyAny>,
        name: &'static str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
            if a.is_c_contiguous() {
                return Ok(a.clone());
            }
        }
        let py = obj.py();
        let convert = ASCONTIGUOUS.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
            Ok(py.import("numpy")?.getattr("ascontiguousarray")?.unbind())
        })?;
        // `ascontiguousarray(a, dtype)`: the dtype positionally, so that no keyword dict is built.
        let converted = convert
            .bind(py)
            .call1((obj, dtype::<f64>(py)))
            .map_err(|e| {
                PyValueError::new_err(format!("{name}: expected an array of numbers ({e})"))
            })?;
        converted
            .cast_into::<PyArrayDyn<f64>>()
            .map_err(|_| PyValueError::new_err(format!("{name}: expected an array of numbers")))
    }

    /// The shape of the array.
    pub(crate) fn shape(&self) -> &[usize] {
        match &self.values {
            Values::Held(a) => a.shape(),
            Values::Borrowed(a) => a.shape(),
        }
    }

    /// The values, row-major.
    fn all(&self) -> PyResult<&[f64]> {
        let values = match &self.values {
            // SAFETY: the array is C-contiguous (checked or made so by `contiguous`); the
            // reference held here keeps its buffer alive and in place (NumPy refuses to resize
            // an array other references point to); `Arg::new` is only used for arguments read
            // while the GIL is held, and nothing in this crate writes into an argument — the
            // assumptions of NumPy's own `to_vec`.
            Values::Held(a) => unsafe { a.as_slice() },
            Values::Borrowed(a) => a.as_slice(),
        };
        values.map_err(|e| PyValueError::new_err(format!("{}: {e}", self.name)))
    }

    /// The values, row-major, after checking that the shape is `expected` (`None` = any
    /// length on that axis) and every value finite.
    pub(crate) fn values(&self, expected: &[Option<usize>]) -> PyResult<&[f64]> {
        let shape = self.shape();
        let fits = shape.len() == expected.len()
            && shape
                .iter()
                .zip(expected)
                .all(|(s, e)| e.is_none_or(|e| e == *s));
        if !fits {
            let want: Vec<String> = expected
                .iter()
                .map(|e| e.map_or("N".to_string(), |e| e.to_string()))
                .collect();
            let got: Vec<String> = shape.iter().map(|s| s.to_string()).collect();
            return Err(PyValueError::new_err(format!(
                "{}: expected shape {}, got {}",
                self.name,
                tuple(&want),
                tuple(&got)
            )));
        }
        let values = self.all()?;
        if let Some(k) = values.iter().position(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "{}: non-finite value {} at flat index {k}",
                self.name, values[k]
            )));
        }
        Ok(values)
    }
}

/// A shape as Python prints it: `(7,)`, `(4, 4)`.
fn tuple(parts: &[String]) -> String {
    if parts.len() == 1 {
        format!("({},)", parts[0])
    } else {
        format!("({})", parts.join(", "))
    }
}

/// Reads a 4 × 4 homogeneous matrix argument as a transform (the rotation block is checked and
/// re-orthonormalised by [`TransformExt::try_from_matrix4`]).
pub(crate) fn transform(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Transform> {
    let arg = Arg::new(obj, name)?;
    let v = arg.values(&[Some(4), Some(4)])?;
    transform_from_rows(v, name)
}

/// A transform from 16 row-major values.
pub(crate) fn transform_from_rows(v: &[f64], name: &str) -> PyResult<Transform> {
    Transform::try_from_matrix4(&Matrix4::from_row_slice(v))
        .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))
}

/// Writes a pose as 16 row-major values.
pub(crate) fn write_pose(t: &Transform, out: &mut [f64]) {
    let m = t.to_matrix4();
    for i in 0..4 {
        for j in 0..4 {
            out[4 * i + j] = m[(i, j)];
        }
    }
}

/// A new C-ordered float64 array of shape `dims` whose values (row-major) `fill` writes; what
/// `fill` returns is returned beside the array. The values are written straight into the
/// array's own buffer (no intermediate `Vec`, no base object); they start as zeros.
pub(crate) fn new_array<'py, D, R>(
    py: Python<'py>,
    dims: impl IntoDimension<Dim = D>,
    fill: impl FnOnce(&mut [f64]) -> R,
) -> (Bound<'py, PyArray<f64, D>>, R)
where
    D: Dimension,
{
    // SAFETY: `PyArray::new` leaves the buffer uninitialised; it is zeroed below before any
    // reference to it exists (cheaper than `PyArray::zeros`, NumPy's generic zero fill).
    let array = unsafe { PyArray::<f64, D>::new(py, dims, false) };
    let len = array.len();
    let result = if len == 0 {
        fill(&mut [])
    } else {
        // SAFETY: the array was just created C-contiguous with `len` float64 values and no
        // other reference to it exists yet, so this slice is the only access to its buffer
        // while it lives; the values are zeroed before the slice is made.
        unsafe {
            std::ptr::write_bytes(array.data(), 0, len);
            fill(std::slice::from_raw_parts_mut(array.data(), len))
        }
    };
    (array, result)
}

/// A pose as a (4, 4) array.
pub(crate) fn pose<'py>(py: Python<'py>, t: &Transform) -> Bound<'py, PyArray2<f64>> {
    new_array(py, [4, 4], |out| write_pose(t, out)).0
}

/// Poses as a (k, 4, 4) array.
pub(crate) fn poses<'py, 'a>(
    py: Python<'py>,
    ts: impl ExactSizeIterator<Item = &'a Transform>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let k = ts.len();
    let (array, ()) = new_array(py, [k, 4, 4], |out| {
        for (t, out) in ts.zip(out.chunks_exact_mut(16)) {
            write_pose(t, out);
        }
    });
    Ok(array)
}

/// A vector as a (n,) array.
pub(crate) fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A matrix as a (rows, cols) array.
pub(crate) fn matrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    new_array(py, [m.nrows(), m.ncols()], |out| write_rows(m, out)).0
}

/// A 6 × n Jacobian as a (6, n) array.
pub(crate) fn jacobian<'py>(py: Python<'py>, m: &Matrix6xX<f64>) -> Bound<'py, PyArray2<f64>> {
    new_array(py, [6, m.ncols()], |out| write_rows(m, out)).0
}

/// Writes a column-major matrix row-major into `out`.
pub(crate) fn write_rows<R: nalgebra::Dim, C: nalgebra::Dim, S>(
    m: &nalgebra::Matrix<f64, R, C, S>,
    out: &mut [f64],
) where
    S: nalgebra::RawStorage<f64, R, C>,
{
    let cols = m.ncols();
    for i in 0..m.nrows() {
        for j in 0..cols {
            out[i * cols + j] = m[(i, j)];
        }
    }
}

/// A row-major buffer as a 2-D array.
pub(crate) fn array2<'py>(
    py: Python<'py>,
    v: Vec<f64>,
    shape: (usize, usize),
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    Array2::from_shape_vec(shape, v)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| PyRuntimeError::new_err(format!("internal: result buffer {e}")))
}

/// A JSON value (a report the CLI prints with `--json`) as Python objects, through `json`.
pub(crate) fn json_to_py<'py>(
    py: Python<'py>,
    value: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?
        .call_method1("loads", (value.to_string(),))
}
