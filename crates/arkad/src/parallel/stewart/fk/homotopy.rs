//! Every assembly of a general Stewart-Gough platform by polynomial continuation.
//!
//! # Equations (Study parameters)
//!
//! The pose is written with Study's parameters `x = (e, g) ∈ ℂ⁸` up to scale: a quaternion
//! `e` for the rotation and `g` for the translation, with `R·v = e v e* / N(e)`,
//! `t = 2 vec(g e*) / N(e)`, `N(q) = q₀² + q₁² + q₂² + q₃²` (the bilinear norm, so that the
//! equations stay polynomial over ℂ) and the Study quadric `e·g = 0` (Husty, "An algorithm for
//! solving the direct kinematics of general Stewart-Gough platforms", *Mech. Mach. Theory*
//! 31(4), 1996). With `w = e·pᵢ + 2g` (quaternion product, `pᵢ` as a pure quaternion),
//! `R·pᵢ + t = w e* / N(e)` and `N(w e*) = N(w) N(e)`, so `N(e)·(‖R·pᵢ + t − bᵢ‖² − ℓᵢ)` is
//!
//! ```text
//! Fᵢ(e, g) = N(w) − 2 vec(w e*)·bᵢ + (‖bᵢ‖² − ℓᵢ)·N(e)          (ℓᵢ = Lᵢ²)      (1)
//! ```
//!
//! a homogeneous quadric in `x`. Equations (1) for the six legs, the Study quadric and a random
//! linear chart `a·x = 1` make a square system of 8 equations in `ℂ⁸`; each `Fᵢ` is stored as a
//! symmetric matrix `Qᵢ` with `Fᵢ = xᵀQᵢx`, found by polarising (1).
//!
//! # Homotopy
//!
//! A **parameter homotopy** (Morgan & Sommese, "Coefficient-parameter polynomial
//! continuation", *Appl. Math. Comput.* 29, 1989) moves the parameters `P = (bᵢ, pᵢ, ℓᵢ)` from a
//! generic complex start platform `P₀`, whose 40 solutions are known, to the target `P*`:
//! `P(t) = P* + φ(t)(P₀ − P*)` with `φ(t) = γt / (1 + (γ − 1)t)`, γ a random complex number (the
//! gamma trick: the path avoids the discriminant for `t ∈ (0, 1]` with probability one).
//! The coefficients of `Qᵢ` are quadratic in `P`, so `Qᵢ(φ) = Aᵢ + φBᵢ + φ²Cᵢ` exactly, and
//! `∂H/∂t` is analytic. A generic 6-6 platform has 40 isolated complex solutions (Raghavan,
//! "The Stewart platform of general geometry has 40 configurations", *ASME J. Mech. Des.*
//! 115, 1993; Ronga & Vust 1995; Lazard 1993), so exactly 40 paths are tracked, and by
//! the parameter-homotopy theorem their endpoints include every isolated solution of the
//! target. Paths of special platforms with fewer solutions end at singular or degenerate
//! (`e → 0`) points and are discarded.
//!
//! # Start system
//!
//! The 40 start solutions are found once per process by **monodromy** (Duff, Hill, Jensen, Lee,
//! Leykin & Sommars, "Solving polynomial systems via homotopy continuation and monodromy",
//! *IMA J. Numer. Anal.* 39(3), 2019): pick a random complex pose `x₀` and random complex
//! points, choose `ℓᵢ` so that `x₀` solves (1), then track the known solutions around loops
//! `P₀ → P₁ → P₂ → P₀` through random parameter points; each loop permutes the solutions and
//! reveals new ones until all 40 are known. It takes ~0.1 s, once.
//!
//! # Cost
//!
//! 40 paths of some 20–60 steps, each step four Runge-Kutta stages and up to three Newton
//! corrections on an 8×8 complex system: about 130–170 ms per solve (see `parallel/mod.rs`);
//! [`super::assembly_solver`] tracks only one platform's paths and is the fast route. Real solutions are then polished by [`super::newton`].

