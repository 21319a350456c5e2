//! Joint friction: the torque each drive spends on viscous and Coulomb friction.
//!
//! Corke, *Robotics, Vision and Control* (2017), §9.1.1, as Robotics Toolbox computes it, with
//! motor-side parameters reflected through the gear ratio G:
//!
//! ```text
//! τ_f(q̇) = G²·B·q̇ + |G|·c(q̇),   c = Tc[0] for q̇ > 0,  Tc[1] for q̇ < 0,  0 at q̇ = 0
//! ```
//!
//! `Tc[1]` is already negative, so no sign function enters. The toolbox's `friction(q̇)` is
//! `−τ_f`, the torque friction exerts on the joint. For simulation the step at q̇ = 0 can be
//! smoothed ([`FrictionModel::Smooth`]): `c = Tc[0]·tanh(q̇/ε)` for q̇ ≥ 0 and
//! `c = −Tc[1]·tanh(q̇/ε)` for q̇ < 0, which is continuous, 0 at rest, and within
//! `1 − tanh(3) ≈ 0.5 %` of the exact value once `|q̇| > 3ε`.

use nalgebra::DVector;

use super::check_vector;
use crate::error::{Error, Result};
use crate::model::{Data, Drive, Model};

/// A smoothing width that suits simulation at millisecond steps (rad/s or m/s).
pub const DEFAULT_SMOOTHING: f64 = 1e-3;

/// How Coulomb friction depends on the joint velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrictionModel {
    /// No friction at all (viscous nor Coulomb).
    Off,
    /// Viscous plus the discontinuous Coulomb step (Robotics Toolbox).
    Exact,
    /// Viscous plus Coulomb blended by `tanh(q̇/epsilon)`.
    Smooth {
        /// The velocity scale of the blend (rad/s or m/s), positive.
        epsilon: f64,
    },
}

impl FrictionModel {
    /// Checks that a smoothing width is positive and finite.
    pub fn validate(&self) -> Result<()> {
        match *self {
            FrictionModel::Smooth { epsilon } if !(epsilon > 0.0 && epsilon.is_finite()) => {
                Err(Error::invalid(
                    "friction smoothing",
                    format!("epsilon must be positive and finite, got {epsilon}"),
                ))
            }
            _ => Ok(()),
        }
    }
}

/// The Coulomb level `Tc[0]` or `−Tc[1]` (both normally ≥ 0) on the side of `qd`.
#[inline]
fn coulomb_level(drive: &Drive, qd: f64) -> f64 {
    if qd >= 0.0 {
        drive.coulomb[0]
    } else {
        -drive.coulomb[1]
    }
}

/// The friction torque `τ_f` of one drive at joint velocity `qd` (joint side, N·m or N).
#[inline]
pub fn joint_friction(drive: &Drive, qd: f64, model: FrictionModel) -> f64 {
    let g = drive.gear_ratio;
    let viscous = g * g * drive.viscous * qd;
    let coulomb = match model {
        FrictionModel::Off => return 0.0,
        FrictionModel::Exact if qd > 0.0 => drive.coulomb[0],
        FrictionModel::Exact if qd < 0.0 => drive.coulomb[1],
        FrictionModel::Exact => 0.0,
        FrictionModel::Smooth { epsilon } => coulomb_level(drive, qd) * (qd / epsilon).tanh(),
    };
    viscous + g.abs() * coulomb
}

/// `∂τ_f/∂q̇` of one drive: `G²·B`, plus the slope of the smoothed Coulomb term (the exact
/// step contributes 0 away from q̇ = 0, and is taken as 0 at it).
#[inline]
pub(crate) fn joint_friction_derivative(drive: &Drive, qd: f64, model: FrictionModel) -> f64 {
    let g = drive.gear_ratio;
    match model {
        FrictionModel::Off => 0.0,
        FrictionModel::Exact => g * g * drive.viscous,
        FrictionModel::Smooth { epsilon } => {
            let t = (qd / epsilon).tanh();
            g * g * drive.viscous + g.abs() * coulomb_level(drive, qd) * (1.0 - t * t) / epsilon
        }
    }
}

/// The friction torque `τ_f(q̇)` of every configuration variable, into `data.dynamics.friction`
/// (mimic joints add `m_i·τ_f,i`). Robotics Toolbox's `friction(q̇)` is its negative.
pub fn friction_torque<'a>(
    model: &Model,
    data: &'a mut Data,
    qd: &[f64],
    friction: FrictionModel,
) -> Result<&'a DVector<f64>> {
    check_vector(model, "qd", qd)?;
    friction.validate()?;
    let d = &mut data.dynamics;
    d.friction.fill(0.0);
    for (i, j) in model.joints().iter().enumerate() {
        let (k, m) = (d.consts.index[i], d.consts.multiplier[i]);
        d.friction[k] += m * joint_friction(&j.drive, m * qd[k], friction);
    }
    super::check_result(model, "τ_f", d.friction.as_slice(), &[("qd", qd)])?;
    Ok(&d.friction)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_friction_is_zero_at_rest_and_smooth_approaches_it() {
        let drive = Drive {
            motor_inertia: 0.0,
            gear_ratio: -62.6111,
            viscous: 0.00148,
            coulomb: [0.395, -0.435],
        };
        let g = drive.gear_ratio;
        assert_eq!(joint_friction(&drive, 0.0, FrictionModel::Exact), 0.0);
        assert_eq!(
            joint_friction(&drive, 0.5, FrictionModel::Exact),
            g * g * 0.00148 * 0.5 + g.abs() * 0.395
        );
        assert_eq!(
            joint_friction(&drive, -0.5, FrictionModel::Exact),
            -g * g * 0.00148 * 0.5 - g.abs() * 0.435
        );
        let smooth = FrictionModel::Smooth { epsilon: 1e-3 };
        assert_eq!(joint_friction(&drive, 0.0, smooth), 0.0);
        for qd in [-0.5, 0.5] {
            let (a, b) = (
                joint_friction(&drive, qd, smooth),
                joint_friction(&drive, qd, FrictionModel::Exact),
            );
            assert!((a - b).abs() < 1e-12, "{a} {b}");
        }
        let h = 1e-7;
        let fd = (joint_friction(&drive, 2e-3 + h, smooth)
            - joint_friction(&drive, 2e-3 - h, smooth))
            / (2.0 * h);
        assert!((fd - joint_friction_derivative(&drive, 2e-3, smooth)).abs() < 1e-4 * fd.abs());
        assert!(FrictionModel::Smooth { epsilon: 0.0 }.validate().is_err());
    }
}
