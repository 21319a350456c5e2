//! Paden-Kahan subproblems: the rotations that the analytic solvers reduce to.
//!
//! All vectors are relative to a point on the rotation axis (so a rotation is `x ↦ R(ω, θ)·x`),
//! axes are unit vectors. With `x' = x − ω·(ωᵀx)` the projection onto the plane ⊥ ω:
//!
//! | subproblem | equation | solutions |
//! |---|---|---|
//! | [`sp1`] | `R(ω, θ)·u = v` | `θ = atan2(ωᵀ(u'×v'), u'ᵀv')` |
//! | [`sp2`] | `R(ω₁, θ₁)·R(ω₂, θ₂)·u = v` (intersecting axes) | 0, 1 or 2 pairs |
//! | [`sp3`] | `‖R(ω, θ)·u − v‖ = δ` | 0, 1 or 2 |
//! | [`sp4`] | `dᵀ·R(ω, θ)·u = h` | 0, 1 or 2 |
//!
//! (Paden 1986; Kahan 1983; Murray, Li & Sastry 1994, §3.2.2.) Subproblems 3 and 4 reduce to
//! `a·cos θ + b·sin θ = c` ([`trig_linear`]), solved as `θ = atan2(b, a) ± acos(c/√(a² + b²))`.
//!
//! Degenerate cases never give NaN: an argument of acos up to [`FEASIBILITY_TOLERANCE`] outside
//! [−1, 1] is rounded onto the boundary (a double root, flagged `degenerate`), and an equation
//! that holds for every θ (for instance `u` on the axis) returns the caller's `fallback` angle,
//! flagged `degenerate`.

use nalgebra::{Rotation3, Unit, Vector3};

/// How far outside [−1, 1] an argument of acos (or how far below zero a squared length,
/// relative to the problem's scale) may be and still count as the boundary case rather than
/// "no solution". Targets reached to 1e-9 relative are not rejected for round-off.
pub const FEASIBILITY_TOLERANCE: f64 = 1e-9;
/// Coefficients (relative to the problem's scale) below this make an equation degenerate: it
/// holds for every angle, or for none.
pub const DEGENERACY_TOLERANCE: f64 = 1e-10;

/// Up to two angles solving a subproblem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roots {
    values: [f64; 2],
    count: usize,
    /// The solution set is degenerate: a double root on a boundary, or every angle (then the
    /// single value returned is the caller's fallback).
    pub degenerate: bool,
}

impl Roots {
    /// No solution.
    pub const NONE: Roots = Roots {
        values: [0.0; 2],
        count: 0,
        degenerate: false,
    };

    fn one(v: f64, degenerate: bool) -> Self {
        Self {
            values: [v, v],
            count: 1,
            degenerate,
        }
    }

    fn two(a: f64, b: f64, degenerate: bool) -> Self {
        Self {
            values: [a, b],
            count: 2,
            degenerate,
        }
    }

    /// The angles.
    pub fn as_slice(&self) -> &[f64] {
        &self.values[..self.count]
    }

