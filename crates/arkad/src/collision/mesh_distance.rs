//! The closest points of two triangle meshes by a simultaneous descent of their
//! bounding-volume hierarchies, pruned by the best distance so far.
//!
//! parry answers mesh against mesh as "each triangle of one mesh against the whole other
//! mesh": a best-first walk over the first mesh's hierarchy whose every leaf runs a walk over
//! the second's, with the second mesh's whole box as the only bound. Walking the two
//! hierarchies together instead prunes a pair of subtrees as soon as their boxes are farther
//! apart than the best triangle pair found — the bounding-volume test tree of Gottschalk,
//! Lin and Manocha (1996), "OBBTree", and of Larsen et al. (1999), "Fast proximity queries
//! with swept sphere volumes", which coal uses for its distances. The boxes are axis-aligned
//! in each mesh's frame; a box of the second mesh is bounded in the first's frame by the
//! axis-aligned box of the rotated box (Ericson, *Real-Time Collision Detection*, 2005,
//! §4.2.6), a lower bound of the distance of anything inside.
//!
//! The triangle pairs are answered by the same GJK as parry's (to its tolerance), so the
//! distance is parry's; the descent visits the nearer pair of subtrees first, which finds a
//! small upper bound early. The descent is recursive, on the call stack: its depth is at most
//! the sum of the two hierarchies' depths (about 2 log₂ of the triangle count), and it
//! allocates nothing.

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::details::closest_points_support_map_support_map;
use parry3d_f64::query::ClosestPoints;
use parry3d_f64::shape::TriMesh;

/// A binary hierarchy of a mesh's triangles, one triangle per leaf, boxes in the mesh frame
/// (no node for a mesh without triangles).
#[derive(Debug, Clone)]
pub(crate) struct MeshTree {
    nodes: Vec<Node>,
}

/// One box of a [`MeshTree`].
#[derive(Debug, Clone, Copy)]
struct Node {
    center: Vector,
    half: Vector,
    /// For an inner node, the index of its first child (the second follows it); for a leaf,
    /// the triangle's index in the mesh.
    index: u32,
    leaf: bool,
}

impl MeshTree {
    /// The hierarchy of `mesh`'s triangles: each node split at the median of its triangles'
    /// centroids along the longest axis of their spread.
    pub(crate) fn new(mesh: &TriMesh) -> Self {
        let mut items: Vec<(Vector, u32)> = (0..mesh.indices().len() as u32)
            .map(|t| (mesh.triangle(t).center(), t))
            .collect();
        let mut nodes = Vec::with_capacity(2 * items.len());
        if items.is_empty() {
            return Self { nodes };
        }
        nodes.push(Node {
            center: Vector::ZERO,
            half: Vector::ZERO,
            index: 0,
            leaf: true,
        });
        build(mesh, &mut nodes, 0, &mut items);
        Self { nodes }
    }
}

/// Fills node `at` with the subtree of `items` (centroid, triangle).
fn build(mesh: &TriMesh, nodes: &mut Vec<Node>, at: usize, items: &mut [(Vector, u32)]) {
    let (mut lo, mut hi) = (Vector::splat(f64::MAX), Vector::splat(f64::MIN));
    let (mut clo, mut chi) = (lo, hi);
    for &(c, t) in items.iter() {
        let tri = mesh.triangle(t);
        for p in [tri.a, tri.b, tri.c] {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        clo = clo.min(c);
        chi = chi.max(c);
    }
    nodes[at].center = (lo + hi) / 2.0;
    nodes[at].half = (hi - lo) / 2.0;
    if items.len() == 1 {
        nodes[at].index = items[0].1;
        nodes[at].leaf = true;
        return;
    }
    let spread = chi - clo;
    let axis = if spread.x >= spread.y && spread.x >= spread.z {
        0
    } else if spread.y >= spread.z {
        1
    } else {
        2
    };
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |a, b| a.0[axis].total_cmp(&b.0[axis]));
    let first = nodes.len();
    nodes[at].index = first as u32;
    nodes[at].leaf = false;
    nodes.extend([nodes[at]; 2]);
    let (left, right) = items.split_at_mut(mid);
    build(mesh, nodes, first, left);
    build(mesh, nodes, first + 1, right);
}

