//! The delta robot (R. Clavel, "DELTA, a fast robot with parallel geometry", *Proc. 18th Int.
//! Symp. on Industrial Robots*, 1988): three rotary actuators on the base, each driving an
//! upper arm whose end carries a parallelogram (the lower arm) down to the moving platform,
//! which therefore only translates.
//!
//! # Conventions
//!
//! - Base frame at the base centre, z up; the platform hangs below it.
//! - Arm `i` (1–3 in messages, 0–2 in arrays) lies in the vertical plane at azimuth
//!   `φᵢ = 0°, 120°, 240°`, counter-clockwise seen from above; arm 1 along +x.
//! - Its actuator axis is horizontal, tangent to the base circle of radius `R`; the shoulder
//!   is at `Sᵢ = Rz(φᵢ)·(R, 0, 0)`. The actuator angle `θᵢ` is 0 when the upper arm (length
//!   `a`) is horizontal pointing outwards, positive downwards, so the elbow is at
//!   `Eᵢ = Rz(φᵢ)·(R + a cos θᵢ, 0, −a sin θᵢ)`.
//! - The platform's **position** `p` is the centre of the moving platform; its lower-arm
//!   joints are at `p + Rz(φᵢ)·(r, 0, 0)`, `r` the platform radius, and each lower arm has
//!   length `b`: `‖p + Rz(φᵢ)·(r, 0, 0) − Eᵢ‖ = b`.
//!
//! Dimensions follow the usual notation (R. L. Williams II, "The Delta parallel robot:
//! kinematics solutions", Ohio University, 2016; Zsombor-Murray, "Descriptive geometric
//! kinematic analysis of Clavel's 'Delta' robot", McGill, 2004).
//!
//! # TOML description
//!
//! ```toml
//! kind = "delta"
//! name = "my-delta"
//! description = "…"                # optional
//! base_radius = 0.20               # R, m
//! platform_radius = 0.045          # r, m
//! upper_arm = 0.35                 # a, m
//! lower_arm = 0.80                 # b, m
//! angle_limits = [-0.7, 1.6]       # optional actuator range, rad (default [−π/2, π/2])
//! home = [0.0, 0.0, -0.75]         # optional position of the default view
//! ```
//!
//! # Files
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | [`DeltaRobot`]: dimensions, actuator limits, TOML |
//! | [`ik`], [`fk`] | closed-form inverse and direct kinematics |
//! | [`jacobian`] | Jacobian, statics, parallel and serial singularities |
//! | [`workspace`] | reachable workspace and its volume |

pub mod fk;
pub mod ik;
pub mod jacobian;
pub mod workspace;

pub use fk::{delta_fk, DeltaFk, DeltaFkStatus, DELTA_FK_CHECK_TOLERANCE};
pub use ik::{delta_ik, DeltaIk, DeltaIkStatus};
pub use jacobian::{delta_jacobian, delta_torques, DeltaJacobian};
pub use workspace::{delta_workspace, delta_workspace_bounds};

#[cfg(feature = "toml")]
use std::path::Path;

use nalgebra::Vector3;
#[cfg(feature = "toml")]
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// A delta robot: immutable once built (see the module docs for its conventions).
#[derive(Debug, Clone, PartialEq)]
pub struct DeltaRobot {
    name: String,
    description: String,
    base_radius: f64,
    platform_radius: f64,
    upper_arm: f64,
    lower_arm: f64,
    angle_limits: [f64; 2],
    home: Vector3<f64>,
}

#[cfg(feature = "toml")]
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DeltaFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    kind: Option<String>,
    name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    description: String,
    base_radius: toml::Spanned<f64>,
    platform_radius: toml::Spanned<f64>,
    upper_arm: toml::Spanned<f64>,
    lower_arm: toml::Spanned<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    angle_limits: Option<toml::Spanned<[f64; 2]>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    home: Option<toml::Spanned<[f64; 3]>>,
}

