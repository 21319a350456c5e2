//! Sines and cosines of a block of angles at once, in straight-line code the compiler
//! vectorises, instead of one libm call per joint.
//!
//! The method is fdlibm's (Sun Microsystems 1993, `k_sin.c`, `k_cos.c`, `e_rem_pio2.c`):
//! Cody-Waite reduction `r = x − n·π/2` with π/2 split into two 33-bit parts (so `n·part` is
//! exact) and a tail, then the minimax polynomials of sin and cos on `|r| ≤ π/4`, whose error
//! is below one unit in the last place. The quadrant `n mod 4` swaps and negates the two.
//! Angles beyond [`FAST_LIMIT`] go to libm (the two-term reduction would lose digits there);
//! joint angles never get near it.

/// The largest |x| reduced here; beyond it libm's reduction keeps the digits.
pub(crate) const FAST_LIMIT: f64 = 1.0e5;

/// 2/π.
pub(crate) const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// The first 33 bits of π/2: `n·PIO2_1` is exact for |n| < 2²⁰.
pub(crate) const PIO2_1: f64 = 1.5707963267341256;
/// The next 33 bits of π/2.
pub(crate) const PIO2_2: f64 = 6.077100506303966e-11;
/// π/2 − `PIO2_1` − `PIO2_2`.
pub(crate) const PIO2_2T: f64 = 2.0222662487959506e-21;
/// 1.5·2⁵²: adding and subtracting it rounds a double below 2⁵¹ to the nearest integer, and
/// the low bits of the sum hold that integer (no libm `round`, which baseline x86-64 calls).
pub(crate) const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// Coefficients of sin(r) = r + r³·(S1 + z·(S2 + … + z·S6)), z = r² (fdlibm `k_sin.c`).
pub(crate) const S: [f64; 6] = [
    -0.16666666666666632,
    0.00833333333332249,
    -0.0001984126982985795,
    2.7557313707070068e-06,
    -2.5050760253406863e-08,
    1.58969099521155e-10,
];
/// Coefficients of cos(r) = 1 − z/2 + z²·(C1 + z·(C2 + … + z·C6)) (fdlibm `k_cos.c`).
pub(crate) const C: [f64; 6] = [
    0.0416666666666666,
    -0.001388888888887411,
    2.480158728947673e-05,
    -2.7557314351390663e-07,
    2.087572321298175e-09,
    -1.1359647557788195e-11,
];

/// `(sin x, cos x)` of one angle with |x| ≤ [`FAST_LIMIT`], branch-free.
#[inline(always)]
fn reduced_sin_cos(x: f64) -> (f64, f64) {
    let t = x * TWO_OVER_PI + ROUNDER;
    let quadrant = t.to_bits() & 3;
    let n = t - ROUNDER;
    // x − n·PIO2_1 and n·PIO2_2 are exact (at most 50 significant bits, Sterbenz for the
    // difference): only the last two operations round, relative to r itself.
    let r = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_2T;
    let z = r * r;
    let ps = S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])));
    let sin_r = r + (z * r) * (S[0] + z * ps);
    let pc = z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    // fdlibm's compensated form: (1 − w) − hz recovers the rounding of w.
    let cos_r = w + (((1.0 - w) - hz) + z * pc);
    let (s, c) = if quadrant & 1 == 0 {
        (sin_r, cos_r)
    } else {
        (cos_r, -sin_r)
    };
    if quadrant & 2 == 0 {
        (s, c)
    } else {
        (-s, -c)
    }
}

/// Sines and cosines of `N` angles: `sin[k] = sin(x[k])`, `cos[k] = cos(x[k])`.
#[inline(always)]
pub(crate) fn sin_cos_block<const N: usize>(x: &[f64; N], sin: &mut [f64; N], cos: &mut [f64; N]) {
    for ((x, s), c) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
        (*s, *c) = reduced_sin_cos(*x);
    }
    if x.iter().any(|v| !(v.abs() <= FAST_LIMIT)) {
        for ((x, s), c) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
            if !(x.abs() <= FAST_LIMIT) {
                (*s, *c) = x.sin_cos();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Units in the last place between `a` and the exact-ish `b` (libm, itself < 1 ulp).
    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (b.abs().max(f64::MIN_POSITIVE) * f64::EPSILON)
    }

    #[test]
    fn agrees_with_libm_to_round_off() {
        // Relative error against libm: 2 ulp covers both sides' sub-ulp errors; near a zero of
        // sin or cos the absolute error is what counts (the reduction's tail is ~1e-21·n).
        let mut worst = 0.0_f64;
        let mut x = -40.0;
        while x < 40.0 {
            let mut sin = [0.0; 8];
            let mut cos = [0.0; 8];
            let xs = [x, x + 1e-3, -x, x * 1e-7, x * 1e3, x * 2.4e3, 0.0, -0.0];
            sin_cos_block(&xs, &mut sin, &mut cos);
            for k in 0..8 {
                let (s, c) = xs[k].sin_cos();
                for (got, want) in [(sin[k], s), (cos[k], c)] {
                    let err = if want.abs() > 1e-3 {
                        ulps(got, want)
                    } else {
                        (got - want).abs() / f64::EPSILON
                    };
                    assert!(err <= 2.0, "x = {:e}: {got:e} against libm {want:e}", xs[k]);
                    worst = worst.max(err);
                }
            }
            x += 0.000731;
        }
        assert!(worst > 0.0, "the comparison ran");
    }

    #[test]
    fn large_angles_go_to_libm() {
        // Signed zeros give sin = +0 here (libm: −0); a pose cannot tell them apart.
        let xs = [1e6, -3e9, 1e300, -0.0, 0.0, FAST_LIMIT, -FAST_LIMIT, 7.0];
        let (mut sin, mut cos) = ([0.0; 8], [0.0; 8]);
        sin_cos_block(&xs, &mut sin, &mut cos);
        for k in 0..8 {
            let (s, c) = xs[k].sin_cos();
            assert!((sin[k] - s).abs() <= 2.0 * f64::EPSILON, "sin {:e}", xs[k]);
            assert!((cos[k] - c).abs() <= 2.0 * f64::EPSILON, "cos {:e}", xs[k]);
        }
    }
}
