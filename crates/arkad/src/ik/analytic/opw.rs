//! 6R arms with an ortho-parallel basis and a spherical wrist, in the OPW parameterisation
//! (Brandstötter, Angerer & Hofbaur, "An analytical solution of the inverse kinematics problem
//! of industrial serial manipulators with an ortho-parallel basis and a spherical wrist",
//! Austrian Robotics Workshop 2014): KUKA, ABB, Fanuc, Stäubli and Puma-type arms, up to eight
//! solutions.
//!
//! # The parameterisation
//!
//! In the OPW base frame at `θ = 0` the arm stands upright: axis 1 is z; axis 2 is parallel to
//! y through `(a1, 0, c1)`; link 2 of length `c2` points up to axis 3 (parallel to axis 2); the
//! wrist centre C is at `(a1 + a2, b, c1 + c2 + c3)`; axes 4 and 6 point along z and axis 5
//! along y through C; the flange is `c4` beyond C along axis 6 with the base orientation. Every
//! joint turns positively about its axis: `R_0c = Rz(θ1)·Ry(θ2 + θ3)`, `R = R_0c·Rz(θ4)·Ry(θ5)·Rz(θ6)`.
//! A robot's joint values map to the OPW angles by `θ_i = s_i·q_i + o_i` (`signs`, `offsets`).
//!
//! # Inverse (the paper's decoupling; equations numbered here)
//!
//! 1. Wrist centre `C = p − c4·R·e_z`.
//! 2. In the arm plane rotated by θ1 the lateral coordinate of C is b:
//!    `ρ·sin(φ − θ1) = b`, `ρ = √(Cx² + Cy²)`, `φ = atan2(Cy, Cx)`, so
//!    `θ1 = φ − atan2(b, ±√(ρ² − b²))` (shoulder front / back) and the in-plane coordinate is
//!    `x1 = ±√(ρ² − b²)`.
//! 3. Relative to axis 2: `X = x1 − a1`, `Z = Cz − c1`, `s² = X² + Z²`. With `k = √(a2² + c3²)`,
//!    `ψ = atan2(a2, c3)` and `γ = θ3 + ψ` (the angle between link 2 and the line from axis 3 to
//!    C): `s² = c2² + k² + 2·c2·k·cos γ`, so `θ3 = ±acos((s² − c2² − k²)/(2·c2·k)) − ψ`
//!    (elbow), and `θ2 = atan2(X, Z) − atan2(k·sin γ, c2 + k·cos γ)`.
//! 4. `R_0cᵀ·R = Rz(θ4)·Ry(θ5)·Rz(θ6)` (ZYZ Euler angles): `θ5 = atan2(±√(r02² + r12²), r22)`,
//!    `θ4 = atan2(±r12, ±r02)` (wrist no-flip / flip), and θ6 from the remaining rotation
//!    `(Rz(θ4)·Ry(θ5))ᵀ·R_0cᵀ·R = Rz(θ6)`. When `√(r02² + r12²)` vanishes the wrist is singular
//!    (axes 4 and 6 aligned, only θ4 + θ6 or θ4 − θ6 determined): θ4 is taken from the seed.
//!
//! The closed forms of steps 2–3 are this module's own derivation of the paper's geometry
//! (they are equivalent to its eq. for θ1–θ3, written so that every branch is one sign).

use std::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

use super::geometry::{intersection, parallel, perpendicular, ChainGeometry, ANGLE_TOLERANCE};
use super::subproblems::{DEGENERACY_TOLERANCE, FEASIBILITY_TOLERANCE};
use super::{RawSolutions, SOLUTIONS_PER_ARM};
use crate::error::{check_finite, Error, Result};
use crate::model::JointKind;
use crate::spatial::{rot_y, rot_z, Transform};

/// The seven OPW lengths, the sign corrections and the joint offsets of a 6R arm (see the
/// module docs). Lengths in m, offsets in rad; `θ_i = signs[i]·q_i + offsets[i]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpwParameters {
    /// Offset of axis 2 from axis 1, along x.
    pub a1: f64,
    /// Offset between axis 3 and the wrist centre, perpendicular to the forearm.
    pub a2: f64,
    /// Lateral offset of the wrist centre from the plane of axis 1, along y.
    pub b: f64,
    /// Height of axis 2 above the base.
    pub c1: f64,
    /// Length of link 2 (axis 2 to axis 3).
    pub c2: f64,
    /// Length of the forearm (axis 3 to the wrist centre, along axis 4).
    pub c3: f64,
    /// Wrist centre to flange, along axis 6.
    pub c4: f64,
    /// Sign corrections `s_i` (each ±1).
    pub signs: [f64; 6],
    /// Offsets `o_i` (rad).
    pub offsets: [f64; 6],
}

