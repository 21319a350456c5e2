//! Parallel or sequential mapping of the sampling chunks, by the `rayon` feature.
//!
//! Each chunk carries its own seed ([`chunk_rng`](super::reachable::chunk_rng)), so both
//! variants give the same result; only the wall time differs.

#[cfg(feature = "rayon")]
use rayon::prelude::*;

/// `(0..n).map(f)` collected in order, on all cores when the `rayon` feature is on.
pub(crate) fn map_indices<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "rayon")]
    {
        (0..n).into_par_iter().map(f).collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        (0..n).map(f).collect()
    }
}

/// `items.iter().map(|x| f(&mut state, x))` collected in order, with one `state` from `init`
/// per worker thread (one in all without the `rayon` feature).
pub(crate) fn map_with_state<S, I: Sync, T: Send>(
    items: &[I],
    init: impl Fn() -> S + Sync + Send,
    f: impl Fn(&mut S, &I) -> T + Sync + Send,
) -> Vec<T> {
    #[cfg(feature = "rayon")]
    {
        items.par_iter().map_init(init, f).collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        let mut state = init();
        items.iter().map(|x| f(&mut state, x)).collect()
    }
}
