//! The largest displacement one joint can cover in a fixed time, and from it the set of
//! durations in which it can reach its target.
//!
//! # Why this answers the time-optimal problem
//!
//! Fix a duration `T`. The velocity profiles `v(·)` on `[0, T]` with `v(0) = v₀`, `v̇(0) = a₀`,
//! `v(T) = v_f`, `v̇(T) = a_f`, `|v| ≤ v_max`, `|v̇| ≤ a_max` and `|v̈| ≤ j_max` form a
//! **convex** set (every constraint is linear in `v`), and the displacement `∫v dt` is linear
//! in `v`. So the displacements reachable in exactly `T` form an interval
//! `[D_min(T), D_max(T)]`, and
//!
//! ```text
//! T is a feasible duration  ⇔  T ≥ T_v  and  D_min(T) ≤ Δp ≤ D_max(T)          (1)
//! ```
//!
//! where `T_v` is the shortest time in which the velocity and acceleration can be brought from
//! `(v₀, a₀)` to `(v_f, a_f)` at all. The minimum time is the smallest `T` satisfying (1), and
//! the durations that a joint cannot take ("blocked intervals", the gaps Ruckig reports) are the
//! intervals where `D_max` dips below `Δp` or `D_min` rises above it. Any displacement in
//! between is reached by the convex combination `λ·v_max-profile + (1 − λ)·v_min-profile`, which
//! keeps every limit (`blend` in the module root).
//!
//! # The extremal profile
//!
//! `D_max(T)` is a linear optimal-control problem (maximise `∫v`, jerk input). Pontryagin's
//! principle with the costate of the position equal to 1 gives a jerk switching function
//! `λ_a(t) = t²/2 − c t + d`, a convex parabola, so off the constraint arcs the jerk follows the
//! sign pattern `+, −, +` (Bryson & Ho 1975, §3.9; Berscheid & Kröger 2021 use the same
//! seven-segment family). With the arcs on `a = ±a_max` and `v = v_max` inserted, every
//! maximiser is a **UDDU profile**: seven segments of jerk `+j, 0, −j, 0, −j, 0, +j`
//!
//! ```text
//! t₁: a₀ → a₁,   t₂: hold a₁ = a_max,   t₃: a₁ → 0,   t₄: cruise at v_max,
//! t₅: 0 → a₂,    t₆: hold a₂ = −a_max,  t₇: a₂ → a_f
//! ```
//!
//! For a given `T` the unknowns follow from the duration and velocity conditions
//!
//! ```text
//! T  = (2a₁ − 2a₂ − a₀ + a_f)/j + t₂ + t₆ (+ t₄)                                    (2)
//! Δv = (2a₁² − a₀² − 2a₂² + a_f²)/(2j) + a₁t₂ + a₂t₆                                 (3)
//! ```
//!
//! in five cases: (i) no hold and no cruise, where with `S = a₁ − a₂`, `P = a₁ + a₂`, (2) gives
//! `S = (jT + a₀ − a_f)/2` and (3) `P = (2jΔv + a₀² − a_f²)/(2S)`; (ii) a hold at `a_max` only,
//! where (2) gives `t₂` and (3) becomes `a₂² − 2a_max a₂ + c = 0`; (iii) a hold at `−a_max`
//! only, `a₁² + 2a_max a₁ + c' = 0`; (iv) both holds, linear in `t₂ ± t₆`; (v) the cruise, where
//! both halves are the fastest velocity changes to and from `(v_max, 0)` and `t₄` takes up the
//! rest of `T`. Each case is checked (non-negative durations, `|a| ≤ a_max`, peak velocity
//! `≤ v_max`) and the valid one with the largest displacement is `D_max(T)`. `D_min` is
//! `−D_max` of the mirrored problem.

use super::profile::integrate;

/// Relative tolerance on segment durations when checking a candidate profile.
pub const TIME_TOL: f64 = 1e-12;
/// Relative tolerance on the velocity and acceleration limits when checking a candidate.
pub const LIMIT_TOL: f64 = 1e-12;
/// Relative tolerance of the duration root finder.
pub const ROOT_TOL: f64 = 1e-15;

/// Jerk signs of the seven UDDU segments.
pub const PATTERN: [f64; 7] = [1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 1.0];

/// The boundary velocities and accelerations and the limits of one joint (after its brake).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// Start velocity and acceleration.
    pub v0: f64,
    /// Start acceleration.
    pub a0: f64,
    /// Target velocity.
    pub vf: f64,
    /// Target acceleration.
    pub af: f64,
    /// Velocity limit (> 0).
    pub v: f64,
    /// Acceleration limit (> 0).
    pub a: f64,
    /// Jerk limit (> 0).
    pub j: f64,
}

