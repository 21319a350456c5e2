//! The analytical Jacobian: the end-effector velocity in terms of the rates of a minimal
//! orientation representation φ instead of the angular velocity.
//!
//! `ω = T(φ)·φ̇`, so `J_A = diag(I, T(φ)⁻¹)·J_G` with `J_G` the geometric Jacobian at the
//! end-effector origin in world axes (Siciliano et al. 2009, §3.6, eq. 3.64–3.66).
//!
//! For Euler angles the columns of `T(φ)` are the three rotation axes in world coordinates,
//! each placed after the rotations that precede it:
//!
//! - intrinsic `R = R_a1(φ1)·R_a2(φ2)·R_a3(φ3)`: `T = [e_a1, R_a1·e_a2, R_a1·R_a2·e_a3]`;
//! - extrinsic `R = R_a3(φ3)·R_a2(φ2)·R_a1(φ1)`: `T = [R_a3·R_a2·e_a1, R_a3·e_a2, e_a3]`;
//!
//! (for ZYZ this is Siciliano's eq. 3.64, `T = [0 −sφ cφ·sθ; 0 cφ sφ·sθ; 1 0 cθ]`). `det T` is
//! `±sin φ2` for proper sequences and `±cos φ2` for Tait-Bryan ones: `T` is singular where the
//! first and third axes align (gimbal lock). Roll-pitch-yaw is extrinsic XYZ.
//!
//! For the rotation vector `r = θ·u` (`R = exp(S(r))`), `T` is the left Jacobian of SO(3),
//! `T(r) = I + ((1 − cos θ)/θ²)·S(r) + ((θ − sin θ)/θ³)·S(r)²` (Bullo & Murray 1995; Chirikjian
//! 2011, eq. 10.86), with `det T = 2(1 − cos θ)/θ²`, singular at θ = 2π, 4π, …; its inverse is
//! `I − ½S(r) + (1/θ² − (1 + cos θ)/(2θ·sin θ))·S(r)²`.
//!
//! Singular `T(φ)` is reported as [`Error::Singular`], never as infinities.

use std::fmt;
use std::str::FromStr;

use nalgebra::{Matrix3, Matrix6xX, Rotation3, Vector3};

use super::jacobian::{ee_jacobian_into_scratch, ReferenceFrame};
use crate::error::{check_len, Error, Result};
use crate::model::{Data, Model};
use crate::spatial::{
    euler_to_rotation, exp_so3, log_so3, rotation_to_euler, skew, EulerKind, EulerSequence,
};

/// `T(φ)` is treated as singular when `|det T(φ)|` is at or below this (for Euler angles,
/// `|sin φ2|` or `|cos φ2|`): `T⁻¹` would have entries above ~1e9.
pub const REPRESENTATION_SINGULARITY_TOLERANCE: f64 = 1e-9;

/// Below this angle (rad) the rotation-vector coefficients use their Taylor series.
const SERIES_ANGLE: f64 = 1e-4;

/// A minimal (three-parameter) orientation representation.
///
/// Parsed from `zyz` (intrinsic, the default kind), `intrinsic-zyz`, `extrinsic-zyz` (also
/// `zyz-extrinsic`), `rpy`, or `rotvec` (`rotation-vector`), case-insensitively.
///
/// ```
/// use arkad::kinematics::Orientation;
/// use arkad::spatial::{EulerKind, EulerSequence};
///
/// let o: Orientation = "extrinsic-zyx".parse().unwrap();
/// assert_eq!(o, Orientation::Euler(EulerSequence::Zyx, EulerKind::Extrinsic));
/// assert_eq!("rpy".parse::<Orientation>().unwrap(), Orientation::Rpy);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Orientation {
    /// Euler angles of a sequence, intrinsic or extrinsic, listed in sequence order.
    Euler(EulerSequence, EulerKind),
    /// Roll-pitch-yaw `[roll, pitch, yaw]`, `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
    Rpy,
    /// The rotation vector `θ·u`.
    RotationVector,
}

impl fmt::Display for Orientation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Orientation::Euler(s, EulerKind::Intrinsic) => write!(f, "intrinsic {s}"),
            Orientation::Euler(s, EulerKind::Extrinsic) => write!(f, "extrinsic {s}"),
            Orientation::Rpy => f.write_str("roll-pitch-yaw"),
            Orientation::RotationVector => f.write_str("rotation vector"),
        }
    }
}