impl OpwParameters {
    /// The KUKA KR6 R700 sixx as the `opw_kinematics` and `rs-opw-kinematics` test suites
    /// describe it (the parameter set of the peer benchmark in `tests/data/peers/README.md`).
    pub fn kuka_kr6_r700_sixx() -> Self {
        Self {
            a1: 0.025,
            a2: -0.035,
            b: 0.0,
            c1: 0.400,
            c2: 0.315,
            c3: 0.365,
            c4: 0.080,
            signs: [-1.0, 1.0, 1.0, -1.0, 1.0, -1.0],
            offsets: [0.0, -PI / 2.0, 0.0, 0.0, 0.0, 0.0],
        }
    }

    /// The ABB IRB 2400/10 as the `opw_kinematics` test suite describes it.
    pub fn abb_irb2400_10() -> Self {
        Self {
            a1: 0.100,
            a2: -0.135,
            b: 0.0,
            c1: 0.615,
            c2: 0.705,
            c3: 0.755,
            c4: 0.085,
            signs: [1.0; 6],
            offsets: [0.0, 0.0, -PI / 2.0, 0.0, 0.0, 0.0],
        }
    }

    /// Checks that the values are finite, the signs are ±1, and link 2 and the forearm have
    /// length.
    pub fn validate(&self) -> Result<()> {
        check_finite(
            "OPW parameters",
            &[self.a1, self.a2, self.b, self.c1, self.c2, self.c3, self.c4],
        )?;
        check_finite("OPW offsets", &self.offsets)?;
        if self.signs.iter().any(|s| s.abs() != 1.0) {
            return Err(Error::invalid(
                "OPW sign corrections",
                format!("must be +1 or -1, got {:?}", self.signs),
            ));
        }
        if self.c2 <= 0.0 || self.a2.hypot(self.c3) <= 0.0 {
            return Err(Error::invalid(
                "OPW parameters",
                "c2 and √(a2² + c3²) must be positive",
            ));
        }
        Ok(())
    }

    fn theta(&self, q: &[f64]) -> [f64; 6] {
        std::array::from_fn(|i| self.signs[i] * q[i] + self.offsets[i])
    }

    fn joint(&self, theta: &[f64; 6]) -> [f64; 6] {
        std::array::from_fn(|i| (theta[i] - self.offsets[i]) * self.signs[i])
    }

    /// The flange pose in the OPW base frame at joint values `q` (see the module docs).
    pub fn forward(&self, q: &[f64; 6]) -> Transform {
        let t = self.theta(q);
        let t23 = t[1] + t[2];
        let (s2, c2) = t[1].sin_cos();
        let (s23, c23) = t23.sin_cos();
        let arm = Vector3::new(
            self.a1 + self.c2 * s2 + self.a2 * c23 + self.c3 * s23,
            self.b,
            self.c1 + self.c2 * c2 - self.a2 * s23 + self.c3 * c23,
        );
        let r1 = rot_z(t[0]);
        let c = r1 * arm;
        let r = r1 * rot_y(t23) * rot_z(t[3]) * rot_y(t[4]) * rot_z(t[5]);
        let p = c + r * Vector3::z() * self.c4;
        Transform::from_parts(Translation3::from(p), r)
    }

