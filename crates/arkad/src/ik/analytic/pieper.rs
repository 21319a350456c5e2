//! Pieper's decoupling for arms whose last three axes intersect (a spherical wrist): the wrist
//! centre fixes the first three joints, the orientation the last three (D. L. Pieper, "The
//! kinematics of manipulators under computer control", PhD thesis, Stanford 1968; Craig,
//! *Introduction to Robotics*, 3rd ed. 2005, §4.6).
//!
//! Craig derives it on a modified DH table; here it is written on the product-of-exponentials
//! form (see [`geometry`](super::geometry)), which any DH table (standard or modified) or URDF
//! gives, for a first-three-joint structure RRR or RRP of any geometry.
//!
//! # Position
//!
//! Let p1, p2 be the feet of the common normal of axes 1 and 2 (length a, unit n from p1 to
//! p2, `m = ω₂ × n`, `cα = ω₁ᵀω₂`, `sα = ω₁ᵀm`). The wrist centre `c = G·c⁰` (`G = T·M⁻¹`) equals
//! `e^{ξ̂₁θ₁}(p2 + R(ω₂, θ₂)·w)` with `w = e^{ξ̂₃θ₃}c⁰ − p2` (θ3 or the prismatic d3). Rotation
//! about axis 1 keeps the distance from p1 and the component along ω₁, which gives, with
//! `r² = ‖c − p1‖²`, `h = ω₁ᵀ(c − p1)`, `w₂ = ω₂ᵀw` and `(u₁, u₂) = Rot(θ₂)·(nᵀw, mᵀw)`:
//!
//! ```text
//! (1)  u₁ = (r² − ‖w‖² − a²) / (2a)
//! (2)  u₂ = (h − cα·w₂) / sα
//! (3)  u₁² + u₂² = ‖w‖² − w₂²
//! ```
//!
//! In general (a ≠ 0, sα ≠ 0) substituting (1), (2) into (3) gives one equation in θ3 that is
//! a trigonometric polynomial of degree 2 (‖w‖² and w₂ are linear in cos θ3, sin θ3), a quartic
//! in `t = tan(θ3/2)` (Craig eq. 4.74–4.77), or a quartic in d3 for a prismatic joint. When
//! axes 1 and 2 intersect (a = 0) equation (1) becomes `‖w‖² = r²` and when they are parallel
//! (sα = 0) equation (2) becomes `cα·w₂ = h`: both give two roots, and the free one of u₁, u₂
//! has two signs. Then `θ2 = atan2(u₂, u₁) − atan2(mᵀw, nᵀw)` and θ1 by subproblem 1. The quartic's
//! coefficients come from five samples of the equation (a discrete Fourier transform, exact for
//! degree 2) and its roots from Aberth's iteration (`numeric/polynomial.rs`), polished by Newton's
//! method; roots that do not reproduce the wrist centre to 1e-6 of the arm's size are dropped.
//!
//! # Orientation
//!
//! `R(ω₄, θ₄)·R(ω₅, θ₅)·R(ω₆, θ₆) = (R₁R₂R₃)ᵀ·R_G`: subproblem 2 on ω₆ for θ4, θ5 (two
//! solutions, no-flip / flip) and subproblem 1 for θ6. When axes 4 and 6 align (singular
//! wrist) θ4 comes from the seed.

use std::f64::consts::{PI, TAU};

use nalgebra::{Point3, Vector3};

use super::geometry::{
    any_perpendicular, closest_points, distance_to_axis, intersection, parallel, ChainGeometry,
    Screw, DISTANCE_TOLERANCE,
};
use super::subproblems::{
    sp1, sp2, trig_linear, Sp2Solution, DEGENERACY_TOLERANCE, FEASIBILITY_TOLERANCE,
};
use super::RawSolutions;
use crate::model::JointKind;
use crate::numeric::polynomial::roots_into;
use crate::numeric::C64;
use crate::spatial::Transform;

