//! Which parameters the measurements determine, why the others are not, and how well the
//! determined ones are observed.
//!
//! **Identifiable set.** The columns of the scaled identification Jacobian (all poses
//! stacked) are taken in parameter order — base, tool, then the rows — and a column is kept
//! when the part of it orthogonal to the kept ones is more than [`IDENTIFIABILITY_TOLERANCE`]
//! of its norm (Gram-Schmidt with reorthogonalisation, i.e. a QR factorisation with a fixed
//! column order, Golub & Van Loan 2013 §5.4). A dropped column is either zero (the parameter
//! does not move what is measured: position data do not see the tool orientation) or a
//! combination of kept columns, which the report names — the classic cases
//! (Mooring, Roth & Driels 1991, §6.2; Hollerbach & Wampler 1996, §3.4): the first joint's
//! `θ` offset and `d` act as the base yaw and base z (standard DH; in modified DH the whole
//! first row is part of the base), the last row acts as the tool, and a prismatic joint's axis
//! has a direction but no position. Putting base and tool first keeps them whole and leaves
//! the row parameters that duplicate them at their nominal values.
//!
//! **Observability.** The singular values `σ_1 ≥ … ≥ σ_m` of the scaled Jacobian of the
//! identifiable columns give Borm & Menq's index `O1 = (σ_1⋯σ_m)^{1/m}/√n` over `n` poses
//! (Borm & Menq 1991, "Determination of optimal measurement configurations for robot
//! calibration based on observability measure", IJRR 10(1), eq. 22) — the one arkad
//! optimises — and the minimum singular value `O3 = σ_m` (Nahvi & Hollerbach 1996, "The noise
//! amplification index for optimal pose selection in robot calibration", ICRA), with the
//! condition number `σ_1/σ_m`.

use nalgebra::{DMatrix, DVector};

use super::identification_jacobian::{scaled_jacobian, Scaling};
use super::measurements::MeasurementKind;
use super::parameterisation::{CalibrationModel, ParameterKind};
use crate::error::{Error, Result};

/// A column whose orthogonal part is below this fraction of its norm is not identifiable.
/// Exact dependencies leave round-off (about 1e-14); 1e-6 means that the parameter's own
/// effect is a millionth of its total, which no realistic noise level resolves.
pub const IDENTIFIABILITY_TOLERANCE: f64 = 1e-6;

/// Share of a dropped column below which a kept parameter is not named among its causes.
const NAMED_SHARE: f64 = 0.05;

/// A parameter that the measurements cannot determine.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Unidentifiable {
    /// Index into [`CalibrationModel::parameters`].
    pub parameter: usize,
    /// The identifiable parameters whose combination has the same effect, with the
    /// coefficient of each (in scaled units), largest share first; empty for a zero column.
    pub same_effect_as: Vec<(usize, f64)>,
    /// Why, in words.
    pub reason: String,
}

/// The identifiability analysis of a set of measurement configurations.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Identifiability {
    /// Indices of the identifiable parameters, in parameter order.
    pub identifiable: Vec<usize>,
    /// The others, with reasons.
    pub unidentifiable: Vec<Unidentifiable>,
    /// Singular values of the scaled Jacobian of all parameters (descending); as many of them
    /// are zero to round-off as there are unidentifiable parameters.
    pub all_singular_values: Vec<f64>,
    /// Singular values of the scaled Jacobian of the identifiable parameters (descending).
    pub singular_values: Vec<f64>,
    /// Borm & Menq's `O1` (module docs).
    pub observability_index: f64,
    /// `O3`, the smallest singular value of the identifiable columns.
    pub min_singular_value: f64,
    /// `σ_1 / σ_m` of the identifiable columns.
    pub condition_number: f64,
}

/// `O1`, `O3` and the condition number of a scaled Jacobian over `poses` poses.
pub fn observability(j: &DMatrix<f64>, poses: usize) -> (f64, f64, f64, Vec<f64>) {
    let mut s: Vec<f64> = j
        .clone()
        .svd(false, false)
        .singular_values
        .iter()
        .copied()
        .collect();
    s.sort_by(|a, b| b.total_cmp(a));
    if s.is_empty() {
        return (0.0, 0.0, f64::INFINITY, s);
    }
    let m = s.len() as f64;
    let min = s[s.len() - 1];
    let o1 = if min > 0.0 {
        (s.iter().map(|v| v.ln()).sum::<f64>() / m).exp() / (poses as f64).sqrt()
    } else {
        0.0
    };
    (o1, min, s[0] / min, s)
}

