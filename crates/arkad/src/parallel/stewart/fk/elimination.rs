//! Every assembly of a 6-3 Stewart-Gough platform by elimination to one univariate polynomial
//! of degree 16.
//!
//! # Derivation
//!
//! In a 6-3 platform the legs meet in pairs at three platform points `P₀, P₁, P₂`. The pair
//! at `Pₖ` joins base points `Aₖ, Bₖ` with lengths `aₖ, bₖ`, so `Pₖ` lies on the circle where
//! the spheres `‖P − Aₖ‖ = aₖ` and `‖P − Bₖ‖ = bₖ` meet: with `d = ‖Bₖ − Aₖ‖`,
//! `u = (Bₖ − Aₖ)/d`, `s = (aₖ² − bₖ² + d²)/(2d)`,
//!
//! ```text
//! Pₖ(θₖ) = Cₖ + ρₖ (cos θₖ vₖ + sin θₖ wₖ),   Cₖ = Aₖ + s u,  ρₖ² = aₖ² − s²,       (1)
//! ```
//!
//! `(u, vₖ, wₖ)` orthonormal. The platform is rigid: `‖Pⱼ − Pₖ‖² = Dⱼₖ²` for its three sides.
//! Substituting (1), each side gives a trigonometric equation, bilinear in
//! `(cos θⱼ, sin θⱼ)` and `(cos θₖ, sin θₖ)`; the tangent half-angle substitution
//! `tₖ = tan(θₖ/2)` and multiplication by `(1 + tⱼ²)(1 + tₖ²)` turn it into a polynomial
//! `fⱼₖ(tⱼ, tₖ)` of degree 2 in each variable (Innocenti & Parenti-Castelli, "Direct position
//! analysis of the Stewart platform mechanism", *Mech. Mach. Theory* 25(6), 1990; Nanua,
//! Waldron & Murthy, "Direct kinematic solution of a Stewart platform", *IEEE TRA* 6(4), 1990;
//! Merlet, *Parallel Robots*, 2006, §4.5). Then Sylvester resultants eliminate the other
//! two unknowns:
//!
//! ```text
//! R(t₀, t₂) = Res_t₁( f₀₁(t₀, t₁), f₁₂(t₁, t₂) )        degree 4 in t₀ and in t₂
//! U(t₀)     = Res_t₂( R(t₀, t₂),   f₂₀(t₂, t₀) )         degree 2·4 + 4·2 = 16 in t₀
//! ```
//!
//! No extraneous factor appears because `f₂₀` does not involve `t₁`, so the 16 roots of `U`
//! are the 16 complex assemblies, which come in mirror pairs when the base points are
//! coplanar. Each root gives `t₁` and `t₂` as the common roots of the quadratics, hence the
//! three points and the pose; real roots are polished by Newton's method on all six legs.
//!
//! # Numerics
//!
//! `U` is not expanded symbolically: it is evaluated at 32 points on the unit circle (each
//! value a 6×6 complex Sylvester determinant, with the resultant of two quadratics written out
//! for `R`) and interpolated by the inverse DFT, which is perfectly conditioned; coefficients
//! 17–31 vanish to round-off, a check of the degree. The reference direction `vₖ` of each
//! circle is turned by a fixed irrational-looking angle so that no assembly sits at
//! `θ = π` (`t = ∞`). Roots come from the Aberth-Ehrlich iteration and are refined against the
//! directly evaluated `U`.

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::assemblies::{
    polish, push_distinct, sort_assemblies, AllSolutionsMethod, StewartAssemblies,
};
use super::check_leg_lengths;
use super::newton::NewtonFkSettings;
use crate::error::{Error, Result};
use crate::numeric::polynomial::{
    circle_points, eval, eval_with_derivative, interpolate_on_circle, mul, quadratic_roots, roots,
};
use crate::numeric::C64;
use crate::parallel::stewart::{pose_from_parts, StewartPlatform};

/// The degree of the eliminant: the number of complex assemblies of a generic 6-3 platform.
pub const SIX_THREE_SOLUTIONS: usize = 16;

/// Number of samples of `U` on the unit circle (twice the degree: the upper half of the
/// coefficients must vanish).
const SAMPLES: usize = 32;

/// Roots of `U` closer than this (relative) are one multiple root ([`cluster_means`]).
const CLUSTER_RADIUS: f64 = 1e-3;

