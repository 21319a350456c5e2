//! Spatial inertias: of a rigid body (10 parameters) and articulated (a symmetric 6×6).
//!
//! Featherstone, *Rigid Body Dynamics Algorithms* (2008), §2.13 (spatial inertia, eq. 2.62–2.63),
//! §2.13 eq. 2.66 (its transform `X* I X⁻¹`), §7.1 (articulated-body inertia). In arkad's
//! `[v; ω]` → `[f; n]` order a rigid body with mass `m`, first moment `h = m·c` and rotational
//! inertia `Ī` about the frame's origin is
//!
//! ```text
//! I = [ m·1     −S(h) ]      I·[v; ω] = [ m·v + ω × h ; Ī·ω + h × v ]
//!     [ S(h)     Ī    ]
//! ```

use std::ops::{Add, AddAssign};

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::{skew, Force, Inertia, Motion, Transform};

/// The spatial inertia of a rigid body (or of several rigidly joined bodies) in some frame F.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpatialInertia {
    pub(crate) mass: f64,
    pub(crate) first_moment: Vector3<f64>,
    pub(crate) rotational: Matrix3<f64>,
}

impl SpatialInertia {
    /// The zero inertia.
    pub fn zero() -> Self {
        Self::default()
    }

    /// From mass, centre of mass and inertia about the centre of mass (all in F):
    /// `h = m·c`, `Ī = I_c + m·S(c)·S(c)ᵀ` (parallel axes, Featherstone eq. 2.63).
    pub fn from_inertia(b: &Inertia) -> Self {
        Self {
            mass: b.mass,
            first_moment: b.com * b.mass,
            rotational: b.inertia_origin(),
        }
    }

    /// Mass (kg).
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// First moment of mass `h = m·c` (kg·m).
    pub fn first_moment(&self) -> &Vector3<f64> {
        &self.first_moment
    }

    /// Rotational inertia about the frame's origin, `Ī` (kg·m²).
    pub fn rotational(&self) -> &Matrix3<f64> {
        &self.rotational
    }

    /// The 6×6 matrix, `[v; ω]` to `[f; n]` order.
    pub fn to_matrix6(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        let s = skew(&self.first_moment);
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotational);
        out
    }

    /// The momentum `I·m = [m·v + ω × h; Ī·ω + h × v]`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            linear: m.linear * self.mass + m.angular.cross(&self.first_moment),
            angular: self.rotational * m.angular + self.first_moment.cross(&m.linear),
        }
    }

    /// The same inertia in frame A, given `a_from_b = (R, p)` (self is in B), i.e.
    /// `X* I X⁻¹`: `h_A = R·h + m·p` and, with `h' = R·h`,
    /// `Ī_A = R·Ī·Rᵀ − p·h'ᵀ − h'·pᵀ + 2(p·h')·1 + m·((p·p)·1 − p·pᵀ)`.
    #[inline(always)]
    pub fn transform(&self, a_from_b: &Transform) -> Self {
        let r: &Matrix3<f64> = a_from_b.rotation.matrix();
        let p = &a_from_b.translation.vector;
        let h = r * self.first_moment;
        // With u = h' + m·p/2: −p·h'ᵀ − h'·pᵀ − m·p·pᵀ = −(p·uᵀ + u·pᵀ), and the diagonal term
        // 2(p·h') + m(p·p) = 2(p·u). Only the six distinct entries are computed.
        let u = h + p * (0.5 * self.mass);
        let ri = r * self.rotational;
        let diag = 2.0 * p.dot(&u);
        let e = |i: usize, j: usize| {
            ri[(i, 0)] * r[(j, 0)] + ri[(i, 1)] * r[(j, 1)] + ri[(i, 2)] * r[(j, 2)]
                - p[i] * u[j]
                - u[i] * p[j]
        };
        let (xy, xz, yz) = (e(0, 1), e(0, 2), e(1, 2));
        let rotational = Matrix3::new(
            e(0, 0) + diag,
            xy,
            xz,
            xy,
            e(1, 1) + diag,
            yz,
            xz,
            yz,
            e(2, 2) + diag,
        );
        Self {
            mass: self.mass,
            first_moment: h + p * self.mass,
            rotational,
        }
    }

    /// The time derivative of this inertia when its body moves with velocity `m` (both in
    /// the same fixed frame): `crf(m)·I − I·crm(m)` (Featherstone eq. 2.70). It has the same
    /// structure with mass 0: `ḣ = ω × h + m·v`, `Ī' = S(ω)Ī − ĪS(ω) − S(v)S(h) − S(h)S(v)`.
    #[inline]
    pub fn rate(&self, m: &Motion) -> Self {
        let (w, v, h) = (&m.angular, &m.linear, &self.first_moment);
        let x = skew(w) * self.rotational;
        let hv = h * v.transpose();
        let mut rotational = x + x.transpose() - hv - hv.transpose();
        let diag = 2.0 * v.dot(h);
        for k in 0..3 {
            rotational[(k, k)] += diag;
        }
        Self {
            mass: 0.0,
            first_moment: w.cross(h) + v * self.mass,
            rotational,
        }
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    #[inline]
    fn add(mut self, o: SpatialInertia) -> SpatialInertia {
        self += o;
        self
    }
}