#[cfg(feature = "toml")]
impl DeltaFile {
    /// Where the key an argument error names (`base_radius`, …, `home`) is in the file: the
    /// error of a bad number then names file:line.
    fn span_of(&self, what: &str) -> Option<std::ops::Range<usize>> {
        match what {
            "base_radius" => Some(self.base_radius.span()),
            "platform_radius" => Some(self.platform_radius.span()),
            "upper_arm" => Some(self.upper_arm.span()),
            "lower_arm" => Some(self.lower_arm.span()),
            "angle_limits" => self.angle_limits.as_ref().map(toml::Spanned::span),
            "home" => self.home.as_ref().map(toml::Spanned::span),
            _ => None,
        }
    }
}

/// The actuator range when none is given: the upper arm anywhere from straight up to straight
/// down, rad.
pub const DEFAULT_ANGLE_LIMITS: [f64; 2] =
    [-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2];

impl DeltaRobot {
    /// A delta robot from its dimensions (m), with [`DEFAULT_ANGLE_LIMITS`] and the home
    /// position of [`DeltaRobot::default_home`].
    ///
    /// Errors: dimensions that are not finite and positive (`platform_radius` may be 0).
    ///
    /// ```
    /// use arkad::parallel::DeltaRobot;
    ///
    /// let d = DeltaRobot::new("d", 0.2, 0.045, 0.35, 0.8).unwrap();
    /// assert!(d.home().z < 0.0);
    /// ```
    pub fn new(
        name: impl Into<String>,
        base_radius: f64,
        platform_radius: f64,
        upper_arm: f64,
        lower_arm: f64,
    ) -> Result<Self> {
        for (what, v, zero_ok) in [
            ("base_radius", base_radius, false),
            ("platform_radius", platform_radius, true),
            ("upper_arm", upper_arm, false),
            ("lower_arm", lower_arm, false),
        ] {
            if !(v.is_finite() && (v > 0.0 || (zero_ok && v == 0.0))) {
                return Err(Error::invalid(
                    what,
                    format!("must be finite and positive, got {v}"),
                ));
            }
        }
        let mut d = Self {
            name: name.into(),
            description: String::new(),
            base_radius,
            platform_radius,
            upper_arm,
            lower_arm,
            angle_limits: DEFAULT_ANGLE_LIMITS,
            home: Vector3::zeros(),
        };
        d.home = d.default_home();
        Ok(d)
    }

    /// The same robot with another actuator range `[min, max]`, rad (`min < max`, within
    /// `[−π, π]`).
    pub fn with_angle_limits(mut self, limits: [f64; 2]) -> Result<Self> {
        let [lo, hi] = limits;
        let pi = std::f64::consts::PI;
        if !(lo.is_finite() && hi.is_finite() && lo < hi && lo >= -pi && hi <= pi) {
            return Err(Error::invalid(
                "angle_limits",
                format!("expected −π ≤ min < max ≤ π, got [{lo}, {hi}]"),
            ));
        }
        self.angle_limits = limits;
        Ok(self)
    }

