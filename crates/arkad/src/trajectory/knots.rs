//! Time allocation of the knots of a multi-point trajectory through points `q_0 … q_N`
//! (vectors of n joints) over a total duration (B&M §4.4.4; Siciliano et al. 2009, §4.2.2).
//!
//! The interval `k` gets a share proportional to `1` (**uniform**), to the chord length
//! `‖q_{k+1} − q_k‖` (**chord**) or to its square root (**centripetal**, which follows sharp
//! corners more closely); the Euclidean norm is taken over the joints.

use crate::error::{Error, Result};

/// How to space the knot times.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeAllocation {
    /// Equal intervals.
    Uniform,
    /// Proportional to the distance between consecutive points.
    Chord,
    /// Proportional to the square root of that distance.
    Centripetal,
}

/// Knot times from `0` to `duration` for `points` (each a row of joint values).
pub fn allocate(
    points: &[Vec<f64>],
    allocation: TimeAllocation,
    duration: f64,
) -> Result<Vec<f64>> {
    super::check_positive("duration", duration)?;
    if points.len() < 2 {
        return Err(Error::invalid("points", "at least two points are needed"));
    }
    let weights: Vec<f64> = points
        .windows(2)
        .map(|w| {
            let d = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| (b - a) * (b - a))
                .sum::<f64>()
                .sqrt();
            match allocation {
                TimeAllocation::Uniform => 1.0,
                TimeAllocation::Chord => d,
                TimeAllocation::Centripetal => d.sqrt(),
            }
        })
        .collect();
    if let Some(k) = weights.iter().position(|&w| !(w > 0.0)) {
        return Err(Error::invalid(
            "points",
            format!(
                "points {} and {} coincide: no time can be allocated between them",
                k + 1,
                k + 2
            ),
        ));
    }
    let total: f64 = weights.iter().sum();
    let mut t = Vec::with_capacity(points.len());
    let mut acc = 0.0;
    t.push(0.0);
    for w in &weights {
        acc += w;
        t.push(duration * acc / total);
    }
    let last = t.len() - 1;
    t[last] = duration;
    Ok(t)
}
