//! The checker: shapes and pairs fixed once per model, queries that only place and test them.

use std::ops::Range;

use nalgebra::{DVector, Matrix6xX, Point3};
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::details::{
    closest_points_support_map_support_map, intersection_test_support_map_support_map,
};
use parry3d_f64::query::{ClosestPoints, DefaultQueryDispatcher, PointQuery, QueryDispatcher};
use parry3d_f64::shape::{SharedShape, SupportMap};

use super::hull::{Hull, HullSupport};
use super::mesh_distance::{self, MeshPair, MeshTree};
use super::scene::Scene;
use super::shapes::{element_shape, to_point, to_pose, MeshMode};
use crate::error::{Error, Result};
use crate::kinematics::{forward_kinematics, update_frames};
use crate::model::{Data, Model};

/// What to build a [`CollisionChecker`] with. The default: exact meshes, no pair disabled,
/// no obstacles.
#[derive(Debug, Clone, Default)]
#[non_exhaustive]
pub struct CollisionOptions {
    /// How meshes are represented.
    pub mesh_mode: MeshMode,
    /// Link pairs never to test, in either order, beside the SRDF's `<disable_collisions>`
    /// the model carries.
    pub disabled: Vec<(String, String)>,
    /// When set, exactly these link pairs are tested (a reference's list), instead of the
    /// rule of the [module documentation](super).
    pub pairs: Option<Vec<(String, String)>>,
    /// Obstacles fixed in the world.
    pub scene: Scene,
}

impl CollisionOptions {
    /// The default options.
    pub fn new() -> Self {
        Self::default()
    }
}

/// One link (or obstacle) that has collision shapes.
#[derive(Debug, Clone)]
struct Body {
    /// The link's URDF name, or the obstacle's.
    name: String,
    /// The frame the shapes are placed in; `None` for an obstacle (placed in the world).
    frame: Option<usize>,
    /// The joint that moves it (`None`: fixed in the world).
    joint: Option<usize>,
    /// Its shapes, indices into [`CollisionChecker::shapes`].
    shapes: Range<usize>,
}

/// One shape and its pose in its body's frame (the world for an obstacle).
#[derive(Clone)]
struct PlacedShape {
    shape: SharedShape,
    /// For an exact mesh, the convex hull of its vertices: a convex solid that contains the
    /// mesh, tested first (module documentation, "How a query runs"). `None` for a convex
    /// shape, which is its own bound.
    hull: Option<Hull>,
    /// For an exact mesh, the hierarchy of its triangles that the mesh–mesh closest points
    /// walk (`mesh_distance.rs`).
    tree: Option<MeshTree>,
    frame_from_shape: Pose,
}

impl PlacedShape {
    fn new(shape: SharedShape, frame_from_shape: Pose) -> Self {
        let hull = shape.as_trimesh().and_then(|m| {
            Hull::new(m.vertices()).map(|h| h.with_incident_triangles(m.vertices(), m.indices()))
        });
        let tree = shape.as_trimesh().map(MeshTree::new);
        Self {
            shape,
            hull,
            tree,
            frame_from_shape,
        }
    }

    /// The convex shape that bounds this one, for one query: its hull, or itself when it is
    /// convex; `None` for a mesh without a 3-D hull (flat).
    fn bound(&self) -> Option<Bound<'_>> {
        match &self.hull {
            Some(hull) => Some(Bound::Hull(hull.support())),
            None => self.shape.as_support_map().map(Bound::Convex),
        }
    }

    /// `p` (shape frame, on the bound's surface) projected onto this shape's surface, and
    /// whether it lay on it to [`ON_SURFACE`]; a convex shape's bound is the shape itself,
    /// so `p` is on it. `dir` is the outward normal of a plane supporting the hull at `p`
    /// (towards the other shape), `start` a hull vertex to walk from.
    ///
    /// The cheap certificate first: the hull vertex extreme along `dir` is a corner of the
    /// hull's face (or edge) that holds `p`; where that face is made of mesh triangles, as it
    /// is where the mesh is convex, `p` lies on one of the triangles with a corner at that
    /// vertex, and testing those few settles it. Otherwise (a face bridging a concavity, or a
    /// mesh face without a corner there) the whole mesh is projected in its hierarchy.
    fn project(&self, p: Vector, dir: Vector, start: u32) -> (Vector, bool) {
        let (Some(mesh), Some(hull)) = (self.shape.as_trimesh(), &self.hull) else {
            return (p, true);
        };
        let v = hull.climb(dir, start);
        for &t in hull.incident_triangles(v) {
            let proj = mesh.triangle(t).project_local_point(p, false).point;
            if proj.distance(p) <= ON_SURFACE {
                return (proj, true);
            }
        }
        let proj = mesh.project_local_point(p, false).point;
        (proj, proj.distance(p) <= ON_SURFACE)
    }
}

