//! The eigenvalues of a small dense real matrix, in place and without the Schur vectors:
//! Householder reduction to upper Hessenberg form, then Francis double-shift QR steps with
//! deflation at negligible subdiagonal entries (Golub & Van Loan, *Matrix Computations*, 4th
//! ed., 2013, Alg. 7.4.2 and 7.5.1–7.5.2; the exceptional shifts and the 2 × 2 standardisation
//! follow the description of LAPACK's `dlahqr`, Anderson et al. 1999).
//!
//! Only the eigenvalues are wanted, so each QR step is applied to the active diagonal window
//! alone: the rows left of it and the columns right of it never influence the window's
//! eigenvalues. That, and fixed-size arrays on the stack, is what makes this several times
//! cheaper than a general Schur decomposition that accumulates its orthogonal factor.

/// QR steps in all, per row of the matrix, before giving up (LAPACK's `dlahqr` allows 30).
const STEPS_PER_ROW: usize = 30;
/// Every this many steps without a deflation, an exceptional shift breaks a possible cycle.
const EXCEPTIONAL_EVERY: usize = 10;

/// The iteration did not deflate the matrix within its step budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NoConvergence;

/// Reduces `a` (row-major, `a[i][j]`) to upper Hessenberg form by Householder similarity
/// transformations (Golub & Van Loan 2013, Alg. 7.4.2), discarding the transformations.
pub fn hessenberg<const N: usize>(a: &mut [[f64; N]; N]) {
    let mut v = [0.0; N];
    for k in 0..N.saturating_sub(2) {
        let mut norm2 = 0.0;
        for i in k + 1..N {
            v[i] = a[i][k];
            norm2 += v[i] * v[i];
        }
        let tail = norm2 - v[k + 1] * v[k + 1];
        if tail == 0.0 {
            continue;
        }
        let norm = norm2.sqrt();
        let alpha = if v[k + 1] > 0.0 { -norm } else { norm };
        v[k + 1] -= alpha;
        // vᵀv = ‖x‖² − 2αx₁ + α² = 2(‖x‖² − αx₁).
        let beta = 1.0 / (norm2 - alpha * a[k + 1][k]);
        a[k + 1][k] = alpha;
        for row in a.iter_mut().skip(k + 2) {
            row[k] = 0.0;
        }
        // A ← P·A on rows k+1.., columns k+1..: w = vᵀA, then A −= β·v·w, both along rows
        // (contiguous in memory).
        let mut w = [0.0; N];
        for (row, &vi) in a[k + 1..].iter().zip(&v[k + 1..]) {
            for (wj, x) in w[k + 1..].iter_mut().zip(&row[k + 1..]) {
                *wj += vi * x;
            }
        }
        for (row, &vi) in a[k + 1..].iter_mut().zip(&v[k + 1..]) {
            let bv = beta * vi;
            for (x, wj) in row[k + 1..].iter_mut().zip(&w[k + 1..]) {
                *x -= bv * wj;
            }
        }
        // A ← A·P on columns k+1.., every row.
        let vk = &v[k + 1..];
        for row in a.iter_mut() {
            let tail = &mut row[k + 1..];
            let s = beta * tail.iter().zip(vk).map(|(x, y)| x * y).sum::<f64>();
            for (x, y) in tail.iter_mut().zip(vk) {
                *x -= s * y;
            }
        }
    }
}

/// The eigenvalues of the 2 × 2 block `[[a, b], [c, d]]` as `(re, im)` pairs, a complex pair
/// with `im > 0` first (the standardised form of `dlanv2`: real roots by the cancellation-free
/// formula `λ₂ = d − bc/z`).
fn eigenvalues_2x2(a: f64, b: f64, c: f64, d: f64) -> [(f64, f64); 2] {
    let p = 0.5 * (a - d);
    let bc = b * c;
    let disc = p * p + bc;
    if disc >= 0.0 {
        let r = disc.sqrt();
        let z = if p >= 0.0 { p + r } else { p - r };
        if z == 0.0 {
            [(d, 0.0), (d, 0.0)]
        } else {
            [(d + z, 0.0), (d - bc / z, 0.0)]
        }
    } else {
        let im = (-disc).sqrt();
        [(d + p, im), (d + p, -im)]
    }
}