use std::sync::OnceLock;

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::assemblies::{
    polish, push_distinct, sort_assemblies, AllSolutionsMethod, StewartAssemblies,
};
use super::check_leg_lengths;
use super::newton::NewtonFkSettings;
use crate::error::Result;
use crate::numeric::homotopy::{track, Homotopy, PathResult, PathStatus, TrackerSettings};
use crate::numeric::C64;
use crate::parallel::stewart::{pose_from_parts, StewartPlatform};

/// The number of complex assemblies of a generic 6-6 platform (Raghavan 1993).
pub const GENERIC_SOLUTIONS: usize = 40;

/// A finite solution is real when the imaginary parts of its rotation matrix and (scaled)
/// translation are below this; Newton's method then polishes its real part.
pub const REAL_TOLERANCE: f64 = 1e-6;

/// Two endpoints closer than this (relative, in chart coordinates) are the same solution.
pub const SAME_SOLUTION_TOLERANCE: f64 = 1e-7;

/// An endpoint with `‖e‖ < DEGENERATE_TOLERANCE·‖x‖`, or `|N(e)| < DEGENERATE_TOLERANCE·‖e‖²`,
/// is not a pose (it lies on the degenerate set `e = 0`, or has no finite rotation).
pub const DEGENERATE_TOLERANCE: f64 = 1e-6;

pub(super) type V8 = SVector<C64, 8>;
pub(super) type M8 = SMatrix<C64, 8, 8>;

/// Settings of [`stewart_fk_homotopy`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HomotopySettings {
    /// Path tracking.
    pub tracker: TrackerSettings,
    /// Seed of the random γ of the gamma trick (default 1); another seed gives other paths
    /// to the same solutions.
    pub gamma_seed: u64,
    /// Polishing of the real solutions.
    pub newton: NewtonFkSettings,
}

impl Default for HomotopySettings {
    fn default() -> Self {
        Self {
            tracker: TrackerSettings::default(),
            gamma_seed: 1,
            newton: NewtonFkSettings::default(),
        }
    }
}

impl HomotopySettings {
    /// Checks the tracker and Newton settings.
    pub fn validate(&self) -> Result<()> {
        self.tracker.validate()?;
        self.newton.validate()
    }
}

// ---------------------------------------------------------------------------------------------
// Complex quaternions (bilinear, no conjugation of the complex entries).

type Quat = [C64; 4];

fn qmul(a: &Quat, b: &Quat) -> Quat {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

fn qconj(a: &Quat) -> Quat {
    [a[0], -a[1], -a[2], -a[3]]
}

fn qnorm(a: &Quat) -> C64 {
    a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]
}

fn split(x: &V8) -> (Quat, Quat) {
    ([x[0], x[1], x[2], x[3]], [x[4], x[5], x[6], x[7]])
}

// ---------------------------------------------------------------------------------------------
// Parameters: per leg b (3), p (3), ℓ = L² (1).

pub(super) const PER_LEG: usize = 7;
pub(super) type Params = [C64; 6 * PER_LEG];

fn leg_of(params: &Params, i: usize) -> ([C64; 3], [C64; 3], C64) {
    let o = i * PER_LEG;
    (
        [params[o], params[o + 1], params[o + 2]],
        [params[o + 3], params[o + 4], params[o + 5]],
        params[o + 6],
    )
}

/// Equation (1) for one leg.
fn leg_equation(x: &V8, b: &[C64; 3], p: &[C64; 3], l: C64) -> C64 {
    let (e, g) = split(x);
    let zero = C64::new(0.0, 0.0);
    let ep = qmul(&e, &[zero, p[0], p[1], p[2]]);
    let w: Quat = std::array::from_fn(|k| ep[k] + g[k] * 2.0);
    let we = qmul(&w, &qconj(&e));
    let bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    qnorm(&w) - (we[1] * b[0] + we[2] * b[1] + we[3] * b[2]) * 2.0 + (bb - l) * qnorm(&e)
}

