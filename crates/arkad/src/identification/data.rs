//! Measurement logs: reading, filtering, differentiation and decimation.
//!
//! A log is a CSV file whose header names the columns `t, q1…qn, qd1…qdn, qdd1…qddn,
//! tau1…taun` (found by name, in any order; `qd*` and `qdd*` optional; other columns, such as
//! `energy` from `arkad simulate`, ignored), read by [`crate::io::csv`] (blank lines and lines
//! starting with `#` skipped).
//!
//! When velocities or accelerations are missing they are estimated from q (Gautier 1997,
//! *Dynamic identification of robots with power model*, ICRA; Swevers et al. 2007, IEEE
//! Control Systems 27(5), §"Signal processing"):
//!
//! ```text
//! q_f = filtfilt(butter₂(f_c), q)                 zero-phase low-pass (no delay)
//! q̇_k = (q_f,k+1 − q_f,k−1) / (2·Δt)              central differences, O(Δt²)
//! q̈_k = (q_f,k+1 − 2·q_f,k + q_f,k−1) / Δt²
//! ```
//!
//! with the second-order Butterworth filter of the bilinear transform run forwards and
//! backwards (Gustafsson 1996, IEEE TSP 44(4); `scipy.signal.filtfilt`), which squares its
//! magnitude and cancels its phase. The torques are filtered by the same filter, so that both
//! sides of `τ = Y·π` see the same frequency response ("parallel filtering"). Then every
//! `decimate`-th sample is kept; the low-pass is the anti-alias filter.

use std::path::Path;

use nalgebra::DVector;

use crate::error::{Error, Result};
use crate::io::Table;

/// Default rows of a joint whose |q̇| is below this are dropped from identification when the
/// Coulomb friction is identified (rad/s or m/s): the step at q̇ = 0 is not measurable.
pub const DEFAULT_MIN_VELOCITY: f64 = 1e-2;
/// The sampling period may vary by this fraction before filtering refuses the log.
pub const UNIFORM_SAMPLING_TOLERANCE: f64 = 1e-3;

/// A measurement log: one row per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct JointLog {
    /// Sample times (s), strictly increasing.
    pub t: Vec<f64>,
    /// Joint positions per sample.
    pub q: Vec<DVector<f64>>,
    /// Joint velocities per sample, when the log has them.
    pub qd: Option<Vec<DVector<f64>>>,
    /// Joint accelerations per sample, when the log has them.
    pub qdd: Option<Vec<DVector<f64>>>,
    /// Joint torques per sample.
    pub tau: Vec<DVector<f64>>,
}

/// A log ready for identification: positions, velocities, accelerations and torques at every
/// kept sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Joint positions.
    pub q: Vec<DVector<f64>>,
    /// Joint velocities.
    pub qd: Vec<DVector<f64>>,
    /// Joint accelerations.
    pub qdd: Vec<DVector<f64>>,
    /// Joint torques.
    pub tau: Vec<DVector<f64>>,
}

impl Samples {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// Settings of [`prepare`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreprocessSettings {
    /// Cut-off frequency of the zero-phase low-pass (Hz). `None` (the default): no filtering
    /// when the log has q̇ and q̈, else a fifth of the Nyquist frequency.
    pub cutoff_hz: Option<f64>,
    /// Keep every `decimate`-th sample (default 1: all).
    pub decimate: usize,
}

impl Default for PreprocessSettings {
    fn default() -> Self {
        Self {
            cutoff_hz: None,
            decimate: 1,
        }
    }
}

impl PreprocessSettings {
    /// Checks a positive finite cut-off and `decimate ≥ 1`.
    pub fn validate(&self) -> Result<()> {
        if let Some(f) = self.cutoff_hz {
            if !(f > 0.0 && f.is_finite()) {
                return Err(Error::invalid(
                    "cut-off frequency",
                    format!("{f} Hz must be positive and finite"),
                ));
            }
        }
        if self.decimate == 0 {
            return Err(Error::invalid(
                "decimation",
                "the factor must be at least 1",
            ));
        }
        Ok(())
    }
}