/// A shape's convex bound as one support map for parry's GJK.
enum Bound<'a> {
    /// A mesh's hull, walked by hill climbing.
    Hull(HullSupport<'a>),
    /// A convex shape, its own bound.
    Convex(&'a dyn SupportMap),
}

impl Bound<'_> {
    /// Where a hull walk for `dir` should start after this query: the last support vertex
    /// (0 for a convex shape, which walks nothing).
    fn last_vertex(&self, dir: Vector) -> u32 {
        match self {
            Bound::Hull(h) => h.last_vertex(dir),
            Bound::Convex(_) => 0,
        }
    }
}

impl SupportMap for Bound<'_> {
    fn local_support_point(&self, dir: Vector) -> Vector {
        match self {
            Bound::Hull(h) => h.local_support_point(dir),
            Bound::Convex(s) => s.local_support_point(dir),
        }
    }

    fn local_support_point_toward(&self, dir: Vector) -> Vector {
        match self {
            Bound::Hull(h) => h.local_support_point_toward(dir),
            Bound::Convex(s) => s.local_support_point_toward(dir),
        }
    }
}

/// What the convex bounds of two shapes say of their distance.
enum Bounded {
    /// The shapes' distance: the bounds are apart and both witness points lie on the shapes.
    Distance(PairDistance),
    /// The bounds are apart, so the shapes are, but a witness point is off its mesh (a
    /// concave part): the exact distance is needed, and it is at most the distance of the
    /// witnesses' projections onto the meshes (two points of the meshes), given here.
    Apart(f64),
    /// The bounds meet: the shapes may or may not.
    Meet,
    /// No bound decides anything: two convex shapes (whose exact query is the bounds' own),
    /// or a mesh without a hull.
    Undecided,
}

/// How far (m) a witness point on a mesh's hull may be from the mesh for the hulls' closest
/// points to be taken as the meshes': the distance is then exact to twice this.
const ON_SURFACE: f64 = 1e-10;

/// One link pair to test: the bodies and the shape pairs between them.
#[derive(Debug, Clone)]
struct Pair {
    a: usize,
    b: usize,
}

/// The answer for one pair of [`CollisionChecker::distances`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct PairDistance {
    /// Whether the two links' shapes intersect.
    pub collision: bool,
    /// The distance between them (m); 0 when they intersect.
    pub distance: f64,
    /// The witness point on link a, world frame (m).
    pub point_a: Point3<f64>,
    /// The witness point on link b, world frame (m).
    pub point_b: Point3<f64>,
}

impl PairDistance {
    /// Shapes apart, with their closest points `pa` and `pb` in the world frame.
    fn apart(pa: Vector, pb: Vector) -> Self {
        Self {
            collision: false,
            distance: pa.distance(pb),
            point_a: to_point(pa),
            point_b: to_point(pb),
        }
    }
}

impl Default for PairDistance {
    fn default() -> Self {
        Self {
            collision: false,
            distance: f64::INFINITY,
            point_a: Point3::origin(),
            point_b: Point3::origin(),
        }
    }
}

/// Every buffer the queries of one [`CollisionChecker`] write, made by
/// [`CollisionChecker::data`]; one per thread.
#[derive(Debug, Clone)]
pub struct CollisionData {
    /// The kinematics workspace of the checker's model.
    pub kinematics: Data,
    /// World pose of every shape, after the last query.
    world: Vec<Pose>,
    /// World bounding box of every shape, after the last query.
    aabbs: Vec<Aabb>,
    /// The answer per pair of the last [`CollisionChecker::distances`].
    pub(crate) pairs: Vec<PairDistance>,
    /// The pairs found colliding by the last [`CollisionChecker::colliding_pairs`].
    colliding: Vec<usize>,
    /// Point Jacobians of the two witness points.
    pub(crate) jacobian_a: Matrix6xX<f64>,
    pub(crate) jacobian_b: Matrix6xX<f64>,
    /// ∂(min distance)/∂q of the last [`CollisionChecker::min_distance`].
    pub(crate) gradient: DVector<f64>,
}

