//! Mechanisms of arkad's robot models at a configuration, and a planar four-bar.
//!
//! | builder | bodies | joints |
//! |---|---|---|
//! | [`serial_mechanism`] | the fixed link and one body per joint of a [`Model`] | its revolute and prismatic joints (a mimic joint counts as fixed) |
//! | [`stewart_mechanism`] | base, platform, two per leg | U-P-S or S-P-S legs |
//! | [`delta_mechanism`] | base, platform, the arms and their forearms | revolute shoulders; forearms as revolute parallelograms or as ball-jointed rod pairs |
//! | [`four_bar`] | ground, crank, coupler, rocker | four parallel revolute joints |

use nalgebra::{Rotation3, Vector3};

use super::{Mechanism, MechanismJoint, MechanismJointKind as K};
use crate::error::{Error, Result};
use crate::kinematics::forward_kinematics;
use crate::model::{JointKind, Model};
use crate::parallel::{delta_ik, DeltaRobot, StewartPlatform};
use crate::spatial::Transform;

/// The joints of a Stewart platform's legs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StewartLegs {
    /// Universal on the base, prismatic, spherical on the platform (6-UPS; arkad's model).
    Ups,
    /// Spherical at both ends (6-SPS): each leg can also spin about its own axis, an idle freedom.
    Sps,
}

/// How a delta robot's forearms are built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeltaLegs {
    /// Each forearm a parallelogram of four parallel revolute joints, hinged to the arm and to
    /// the platform about the actuator's direction (the R-R-Pa-R leg): overconstrained, the
    /// Grübler-Kutzbach count fails.
    Parallelogram,
    /// Each forearm two rods with ball joints at both ends (the IRB 360 kind): each rod spins
    /// idly about its own axis.
    BallJointRods,
}

/// The half-width of a delta forearm's parallelogram (or rod pair), as a fraction of the
/// platform radius; the mobility does not depend on it.
const DELTA_HALF_WIDTH: f64 = 0.5;

fn joint(
    name: String,
    kind: K,
    bodies: [usize; 2],
    point: Vector3<f64>,
    axes: &[Vector3<f64>],
) -> Result<MechanismJoint> {
    MechanismJoint::new(name, kind, bodies, point, axes)
}

/// The mechanism of a serial or tree model at configuration `q`: body `i + 1` is the child
/// link of joint `i`.
pub fn serial_mechanism(model: &Model, q: &[f64]) -> Result<Mechanism> {
    let mut data = model.data();
    forward_kinematics(model, &mut data, q)?;
    let mut bodies = vec!["base".to_string()];
    let mut joints = Vec::with_capacity(model.njoints());
    for (i, j) in model.joints().iter().enumerate() {
        bodies.push(format!("{} child", j.name));
        let parent = j.parent.map_or(0, |p| p + 1);
        let world_from_joint: &Transform = &data.world_from_joint[i];
        let axis = world_from_joint.rotation * j.axis().into_inner();
        let point = world_from_joint.translation.vector;
        let master = model.dof_joint(j.coupling.index).name == j.name;
        let (kind, axes) = match (master, j.kind) {
            (false, _) => (K::Fixed, vec![]),
            (true, JointKind::Revolute) => (K::Revolute, vec![axis]),
            (true, JointKind::Prismatic) => (K::Prismatic, vec![axis]),
        };
        joints.push(joint(j.name.clone(), kind, [parent, i + 1], point, &axes)?);
    }
    Mechanism::new(model.name(), bodies, joints)
}

/// The mechanism of a Stewart platform at `pose` (platform frame in the base frame).
pub fn stewart_mechanism(
    platform: &StewartPlatform,
    pose: &Transform,
    legs: StewartLegs,
) -> Result<Mechanism> {
    let tops = platform.world_platform_points(pose);
    let mut bodies = vec!["base".to_string(), "platform".to_string()];
    let mut joints = Vec::new();
    for (i, (b, p)) in platform.base_points().iter().zip(&tops).enumerate() {
        let d = p - b;
        if d.norm() < 1e-12 {
            return Err(Error::invalid("pose", format!("leg {i} has zero length")));
        }
        let d = d.normalize();
        let (cylinder, piston) = (bodies.len(), bodies.len() + 1);
        bodies.push(format!("leg {} cylinder", i + 1));
        bodies.push(format!("leg {} piston", i + 1));
        joints.push(match legs {
            StewartLegs::Ups => {
                let a1 = perpendicular(&d);
                let a2 = d.cross(&a1);
                joint(
                    format!("U{}", i + 1),
                    K::Universal,
                    [0, cylinder],
                    *b,
                    &[a1, a2],
                )?
            }
            StewartLegs::Sps => {
                joint(format!("S{}b", i + 1), K::Spherical, [0, cylinder], *b, &[])?
            }
        });
        joints.push(joint(
            format!("P{}", i + 1),
            K::Prismatic,
            [cylinder, piston],
            *b,
            &[d],
        )?);
        joints.push(joint(
            format!("S{}", i + 1),
            K::Spherical,
            [piston, 1],
            *p,
            &[],
        )?);
    }
    let name = match legs {
        StewartLegs::Ups => format!("{} (6-UPS)", platform.name()),
        StewartLegs::Sps => format!("{} (6-SPS)", platform.name()),
    };
    Mechanism::new(name, bodies, joints)
}

