//! The plots of `arkad identify --report DIR` (`torques_identification.svg`,
//! `torques_validation.svg`): measured and predicted torques per joint.

use std::path::Path;

use arkad::identification::Samples;
use arkad::Model;
use nalgebra::DVector;

/// At most this many points per curve in the SVG plots.
const SVG_POINTS: usize = 2000;

/// One panel per joint: measured and predicted torque against time.
pub fn plot(
    path: &Path,
    model: &Model,
    samples: &Samples,
    measured: &DVector<f64>,
    predicted: &DVector<f64>,
    what: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let n = model.nq();
    let root = SVGBackend::new(path, (960, 260 * n as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let stride = samples.len().div_ceil(SVG_POINTS).max(1);
    let t_end = samples.t.last().copied().unwrap_or(1.0).max(1e-9);
    let t0 = samples.t.first().copied().unwrap_or(0.0);
    for (j, area) in root.split_evenly((n, 1)).iter().enumerate() {
        let series = |v: &DVector<f64>| -> Vec<(f64, f64)> {
            (0..samples.len())
                .step_by(stride)
                .map(|s| (samples.t[s], v[s * n + j]))
                .collect()
        };
        let (m, p) = (series(measured), series(predicted));
        let (lo, hi) = crate::render::plot_range(m.iter().chain(&p).map(|(_, v)| *v));
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{} torque, {what} data", model.dof_names()[j]),
                ("sans-serif", 16),
            )
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t_end, lo..hi)?;
        chart.configure_mesh().x_desc("t (s)").draw()?;
        chart
            .draw_series(LineSeries::new(m, BLACK.mix(0.4).stroke_width(1)))?
            .label("measured")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK));
        chart
            .draw_series(LineSeries::new(p, RED.stroke_width(2)))?
            .label("predicted")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}
