//! The roots of `det Σ(x₃) = 0` as the eigenvalues of a 24 × 24 companion matrix.
//!
//! In the half angle `h = θ₃/2`, `Σ(x₃)/(1 + x₃²) = Σ₂sin²h + Σ₁ sin h cos h + Σ₀cos²h`
//! ([`sigma_at`]). Rotating the half angle by a shift `h₀`, `h = h₀ + ψ`, gives the same form
//! in ψ with coefficients `N₀ = Σ̃(h₀)`, `N₂ = Σ̃(h₀ + π/2)`, `N₁ = 2Σ̃(h₀ + π/4) − N₀ − N₂`;
//! divided by `sin²ψ` it is the quadratic `N₀y² + N₁y + N₂` in `y = cot ψ`. This is Manocha &
//! Canny's random bilinear (Möbius) change of variable (1994, eqs. 16–17) written on the circle:
//! its leading matrix is `Σ̃(h₀)`, regular whenever h₀ is not a root, so the shift is chosen
//! among a few fixed angles for the largest reciprocal condition number of `N₀`, and θ₃ = π (the
//! root at infinity of x₃) needs no special case.
//!
//! With `N₀` inverted, the roots y are the eigenvalues of the companion linearisation
//!
//! ```text
//! C = [ 0          I        ]      C·[v; y·v] = y·[v; y·v]
//!     [ −N₀⁻¹N₂   −N₀⁻¹N₁   ]
//! ```
//!
//! (Gohberg, Lancaster & Rodman, *Matrix Polynomials*, 1982, §1.1; Manocha & Canny 1994,
//! eq. 15), computed by Francis QR iterations on its Hessenberg form, eigenvalues only
//! ([`francis`]).
//!
//! # Deflation of the spurious roots
//!
//! Eight of the 24 eigenvalues are the spurious roots `x₃ = ±i` (4 each), and their
//! eigenvectors are known in advance. At `x₃ = i` the rotation `(1 + x₃²)·Rz(θ₃)` is the rank-one
//! `2(1, i, 0)ᵀ(1, −i, 0)` and the θ₃-free parts vanish, so `Σ(i) = 2N·(G₁ + iG₂)·H` on both
//! blocks of rows, with `G₁, G₂` the left side's cos θ₃, sin θ₃ coefficients and H the
//! half-angle expansion of θ₄, θ₅ ([`elimination`](super::elimination)): its null space contains
//! the null space of `(G₁ + iG₂)·H` stacked over the two monomial windows, a 4-dimensional space
//! that depends on the geometry alone. The rotation `h = h₀ + ψ` fixes the homogeneous points
//! `(1, ±i)`, so `x₃ = i` is `y = −i` and each null vector `v = a + ib` gives the companion's
//! eigenvector `[v; −iv]`: the real 8-dimensional invariant subspace is `{[a; b]}`. With `Z⊥`
//! (24 × 16) an orthonormal basis of its complement, computed once per arm by a singular value
//! decomposition, `Z⊥ᵀ·C·Z⊥` (16 × 16) has the other 16 eigenvalues — orthogonal deflation of a
//! known invariant subspace (Golub & Van Loan 2013, §7.1.4 and Thm. 7.1.6; Saad, *Numerical
//! Methods for Large Eigenvalue Problems*, 2nd ed., 2011, §4.2). Writing `Z⊥ = [P; R]`,
//! `C·Z⊥ = [R; −N₀⁻¹(N₂P + N₁R)]`, so the reduced matrix is
//! `PᵀR − Rᵀ·N₀⁻¹(N₂P + N₁R)`, `PᵀR` precomputed. An arm on which that null space is not
//! cleanly 4-dimensional (a gap below [`DEFLATION_GAP`]) keeps the full 24 × 24 companion.

use nalgebra::{DMatrix, SMatrix};

use super::elimination::{sigma_at, Matrix12, HALF_ANGLE};
use super::equations::Coefficients;
use super::francis;

