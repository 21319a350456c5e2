//! Every assembly of one Stewart-Gough platform for any leg lengths, fast: the start system of
//! the platform's own geometry is solved once, and each solve tracks only its solutions while
//! the six leg lengths move.
//!
//! # Homotopy in the leg lengths
//!
//! Equation (1) of [`super::homotopy`] is affine in `ℓᵢ = Lᵢ²`:
//! `Fᵢ(x; ℓᵢ) = xᵀQᵢ⁰x − ℓᵢ N(e)`, `Qᵢ⁰` the leg's quadric at `ℓᵢ = 0`. With the start lengths
//! `ℓ⁰` (random complex) and the target `ℓ*` (real), the parameter homotopy
//! `ℓ(t) = ℓ* + t(ℓ⁰ − ℓ*)` (Morgan & Sommese, "Coefficient-parameter polynomial
//! continuation", *Appl. Math. Comput.* 29, 1989) is
//!
//! ```text
//! Hᵢ(x, t) = xᵀQᵢx − t dᵢ N(e),   Qᵢ = Qᵢ⁰ − ℓᵢ* diag(I₄, 0),   dᵢ = ℓᵢ⁰ − ℓᵢ*,   i = 1…6   (2)
//! ```
//!
//! with the Study quadric `e·g = 0` and the chart `a·x = 1`. `Qᵢ` is real (the target platform
//! and lengths are), so `Qᵢx` costs half a complex product, and (2) is quadratic in `x` and
//! affine in `t`: along a path `x(t₀ − s) = Σ xₖsᵏ` the coefficient of `sᵏ` is
//!
//! ```text
//! J xₖ + Σ_{a=1}^{k−1} x_{k−a}·Qᵢx_a + dᵢ (Σ_{a=0}^{k−1} e_a·e_{k−1−a} − t₀ Σ_{a=1}^{k−1} e_a·e_{k−a})
//! ```
//!
//! (Study row: `Σ_{a=1}^{k−1} e_a·g_{k−a}`; chart row: 0), so every Taylor coefficient of the
//! path costs a few dot products and one solve with the factorisation already made for
//! Newton's method. The paths are tracked by the crate's series tracker
//! (`numeric/series_tracker.rs`: an order-4 Taylor predictor, the step chosen from the series
//! and from the size of the correction, a contracting Newton corrector).
//!
//! # Start system
//!
//! The platform with leg lengths `ℓ⁰ᵢ = 1 + ζᵢ/2` in units of its scale, `ζᵢ` standard complex
//! normals from a fixed seed: its isolated solutions are found once by the general homotopy
//! ([`super::homotopy::stewart_fk_homotopy`]'s continuation from the generic start system).
//! For almost every such `ℓ⁰` they number the generic count `N` of this geometry (40 for a
//! general 6-6 platform, 28 for the built-in semi-regular one), and by the parameter-homotopy
//! theorem the `N` paths from there end at every isolated solution of any target. The start
//! lengths are complex, so the straight segment to a real target avoids the discriminant with
//! probability one (no gamma arc).

use nalgebra::SMatrix;

use super::assemblies::StewartAssemblies;
use super::check_leg_lengths;
use super::homotopy::{
    assemblies_from_ends, complex_normal, finite_endpoints, gamma, leg_quadric, scaled_params,
    start_system, track_all, HomotopySettings, StudyHomotopy, PER_LEG, V8,
};
use crate::error::Result;
use crate::numeric::homotopy::{track, TrackerSettings};
use crate::numeric::series_tracker::{track_series, SeriesHomotopy};
use crate::numeric::C64;
use crate::parallel::stewart::StewartPlatform;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Seed of the random complex leg lengths of a [`StewartAssemblySolver`]'s start system.
const GEOMETRY_START_SEED: u64 = 0x5EED_1E65_0006;

type R4 = [[f64; 4]; 4];

/// Homotopy (2) for one target.
struct LegHomotopy {
    /// `E` block of `Qᵢ` (the `ee` part; symmetric).
    ee: [R4; 6],
    /// `G` block of `Qᵢ` (the `eg` part; the `gg` block is `4I`).
    eg: [R4; 6],
    /// `dᵢ = ℓᵢ⁰ − ℓᵢ*`.
    d: [C64; 6],
    patch: V8,
}

/// `Qx = [E e + G g, Gᵀe + 4g]` for real `E`, `G`.
fn quadric_times(ee: &R4, eg: &R4, x: &V8) -> V8 {
    let mut out = V8::zeros();
    for r in 0..4 {
        let mut top = C64::new(0.0, 0.0);
        let mut bottom = x[4 + r] * 4.0;
        for c in 0..4 {
            top += x[c] * ee[r][c] + x[4 + c] * eg[r][c];
            bottom += x[c] * eg[c][r];
        }
        out[r] = top;
        out[4 + r] = bottom;
    }
    out
}

