//! Typed views of the reference JSON files in `tests/data/reference/`.
//!
//! * `pinocchio_<robot>.json` → [`PinocchioRef`] (URDF robots, values from Pinocchio 4.1.0),
//!   robots listed in [`PINOCCHIO_ROBOTS`], loaded with [`load_pinocchio`].
//! * `rtb_<robot>.json` → [`RtbRef`] (classic DH robots, values from Robotics Toolbox for
//!   Python 1.5.0), robots listed in [`RTB_ROBOTS`], loaded with [`load_rtb`].
//!
//! Field names are exactly the JSON keys (hence `M`, `C`, `I`, `Jm`, ...). The meaning of
//! every quantity is in `tests/data/reference/README.md` and in each file's `conventions` map.
//! Matrices are converted from the files' row-major nested lists with [`crate::serde_nested`],
//! so `sample.M[(i, j)]` is the file's `M[i][j]`. Vectors are `DVector<f64>` in joint order.
//!
//! The loaders check the shapes of everything they read (n joints, 6×n Jacobians, 4×4 poses,
//! ...) and panic, naming the file, if the data is inconsistent.

#![allow(non_snake_case)] // field names mirror the JSON keys (M, C, I, Jm, G, B, Tc, ...)

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, Vector3};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer};

use crate::paths::{data_dir, reference_dir};
use crate::serde_nested as sn;

/// Robots with a `pinocchio_<robot>.json` reference file.
pub const PINOCCHIO_ROBOTS: [&str; 4] = ["panda", "ur5", "iiwa", "double_pendulum"];

/// Robots with an `rtb_<robot>.json` reference file.
pub const RTB_ROBOTS: [&str; 4] = ["puma560", "stanford", "panda_mdh", "kr5"];

/// How the sampled states of a reference file were drawn (the file's `sampling` field).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct Sampling {
    /// Seed of the generator (1 for the public files).
    pub seed: u64,
    /// Description of the numpy generator that was used.
    pub rng: String,
    /// How q was drawn (uniform within the joint limits, or [−π, π] without limits).
    pub q: String,
    /// Range of each qd component.
    pub qd: [f64; 2],
    /// Range of each qdd component.
    pub qdd: [f64; 2],
    /// Range of each tau component.
    pub tau: [f64; 2],
}

// ---------------------------------------------------------------------------------------------
// Pinocchio files
// ---------------------------------------------------------------------------------------------

/// Contents of `pinocchio_<robot>.json`: a URDF robot and 20 sampled states with kinematics and
/// dynamics computed by Pinocchio.
#[derive(Debug, Clone, Deserialize)]
pub struct PinocchioRef {
    /// Robot name, e.g. `"panda"`.
    pub robot: String,
    /// URDF path relative to `tests/data/`, e.g. `"robots/urdf/panda.urdf"`; see
    /// [`PinocchioRef::urdf_path`].
    pub urdf: String,
    /// SHA-256 of the URDF file.
    #[serde(default)]
    pub urdf_sha256: String,
    /// Where the URDF came from.
    #[serde(default)]
    pub urdf_origin: String,
    /// Name of the end-effector frame whose pose and Jacobian are stored.
    pub ee_frame: String,
    /// Name of the joint the EE frame is rigidly attached to.
    pub ee_parent_joint: String,
    /// Fixed placement of the EE frame in its parent joint's frame.
    #[serde(deserialize_with = "sn::matrix4")]
    pub ee_frame_in_parent_joint: Matrix4<f64>,
    /// Number of actuated joints n (length of q).
    pub n_joints: usize,
    /// Actuated joints in the order used by q, qd, qdd, tau and by every matrix's columns.
    pub joint_names: Vec<String>,
    /// Actuated joints with their limits, in `joint_names` order.
    pub joints: Vec<PinocchioJoint>,
    /// Joints that were frozen, with the value they were locked at (Panda fingers: 0).
    pub locked_joints: BTreeMap<String, f64>,
    /// Gravity in the world frame, `[0, 0, -9.81]`.
    #[serde(deserialize_with = "sn::vector3")]
    pub gravity: Vector3<f64>,
    /// Generating software.
    #[serde(default)]
    pub source: String,
    /// Definition of every quantity, keyed by field name.
    #[serde(default)]
    pub conventions: BTreeMap<String, String>,
    /// How the samples were drawn.
    #[serde(default)]
    pub sampling: Sampling,
    /// The sampled states (20 in the public files).
    pub samples: Vec<PinocchioSample>,
}

/// One actuated joint of a [`PinocchioRef`].
#[derive(Debug, Clone, Deserialize)]
pub struct PinocchioJoint {
    /// Joint name.
    pub name: String,
    /// Pinocchio joint model, e.g. `"JointModelRZ"`.
    #[serde(default)]
    pub pinocchio_type: String,
    /// Parent joint name (`"universe"` for the first joint).
    pub parent: String,
    /// Lower position limit (the double pendulum's URDF has 0/0, i.e. no limits).
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Effort limit.
    pub effort: f64,
    /// Velocity limit.
    pub velocity: f64,
}