impl Edge {
    /// The problem with every velocity and acceleration negated (its `D_max` is `−D_min`).
    pub fn mirrored(&self) -> Self {
        Self {
            v0: -self.v0,
            a0: -self.a0,
            vf: -self.vf,
            af: -self.af,
            ..*self
        }
    }
}

/// A UDDU profile: the seven durations (jerks `PATTERN · j`) and its displacement `d`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Uddu {
    /// Segment durations (s).
    pub t: [f64; 7],
    /// Displacement over the profile.
    pub d: f64,
}

impl Uddu {
    /// Total duration.
    pub fn duration(&self) -> f64 {
        self.t.iter().sum()
    }
}

/// Checks a candidate (clamping round-off negatives to zero) and integrates its displacement.
fn check(e: &Edge, mut t: [f64; 7], total: f64) -> Option<Uddu> {
    let tol_t = TIME_TOL * (1.0 + total.abs());
    for x in t.iter_mut() {
        if !x.is_finite() || *x < -tol_t {
            return None;
        }
        *x = x.max(0.0);
    }
    let (mut p, mut v, mut a) = (0.0, e.v0, e.a0);
    let a_lim = e.a * (1.0 + LIMIT_TOL) + LIMIT_TOL;
    let mut a1 = e.a0;
    for k in 0..7 {
        (p, v, a) = integrate(t[k], p, v, a, PATTERN[k] * e.j);
        if a.abs() > a_lim {
            return None;
        }
        if k == 1 {
            a1 = a;
        }
        // The only interior velocity maximum is where the falling ramp crosses a = 0, at the
        // end of segment 3, when the acceleration was positive before it. (A start velocity
        // above the limit, forced by the initial state after a brake, only falls.)
        if k == 2 && a1 > 0.0 && v > e.v * (1.0 + LIMIT_TOL) + LIMIT_TOL {
            return None;
        }
    }
    let scale = 1.0 + e.v + e.a;
    if (v - e.vf).abs() > 1e-9 * scale || (a - e.af).abs() > 1e-9 * scale {
        return None;
    }
    Some(Uddu { t, d: p })
}

/// Durations of a profile without cruise from its peak accelerations and holds.
fn no_cruise(e: &Edge, a1: f64, t2: f64, a2: f64, t6: f64) -> [f64; 7] {
    let t35 = (a1 - a2) / e.j;
    let t3 = (a1.max(0.0) / e.j).min(t35.max(0.0));
    [
        (a1 - e.a0) / e.j,
        t2,
        t3,
        0.0,
        t35 - t3,
        t6,
        (e.af - a2) / e.j,
    ]
}

/// The cruise profile's durations with `t₄ = 0` (case (v)).
fn cruise_parts(e: &Edge) -> [f64; 7] {
    let (j, amax) = (e.j, e.a);
    // Fastest change from (v0, a0) up to (v_max, 0): +j, hold a_max, −j.
    let a1sq = j * (e.v - e.v0) + e.a0 * e.a0 / 2.0;
    let (a1, t2) = if a1sq <= amax * amax {
        (a1sq.max(0.0).sqrt(), 0.0)
    } else {
        (
            amax,
            (e.v - e.v0 - (2.0 * amax * amax - e.a0 * e.a0) / (2.0 * j)) / amax,
        )
    };
    // Fastest change from (v_max, 0) down to (vf, af): −j, hold −a_max, +j.
    let a2sq = j * (e.v - e.vf) + e.af * e.af / 2.0;
    let (a2, t6) = if a2sq <= amax * amax {
        (-a2sq.max(0.0).sqrt(), 0.0)
    } else {
        (
            -amax,
            (e.v - e.vf - (2.0 * amax * amax - e.af * e.af) / (2.0 * j)) / amax,
        )
    };
    [
        (a1 - e.a0) / j,
        t2,
        a1 / j,
        0.0,
        -a2 / j,
        t6,
        (e.af - a2) / j,
    ]
}

/// The cruise onset `T_c` (the shortest duration with a cruise at `v_max`) and the
/// displacement there. For `T ≥ T_c`, `D_max(T) = d_c + v_max (T − T_c)`.
pub fn cruise_onset(e: &Edge) -> Option<(f64, f64)> {
    let t = cruise_parts(e);
    let total: f64 = t.iter().sum();
    check(e, t, total).map(|u| (total, u.d))
}

/// The five cases of a UDDU profile of fixed duration (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Case {
    /// (i) no hold, no cruise.
    Free,
    /// (ii) hold at `+a_max`.
    HoldUp,
    /// (iii) hold at `−a_max`.
    HoldDown,
    /// (iv) both holds.
    HoldBoth,
    /// (v) cruise at `v_max`.
    Cruise,
}

