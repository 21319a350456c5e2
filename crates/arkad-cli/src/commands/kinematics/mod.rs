//! Direct and differential kinematics at one configuration: pose, Jacobians, singularities,
//! manipulability, statics.

pub mod fk;
pub mod jacobian;
pub mod manipulability;
pub mod singularity;
pub mod statics;
