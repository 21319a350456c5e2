//! Levenberg-Marquardt on the identification Jacobian (Marquardt 1963; Mooring, Roth & Driels
//! 1991, §7.3; Nocedal & Wright 2006, §10.3): minimise `½‖W(y − f(p))‖²` over the identifiable
//! parameters, the others held at their nominal values.
//!
//! In the scaled variables `x_k = p_k / s_k` (see [`Scaling`]) a step solves
//! `(J̃ᵀJ̃ + λ·diag(J̃ᵀJ̃))·δ = J̃ᵀr̃` by Cholesky; an accepted step (the cost decreased) divides
//! λ by 10, a rejected one multiplies it by 10. The iteration stops when an accepted step is
//! below [`CalibrationSettings::step_tolerance`] in scaled units (converged), after
//! [`CalibrationSettings::max_iterations`] (the best point so far is kept and is usable), or
//! when the cost or the Jacobian is not finite (failed: no usable result).
//!
//! Standard deviations: `cov(x) = ŝ²·(J̃ᵀJ̃)⁻¹` at the solution with the unit-weight variance
//! `ŝ² = ‖r̃‖²/(rows − m)` (the residual, not the assumed noise, sets the scale), mapped back by
//! the column scales.

use nalgebra::{DMatrix, DVector};

use super::identifiability::{columns, identifiability, Identifiability};
use super::identification_jacobian::{fill, rows_per_pose, write_residual, Scaling};
use super::measurements::{Measurement, MeasurementKind};
use super::parameterisation::CalibrationModel;
use crate::error::{check_len, Error, Result};

/// Settings of [`calibrate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CalibrationSettings {
    /// Row weights and column scales.
    pub scaling: Scaling,
    /// Iteration limit (default 100).
    pub max_iterations: usize,
    /// Converged when an accepted step is below this in scaled units (default 1e-10: a
    /// ten-billionth of a typical error).
    pub step_tolerance: f64,
    /// Initial damping λ (default 1e-3).
    pub initial_damping: f64,
}

impl Default for CalibrationSettings {
    fn default() -> Self {
        Self {
            scaling: Scaling::default(),
            max_iterations: 100,
            step_tolerance: 1e-10,
            initial_damping: 1e-3,
        }
    }
}

impl CalibrationSettings {
    /// Checks the fields.
    pub fn validate(&self) -> Result<()> {
        self.scaling.validate()?;
        if self.max_iterations == 0 {
            return Err(Error::invalid("max iterations", "must be at least 1"));
        }
        for (what, v) in [
            ("step tolerance", self.step_tolerance),
            ("initial damping", self.initial_damping),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(
                    what,
                    format!("{v} (must be finite and > 0)"),
                ));
            }
        }
        Ok(())
    }
}

/// How the iteration ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CalibrationStatus {
    /// The step fell below the tolerance.
    Converged,
    /// The iteration limit was reached; the best point found is returned.
    MaxIterations,
    /// The damping grew without bound: no step decreases the cost (a minimum to round-off).
    Stalled,
    /// The cost or the Jacobian became non-finite: no usable result.
    Failed,
}

impl CalibrationStatus {
    /// `converged`, `max_iterations`, `stalled`, `failed`.
    pub fn name(self) -> &'static str {
        match self {
            CalibrationStatus::Converged => "converged",
            CalibrationStatus::MaxIterations => "max_iterations",
            CalibrationStatus::Stalled => "stalled",
            CalibrationStatus::Failed => "failed",
        }
    }

    /// Whether the parameters are usable (all but [`CalibrationStatus::Failed`]).
    pub fn usable(self) -> bool {
        self != CalibrationStatus::Failed
    }
}

/// RMS of the pose errors of a measurement set.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct ResidualRms {
    /// RMS over poses of the position error norm (m).
    pub position: f64,
    /// RMS over poses of the rotation error angle (rad); `None` for position data.
    pub orientation: Option<f64>,
    /// Largest position error norm (m).
    pub max_position: f64,
}