/// The cases in the order they are tried (the most frequent first).
pub const CASES: [Case; 5] = [
    Case::Free,
    Case::Cruise,
    Case::HoldUp,
    Case::HoldDown,
    Case::HoldBoth,
];

/// The candidate of one case for duration `total`, if it is valid.
pub fn case_candidate(e: &Edge, total: f64, case: Case) -> Option<Uddu> {
    let (j, amax) = (e.j, e.a);
    let (a0, af) = (e.a0, e.af);
    let dv = e.vf - e.v0;
    let t = match case {
        Case::Cruise => {
            let mut t = cruise_parts(e);
            t[3] = total - t.iter().sum::<f64>();
            t
        }
        Case::Free => {
            let s = (j * total + a0 - af) / 2.0;
            if s <= 0.0 {
                return None;
            }
            let p = (2.0 * j * dv + a0 * a0 - af * af) / (2.0 * s);
            no_cruise(e, (s + p) / 2.0, 0.0, (p - s) / 2.0, 0.0)
        }
        Case::HoldUp => {
            let c = (2.0 * j * dv + 2.0 * amax * amax + a0 * a0
                - af * af
                - 2.0 * amax * j * total
                - 2.0 * amax * a0
                + 2.0 * amax * af)
                / 2.0;
            let disc = amax * amax - c;
            if disc < -LIMIT_TOL * amax * amax {
                return None;
            }
            let a2 = amax - disc.max(0.0).sqrt();
            let t2 = total - (2.0 * amax - 2.0 * a2 - a0 + af) / j;
            no_cruise(e, amax, t2, a2, 0.0)
        }
        Case::HoldDown => {
            let c =
                (2.0 * amax * amax - a0 * a0 + af * af - 2.0 * amax * j * total - 2.0 * amax * a0
                    + 2.0 * amax * af
                    - 2.0 * j * dv)
                    / 2.0;
            let disc = amax * amax - c;
            if disc < -LIMIT_TOL * amax * amax {
                return None;
            }
            let a1 = -amax + disc.max(0.0).sqrt();
            let t6 = total - (2.0 * a1 + 2.0 * amax - a0 + af) / j;
            no_cruise(e, a1, 0.0, -amax, t6)
        }
        Case::HoldBoth => {
            let r = total - (4.0 * amax - a0 + af) / j;
            let q = (dv - (af * af - a0 * a0) / (2.0 * j)) / amax;
            no_cruise(e, amax, (r + q) / 2.0, -amax, (r - q) / 2.0)
        }
    };
    check(e, t, total)
}

/// `D_max(T)`: the UDDU profile of duration `T` with the largest displacement, if any.
///
/// The maximiser is unique, and so is the valid case except where two cases meet (and
/// agree), so the first valid case in [`CASES`] order is returned (the randomised suite
/// checks this against Ruckig).
pub fn max_displacement(e: &Edge, total: f64) -> Option<Uddu> {
    CASES
        .iter()
        .find_map(|&case| case_candidate(e, total, case))
}

/// [`max_displacement`] trying the case `hint` first and leaving in it the case that is
/// valid: along a root search the case rarely changes, and the valid case is unique except
/// where two cases meet and agree, so the answer is the same.
pub fn max_displacement_hinted(e: &Edge, total: f64, hint: &mut Case) -> Option<Uddu> {
    if let Some(u) = case_candidate(e, total, *hint) {
        return Some(u);
    }
    CASES.iter().find_map(|&case| {
        if case == *hint {
            return None;
        }
        let u = case_candidate(e, total, case)?;
        *hint = case;
        Some(u)
    })
}

/// `dD_max/dT` of a UDDU profile: the (constant) Hamiltonian of the optimal-control problem.
/// With the position costate 1 the jerk switching function is the parabola
/// `λ_a = (t − τ_A)(t − τ_B)/2` whose roots bound the falling (`−j`) arc, so
/// `λ_v = −λ̇_a = (τ_A + τ_B)/2 − t` and, at `t = τ_A`,
///
/// ```text
/// H = v(τ_A) + a(τ_A)·(τ_B − τ_A)/2            (no cruise);      H = v_max  (cruise).
/// ```
pub fn slope(e: &Edge, u: &Uddu) -> f64 {
    if u.t[3] > 0.0 {
        return e.v;
    }
    let (_, v, a) = integrate(u.t[0], 0.0, e.v0, e.a0, e.j);
    let v = v + a * u.t[1];
    v + a * (u.t[2] + u.t[4]) / 2.0
}

