//! Kinetic and potential energy.
//!
//! Siciliano et al. 2009, §7.1.1–7.1.2: `T = ½ Σ_i v_iᵀ·I_i·v_i` over the bodies (eq. 7.10, in
//! spatial form; it equals `½ q̇ᵀ·M·q̇`), plus `½ Σ_i G_i²·Jm_i·q̇_i²` for the rotors when motor
//! inertia is modelled; `U = −Σ_i m_i·g₀ᵀ·p_C,i` (eq. 7.24), zero with every centre of mass at
//! the world origin.

use super::rnea::forward_pass;
use super::{check_vector, DynamicsOptions};
use crate::error::Result;
use crate::kinematics::forward::forward_pass as kinematics_pass;
use crate::model::{Data, Model};

/// Kinetic and potential energy of a state (J).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub struct Energy {
    /// Kinetic energy T.
    pub kinetic: f64,
    /// Potential energy U in the gravity field.
    pub potential: f64,
}

impl Energy {
    /// The total `T + U`.
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential
    }
}

/// The kinetic energy at (q, q̇), rotors included unless `options.motor_inertia` is false.
pub fn kinetic_energy(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    options: &DynamicsOptions,
) -> Result<f64> {
    model.check_q("q", q)?;
    check_vector(model, "qd", qd)?;
    let d = &mut data.dynamics;
    d.consts.gather(qd, &mut d.joint.qd);
    forward_pass::<true, false>(model, d, q);
    let c = &d.consts;
    let mut t = 0.0;
    for i in 0..model.njoints() {
        let v = &d.body.v[i];
        t += v.dot(&c.inertia[i].mul_motion(v));
        if options.motor_inertia {
            t += c.armature[i] * d.joint.qd[i] * d.joint.qd[i];
        }
    }
    Ok(0.5 * t)
}

/// The potential energy `−Σ m_i·g₀ᵀ·p_C,i` at q. Also fills the kinematics blocks of `data`.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[f64]) -> Result<f64> {
    model.check_q("q", q)?;
    kinematics_pass(model, data, q);
    let g = model.gravity();
    Ok(model
        .body_inertias()
        .iter()
        .zip(&data.world_from_joint)
        .map(|(b, x)| -b.mass * g.dot(&x.transform_point(&b.com.into()).coords))
        .sum())
}

/// Both energies at (q, q̇).
///
/// ```
/// use arkad::dynamics::{energy, DynamicsOptions};
/// let model = arkad::model::robots::builtin("planar2r").unwrap();
/// let mut data = model.data();
/// let e = energy(&model, &mut data, &[0.0, 0.0], &[0.0, 0.0], &DynamicsOptions::FULL).unwrap();
/// assert_eq!(e.kinetic, 0.0);
/// ```
pub fn energy(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    options: &DynamicsOptions,
) -> Result<Energy> {
    Ok(Energy {
        kinetic: kinetic_energy(model, data, q, qd, options)?,
        potential: potential_energy(model, data, q)?,
    })
}
