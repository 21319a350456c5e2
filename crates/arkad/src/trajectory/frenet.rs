//! Frenet frames along a path (Siciliano et al. 2009, §4.3, eq. 4.30–4.32): tangent
//! `t = dp/ds`, normal `n = (dt/ds)/‖dt/ds‖`, binormal `b = t × n`.
//!
//! Where the curvature vanishes (a straight line, an inflection point) the normal is
//! undefined; there the frame is **rotation-minimising**, carried from the previous sample by
//! the double-reflection method (Wang, Jüttler, Zheng & Liu 2008, "Computation of rotation
//! minimizing frames", ACM TOG 27(1)). A path that starts straight takes its first normal from
//! the first sample with a Frenet frame (projected), or any unit vector normal to `t`.

use nalgebra::Vector3;

use super::path::{Path, PathPoint};

/// Curvatures below this (1/m) count as zero.
pub const MIN_CURVATURE: f64 = 1e-9;

/// A moving frame: three orthonormal axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Tangent.
    pub t: Vector3<f64>,
    /// Normal.
    pub n: Vector3<f64>,
    /// Binormal `t × n`.
    pub b: Vector3<f64>,
    /// Whether this is the Frenet frame (false: rotation-minimising).
    pub frenet: bool,
}

/// The Frenet frame at a point, or `None` where the curvature is below [`MIN_CURVATURE`].
pub fn frenet(pt: &PathPoint) -> Option<Frame> {
    let k = pt.ddp.norm();
    if !(k > MIN_CURVATURE) {
        return None;
    }
    let t = pt.dp.normalize();
    let n = (pt.ddp - t.dot(&pt.ddp) * t).normalize();
    Some(Frame {
        t,
        n,
        b: t.cross(&n),
        frenet: true,
    })
}

/// Any unit vector normal to `t` (built from the axis least aligned with it).
fn any_normal(t: &Vector3<f64>) -> Vector3<f64> {
    let axis = if t.x.abs() <= t.y.abs() && t.x.abs() <= t.z.abs() {
        Vector3::x()
    } else if t.y.abs() <= t.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    (axis - t.dot(&axis) * t).normalize()
}

/// Frames at the arc lengths `s` (increasing): Frenet where defined, rotation-minimising
/// elsewhere (module docs).
pub fn frames_along(path: &impl Path, s: &[f64]) -> Vec<Frame> {
    let pts: Vec<PathPoint> = s.iter().map(|&x| path.at(x)).collect();
    let fren: Vec<Option<Frame>> = pts.iter().map(frenet).collect();
    let mut out: Vec<Frame> = Vec::with_capacity(s.len());
    for i in 0..pts.len() {
        if let Some(f) = fren[i] {
            out.push(f);
            continue;
        }
        let t = pts[i].dp.normalize();
        let n = match out.last() {
            None => {
                let later = fren.iter().flatten().next().map(|f| f.n - t.dot(&f.n) * t);
                match later {
                    Some(v) if v.norm() > 1e-6 => v.normalize(),
                    _ => any_normal(&t),
                }
            }
            Some(prev) => {
                // Double reflection: reflect (t, n) in the bisector plane of the chord, then in
                // the plane that maps the reflected tangent onto t.
                let v1 = pts[i].p - pts[i - 1].p;
                let c1 = v1.dot(&v1);
                let (rl, tl) = if c1 > 0.0 {
                    (
                        prev.n - (2.0 / c1) * v1.dot(&prev.n) * v1,
                        prev.t - (2.0 / c1) * v1.dot(&prev.t) * v1,
                    )
                } else {
                    (prev.n, prev.t)
                };
                let v2 = t - tl;
                let c2 = v2.dot(&v2);
                let r = if c2 > 0.0 {
                    rl - (2.0 / c2) * v2.dot(&rl) * v2
                } else {
                    rl
                };
                (r - t.dot(&r) * t).normalize()
            }
        };
        out.push(Frame {
            t,
            n,
            b: t.cross(&n),
            frenet: false,
        });
    }
    out
}
