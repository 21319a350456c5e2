//! Path tracking with a Taylor-series predictor, for homotopies whose Taylor coefficients
//! along a path cost one triangular solve each.
//!
//! Along a path `H(x(t), t) = 0`, write `x(t₀ − s) = Σₖ xₖ sᵏ`. The coefficient of `sᵏ` in
//! `H(x(t₀ − s), t₀ − s)` is `J·xₖ + rₖ(x₀, …, xₖ₋₁)`, `J = ∂H/∂x` at `(x₀, t₀)`, so every
//! coefficient solves `J·xₖ = −rₖ` with the one factorisation of `J` — for a homotopy quadratic
//! in `x` and affine in `t`, `rₖ` is a few bilinear forms of the earlier coefficients (the
//! recursive Taylor method: Moore, *Interval Analysis*, 1966, ch. 11; Griewank & Walther,
//! *Evaluating Derivatives*, 2nd ed., SIAM 2008, ch. 13). Each step
//!
//! 1. **predicts** with the Taylor polynomial of order `K − 1` — one function evaluation and
//!    `K − 1` solves instead of the four Jacobians and solves of a Runge-Kutta step,
//! 2. **corrects** with Newton's method on `H(·, t₀ − Δt) = 0`, which must contract (each
//!    correction at most a quarter of the previous one) and end with an estimated error
//!    `‖δxₖ‖² / ‖δxₖ₋₁‖` (quadratic convergence) or a correction below the tracking tolerance —
//!    the guard against jumping to a neighbouring path,
//! 3. **adapts** `Δt`: the first step from the series itself, `Δt = (ε / ‖x_p‖)^(1/p)` (the
//!    size at which the last term reaches the target error `ε`); after a success the step is
//!    scaled by `0.8·(ε/e)^(1/(p+1))` within `[½, 3]`, `e` the size of the correction — the
//!    local error of the order-`p` predictor; halved after a failure (the series is kept: it
//!    does not depend on the step).
//!
//! The factorisation of the last Newton iteration serves the next step's series (its point
//! differs from the accepted one by less than the tracking tolerance). At `t = 0` the endpoint
//! is refined and its conditioning measured as in [`super::homotopy::track`]. Step control
//! follows Bates, Hauenstein, Sommese & Wampler, *Numerically Solving Polynomial Systems with
//! Bertini* (SIAM 2013), ch. 2, and Timme, "Mixed precision path tracking for polynomial
//! homotopy continuation", *Adv. Comput. Math.* 47, 2021.
//!
//! Everything is on the stack: no allocation per path.

use nalgebra::{SMatrix, SVector};

use super::homotopy::{finish_path, norm, Lu, PathResult, PathStatus, TrackerSettings};
use super::C64;

/// A homotopy with cheap Taylor coefficients along its paths (module docs).
pub(crate) trait SeriesHomotopy<const N: usize> {
    /// Writes `H(x, t)` and `∂H/∂x` at `(x, t)`.
    fn evaluate(
        &self,
        x: &SVector<C64, N>,
        t: f64,
        h: &mut SVector<C64, N>,
        hx: &mut SMatrix<C64, N, N>,
    );

    /// Fills `coeffs[1..]` with the Taylor coefficients (order `K − 1`) of the path
    /// `s ↦ x(t − s)` through `coeffs[0]`, solving `J·xₖ = −rₖ` with `solve` (`J = ∂H/∂x`
    /// there). `false` if a solve fails.
    fn series<const K: usize>(
        &self,
        t: f64,
        coeffs: &mut [SVector<C64, N>; K],
        solve: impl Fn(&SVector<C64, N>) -> Option<SVector<C64, N>>,
    ) -> bool;
}

/// Newton's method on `H(·, t)` from `x` (module docs, step 2). On success `x` is the
/// corrected point and `lu` the factorisation of the last iteration.
fn correct<H: SeriesHomotopy<N>, const N: usize>(
    hom: &H,
    x: &mut SVector<C64, N>,
    t: f64,
    settings: &TrackerSettings,
    lu: &mut Option<Lu<N>>,
) -> bool {
    let mut h = SVector::zeros();
    let mut hx = SMatrix::zeros();
    let mut previous = f64::INFINITY;
    for _ in 0..settings.corrector_iterations {
        hom.evaluate(x, t, &mut h, &mut hx);
        let Some(f) = Lu::new(&hx) else {
            return false;
        };
        let Some(dx) = f.solve(&(-h)) else {
            return false;
        };
        *lu = Some(f);
        let step = norm(&dx);
        if !step.is_finite() || step > 0.25 * previous {
            return false;
        }
        *x += dx;
        let size = 1.0 + norm(x);
        // After a contracting update the error left is about ‖δx‖²/‖δx_prev‖ (quadratic
        // convergence); a correction that small is itself the error bound.
        if step <= settings.tracking_tolerance * size
            || (previous.is_finite()
                && step * step <= settings.tracking_tolerance * size * previous)
        {
            return true;
        }
        previous = step;
    }
    false
}

/// `Σ xₖ sᵏ` by Horner's rule.
fn horner<const N: usize, const K: usize>(
    coeffs: &[SVector<C64, N>; K],
    s: f64,
) -> SVector<C64, N> {
    let mut y = coeffs[K - 1];
    for c in coeffs[..K - 1].iter().rev() {
        y = y * C64::new(s, 0.0) + c;
    }
    y
}

