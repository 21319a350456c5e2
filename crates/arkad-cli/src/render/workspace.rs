//! The cross-sections of `arkad workspace --svg`: the occupied voxels cut by the three
//! coordinate planes through the centre, with the dexterity of nearby points.

use std::path::Path;

use arkad::workspace::{DexterousWorkspace, ReachableWorkspace};
use plotters::prelude::*;

use crate::{CliError, CliResult};

pub fn draw(
    path: &Path,
    robot: &str,
    w: &ReachableWorkspace,
    d: Option<&DexterousWorkspace>,
    centre: &[f64; 3],
) -> CliResult {
    let fail = |e: String| CliError::Output(format!("{}: {e}", path.display()));
    let root = SVGBackend::new(path, (1320, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let names = ["x", "y", "z"];
    let h = w.grid.size;
    for (panel, axis) in root.split_evenly((1, 3)).iter().zip([2usize, 1, 0]) {
        let (u, v) = match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        let cut = centre[axis];
        let title = format!("{robot}: {} = {cut:.3} m", names[axis]);
        let area = panel
            .titled(&title, ("sans-serif", 18))
            .map_err(|e| fail(e.to_string()))?;
        let range = |a: usize| w.grid.bounds[a][0]..w.grid.bounds[a][1];
        let mut chart = ChartBuilder::on(&area)
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(range(u), range(v))
            .map_err(|e| fail(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(names[u])
            .y_desc(names[v])
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        let cells = w.cross_section(axis, cut);
        chart
            .draw_series(cells.iter().map(|[a, b]| {
                Rectangle::new(
                    [(a - h / 2.0, b - h / 2.0), (a + h / 2.0, b + h / 2.0)],
                    BLUE.mix(0.35).filled(),
                )
            }))
            .map_err(|e| fail(e.to_string()))?;
        if let Some(d) = d {
            let near = d
                .points
                .iter()
                .zip(&d.dexterity)
                .filter(|(p, _)| (p[axis] - cut).abs() <= h / 2.0);
            chart
                .draw_series(near.map(|(p, &x)| {
                    let colour = RGBColor((255.0 * (1.0 - x)) as u8, (180.0 * x) as u8, 0);
                    Circle::new((p[u], p[v]), 4, colour.filled())
                }))
                .map_err(|e| fail(e.to_string()))?;
        }
    }
    root.present().map_err(|e| fail(e.to_string()))
}
