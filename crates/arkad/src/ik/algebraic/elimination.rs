//! Elimination of θ₁, θ₂ and the 12 × 12 quadratic matrix polynomial in `x₃ = tan(θ₃/2)`.
//!
//! The 14 equations read `P(θ₃)·m₄₅ = Q·m₁₂` with `m₄₅ = φ(θ₄) ⊗ φ(θ₅)` (9 products, the
//! last being 1), `m₁₂` the 8 non-constant products of `φ(θ₁) ⊗ φ(θ₂)` and Q (14 × 8) the
//! right side's coefficients (the constant one moved to the left). With N (6 × 14) an
//! orthonormal basis of the left null space of Q (from a Householder QR), `N·P(θ₃)·m₄₅ = 0`
//! are 6 equations free of θ₁, θ₂ (Raghavan & Roth 1993, §4; Manocha & Canny 1994, eq. 4,
//! who pick 8 of the 14 rows instead — the orthogonal projection is the better-conditioned
//! choice).
//!
//! The half-angle substitution `cos θ = (1 − x²)/(1 + x²)`, `sin θ = 2x/(1 + x²)` and
//! multiplication by `(1 + x₃²)(1 + x₄²)(1 + x₅²)` turn them into 6 polynomials of degree 2 in
//! each of x₃, x₄, x₅; multiplied once more by x₄, the 12 equations are
//!
//! ```text
//! Σ(x₃)·v = (Σ₂x₃² + Σ₁x₃ + Σ₀)·v = 0,   v = [x₄ⁱ x₅ʲ],  i = 0…3, j = 0…2  (index 3i + j)
//! ```
//!
//! (Manocha & Canny 1994, eqs. 5 and 14): x₃ is a root of `det Σ(x₃)`, of degree 24, whose 8
//! roots `x₃ = ±i` (multiplicity 4 each) are spurious; the other 16 are the solutions.

use nalgebra::{SMatrix, SVector};

use super::equations::{Coefficients, EQUATIONS};

/// A 12 × 12 matrix.
pub type Matrix12 = SMatrix<f64, 12, 12>;

/// The elimination of θ₁, θ₂ for one target.
#[derive(Debug, Clone)]
pub struct Elimination {
    /// Orthonormal basis of the left null space of Q, as rows.
    pub null: SMatrix<f64, 6, EQUATIONS>,
    /// Orthonormal basis of the range of Q (the first 8 columns of the QR's orthogonal factor).
    pub range: SMatrix<f64, EQUATIONS, 8>,
    /// The triangular factor: `Q = range·r`.
    pub r: SMatrix<f64, 8, 8>,
    /// `min |r_kk| / max |r_kk|`: how far Q is from losing rank (1 at best, 0 singular).
    pub rank_ratio: f64,
}