/// The symmetric matrix `Q` with `xᵀQx` = equation (1), by polarisation:
/// `Q_jj = F(e_j)`, `Q_jk = (F(e_j + e_k) − F(e_j) − F(e_k)) / 2`.
pub(super) fn leg_quadric(b: &[C64; 3], p: &[C64; 3], l: C64) -> M8 {
    let unit = |j: usize| {
        let mut v = V8::zeros();
        v[j] = C64::new(1.0, 0.0);
        v
    };
    let diag: [C64; 8] = std::array::from_fn(|j| leg_equation(&unit(j), b, p, l));
    let mut q = M8::zeros();
    for j in 0..8 {
        q[(j, j)] = diag[j];
        for k in j + 1..8 {
            let v = (leg_equation(&(unit(j) + unit(k)), b, p, l) - diag[j] - diag[k]) * 0.5;
            q[(j, k)] = v;
            q[(k, j)] = v;
        }
    }
    q
}

fn quadrics(params: &Params) -> [M8; 6] {
    std::array::from_fn(|i| {
        let (b, p, l) = leg_of(params, i);
        leg_quadric(&b, &p, l)
    })
}

/// The parameter homotopy from `from` (t = 1) to `to` (t = 0), straight (`gamma = None`,
/// φ = t) or along the gamma-trick arc.
///
/// Each leg's matrix has the block form `Q = [[E, G], [Gᵀ, 4I]]` in `x = (e, g)`: the `gg` block
/// comes from `N(2g) = 4N(g)` alone and does not depend on the parameters, so only `E` and `G`
/// are stored, as pencils `E(φ) = E₀ + φE₁ + φ²E₂` (and the same for `G`).
pub(super) struct StudyHomotopy {
    patch: V8,
    ee: [[M4; 3]; 6],
    eg: [[M4; 3]; 6],
    gamma: Option<C64>,
}

type M4 = SMatrix<C64, 4, 4>;
type V4 = SVector<C64, 4>;

impl StudyHomotopy {
    pub(super) fn new(from: &Params, to: &Params, gamma: Option<C64>, patch: V8) -> Self {
        // Q is quadratic in the parameters: with D = from − to,
        // Q(to + φD) = Q(to) + φ·(Q(to + D) − Q(to − D))/2 + φ²·((Q(to + D) + Q(to − D))/2 − Q(to)).
        let back: Params = std::array::from_fn(|k| to[k] * 2.0 - from[k]);
        let q0 = quadrics(to);
        let qp = quadrics(from);
        let qm = quadrics(&back);
        let half = C64::new(0.5, 0.0);
        let pencil: [[M8; 3]; 6] = std::array::from_fn(|i| {
            [
                q0[i],
                (qp[i] - qm[i]) * half,
                (qp[i] + qm[i]) * half - q0[i],
            ]
        });
        debug_assert!(pencil.iter().all(|p| {
            (p[0].fixed_view::<4, 4>(4, 4) - M4::identity() * C64::new(4.0, 0.0)).norm() < 1e-9
                && p[1].fixed_view::<4, 4>(4, 4).norm() < 1e-9
                && p[2].fixed_view::<4, 4>(4, 4).norm() < 1e-9
        }));
        Self {
            patch,
            ee: std::array::from_fn(|i| {
                std::array::from_fn(|k| pencil[i][k].fixed_view::<4, 4>(0, 0).into_owned())
            }),
            eg: std::array::from_fn(|i| {
                std::array::from_fn(|k| pencil[i][k].fixed_view::<4, 4>(0, 4).into_owned())
            }),
            gamma,
        }
    }
}

