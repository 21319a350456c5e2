//! From a root θ₃ to all six angles, refined by Newton's method.
//!
//! 1. θ₄, θ₅: the null vector `v ∝ [x₄ⁱ x₅ʲ]` of `Σ̃(θ₃)` is the right singular vector of its
//!    smallest singular value (Manocha & Canny 1994, §V-C). Each ratio of neighbouring entries
//!    is `x₄` (or `x₅`); the pair of largest magnitude is used, as an angle
//!    `θ₄ = 2·atan2(v₍ᵢ₊₁₎ⱼ, vᵢⱼ)`, which stays exact for θ₄ near π.
//! 2. θ₁, θ₂: the 14 equations are linear in the 8 products `m₁₂`; least squares with the QR
//!    of the elimination, then `θ₁ = atan2(s₁, c₁)`, `θ₂ = atan2(s₂, c₂)` (§V-D).
//! 3. θ₆ from `Rz(θ₆) = (A₁⋯A₅)⁻¹·H·K₆⁻¹`.
//! 4. A few Newton-Raphson steps on the closure equations with the geometric Jacobian
//!    (Siciliano et al. 2009, §3.7.1 eq. 3.72 and §3.1 eq. 3.30) bring the angles to round-off
//!    (§V-E).
//!
//! **Condition of θ₃.** For unit left and right null vectors u, v of `Σ̃(h)` (h = θ₃/2), a
//! relative perturbation ε of the coefficients moves the root by at most `κ·ε` with
//!
//! ```text
//! κ = 2·(‖Σ₂‖ sin²h + ‖Σ₁‖ |sin h cos h| + ‖Σ₀‖ cos²h) / |uᵀ·Σ̃′(h)·v|    (rad)
//! ```
//!
//! (first-order perturbation of a simple eigenvalue of a homogeneous matrix polynomial:
//! Tisseur 2000, *Backward error and condition of polynomial eigenvalue problems*, Lin. Alg.
//! Appl. 309, Thm. 5; Dedieu & Tisseur 2003 for the homogeneous form; Frobenius norms). It is
//! infinite at a double root — two solutions merging at a singular configuration.

use nalgebra::{Matrix6, SVector, Vector3, Vector6};

use super::chain::DhChain;
use super::elimination::{sigma_at, Elimination, Matrix12};
use super::equations::{phi, phi2, Coefficients, EQUATIONS};
use crate::spatial::{log_so3, Transform};

/// Newton steps at most.
const NEWTON_STEPS: usize = 12;
/// Newton stops when the closure error (m in units of the scale, rad) is below this.
const NEWTON_TOLERANCE: f64 = 1e-15;
/// A Newton step shorter than this (rad) ends the iteration: the next would be of order its
/// square, below round-off (`refine`).
const CONVERGED_STEP: f64 = 1e-9;
/// A Newton step longer than this (rad) means the start was not near a solution.
const NEWTON_MAX_STEP: f64 = 0.5;

/// Inverse-iteration steps for each null vector: from a start with a component along the null
/// vector, each step multiplies the error by `σ₁₂/σ₁₁` (about 1e-8 at a root computed to 10
/// digits), so two reach round-off.
const INVERSE_ITERATIONS: usize = 2;

/// All six DH angles of one root, before the final check.
#[derive(Debug, Clone, Copy)]
pub struct Candidate {
    /// DH angles θ₁…θ₆ (rad).
    pub theta: [f64; 6],
    /// κ of the module docs (rad per unit relative perturbation).
    pub condition: f64,
}

/// The Frobenius norms of `Σ₀, Σ₁, Σ₂`, for κ.
pub fn norms(sigma: &[Matrix12; 3]) -> [f64; 3] {
    std::array::from_fn(|k| sigma[k].norm())
}

/// κ of the module docs for unit left and right null vectors `u`, `v` of `Σ̃(half)`.
fn condition_number(
    sigma: &[Matrix12; 3],
    norms: &[f64; 3],
    half: f64,
    u: &SVector<f64, 12>,
    v: &SVector<f64, 12>,
) -> f64 {
    let (sn, cs) = half.sin_cos();
    let scale = norms[2] * sn * sn + norms[1] * (sn * cs).abs() + norms[0] * cs * cs;
    // uᵀ·Σ̃′(h)·v without forming Σ̃′.
    let d = (2.0 * sn * cs * u.dot(&(sigma[2] * v)) + (cs * cs - sn * sn) * u.dot(&(sigma[1] * v))
        - 2.0 * sn * cs * u.dot(&(sigma[0] * v)))
    .abs();
    if d > 0.0 {
        2.0 * scale / d
    } else {
        f64::INFINITY
    }
}

