//! Kinematics: where every frame is, and how fast it moves.

pub(crate) mod analytic_jacobian;
pub(crate) mod forward;
pub(crate) mod jacobian;
pub(crate) mod manipulability;
pub(crate) mod overflow;
pub(crate) mod redundancy;
pub(crate) mod redundancy_class;
pub(crate) mod singularity;
pub(crate) mod skeleton;
pub(crate) mod statics;
pub(crate) mod task_space;

pub use analytic_jacobian::{
    analytic_jacobian, ee_analytic_jacobian, Orientation, REPRESENTATION_SINGULARITY_TOLERANCE,
};
pub use forward::{ee_pose, forward_kinematics, update_frames};
pub use jacobian::{
    body_velocities, com_jacobian, compute_ee_jacobian, compute_ee_jacobian_dot, ee_jacobian,
    ee_jacobian_dot, frame_jacobian, frame_jacobian_dot, link_com_jacobian, point_jacobian,
    point_jacobian_dot, JacobianData, JacobianExt, ReferenceFrame,
};
pub use jacobian::{twist, RowsView, RowsViewMut};
pub use manipulability::{
    analyze_manipulability, condition_number, ee_manipulability, isotropy, manipulability,
    plane_ellipses, sub_ellipsoids, Ellipsoid, EllipsoidPair, ManipulabilityReport, PlaneEllipse,
};
pub use redundancy::CLOSED_FORM_TOLERANCE;
pub use redundancy::{
    damped_least_squares, joint_limit_gradient, joint_velocities, manipulability_gradient,
    null_space_motion, null_space_projector, obstacle_gradient, pseudo_inverse,
    right_pseudo_inverse, weighted_pseudo_inverse, DampedSolution, DampingSettings,
    ObstacleDistance, VelocitySolution,
};
pub use redundancy_class::{redundancy_class, redundancy_in, Redundancy, RedundancyClass};
pub use singularity::{
    analyze_singularity, planar_determinant, planar_singular_configurations, task_determinant,
    LostDirection, SingularityKind, SingularityReport, SingularitySettings, WristPartition,
};
pub use singularity::{ALIGNMENT_TOLERANCE, CURVATURE_TOLERANCE};
pub use skeleton::{skeleton, world_joint_axes, Segment, WorldJointAxis, SKELETON_MERGE_DISTANCE};
pub use statics::{
    ee_joint_torques, frame_joint_torques, joint_torques, wrench_from_torques, WrenchEstimate,
};
pub use task_space::ROW_NAMES;
pub use task_space::{TaskSpace, TaskSvd, RANK_TOLERANCE};