/// The result of [`calibrate`].
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Calibration {
    /// How the iteration ended.
    pub status: CalibrationStatus,
    /// Iterations taken.
    pub iterations: usize,
    /// The estimated error of every parameter (unidentifiable ones 0), in
    /// [`CalibrationModel::parameters`] order.
    pub errors: Vec<f64>,
    /// Standard deviation of each estimate; `None` for the unidentifiable ones.
    pub std: Vec<Option<f64>>,
    /// Covariance of the identifiable estimates (in `identifiability.identifiable` order, SI
    /// units).
    pub covariance: DMatrix<f64>,
    /// The unit-weight standard deviation `ŝ` (≈ 1 when the assumed noise is right).
    pub unit_weight_sigma: f64,
    /// The analysis of the measured configurations (at the nominal robot).
    pub identifiability: Identifiability,
    /// Errors of the nominal model on the measurements.
    pub before: ResidualRms,
    /// Errors of the calibrated model on the measurements.
    pub after: ResidualRms,
}

/// RMS pose errors of the model with errors `p` on `measurements`.
pub fn residual_rms(
    cal: &CalibrationModel,
    p: &[f64],
    measurements: &[Measurement],
    kind: MeasurementKind,
) -> Result<ResidualRms> {
    check_kind(cal, measurements, kind)?;
    let rows = rows_per_pose(kind);
    let mut r = DVector::zeros(rows);
    let (mut sp, mut so, mut mp) = (0.0, 0.0, 0.0f64);
    for m in measurements {
        let t = cal.pose(p, &m.q)?;
        write_residual(&t, m, kind, &mut r, 0);
        let e = r.rows(0, 3).norm();
        sp += e * e;
        mp = mp.max(e);
        if kind == MeasurementKind::Pose {
            so += r.rows(3, 3).norm_squared();
        }
    }
    let n = measurements.len().max(1) as f64;
    Ok(ResidualRms {
        position: (sp / n).sqrt(),
        orientation: (kind == MeasurementKind::Pose).then(|| (so / n).sqrt()),
        max_position: mp,
    })
}

fn check_kind(
    cal: &CalibrationModel,
    measurements: &[Measurement],
    kind: MeasurementKind,
) -> Result<()> {
    for (i, m) in measurements.iter().enumerate() {
        check_len(&format!("q of measurement {}", i + 1), m.q.len(), cal.nq())?;
        crate::error::check_finite(&format!("measurement {}", i + 1), &m.q)?;
        crate::error::check_finite(&format!("measurement {}", i + 1), m.position.as_slice())?;
        if kind == MeasurementKind::Pose && m.rotation.is_none() {
            return Err(Error::invalid(
                format!("measurement {}", i + 1),
                "pose calibration needs a measured rotation",
            ));
        }
    }
    Ok(())
}

/// Weighted, scaled Jacobian (identifiable columns) and weighted residual at `p`.
fn linearise(
    cal: &CalibrationModel,
    p: &[f64],
    measurements: &[Measurement],
    kind: MeasurementKind,
    scaling: &Scaling,
    free: &[usize],
) -> (DMatrix<f64>, DVector<f64>) {
    let rows = rows_per_pose(kind);
    let n = measurements.len() * rows;
    let mut j = DMatrix::zeros(n, cal.parameters().len());
    let mut r = DVector::zeros(n);
    for (i, m) in measurements.iter().enumerate() {
        let t = fill(cal, p, &m.q, kind, &mut j, i * rows);
        write_residual(&t, m, kind, &mut r, i * rows);
    }
    for row in 0..n {
        let w = scaling.row_weight(row % rows);
        r[row] *= w;
        for c in 0..j.ncols() {
            j[(row, c)] *= w * scaling.column_scale(cal, c);
        }
    }
    (columns(&j, free), r)
}

