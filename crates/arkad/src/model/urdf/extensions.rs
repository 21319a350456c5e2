//! The `arkad:` elements (namespace [`ARKAD_NAMESPACE`](super::ARKAD_NAMESPACE)): what plain
//! URDF cannot express. Inside a `<joint>`: `<arkad:limit>`, `<arkad:drive>`,
//! `<arkad:joint_frame>` and `<arkad:coupling>`; inside `<robot>`: `<arkad:tool>`,
//! `<arkad:gravity>` and `<arkad:payload>` (`<arkad:end_effector>` is resolved with the
//! frames, in `tree.rs`).

use nalgebra::Vector3;

use super::numbers::Infinite;
use super::read::{Parser, XmlNode};
use crate::error::Result;
use crate::model::{Drive, JointLimits, DEFAULT_GRAVITY};
use crate::spatial::{Inertia, Transform};

impl<'a, 'input> Parser<'a, 'input> {
    /// `<arkad:limit acceleration jerk>` of joint `node` into `limits`.
    pub(super) fn arkad_limit(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        limits: &mut JointLimits,
    ) -> Result<()> {
        if let Some(ext) = self.ext(node, "limit") {
            let get = |attr: &str| self.scalar_with(what, ext, attr, Infinite::Allowed);
            limits.acceleration = get("acceleration")?;
            limits.jerk = get("jerk")?;
        }
        Ok(())
    }

    /// `<arkad:drive motor_inertia gear_ratio viscous coulomb_pos coulomb_neg>` of joint
    /// `node` (defaults 0, 1, 0, 0, 0); the motor inertia may not be negative.
    pub(super) fn drive(&self, what: &str, node: XmlNode<'a, 'input>) -> Result<Option<Drive>> {
        let Some(d) = self.ext(node, "drive") else {
            return Ok(None);
        };
        let drive = Drive {
            motor_inertia: self.scalar_or(what, d, "motor_inertia", 0.0)?,
            gear_ratio: self.scalar_or(what, d, "gear_ratio", 1.0)?,
            viscous: self.scalar_or(what, d, "viscous", 0.0)?,
            coulomb: [
                self.scalar_or(what, d, "coulomb_pos", 0.0)?,
                self.scalar_or(what, d, "coulomb_neg", 0.0)?,
            ],
        };
        if drive.motor_inertia < 0.0 {
            return Err(self.err(
                d,
                format!("{what}negative motor inertia {}", drive.motor_inertia),
            ));
        }
        Ok(Some(drive))
    }

    /// `<arkad:joint_frame link>` of joint `node`: the link's name, and the element for
    /// errors when the link turns out not to exist.
    pub(super) fn joint_frame(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
    ) -> Result<Option<(&'a str, XmlNode<'a, 'input>)>> {
        match self.ext(node, "joint_frame") {
            Some(f) => Ok(Some((self.required(what, f, "link")?, f))),
            None => Ok(None),
        }
    }

    /// `<arkad:coupling multiplier offset>` of joint `node` (defaults 1 and 0).
    pub(super) fn own_coupling(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
    ) -> Result<Option<(f64, f64)>> {
        match self.ext(node, "coupling") {
            Some(c) => Ok(Some((
                self.scalar_or(what, c, "multiplier", 1.0)?,
                self.scalar_or(what, c, "offset", 0.0)?,
            ))),
            None => Ok(None),
        }
    }

    /// `<arkad:tool xyz rpy>` of `robot`, identity when absent.
    pub(super) fn tool(&self, robot: XmlNode<'a, 'input>) -> Result<Transform> {
        match self.ext(robot, "tool") {
            Some(node) => self.xyz_rpy("<arkad:tool>: ", node),
            None => Ok(Transform::identity()),
        }
    }

    /// `<arkad:gravity xyz>` of `robot`, [`DEFAULT_GRAVITY`] when absent.
    pub(super) fn gravity(&self, robot: XmlNode<'a, 'input>) -> Result<Vector3<f64>> {
        let xyz = match self.ext(robot, "gravity") {
            Some(node) => self
                .vec3("<arkad:gravity>: ", node, "xyz")?
                .unwrap_or(DEFAULT_GRAVITY),
            None => DEFAULT_GRAVITY,
        };
        Ok(Vector3::from(xyz))
    }

    /// `<arkad:payload mass xyz ixx ixy ixz iyy iyz izz>` of `robot`: centre of mass and
    /// inertia about it in tool axes.
    pub(super) fn payload(&self, robot: XmlNode<'a, 'input>) -> Result<Option<Inertia>> {
        let Some(node) = self.ext(robot, "payload") else {
            return Ok(None);
        };
        let what = "<arkad:payload>: ";
        let mass = self.mass(what, node, "mass")?;
        let com = Vector3::from(self.vec3(what, node, "xyz")?.unwrap_or([0.0; 3]));
        Ok(Some(Inertia::new(
            mass,
            com,
            self.inertia_tensor(what, node)?,
        )))
    }
}
