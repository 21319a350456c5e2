//! Spatial force vectors: wrenches and momenta.
//!
//! Featherstone, *Rigid Body Dynamics Algorithms* (2008), §2.5 (force vectors) and §2.8
//! (coordinate transforms, `X* = X⁻ᵀ`, eq. 2.25). Public order force first, `[f; n]`, as
//! the Jacobian rows (linear first); the parts are reached through [`Force::linear`] and
//! [`Force::angular`].

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use nalgebra::{Matrix3, Vector3, Vector6};

use super::Transform;

/// A spatial force vector `f = [f; n]` expressed in some frame F: the force `f` and the
/// moment `n` about F's origin (or linear and angular momentum).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    pub(crate) linear: Vector3<f64>,
    pub(crate) angular: Vector3<f64>,
}

impl Force {
    /// The force with linear part `linear` (N) and moment `angular` (N·m).
    #[inline]
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// The zero force.
    #[inline]
    pub fn zero() -> Self {
        Self::default()
    }

    /// The force `f` (N).
    #[inline]
    pub fn linear(&self) -> &Vector3<f64> {
        &self.linear
    }

    /// The moment `n` about the frame's origin (N·m).
    #[inline]
    pub fn angular(&self) -> &Vector3<f64> {
        &self.angular
    }

    /// Reads `[f; n]` (force first).
    pub fn from_vector6(f: &Vector6<f64>) -> Self {
        Self::new(
            f.fixed_rows::<3>(0).into_owned(),
            f.fixed_rows::<3>(3).into_owned(),
        )
    }

    /// The 6-vector `[f; n]` (force first).
    pub fn to_vector6(&self) -> Vector6<f64> {
        let mut out = Vector6::zeros();
        out.fixed_rows_mut::<3>(0).copy_from(&self.linear);
        out.fixed_rows_mut::<3>(3).copy_from(&self.angular);
        out
    }

    /// The same force in frame A, given `a_from_b = (R, p)` (self is in B):
    /// `f_A = R·f`, `n_A = R·n + p × f_A` (Featherstone Table 2.5, `X*`).
    #[inline]
    pub fn transform(&self, a_from_b: &Transform) -> Force {
        let r: &Matrix3<f64> = a_from_b.rotation.matrix();
        let linear = r * self.linear;
        Force {
            angular: r * self.angular + a_from_b.translation.vector.cross(&linear),
            linear,
        }
    }

    /// The same force in frame B, given `a_from_b = (R, p)` (self is in A):
    /// `f_B = Rᵀ·f`, `n_B = Rᵀ·(n − p × f)`.
    #[inline]
    pub fn inverse_transform(&self, a_from_b: &Transform) -> Force {
        let r: &Matrix3<f64> = a_from_b.rotation.matrix();
        Force {
            linear: r.tr_mul(&self.linear),
            angular: r.tr_mul(&(self.angular - a_from_b.translation.vector.cross(&self.linear))),
        }
    }
}

impl Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, o: Force) -> Force {
        Force::new(self.linear + o.linear, self.angular + o.angular)
    }
}

impl Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, o: Force) -> Force {
        Force::new(self.linear - o.linear, self.angular - o.angular)
    }
}

impl Neg for Force {
    type Output = Force;
    #[inline]
    fn neg(self) -> Force {
        Force::new(-self.linear, -self.angular)
    }
}

impl Mul<f64> for Force {
    type Output = Force;
    #[inline]
    fn mul(self, k: f64) -> Force {
        Force::new(self.linear * k, self.angular * k)
    }
}

impl AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, o: Force) {
        self.linear += o.linear;
        self.angular += o.angular;
    }
}

impl SubAssign for Force {
    #[inline]
    fn sub_assign(&mut self, o: Force) {
        self.linear -= o.linear;
        self.angular -= o.angular;
    }
}
