//! The plot of `arkad simulate --svg`: joint positions, velocities, torques and the total
//! energy against time.

use std::path::Path;

use arkad::Model;

/// Four panels: q, q̇, τ and the total energy against time.
pub fn plot(
    path: &Path,
    model: &Model,
    rows: &[Vec<f64>],
) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let n = model.nq();
    let root = SVGBackend::new(path, (960, 1200)).into_drawing_area();
    root.fill(&WHITE)?;
    let t_end = rows.last().map_or(1.0, |r| r[0]).max(1e-9);
    let panels = [
        ("q (rad, m)", 1, n),
        ("q̇ (rad/s, m/s)", 1 + n, n),
        ("τ (N·m, N)", 1 + 3 * n, n),
        ("energy (J)", 1 + 4 * n, 1),
    ];
    for (area, (title, first, count)) in root.split_evenly((4, 1)).iter().zip(panels) {
        let values = rows
            .iter()
            .flat_map(|r| r[first..first + count].iter().copied());
        let (lo, hi) = crate::render::plot_range(values);
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, lo..hi)?;
        chart.configure_mesh().x_desc("t (s)").draw()?;
        for k in 0..count {
            let color = Palette99::pick(k).to_rgba();
            let label = if count == 1 {
                "E = T + U".to_string()
            } else {
                model.dof_names()[k].to_string()
            };
            chart
                .draw_series(LineSeries::new(
                    rows.iter().map(|r| (r[0], r[first + k])),
                    color.stroke_width(2),
                ))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    Ok(())
}
