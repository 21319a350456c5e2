//! The ellipses of `arkad manipulability --svg`: the translational velocity and force
//! ellipses in the three coordinate planes, at equal scales on both axes.

use std::path::Path;

use arkad::kinematics::PlaneEllipse;
use nalgebra::Vector2;
use plotters::prelude::*;

use crate::{CliError, CliResult};

/// The points of an ellipse with the given axes and radii inside the box
/// `[−limit·aspect, limit·aspect] × [−limit, limit]`, as
/// polylines (an unbounded force radius is drawn as a long, clipped ellipse: two lines).
fn ellipse_segments(
    e: &PlaneEllipse,
    radii: &Vector2<f64>,
    limit: f64,
    aspect: f64,
) -> Vec<Vec<(f64, f64)>> {
    let r = radii.map(|x| if x.is_finite() { x } else { 100.0 * limit });
    let mut segments = vec![Vec::new()];
    for i in 0..=720 {
        let t = i as f64 / 720.0 * std::f64::consts::TAU;
        let p = e.axes * Vector2::new(r[0] * t.cos(), r[1] * t.sin());
        if p.x.abs() <= limit * aspect && p.y.abs() <= limit {
            segments.last_mut().expect("not empty").push((p.x, p.y));
        } else if !segments.last().expect("not empty").is_empty() {
            segments.push(Vec::new());
        }
    }
    segments.retain(|s| s.len() > 1);
    segments
}

pub fn draw(path: &Path, robot: &str, planes: &[PlaneEllipse; 3]) -> CliResult {
    let fail = |e: String| CliError::Output(format!("{}: {e}", path.display()));
    let root = SVGBackend::new(path, (1320, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let names = ["x", "y", "z"];
    for (panel, e) in root.split_evenly((1, 3)).iter().zip(planes) {
        let finite = e
            .velocity_radii
            .iter()
            .chain(e.force_radii.iter())
            .copied()
            .filter(|r| r.is_finite());
        let limit = 1.15 * finite.fold(1e-9, f64::max);
        let (a, b) = (names[e.plane[0]], names[e.plane[1]]);
        let area = panel
            .titled(&format!("{robot}: {a}-{b} plane"), ("sans-serif", 18))
            .map_err(|e| fail(e.to_string()))?;
        // Equal scales on both axes, so that the ellipses keep their shape.
        let (w, h) = area.dim_in_pixel();
        let (margin, x_labels, y_labels) = (12, 36, 56);
        let aspect = (w.saturating_sub(2 * margin + y_labels)) as f64
            / (h.saturating_sub(2 * margin + x_labels)).max(1) as f64;
        let mut chart = ChartBuilder::on(&area)
            .margin(margin)
            .x_label_area_size(x_labels)
            .y_label_area_size(y_labels)
            .build_cartesian_2d(-limit * aspect..limit * aspect, -limit..limit)
            .map_err(|e| fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(a)
            .y_desc(b)
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        for (radii, color, label) in [
            (&e.velocity_radii, BLUE, "velocity (m/s per rad/s)"),
            (&e.force_radii, RED, "force (N per N·m)"),
        ] {
            for (k, s) in ellipse_segments(e, radii, limit, aspect)
                .into_iter()
                .enumerate()
            {
                let series = chart
                    .draw_series(LineSeries::new(s, color.stroke_width(2)))
                    .map_err(|e| fail(e.to_string()))?;
                if k == 0 {
                    series
                        .label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
                }
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| fail(e.to_string()))?;
    }
    root.present().map_err(|e| fail(e.to_string()))
}
