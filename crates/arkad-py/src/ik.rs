//! Inverse kinematics: `Model.ik`, `Model.ik_all`, `Model.ik_batch` and their result types.
//! A solve that runs but does not converge is a `status`, never an exception.

use arkad::ik::{IkReport, IkSettings, IkSolver, Method};
use arkad::Model;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::convert::{self, Arg};
use crate::OrPy;

/// The outcome of one solve.
#[pyclass(module = "arkad", frozen, get_all)]
pub struct IkResult {
    /// "converged", "max_iterations", "unreachable" or "degenerate".
    status: &'static str,
    /// The configuration found (the best one when not converged), (nq,).
    q: Py<PyArray1<f64>>,
    /// Position residual (m).
    residual_pos: f64,
    /// Orientation residual (rad).
    residual_rot: f64,
    /// Numeric iterations over all attempts (0 for a closed form).
    iterations: usize,
    /// Whether `status` is "converged".
    converged: bool,
    /// The method that produced q ("analytic", "dls", …).
    method: &'static str,
    /// Whether q lies inside the joint limits.
    within_limits: bool,
}

#[pymethods]
impl IkResult {
    fn __repr__(&self) -> String {
        format!(
            "IkResult(status='{}', residual_pos={:e}, residual_rot={:e}, iterations={})",
            self.status, self.residual_pos, self.residual_rot, self.iterations
        )
    }
}

/// One solution of `Model.ik_all`.
#[pyclass(module = "arkad", frozen, get_all)]
pub struct IkSolution {
    /// Joint values, (nq,).
    q: Py<PyArray1<f64>>,
    /// The configuration label of a closed form ("lun", …) or the attempt that found it.
    label: String,
    /// Whether q lies inside the joint limits.
    within_limits: bool,
    /// Position residual (m).
    residual_pos: f64,
    /// Orientation residual (rad).
    residual_rot: f64,
}

#[pymethods]
impl IkSolution {
    fn __repr__(&self) -> String {
        format!(
            "IkSolution(label='{}', within_limits={}, residual_pos={:e})",
            self.label,
            if self.within_limits { "True" } else { "False" },
            self.residual_pos
        )
    }
}

/// The outcomes of `Model.ik_batch`, one row per target.
#[pyclass(module = "arkad", frozen, get_all)]
pub struct IkBatch {
    /// The configurations, (N, nq).
    q: Py<PyArray2<f64>>,
    /// The statuses as in `IkResult.status`, (N,) strings.
    status: Py<PyAny>,
    /// Whether each solve converged, (N,) bool.
    converged: Py<PyArray1<bool>>,
    /// Position residuals (m), (N,).
    residual_pos: Py<PyArray1<f64>>,
    /// Orientation residuals (rad), (N,).
    residual_rot: Py<PyArray1<f64>>,
    /// Numeric iterations, (N,).
    iterations: Py<PyArray1<u64>>,
}

#[pymethods]
impl IkBatch {
    fn __len__(&self, py: Python<'_>) -> usize {
        self.converged.bind(py).len().unwrap_or(0)
    }
}

/// The settings of a `method` name.
fn settings(method: &str) -> PyResult<IkSettings> {
    let method: Method = method
        .parse()
        .map_err(|e| PyValueError::new_err(format!("method: {e}")))?;
    Ok(IkSettings::with_method(method))
}

fn result(py: Python<'_>, r: &IkReport, q: &[f64]) -> IkResult {
    IkResult {
        status: r.status.name(),
        q: convert::vector(py, q).unbind(),
        residual_pos: r.residual_pos,
        residual_rot: r.residual_rot,
        iterations: r.iterations,
        converged: r.status.is_converged(),
        method: r.method.name(),
        within_limits: r.within_limits,
    }
}

/// `Model.ik`.
pub(crate) fn solve(
    model: &Model,
    target: &Bound<'_, PyAny>,
    q0: Option<&Bound<'_, PyAny>>,
    method: &str,
) -> PyResult<IkResult> {
    let py = target.py();
    let t = convert::transform(target, "T")?;
    let seed = q0.map(|q| Arg::new(q, "q0")).transpose()?;
    let seed = seed
        .as_ref()
        .map(|s| s.values(&[Some(model.nq())]))
        .transpose()?;
    let mut solver = IkSolver::new(model, settings(method)?).or_py()?;
    let report = solver.solve(&t, seed).or_py()?;
    Ok(result(py, &report, solver.q()))
}

