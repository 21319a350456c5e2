//! Planar arms: two or three revolute joints with parallel axes. Two solutions (elbow up and
//! down).
//!
//! In product-of-exponentials form (see [`geometry`](super::geometry)), with ω the common axis
//! direction: every point keeps its ω-component, so the target is first projected onto the
//! plane of motion (its out-of-plane component is not reachable and shows in the residual).
//!
//! - 2R: subproblem 3 about axis 2 gives θ2 from `‖e^{ξ̂₂θ₂}·p_ee − p1‖ = ‖c − p1‖` (p_ee the home
//!   tip, c the projected target), subproblem 1 about axis 1 gives θ1 (Siciliano et al. 2009,
//!   §2.12.1, in vector form).
//! - 3R: the target angle φ about ω (subproblem 1 on the rotation `R_T·R_Mᵀ`) fixes the pose of
//!   the last link; the point p3 of axis 3, which joint 3 does not move, is then a 2R target, and
//!   `θ3 = s3·(φ − s1·θ1 − s2·θ2)` with `s_i = ω_iᵀω = ±1`.

use nalgebra::{Point3, Rotation3, Translation3, Unit, Vector3};

use super::geometry::{any_perpendicular, parallel, ChainGeometry, Screw};
use super::subproblems::{sp1, sp3};
use super::RawSolutions;
use crate::model::JointKind;
use crate::spatial::Transform;

/// A planar 2R or 3R arm's screws at q = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarSolver {
    screws: Vec<Screw>,
    home: Transform,
    home_inv: Transform,
    omega: Vector3<f64>,
    x: Vector3<f64>,
}

impl PlanarSolver {
    /// The solver for a chain of two or three revolute joints with parallel axes, or `None`.
    pub fn from_geometry(g: &ChainGeometry) -> Option<Self> {
        let n = g.nq();
        if !(n == 2 || n == 3) || g.screws.iter().any(|s| s.kind != JointKind::Revolute) {
            return None;
        }
        let omega = g.screws[0].axis;
        if g.screws.iter().any(|s| !parallel(&s.axis, &omega)) {
            return None;
        }
        Some(Self {
            screws: g.screws.clone(),
            home: g.home,
            home_inv: g.home.inverse(),
            x: any_perpendicular(&omega),
            omega,
        })
    }

    /// θ1, θ2 moving the point `tip` (at q = 0) to `c` (already in its plane of motion).
    fn two_link(
        &self,
        tip: &Vector3<f64>,
        c: &Vector3<f64>,
        fallback: &[f64],
        mut push: impl FnMut(f64, f64, usize, bool),
    ) {
        let s = &self.screws;
        let elbow = sp3(
            &s[1].axis,
            &(tip - s[1].point),
            &(s[0].point - s[1].point),
            (c - s[0].point).norm(),
            fallback[1],
        );
        for (i, &theta2) in elbow.as_slice().iter().enumerate() {
            let y = (s[1].exp(theta2) * Point3::from(*tip)).coords;
            let (theta1, free) = match sp1(&s[0].axis, &(y - s[0].point), &(c - s[0].point)) {
                Some(t) => (t, false),
                None => (fallback[0], true),
            };
            push(theta1, theta2, i, elbow.degenerate || free);
        }
    }

    pub(crate) fn solve(&self, target: &Transform, fallback: &[f64], out: &mut RawSolutions) {
        let w = self.omega;
        let tip = self.home.translation.vector;
        let p = target.translation.vector;
        let c = p - w * w.dot(&(p - tip));
        let label = |i: usize| if i == 0 { "up" } else { "down" };
        if self.screws.len() == 2 {
            self.two_link(&tip, &c, fallback, |t1, t2, i, singular| {
                out.push(&[t1, t2], label(i), singular)
            });
            return;
        }
        let rel = target.rotation * self.home.rotation.transpose();
        let phi = sp1(&w, &self.x, &(rel * self.x)).unwrap_or(0.0);
        let planar = Transform::from_parts(
            Translation3::from(c),
            Rotation3::from_axis_angle(&Unit::new_unchecked(w), phi) * self.home.rotation,
        );
        let g = planar * self.home_inv;
        let p3 = (g * Point3::from(self.screws[2].point)).coords;
        let sign = |k: usize| self.screws[k].axis.dot(&w).signum();
        let (s1, s2, s3) = (sign(0), sign(1), sign(2));
        let tip3 = self.screws[2].point;
        self.two_link(&tip3, &p3, fallback, |t1, t2, i, singular| {
            let t3 = s3 * (phi - s1 * t1 - s2 * t2);
            out.push(&[t1, t2, t3], label(i), singular);
        });
    }
}
