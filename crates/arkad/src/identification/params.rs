//! The dynamic parameters π and their link to a [`Model`]'s inertias and drives, both ways.
//!
//! **Order.** Per body i (the body joint i moves, in model order), the 10 inertial parameters
//!
//! ```text
//! π_i = [m, m·r_x, m·r_y, m·r_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz]
//! ```
//!
//! with `r` the centre of mass and `I` the rotational inertia **about the origin of the body
//! frame, in the body frame's axes** (`Ī = I_c + m·S(r)·S(r)ᵀ`, the parallel-axis theorem,
//! Featherstone 2008, eq. 2.63). The body frame is joint i's frame after the joint motion
//! (`data.world_from_joint[i]`): the joint axis passes through its origin. For a standard-DH
//! model that is the frame on axis i (Khalil's frame), not DH frame i, which sits on axis i+1;
//! [`model_with_parameters`] carries the inertias back into DH frames for the DH table.
//!
//! Then, per joint, the 4 joint-side drive parameters (Corke 2017, §9.1; the dynamics module's
//! friction model):
//!
//! ```text
//! δ_i = [G²·Jm, G²·B, |G|·Tc[0], |G|·Tc[1]]      names Ia, Fv, Fcp, Fcn
//! ```
//!
//! The global order is `π = [π_1, …, π_n, δ_1, …, δ_n]`; with [`ParameterSet::Rigid`] the
//! drive parameters are left out. Names carry the 1-based body or joint number: `m3`, `mx3`,
//! `Izz2`, `Ia1`, `Fcn6`.
//!
//! **Pseudo-inertia.** A link's parameters are physically consistent (a real mass
//! distribution) when `m > 0` and the 4×4 pseudo-inertia matrix
//!
//! ```text
//! J = [ Σ   h ]      Σ = ½·tr(Ī)·1 − Ī  (the second moment ∫ x·xᵀ dm),  h = m·r
//!     [ hᵀ  m ]
//! ```
//!
//! is positive semidefinite (Wensing, Kim & Slotine 2017, *Linear matrix inequalities for
//! physically consistent inertial parameter identification*, IEEE RA-L 3(1)); this implies the
//! triangle inequalities on the principal moments.

use nalgebra::{DVector, Matrix3, Matrix4, Vector3};

use crate::dynamics::{DynamicsOptions, FrictionModel};
use crate::error::{check_finite, check_len, Error, Result};
use crate::model::{Drive, Model, ModelParts};
use crate::spatial::{skew, Inertia};

/// Inertial parameters per body.
pub const LINK_PARAMETERS: usize = 10;
/// Drive parameters per joint.
pub const DRIVE_PARAMETERS: usize = 4;
/// Names of the inertial parameters of one body, in order (the body number is appended).
pub const LINK_PARAMETER_NAMES: [&str; LINK_PARAMETERS] = [
    "m", "mx", "my", "mz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz",
];
/// Names of the drive parameters of one joint, in order: reflected motor inertia `G²·Jm`,
/// viscous `G²·B`, Coulomb for q̇ > 0 `|G|·Tc[0]` and for q̇ < 0 `|G|·Tc[1]`.
pub const DRIVE_PARAMETER_NAMES: [&str; DRIVE_PARAMETERS] = ["Ia", "Fv", "Fcp", "Fcn"];

/// Which parameters π holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ParameterSet {
    /// The 10 inertial parameters per body and the 4 drive parameters per joint (default).
    #[default]
    Full,
    /// The inertial parameters only (the CLI's `--rigid`).
    Rigid,
}

impl ParameterSet {
    /// The set whose regressor reproduces RNEA under `options`: [`ParameterSet::Rigid`] when
    /// the options have neither motor inertia nor friction, else [`ParameterSet::Full`].
    pub fn for_options(options: &DynamicsOptions) -> Self {
        if options.motor_inertia || options.friction != FrictionModel::Off {
            ParameterSet::Full
        } else {
            ParameterSet::Rigid
        }
    }

