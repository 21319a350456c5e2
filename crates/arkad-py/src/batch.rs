//! The batch calls: one row of the inputs per configuration, the GIL released while rayon's
//! workers compute, each worker with its own `Data` (`try_for_each_init`), so that the rows
//! come out exactly as the single calls compute them.

use arkad::dynamics::{self, DynamicsOptions};
use arkad::kinematics::{self, compute_ee_jacobian, ee_jacobian, ReferenceFrame};
use arkad::{Data, Model};
use nalgebra::Matrix6xX;
use numpy::{PyArray2, PyArray3};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::convert::{self, Arg};
use crate::OrPy;

/// Rows per rayon task: enough work per task that scheduling costs nothing next to it.
const MIN_ROWS_PER_TASK: usize = 32;

/// Checks that the inputs are `(N, nq)` arrays with the first one's N; returns N and their
/// values.
pub(crate) fn rows<'a, const K: usize>(
    args: &'a [Arg<'_>; K],
    nq: usize,
) -> PyResult<(usize, [&'a [f64]; K])> {
    let first = args[0].values(&[None, Some(nq)])?;
    let n = args[0].shape()[0];
    let mut values: [&[f64]; K] = [first; K];
    for (k, a) in args.iter().enumerate().skip(1) {
        values[k] = a.values(&[Some(n), Some(nq)])?;
    }
    Ok((n, values))
}

/// Runs `f(model, data, inputs of row i, output row i)` for every row on all cores with the
/// GIL released; the first error stops the batch.
pub(crate) fn run<const K: usize, F>(
    py: Python<'_>,
    model: &Model,
    inputs: [&[f64]; K],
    n: usize,
    width: usize,
    f: F,
) -> PyResult<Vec<f64>>
where
    F: Fn(&Model, &mut Data, [&[f64]; K], &mut [f64]) -> arkad::Result<()> + Sync,
{
    let nq = model.nq();
    let mut out = vec![0.0; n * width];
    py.detach(|| {
        out.par_chunks_mut(width.max(1))
            .enumerate()
            .with_min_len(MIN_ROWS_PER_TASK)
            .try_for_each_init(
                || model.data(),
                |data, (i, row)| {
                    let row_inputs = inputs.map(|v| &v[i * nq..(i + 1) * nq]);
                    f(model, data, row_inputs, row)
                },
            )
    })
    .or_py()?;
    Ok(out)
}

/// `fk_batch`.
pub(crate) fn fk<'py>(
    py: Python<'py>,
    model: &Model,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let args = [Arg::new(q, "Q")?];
    let (n, inputs) = rows(&args, model.nq())?;
    let out = run(py, model, inputs, n, 16, |m, d, [q], row| {
        convert::write_pose(&kinematics::ee_pose(m, d, q)?, row);
        Ok(())
    })?;
    convert::array3(py, out, (n, 4, 4))
}

/// `jacobian_batch`.
pub(crate) fn jacobian<'py>(
    py: Python<'py>,
    model: &Model,
    q: &Bound<'py, PyAny>,
    reference: ReferenceFrame,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let args = [Arg::new(q, "Q")?];
    let nq = model.nq();
    let (n, inputs) = rows(&args, nq)?;
    let out = run(py, model, inputs, n, 6 * nq, |m, d, [q], row| {
        if reference == ReferenceFrame::LocalWorldAligned {
            convert::write_rows(compute_ee_jacobian(m, d, q)?, row);
        } else {
            kinematics::forward_kinematics(m, d, q)?;
            // The local and spatial Jacobians have no block of their own in `Data`.
            let mut j = Matrix6xX::zeros(m.nq());
            ee_jacobian(m, d, reference, &mut j)?;
            convert::write_rows(&j, row);
        }
        Ok(())
    })?;
    convert::array3(py, out, (n, 6, nq))
}

/// `rnea_batch`.
pub(crate) fn rnea<'py>(
    py: Python<'py>,
    model: &Model,
    [q, qd, qdd]: [&Bound<'py, PyAny>; 3],
    options: DynamicsOptions,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let args = [
        Arg::new(q, "Q")?,
        Arg::new(qd, "QD")?,
        Arg::new(qdd, "QDD")?,
    ];
    let nq = model.nq();
    let (n, inputs) = rows(&args, nq)?;
    let out = run(py, model, inputs, n, nq, |m, d, [q, qd, qdd], row| {
        row.copy_from_slice(dynamics::rnea(m, d, q, qd, qdd, &options)?.as_slice());
        Ok(())
    })?;
    convert::array2(py, out, (n, nq))
}

/// `aba_batch`.
pub(crate) fn aba<'py>(
    py: Python<'py>,
    model: &Model,
    [q, qd, tau]: [&Bound<'py, PyAny>; 3],
    options: DynamicsOptions,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let args = [
        Arg::new(q, "Q")?,
        Arg::new(qd, "QD")?,
        Arg::new(tau, "TAU")?,
    ];
    let nq = model.nq();
    let (n, inputs) = rows(&args, nq)?;
    let out = run(py, model, inputs, n, nq, |m, d, [q, qd, tau], row| {
        row.copy_from_slice(dynamics::aba(m, d, q, qd, tau, &options)?.as_slice());
        Ok(())
    })?;
    convert::array2(py, out, (n, nq))
}

/// `mass_matrix_batch`.
pub(crate) fn mass_matrix<'py>(
    py: Python<'py>,
    model: &Model,
    q: &Bound<'py, PyAny>,
    options: DynamicsOptions,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let args = [Arg::new(q, "Q")?];
    let nq = model.nq();
    let (n, inputs) = rows(&args, nq)?;
    let out = run(py, model, inputs, n, nq * nq, |m, d, [q], row| {
        convert::write_rows(dynamics::crba(m, d, q, &options)?, row);
        Ok(())
    })?;
    convert::array3(py, out, (n, nq, nq))
}