    /// Every solution (up to eight) for the flange pose `pose` in the OPW base frame, appended
    /// to `out` as joint values (not wrapped). `fallback` supplies θ1 and θ4 where they are free
    /// (wrist centre on axis 1, wrist axes aligned), as joint values.
    pub(crate) fn inverse(&self, pose: &Transform, fallback: &[f64], out: &mut RawSolutions) {
        let r = pose.rotation.matrix();
        let c = pose.translation.vector - r.column(2) * self.c4;
        let fb = self.theta(fallback);
        let rho2 = c.x * c.x + c.y * c.y;
        let scale = self.c2 + self.a2.hypot(self.c3) + self.a1.abs() + self.b.abs() + self.c1.abs();
        let lateral2 = rho2 - self.b * self.b;
        if lateral2 < -FEASIBILITY_TOLERANCE * scale * scale {
            return;
        }
        let nx = lateral2.max(0.0).sqrt();
        let phi = c.y.atan2(c.x);
        let shoulder_free = rho2.sqrt() <= DEGENERACY_TOLERANCE * scale;
        let k = self.a2.hypot(self.c3);
        let psi = self.a2.atan2(self.c3);
        for (front, x1) in [(true, nx), (false, -nx)] {
            let theta1 = if shoulder_free {
                fb[0]
            } else {
                phi - self.b.atan2(x1)
            };
            let (bx, bz) = (x1 - self.a1, c.z - self.c1);
            let s2 = bx * bx + bz * bz;
            let cos_g = (s2 - self.c2 * self.c2 - k * k) / (2.0 * self.c2 * k);
            if cos_g.abs() > 1.0 + FEASIBILITY_TOLERANCE {
                continue;
            }
            let stretched = 1.0 - cos_g.abs() < FEASIBILITY_TOLERANCE;
            let g = cos_g.clamp(-1.0, 1.0).acos();
            for gamma in [g, -g] {
                let theta3 = gamma - psi;
                let theta2 = bx.atan2(bz) - (k * gamma.sin()).atan2(self.c2 + k * gamma.cos());
                let elbow_up = elbow_is_up(bx, bz, self.c2, theta2);
                let r0c = rot_z(theta1) * rot_y(theta2 + theta3);
                let rw = r0c.transpose() * pose.rotation;
                let m = rw.matrix();
                let sxy = m[(0, 2)].hypot(m[(1, 2)]);
                let wrist_free = sxy <= DEGENERACY_TOLERANCE;
                for flip in [false, true] {
                    let sgn = if flip { -1.0 } else { 1.0 };
                    let theta4 = if wrist_free {
                        fb[3]
                    } else {
                        (sgn * m[(1, 2)]).atan2(sgn * m[(0, 2)])
                    };
                    let theta5 = (sgn * sxy).atan2(m[(2, 2)]);
                    let rest = (rot_z(theta4) * rot_y(theta5)).transpose() * rw;
                    let theta6 = rest[(1, 0)].atan2(rest[(0, 0)]);
                    let theta = [theta1, theta2, theta3, theta4, theta5, theta6];
                    out.push(
                        &self.joint(&theta),
                        label(front, elbow_up, flip),
                        shoulder_free || stretched || wrist_free,
                    );
                }
            }
        }
    }
}

/// Whether the elbow (axis 3) lies above the line from axis 2 to the wrist centre in the arm
/// plane (coordinates `(X, Z)` of the wrist centre relative to axis 2; "above" is the side of
/// the line's normal with a non-negative z component).
fn elbow_is_up(bx: f64, bz: f64, c2: f64, theta2: f64) -> bool {
    let (e_x, e_z) = (c2 * theta2.sin(), c2 * theta2.cos());
    let (nx, nz) = if bx >= 0.0 { (-bz, bx) } else { (bz, -bx) };
    e_x * nx + e_z * nz >= 0.0
}

fn label(front: bool, up: bool, flip: bool) -> &'static str {
    const LABELS: [&str; SOLUTIONS_PER_ARM] = [
        "front-up-noflip",
        "front-up-flip",
        "front-down-noflip",
        "front-down-flip",
        "back-up-noflip",
        "back-up-flip",
        "back-down-noflip",
        "back-down-flip",
    ];
    LABELS[usize::from(!front) * 4 + usize::from(!up) * 2 + usize::from(flip)]
}

/// An OPW arm found in a model's geometry: the parameters, where the OPW base frame is, and
/// the fixed transform from the OPW flange to the model's end effector.
#[derive(Debug, Clone, PartialEq)]
pub struct OpwSolver {
    /// The parameters (`c1 = c4 = 0` when extracted from a model: the base frame sits at the
    /// height of axis 2 and the flange at the wrist centre).
    pub params: OpwParameters,
    /// `world_from_opw_base`.
    pub world_from_base: Transform,
    /// `opw_flange_from_ee`.
    pub flange_from_ee: Transform,
}

impl OpwSolver {
    /// A solver for a robot given by its OPW parameters, with its base frame at
    /// `world_from_base` and its end effector at `flange_from_ee` from the OPW flange.
    pub fn new(
        params: OpwParameters,
        world_from_base: Transform,
        flange_from_ee: Transform,
    ) -> Result<Self> {
        params.validate()?;
        Ok(Self {
            params,
            world_from_base,
            flange_from_ee,
        })
    }