/// A cluster's mean is a real candidate when `|Im t| ≤ CLUSTER_REAL_TOLERANCE·(1 + |t|)`.
const CLUSTER_REAL_TOLERANCE: f64 = 1e-4;

/// A pair `(t₁, t₂)` from the quadratics whose third side polynomial is below this (relative to
/// its coefficients) is an assembly candidate; Newton's method on the six legs then decides.
const BACK_SUBSTITUTION_TOLERANCE: f64 = 1e-3;

/// Interpolated coefficients below this fraction of the largest are round-off.
const COEFFICIENT_NOISE: f64 = 1e-13;

/// Settings of [`stewart_fk_elimination`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EliminationSettings {
    /// A root `t₀` is real when `|Im t₀| ≤ real_tolerance·(1 + |t₀|)` (default 1e-6); Newton's
    /// method then decides.
    pub real_tolerance: f64,
    /// Polishing of the real solutions.
    pub newton: NewtonFkSettings,
}

impl Default for EliminationSettings {
    fn default() -> Self {
        Self {
            real_tolerance: 1e-6,
            newton: NewtonFkSettings::default(),
        }
    }
}

impl EliminationSettings {
    /// Checks the fields.
    pub fn validate(&self) -> Result<()> {
        if !(self.real_tolerance.is_finite() && self.real_tolerance > 0.0) {
            return Err(Error::invalid("real_tolerance", "must be positive"));
        }
        self.newton.validate()
    }
}

/// The circle (1) of one platform point.
struct Circle {
    centre: Vector3<f64>,
    /// ρ, imaginary when the two spheres do not meet.
    radius: C64,
    v: Vector3<f64>,
    w: Vector3<f64>,
}

impl Circle {
    fn new(a: &Vector3<f64>, b: &Vector3<f64>, la: f64, lb: f64, offset: f64) -> Self {
        let d = (b - a).norm();
        let u = (b - a) / d;
        let s = (la * la - lb * lb + d * d) / (2.0 * d);
        let rho2 = la * la - s * s;
        // Any unit vector normal to u, then turned by `offset` about u.
        let helper = if u.x.abs() < 0.6 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let v0 = u.cross(&helper).normalize();
        let w0 = u.cross(&v0);
        let v = v0 * offset.cos() + w0 * offset.sin();
        Self {
            centre: a + u * s,
            radius: C64::new(rho2, 0.0).sqrt(),
            v,
            w: u.cross(&v),
        }
    }

    fn point(&self, theta: f64) -> Vector3<f64> {
        self.centre + (self.v * theta.cos() + self.w * theta.sin()) * self.radius.re
    }
}

/// `f(tⱼ, tₖ) = Σ K[a][b]·tⱼᵃ·tₖᵇ` for the side `‖Pⱼ − Pₖ‖ = D`.
fn side_polynomial(cj: &Circle, ck: &Circle, d: f64) -> [[C64; 3]; 3] {
    let dc = cj.centre - ck.centre;
    let (rj, rk) = (cj.radius, ck.radius);
    let r = |x: f64| C64::new(x, 0.0);
    // Coefficients of 1, cos θⱼ, sin θⱼ (rows) times 1, cos θₖ, sin θₖ (columns).
    let trig = [
        [
            r(dc.norm_squared() - d * d) + rj * rj + rk * rk,
            rk * (-2.0 * dc.dot(&ck.v)),
            rk * (-2.0 * dc.dot(&ck.w)),
        ],
        [
            rj * (2.0 * dc.dot(&cj.v)),
            rj * rk * (-2.0 * cj.v.dot(&ck.v)),
            rj * rk * (-2.0 * cj.v.dot(&ck.w)),
        ],
        [
            rj * (2.0 * dc.dot(&cj.w)),
            rj * rk * (-2.0 * cj.w.dot(&ck.v)),
            rj * rk * (-2.0 * cj.w.dot(&ck.w)),
        ],
    ];
    // (1 + t²)·{1, cos θ, sin θ} = {1 + t², 1 − t², 2t}.
    let basis = [[1.0, 0.0, 1.0], [1.0, 0.0, -1.0], [0.0, 2.0, 0.0]];
    let mut k = [[C64::new(0.0, 0.0); 3]; 3];
    for (p, row) in trig.iter().enumerate() {
        for (q, &coef) in row.iter().enumerate() {
            for a in 0..3 {
                for b in 0..3 {
                    k[a][b] += coef * (basis[p][a] * basis[q][b]);
                }
            }
        }
    }
    k
}

