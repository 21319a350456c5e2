//! Rectilinear path from `p₀` to `p₁` (Siciliano et al. 2009, §4.3.1, eq. 4.33–4.35):
//! `p(s) = p₀ + s (p₁ − p₀)/‖p₁ − p₀‖`, tangent constant, curvature zero (the Frenet frame is
//! undefined; see [`super::frenet`]).

use nalgebra::Vector3;

use super::path::{check_point, Path, PathPoint};
use crate::error::{Error, Result};

/// A straight segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    p0: Vector3<f64>,
    u: Vector3<f64>,
    length: f64,
}

impl Line {
    /// The segment from `p0` to `p1` (distinct points).
    pub fn new(p0: Vector3<f64>, p1: Vector3<f64>) -> Result<Self> {
        check_point("line start", &p0)?;
        check_point("line end", &p1)?;
        let d = p1 - p0;
        let length = d.norm();
        if !(length > 0.0) {
            return Err(Error::invalid("line", "start and end points coincide"));
        }
        Ok(Self {
            p0,
            u: d / length,
            length,
        })
    }
}

impl Path for Line {
    fn length(&self) -> f64 {
        self.length
    }

    fn at(&self, s: f64) -> PathPoint {
        let s = s.clamp(0.0, self.length);
        PathPoint {
            p: self.p0 + s * self.u,
            dp: self.u,
            ddp: Vector3::zeros(),
        }
    }
}
