//! Euler angles in all twelve sequences, intrinsic and extrinsic, and roll-pitch-yaw.
//!
//! An [`EulerSequence`] names the three rotation axes `a1 a2 a3` in the order they are listed;
//! an [`EulerKind`] says which frame they refer to:
//!
//! - **intrinsic** (about the moving frame, e.g. z-y′-z″): `R = R_a1(φ1)·R_a2(φ2)·R_a3(φ3)`;
//! - **extrinsic** (about the fixed frame, applied in the order listed):
//!   `R = R_a3(φ3)·R_a2(φ2)·R_a1(φ1)`.
//!
//! So an extrinsic sequence is the intrinsic reversed sequence with the angles reversed, and
//! this module implements extrinsic angles exactly that way. Roll-pitch-yaw is extrinsic XYZ,
//! `R = Rz(yaw)·Ry(pitch)·Rx(roll)`, always listed `[roll, pitch, yaw]`.
//!
//! References: Siciliano, Sciavicco, Villani, Oriolo, *Robotics: Modelling, Planning and
//! Control* (2009), §2.4 (ZYZ Euler angles, eq. 2.18–2.22; roll-pitch-yaw, eq. 2.23–2.24);
//! K. Shoemake, "Euler Angle Conversion", *Graphics Gems IV*, Academic Press (1994),
//! pp. 222–229, for the generic inverse.

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;
use std::str::FromStr;

use nalgebra::{Matrix3, Rotation3};

use super::rotation::{rot_x, rot_y, rot_z};
use crate::error::{Error, Result};

/// Threshold on `|sin θ|` (proper sequences) or `|cos θ|` (Tait-Bryan sequences) of the middle
/// angle θ below which [`rotation_to_euler`] reports gimbal lock.
///
/// There the first and third axes are (anti)parallel and only their sum or difference is
/// determined. The returned angles then reproduce the matrix to within
/// `GIMBAL_LOCK_TOLERANCE` per entry (the residual of treating θ as exactly singular); outside
/// the band they reproduce it to rounding error, however close to the singularity.
pub const GIMBAL_LOCK_TOLERANCE: f64 = 1e-12;

/// The order of the three rotation axes of a set of Euler angles.
///
/// Proper Euler sequences repeat the first axis (ZYZ, …); Tait-Bryan sequences use three
/// distinct axes (XYZ, …). Parse one from its name, case-insensitively:
///
/// ```
/// use arkad::spatial::EulerSequence;
///
/// let s: EulerSequence = "zyz".parse().unwrap();
/// assert_eq!(s, EulerSequence::Zyz);
/// assert_eq!(s.axes(), [2, 1, 2]);
/// assert!(s.is_proper());
/// assert!("zzy".parse::<EulerSequence>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EulerSequence {
    /// Proper Z-Y-Z (Siciliano's Euler angles).
    Zyz,
    /// Proper Z-X-Z.
    Zxz,
    /// Proper X-Y-X.
    Xyx,
    /// Proper X-Z-X.
    Xzx,
    /// Proper Y-X-Y.
    Yxy,
    /// Proper Y-Z-Y.
    Yzy,
    /// Tait-Bryan X-Y-Z (extrinsic XYZ is roll-pitch-yaw).
    Xyz,
    /// Tait-Bryan X-Z-Y.
    Xzy,
    /// Tait-Bryan Y-X-Z.
    Yxz,
    /// Tait-Bryan Y-Z-X.
    Yzx,
    /// Tait-Bryan Z-X-Y.
    Zxy,
    /// Tait-Bryan Z-Y-X (intrinsic ZYX is yaw-pitch-roll).
    Zyx,
}

impl EulerSequence {
    /// The twelve sequences: the six proper ones, then the six Tait-Bryan ones.
    pub const fn all() -> [EulerSequence; 12] {
        use EulerSequence::*;
        [Zyz, Zxz, Xyx, Xzx, Yxy, Yzy, Xyz, Xzy, Yxz, Yzx, Zxy, Zyx]
    }

    /// The axes in the order listed, as indices 0 = x, 1 = y, 2 = z.
    pub const fn axes(self) -> [usize; 3] {
        use EulerSequence::*;
        match self {
            Zyz => [2, 1, 2],
            Zxz => [2, 0, 2],
            Xyx => [0, 1, 0],
            Xzx => [0, 2, 0],
            Yxy => [1, 0, 1],
            Yzy => [1, 2, 1],
            Xyz => [0, 1, 2],
            Xzy => [0, 2, 1],
            Yxz => [1, 0, 2],
            Yzx => [1, 2, 0],
            Zxy => [2, 0, 1],
            Zyx => [2, 1, 0],
        }
    }