/// `Σ_b K[a][b]·zᵇ` for a = 0, 1, 2: `f` as a quadratic in its first variable at second = z.
fn in_first(k: &[[C64; 3]; 3], z: C64) -> [C64; 3] {
    std::array::from_fn(|a| k[a][0] + k[a][1] * z + k[a][2] * z * z)
}

/// `Σ_a K[a][b]·zᵃ` for b = 0, 1, 2: `f` as a quadratic in its second variable at first = z.
fn in_second(k: &[[C64; 3]; 3], z: C64) -> [C64; 3] {
    std::array::from_fn(|b| k[0][b] + k[1][b] * z + k[2][b] * z * z)
}

/// The three side polynomials `f₀₁(t₀, t₁)`, `f₁₂(t₁, t₂)`, `f₂₀(t₂, t₀)`.
struct Eliminant {
    f01: [[C64; 3]; 3],
    f12: [[C64; 3]; 3],
    f20: [[C64; 3]; 3],
}

impl Eliminant {
    /// `R(t₀, ·)`, degree 4 in `t₂`: the resultant of two quadratics in `t₁`,
    /// `Res(α, β) = (α₂β₀ − α₀β₂)² − (α₂β₁ − α₁β₂)(α₁β₀ − α₀β₁)`, with `α` constant and `β`
    /// quadratic in `t₂`.
    fn r_in_t2(&self, t0: C64) -> Vec<C64> {
        let al = in_second(&self.f01, t0);
        // β_a(t₂) = Σ_b f12[a][b] t₂ᵇ, as polynomials.
        let be: [Vec<C64>; 3] = std::array::from_fn(|a| self.f12[a].to_vec());
        let lin = |x: C64, p: &Vec<C64>, y: C64, q: &Vec<C64>| -> Vec<C64> {
            p.iter().zip(q).map(|(&u, &v)| x * u - y * v).collect()
        };
        let m20 = lin(al[2], &be[0], al[0], &be[2]);
        let m21 = lin(al[2], &be[1], al[1], &be[2]);
        let m10 = lin(al[1], &be[0], al[0], &be[1]);
        let a = mul(&m20, &m20);
        let b = mul(&m21, &m10);
        a.iter().zip(&b).map(|(x, y)| x - y).collect()
    }

    /// `U(t₀) = Res_t₂(R, f₂₀(·, t₀))` as the 6×6 Sylvester determinant.
    fn u(&self, t0: C64) -> C64 {
        let r = self.r_in_t2(t0);
        let g = in_first(&self.f20, t0);
        let mut s = SMatrix::<C64, 6, 6>::zeros();
        for row in 0..2 {
            for k in 0..5 {
                s[(row, row + k)] = r[4 - k];
            }
        }
        for row in 0..4 {
            for k in 0..3 {
                s[(2 + row, row + k)] = g[2 - k];
            }
        }
        s.determinant()
    }
}

