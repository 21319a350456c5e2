//! The batch calls: one row of the inputs per configuration, the GIL released while rayon's
//! workers compute. The rows are cut into chunks of [`CHUNK_ROWS`]; each worker keeps its
//! own workspace (`try_for_each_init`) across the chunks it takes and runs one per-chunk
//! kernel (`*_rows` below) on each, writing straight into the output array's buffer, so that
//! the rows come out exactly as the single calls compute them.

use arkad::dynamics::{self, DynamicsOptions};
use arkad::kinematics::{self, compute_ee_jacobian, ee_jacobian, ReferenceFrame};
use arkad::{Data, Model};
use nalgebra::Matrix6xX;
use numpy::{PyArray2, PyArray3};
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::convert::{self, Arg};
use crate::OrPy;

/// Rows per rayon task: enough work per task that scheduling costs nothing next to it
/// (a task is ≥ 10 µs even for `fk`), few enough that two cores still share a batch of a
/// few hundred rows; a multiple of every SIMD lane count.
const CHUNK_ROWS: usize = 64;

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

/// Runs `kernel(workspace, inputs of the chunk's rows, output of those rows)` over chunks of
/// [`CHUNK_ROWS`] rows on all cores with the GIL released, one workspace (made by `init`)
/// per rayon worker; `out` holds `width` values per row. The first error stops the batch.
pub(crate) fn run<const K: usize, S, I, F>(
    py: Python<'_>,
    nq: usize,
    inputs: [&[f64]; K],
    out: &mut [f64],
    width: usize,
    init: I,
    kernel: F,
) -> PyResult<()>
where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, [&[f64]; K], &mut [f64]) -> arkad::Result<()> + Sync + Send,
{
    if out.is_empty() {
        return Ok(());
    }
    py.detach(|| {
        out.par_chunks_mut(width * CHUNK_ROWS)
            .enumerate()
            .try_for_each_init(init, |state, (c, chunk)| {
                let (first, count) = (c * CHUNK_ROWS, chunk.len() / width);
                let rows = inputs.map(|v| &v[first * nq..(first + count) * nq]);
                kernel(state, rows, chunk)
            })
    })
    .or_py()
}

/// The rows of a chunk: `(row i of each input (nq values), row i of the output (width
/// values))`, for the kernels that loop over single calls.
fn each_row<'a, const K: usize>(
    inputs: [&'a [f64]; K],
    nq: usize,
    out: &'a mut [f64],
    width: usize,
) -> impl Iterator<Item = ([&'a [f64]; K], &'a mut [f64])> {
    out.chunks_exact_mut(width)
        .enumerate()
        .map(move |(i, row)| (inputs.map(|v| &v[i * nq..(i + 1) * nq]), row))
}

/// `fk_batch`.
pub(crate) fn fk<'py>(
    py: Python<'py>,
    model: &Model,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let args = [Arg::shared(q, "Q")?];
    let nq = model.nq();
    let (n, inputs) = rows(&args, nq)?;
    let (array, done) = convert::new_array(py, [n, 4, 4], |out| {
        run(
            py,
            nq,
            inputs,
            out,
            16,
            || model.data(),
            |d, [q], out| fk_rows(model, d, q, out),
        )
    });
    done.map(|()| array)
}

/// The kernel of `fk_batch`: 16 values (the pose, row-major) per row of `q`.
fn fk_rows(model: &Model, data: &mut Data, q: &[f64], out: &mut [f64]) -> arkad::Result<()> {
    for ([q], row) in each_row([q], model.nq(), out, 16) {
        convert::write_pose(&kinematics::ee_pose(model, data, q)?, row);
    }
    Ok(())
}

/// `jacobian_batch`.
pub(crate) fn jacobian<'py>(
    py: Python<'py>,
    model: &Model,
    q: &Bound<'py, PyAny>,
    reference: ReferenceFrame,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let args = [Arg::shared(q, "Q")?];
    let nq = model.nq();
    let (n, inputs) = rows(&args, nq)?;
    // The local and spatial Jacobians have no block of their own in `Data`: each worker keeps
    // one beside its workspace.
    let init = || (model.data(), Matrix6xX::zeros(nq));
    let (array, done) = convert::new_array(py, [n, 6, nq], |out| {
        run(py, nq, inputs, out, 6 * nq, init, |(d, j), [q], out| {
            jacobian_rows(model, d, j, reference, q, out)
        })
    });
    done.map(|()| array)
}

