//! SVG of an operational-space path: projections on the xy, xz and yz planes with the Frenet
//! (or rotation-minimising) frame drawn at a dozen samples (t red, n green, b blue).

use std::path::Path;

use arkad::trajectory::CartesianSample;

use crate::CliError;

/// Draws the three projections.
pub fn plot(path: &Path, samples: &[CartesianSample]) -> Result<(), CliError> {
    draw(path, samples).map_err(|e| CliError::Output(format!("{}: {e}", path.display())))
}

fn draw(path: &Path, samples: &[CartesianSample]) -> Result<(), Box<dyn std::error::Error>> {
    use plotters::prelude::*;
    let root = SVGBackend::new(path, (1500, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for s in samples {
        for k in 0..3 {
            lo[k] = lo[k].min(s.p[k]);
            hi[k] = hi[k].max(s.p[k]);
        }
    }
    let extent = (0..3).map(|k| hi[k] - lo[k]).fold(1e-6, f64::max);
    let arrow = 0.08 * extent;
    let names = ["x (m)", "y (m)", "z (m)"];
    let every = (samples.len() / 12).max(1);
    for (area, (i, j)) in root
        .split_evenly((1, 3))
        .iter()
        .zip([(0, 1), (0, 2), (1, 2)])
    {
        // Equal scales on both axes, centred on the path.
        let half = 0.5 * extent + 1.5 * arrow;
        let (ci, cj) = (0.5 * (lo[i] + hi[i]), 0.5 * (lo[j] + hi[j]));
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{} – {}", &names[i][..1], &names[j][..1]),
                ("sans-serif", 18),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(ci - half..ci + half, cj - half..cj + half)?;
        chart
            .configure_mesh()
            .x_desc(names[i])
            .y_desc(names[j])
            .draw()?;
        chart.draw_series(LineSeries::new(
            samples.iter().map(|s| (s.p[i], s.p[j])),
            BLACK.stroke_width(2),
        ))?;
        for s in samples.iter().step_by(every) {
            for (axis, color) in [(s.frame.t, RED), (s.frame.n, GREEN), (s.frame.b, BLUE)] {
                chart.draw_series(LineSeries::new(
                    [
                        (s.p[i], s.p[j]),
                        (s.p[i] + arrow * axis[i], s.p[j] + arrow * axis[j]),
                    ],
                    color.stroke_width(1),
                ))?;
            }
        }
    }
    root.present()?;
    Ok(())
}
