//! `arkad.identify`: dynamic parameters from measured joint trajectories and torques, with
//! the fields of `arkad identify --json`.

use arkad::identification::{
    estimate, parameters, BaseParameterSettings, BaseParameters, EstimationSettings, LambdaChoice,
    Method, Observations, ParameterSet, Samples, Summary, DEFAULT_MIN_VELOCITY,
};
use nalgebra::DVector;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::batch;
use crate::convert::{self, Arg};
use crate::model::{options, PyModel};
use crate::OrPy;

/// The estimator of a `method` name.
fn method(name: &str) -> PyResult<Method> {
    match name {
        "ols" => Ok(Method::Ols),
        "wls" => Ok(Method::Wls),
        "damped" => Ok(Method::Damped),
        "consistent" => Ok(Method::Consistent),
        other => Err(PyValueError::new_err(format!(
            "method: expected 'ols', 'wls', 'damped' or 'consistent', got '{other}'"
        ))),
    }
}

/// λ of the damped method: a number ≥ 0, "gcv" (default) or "lcurve".
fn lambda(obj: Option<&Bound<'_, PyAny>>, method: Method) -> PyResult<LambdaChoice> {
    let Some(obj) = obj else {
        return Ok(LambdaChoice::default());
    };
    if method != Method::Damped {
        return Err(PyValueError::new_err(
            "lambda_: applies to method='damped' only",
        ));
    }
    if let Ok(x) = obj.extract::<f64>() {
        if !(x >= 0.0 && x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "lambda_: expected λ ≥ 0, got {x}"
            )));
        }
        return Ok(LambdaChoice::Fixed(x));
    }
    match obj.extract::<String>()?.as_str() {
        "gcv" => Ok(LambdaChoice::Gcv),
        "lcurve" => Ok(LambdaChoice::LCurve),
        other => Err(PyValueError::new_err(format!(
            "lambda_: expected a number, 'gcv' or 'lcurve', got '{other}'"
        ))),
    }
}

/// Identifies the base dynamic parameters of `model` from samples q, qd, qdd, tau (each
/// (N, nq)); returns a dict with the fields of `arkad identify --json` ("n_base",
/// "parameters" [{"name", "expression", "value", "std", "relative_std"}], "rms_residual",
/// "sigma", "condition_number", "rows", "consistency", …). Samples with |q̇| below
/// `min_velocity` on a joint leave that joint's equation out (friction is discontinuous there).
#[pyfunction]
#[pyo3(signature = (model, q, qd, qdd, tau, method="ols", lambda_=None, rigid=false,
    min_velocity=DEFAULT_MIN_VELOCITY))]
#[allow(clippy::too_many_arguments)]
fn identify<'py>(
    py: Python<'py>,
    model: &PyModel,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    method: &str,
    lambda_: Option<&Bound<'py, PyAny>>,
    rigid: bool,
    min_velocity: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let m = &model.model;
    let nq = m.nq();
    let args = [
        Arg::new(q, "q")?,
        Arg::new(qd, "qd")?,
        Arg::new(qdd, "qdd")?,
        Arg::new(tau, "tau")?,
    ];
    let (n, [q, qd, qdd, tau]) = batch::rows(&args, nq)?;
    let rows = |v: &[f64]| -> Vec<DVector<f64>> {
        v.chunks_exact(nq.max(1))
            .map(DVector::from_column_slice)
            .collect()
    };
    let samples = Samples {
        // The estimate uses no time; the sample index stands in for it.
        t: (0..n).map(|k| k as f64).collect(),
        q: rows(q),
        qd: rows(qd),
        qdd: rows(qdd),
        tau: rows(tau),
    };
    let method = self::method(method)?;
    let settings = EstimationSettings {
        method,
        lambda: lambda(lambda_, method)?,
        ..EstimationSettings::default()
    };
    let dyn_options = options(rigid);
    let set = ParameterSet::for_options(&dyn_options);
    let summary = py
        .detach(|| -> arkad::Result<Summary> {
            let obs = Observations::build(m, dyn_options, &samples, min_velocity, |_, _| {})?;
            let base = BaseParameters::compute(m, dyn_options, &BaseParameterSettings::default())?;
            let est = estimate(&obs, &base, &parameters(m, set), &settings)?;
            Ok(est.summary(&base, None))
        })
        .or_py()?;
    let mut value = serde_json::to_value(&summary)
        .map_err(|e| PyValueError::new_err(format!("identify: {e}")))?;
    value["robot"] = m.name().into();
    convert::json_to_py(py, &value)
}

/// Adds `identify` to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(identify, m)?)?;
    Ok(())
}