/// Which of equations (1)–(3) of the module docs determine the third joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Case {
    /// a ≠ 0, sα ≠ 0: the quartic.
    General,
    /// Axes 1 and 2 intersect: equation (1) alone.
    Intersecting,
    /// Axes 1 and 2 are parallel: equation (2) alone.
    Parallel,
}

/// Pieper's solver for one chain.
#[derive(Debug, Clone, PartialEq)]
pub struct PieperSolver {
    screws: [Screw; 6],
    home_inv: Transform,
    /// Wrist centre at q = 0.
    c0: Vector3<f64>,
    p1: Vector3<f64>,
    p2: Vector3<f64>,
    a: f64,
    n: Vector3<f64>,
    m: Vector3<f64>,
    ca: f64,
    sa: f64,
    case: Case,
    x6: Vector3<f64>,
    scale: f64,
}

impl PieperSolver {
    /// The solver for a chain RRR or RRP followed by three revolute joints whose axes meet in
    /// one point, or `None`.
    pub fn from_geometry(g: &ChainGeometry) -> Option<Self> {
        let kinds = g.kinds();
        if kinds != "RRRRRR" && kinds != "RRPRRR" {
            return None;
        }
        let s: [Screw; 6] = std::array::from_fn(|i| g.screws[i]);
        if parallel(&s[3].axis, &s[4].axis) || parallel(&s[4].axis, &s[5].axis) {
            return None;
        }
        let c0 = intersection(&s[3], &s[4])?;
        if distance_to_axis(&s[5], &c0) > DISTANCE_TOLERANCE {
            return None;
        }
        if s[2].kind == JointKind::Revolute
            && distance_to_axis(&s[2], &c0) < 1e3 * DISTANCE_TOLERANCE
        {
            return None;
        }
        let (w1, w2) = (s[0].axis, s[1].axis);
        let (p1, p2) = match closest_points(&s[0].point, &w1, &s[1].point, &w2) {
            Some(pq) => pq,
            None => {
                // Parallel axes: the foot of p2 on axis 1.
                let p2 = s[1].point;
                (s[0].point + w1 * w1.dot(&(p2 - s[0].point)), p2)
            }
        };
        let a = (p2 - p1).norm();
        let n = if a > DISTANCE_TOLERANCE {
            (p2 - p1) / a
        } else {
            let c = w1.cross(&w2);
            if c.norm() < 1e-6 {
                return None;
            }
            c.normalize()
        };
        let m = w2.cross(&n);
        let (ca, sa) = (w1.dot(&w2), w1.dot(&m));
        let case = if a <= DISTANCE_TOLERANCE {
            Case::Intersecting
        } else if sa.abs() <= 1e-9 {
            Case::Parallel
        } else {
            Case::General
        };
        if case == Case::Parallel && ca.abs() < 0.5 {
            return None;
        }
        Some(Self {
            screws: s,
            home_inv: g.home.inverse(),
            c0,
            p1,
            p2,
            a,
            n,
            m,
            ca,
            sa,
            case,
            x6: any_perpendicular(&s[5].axis),
            scale: g.scale(),
        })
    }

    /// `w(x) = e^{ξ̂₃x}·c⁰ − p2` for the third joint's value x.
    fn w(&self, x: f64) -> Vector3<f64> {
        (self.screws[2].exp(x) * Point3::from(self.c0)).coords - self.p2
    }