/// A reflector `I − β·v·vᵀ` with `v = (1, v₁, v₂)` taking `(x, y, z)` to a multiple of e₁;
/// `None` when the vector is already one.
fn reflector3(x: f64, y: f64, z: f64) -> Option<(f64, f64, f64)> {
    let scale = x.abs() + y.abs() + z.abs();
    if scale == 0.0 || (y == 0.0 && z == 0.0) {
        return None;
    }
    let (x, y, z) = (x / scale, y / scale, z / scale);
    let norm = (x * x + y * y + z * z).sqrt();
    let alpha = if x > 0.0 { -norm } else { norm };
    let v0 = x - alpha;
    // β = 2/(vᵀv) for v = (v0, y, z) scaled to v0 = 1: β' = β·v0², vᵀv = 2·norm·|v0|.
    Some((-v0 / alpha, y / v0, z / v0))
}

/// One Francis double-shift step on the window `lo..=hi` (at least 3 × 3) of the Hessenberg
/// matrix `h`, with the shifts the roots of `s² − trace·s + det` (Golub & Van Loan 2013,
/// Alg. 7.5.1): chases the bulge down the window by 3 × 3 reflectors and a final 2 × 2 one.
fn francis_step<const N: usize>(h: &mut [[f64; N]; N], lo: usize, hi: usize, trace: f64, det: f64) {
    let h00 = h[lo][lo];
    let h10 = h[lo + 1][lo];
    let mut x = h00 * h00 + h[lo][lo + 1] * h10 - trace * h00 + det;
    let mut y = h10 * (h00 + h[lo + 1][lo + 1] - trace);
    let mut z = h10 * h[lo + 2][lo + 1];
    for k in lo..hi {
        let three = k + 2 <= hi;
        if !three {
            z = 0.0;
        }
        if let Some((beta, v1, v2)) = reflector3(x, y, z) {
            let first = if k > lo { k - 1 } else { lo };
            let (top, rest) = h.split_at_mut(k + 1);
            let r0 = &mut top[k][first..=hi];
            let (r1, rest) = rest.split_first_mut().expect("k < hi");
            let r1 = &mut r1[first..=hi];
            if three {
                let r2 = &mut rest[0][first..=hi];
                for ((a, b), c) in r0.iter_mut().zip(r1.iter_mut()).zip(r2.iter_mut()) {
                    let s = beta * (*a + v1 * *b + v2 * *c);
                    *a -= s;
                    *b -= s * v1;
                    *c -= s * v2;
                }
                for row in h.iter_mut().take((k + 3).min(hi) + 1).skip(lo) {
                    let r = &mut row[k..k + 3];
                    let s = beta * (r[0] + v1 * r[1] + v2 * r[2]);
                    r[0] -= s;
                    r[1] -= s * v1;
                    r[2] -= s * v2;
                }
            } else {
                for (a, b) in r0.iter_mut().zip(r1.iter_mut()) {
                    let s = beta * (*a + v1 * *b);
                    *a -= s;
                    *b -= s * v1;
                }
                for row in h.iter_mut().take(hi + 1).skip(lo) {
                    let r = &mut row[k..k + 2];
                    let s = beta * (r[0] + v1 * r[1]);
                    r[0] -= s;
                    r[1] -= s * v1;
                }
            }
            // The bulge's column below the subdiagonal is zero by construction.
            if k > lo {
                h[k + 1][k - 1] = 0.0;
                if three {
                    h[k + 2][k - 1] = 0.0;
                }
            }
        }
        if k + 1 < hi {
            x = h[k + 1][k];
            y = h[k + 2][k];
            z = if k + 3 <= hi { h[k + 3][k] } else { 0.0 };
        }
    }
}