impl FromStr for Orientation {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        let t = s.trim().to_ascii_lowercase().replace('_', "-");
        match t.as_str() {
            "rpy" | "roll-pitch-yaw" => return Ok(Orientation::Rpy),
            "rotvec" | "rotation-vector" => return Ok(Orientation::RotationVector),
            _ => {}
        }
        let (kind, name) = if let Some(n) = t
            .strip_prefix("intrinsic-")
            .or_else(|| t.strip_suffix("-intrinsic"))
        {
            (EulerKind::Intrinsic, n)
        } else if let Some(n) = t
            .strip_prefix("extrinsic-")
            .or_else(|| t.strip_suffix("-extrinsic"))
        {
            (EulerKind::Extrinsic, n)
        } else {
            (EulerKind::Intrinsic, t.as_str())
        };
        let seq = name.parse::<EulerSequence>().map_err(|_| {
            Error::invalid(
                "orientation representation",
                format!("unknown '{s}' (expected an Euler sequence such as zyz or extrinsic-xyz, rpy, or rotvec)"),
            )
        })?;
        Ok(Orientation::Euler(seq, kind))
    }
}

impl Orientation {
    /// The rotation matrix of coordinates φ.
    pub fn to_rotation(self, phi: &Vector3<f64>) -> Rotation3<f64> {
        match self {
            Orientation::Euler(seq, kind) => euler_to_rotation(seq, kind, (*phi).into()),
            Orientation::Rpy => {
                euler_to_rotation(EulerSequence::Xyz, EulerKind::Extrinsic, (*phi).into())
            }
            Orientation::RotationVector => exp_so3(phi),
        }
    }

    /// The coordinates φ of a rotation: the primary branch of the Euler angles (see
    /// [`rotation_to_euler`]), or the rotation vector with θ ∈ [0, π].
    pub fn coordinates(self, r: &Rotation3<f64>) -> Vector3<f64> {
        match self {
            Orientation::Euler(seq, kind) => rotation_to_euler(seq, kind, r).primary.into(),
            Orientation::Rpy => rotation_to_euler(EulerSequence::Xyz, EulerKind::Extrinsic, r)
                .primary
                .into(),
            Orientation::RotationVector => log_so3(r),
        }
    }

    /// `T(φ)` with `ω = T(φ)·φ̇`, ω in world axes (module docs).
    ///
    /// ```
    /// use arkad::kinematics::Orientation;
    /// use arkad::spatial::{EulerKind, EulerSequence};
    /// use nalgebra::{Matrix3, Vector3};
    ///
    /// let (phi, theta) = (0.3_f64, 0.8_f64);
    /// let t = Orientation::Euler(EulerSequence::Zyz, EulerKind::Intrinsic)
    ///     .rate_matrix(&Vector3::new(phi, theta, -0.4));
    /// let (s, c) = phi.sin_cos();
    /// let expected = Matrix3::new(0.0, -s, c * theta.sin(), 0.0, c, s * theta.sin(), 1.0, 0.0, theta.cos());
    /// assert!((t - expected).amax() < 1e-15);
    /// ```
    pub fn rate_matrix(self, phi: &Vector3<f64>) -> Matrix3<f64> {
        let euler = |seq: EulerSequence, kind: EulerKind| {
            let [a1, a2, a3] = seq.axes().map(|a| Vector3::ith(a, 1.0));
            let part = |angles: [f64; 3]| euler_to_rotation(seq, kind, angles);
            match kind {
                EulerKind::Intrinsic => Matrix3::from_columns(&[
                    a1,
                    part([phi[0], 0.0, 0.0]) * a2,
                    part([phi[0], phi[1], 0.0]) * a3,
                ]),
                EulerKind::Extrinsic => Matrix3::from_columns(&[
                    part([0.0, phi[1], phi[2]]) * a1,
                    part([0.0, 0.0, phi[2]]) * a2,
                    a3,
                ]),
            }
        };
        match self {
            Orientation::Euler(seq, kind) => euler(seq, kind),
            Orientation::Rpy => euler(EulerSequence::Xyz, EulerKind::Extrinsic),
            Orientation::RotationVector => {
                let (a, b, _) = rotvec_coefficients(phi.norm());
                let s = skew(phi);
                Matrix3::identity() + s * a + s * s * b
            }
        }
    }