    /// Number of angles.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there is no solution.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

/// Solves `a·cos θ + b·sin θ = c`: `θ = atan2(b, a) ± acos(c/ρ)`, `ρ = √(a² + b²)`.
///
/// `scale` is the magnitude the coefficients are compared with (ρ ≤
/// `DEGENERACY_TOLERANCE·scale` makes the equation degenerate: every θ when also
/// |c| ≤ that, none otherwise). Both roots are returned, equal for a double root.
pub fn trig_linear(a: f64, b: f64, c: f64, scale: f64, fallback: f64) -> Roots {
    let rho = a.hypot(b);
    let tol = DEGENERACY_TOLERANCE * scale.max(f64::MIN_POSITIVE);
    if rho <= tol {
        return if c.abs() <= tol {
            Roots::one(fallback, true)
        } else {
            Roots::NONE
        };
    }
    let x = c / rho;
    if x.abs() > 1.0 + FEASIBILITY_TOLERANCE {
        return Roots::NONE;
    }
    let base = b.atan2(a);
    let d = x.clamp(-1.0, 1.0).acos();
    Roots::two(base + d, base - d, 1.0 - x.abs() < FEASIBILITY_TOLERANCE)
}

fn project(omega: &Vector3<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    x - omega * omega.dot(x)
}

/// Subproblem 1: the angle θ with `R(ω, θ)·u = v` in the plane ⊥ ω (exact when the components
/// along ω and the lengths of the projections agree; otherwise the angle between the
/// projections). `None` when a projection vanishes (every θ works).
pub fn sp1(omega: &Vector3<f64>, u: &Vector3<f64>, v: &Vector3<f64>) -> Option<f64> {
    let (up, vp) = (project(omega, u), project(omega, v));
    let scale = u.norm().max(v.norm());
    if up.norm() <= DEGENERACY_TOLERANCE * scale.max(1.0)
        || vp.norm() <= DEGENERACY_TOLERANCE * scale.max(1.0)
    {
        return None;
    }
    Some(omega.dot(&up.cross(&vp)).atan2(up.dot(&vp)))
}

/// Subproblem 3: the angles θ with `‖R(ω, θ)·u − v‖ = δ` (u, v relative to a point on the
/// axis).
///
/// With `δ'² = δ² − (ωᵀ(u − v))²`, it is `2u'ᵀv'·cos θ + 2(ω×u')ᵀv'·sin θ = ‖u'‖² + ‖v'‖² − δ'²`.
pub fn sp3(
    omega: &Vector3<f64>,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
    delta: f64,
    fallback: f64,
) -> Roots {
    let (up, vp) = (project(omega, u), project(omega, v));
    let dz = omega.dot(&(u - v));
    let dp2 = delta * delta - dz * dz;
    let scale = up.norm_squared() + vp.norm_squared() + delta * delta;
    trig_linear(
        2.0 * up.dot(&vp),
        2.0 * omega.cross(&up).dot(&vp),
        up.norm_squared() + vp.norm_squared() - dp2,
        scale,
        fallback,
    )
}

/// Subproblem 4 (in the form used here): the angles θ with `dᵀ·R(ω, θ)·u = h`.
///
/// `R(ω, θ)·u = u_∥ + cos θ·u' + sin θ·(ω × u')`, so `(dᵀu')·cos θ + (dᵀ(ω×u'))·sin θ =
/// h − (ωᵀu)(ωᵀd)`.
pub fn sp4(
    omega: &Vector3<f64>,
    u: &Vector3<f64>,
    d: &Vector3<f64>,
    h: f64,
    fallback: f64,
) -> Roots {
    let up = project(omega, u);
    let scale = u.norm() * d.norm();
    trig_linear(
        d.dot(&up),
        d.dot(&omega.cross(&up)),
        h - omega.dot(u) * omega.dot(d),
        scale,
        fallback,
    )
}

/// One solution of subproblem 2.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Sp2Solution {
    /// Angle about the first (outer) axis.
    pub theta1: f64,
    /// Angle about the second (inner) axis.
    pub theta2: f64,
    /// The solution is degenerate: `R(ω₂, θ₂)·u` lies on the first axis, so θ₁ is free and the
    /// caller's fallback was used, or the two solutions coincide.
    pub degenerate: bool,
}