/// Condition and gap of `Σ̃` at the half angle `half` by its singular value decomposition (the
/// reference measure, for tests on the generating configuration).
pub fn conditioning(sigma: &[Matrix12; 3], half: f64) -> (f64, f64, SVector<f64, 12>) {
    let m = sigma_at(sigma, half);
    let svd = m.svd(true, true);
    let sv = svd.singular_values;
    let mut order: [usize; 12] = std::array::from_fn(|i| i);
    order.sort_by(|&a, &b| sv[a].total_cmp(&sv[b]));
    let (kmin, k2) = (order[0], order[1]);
    let smax = sv[order[11]];
    let u = svd.u.expect("requested").column(kmin).into_owned();
    let v = svd.v_t.expect("requested").row(kmin).transpose();
    let condition = condition_number(sigma, &norms(sigma), half, &u, &v);
    let gap = if smax > 0.0 { sv[k2] / smax } else { 0.0 };
    (condition, gap, v)
}

/// The LU factors of a 12 × 12 matrix with partial pivoting (Golub & Van Loan 2013, Alg.
/// 3.4.1); an exactly zero pivot is replaced by `ε·max|m_ij|`, so that the nearly singular
/// matrices of inverse iteration always factor.
struct Lu12 {
    lu: [[f64; 12]; 12],
    /// Row i of the factors is row `perm[i]` of the matrix.
    perm: [usize; 12],
}

impl Lu12 {
    fn new(m: &Matrix12) -> Self {
        let mut lu = [[0.0; 12]; 12];
        let mut big = 0.0_f64;
        for (i, row) in lu.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = m[(i, j)];
                big = big.max(x.abs());
            }
        }
        let tiny = f64::EPSILON * big.max(f64::MIN_POSITIVE);
        let mut perm: [usize; 12] = std::array::from_fn(|i| i);
        for k in 0..12 {
            let mut p = k;
            for i in k + 1..12 {
                if lu[i][k].abs() > lu[p][k].abs() {
                    p = i;
                }
            }
            lu.swap(k, p);
            perm.swap(k, p);
            if lu[k][k] == 0.0 {
                lu[k][k] = tiny;
            }
            let (upper, lower) = lu.split_at_mut(k + 1);
            let row_k = &upper[k];
            let pivot = row_k[k];
            for row in lower.iter_mut() {
                let l = row[k] / pivot;
                row[k] = l;
                for (x, y) in row[k + 1..].iter_mut().zip(&row_k[k + 1..]) {
                    *x -= l * y;
                }
            }
        }
        Self { lu, perm }
    }

    /// x with `M·x = b`.
    fn solve(&self, b: &SVector<f64, 12>) -> SVector<f64, 12> {
        let mut x = SVector::<f64, 12>::from_fn(|i, _| b[self.perm[i]]);
        for i in 0..12 {
            let mut s = x[i];
            for j in 0..i {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s;
        }
        for i in (0..12).rev() {
            let mut s = x[i];
            for j in i + 1..12 {
                s -= self.lu[i][j] * x[j];
            }
            x[i] = s / self.lu[i][i];
        }
        x
    }

    /// x with `Mᵀ·x = b`.
    fn solve_transpose(&self, b: &SVector<f64, 12>) -> SVector<f64, 12> {
        let mut w = *b;
        for i in 0..12 {
            let mut s = w[i];
            for j in 0..i {
                s -= self.lu[j][i] * w[j];
            }
            w[i] = s / self.lu[i][i];
        }
        for i in (0..12).rev() {
            let mut s = w[i];
            for j in i + 1..12 {
                s -= self.lu[j][i] * w[j];
            }
            w[i] = s;
        }
        let mut x = SVector::<f64, 12>::zeros();
        for i in 0..12 {
            x[self.perm[i]] = w[i];
        }
        x
    }
}

/// Unit right and left null vectors `(v, u)` of `Σ̃(half)` by inverse iteration on its LU
/// factors (Golub & Van Loan 2013, §7.6.1), from a fixed start: a dozen triangular solves
/// instead of a singular value decomposition.
fn null_vectors(sigma: &[Matrix12; 3], half: f64) -> (SVector<f64, 12>, SVector<f64, 12>) {
    let lu = Lu12::new(&sigma_at(sigma, half));
    // Any start not orthogonal to the null vectors; an irregular one avoids the equations'
    // symmetries.
    let start = SVector::<f64, 12>::from_fn(|i, _| 0.5 + (0.618_034 * (i + 1) as f64).fract());
    let (mut v, mut u) = (start.normalize(), start.normalize());
    for _ in 0..INVERSE_ITERATIONS {
        v = lu.solve(&v);
        v /= v.norm();
        u = lu.solve_transpose(&u);
        u /= u.norm();
    }
    (v, u)
}

