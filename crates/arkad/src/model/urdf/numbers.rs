//! Numbers in attributes and element text, and the values built from them (vectors, origins,
//! masses, inertia tensors). Every error quotes the element and attribute as written, so the
//! message shows what to fix.

use nalgebra::Matrix3;

use super::read::{Parser, XmlNode};
use crate::error::Result;
use crate::model::dh::inertia_tensor;
use crate::spatial::{Transform, TransformExt};

/// Whether a value may be infinite: only limits may (`inf` means "no limit"); NaN never.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Infinite {
    /// `inf` and `-inf` are accepted.
    Allowed,
    /// Every value must be finite.
    Rejected,
}

impl<'a, 'input> Parser<'a, 'input> {
    /// Parses `token`, one number of `text` (the value of `attr`, or the element text when
    /// `attr` is empty).
    pub(super) fn number(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
        token: &str,
        text: &str,
        infinite: Infinite,
    ) -> Result<f64> {
        let place = if attr.is_empty() {
            format!(
                "<{}>{}</{}>",
                node.tag_name().name(),
                text.trim(),
                node.tag_name().name()
            )
        } else {
            format!("<{} {attr}=\"{text}\">", node.tag_name().name())
        };
        match token.parse::<f64>() {
            Ok(v) if v.is_finite() || (infinite == Infinite::Allowed && v.is_infinite()) => Ok(v),
            Ok(v) => Err(self.err(
                node,
                format!("{what}{place}: {v} is not allowed (values must be finite)"),
            )),
            Err(_) => Err(self.err(node, format!("{what}{place}: '{token}' is not a number"))),
        }
    }

    /// The numbers of attribute `attr`, exactly `count` of them; `None` when it is absent.
    pub(super) fn numbers(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
        count: usize,
        infinite: Infinite,
    ) -> Result<Option<Vec<f64>>> {
        let Some(text) = node.attribute(attr) else {
            return Ok(None);
        };
        let values = text
            .split_whitespace()
            .map(|t| self.number(what, node, attr, t, text, infinite))
            .collect::<Result<Vec<f64>>>()?;
        if values.len() != count {
            return Err(self.err(
                node,
                format!(
                    "{what}<{} {attr}=\"{text}\">: expected {count} number{}, got {}",
                    node.tag_name().name(),
                    if count == 1 { "" } else { "s" },
                    values.len()
                ),
            ));
        }
        Ok(Some(values))
    }

    /// One number in attribute `attr`, finite or (with [`Infinite::Allowed`]) infinite;
    /// `None` when it is absent.
    pub(super) fn scalar_with(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
        infinite: Infinite,
    ) -> Result<Option<f64>> {
        Ok(self.numbers(what, node, attr, 1, infinite)?.map(|v| v[0]))
    }

    /// One finite number in attribute `attr`; `None` when it is absent.
    pub(super) fn scalar(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
    ) -> Result<Option<f64>> {
        self.scalar_with(what, node, attr, Infinite::Rejected)
    }

    /// One finite number in attribute `attr`, `default` when it is absent.
    pub(super) fn scalar_or(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
        default: f64,
    ) -> Result<f64> {
        Ok(self.scalar(what, node, attr)?.unwrap_or(default))
    }

    /// One finite number in attribute `attr`, which must be present.
    pub(super) fn required_scalar(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
    ) -> Result<f64> {
        self.scalar(what, node, attr)?
            .ok_or_else(|| self.missing(what, node, attr))
    }

    /// Three finite numbers in attribute `attr`; `None` when it is absent.
    pub(super) fn vec3(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
        attr: &str,
    ) -> Result<Option<[f64; 3]>> {
        Ok(self
            .numbers(what, node, attr, 3, Infinite::Rejected)?
            .map(|v| [v[0], v[1], v[2]]))
    }

    /// The transform of the `xyz` and `rpy` attributes of `node` (zero when absent).
    pub(super) fn xyz_rpy(&self, what: &str, node: XmlNode<'a, 'input>) -> Result<Transform> {
        let xyz = self.vec3(what, node, "xyz")?.unwrap_or([0.0; 3]);
        let rpy = self.vec3(what, node, "rpy")?.unwrap_or([0.0; 3]);
        Ok(Transform::from_xyz_rpy(xyz, rpy))
    }

    /// The `<origin>` child of `node`, identity when absent.
    pub(super) fn origin(&self, what: &str, node: XmlNode<'a, 'input>) -> Result<Transform> {
        match self.child(node, "origin") {
            Some(o) => self.xyz_rpy(what, o),
            None => Ok(Transform::identity()),
        }
    }

    /// The six inertia entries `ixx ixy ixz iyy iyz izz` of `node`, all required.
    pub(super) fn inertia_tensor(
        &self,
        what: &str,
        node: XmlNode<'a, 'input>,
    ) -> Result<Matrix3<f64>> {
        let mut v = [0.0; 6];
        for (slot, attr) in v.iter_mut().zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]) {
            *slot = self.required_scalar(what, node, attr)?;
        }
        let [ixx, ixy, ixz, iyy, iyz, izz] = v;
        Ok(inertia_tensor(ixx, iyy, izz, ixy, iyz, ixz))
    }

    /// A mass in attribute `attr`: required, finite and not negative.
    pub(super) fn mass(&self, what: &str, node: XmlNode<'a, 'input>, attr: &str) -> Result<f64> {
        let m = self.required_scalar(what, node, attr)?;
        if m < 0.0 {
            return Err(self.err(node, format!("{what}negative mass {m}")));
        }
        Ok(m)
    }
}
