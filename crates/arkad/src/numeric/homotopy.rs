//! Polynomial continuation: tracking the solution paths of a homotopy `H(x, t) = 0`,
//! `x ∈ ℂⁿ`, from `t = 1` (a start system whose solutions are known) to `t = 0` (the target).
//!
//! Along a path `H(x(t), t) = 0`, so `x` obeys the Davidenko equation
//! `∂H/∂x · dx/dt = −∂H/∂t`. Each step
//!
//! 1. **predicts** `x(t − Δt)` with the classical fourth-order Runge-Kutta rule on that ODE,
//! 2. **corrects** with at most [`TrackerSettings::corrector_iterations`] Newton iterations on
//!    `H(·, t − Δt) = 0`, which must contract (each correction at most half the previous one)
//!    and end below the tracking tolerance — the safeguard against jumping to a neighbouring
//!    path,
//! 3. **adapts** `Δt`: halved after a failed step; after a success scaled by
//!    `0.8·(ε/e)^(1/5)` (within `[½, 2]`), `e` the size of the correction — the local error of
//!    the fourth-order predictor — and `ε` [`TrackerSettings::predictor_tolerance`].
//!
//! At `t = 0` the endpoint is refined by Newton's method and its conditioning measured:
//! nonsingular endpoints are isolated solutions of the target; a path whose step size
//! collapses, or whose endpoint is singular, goes to a solution of higher multiplicity or to a
//! degenerate solution set, and the caller discards it.
//!
//! This is the predictor-corrector scheme of Allgower & Georg, *Introduction to Numerical
//! Continuation Methods* (SIAM 2003), ch. 2 and 6, and Sommese & Wampler, *The Numerical Solution
//! of Systems of Polynomials Arising in Engineering and Science* (World Scientific 2005),
//! ch. 2; see Bates, Hauenstein, Sommese & Wampler, *Numerically Solving Polynomial Systems with
//! Bertini* (SIAM 2013), ch. 2, for the step control. Real `t` and a complex start system
//! ("gamma trick", Sommese & Wampler 2005, §7.1) keep every path away from singularities for
//! `t ∈ (0, 1]` with probability one.
//!
//! Everything is on the stack (`N` is a const generic): no allocation per path.

use nalgebra::{SMatrix, SVector};

use super::C64;

use crate::error::{Error, Result};

/// A homotopy `H: ℂᴺ × [0, 1] → ℂᴺ` with its partial derivatives.
pub(crate) trait Homotopy<const N: usize> {
    /// Writes `H(x, t)`, `∂H/∂x` and `∂H/∂t` at `(x, t)`.
    fn evaluate(
        &self,
        x: &SVector<C64, N>,
        t: f64,
        h: &mut SVector<C64, N>,
        hx: &mut SMatrix<C64, N, N>,
        ht: &mut SVector<C64, N>,
    );
}

/// Settings of the path tracker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerSettings {
    /// First step in `t` (default 0.05).
    pub initial_step: f64,
    /// Largest step in `t` (default 0.1).
    pub max_step: f64,
    /// Smallest step before a path is abandoned (default 1e-12).
    pub min_step: f64,
    /// Most steps per path, accepted or not (default 2000).
    pub max_steps: usize,
    /// Target local error of the predictor, relative (default 1e-4): the next step is scaled by
    /// `0.8·(target/error)^(1/5)`, within `[½, 2]`, `error` being the size of the correction.
    pub predictor_tolerance: f64,
    /// Newton iterations allowed per corrector (default 3).
    pub corrector_iterations: usize,
    /// Corrector tolerance on `‖δx‖ / (1 + ‖x‖)` along the path (default 1e-9).
    pub tracking_tolerance: f64,
    /// Newton tolerance of the endpoint refinement at `t = 0` (default 1e-13).
    pub end_tolerance: f64,
    /// Condition number of `∂H/∂x` at the endpoint above which it is called singular
    /// (default 1e10).
    pub singular_condition: f64,
}

impl Default for TrackerSettings {
    fn default() -> Self {
        Self {
            initial_step: 0.05,
            max_step: 0.1,
            min_step: 1e-12,
            max_steps: 2000,
            predictor_tolerance: 1e-4,
            corrector_iterations: 3,
            tracking_tolerance: 1e-9,
            end_tolerance: 1e-13,
            singular_condition: 1e10,
        }
    }
}

