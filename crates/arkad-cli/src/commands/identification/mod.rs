//! Dynamic parameter identification: the excitation trajectory, then the estimate from its log.

pub mod excite;
pub mod identify;
