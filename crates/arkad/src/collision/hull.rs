//! A mesh's convex hull with its vertex adjacency, and the hill-climbing support function
//! that walks it instead of scanning every vertex.
//!
//! GJK asks a convex shape for its support point, the vertex `p` maximising `p · d`, a few
//! times per query. parry's convex polyhedron scans all its vertices for each; a panda link's
//! hull has hundreds. On a convex polyhedron a linear function has no local maximum that is
//! not global, so walking from any vertex to a better neighbour until none is better ends at
//! a support vertex in a handful of steps — the "hill climbing" support mapping of Cameron
//! (1997), "Enhancing GJK: computing minimum and penetration distances between convex
//! polyhedra", and Ericson, *Real-Time Collision Detection* (2005), §9.5.4.
//!
//! # Same answer as the scan
//!
//! The walk moves on the order (`p · d`, then the smaller index), and stops at a vertex no
//! neighbour beats. The vertices that maximise `p · d` form a face of the hull, whose
//! vertices are connected by hull edges, so the walk ends at the maximiser of smallest index
//! wherever it starts — the vertex parry's scan returns (first strict maximum). Each dot
//! product is computed as the scan computes it, so the support points, and with them every
//! GJK iterate and result, are bit for bit those of the scan; the unit tests check it on
//! random clouds with coplanar points, from every start.
//!
//! # Where a walk starts
//!
//! GJK's successive directions turn little, so each walk starts at the previous support
//! vertex of the same query ([`HullSupport`] keeps it). A query starts at the best of the
//! six vertices extreme along ±x, ±y, ±z for its first direction. Nothing is kept between
//! queries: a query's steps, like its answer, depend on its own input only.

use std::cell::Cell;

use parry3d_f64::math::Vector;
use parry3d_f64::shape::SupportMap;

/// A convex hull's vertices and, per vertex, its neighbours along the hull's edges.
#[derive(Debug, Clone)]
pub(crate) struct Hull {
    points: Vec<Vector>,
    /// Neighbours of vertex `v`: `neighbours[first[v]..first[v + 1]]`.
    first: Vec<u32>,
    neighbours: Vec<u32>,
    /// The vertices of least and greatest x, y and z: where a query's first walk starts.
    extremes: [u32; 6],
    /// Per vertex, the triangles of the mesh the hull was built from that have a corner at
    /// that point: `incident[incident_first[v]..incident_first[v + 1]]` (empty until
    /// [`Hull::with_incident_triangles`]).
    incident_first: Vec<u32>,
    incident: Vec<u32>,
}

impl Hull {
    /// The convex hull of `points`; `None` when it is flat or degenerate (no 3-D hull).
    pub(crate) fn new(points: &[Vector]) -> Option<Self> {
        if points.len() < 4 {
            return None;
        }
        let (points, triangles) = parry3d_f64::transformation::try_convex_hull(points).ok()?;
        if points.len() < 4 || triangles.len() < 4 || !has_volume(&points, &triangles) {
            return None;
        }
        Some(Self::from_triangles(points, &triangles))
    }

    /// The hull whose surface is `triangles` over `points` (a closed convex mesh); points no
    /// triangle uses are dropped, as no walk could reach or leave them.
    fn from_triangles(all: Vec<Vector>, triangles: &[[u32; 3]]) -> Self {
        let mut index = vec![u32::MAX; all.len()];
        let mut points = Vec::with_capacity(all.len());
        for &v in triangles.iter().flatten() {
            if index[v as usize] == u32::MAX {
                index[v as usize] = points.len() as u32;
                points.push(all[v as usize]);
            }
        }
        let mut edges: Vec<(u32, u32)> = triangles
            .iter()
            .map(|t| t.map(|v| index[v as usize]))
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .flat_map(|(a, b)| [(a, b), (b, a)])
            .collect();
        edges.sort_unstable();
        edges.dedup();
        let mut first = vec![0u32; points.len() + 1];
        for &(a, _) in &edges {
            first[a as usize + 1] += 1;
        }
        for v in 0..points.len() {
            first[v + 1] += first[v];
        }
        let neighbours = edges.iter().map(|&(_, b)| b).collect();
        let extreme = |better: fn(&Vector, &Vector) -> bool| {
            (0..points.len()).fold(0, |best, v| {
                if better(&points[v], &points[best]) {
                    v
                } else {
                    best
                }
            }) as u32
        };
        let extremes = [
            extreme(|p, q| p.x < q.x),
            extreme(|p, q| p.x > q.x),
            extreme(|p, q| p.y < q.y),
            extreme(|p, q| p.y > q.y),
            extreme(|p, q| p.z < q.z),
            extreme(|p, q| p.z > q.z),
        ];
        Self {
            incident_first: vec![0; points.len() + 1],
            incident: Vec::new(),
            points,
            first,
            neighbours,
            extremes,
        }
    }

