//! Random joint values: the one rule by which every sampler in arkad (workspaces, IK restarts,
//! calibration poses, identification states, benches, tests) draws a configuration.
//!
//! Each configuration variable is uniform over its joint's [sampling
//! range](JointLimits::sampling_range): the position limits where the joint has both, and a
//! span of `2w` where a limit is missing — `[−w, w]` with neither, `[lower, lower + 2w]` or
//! `[upper − 2w, upper]` with one — where `w` is π rad for a revolute joint (one turn) and 1 m
//! for a prismatic one (a metre either way: a scale of arm size, where ±π m would not be).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::joint::{JointKind, JointLimits};
use super::Model;
use crate::error::{check_len, Result};

/// Half the span sampled for a joint without limits: one turn for a revolute joint, ±1 m for
/// a prismatic one.
fn unlimited_half_span(kind: JointKind) -> f64 {
    match kind {
        JointKind::Revolute => std::f64::consts::PI,
        JointKind::Prismatic => 1.0,
    }
}

impl JointLimits {
    /// The interval `[a, b]` a joint of this `kind` is sampled over (module docs of
    /// `sampling.rs`): the position limits when both are finite, otherwise a
    /// span of 2π rad (revolute) or 2 m (prismatic) centred on 0 or starting at the one
    /// finite limit. A non-finite (or NaN) limit counts as missing.
    pub fn sampling_range(&self, kind: JointKind) -> [f64; 2] {
        let w = unlimited_half_span(kind);
        match (self.lower.is_finite(), self.upper.is_finite()) {
            (true, true) => [self.lower, self.upper],
            (true, false) => [self.lower, self.lower + 2.0 * w],
            (false, true) => [self.upper - 2.0 * w, self.upper],
            (false, false) => [-w, w],
        }
    }

    /// One value drawn uniformly from [`sampling_range`](Self::sampling_range) (its lower end
    /// when the range is a single point).
    pub fn sample<R: Rng + ?Sized>(&self, kind: JointKind, rng: &mut R) -> f64 {
        let [a, b] = self.sampling_range(kind);
        if a < b {
            rng.random_range(a..b)
        } else {
            a
        }
    }
}

impl Model {
    /// The interval configuration variable `index` is sampled over: the
    /// [`JointLimits::sampling_range`] of the joint it drives.
    ///
    /// # Panics
    /// If `index >= nq`.
    pub fn sampling_range(&self, index: usize) -> [f64; 2] {
        let j = self.dof_joint(index);
        j.limits.sampling_range(j.kind)
    }

    /// Draws a random configuration into `q` (length `nq`), each variable uniform over its
    /// [`sampling_range`](Self::sampling_range): within the limits, ±π for an unlimited
    /// revolute joint, ±1 m for an unlimited prismatic one. Allocates nothing; with a seeded
    /// generator (`rand_chacha::ChaCha8Rng::seed_from_u64`) the draw is the same on every
    /// platform.
    ///
    /// ```
    /// use rand::SeedableRng;
    /// let model = arkad::model::robots::builtin("puma560")?;
    /// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    /// let mut q = [0.0; 6];
    /// model.sample_configuration(&mut rng, &mut q)?;
    /// assert!(model.limit_violations(&q).is_empty());
    /// # Ok::<(), arkad::Error>(())
    /// ```
    pub fn sample_configuration<R: Rng + ?Sized>(&self, rng: &mut R, q: &mut [f64]) -> Result<()> {
        check_len("q", q.len(), self.nq())?;
        for (k, v) in q.iter_mut().enumerate() {
            let j = self.dof_joint(k);
            *v = j.limits.sample(j.kind, rng);
        }
        Ok(())
    }

    /// `count` configurations drawn as [`sample_configuration`](Self::sample_configuration)
    /// draws them, one after the other from `ChaCha8Rng::seed_from_u64(seed)`: the pools of
    /// calibration poses and benchmark states.
    pub fn random_configurations(&self, count: usize, seed: u64) -> Vec<Vec<f64>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..count)
            .map(|_| {
                (0..self.nq())
                    .map(|k| {
                        let j = self.dof_joint(k);
                        j.limits.sample(j.kind, &mut rng)
                    })
                    .collect()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn limits(lower: f64, upper: f64) -> JointLimits {
        JointLimits {
            lower,
            upper,
            ..JointLimits::default()
        }
    }

    #[test]
    fn one_rule_for_missing_limits() {
        let inf = f64::INFINITY;
        let (r, p) = (JointKind::Revolute, JointKind::Prismatic);
        assert_eq!(limits(-1.0, 2.0).sampling_range(p), [-1.0, 2.0]);
        assert_eq!(limits(-inf, inf).sampling_range(r), [-PI, PI]);
        assert_eq!(limits(-inf, inf).sampling_range(p), [-1.0, 1.0]);
        assert_eq!(limits(0.5, inf).sampling_range(p), [0.5, 2.5]);
        assert_eq!(limits(-inf, 0.5).sampling_range(r), [0.5 - 2.0 * PI, 0.5]);
        assert_eq!(limits(f64::NAN, 1.0).sampling_range(p), [-1.0, 1.0]);
    }

    #[test]
    fn a_point_range_gives_the_point() {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        assert_eq!(
            limits(0.25, 0.25).sample(JointKind::Revolute, &mut rng),
            0.25
        );
    }
}