/// The QR factorisation of Q (columns 1…8 of the right side) by 8 Householder reflectors,
/// their product formed as the square orthogonal factor (Golub & Van Loan 2013, Alg. 5.2.1
/// and §5.1.6, backward accumulation): its last 6 columns span the left null space.
pub fn eliminate(rhs: &Coefficients) -> Elimination {
    const M: usize = EQUATIONS;
    // Column-major copy of Q: a[c][r].
    let mut a = [[0.0; M]; 8];
    for (c, col) in a.iter_mut().enumerate() {
        for (r, x) in col.iter_mut().enumerate() {
            *x = rhs[(r, c + 1)];
        }
    }
    // Reflector k: I − β_k·v_k·v_kᵀ with v_k zero above row k.
    let mut v = [[0.0; M]; 8];
    let mut beta = [0.0; 8];
    let mut r = SMatrix::<f64, 8, 8>::zeros();
    for k in 0..8 {
        let norm2: f64 = a[k][k..].iter().map(|x| x * x).sum();
        let norm = norm2.sqrt();
        let x0 = a[k][k];
        let alpha = if x0 > 0.0 { -norm } else { norm };
        if norm > 0.0 {
            v[k][k..].copy_from_slice(&a[k][k..]);
            v[k][k] -= alpha;
            // vᵀv = 2(‖x‖² − α·x₀).
            beta[k] = 1.0 / (norm2 - alpha * x0);
            for c in k + 1..8 {
                let s = beta[k]
                    * v[k][k..]
                        .iter()
                        .zip(&a[c][k..])
                        .map(|(p, q)| p * q)
                        .sum::<f64>();
                for (x, y) in a[c][k..].iter_mut().zip(&v[k][k..]) {
                    *x -= s * y;
                }
            }
        }
        r[(k, k)] = alpha;
        for c in k + 1..8 {
            r[(k, c)] = a[c][k];
        }
    }
    // The orthogonal factor H₁⋯H₈, column by column (columns as rows of `q`).
    let mut q = [[0.0; M]; M];
    for (c, col) in q.iter_mut().enumerate() {
        col[c] = 1.0;
        for k in (0..8).rev() {
            let s = beta[k]
                * v[k][k..]
                    .iter()
                    .zip(&col[k..])
                    .map(|(p, x)| p * x)
                    .sum::<f64>();
            for (x, y) in col[k..].iter_mut().zip(&v[k][k..]) {
                *x -= s * y;
            }
        }
    }
    let diag: SVector<f64, 8> = r.diagonal().map(f64::abs);
    let rank_ratio = if diag.max() > 0.0 {
        diag.min() / diag.max()
    } else {
        0.0
    };
    Elimination {
        null: SMatrix::from_fn(|i, e| q[8 + i][e]),
        range: SMatrix::from_fn(|e, c| q[c][e]),
        r,
        rank_ratio,
    }
}

/// `(1 + x²)·φ(θ)` as polynomials in x: row b holds the coefficients of `x⁰, x¹, x²`.
pub const HALF_ANGLE: [[f64; 3]; 3] = [[1.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 2.0, 0.0]];

/// `(Σ₀, Σ₁, Σ₂)` of the module docs from the left-side coefficients `lhs` (over φ(θ₃)) and the
/// right side `rhs`.
pub fn sigma(
    lhs: &[Coefficients; 3],
    rhs: &Coefficients,
    null: &SMatrix<f64, 6, EQUATIONS>,
) -> [Matrix12; 3] {
    // E_a = N·G_a (6 × 9); the right side's constant moves to the left's constant column.
    let mut e = [SMatrix::<f64, 6, 9>::zeros(); 3];
    for a in 0..3 {
        e[a] = null * lhs[a];
    }
    let nr0 = null * rhs.column(0);
    for row in 0..6 {
        e[0][(row, 0)] -= nr0[row];
    }
    // (1 + x₃²)·E(θ₃) = (E₀ − E₁)x₃² + 2E₂x₃ + (E₀ + E₁).
    let c = [e[0] + e[1], e[2] * 2.0, e[0] - e[1]];
    let mut out = [Matrix12::zeros(); 3];
    for (k, ck) in c.iter().enumerate() {
        for row in 0..6 {
            for b in 0..3 {
                for cc in 0..3 {
                    let coef = ck[(row, 3 * b + cc)];
                    if coef == 0.0 {
                        continue;
                    }
                    for (i, &ti) in HALF_ANGLE[b].iter().enumerate() {
                        for (j, &tj) in HALF_ANGLE[cc].iter().enumerate() {
                            let w = coef * ti * tj;
                            if w != 0.0 {
                                out[k][(row, 3 * i + j)] += w;
                                out[k][(row + 6, 3 * (i + 1) + j)] += w;
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

/// `Σ(x₃)/(1 + x₃²)` written with `(s, c) = (sin θ₃/2, cos θ₃/2)`: `Σ₂s² + Σ₁sc + Σ₀c²`,
/// finite at θ₃ = π.
pub fn sigma_at(s: &[Matrix12; 3], half: f64) -> Matrix12 {
    let (sn, cs) = half.sin_cos();
    s[2] * (sn * sn) + s[1] * (sn * cs) + s[0] * (cs * cs)
}
