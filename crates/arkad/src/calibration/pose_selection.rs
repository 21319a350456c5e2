//! Choosing measurement configurations that observe the parameters well: greedy selection from
//! a candidate set, each step adding the candidate that most increases
//! `log det(J̃ᵀJ̃)` of the scaled identification Jacobian of the identifiable parameters.
//!
//! `det(J̃ᵀJ̃) = (σ_1⋯σ_m)²`, so this maximises Borm & Menq's `O1` pose by pose (D-optimal
//! design; Sun & Hollerbach 2008, "Observability index selection for robot calibration", ICRA,
//! compare the indices and the greedy "DETMAX"-type exchange). With `A = εI + Σ B_kᵀB_k` the
//! gain of a candidate block `B` is `log det(I + B A⁻¹ Bᵀ)` (matrix determinant lemma), and
//! `A⁻¹` is updated by the Woodbury identity, so a step costs O(candidates · rows · m²).

use nalgebra::DMatrix;

use super::identifiability::{columns, observability};
use super::identification_jacobian::{rows_per_pose, scaled_jacobian, Scaling};
use super::measurements::MeasurementKind;
use super::parameterisation::CalibrationModel;
use crate::error::{Error, Result};

/// Regularisation `ε` of the first steps, relative to the largest diagonal entry of
/// `Σ_candidates B_kᵀB_k / candidates`: it lets the first poses be compared before `A` has
/// full rank, and is negligible once it has.
const REGULARISATION: f64 = 1e-9;

/// The chosen configurations and how well they observe the parameters.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct PoseSelection {
    /// Indices into the candidate list, in the order chosen.
    pub indices: Vec<usize>,
    /// `O1` of the chosen set.
    pub observability_index: f64,
    /// `O3` of the chosen set.
    pub min_singular_value: f64,
}

/// Chooses `count` of `candidates` for the parameters `identifiable` (indices into
/// [`CalibrationModel::parameters`], e.g. [`super::Identifiability::identifiable`]) at errors
/// `p`.
pub fn select_poses(
    cal: &CalibrationModel,
    p: &[f64],
    candidates: &[Vec<f64>],
    count: usize,
    identifiable: &[usize],
    kind: MeasurementKind,
    scaling: &Scaling,
) -> Result<PoseSelection> {
    scaling.validate()?;
    if count == 0 || count > candidates.len() {
        return Err(Error::invalid(
            "pose count",
            format!(
                "{count} (must be between 1 and the {} candidates)",
                candidates.len()
            ),
        ));
    }
    let rows = rows_per_pose(kind);
    let full = scaled_jacobian(cal, p, candidates, kind, scaling)?;
    let j = columns(&full, identifiable);
    let m = identifiable.len();
    let blocks: Vec<DMatrix<f64>> = (0..candidates.len())
        .map(|c| j.rows(c * rows, rows).into_owned())
        .collect();
    let mean_diag = (0..m)
        .map(|k| j.column(k).norm_squared())
        .fold(0.0, f64::max)
        / candidates.len() as f64;
    let eps = REGULARISATION * mean_diag.max(f64::MIN_POSITIVE);
    let mut a_inv = DMatrix::<f64>::identity(m, m) / eps;
    let mut chosen = vec![false; candidates.len()];
    let mut indices = Vec::with_capacity(count);
    let eye = DMatrix::<f64>::identity(rows, rows);
    for _ in 0..count {
        let mut best: Option<(usize, f64)> = None;
        for (c, b) in blocks.iter().enumerate() {
            if chosen[c] {
                continue;
            }
            let s = &eye + b * &a_inv * b.transpose();
            let gain = s
                .cholesky()
                .map(|ch| 2.0 * ch.l().diagonal().iter().map(|v| v.ln()).sum::<f64>())
                .unwrap_or(f64::NEG_INFINITY);
            if best.is_none_or(|(_, g)| gain > g) {
                best = Some((c, gain));
            }
        }
        let (c, _) = best.expect("count ≤ candidates");
        chosen[c] = true;
        indices.push(c);
        let b = &blocks[c];
        let ab = &a_inv * b.transpose();
        let s = &eye + b * &ab;
        if let Some(s_inv) = s.try_inverse() {
            a_inv -= &ab * s_inv * ab.transpose();
        }
    }
    let sel = DMatrix::from_fn(count * rows, m, |r, k| {
        blocks[indices[r / rows]][(r % rows, k)]
    });
    let (o1, o3, _, _) = observability(&sel, count);
    Ok(PoseSelection {
        indices,
        observability_index: o1,
        min_singular_value: o3,
    })
}
