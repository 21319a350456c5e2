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

use super::elimination::{sigma_at, Matrix12};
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

fn norm1(m: &Matrix12) -> f64 {
    m.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The real roots θ₃/2 of `det Σ = 0` (see the module docs).
pub fn roots(sigma: &[Matrix12; 3]) -> Result<Roots, RootFailure> {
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
    let mut eig = [(0.0, 0.0); 24];
    francis::eigenvalues(&mut c, &mut eig).map_err(|_| RootFailure::NoConvergence)?;
    let mut out = Roots {
        half: [0.0; MAX_ROOTS],
        len: 0,
        leading_rcond: rcond,
    };
    for &(re, im) in &eig {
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
