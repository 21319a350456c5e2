//! A robot's visual geometry as flat-shaded triangles for the three orthographic views of
//! [`parallel::draw_shaded`](super::parallel::draw_shaded): every visual element of every link
//! placed in the world (meshes as read, primitives tessellated), with its colour.
//!
//! The views are drawn by the painter's algorithm (farthest triangle first; Foley et al.,
//! *Computer Graphics: Principles and Practice*, 2nd ed., §15.5, depth-sort), which needs no
//! depth buffer and suits SVG. Triangles are shaded by a light at the viewer, `ambient +
//! diffuse·|n·v|` (Lambert's law, two-sided since mesh files do not agree on winding).
//! To keep the page small, the triangles are decimated by vertex clustering (Rossignac and
//! Borrel 1993): vertices are snapped to a grid, triangles that collapse are dropped, and the
//! cell doubles until at most [`MAX_TRIANGLES`] remain. At a cell under a pixel the drawing
//! is unchanged.

use std::collections::{HashMap, HashSet};

use arkad::model::{Geometry, Shape};
use arkad::{Data, Model};
use nalgebra::{Point3, Vector3};

/// At most this many triangles are drawn in each view: three views of ~60 bytes a polygon keep
/// the figure near 1 MB.
pub const MAX_TRIANGLES: usize = 6000;

/// The grey of an element with neither a URDF material nor a colour of its own.
const DEFAULT_RGB: [f64; 3] = [0.69, 0.71, 0.74];

/// Facets around a tessellated cylinder or sphere.
const ROUND_FACETS: usize = 16;

/// The light a face turned away from the viewer still gets.
const AMBIENT: f64 = 0.35;

/// One triangle in world coordinates (m) with its colour (RGB in 0..1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    /// The corners.
    pub points: [Vector3<f64>; 3],
    /// The surface colour before shading.
    pub rgb: [f64; 3],
}

impl Triangle {
    /// Its colour lit by a light at the viewer, who looks along `-toward`, as `#rrggbb`.
    pub fn shade(&self, toward: &Vector3<f64>) -> String {
        let [a, b, c] = self.points;
        let n = (b - a).cross(&(c - a));
        let cos = n.try_normalize(0.0).map_or(0.0, |n| n.dot(toward).abs());
        let k = AMBIENT + (1.0 - AMBIENT) * cos;
        let byte = |v: f64| (v * k * 255.0).round().clamp(0.0, 255.0) as u8;
        format!(
            "#{:02x}{:02x}{:02x}",
            byte(self.rgb[0]),
            byte(self.rgb[1]),
            byte(self.rgb[2])
        )
    }
}

/// Every visual element of `model` at the poses of `data` (after `update_frames`), as
/// triangles; meshes that were not read are left out (the skeleton drawn over them shows
/// those links).
pub fn visual_triangles(model: &Model, data: &Data) -> Vec<Triangle> {
    let mut out = Vec::new();
    for link in model.geometry() {
        let world_from_link = &data.world_from_frame[link.frame];
        for e in &link.visuals {
            let urdf = e.material.as_ref().and_then(|m| m.rgba);
            let colour = |own: Option<[f64; 4]>| {
                let c = urdf.or(own);
                c.map_or(DEFAULT_RGB, |c| [c[0], c[1], c[2]])
            };
            let place = |p: Point3<f64>| (world_from_link * e.origin * p).coords;
            for (points, triangles, own) in element_triangles(e) {
                let rgb = colour(own);
                out.extend(
                    triangles
                        .iter()
                        .map(|t| Triangle {
                            points: t.map(|i| place(points[i as usize])),
                            rgb,
                        })
                        .filter(|t| {
                            let [a, b, c] = t.points;
                            (b - a).cross(&(c - a)).norm() > 0.0
                        }),
                );
            }
        }
    }
    out
}

/// Vertices (geometry frame, after the mesh scale), triangles and own colour of one part.
type Part = (Vec<Point3<f64>>, Vec<[u32; 3]>, Option<[f64; 4]>);

/// Every part of an element.
type Parts = Vec<Part>;

