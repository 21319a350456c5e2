//! SVG plot of a time-optimal parameterisation (`arkad traj topp --svg`, the report's TOPP
//! move): joint velocity, acceleration and torque against time, each with its limits.

use std::path::Path;

use arkad::trajectory::topp::ToppSample;

use super::plot::{series, Series};
use crate::CliError;

/// The per-joint limits drawn as dashed lines (`None` where a joint or family has none).
pub struct ToppLimits<'a> {
    /// `|q̇|` limits.
    pub velocity: Option<&'a [f64]>,
    /// `|q̈|` limits.
    pub acceleration: Option<&'a [f64]>,
    /// `|τ|` limits.
    pub torque: Option<&'a [f64]>,
}

/// Writes [`svg`] to `path`.
pub fn plot(path: &Path, samples: &[ToppSample], limits: &ToppLimits) -> Result<(), CliError> {
    let fail = |e: String| CliError::Output(format!("{}: {e}", path.display()));
    let text = svg(samples, limits).map_err(|e| fail(e.to_string()))?;
    std::fs::write(path, text).map_err(|e| fail(e.to_string()))
}

/// Three panels, q̇, q̈ and τ per joint against time, with `±limit` dashed lines.
pub fn svg(
    samples: &[ToppSample],
    limits: &ToppLimits,
) -> Result<String, Box<dyn std::error::Error>> {
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let qd: Vec<Vec<f64>> = samples.iter().map(|s| s.qd.clone()).collect();
    let qdd: Vec<Vec<f64>> = samples.iter().map(|s| s.qdd.clone()).collect();
    let tau: Vec<Vec<f64>> = samples.iter().map(|s| s.tau.clone()).collect();
    let finite = |v: Option<&[f64]>| -> Option<Vec<Option<f64>>> {
        v.map(|v| v.iter().map(|x| x.is_finite().then_some(*x)).collect())
    };
    let (lv, la, lt) = (
        finite(limits.velocity),
        finite(limits.acceleration),
        finite(limits.torque),
    );
    let label = |k: usize| format!("joint {}", k + 1);
    let panel = |title, y_desc, values, limits| Series {
        title,
        y_desc,
        t: &t,
        values,
        label: &label,
        limits,
        log: false,
        band: None,
    };
    series(&[
        panel("joint velocity", "q̇ (rad/s, m/s)", &qd, lv.as_deref()),
        panel(
            "joint acceleration",
            "q̈ (rad/s², m/s²)",
            &qdd,
            la.as_deref(),
        ),
        panel("joint torque", "τ (N·m, N)", &tau, lt.as_deref()),
    ])
}