impl AddAssign for SpatialInertia {
    #[inline]
    fn add_assign(&mut self, o: SpatialInertia) {
        self.mass += o.mass;
        self.first_moment += o.first_moment;
        self.rotational += o.rotational;
    }
}

/// An articulated-body inertia (Featherstone §7.1): a symmetric positive semi-definite 6×6
/// matrix in `[v; ω]` to `[f; n]` order, stored as blocks
/// `[[A, B], [Bᵀ, D]]` so that `f = A·v + B·ω`, `n = Bᵀ·v + D·ω`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArticulatedInertia {
    pub(crate) a: Matrix3<f64>,
    pub(crate) b: Matrix3<f64>,
    pub(crate) d: Matrix3<f64>,
}

impl ArticulatedInertia {
    /// The articulated inertia of a single rigid body: its spatial inertia.
    #[inline]
    pub fn from_rigid(i: &SpatialInertia) -> Self {
        Self {
            a: Matrix3::from_diagonal_element(i.mass),
            b: -skew(&i.first_moment),
            d: i.rotational,
        }
    }

    /// The 6×6 matrix.
    pub fn to_matrix6(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.a);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&self.b);
        out.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&self.b.transpose());
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.d);
        out
    }

    /// `IA·m`.
    #[inline]
    pub fn mul_motion(&self, m: &Motion) -> Force {
        Force {
            linear: self.a * m.linear + self.b * m.angular,
            angular: self.b.tr_mul(&m.linear) + self.d * m.angular,
        }
    }

    /// The same articulated inertia in frame A, given `a_from_b = (R, p)` (self is in B):
    /// `X*·IA·X⁻¹` (Featherstone eq. 2.66). With the blocks rotated, `A' = R·A·Rᵀ` (and `B'`,
    /// `D'` alike) and `P = S(p)`: `A_A = A'`, `B_A = B' − A'·P`,
    /// `D_A = D' + P·B' − B'ᵀ·P − P·A'·P`.
    #[inline]
    pub fn transform(&self, a_from_b: &Transform) -> Self {
        let r: &Matrix3<f64> = a_from_b.rotation.matrix();
        let p = skew(&a_from_b.translation.vector);
        let a = r * self.a * r.transpose();
        let b = r * self.b * r.transpose();
        let d = r * self.d * r.transpose();
        let ap = a * p;
        let pb = p * b;
        let mut d_a = d + pb + pb.transpose() - p * ap;
        // Exactly symmetric, as the congruence is in exact arithmetic.
        for i in 0..3 {
            for j in i + 1..3 {
                let m = 0.5 * (d_a[(i, j)] + d_a[(j, i)]);
                d_a[(i, j)] = m;
                d_a[(j, i)] = m;
            }
        }
        Self {
            a,
            b: b - ap,
            d: d_a,
        }
    }

    /// `IA ← IA − k·u·uᵀ` for a force-like 6-vector `u` (the projection of ABA, RBDA eq. 7.39).
    #[inline]
    pub fn sub_outer(&mut self, u: &Force, k: f64) {
        let (f, n) = (u.linear * k, &u.angular);
        self.a -= f * u.linear.transpose();
        self.b -= f * n.transpose();
        self.d -= n * n.transpose() * k;
    }
}

impl AddAssign for ArticulatedInertia {
    #[inline]
    fn add_assign(&mut self, o: ArticulatedInertia) {
        self.a += o.a;
        self.b += o.b;
        self.d += o.d;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::TransformExt;
    use nalgebra::Vector6;

    fn body() -> SpatialInertia {
        let i = Matrix3::new(0.3, 0.01, -0.02, 0.01, 0.2, 0.03, -0.02, 0.03, 0.25);
        SpatialInertia::from_inertia(&Inertia::new(2.5, Vector3::new(0.1, -0.2, 0.3), i))
    }

    #[test]
    fn matrix_forms_agree() {
        let (i, t) = (
            body(),
            Transform::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -0.7, 1.1]),
        );
        let m = Motion::from_vector6(&Vector6::new(0.1, -0.2, 0.3, 0.4, 0.5, -0.6));
        assert!((i.mul_motion(&m).to_vector6() - i.to_matrix6() * m.to_vector6()).norm() < 1e-14);
        // X* I X⁻¹ applied to m equals transforming m back, multiplying, transforming forward.
        let direct = i.mul_motion(&m.inverse_transform(&t)).transform(&t);
        assert!((i.transform(&t).mul_motion(&m).to_vector6() - direct.to_vector6()).norm() < 1e-14);
        let rate = i.rate(&m).to_matrix6();
        let expected = m.crf() * i.to_matrix6() - i.to_matrix6() * m.crm();
        assert!((rate - expected).norm() < 1e-14);
        let a = ArticulatedInertia::from_rigid(&i);
        assert!((a.to_matrix6() - i.to_matrix6()).norm() < 1e-15);
        // The articulated transform of a rigid inertia is the rigid one.
        let moved = a.transform(&t).to_matrix6() - i.transform(&t).to_matrix6();
        assert!(moved.norm() < 1e-14, "{moved}");
        assert!((a.mul_motion(&m).to_vector6() - i.mul_motion(&m).to_vector6()).norm() < 1e-15);
    }
}