impl TrackerSettings {
    /// Checks that every field is in range.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("initial_step", self.initial_step),
            ("max_step", self.max_step),
            ("min_step", self.min_step),
            ("tracking_tolerance", self.tracking_tolerance),
            ("predictor_tolerance", self.predictor_tolerance),
            ("end_tolerance", self.end_tolerance),
            ("singular_condition", self.singular_condition),
        ];
        for (what, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(what, format!("must be positive, got {v}")));
            }
        }
        if self.min_step > self.max_step || self.max_step > 1.0 {
            return Err(Error::invalid(
                "max_step",
                "expected min_step ≤ max_step ≤ 1",
            ));
        }
        if self.max_steps == 0 || self.corrector_iterations == 0 {
            return Err(Error::invalid(
                "max_steps",
                "max_steps and corrector_iterations must be at least 1",
            ));
        }
        Ok(())
    }

    /// Cautious settings for re-tracking paths that may have jumped: steps four times smaller,
    /// a hundred times tighter tolerance.
    pub fn refined(&self) -> Self {
        Self {
            initial_step: self.initial_step / 4.0,
            max_step: self.max_step / 4.0,
            tracking_tolerance: self.tracking_tolerance / 100.0,
            predictor_tolerance: self.predictor_tolerance / 100.0,
            ..*self
        }
    }
}

/// How a path ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PathStatus {
    /// Reached `t = 0` at a nonsingular solution.
    Success,
    /// Reached `t = 0` at a singular endpoint (condition number above the threshold).
    Singular,
    /// The step size fell below `min_step` before `t = 0`.
    StepTooSmall,
    /// `max_steps` steps did not reach `t = 0`.
    MaxSteps,
}

/// The end of one path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PathResult<const N: usize> {
    /// The last point: the solution at `t = 0` when `status` is `Success`.
    pub x: SVector<C64, N>,
    /// Where tracking stopped (0 on success).
    pub t: f64,
    /// How it ended.
    pub status: PathStatus,
    /// Steps taken, accepted and rejected.
    pub steps: usize,
    /// Frobenius-norm condition number of `∂H/∂x` at the endpoint (∞ if singular).
    pub condition: f64,
}

/// Scratch for one evaluation.
struct Eval<const N: usize> {
    h: SVector<C64, N>,
    hx: SMatrix<C64, N, N>,
    ht: SVector<C64, N>,
}

impl<const N: usize> Eval<N> {
    fn new() -> Self {
        Self {
            h: SVector::zeros(),
            hx: SMatrix::zeros(),
            ht: SVector::zeros(),
        }
    }
}

pub(crate) fn norm<const N: usize>(v: &SVector<C64, N>) -> f64 {
    v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}

/// An LU factorisation with partial pivoting, `P·A = L·U`, `L` unit lower triangular and both
/// stored in one matrix (Golub & Van Loan, *Matrix Computations*, 4th ed., Alg. 3.4.1). Rows
/// are stored contiguously (row-major), so that a row swap is one move and the elimination
/// sweeps along rows.
pub(crate) struct Lu<const N: usize> {
    rows: [[C64; N]; N],
    pivots: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// `None` when a pivot vanishes.
    pub(crate) fn new(a: &SMatrix<C64, N, N>) -> Option<Self> {
        let mut m: [[C64; N]; N] = std::array::from_fn(|r| std::array::from_fn(|c| a[(r, c)]));
        let mut pivots = [0; N];
        for col in 0..N {
            let (mut p, mut size) = (col, -1.0);
            for (r, row) in m.iter().enumerate().skip(col) {
                let s = row[col].norm_sqr();
                if s > size {
                    (p, size) = (r, s);
                }
            }
            if !(size > 0.0) {
                return None;
            }
            pivots[col] = p;
            m.swap(p, col);
            let pivot_row = m[col];
            let inv = C64::new(1.0, 0.0) / pivot_row[col];
            for row in m.iter_mut().skip(col + 1) {
                let f = row[col] * inv;
                row[col] = f;
                if f.re == 0.0 && f.im == 0.0 {
                    continue;
                }
                for (v, &u) in row.iter_mut().zip(&pivot_row).skip(col + 1) {
                    *v -= f * u;
                }
            }
        }
        Some(Self { rows: m, pivots })
    }