/// The kernel of `jacobian_batch`: 6·nq values (the Jacobian, row-major) per row of `q`.
fn jacobian_rows(
    model: &Model,
    data: &mut Data,
    j: &mut Matrix6xX<f64>,
    reference: ReferenceFrame,
    q: &[f64],
    out: &mut [f64],
) -> arkad::Result<()> {
    let nq = model.nq();
    for ([q], row) in each_row([q], nq, out, 6 * nq) {
        if reference == ReferenceFrame::LocalWorldAligned {
            convert::write_rows(compute_ee_jacobian(model, data, q)?, row);
        } else {
            kinematics::forward_kinematics(model, data, q)?;
            ee_jacobian(model, data, reference, j)?;
            convert::write_rows(j, row);
        }
    }
    Ok(())
}

/// `rnea_batch`.
pub(crate) fn rnea<'py>(
    py: Python<'py>,
    model: &Model,
    [q, qd, qdd]: [&Bound<'py, PyAny>; 3],
    options: DynamicsOptions,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let args = [
        Arg::shared(q, "Q")?,
        Arg::shared(qd, "QD")?,
        Arg::shared(qdd, "QDD")?,
    ];
    let nq = model.nq();
    let (n, inputs) = rows(&args, nq)?;
    let (array, done) = convert::new_array(py, [n, nq], |out| {
        run(
            py,
            nq,
            inputs,
            out,
            nq,
            || model.data(),
            |d, [q, qd, qdd], out| rnea_rows(model, d, [q, qd, qdd], &options, out),
        )
    });
    done.map(|()| array)
}

/// The kernel of `rnea_batch`: τ (nq values) per row of `q`, `qd`, `qdd`.
fn rnea_rows(
    model: &Model,
    data: &mut Data,
    [q, qd, qdd]: [&[f64]; 3],
    options: &DynamicsOptions,
    out: &mut [f64],
) -> arkad::Result<()> {
    let nq = model.nq();
    for ([q, qd, qdd], tau) in each_row([q, qd, qdd], nq, out, nq) {
        tau.copy_from_slice(dynamics::rnea(model, data, q, qd, qdd, options)?.as_slice());
    }
    Ok(())
}

/// `aba_batch`.
pub(crate) fn aba<'py>(
    py: Python<'py>,
    model: &Model,
    [q, qd, tau]: [&Bound<'py, PyAny>; 3],
    options: DynamicsOptions,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let args = [
        Arg::shared(q, "Q")?,
        Arg::shared(qd, "QD")?,
        Arg::shared(tau, "TAU")?,
    ];
    let nq = model.nq();
    let (n, inputs) = rows(&args, nq)?;
    let (array, done) = convert::new_array(py, [n, nq], |out| {
        run(
            py,
            nq,
            inputs,
            out,
            nq,
            || model.data(),
            |d, [q, qd, tau], out| aba_rows(model, d, [q, qd, tau], &options, out),
        )
    });
    done.map(|()| array)
}

/// The kernel of `aba_batch`: q̈ (nq values) per row of `q`, `qd`, `tau`.
fn aba_rows(
    model: &Model,
    data: &mut Data,
    [q, qd, tau]: [&[f64]; 3],
    options: &DynamicsOptions,
    out: &mut [f64],
) -> arkad::Result<()> {
    let nq = model.nq();
    for ([q, qd, tau], qdd) in each_row([q, qd, tau], nq, out, nq) {
        qdd.copy_from_slice(dynamics::aba(model, data, q, qd, tau, options)?.as_slice());
    }
    Ok(())
}

/// `mass_matrix_batch`.
pub(crate) fn mass_matrix<'py>(
    py: Python<'py>,
    model: &Model,
    q: &Bound<'py, PyAny>,
    options: DynamicsOptions,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let args = [Arg::shared(q, "Q")?];
    let nq = model.nq();
    let (n, inputs) = rows(&args, nq)?;
    let (array, done) = convert::new_array(py, [n, nq, nq], |out| {
        run(
            py,
            nq,
            inputs,
            out,
            nq * nq,
            || model.data(),
            |d, [q], out| mass_matrix_rows(model, d, q, &options, out),
        )
    });
    done.map(|()| array)
}

/// The kernel of `mass_matrix_batch`: M (nq·nq values, row-major) per row of `q`.
fn mass_matrix_rows(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    options: &DynamicsOptions,
    out: &mut [f64],
) -> arkad::Result<()> {
    let nq = model.nq();
    for ([q], row) in each_row([q], nq, out, nq * nq) {
        convert::write_rows(dynamics::crba(model, data, q, options)?, row);
    }
    Ok(())
}