/// The durations in `(lo, hi)` where `D_max` may be stationary (`H = 0`), at most two per
/// case, in closed form: in each case `H` is a convex function of the case's parameter, which
/// grows with `T` (module docs):
///
/// ```text
/// (i)   S = a₁ − a₂,  T = (2S − a₀ + a_f)/j,   H = v₀ − a₀²/(2j) + (3S² + 4K + K²/S²)/(8j)
/// (ii)  u = a_max − a₂,  T = (m + 2u²)/(2 a_max j),  H = C + (u² − 1.5 a_max u)/j
/// (iii) w = a₁ + a_max,  T = (w² + k)/(a_max j),  H = v₀ + (2w² − 3a_max w + a_max² − a₀²)/(2j)
/// (iv)  H linear in T with slope a_max/2
/// ```
///
/// with `K = jΔv + (a₀² − a_f²)/2`, `m = 2jΔv + a₀² − a_f² − 2a_max a₀ + 2a_max a_f`,
/// `C = v₀ + (a_max² − a₀² + m)/(2j) + a_max(a₀ − a_f)/j` and
/// `k = (a_f² − a₀² − 2a_max a₀ + 2a_max a_f − 2jΔv)/2`. Only roots whose case is valid there
/// (and so realises `D_max`, the valid case being unique) are kept, each as `(T, D_max(T))`.
pub fn stationary_points(e: &Edge, lo: f64, hi: f64, out: &mut [(f64, f64); 8]) -> usize {
    let (j, amax) = (e.j, e.a);
    let (a0, af, v0) = (e.a0, e.af, e.v0);
    let dv = e.vf - e.v0;
    let mut n = 0;
    let mut push = |t: f64, case: Case| {
        if !(t > lo && t < hi) || n >= out.len() {
            return;
        }
        if let Some(c) = case_candidate(e, t, case) {
            out[n] = (t, c.d);
            n += 1;
        }
    };
    // (i)
    let k = j * dv + (a0 * a0 - af * af) / 2.0;
    let c0 = v0 - a0 * a0 / (2.0 * j);
    let b = 4.0 * k + 8.0 * j * c0;
    let disc = b * b - 12.0 * k * k;
    if disc >= 0.0 {
        for x in [(-b - disc.sqrt()) / 6.0, (-b + disc.sqrt()) / 6.0] {
            if x > 0.0 {
                push((2.0 * x.sqrt() - a0 + af) / j, Case::Free);
            }
        }
    }
    // (ii)
    let m = 2.0 * j * dv + a0 * a0 - af * af - 2.0 * amax * a0 + 2.0 * amax * af;
    let c = v0 + (amax * amax - a0 * a0 + m) / (2.0 * j) + amax * (a0 - af) / j;
    let disc = 2.25 * amax * amax - 4.0 * j * c;
    if disc >= 0.0 {
        for u in [
            (1.5 * amax - disc.sqrt()) / 2.0,
            (1.5 * amax + disc.sqrt()) / 2.0,
        ] {
            if u >= 0.0 {
                push((m + 2.0 * u * u) / (2.0 * amax * j), Case::HoldUp);
            }
        }
    }
    // (iii)
    let kk = (af * af - a0 * a0 - 2.0 * amax * a0 + 2.0 * amax * af - 2.0 * j * dv) / 2.0;
    let c3 = amax * amax - a0 * a0 + 2.0 * j * v0;
    let disc = 9.0 * amax * amax - 8.0 * c3;
    if disc >= 0.0 {
        for w in [
            (3.0 * amax - disc.sqrt()) / 4.0,
            (3.0 * amax + disc.sqrt()) / 4.0,
        ] {
            if w >= 0.0 {
                push((w * w + kk) / (amax * j), Case::HoldDown);
            }
        }
    }
    // (iv): H = v₀ + (a_max² − a₀²)/(2j) + a_max(R + Q)/2 + a_max²/j = 0.
    let q = (dv - (af * af - a0 * a0) / (2.0 * j)) / amax;
    let r = -2.0 * (v0 + (amax * amax - a0 * a0) / (2.0 * j) + amax * amax / j) / amax - q;
    push(r + (4.0 * amax - a0 + af) / j, Case::HoldBoth);
    out[..n].sort_by(|x, y| x.0.total_cmp(&y.0));
    n
}

