//! The conditioning and the torques along a sampled joint trajectory: at each sample the
//! singular values of the end-effector Jacobian's task rows (smallest singular value and
//! Yoshikawa's measure; Siciliano et al. 2009, §3.9) and, for a model with dynamics, the
//! inverse-dynamics torque `τ = M(q)q̈ + C(q, q̇)q̇ + g(q) + τ_f(q̇)` by RNEA with the drive
//! terms ([`DynamicsOptions::FULL`]; Featherstone 2008, RBDA Table 5.1).

use crate::dynamics::{rnea, DynamicsOptions};
use crate::error::{check_len, Result};
use crate::kinematics::{compute_ee_jacobian, manipulability, TaskSpace};
use crate::Model;

/// Conditioning and torques per sample.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct JointProfile {
    /// The task rows analysed ([`TaskSpace::from_structure`]).
    pub task: TaskSpace,
    /// Smallest singular value of the task Jacobian per sample.
    pub sigma_min: Vec<f64>,
    /// Yoshikawa's measure per sample.
    pub manipulability: Vec<f64>,
    /// RNEA torques per sample (N·m or N), `None` when `with_torques` was false.
    pub torque: Option<Vec<Vec<f64>>>,
}

/// Evaluates the samples `(q, q̇, q̈)` (one slice per sample each); torques only when
/// `with_torques` (a model without inertia has none to give).
pub fn joint_profile(
    model: &Model,
    q: &[Vec<f64>],
    qd: &[Vec<f64>],
    qdd: &[Vec<f64>],
    with_torques: bool,
) -> Result<JointProfile> {
    check_len("velocity samples", qd.len(), q.len())?;
    check_len("acceleration samples", qdd.len(), q.len())?;
    let task = TaskSpace::from_structure(model);
    let mut data = model.data();
    let mut out = JointProfile {
        task,
        sigma_min: Vec::with_capacity(q.len()),
        manipulability: Vec::with_capacity(q.len()),
        torque: with_torques.then(|| Vec::with_capacity(q.len())),
    };
    for i in 0..q.len() {
        compute_ee_jacobian(model, &mut data, &q[i])?;
        data.jacobian.svd.compute(&data.jacobian.ee, task)?;
        let svd = &data.jacobian.svd;
        out.sigma_min
            .push(svd.singular_values().last().copied().unwrap_or(0.0));
        out.manipulability.push(manipulability(svd));
        if let Some(t) = &mut out.torque {
            let tau = rnea(
                model,
                &mut data,
                &q[i],
                &qd[i],
                &qdd[i],
                &DynamicsOptions::FULL,
            )?;
            t.push(tau.iter().copied().collect());
        }
    }
    Ok(out)
}