    /// The dynamics options this set describes: [`DynamicsOptions::FULL`] or
    /// [`DynamicsOptions::RIGID`].
    pub fn options(self) -> DynamicsOptions {
        match self {
            ParameterSet::Full => DynamicsOptions::FULL,
            ParameterSet::Rigid => DynamicsOptions::RIGID,
        }
    }

    /// Whether the drive parameters are in the set.
    pub fn has_drives(self) -> bool {
        self == ParameterSet::Full
    }

    /// The length of π for `model`: `10·njoints`, plus `4·njoints` with drives.
    pub fn count(self, model: &Model) -> usize {
        let n = model.njoints();
        n * LINK_PARAMETERS
            + if self.has_drives() {
                n * DRIVE_PARAMETERS
            } else {
                0
            }
    }

    /// The name of every parameter, in π order (`m1`, `mx1`, …, `Izz6`, `Ia1`, …, `Fcn6`).
    pub fn names(self, model: &Model) -> Vec<String> {
        let n = model.njoints();
        let mut names: Vec<String> = (1..=n)
            .flat_map(|i| LINK_PARAMETER_NAMES.iter().map(move |p| format!("{p}{i}")))
            .collect();
        if self.has_drives() {
            names.extend(
                (1..=n).flat_map(|i| DRIVE_PARAMETER_NAMES.iter().map(move |p| format!("{p}{i}"))),
            );
        }
        names
    }
}

/// The 10 inertial parameters of a body inertia (in the body frame):
/// `[m, m·r, Ī_xx, Ī_xy, Ī_xz, Ī_yy, Ī_yz, Ī_zz]` with `Ī` about the frame origin.
pub fn link_parameters(inertia: &Inertia) -> [f64; LINK_PARAMETERS] {
    let h = inertia.com * inertia.mass;
    let i = inertia.inertia_origin();
    [
        inertia.mass,
        h.x,
        h.y,
        h.z,
        i[(0, 0)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 1)],
        i[(1, 2)],
        i[(2, 2)],
    ]
}

/// The rotational inertia about the frame origin, `Ī`, from parameters 4..10.
pub fn origin_inertia(p: &[f64]) -> Matrix3<f64> {
    Matrix3::new(p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9])
}

/// A body inertia from its 10 parameters: `r = h/m`, `I_c = Ī − m·S(r)·S(r)ᵀ`.
///
/// Errors when the mass is negative or not finite, or when it is zero while the first moment
/// is not (no mass distribution has that).
pub fn link_inertia_from_parameters(p: &[f64]) -> Result<Inertia> {
    check_len("link parameters", p.len(), LINK_PARAMETERS)?;
    check_finite("link parameters", p)?;
    let (m, h) = (p[0], Vector3::new(p[1], p[2], p[3]));
    if m < 0.0 {
        return Err(Error::invalid(
            "link parameters",
            format!("mass {m} is negative"),
        ));
    }
    if m == 0.0 {
        if h.norm() > 0.0 {
            return Err(Error::invalid(
                "link parameters",
                format!("mass 0 with a first moment {h:?}"),
            ));
        }
        return Ok(Inertia::new(0.0, Vector3::zeros(), origin_inertia(p)));
    }
    let r = h / m;
    let s = skew(&r);
    Ok(Inertia::new(
        m,
        r,
        origin_inertia(p) - m * s * s.transpose(),
    ))
}

/// The 4 joint-side drive parameters `[G²·Jm, G²·B, |G|·Tc[0], |G|·Tc[1]]`.
pub fn drive_parameters(drive: &Drive) -> [f64; DRIVE_PARAMETERS] {
    let g = drive.gear_ratio;
    [
        g * g * drive.motor_inertia,
        g * g * drive.viscous,
        g.abs() * drive.coulomb[0],
        g.abs() * drive.coulomb[1],
    ]
}