/// The six angles for the root `half = θ₃/2`, refined; `None` when Newton's method does not
/// converge from the back-substituted start. `norms` are [`norms`] of `sigma`.
#[allow(clippy::too_many_arguments)]
pub fn back_substitute(
    chain: &DhChain,
    hand: &Transform,
    sigma: &[Matrix12; 3],
    norms: &[f64; 3],
    lhs: &[Coefficients; 3],
    rhs: &Coefficients,
    elim: &Elimination,
    half: f64,
) -> Option<Candidate> {
    let (v, u) = null_vectors(sigma, half);
    let condition = condition_number(sigma, norms, half, &u, &v);
    let theta3 = 2.0 * half;
    // θ₄ from ratios v[3(i+1)+j] / v[3i+j], θ₅ from v[3i+j+1] / v[3i+j].
    let mut best4 = (0.0, 0.0, -1.0);
    for i in 0..3 {
        for j in 0..3 {
            let (lo, hi) = (v[3 * i + j], v[3 * (i + 1) + j]);
            let m = lo * lo + hi * hi;
            if m > best4.2 {
                best4 = (lo, hi, m);
            }
        }
    }
    let mut best5 = (0.0, 0.0, -1.0);
    for i in 0..4 {
        for j in 0..2 {
            let (lo, hi) = (v[3 * i + j], v[3 * i + j + 1]);
            let m = lo * lo + hi * hi;
            if m > best5.2 {
                best5 = (lo, hi, m);
            }
        }
    }
    let theta4 = 2.0 * best4.1.atan2(best4.0);
    let theta5 = 2.0 * best5.1.atan2(best5.0);
    // P(θ₃)·m₄₅ − (constant of the right side) = Q·m₁₂.
    let m45 = phi2(theta4, theta5);
    let f3 = phi(theta3);
    let mut b = nalgebra::SVector::<f64, EQUATIONS>::zeros();
    for (a, g) in lhs.iter().enumerate() {
        for (k, &m) in m45.iter().enumerate() {
            b += g.column(k) * (f3[a] * m);
        }
    }
    b -= rhs.column(0);
    let m12 = elim
        .r
        .solve_upper_triangular(&(elim.range.transpose() * b))?;
    // m₁₂ = (c₂, s₂, c₁, c₁c₂, c₁s₂, s₁, s₁c₂, s₁s₂).
    let theta1 = m12[5].atan2(m12[2]);
    let theta2 = m12[1].atan2(m12[0]);
    let mut theta = [theta1, theta2, theta3, theta4, theta5, 0.0];
    let t15 = (0..5).fold(Transform::identity(), |t, i| t * chain.link(i, theta[i]));
    let r6 = (t15.inverse() * hand * chain.link(5, 0.0).inverse()).rotation;
    theta[5] = r6[(1, 0)].atan2(r6[(0, 0)]);
    refine(chain, hand, &mut theta).then_some(Candidate { theta, condition })
}

/// Newton-Raphson on `A₁⋯A₆ = H` (module docs, step 4); false when it diverges.
pub fn refine(chain: &DhChain, hand: &Transform, theta: &mut [f64; 6]) -> bool {
    for _ in 0..NEWTON_STEPS {
        let mut t = Transform::identity();
        let mut z = [Vector3::zeros(); 6];
        let mut o = [Vector3::zeros(); 6];
        for i in 0..6 {
            z[i] = t.rotation * Vector3::z();
            o[i] = t.translation.vector;
            t *= chain.link(i, theta[i]);
        }
        let p = t.translation.vector;
        let ep = hand.translation.vector - p;
        let er = log_so3(&(hand.rotation * t.rotation.inverse()));
        let e = Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z);
        if e.norm() <= NEWTON_TOLERANCE {
            return true;
        }
        let mut j = Matrix6::zeros();
        for i in 0..6 {
            let lin = z[i].cross(&(p - o[i]));
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&lin);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&z[i]);
        }
        let Some(step) = j.lu().solve(&e) else {
            return e.norm() < 1e-12;
        };
        if !step.iter().all(|s| s.is_finite()) || step.amax() > NEWTON_MAX_STEP {
            return false;
        }
        for i in 0..6 {
            theta[i] += step[i];
        }
        // Quadratic convergence: a step of δ leaves an error of order δ², below round-off
        // once δ is below √ε·10⁻¹ — the forward-kinematics check that follows confirms it.
        if step.amax() < CONVERGED_STEP {
            return true;
        }
    }
    true
}
