//! The Stewart-Gough platform (6-UPS / 6-SPS): six legs of variable length, each with a
//! universal joint on the base and a spherical joint on the moving platform.
//!
//! # Conventions
//!
//! - The **base frame** sits at the base centre with z up; the **platform frame** at the
//!   platform centre. The **pose** is the platform frame in the base frame, `base_from_platform`
//!   (a [`Transform`]: `x = t + R·p`).
//! - Leg `i` (numbered 1–6 in messages, 0–5 in arrays) joins base point `bᵢ` (base frame) to
//!   platform point `pᵢ` (platform frame). Its vector is `lᵢ = t + R·pᵢ − bᵢ` and its length
//!   `Lᵢ = ‖lᵢ‖` (Merlet, *Parallel Robots*, 2nd ed., Springer 2006, §3.1).
//! - **Joint-angle limits.** The universal joint's angle is the angle between the leg direction
//!   `nᵢ = lᵢ/Lᵢ` and the base's +z axis (the joint's neutral axis); the spherical joint's angle
//!   is the angle between `−nᵢ` and the platform's −z axis, `R·(0, 0, −1)`. Both are cone limits:
//!   a joint is within its limit when its angle is at most the given maximum (rad).
//!
//! # TOML description
//!
//! ```toml
//! kind = "stewart"                  # optional here; tells `parallel::robots::load` what it is
//! name = "my-hexapod"
//! description = "…"                 # optional
//! base_points = [[0.25, 0.0, 0.0], …]      # six points, base frame, m
//! platform_points = [[0.15, 0.0, 0.0], …]  # six points, platform frame, m
//! leg_limits = [0.30, 0.45]          # min and max leg length, m
//! home = [0.0, 0.0, 0.35, 0.0, 0.0, 0.0]   # optional: x,y,z,roll,pitch,yaw of the default
//!                                          # Newton guess (computed from the mid leg length if absent)
//! [joint_limits]                     # optional, each entry optional
//! universal = 0.7                    # max angle of a base joint from the base +z axis, rad
//! spherical = 0.8                    # max angle of a platform joint from the platform −z axis, rad
//! ```
//!
//! Poses are listed `x, y, z, roll, pitch, yaw` with `R = Rz(yaw)·Ry(pitch)·Rx(roll)`, as
//! everywhere in arkad. The built-ins `stewart-6-6` and `stewart-6-3` in
//! `crates/arkad/src/parallel/robots/` are complete examples.
//!
//! # Files
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | [`StewartPlatform`]: attachment points, leg and joint limits, TOML, builders |
//! | [`ik`] | leg vectors and lengths, closed form |
//! | [`fk`] | direct kinematics: Newton's method, elimination (6-3), continuation (6-6) |
//! | [`jacobian`] | `L̇ = J·(v, ω)`, statics `w = Jᵀτ` |
//! | [`singularity`] | `det J`, distance to singularity |
//! | [`workspace`] | constant-orientation workspace |

pub mod fk;
pub mod ik;
pub mod jacobian;
pub mod singularity;
pub mod workspace;

pub use fk::{
    stewart_fk_all, stewart_fk_elimination, stewart_fk_homotopy, stewart_fk_newton,
    AllSolutionsMethod, AllSolutionsSettings, Assembly, EliminationSettings, HomotopySettings,
    NewtonFk, NewtonFkSettings, NewtonFkStatus, StewartAssemblies, StewartAssemblySolver,
    TrackerSettings, FK_CHECK_TOLERANCE,
};
pub use ik::{stewart_ik, StewartIk, StewartIkStatus};
pub use jacobian::{leg_forces, platform_wrench, stewart_jacobian};
pub use singularity::{stewart_singularity, SingularityMeasure};
pub use workspace::{stewart_workspace, stewart_workspace_bounds};

use std::fmt;
#[cfg(feature = "toml")]
use std::path::Path;

use nalgebra::{Rotation3, Translation3, Vector3};
#[cfg(feature = "toml")]
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::spatial::{rotation_to_rpy, Transform, TransformExt};

/// Two platform points closer than this (m, relative to the platform size) count as one
/// attachment point: that is how a 6-3 platform is recognised.
pub const SHARED_POINT_TOLERANCE: f64 = 1e-9;

/// Which joint of a leg a limit refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegJoint {
    /// The universal joint on the base.
    Universal,
    /// The spherical joint on the platform.
    Spherical,
}

