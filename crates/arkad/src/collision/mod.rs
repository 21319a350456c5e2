//! Collision checking: the model's collision geometry placed by direct kinematics, tested
//! pair by pair with [parry](https://parry.rs) (`parry3d-f64`), plus obstacles of a scene.
//!
//! A [`CollisionChecker`] is built once per model: it converts every `<collision>` element
//! (primitives as they are; meshes as exact triangle meshes in a bounding-volume hierarchy,
//! or their convex hulls, [`MeshMode`]) and fixes the list of pairs to test. A
//! [`CollisionData`] holds every buffer a query writes, so that queries allocate nothing.
//!
//! # Which pairs
//!
//! Pinocchio's rule (`GeometryModel::addAllCollisionPairs` then `removeCollisionPairs` with
//! the SRDF): every pair of links that do not ride on the same body — links merged into one
//! body by locking the joints between them share it, and links fixed in the world share the
//! world — minus the SRDF's `<disable_collisions>` that the model carries
//! ([`Model::semantics`](crate::Model::semantics)) and any [`CollisionOptions::disabled`]. Scene obstacles
//! are tested against every link that moves (a link fixed in the world cannot move away from
//! the table it stands on).
//!
//! # How a query runs
//!
//! Forward kinematics places every link once per configuration, and with it every shape and
//! its world bounding box. Each shape pair is then settled by the cheapest test that decides
//! it, without changing the answer:
//!
//! 1. world boxes apart: no collision; for distances, boxes farther apart than the best
//!    distance of the pair so far are skipped (a lower bound);
//! 2. convex bounds (an exact mesh's convex hull with its vertex adjacency, computed once,
//!    whose GJK support points come from hill climbing, `hull.rs`; a convex shape is its own
//!    bound): hulls apart means meshes apart. For a distance, the hulls' closest points
//!    (GJK) give a lower bound of the meshes' distance — a mesh lies inside its hull — and
//!    where both witness points lie on the meshes themselves (within 1e-10 m) they are two
//!    points of the meshes that far apart, so the distance is the meshes' and the projected
//!    points are its witnesses. Whether a witness lies on its mesh is checked first against
//!    the few mesh triangles with a corner at the hull vertex extreme along the separating
//!    direction (where the hull's face is made of mesh triangles), and only otherwise by
//!    projecting it onto the whole mesh;
//! 3. hulls that meet: the meshes' triangles are tested for intersection in their
//!    bounding-volume hierarchies first, and a hit settles the pair;
//! 4. otherwise (meshes apart, a witness in a concavity) the meshes' closest triangles, by a
//!    simultaneous descent of the two meshes' hierarchies (`mesh_distance.rs`) pruned by the
//!    best distance so far, which starts at the distance of the hull witnesses' projections.
//!
//! # What a distance means
//!
//! For a separated pair, the distance between the closest points of the two shapes, and the
//! witness points `point_a`, `point_b` in the world frame. For an intersecting pair the
//! distance is 0 and both witness points are the centre of the overlap of the two world
//! bounding boxes (coal, the reference, gives no depth for meshes either).
//!
//! Meshes in [`MeshMode::Exact`] are surfaces, as coal treats them: a part wholly inside
//! another mesh, no triangles crossing, is reported free at the distance between the
//! surfaces. This is arkad's convention for the reference file's `contained` pairs. The
//! convex hulls of [`MeshMode::ConvexHull`] are solids: there a contained part collides.

pub(crate) mod avoidance;
pub(crate) mod checker;
pub(crate) mod first_collision;
pub(crate) mod gradient;
pub(crate) mod hull;
pub(crate) mod mesh_distance;
pub(crate) mod scene;
pub(crate) mod shapes;

pub use avoidance::{AvoidanceData, CollisionAvoidance, DEFAULT_ACTIVATION_DISTANCE};
pub use checker::{CollisionChecker, CollisionData, CollisionOptions, PairDistance};
pub use first_collision::{first_collision, SampleCollision};
pub use gradient::MinDistance;
pub use scene::{Obstacle, Scene};
pub use shapes::MeshMode;