impl std::fmt::Debug for PlacedShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PlacedShape")
            .field("shape", &self.shape.shape_type())
            .finish()
    }
}

/// The model's collision geometry and the pairs to test, built once per model.
#[derive(Debug, Clone)]
pub struct CollisionChecker {
    model: Model,
    bodies: Vec<Body>,
    shapes: Vec<PlacedShape>,
    pairs: Vec<Pair>,
    mesh_mode: MeshMode,
}

impl CollisionChecker {
    /// A checker of `model`'s collision elements and `options.scene`'s obstacles. Errors: a
    /// mesh that cannot be used (not resolved or read, no triangles), a disabled or listed pair
    /// naming a link that does not exist.
    pub fn new(model: &Model, options: &CollisionOptions) -> Result<Self> {
        let mut bodies = Vec::new();
        let mut shapes = Vec::new();
        for g in model.geometry().iter().filter(|g| !g.collisions.is_empty()) {
            let start = shapes.len();
            for (k, e) in g.collisions.iter().enumerate() {
                let (shape, frame_from_shape) =
                    element_shape(e, options.mesh_mode).map_err(|why| Error::InvalidArgument {
                        what: format!("collision element {k} of link '{}'", g.link),
                        why,
                    })?;
                shapes.push(PlacedShape::new(shape, frame_from_shape));
            }
            bodies.push(Body {
                name: g.link.clone(),
                frame: Some(g.frame),
                joint: model.frames()[g.frame].parent,
                shapes: start..shapes.len(),
            });
        }
        let n_links = bodies.len();
        for o in &options.scene.obstacles {
            let (shape, world_from_shape) =
                element_shape(&o.geometry, options.mesh_mode).map_err(|why| {
                    Error::InvalidArgument {
                        what: format!("obstacle '{}'", o.name),
                        why,
                    }
                })?;
            if bodies.iter().any(|b| b.name == o.name) {
                return Err(Error::InvalidArgument {
                    what: format!("obstacle '{}'", o.name),
                    why: "a link of the robot has that name".into(),
                });
            }
            shapes.push(PlacedShape::new(shape, world_from_shape));
            bodies.push(Body {
                name: o.name.clone(),
                frame: None,
                joint: None,
                shapes: shapes.len() - 1..shapes.len(),
            });
        }
        let pairs = select_pairs(model, &bodies, n_links, options)?;
        Ok(Self {
            model: model.clone(),
            bodies,
            shapes,
            pairs,
            mesh_mode: options.mesh_mode,
        })
    }

    /// The buffers for queries of this checker.
    pub fn data(&self) -> CollisionData {
        let nq = self.model.nq();
        let mut kinematics = self.model.data();
        kinematics.reserve_all();
        CollisionData {
            kinematics,
            world: vec![Pose::IDENTITY; self.shapes.len()],
            aabbs: vec![Aabb::new_invalid(); self.shapes.len()],
            pairs: vec![PairDistance::default(); self.pairs.len()],
            colliding: Vec::with_capacity(self.pairs.len()),
            jacobian_a: Matrix6xX::zeros(nq),
            jacobian_b: Matrix6xX::zeros(nq),
            gradient: DVector::zeros(nq),
        }
    }

    /// The model the checker was built for.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// How meshes are represented.
    pub fn mesh_mode(&self) -> MeshMode {
        self.mesh_mode
    }

    /// The number of pairs tested.
    pub fn pair_count(&self) -> usize {
        self.pairs.len()
    }

    /// The link (or obstacle) names of pair `k`, as in the URDF (a link merged into another
    /// body keeps its own name).
    pub fn pair_names(&self, k: usize) -> (&str, &str) {
        let p = &self.pairs[k];
        (&self.bodies[p.a].name, &self.bodies[p.b].name)
    }

