//! `arkad.report`: the HTML analysis report of `arkad report`, written by the command line's
//! own library (`arkad_cli::entry_points::report`), so that the page is the same from both.

use std::path::PathBuf;

use arkad_cli::entry_points::report::{write, Settings, Subject};
use arkad_cli::CliError;
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;

use crate::model::PyModel;

/// Writes the HTML report of `model` (an `arkad.Model`, or the name of a built-in parallel
/// robot such as "delta") into the folder `out_dir` (created if missing) and returns the path
/// of the `index.html` written. `samples`, `seed` and `bench_iters` are `arkad report`'s
/// `--samples`, `--seed` and `--bench-iters` (0 skips the timing section). The GIL is released
/// while the report is built.
#[pyfunction]
#[pyo3(signature = (model, out_dir, samples = 50_000, seed = 1, bench_iters = 10_000))]
fn report(
    py: Python<'_>,
    model: &Bound<'_, PyAny>,
    out_dir: PathBuf,
    samples: usize,
    seed: u64,
    bench_iters: usize,
) -> PyResult<String> {
    let settings = Settings {
        samples,
        seed,
        bench_iters,
    };
    let written = if let Ok(m) = model.cast::<PyModel>() {
        let serial = &m.get().model;
        py.detach(|| write(Subject::Serial(serial), &out_dir, &settings))
    } else if let Ok(name) = model.extract::<String>() {
        let Some(builtin) = arkad::parallel::robots::find(&name) else {
            return Err(PyValueError::new_err(format!(
                "model: '{name}' is not a built-in parallel robot (pass an arkad.Model for a \
                 serial arm)"
            )));
        };
        py.detach(|| write(Subject::Parallel(builtin.name), &out_dir, &settings))
    } else {
        return Err(PyValueError::new_err(
            "model: expected an arkad.Model or the name of a built-in parallel robot",
        ));
    };
    match written {
        Ok((path, _, _)) => Ok(path.display().to_string()),
        Err(CliError::Input(m) | CliError::NoSolution(m)) => Err(PyValueError::new_err(m)),
        Err(CliError::Output(m)) => Err(PyOSError::new_err(m)),
    }
}

/// Adds `report` to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(report, m)?)
}
