//! UR-type arms: six revolute joints with axes 2, 3 and 4 parallel and axes 5 and 6
//! intersecting (UR3/5/10/16 and their clones), whose wrist is not spherical — so neither OPW
//! nor Pieper applies. All eight solutions in closed form.
//!
//! The derivation follows Hawkins ("Analytic inverse kinematics for the Universal Robots UR-5/
//! UR-10 arms", Georgia Tech 2013) step by step, written in product-of-exponentials form
//! (see [`geometry`](super::geometry)) so that it needs no DH table and works on the URDF as
//! given. With `G = T·M⁻¹ = e^{ξ̂₁θ₁}⋯e^{ξ̂₆θ₆}` and home axes `ω_i` through `p_i`:
//!
//! 1. `o5`, the intersection of axes 5 and 6, is moved by joints 1–4 only: `o5 = G·o5⁰`.
//!    Joints 2–4 turn about axes parallel to ω₂, so the ω₂-component of `o5 − p1` is constant,
//!    `(R₁ω₂)ᵀ(o5 − p1) = ω₂ᵀ(o5⁰ − p1)`: subproblem 4 for θ1 (shoulder left / right).
//! 2. Likewise `(R₁ω₂)ᵀ·(R_G·ω₆) = ω₂ᵀ·R(ω₅, θ5)·ω₆`: subproblem 4 for θ5 (wrist no-flip / flip).
//! 3. With `Q = R₁ᵀR_G = R(ω₂, θ2+θ3+θ4)·R₅·R₆`: `R₆·(Qᵀω₂) = R₅ᵀω₂`, subproblem 1 for θ6 (free
//!    when axis 6 is parallel to axis 2: the wrist singularity; θ6 is then taken from the
//!    seed).
//! 4. `H = e^{−ξ̂₁θ₁}·G·e^{−ξ̂₆θ₆}·e^{−ξ̂₅θ₅} = e^{ξ̂₂θ₂}e^{ξ̂₃θ₃}e^{ξ̂₄θ₄}` moves a point p4 of axis 4
//!    to `w = H·p4 = e^{ξ̂₂θ₂}e^{ξ̂₃θ₃}·p4`: subproblem 3 for θ3 (`‖e^{ξ̂₃θ₃}p4 − p2‖ = ‖w − p2‖`,
//!    elbow up / down), subproblem 1 for θ2, and θ4 from the remaining rotation.

use nalgebra::Vector3;

use super::geometry::{
    any_perpendicular, intersection, parallel, ChainGeometry, Screw, ANGLE_TOLERANCE,
};
use super::subproblems::{sp1, sp3, sp4};
use super::RawSolutions;
use crate::model::JointKind;
use crate::spatial::Transform;

/// A UR-type arm's screws at q = 0 and the points the derivation uses.
#[derive(Debug, Clone, PartialEq)]
pub struct UrSolver {
    screws: [Screw; 6],
    home_inv: Transform,
    /// Intersection of axes 5 and 6 at q = 0.
    o5: Vector3<f64>,
    /// `ω₂ᵀ(o5⁰ − p1)`.
    h1: f64,
    /// A unit vector ⊥ axis 4, for θ4.
    x4: Vector3<f64>,
}

impl UrSolver {
    /// The solver for a chain with the UR structure (module docs), or `None`.
    pub fn from_geometry(g: &ChainGeometry) -> Option<Self> {
        if g.nq() != 6 || g.screws.iter().any(|s| s.kind != JointKind::Revolute) {
            return None;
        }
        let s: [Screw; 6] = std::array::from_fn(|i| g.screws[i]);
        let w = |i: usize| s[i].axis;
        if !(parallel(&w(1), &w(2)) && parallel(&w(2), &w(3))) {
            return None;
        }
        if w(0).cross(&w(1)).norm() < 1e3 * ANGLE_TOLERANCE
            || w(4).cross(&w(1)).norm() < 1e3 * ANGLE_TOLERANCE
        {
            return None;
        }
        let o5 = intersection(&s[4], &s[5])?;
        Some(Self {
            h1: w(1).dot(&(o5 - s[0].point)),
            x4: any_perpendicular(&w(3)),
            screws: s,
            home_inv: g.home.inverse(),
            o5,
        })
    }

    pub(crate) fn solve(&self, target: &Transform, fallback: &[f64], out: &mut RawSolutions) {
        let s = &self.screws;
        let g = target * self.home_inv;
        let o5 = g * nalgebra::Point3::from(self.o5);
        let w6 = g.rotation * s[5].axis;
        let shoulder = sp4(
            &s[0].axis,
            &(o5.coords - s[0].point),
            &s[1].axis,
            self.h1,
            -fallback[0],
        );
        for (i_shoulder, &phi) in shoulder.as_slice().iter().enumerate() {
            let theta1 = -phi;
            let e1 = s[0].exp(theta1);
            let w2 = e1.rotation * s[1].axis;
            let wrist = sp4(&s[4].axis, &s[5].axis, &s[1].axis, w2.dot(&w6), fallback[4]);
            for (i_wrist, &theta5) in wrist.as_slice().iter().enumerate() {
                let r5 = s[4].rotation(theta5);
                let q = e1.rotation.transpose() * g.rotation;
                let (theta6, free6) = match sp1(
                    &s[5].axis,
                    &(q.transpose() * s[1].axis),
                    &(r5.transpose() * s[1].axis),
                ) {
                    Some(t) => (t, false),
                    None => (fallback[5], true),
                };
                let h = e1.inverse() * g * s[5].exp(-theta6) * s[4].exp(-theta5);
                let w = (h * nalgebra::Point3::from(s[3].point)).coords;
                let elbow = sp3(
                    &s[2].axis,
                    &(s[3].point - s[2].point),
                    &(s[1].point - s[2].point),
                    (w - s[1].point).norm(),
                    fallback[2],
                );
                for (i_elbow, &theta3) in elbow.as_slice().iter().enumerate() {
                    let e3 = s[2].exp(theta3);
                    let y = (e3 * nalgebra::Point3::from(s[3].point)).coords;
                    let theta2 = sp1(&s[1].axis, &(y - s[1].point), &(w - s[1].point))
                        .unwrap_or(fallback[1]);
                    let r23 = s[1].rotation(theta2) * e3.rotation;
                    let r4 = r23.transpose() * h.rotation;
                    let theta4 = sp1(&s[3].axis, &self.x4, &(r4 * self.x4)).unwrap_or(fallback[3]);
                    let singular =
                        shoulder.degenerate || wrist.degenerate || free6 || elbow.degenerate;
                    out.push(
                        &[theta1, theta2, theta3, theta4, theta5, theta6],
                        label(i_shoulder, i_elbow, i_wrist),
                        singular,
                    );
                }
            }
        }
    }
}

/// `left`/`right`: the first or second root of step 1; `up`/`down`: of step 4 (θ3); `noflip`/
/// `flip`: of step 2 (θ5).
fn label(shoulder: usize, elbow: usize, wrist: usize) -> &'static str {
    const LABELS: [&str; 8] = [
        "left-up-noflip",
        "left-up-flip",
        "left-down-noflip",
        "left-down-flip",
        "right-up-noflip",
        "right-up-flip",
        "right-down-noflip",
        "right-down-flip",
    ];
    LABELS[(shoulder.min(1) * 4 + elbow.min(1) * 2 + wrist.min(1)) % 8]
}