    /// The joint moving each link of pair `k`, an index into
    /// [`Model::joints`](crate::Model::joints) (`None`: fixed in the world, or an obstacle).
    pub fn pair_joints(&self, k: usize) -> (Option<usize>, Option<usize>) {
        let p = &self.pairs[k];
        (self.bodies[p.a].joint, self.bodies[p.b].joint)
    }

    /// Places every shape at configuration `q`.
    fn place(&self, d: &mut CollisionData, q: &[f64]) -> Result<()> {
        forward_kinematics(&self.model, &mut d.kinematics, q)?;
        update_frames(&self.model, &mut d.kinematics);
        for body in &self.bodies {
            let world_from_frame = body.frame.map_or(Pose::IDENTITY, |f| {
                to_pose(&d.kinematics.world_from_frame[f])
            });
            for s in body.shapes.clone() {
                let pose = world_from_frame * self.shapes[s].frame_from_shape;
                d.world[s] = pose;
                d.aabbs[s] = self.shapes[s].shape.compute_aabb(&pose);
            }
        }
        Ok(())
    }

    /// Whether pair `k` intersects, with the shapes placed: world boxes first, then the
    /// convex bounds, then the meshes themselves only where the bounds meet.
    fn pair_intersects(&self, d: &CollisionData, k: usize) -> bool {
        let p = &self.pairs[k];
        for i in self.bodies[p.a].shapes.clone() {
            for j in self.bodies[p.b].shapes.clone() {
                if !d.aabbs[i].intersects(&d.aabbs[j]) {
                    continue;
                }
                let (si, sj) = (&self.shapes[i], &self.shapes[j]);
                let pos12 = d.world[i].inv_mul(&d.world[j]);
                let bounded = si.hull.is_some() || sj.hull.is_some();
                if bounded {
                    if let (Some(a), Some(b)) = (si.bound(), sj.bound()) {
                        if !intersection_test_support_map_support_map(&pos12, &a, &b) {
                            continue;
                        }
                    }
                }
                if self.shapes_intersect(&pos12, i, j) {
                    return true;
                }
            }
        }
        false
    }

    /// Whether shapes `i` and `j` intersect, `pos12` the pose of `j` in `i`'s frame: the
    /// shapes themselves (triangles of a mesh in its hierarchy).
    fn shapes_intersect(&self, pos12: &Pose, i: usize, j: usize) -> bool {
        DefaultQueryDispatcher
            .intersection_test(
                pos12,
                self.shapes[i].shape.as_ref(),
                self.shapes[j].shape.as_ref(),
            )
            .is_ok_and(|h| h.intersecting)
    }

    /// Whether any pair intersects at `q`; stops at the first that does. Allocates nothing.
    pub fn in_collision(&self, d: &mut CollisionData, q: &[f64]) -> Result<bool> {
        self.place(d, q)?;
        Ok((0..self.pairs.len()).any(|k| self.pair_intersects(d, k)))
    }