/// The shortest time `T_v` in which `(v₀, a₀)` can be brought to `(v_f, a_f)` (position
/// ignored), with its profile: `+j, hold a_max, −j` when the velocity must rise by more than a
/// direct acceleration ramp gives, else `−j, hold −a_max, +j`.
pub fn fastest_velocity_change(e: &Edge) -> Option<Uddu> {
    let (j, amax) = (e.j, e.a);
    let (a0, af) = (e.a0, e.af);
    let dv = e.vf - e.v0;
    let direct = if af >= a0 {
        (af * af - a0 * a0) / (2.0 * j)
    } else {
        (a0 * a0 - af * af) / (2.0 * j)
    };
    let t = if dv >= direct {
        let ap2 = j * dv + (a0 * a0 + af * af) / 2.0;
        let (ap, hold) = if ap2 <= amax * amax {
            (ap2.max(0.0).sqrt(), 0.0)
        } else {
            (
                amax,
                (dv - (2.0 * amax * amax - a0 * a0 - af * af) / (2.0 * j)) / amax,
            )
        };
        no_cruise(e, ap.max(a0).max(af), hold, af, 0.0)
    } else {
        let an2 = -j * dv + (a0 * a0 + af * af) / 2.0;
        let (an, hold) = if an2 <= amax * amax {
            (-an2.max(0.0).sqrt(), 0.0)
        } else {
            (
                -amax,
                (-dv - (2.0 * amax * amax - a0 * a0 - af * af) / (2.0 * j)) / amax,
            )
        };
        no_cruise(e, a0, 0.0, an.min(a0).min(af), hold)
    };
    let total: f64 = t.iter().sum();
    check(e, t, total)
}

/// Finds a root of `f` in `[a, b]` where `f(a)` and `f(b)` have opposite signs (or one is
/// zero): the Anderson–Björck variant of regula falsi (Anderson & Björck 1973), with a
/// bisection step whenever the interval does not shrink by half.
pub fn find_root(
    mut f: impl FnMut(f64) -> f64,
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
) -> f64 {
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let mut side = 0i8;
    for _ in 0..200 {
        let width = b - a;
        if width.abs() <= ROOT_TOL * (1.0 + a.abs().max(b.abs())) {
            break;
        }
        let mut x = (a * fb - b * fa) / (fb - fa);
        if !x.is_finite() || x <= a.min(b) || x >= a.max(b) {
            x = 0.5 * (a + b);
        }
        let fx = f(x);
        if fx == 0.0 {
            return x;
        }
        if !fx.is_finite() {
            // Outside every candidate's validity (round-off near a case boundary): bisect.
            let m = 0.5 * (a + b);
            let fm = f(m);
            if fm.is_finite() && (fm > 0.0) == (fb > 0.0) {
                b = m;
                fb = fm;
            } else {
                a = m;
                fa = if fm.is_finite() { fm } else { fa };
            }
            continue;
        }
        let old = width.abs();
        if (fx > 0.0) == (fb > 0.0) {
            // The root lies in [a, x].
            let m = 1.0 - fx / fb;
            b = x;
            fb = fx;
            if side == -1 {
                fa *= if m > 0.0 { m } else { 0.5 };
            }
            side = -1;
        } else {
            let m = 1.0 - fx / fa;
            a = x;
            fa = fx;
            if side == 1 {
                fb *= if m > 0.0 { m } else { 0.5 };
            }
            side = 1;
        }
        if (b - a).abs() > 0.5 * old {
            let m = 0.5 * (a + b);
            let fm = f(m);
            if fm == 0.0 {
                return m;
            }
            if (fm > 0.0) == (fb > 0.0) {
                b = m;
                fb = fm;
            } else {
                a = m;
                fa = fm;
            }
            side = 0;
        }
    }
    if fa.abs() < fb.abs() {
        a
    } else {
        b
    }
}

/// The durations in which the velocity and acceleration alone can be brought from
/// `(v₀, a₀)` to `(v_f, a_f)` have at most one gap beyond `T_v`.
///
/// The largest velocity change in a time `T` (acceleration `a₀ → a_f`, `|a| ≤ a_max`,
/// `|ȧ| ≤ j`) is the ramp `+j` to the peak `a₁ = (a₀ + a_f + jT)/2` and back `−j` (held at
/// `a_max` when `a₁` would exceed it): `ΔV_max(T) = (2a₁² − a₀² − a_f²)/(2j)`, with
/// `dΔV_max/dT = a₁`, convex in `T`. So `ΔV_max(T) < Δv` exactly while
/// `|a₁| < √M`, `M = jΔv + (a₀² + a_f²)/2`: a gap `(T_lo, T_hi)` when both ends lie on the
/// ramp branch. `ΔV_min` mirrors it; only one of the two can dip (they need `a₀ + a_f` of
/// opposite signs).
pub fn velocity_gap(e: &Edge, tv: f64) -> Option<(f64, f64)> {
    for sign in [1.0, -1.0] {
        let (a0, af, dv) = (sign * e.a0, sign * e.af, sign * (e.vf - e.v0));
        let m = e.j * dv + (a0 * a0 + af * af) / 2.0;
        if m <= 0.0 {
            continue;
        }
        let r = m.sqrt();
        if -r < a0.max(af) {
            continue;
        }
        let t_lo = (-2.0 * r - a0 - af) / e.j;
        let t_hi = if r <= e.a {
            (2.0 * r - a0 - af) / e.j
        } else {
            (2.0 * e.a - a0 - af) / e.j
                + (dv - (2.0 * e.a * e.a - a0 * a0 - af * af) / (2.0 * e.j)) / e.a
        };
        if t_lo > tv * (1.0 + TIME_TOL) && t_hi > t_lo {
            return Some((t_lo, t_hi));
        }
    }
    None
}

