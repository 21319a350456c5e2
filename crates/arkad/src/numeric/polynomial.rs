//! Univariate complex polynomials: evaluation, interpolation on a circle, and all roots.
//!
//! Coefficients are listed from the constant term up: `c[0] + c[1]·z + … + c[n]·zⁿ`.

use super::C64;

/// Most Aberth-Ehrlich sweeps.
const ABERTH_SWEEPS: usize = 500;
/// A root has converged when `|p(z)| ≤ BACKWARD_ERROR·Σ|cᵢ|·|z|ⁱ` (a few ε: the rounding
/// error of Horner's rule; Bini 1996, §2).
const BACKWARD_ERROR: f64 = 8.0 * f64::EPSILON;

/// `p(z)` and `p'(z)` by Horner's rule.
pub(crate) fn eval_with_derivative(c: &[C64], z: C64) -> (C64, C64) {
    let mut p = C64::new(0.0, 0.0);
    let mut dp = C64::new(0.0, 0.0);
    for &a in c.iter().rev() {
        dp = dp * z + p;
        p = p * z + a;
    }
    (p, dp)
}

/// `p(z)` by Horner's rule.
pub(crate) fn eval(c: &[C64], z: C64) -> C64 {
    c.iter().rev().fold(C64::new(0.0, 0.0), |p, &a| p * z + a)
}

/// The product of two polynomials.
pub(crate) fn mul(a: &[C64], b: &[C64]) -> Vec<C64> {
    let mut out = vec![C64::new(0.0, 0.0); a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// The coefficients of the polynomial of degree `< N` through `values[k] = p(r·ωᵏ)`,
/// `ω = exp(2πi/N)`, `N = values.len()`: the inverse discrete Fourier transform
/// `c_m = (1/N)·Σₖ values[k]·ω^(−km) / r^m`. On the unit circle this is perfectly conditioned
/// (the DFT matrix is unitary up to `√N`).
pub(crate) fn interpolate_on_circle(values: &[C64], radius: f64) -> Vec<C64> {
    let n = values.len();
    (0..n)
        .map(|m| {
            let mut s = C64::new(0.0, 0.0);
            for (k, v) in values.iter().enumerate() {
                let a = -std::f64::consts::TAU * ((k * m) % n) as f64 / n as f64;
                s += v * C64::new(a.cos(), a.sin());
            }
            s / (n as f64 * radius.powi(m as i32))
        })
        .collect()
}

/// The `N` sample points `r·ωᵏ` of [`interpolate_on_circle`].
pub(crate) fn circle_points(n: usize, radius: f64) -> Vec<C64> {
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            C64::new(radius * a.cos(), radius * a.sin())
        })
        .collect()
}

/// All `n` complex roots of a polynomial of degree `n = c.len() − 1` (leading coefficient
/// nonzero), by the Aberth-Ehrlich simultaneous iteration (O. Aberth, "Iteration methods for
/// finding all zeros of a polynomial simultaneously", *Math. Comp.* 27, 1973; D. A. Bini,
/// "Numerical computation of polynomial zeros by means of Aberth's method", *Numer. Algorithms*
/// 13, 1996): `zₖ ← zₖ − w/(1 − w·Σⱼ≠ₖ 1/(zₖ − zⱼ))`, `w = p(zₖ)/p'(zₖ)`, from points on a circle
/// of the coefficients' geometric-mean root radius. Cubically convergent for simple roots; each
/// root stops once its residual is at the rounding level of the evaluation (`BACKWARD_ERROR`).
pub(crate) fn roots(c: &[C64]) -> Vec<C64> {
    let mut z = vec![C64::new(0.0, 0.0); c.len().saturating_sub(1)];
    roots_into(c, &mut z);
    z
}