/// The eigenvalues of `a` as `(re, im)` pairs, in no particular order; `a` is overwritten.
/// Work is bounded by a number of QR steps, not by time.
pub fn eigenvalues<const N: usize>(
    a: &mut [[f64; N]; N],
    out: &mut [(f64, f64); N],
) -> Result<(), NoConvergence> {
    hessenberg(a);
    let norm: f64 = a.iter().flatten().map(|v| v.abs()).sum();
    let mut hi = N;
    let mut since_deflation = 0;
    let mut steps = 0;
    while hi > 0 {
        let top = hi - 1;
        // The lowest row of the unreduced window ending at `top`.
        let mut lo = top;
        while lo > 0 {
            let mut s = a[lo - 1][lo - 1].abs() + a[lo][lo].abs();
            if s == 0.0 {
                s = norm;
            }
            if a[lo][lo - 1].abs() <= f64::EPSILON * s {
                a[lo][lo - 1] = 0.0;
                break;
            }
            lo -= 1;
        }
        if lo == top {
            out[top] = (a[top][top], 0.0);
            hi -= 1;
            since_deflation = 0;
            continue;
        }
        if lo + 1 == top {
            let pair = eigenvalues_2x2(a[lo][lo], a[lo][top], a[top][lo], a[top][top]);
            out[lo] = pair[0];
            out[top] = pair[1];
            hi -= 2;
            since_deflation = 0;
            continue;
        }
        if steps == STEPS_PER_ROW * N {
            return Err(NoConvergence);
        }
        steps += 1;
        since_deflation += 1;
        let (trace, det) = if since_deflation % EXCEPTIONAL_EVERY == 0 {
            // dlahqr's exceptional shift: a 2 × 2 block unrelated to the trailing one.
            let s = a[top][top - 1].abs() + a[top - 1][top - 2].abs();
            let h11 = 0.75 * s + a[top][top];
            (2.0 * h11, h11 * h11 + 0.4375 * s * s)
        } else {
            let (p, q) = (a[top - 1][top - 1], a[top][top]);
            (p + q, p * q - a[top - 1][top] * a[top][top - 1])
        };
        francis_step(a, lo, top, trace, det);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn sorted(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        v
    }

    /// Random 24 × 24 matrices: the same eigenvalues as nalgebra's Schur form, to 1e-9
    /// relative to the matrix norm (both backward stable; well-separated random spectra).
    #[test]
    fn matches_a_general_schur_form() {
        let mut g = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..20 {
            let m = nalgebra::SMatrix::<f64, 24, 24>::from_fn(|_, _| g.random_range(-1.0..1.0));
            let mut a = [[0.0; 24]; 24];
            for (i, row) in a.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v = m[(i, j)];
                }
            }
            let mut ours = [(0.0, 0.0); 24];
            eigenvalues(&mut a, &mut ours).unwrap();
            let theirs: Vec<(f64, f64)> = m
                .complex_eigenvalues()
                .iter()
                .map(|c| (c.re, c.im))
                .collect();
            let (ours, theirs) = (sorted(ours.to_vec()), sorted(theirs));
            for (a, b) in ours.iter().zip(&theirs) {
                assert!(
                    (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9,
                    "{a:?} vs {b:?}"
                );
            }
        }
    }

    /// A companion matrix of a polynomial with known real and complex roots, including the
    /// 3 × 3 and 2 × 2 ends of the window and exact zeros on the subdiagonal.
    #[test]
    fn finds_known_roots() {
        // (x − 1)(x − 2)(x + 3)(x² + 1)(x − 0.5) expanded: companion of monic degree 6.
        let roots_re = [1.0, 2.0, -3.0, 0.5];
        let mut p = vec![1.0];
        let mul = |p: &Vec<f64>, q: &[f64]| {
            let mut r = vec![0.0; p.len() + q.len() - 1];
            for (i, a) in p.iter().enumerate() {
                for (j, b) in q.iter().enumerate() {
                    r[i + j] += a * b;
                }
            }
            r
        };
        for r in roots_re {
            p = mul(&p, &[1.0, -r]);
        }
        p = mul(&p, &[1.0, 0.0, 1.0]);
        let mut a = [[0.0; 6]; 6];
        for (j, c) in p[1..].iter().enumerate() {
            a[0][j] = -c;
        }
        for i in 1..6 {
            a[i][i - 1] = 1.0;
        }
        let mut out = [(0.0, 0.0); 6];
        eigenvalues(&mut a, &mut out).unwrap();
        let got = sorted(out.to_vec());
        let want = sorted(vec![
            (-3.0, 0.0),
            (0.0, -1.0),
            (0.0, 1.0),
            (0.5, 0.0),
            (1.0, 0.0),
            (2.0, 0.0),
        ]);
        for (a, b) in got.iter().zip(&want) {
            assert!(
                (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                "{a:?} vs {b:?}"
            );
        }
        let mut diagonal = [[0.0; 3]; 3];
        diagonal[0][0] = 4.0;
        diagonal[1][1] = -1.0;
        diagonal[2][2] = 2.5;
        let mut out = [(0.0, 0.0); 3];
        eigenvalues(&mut diagonal, &mut out).unwrap();
        assert_eq!(
            sorted(out.to_vec()),
            vec![(-1.0, 0.0), (2.5, 0.0), (4.0, 0.0)]
        );
    }
}