/// The columns `cols` of `j`.
pub(crate) fn columns(j: &DMatrix<f64>, cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(j.nrows(), cols.len(), |r, c| j[(r, cols[c])])
}

/// Analyses the configurations of a measurement set at errors `p` (0 for the nominal robot).
pub fn identifiability(
    cal: &CalibrationModel,
    p: &[f64],
    configurations: &[Vec<f64>],
    kind: MeasurementKind,
    scaling: &Scaling,
) -> Result<Identifiability> {
    scaling.validate()?;
    if configurations.is_empty() {
        return Err(Error::invalid("measurements", "no configurations"));
    }
    let j = scaled_jacobian(cal, p, configurations, kind, scaling)?;
    let m = j.ncols();
    let largest = (0..m).map(|c| j.column(c).norm()).fold(0.0, f64::max);
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let mut identifiable = Vec::new();
    let mut dropped = Vec::new();
    for c in 0..m {
        let col = j.column(c).into_owned();
        let norm = col.norm();
        let mut v = col.clone();
        for _ in 0..2 {
            for b in &basis {
                let d = b.dot(&v);
                v.axpy(-d, b, 1.0);
            }
        }
        if norm > IDENTIFIABILITY_TOLERANCE * largest && v.norm() > IDENTIFIABILITY_TOLERANCE * norm
        {
            basis.push(v.normalize());
            identifiable.push(c);
        } else {
            dropped.push(c);
        }
    }
    let kept = columns(&j, &identifiable);
    let svd = kept.clone().svd(true, true);
    let unidentifiable = dropped
        .into_iter()
        .map(|c| {
            let col = j.column(c).into_owned();
            let norm = col.norm();
            if norm <= IDENTIFIABILITY_TOLERANCE * largest {
                let par = &cal.parameters()[c];
                let reason = match (kind, par.kind) {
                    (MeasurementKind::Position, ParameterKind::Tool(k)) if k >= 3 => {
                        "position measurements do not see the tool orientation (it turns about the tool point)".to_string()
                    }
                    _ => "moves nothing that is measured at these configurations".to_string(),
                };
                return Unidentifiable {
                    parameter: c,
                    same_effect_as: Vec::new(),
                    reason,
                };
            }
            let coef = svd
                .solve(&col, 1e-12)
                .unwrap_or_else(|_| DVector::zeros(identifiable.len()));
            let mut share: Vec<(usize, f64, f64)> = identifiable
                .iter()
                .enumerate()
                .map(|(i, &k)| (k, coef[i], coef[i].abs() * j.column(k).norm() / norm))
                .filter(|x| x.2 >= NAMED_SHARE)
                .collect();
            share.sort_by(|a, b| b.2.total_cmp(&a.2));
            let names: Vec<String> = share
                .iter()
                .map(|&(k, w, _)| {
                    let name = &cal.parameters()[k].name;
                    if (w.abs() - 1.0).abs() < 1e-6 {
                        format!("{}{name}", if w < 0.0 { "−" } else { "" })
                    } else {
                        format!("{w:+.3}·{name}")
                    }
                })
                .collect();
            let reason = if share.len() == 1 {
                format!("same effect as {} (only their sum is determined)", names[0])
            } else {
                format!("same effect as the combination {}", names.join(" "))
            };
            Unidentifiable {
                parameter: c,
                same_effect_as: share.iter().map(|&(k, w, _)| (k, w)).collect(),
                reason,
            }
        })
        .collect();
    let (_, _, _, all) = observability(&j, configurations.len());
    let (o1, o3, cond, s) = observability(&kept, configurations.len());
    Ok(Identifiability {
        identifiable,
        unidentifiable,
        all_singular_values: all,
        singular_values: s,
        observability_index: o1,
        min_singular_value: o3,
        condition_number: cond,
    })
}