/// A drive with gear ratio `gear_ratio` whose joint-side terms are `p` (a zero ratio is
/// replaced by 1). Errors when the reflected inertia `p[0]` is negative.
pub fn drive_from_parameters(p: &[f64], gear_ratio: f64) -> Result<Drive> {
    check_len("drive parameters", p.len(), DRIVE_PARAMETERS)?;
    check_finite("drive parameters", p)?;
    if p[0] < 0.0 {
        return Err(Error::invalid(
            "drive parameters",
            format!("reflected motor inertia {} is negative", p[0]),
        ));
    }
    let g = if gear_ratio == 0.0 { 1.0 } else { gear_ratio };
    Ok(Drive {
        motor_inertia: p[0] / (g * g),
        gear_ratio: g,
        viscous: p[1] / (g * g),
        coulomb: [p[2] / g.abs(), p[3] / g.abs()],
    })
}

/// π of `model`: its body inertias (payload included, as the dynamics use them) and, for
/// [`ParameterSet::Full`], its drives.
pub fn parameters(model: &Model, set: ParameterSet) -> DVector<f64> {
    let mut pi = DVector::zeros(set.count(model));
    for (i, b) in model.body_inertias().iter().enumerate() {
        pi.rows_mut(i * LINK_PARAMETERS, LINK_PARAMETERS)
            .copy_from_slice(&link_parameters(b));
    }
    if set.has_drives() {
        let base = model.njoints() * LINK_PARAMETERS;
        for (i, j) in model.joints().iter().enumerate() {
            pi.rows_mut(base + i * DRIVE_PARAMETERS, DRIVE_PARAMETERS)
                .copy_from_slice(&drive_parameters(&j.drive));
        }
    }
    pi
}

/// A copy of `model` whose bodies (and, for [`ParameterSet::Full`], drives) have the
/// parameters `pi`; gear ratios are kept. A payload is absorbed into the end-effector body
/// (π describes the bodies as the dynamics see them), so the result has none. A DH model's
/// table is updated too (inertias carried into DH frames), so that exporting it
/// ([`to_toml_string`](crate::model::toml::to_toml_string)) writes the new parameters.
///
/// Errors when a body's parameters describe no inertia the model can hold (negative mass) or a
/// reflected motor inertia is negative.
pub fn model_with_parameters(model: &Model, set: ParameterSet, pi: &[f64]) -> Result<Model> {
    check_len("parameters", pi.len(), set.count(model))?;
    check_finite("parameters", pi)?;
    let n = model.njoints();
    let mut joints = model.joints().to_vec();
    let mut inertias = Vec::with_capacity(n);
    for (i, joint) in joints.iter_mut().enumerate() {
        let p = &pi[i * LINK_PARAMETERS..(i + 1) * LINK_PARAMETERS];
        inertias.push(link_inertia_from_parameters(p).map_err(|e| {
            Error::invalid(
                format!("parameters of body {} ({})", i + 1, joint.name),
                e.to_string(),
            )
        })?);
        if set.has_drives() {
            let k = n * LINK_PARAMETERS + i * DRIVE_PARAMETERS;
            joint.drive =
                drive_from_parameters(&pi[k..k + DRIVE_PARAMETERS], joint.drive.gear_ratio)
                    .map_err(|e| {
                        Error::invalid(
                            format!("drive of joint {} ({})", i + 1, joint.name),
                            e.to_string(),
                        )
                    })?;
        }
    }
    let dh = model.dh().cloned().map(|mut table| {
        for (i, link) in table.links.iter_mut().enumerate() {
            let body_from_dh = model.frames()[model.link_frames()[i]].joint_from_frame;
            link.inertia = inertias[i].transformed(&body_from_dh.inverse());
            link.drive = joints[i].drive;
        }
        table
    });
    Model::new(ModelParts {
        name: model.name().to_string(),
        description: model.description().to_string(),
        joints,
        link_inertias: inertias,
        frames: model.frames().to_vec(),
        link_frames: model.link_frames().to_vec(),
        gravity: *model.gravity(),
        ee_frame: model.ee_frame(),
        tool: *model.tool(),
        dh,
    })
}