    /// The values of the third joint solving the position equations, with a degeneracy flag.
    fn third_joint(&self, r2: f64, h: f64, fallback: f64, out: &mut [f64; 4]) -> (usize, bool) {
        let revolute = self.screws[2].kind == JointKind::Revolute;
        let w2 = self.screws[1].axis;
        let s2 = self.scale * self.scale;
        match self.case {
            Case::General => {
                let g = |x: f64| {
                    let w = self.w(x);
                    let (ww, wz) = (w.norm_squared(), w2.dot(&w));
                    let e1 = ww + self.a * self.a - r2;
                    let e2 = h - self.ca * wz;
                    self.sa * self.sa * e1 * e1
                        + 4.0 * self.a * self.a * (e2 * e2 - self.sa * self.sa * (ww - wz * wz))
                };
                if revolute {
                    let c = trig_poly2(g);
                    let (mut n, roots) = (0, &mut [0.0; 4]);
                    let coeffs = [
                        c[0] - c[1] + c[3],
                        2.0 * c[2] - 4.0 * c[4],
                        2.0 * c[0] - 6.0 * c[3],
                        2.0 * c[2] + 4.0 * c[4],
                        c[0] + c[1] + c[3],
                    ];
                    let big = coeffs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    let mut first = 0;
                    if coeffs[0].abs() <= 1e-12 * big {
                        roots[0] = PI;
                        n = 1;
                        first = 1;
                    }
                    let (k, t) = real_roots(&coeffs[first..]);
                    for &ti in &t[..k] {
                        if n < 4 {
                            roots[n] = 2.0 * ti.atan();
                            n += 1;
                        }
                    }
                    for r in roots[..n].iter_mut() {
                        *r = polish(&g, *r);
                    }
                    out[..n].copy_from_slice(&roots[..n]);
                    (n, false)
                } else {
                    let c = poly_samples_deg4(g, self.scale);
                    let (k, t) = real_roots(&c);
                    for (o, &ti) in out.iter_mut().zip(&t[..k]) {
                        *o = polish(&g, ti);
                    }
                    (k, false)
                }
            }
            Case::Intersecting => {
                // ‖w‖² = r².
                if revolute {
                    let (l0, l1, l2) = trig_linear_parts(|x| self.w(x).norm_squared());
                    let roots = trig_linear(l1, l2, r2 - l0, s2, fallback);
                    out[..roots.len()].copy_from_slice(roots.as_slice());
                    (roots.len(), roots.degenerate)
                } else {
                    let (q0, q1, q2) = quadratic_parts(|x| self.w(x).norm_squared() - r2);
                    quadratic_roots(q2, q1, q0, s2, out)
                }
            }
            Case::Parallel => {
                // cα·w₂ = h.
                let target = h / self.ca;
                if revolute {
                    let (l0, l1, l2) = trig_linear_parts(|x| w2.dot(&self.w(x)));
                    let roots = trig_linear(l1, l2, target - l0, self.scale, fallback);
                    out[..roots.len()].copy_from_slice(roots.as_slice());
                    (roots.len(), roots.degenerate)
                } else {
                    let (l0, l1) = (
                        w2.dot(&self.w(0.0)),
                        w2.dot(&self.w(1.0)) - w2.dot(&self.w(0.0)),
                    );
                    if l1.abs() <= DEGENERACY_TOLERANCE {
                        return (0, false);
                    }
                    out[0] = (target - l0) / l1;
                    (1, false)
                }
            }
        }
    }

