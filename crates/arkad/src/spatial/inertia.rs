//! Rigid-body inertia: mass, centre of mass and rotational inertia.
//!
//! Featherstone, *Rigid Body Dynamics Algorithms* (2008), §2.13 (spatial inertia) and
//! eq. 2.63–2.64 (the parallel-axis theorem written for a change of frame).

use nalgebra::{Matrix3, Vector3};

use super::{skew, Transform};

/// The inertia of a rigid body, expressed in some frame F.
///
/// `com` is the centre of mass in F's coordinates; `inertia_com` is the rotational inertia
/// about the centre of mass, in F's axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass in kg.
    pub mass: f64,
    /// Centre of mass, in the frame's coordinates (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, in the frame's axes (kg·m²).
    pub inertia_com: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl Inertia {
    /// A massless body.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia_com: Matrix3::zeros(),
        }
    }

    /// A body from its mass, centre of mass and inertia about the centre of mass.
    pub fn new(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        Self {
            mass,
            com,
            inertia_com,
        }
    }

    /// True when the body has neither mass nor rotational inertia.
    pub fn is_zero(&self) -> bool {
        self.mass == 0.0 && self.inertia_com.iter().all(|v| *v == 0.0)
    }

    /// The same body expressed in frame A, given `a_from_f` (this inertia is in F):
    /// the centre of mass is mapped as a point, the inertia rotated as `R·I·Rᵀ`.
    pub fn transformed(&self, a_from_f: &Transform) -> Self {
        let r = a_from_f.rotation.matrix();
        Self {
            mass: self.mass,
            com: a_from_f.transform_point(&self.com.into()).coords,
            inertia_com: r * self.inertia_com * r.transpose(),
        }
    }

    /// Rotational inertia about the frame's origin: `I_c + m·S(c)·S(c)ᵀ` (parallel axes).
    pub fn inertia_origin(&self) -> Matrix3<f64> {
        let s = skew(&self.com);
        self.inertia_com + self.mass * s * s.transpose()
    }

    /// The union of two bodies expressed in the same frame: masses add, the centre of mass is
    /// the mass-weighted mean, and each inertia is carried to the new centre of mass.
    pub fn combined(&self, other: &Self) -> Self {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Self {
                mass: 0.0,
                com: Vector3::zeros(),
                inertia_com: self.inertia_com + other.inertia_com,
            };
        }
        let com = (self.mass * self.com + other.mass * other.com) / mass;
        let shift = |b: &Self| {
            let s = skew(&(b.com - com));
            b.inertia_com + b.mass * s * s.transpose()
        };
        Self {
            mass,
            com,
            inertia_com: shift(self) + shift(other),
        }
    }
}