impl Homotopy<8> for StudyHomotopy {
    fn evaluate(&self, x: &V8, t: f64, h: &mut V8, hx: &mut M8, ht: &mut V8) {
        let tc = C64::new(t, 0.0);
        let (phi, dphi) = match self.gamma {
            None => (tc, C64::new(1.0, 0.0)),
            Some(g) => {
                let den = C64::new(1.0, 0.0) + (g - 1.0) * t;
                (g * tc / den, g / (den * den))
            }
        };
        let phi2 = phi * phi;
        let e = V4::new(x[0], x[1], x[2], x[3]);
        let g = V4::new(x[4], x[5], x[6], x[7]);
        let four_g = g * C64::new(4.0, 0.0);
        for i in 0..6 {
            let [e0, e1, e2] = &self.ee[i];
            let [g0, g1, g2] = &self.eg[i];
            let (ee0, ee1, ee2) = (e0 * e, e1 * e, e2 * e);
            let (eg0, eg1, eg2) = (g0 * g, g1 * g, g2 * g);
            let ge = g0.tr_mul(&e) + g1.tr_mul(&e) * phi + g2.tr_mul(&e) * phi2;
            // Q(φ)·x = [E(φ)e + G(φ)g, G(φ)ᵀe + 4g].
            let top = ee0 + ee1 * phi + ee2 * phi2 + eg0 + eg1 * phi + eg2 * phi2;
            let bottom = ge + four_g;
            h[i] = e.dot(&top) + g.dot(&bottom);
            for k in 0..4 {
                hx[(i, k)] = top[k] * 2.0;
                hx[(i, k + 4)] = bottom[k] * 2.0;
            }
            // ∂/∂φ of xᵀQ(φ)x = eᵀ(E₁ + 2φE₂)e + 2eᵀ(G₁ + 2φG₂)g.
            let dq = e.dot(&(ee1 + ee2 * (phi * 2.0))) + e.dot(&(eg1 + eg2 * (phi * 2.0))) * 2.0;
            ht[i] = dq * dphi;
        }
        h[6] = e.dot(&g);
        for k in 0..4 {
            hx[(6, k)] = g[k];
            hx[(6, k + 4)] = e[k];
        }
        ht[6] = C64::new(0.0, 0.0);
        h[7] = self.patch.dot(x) - 1.0;
        for k in 0..8 {
            hx[(7, k)] = self.patch[k];
        }
        ht[7] = C64::new(0.0, 0.0);
    }
}

// ---------------------------------------------------------------------------------------------
// Deterministic randomness from arkad's one seeded generator family (ChaCha8), so results are
// reproducible.

/// A standard complex Gaussian: real and imaginary parts independent `N(0, ½)`, so `E|z|² = 1`.
pub(super) fn complex_normal(rng: &mut ChaCha8Rng) -> C64 {
    let re: f64 = rng.sample(StandardNormal);
    let im: f64 = rng.sample(StandardNormal);
    C64::new(re, im) * std::f64::consts::FRAC_1_SQRT_2
}

// ---------------------------------------------------------------------------------------------
// The start system.

/// A generic complex platform and its solutions (all 40 once monodromy has completed).
pub(super) struct StartSystem {
    pub(super) params: Params,
    pub(super) patch: V8,
    pub(super) solutions: Vec<V8>,
}

/// Seed of the start system's random data.
const START_SEED: u64 = 0x5EED_57E4_A127;

/// Most monodromy loops (each tracks every known solution around one triangle of parameters).
const MONODROMY_LOOPS: usize = 60;

pub(super) fn same_point(x: &V8, y: &V8) -> bool {
    (x - y).norm() <= SAME_SOLUTION_TOLERANCE * (1.0 + x.norm())
}

pub(super) fn start_system() -> &'static StartSystem {
    static START: OnceLock<StartSystem> = OnceLock::new();
    START.get_or_init(|| build_start_system(START_SEED))
}