/// Tracks one path of `hom` from the start solution `start` at `t = 1` to `t = 0` (module
/// docs). `settings` must be valid ([`TrackerSettings::validate`]); `initial_step` bounds the
/// first step, which is otherwise taken from the series.
pub(crate) fn track_series<H: SeriesHomotopy<N>, const N: usize, const K: usize>(
    hom: &H,
    start: &SVector<C64, N>,
    settings: &TrackerSettings,
) -> PathResult<N> {
    let fail = |x, t, status, steps| PathResult {
        x,
        t,
        status,
        steps,
        condition: f64::INFINITY,
    };
    let mut x = *start;
    let mut t = 1.0_f64;
    let mut h = SVector::zeros();
    let mut hx = SMatrix::zeros();
    hom.evaluate(&x, t, &mut h, &mut hx);
    let Some(mut lu) = Lu::new(&hx) else {
        return fail(x, t, PathStatus::Singular, 0);
    };
    let mut coeffs = [SVector::zeros(); K];
    let order = (K - 1) as f64;
    let mut fresh = false;
    let mut dt = f64::NAN;
    let mut steps = 0;
    let eps = settings.predictor_tolerance;
    while t > 0.0 {
        if steps == settings.max_steps {
            return fail(x, t, PathStatus::MaxSteps, steps);
        }
        steps += 1;
        if !fresh {
            coeffs[0] = x;
            if !hom.series(t, &mut coeffs, |b| lu.solve(b)) {
                return fail(x, t, PathStatus::Singular, steps);
            }
            fresh = true;
        }
        if dt.is_nan() {
            let top = norm(&coeffs[K - 1]);
            let guess = if top > 0.0 {
                0.8 * (eps * (1.0 + norm(&x)) / top).powf(1.0 / order)
            } else {
                settings.max_step
            };
            dt = guess.clamp(
                settings.min_step,
                settings.initial_step.max(settings.min_step),
            );
        }
        let step = dt.min(t);
        let t_next = if step == t { 0.0 } else { t - step };
        let predicted = horner(&coeffs, step);
        let mut y = predicted;
        let mut next_lu = None;
        if correct(hom, &mut y, t_next, settings, &mut next_lu) {
            let error = norm(&(y - predicted)) / (1.0 + norm(&y));
            x = y;
            t = t_next;
            if let Some(f) = next_lu {
                lu = f;
            }
            fresh = false;
            let factor = if error > 0.0 {
                0.8 * (eps / error).powf(1.0 / (order + 1.0))
            } else {
                3.0
            };
            dt = (step * factor.clamp(0.5, 3.0)).clamp(settings.min_step, settings.max_step);
        } else {
            dt *= 0.5;
            if dt < settings.min_step {
                return fail(x, t, PathStatus::StepTooSmall, steps);
            }
        }
    }
    finish_path(x, steps, settings, |x| {
        hom.evaluate(x, 0.0, &mut h, &mut hx);
        (h, hx)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x² − (4 − 3t) = 0`: from `x = 1` at `t = 1` to `x = 2` at `t = 0`. Along
    /// `x(t₀ − s) = Σ xₖsᵏ` the coefficient of `sᵏ` is `2x₀xₖ + Σ_{a=1}^{k−1} x_a x_{k−a}`,
    /// less 3 for `k = 1`.
    struct Square;

    impl SeriesHomotopy<1> for Square {
        fn evaluate(
            &self,
            x: &SVector<C64, 1>,
            t: f64,
            h: &mut SVector<C64, 1>,
            hx: &mut SMatrix<C64, 1, 1>,
        ) {
            h[0] = x[0] * x[0] - C64::new(4.0 - 3.0 * t, 0.0);
            hx[(0, 0)] = x[0] * 2.0;
        }

        fn series<const K: usize>(
            &self,
            _t: f64,
            coeffs: &mut [SVector<C64, 1>; K],
            solve: impl Fn(&SVector<C64, 1>) -> Option<SVector<C64, 1>>,
        ) -> bool {
            for k in 1..K {
                let mut r = if k == 1 {
                    C64::new(-3.0, 0.0)
                } else {
                    C64::new(0.0, 0.0)
                };
                for a in 1..k {
                    r += coeffs[a][0] * coeffs[k - a][0];
                }
                match solve(&SVector::from([-r])) {
                    Some(xk) => coeffs[k] = xk,
                    None => return false,
                }
            }
            true
        }
    }

    #[test]
    fn square_root_path_is_tracked_in_few_steps() {
        let settings = TrackerSettings {
            initial_step: 1.0,
            max_step: 1.0,
            ..TrackerSettings::default()
        };
        let end = track_series::<_, 1, 5>(&Square, &SVector::from([C64::new(1.0, 0.0)]), &settings);
        assert_eq!(end.status, PathStatus::Success);
        assert!((end.x[0] - C64::new(2.0, 0.0)).norm() < 1e-13);
        // x = √(4 − 3t) is analytic on [0, 1] (branch point at t = 4/3): the series predictor
        // needs far fewer steps than the 0.1-capped Runge-Kutta tracker's ten.
        assert!(end.steps < 10, "{} steps", end.steps);
    }
}
