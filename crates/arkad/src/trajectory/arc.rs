//! Circular arc through three points (Siciliano et al. 2009, §4.3.1, eq. 4.36–4.38): from
//! `p₁` through `p₂` to `p₃`, centre and radius from the points, parametrised by arc length.
//!
//! The centre is the circumcentre: with `a = p₁ − p₃`, `b = p₂ − p₃`,
//! `c = p₃ + ((‖a‖² b − ‖b‖² a) × (a × b)) / (2‖a × b‖²)`; collinear points (`a × b = 0`) are
//! rejected. In the arc's frame `x′ = (p₁ − c)/ρ`, `z′` normal to the plane in the direction of
//! travel, `y′ = z′ × x′`: `p(s) = c + ρ(cos(s/ρ) x′ + sin(s/ρ) y′)`.

use nalgebra::Vector3;

use super::path::{check_point, Path, PathPoint};
use crate::error::{Error, Result};

/// A circular arc.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    centre: Vector3<f64>,
    radius: f64,
    x: Vector3<f64>,
    y: Vector3<f64>,
    angle: f64,
}

impl Arc {
    /// The arc from `p1` through `p2` to `p3`.
    pub fn through(p1: Vector3<f64>, p2: Vector3<f64>, p3: Vector3<f64>) -> Result<Self> {
        check_point("arc point 1", &p1)?;
        check_point("arc point 2", &p2)?;
        check_point("arc point 3", &p3)?;
        let (a, b) = (p1 - p3, p2 - p3);
        let axb = a.cross(&b);
        let scale = a.norm() * b.norm();
        if !(axb.norm() > 1e-12 * scale) {
            return Err(Error::invalid(
                "arc",
                "the three points are collinear (or coincide): no circle passes through them",
            ));
        }
        let centre = p3
            + (a.norm_squared() * b - b.norm_squared() * a).cross(&axb)
                / (2.0 * axb.norm_squared());
        let radius = (p1 - centre).norm();
        let x = (p1 - centre) / radius;
        // Direction of travel: p1 → p2 → p3 turns about (p2 − p1) × (p3 − p2).
        let z = (p2 - p1).cross(&(p3 - p2)).normalize();
        let y = z.cross(&x);
        let r3 = p3 - centre;
        let mut angle = r3.dot(&y).atan2(r3.dot(&x));
        if angle <= 0.0 {
            angle += 2.0 * std::f64::consts::PI;
        }
        Ok(Self {
            centre,
            radius,
            x,
            y,
            angle,
        })
    }

    /// Centre of the circle.
    pub fn centre(&self) -> Vector3<f64> {
        self.centre
    }

    /// Radius (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The angle swept from `p1` to `p3` (rad, in `(0, 2π)`).
    pub fn angle(&self) -> f64 {
        self.angle
    }
}

impl Path for Arc {
    fn length(&self) -> f64 {
        self.radius * self.angle
    }

    fn at(&self, s: f64) -> PathPoint {
        let th = s.clamp(0.0, self.length()) / self.radius;
        let (sn, cs) = th.sin_cos();
        let radial = cs * self.x + sn * self.y;
        PathPoint {
            p: self.centre + self.radius * radial,
            dp: -sn * self.x + cs * self.y,
            ddp: -radial / self.radius,
        }
    }
}