    /// Whether the first and last axes coincide (proper Euler angles rather than Tait-Bryan).
    pub const fn is_proper(self) -> bool {
        let a = self.axes();
        a[0] == a[2]
    }

    /// The upper-case name, e.g. `"ZYZ"`.
    pub const fn name(self) -> &'static str {
        use EulerSequence::*;
        match self {
            Zyz => "ZYZ",
            Zxz => "ZXZ",
            Xyx => "XYX",
            Xzx => "XZX",
            Yxy => "YXY",
            Yzy => "YZY",
            Xyz => "XYZ",
            Xzy => "XZY",
            Yxz => "YXZ",
            Yzx => "YZX",
            Zxy => "ZXY",
            Zyx => "ZYX",
        }
    }

    /// The sequence with its axes listed in reverse order (proper sequences are their own
    /// reverse).
    pub fn reversed(self) -> EulerSequence {
        let [a, b, c] = self.axes();
        Self::all()
            .into_iter()
            .find(|s| s.axes() == [c, b, a])
            .expect("the reverse of a valid sequence is valid")
    }
}

impl fmt::Display for EulerSequence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for EulerSequence {
    type Err = Error;

    /// Parses a name such as `"ZYX"` or `"zyz"` (ASCII case-insensitive, surrounding
    /// whitespace ignored); anything else is an [`Error::InvalidArgument`].
    fn from_str(s: &str) -> Result<Self> {
        let t = s.trim();
        Self::all()
            .into_iter()
            .find(|q| q.name().eq_ignore_ascii_case(t))
            .ok_or_else(|| {
                let names: Vec<_> = Self::all().iter().map(|q| q.name()).collect();
                Error::invalid(
                    "Euler sequence",
                    format!(
                        "unknown sequence '{s}' (expected one of {})",
                        names.join(", ")
                    ),
                )
            })
    }
}

/// Whether Euler angles rotate about the moving or the fixed frame (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EulerKind {
    /// About the current (moving) frame: `R = R_a1(φ1)·R_a2(φ2)·R_a3(φ3)`.
    Intrinsic,
    /// About the fixed frame, applied in the order listed: `R = R_a3(φ3)·R_a2(φ2)·R_a1(φ1)`.
    Extrinsic,
}

/// Both sets of Euler angles that give one rotation matrix, as returned by
/// [`rotation_to_euler`] and [`rotation_to_rpy`]. Angles are listed in sequence order and lie
/// in `(−π, π]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct EulerSolution {
    /// The branch whose middle angle θ lies in `[0, π]` (proper sequences) or `[−π/2, π/2]`
    /// (Tait-Bryan sequences).
    pub primary: [f64; 3],
    /// The other branch, `(φ1 + π, −θ, φ3 + π)` (proper) or `(φ1 + π, π − θ, φ3 + π)`
    /// (Tait-Bryan), wrapped to `(−π, π]`. Equal to `primary` at gimbal lock.
    pub secondary: [f64; 3],
    /// Whether θ is within [`GIMBAL_LOCK_TOLERANCE`] of a singularity (proper: θ = 0 or π;
    /// Tait-Bryan: θ = ±π/2). Then θ is returned as that singular value exactly, the angle of
    /// the rightmost factor of the product (φ3 for intrinsic, φ1 for extrinsic angles, roll for
    /// roll-pitch-yaw) is set to 0, and the other outer angle carries the whole rotation about
    /// the aligned axes.
    pub gimbal_lock: bool,
}

fn rot_axis(axis: usize, angle: f64) -> Rotation3<f64> {
    match axis {
        0 => rot_x(angle),
        1 => rot_y(angle),
        _ => rot_z(angle),
    }
}