/// A leg length or joint angle outside the model's limits (legs numbered from 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LimitViolation {
    /// Leg `leg` would need length `length`, outside `[min, max]`.
    LegLength {
        /// The leg, 0–5.
        leg: usize,
        /// The required length, m.
        length: f64,
        /// The shortest allowed length, m.
        min: f64,
        /// The longest allowed length, m.
        max: f64,
    },
    /// A joint of leg `leg` would be at `angle` from its neutral axis, beyond `max`.
    JointAngle {
        /// The leg, 0–5.
        leg: usize,
        /// Which of its joints.
        joint: LegJoint,
        /// The angle from the joint's neutral axis, rad.
        angle: f64,
        /// The largest allowed angle, rad.
        max: f64,
    },
}

impl fmt::Display for LimitViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            LimitViolation::LegLength {
                leg,
                length,
                min,
                max,
            } => write!(
                f,
                "leg {} needs length {length:.6} m, outside its limits [{min}, {max}] m",
                leg + 1
            ),
            LimitViolation::JointAngle {
                leg,
                joint,
                angle,
                max,
            } => write!(
                f,
                "the {} joint of leg {} is at {:.3}° from its axis, beyond its limit of {:.3}°",
                match joint {
                    LegJoint::Universal => "universal (base)",
                    LegJoint::Spherical => "spherical (platform)",
                },
                leg + 1,
                angle.to_degrees(),
                max.to_degrees()
            ),
        }
    }
}

/// Cone limits of the leg joints (see the module docs); `None` means unlimited.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "toml",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct StewartJointLimits {
    /// Largest angle between a leg and the base +z axis, rad.
    #[cfg_attr(
        feature = "toml",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub universal: Option<f64>,
    /// Largest angle between a leg (pointing down to the base) and the platform −z axis, rad.
    #[cfg_attr(
        feature = "toml",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub spherical: Option<f64>,
}

/// The geometry of a semi-regular hexapod: attachment points on two circles, in pairs.
///
/// Base points lie in pairs around 0°, 120° and 240°, each point `base_half_angle` from its
/// pair's centre line; platform points lie in pairs around 60°, 180° and 300°,
/// `platform_half_angle` from theirs. With legs indexed from 0 and `c = 120°·k`, leg `2k` joins
/// the base point at `c − base_half_angle` to the platform point at
/// `c − 60° + platform_half_angle`, and leg `2k+1` joins `c + base_half_angle` to
/// `c + 60° − platform_half_angle`: neighbouring legs meet near the platform, giving the
/// familiar zig-zag (Merlet, *Parallel Robots*, 2006, §2.2; E. F. Fichter, "A Stewart
/// platform-based manipulator: general theory and practical construction", *IJRR* 5(2), 1986).
/// With `platform_half_angle = 0` legs 1–2, 3–4 and 5–0 meet in pairs: the 6-3 platform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SemiRegular {
    /// Radius of the base circle, m.
    pub base_radius: f64,
    /// Half the angle between the two points of a base pair, rad (0 < · < 60°).
    pub base_half_angle: f64,
    /// Radius of the platform circle, m.
    pub platform_radius: f64,
    /// Half the angle between the two points of a platform pair, rad (0 ≤ · < 60°).
    pub platform_half_angle: f64,
    /// Height of the base attachment points above the base frame, m.
    pub base_height: f64,
    /// Height of the platform attachment points in the platform frame (usually 0 or negative), m.
    pub platform_height: f64,
    /// `[min, max]` leg length, m.
    pub leg_limits: [f64; 2],
}

/// A Stewart-Gough platform: immutable once built (see the module docs for its conventions).
#[derive(Debug, Clone, PartialEq)]
pub struct StewartPlatform {
    name: String,
    description: String,
    base_points: [Vector3<f64>; 6],
    platform_points: [Vector3<f64>; 6],
    leg_limits: [f64; 2],
    joint_limits: StewartJointLimits,
    home: Transform,
}

#[cfg(feature = "toml")]
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StewartFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    kind: Option<String>,
    name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    description: String,
    base_points: Vec<toml::Spanned<[f64; 3]>>,
    platform_points: Vec<toml::Spanned<[f64; 3]>>,
    leg_limits: toml::Spanned<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    home: Option<toml::Spanned<[f64; 6]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    joint_limits: Option<toml::Spanned<StewartJointLimits>>,
}

