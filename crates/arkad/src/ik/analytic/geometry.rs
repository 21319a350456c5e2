//! A serial chain in product-of-exponentials form: what the analytic solvers read the
//! geometry from.
//!
//! At q = 0 joint i has a unit axis `ω_i` through a point `p_i` (revolute) or a direction `v_i`
//! (prismatic), all in world coordinates, and the end effector sits at `M`. Then
//!
//! ```text
//! T(q) = e^{ξ̂₁q₁} ⋯ e^{ξ̂ₙqₙ} · M,   e^{ξ̂θ}·x = R(ω, θ)·(x − p) + p  (revolute),   x + θ·v  (prismatic)
//! ```
//!
//! (Brockett 1984; Murray, Li & Sastry, *A Mathematical Introduction to Robotic Manipulation*,
//! 1994, §3.2, eq. 3.12). Every arkad joint frame lies on its axis, so `ω_i` and `p_i` are the
//! axis and origin of `world_from_joint[i]` at q = 0, whatever the description (DH or URDF).
//! The structure tests of [`dispatch`](super::dispatch) (parallel, perpendicular, intersecting
//! axes) work on this form, never on names.

use nalgebra::{Rotation3, Translation3, Unit, Vector3};

use crate::kinematics::forward::forward_pass;
use crate::model::{JointKind, Model};
use crate::spatial::Transform;

/// Two directions count as parallel (or perpendicular) when the sine (cosine) of their angle
/// is below this.
pub const ANGLE_TOLERANCE: f64 = 1e-9;
/// Two lines count as intersecting when their distance is below this (m).
pub const DISTANCE_TOLERANCE: f64 = 1e-9;

/// One joint as a screw at q = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Screw {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Unit axis (revolute) or direction of travel (prismatic), world frame.
    pub axis: Vector3<f64>,
    /// A point on the axis, world frame (the joint frame's origin).
    pub point: Vector3<f64>,
}

impl Screw {
    /// The rigid motion `e^{ξ̂θ}` (Murray et al. 1994, eq. 2.36 and 2.32).
    pub fn exp(&self, theta: f64) -> Transform {
        match self.kind {
            JointKind::Revolute => {
                let r = self.rotation(theta);
                Transform::from_parts(Translation3::from(self.point - r * self.point), r)
            }
            JointKind::Prismatic => {
                Transform::from_parts(Translation3::from(self.axis * theta), Rotation3::identity())
            }
        }
    }

    /// The rotation part `R(ω, θ)` (identity for a prismatic joint).
    pub fn rotation(&self, theta: f64) -> Rotation3<f64> {
        match self.kind {
            JointKind::Revolute => {
                Rotation3::from_axis_angle(&Unit::new_unchecked(self.axis), theta)
            }
            JointKind::Prismatic => Rotation3::identity(),
        }
    }
}

/// A serial chain of n one-DOF joints in product-of-exponentials form (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainGeometry {
    /// The joints, base to tip, in q order.
    pub screws: Vec<Screw>,
    /// `world_from_ee` at q = 0.
    pub home: Transform,
    /// Position limits, in q order.
    pub lower: Vec<f64>,
    /// Position limits, in q order.
    pub upper: Vec<f64>,
}

impl ChainGeometry {
    /// The geometry of a model whose end effector is moved by every configuration variable
    /// through its own joint, in q order (joint k on the chain drives `q[k]` with multiplier 1
    /// and offset 0). `None` for trees with joints off the end-effector chain, for mimic
    /// joints and for models with no joint.
    pub fn from_model(model: &Model) -> Option<Self> {
        let n = model.nq();
        let chain = model.chain_to_frame(model.ee_frame());
        if n == 0 || chain.len() != n || model.njoints() != n {
            return None;
        }
        for (k, &j) in chain.iter().enumerate() {
            let c = &model.joints()[j].coupling;
            if c.index != k || c.multiplier != 1.0 || c.offset != 0.0 {
                return None;
            }
        }
        let mut data = model.data();
        let zero = vec![0.0; n];
        forward_pass(model, &mut data, &zero);
        crate::kinematics::update_frames(model, &mut data);
        let screws = chain
            .iter()
            .map(|&j| {
                let joint = &model.joints()[j];
                let pose = &data.world_from_joint[j];
                Screw {
                    kind: joint.kind,
                    axis: (pose.rotation * joint.axis().as_ref()).normalize(),
                    point: pose.translation.vector,
                }
            })
            .collect();
        let (lower, upper) = model.position_limits();
        Some(Self {
            screws,
            home: data.world_from_ee,
            lower: lower.iter().copied().collect(),
            upper: upper.iter().copied().collect(),
        })
    }