    pub(crate) fn solve(&self, target: &Transform, fallback: &[f64], out: &mut RawSolutions) {
        let s = &self.screws;
        let g = target * self.home_inv;
        let c = (g * Point3::from(self.c0)).coords;
        let d = c - self.p1;
        let (r2, h) = (d.norm_squared(), s[0].axis.dot(&d));
        let mut third = [0.0; 4];
        let (count, deg3) = self.third_joint(r2, h, fallback[2], &mut third);
        let w2 = s[1].axis;
        let mut arm = 0;
        for &x3 in &third[..count] {
            let w = self.w(x3);
            let (wn, wm, wz) = (self.n.dot(&w), self.m.dot(&w), w2.dot(&w));
            let perp2 = (w.norm_squared() - wz * wz).max(0.0);
            let mut pairs = [(0.0, 0.0); 2];
            let mut np = 0;
            let mut boundary = false;
            match self.case {
                Case::General => {
                    pairs[0] = (
                        (r2 - w.norm_squared() - self.a * self.a) / (2.0 * self.a),
                        (h - self.ca * wz) / self.sa,
                    );
                    np = 1;
                }
                Case::Intersecting => {
                    let u2 = (h - self.ca * wz) / self.sa;
                    let rest = perp2 - u2 * u2;
                    if rest >= -FEASIBILITY_TOLERANCE * self.scale * self.scale {
                        let u1 = rest.max(0.0).sqrt();
                        boundary = rest <= FEASIBILITY_TOLERANCE * self.scale * self.scale;
                        pairs = [(u1, u2), (-u1, u2)];
                        np = 2;
                    }
                }
                Case::Parallel => {
                    let u1 = (r2 - w.norm_squared() - self.a * self.a) / (2.0 * self.a);
                    let rest = perp2 - u1 * u1;
                    if rest >= -FEASIBILITY_TOLERANCE * self.scale * self.scale {
                        let u2 = rest.max(0.0).sqrt();
                        boundary = rest <= FEASIBILITY_TOLERANCE * self.scale * self.scale;
                        pairs = [(u1, u2), (u1, -u2)];
                        np = 2;
                    }
                }
            }
            for &(u1, u2) in &pairs[..np] {
                let theta2 = u2.atan2(u1) - wm.atan2(wn);
                let e2 = s[1].exp(theta2);
                let y = (e2 * Point3::from(self.p2 + w)).coords;
                let (theta1, free1) = match sp1(&s[0].axis, &(y - s[0].point), &(c - s[0].point)) {
                    Some(t) => (t, false),
                    None => (fallback[0], true),
                };
                let e123 = s[0].exp(theta1) * e2 * s[2].exp(x3);
                let centre = (e123 * Point3::from(self.c0)).coords;
                if (centre - c).norm() > 1e-6 * self.scale || arm >= 4 {
                    continue;
                }
                let rw = e123.rotation.transpose() * g.rotation;
                let mut wrist = [Sp2Solution {
                    theta1: 0.0,
                    theta2: 0.0,
                    degenerate: false,
                }; 2];
                let nw = sp2(
                    &s[3].axis,
                    &s[4].axis,
                    &s[5].axis,
                    &(rw * s[5].axis),
                    fallback[3],
                    &mut wrist,
                );
                for (iw, sol) in wrist[..nw].iter().enumerate() {
                    let r45 = s[3].rotation(sol.theta1) * s[4].rotation(sol.theta2);
                    let r6 = r45.transpose() * rw;
                    let theta6 = sp1(&s[5].axis, &self.x6, &(r6 * self.x6)).unwrap_or(fallback[5]);
                    out.push(
                        &[theta1, theta2, x3, sol.theta1, sol.theta2, theta6],
                        label(arm, iw),
                        deg3 || boundary || free1 || sol.degenerate,
                    );
                }
                arm += 1;
            }
        }
    }
}

fn label(arm: usize, wrist: usize) -> &'static str {
    const LABELS: [&str; 8] = [
        "arm1-noflip",
        "arm1-flip",
        "arm2-noflip",
        "arm2-flip",
        "arm3-noflip",
        "arm3-flip",
        "arm4-noflip",
        "arm4-flip",
    ];
    LABELS[(arm * 2 + wrist.min(1)).min(7)]
}

/// The coefficients `[A0, A1, B1, A2, B2]` of a trigonometric polynomial of degree 2,
/// `f(θ) = A0 + A1·cos θ + B1·sin θ + A2·cos 2θ + B2·sin 2θ`, from five equally spaced samples
/// (the discrete Fourier transform, exact for degree ≤ 2).
fn trig_poly2(f: impl Fn(f64) -> f64) -> [f64; 5] {
    let mut c = [0.0; 5];
    for j in 0..5 {
        let t = TAU * j as f64 / 5.0;
        let v = f(t);
        c[0] += v / 5.0;
        c[1] += 0.4 * v * t.cos();
        c[2] += 0.4 * v * t.sin();
        c[3] += 0.4 * v * (2.0 * t).cos();
        c[4] += 0.4 * v * (2.0 * t).sin();
    }
    c
}

/// `(l0, l1, l2)` with `f(θ) = l0 + l1·cos θ + l2·sin θ` for an f of that form.
fn trig_linear_parts(f: impl Fn(f64) -> f64) -> (f64, f64, f64) {
    let (a, b, c) = (f(0.0), f(PI / 2.0), f(PI));
    let l0 = 0.5 * (a + c);
    (l0, a - l0, b - l0)
}

