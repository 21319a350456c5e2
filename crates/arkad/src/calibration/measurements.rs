//! Calibration measurements: the joint values and the measured tool pose (or position only, as
//! a laser tracker gives), their CSV form, and synthetic data from a perturbed robot.
//!
//! CSV: a header exactly `q1,…,qn,x,y,z` (positions) or `q1,…,qn,x,y,z,r11,…,r33` (poses; the
//! rotation `world_from_tool` row by row), then one measurement per line; metres and radians
//! (metres for prismatic joints); the syntax is [`crate::io::csv`]'s (blank lines and lines
//! starting with `#` skipped). The joint columns may come in any order and be headed by
//! joint name (`q:NAME`, read through [`Table::with_joint_names`]).

use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::parameterisation::CalibrationModel;
use crate::error::Result;
use crate::io::{JointHeadings, Table};
use crate::spatial::{exp_so3, orthonormalize};
use crate::Model;

/// What each measurement holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeasurementKind {
    /// Position and orientation of the tool frame.
    Pose,
    /// Position of the tool point only.
    Position,
}

/// One measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    /// Joint values (rad or m).
    pub q: Vec<f64>,
    /// Measured tool position in the world frame (m).
    pub position: Vector3<f64>,
    /// Measured `world_from_tool` rotation, if measured.
    pub rotation: Option<Rotation3<f64>>,
}

/// The header of `nq` joints, with or without the rotation columns.
pub fn csv_header(nq: usize, kind: MeasurementKind) -> String {
    csv_header_with(JointHeadings::Numbered(nq), kind)
}

/// [`csv_header`] with the joint columns headed by `headings` (`q1` or `q:NAME`).
pub fn csv_header_with(headings: JointHeadings, kind: MeasurementKind) -> String {
    let mut h = headings.headings("q");
    h.extend(["x", "y", "z"].map(String::from));
    if kind == MeasurementKind::Pose {
        for i in 1..=3 {
            for j in 1..=3 {
                h.push(format!("r{i}{j}"));
            }
        }
    }
    h.join(",")
}

/// Reads measurements of an `nq`-joint robot from CSV text; `source_name` names it in errors,
/// which carry the 1-based line and column ([`crate::io::csv`]). The kind follows from the
/// header.
pub fn measurements_from_csv(
    text: &str,
    source_name: &str,
    nq: usize,
) -> Result<(Vec<Measurement>, MeasurementKind)> {
    measurements_from_table(&Table::from_text(text, source_name)?, nq)
}

/// Reads a measurement CSV file.
pub fn read_measurements_file(
    path: &std::path::Path,
    nq: usize,
) -> Result<(Vec<Measurement>, MeasurementKind)> {
    measurements_from_table(&Table::read_file(path)?, nq)
}

/// The measurements in a table whose header is exactly one of the two forms (module docs);
/// read a header naming the joints (`q:NAME`) through [`Table::with_joint_names`] first.
pub fn measurements_from_table(
    table: &Table,
    nq: usize,
) -> Result<(Vec<Measurement>, MeasurementKind)> {
    // The joint columns by name (any order, as `with_joint_names` leaves a named header),
    // then the measured columns in the documented order.
    let q_cols: Vec<usize> = (1..=nq)
        .filter_map(|k| table.find(&format!("q{k}")))
        .collect();
    let rest: Vec<usize> = (0..table.header().len())
        .filter(|c| !q_cols.contains(c))
        .collect();
    let canonical: Vec<&str> = (1..=nq)
        .map(|_| "q")
        .chain(rest.iter().map(|&c| table.header()[c].as_str()))
        .collect();
    let pattern = |kind| {
        let h = csv_header(nq, kind);
        let h: Vec<&str> = h
            .split(',')
            .map(|c| if c.starts_with('q') { "q" } else { c })
            .collect();
        h.join(",")
    };
    let found = (q_cols.len() == nq).then(|| canonical.join(","));
    let kind = if found.as_deref() == Some(&pattern(MeasurementKind::Pose)) {
        MeasurementKind::Pose
    } else if found.as_deref() == Some(&pattern(MeasurementKind::Position)) {
        MeasurementKind::Position
    } else {
        return Err(table.header_error(format!(
            "header must be '{}' or '{}' for this {nq}-joint robot (joint columns in any order), got '{}'",
            csv_header(nq, MeasurementKind::Position),
            csv_header(nq, MeasurementKind::Pose),
            table.header().join(",")
        )));
    };
    let all: Vec<usize> = q_cols.iter().chain(&rest).copied().collect();
    let mut out = Vec::with_capacity(table.len());
    for r in 0..table.len() {
        let v = table.values(r, &all)?;
        let rotation = match kind {
            MeasurementKind::Position => None,
            MeasurementKind::Pose => {
                let m = Matrix3::from_row_slice(&v[nq + 3..nq + 12]);
                Some(orthonormalize(&m).map_err(|e| table.row_error(r, None, e.to_string()))?)
            }
        };
        out.push(Measurement {
            q: v[..nq].to_vec(),
            position: Vector3::new(v[nq], v[nq + 1], v[nq + 2]),
            rotation,
        });
    }
    if out.is_empty() {
        return Err(table.header_error("no measurements after the header"));
    }
    Ok((out, kind))
}

