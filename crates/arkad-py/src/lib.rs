//! Python bindings of arkad: the extension module `arkad._arkad`, re-exported by
//! `python/arkad/__init__.py` as the package `arkad` (stubs in `python/arkad/__init__.pyi`).
//!
//! The bindings add no algorithm: each method converts its arguments (`convert.rs`), calls the
//! library and returns new float64 arrays. The batch calls (`batch.rs`) release the GIL and
//! spread the rows over rayon's workers, one `Data` per worker.

mod batch;
mod calibration;
mod collision;
mod convert;
mod identification;
mod ik;
mod model;
mod parallel;
mod report;
mod trajectory;

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    arkad,
    ModelError,
    PyValueError,
    "A robot description (URDF, TOML) or data file could not be read: the message is the \
     file:line one the `arkad` command prints."
);

/// Maps a library error to Python: file and description errors to [`ModelError`], every other
/// bad input to `ValueError`.
pub(crate) fn py_err(e: arkad::Error) -> PyErr {
    match e {
        arkad::Error::Io { .. } | arkad::Error::Parse { .. } | arkad::Error::Csv { .. } => {
            ModelError::new_err(e.to_string())
        }
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// `?` on library results inside the bindings.
pub(crate) trait OrPy<T> {
    /// The result with its error mapped by [`py_err`].
    fn or_py(self) -> PyResult<T>;
}

impl<T> OrPy<T> for arkad::Result<T> {
    fn or_py(self) -> PyResult<T> {
        self.map_err(py_err)
    }
}

/// The extension module.
#[pymodule]
fn _arkad(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ModelError", m.py().get_type::<ModelError>())?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<ik::IkResult>()?;
    m.add_class::<ik::IkSolution>()?;
    m.add_class::<ik::IkBatch>()?;
    trajectory::register(m)?;
    parallel::register(m)?;
    identification::register(m)?;
    calibration::register(m)?;
    collision::register(m)?;
    report::register(m)?;
    Ok(())
}
