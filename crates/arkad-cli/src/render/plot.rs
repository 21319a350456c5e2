//! The report's plots, drawn with plotters' SVG backend into strings, in the style of the
//! command plots (`render/traj.rs`, `render/workspace.rs`): one colour per joint from
//! `Palette99`, limits as dashed lines of the joint's colour, ranges from
//! [`crate::render::plot_range`].

use plotters::prelude::*;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// One curve per joint against time, with `±limit` dashed lines where a joint has one.
pub struct Series<'a> {
    /// Panel title.
    pub title: &'a str,
    /// y-axis label.
    pub y_desc: &'a str,
    /// Sample times (s).
    pub t: &'a [f64],
    /// Per sample, one value per curve.
    pub values: &'a [Vec<f64>],
    /// Label of curve k.
    pub label: &'a dyn Fn(usize) -> String,
    /// Symmetric limit of curve k.
    pub limits: Option<&'a [Option<f64>]>,
    /// Logarithmic y axis (values ≤ 0 are drawn at the bottom of the range).
    pub log: bool,
    /// A range `[min, max]` shared by every curve, drawn as dashed black lines.
    pub band: Option<[f64; 2]>,
}

/// A perceptual colour scale (five stops of viridis, linear between them), `x` in `[0, 1]`.
pub fn colour(x: f64) -> RGBColor {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let x = if x.is_finite() {
        x.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = x * 4.0;
    let i = (f.floor() as usize).min(3);
    let w = f - i as f64;
    let c = |k: usize| (STOPS[i][k] + w * (STOPS[i + 1][k] - STOPS[i][k])).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

/// Stacked panels of [`Series`], 960 px wide, 300 px per panel.
pub fn series(panels: &[Series]) -> Res<String> {
    let mut out = String::new();
    {
        let height = 300 * panels.len().max(1) as u32;
        let root = SVGBackend::with_string(&mut out, (960, height)).into_drawing_area();
        root.fill(&WHITE)?;
        for (area, s) in root
            .split_evenly((panels.len().max(1), 1))
            .iter()
            .zip(panels)
        {
            draw_series(area, s)?;
        }
        root.present()?;
    }
    Ok(out)
}

fn draw_series<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    s: &Series,
) -> Res<()>
where
    DB::ErrorType: 'static,
{
    let t_end = s.t.last().copied().unwrap_or(1.0).max(1e-9);
    let n = s.values.first().map_or(0, Vec::len);
    let bounds: Vec<f64> = s
        .limits
        .map(|l| {
            l.iter()
                .flatten()
                .copied()
                .filter(|v| v.is_finite())
                .collect()
        })
        .unwrap_or_default();
    if s.log {
        let floor = 1e-12;
        let values = s.values.iter().flatten().map(|v| v.abs().max(floor));
        let (lo, hi) = values.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        let (lo, hi) = if lo.is_finite() && hi > lo {
            (lo, hi * 2.0)
        } else {
            (floor, 1.0)
        };
        let mut chart = ChartBuilder::on(area)
            .caption(s.title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end, (lo..hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(s.y_desc)
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        for k in 0..n {
            let c = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    s.t.iter()
                        .zip(s.values)
                        .map(|(&t, r)| (t, r[k].abs().max(floor))),
                    c.stroke_width(2),
                ))?
                .label((s.label)(k))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        return Ok(());
    }
    let values = s
        .values
        .iter()
        .flatten()
        .copied()
        .chain(bounds.iter().flat_map(|&b| [b, -b]))
        .chain(s.band.into_iter().flatten())
        .filter(|v| v.is_finite());
    let (lo, hi) = crate::render::plot_range(values);
    let mut chart = ChartBuilder::on(area)
        .caption(s.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..t_end, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(s.y_desc)
        .draw()?;
    for v in s.band.into_iter().flatten() {
        chart.draw_series(DashedLineSeries::new(
            [(0.0, v), (t_end, v)],
            6,
            4,
            BLACK.stroke_width(1),
        ))?;
    }
    for k in 0..n {
        let c = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(
                s.t.iter()
                    .zip(s.values)
                    .map(|(&t, r)| (t, r[k]))
                    .filter(|(_, v)| v.is_finite()),
                c.stroke_width(2),
            ))?
            .label((s.label)(k))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c));
        if let Some(Some(b)) = s.limits.map(|l| l[k]) {
            if b.is_finite() {
                for v in [b, -b] {
                    chart.draw_series(DashedLineSeries::new(
                        [(0.0, v), (t_end, v)],
                        6,
                        4,
                        c.stroke_width(1),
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
    Ok(())
}

/// Three coloured maps side by side (1320 × 460 px, as `arkad workspace --svg`): per panel a
/// title, the axis names, the ranges, square cells `(u, v, value in [0, 1])` of edge `cell`,
/// and markers (black crosses).
pub struct MapPanel {
    /// Title.
    pub title: String,
    /// Horizontal and vertical axis names.
    pub axes: [&'static str; 2],
    /// Horizontal and vertical ranges, m.
    pub ranges: [[f64; 2]; 2],
    /// Cell edges along the two axes, m.
    pub cell: [f64; 2],
    /// Cells: centre and value in `[0, 1]` for the colour scale.
    pub cells: Vec<([f64; 2], f64)>,
    /// Points marked with a cross.
    pub markers: Vec<[f64; 2]>,
}

/// Draws three [`MapPanel`]s.
pub fn maps(panels: &[MapPanel]) -> Res<String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (1320, 460)).into_drawing_area();
        root.fill(&WHITE)?;
        for (area, p) in root
            .split_evenly((1, panels.len().max(1)))
            .iter()
            .zip(panels)
        {
            let pad = |[a, b]: [f64; 2]| {
                let m = 0.05 * (b - a).max(1e-6);
                (a - m)..(b + m)
            };
            let mut chart = ChartBuilder::on(area)
                .caption(&p.title, ("sans-serif", 16))
                .margin(12)
                .x_label_area_size(36)
                .y_label_area_size(56)
                .build_cartesian_2d(pad(p.ranges[0]), pad(p.ranges[1]))?;
            chart
                .configure_mesh()
                .x_desc(p.axes[0])
                .y_desc(p.axes[1])
                .draw()?;
            let [hu, hv] = [p.cell[0] / 2.0, p.cell[1] / 2.0];
            chart.draw_series(p.cells.iter().map(|([u, v], x)| {
                Rectangle::new([(u - hu, v - hv), (u + hu, v + hv)], colour(*x).filled())
            }))?;
            chart.draw_series(
                p.markers
                    .iter()
                    .map(|[u, v]| Cross::new((*u, *v), 5, BLACK.stroke_width(2))),
            )?;
        }
        root.present()?;
    }
    Ok(out)
}

/// A square map of a symmetric quantity over pairs of named items (960 × 820 px): cell
/// `(i, j)` coloured by `values[i][j]` on [`colour`]'s scale from 0 to the largest value and
/// labelled with it in per cent; `None` cells are left blank.
pub fn joint_pair_map(title: &str, labels: &[String], values: &[Vec<Option<f64>>]) -> Res<String> {
    let n = labels.len().max(1);
    let top = values
        .iter()
        .flatten()
        .flatten()
        .fold(0.0f64, |m, &v| m.max(v));
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (960, 820)).into_drawing_area();
        root.fill(&WHITE)?;
        let range = -0.5..(n as f64 - 0.5);
        let label = |x: &f64| {
            let k = x.round();
            if (x - k).abs() < 1e-6 && k >= 0.0 {
                labels.get(k as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(16)
            .x_label_area_size(120)
            .y_label_area_size(150)
            .build_cartesian_2d(range.clone(), range)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(n)
            .y_labels(n)
            .x_label_formatter(&label)
            .y_label_formatter(&label)
            .x_label_style(
                ("sans-serif", 12)
                    .into_font()
                    .transform(FontTransform::Rotate90),
            )
            .draw()?;
        let cells: Vec<(usize, usize, f64)> = values
            .iter()
            .enumerate()
            .flat_map(|(i, r)| {
                r.iter()
                    .enumerate()
                    .filter_map(move |(j, v)| v.map(|v| (i, j, v)))
            })
            .collect();
        chart.draw_series(cells.iter().map(|&(i, j, v)| {
            let (x, y) = (i as f64, j as f64);
            Rectangle::new(
                [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                colour(v / top.max(f64::MIN_POSITIVE)).filled(),
            )
        }))?;
        chart.draw_series(cells.iter().map(|&(i, j, v)| {
            let ink = if v > 0.6 * top { BLACK } else { WHITE };
            Text::new(
                format!("{:.1}", 100.0 * v),
                (i as f64 - 0.3, j as f64 + 0.1),
                ("sans-serif", 12).into_font().color(&ink),
            )
        }))?;
        root.present()?;
    }
    Ok(out)
}