/// `u·v` over the rotation part `e` (the first four entries).
fn dot_e(u: &V8, v: &V8) -> C64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2] + u[3] * v[3]
}

/// `u·v` over the translation part `g` of `v` and the rotation part of `u`.
fn dot_eg(u: &V8, v: &V8) -> C64 {
    u[0] * v[4] + u[1] * v[5] + u[2] * v[6] + u[3] * v[7]
}

impl SeriesHomotopy<8> for LegHomotopy {
    fn evaluate(&self, x: &V8, t: f64, h: &mut V8, hx: &mut SMatrix<C64, 8, 8>) {
        let ne = dot_e(x, x);
        for i in 0..6 {
            let qx = quadric_times(&self.ee[i], &self.eg[i], x);
            let td = self.d[i] * t;
            h[i] = qx.dot(x) - td * ne;
            for k in 0..4 {
                hx[(i, k)] = (qx[k] - td * x[k]) * 2.0;
                hx[(i, k + 4)] = qx[k + 4] * 2.0;
            }
        }
        h[6] = dot_eg(x, x);
        for k in 0..4 {
            hx[(6, k)] = x[k + 4];
            hx[(6, k + 4)] = x[k];
        }
        h[7] = self.patch.dot(x) - 1.0;
        for k in 0..8 {
            hx[(7, k)] = self.patch[k];
        }
    }

    fn series<const K: usize>(
        &self,
        t: f64,
        coeffs: &mut [V8; K],
        solve: impl Fn(&V8) -> Option<V8>,
    ) -> bool {
        // qx[a][i] = Qᵢ·x_a for a = 1 … K − 2.
        let mut qx = [[V8::zeros(); 6]; K];
        for k in 1..K {
            let (mut leg_free, mut leg_t) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
            for a in 0..k {
                leg_free += dot_e(&coeffs[a], &coeffs[k - 1 - a]);
            }
            for a in 1..k {
                leg_t += dot_e(&coeffs[a], &coeffs[k - a]);
            }
            let leg_scalar = leg_free - leg_t * t;
            let mut r = V8::zeros();
            for i in 0..6 {
                let mut v = self.d[i] * leg_scalar;
                for a in 1..k {
                    v += coeffs[k - a].dot(&qx[a][i]);
                }
                r[i] = v;
            }
            for a in 1..k {
                r[6] += dot_eg(&coeffs[a], &coeffs[k - a]);
            }
            let Some(xk) = solve(&(-r)) else {
                return false;
            };
            coeffs[k] = xk;
            if k + 1 < K {
                for i in 0..6 {
                    qx[k][i] = quadric_times(&self.ee[i], &self.eg[i], &coeffs[k]);
                }
            }
        }
        true
    }
}

/// Every assembly of one platform for any leg lengths, fast: the start system of the
/// platform's own geometry is solved once, by [`super::stewart_fk_homotopy`]'s continuation,
/// and each solve then tracks only its solutions (40 for a general 6-6 platform) while the leg
/// lengths move (module docs).
///
/// ```
/// use arkad::parallel::{pose_from_xyz_rpy, robots, stewart_ik, HomotopySettings, StewartAssemblySolver};
///
/// let hexapod = robots::stewart("stewart-6-6").unwrap();
/// let solver = StewartAssemblySolver::new(&hexapod, &HomotopySettings::default()).unwrap();
/// assert_eq!(solver.start_solutions(), 28); // a special geometry: 28 solutions, not 40
/// let pose = pose_from_xyz_rpy([0.01, 0.0, 0.37, 0.0, 0.04, 0.1]);
/// let lengths = stewart_ik(&hexapod, &pose).unwrap().lengths;
/// let all = solver.solve(&lengths).unwrap();
/// assert!(all.assemblies.iter().any(|a| (a.pose.to_homogeneous() - pose.to_homogeneous()).amax() < 1e-9));
/// ```
#[derive(Debug, Clone)]
pub struct StewartAssemblySolver {
    platform: StewartPlatform,
    settings: HomotopySettings,
    scale: f64,
    /// `E` and `G` blocks of each leg's quadric at `ℓ = 0`, platform in units of `scale`.
    ee0: [R4; 6],
    eg0: [R4; 6],
    /// The start leg lengths `ℓ⁰` (complex).
    start_lengths: [C64; 6],
    patch: V8,
    solutions: Vec<V8>,
}

