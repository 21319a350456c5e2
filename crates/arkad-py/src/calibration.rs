//! `arkad.calibrate`: the geometric parameters of a DH arm from measured tool poses (or
//! positions) at known joint values; the calibrated model and a report with the fields of
//! `arkad calibrate --json`.

use arkad::calibration::{
    calibrate as solve, CalibrationModel, CalibrationSettings, Measurement, MeasurementKind,
};
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::batch;
use crate::convert::{self, Arg};
use crate::model::PyModel;
use crate::OrPy;

/// Calibrates `model` (a DH model) from joint values q (N, nq) and measured tool poses
/// (N, 4, 4), or tool positions (N, 3); returns (calibrated Model, report dict: "status",
/// "iterations", "parameters" [{"name", "nominal", "calibrated", "error", "std",
/// "identified"}], "unidentifiable", "rms_position_before/after", …).
#[pyfunction]
fn calibrate<'py>(
    py: Python<'py>,
    model: &PyModel,
    q: &Bound<'py, PyAny>,
    poses: &Bound<'py, PyAny>,
) -> PyResult<(PyModel, Bound<'py, PyDict>)> {
    let cal = CalibrationModel::new(&model.model).or_py()?;
    let nq = cal.nq();
    let q_arg = [Arg::new(q, "q")?];
    let (n, [qs]) = batch::rows(&q_arg, nq)?;
    let p = Arg::new(poses, "poses")?;
    let (kind, values) = if p.shape().len() == 2 {
        (MeasurementKind::Position, p.values(&[Some(n), Some(3)])?)
    } else {
        (
            MeasurementKind::Pose,
            p.values(&[Some(n), Some(4), Some(4)])?,
        )
    };
    let stride = values.len() / n.max(1);
    let mut data = Vec::with_capacity(n);
    for i in 0..n {
        let v = &values[i * stride..(i + 1) * stride];
        let q = qs[i * nq..(i + 1) * nq].to_vec();
        data.push(match kind {
            MeasurementKind::Position => Measurement {
                q,
                position: Vector3::new(v[0], v[1], v[2]),
                rotation: None,
            },
            _ => {
                let t = convert::transform_from_rows(v, "poses")?;
                Measurement {
                    q,
                    position: t.translation.vector,
                    rotation: Some(t.rotation),
                }
            }
        });
    }
    let settings = CalibrationSettings::default();
    let c = py.detach(|| solve(&cal, &data, kind, &settings)).or_py()?;
    let calibrated = PyModel::new(cal.model(&c.errors).or_py()?);
    let d = PyDict::new(py);
    d.set_item("robot", model.model.name())?;
    d.set_item("poses", n)?;
    d.set_item(
        "kind",
        if kind == MeasurementKind::Position {
            "position"
        } else {
            "pose"
        },
    )?;
    d.set_item("status", c.status.name())?;
    d.set_item("iterations", c.iterations)?;
    d.set_item("unit_weight_sigma", c.unit_weight_sigma)?;
    let params = PyList::empty(py);
    for (k, par) in cal.parameters().iter().enumerate() {
        let e = PyDict::new(py);
        e.set_item("name", &par.name)?;
        e.set_item("unit", if par.is_angle { "rad" } else { "m" })?;
        e.set_item("nominal", par.nominal)?;
        e.set_item("calibrated", par.nominal + c.errors[k])?;
        e.set_item("error", c.errors[k])?;
        e.set_item("std", c.std[k])?;
        e.set_item("identified", c.std[k].is_some())?;
        params.append(e)?;
    }
    d.set_item("parameters", params)?;
    let lost = PyList::empty(py);
    for u in &c.identifiability.unidentifiable {
        let e = PyDict::new(py);
        e.set_item("name", &cal.parameters()[u.parameter].name)?;
        e.set_item("reason", &u.reason)?;
        let same: Vec<&str> = u
            .same_effect_as
            .iter()
            .map(|&(k, _)| cal.parameters()[k].name.as_str())
            .collect();
        e.set_item("same_effect_as", same)?;
        lost.append(e)?;
    }
    d.set_item("unidentifiable", lost)?;
    d.set_item("rms_position_before", c.before.position)?;
    d.set_item("rms_position_after", c.after.position)?;
    d.set_item("max_position_before", c.before.max_position)?;
    d.set_item("max_position_after", c.after.max_position)?;
    d.set_item("rms_orientation_before", c.before.orientation)?;
    d.set_item("rms_orientation_after", c.after.orientation)?;
    let id = &c.identifiability;
    d.set_item("observability_index", id.observability_index)?;
    d.set_item("min_singular_value", id.min_singular_value)?;
    d.set_item("condition_number", id.condition_number)?;
    Ok((calibrated, d))
}

/// Adds `calibrate` to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    Ok(())
}