/// The pseudo-inertia `J = [[½·tr(Ī)·1 − Ī, h], [hᵀ, m]]` of one body's 10 parameters
/// (Wensing et al. 2017, eq. 5); linear in the parameters.
pub fn pseudo_inertia(p: &[f64]) -> Matrix4<f64> {
    let ibar = origin_inertia(p);
    let sigma = Matrix3::identity() * (0.5 * ibar.trace()) - ibar;
    let mut j = Matrix4::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&sigma);
    for k in 0..3 {
        j[(k, 3)] = p[1 + k];
        j[(3, k)] = p[1 + k];
    }
    j[(3, 3)] = p[0];
    j
}

/// The 10 parameters of a pseudo-inertia (the inverse of [`pseudo_inertia`]):
/// `m = J₃₃`, `h = J[0..3, 3]`, `Ī = tr(Σ)·1 − Σ`.
pub fn parameters_from_pseudo_inertia(j: &Matrix4<f64>) -> [f64; LINK_PARAMETERS] {
    let sigma = j.fixed_view::<3, 3>(0, 0).into_owned();
    let i = Matrix3::identity() * sigma.trace() - sigma;
    [
        j[(3, 3)],
        j[(0, 3)],
        j[(1, 3)],
        j[(2, 3)],
        i[(0, 0)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 1)],
        i[(1, 2)],
        i[(2, 2)],
    ]
}

/// The smallest eigenvalue of a body's pseudo-inertia: non-negative (with a positive mass)
/// for a physically consistent body.
pub fn pseudo_inertia_min_eigenvalue(p: &[f64]) -> f64 {
    let j = pseudo_inertia(p);
    let j = 0.5 * (j + j.transpose());
    j.symmetric_eigenvalues().min()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_round_trip_through_a_model() {
        for name in ["puma560", "stanford", "panda", "scara"] {
            let model = crate::model::robots::builtin(name).unwrap();
            let pi = parameters(&model, ParameterSet::Full);
            let back = model_with_parameters(&model, ParameterSet::Full, pi.as_slice()).unwrap();
            let again = parameters(&back, ParameterSet::Full);
            assert!((&pi - &again).amax() < 1e-12 * (1.0 + pi.amax()), "{name}");
            // The DH table written out describes the same bodies.
            if model.dh().is_some() {
                let text = crate::model::toml::to_toml_string(&back);
                let read = crate::model::toml::from_toml_str(&text, "test").unwrap();
                let p2 = parameters(&read, ParameterSet::Full);
                assert!(
                    (&pi - &p2).amax() < 1e-9 * (1.0 + pi.amax()),
                    "{name}: {}",
                    (&pi - &p2).amax()
                );
            }
        }
    }

    #[test]
    fn pseudo_inertia_is_invertible_and_detects_a_broken_triangle() {
        let p = link_parameters(&Inertia::new(
            2.0,
            Vector3::new(0.1, -0.2, 0.3),
            Matrix3::from_diagonal(&Vector3::new(0.3, 0.2, 0.25)),
        ));
        let q = parameters_from_pseudo_inertia(&pseudo_inertia(&p));
        assert!(p.iter().zip(q.iter()).all(|(a, b)| (a - b).abs() < 1e-14));
        assert!(pseudo_inertia_min_eigenvalue(&p) > 0.0);
        // I_xx + I_yy < I_zz: no mass distribution has these moments.
        let bad = link_parameters(&Inertia::new(
            1.0,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.5)),
        ));
        assert!(pseudo_inertia_min_eigenvalue(&bad) < 0.0);
    }
}