/// [`roots`] without allocating: the `n = c.len() − 1` roots are written to `z[..n]`
/// (`z.len() ≥ n`), so that allocation-free callers (Pieper's closed form, on a fixed-size
/// array) use the same root finder as the rest. Returns `n`.
///
/// Convergence is tested on the polynomial as given, not on a monic copy: `p(z)/p'(z)` and the
/// ratio of `|p(z)|` to its rounding bound are both unchanged by dividing by the leading
/// coefficient.
pub(crate) fn roots_into(c: &[C64], z: &mut [C64]) -> usize {
    let n = c.len().saturating_sub(1);
    if n == 0 {
        return 0;
    }
    let z = &mut z[..n];
    let lead = c[n].norm();
    let radius = if c[0].norm() > 0.0 {
        (c[0].norm() / lead).powf(1.0 / n as f64)
    } else {
        1.0
    };
    for (k, zk) in z.iter_mut().enumerate() {
        let a = std::f64::consts::TAU * k as f64 / n as f64 + 0.4;
        *zk = C64::new(radius * a.cos(), radius * a.sin());
    }
    for _ in 0..ABERTH_SWEEPS {
        let mut largest: f64 = 0.0;
        let mut converged = 0;
        for k in 0..n {
            let (p, dp) = eval_with_derivative(c, z[k]);
            // Bini's stopping rule: |p(z)| within the rounding error of its evaluation,
            // bounded by ε·Σ|cᵢ|·|z|ⁱ, means z is a root of a polynomial a few ulps away. A
            // root that passed stays put, so it passes again on every later sweep.
            let r = z[k].norm();
            let bound = c.iter().rev().fold(0.0, |acc, a| acc * r + a.norm());
            if p.norm() <= BACKWARD_ERROR * bound {
                converged += 1;
                continue;
            }
            let w = p / dp;
            let s: C64 = (0..n)
                .filter(|&j| j != k)
                .map(|j| C64::new(1.0, 0.0) / (z[k] - z[j]))
                .sum();
            let step = w / (C64::new(1.0, 0.0) - w * s);
            if step.re.is_finite() && step.im.is_finite() {
                z[k] -= step;
                largest = largest.max(step.norm() / (1.0 + z[k].norm()));
            }
        }
        if largest < 1e-15 || converged == n {
            break;
        }
    }
    n
}

/// The two roots of `a·x² + b·x + c` (`a ≠ 0`), by the cancellation-free formula
/// `q = −(b + sign·√(b² − 4ac))/2`, `x₁ = q/a`, `x₂ = c/q` (Press et al., *Numerical Recipes*,
/// 3rd ed., 2007, §5.6), with the sign chosen to maximise `|q|`. A root at infinity (`a = 0`)
/// comes back as `None`.
pub(crate) fn quadratic_roots(a: C64, b: C64, c: C64) -> [Option<C64>; 2] {
    let d = (b * b - a * c * 4.0).sqrt();
    let q1 = -(b + d) * 0.5;
    let q2 = -(b - d) * 0.5;
    let q = if q1.norm() >= q2.norm() { q1 } else { q2 };
    let finite = |z: C64| (z.re.is_finite() && z.im.is_finite()).then_some(z);
    if q.norm() == 0.0 {
        // b = 0 and ac = 0.
        return [
            finite(C64::new(0.0, 0.0)),
            if a.norm() > 0.0 {
                finite(C64::new(0.0, 0.0))
            } else {
                None
            },
        ];
    }
    [
        if a.norm() > 0.0 { finite(q / a) } else { None },
        finite(c / q),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_roots_are_found() {
        // (z − 1)(z − 2)(z + 3) = z³ − 7z + 6
        let c = [6.0, -7.0, 0.0, 1.0].map(|v| C64::new(v, 0.0));
        let mut r: Vec<f64> = roots(&c).iter().map(|z| z.re).collect();
        r.sort_by(f64::total_cmp);
        for (got, want) in r.iter().zip([-3.0, 1.0, 2.0]) {
            assert!((got - want).abs() < 1e-12, "{r:?}");
        }
    }
}
