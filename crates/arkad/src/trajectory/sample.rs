//! Sampling a trajectory at a fixed step and writing it as CSV.
//!
//! The CSV header is `t,q1,…,qn,qd1,…,qdn,qdd1,…,qddn,qddd1,…,qdddn` (one row per sample),
//! the format `arkad simulate --control ctc --reference` reads.

use std::io::Write;

use super::{Point, Trajectory};
use crate::error::{Error, Result};
use crate::io::JointHeadings;

/// Samples of an n-joint trajectory at `t = 0, Δt, 2Δt, …` and always at `T`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Samples {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// One row of `n` points per sample time.
    pub points: Vec<Vec<Point>>,
}

impl Samples {
    /// Number of joints (0 when empty).
    pub fn dofs(&self) -> usize {
        self.points.first().map_or(0, Vec::len)
    }

    /// The CSV header for `n` joints.
    pub fn csv_header(n: usize) -> String {
        Self::csv_header_with(JointHeadings::Numbered(n))
    }

    /// The CSV header with the joint columns headed by `headings` (`q1` or `q:NAME`).
    pub fn csv_header_with(headings: JointHeadings) -> String {
        let mut h = vec!["t".to_string()];
        for prefix in ["q", "qd", "qdd", "qddd"] {
            h.extend(headings.headings(prefix));
        }
        h.join(",")
    }

    /// Writes the samples as CSV (header, then one row per sample, full precision).
    pub fn write_csv(&self, w: impl Write) -> std::io::Result<()> {
        self.write_csv_with(w, JointHeadings::Numbered(self.dofs()))
    }

    /// [`write_csv`](Self::write_csv) with the joint columns headed by `headings`, which
    /// must count as many joints as the samples have.
    pub fn write_csv_with(
        &self,
        mut w: impl Write,
        headings: JointHeadings,
    ) -> std::io::Result<()> {
        writeln!(w, "{}", Self::csv_header_with(headings))?;
        for (t, row) in self.t.iter().zip(&self.points) {
            write!(w, "{t}")?;
            for f in [
                |p: &Point| p.q,
                |p: &Point| p.qd,
                |p: &Point| p.qdd,
                |p: &Point| p.qddd,
            ] {
                for p in row {
                    write!(w, ",{}", f(p))?;
                }
            }
            writeln!(w)?;
        }
        Ok(())
    }
}

/// The most memory [`sample`] fills: 256 MiB of samples. It also bounds the CSV that
/// [`Samples::write_csv`] writes to well under 1 GiB (a row of `1 + 4n` numbers of at most
/// 24 characters against the `8 + 32n` bytes of a sample and its row).
pub const MAX_SAMPLE_BYTES: usize = 256 << 20;

/// The memory [`sample`] takes per sample of `n` joints: the time, the row's vector header
/// and its `n` points.
fn bytes_per_sample(n: usize) -> usize {
    std::mem::size_of::<f64>()
        + std::mem::size_of::<Vec<Point>>()
        + n * std::mem::size_of::<Point>()
}

/// Samples `traj` every `dt` seconds over `[0, T]`, the last sample at exactly `T`. Errors:
/// `dt` not finite and positive, or more samples than fit in [`MAX_SAMPLE_BYTES`] (the
/// message gives the count, the size and the cap).
pub fn sample(traj: &impl Trajectory, dt: f64) -> Result<Samples> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::invalid(
            "dt",
            format!("{dt} (must be finite and > 0)"),
        ));
    }
    let t_end = traj.duration();
    let steps = (t_end / dt).floor();
    let per_sample = bytes_per_sample(traj.dofs());
    let cap = (MAX_SAMPLE_BYTES / per_sample) as f64;
    if !(steps + 2.0 <= cap) {
        return Err(Error::invalid(
            "dt",
            format!(
                "{dt} s over the {t_end} s of the trajectory gives {:.3e} samples of {} joints                  ({:.3e} bytes), above the cap of {} MiB ({cap:.0} samples): give a larger step",
                steps + 1.0,
                traj.dofs(),
                (steps + 1.0) * per_sample as f64,
                MAX_SAMPLE_BYTES >> 20
            ),
        ));
    }
    let steps = steps as usize;
    let n = traj.dofs();
    let mut out = Samples::default();
    let mut push = |t: f64| {
        let mut row = vec![Point::default(); n];
        traj.eval_into(t, &mut row);
        out.t.push(t);
        out.points.push(row);
    };
    for k in 0..=steps {
        push(k as f64 * dt);
    }
    if t_end - steps as f64 * dt > 1e-12 * t_end.max(1.0) {
        push(t_end);
    }
    Ok(out)
}