/// `(q0, q1, q2)` with `f(x) = q0 + q1·x + q2·x²` for an f of that form.
fn quadratic_parts(f: impl Fn(f64) -> f64) -> (f64, f64, f64) {
    let (a, b, c) = (f(-1.0), f(0.0), f(1.0));
    (b, 0.5 * (c - a), 0.5 * (a + c) - b)
}

/// Real roots of `q2·x² + q1·x + q0` into `out`; the flag marks a double root.
fn quadratic_roots(q2: f64, q1: f64, q0: f64, scale: f64, out: &mut [f64; 4]) -> (usize, bool) {
    if q2.abs() <= DEGENERACY_TOLERANCE * scale {
        if q1.abs() <= DEGENERACY_TOLERANCE * scale {
            return (0, false);
        }
        out[0] = -q0 / q1;
        return (1, false);
    }
    let disc = q1 * q1 - 4.0 * q2 * q0;
    let tol = FEASIBILITY_TOLERANCE * q1.abs().max(q2.abs()).max(q0.abs()).powi(2);
    if disc < -tol {
        return (0, false);
    }
    let sq = disc.max(0.0).sqrt();
    let qq = -0.5 * (q1 + q1.signum() * sq);
    out[0] = if qq != 0.0 { q0 / qq } else { 0.0 };
    out[1] = qq / q2;
    (2, disc <= tol)
}

/// The coefficients (highest first) of a polynomial of degree ≤ 4 from its values at five
/// points spread over `±2·scale` (Lagrange interpolation through a Vandermonde solve).
fn poly_samples_deg4(f: impl Fn(f64) -> f64, scale: f64) -> [f64; 5] {
    let xs = [-2.0 * scale, -scale, 0.0, scale, 2.0 * scale];
    let v = nalgebra::SMatrix::<f64, 5, 5>::from_fn(|i, j| xs[i].powi(4 - j as i32));
    let b = nalgebra::SVector::<f64, 5>::from_fn(|i, _| f(xs[i]));
    let c = v
        .lu()
        .solve(&b)
        .unwrap_or_else(nalgebra::SVector::<f64, 5>::zeros);
    [c[0], c[1], c[2], c[3], c[4]]
}

/// Real roots of a polynomial given highest coefficient first (degree ≤ 4): closed forms up to
/// degree 2, Aberth's iteration ([`roots_into`]) above.
fn real_roots(c: &[f64]) -> (usize, [f64; 4]) {
    let mut out = [0.0; 4];
    let big = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut start = 0;
    while start < c.len() && c[start].abs() <= 1e-14 * big {
        start += 1;
    }
    let c = &c[start..];
    let deg = c.len().saturating_sub(1);
    debug_assert!(deg <= 4, "real_roots takes a quartic at most");
    if deg == 0 || big == 0.0 {
        return (0, out);
    }
    let lead = c[0];
    let monic: Vec4 = std::array::from_fn(|i| if i < deg { c[i + 1] / lead } else { 0.0 });
    let mut k = 0;
    let mut keep = |re: f64, im: f64, out: &mut [f64; 4]| {
        if im.abs() <= 1e-7 * (1.0 + re.abs()) && k < 4 {
            out[k] = newton_poly(c, re);
            k += 1;
        }
    };
    match deg {
        1 => keep(-monic[0], 0.0, &mut out),
        2 => {
            let (b, cc) = (monic[0], monic[1]);
            let disc = b * b - 4.0 * cc;
            if disc >= 0.0 {
                let sq = disc.sqrt();
                let q = -0.5 * (b + b.signum() * sq);
                keep(q, 0.0, &mut out);
                keep(if q != 0.0 { cc / q } else { 0.0 }, 0.0, &mut out);
            } else if disc > -1e-14 * (1.0 + b * b) {
                keep(-0.5 * b, 0.0, &mut out);
            }
        }
        _ => {
            // Aberth's iteration, the crate's one general root finder, on the stack. Measured
            // against the companion-matrix eigenvalues it replaced, both polished by
            // `newton_poly`, on the quartics of `seeded_quartics_with_four_real_roots`: largest
            // root error 9.7e-13 against 7.5e-13, and `ik_analytic` passes unchanged.
            let mut coeffs = [C64::new(0.0, 0.0); 5];
            for (i, ci) in coeffs[..=deg].iter_mut().enumerate() {
                *ci = C64::new(c[deg - i], 0.0);
            }
            let mut z = [C64::new(0.0, 0.0); 4];
            let n = roots_into(&coeffs[..=deg], &mut z);
            for e in &z[..n] {
                keep(e.re, e.im, &mut out);
            }
        }
    }
    (k, out)
}