/// One sampled state of a [`PinocchioRef`] with everything computed at it.
///
/// n is the number of joints. Jacobians have linear rows 0–2 and angular rows 3–5, both in
/// world axes (LOCAL_WORLD_ALIGNED).
#[derive(Debug, Clone, Deserialize)]
pub struct PinocchioSample {
    /// Joint positions (n).
    #[serde(deserialize_with = "sn::dvector")]
    pub q: DVector<f64>,
    /// Joint velocities (n).
    #[serde(deserialize_with = "sn::dvector")]
    pub qd: DVector<f64>,
    /// Joint accelerations (n), the input of `rnea`.
    #[serde(deserialize_with = "sn::dvector")]
    pub qdd: DVector<f64>,
    /// Joint torques (n), the input of `aba`.
    #[serde(deserialize_with = "sn::dvector")]
    pub tau: DVector<f64>,
    /// world_T_ee of the EE frame (4×4 homogeneous).
    #[serde(deserialize_with = "sn::matrix4")]
    pub ee_pose: Matrix4<f64>,
    /// world_T_joint (`oMi`) of each joint, in `joint_names` order.
    #[serde(deserialize_with = "sn::matrix4_vec")]
    pub joint_poses: Vec<Matrix4<f64>>,
    /// 6×n geometric Jacobian of the EE frame (LOCAL_WORLD_ALIGNED).
    #[serde(deserialize_with = "sn::dmatrix")]
    pub jacobian: DMatrix<f64>,
    /// 6×n time derivative of `jacobian` at (q, qd).
    #[serde(deserialize_with = "sn::dmatrix")]
    pub jacobian_dot: DMatrix<f64>,
    /// n×n joint-space inertia matrix (CRBA, symmetrised).
    #[serde(deserialize_with = "sn::dmatrix")]
    pub M: DMatrix<f64>,
    /// Inverse dynamics tau(q, qd, qdd) (n).
    #[serde(deserialize_with = "sn::dvector")]
    pub rnea: DVector<f64>,
    /// Gravity torque rnea(q, 0, 0) (n).
    #[serde(deserialize_with = "sn::dvector")]
    pub g: DVector<f64>,
    /// Nonlinear effects C(q, qd)·qd + g(q) (n).
    #[serde(deserialize_with = "sn::dvector")]
    pub h: DVector<f64>,
    /// n×n Coriolis matrix: C·qd = h − g and Ṁ = C + Cᵀ.
    #[serde(deserialize_with = "sn::dmatrix")]
    pub C: DMatrix<f64>,
    /// Forward dynamics M⁻¹(tau − h) (n).
    #[serde(deserialize_with = "sn::dvector")]
    pub aba: DVector<f64>,
    /// Product of the singular values of `jacobian`.
    pub manipulability: f64,
    /// Singular values of `jacobian`, descending (min(6, n) of them).
    #[serde(deserialize_with = "sn::dvector")]
    pub singular_values: DVector<f64>,
}

impl PinocchioRef {
    /// Absolute path of this robot's URDF (`data_dir()/<urdf>`).
    pub fn urdf_path(&self) -> PathBuf {
        data_dir().join(&self.urdf)
    }

    /// Lower joint limits in joint order (as written in the URDF; see
    /// [`crate::random_in_limits`] for how degenerate limits are treated).
    pub fn lower_limits(&self) -> Vec<f64> {
        self.joints.iter().map(|j| j.lower).collect()
    }

    /// Upper joint limits in joint order.
    pub fn upper_limits(&self) -> Vec<f64> {
        self.joints.iter().map(|j| j.upper).collect()
    }

