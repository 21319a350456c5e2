//! Seeded, reproducible randomness for tests.
//!
//! Use [`rng`] with a fixed seed so that a failing test fails the same way every time (and on
//! every platform: ChaCha8 is portable and its stream is fixed for a given `rand_chacha`
//! version).

use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use arkad::model::{JointKind, JointLimits, Model};

/// A deterministic generator: `ChaCha8Rng::seed_from_u64(seed)`.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Uniform sample in `[lo, hi)` (exactly `lo` if `lo == hi`).
fn uniform<R: Rng + ?Sized>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

/// The limits as the library's [`JointLimits`], with the reference files' "no limits" forms
/// (`lower >= upper`, such as the double pendulum's URDF 0/0) made infinite.
fn joint_limits(lower: f64, upper: f64) -> JointLimits {
    let (lower, upper) = if lower < upper || !(lower.is_finite() && upper.is_finite()) {
        (lower, upper)
    } else {
        (f64::NEG_INFINITY, f64::INFINITY)
    };
    JointLimits {
        lower,
        upper,
        ..JointLimits::default()
    }
}

/// The interval that [`random_in_limits`] samples for one revolute joint, given its limits:
/// the library's rule ([`JointLimits::sampling_range`]) after treating `lower >= upper` as no
/// limits.
///
/// * both finite with `lower < upper`: `[lower, upper]`;
/// * neither usable (NaN/infinite, or `lower >= upper`): `[-π, π]`;
/// * only `lower` finite: `[lower, lower + 2π]`; only `upper` finite: `[upper − 2π, upper]`.
pub fn sampling_interval(lower: f64, upper: f64) -> (f64, f64) {
    let [a, b] = joint_limits(lower, upper).sampling_range(JointKind::Revolute);
    (a, b)
}

/// A random joint vector, each component drawn by the library's rule
/// ([`JointLimits::sample`], as [`Model::sample_configuration`] draws) within the limits given
/// (see [`sampling_interval`] for infinite, absent or degenerate limits, which give [−π, π]).
///
/// # Panics
/// If `lower` and `upper` have different lengths.
pub fn random_in_limits<R: Rng + ?Sized>(
    rng: &mut R,
    lower: &[f64],
    upper: &[f64],
) -> DVector<f64> {
    assert_eq!(
        lower.len(),
        upper.len(),
        "random_in_limits: {} lower limits but {} upper limits",
        lower.len(),
        upper.len()
    );
    DVector::from_iterator(
        lower.len(),
        lower
            .iter()
            .zip(upper)
            .map(|(&l, &u)| joint_limits(l, u).sample(JointKind::Revolute, rng)),
    )
}

/// A random configuration of `model` ([`Model::sample_configuration`]: within the limits, ±π
/// for an unlimited revolute joint, ±1 m for an unlimited prismatic one).
pub fn random_configuration<R: Rng + ?Sized>(rng: &mut R, model: &Model) -> DVector<f64> {
    let mut q = DVector::zeros(model.nq());
    // A buffer of length nq never fails the length check.
    if let Err(e) = model.sample_configuration(rng, q.as_mut_slice()) {
        panic!("random_configuration: {e}");
    }
    q
}

/// A random vector of length `n`, each component uniform in `[lo, hi)`.
///
/// # Panics
/// If `lo > hi` or either bound is not finite.
pub fn random_vector<R: Rng + ?Sized>(rng: &mut R, n: usize, lo: f64, hi: f64) -> DVector<f64> {
    assert!(
        lo.is_finite() && hi.is_finite() && lo <= hi,
        "random_vector: invalid range [{lo}, {hi}]"
    );
    DVector::from_iterator(n, (0..n).map(|_| uniform(rng, lo, hi)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn rng_is_deterministic() {
        let a = random_vector(&mut rng(7), 10, -1.0, 1.0);
        let b = random_vector(&mut rng(7), 10, -1.0, 1.0);
        let c = random_vector(&mut rng(8), 10, -1.0, 1.0);
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn random_vector_in_range() {
        let mut r = rng(1);
        for _ in 0..100 {
            let v = random_vector(&mut r, 5, -2.0, 3.0);
            assert_eq!(v.len(), 5);
            assert!(v.iter().all(|&x| (-2.0..3.0).contains(&x)));
        }
        assert_eq!(
            random_vector(&mut r, 3, 1.5, 1.5),
            DVector::from_element(3, 1.5)
        );
        assert_eq!(random_vector(&mut r, 0, 0.0, 1.0).len(), 0);
    }

    #[test]
    #[should_panic(expected = "invalid range")]
    fn random_vector_rejects_reversed_range() {
        random_vector(&mut rng(1), 3, 1.0, 0.0);
    }

    #[test]
    fn random_in_limits_respects_limits() {
        let inf = f64::INFINITY;
        let lower = [-1.0, 0.3, -inf, 0.0, f64::NAN, 2.0, -inf];
        let upper = [1.0, 0.5, inf, 0.0, 1.0, inf, -1.0];
        let mut r = rng(3);
        for _ in 0..200 {
            let q = random_in_limits(&mut r, &lower, &upper);
            assert_eq!(q.len(), 7);
            assert!((-1.0..=1.0).contains(&q[0]));
            assert!((0.3..=0.5).contains(&q[1]));
            assert!((-PI..=PI).contains(&q[2]));
            assert!((-PI..=PI).contains(&q[3]), "0/0 limits mean unlimited");
            assert!(
                (1.0 - TAU..=1.0).contains(&q[4]),
                "NaN lower = no lower limit"
            );
            assert!((2.0..=2.0 + TAU).contains(&q[5]));
            assert!((-1.0 - TAU..=-1.0).contains(&q[6]));
        }
    }

    #[test]
    fn random_configuration_is_within_the_model_limits() {
        let model = arkad::model::robots::builtin("stanford").unwrap();
        let mut r = rng(4);
        for _ in 0..50 {
            let q = random_configuration(&mut r, &model);
            assert!(model.limit_violations(q.as_slice()).is_empty(), "{q}");
        }
    }

    #[test]
    #[should_panic(expected = "lower limits")]
    fn random_in_limits_length_mismatch_panics() {
        random_in_limits(&mut rng(1), &[0.0], &[1.0, 2.0]);
    }

    #[test]
    fn works_with_dyn_rng() {
        let mut r = rng(5);
        let dyn_rng: &mut dyn rand::RngCore = &mut r;
        assert_eq!(random_vector(dyn_rng, 2, 0.0, 1.0).len(), 2);
    }
}