/// The element's triangles in its own frame.
fn element_triangles(e: &Geometry) -> Parts {
    match &e.shape {
        Shape::Mesh(m) => m.data.as_ref().map_or_else(Vec::new, |d| {
            let s = m.scale;
            d.parts
                .iter()
                .map(|p| {
                    let v = p
                        .vertices
                        .iter()
                        .map(|v| Point3::new(v[0] * s[0], v[1] * s[1], v[2] * s[2]))
                        .collect();
                    (v, p.triangles.clone(), p.color)
                })
                .collect()
        }),
        Shape::Box { size } => {
            let h = Vector3::from(*size) * 0.5;
            let v = (0..8)
                .map(|k| {
                    let sign = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                    Point3::new(sign(1) * h.x, sign(2) * h.y, sign(4) * h.z)
                })
                .collect();
            let faces = [
                [0, 1, 3, 2],
                [4, 6, 7, 5],
                [0, 4, 5, 1],
                [2, 3, 7, 6],
                [0, 2, 6, 4],
                [1, 5, 7, 3],
            ];
            let t = faces
                .iter()
                .flat_map(|[a, b, c, d]| [[*a, *b, *c], [*a, *c, *d]])
                .collect();
            vec![(v, t, None)]
        }
        Shape::Cylinder { radius, length } => vec![cylinder(*radius, *length)],
        Shape::Sphere { radius } => vec![sphere(*radius)],
        _ => Vec::new(),
    }
}