/// Every assembly of a 6-3 platform (module docs).
///
/// Errors: a platform that is not 6-3 ([`StewartPlatform::shared_platform_points`]), a pair
/// of legs with coincident base points, a degenerate platform triangle, leg lengths that are not
/// finite and positive, or an eliminant that vanishes identically (an architecturally singular
/// platform).
///
/// ```
/// use arkad::parallel::{pose_from_xyz_rpy, robots, stewart_fk_elimination, stewart_ik, EliminationSettings};
///
/// let hexapod = robots::stewart("stewart-6-3").unwrap();
/// let lengths = stewart_ik(&hexapod, hexapod.home()).unwrap().lengths;
/// let all = stewart_fk_elimination(&hexapod, &lengths, &EliminationSettings::default()).unwrap();
/// assert_eq!(all.complex_solutions, 16);
/// assert!(all.assemblies.len() >= 2 && all.assemblies.len() % 2 == 0); // mirror pairs
/// // The home pose is among them.
/// let home = hexapod.home().to_homogeneous();
/// assert!(all.assemblies.iter().any(|a| (a.pose.to_homogeneous() - home).amax() < 1e-9));
/// ```
pub fn stewart_fk_elimination(
    platform: &StewartPlatform,
    lengths: &[f64; 6],
    settings: &EliminationSettings,
) -> Result<StewartAssemblies> {
    settings.validate()?;
    check_leg_lengths(lengths)?;
    let pairs = platform.shared_platform_points().ok_or_else(|| {
        Error::Model(format!(
            "'{}' is not a 6-3 platform (three platform points, each shared by two legs)",
            platform.name()
        ))
    })?;
    let b = platform.base_points();
    let p = platform.platform_points();
    let scale = platform.scale();
    for [i, j] in pairs {
        if (b[i] - b[j]).norm() <= 1e-9 * scale {
            return Err(Error::Model(format!(
                "legs {} and {} share a platform point and a base point",
                i + 1,
                j + 1
            )));
        }
    }
    let q = pairs.map(|[i, _]| p[i]);
    if (q[1] - q[0]).cross(&(q[2] - q[0])).norm() <= 1e-9 * scale * scale {
        return Err(Error::Model(
            "the three platform points of the 6-3 platform are collinear".into(),
        ));
    }
    // Offsets of the circles' reference directions, so that no root sits at t = ∞: arbitrary
    // irrational-looking angles, unlikely to put a real assembly at the half-angle pole.
    const OFFSETS: [f64; 3] = [0.3371, 1.234_567_89, 2.6537];
    let circles: [Circle; 3] = std::array::from_fn(|k| {
        let [i, j] = pairs[k];
        Circle::new(&b[i], &b[j], lengths[i], lengths[j], OFFSETS[k])
    });
    let side = |j: usize, k: usize| side_polynomial(&circles[j], &circles[k], (q[j] - q[k]).norm());
    let elim = Eliminant {
        f01: side(0, 1),
        f12: side(1, 2),
        f20: side(2, 0),
    };
    let points = circle_points(SAMPLES, 1.0);
    let values: Vec<C64> = points.iter().map(|&z| elim.u(z)).collect();
    let mut coeffs = interpolate_on_circle(&values, 1.0);
    let largest = coeffs.iter().map(|c| c.norm()).fold(0.0, f64::max);
    if !(largest.is_finite() && largest > 0.0) {
        return Err(Error::Singular {
            what: "6-3 elimination".into(),
            why: "the eliminant vanishes identically (architecturally singular platform)".into(),
        });
    }
    coeffs.truncate(SIX_THREE_SOLUTIONS + 1);
    while coeffs.len() > 1
        && coeffs
            .last()
            .is_some_and(|c| c.norm() <= COEFFICIENT_NOISE * largest)
    {
        coeffs.pop();
    }
    let mut t0s = roots(&coeffs);
    // Refine against the directly evaluated eliminant (the interpolated coefficients carry
    // absolute errors of the order of round-off times the largest).
    for z in t0s.iter_mut() {
        for _ in 0..4 {
            let (_, dp) = eval_with_derivative(&coeffs, *z);
            let step = elim.u(*z) / dp;
            if !(step.re.is_finite() && step.im.is_finite()) {
                break;
            }
            let candidate = *z - step;
            if elim.u(candidate).norm() < elim.u(*z).norm() {
                *z = candidate;
            } else {
                break;
            }
        }
    }
    let complex_solutions = t0s.len();
    let mut assemblies = Vec::new();
    let mut failed = 0;
    let real_circles = circles.iter().all(|c| c.radius.im == 0.0);
    // Each root, and the mean of each cluster of near-equal roots (a multiple root), which is
    // real to fewer digits; Newton's method on the six legs then decides.
    let candidates = t0s
        .iter()
        .map(|&z| (z, settings.real_tolerance, true))
        .chain(
            cluster_means(&t0s)
                .into_iter()
                .map(|z| (z, CLUSTER_REAL_TOLERANCE, false)),
        );
    for (t0, tolerance, simple) in candidates {
        if t0.im.abs() > tolerance * (1.0 + t0.norm()) || !real_circles {
            continue;
        }
        let mut found = false;
        for (rm, tv) in back_substitute(&elim, t0.re, &circles, &q) {
            let approx = pose_from_parts(&rm, &tv);
            if let Some(a) = polish(platform, lengths, &approx, &settings.newton) {
                push_distinct(&mut assemblies, a, scale);
                found = true;
            }
        }
        // A cluster's mean is speculative (two complex roots close to the axis have a real
        // mean too): only a real simple root that gives no assembly is a failure.
        if !found && simple {
            failed += 1;
        }
    }
    sort_assemblies(&mut assemblies);
    Ok(StewartAssemblies {
        assemblies,
        complex_solutions,
        method: AllSolutionsMethod::Elimination,
        paths: coeffs.len() - 1,
        failed,
    })
}