type Vec4 = [f64; 4];

/// Two Newton steps on a polynomial (highest coefficient first) from x.
fn newton_poly(c: &[f64], mut x: f64) -> f64 {
    for _ in 0..2 {
        let (mut p, mut dp) = (0.0, 0.0);
        for &ci in c {
            dp = dp * x + p;
            p = p * x + ci;
        }
        if dp != 0.0 && (p / dp).is_finite() {
            x -= p / dp;
        }
    }
    x
}

/// Newton polishing of a root of the scalar equation g (secant-free central differences),
/// keeping the original value when a step does not reduce |g|.
fn polish(g: &impl Fn(f64) -> f64, mut x: f64) -> f64 {
    for _ in 0..3 {
        let gx = g(x);
        let hstep = 1e-6 * (1.0 + x.abs());
        let d = (g(x + hstep) - g(x - hstep)) / (2.0 * hstep);
        if d == 0.0 || !d.is_finite() {
            break;
        }
        let next = x - gx / d;
        if g(next).abs() < gx.abs() {
            x = next;
        } else {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartic_roots_are_found() {
        // (x − 1)(x + 2)(x − 0.5)(x + 3) = x⁴ + 3.5x³ − x² − 6.5x + 3
        let (k, r) = real_roots(&[1.0, 3.5, -1.0, -6.5, 3.0]);
        assert_eq!(k, 4);
        for x in [1.0, -2.0, 0.5, -3.0] {
            assert!(
                r[..k].iter().any(|&y| (y - x).abs() < 1e-10),
                "{x} in {r:?}"
            );
        }
        let (k, _) = real_roots(&[1.0, 0.0, 1.0]);
        assert_eq!(k, 0);
    }

    /// Seeded quartics with four real roots at least 0.1 apart: every root back to 1e-9.
    #[test]
    fn seeded_quartics_with_four_real_roots() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(14);
        let mut worst: f64 = 0.0;
        for _ in 0..2000 {
            let r: [f64; 4] = std::array::from_fn(|_| rng.random_range(-3.0..3.0));
            if (0..4).any(|i| (0..i).any(|j| (r[i] - r[j]).abs() < 0.1)) {
                continue;
            }
            let scale = rng.random_range(0.01..100.0);
            // (x − r0)(x − r1)(x − r2)(x − r3), highest coefficient first.
            let mut c = [scale, 0.0, 0.0, 0.0, 0.0];
            for (d, &ri) in r.iter().enumerate() {
                for k in (1..=d + 1).rev() {
                    c[k] -= ri * c[k - 1];
                }
            }
            let (k, got) = real_roots(&c);
            assert_eq!(k, 4, "{r:?}");
            for x in r {
                let e = got
                    .iter()
                    .map(|&y| (y - x).abs())
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(e);
            }
        }
        assert!(worst < 1e-9, "{worst}");
    }

    #[test]
    fn trig_poly_is_exact_for_degree_two() {
        let f = |t: f64| {
            0.3 + 1.2 * t.cos() - 0.7 * t.sin() + 0.25 * (2.0 * t).cos() + 0.9 * (2.0 * t).sin()
        };
        let c = trig_poly2(f);
        for (a, b) in c.iter().zip([0.3, 1.2, -0.7, 0.25, 0.9]) {
            assert!((a - b).abs() < 1e-14);
        }
    }
}