    /// The indices of the pairs that intersect at `q` (see [`pair_names`](Self::pair_names)).
    /// Allocates nothing.
    pub fn colliding_pairs<'a>(&self, d: &'a mut CollisionData, q: &[f64]) -> Result<&'a [usize]> {
        self.place(d, q)?;
        d.colliding.clear();
        for k in 0..self.pairs.len() {
            if self.pair_intersects(d, k) {
                d.colliding.push(k);
            }
        }
        Ok(&d.colliding)
    }

    /// Distance and world witness points of every pair at `q`, in pair order. Allocates
    /// nothing.
    pub fn distances<'a>(&self, d: &'a mut CollisionData, q: &[f64]) -> Result<&'a [PairDistance]> {
        self.place(d, q)?;
        for k in 0..self.pairs.len() {
            d.pairs[k] = self.pair_distance(d, k);
        }
        Ok(&d.pairs)
    }

    /// The closest shapes of pair `k`, with the shapes placed. Shape pairs whose world boxes
    /// are already farther apart than the best so far are skipped; each other one is
    /// answered by its convex bounds where their witness points lie on the meshes, else by
    /// the meshes themselves: where the bounds meet, an intersection test of the meshes
    /// first (a hit ends the pair), and the closest points only for meshes found apart.
    fn pair_distance(&self, d: &CollisionData, k: usize) -> PairDistance {
        let p = &self.pairs[k];
        let mut best = PairDistance::default();
        for i in self.bodies[p.a].shapes.clone() {
            for j in self.bodies[p.b].shapes.clone() {
                if aabb_distance(&d.aabbs[i], &d.aabbs[j]) >= best.distance {
                    continue;
                }
                let found = match self.bounded_distance(d, i, j) {
                    Bounded::Distance(found) => Some(found),
                    Bounded::Meet
                        if self.shapes_intersect(&d.world[i].inv_mul(&d.world[j]), i, j) =>
                    {
                        Some(self.overlap(d, i, j))
                    }
                    // The projections' distance bounds the search; the slack covers rounding
                    // where the projections are the closest points themselves.
                    Bounded::Apart(upper) => {
                        let margin = upper * (1.0 + 1e-9) + 1e-12;
                        self.exact_distance(d, i, j, margin.min(best.distance))
                    }
                    Bounded::Meet | Bounded::Undecided => {
                        self.exact_distance(d, i, j, best.distance)
                    }
                };
                match found {
                    Some(found) if found.collision => return found,
                    Some(found) if found.distance < best.distance => best = found,
                    _ => {}
                }
            }
        }
        best
    }

    /// What the convex bounds of shapes `i` and `j` say ([`Bounded`]). A mesh lies inside
    /// its hull, so the hulls' distance is a lower bound of the meshes', and two points on
    /// the meshes that far apart make it an upper bound too: then it is theirs.
    fn bounded_distance(&self, d: &CollisionData, i: usize, j: usize) -> Bounded {
        let (si, sj) = (&self.shapes[i], &self.shapes[j]);
        if si.hull.is_none() && sj.hull.is_none() {
            return Bounded::Undecided;
        }
        let (Some(a), Some(b)) = (si.bound(), sj.bound()) else {
            return Bounded::Undecided;
        };
        let pos12 = d.world[i].inv_mul(&d.world[j]);
        let (pa, pb) = match closest_points_support_map_support_map(&pos12, &a, &b, f64::MAX) {
            ClosestPoints::WithinMargin(pa, pb) => (pa, pb),
            ClosestPoints::Intersecting => return Bounded::Meet,
            // Not returned for an unbounded margin; the exact query settles it.
            ClosestPoints::Disjoint => return Bounded::Undecided,
        };
        // Each point comes in its own shape's frame; the normals of the planes supporting the
        // hulls at them point from each witness to the other.
        let dir_a = pos12 * pb - pa;
        let dir_b = pos12.rotation.inverse() * -dir_a;
        let (on_a, on_b) = (
            si.project(pa, dir_a, a.last_vertex(dir_a)),
            sj.project(pb, dir_b, b.last_vertex(dir_b)),
        );
        let ((pa, on_a), (pb, on_b)) = (on_a, on_b);
        let (pa, pb) = (d.world[i] * pa, d.world[j] * pb);
        if !(on_a && on_b) {
            return Bounded::Apart(pa.distance(pb));
        }
        Bounded::Distance(PairDistance::apart(pa, pb))
    }

    /// The answer for intersecting shapes `i` and `j`: distance 0 and both witness points at
    /// the centre of the overlap of their world boxes (module documentation).
    fn overlap(&self, d: &CollisionData, i: usize, j: usize) -> PairDistance {
        let c = to_point(
            d.aabbs[i]
                .intersection(&d.aabbs[j])
                .map_or_else(|| d.aabbs[i].center(), |o| o.center()),
        );
        PairDistance {
            collision: true,
            distance: 0.0,
            point_a: c,
            point_b: c,
        }
    }

    /// The distance of shapes `i` and `j` from the shapes themselves, when below `bound`
    /// (`None` beyond it).
    fn exact_distance(
        &self,
        d: &CollisionData,
        i: usize,
        j: usize,
        bound: f64,
    ) -> Option<PairDistance> {
        let pos12 = d.world[i].inv_mul(&d.world[j]);
        let (si, sj) = (&self.shapes[i], &self.shapes[j]);
        if let (Some(a), Some(b), Some(ta), Some(tb)) = (
            si.shape.as_trimesh(),
            sj.shape.as_trimesh(),
            &si.tree,
            &sj.tree,
        ) {
            return match mesh_distance::closest_points(
                (a, ta),
                (b, tb),
                &pos12,
                bound.min(f64::MAX),
            ) {
                MeshPair::Closest(pa, pb) => {
                    Some(PairDistance::apart(d.world[i] * pa, d.world[j] * pb))
                }
                MeshPair::Intersecting => Some(self.overlap(d, i, j)),
                MeshPair::Beyond => None,
            };
        }
        let points = DefaultQueryDispatcher.closest_points(
            &pos12,
            self.shapes[i].shape.as_ref(),
            self.shapes[j].shape.as_ref(),
            bound.min(f64::MAX),
        );
        match points {
            Ok(ClosestPoints::WithinMargin(pa, pb)) => {
                // Each point comes in its own shape's frame.
                Some(PairDistance::apart(d.world[i] * pa, d.world[j] * pb))
            }
            Ok(ClosestPoints::Intersecting) => Some(self.overlap(d, i, j)),
            // Farther than `bound`, or a pair of shapes parry cannot answer (none built here).
            Ok(ClosestPoints::Disjoint) | Err(_) => None,
        }
    }
}