/// A unit vector perpendicular to `d`.
fn perpendicular(d: &Vector3<f64>) -> Vector3<f64> {
    let helper = if d.z.abs() < 0.9 {
        Vector3::z()
    } else {
        Vector3::x()
    };
    helper.cross(d).normalize()
}

/// The mechanism of a delta robot with its platform at `position` (base frame), the arms at
/// the inverse-kinematics angles. Errors: an unreachable position.
pub fn delta_mechanism(
    robot: &DeltaRobot,
    position: &Vector3<f64>,
    legs: DeltaLegs,
) -> Result<Mechanism> {
    let ik = delta_ik(robot, position)?;
    if ik.angles.iter().any(|a| !a.is_finite()) {
        return Err(Error::invalid(
            "position",
            format!("{position:?} is out of the delta's reach"),
        ));
    }
    let w = DELTA_HALF_WIDTH * robot.platform_radius().max(0.1 * robot.upper_arm());
    let mut bodies = vec!["base".to_string(), "platform".to_string()];
    let mut joints = Vec::new();
    for (i, (c, s)) in DeltaRobot::directions().iter().enumerate() {
        let n = i + 1;
        let tangent = Vector3::new(-s, *c, 0.0);
        let elbow = robot.elbow(i, ik.angles[i]);
        let wrist = robot.platform_joint(i, position);
        let arm = bodies.len();
        bodies.push(format!("arm {n}"));
        joints.push(joint(
            format!("R{n}"),
            K::Revolute,
            [0, arm],
            robot.shoulder(i),
            &[tangent],
        )?);
        let ends = |p: &Vector3<f64>| [p - tangent * w, p + tangent * w];
        let (upper, lower) = (ends(&elbow), ends(&wrist));
        match legs {
            DeltaLegs::Parallelogram => {
                let rod = wrist - elbow;
                let normal = tangent.cross(&rod).normalize();
                let (top, bottom) = (bodies.len(), bodies.len() + 3);
                let rods = [bodies.len() + 1, bodies.len() + 2];
                bodies.push(format!("arm {n} upper bar"));
                bodies.push(format!("arm {n} rod a"));
                bodies.push(format!("arm {n} rod b"));
                bodies.push(format!("arm {n} lower bar"));
                joints.push(joint(
                    format!("E{n}"),
                    K::Revolute,
                    [arm, top],
                    elbow,
                    &[tangent],
                )?);
                for (k, r) in rods.iter().enumerate() {
                    joints.push(joint(
                        format!("Pa{n}{k}u"),
                        K::Revolute,
                        [top, *r],
                        upper[k],
                        &[normal],
                    )?);
                    joints.push(joint(
                        format!("Pa{n}{k}l"),
                        K::Revolute,
                        [*r, bottom],
                        lower[k],
                        &[normal],
                    )?);
                }
                joints.push(joint(
                    format!("W{n}"),
                    K::Revolute,
                    [bottom, 1],
                    wrist,
                    &[tangent],
                )?);
            }
            DeltaLegs::BallJointRods => {
                for k in 0..2 {
                    let r = bodies.len();
                    bodies.push(format!("arm {n} rod {k}"));
                    joints.push(joint(
                        format!("S{n}{k}u"),
                        K::Spherical,
                        [arm, r],
                        upper[k],
                        &[],
                    )?);
                    joints.push(joint(
                        format!("S{n}{k}l"),
                        K::Spherical,
                        [r, 1],
                        lower[k],
                        &[],
                    )?);
                }
            }
        }
    }
    let kind = match legs {
        DeltaLegs::Parallelogram => "parallelogram forearms",
        DeltaLegs::BallJointRods => "ball-jointed rods",
    };
    Mechanism::new(format!("{} ({kind})", robot.name()), bodies, joints)
}

/// A planar crank-rocker four-bar in the x-y plane (Grashof: ground 0.4 m, crank 0.1 m,
/// coupler 0.35 m, rocker 0.3 m), the crank at 60°.
pub fn four_bar() -> Mechanism {
    let (ground, crank, coupler, rocker) = (0.4, 0.1, 0.35, 0.3);
    let a = Vector3::zeros();
    let d = Vector3::new(ground, 0.0, 0.0);
    let b = Rotation3::from_axis_angle(&Vector3::z_axis(), 60f64.to_radians())
        * Vector3::new(crank, 0.0, 0.0);
    // C on the circles |C − B| = coupler and |C − D| = rocker, the upper branch.
    let bd = d - b;
    let dist = bd.norm();
    let along = (coupler * coupler - rocker * rocker + dist * dist) / (2.0 * dist);
    let height = (coupler * coupler - along * along).sqrt();
    let c = b + bd * (along / dist) + Vector3::new(-bd.y, bd.x, 0.0) * (height / dist);
    let z = [Vector3::z()];
    let joints = [
        ("A", [0, 1], a),
        ("B", [1, 2], b),
        ("C", [2, 3], c),
        ("D", [3, 0], d),
    ]
    .map(|(name, bodies, p)| {
        MechanismJoint::new(name, K::Revolute, bodies, p, &z).expect("valid joint")
    });
    Mechanism::new(
        "four-bar",
        ["ground", "crank", "coupler", "rocker"]
            .map(String::from)
            .to_vec(),
        joints.to_vec(),
    )
    .expect("connected")
}