#[cfg(feature = "toml")]
impl StewartFile {
    /// Where the value an argument error names (`base point 3`, `leg_limits`,
    /// `joint_limits.universal`, `home`) is in the file: the error of a bad number then names
    /// file:line.
    fn span_of(&self, what: &str) -> Option<std::ops::Range<usize>> {
        let point = |points: &[toml::Spanned<[f64; 3]>], number: &str| {
            let i = number.parse::<usize>().ok()?.checked_sub(1)?;
            points.get(i).map(toml::Spanned::span)
        };
        if let Some(n) = what.strip_prefix("base point ") {
            return point(&self.base_points, n);
        }
        if let Some(n) = what.strip_prefix("platform point ") {
            return point(&self.platform_points, n);
        }
        match what {
            "leg_limits" => Some(self.leg_limits.span()),
            "home" => self.home.as_ref().map(toml::Spanned::span),
            _ if what.starts_with("joint_limits") => {
                self.joint_limits.as_ref().map(toml::Spanned::span)
            }
            _ => None,
        }
    }
}

/// A value to write (spans only matter when reading).
#[cfg(feature = "toml")]
fn unspanned<T>(value: T) -> toml::Spanned<T> {
    toml::Spanned::new(0..0, value)
}

/// A pose from `x, y, z, roll, pitch, yaw` (m, rad), `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
pub fn pose_from_xyz_rpy(v: [f64; 6]) -> Transform {
    Transform::from_xyz_rpy([v[0], v[1], v[2]], [v[3], v[4], v[5]])
}

/// `x, y, z, roll, pitch, yaw` of a pose (the primary roll-pitch-yaw branch).
pub fn pose_to_xyz_rpy(pose: &Transform) -> [f64; 6] {
    let t = pose.translation.vector;
    let rpy = rotation_to_rpy(&pose.rotation).primary;
    [t.x, t.y, t.z, rpy[0], rpy[1], rpy[2]]
}