/// The CSV text of measurements (full precision, so reading it back is exact).
pub fn measurements_to_csv(measurements: &[Measurement], kind: MeasurementKind) -> String {
    let nq = measurements.first().map_or(0, |m| m.q.len());
    measurements_to_csv_with(measurements, kind, JointHeadings::Numbered(nq))
}

/// [`measurements_to_csv`] with the joint columns headed by `headings`, which must count
/// as many joints as the measurements have.
pub fn measurements_to_csv_with(
    measurements: &[Measurement],
    kind: MeasurementKind,
    headings: JointHeadings,
) -> String {
    let mut s = csv_header_with(headings, kind);
    s.push('\n');
    for m in measurements {
        let mut cells: Vec<f64> = m.q.clone();
        cells.extend(m.position.iter());
        if kind == MeasurementKind::Pose {
            let r = m.rotation.unwrap_or_else(Rotation3::identity);
            for i in 0..3 {
                for j in 0..3 {
                    cells.push(r[(i, j)]);
                }
            }
        }
        let line: Vec<String> = cells.iter().map(f64::to_string).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    s
}

/// `count` configurations drawn by [`Model::random_configurations`] (uniform within the joint
/// limits, ±π for an unbounded revolute joint, ±1 m for an unbounded prismatic one), from
/// `seed`.
pub fn random_configurations(model: &Model, count: usize, seed: u64) -> Vec<Vec<f64>> {
    model.random_configurations(count, seed)
}

/// Errors drawn uniformly in `±length` (m) for length parameters and `±angle` (rad) for angles,
/// one per parameter of `cal`, from `seed`.
pub fn random_errors(cal: &CalibrationModel, length: f64, angle: f64, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    cal.parameters()
        .iter()
        .map(|p| {
            let e = if p.is_angle { angle } else { length };
            rng.random_range(-1.0..1.0) * e
        })
        .collect()
}

/// Measurements of the robot with errors `p_true` at `configurations`: the exact tool pose plus
/// Gaussian noise, `position_noise` (m) per coordinate and `orientation_noise` (rad) per
/// component of a world-frame rotation vector (`R = exp(n)·R_true`), from `seed`.
pub fn simulate_measurements(
    cal: &CalibrationModel,
    p_true: &[f64],
    configurations: &[Vec<f64>],
    kind: MeasurementKind,
    position_noise: f64,
    orientation_noise: f64,
    seed: u64,
) -> Result<Vec<Measurement>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    configurations
        .iter()
        .map(|q| {
            let t = cal.pose(p_true, q)?;
            let dp = Vector3::from_fn(|_, _| position_noise * rng.sample::<f64, _>(StandardNormal));
            let dw =
                Vector3::from_fn(|_, _| orientation_noise * rng.sample::<f64, _>(StandardNormal));
            Ok(Measurement {
                q: q.clone(),
                position: t.translation.vector + dp,
                rotation: (kind == MeasurementKind::Pose).then(|| exp_so3(&dw) * t.rotation),
            })
        })
        .collect()
}
