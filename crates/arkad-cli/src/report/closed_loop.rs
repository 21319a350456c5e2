//! The closed-loop check: the point-to-point move simulated under computed-torque control from
//! an offset start (`arkad::analysis::ctc_tracking`), and its tracking error.

use arkad::analysis::{ctc_tracking, PointToPoint, Tracking, TrackingSettings};
use arkad::dynamics::SimulationStatus;
use arkad::Model;

use super::html::{num, sci, Page, Table};
use crate::render::plot::{series, Series};
use crate::CliError;

/// The move simulated from the offset start and from the reference's own start.
pub struct ClosedLoop {
    /// From `q_r(0) + offset`.
    pub offset: Tracking,
    /// From `q_r(0)`: what remains is integration and interpolation error.
    pub exact: Tracking,
}

/// Simulates the move twice (models with dynamics only).
pub fn compute(model: &Model, ptp: &PointToPoint) -> Result<ClosedLoop, CliError> {
    let s = TrackingSettings::default();
    Ok(ClosedLoop {
        offset: ctc_tracking(model, &ptp.samples, &s)?,
        exact: ctc_tracking(
            model,
            &ptp.samples,
            &TrackingSettings {
                initial_offset: 0.0,
                ..s
            },
        )?,
    })
}

/// Writes the section; `tracking` is `None` for a model without dynamics.
pub fn section(
    page: &mut Page,
    model: &Model,
    tracking: Option<&ClosedLoop>,
) -> Result<(), CliError> {
    page.section("closed-loop", "Closed-loop check: computed-torque control");
    let Some(both) = tracking else {
        page.note(&format!(
            "Not simulated: {} has no inertias, so it has no forward dynamics to integrate and no computed torque to apply.",
            model.name()
        ));
        page.end_section();
        return Ok(());
    };
    let tr = &both.offset;
    let exact = &both.exact;
    let exact_max = exact.max_error();
    let s = TrackingSettings::default();
    let status = match &tr.status {
        SimulationStatus::Completed => "completed".to_string(),
        other => format!("{other:?}"),
    };
    page.p(&format!(
        "The point-to-point move simulated (RK4, {} s steps, drives and friction in the plant and in the controller) under τ = RNEA(q, q̇, q̈_r + K_d·ė + K_p·e), K_p = {}, K_d = {} (critically damped, ω = {} rad/s), starting {} rad (m) off the reference on every joint; {} s after the move ends. Status: {status}.",
        s.dt,
        tr.gains[0],
        tr.gains[1],
        s.natural_frequency,
        s.initial_offset,
        s.settle
    ));
    page.table(&Table {
        id: "tracking",
        caption: "Tracking error |q_r − q| (rad or m, largest over the joints)",
        header: vec!["measure".into(), "value".into()],
        rows: vec![
            vec!["initial".into(), sci(s.initial_offset, 3)],
            vec![
                "largest from half the move on".into(),
                sci(tr.max_error_late, 3),
            ],
            vec!["at the end".into(), sci(tr.final_error, 3)],
            vec![
                "largest over the whole run when started on the reference".into(),
                sci(exact_max, 3),
            ],
            vec![
                "expected decay of the offset at the end, (1 + ωt)·e^(−ωt)".into(),
                sci(
                    {
                        let wt = s.natural_frequency * tr.t.last().copied().unwrap_or(0.0);
                        s.initial_offset * (1.0 + wt) * (-wt).exp()
                    },
                    3,
                ),
            ],
        ],
    });
    let panels = [Series {
        title: "tracking error |q_r − q| under computed-torque control",
        y_desc: "|e| (rad, m)",
        t: &tr.t,
        values: &tr.error,
        label: &|k| format!("joint {}", k + 1),
        limits: None,
        log: true,
        band: None,
    }];
    let svg = series(&panels).map_err(|e| CliError::Output(format!("tracking plot: {e}")))?;
    page.figure(
        "tracking-error",
        &svg,
        &format!(
            "Tracking error per joint, logarithmic; the move lasts {} s.",
            num(tr.t.last().copied().unwrap_or(0.0) - s.settle, 4)
        ),
    );
    page.end_section();
    Ok(())
}
