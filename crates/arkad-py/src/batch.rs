//! The batch calls: one row of the inputs per configuration, the GIL released while rayon's
//! workers compute, each worker running `arkad::batch`'s kernels (the configurations in SIMD
//! lanes) on its chunk of rows with its own `BatchData` (`try_for_each_init`): the rows equal
//! the single calls to round-off (‖Δ‖∞ ≤ 1e-13·max(1, ‖x‖∞)).

use arkad::batch::{self, BatchData};
use arkad::dynamics::{self, DynamicsOptions};
use arkad::kinematics::{self, ee_jacobian, ReferenceFrame};
use arkad::{Data, Model};
use nalgebra::Matrix6xX;
use numpy::{PyArray2, PyArray3};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::convert::{self, Arg};
use crate::OrPy;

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

/// Rows per rayon task of the batched kernels: whole groups of lanes (8 or 4), enough work
/// per task that scheduling costs nothing next to it.
const ROWS_PER_BATCH: usize = 64;

/// Runs `batched(model, batch, inputs of rows r, output rows r)` on chunks of
/// [`ROWS_PER_BATCH`] rows, on all cores with the GIL released, each worker with its own
/// `BatchData` (the configurations of a chunk in SIMD lanes, `arkad::batch`). A chunk that
/// fails is run again row by row through `single`, so that the error is the single call's;
/// the first error stops the batch.
pub(crate) fn run_batched<const K: usize, B, S>(
    py: Python<'_>,
    model: &Model,
    inputs: [&[f64]; K],
    n: usize,
    width: usize,
    batched: B,
    single: S,
) -> PyResult<Vec<f64>>
where
    B: Fn(&Model, &mut BatchData, [&[f64]; K], &mut [f64]) -> arkad::Result<()> + Sync,
    S: Fn(&Model, &mut Data, [&[f64]; K], &mut [f64]) -> arkad::Result<()> + Sync,
{
    let nq = model.nq();
    let mut out = vec![0.0; n * width];
    if width == 0 {
        return Ok(out);
    }
    py.detach(|| {
        out.par_chunks_mut(ROWS_PER_BATCH * width)
            .enumerate()
            .try_for_each_init(
                || BatchData::new(model),
                |batch, (c, chunk)| {
                    let first = c * ROWS_PER_BATCH;
                    let rows = chunk.len() / width;
                    let ins = inputs.map(|v| &v[first * nq..(first + rows) * nq]);
                    batched(model, batch, ins, chunk).or_else(|_| {
                        let mut data = model.data();
                        for (k, row) in chunk.chunks_mut(width).enumerate() {
                            single(model, &mut data, ins.map(|v| &v[k * nq..(k + 1) * nq]), row)?;
                        }
                        Ok(())
                    })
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
    let out = run_batched(
        py,
        model,
        inputs,
        n,
        16,
        |m, b, [q], out| batch::fk(m, b, q, out),
        |m, d, [q], row| {
            convert::write_pose(&kinematics::ee_pose(m, d, q)?, row);
            Ok(())
        },
    )?;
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
    let out = run_batched(
        py,
        model,
        inputs,
        n,
        6 * nq,
        |m, b, [q], out| batch::jacobian(m, b, q, reference, out),
        |m, d, [q], row| {
            kinematics::forward_kinematics(m, d, q)?;
            let mut j = Matrix6xX::zeros(m.nq());
            ee_jacobian(m, d, reference, &mut j)?;
            convert::write_rows(&j, row);
            Ok(())
        },
    )?;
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
    let out = run_batched(
        py,
        model,
        inputs,
        n,
        nq,
        |m, b, x, out| batch::rnea(m, b, x, &options, out),
        |m, d, [q, qd, qdd], row| {
            row.copy_from_slice(dynamics::rnea(m, d, q, qd, qdd, &options)?.as_slice());
            Ok(())
        },
    )?;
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
    let out = run_batched(
        py,
        model,
        inputs,
        n,
        nq,
        |m, b, x, out| batch::aba(m, b, x, &options, out),
        |m, d, [q, qd, tau], row| {
            row.copy_from_slice(dynamics::aba(m, d, q, qd, tau, &options)?.as_slice());
            Ok(())
        },
    )?;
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
    let out = run_batched(
        py,
        model,
        inputs,
        n,
        nq * nq,
        |m, b, [q], out| batch::crba(m, b, q, &options, out),
        |m, d, [q], row| {
            convert::write_rows(dynamics::crba(m, d, q, &options)?, row);
            Ok(())
        },
    )?;
    convert::array3(py, out, (n, nq, nq))
}
