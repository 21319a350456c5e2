//! SVG plots of sampled joint trajectories: position, velocity, acceleration and jerk per joint
//! against time, with the limits drawn as dashed lines.

use std::path::Path;

use arkad::trajectory::Samples;
use arkad::trajectory::{Limits, Point};

use crate::CliError;

/// Four panels (q, q̇, q̈, q⃛); `limits` (one per joint) adds ±limit lines to the last three.
pub fn plot(path: &Path, samples: &Samples, limits: Option<&[Limits]>) -> Result<(), CliError> {
    let fail = |e: String| CliError::Output(format!("{}: {e}", path.display()));
    let svg = svg(samples, limits, None).map_err(|e| fail(e.to_string()))?;
    std::fs::write(path, svg).map_err(|e| fail(e.to_string()))
}

/// The plot of [`plot`] as SVG text (for inlining in a page); `positions` (one `[min, max]` per
/// joint) adds the position limits to the first panel.
pub fn svg(
    samples: &Samples,
    limits: Option<&[Limits]>,
    positions: Option<&[[f64; 2]]>,
) -> Result<String, Box<dyn std::error::Error>> {
    let mut out = String::new();
    draw(&mut out, samples, limits, positions)?;
    Ok(out)
}

fn draw(
    out: &mut String,
    samples: &Samples,
    limits: Option<&[Limits]>,
    positions: Option<&[[f64; 2]]>,
) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let n = samples.dofs();
    let root = SVGBackend::with_string(out, (960, 1200)).into_drawing_area();
    root.fill(&WHITE)?;
    let t_end = samples.t.last().copied().unwrap_or(1.0).max(1e-9);
    type Get = fn(&Point) -> f64;
    type Lim = fn(&Limits) -> f64;
    let panels: [(&str, Get, Option<Lim>); 4] = [
        ("q (rad, m)", |p| p.q, None),
        ("q̇ (rad/s, m/s)", |p| p.qd, Some(|l| l.velocity)),
        ("q̈ (rad/s², m/s²)", |p| p.qdd, Some(|l| l.acceleration)),
        ("q⃛ (rad/s³, m/s³)", |p| p.qddd, Some(|l| l.jerk)),
    ];
    for (area, (title, get, lim)) in root.split_evenly((4, 1)).iter().zip(panels) {
        let bounds: Vec<f64> = match (lim, limits) {
            (Some(f), Some(ls)) => ls.iter().map(f).filter(|v| v.is_finite()).collect(),
            _ => Vec::new(),
        };
        // The position panel's limits are [min, max] per joint, not ±limit.
        let range: Vec<[f64; 2]> = match (lim, positions) {
            (None, Some(ps)) => ps.to_vec(),
            _ => Vec::new(),
        };
        let values = samples
            .points
            .iter()
            .flat_map(|r| r.iter().map(get))
            .chain(bounds.iter().flat_map(|&b| [b, -b]))
            .chain(range.iter().flatten().copied().filter(|v| v.is_finite()));
        let (lo, hi) = crate::render::plot_range(values);
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..t_end, lo..hi)?;
        chart.configure_mesh().x_desc("t (s)").draw()?;
        for k in 0..n {
            let color = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    samples
                        .t
                        .iter()
                        .zip(&samples.points)
                        .map(|(&t, r)| (t, get(&r[k]))),
                    color.stroke_width(2),
                ))?
                .label(format!("joint {}", k + 1))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color));
            for &v in range.get(k).into_iter().flatten() {
                if v.is_finite() {
                    chart.draw_series(DashedLineSeries::new(
                        [(0.0, v), (t_end, v)],
                        6,
                        4,
                        color.stroke_width(1),
                    ))?;
                }
            }
            if let (Some(f), Some(ls)) = (lim, limits) {
                let b = f(&ls[k]);
                if b.is_finite() {
                    for s in [b, -b] {
                        chart.draw_series(DashedLineSeries::new(
                            [(0.0, s), (t_end, s)],
                            6,
                            4,
                            color.stroke_width(1),
                        ))?;
                    }
                }
            }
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
