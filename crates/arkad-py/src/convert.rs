//! Arguments in, arrays out: any array-like becomes a C-contiguous float64 view with its shape
//! checked, and every result is a new float64 array the caller owns.

use nalgebra::{DMatrix, Matrix4, Matrix6xX};
use numpy::ndarray::{Array2, Array3};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;

use arkad::spatial::{Transform, TransformExt};

/// `numpy.ascontiguousarray`, looked up once.
static ASCONTIGUOUS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// Arrays up to this many values are copied out of NumPy rather than borrowed: for the small
/// vectors of the single calls a copy costs less than NumPy's borrow tracking.
const COPY_MAX_LEN: usize = 256;

/// An argument's float64 values, borrowed from a C-contiguous array or copied out of it.
enum Values<'py> {
    Borrowed(PyReadonlyArrayDyn<'py, f64>),
    Copied { values: Vec<f64>, shape: Vec<usize> },
}

/// A float64, C-contiguous array holding an argument's values.
pub(crate) struct Arg<'py> {
    values: Values<'py>,
    name: &'static str,
}

impl<'py> Arg<'py> {
    /// Converts `obj` (a NumPy array of any dtype and layout, a list, a tuple…) to float64.
    /// An array that already is float64 and C-contiguous is used without conversion.
    pub(crate) fn new(obj: &Bound<'py, PyAny>, name: &'static str) -> PyResult<Self> {
        if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
            if a.is_c_contiguous() {
                if let Some(values) = Self::take(a) {
                    return Ok(Self { values, name });
                }
            }
        }
        let py = obj.py();
        let convert = ASCONTIGUOUS.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
            Ok(py.import("numpy")?.getattr("ascontiguousarray")?.unbind())
        })?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("dtype", "float64")?;
        let converted = convert.bind(py).call((obj,), Some(&kwargs)).map_err(|e| {
            PyValueError::new_err(format!("{name}: expected an array of numbers ({e})"))
        })?;
        let array = converted
            .cast::<PyArrayDyn<f64>>()
            .map_err(|_| PyValueError::new_err(format!("{name}: expected an array of numbers")))?;
        let values = Self::take(array)
            .ok_or_else(|| PyValueError::new_err(format!("{name}: the array is being written")))?;
        Ok(Self { values, name })
    }

    /// Copies a small array, borrows a large one; `None` when it cannot be read.
    fn take(a: &Bound<'py, PyArrayDyn<f64>>) -> Option<Values<'py>> {
        if a.len() <= COPY_MAX_LEN {
            let values = a.to_vec().ok()?;
            return Some(Values::Copied {
                values,
                shape: a.shape().to_vec(),
            });
        }
        a.try_readonly().ok().map(Values::Borrowed)
    }

    /// The shape of the array.
    pub(crate) fn shape(&self) -> &[usize] {
        match &self.values {
            Values::Borrowed(a) => a.shape(),
            Values::Copied { shape, .. } => shape,
        }
    }

    /// The values, row-major.
    fn all(&self) -> PyResult<&[f64]> {
        match &self.values {
            Values::Borrowed(a) => a
                .as_slice()
                .map_err(|e| PyValueError::new_err(format!("{}: {e}", self.name))),
            Values::Copied { values, .. } => Ok(values),
        }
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

/// A pose as a (4, 4) array.
pub(crate) fn pose<'py>(py: Python<'py>, t: &Transform) -> Bound<'py, PyArray2<f64>> {
    let m = t.to_matrix4();
    Array2::from_shape_fn((4, 4), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// Poses as a (k, 4, 4) array.
pub(crate) fn poses<'py, 'a>(
    py: Python<'py>,
    ts: impl ExactSizeIterator<Item = &'a Transform>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let k = ts.len();
    let mut v = vec![0.0; 16 * k];
    for (t, out) in ts.zip(v.chunks_exact_mut(16)) {
        write_pose(t, out);
    }
    array3(py, v, (k, 4, 4))
}

/// A vector as a (n,) array.
pub(crate) fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A matrix as a (rows, cols) array.
pub(crate) fn matrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn(m.shape(), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A 6 × n Jacobian as a (6, n) array.
pub(crate) fn jacobian<'py>(py: Python<'py>, m: &Matrix6xX<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn(m.shape(), |(i, j)| m[(i, j)]).into_pyarray(py)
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

/// A row-major buffer as a 3-D array.
pub(crate) fn array3<'py>(
    py: Python<'py>,
    v: Vec<f64>,
    shape: (usize, usize, usize),
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    Array3::from_shape_vec(shape, v)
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
