//! `<transmission>` elements, read only for their gear ratios, which turn a joint's
//! `<dynamics damping friction>` into the motor-side [`Drive`].

use std::collections::HashMap;

use super::joints::JointDesc;
use super::numbers::Infinite;
use super::read::{Parser, XmlNode};
use crate::error::Result;
use crate::model::Drive;

impl<'a, 'input> Parser<'a, 'input> {
    /// Gear ratios by joint name. A `<transmission>`'s `<joint>` takes its own
    /// `<mechanicalReduction>`, else the `<actuator>`'s, else one directly in the
    /// transmission; a reduction of 0 is an error.
    pub(super) fn gear_ratios(&self, robot: XmlNode<'a, 'input>) -> Result<HashMap<&'a str, f64>> {
        let mut ratios = HashMap::new();
        for tr in self.children(robot, "transmission") {
            let what = match tr.attribute("name") {
                Some(n) => format!("transmission '{n}': "),
                None => "transmission: ".to_string(),
            };
            let actuator = match self.child(tr, "actuator") {
                Some(a) => self.reduction(&what, a)?,
                None => None,
            };
            let direct = self.reduction(&what, tr)?;
            for j in self.children(tr, "joint") {
                let name = self.required(&what, j, "name")?;
                if let Some(g) = self.reduction(&what, j)?.or(actuator).or(direct) {
                    ratios.insert(name, g);
                }
            }
        }
        Ok(ratios)
    }

    /// The `<mechanicalReduction>` child of `el`, if any; it may not be 0.
    fn reduction(&self, what: &str, el: XmlNode<'a, 'input>) -> Result<Option<f64>> {
        let Some(r) = self.child(el, "mechanicalReduction") else {
            return Ok(None);
        };
        let text = r.text().unwrap_or("");
        let g = self.number(what, r, "", text.trim(), text, Infinite::Rejected)?;
        if g == 0.0 {
            return Err(self.err(r, format!("{what}a mechanical reduction of 0")));
        }
        Ok(Some(g))
    }
}

/// The motor-side drive of a joint without `<arkad:drive>`: with the gear ratio `G` of its
/// transmission (default 1), `viscous = damping/G²` and `coulomb = ±friction/|G|`, so that
/// `G²·B` and `|G|·Tc` give back the file's joint-side values.
pub(super) fn urdf_drive(desc: &JointDesc, ratios: &HashMap<&str, f64>) -> Drive {
    let g = ratios.get(desc.name).copied().unwrap_or(1.0);
    let tc = if desc.friction == 0.0 {
        0.0
    } else {
        desc.friction / g.abs()
    };
    Drive {
        motor_inertia: 0.0,
        gear_ratio: g,
        viscous: desc.damping / (g * g),
        coulomb: [tc, -tc],
    }
}