/// The most real roots (the degree of `det Σ` is 24).
pub const MAX_ROOTS: usize = 24;
/// Candidate shifts of the half angle (rad), tried in order.
const SHIFTS: [f64; 5] = [0.4137, -1.0853, 1.2271, -0.2719, 0.7703];
/// A shift whose leading matrix has at least this reciprocal condition number is taken at once.
const GOOD_RCOND: f64 = 1e-3;
/// Below this reciprocal condition number of the best leading matrix the pencil counts as
/// singular: `det Σ(x₃)` vanishes identically (a continuum of solutions, or a geometry on
/// which the elimination degenerates).
pub const SINGULAR_RCOND: f64 = 1e-13;
/// An eigenvalue y counts as real when `|Im y| ≤ REAL_TOLERANCE·(1 + |y|)`: a simple real root
/// comes out of the real Schur form with zero imaginary part, and a pair of nearly coincident
/// real roots (near a singular configuration) as a complex pair of that order (√ε). Every
/// candidate is verified by forward kinematics afterwards.
pub const REAL_TOLERANCE: f64 = 1e-6;

/// The real roots of one solve.
#[derive(Debug, Clone)]
pub struct Roots {
    /// Half angles `θ₃/2` of the real roots.
    pub half: [f64; MAX_ROOTS],
    /// How many.
    pub len: usize,
    /// Reciprocal condition number (1-norm) of the leading matrix `N₀` used.
    pub leading_rcond: f64,
}

/// Why no roots could be computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RootFailure {
    /// The leading matrix is singular at every shift tried (its best reciprocal condition
    /// number).
    SingularPencil(f64),
    /// The Schur iteration did not converge.
    NoConvergence,
}

/// The spurious null space counts as cleanly separated when its 8 singular values (of the real
/// form) are below `DEFLATION_GAP²` and the other 16 above `DEFLATION_GAP`, relative to the
/// largest.
pub const DEFLATION_GAP: f64 = 1e-6;

/// The complement `Z⊥ = [P; R]` of the spurious roots' invariant subspace (module docs), per arm.
#[derive(Debug, Clone)]
pub struct Deflation {
    /// `P`: the first 12 rows of `Z⊥`.
    top: SMatrix<f64, 12, 16>,
    /// `R`: the last 12 rows of `Z⊥`.
    bottom: SMatrix<f64, 12, 16>,
    /// `PᵀR`.
    top_t_bottom: SMatrix<f64, 16, 16>,
}

impl Deflation {
    /// The deflation for the left-side coefficients `lhs` (over φ(θ₃)); `None` when the
    /// spurious null space is not cleanly 4-dimensional on this arm.
    pub fn new(lhs: &[Coefficients; 3]) -> Option<Self> {
        // (G₁ + iG₂)·H: H[3b + c][3i + j] = HALF_ANGLE[b][i]·HALF_ANGLE[c][j].
        let expand = |g: &Coefficients| {
            let mut out = SMatrix::<f64, 14, 9>::zeros();
            for e in 0..14 {
                for b in 0..3 {
                    for c in 0..3 {
                        let coef = g[(e, 3 * b + c)];
                        for i in 0..3 {
                            for j in 0..3 {
                                out[(e, 3 * i + j)] += coef * HALF_ANGLE[b][i] * HALF_ANGLE[c][j];
                            }
                        }
                    }
                }
            }
            out
        };
        let (re, im) = (expand(&lhs[1]), expand(&lhs[2]));
        // Real form of the stacked complex 28 × 12 system acting on v = a + ib: rows
        // [Re·a − Im·b; Im·a + Re·b] for both monomial windows (columns offset 0 and 3).
        let mut m = DMatrix::<f64>::zeros(56, 24);
        for (block, offset) in [0usize, 3].into_iter().enumerate() {
            for e in 0..14 {
                let (r_re, r_im) = (28 * block + e, 28 * block + 14 + e);
                for k in 0..9 {
                    let col = offset + k;
                    m[(r_re, col)] = re[(e, k)];
                    m[(r_re, 12 + col)] = -im[(e, k)];
                    m[(r_im, col)] = im[(e, k)];
                    m[(r_im, 12 + col)] = re[(e, k)];
                }
            }
        }
        let svd = m.svd(false, true);
        let v_t = svd.v_t?;
        let sv = svd.singular_values;
        let mut order: Vec<usize> = (0..24).collect();
        order.sort_by(|&a, &b| sv[b].total_cmp(&sv[a]));
        let largest = sv[order[0]];
        if !(largest > 0.0
            && sv[order[15]] >= DEFLATION_GAP * largest
            && sv[order[16]] <= DEFLATION_GAP * DEFLATION_GAP * largest)
        {
            return None;
        }
        let mut top = SMatrix::<f64, 12, 16>::zeros();
        let mut bottom = SMatrix::<f64, 12, 16>::zeros();
        for (col, &k) in order[..16].iter().enumerate() {
            for r in 0..12 {
                top[(r, col)] = v_t[(k, r)];
                bottom[(r, col)] = v_t[(k, 12 + r)];
            }
        }
        Some(Self {
            top_t_bottom: top.transpose() * bottom,
            top,
            bottom,
        })
    }
}