/// The rotation matrix of Euler angles `[φ1, φ2, φ3]` listed in the order of `seq`
/// (Siciliano et al. 2009, §2.4).
///
/// ```
/// use arkad::spatial::{euler_to_rotation, rot_y, rot_z, EulerKind, EulerSequence};
///
/// let a = [0.3, -0.5, 1.2];
/// let r = euler_to_rotation(EulerSequence::Zyz, EulerKind::Intrinsic, a);
/// let expected = rot_z(0.3) * rot_y(-0.5) * rot_z(1.2);
/// assert!((r.matrix() - expected.matrix()).amax() < 1e-15);
/// ```
pub fn euler_to_rotation(seq: EulerSequence, kind: EulerKind, angles: [f64; 3]) -> Rotation3<f64> {
    match kind {
        EulerKind::Intrinsic => {
            let [a1, a2, a3] = seq.axes();
            rot_axis(a1, angles[0]) * rot_axis(a2, angles[1]) * rot_axis(a3, angles[2])
        }
        EulerKind::Extrinsic => {
            euler_to_rotation(seq.reversed(), EulerKind::Intrinsic, reverse(angles))
        }
    }
}

/// The Euler angles of a rotation matrix in sequence `seq`: both branches, with gimbal lock
/// detected (see [`EulerSolution`] and [`GIMBAL_LOCK_TOLERANCE`]).
///
/// Generic over the twelve sequences following Shoemake (1994): with `i`, `j` the first two
/// axes of the sequence and `k` the remaining one, the matrix is relabelled `(i, j, k) → (x, y,
/// z)`, which turns the sequence into XYZ (Tait-Bryan) or XYX (proper); the angles are
/// extracted for those two base cases and negated when `(i, j, k)` is an odd permutation (the
/// relabelling is then a reflection, which reverses the sense of every rotation). Extrinsic
/// angles are the intrinsic angles of the reversed sequence, reversed. The first angle is read
/// from the column of the last axis; the third is then fitted to the matrix with the first
/// rotation removed, so that both branches reproduce the matrix to rounding error even near the
/// singularity.
///
/// ```
/// use arkad::spatial::{euler_to_rotation, rotation_to_euler, EulerKind, EulerSequence};
///
/// let (seq, kind) = (EulerSequence::Zyx, EulerKind::Intrinsic);
/// let r = euler_to_rotation(seq, kind, [0.4, 0.2, -2.0]);
/// let sol = rotation_to_euler(seq, kind, &r);
/// assert!(!sol.gimbal_lock);
/// assert!(sol.primary.iter().zip([0.4, 0.2, -2.0]).all(|(a, b)| (a - b).abs() < 1e-12));
/// let r2 = euler_to_rotation(seq, kind, sol.secondary);
/// assert!((r.matrix() - r2.matrix()).amax() < 1e-12);
///
/// // Gimbal lock: pitch of π/2 couples yaw and roll, roll is set to 0.
/// let r = euler_to_rotation(seq, kind, [0.4, std::f64::consts::FRAC_PI_2, 0.3]);
/// let sol = rotation_to_euler(seq, kind, &r);
/// assert!(sol.gimbal_lock);
/// assert_eq!(sol.primary[2], 0.0);
/// assert!((sol.primary[0] - 0.1).abs() < 1e-12);
/// ```
pub fn rotation_to_euler(seq: EulerSequence, kind: EulerKind, r: &Rotation3<f64>) -> EulerSolution {
    if kind == EulerKind::Extrinsic {
        let s = rotation_to_euler(seq.reversed(), EulerKind::Intrinsic, r);
        return EulerSolution {
            primary: reverse(s.primary),
            secondary: reverse(s.secondary),
            gimbal_lock: s.gimbal_lock,
        };
    }
    let [i, j, _] = seq.axes();
    let k = 3 - i - j;
    let odd = (i + 1) % 3 != j;
    let perm = [i, j, k];
    let m = Matrix3::from_fn(|row, col| r[(perm[row], perm[col])]);
    let proper = seq.is_proper();
    let ([a, b, c], lock) = if proper { base_xyx(&m) } else { base_xyz(&m) };
    let sign = if odd { -1.0 } else { 1.0 };
    let first = [a, b, c].map(|x| wrap(sign * x));
    if lock {
        return EulerSolution {
            primary: first,
            secondary: first,
            gimbal_lock: true,
        };
    }
    let mirrored = if proper { -b } else { PI - b };
    let second = [a + PI, mirrored, c + PI].map(|x| wrap(sign * x));
    // The base middle angle is in the primary range; negation keeps it there for Tait-Bryan
    // sequences but moves it to [−π, 0] for odd proper ones, where the branches swap roles.
    let (primary, secondary) = if proper && odd {
        (second, first)
    } else {
        (first, second)
    };
    EulerSolution {
        primary,
        secondary,
        gimbal_lock: false,
    }
}

