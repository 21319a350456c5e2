//! Sampling a trajectory at a fixed step and writing it as CSV.
//!
//! The CSV header is `t,q1,…,qn,qd1,…,qdn,qdd1,…,qddn,qddd1,…,qdddn` (one row per sample),
//! the format `arkad simulate --control ctc --reference` reads.

use std::io::Write;

use super::{Point, Trajectory};
use crate::error::{Error, Result};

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
        let mut h = vec!["t".to_string()];
        for prefix in ["q", "qd", "qdd", "qddd"] {
            h.extend((1..=n).map(|k| format!("{prefix}{k}")));
        }
        h.join(",")
    }

    /// Writes the samples as CSV (header, then one row per sample, full precision).
    pub fn write_csv(&self, mut w: impl Write) -> std::io::Result<()> {
        writeln!(w, "{}", Self::csv_header(self.dofs()))?;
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

/// Samples `traj` every `dt` seconds over `[0, T]`, the last sample at exactly `T`.
pub fn sample(traj: &impl Trajectory, dt: f64) -> Result<Samples> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::invalid(
            "dt",
            format!("{dt} (must be finite and > 0)"),
        ));
    }
    let t_end = traj.duration();
    let steps = (t_end / dt).floor();
    if steps > 1e8 {
        return Err(Error::invalid(
            "dt",
            format!("{dt} s gives more than 10⁸ samples over {t_end} s"),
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