    /// `T(φ)⁻¹`, or [`Error::Singular`] where `|det T(φ)|` is at most
    /// [`REPRESENTATION_SINGULARITY_TOLERANCE`].
    pub fn inverse_rate_matrix(self, phi: &Vector3<f64>) -> Result<Matrix3<f64>> {
        if self == Orientation::RotationVector {
            let theta = phi.norm();
            let (_, _, det) = rotvec_coefficients(theta);
            if det.abs() <= REPRESENTATION_SINGULARITY_TOLERANCE {
                return Err(self.singular(format!(
                    "rotation angle θ = {theta} is a multiple of 2π (det T = {det:.3e})"
                )));
            }
            let c = if theta < SERIES_ANGLE {
                1.0 / 12.0 + theta * theta / 720.0
            } else {
                1.0 / (theta * theta) - (1.0 + theta.cos()) / (2.0 * theta * theta.sin())
            };
            let s = skew(phi);
            return Ok(Matrix3::identity() - s * 0.5 + s * s * c);
        }
        let t = self.rate_matrix(phi);
        let det = t.determinant();
        if det.abs() <= REPRESENTATION_SINGULARITY_TOLERANCE {
            return Err(self.singular(format!(
                "middle angle {} aligns the first and third axes (det T = {det:.3e})",
                phi[1]
            )));
        }
        t.try_inverse()
            .ok_or_else(|| self.singular(format!("det T = {det:.3e}")))
    }

    fn singular(self, why: String) -> Error {
        Error::Singular {
            what: format!("{self} rate matrix T(φ)"),
            why,
        }
    }
}

/// `((1 − cos θ)/θ², (θ − sin θ)/θ³, det T = 2(1 − cos θ)/θ²)` for the rotation vector.
fn rotvec_coefficients(theta: f64) -> (f64, f64, f64) {
    let t2 = theta * theta;
    let (a, b) = if theta < SERIES_ANGLE {
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        (
            (1.0 - theta.cos()) / t2,
            (theta - theta.sin()) / (t2 * theta),
        )
    };
    (a, b, 2.0 * a)
}

/// `J_A = diag(I, T(φ)⁻¹)·J_G` from a world-aligned geometric Jacobian `geometric`, into `out`
/// (Siciliano et al. 2009, eq. 3.66). [`Error::Singular`] where `T(φ)` is singular.
pub fn analytic_jacobian(
    orientation: Orientation,
    phi: &Vector3<f64>,
    geometric: &Matrix6xX<f64>,
    out: &mut Matrix6xX<f64>,
) -> Result<()> {
    check_len(
        "analytical Jacobian columns",
        out.ncols(),
        geometric.ncols(),
    )?;
    let t_inv = orientation.inverse_rate_matrix(phi)?;
    for (mut a, g) in out.column_iter_mut().zip(geometric.column_iter()) {
        a.fixed_rows_mut::<3>(0).copy_from(&g.fixed_rows::<3>(0));
        a.fixed_rows_mut::<3>(3)
            .copy_from(&(t_inv * g.fixed_rows::<3>(3)));
    }
    Ok(())
}

/// The analytical Jacobian of the end effector into `out`, with φ read from its orientation
/// ([`Orientation::coordinates`]); returns φ. Needs
/// [`forward_kinematics`](super::forward_kinematics); uses `data.jacobian.scratch`.
///
/// ```
/// use arkad::kinematics::{ee_analytic_jacobian, forward_kinematics, Orientation};
/// use arkad::model::robots::builtin;
/// use nalgebra::Matrix6xX;
///
/// let model = builtin("puma560").unwrap();
/// let mut data = model.data();
/// forward_kinematics(&model, &mut data, &[0.1, -0.5, 0.3, 0.2, 0.6, -0.1]).unwrap();
/// let mut ja = Matrix6xX::zeros(6);
/// let phi = ee_analytic_jacobian(&model, &mut data, "zyz".parse().unwrap(), &mut ja).unwrap();
/// assert!(phi[1] > 0.0);
/// ```
pub fn ee_analytic_jacobian(
    model: &Model,
    data: &mut Data,
    orientation: Orientation,
    out: &mut Matrix6xX<f64>,
) -> Result<Vector3<f64>> {
    check_len("analytical Jacobian columns", out.ncols(), model.nq())?;
    let pose = ee_jacobian_into_scratch(model, data, ReferenceFrame::LocalWorldAligned);
    let phi = orientation.coordinates(&pose.rotation);
    analytic_jacobian(orientation, &phi, &data.jacobian.scratch, out)?;
    super::overflow::check_result(
        Some(model),
        "analytical Jacobian",
        out.iter().copied(),
        &[("q", &data.joint_values)],
    )?;
    Ok(phi)
}