/// The closest points of two meshes, or that they touch.
pub(crate) enum MeshPair {
    /// The point on a (its frame) and the point on b (its frame).
    Closest(Vector, Vector),
    /// Two triangles intersect.
    Intersecting,
    /// Nothing closer than the bound.
    Beyond,
}

/// The closest points of meshes `a` and `b` (`a_from_b` the pose of b's frame in a's) when
/// they are closer than `bound`.
pub(crate) fn closest_points(
    a: (&TriMesh, &MeshTree),
    b: (&TriMesh, &MeshTree),
    a_from_b: &Pose,
    bound: f64,
) -> MeshPair {
    if a.1.nodes.is_empty() || b.1.nodes.is_empty() {
        return MeshPair::Beyond;
    }
    let r = parry3d_f64::math::Mat3::from_quat(a_from_b.rotation);
    let mut walk = Walk {
        a,
        b,
        a_from_b,
        rotation: r,
        abs_rotation: parry3d_f64::math::Mat3::from_cols(
            r.x_axis.abs(),
            r.y_axis.abs(),
            r.z_axis.abs(),
        ),
        best: bound,
        found: None,
        intersecting: false,
    };
    let gap = walk.gap(0, 0);
    walk.visit(0, 0, gap);
    match walk.found {
        _ if walk.intersecting => MeshPair::Intersecting,
        Some((pa, pb)) => MeshPair::Closest(pa, pb),
        None => MeshPair::Beyond,
    }
}

/// The state of one descent.
struct Walk<'a> {
    a: (&'a TriMesh, &'a MeshTree),
    b: (&'a TriMesh, &'a MeshTree),
    a_from_b: &'a Pose,
    rotation: parry3d_f64::math::Mat3,
    abs_rotation: parry3d_f64::math::Mat3,
    /// The best distance so far (the bound until a pair beats it).
    best: f64,
    found: Option<(Vector, Vector)>,
    intersecting: bool,
}

impl Walk<'_> {
    /// A lower bound of the distance between node `i` of a and node `j` of b: the gap between
    /// a's box and the box, in a's frame, around b's rotated box.
    fn gap(&self, i: usize, j: usize) -> f64 {
        let (na, nb) = (&self.a.1.nodes[i], &self.b.1.nodes[j]);
        let center = self.rotation * nb.center + self.a_from_b.translation;
        let half = self.abs_rotation * nb.half;
        let gap = ((center - na.center).abs() - (half + na.half)).max(Vector::ZERO);
        gap.length()
    }

    /// Descends into nodes `i` of a and `j` of b, whose gap is `gap`.
    fn visit(&mut self, i: usize, j: usize, gap: f64) {
        if self.intersecting || gap >= self.best {
            return;
        }
        let (na, nb) = (self.a.1.nodes[i], self.b.1.nodes[j]);
        if na.leaf && nb.leaf {
            self.triangles(na.index, nb.index);
            return;
        }
        // Split the larger box (or the one that is not a leaf).
        let split_a = !na.leaf && (nb.leaf || na.half.length_squared() >= nb.half.length_squared());
        let (first, second) = if split_a {
            let c = na.index as usize;
            ((c, j), (c + 1, j))
        } else {
            let c = nb.index as usize;
            ((i, c), (i, c + 1))
        };
        let (g1, g2) = (self.gap(first.0, first.1), self.gap(second.0, second.1));
        if g1 <= g2 {
            self.visit(first.0, first.1, g1);
            self.visit(second.0, second.1, g2);
        } else {
            self.visit(second.0, second.1, g2);
            self.visit(first.0, first.1, g1);
        }
    }

    /// Triangle `s` of a against triangle `t` of b.
    fn triangles(&mut self, s: u32, t: u32) {
        let (ta, tb) = (self.a.0.triangle(s), self.b.0.triangle(t));
        match closest_points_support_map_support_map(self.a_from_b, &ta, &tb, self.best) {
            ClosestPoints::WithinMargin(pa, pb) => {
                let distance = pa.distance(*self.a_from_b * pb);
                if distance < self.best {
                    self.best = distance;
                    self.found = Some((pa, pb));
                }
            }
            ClosestPoints::Intersecting => self.intersecting = true,
            ClosestPoints::Disjoint => {}
        }
    }
}