/// The most feasible intervals [`feasible_set`] reports.
pub const MAX_INTERVALS: usize = 6;

/// Feasible durations of one joint: disjoint closed intervals `[l, r]` in increasing order,
/// the last one unbounded (`r = ∞`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FeasibleSet {
    /// The intervals.
    pub intervals: [(f64, f64); MAX_INTERVALS],
    /// How many are used.
    pub len: usize,
}

impl FeasibleSet {
    fn push(&mut self, l: f64, r: f64) {
        if self.len > 0 && l <= self.intervals[self.len - 1].1 {
            self.intervals[self.len - 1].1 = self.intervals[self.len - 1].1.max(r);
        } else if self.len < MAX_INTERVALS {
            self.intervals[self.len] = (l, r);
            self.len += 1;
        } else {
            // Out of room: merge into the last interval (conservative only in gap width).
            self.intervals[self.len - 1].1 = r;
        }
    }
}

/// `w(T) = min(D_max(T) − Δp, Δp − D_min(T))`: `T` is feasible exactly where `w ≥ 0`
/// (equation (1) of the module docs). NaN where no profile exists (a velocity gap).
fn slack(e: &Edge, m: &Edge, dp: f64, t: f64) -> f64 {
    match (max_displacement(e, t), max_displacement(m, t)) {
        (Some(u), Some(l)) => (u.d - dp).min(dp + l.d),
        _ => f64::NAN,
    }
}

/// The feasible durations `{T : D_min(T) ≤ Δp ≤ D_max(T)}` of one joint (brake excluded).
///
/// The velocity-feasible durations are `[T_v, T_lo] ∪ [T_hi, ∞)` ([`velocity_gap`]). Beyond
/// both cruise onsets `D_max` and `D_min` are linear with slopes `±v_max`, so the tail is
/// feasible from a point computed in closed form. On each bounded piece, the stationary
/// points of `D_max` and of `D_min` ([`stationary_points`]) split it into intervals where
/// each is monotone; a crossing of `Δp` in such an interval is found by Newton's method on
/// [`slope`] (or [`find_root`] where a case boundary defeats it). The crossings, sorted, switch
/// each bound's admission of `Δp` on and off, which gives the feasible intervals.
pub fn feasible_set(e: &Edge, dp: f64, fastest: &Uddu) -> Option<FeasibleSet> {
    let m = e.mirrored();
    let tv = fastest.duration();
    let (tc_u, dc_u) = cruise_onset(e)?;
    let (tc_l, dc_l) = cruise_onset(&m)?;
    let tail = tc_u.max(tc_l).max(tv);
    // For T ≥ tail: D_max = dc_u + v(T − tc_u) ≥ dp and D_min = −dc_l − v(T − tc_l) ≤ dp.
    let tail_start = (tc_u + (dp - dc_u) / e.v).max(tc_l + (-dp - dc_l) / e.v);
    let mut pieces = [(tv, tail), (f64::NAN, f64::NAN)];
    if let Some((lo, hi)) = velocity_gap(e, tv) {
        if lo < tail {
            pieces = [(tv, lo), (hi, tail.max(hi))];
        }
    }
    let mut out = FeasibleSet::default();
    let mut b_end = tv;
    for (i, &(a, b)) in pieces.iter().enumerate() {
        if !(b > a) {
            continue;
        }
        b_end = b_end.max(b);
        // Known without a case search: at T_v the profile is the unique fastest one
        // (D_max = D_min), and from the cruise onsets on both bounds are linear.
        let at_a = (i == 0).then_some((fastest.d, -fastest.d));
        let at_b =
            (b >= tc_u && b >= tc_l).then_some((dc_u + e.v * (b - tc_u), dc_l + e.v * (b - tc_l)));
        scan_piece(e, &m, dp, (a, at_a), (b, at_b), &mut out);
    }
    out.push(tail_start.max(b_end), f64::INFINITY);
    Some(out)
}

/// Where one bound starts or stops admitting `Δp`: `D_max(T) − Δp` (`upper`) or
/// `Δp − D_min(T)` changes sign at `t`, and is `≥ 0` after it exactly when `after`.
#[derive(Clone, Copy, Debug, Default)]
struct Crossing {
    t: f64,
    upper: bool,
    after: bool,
}

