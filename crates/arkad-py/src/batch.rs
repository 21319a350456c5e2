//! The batch calls: one row of the inputs per configuration, the GIL released while rayon's
//! workers compute. The rows are cut into chunks of [`CHUNK_ROWS`]; each worker keeps its
//! own workspace (`try_for_each_init`) across the chunks it takes and runs one per-chunk
//! kernel (`*_rows` below) on each, writing straight into the output array's buffer. The
//! kernels are `arkad::batch`'s (the configurations of a chunk in SIMD lanes), equal to the
//! single calls to round-off (‖Δ‖∞ ≤ 1e-13·max(1, ‖x‖∞)); a chunk the batched kernel refuses
//! is run again row by row through the single call, so that the error is the single call's.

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

/// The workspace of one rayon worker: the batched kernels' and the single call's (the
/// latter only used to name the row of an error).
struct Workspace {
    batch: BatchData,
    data: Data,
}

impl Workspace {
    fn new(model: &Model) -> Self {
        Self {
            batch: BatchData::new(model),
            data: model.data(),
        }
    }
}

/// The rows of a chunk: `(row i of each input (nq values), row i of the output (width
/// values))`, for the single-call fallback that names the failing row.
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
            || Workspace::new(model),
            |w, [q], out| fk_rows(model, w, q, out),
        )
    });
    done.map(|()| array)
}

/// The kernel of `fk_batch`: 16 values (the pose, row-major) per row of `q`.
fn fk_rows(model: &Model, w: &mut Workspace, q: &[f64], out: &mut [f64]) -> arkad::Result<()> {
    batch::fk(model, &mut w.batch, q, out).or_else(|_| {
        for ([q], row) in each_row([q], model.nq(), out, 16) {
            convert::write_pose(&kinematics::ee_pose(model, &mut w.data, q)?, row);
        }
        Ok(())
    })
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
    let (array, done) = convert::new_array(py, [n, 6, nq], |out| {
        run(
            py,
            nq,
            inputs,
            out,
            6 * nq,
            || Workspace::new(model),
            |w, [q], out| jacobian_rows(model, w, reference, q, out),
        )
    });
    done.map(|()| array)
}

/// The kernel of `jacobian_batch`: 6·nq values (the Jacobian, row-major) per row of `q`.
fn jacobian_rows(
    model: &Model,
    w: &mut Workspace,
    reference: ReferenceFrame,
    q: &[f64],
    out: &mut [f64],
) -> arkad::Result<()> {
    let nq = model.nq();
    batch::jacobian(model, &mut w.batch, q, reference, out).or_else(|_| {
        let mut j = Matrix6xX::zeros(nq);
        for ([q], row) in each_row([q], nq, out, 6 * nq) {
            kinematics::forward_kinematics(model, &mut w.data, q)?;
            ee_jacobian(model, &w.data, reference, &mut j)?;
            convert::write_rows(&j, row);
        }
        Ok(())
    })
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
            || Workspace::new(model),
            |w, x, out| rnea_rows(model, w, x, &options, out),
        )
    });
    done.map(|()| array)
}

/// The kernel of `rnea_batch`: τ (nq values) per row of `q`, `qd`, `qdd`.
fn rnea_rows(
    model: &Model,
    w: &mut Workspace,
    x: [&[f64]; 3],
    options: &DynamicsOptions,
    out: &mut [f64],
) -> arkad::Result<()> {
    let nq = model.nq();
    batch::rnea(model, &mut w.batch, x, options, out).or_else(|_| {
        for ([q, qd, qdd], tau) in each_row(x, nq, out, nq) {
            let row = dynamics::rnea(model, &mut w.data, q, qd, qdd, options)?;
            tau.copy_from_slice(row.as_slice());
        }
        Ok(())
    })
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
            || Workspace::new(model),
            |w, x, out| aba_rows(model, w, x, &options, out),
        )
    });
    done.map(|()| array)
}

/// The kernel of `aba_batch`: q̈ (nq values) per row of `q`, `qd`, `tau`.
fn aba_rows(
    model: &Model,
    w: &mut Workspace,
    x: [&[f64]; 3],
    options: &DynamicsOptions,
    out: &mut [f64],
) -> arkad::Result<()> {
    let nq = model.nq();
    batch::aba(model, &mut w.batch, x, options, out).or_else(|_| {
        for ([q, qd, tau], qdd) in each_row(x, nq, out, nq) {
            let row = dynamics::aba(model, &mut w.data, q, qd, tau, options)?;
            qdd.copy_from_slice(row.as_slice());
        }
        Ok(())
    })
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
            || Workspace::new(model),
            |w, [q], out| mass_matrix_rows(model, w, q, &options, out),
        )
    });
    done.map(|()| array)
}

/// The kernel of `mass_matrix_batch`: M (nq·nq values, row-major) per row of `q`.
fn mass_matrix_rows(
    model: &Model,
    w: &mut Workspace,
    q: &[f64],
    options: &DynamicsOptions,
    out: &mut [f64],
) -> arkad::Result<()> {
    let nq = model.nq();
    batch::crba(model, &mut w.batch, q, options, out).or_else(|_| {
        for ([q], row) in each_row([q], nq, out, nq * nq) {
            convert::write_rows(dynamics::crba(model, &mut w.data, q, options)?, row);
        }
        Ok(())
    })
}
