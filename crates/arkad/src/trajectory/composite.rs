//! Composite path through via points: straight segments joined by circular blends
//! (Siciliano et al. 2009, §4.3, "sequence of primitives"; B&M §8.4 on corner blending).
//!
//! At a via point `P` with incoming direction `u₁`, outgoing direction `u₂` and turning angle
//! `θ = acos(u₁·u₂)`, a blend of radius `ρ` replaces the corner by the arc tangent to both
//! segments: it starts `d = ρ tan(θ/2)` before `P` and ends `d` after it, its centre lies on
//! the bisector `w = (u₂ − u₁)/‖u₂ − u₁‖` at `ρ/cos(θ/2)` from `P`. The path is then C¹ (the
//! tangent is continuous; the curvature jumps between 0 and 1/ρ). The path no longer passes
//! through `P` itself but within `ρ(1/cos(θ/2) − 1)` of it. A corner without turn needs no
//! blend; a blend that does not fit (`d` beyond half of either adjacent segment) is an error.

use nalgebra::Vector3;

use super::arc::Arc;
use super::line::Line;
use super::path::{check_point, Path, PathPoint};
use crate::error::{Error, Result};

/// One primitive of a composite path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Piece {
    /// A straight segment.
    Line(Line),
    /// A circular blend.
    Arc(Arc),
}

impl Piece {
    fn length(&self) -> f64 {
        match self {
            Piece::Line(l) => l.length(),
            Piece::Arc(a) => a.length(),
        }
    }

    fn at(&self, s: f64) -> PathPoint {
        match self {
            Piece::Line(l) => l.at(s),
            Piece::Arc(a) => a.at(s),
        }
    }
}

/// Straight segments through via points with circular blends at the corners.
#[derive(Clone, Debug, PartialEq)]
pub struct BlendedPolyline {
    pieces: Vec<Piece>,
    /// Arc length at the start of each piece.
    starts: Vec<f64>,
    length: f64,
}

impl BlendedPolyline {
    /// Through `points` (at least two, consecutive points distinct) with blend radius
    /// `radius` (m; 0 for sharp corners, which stop the Frenet frame from being continuous).
    pub fn new(points: &[Vector3<f64>], radius: f64) -> Result<Self> {
        if points.len() < 2 {
            return Err(Error::invalid("polyline", "at least two points are needed"));
        }
        for p in points {
            check_point("polyline point", p)?;
        }
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(Error::invalid(
                "blend radius",
                format!("{radius} (must be ≥ 0)"),
            ));
        }
        let n = points.len();
        let mut dirs = Vec::with_capacity(n - 1);
        let mut lens = Vec::with_capacity(n - 1);
        for (k, w) in points.windows(2).enumerate() {
            let d = w[1] - w[0];
            let l = d.norm();
            if !(l > 0.0) {
                return Err(Error::invalid(
                    "polyline",
                    format!("points {} and {} coincide", k + 1, k + 2),
                ));
            }
            dirs.push(d / l);
            lens.push(l);
        }
        // Trim distance at each interior via point.
        let mut trim = vec![0.0; n];
        let mut arcs: Vec<Option<Arc>> = vec![None; n];
        for k in 1..n - 1 {
            let (u1, u2) = (dirs[k - 1], dirs[k]);
            let c = u1.dot(&u2).clamp(-1.0, 1.0);
            let theta = c.acos();
            if radius == 0.0 || theta < 1e-9 {
                continue;
            }
            if theta > std::f64::consts::PI - 1e-9 {
                return Err(Error::invalid(
                    "polyline",
                    format!("the path reverses at point {}: no blend is possible", k + 1),
                ));
            }
            let d = radius * (theta / 2.0).tan();
            trim[k] = d;
            let w = (u2 - u1).normalize();
            let p = points[k];
            let centre = p + w * (radius / (theta / 2.0).cos());
            let mid = centre - w * radius;
            arcs[k] = Some(Arc::through(p - d * u1, mid, p + d * u2)?);
        }
        let mut pieces = Vec::new();
        for k in 0..n - 1 {
            if trim[k] + trim[k + 1] > lens[k] * (1.0 + 1e-12) {
                return Err(Error::invalid(
                    "blend radius",
                    format!(
                        "{radius} m: the blends at the ends of segment {} need {} m of its {} m",
                        k + 1,
                        trim[k] + trim[k + 1],
                        lens[k]
                    ),
                ));
            }
            if let Some(a) = arcs[k] {
                pieces.push(Piece::Arc(a));
            }
            let (a, b) = (
                points[k] + trim[k] * dirs[k],
                points[k + 1] - trim[k + 1] * dirs[k],
            );
            if (b - a).norm() > 1e-12 * lens[k] {
                pieces.push(Piece::Line(Line::new(a, b)?));
            }
        }
        let mut starts = Vec::with_capacity(pieces.len());
        let mut s = 0.0;
        for p in &pieces {
            starts.push(s);
            s += p.length();
        }
        Ok(Self {
            pieces,
            starts,
            length: s,
        })
    }

    /// The primitives in order.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }
}

impl Path for BlendedPolyline {
    fn length(&self) -> f64 {
        self.length
    }

    fn at(&self, s: f64) -> PathPoint {
        let s = s.clamp(0.0, self.length);
        let k = match self.starts.binary_search_by(|x| x.total_cmp(&s)) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        };
        self.pieces[k].at(s - self.starts[k])
    }
}
