//! Every CSV reader: the table itself ([`Table`]) and the readers built on it.

use arkad::calibration::measurements_from_csv;
use arkad::dynamics::JointTrajectory;
use arkad::identification::read_log_str;
use arkad::io::Table;
use arkad::trajectory::{CubicSpline, EndConditions, TimingLaw};

use crate::{assert_finite, text};

/// Target `csv`: the first byte picks the reader and the joint count (1 to 6) it expects, the
/// rest is the CSV text. The readers: [`Table::from_text`] alone, the identification log, the
/// calibration measurements, the simulation's joint trajectory, and the spline's points file
/// (as `arkad traj spline` reads it, through a natural cubic spline). One reader per input,
/// because building the csv crate's reader dominates an execution under coverage
/// instrumentation.
pub fn csv(data: &[u8]) {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let Some(csv) = text(rest) else { return };
    let nq = 1 + usize::from(selector % 6);
    match (selector / 6) % 5 {
        0 => table(csv),
        1 => log(csv, nq),
        2 => measurements(csv, nq),
        3 => trajectory(csv, nq),
        _ => spline_points(csv),
    }
}

/// An identification log: every value finite.
fn log(csv: &str, nq: usize) {
    let Ok(log) = read_log_str(csv, nq, "fuzz.csv") else {
        return;
    };
    assert_finite("identification log: t", &log.t);
    for (what, rows) in [("q", Some(&log.q)), ("qd", log.qd.as_ref())]
        .into_iter()
        .chain([("qdd", log.qdd.as_ref()), ("tau", Some(&log.tau))])
    {
        for row in rows.into_iter().flatten() {
            assert_finite(&format!("identification log: {what}"), row.as_slice());
        }
    }
}

/// Calibration measurements: every value finite.
fn measurements(csv: &str, nq: usize) {
    let Ok((measurements, _)) = measurements_from_csv(csv, "fuzz.csv", nq) else {
        return;
    };
    for m in &measurements {
        assert_finite("calibration measurement: q", &m.q);
        assert_finite("calibration measurement: position", m.position.as_slice());
        if let Some(r) = &m.rotation {
            assert_finite("calibration measurement: rotation", r.matrix().as_slice());
        }
    }
}

/// The joint trajectory a simulation tracks: finite times, finite samples at its knots.
fn trajectory(csv: &str, nq: usize) {
    let Ok(trajectory) = JointTrajectory::from_csv_str(csv, nq, "fuzz.csv") else {
        return;
    };
    assert_finite("joint trajectory: times", trajectory.times());
    let (mut q, mut qd, mut qdd) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
    for &t in trajectory.times() {
        trajectory.sample(t, &mut q, &mut qd, &mut qdd);
        assert_finite("joint trajectory: q", &q);
        assert_finite("joint trajectory: qd", &qd);
        assert_finite("joint trajectory: qdd", &qdd);
    }
}

/// The table alone: every cell that reads as a number is finite.
fn table(csv: &str) {
    let Ok(table) = Table::from_text(csv, "fuzz.csv") else {
        return;
    };
    let columns: Vec<usize> = (0..table.header().len()).collect();
    for row in 0..table.len() {
        if let Ok(values) = table.values(row, &columns) {
            assert_finite("table row", &values);
        }
    }
}

/// The points file of `arkad traj spline` with a `t` column (the reader is private to the
/// CLI; this follows it: header `t,q1,…,qn`, one natural cubic spline per joint), sampled at
/// its knots and between them.
fn spline_points(csv: &str) {
    let Ok(table) = Table::from_text(csv, "fuzz.csv") else {
        return;
    };
    let header = table.header();
    if header.first().map(String::as_str) != Some("t")
        || header
            .iter()
            .skip(1)
            .enumerate()
            .any(|(k, name)| *name != format!("q{}", k + 1))
    {
        return;
    }
    let all: Vec<usize> = (0..header.len()).collect();
    let Ok(rows) = (0..table.len())
        .map(|r| table.values(r, &all))
        .collect::<Result<Vec<_>, _>>()
    else {
        return;
    };
    let Some(t0) = rows.first().map(|r| r[0]) else {
        return;
    };
    let t: Vec<f64> = rows.iter().map(|r| r[0] - t0).collect();
    for j in 1..header.len() {
        let q: Vec<f64> = rows.iter().map(|r| r[j]).collect();
        let Ok(spline) = CubicSpline::new(&t, &q, EndConditions::Natural) else {
            continue;
        };
        let d = spline.duration();
        assert_finite("spline: duration", &[d]);
        for k in 0..=8 {
            let p = spline.eval(d * f64::from(k) / 8.0);
            assert_finite("spline: sample", &[p.q, p.qd, p.qdd, p.qddd]);
        }
    }
}