/// Room for the crossings of both bounds on one piece (up to eight stationary points each).
const MAX_CROSSINGS: usize = 20;

/// The crossings of `D_max(T) = target` of `e` on `(a, b)`, appended to `out`, and whether
/// `D_max(a) ≥ target`. Between consecutive stationary points `D_max` is monotone, so a sign
/// change of `D_max − target` between them is one crossing, found by [`newton_root`].
/// `None` when `D_max` could not be evaluated at a knot (round-off at a case boundary): the
/// caller then samples the slack instead.
fn crossings(
    e: &Edge,
    target: f64,
    upper: bool,
    (a, d_a): (f64, Option<f64>),
    (b, d_b): (f64, Option<f64>),
    out: &mut [Crossing; MAX_CROSSINGS],
    n: &mut usize,
) -> Option<bool> {
    let mut st = [(0.0, 0.0); 8];
    let ns = stationary_points(e, a, b, &mut st);
    let mut hint = Case::Free;
    let d = |t: f64, hint: &mut Case| {
        max_displacement_hinted(e, t, hint).map_or(f64::NAN, |u| u.d) - target
    };
    // At the ends of a piece the profile is unique and round-off can leave every case a hair
    // invalid: step inside by a relative 1e-12 there.
    let nudge = |t: f64, inward: f64, hint: &mut Case| {
        let f = d(t, hint);
        if f.is_finite() {
            f
        } else {
            d(t + inward * (1e-12 * (1.0 + t.abs())), hint)
        }
    };
    let mut t0 = a;
    let mut f0 = match d_a {
        Some(x) => x - target,
        None => nudge(a, 1.0, &mut hint),
    };
    if !f0.is_finite() {
        return None;
    }
    let first = f0 >= 0.0;
    for k in 0..=ns {
        let (t1, f1) = if k < ns {
            (st[k].0, st[k].1 - target)
        } else {
            let f = match d_b {
                Some(x) => x - target,
                None => nudge(b, -1.0, &mut hint),
            };
            (b, f)
        };
        if !f1.is_finite() {
            return None;
        }
        if (f0 >= 0.0) != (f1 >= 0.0) {
            if *n >= out.len() {
                return None;
            }
            let t = newton_root(e, target, &mut hint, (t0, f0), (t1, f1))
                .unwrap_or_else(|| find_root(|t| d(t, &mut Case::Free), t0, f0, t1, f1));
            out[*n] = Crossing {
                t,
                upper,
                after: f1 >= 0.0,
            };
            *n += 1;
        }
        t0 = t1;
        f0 = f1;
    }
    Some(first)
}

/// The root of `D_max(T) = target` between `(a, f(a))` and `(b, f(b))` of opposite signs, by
/// Newton's method on the slope `dD_max/dT` ([`slope`]), kept inside the shrinking bracket by
/// bisection (Press et al. 2007, *Numerical Recipes*, 3rd ed., §9.4, `rtsafe`). `None` when
/// `D_max` cannot be evaluated at an iterate.
fn newton_root(
    e: &Edge,
    target: f64,
    hint: &mut Case,
    (a, fa): (f64, f64),
    (b, fb): (f64, f64),
) -> Option<f64> {
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    // `lo` keeps the negative side, `hi` the positive one.
    let (mut lo, mut hi) = if fa < 0.0 { (a, b) } else { (b, a) };
    let mut x = a - fa * (b - a) / (fb - fa);
    if !(x > a.min(b) && x < a.max(b)) {
        x = 0.5 * (a + b);
    }
    let mut step_before = (b - a).abs();
    for _ in 0..100 {
        let u = max_displacement_hinted(e, x, hint)?;
        let f = u.d - target;
        if f == 0.0 {
            return Some(x);
        }
        if f < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let step = f / slope(e, &u);
        let next = x - step;
        let (l, h) = (lo.min(hi), lo.max(hi));
        let tol = NEWTON_TOL * (1.0 + x.abs());
        if next.is_finite() && next > l && next < h && step.abs() < 0.5 * step_before {
            step_before = step.abs();
            x = next;
            if step.abs() <= tol {
                return Some(x);
            }
        } else {
            step_before = 0.5 * (h - l);
            x = 0.5 * (l + h);
            if h - l <= 2.0 * ROOT_TOL * (1.0 + x.abs()) {
                return Some(x);
            }
        }
    }
    Some(x)
}

/// The Newton step below which [`newton_root`] stops (relative): the error after a step of
/// size δ is of order δ² (the convergence is quadratic), far below [`ROOT_TOL`].
const NEWTON_TOL: f64 = 1e-11;