fn build_start_system(seed: u64) -> StartSystem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let patch = V8::from_fn(|_, _| complex_normal(&mut rng));
    let mut x = V8::from_fn(|_, _| complex_normal(&mut rng));
    // Project g onto the Study quadric e·g = 0, then onto the chart a·x = 1.
    let (e, g) = split(&x);
    let eg = e[0] * g[0] + e[1] * g[1] + e[2] * g[2] + e[3] * g[3];
    let k = eg / qnorm(&e);
    for j in 0..4 {
        x[4 + j] -= e[j] * k;
    }
    x /= patch.dot(&x);
    let mut params: Params = std::array::from_fn(|_| complex_normal(&mut rng));
    for i in 0..6 {
        // Equation (1) is affine in ℓᵢ with slope −N(e): choose ℓᵢ so that x solves it.
        let (b, p, _) = leg_of(&params, i);
        let (e, _) = split(&x);
        params[i * PER_LEG + 6] = leg_equation(&x, &b, &p, C64::new(0.0, 0.0)) / qnorm(&e);
    }
    let tracker = TrackerSettings::default();
    let mut solutions = vec![x];
    for _ in 0..MONODROMY_LOOPS {
        if solutions.len() == GENERIC_SOLUTIONS {
            break;
        }
        let p1: Params = std::array::from_fn(|_| complex_normal(&mut rng));
        let p2: Params = std::array::from_fn(|_| complex_normal(&mut rng));
        let legs = [
            StudyHomotopy::new(&params, &p1, None, patch),
            StudyHomotopy::new(&p1, &p2, None, patch),
            StudyHomotopy::new(&p2, &params, None, patch),
        ];
        let known = solutions.clone();
        for s in &known {
            let mut y = *s;
            let mut ok = true;
            for h in &legs {
                let r = track(h, &y, &tracker);
                if r.status != PathStatus::Success {
                    ok = false;
                    break;
                }
                y = r.x;
            }
            if ok && !solutions.iter().any(|z| same_point(z, &y)) {
                solutions.push(y);
            }
        }
    }
    StartSystem {
        params,
        patch,
        solutions,
    }
}

/// The number of start solutions known (40 unless monodromy failed, which would be a bug);
/// builds the start system on first use.
pub fn start_solutions() -> usize {
    start_system().solutions.len()
}

// ---------------------------------------------------------------------------------------------
// From Study parameters back to a pose.

/// `(R, t)` of a solution, complex, translation in the scaled units of the system.
fn pose_of(x: &V8) -> Option<([[C64; 3]; 3], [C64; 3])> {
    let (e, g) = split(x);
    let ne = qnorm(&e);
    let e_size = e.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    if e_size < DEGENERATE_TOLERANCE * x.norm()
        || ne.norm() < DEGENERATE_TOLERANCE * e_size * e_size
    {
        return None;
    }
    let zero = C64::new(0.0, 0.0);
    let one = C64::new(1.0, 0.0);
    let ec = qconj(&e);
    let mut r = [[zero; 3]; 3];
    for col in 0..3 {
        let mut u = [zero; 4];
        u[col + 1] = one;
        let v = qmul(&qmul(&e, &u), &ec);
        for row in 0..3 {
            r[row][col] = v[row + 1] / ne;
        }
    }
    let ge = qmul(&g, &ec);
    let t = [ge[1] * 2.0 / ne, ge[2] * 2.0 / ne, ge[3] * 2.0 / ne];
    Some((r, t))
}

/// Every assembly by polynomial continuation (module docs). Works for any platform; for
/// generic ones it finds all 40 complex solutions and returns the real ones, polished, each
/// flagged against the limits.
///
/// Errors: leg lengths that are not finite and positive, or invalid settings. Allocates the
/// result (and, on first use, the start system).
///
/// ```
/// use arkad::parallel::{pose_from_xyz_rpy, robots, stewart_fk_homotopy, stewart_ik, HomotopySettings};
///
/// let hexapod = robots::stewart("stewart-6-6").unwrap();
/// let pose = pose_from_xyz_rpy([0.01, 0.0, 0.37, 0.0, 0.04, 0.1]);
/// let lengths = stewart_ik(&hexapod, &pose).unwrap().lengths;
/// let all = stewart_fk_homotopy(&hexapod, &lengths, &HomotopySettings::default()).unwrap();
/// assert!(all.complex_solutions <= 40);
/// assert!(all.assemblies.iter().any(|a| (a.pose.to_homogeneous() - pose.to_homogeneous()).amax() < 1e-9));
/// ```
pub fn stewart_fk_homotopy(
    platform: &StewartPlatform,
    lengths: &[f64; 6],
    settings: &HomotopySettings,
) -> Result<StewartAssemblies> {
    settings.validate()?;
    check_leg_lengths(lengths)?;
    // Work in units of the platform's size, so that the target is as well scaled as the
    // start system.
    let scale = lengths.iter().fold(platform.scale(), |a, &l| a.max(l));
    let target = scaled_params(platform, lengths, scale);
    let start = start_system();
    let hom = StudyHomotopy::new(
        &start.params,
        &target,
        Some(gamma(settings.gamma_seed)),
        start.patch,
    );
    let ends = track_all(&start.solutions, &settings.tracker, |x, tr| {
        track(&hom, x, tr)
    });
    Ok(assemblies_from_ends(
        platform,
        lengths,
        scale,
        &ends,
        &settings.newton,
    ))
}