/// Reads a log from CSV text for a robot with `nq` joints; `source_name` names it in errors.
///
/// The syntax is [`crate::io::csv`]'s. Errors (`file:line:column`): a missing `t`, `q*` or
/// `tau*` column, a `qd`/`qdd` set that is present for some joints only, a line with another
/// number of cells than the header, a cell that is not a finite number (NaN, inf, text), times
/// that do not increase strictly.
pub fn read_log_str(text: &str, nq: usize, source_name: &str) -> Result<JointLog> {
    log_from_table(&Table::from_text(text, source_name)?, nq)
}

/// Reads a log file ([`read_log_str`]).
pub fn read_log_file(path: &Path, nq: usize) -> Result<JointLog> {
    log_from_table(&Table::read_file(path)?, nq)
}

/// The columns `{prefix}1…{prefix}{nq}`: all of them, none (`None`), or an error naming the
/// missing ones when only some are there.
fn optional_columns(table: &Table, prefix: &str, nq: usize) -> Result<Option<Vec<usize>>> {
    let found: Vec<Option<usize>> = (1..=nq)
        .map(|k| table.find(&format!("{prefix}{k}")))
        .collect();
    match found.iter().filter(|f| f.is_some()).count() {
        0 => Ok(None),
        c if c == nq => Ok(Some(found.into_iter().flatten().collect())),
        _ => {
            let missing: Vec<String> = (1..=nq)
                .filter(|k| found[k - 1].is_none())
                .map(|k| format!("{prefix}{k}"))
                .collect();
            Err(table.header_error(format!(
                "columns {prefix}1…{prefix}{nq} are given for some joints only (missing {})",
                missing.join(", ")
            )))
        }
    }
}

/// The log in a table whose columns are found by name (module docs); read a header naming
/// the joints (`tau:NAME`, …) through [`Table::with_joint_names`] first.
pub fn log_from_table(table: &Table, nq: usize) -> Result<JointLog> {
    let t_col = table.column("t")?;
    let required = |prefix: &str| -> Result<Vec<usize>> {
        (1..=nq)
            .map(|k| table.column(&format!("{prefix}{k}")))
            .collect()
    };
    let q_cols = required("q")?;
    let tau_cols = required("tau")?;
    let qd_cols = optional_columns(table, "qd", nq)?;
    let qdd_cols = optional_columns(table, "qdd", nq)?;
    let mut log = JointLog {
        t: Vec::new(),
        q: Vec::new(),
        qd: qd_cols.as_ref().map(|_| Vec::new()),
        qdd: qdd_cols.as_ref().map(|_| Vec::new()),
        tau: Vec::new(),
    };
    let vector = |r: usize, cols: &[usize]| table.values(r, cols).map(DVector::from_vec);
    for r in 0..table.len() {
        let t = table.value(r, t_col)?;
        if let Some(&prev) = log.t.last() {
            if !(t > prev) {
                return Err(table.row_error(r, Some(t_col), format!("time {t} does not increase (previous sample at {prev}): times must increase strictly")));
            }
        }
        log.t.push(t);
        log.q.push(vector(r, &q_cols)?);
        log.tau.push(vector(r, &tau_cols)?);
        if let (Some(cols), Some(v)) = (&qd_cols, log.qd.as_mut()) {
            v.push(vector(r, cols)?);
        }
        if let (Some(cols), Some(v)) = (&qdd_cols, log.qdd.as_mut()) {
            v.push(vector(r, cols)?);
        }
    }
    if log.t.is_empty() {
        return Err(table.header_error("no samples after the header"));
    }
    Ok(log)
}