    /// Number of joints.
    pub fn nq(&self) -> usize {
        self.screws.len()
    }

    /// The kinds of the joints, base to tip, as a string of `R` and `P` (`"RRPR"` for a SCARA).
    pub fn kinds(&self) -> String {
        self.screws
            .iter()
            .map(|s| match s.kind {
                JointKind::Revolute => 'R',
                JointKind::Prismatic => 'P',
            })
            .collect()
    }

    /// `T(q) = e^{ξ̂₁q₁} ⋯ e^{ξ̂ₙqₙ}·M`.
    pub fn forward(&self, q: &[f64]) -> Transform {
        self.screws
            .iter()
            .zip(q)
            .fold(Transform::identity(), |t, (s, &qi)| t * s.exp(qi))
            * self.home
    }

    /// A length scale of the chain: the largest distance between the joint points and the
    /// home end-effector position (at least 1 mm), for relative tolerances.
    pub fn scale(&self) -> f64 {
        let ee = self.home.translation.vector;
        self.screws
            .iter()
            .map(|s| (s.point - ee).norm())
            .fold(1e-3, f64::max)
    }
}

/// Whether two directions are parallel (or antiparallel).
pub fn parallel(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    a.cross(b).norm() < ANGLE_TOLERANCE
}

/// Whether two directions are perpendicular.
pub fn perpendicular(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    a.dot(b).abs() < ANGLE_TOLERANCE
}

/// The closest points of two lines `p + s·u` and `q + t·v` (unit directions); `None` when they
/// are parallel.
pub fn closest_points(
    p: &Vector3<f64>,
    u: &Vector3<f64>,
    q: &Vector3<f64>,
    v: &Vector3<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    // Minimise ‖p + s·u − q − t·v‖²: [1, −u·v; u·v, −1]·[s; t] = [−u·w; −v·w], w = p − q.
    let w = p - q;
    let b = u.dot(v);
    let det = 1.0 - b * b;
    if det < ANGLE_TOLERANCE * ANGLE_TOLERANCE {
        return None;
    }
    let (d, e) = (u.dot(&w), v.dot(&w));
    let s = (b * e - d) / det;
    let t = (e - b * d) / det;
    Some((p + u * s, q + v * t))
}

/// The intersection of two revolute axes, if they intersect (within [`DISTANCE_TOLERANCE`]) and
/// are not parallel.
pub fn intersection(a: &Screw, b: &Screw) -> Option<Vector3<f64>> {
    let (x, y) = closest_points(&a.point, &a.axis, &b.point, &b.axis)?;
    ((x - y).norm() < DISTANCE_TOLERANCE).then(|| 0.5 * (x + y))
}

/// The distance of point `x` from the line of screw `s`.
pub fn distance_to_axis(s: &Screw, x: &Vector3<f64>) -> f64 {
    let d = x - s.point;
    (d - s.axis * s.axis.dot(&d)).norm()
}

/// A unit vector perpendicular to the unit vector `a`.
pub fn any_perpendicular(a: &Vector3<f64>) -> Vector3<f64> {
    let e = if a.x.abs() < 0.6 {
        Vector3::x()
    } else if a.y.abs() < 0.6 {
        Vector3::y()
    } else {
        Vector3::z()
    };
    (e - a * a.dot(&e)).normalize()
}