/// The parameters of `platform` with leg lengths `lengths`, in units of `scale`.
pub(super) fn scaled_params(platform: &StewartPlatform, lengths: &[f64; 6], scale: f64) -> Params {
    let mut params: Params = [C64::new(0.0, 0.0); 6 * PER_LEG];
    for i in 0..6 {
        let o = i * PER_LEG;
        for k in 0..3 {
            params[o + k] = C64::new(platform.base_points()[i][k] / scale, 0.0);
            params[o + 3 + k] = C64::new(platform.platform_points()[i][k] / scale, 0.0);
        }
        params[o + 6] = C64::new((lengths[i] / scale).powi(2), 0.0);
    }
    params
}

/// The γ of the gamma trick for `seed`: a random point of the unit circle.
pub(super) fn gamma(seed: u64) -> C64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let angle = std::f64::consts::TAU * rng.random::<f64>();
    C64::new(angle.cos(), angle.sin())
}

/// Tracks every path from `starts` with `track`. Two paths at one nonsingular endpoint means
/// one of them jumped: both are tracked again, cautiously (twice at most).
pub(super) fn track_all(
    starts: &[V8],
    tracker: &TrackerSettings,
    track: impl Fn(&V8, &TrackerSettings) -> PathResult<8>,
) -> Vec<PathResult<8>> {
    let mut ends: Vec<PathResult<8>> = starts.iter().map(|s| track(s, tracker)).collect();
    let refined = tracker.refined();
    for _ in 0..2 {
        let dup: Vec<usize> = (0..ends.len())
            .filter(|&i| {
                ends[i].status == PathStatus::Success
                    && (0..ends.len()).any(|j| {
                        j != i
                            && ends[j].status == PathStatus::Success
                            && same_point(&ends[i].x, &ends[j].x)
                    })
            })
            .collect();
        if dup.is_empty() {
            break;
        }
        for i in dup {
            ends[i] = track(&starts[i], &refined);
        }
    }
    ends
}

/// The distinct finite endpoints among `ends`.
pub(super) fn finite_endpoints(ends: &[PathResult<8>]) -> Vec<V8> {
    let mut finite: Vec<V8> = Vec::new();
    for end in ends {
        if end.status == PathStatus::Success
            && pose_of(&end.x).is_some()
            && !finite.iter().any(|y| same_point(y, &end.x))
        {
            finite.push(end.x);
        }
    }
    finite
}

/// The real assemblies among the endpoints `ends` of a system in units of `scale`, polished
/// by Newton's method on the true leg lengths.
pub(super) fn assemblies_from_ends(
    platform: &StewartPlatform,
    lengths: &[f64; 6],
    scale: f64,
    ends: &[PathResult<8>],
    newton: &NewtonFkSettings,
) -> StewartAssemblies {
    let finite = finite_endpoints(ends);
    let mut assemblies = Vec::new();
    for x in &finite {
        let Some((r, t)) = pose_of(x) else { continue };
        let imag = r
            .iter()
            .flatten()
            .chain(t.iter())
            .map(|z| z.im.abs())
            .fold(0.0, f64::max);
        if imag > REAL_TOLERANCE {
            continue;
        }
        let rm = Matrix3::from_fn(|i, j| r[i][j].re);
        let tv = Vector3::new(t[0].re, t[1].re, t[2].re) * scale;
        let approx = pose_from_parts(&rm, &tv);
        if let Some(a) = polish(platform, lengths, &approx, newton) {
            push_distinct(&mut assemblies, a, platform.scale());
        }
    }
    sort_assemblies(&mut assemblies);
    StewartAssemblies {
        assemblies,
        complex_solutions: finite.len(),
        method: AllSolutionsMethod::Continuation,
        paths: ends.len(),
        failed: ends.len() - finite.len(),
    }
}