/// A cylinder along z: two rings of [`ROUND_FACETS`] vertices, the sides and two fans.
fn cylinder(r: f64, l: f64) -> Part {
    let n = ROUND_FACETS as u32;
    let mut v: Vec<Point3<f64>> = Vec::new();
    for z in [-0.5 * l, 0.5 * l] {
        for k in 0..ROUND_FACETS {
            let a = std::f64::consts::TAU * k as f64 / ROUND_FACETS as f64;
            v.push(Point3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    let mut t = Vec::new();
    for k in 0..n {
        let j = (k + 1) % n;
        t.push([k, j, n + j]);
        t.push([k, n + j, n + k]);
        if k > 0 && j > 0 {
            t.push([0, j, k]);
            t.push([n, n + k, n + j]);
        }
    }
    (v, t, None)
}

/// A UV sphere of [`ROUND_FACETS`] meridians and half as many parallels.
fn sphere(r: f64) -> Part {
    let (m, p) = (ROUND_FACETS, ROUND_FACETS / 2);
    let mut v = Vec::new();
    for i in 0..=p {
        let polar = std::f64::consts::PI * i as f64 / p as f64;
        // Exactly on the axis at the poles, so that the triangles meeting there are seen to
        // be degenerate and left out.
        let ring = if i == 0 || i == p {
            0.0
        } else {
            r * polar.sin()
        };
        for k in 0..m {
            let a = std::f64::consts::TAU * k as f64 / m as f64;
            v.push(Point3::new(ring * a.cos(), ring * a.sin(), r * polar.cos()));
        }
    }
    let at = |i: usize, k: usize| (i * m + k % m) as u32;
    let mut t = Vec::new();
    for i in 0..p {
        for k in 0..m {
            t.push([at(i, k), at(i + 1, k), at(i + 1, k + 1)]);
            t.push([at(i, k), at(i + 1, k + 1), at(i, k + 1)]);
        }
    }
    (v, t, None)
}

/// The triangles with each vertex moved to the mean of the vertices in its cell of a grid of
/// `cell` (m), those that collapse to a segment or a point dropped, and duplicates drawn once.
/// The mean, not the cell's centre, keeps faces at their slant: snapped to the grid they
/// would turn into steps edge-on to the axis-aligned views.
fn cluster(triangles: &[Triangle], cell: f64) -> Vec<Triangle> {
    let key = |p: &Vector3<f64>| p.map(|x| (x / cell).floor() as i64);
    let mut sums: HashMap<Vector3<i64>, (Vector3<f64>, f64)> = HashMap::new();
    for p in triangles.iter().flat_map(|t| t.points.iter()) {
        let s = sums.entry(key(p)).or_insert((Vector3::zeros(), 0.0));
        s.0 += p;
        s.1 += 1.0;
    }
    let mean = |k: &Vector3<i64>| sums.get(k).map_or(Vector3::zeros(), |(s, n)| s / *n);
    let mut seen = HashSet::new();
    triangles
        .iter()
        .filter_map(|t| {
            let keys = t.points.each_ref().map(key);
            if keys[0] == keys[1] || keys[1] == keys[2] || keys[0] == keys[2] {
                return None;
            }
            let mut sorted = keys;
            sorted.sort_by_key(|k| (k.x, k.y, k.z));
            seen.insert(sorted).then(|| Triangle {
                points: keys.each_ref().map(mean),
                rgb: t.rgb,
            })
        })
        .collect()
}

/// At most [`MAX_TRIANGLES`] of `triangles`, decimated by clustering at the coarsest cell
/// needed, starting at `pixel / 2` (m): below a pixel, the drawing does not change.
pub fn decimate(triangles: Vec<Triangle>, pixel: f64) -> Vec<Triangle> {
    if triangles.len() <= MAX_TRIANGLES || pixel.is_nan() || pixel <= 0.0 {
        return triangles;
    }
    let mut cell = 0.5 * pixel;
    loop {
        let kept = cluster(&triangles, cell);
        if kept.len() <= MAX_TRIANGLES {
            return kept;
        }
        cell *= 1.25;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(z: f64) -> Triangle {
        Triangle {
            points: [
                Vector3::new(0.0, 0.0, z),
                Vector3::new(1.0, 0.0, z),
                Vector3::new(0.0, 1.0, z),
            ],
            rgb: [1.0, 0.5, 0.0],
        }
    }

    #[test]
    fn a_face_towards_the_viewer_is_lit_fully_one_edge_on_gets_the_ambient_light() {
        assert_eq!(tri(0.0).shade(&Vector3::z()), "#ff8000");
        // 0.35 · 255 = 89.25 → 0x59; 0.35 · 127.5 = 44.6 → 0x2d.
        assert_eq!(tri(0.0).shade(&Vector3::x()), "#592d00");
    }

    #[test]
    fn decimation_keeps_the_budget_and_drops_only_collapsed_triangles() {
        // A fine strip of 20 000 triangles along x, 10 µm wide cells.
        let mut fine = Vec::new();
        for k in 0..10_000 {
            let x = k as f64 * 1e-5;
            let p = |dx: f64, y: f64| Vector3::new(x + dx, y, 0.0);
            fine.push(Triangle {
                points: [p(0.0, 0.0), p(1e-5, 0.0), p(1e-5, 0.01)],
                rgb: [0.5; 3],
            });
            fine.push(Triangle {
                points: [p(0.0, 0.0), p(1e-5, 0.01), p(0.0, 0.01)],
                rgb: [0.5; 3],
            });
        }
        let kept = decimate(fine.clone(), 1e-4);
        assert!(
            kept.len() <= MAX_TRIANGLES && kept.len() > 100,
            "{}",
            kept.len()
        );
        // The strip still spans its full length.
        let x_max = kept
            .iter()
            .flat_map(|t| t.points)
            .map(|p| p.x)
            .fold(0.0, f64::max);
        assert!((x_max - 0.1).abs() < 1e-3, "{x_max}");
        // Under the budget nothing changes.
        assert_eq!(decimate(fine[..10].to_vec(), 1e-4), fine[..10].to_vec());
    }

    #[test]
    fn primitives_are_closed_surfaces() {
        for (v, t, _) in [cylinder(0.1, 0.5), sphere(0.2)] {
            // Every edge is shared by exactly two triangles.
            let mut edges = std::collections::HashMap::new();
            for tri in &t {
                for k in 0..3 {
                    let (a, b) = (tri[k], tri[(k + 1) % 3]);
                    *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
                }
            }
            let degenerate = |e: &(u32, u32)| (v[e.0 as usize] - v[e.1 as usize]).norm() < 1e-12;
            assert!(edges.iter().all(|(e, n)| *n == 2 || degenerate(e)));
        }
    }
}
