//! Cartesian gantries (PPP): three prismatic joints with linearly independent directions. One
//! solution: `p = p_home + d1·v1 + d2·v2 + d3·v3`, a 3 × 3 linear system (the orientation is
//! fixed; a target with another orientation shows it in the residual).

use nalgebra::{Matrix3, Vector3};

use super::geometry::ChainGeometry;
use super::RawSolutions;
use crate::spatial::Transform;

/// A gantry's travel directions.
#[derive(Debug, Clone, PartialEq)]
pub struct GantrySolver {
    inverse: Matrix3<f64>,
    home: Vector3<f64>,
}

impl GantrySolver {
    /// The solver for three prismatic joints whose directions span space (|det| ≥ 1e-6), or
    /// `None`.
    pub fn from_geometry(g: &ChainGeometry) -> Option<Self> {
        if g.kinds() != "PPP" {
            return None;
        }
        let m = Matrix3::from_columns(&[g.screws[0].axis, g.screws[1].axis, g.screws[2].axis]);
        if m.determinant().abs() < 1e-6 {
            return None;
        }
        Some(Self {
            inverse: m.try_inverse()?,
            home: g.home.translation.vector,
        })
    }

    pub(crate) fn solve(&self, target: &Transform, _fallback: &[f64], out: &mut RawSolutions) {
        let d = self.inverse * (target.translation.vector - self.home);
        out.push(d.as_slice(), "", false);
    }
}
