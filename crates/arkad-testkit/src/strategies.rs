//! proptest support: a case count controlled by an environment variable, and strategies for
//! angles, unit vectors and joint vectors.
//!
//! ```
//! use arkad_testkit::strategies::{angle, config, vector_in};
//! use proptest::prelude::*;
//!
//! proptest! {
//!     #![proptest_config(config())]
//!     // In a test file, put `#[test]` on the property.
//!     fn cos_sin(t in angle(), v in vector_in(3, -1.0, 1.0)) {
//!         prop_assert!((t.cos().powi(2) + t.sin().powi(2) - 1.0).abs() < 1e-12);
//!         prop_assert_eq!(v.len(), 3);
//!     }
//! }
//! cos_sin();
//! ```

use std::f64::consts::PI;

use nalgebra::{DVector, Vector3};
use proptest::prelude::*;
use proptest::test_runner::Config;

use crate::random::sampling_interval;

/// Environment variable holding the number of proptest cases per property.
pub const CASES_ENV: &str = "ARKAD_PROPTEST_CASES";

/// Number of cases per property when [`CASES_ENV`] is unset or empty.
pub const DEFAULT_CASES: u32 = 64;

fn parse_cases(value: Option<&str>) -> u32 {
    match value.map(str::trim) {
        None | Some("") => DEFAULT_CASES,
        Some(s) => s.parse().unwrap_or_else(|_| {
            panic!("{CASES_ENV}={s:?} is not a valid case count (expected a non-negative integer)")
        }),
    }
}

/// The number of proptest cases per property: `$ARKAD_PROPTEST_CASES`, or 64 if unset/empty.
///
/// # Panics
/// If the variable is set to something that is not a `u32`.
pub fn cases() -> u32 {
    parse_cases(std::env::var(CASES_ENV).ok().as_deref())
}

/// proptest configuration with [`cases()`] cases (everything else is proptest's default).
///
/// Use it as `#![proptest_config(arkad_testkit::strategies::config())]`.
pub fn config() -> Config {
    Config::with_cases(cases())
}

/// An angle uniform in `[-π, π)`.
pub fn angle() -> impl Strategy<Value = f64> {
    -PI..PI
}

/// A unit 3-vector, uniformly distributed on the sphere (norm 1 to within 1e-15).
pub fn unit_vector3() -> impl Strategy<Value = Vector3<f64>> {
    // Archimedes: z uniform in [-1, 1] and an independent uniform azimuth are uniform on S².
    (-1.0f64..=1.0, -PI..PI).prop_map(|(z, phi)| {
        let rho = (1.0 - z * z).max(0.0).sqrt();
        Vector3::new(rho * phi.cos(), rho * phi.sin(), z).normalize()
    })
}

/// A vector of length `n` with each component in `[lo, hi]`.
///
/// # Panics
/// If `lo > hi` or either bound is not finite.
pub fn vector_in(n: usize, lo: f64, hi: f64) -> impl Strategy<Value = DVector<f64>> {
    assert!(
        lo.is_finite() && hi.is_finite() && lo <= hi,
        "vector_in: invalid range [{lo}, {hi}]"
    );
    proptest::collection::vec(lo..=hi, n).prop_map(DVector::from_vec)
}

/// A joint vector with each component within its limits, treating infinite, absent or
/// degenerate limits like [`crate::random_in_limits`] does (see
/// [`crate::random::sampling_interval`]).
///
/// # Panics
/// If `lower` and `upper` have different lengths.
pub fn vector_in_limits(lower: &[f64], upper: &[f64]) -> impl Strategy<Value = DVector<f64>> {
    assert_eq!(
        lower.len(),
        upper.len(),
        "vector_in_limits: {} lower limits but {} upper limits",
        lower.len(),
        upper.len()
    );
    let ranges: Vec<_> = lower
        .iter()
        .zip(upper)
        .map(|(&l, &u)| {
            let (lo, hi) = sampling_interval(l, u);
            lo..=hi
        })
        .collect();
    ranges.prop_map(DVector::from_vec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case_count_parsing() {
        assert_eq!(parse_cases(None), 64);
        assert_eq!(parse_cases(Some("")), 64);
        assert_eq!(parse_cases(Some(" 500 ")), 500);
        assert_eq!(parse_cases(Some("1")), 1);
        assert!(std::panic::catch_unwind(|| parse_cases(Some("lots"))).is_err());
        assert!(std::panic::catch_unwind(|| parse_cases(Some("-3"))).is_err());
    }

    #[test]
    fn config_uses_case_count() {
        assert_eq!(config().cases, cases());
    }

    proptest! {
        #![proptest_config(config())]

        #[test]
        fn angle_in_range(t in angle()) {
            prop_assert!((-PI..PI).contains(&t));
        }

        #[test]
        fn unit_vector_has_norm_one(u in unit_vector3()) {
            prop_assert!((u.norm() - 1.0).abs() < 1e-15);
        }

        #[test]
        fn vector_in_respects_bounds(v in vector_in(5, -2.0, 0.5)) {
            prop_assert_eq!(v.len(), 5);
            prop_assert!(v.iter().all(|&x| (-2.0..=0.5).contains(&x)));
        }

        #[test]
        fn vector_in_limits_respects_limits(
            q in vector_in_limits(&[-1.0, 0.0, f64::NEG_INFINITY], &[1.0, 0.0, f64::INFINITY])
        ) {
            prop_assert_eq!(q.len(), 3);
            prop_assert!((-1.0..=1.0).contains(&q[0]));
            prop_assert!((-PI..=PI).contains(&q[1]));
            prop_assert!((-PI..=PI).contains(&q[2]));
        }
    }
}