/// The real part of a block of a real-valued complex matrix.
fn real_block(q: &SMatrix<C64, 8, 8>, row: usize, col: usize) -> R4 {
    std::array::from_fn(|r| std::array::from_fn(|c| q[(row + r, col + c)].re))
}

impl StewartAssemblySolver {
    /// Solves the start system of `platform` (about the cost of one
    /// [`super::stewart_fk_homotopy`]). Errors: invalid settings.
    pub fn new(platform: &StewartPlatform, settings: &HomotopySettings) -> Result<Self> {
        settings.validate()?;
        let scale = platform.scale();
        // Legs of the platform's own size (ℓ = 1 in units of its scale), made generic by a
        // random complex factor.
        let mut params = scaled_params(platform, &[scale; 6], scale);
        let mut rng = ChaCha8Rng::seed_from_u64(GEOMETRY_START_SEED);
        for i in 0..6 {
            params[i * PER_LEG + 6] = C64::new(1.0, 0.0) + complex_normal(&mut rng) * 0.5;
        }
        let start = start_system();
        let hom = StudyHomotopy::new(
            &start.params,
            &params,
            Some(gamma(settings.gamma_seed)),
            start.patch,
        );
        let ends = track_all(&start.solutions, &settings.tracker, |x, tr| {
            track(&hom, x, tr)
        });
        let zero = C64::new(0.0, 0.0);
        let quadrics: [SMatrix<C64, 8, 8>; 6] = std::array::from_fn(|i| {
            let o = i * PER_LEG;
            let b = [params[o], params[o + 1], params[o + 2]];
            let p = [params[o + 3], params[o + 4], params[o + 5]];
            leg_quadric(&b, &p, zero)
        });
        Ok(Self {
            platform: platform.clone(),
            settings: *settings,
            scale,
            ee0: std::array::from_fn(|i| real_block(&quadrics[i], 0, 0)),
            eg0: std::array::from_fn(|i| real_block(&quadrics[i], 0, 4)),
            start_lengths: std::array::from_fn(|i| params[i * PER_LEG + 6]),
            patch: start.patch,
            solutions: finite_endpoints(&ends),
        })
    }

    /// The number of isolated solutions of the start system: the paths each solve tracks (40
    /// for a general 6-6 platform).
    pub fn start_solutions(&self) -> usize {
        self.solutions.len()
    }

    /// The platform.
    pub fn platform(&self) -> &StewartPlatform {
        &self.platform
    }

    /// Every real assembly for `lengths`, as [`super::stewart_fk_homotopy`] returns them
    /// (`paths` is [`StewartAssemblySolver::start_solutions`]). Errors: leg lengths that are
    /// not finite and positive. Allocates the result.
    pub fn solve(&self, lengths: &[f64; 6]) -> Result<StewartAssemblies> {
        check_leg_lengths(lengths)?;
        let target: [f64; 6] = std::array::from_fn(|i| (lengths[i] / self.scale).powi(2));
        let hom = LegHomotopy {
            ee: std::array::from_fn(|i| {
                let mut e = self.ee0[i];
                for (k, row) in e.iter_mut().enumerate() {
                    row[k] -= target[i];
                }
                e
            }),
            eg: self.eg0,
            d: std::array::from_fn(|i| self.start_lengths[i] - target[i]),
            patch: self.patch,
        };
        let tracker = series_settings(&self.settings.tracker);
        let ends = track_all(&self.solutions, &tracker, |x, tr| {
            track_series::<_, 8, { SERIES_ORDER + 1 }>(&hom, x, tr)
        });
        Ok(assemblies_from_ends(
            &self.platform,
            lengths,
            self.scale,
            &ends,
            &self.settings.newton,
        ))
    }
}

/// Order of the Taylor predictor. Measured (callgrind, test profile, 10 cases of each oracle
/// platform, all agreeing): orders 3, 4, 6 and 8 at the predictor tolerance below took 497,
/// 487, 542 and 623 M instructions — higher orders take fewer steps but each costs more.
const SERIES_ORDER: usize = 4;

/// The series tracker's settings from the general ones: the same corrector and endpoint
/// tolerances; steps up to the whole path (the series chooses the first one); a predictor
/// tolerance ten times the general one — the Newton corrector still contracts from there, and
/// it took a fifth fewer instructions than the same tolerance (measured as for
/// [`SERIES_ORDER`]: 487 against 615 M), with every case agreeing.
fn series_settings(general: &TrackerSettings) -> TrackerSettings {
    TrackerSettings {
        initial_step: 1.0,
        max_step: 1.0,
        predictor_tolerance: general.predictor_tolerance * 10.0,
        ..*general
    }
}
