//! SCARA arms (RRPR): three parallel revolute axes and a prismatic joint along them. Two
//! solutions (left- and right-handed elbow).
//!
//! In product-of-exponentials form (see [`geometry`](super::geometry)), with ω the common axis
//! direction, `G = T·M⁻¹` and p4 a point of axis 4 (which joint 4 does not move):
//!
//! 1. `o4 = G·p4 = e^{ξ̂₁θ₁}e^{ξ̂₂θ₂}(p4 + d3·v3)`; rotations about axes parallel to ω keep the
//!    ω-component, so `d3 = ωᵀ(o4 − p4)/(ωᵀv3)`.
//! 2. With `y = p4 + d3·v3`, subproblem 3 about axis 2 gives θ2 from `‖e^{ξ̂₂θ₂}y − p1‖ = ‖o4 − p1‖`
//!    (the two elbows), subproblem 1 about axis 1 gives θ1.
//! 3. θ4 from the remaining rotation `R(ω₄, θ₄) = (R₁R₂)ᵀ·R_G`, by subproblem 1 on a vector ⊥ ω₄
//!    (a target tilted off the SCARA's rotation axis gets the closest angle, and its residual
//!    shows the tilt).

use nalgebra::{Point3, Vector3};

use super::geometry::{any_perpendicular, parallel, ChainGeometry, Screw};
use super::subproblems::{sp1, sp3, DEGENERACY_TOLERANCE};
use super::RawSolutions;
use crate::spatial::Transform;

/// A SCARA's screws at q = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaraSolver {
    screws: [Screw; 4],
    home_inv: Transform,
    x4: Vector3<f64>,
}

impl ScaraSolver {
    /// The solver for an RRPR chain with axes 1, 2, 4 and the prismatic direction parallel,
    /// or `None`.
    pub fn from_geometry(g: &ChainGeometry) -> Option<Self> {
        if g.kinds() != "RRPR" {
            return None;
        }
        let s: [Screw; 4] = std::array::from_fn(|i| g.screws[i]);
        let w = s[0].axis;
        if !(parallel(&w, &s[1].axis) && parallel(&w, &s[2].axis) && parallel(&w, &s[3].axis)) {
            return None;
        }
        if (s[1].point - s[0].point).cross(&w).norm() < 1e3 * DEGENERACY_TOLERANCE {
            return None;
        }
        Some(Self {
            x4: any_perpendicular(&s[3].axis),
            screws: s,
            home_inv: g.home.inverse(),
        })
    }

    pub(crate) fn solve(&self, target: &Transform, fallback: &[f64], out: &mut RawSolutions) {
        let s = &self.screws;
        let w = s[0].axis;
        let g = target * self.home_inv;
        let o4 = (g * Point3::from(s[3].point)).coords;
        let d3 = w.dot(&(o4 - s[3].point)) / w.dot(&s[2].axis);
        let y = s[3].point + s[2].axis * d3;
        let elbow = sp3(
            &s[1].axis,
            &(y - s[1].point),
            &(s[0].point - s[1].point),
            (o4 - s[0].point).norm(),
            fallback[1],
        );
        for (i, &theta2) in elbow.as_slice().iter().enumerate() {
            let y2 = (s[1].exp(theta2) * Point3::from(y)).coords;
            let (theta1, free) = match sp1(&s[0].axis, &(y2 - s[0].point), &(o4 - s[0].point)) {
                Some(t) => (t, false),
                None => (fallback[0], true),
            };
            let r12 = s[0].rotation(theta1) * s[1].rotation(theta2);
            let r4 = r12.transpose() * g.rotation;
            let theta4 = sp1(&s[3].axis, &self.x4, &(r4 * self.x4)).unwrap_or(fallback[3]);
            let label = if i == 0 { "left" } else { "right" };
            out.push(
                &[theta1, theta2, d3, theta4],
                label,
                elbow.degenerate || free,
            );
        }
    }
}
