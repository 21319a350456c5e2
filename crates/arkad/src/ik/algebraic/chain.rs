//! The arm as a standard Denavit-Hartenberg chain, read from its joint axes.
//!
//! The elimination works on `H = A₁(θ₁)⋯A₆(θ₆)` with
//! `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)` (Denavit & Hartenberg 1955; Siciliano et al. 2009,
//! §2.8.2, eq. 2.52). Any 6R model is brought to that form from the product-of-exponentials
//! geometry of [`ChainGeometry`]: frame 0 lies on axis 1, frame i (i = 1…5) on axis i + 1 at
//! the foot of the common normal of axes i and i + 1 with x_i along that normal (for parallel
//! axes the normal through the previous origin, for intersecting axes `x_i = z_{i−1} × z_i`),
//! and frame 6 coincides with frame 5 at q = 0. Then
//!
//! ```text
//! world_from_ee(q) = world_from_base · A₁(q₁ + o₁) ⋯ A₆(q₆ + o₆) · frame6_from_ee
//! ```
//!
//! with constant joint offsets `o_i`. Lengths are divided by the arm's length scale so that the
//! 14 equations are dimensionless.

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

use crate::error::{Error, Result};
use crate::ik::analytic::geometry::{any_perpendicular, closest_points, ChainGeometry};
use crate::model::JointKind;
use crate::spatial::Transform;

/// Below this length (in units of the arm's scale) a common normal counts as zero.
const ZERO_LENGTH: f64 = 1e-12;

/// A 6R arm in standard DH form, lengths in units of `scale`.
#[derive(Debug, Clone, PartialEq)]
pub struct DhChain {
    /// Link lengths `a_i` (in units of `scale`).
    pub a: [f64; 6],
    /// Link twists `α_i` (rad).
    pub alpha: [f64; 6],
    /// Link offsets `d_i` (in units of `scale`).
    pub d: [f64; 6],
    /// `θ_i = q_i + offset_i` (rad).
    pub offset: [f64; 6],
    /// The model's length unit divided by this gives the chain's (m).
    pub scale: f64,
    /// `world_from_base`: DH frame 0 in the world, translation in metres.
    pub world_from_base: Transform,
    /// `frame6_from_ee`: the end effector in DH frame 6, translation in metres.
    pub frame6_from_ee: Transform,
    /// `(sin α_i, cos α_i)`, computed once: every solve evaluates hundreds of link transforms.
    twist_sin_cos: [(f64, f64); 6],
}

impl DhChain {
    /// The DH chain of a serial 6R geometry; an error for any other joint structure.
    pub fn from_geometry(g: &ChainGeometry) -> Result<Self> {
        if g.nq() != 6 || g.screws.iter().any(|s| s.kind != JointKind::Revolute) {
            return Err(Error::invalid(
                "model",
                format!(
                    "the algebraic IK needs a serial chain of 6 revolute joints, this one is {}",
                    g.kinds()
                ),
            ));
        }
        let scale = g.scale();
        let z: Vec<Vector3<f64>> = g.screws.iter().map(|s| s.axis).collect();
        let pt: Vec<Vector3<f64>> = g.screws.iter().map(|s| s.point / scale).collect();
        let mut x_prev = any_perpendicular(&z[0]);
        let mut o_prev = pt[0];
        let frame = |x: &Vector3<f64>, zz: &Vector3<f64>, o: &Vector3<f64>| {
            let r =
                Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[*x, zz.cross(x), *zz]));
            Transform::from_parts(Translation3::from(o * scale), r)
        };
        let world_from_base = frame(&x_prev, &z[0], &o_prev);
        let (mut a, mut alpha, mut d, mut offset) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
        for i in 1..6 {
            let (zp, zn) = (z[i - 1], z[i]);
            let (cp, cn) = closest_points(&o_prev, &zp, &pt[i], &zn).unwrap_or_else(|| {
                // Parallel axes: the normal through the previous origin.
                (o_prev, pt[i] + zn * zn.dot(&(o_prev - pt[i])))
            });
            let normal = cn - cp;
            let len = normal.norm();
            let x = if len > ZERO_LENGTH {
                normal / len
            } else {
                let c = zp.cross(&zn);
                if c.norm() > ZERO_LENGTH {
                    c.normalize()
                } else {
                    x_prev
                }
            };
            a[i - 1] = len;
            d[i - 1] = zp.dot(&(cp - o_prev));
            offset[i - 1] = zp.dot(&x_prev.cross(&x)).atan2(x_prev.dot(&x));
            alpha[i - 1] = x.dot(&zp.cross(&zn)).atan2(zp.dot(&zn));
            x_prev = x;
            o_prev = cn;
        }
        let world_from_frame6 = frame(&x_prev, &z[5], &o_prev);
        Ok(Self {
            twist_sin_cos: alpha.map(f64::sin_cos),
            a,
            alpha,
            d,
            offset,
            scale,
            world_from_base,
            frame6_from_ee: world_from_frame6.inverse() * g.home,
        })
    }

    /// `A_i(θ)` (i = 0…5 here), translation in units of the scale.
    pub fn link(&self, i: usize, theta: f64) -> Transform {
        dh_transform_sin_cos(theta, self.d[i], self.a[i], self.twist_sin_cos[i])
    }

    /// `A₁(θ₁)⋯A₆(θ₆)` (frame 0 to frame 6), translation in units of the scale.
    pub fn forward(&self, theta: &[f64; 6]) -> Transform {
        (0..6).fold(Transform::identity(), |t, i| t * self.link(i, theta[i]))
    }

    /// The DH angles of joint values q.
    pub fn theta(&self, q: &[f64]) -> [f64; 6] {
        std::array::from_fn(|i| q[i] + self.offset[i])
    }

    /// `H = A₁⋯A₆` for the end-effector pose `world_from_ee`, translation in units of the scale.
    pub fn hand(&self, world_from_ee: &Transform) -> Transform {
        let mut h = self.world_from_base.inverse() * world_from_ee * self.frame6_from_ee.inverse();
        h.translation.vector /= self.scale;
        h
    }
}

/// `Rz(θ)·Tz(d)·Tx(a)·Rx(α)`.
pub fn dh_transform(theta: f64, d: f64, a: f64, alpha: f64) -> Transform {
    dh_transform_sin_cos(theta, d, a, alpha.sin_cos())
}

/// [`dh_transform`] with the twist given by `(sin α, cos α)`.
fn dh_transform_sin_cos(theta: f64, d: f64, a: f64, (sa, ca): (f64, f64)) -> Transform {
    let (s, c) = theta.sin_cos();
    // Siciliano et al. 2009, eq. 2.52.
    let r = Matrix3::new(c, -s * ca, s * sa, s, c * ca, -c * sa, 0.0, sa, ca);
    Transform::from_parts(
        Translation3::new(a * c, a * s, d),
        Rotation3::from_matrix_unchecked(r),
    )
}