    /// `A⁻¹·b`; `None` when the result is not finite.
    pub(crate) fn solve(&self, b: &SVector<C64, N>) -> Option<SVector<C64, N>> {
        let m = &self.rows;
        let mut x: [C64; N] = std::array::from_fn(|k| b[k]);
        // P·b first (the rows of L were swapped with the later pivots), then L·y = P·b.
        for col in 0..N {
            x.swap(self.pivots[col], col);
        }
        for col in 0..N {
            let v = x[col];
            for r in col + 1..N {
                let f = m[r][col];
                x[r] -= f * v;
            }
        }
        for col in (0..N).rev() {
            let mut s = x[col];
            for c in col + 1..N {
                s -= m[col][c] * x[c];
            }
            x[col] = s / m[col][col];
        }
        x.iter()
            .all(|z| z.re.is_finite() && z.im.is_finite())
            .then(|| SVector::from(x))
    }
}

/// Solves `a·x = b` by Gaussian elimination with partial pivoting; `None` when a pivot
/// vanishes or the result is not finite.
fn solve<const N: usize>(a: &SMatrix<C64, N, N>, b: &SVector<C64, N>) -> Option<SVector<C64, N>> {
    Lu::new(a)?.solve(b)
}

/// The Frobenius-norm condition number `‖A‖·‖A⁻¹‖`, ∞ when `A` is singular.
pub(crate) fn condition<const N: usize>(a: &SMatrix<C64, N, N>) -> f64 {
    let Some(lu) = Lu::new(a) else {
        return f64::INFINITY;
    };
    let mut inv_norm2 = 0.0;
    for k in 0..N {
        let mut e = SVector::<C64, N>::zeros();
        e[k] = C64::new(1.0, 0.0);
        match lu.solve(&e) {
            Some(col) => inv_norm2 += col.iter().map(|z| z.norm_sqr()).sum::<f64>(),
            None => return f64::INFINITY,
        }
    }
    a.norm() * inv_norm2.sqrt()
}

/// `dx/dt = −(∂H/∂x)⁻¹ ∂H/∂t` at `(x, t)`.
fn tangent<H: Homotopy<N>, const N: usize>(
    hom: &H,
    x: &SVector<C64, N>,
    t: f64,
    e: &mut Eval<N>,
) -> Option<SVector<C64, N>> {
    hom.evaluate(x, t, &mut e.h, &mut e.hx, &mut e.ht);
    solve(&e.hx, &(-e.ht))
}

/// Newton's method on `H(·, t)`: at most `iterations` steps, each at most half the previous
/// one, ending with `‖δx‖ ≤ tol·(1 + ‖x‖)`.
fn correct<H: Homotopy<N>, const N: usize>(
    hom: &H,
    x: &mut SVector<C64, N>,
    t: f64,
    iterations: usize,
    tol: f64,
    e: &mut Eval<N>,
) -> bool {
    let mut previous = f64::INFINITY;
    for _ in 0..iterations {
        hom.evaluate(x, t, &mut e.h, &mut e.hx, &mut e.ht);
        let Some(dx) = solve(&e.hx, &(-e.h)) else {
            return false;
        };
        let step = norm(&dx);
        if !step.is_finite() || step > 0.5 * previous {
            return false;
        }
        *x += dx;
        if step <= tol * (1.0 + norm(x)) {
            return true;
        }
        previous = step;
    }
    false
}

/// One fourth-order Runge-Kutta prediction from `(x, t)` to `t − dt`.
fn predict<H: Homotopy<N>, const N: usize>(
    hom: &H,
    x: &SVector<C64, N>,
    t: f64,
    dt: f64,
    e: &mut Eval<N>,
) -> Option<SVector<C64, N>> {
    let h = C64::new(-dt, 0.0);
    let k1 = tangent(hom, x, t, e)?;
    let k2 = tangent(hom, &(x + k1 * (h * 0.5)), t - 0.5 * dt, e)?;
    let k3 = tangent(hom, &(x + k2 * (h * 0.5)), t - 0.5 * dt, e)?;
    let k4 = tangent(hom, &(x + k3 * h), t - dt, e)?;
    Some(x + (k1 + k2 * C64::new(2.0, 0.0) + k3 * C64::new(2.0, 0.0) + k4) * (h / 6.0))
}

