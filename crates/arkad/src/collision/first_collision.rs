//! The first colliding sample of a sampled joint trajectory or path.
//!
//! Each sample is tested with [`CollisionChecker::in_collision`], which stops at the first
//! intersecting pair; only the first colliding sample is then asked which pair it is. A sampled
//! check sees the samples only: a collision that begins and ends between two samples is missed,
//! so the sampling step bounds what it can see (a link that sweeps less than the thinnest part
//! of any shape between samples cannot pass through it unnoticed).

use super::checker::{CollisionChecker, CollisionData};
use crate::error::{Error, Result};

/// Where [`first_collision`] found a collision.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub struct SampleCollision {
    /// The index of the first colliding sample.
    pub sample: usize,
    /// The first colliding pair at that sample, an index for
    /// [`CollisionChecker::pair_names`].
    pub pair: usize,
}

/// The first sample of `samples` (configurations, each of length nq) at which a pair
/// collides, and the pair; `None` when every sample is free. Errors name the sample (a wrong
/// length, a value that is not finite). Allocates nothing.
pub fn first_collision<Q: AsRef<[f64]>>(
    checker: &CollisionChecker,
    d: &mut CollisionData,
    samples: &[Q],
) -> Result<Option<SampleCollision>> {
    let named = |k: usize, e: Error| Error::invalid(format!("sample {k}"), e.to_string());
    for (k, q) in samples.iter().enumerate() {
        let q = q.as_ref();
        if checker.in_collision(d, q).map_err(|e| named(k, e))? {
            let pair = checker
                .colliding_pairs(d, q)
                .map_err(|e| named(k, e))?
                .first()
                .copied();
            // in_collision and colliding_pairs run the same test on the same placement.
            if let Some(pair) = pair {
                return Ok(Some(SampleCollision { sample: k, pair }));
            }
        }
    }
    Ok(None)
}