impl StewartPlatform {
    /// A platform from its attachment points and leg length limits, without joint-angle limits;
    /// the home pose is computed (see [`StewartPlatform::default_home`]).
    ///
    /// Errors: non-finite coordinates, `leg_limits` not `0 ≤ min < max`, or two base points (or
    /// two legs) that coincide.
    ///
    /// ```
    /// use arkad::parallel::StewartPlatform;
    /// use nalgebra::Vector3;
    ///
    /// let b: [Vector3<f64>; 6] = std::array::from_fn(|i| {
    ///     let a = i as f64 * 1.0472;
    ///     Vector3::new(a.cos(), a.sin(), 0.0)
    /// });
    /// let p = b.map(|v| Vector3::new(v.y, -v.x, 0.0) * 0.5);
    /// let hexapod = StewartPlatform::new("demo", b, p, [0.5, 2.0]).unwrap();
    /// assert_eq!(hexapod.leg_limits(), [0.5, 2.0]);
    /// ```
    pub fn new(
        name: impl Into<String>,
        base_points: [Vector3<f64>; 6],
        platform_points: [Vector3<f64>; 6],
        leg_limits: [f64; 2],
    ) -> Result<Self> {
        for (what, pts) in [
            ("base point", &base_points),
            ("platform point", &platform_points),
        ] {
            for (i, p) in pts.iter().enumerate() {
                if p.iter().any(|v| !v.is_finite()) {
                    return Err(Error::invalid(
                        format!("{what} {}", i + 1),
                        "coordinates must be finite",
                    ));
                }
            }
        }
        let [lo, hi] = leg_limits;
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi) {
            return Err(Error::invalid(
                "leg_limits",
                format!("expected 0 ≤ min < max, got [{lo}, {hi}]"),
            ));
        }
        let scale = Self::scale_of(&base_points, &platform_points);
        for i in 0..6 {
            for j in i + 1..6 {
                if (base_points[i] - base_points[j]).norm() <= SHARED_POINT_TOLERANCE * scale
                    && (platform_points[i] - platform_points[j]).norm()
                        <= SHARED_POINT_TOLERANCE * scale
                {
                    return Err(Error::Model(format!(
                        "legs {} and {} join the same base and platform points",
                        i + 1,
                        j + 1
                    )));
                }
            }
        }
        let mut platform = Self {
            name: name.into(),
            description: String::new(),
            base_points,
            platform_points,
            leg_limits,
            joint_limits: StewartJointLimits::default(),
            home: Transform::identity(),
        };
        platform.home = platform.default_home();
        Ok(platform)
    }

    /// The semi-regular hexapod of [`SemiRegular`] (6-6, or 6-3 when
    /// `platform_half_angle = 0`).
    ///
    /// ```
    /// use arkad::parallel::{SemiRegular, StewartPlatform};
    ///
    /// let g = SemiRegular {
    ///     base_radius: 0.25, base_half_angle: 0.2, platform_radius: 0.15,
    ///     platform_half_angle: 0.0, base_height: 0.0, platform_height: 0.0,
    ///     leg_limits: [0.3, 0.45],
    /// };
    /// assert!(StewartPlatform::semi_regular("h", &g).unwrap().shared_platform_points().is_some());
    /// ```
    pub fn semi_regular(name: impl Into<String>, g: &SemiRegular) -> Result<Self> {
        let sixty = std::f64::consts::FRAC_PI_3;
        let values = [
            g.base_radius,
            g.base_half_angle,
            g.platform_radius,
            g.platform_half_angle,
            g.base_height,
            g.platform_height,
        ];
        if values.iter().any(|v| !v.is_finite())
            || g.base_radius <= 0.0
            || g.platform_radius <= 0.0
            || !(g.base_half_angle > 0.0 && g.base_half_angle < sixty)
            || !(g.platform_half_angle >= 0.0 && g.platform_half_angle < sixty)
        {
            return Err(Error::invalid(
                "semi-regular hexapod",
                "radii must be positive, 0 < base_half_angle < 60° and 0 ≤ platform_half_angle < 60°",
            ));
        }
        let on_circle = |r: f64, a: f64, h: f64| Vector3::new(r * a.cos(), r * a.sin(), h);
        let mut b = [Vector3::zeros(); 6];
        let mut p = [Vector3::zeros(); 6];
        for k in 0..3 {
            let c = 2.0 * sixty * k as f64;
            // Leg 2k (0-based) ends at the previous platform pair, leg 2k+1 at the next one.
            b[2 * k] = on_circle(g.base_radius, c - g.base_half_angle, g.base_height);
            b[2 * k + 1] = on_circle(g.base_radius, c + g.base_half_angle, g.base_height);
            p[2 * k] = on_circle(
                g.platform_radius,
                c - sixty + g.platform_half_angle,
                g.platform_height,
            );
            p[2 * k + 1] = on_circle(
                g.platform_radius,
                c + sixty - g.platform_half_angle,
                g.platform_height,
            );
        }
        Self::new(name, b, p, g.leg_limits)
    }

    /// The same platform with joint-angle limits (each must be in `(0, π]`).
    pub fn with_joint_limits(mut self, limits: StewartJointLimits) -> Result<Self> {
        for (what, v) in [
            ("joint_limits.universal", limits.universal),
            ("joint_limits.spherical", limits.spherical),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0 && v <= std::f64::consts::PI) {
                    return Err(Error::invalid(
                        what,
                        format!("expected 0 < angle ≤ π, got {v}"),
                    ));
                }
            }
        }
        self.joint_limits = limits;
        Ok(self)
    }

    /// The same platform with another home pose (the default guess of Newton's method).
    pub fn with_home(mut self, home: Transform) -> Result<Self> {
        if home.to_matrix4().iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid("home", "must be finite"));
        }
        self.home = home;
        Ok(self)
    }

    /// The same platform with a description.
    pub fn with_description(mut self, description: impl Into<String>) -> Self {
        self.description = description.into();
        self
    }

    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The one-line description (may be empty).
    pub fn description(&self) -> &str {
        &self.description
    }

    /// The six base attachment points `bᵢ`, base frame, m.
    pub fn base_points(&self) -> &[Vector3<f64>; 6] {
        &self.base_points
    }

    /// The six platform attachment points `pᵢ`, platform frame, m.
    pub fn platform_points(&self) -> &[Vector3<f64>; 6] {
        &self.platform_points
    }

    /// `[min, max]` leg length, m.
    pub fn leg_limits(&self) -> [f64; 2] {
        self.leg_limits
    }

    /// The joint-angle limits.
    pub fn joint_limits(&self) -> &StewartJointLimits {
        &self.joint_limits
    }

    /// The home pose.
    pub fn home(&self) -> &Transform {
        &self.home
    }

    /// A length scale of the geometry: the largest distance of an attachment point from its
    /// frame's origin (at least 1 mm).
    pub fn scale(&self) -> f64 {
        Self::scale_of(&self.base_points, &self.platform_points)
    }

    fn scale_of(b: &[Vector3<f64>; 6], p: &[Vector3<f64>; 6]) -> f64 {
        b.iter()
            .chain(p.iter())
            .map(|v| v.norm())
            .fold(1e-3, f64::max)
    }

    /// The characteristic length that makes the Jacobian dimensionally homogeneous: the mean
    /// distance of the platform points from the platform centre (at least 1 mm).
    pub fn characteristic_length(&self) -> f64 {
        (self.platform_points.iter().map(|p| p.norm()).sum::<f64>() / 6.0).max(1e-3)
    }

    /// A home pose with the identity orientation at the height where the legs are, on
    /// average, at their mid length: for each leg, `zᵢ` solves `‖pᵢ + (0, 0, zᵢ) − bᵢ‖ = L_mid`
    /// (or takes `L_mid` when the horizontal offset exceeds it), and the mean is used.
    pub fn default_home(&self) -> Transform {
        let mid = 0.5 * (self.leg_limits[0] + self.leg_limits[1]);
        let z = (0..6)
            .map(|i| {
                let d = self.platform_points[i] - self.base_points[i];
                let h2 = d.x * d.x + d.y * d.y;
                (mid * mid - h2).max(0.0).sqrt() - d.z
            })
            .sum::<f64>()
            / 6.0;
        Transform::from_xyz(0.0, 0.0, z)
    }

    /// The platform points in the base frame at `pose`: `t + R·pᵢ`.
    pub fn world_platform_points(&self, pose: &Transform) -> [Vector3<f64>; 6] {
        self.platform_points
            .map(|p| pose.rotation * p + pose.translation.vector)
    }

    /// When the platform has only three distinct attachment points, each shared by two legs
    /// (the 6-3 platform), the three pairs of legs; otherwise `None`.
    pub fn shared_platform_points(&self) -> Option<[[usize; 2]; 3]> {
        let tol = SHARED_POINT_TOLERANCE * self.scale();
        let mut pairs = [[0usize; 2]; 3];
        let mut used = [false; 6];
        let mut n = 0;
        for i in 0..6 {
            if used[i] {
                continue;
            }
            let partners: Vec<usize> = (i + 1..6)
                .filter(|&j| (self.platform_points[i] - self.platform_points[j]).norm() <= tol)
                .collect();
            if partners.len() != 1 || n == 3 {
                return None;
            }
            used[i] = true;
            used[partners[0]] = true;
            pairs[n] = [i, partners[0]];
            n += 1;
        }
        (n == 3).then_some(pairs)
    }

    /// The first leg length outside `[min, max]`, if any.
    pub fn length_violation(&self, lengths: &[f64; 6]) -> Option<LimitViolation> {
        let [min, max] = self.leg_limits;
        lengths
            .iter()
            .position(|&l| !(min..=max).contains(&l))
            .map(|leg| LimitViolation::LegLength {
                leg,
                length: lengths[leg],
                min,
                max,
            })
    }

    /// The angles of the universal and spherical joints of each leg at `pose` (see the
    /// module docs), rad, given the leg vectors `lᵢ = t + R·pᵢ − bᵢ`.
    pub fn joint_angles(&self, pose: &Transform, legs: &[Vector3<f64>; 6]) -> [[f64; 2]; 6] {
        let down = pose.rotation * Vector3::new(0.0, 0.0, -1.0);
        std::array::from_fn(|i| {
            let n = legs[i] / legs[i].norm();
            [
                n.z.clamp(-1.0, 1.0).acos(),
                (-n).dot(&down).clamp(-1.0, 1.0).acos(),
            ]
        })
    }

    /// The first joint angle beyond its limit at `pose`, if any.
    pub fn joint_violation(
        &self,
        pose: &Transform,
        legs: &[Vector3<f64>; 6],
    ) -> Option<LimitViolation> {
        let limits = self.joint_limits;
        if limits.universal.is_none() && limits.spherical.is_none() {
            return None;
        }
        let angles = self.joint_angles(pose, legs);
        for (leg, [u, s]) in angles.iter().copied().enumerate() {
            for (joint, angle, max) in [
                (LegJoint::Universal, u, limits.universal),
                (LegJoint::Spherical, s, limits.spherical),
            ] {
                if let Some(max) = max {
                    if !(angle <= max) {
                        return Some(LimitViolation::JointAngle {
                            leg,
                            joint,
                            angle,
                            max,
                        });
                    }
                }
            }
        }
        None
    }

    /// Every limit violated at `pose` with leg vectors `legs` (allocates; for reports).
    pub fn violations(&self, pose: &Transform, legs: &[Vector3<f64>; 6]) -> Vec<LimitViolation> {
        let [min, max] = self.leg_limits;
        let mut out: Vec<LimitViolation> = legs
            .iter()
            .enumerate()
            .filter(|(_, l)| !(min..=max).contains(&l.norm()))
            .map(|(leg, l)| LimitViolation::LegLength {
                leg,
                length: l.norm(),
                min,
                max,
            })
            .collect();
        let angles = self.joint_angles(pose, legs);
        for (leg, [u, s]) in angles.iter().copied().enumerate() {
            for (joint, angle, lim) in [
                (LegJoint::Universal, u, self.joint_limits.universal),
                (LegJoint::Spherical, s, self.joint_limits.spherical),
            ] {
                if let Some(max) = lim {
                    if !(angle <= max) {
                        out.push(LimitViolation::JointAngle {
                            leg,
                            joint,
                            angle,
                            max,
                        });
                    }
                }
            }
        }
        out
    }

    /// Reads the TOML description of the module docs. `source_name` names the text in errors.
    #[cfg(feature = "toml")]
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self> {
        let file: StewartFile = toml::from_str(text).map_err(|e| Error::Parse {
            source_name: source_name.to_string(),
            line: e.span().map(|s| text[..s.start].matches('\n').count() + 1),
            message: e.message().to_string(),
        })?;
        let parse = |message: String| Error::Parse {
            source_name: source_name.to_string(),
            line: None,
            message,
        };
        if let Some(kind) = &file.kind {
            if kind != "stewart" {
                return Err(parse(format!(
                    "kind = \"{kind}\": a Stewart platform description needs kind = \"stewart\""
                )));
            }
        }
        // A bad number names file:line of its value.
        let at_value = |e: Error| {
            crate::model::toml::at_line_of_key(e, text, source_name, |w| file.span_of(w))
        };
        let points = |what: &str, v: &[toml::Spanned<[f64; 3]>]| -> Result<[Vector3<f64>; 6]> {
            if v.len() != 6 {
                return Err(parse(format!("{what}: expected 6 points, got {}", v.len())));
            }
            Ok(std::array::from_fn(|i| Vector3::from(*v[i].get_ref())))
        };
        let b = points("base_points", &file.base_points)?;
        let p = points("platform_points", &file.platform_points)?;
        let mut platform = Self::new(file.name.clone(), b, p, *file.leg_limits.get_ref())
            .map_err(at_value)?
            .with_description(file.description.clone());
        if let Some(limits) = &file.joint_limits {
            platform = platform
                .with_joint_limits(*limits.get_ref())
                .map_err(at_value)?;
        }
        if let Some(h) = &file.home {
            platform = platform
                .with_home(pose_from_xyz_rpy(*h.get_ref()))
                .map_err(at_value)?;
        }
        Ok(platform)
    }

    /// Reads a TOML description from a file.
    #[cfg(feature = "toml")]
    pub fn from_toml_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// The TOML description (with `kind = "stewart"` and the home pose).
    #[cfg(feature = "toml")]
    pub fn to_toml(&self) -> String {
        let file = StewartFile {
            kind: Some("stewart".into()),
            name: self.name.clone(),
            description: self.description.clone(),
            base_points: self
                .base_points
                .iter()
                .map(|v| unspanned([v.x, v.y, v.z]))
                .collect(),
            platform_points: self
                .platform_points
                .iter()
                .map(|v| unspanned([v.x, v.y, v.z]))
                .collect(),
            leg_limits: unspanned(self.leg_limits),
            home: Some(unspanned(pose_to_xyz_rpy(&self.home))),
            joint_limits: (self.joint_limits != StewartJointLimits::default())
                .then(|| unspanned(self.joint_limits)),
        };
        toml::to_string(&file).expect("a Stewart description always serialises")
    }
}

/// Re-orthonormalised rotation and translation into a pose (used when a solver produces an
/// approximate rotation matrix).
pub(crate) fn pose_from_parts(r: &nalgebra::Matrix3<f64>, t: &Vector3<f64>) -> Transform {
    let svd = r.svd(true, true);
    let (u, v_t) = (svd.u.expect("computed"), svd.v_t.expect("computed"));
    let mut m = u * v_t;
    if m.determinant() < 0.0 {
        let mut u = u;
        u.column_mut(2).neg_mut();
        m = u * v_t;
    }
    Transform::from_parts(Translation3::from(*t), Rotation3::from_matrix_unchecked(m))
}
