//! Spatial motion vectors: velocities (twists) and accelerations of rigid bodies.
//!
//! Featherstone, *Rigid Body Dynamics Algorithms* (2008), §2.2–2.4 (motion vectors), §2.9
//! (the cross product `crm`, eq. 2.31) and §2.8 (coordinate transforms, eq. 2.24). arkad's
//! public order is linear first, `[v; ω]` (as Pinocchio's); Featherstone writes `[ω; v]`.
//! Both parts are stored separately and reached through [`Motion::linear`] and
//! [`Motion::angular`], so the order only matters in [`Motion::to_vector6`] and
//! [`Motion::crm`].

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::{skew, Force, Transform};

/// A spatial motion vector `m = [v; ω]` expressed in some frame F: `ω` is the angular part
/// and `v` the linear velocity (or acceleration) of the body-fixed point at F's origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    pub(crate) linear: Vector3<f64>,
    pub(crate) angular: Vector3<f64>,
}

impl Motion {
    /// The motion with linear part `linear` and angular part `angular`.
    #[inline]
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// The zero motion.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }

    /// The linear part `v` (m/s or m/s²).
    #[inline]
    pub fn linear(&self) -> &Vector3<f64> {
        &self.linear
    }

    /// The angular part `ω` (rad/s or rad/s²).
    #[inline]
    pub fn angular(&self) -> &Vector3<f64> {
        &self.angular
    }

    /// Reads `[v; ω]` (linear first).
    pub fn from_vector6(m: &Vector6<f64>) -> Self {
        Self::new(
            m.fixed_rows::<3>(0).into_owned(),
            m.fixed_rows::<3>(3).into_owned(),
        )
    }

    /// The 6-vector `[v; ω]` (linear first).
    pub fn to_vector6(&self) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        out.fixed_rows_mut::<3>(0).copy_from(&self.linear);
        out.fixed_rows_mut::<3>(3).copy_from(&self.angular);
        out
    }

    /// The motion cross product `self × m = [ω × v' + v × ω'; ω × ω']` (Featherstone eq. 2.31):
    /// the rate of change of `m` when it is carried along by a frame moving with `self`.
    #[inline]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// The force cross product `self ×* f = [ω × f + 0; ω × n + v × f]`
    /// (Featherstone eq. 2.32), where `f = [f; n]` (force first): `crf(m) = −crm(m)ᵀ`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// The scalar product with a force, `m · f = v·f + ω·n` (power, W).
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }

    /// The 6×6 matrix `crm(m)` with `crm(m)·x = m × x`, in `[v; ω]` order:
    /// `[[S(ω), S(v)], [0, S(ω)]]`.
    pub fn crm(&self) -> Matrix6<f64> {
        let (sw, sv) = (skew(&self.angular), skew(&self.linear));
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&sw);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&sv);
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&sw);
        out
    }

    /// The 6×6 matrix `crf(m) = −crm(m)ᵀ` with `crf(m)·f = m ×* f`, in `[f; n]` order.
    pub fn crf(&self) -> Matrix6<f64> {
        -self.crm().transpose()
    }

    /// The same motion in frame A, given `a_from_b = (R, p)` (self is in B):
    /// `ω_A = R·ω`, `v_A = R·v + p × ω_A` (Featherstone eq. 2.24 and Table 2.5).
    #[inline]
    pub fn transform(&self, a_from_b: &Transform) -> Motion {
        let r: &Matrix3<f64> = a_from_b.rotation.matrix();
        let angular = r * self.angular;
        Motion {
            linear: r * self.linear + a_from_b.translation.vector.cross(&angular),
            angular,
        }
    }

    /// The same motion in frame B, given `a_from_b = (R, p)` (self is in A):
    /// `ω_B = Rᵀ·ω`, `v_B = Rᵀ·(v − p × ω)`.
    #[inline]
    pub fn inverse_transform(&self, a_from_b: &Transform) -> Motion {
        let r: &Matrix3<f64> = a_from_b.rotation.matrix();
        Motion {
            linear: r.tr_mul(&(self.linear - a_from_b.translation.vector.cross(&self.angular))),
            angular: r.tr_mul(&self.angular),
        }
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, o: Motion) -> Motion {
        Motion::new(self.linear + o.linear, self.angular + o.angular)
    }
}

impl Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, o: Motion) -> Motion {
        Motion::new(self.linear - o.linear, self.angular - o.angular)
    }
}

impl Neg for Motion {
    type Output = Motion;
    #[inline]
    fn neg(self) -> Motion {
        Motion::new(-self.linear, -self.angular)
    }
}

impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, k: f64) -> Motion {
        Motion::new(self.linear * k, self.angular * k)
    }
}

impl AddAssign for Motion {
    #[inline]
    fn add_assign(&mut self, o: Motion) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}

impl SubAssign for Motion {
    #[inline]
    fn sub_assign(&mut self, o: Motion) {
        self.linear -= o.linear;
        self.angular -= o.angular;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::TransformExt;

    fn m(a: [f64; 6]) -> Motion {
        Motion::from_vector6(&Vector6::from_column_slice(&a))
    }

    #[test]
    fn cross_products_match_their_matrices() {
        let (x, y) = (
            m([0.1, -0.2, 0.3, 0.4, 0.5, -0.6]),
            m([0.7, 0.8, -0.9, 1.0, -1.1, 1.2]),
        );
        let f = Force::from_vector6(&Vector6::new(0.3, 0.1, -0.4, 0.2, -0.5, 0.6));
        assert!((x.cross(&y).to_vector6() - x.crm() * y.to_vector6()).norm() < 1e-15);
        assert!((x.cross_force(&f).to_vector6() - x.crf() * f.to_vector6()).norm() < 1e-15);
        // (m × y)·f = −y·(m ×* f): crf = −crmᵀ.
        assert!((x.cross(&y).dot(&f) + y.dot(&x.cross_force(&f))).abs() < 1e-15);
    }

    #[test]
    fn transforms_invert_and_preserve_power() {
        let t = Transform::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -0.7, 1.1]);
        let x = m([0.1, -0.2, 0.3, 0.4, 0.5, -0.6]);
        let f = Force::from_vector6(&Vector6::new(0.3, 0.1, -0.4, 0.2, -0.5, 0.6));
        assert!(
            (x.transform(&t).inverse_transform(&t).to_vector6() - x.to_vector6()).norm() < 1e-15
        );
        assert!((x.transform(&t).dot(&f.transform(&t)) - x.dot(&f)).abs() < 1e-15);
    }
}