/// Filters, differentiates and decimates a log (see the module documentation).
///
/// Filtering and differentiation need uniform sampling (to [`UNIFORM_SAMPLING_TOLERANCE`]);
/// differentiation drops the first and last samples.
pub fn prepare(log: &JointLog, settings: &PreprocessSettings) -> Result<Samples> {
    settings.validate()?;
    let n = log.t.len();
    let differentiate = log.qd.is_none() || log.qdd.is_none();
    let filter = settings.cutoff_hz.is_some() || differentiate;
    let mut out = Samples {
        t: log.t.clone(),
        q: log.q.clone(),
        qd: Vec::new(),
        qdd: Vec::new(),
        tau: log.tau.clone(),
    };
    if filter || differentiate {
        if n < 8 {
            return Err(Error::invalid(
                "log",
                format!("{n} samples are too few to filter and differentiate (at least 8)"),
            ));
        }
        let dt = (log.t[n - 1] - log.t[0]) / (n - 1) as f64;
        if let Some(k) = log
            .t
            .windows(2)
            .position(|w| ((w[1] - w[0]) - dt).abs() > UNIFORM_SAMPLING_TOLERANCE * dt)
        {
            return Err(Error::invalid("log", format!("sampling is not uniform (interval {} s at sample {} against a mean of {dt} s): filtering and differentiation need a fixed rate", log.t[k + 1] - log.t[k], k + 1)));
        }
        let nyquist = 0.5 / dt;
        let fc = settings.cutoff_hz.unwrap_or(0.2 * nyquist);
        if fc >= nyquist {
            return Err(Error::invalid(
                "cut-off frequency",
                format!("{fc} Hz is not below the Nyquist frequency {nyquist} Hz"),
            ));
        }
        let filt = Butterworth2::low_pass(fc * dt);
        for series in [&mut out.q, &mut out.tau] {
            filter_columns(series, &filt);
        }
        let (mut qd, mut qdd) = (
            log.qd.clone().unwrap_or_default(),
            log.qdd.clone().unwrap_or_default(),
        );
        if differentiate {
            let q = &out.q;
            qd = (0..n)
                .map(|k| {
                    if k == 0 || k == n - 1 {
                        q[k].clone() * 0.0
                    } else {
                        (&q[k + 1] - &q[k - 1]) / (2.0 * dt)
                    }
                })
                .collect();
            qdd = (0..n)
                .map(|k| {
                    if k == 0 || k == n - 1 {
                        q[k].clone() * 0.0
                    } else {
                        (&q[k + 1] - &q[k] * 2.0 + &q[k - 1]) / (dt * dt)
                    }
                })
                .collect();
            out.t.remove(n - 1);
            out.t.remove(0);
            for v in [&mut out.q, &mut out.tau, &mut qd, &mut qdd] {
                v.remove(n - 1);
                v.remove(0);
            }
        } else {
            filter_columns(&mut qd, &filt);
            filter_columns(&mut qdd, &filt);
        }
        out.qd = qd;
        out.qdd = qdd;
    } else {
        out.qd = log.qd.clone().unwrap_or_default();
        out.qdd = log.qdd.clone().unwrap_or_default();
    }
    if settings.decimate > 1 {
        let keep =
            |v: &mut Vec<DVector<f64>>| *v = v.iter().step_by(settings.decimate).cloned().collect();
        out.t = out.t.iter().step_by(settings.decimate).copied().collect();
        keep(&mut out.q);
        keep(&mut out.qd);
        keep(&mut out.qdd);
        keep(&mut out.tau);
    }
    Ok(out)
}

/// Runs the zero-phase filter over each joint's column.
fn filter_columns(series: &mut [DVector<f64>], filt: &Butterworth2) {
    let Some(first) = series.first() else { return };
    let nq = first.len();
    let mut column = vec![0.0; series.len()];
    for j in 0..nq {
        for (c, v) in column.iter_mut().zip(series.iter()) {
            *c = v[j];
        }
        filt.filtfilt(&mut column);
        for (c, v) in column.iter().zip(series.iter_mut()) {
            v[j] = *c;
        }
    }
}

/// A second-order Butterworth low-pass by the bilinear transform with pre-warping
/// (Oppenheim & Schafer 2010, §7.1.2): `H(z) = (b₀ + b₁z⁻¹ + b₂z⁻²)/(1 + a₁z⁻¹ + a₂z⁻²)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Butterworth2 {
    b: [f64; 3],
    a: [f64; 2],
    /// Samples of padding: three periods of the cut-off, over which the start-up transient decays.
    transient: usize,
}