    /// Index of a joint in `joint_names` (= its index in q).
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joint_names.iter().position(|n| n == name)
    }

    fn check_shapes(&self) -> Result<(), String> {
        let n = self.n_joints;
        check(self.joint_names.len() == n, || {
            format!("{} joint_names for n_joints = {n}", self.joint_names.len())
        })?;
        check(self.joints.len() == n, || {
            format!("{} joints for n_joints = {n}", self.joints.len())
        })?;
        for (j, name) in self.joints.iter().zip(&self.joint_names) {
            check(&j.name == name, || {
                format!("joints[..].name {} != joint_names entry {name}", j.name)
            })?;
        }
        for (k, s) in self.samples.iter().enumerate() {
            let ctx = |what: &str, shape: String| format!("sample {k}: {what} has shape {shape}");
            for (what, v) in [
                ("q", &s.q),
                ("qd", &s.qd),
                ("qdd", &s.qdd),
                ("tau", &s.tau),
                ("rnea", &s.rnea),
                ("g", &s.g),
                ("h", &s.h),
                ("aba", &s.aba),
            ] {
                check(v.len() == n, || ctx(what, format!("{}", v.len())))?;
            }
            for (what, m, rows) in [
                ("jacobian", &s.jacobian, 6),
                ("jacobian_dot", &s.jacobian_dot, 6),
                ("M", &s.M, n),
                ("C", &s.C, n),
            ] {
                check(m.shape() == (rows, n), || {
                    ctx(what, format!("{:?}", m.shape()))
                })?;
            }
            check(s.joint_poses.len() == n, || {
                ctx("joint_poses", format!("{}", s.joint_poses.len()))
            })?;
            check(s.singular_values.len() == n.min(6), || {
                ctx("singular_values", format!("{}", s.singular_values.len()))
            })?;
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Robotics Toolbox files
// ---------------------------------------------------------------------------------------------

/// Which Denavit–Hartenberg convention a DH table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DhConvention {
    /// Standard DH: A_j = Rz(θ_j) Tz(d_j) Tx(a_j) Rx(α_j).
    Standard,
    /// Modified (Craig) DH: A_j = Rx(α_j) Tx(a_j) Rz(θ_j) Tz(d_j).
    Modified,
}

/// Joint type of a DH link (`"R"` or `"P"` in the files).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum DhJointType {
    /// Revolute (`"R"`): θ_j = q_j + offset_j.
    #[serde(rename = "R")]
    Revolute,
    /// Prismatic (`"P"`): d_j = q_j + offset_j, θ_j = `theta`.
    #[serde(rename = "P")]
    Prismatic,
}

/// Contents of `rtb_<robot>.json`: a DH robot and 20 sampled states computed by the Robotics
/// Toolbox for Python.
#[derive(Debug, Clone, Deserialize)]
pub struct RtbRef {
    /// Robot name, e.g. `"puma560"`.
    pub robot: String,
    /// The toolbox model, e.g. `"roboticstoolbox.models.DH.Puma560()"`.
    #[serde(default)]
    pub model: String,
    /// Human-readable description.
    pub description: String,
    /// Standard or modified DH.
    pub dh_convention: DhConvention,
    /// Number of joints n.
    pub n_joints: usize,
    /// Gravity in the base frame, `[0, 0, -9.81]`.
    #[serde(deserialize_with = "sn::vector3")]
    pub gravity: Vector3<f64>,
    /// Base transform (fkine = base · A_1 ⋯ A_n · tool).
    #[serde(deserialize_with = "sn::matrix4")]
    pub base: Matrix4<f64>,
    /// Tool transform.
    #[serde(deserialize_with = "sn::matrix4")]
    pub tool: Matrix4<f64>,
    /// One DH row per joint.
    pub links: Vec<RtbLink>,
    /// Whether the dynamic quantities are present in the samples (false for kr5).
    pub has_dynamics: bool,
    /// Generating software.
    #[serde(default)]
    pub source: String,
    /// Definition of every quantity, keyed by field name.
    #[serde(default)]
    pub conventions: BTreeMap<String, String>,
    /// How the samples were drawn.
    #[serde(default)]
    pub sampling: Sampling,
    /// The sampled states (20 in the public files).
    pub samples: Vec<RtbSample>,
    /// Closed-form IK reference (only in `rtb_puma560.json`).
    #[serde(default)]
    pub ikine_a: Option<IkineA>,
}

/// One row of a DH table with its dynamic parameters.
#[derive(Debug, Clone, Deserialize)]
pub struct RtbLink {
    /// Revolute or prismatic.
    pub joint_type: DhJointType,
    /// Link length a (m).
    pub a: f64,
    /// Link twist α (rad).
    pub alpha: f64,
    /// Link offset d (m); for a prismatic joint, d_j = q_j + offset_j instead.
    pub d: f64,
    /// Joint angle θ (rad); for a revolute joint, θ_j = q_j + offset_j instead.
    pub theta: f64,
    /// Joint coordinate offset.
    pub offset: f64,
    /// Joint limits `[lower, upper]`; `null` in a file is read as `[-inf, inf]`.
    #[serde(deserialize_with = "qlim_or_unbounded")]
    pub qlim: [f64; 2],
    /// Whether the joint direction is flipped (false for all public robots).
    pub flip: bool,
    /// Link mass (kg).
    pub m: f64,
    /// Centre of mass in the link frame (m).
    #[serde(deserialize_with = "sn::vector3")]
    pub r: Vector3<f64>,
    /// Inertia about the COM in link-frame axes (kg·m²).
    #[serde(deserialize_with = "sn::matrix3")]
    pub I: Matrix3<f64>,
    /// Motor inertia (motor side).
    pub Jm: f64,
    /// Gear ratio.
    pub G: f64,
    /// Viscous friction (motor side).
    pub B: f64,
    /// Coulomb friction `[for qd > 0, for qd < 0]` (motor side).
    pub Tc: [f64; 2],
}