    /// The same robot with another home position.
    pub fn with_home(mut self, home: Vector3<f64>) -> Result<Self> {
        if home.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid("home", "must be finite"));
        }
        self.home = home;
        Ok(self)
    }

    /// The same robot with a description.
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

    /// `R`, m.
    pub fn base_radius(&self) -> f64 {
        self.base_radius
    }

    /// `r`, m.
    pub fn platform_radius(&self) -> f64 {
        self.platform_radius
    }

    /// `a`, m.
    pub fn upper_arm(&self) -> f64 {
        self.upper_arm
    }

    /// `b`, m.
    pub fn lower_arm(&self) -> f64 {
        self.lower_arm
    }

    /// `[min, max]` actuator angle, rad.
    pub fn angle_limits(&self) -> [f64; 2] {
        self.angle_limits
    }

    /// The home position.
    pub fn home(&self) -> &Vector3<f64> {
        &self.home
    }

    /// The position straight below the base centre where every actuator is at 30°, or, if the
    /// lower arms cannot reach that far in, the lowest point below the centre where they can.
    pub fn default_home(&self) -> Vector3<f64> {
        let th = 30f64.to_radians();
        // Elbow in arm 1's plane, minus the platform offset.
        let ex = self.base_radius + self.upper_arm * th.cos() - self.platform_radius;
        let ez = -self.upper_arm * th.sin();
        let h2 = self.lower_arm * self.lower_arm - ex * ex;
        Vector3::new(0.0, 0.0, ez - h2.max(0.0).sqrt())
    }

    /// The azimuth `φᵢ` of arm `i` (0, 2π/3, 4π/3).
    pub fn azimuth(arm: usize) -> f64 {
        std::f64::consts::TAU / 3.0 * arm as f64
    }

    /// `(cos φᵢ, sin φᵢ)` of the three arms.
    pub fn directions() -> [(f64, f64); 3] {
        std::array::from_fn(|i| {
            let a = Self::azimuth(i);
            (a.cos(), a.sin())
        })
    }

    /// The shoulder `Sᵢ` of arm `i`, base frame.
    pub fn shoulder(&self, arm: usize) -> Vector3<f64> {
        let (c, s) = Self::directions()[arm];
        Vector3::new(self.base_radius * c, self.base_radius * s, 0.0)
    }

    /// The elbow `Eᵢ(θ)` of arm `i`, base frame.
    pub fn elbow(&self, arm: usize, theta: f64) -> Vector3<f64> {
        let (c, s) = Self::directions()[arm];
        let radial = self.base_radius + self.upper_arm * theta.cos();
        Vector3::new(radial * c, radial * s, -self.upper_arm * theta.sin())
    }

    /// `dEᵢ/dθ`, base frame.
    pub fn elbow_derivative(&self, arm: usize, theta: f64) -> Vector3<f64> {
        let (c, s) = Self::directions()[arm];
        let radial = -self.upper_arm * theta.sin();
        Vector3::new(radial * c, radial * s, -self.upper_arm * theta.cos())
    }

    /// The platform joint of arm `i` at platform position `p`: `p + Rz(φᵢ)·(r, 0, 0)`.
    pub fn platform_joint(&self, arm: usize, p: &Vector3<f64>) -> Vector3<f64> {
        let (c, s) = Self::directions()[arm];
        p + Vector3::new(self.platform_radius * c, self.platform_radius * s, 0.0)
    }

    /// Reads the TOML description of the module docs.
    #[cfg(feature = "toml")]
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Self> {
        let file: DeltaFile = toml::from_str(text).map_err(|e| Error::Parse {
            source_name: source_name.to_string(),
            line: e.span().map(|s| text[..s.start].matches('\n').count() + 1),
            message: e.message().to_string(),
        })?;
        let parse = |message: String| Error::Parse {
            source_name: source_name.to_string(),
            line: None,
            message,
        };
        // A bad number names file:line of its key.
        let at_key = |e: Error| {
            crate::model::toml::at_line_of_key(e, text, source_name, |w| file.span_of(w))
        };
        if let Some(kind) = &file.kind {
            if kind != "delta" {
                return Err(parse(format!(
                    "kind = \"{kind}\": a delta robot description needs kind = \"delta\""
                )));
            }
        }
        let mut d = Self::new(
            file.name.clone(),
            *file.base_radius.get_ref(),
            *file.platform_radius.get_ref(),
            *file.upper_arm.get_ref(),
            *file.lower_arm.get_ref(),
        )
        .map_err(at_key)?
        .with_description(file.description.clone());
        if let Some(l) = &file.angle_limits {
            d = d.with_angle_limits(*l.get_ref()).map_err(at_key)?;
        }
        if let Some(h) = &file.home {
            d = d.with_home(Vector3::from(*h.get_ref())).map_err(at_key)?;
        }
        Ok(d)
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

    /// The TOML description (with `kind = "delta"`).
    #[cfg(feature = "toml")]
    pub fn to_toml(&self) -> String {
        let file = DeltaFile {
            kind: Some("delta".into()),
            name: self.name.clone(),
            description: self.description.clone(),
            base_radius: unspanned(self.base_radius),
            platform_radius: unspanned(self.platform_radius),
            upper_arm: unspanned(self.upper_arm),
            lower_arm: unspanned(self.lower_arm),
            angle_limits: Some(unspanned(self.angle_limits)),
            home: Some(unspanned([self.home.x, self.home.y, self.home.z])),
        };
        toml::to_string(&file).expect("a delta description always serialises")
    }
}

/// A value to write (spans only matter when reading).
#[cfg(feature = "toml")]
fn unspanned<T>(value: T) -> toml::Spanned<T> {
    toml::Spanned::new(0..0, value)
}