    /// This hull with, for each of its vertices, the triangles of `triangles` over `vertices`
    /// (the mesh it was built from) that have a corner exactly at it. Hull vertices are copies
    /// of mesh vertices, and a mesh read from STL repeats a vertex per triangle, so corners are
    /// matched by coordinates.
    pub(crate) fn with_incident_triangles(
        mut self,
        vertices: &[Vector],
        triangles: &[[u32; 3]],
    ) -> Self {
        let bits = |p: &Vector| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
        let mut by_point: Vec<([u64; 3], u32)> = (0..self.points.len() as u32)
            .map(|v| (bits(&self.points[v as usize]), v))
            .collect();
        by_point.sort_unstable();
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for (t, tri) in triangles.iter().enumerate() {
            for &corner in tri {
                let key = bits(&vertices[corner as usize]);
                if let Ok(k) = by_point.binary_search_by(|e| e.0.cmp(&key)) {
                    pairs.push((by_point[k].1, t as u32));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut first = vec![0u32; self.points.len() + 1];
        for &(v, _) in &pairs {
            first[v as usize + 1] += 1;
        }
        for v in 0..self.points.len() {
            first[v + 1] += first[v];
        }
        self.incident_first = first;
        self.incident = pairs.into_iter().map(|(_, t)| t).collect();
        self
    }

    /// The mesh triangles with a corner at vertex `v` ([`Hull::with_incident_triangles`]).
    pub(crate) fn incident_triangles(&self, v: u32) -> &[u32] {
        let v = v as usize;
        &self.incident[self.incident_first[v] as usize..self.incident_first[v + 1] as usize]
    }

    /// The hull's vertices.
    #[cfg(test)]
    fn points(&self) -> &[Vector] {
        &self.points
    }

    /// The support vertex for `dir`, walking from vertex `start` (module documentation).
    pub(crate) fn climb(&self, dir: Vector, start: u32) -> u32 {
        let mut best = start;
        let mut best_dot = self.points[best as usize].dot(dir);
        loop {
            let at = best as usize;
            let range = self.first[at] as usize..self.first[at + 1] as usize;
            for &n in &self.neighbours[range] {
                let dot = self.points[n as usize].dot(dir);
                if dot > best_dot || (dot == best_dot && n < best) {
                    best = n;
                    best_dot = dot;
                }
            }
            if best as usize == at {
                return best;
            }
        }
    }

    /// The best start of the six extreme vertices for `dir`: the one along the axis where
    /// `dir` is largest, on its side.
    pub(crate) fn start(&self, dir: Vector) -> u32 {
        let a = dir.abs();
        let axis = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        self.extremes[2 * axis + usize::from(dir[axis] > 0.0)]
    }

    /// A support map of this hull for one query, whose walks start where the last one ended.
    pub(crate) fn support(&self) -> HullSupport<'_> {
        HullSupport {
            hull: self,
            last: Cell::new(u32::MAX),
        }
    }
}

/// Whether the closed surface `triangles` over `points` encloses a volume: six times its
/// volume (the sum of the tetrahedra from the first point to each triangle, divergence
/// theorem) above 1e-9 of its bounding box's. A flat cloud's hull folds onto itself to none.
fn has_volume(points: &[Vector], triangles: &[[u32; 3]]) -> bool {
    let o = points[0];
    let six_volume: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| points[v as usize] - o);
            a.dot(b.cross(c))
        })
        .sum();
    let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| {
        (lo.min(*p), hi.max(*p))
    });
    let e = hi - lo;
    six_volume.abs() > 1e-9 * e.x.max(e.y).max(e.z).powi(3)
}

/// [`Hull`] as a parry support map for one GJK query: remembers the last support vertex so
/// the next walk starts there.
pub(crate) struct HullSupport<'a> {
    hull: &'a Hull,
    /// The last support vertex of this query; `u32::MAX` before the first.
    last: Cell<u32>,
}

impl HullSupport<'_> {
    /// The last support vertex of this query, where a walk for a nearby direction should
    /// start; the start for `dir` before any.
    pub(crate) fn last_vertex(&self, dir: Vector) -> u32 {
        match self.last.get() {
            u32::MAX => self.hull.start(dir),
            v => v,
        }
    }
}

impl SupportMap for HullSupport<'_> {
    fn local_support_point(&self, dir: Vector) -> Vector {
        let v = self.hull.climb(dir, self.last_vertex(dir));
        self.last.set(v);
        self.hull.points[v as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use parry3d_f64::utils::point_cloud_support_point_id;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_dir(rng: &mut ChaCha8Rng) -> Vector {
        Vector::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )
    }

    /// Every start, many directions (axis-aligned ones among them, which tie on the flat
    /// faces): the walk ends where the scan does.
    fn check_against_scan(hull: &Hull, rng: &mut ChaCha8Rng) {
        let axes = [
            Vector::X,
            Vector::Y,
            Vector::Z,
            -Vector::X,
            -Vector::Y,
            -Vector::Z,
        ];
        let dirs: Vec<Vector> = axes
            .into_iter()
            .chain((0..200).map(|_| random_dir(rng)))
            .collect();
        for dir in dirs {
            let scan = point_cloud_support_point_id(dir, hull.points()) as u32;
            for start in 0..hull.points().len() as u32 {
                assert_eq!(hull.climb(dir, start), scan, "dir {dir:?} start {start}");
            }
            let support = hull.support();
            assert_eq!(
                support.local_support_point(dir),
                hull.points()[scan as usize]
            );
        }
    }

    #[test]
    fn climbing_matches_the_scan_on_random_clouds() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..10 {
            let cloud: Vec<Vector> = (0..300).map(|_| random_dir(&mut rng)).collect();
            let hull = Hull::new(&cloud).unwrap();
            check_against_scan(&hull, &mut rng);
        }
    }

    /// A cube sampled on a grid: many coplanar vertices and exact ties.
    #[test]
    fn climbing_matches_the_scan_on_a_grid_cube() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let grid: Vec<Vector> = (0..125)
            .map(|k| Vector::new((k % 5) as f64, (k / 5 % 5) as f64, (k / 25) as f64) * 0.1)
            .collect();
        let hull = Hull::new(&grid).unwrap();
        check_against_scan(&hull, &mut rng);
    }

    #[test]
    fn flat_clouds_have_no_hull() {
        let flat: Vec<Vector> = (0..20)
            .map(|k| Vector::new(k as f64, (k * k) as f64, 0.0))
            .collect();
        assert!(Hull::new(&flat).is_none());
    }
}