/// The mean of each cluster of two or more near-equal roots of `U`.
///
/// A root of multiplicity m — m assemblies sharing `t₀`, as at symmetric poses — comes out of
/// the root finder as m roots spread by about `ε^(1/m)` around it, off the real axis; their
/// mean is accurate to about ε (the sum of a cluster's roots is well conditioned; Wilkinson
/// 1963, *Rounding Errors in Algebraic Processes*, §2.8). Roots within
/// [`CLUSTER_RADIUS`]`·(1 + |t|)` of each other form a cluster. Two close simple roots form a
/// cluster too; they are also tried one by one, so nothing is lost.
fn cluster_means(roots: &[C64]) -> Vec<C64> {
    let mut assigned = vec![false; roots.len()];
    let mut means = Vec::new();
    for i in 0..roots.len() {
        if assigned[i] {
            continue;
        }
        let mut members = vec![i];
        assigned[i] = true;
        let mut k = 0;
        while k < members.len() {
            let z = roots[members[k]];
            for j in 0..roots.len() {
                if !assigned[j] && (roots[j] - z).norm() <= CLUSTER_RADIUS * (1.0 + z.norm()) {
                    assigned[j] = true;
                    members.push(j);
                }
            }
            k += 1;
        }
        if members.len() > 1 {
            let sum = members
                .iter()
                .fold(C64::new(0.0, 0.0), |acc, &m| acc + roots[m]);
            means.push(sum / members.len() as f64);
        }
    }
    means
}

/// From a real root `t₀`: `t₁` and `t₂` as the common roots of the quadratics, the three
/// points, and the pose `(R, t)` that carries the platform triangle onto them.
///
/// Every pair `(t₁, t₂)` that satisfies the third side to [`BACK_SUBSTITUTION_TOLERANCE`] is
/// returned (the best one when none does): distinct assemblies can share `t₀` — point `P₀` at
/// the same place, the other two mirrored about the plane through it, as in symmetric poses —
/// and then `t₀` is a double root of `U` that stands for both.
fn back_substitute(
    elim: &Eliminant,
    t0: f64,
    circles: &[Circle; 3],
    q: &[Vector3<f64>; 3],
) -> Vec<(Matrix3<f64>, Vector3<f64>)> {
    let z0 = C64::new(t0, 0.0);
    let a = in_second(&elim.f01, z0);
    let g = in_first(&elim.f20, z0);
    let t1s = quadratic_roots(a[2], a[1], a[0]);
    let t2s = quadratic_roots(g[2], g[1], g[0]);
    let mut pairs: Vec<(f64, C64, C64)> = Vec::new();
    for t1 in t1s.iter().flatten() {
        for t2 in t2s.iter().flatten() {
            let f = in_first(&elim.f12, *t2);
            let v = eval(&f, *t1).norm();
            let size = f.iter().map(|c| c.norm()).sum::<f64>() * (1.0 + t1.norm_sqr());
            pairs.push((v / size.max(f64::MIN_POSITIVE), *t1, *t2));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let keep = pairs
        .iter()
        .enumerate()
        .take_while(|(k, p)| *k == 0 || p.0 <= BACK_SUBSTITUTION_TOLERANCE)
        .count();
    // Frames on the triangle: origin at point 0, x towards point 1, z normal to the plane.
    let frame = |p: &[Vector3<f64>; 3]| {
        let x = (p[1] - p[0]).normalize();
        let z = x.cross(&(p[2] - p[0])).normalize();
        Matrix3::from_columns(&[x, z.cross(&x), z])
    };
    let fp = frame(q);
    pairs[..keep]
        .iter()
        .filter_map(|&(_, t1, t2)| {
            let theta = [t0, t1.re, t2.re].map(|t| 2.0 * t.atan());
            let world = [0, 1, 2].map(|k| circles[k].point(theta[k]));
            let r = frame(&world) * fp.transpose();
            let t = world[0] - r * q[0];
            (r.iter().chain(t.iter()).all(|v| v.is_finite())).then_some((r, t))
        })
        .collect()
}