/// `Model.ik_all`.
pub(crate) fn solve_all(
    model: &Model,
    target: &Bound<'_, PyAny>,
    q0: Option<&Bound<'_, PyAny>>,
    method: &str,
) -> PyResult<Vec<IkSolution>> {
    let py = target.py();
    let t = convert::transform(target, "T")?;
    let seed = q0.map(|q| Arg::new(q, "q0")).transpose()?;
    let seed = seed
        .as_ref()
        .map(|s| s.values(&[Some(model.nq())]))
        .transpose()?;
    let mut solver = IkSolver::new(model, settings(method)?).or_py()?;
    let (_, solutions) = solver.solve_all(&t, seed).or_py()?;
    Ok(solutions
        .iter()
        .map(|s| IkSolution {
            q: convert::vector(py, s.q.as_slice()).unbind(),
            label: s.label.clone(),
            within_limits: s.within_limits,
            residual_pos: s.residual_pos,
            residual_rot: s.residual_rot,
        })
        .collect())
}

/// One solve of a batch: its report and configuration.
type Row = (IkReport, Vec<f64>);

/// `Model.ik_batch`: one solver per rayon worker, the GIL released.
pub(crate) fn solve_batch(
    py: Python<'_>,
    model: &Model,
    targets: &Bound<'_, PyAny>,
    q0: Option<&Bound<'_, PyAny>>,
    method: &str,
) -> PyResult<IkBatch> {
    let nq = model.nq();
    let ts = Arg::new(targets, "Ts")?;
    let values = ts.values(&[None, Some(4), Some(4)])?;
    let n = ts.shape()[0];
    let poses = values
        .chunks_exact(16)
        .map(|v| convert::transform_from_rows(v, "Ts"))
        .collect::<PyResult<Vec<_>>>()?;
    let seed_arg = q0.map(|q| Arg::shared(q, "q0")).transpose()?;
    // One seed for every target, or one per target.
    let seeds: Option<(&[f64], usize)> = match &seed_arg {
        None => None,
        Some(s) if s.shape().len() == 1 => Some((s.values(&[Some(nq)])?, 0)),
        Some(s) => Some((s.values(&[Some(n), Some(nq)])?, nq)),
    };
    let settings = settings(method)?;
    // Rejects bad settings or an unsupported method once, before the workers start.
    IkSolver::new(model, settings.clone()).or_py()?;
    let rows: Vec<Row> = py
        .detach(|| {
            poses
                .par_iter()
                .enumerate()
                .map_init(
                    || IkSolver::new(model, settings.clone()),
                    |solver, (i, t)| -> arkad::Result<Row> {
                        let solver = solver.as_mut().map_err(|e| e.clone())?;
                        let seed = seeds.map(|(s, stride)| &s[i * stride..i * stride + nq]);
                        let report = solver.solve(t, seed)?;
                        Ok((report, solver.q().to_vec()))
                    },
                )
                .collect::<arkad::Result<Vec<Row>>>()
        })
        .or_py()?;
    let mut q = Vec::with_capacity(n * nq);
    for (_, row) in &rows {
        q.extend_from_slice(row);
    }
    let numpy = py.import("numpy")?;
    let status: Vec<&str> = rows.iter().map(|(r, _)| r.status.name()).collect();
    Ok(IkBatch {
        q: convert::array2(py, q, (n, nq))?.unbind(),
        status: numpy.call_method1("array", (status,))?.unbind(),
        converged: PyArray1::from_iter(py, rows.iter().map(|(r, _)| r.status.is_converged()))
            .unbind(),
        residual_pos: PyArray1::from_iter(py, rows.iter().map(|(r, _)| r.residual_pos)).unbind(),
        residual_rot: PyArray1::from_iter(py, rows.iter().map(|(r, _)| r.residual_rot)).unbind(),
        iterations: PyArray1::from_iter(py, rows.iter().map(|(r, _)| r.iterations as u64)).unbind(),
    })
}
