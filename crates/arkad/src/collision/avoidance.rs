//! The collision-avoidance objective of redundancy resolution: a potential of the pair
//! distances that the null-space motion climbs (Siciliano et al. 2009, §3.5.1).
//!
//! With `d_k(q)` the distance of checked pair k and `d₀` the activation distance,
//!
//! ```text
//! w(q)  = −½ Σ_k max(0, d₀ − d_k)²                      (1)
//! ∂w/∂q =    Σ_k max(0, d₀ − d_k) · ∂d_k/∂q              (2)
//! ∂d_k/∂q = n_kᵀ (J_v,b(p_b) − J_v,a(p_a)),  n_k = (p_b − p_a)/d_k   (3)
//! ```
//!
//! (1) is the distance objective of Siciliano et al. eq. 3.58, made to act only inside an
//! activation zone, as the potential of Khatib (1986, "Real-time obstacle avoidance for
//! manipulators and mobile robots", §3.2) does; the penalty here is quadratic in the intrusion
//! `d₀ − d_k` rather than Khatib's `½η(1/d − 1/d₀)²`, so that the gradient stays bounded as a
//! pair closes in and a fixed gain k₀ suits every distance. Pairs farther apart than `d₀`
//! contribute nothing, so away from every obstacle the term leaves the motion alone; several
//! close pairs push together, the closest hardest (Maciejewski & Klein 1985, "Obstacle
//! avoidance for kinematically redundant manipulators in dynamically varying environments",
//! use the same per-point avoidance directions). (3) is the witness-point gradient of
//! [`CollisionChecker::min_distance`] (`gradient.rs`). An intersecting pair (distance 0, no
//! separating direction) contributes to w but not to the gradient.

use std::sync::Arc;

use nalgebra::{DVector, Matrix6xX};

use super::checker::{CollisionChecker, CollisionData, PairDistance};
use crate::error::{check_len, Error, Result};
use crate::kinematics::point_jacobian;
use crate::model::Model;

/// Default activation distance d₀ (m): pairs closer than 5 cm are pushed apart.
pub const DEFAULT_ACTIVATION_DISTANCE: f64 = 0.05;

/// The collision-avoidance objective (1) of the module documentation for one checker: the
/// checker (shared, so that the objective can sit in settings that are cloned) and the
/// activation distance.
#[derive(Clone)]
pub struct CollisionAvoidance {
    checker: Arc<CollisionChecker>,
    activation: f64,
}

impl std::fmt::Debug for CollisionAvoidance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionAvoidance")
            .field("pairs", &self.checker.pair_count())
            .field("activation", &self.activation)
            .finish()
    }
}

/// Two objectives are equal when they share the checker and the activation distance.
impl PartialEq for CollisionAvoidance {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.checker, &other.checker) && self.activation == other.activation
    }
}

impl CollisionAvoidance {
    /// The objective of `checker`'s pairs with activation distance `activation` (m, positive
    /// and finite, else an error).
    pub fn new(checker: impl Into<Arc<CollisionChecker>>, activation: f64) -> Result<Self> {
        if !(activation.is_finite() && activation > 0.0) {
            return Err(Error::invalid(
                "activation distance",
                format!("must be positive and finite, got {activation}"),
            ));
        }
        Ok(Self {
            checker: checker.into(),
            activation,
        })
    }

    /// The checker.
    pub fn checker(&self) -> &CollisionChecker {
        &self.checker
    }

    /// The activation distance d₀ (m).
    pub fn activation(&self) -> f64 {
        self.activation
    }

    /// Checks that the checker was built for a model with `model`'s joints.
    pub fn validate(&self, model: &Model) -> Result<()> {
        let theirs = self.checker.model();
        if theirs.nq() != model.nq() || theirs.dof_names() != model.dof_names() {
            return Err(Error::invalid(
                "collision avoidance",
                format!(
                    "the collision checker was built for '{}' ({} joints), not for '{}' ({} joints)",
                    theirs.name(),
                    theirs.nq(),
                    model.name(),
                    model.nq()
                ),
            ));
        }
        Ok(())
    }

    /// The buffers of [`gradient`](Self::gradient).
    pub fn data(&self) -> AvoidanceData {
        let nq = self.checker.model().nq();
        AvoidanceData {
            collision: self.checker.data(),
            pairs: Vec::with_capacity(self.checker.pair_count()),
            jacobian_a: Matrix6xX::zeros(nq),
            jacobian_b: Matrix6xX::zeros(nq),
            min_distance: f64::INFINITY,
        }
    }

    /// The objective w(q) of (1), returned, and its gradient (2) into `out` (length nq).
    /// Allocates nothing.
    pub fn gradient(
        &self,
        d: &mut AvoidanceData,
        q: &[f64],
        out: &mut DVector<f64>,
    ) -> Result<f64> {
        let checker = &*self.checker;
        let model = checker.model();
        check_len("gradient", out.len(), model.nq())?;
        let pairs = checker.distances(&mut d.collision, q)?;
        d.pairs.clear();
        d.pairs.extend_from_slice(pairs);
        d.min_distance = d.pairs.iter().fold(f64::INFINITY, |m, p| m.min(p.distance));
        out.fill(0.0);
        let mut w = 0.0;
        for (k, p) in d.pairs.iter().enumerate() {
            let intrusion = self.activation - p.distance;
            if intrusion <= 0.0 {
                continue;
            }
            w -= 0.5 * intrusion * intrusion;
            if p.collision || p.distance <= 0.0 {
                continue;
            }
            let n = (p.point_b - p.point_a) / p.distance;
            let (ja, jb) = checker.pair_joints(k);
            // A link fixed in the world (or an obstacle) has no Jacobian: its columns stay 0.
            d.jacobian_a.fill(0.0);
            d.jacobian_b.fill(0.0);
            if let Some(j) = ja {
                point_jacobian(
                    model,
                    &d.collision.kinematics,
                    j,
                    &p.point_a.coords,
                    &mut d.jacobian_a,
                );
            }
            if let Some(j) = jb {
                point_jacobian(
                    model,
                    &d.collision.kinematics,
                    j,
                    &p.point_b.coords,
                    &mut d.jacobian_b,
                );
            }
            for c in 0..out.len() {
                let vb = d.jacobian_b.fixed_view::<3, 1>(0, c);
                let va = d.jacobian_a.fixed_view::<3, 1>(0, c);
                out[c] += intrusion * n.dot(&(vb - va));
            }
        }
        Ok(w)
    }
}

/// The buffers of [`CollisionAvoidance::gradient`], made by [`CollisionAvoidance::data`];
/// one per thread.
#[derive(Debug, Clone)]
pub struct AvoidanceData {
    /// The checker's buffers (its kinematics are those of the last configuration).
    pub collision: CollisionData,
    pairs: Vec<PairDistance>,
    jacobian_a: Matrix6xX<f64>,
    jacobian_b: Matrix6xX<f64>,
    min_distance: f64,
}

impl AvoidanceData {
    /// The smallest pair distance at the configuration of the last gradient (m; infinite
    /// before the first or with no pairs).
    pub fn min_distance(&self) -> f64 {
        self.min_distance
    }
}
