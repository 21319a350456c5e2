//! The minimum distance over all pairs and its gradient with respect to q.
//!
//! With witness points p_a on link a and p_b on link b and d = ‖p_b − p_a‖, moving the joints
//! moves each point with its body, ṗ = J_v(p) q̇ (the linear rows of the point Jacobian), and
//! the witness points slide along the surfaces only tangentially to the separating direction
//! n = (p_b − p_a)/d, so that ∂d/∂q = nᵀ (J_v,b(p_b) − J_v,a(p_a)) (Khatib 1986, "Real-time
//! obstacle avoidance for manipulators and mobile robots", §4; the distance gradient of
//! Siciliano et al. 2009, §3.5.4). The gradient is exact where the closest features are
//! unique and smooth (away from ties between pairs and from intersection).

use nalgebra::DVector;

use super::checker::{CollisionChecker, CollisionData};
use crate::error::Result;
use crate::kinematics::point_jacobian;

/// The minimum distance of [`CollisionChecker::min_distance`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct MinDistance<'a> {
    /// The smallest pair distance (m); 0 when a pair intersects; infinite with no pairs.
    pub distance: f64,
    /// The pair it belongs to (`None` with no pairs).
    pub pair: Option<usize>,
    /// ∂distance/∂q (m/rad or m/m), length nq; zero when a pair intersects (no direction to
    /// separate along) or when no pair moves.
    pub gradient: &'a DVector<f64>,
}

impl CollisionChecker {
    /// The smallest distance over all pairs at `q`, the pair, and the distance's gradient
    /// with respect to q from the witness-point Jacobians (module documentation). Also fills
    /// what [`distances`](Self::distances) does. Allocates nothing.
    pub fn min_distance<'a>(&self, d: &'a mut CollisionData, q: &[f64]) -> Result<MinDistance<'a>> {
        self.distances(d, q)?;
        let pair =
            (0..d.pairs.len()).min_by(|&i, &j| d.pairs[i].distance.total_cmp(&d.pairs[j].distance));
        d.gradient.fill(0.0);
        let distance = pair.map_or(f64::INFINITY, |k| d.pairs[k].distance);
        if let Some(k) = pair.filter(|&k| !d.pairs[k].collision && d.pairs[k].distance > 0.0) {
            let p = d.pairs[k];
            let n = (p.point_b - p.point_a) / p.distance;
            let (ja, jb) = self.pair_joints(k);
            let model = self.model();
            // A point fixed in the world has no Jacobian: its columns stay zero.
            d.jacobian_a.fill(0.0);
            d.jacobian_b.fill(0.0);
            if let Some(j) = ja {
                point_jacobian(
                    model,
                    &d.kinematics,
                    j,
                    &p.point_a.coords,
                    &mut d.jacobian_a,
                );
            }
            if let Some(j) = jb {
                point_jacobian(
                    model,
                    &d.kinematics,
                    j,
                    &p.point_b.coords,
                    &mut d.jacobian_b,
                );
            }
            for c in 0..d.gradient.len() {
                let vb = d.jacobian_b.fixed_view::<3, 1>(0, c);
                let va = d.jacobian_a.fixed_view::<3, 1>(0, c);
                d.gradient[c] = n.dot(&(vb - va));
            }
        }
        Ok(MinDistance {
            distance,
            pair,
            gradient: &d.gradient,
        })
    }
}
