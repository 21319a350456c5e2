//! The plot of `arkad traj spline --compare-polynomial --svg`: the spline against the one
//! polynomial through every point.

use std::path::Path;

use arkad::trajectory::{JointLaws, TimingLaw};

/// Positions of the spline (solid) and of the degree N + 3 polynomial (dashed), with the points.
pub fn compare_plot<L: TimingLaw>(
    path: &Path,
    t: &[f64],
    rows: &[Vec<f64>],
    traj: &JointLaws<L>,
    polys: &[Vec<f64>],
) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let span = t[t.len() - 1] - t[0];
    let xs: Vec<f64> = (0..=1000)
        .map(|k| t[0] + span * k as f64 / 1000.0)
        .collect();
    let poly = |c: &[f64], x: f64| {
        c.iter()
            .rev()
            .fold(0.0, |acc, ck| acc * ((x - t[0]) / span) + ck)
    };
    let (lo, hi) = crate::render::plot_range(polys.iter().enumerate().flat_map(|(j, c)| {
        xs.iter()
            .flat_map(move |&x| [poly(c, x), traj.laws[j].eval(x).q])
    }));
    let root = SVGBackend::new(path, (960, 480)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "cubic spline (solid) vs degree N+3 polynomial (dashed)",
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(60)
        .build_cartesian_2d(t[0]..t[t.len() - 1], lo..hi)?;
    chart.configure_mesh().x_desc("t (s)").y_desc("q").draw()?;
    for (j, c) in polys.iter().enumerate() {
        let color = Palette99::pick(j).to_rgba();
        chart.draw_series(LineSeries::new(
            xs.iter().map(|&x| (x, traj.laws[j].eval(x).q)),
            color.stroke_width(2),
        ))?;
        chart.draw_series(DashedLineSeries::new(
            xs.iter().map(|&x| (x, poly(c, x))),
            6,
            4,
            color.stroke_width(1),
        ))?;
        chart.draw_series(
            t.iter()
                .zip(rows)
                .map(|(&x, r)| Circle::new((x, r[j]), 3, color.filled())),
        )?;
    }
    root.present()?;
    Ok(())
}