/// One sampled state of an [`RtbRef`].
///
/// The dynamic fields are `None` when the file has no dynamics (`has_dynamics == false`,
/// i.e. kr5) and `Some` otherwise.
#[derive(Debug, Clone, Deserialize)]
pub struct RtbSample {
    /// Joint positions (n).
    #[serde(deserialize_with = "sn::dvector")]
    pub q: DVector<f64>,
    /// Joint velocities (n).
    #[serde(deserialize_with = "sn::dvector")]
    pub qd: DVector<f64>,
    /// Joint accelerations (n).
    #[serde(deserialize_with = "sn::dvector")]
    pub qdd: DVector<f64>,
    /// Joint torques (n), the input of `accel`.
    #[serde(deserialize_with = "sn::dvector")]
    pub tau: DVector<f64>,
    /// base_T_tool (4×4 homogeneous).
    #[serde(deserialize_with = "sn::matrix4")]
    pub fkine: Matrix4<f64>,
    /// 6×n geometric Jacobian in the base frame at the tool origin, linear rows first.
    #[serde(deserialize_with = "sn::dmatrix")]
    pub jacob0: DMatrix<f64>,
    /// Yoshikawa manipulability sqrt(det(J Jᵀ)).
    pub manipulability: f64,
    /// n×n inertia including reflected motor inertia diag(G²·Jm).
    #[serde(default, deserialize_with = "sn::opt_dmatrix")]
    pub M: Option<DMatrix<f64>>,
    /// n×n rigid-body inertia (Jm = 0).
    #[serde(default, deserialize_with = "sn::opt_dmatrix")]
    pub M_rigid: Option<DMatrix<f64>>,
    /// rigid-body torque + G²·Jm·qdd − friction(qd).
    #[serde(default, deserialize_with = "sn::opt_dvector")]
    pub rne: Option<DVector<f64>>,
    /// Rigid-body inverse dynamics (Jm = B = Tc = 0).
    #[serde(default, deserialize_with = "sn::opt_dvector")]
    pub rne_rigid: Option<DVector<f64>>,
    /// Gravity torque rne(q, 0, 0).
    #[serde(default, deserialize_with = "sn::opt_dvector")]
    pub gravload: Option<DVector<f64>>,
    /// n×n Coriolis matrix (friction-free): coriolis·qd = velocity torque.
    #[serde(default, deserialize_with = "sn::opt_dmatrix")]
    pub coriolis: Option<DMatrix<f64>>,
    /// friction(qd) = −(G²·B·qd + |G|·c), the torque exerted on the joint.
    #[serde(default, deserialize_with = "sn::opt_dvector")]
    pub friction: Option<DVector<f64>>,
    /// M⁻¹(tau − rne(q, qd, 0)), with motor inertia and friction.
    #[serde(default, deserialize_with = "sn::opt_dvector")]
    pub accel: Option<DVector<f64>>,
    /// M_rigid⁻¹(tau − rne_rigid(q, qd, 0)).
    #[serde(default, deserialize_with = "sn::opt_dvector")]
    pub accel_rigid: Option<DVector<f64>>,
}

/// Closed-form inverse-kinematics reference (`ikine_a` of `rtb_puma560.json`).
#[derive(Debug, Clone, Deserialize)]
pub struct IkineA {
    /// Description of the method and its configuration letters (l/r, u/d, n/f).
    pub method: String,
    /// The target poses (3 in the public file).
    pub poses: Vec<IkinePose>,
}

/// One IK target with all its closed-form solutions.
#[derive(Debug, Clone, Deserialize)]
pub struct IkinePose {
    /// The configuration whose fkine gave `pose` (may differ from the solutions modulo 2π).
    #[serde(deserialize_with = "sn::dvector")]
    pub q_generating: DVector<f64>,
    /// The target pose (4×4 homogeneous).
    #[serde(deserialize_with = "sn::matrix4")]
    pub pose: Matrix4<f64>,
    /// The 8 solutions, one per configuration.
    pub solutions: Vec<IkineSolution>,
}

/// One closed-form IK solution.
#[derive(Debug, Clone, Deserialize)]
pub struct IkineSolution {
    /// Configuration letters, e.g. `"lun"` (left arm, elbow up, wrist not flipped).
    pub config: String,
    /// Whether the toolbox reported success.
    pub success: bool,
    /// Joint solution, wrapped to [−π, π) and not limit-checked.
    #[serde(deserialize_with = "sn::dvector")]
    pub q: DVector<f64>,
    /// Squared pose residual reported with the solution.
    pub residual: f64,
    /// Whether `q` is within the joint limits.
    pub within_qlim: bool,
}

fn qlim_or_unbounded<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    Ok(Option::<[f64; 2]>::deserialize(d)?.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]))
}

impl RtbRef {
    /// Lower joint limits (`qlim[0]` of each link).
    pub fn qlim_lower(&self) -> Vec<f64> {
        self.links.iter().map(|l| l.qlim[0]).collect()
    }

    /// Upper joint limits (`qlim[1]` of each link).
    pub fn qlim_upper(&self) -> Vec<f64> {
        self.links.iter().map(|l| l.qlim[1]).collect()
    }

