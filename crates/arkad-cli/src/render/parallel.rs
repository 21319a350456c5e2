//! SVG drawings for `arkad parallel … --svg FILE` and the report's sketches: a robot in three
//! orthographic views (top x–y, front x–z, side y–z, all at one scale) and workspace slices.

use std::fmt::Write as _;

use super::shaded::{decimate, Triangle};
use arkad::parallel::{DeltaRobot, StewartPlatform, Workspace};
use arkad::spatial::Transform;
use nalgebra::Vector3;

const PANEL: f64 = 300.0;
const MARGIN: f64 = 20.0;
const TITLE: f64 = 24.0;

/// The three views: title and the two coordinates drawn (horizontal, vertical).
const VIEWS: [(&str, usize, usize); 3] = [
    ("top (x right, y up)", 0, 1),
    ("front (x right, z up)", 0, 2),
    ("side (y right, z up)", 1, 2),
];

/// A polyline or point set in 3-D with a colour and width.
pub struct Shape {
    /// The vertices.
    pub points: Vec<Vector3<f64>>,
    /// An SVG colour.
    pub colour: &'static str,
    /// Stroke width (px).
    pub width: f64,
    /// A polygon (closed) or a polyline.
    pub closed: bool,
}

/// The common half-size and centre of the views, so that all three share one scale.
fn frame(shapes: &[Shape], triangles: &[Triangle]) -> (Vector3<f64>, f64) {
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    let corners = triangles.iter().flat_map(|t| t.points.iter());
    for p in shapes.iter().flat_map(|s| s.points.iter()).chain(corners) {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let centre = (lo + hi) * 0.5;
    let half = ((hi - lo).amax() * 0.5).max(1e-3) * 1.1;
    (centre, half)
}

fn header(out: &mut String, width: f64, height: f64, title: &str) {
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<text x="{MARGIN}" y="16" font-size="14">{}</text>"#,
        escape(title)
    );
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Maps a 3-D point to panel `k`'s pixel coordinates.
fn project(p: &Vector3<f64>, k: usize, centre: &Vector3<f64>, half: f64) -> (f64, f64) {
    let (_, a, b) = VIEWS[k];
    let s = PANEL / (2.0 * half);
    let x0 = MARGIN + k as f64 * (PANEL + MARGIN);
    let y0 = TITLE + 16.0;
    (
        x0 + PANEL / 2.0 + (p[a] - centre[a]) * s,
        y0 + PANEL / 2.0 - (p[b] - centre[b]) * s,
    )
}

/// The shapes in the three views (top, front, side), at one scale.
pub fn draw(shapes: &[Shape], title: &str) -> String {
    draw_shaded(Vec::new(), shapes, title)
}

/// Where the viewer of panel `k` is: the unit vector out of the page, `e_a × e_b` for the
/// panel's right and up axes (top: +z, front: −y, side: +x).
fn toward_viewer(k: usize) -> Vector3<f64> {
    let (_, a, b) = VIEWS[k];
    Vector3::ith(a, 1.0).cross(&Vector3::ith(b, 1.0))
}

/// Panel `k`'s filled triangles, farthest first (painter's order), one `<polygon>` each.
fn triangles_svg(
    out: &mut String,
    triangles: &[Triangle],
    k: usize,
    centre: &Vector3<f64>,
    half: f64,
) {
    let toward = toward_viewer(k);
    let mut order: Vec<(f64, &Triangle)> = triangles
        .iter()
        .map(|t| ((t.points[0] + t.points[1] + t.points[2]).dot(&toward), t))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let _ = writeln!(out, r#"<g class="visual-geometry" stroke="none">"#);
    for (_, t) in order {
        let [p, q, r] = t.points.map(|p| project(&p, k, centre, half));
        let _ = writeln!(
            out,
            r#"<polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="{}"/>"#,
            p.0,
            p.1,
            q.0,
            q.1,
            r.0,
            r.1,
            t.shade(&toward)
        );
    }
    out.push_str("</g>\n");
}

/// `triangles` (flat shaded, painter's order, decimated to at most
/// [`MAX_TRIANGLES`](super::shaded::MAX_TRIANGLES)) with the shapes on top, in the three
/// views (top, front, side) at one scale.
pub fn draw_shaded(triangles: Vec<Triangle>, shapes: &[Shape], title: &str) -> String {
    let (centre, half) = frame(shapes, &triangles);
    let triangles = decimate(triangles, 2.0 * half / PANEL);
    let width = 3.0 * PANEL + 4.0 * MARGIN;
    let height = PANEL + TITLE + 16.0 + MARGIN + 14.0;
    let mut out = String::new();
    header(&mut out, width, height, title);
    for (k, (name, _, _)) in VIEWS.iter().enumerate() {
        let x0 = MARGIN + k as f64 * (PANEL + MARGIN);
        let y0 = TITLE + 16.0;
        let _ = writeln!(
            out,
            r##"<rect x="{x0}" y="{y0}" width="{PANEL}" height="{PANEL}" fill="none" stroke="#bbb"/><text x="{x0}" y="{}">{name}</text>"##,
            y0 - 4.0
        );
        if !triangles.is_empty() {
            triangles_svg(&mut out, &triangles, k, &centre, half);
        }
        for s in shapes {
            let pts: Vec<String> = s
                .points
                .iter()
                .map(|p| {
                    let (x, y) = project(p, k, &centre, half);
                    format!("{x:.2},{y:.2}")
                })
                .collect();
            let tag = if s.closed { "polygon" } else { "polyline" };
            let _ = writeln!(
                out,
                r#"<{tag} points="{}" fill="none" stroke="{}" stroke-width="{}" stroke-linejoin="round"/>"#,
                pts.join(" "),
                s.colour,
                s.width
            );
        }
    }
    let _ = writeln!(
        out,
        r#"<text x="{MARGIN}" y="{}">scale: {:.3} m per 100 px</text>"#,
        height - 6.0,
        2.0 * half * 100.0 / PANEL
    );
    out.push_str("</svg>\n");
    out
}

/// Points sorted by azimuth about the z axis, for drawing a polygon through them.
fn by_azimuth(points: &[Vector3<f64>], centre: &Vector3<f64>) -> Vec<Vector3<f64>> {
    let mut v: Vec<Vector3<f64>> = points.to_vec();
    v.sort_by(|a, b| {
        let aa = (a.y - centre.y).atan2(a.x - centre.x);
        let bb = (b.y - centre.y).atan2(b.x - centre.x);
        aa.total_cmp(&bb)
    });
    v.dedup_by(|a, b| (*a - *b).norm() < 1e-12);
    v
}

/// A Stewart platform at `pose`: base (grey), platform (blue), legs (orange).
pub fn stewart(platform: &StewartPlatform, pose: &Transform, title: &str) -> String {
    let base: Vec<Vector3<f64>> = platform.base_points().to_vec();
    let top: Vec<Vector3<f64>> = platform.world_platform_points(pose).to_vec();
    let centre_top = pose.translation.vector;
    let mut shapes = vec![
        Shape {
            points: by_azimuth(&base, &Vector3::zeros()),
            colour: "#777",
            width: 2.0,
            closed: true,
        },
        Shape {
            points: by_azimuth(platform.platform_points().as_ref(), &Vector3::zeros())
                .iter()
                .map(|p| pose.rotation * p + centre_top)
                .collect(),
            colour: "#1f5fbf",
            width: 2.0,
            closed: true,
        },
    ];
    for i in 0..6 {
        shapes.push(Shape {
            points: vec![base[i], top[i]],
            colour: "#e07000",
            width: 2.5,
            closed: false,
        });
    }
    draw(&shapes, title)
}

/// A delta robot at `angles` with the platform at `position`: base (grey), upper arms
/// (orange), lower arms (blue), platform (green).
pub fn delta(
    robot: &DeltaRobot,
    angles: &[f64; 3],
    position: &Vector3<f64>,
    title: &str,
) -> String {
    let shoulders: Vec<Vector3<f64>> = (0..3).map(|i| robot.shoulder(i)).collect();
    let joints: Vec<Vector3<f64>> = (0..3).map(|i| robot.platform_joint(i, position)).collect();
    let mut shapes = vec![
        Shape {
            points: shoulders.clone(),
            colour: "#777",
            width: 2.0,
            closed: true,
        },
        Shape {
            points: joints.clone(),
            colour: "#2a9d3a",
            width: 2.0,
            closed: true,
        },
    ];
    for i in 0..3 {
        let e = robot.elbow(i, angles[i]);
        shapes.push(Shape {
            points: vec![shoulders[i], e],
            colour: "#e07000",
            width: 3.0,
            closed: false,
        });
        shapes.push(Shape {
            points: vec![e, joints[i]],
            colour: "#1f5fbf",
            width: 1.5,
            closed: false,
        });
    }
    draw(&shapes, title)
}

/// Three slices of a sampled workspace through its widest horizontal layer and the centre
/// lines: top (x–y at that height), front (x–z at the middle y), side (y–z at the middle x).
pub fn workspace(w: &Workspace, title: &str) -> String {
    let n = w.resolution;
    let iz = w.widest_layer();
    let mid = n / 2;
    let width = 3.0 * PANEL + 4.0 * MARGIN;
    let height = PANEL + TITLE + 16.0 + MARGIN + 14.0;
    let mut out = String::new();
    header(&mut out, width, height, title);
    let names = [
        format!("top: z = {:.3} m", w.point(0, 0, iz).z),
        format!("front: y = {:.3} m", w.point(0, mid, 0).y),
        format!("side: x = {:.3} m", w.point(mid, 0, 0).x),
    ];
    let span = |k: usize| w.bounds[k][1] - w.bounds[k][0];
    let half = (0..3).map(span).fold(0.0, f64::max) * 0.5;
    let centre = Vector3::from_fn(|k, _| 0.5 * (w.bounds[k][0] + w.bounds[k][1]));
    let cell = w.cell_size();
    let s = PANEL / (2.0 * half);
    for (k, name) in names.iter().enumerate() {
        let x0 = MARGIN + k as f64 * (PANEL + MARGIN);
        let y0 = TITLE + 16.0;
        let _ = writeln!(
            out,
            r##"<rect x="{x0}" y="{y0}" width="{PANEL}" height="{PANEL}" fill="none" stroke="#bbb"/><text x="{x0}" y="{}">{name}</text>"##,
            y0 - 4.0
        );
        let (_, a, b) = VIEWS[k];
        for i in 0..n {
            for j in 0..n {
                let (ix, iy, izz) = match k {
                    0 => (i, j, iz),
                    1 => (i, mid, j),
                    _ => (mid, i, j),
                };
                if !w.is_reachable(ix, iy, izz) {
                    continue;
                }
                let p = w.point(ix, iy, izz);
                let (px, py) = project(&p, k, &centre, half);
                let (wa, wb) = (cell[a] * s, cell[b] * s);
                let _ = writeln!(
                    out,
                    r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#1f5fbf" fill-opacity="0.6"/>"##,
                    px - wa / 2.0,
                    py - wb / 2.0,
                    wa,
                    wb
                );
            }
        }
    }
    let _ = writeln!(
        out,
        r#"<text x="{MARGIN}" y="{}">volume {:.4} m³, {} of {} cells; scale {:.3} m per 100 px</text>"#,
        height - 6.0,
        w.volume,
        w.reachable_cells,
        n * n * n,
        2.0 * half * 100.0 / PANEL
    );
    out.push_str("</svg>\n");
    out
}