impl Butterworth2 {
    /// The low-pass with cut-off `normalized = f_c·Δt` (cycles per sample, below 0.5).
    pub fn low_pass(normalized: f64) -> Self {
        let k = (std::f64::consts::PI * normalized).tan();
        let sqrt2 = std::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + sqrt2 * k + k * k);
        let b0 = k * k * norm;
        Self {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - sqrt2 * k + k * k) * norm],
            transient: (3.0 / normalized).ceil() as usize,
        }
    }

    /// Filters `x` in place, forwards (direct form II transposed) from a steady state at x₀.
    fn forward(&self, x: &mut [f64]) {
        let ([b0, b1, b2], [a1, a2]) = (self.b, self.a);
        let Some(&x0) = x.first() else { return };
        // Steady-state initial conditions for a constant input x0 (unit DC gain).
        let (mut z1, mut z2) = (x0 - b0 * x0, b2 * x0 - a2 * x0);
        for v in x.iter_mut() {
            let input = *v;
            let y = b0 * input + z1;
            z1 = b1 * input - a1 * y + z2;
            z2 = b2 * input - a2 * y;
            *v = y;
        }
    }

    /// Zero-phase filtering: odd reflection at both ends over three periods of the cut-off (so
    /// the start-up transient dies out in the padding), the filter forwards then backwards, the
    /// padding cut off.
    pub fn filtfilt(&self, x: &mut [f64]) {
        let n = x.len();
        if n < 2 {
            return;
        }
        let pad = self.transient.min(n - 1);
        let mut ext = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|k| 2.0 * x[0] - x[k]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|k| 2.0 * x[n - 1] - x[n - 1 - k]));
        self.forward(&mut ext);
        ext.reverse();
        self.forward(&mut ext);
        ext.reverse();
        x.copy_from_slice(&ext[pad..pad + n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_columns_by_name_and_rejects_bad_logs() {
        let text = "energy,tau1,t,q1\n1,0.5,0,0.1\n2,0.6,0.1,0.2\n";
        let log = read_log_str(text, 1, "x.csv").unwrap();
        assert_eq!(log.t, vec![0.0, 0.1]);
        assert_eq!(log.tau[1][0], 0.6);
        assert!(log.qd.is_none());
        let e = read_log_str("t,q1,tau1\n0,1\n", 1, "x.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("x.csv:2") && e.contains("2 values for 3 columns"),
            "{e}"
        );
        let e = read_log_str("t,q1,tau1\n0,1,2\n0,1,2\n", 1, "x.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.csv:3") && e.contains("increase"), "{e}");
        let e = read_log_str("t,q1,tau1\n0,NaN,2\n", 1, "x.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("'q1'") && e.contains("NaN"), "{e}");
        let e = read_log_str("t,q1,q2,qd1,tau1,tau2\n", 2, "x.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("qd2"), "{e}");
        let e = read_log_str("t,q1\n", 1, "x.csv").unwrap_err().to_string();
        assert!(e.contains("tau1"), "{e}");
    }

    #[test]
    fn filtered_differences_recover_the_derivatives_of_a_smooth_signal() {
        let dt = 1e-3;
        let w = 2.0 * std::f64::consts::PI * 0.5;
        let t: Vec<f64> = (0..4001).map(|k| k as f64 * dt).collect();
        let log = JointLog {
            q: t.iter()
                .map(|&t| DVector::from_element(1, (w * t).sin()))
                .collect(),
            tau: t
                .iter()
                .map(|&t| DVector::from_element(1, (w * t).cos()))
                .collect(),
            t: t.clone(),
            qd: None,
            qdd: None,
        };
        let s = prepare(
            &log,
            &PreprocessSettings {
                cutoff_hz: Some(20.0),
                decimate: 10,
            },
        )
        .unwrap();
        assert_eq!(s.len(), 400);
        for k in 5..s.len() - 5 {
            let t = s.t[k];
            assert!((s.qd[k][0] - w * (w * t).cos()).abs() < 1e-3, "qd at {t}");
            assert!(
                (s.qdd[k][0] + w * w * (w * t).sin()).abs() < 1e-2,
                "qdd at {t}: {}",
                s.qdd[k][0] + w * w * (w * t).sin()
            );
            assert!((s.tau[k][0] - (w * t).cos()).abs() < 1e-4);
        }
    }
}