    fn check_shapes(&self) -> Result<(), String> {
        let n = self.n_joints;
        check(self.links.len() == n, || {
            format!("{} links for n_joints = {n}", self.links.len())
        })?;
        for (k, s) in self.samples.iter().enumerate() {
            let ctx = |what: &str, shape: String| format!("sample {k}: {what} has shape {shape}");
            for (what, v) in [("q", &s.q), ("qd", &s.qd), ("qdd", &s.qdd), ("tau", &s.tau)] {
                check(v.len() == n, || ctx(what, format!("{}", v.len())))?;
            }
            check(s.jacob0.shape() == (6, n), || {
                ctx("jacob0", format!("{:?}", s.jacob0.shape()))
            })?;
            let vectors = [
                ("rne", &s.rne),
                ("rne_rigid", &s.rne_rigid),
                ("gravload", &s.gravload),
                ("friction", &s.friction),
                ("accel", &s.accel),
                ("accel_rigid", &s.accel_rigid),
            ];
            let matrices = [
                ("M", &s.M),
                ("M_rigid", &s.M_rigid),
                ("coriolis", &s.coriolis),
            ];
            for (what, v) in vectors {
                check(v.is_some() == self.has_dynamics, || {
                    format!(
                        "sample {k}: {what} presence != has_dynamics ({})",
                        self.has_dynamics
                    )
                })?;
                if let Some(v) = v {
                    check(v.len() == n, || ctx(what, format!("{}", v.len())))?;
                }
            }
            for (what, m) in matrices {
                check(m.is_some() == self.has_dynamics, || {
                    format!(
                        "sample {k}: {what} presence != has_dynamics ({})",
                        self.has_dynamics
                    )
                })?;
                if let Some(m) = m {
                    check(m.shape() == (n, n), || {
                        ctx(what, format!("{:?}", m.shape()))
                    })?;
                }
            }
        }
        if let Some(ik) = &self.ikine_a {
            for (p, pose) in ik.poses.iter().enumerate() {
                check(pose.q_generating.len() == n, || {
                    format!("ikine_a pose {p}: q_generating length")
                })?;
                for (s, sol) in pose.solutions.iter().enumerate() {
                    check(sol.q.len() == n, || {
                        format!("ikine_a pose {p} solution {s}: q length")
                    })?;
                }
            }
        }
        Ok(())
    }
}

// ---------------------------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------------------------

fn check(ok: bool, msg: impl FnOnce() -> String) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(msg())
    }
}

#[track_caller]
fn read_json<T: DeserializeOwned>(path: &Path) -> T {
    let text = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) => panic!(
            "cannot read reference file {}: {e}\n(the test data directory is {})",
            path.display(),
            data_dir().display()
        ),
    };
    match serde_json::from_str(&text) {
        Ok(value) => value,
        Err(e) => panic!("cannot parse reference file {}: {e}", path.display()),
    }
}

/// Path of `pinocchio_<robot>.json` in [`reference_dir`] (not checked for existence).
pub fn pinocchio_path(robot: &str) -> PathBuf {
    reference_dir().join(format!("pinocchio_{robot}.json"))
}

/// Path of `rtb_<robot>.json` in [`reference_dir`] (not checked for existence).
pub fn rtb_path(robot: &str) -> PathBuf {
    reference_dir().join(format!("rtb_{robot}.json"))
}

/// Loads a Pinocchio reference file from an explicit path.
///
/// # Panics
/// If the file cannot be read or parsed, or its shapes are inconsistent; the message names
/// the path.
#[track_caller]
pub fn load_pinocchio_file(path: &Path) -> PinocchioRef {
    let r: PinocchioRef = read_json(path);
    if let Err(e) = r.check_shapes() {
        panic!("inconsistent reference file {}: {e}", path.display());
    }
    r
}

/// Loads an RTB reference file from an explicit path.
///
/// # Panics
/// If the file cannot be read or parsed, or its shapes are inconsistent; the message names
/// the path.
#[track_caller]
pub fn load_rtb_file(path: &Path) -> RtbRef {
    let r: RtbRef = read_json(path);
    if let Err(e) = r.check_shapes() {
        panic!("inconsistent reference file {}: {e}", path.display());
    }
    r
}

/// Loads `pinocchio_<robot>.json` (one of [`PINOCCHIO_ROBOTS`]) from [`reference_dir`].
///
/// # Panics
/// If the file is missing, unparsable or inconsistent; the message names the path.
#[track_caller]
pub fn load_pinocchio(robot: &str) -> PinocchioRef {
    load_pinocchio_file(&pinocchio_path(robot))
}