/// Tracks one path of `hom` from the start solution `start` at `t = 1` to `t = 0`
/// (module docs). `settings` must be valid ([`TrackerSettings::validate`]).
/// Example: the unit test `square_root_path_is_tracked`.
pub(crate) fn track<H: Homotopy<N>, const N: usize>(
    hom: &H,
    start: &SVector<C64, N>,
    settings: &TrackerSettings,
) -> PathResult<N> {
    let mut e = Eval::new();
    let mut x = *start;
    let mut t = 1.0_f64;
    let mut dt = settings.initial_step;
    let mut steps = 0;
    let fail = |x, t, status, steps| PathResult {
        x,
        t,
        status,
        steps,
        condition: f64::INFINITY,
    };
    while t > 0.0 {
        if steps == settings.max_steps {
            return fail(x, t, PathStatus::MaxSteps, steps);
        }
        steps += 1;
        let step = dt.min(t);
        let t_next = if step == t { 0.0 } else { t - step };
        let accepted = match predict(hom, &x, t, step, &mut e) {
            Some(predicted) => {
                let mut y = predicted;
                let ok = correct(
                    hom,
                    &mut y,
                    t_next,
                    settings.corrector_iterations,
                    settings.tracking_tolerance,
                    &mut e,
                );
                ok.then(|| (y, norm(&(y - predicted)) / (1.0 + norm(&y))))
            }
            None => None,
        };
        match accepted {
            Some((y, error)) => {
                x = y;
                t = t_next;
                // The correction measures the predictor's local error, O(Δt⁵) for Runge-Kutta 4.
                let factor = if error > 0.0 {
                    0.8 * (settings.predictor_tolerance / error).powf(0.2)
                } else {
                    2.0
                };
                dt = (step * factor.clamp(0.5, 2.0)).clamp(settings.min_step, settings.max_step);
            }
            None => {
                dt *= 0.5;
                if dt < settings.min_step {
                    return fail(x, t, PathStatus::StepTooSmall, steps);
                }
            }
        }
    }
    finish_path(x, steps, settings, |x| {
        hom.evaluate(x, 0.0, &mut e.h, &mut e.hx, &mut e.ht);
        (e.h, e.hx)
    })
}

/// The end of a tracked path, for both trackers: Newton refinement at `t = 0` without the
/// contraction test (the tracked point is already within the tracking tolerance), then the
/// conditioning of `∂H/∂x` there decides between a regular endpoint and a singular one.
/// `system(x)` returns `(H(x, 0), ∂H/∂x(x, 0))`.
pub(crate) fn finish_path<const N: usize>(
    mut x: SVector<C64, N>,
    steps: usize,
    settings: &TrackerSettings,
    mut system: impl FnMut(&SVector<C64, N>) -> (SVector<C64, N>, SMatrix<C64, N, N>),
) -> PathResult<N> {
    for _ in 0..8 {
        let (h, hx) = system(&x);
        let Some(dx) = solve(&hx, &(-h)) else {
            break;
        };
        let step = norm(&dx);
        if !step.is_finite() {
            break;
        }
        x += dx;
        if step <= settings.end_tolerance * (1.0 + norm(&x)) {
            break;
        }
    }
    let (_, hx) = system(&x);
    let condition = condition(&hx);
    let status = if condition.is_finite() && condition <= settings.singular_condition {
        PathStatus::Success
    } else {
        PathStatus::Singular
    };
    PathResult {
        x,
        t: 0.0,
        status,
        steps,
        condition,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SMatrix;

    /// `x² − (1 + 3(1 − t)) = 0`: from `x = 1` at `t = 1` to `x = 2` at `t = 0`.
    struct Square;

    impl Homotopy<1> for Square {
        fn evaluate(
            &self,
            x: &SVector<C64, 1>,
            t: f64,
            h: &mut SVector<C64, 1>,
            hx: &mut SMatrix<C64, 1, 1>,
            ht: &mut SVector<C64, 1>,
        ) {
            h[0] = x[0] * x[0] - C64::new(4.0 - 3.0 * t, 0.0);
            hx[(0, 0)] = x[0] * 2.0;
            ht[0] = C64::new(3.0, 0.0);
        }
    }

    #[test]
    fn square_root_path_is_tracked() {
        let end = track(
            &Square,
            &SVector::from([C64::new(1.0, 0.0)]),
            &TrackerSettings::default(),
        );
        assert_eq!(end.status, PathStatus::Success);
        assert!((end.x[0] - C64::new(2.0, 0.0)).norm() < 1e-13);
    }
}