/// Subproblem 2: the pairs (θ₁, θ₂) with `R(ω₁, θ₁)·R(ω₂, θ₂)·u = v` for non-parallel axes
/// through a common point (Murray et al. 1994, §3.2.2).
///
/// The intermediate point `z = R(ω₂, θ₂)·u = R(ω₁, −θ₁)·v` keeps `ω₂ᵀz = ω₂ᵀu` and `ω₁ᵀz = ω₁ᵀv`,
/// so `z = α·ω₁ + β·ω₂ ± γ·(ω₁×ω₂)` with
/// `α = (ω₁ᵀv − (ω₁ᵀω₂)(ω₂ᵀu))/(1 − (ω₁ᵀω₂)²)`, `β = (ω₂ᵀu − (ω₁ᵀω₂)(ω₁ᵀv))/(1 − (ω₁ᵀω₂)²)` and
/// `γ² = (‖u‖² − α² − β² − 2αβ·ω₁ᵀω₂)/‖ω₁×ω₂‖²`; then θ₂ and θ₁ by subproblem 1. Returns the
/// number of solutions written into `out`.
pub fn sp2(
    omega1: &Vector3<f64>,
    omega2: &Vector3<f64>,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
    fallback1: f64,
    out: &mut [Sp2Solution; 2],
) -> usize {
    let c = omega1.dot(omega2);
    let den = 1.0 - c * c;
    if den < DEGENERACY_TOLERANCE {
        return 0;
    }
    let (a1, a2) = (omega1.dot(v), omega2.dot(u));
    let alpha = (a1 - c * a2) / den;
    let beta = (a2 - c * a1) / den;
    let n = omega1.cross(omega2);
    let scale = u
        .norm_squared()
        .max(v.norm_squared())
        .max(f64::MIN_POSITIVE);
    let g2 = (u.norm_squared() - alpha * alpha - beta * beta - 2.0 * alpha * beta * c)
        / n.norm_squared();
    if g2 < -FEASIBILITY_TOLERANCE * scale {
        return 0;
    }
    let double = g2 <= FEASIBILITY_TOLERANCE * scale;
    let g = g2.max(0.0).sqrt();
    let mut count = 0;
    for sign in [1.0, -1.0] {
        if double && sign < 0.0 {
            out[count] = out[count - 1];
            count += 1;
            break;
        }
        let z = omega1 * alpha + omega2 * beta + n * (sign * g);
        let theta2 = sp1(omega2, u, &z).unwrap_or(0.0);
        let (theta1, free) = match sp1(omega1, &z, v) {
            Some(t) => (t, false),
            None => (fallback1, true),
        };
        // With θ₁ free (z on the first axis) θ₂ must still carry u onto R(ω₁, −θ₁)·v.
        let theta2 = if free {
            let target = Rotation3::from_axis_angle(&Unit::new_unchecked(*omega1), -theta1) * v;
            sp1(omega2, u, &target).unwrap_or(theta2)
        } else {
            theta2
        };
        out[count] = Sp2Solution {
            theta1,
            theta2,
            degenerate: double || free,
        };
        count += 1;
    }
    count
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rot(axis: &Vector3<f64>, t: f64) -> Rotation3<f64> {
        Rotation3::from_axis_angle(&Unit::new_normalize(*axis), t)
    }

    #[test]
    fn sp1_recovers_angle() {
        let w = Vector3::new(1.0, 2.0, -0.5).normalize();
        let u = Vector3::new(0.3, -0.2, 0.9);
        for t in [-3.0, -1.0, 0.0, 0.4, 2.9] {
            let v = rot(&w, t) * u;
            assert!((sp1(&w, &u, &v).unwrap() - t).abs() < 1e-12);
        }
        assert!(sp1(&w, &(w * 2.0), &(w * 2.0)).is_none());
    }

    #[test]
    fn sp2_recovers_both_pairs() {
        let w1 = Vector3::z();
        let w2 = Vector3::new(0.0, 1.0, 0.2).normalize();
        let u = Vector3::new(0.5, 0.1, -0.3);
        let (t1, t2) = (0.7, -1.1);
        let v = rot(&w1, t1) * rot(&w2, t2) * u;
        let mut out = [Sp2Solution {
            theta1: 0.0,
            theta2: 0.0,
            degenerate: false,
        }; 2];
        let n = sp2(&w1, &w2, &u, &v, 0.0, &mut out);
        assert_eq!(n, 2);
        for s in &out[..n] {
            let back = rot(&w1, s.theta1) * rot(&w2, s.theta2) * u;
            assert!((back - v).norm() < 1e-12);
        }
        assert!(out[..n]
            .iter()
            .any(|s| (s.theta1 - t1).abs() < 1e-9 && (s.theta2 - t2).abs() < 1e-9));
    }

    #[test]
    fn sp3_and_sp4_roots_satisfy_their_equations() {
        let w = Vector3::new(0.2, -0.4, 1.0).normalize();
        let u = Vector3::new(1.0, 0.5, 0.2);
        let v = Vector3::new(-0.3, 0.8, 0.1);
        let r = sp3(&w, &u, &v, 1.2, 0.0);
        assert_eq!(r.len(), 2);
        for &t in r.as_slice() {
            assert!(((rot(&w, t) * u - v).norm() - 1.2).abs() < 1e-12);
        }
        let d = Vector3::new(0.0, 1.0, 0.3).normalize();
        let r = sp4(&w, &u, &d, 0.4, 0.0);
        assert_eq!(r.len(), 2);
        for &t in r.as_slice() {
            assert!((d.dot(&(rot(&w, t) * u)) - 0.4).abs() < 1e-12);
        }
        assert!(sp4(&w, &u, &d, 10.0, 0.0).is_empty());
    }

    #[test]
    fn degenerate_equations_use_the_fallback() {
        let r = trig_linear(0.0, 0.0, 0.0, 1.0, 0.25);
        assert_eq!(r.as_slice(), &[0.25]);
        assert!(r.degenerate);
        let r = trig_linear(1.0, 0.0, 1.0 + 1e-12, 1.0, 0.0);
        assert_eq!(r.len(), 2);
        assert!(r.degenerate && r.as_slice().iter().all(|t| t.abs() < 1e-9));
    }
}