/// Intrinsic X-Y-Z angles of `m = Rx(a)·Ry(b)·Rz(c)` with `b ∈ [−π/2, π/2]`, and whether
/// `cos b` is below the lock tolerance (then `b = ±π/2` exactly and `c = 0`).
fn base_xyz(m: &Matrix3<f64>) -> ([f64; 3], bool) {
    let cb = m[(0, 0)].hypot(m[(0, 1)]);
    if cb < GIMBAL_LOCK_TOLERANCE {
        let b = FRAC_PI_2.copysign(m[(0, 2)]);
        return ([m[(2, 1)].atan2(m[(1, 1)]), b, 0.0], true);
    }
    let b = m[(0, 2)].atan2(cb);
    let a = (-m[(1, 2)]).atan2(m[(2, 2)]);
    let (sa, ca) = a.sin_cos();
    // Row 1 of Rx(a)ᵀ·m = Ry(b)·Rz(c) is [sin c, cos c, 0].
    let c = (ca * m[(1, 0)] + sa * m[(2, 0)]).atan2(ca * m[(1, 1)] + sa * m[(2, 1)]);
    ([a, b, c], false)
}

/// Intrinsic X-Y-X angles of `m = Rx(a)·Ry(b)·Rx(c)` with `b ∈ [0, π]`, and whether `sin b` is
/// below the lock tolerance (then `b = 0` or `π` exactly and `c = 0`).
fn base_xyx(m: &Matrix3<f64>) -> ([f64; 3], bool) {
    let sb = m[(0, 1)].hypot(m[(0, 2)]);
    if sb < GIMBAL_LOCK_TOLERANCE {
        let b = if m[(0, 0)] > 0.0 { 0.0 } else { PI };
        return ([m[(2, 1)].atan2(m[(1, 1)]), b, 0.0], true);
    }
    let b = sb.atan2(m[(0, 0)]);
    let a = m[(1, 0)].atan2(-m[(2, 0)]);
    let (sa, ca) = a.sin_cos();
    // Row 1 of Rx(a)ᵀ·m = Ry(b)·Rx(c) is [0, cos c, −sin c].
    let c = (-(ca * m[(1, 2)] + sa * m[(2, 2)])).atan2(ca * m[(1, 1)] + sa * m[(2, 1)]);
    ([a, b, c], false)
}

/// Wraps an angle in `[−2π, 2π]` into `(−π, π]` (and turns −0 into +0).
fn wrap(x: f64) -> f64 {
    if x > PI {
        x - 2.0 * PI
    } else if x <= -PI {
        x + 2.0 * PI
    } else {
        x + 0.0
    }
}

fn reverse([a, b, c]: [f64; 3]) -> [f64; 3] {
    [c, b, a]
}

/// The roll-pitch-yaw rotation `Rz(yaw)·Ry(pitch)·Rx(roll)` (fixed axes X, Y, Z: the URDF and
/// ROS convention; Siciliano et al. 2009, eq. 2.24). The same as extrinsic
/// [`EulerSequence::Xyz`] with angles `[roll, pitch, yaw]`.
///
/// ```
/// use arkad::spatial::{rot_x, rot_y, rot_z, rpy_to_rotation};
///
/// let r = rpy_to_rotation(0.1, 0.2, 0.3);
/// let expected = rot_z(0.3) * rot_y(0.2) * rot_x(0.1);
/// assert!((r.matrix() - expected.matrix()).amax() < 1e-15);
/// ```
pub fn rpy_to_rotation(roll: f64, pitch: f64, yaw: f64) -> Rotation3<f64> {
    rot_z(yaw) * rot_y(pitch) * rot_x(roll)
}

/// The roll-pitch-yaw angles of a rotation, listed `[roll, pitch, yaw]`: the primary branch has
/// pitch in `[−π/2, π/2]`. At gimbal lock (|pitch| = π/2) roll is set to 0 and yaw carries the
/// rotation about the aligned roll and yaw axes.
///
/// ```
/// use arkad::spatial::{rotation_to_rpy, rpy_to_rotation};
///
/// let sol = rotation_to_rpy(&rpy_to_rotation(0.1, -0.2, 0.3));
/// assert!(sol.primary.iter().zip([0.1, -0.2, 0.3]).all(|(a, b)| (a - b).abs() < 1e-12));
/// assert!(!sol.gimbal_lock);
/// ```
pub fn rotation_to_rpy(r: &Rotation3<f64>) -> EulerSolution {
    rotation_to_euler(EulerSequence::Xyz, EulerKind::Extrinsic, r)
}