/// Estimates the parameter errors from measurements of kind `kind` (rotations ignored for
/// [`MeasurementKind::Position`]).
///
/// Errors: measurements of the wrong size or non-finite, pose data without rotations, or fewer
/// measured rows than identifiable parameters.
pub fn calibrate(
    cal: &CalibrationModel,
    measurements: &[Measurement],
    kind: MeasurementKind,
    settings: &CalibrationSettings,
) -> Result<Calibration> {
    settings.validate()?;
    check_kind(cal, measurements, kind)?;
    let m_all = cal.parameters().len();
    let zero = vec![0.0; m_all];
    let configurations: Vec<Vec<f64>> = measurements.iter().map(|m| m.q.clone()).collect();
    let ident = identifiability(cal, &zero, &configurations, kind, &settings.scaling)?;
    let free = ident.identifiable.clone();
    let rows = measurements.len() * rows_per_pose(kind);
    if rows <= free.len() {
        return Err(Error::invalid(
            "measurements",
            format!(
                "{} measurements give {rows} equations for {} identifiable parameters: at least {} measurements are needed",
                measurements.len(),
                free.len(),
                free.len() / rows_per_pose(kind) + 1
            ),
        ));
    }
    let scales: Vec<f64> = free
        .iter()
        .map(|&k| settings.scaling.column_scale(cal, k))
        .collect();
    let apply = |x: &DVector<f64>| {
        let mut p = zero.clone();
        for (i, &k) in free.iter().enumerate() {
            p[k] = x[i] * scales[i];
        }
        p
    };
    let scaling = &settings.scaling;
    let mut x = DVector::zeros(free.len());
    let (mut j, mut r) = linearise(cal, &apply(&x), measurements, kind, scaling, &free);
    let mut cost = 0.5 * r.norm_squared();
    let mut lambda = settings.initial_damping;
    let mut status = CalibrationStatus::MaxIterations;
    let mut iterations = 0;
    while iterations < settings.max_iterations {
        iterations += 1;
        if !cost.is_finite() || j.iter().any(|v| !v.is_finite()) {
            status = CalibrationStatus::Failed;
            break;
        }
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &r;
        let mut accepted = false;
        while lambda < 1e16 {
            let mut a = jtj.clone();
            for k in 0..a.nrows() {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-300);
            }
            let Some(ch) = a.cholesky() else {
                lambda *= 10.0;
                continue;
            };
            let delta = ch.solve(&g);
            let x_new = &x + &delta;
            let (j_new, r_new) = linearise(cal, &apply(&x_new), measurements, kind, scaling, &free);
            let cost_new = 0.5 * r_new.norm_squared();
            if cost_new.is_finite() && cost_new <= cost {
                let step = delta.amax();
                x = x_new;
                j = j_new;
                r = r_new;
                cost = cost_new;
                lambda = (lambda / 10.0).max(1e-15);
                accepted = true;
                if step < settings.step_tolerance {
                    status = CalibrationStatus::Converged;
                }
                break;
            }
            lambda *= 10.0;
        }
        if !accepted {
            status = CalibrationStatus::Stalled;
            break;
        }
        if status == CalibrationStatus::Converged {
            break;
        }
    }
    let p = apply(&x);
    let dof = (rows - free.len()) as f64;
    let s2 = 2.0 * cost / dof;
    let jtj = j.transpose() * &j;
    let cov_x = jtj
        .clone()
        .cholesky()
        .map(|c| c.inverse())
        .unwrap_or_else(|| DMatrix::from_element(free.len(), free.len(), f64::NAN));
    let covariance = DMatrix::from_fn(free.len(), free.len(), |a, b| {
        s2 * cov_x[(a, b)] * scales[a] * scales[b]
    });
    let mut std = vec![None; m_all];
    for (i, &k) in free.iter().enumerate() {
        std[k] = Some(covariance[(i, i)].sqrt());
    }
    Ok(Calibration {
        status,
        iterations,
        before: residual_rms(cal, &zero, measurements, kind)?,
        after: residual_rms(cal, &p, measurements, kind)?,
        errors: p,
        std,
        covariance,
        unit_weight_sigma: s2.sqrt(),
        identifiability: ident,
    })
}