    /// Reads the OPW parameters off a chain's geometry: six revolute joints with axis 1 ⊥ axis 2,
    /// axis 2 ∥ axis 3, axis 3 ⊥ axis 4 ⊥ axis 5 ⊥ axis 6, and axes 4, 5, 6 through one point.
    ///
    /// The base frame has z along axis 1 and y along axis 2 at q = 0 (so θ1 = q1), its origin on
    /// axis 1 at the height of axis 2 (c1 = 0); the offsets are the OPW angles of q = 0 and the
    /// signs compare each axis with its OPW direction. `None` when the structure does not match.
    pub fn from_geometry(g: &ChainGeometry) -> Option<Self> {
        if g.nq() != 6 || g.screws.iter().any(|s| s.kind != JointKind::Revolute) {
            return None;
        }
        let s = &g.screws;
        let w: Vec<Vector3<f64>> = s.iter().map(|x| x.axis).collect();
        if !(perpendicular(&w[0], &w[1])
            && parallel(&w[1], &w[2])
            && perpendicular(&w[2], &w[3])
            && perpendicular(&w[3], &w[4])
            && perpendicular(&w[4], &w[5]))
        {
            return None;
        }
        let c0 = intersection(&s[3], &s[4])?;
        let c0b = intersection(&s[4], &s[5])?;
        if (c0 - c0b).norm() > super::geometry::DISTANCE_TOLERANCE {
            return None;
        }
        let z = w[0];
        let mut y = (w[1] - z * z.dot(&w[1])).normalize();
        let origin = s[0].point + z * z.dot(&(s[1].point - s[0].point));
        let mut x = y.cross(&z);
        let mut a1 = (s[1].point - origin).dot(&x);
        if a1 < 0.0 {
            y = -y;
            x = -x;
            a1 = -a1;
        }
        let sign = |v: f64| if v >= 0.0 { 1.0 } else { -1.0 };
        let signs = [1.0, sign(w[1].dot(&y)), sign(w[2].dot(&y)), 1.0, 1.0, 1.0];
        let in_plane = |v: Vector3<f64>| v - y * y.dot(&v);
        let d23 = in_plane(s[2].point - s[1].point);
        let c2 = d23.norm();
        if c2 < super::geometry::DISTANCE_TOLERANCE {
            return None;
        }
        let o2 = d23.dot(&x).atan2(d23.dot(&z));
        let phi23 = w[3].dot(&x).atan2(w[3].dot(&z));
        let o3 = phi23 - o2;
        let d3c = in_plane(c0 - s[2].point);
        let c3 = d3c.dot(&w[3]);
        let a2 = d3c.dot(&y.cross(&w[3]));
        let b = (c0 - origin).dot(&y);
        let rb = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
        let r0c = rot_y(phi23);
        let w5 = r0c.transpose() * (rb.transpose() * w[4]);
        let o4 = (-w5.x).atan2(w5.y);
        let w6 = (r0c * rot_z(o4)).transpose() * (rb.transpose() * w[5]);
        let o5 = w6.x.atan2(w6.z);
        if w6.y.abs() > ANGLE_TOLERANCE.sqrt() {
            return None;
        }
        let params = OpwParameters {
            a1,
            a2,
            b,
            c1: 0.0,
            c2,
            c3,
            c4: 0.0,
            signs,
            offsets: [0.0, o2, o3, o4, o5, 0.0],
        };
        params.validate().ok()?;
        let world_from_base = Transform::from_parts(Translation3::from(origin), rb);
        let flange_from_ee = (world_from_base * params.forward(&[0.0; 6])).inverse() * g.home;
        Some(Self {
            params,
            world_from_base,
            flange_from_ee,
        })
    }

    /// The end-effector pose (world frame) at joint values `q`.
    pub fn forward(&self, q: &[f64; 6]) -> Transform {
        self.world_from_base * self.params.forward(q) * self.flange_from_ee
    }

    pub(crate) fn solve(&self, target: &Transform, fallback: &[f64], out: &mut RawSolutions) {
        let flange = self.world_from_base.inverse() * target * self.flange_from_ee.inverse();
        self.params.inverse(&flange, fallback, out);
    }

    /// Every solution (up to eight) for the end-effector pose `target` (world frame) into `out`,
    /// as the closed form gives them: joint values not wrapped, no residuals (those come with
    /// [`AnalyticSolver::solve`](super::AnalyticSolver::solve)). `seed` (length 6) fills the
    /// free angles of singular cases. Allocates nothing.
    pub fn inverse(
        &self,
        target: &Transform,
        seed: &[f64],
        out: &mut super::AnalyticSolutions,
    ) -> Result<()> {
        crate::error::check_len("seed", seed.len(), 6)?;
        check_finite("seed", seed)?;
        super::check_target(target)?;
        if out.nq != 6 {
            *out = super::AnalyticSolutions::new(6);
        }
        out.clear();
        self.solve(target, seed, out);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_inverts_forward_for_published_parameter_sets() {
        for p in [
            OpwParameters::kuka_kr6_r700_sixx(),
            OpwParameters::abb_irb2400_10(),
        ] {
            p.validate().unwrap();
            let q = [0.3, -0.4, 0.6, 1.1, -0.8, 2.0];
            let pose = p.forward(&q);
            let mut out = RawSolutions::new(6);
            p.inverse(&pose, &[0.0; 6], &mut out);
            assert_eq!(out.len(), 8);
            for s in out.iter() {
                let back = p.forward(&s.q);
                assert!((back.translation.vector - pose.translation.vector).norm() < 1e-12);
                assert!((back.rotation.matrix() - pose.rotation.matrix()).norm() < 1e-12);
            }
            assert!(out
                .iter()
                .any(|s| (0..6).all(|i| (crate::ik::wrap_angle(s.q[i] - q[i])).abs() < 1e-9)));
        }
    }
}