fn norm1(m: &Matrix12) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The real roots θ₃/2 of `det Σ = 0` (see the module docs), by the deflated 16 × 16 problem
/// when `deflation` is given, else by the full companion matrix.
pub fn roots(sigma: &[Matrix12; 3], deflation: Option<&Deflation>) -> Result<Roots, RootFailure> {
    // (rcond, h₀, N₀⁻¹) of the best shift so far.
    let mut best: Option<(f64, f64, Matrix12)> = None;
    for &h0 in &SHIFTS {
        let n0 = sigma_at(sigma, h0);
        let (rcond, inv) = match n0.try_inverse() {
            Some(inv) => {
                let n = norm1(&n0) * norm1(&inv);
                if n.is_finite() && n > 0.0 {
                    (1.0 / n, inv)
                } else {
                    (0.0, inv)
                }
            }
            None => (0.0, Matrix12::zeros()),
        };
        if best.as_ref().is_none_or(|b| rcond > b.0) {
            best = Some((rcond, h0, inv));
        }
        if rcond >= GOOD_RCOND {
            break;
        }
    }
    let (rcond, h0, inv) = best.expect("at least one shift");
    if !(rcond >= SINGULAR_RCOND) {
        return Err(RootFailure::SingularPencil(rcond));
    }
    let quarter = std::f64::consts::FRAC_PI_4;
    let n0 = sigma_at(sigma, h0);
    let n2 = sigma_at(sigma, h0 + 2.0 * quarter);
    let n1 = sigma_at(sigma, h0 + quarter) * 2.0 - n0 - n2;
    let mut eig = [(0.0, 0.0); 24];
    let count = match deflation {
        Some(d) => {
            let x = inv * (n2 * d.top + n1 * d.bottom);
            let t = d.top_t_bottom - d.bottom.transpose() * x;
            let mut c = [[0.0; 16]; 16];
            for (i, row) in c.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v = t[(i, j)];
                }
            }
            let mut e16 = [(0.0, 0.0); 16];
            francis::eigenvalues(&mut c, &mut e16).map_err(|_| RootFailure::NoConvergence)?;
            eig[..16].copy_from_slice(&e16);
            16
        }
        None => {
            let a = inv * n2;
            let b = inv * n1;
            let mut c = [[0.0; 24]; 24];
            for i in 0..12 {
                c[i][12 + i] = 1.0;
                for j in 0..12 {
                    c[12 + i][j] = -a[(i, j)];
                    c[12 + i][12 + j] = -b[(i, j)];
                }
            }
            francis::eigenvalues(&mut c, &mut eig).map_err(|_| RootFailure::NoConvergence)?;
            24
        }
    };
    let mut out = Roots {
        half: [0.0; MAX_ROOTS],
        len: 0,
        leading_rcond: rcond,
    };
    for &(re, im) in &eig[..count] {
        if is_real(re, im) {
            // ψ = arccot y in (0, π).
            out.half[out.len] = h0 + 1.0_f64.atan2(re);
            out.len += 1;
        }
    }
    Ok(out)
}

fn is_real(re: f64, im: f64) -> bool {
    im >= 0.0 && im <= REAL_TOLERANCE * (1.0 + re.hypot(im))
}