/// Loads `rtb_<robot>.json` (one of [`RTB_ROBOTS`]) from [`reference_dir`].
///
/// # Panics
/// If the file is missing, unparsable or inconsistent; the message names the path.
#[track_caller]
pub fn load_rtb(robot: &str) -> RtbRef {
    load_rtb_file(&rtb_path(robot))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::{assert_matrix_close, max_abs_diff};

    fn assert_homogeneous(what: &str, t: &Matrix4<f64>) {
        assert_eq!(
            t.fixed_view::<1, 4>(3, 0).transpose(),
            nalgebra::Vector4::new(0.0, 0.0, 0.0, 1.0),
            "{what}: last row is not [0 0 0 1]:{t}"
        );
        let r = t.fixed_view::<3, 3>(0, 0);
        let err = max_abs_diff(&(r * r.transpose()), &Matrix3::identity());
        assert!(
            err < 1e-9,
            "{what}: rotation block not orthonormal ({err:e}):{t}"
        );
        assert!(
            (r.determinant() - 1.0).abs() < 1e-9,
            "{what}: det(R) != 1:{t}"
        );
    }

    #[test]
    fn every_pinocchio_file_loads_with_consistent_shapes() {
        for robot in PINOCCHIO_ROBOTS {
            let r = load_pinocchio(robot);
            let n = r.n_joints;
            assert_eq!(r.robot, robot);
            assert_eq!(r.joint_names.len(), n, "{robot}");
            assert_eq!(r.joints.len(), n, "{robot}");
            assert_eq!(r.samples.len(), 20, "{robot}");
            assert_eq!(r.gravity, Vector3::new(0.0, 0.0, -9.81), "{robot}");
            assert!(
                r.urdf_path().is_file(),
                "{robot}: {}",
                r.urdf_path().display()
            );
            assert!(r.joint_index(&r.ee_parent_joint).is_some(), "{robot}");
            assert_eq!(r.sampling.seed, 1);
            assert_homogeneous(
                &format!("{robot} ee_frame_in_parent_joint"),
                &r.ee_frame_in_parent_joint,
            );
            for (k, s) in r.samples.iter().enumerate() {
                let w = |f: &str| format!("{robot} sample {k} {f}");
                for v in [&s.q, &s.qd, &s.qdd, &s.tau, &s.rnea, &s.g, &s.h, &s.aba] {
                    assert_eq!(v.len(), n, "{}", w("vector"));
                }
                assert_eq!(s.jacobian.shape(), (6, n), "{}", w("jacobian"));
                assert_eq!(s.jacobian_dot.shape(), (6, n), "{}", w("jacobian_dot"));
                assert_eq!(s.M.shape(), (n, n), "{}", w("M"));
                assert_eq!(s.C.shape(), (n, n), "{}", w("C"));
                assert_eq!(s.joint_poses.len(), n, "{}", w("joint_poses"));
                assert_eq!(
                    s.singular_values.len(),
                    n.min(6),
                    "{}",
                    w("singular_values")
                );
                assert_homogeneous(&w("ee_pose"), &s.ee_pose);
                for (j, t) in s.joint_poses.iter().enumerate() {
                    assert_homogeneous(&w(&format!("joint_poses[{j}]")), t);
                }
                // M symmetric (it was symmetrised before writing).
                assert_eq!(
                    max_abs_diff(&s.M, &s.M.transpose()),
                    0.0,
                    "{}",
                    w("M symmetric")
                );
                // All q within limits, except the double pendulum whose URDF limits are 0/0.
                for (jt, &qj) in r.joints.iter().zip(s.q.iter()) {
                    if jt.lower < jt.upper {
                        assert!(jt.lower <= qj && qj <= jt.upper, "{}", w("q in limits"));
                    }
                }
            }
        }
    }

    #[test]
    fn pinocchio_rnea_equals_m_qdd_plus_h_on_first_sample() {
        for robot in PINOCCHIO_ROBOTS {
            let r = load_pinocchio(robot);
            let s = &r.samples[0];
            assert_matrix_close(
                &format!("{robot}: rnea vs M*qdd + h"),
                &s.rnea,
                &(&s.M * &s.qdd + &s.h),
                1e-9,
            );
            // A transposed M (or C) would break these too, since C is not symmetric.
            assert_matrix_close(
                &format!("{robot}: h vs C*qd + g"),
                &s.h,
                &(&s.C * &s.qd + &s.g),
                1e-9,
            );
            assert_matrix_close(
                &format!("{robot}: M*aba + h vs tau"),
                &(&s.M * &s.aba + &s.h),
                &s.tau,
                1e-9,
            );
        }
    }

    #[test]
    #[allow(clippy::approx_constant)] // exact values copied from the files
    fn pinocchio_known_entries_are_row_major() {
        // Values copied from pinocchio_panda.json, samples[0] (M[i][j] = row i, column j).
        let r = load_pinocchio("panda");
        let s = &r.samples[0];
        // ee_pose[0] = [0.0477..., 0.9770..., -0.2078..., 0.2540...], so the translation is
        // column 3 and entry [1][0] is row 1.
        assert_eq!(s.ee_pose[(0, 0)], 0.04772899047079926);
        assert_eq!(s.ee_pose[(0, 1)], 0.977005761695749);
        assert_eq!(s.ee_pose[(1, 0)], -0.2691178230960605);
        assert_eq!(s.ee_pose[(0, 3)], 0.25408437941854073);
        assert_eq!(s.ee_pose[(1, 3)], -0.7575938127617103);
        assert_eq!(s.ee_pose[(2, 3)], 0.4514864748486874);
        // The EE origin's y coordinate equals minus the x-velocity of joint 1 (z axis through
        // the origin): J[0][0] = -p_y.
        assert_eq!(s.jacobian[(0, 0)], -s.ee_pose[(1, 3)]);
        // Non-square jacobian: [0][1] and [5][6].
        assert_eq!(s.jacobian[(0, 1)], -0.106087731511821);
        assert_eq!(s.jacobian[(5, 6)], 0.25396768111562235);
        // C is not symmetric: [0][1] vs [1][0].
        assert_eq!(s.C[(0, 1)], -0.4545119651432985);
        assert_eq!(s.C[(1, 0)], -0.19319008366672008);
        // EE placement of the Panda TCP: Rz(-45°) and 0.2104 m along z.
        assert_eq!(r.ee_frame_in_parent_joint[(2, 3)], 0.2104);
        assert_eq!(r.ee_frame_in_parent_joint[(0, 1)], 0.7071067811865476);
        assert_eq!(r.ee_frame_in_parent_joint[(1, 0)], -0.7071067811865476);
        assert_eq!(r.locked_joints.len(), 2);
        assert_eq!(r.locked_joints["panda_finger_joint1"], 0.0);
        assert_eq!(r.joints[3].upper, -0.0698);
    }

    #[test]
    fn every_rtb_file_loads_with_consistent_shapes() {
        for robot in RTB_ROBOTS {
            let r = load_rtb(robot);
            let n = r.n_joints;
            assert_eq!(r.robot, robot);
            assert_eq!(r.links.len(), n, "{robot}");
            assert_eq!(r.samples.len(), 20, "{robot}");
            assert_eq!(r.gravity, Vector3::new(0.0, 0.0, -9.81), "{robot}");
            assert_eq!(r.has_dynamics, robot != "kr5", "{robot}");
            assert_eq!(r.ikine_a.is_some(), robot == "puma560", "{robot}");
            let expected_dh = if robot == "panda_mdh" {
                DhConvention::Modified
            } else {
                DhConvention::Standard
            };
            assert_eq!(r.dh_convention, expected_dh, "{robot}");
            assert_homogeneous(&format!("{robot} base"), &r.base);
            assert_homogeneous(&format!("{robot} tool"), &r.tool);
            for (k, s) in r.samples.iter().enumerate() {
                let w = |f: &str| format!("{robot} sample {k} {f}");
                for v in [&s.q, &s.qd, &s.qdd, &s.tau] {
                    assert_eq!(v.len(), n, "{}", w("vector"));
                }
                assert_eq!(s.jacob0.shape(), (6, n), "{}", w("jacob0"));
                assert_homogeneous(&w("fkine"), &s.fkine);
                for (l, &qj) in r.links.iter().zip(s.q.iter()) {
                    assert!(l.qlim[0] <= qj && qj <= l.qlim[1], "{}", w("q in qlim"));
                }
                let dyn_fields = [
                    s.M.is_some(),
                    s.M_rigid.is_some(),
                    s.rne.is_some(),
                    s.rne_rigid.is_some(),
                    s.gravload.is_some(),
                    s.coriolis.is_some(),
                    s.friction.is_some(),
                    s.accel.is_some(),
                    s.accel_rigid.is_some(),
                ];
                assert!(
                    dyn_fields.iter().all(|&p| p == r.has_dynamics),
                    "{}",
                    w("dynamics")
                );
                if r.has_dynamics {
                    assert_eq!(s.M.as_ref().unwrap().shape(), (n, n));
                    assert_eq!(s.M_rigid.as_ref().unwrap().shape(), (n, n));
                    assert_eq!(s.coriolis.as_ref().unwrap().shape(), (n, n));
                    for v in [
                        &s.rne,
                        &s.rne_rigid,
                        &s.gravload,
                        &s.friction,
                        &s.accel,
                        &s.accel_rigid,
                    ] {
                        assert_eq!(v.as_ref().unwrap().len(), n, "{}", w("dyn vector"));
                    }
                }
            }
        }
    }

    #[test]
    fn rtb_dynamics_identities_on_first_sample() {
        for robot in RTB_ROBOTS.into_iter().filter(|&r| r != "kr5") {
            let r = load_rtb(robot);
            let s = &r.samples[0];
            let (m, m_rigid, c, g) = (
                s.M.as_ref().unwrap(),
                s.M_rigid.as_ref().unwrap(),
                s.coriolis.as_ref().unwrap(),
                s.gravload.as_ref().unwrap(),
            );
            let rigid = m_rigid * &s.qdd + c * &s.qd + g;
            crate::assert_matrix_close_rel(
                &format!("{robot}: rne_rigid"),
                s.rne_rigid.as_ref().unwrap(),
                &rigid,
                1e-9,
            );
            let full = m * &s.qdd + c * &s.qd + g - s.friction.as_ref().unwrap();
            crate::assert_matrix_close_rel(
                &format!("{robot}: rne"),
                s.rne.as_ref().unwrap(),
                &full,
                1e-9,
            );
        }
    }

    #[test]
    #[allow(clippy::approx_constant)] // exact values copied from the files
    fn rtb_known_entries_are_row_major() {
        let r = load_rtb("puma560");
        let s = &r.samples[0];
        // fkine[0] = [0.98..., 0.042..., -0.18..., 0.0959...]; fkine[1][0] = 0.1743...
        assert_eq!(s.fkine[(0, 1)], 0.04204613306408023);
        assert_eq!(s.fkine[(1, 0)], 0.17430088074759836);
        assert_eq!(s.fkine[(0, 3)], 0.0959202349780586);
        assert_eq!(s.fkine[(2, 3)], 0.7788415248937383);
        assert_eq!(s.jacob0[(0, 1)], 0.009227540935498685);
        assert_eq!(s.jacob0[(1, 0)], 0.09592023497805864);
        // Joint 1 axis is the base z axis, so J[0][0] = -p_y and J[1][0] = p_x.
        assert_eq!(s.jacob0[(0, 0)], -s.fkine[(1, 3)]);
        assert!((s.jacob0[(1, 0)] - s.fkine[(0, 3)]).abs() < 1e-15);
        assert_eq!(r.links[0].d, 0.6718299999999999);
        assert_eq!(r.links[0].G, -62.6111);
        assert_eq!(r.links[0].Tc, [0.395, -0.435]);
        assert_eq!(r.links[0].joint_type, DhJointType::Revolute);

        let stanford = load_rtb("stanford");
        assert_eq!(stanford.links[2].joint_type, DhJointType::Prismatic);
        assert_eq!(stanford.links[2].theta, -std::f64::consts::FRAC_PI_2);

        // 0.10300000000000001 != 0.103: checks exact float parsing (serde_json float_roundtrip).
        let panda = load_rtb("panda_mdh");
        assert_eq!(panda.tool[(2, 3)], 0.10300000000000001);
        assert_eq!(panda.tool[(0, 1)], 0.7071067811865475);
        assert_eq!(panda.tool[(1, 0)], -0.7071067811865475);
    }

    #[test]
    fn puma_ikine_a_structure() {
        let r = load_rtb("puma560");
        let ik = r.ikine_a.as_ref().unwrap();
        assert!(!ik.method.is_empty());
        assert_eq!(ik.poses.len(), 3);
        let configs = ["lun", "luf", "ldn", "ldf", "run", "ruf", "rdn", "rdf"];
        for p in &ik.poses {
            assert_eq!(p.q_generating.len(), 6);
            assert_homogeneous("ikine_a pose", &p.pose);
            assert_eq!(p.solutions.len(), 8);
            let got: Vec<&str> = p.solutions.iter().map(|s| s.config.as_str()).collect();
            assert_eq!(got, configs);
            for s in &p.solutions {
                assert!(s.success);
                assert_eq!(s.q.len(), 6);
                assert!(s.residual < 1e-20);
                assert!(s
                    .q
                    .iter()
                    .all(|&x| (-std::f64::consts::PI..=std::f64::consts::PI).contains(&x)));
            }
        }
        let p0 = &ik.poses[0];
        assert_eq!(p0.pose[(0, 3)], 0.5963031485746156);
        assert_eq!(p0.pose[(1, 3)], -0.15005000000000002);
        assert_eq!(p0.pose[(2, 0)], -1.0);
        assert_eq!(p0.pose[(0, 2)], 1.0);
        assert_eq!(p0.solutions[0].q[0], 2.648561209203047);
        assert!(p0.solutions[0].within_qlim);
        assert!(!p0.solutions[2].within_qlim);
    }

    #[test]
    #[should_panic(expected = "pinocchio_no_such_robot.json")]
    fn missing_pinocchio_file_names_the_path() {
        load_pinocchio("no_such_robot");
    }

    #[test]
    #[should_panic(expected = "rtb_no_such_robot.json")]
    fn missing_rtb_file_names_the_path() {
        load_rtb("no_such_robot");
    }

    #[test]
    fn null_qlim_is_unbounded() {
        #[derive(Deserialize)]
        struct Q {
            #[serde(deserialize_with = "qlim_or_unbounded")]
            qlim: [f64; 2],
        }
        let q: Q = serde_json::from_str(r#"{"qlim": null}"#).unwrap();
        assert_eq!(q.qlim, [f64::NEG_INFINITY, f64::INFINITY]);
        let q: Q = serde_json::from_str(r#"{"qlim": [-1, 2]}"#).unwrap();
        assert_eq!(q.qlim, [-1.0, 2.0]);
    }
}