/// The distance between two boxes (0 when they overlap): a lower bound of the distance of
/// anything inside them.
fn aabb_distance(a: &Aabb, b: &Aabb) -> f64 {
    let gap = (a.mins - b.maxs).max(b.mins - a.maxs).max(Vector::ZERO);
    gap.length()
}

/// The pairs to test: `options.pairs` when given, else every two bodies on different joints
/// minus the disabled pairs (the model's SRDF and `options.disabled`); obstacles against every
/// moving link.
fn select_pairs(
    model: &Model,
    bodies: &[Body],
    n_links: usize,
    options: &CollisionOptions,
) -> Result<Vec<Pair>> {
    let index = |name: &str, what: &str| {
        bodies
            .iter()
            .position(|b| b.name == name)
            .or_else(|| {
                // A link without collision shapes is a valid name with nothing to test.
                model.frame_index(name).ok().map(|_| usize::MAX)
            })
            .ok_or_else(|| Error::InvalidArgument {
                what: what.to_string(),
                why: format!("'{name}' is not a link of the model"),
            })
    };
    if let Some(list) = &options.pairs {
        let mut pairs = Vec::with_capacity(list.len());
        for (a, b) in list {
            let (a, b) = (index(a, "pair list")?, index(b, "pair list")?);
            if a != usize::MAX && b != usize::MAX && a != b {
                pairs.push(Pair { a, b });
            }
        }
        return Ok(pairs);
    }
    let from_srdf = srdf_disabled(model);
    let mut disabled = Vec::with_capacity(options.disabled.len() + from_srdf.len());
    for (a, b) in &options.disabled {
        disabled.push((index(a, "disabled pairs")?, index(b, "disabled pairs")?));
    }
    for (a, b) in from_srdf {
        disabled.push((index(a, "SRDF pairs")?, index(b, "SRDF pairs")?));
    }
    let mut pairs = Vec::new();
    for a in 0..bodies.len() {
        for b in a + 1..bodies.len() {
            let (ja, jb) = (bodies[a].joint, bodies[b].joint);
            let is_obstacle = |k: usize| k >= n_links;
            let skip = if is_obstacle(a) || is_obstacle(b) {
                // Obstacle against obstacle, or against a link fixed in the world.
                (is_obstacle(a) && is_obstacle(b)) || (ja.is_none() && jb.is_none())
            } else {
                ja == jb
            };
            let off = disabled.contains(&(a, b)) || disabled.contains(&(b, a));
            if !skip && !off {
                pairs.push(Pair { a, b });
            }
        }
    }
    Ok(pairs)
}

/// The SRDF's `<disable_collisions>` pairs the model carries.
#[cfg(feature = "urdf")]
fn srdf_disabled(model: &Model) -> Vec<(&str, &str)> {
    model.semantics().map_or_else(Vec::new, |s| {
        s.disabled_collisions
            .iter()
            .map(|p| (p.link1.as_str(), p.link2.as_str()))
            .collect()
    })
}

/// Without the `urdf` feature no SRDF is read, so no pair is disabled by one.
#[cfg(not(feature = "urdf"))]
fn srdf_disabled(_: &Model) -> Vec<(&str, &str)> {
    Vec::new()
}