/// Appends the feasible sub-intervals of `[a, b]` to `out`: the crossings of both bounds,
/// sorted, switch the feasibility (both bounds admit `Δp`) on and off.
/// `at_a` and `at_b` are `(D_max, −D_min)` at the ends when known.
fn scan_piece(
    e: &Edge,
    m: &Edge,
    dp: f64,
    (a, at_a): (f64, Option<(f64, f64)>),
    (b, at_b): (f64, Option<(f64, f64)>),
    out: &mut FeasibleSet,
) {
    let mut ev = [Crossing::default(); MAX_CROSSINGS];
    let mut n = 0;
    let (up_a, low_a) = (at_a.map(|x| x.0), at_a.map(|x| x.1));
    let (up_b, low_b) = (at_b.map(|x| x.0), at_b.map(|x| x.1));
    let (Some(mut up), Some(mut low)) = (
        crossings(e, dp, true, (a, up_a), (b, up_b), &mut ev, &mut n),
        crossings(m, -dp, false, (a, low_a), (b, low_b), &mut ev, &mut n),
    ) else {
        return scan_piece_sampled(e, m, dp, a, b, out);
    };
    let ev = &mut ev[..n];
    ev.sort_by(|x, y| x.t.total_cmp(&y.t));
    let mut open = (up && low).then_some(a);
    for c in ev.iter() {
        if c.upper {
            up = c.after;
        } else {
            low = c.after;
        }
        match (up && low, open) {
            (true, None) => open = Some(c.t),
            (false, Some(l)) => {
                out.push(l, c.t);
                open = None;
            }
            _ => {}
        }
    }
    if let Some(l) = open {
        out.push(l, b);
    }
}

/// The crossings of `D(T) = target` on `(a, b)` for the `D_max` of `e`, appended to `roots`
/// (the fallback of [`scan_piece_sampled`]).
fn crossings_sampled(e: &Edge, target: f64, a: f64, b: f64, roots: &mut [f64; 12], n: &mut usize) {
    let mut st = [(0.0, 0.0); 8];
    let ns = stationary_points(e, a, b, &mut st);
    let d = |t: f64| max_displacement(e, t).map_or(f64::NAN, |u| u.d) - target;
    // At the ends of a piece the profile is unique and round-off can leave every case a hair
    // invalid: step inside by a relative 1e-12 there.
    let nudge = |t: f64, inward: f64| {
        let f = d(t);
        if f.is_finite() {
            f
        } else {
            d(t + inward * (1e-12 * (1.0 + t.abs())))
        }
    };
    let mut t0 = a;
    let mut f0 = nudge(a, 1.0);
    for k in 0..=ns {
        let t1 = if k < ns { st[k].0 } else { b };
        let f1 = if k < ns { d(t1) } else { nudge(b, -1.0) };
        if f0.is_finite()
            && f1.is_finite()
            && (f0 > 0.0) != (f1 > 0.0)
            && f0 != 0.0
            && f1 != 0.0
            && *n < roots.len()
        {
            roots[*n] = find_root(d, t0, f0, t1, f1);
            *n += 1;
        }
        t0 = t1;
        f0 = f1;
    }
}

/// Appends the feasible sub-intervals of `[a, b]` to `out`, testing the slack between the
/// crossings (where `D_max` could not be evaluated at a knot).
fn scan_piece_sampled(e: &Edge, m: &Edge, dp: f64, a: f64, b: f64, out: &mut FeasibleSet) {
    let mut pts = [0.0; 12];
    let mut n = 0;
    crossings_sampled(e, dp, a, b, &mut pts, &mut n);
    crossings_sampled(m, -dp, a, b, &mut pts, &mut n);
    pts[..n].sort_by(f64::total_cmp);
    // Feasibility is constant between consecutive crossings: test each gap's midpoint, and
    // the crossings themselves (a tangency can be feasible at one point only).
    let mut open: Option<f64> = None;
    let mut prev = a;
    let w = |t: f64| {
        let x = slack(e, m, dp, t);
        if x.is_finite() {
            x
        } else {
            let inward = if t <= 0.5 * (a + b) { 1.0 } else { -1.0 };
            slack(e, m, dp, t + inward * 1e-12 * (1.0 + t.abs()))
        }
    };
    if w(a) >= 0.0 {
        open = Some(a);
    }
    for k in 0..=n {
        let next = if k < n { pts[k] } else { b };
        let mid = 0.5 * (prev + next);
        if next > prev {
            let ok = w(mid) >= 0.0;
            match (ok, open) {
                (true, None) => open = Some(prev),
                (false, Some(l)) => {
                    out.push(l, prev);
                    open = None;
                }
                _ => {}
            }
        }
        prev = next;
    }
    match open {
        Some(l) => out.push(l, b),
        None => {
            if w(b) >= 0.0 {
                out.push(b, b);
            }
        }
    }
}
