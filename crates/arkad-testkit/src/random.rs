//! Seeded, reproducible randomness for tests.
//!
//! Use [`rng`] with a fixed seed so that a failing test fails the same way every time (and on
//! every platform: ChaCha8 is portable and its stream is fixed for a given `rand_chacha`
//! version).

use std::f64::consts::{PI, TAU};

use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A deterministic generator: `ChaCha8Rng::seed_from_u64(seed)`.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Uniform sample in `[lo, hi)` (exactly `lo` if `lo == hi`).
fn uniform<R: Rng + ?Sized>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

/// The interval that [`random_in_limits`] samples for one joint, given its limits.
///
/// * both finite with `lower < upper`: `[lower, upper]`;
/// * neither usable (NaN/infinite, or `lower >= upper`, such as the double pendulum's URDF
///   0/0 meaning "no limits"): `[-π, π]`;
/// * only `lower` finite: `[lower, lower + 2π]`; only `upper` finite: `[upper − 2π, upper]`.
pub fn sampling_interval(lower: f64, upper: f64) -> (f64, f64) {
    match (lower.is_finite(), upper.is_finite()) {
        (true, true) if lower < upper => (lower, upper),
        (true, false) => (lower, lower + TAU),
        (false, true) => (upper - TAU, upper),
        _ => (-PI, PI),
    }
}

/// A random joint vector, each component uniform within its limits (see
/// [`sampling_interval`] for infinite, absent or degenerate limits, which give [−π, π]).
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
        lower.iter().zip(upper).map(|(&l, &u)| {
            let (lo, hi) = sampling_interval(l, u);
            uniform(rng, lo, hi)
        }),
    )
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
