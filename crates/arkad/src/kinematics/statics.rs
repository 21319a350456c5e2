//! Statics: the kineto-static duality between end-effector wrenches and joint torques
//! (Siciliano et al. 2009, §3.8, eq. 3.111).
//!
//! A wrench `γ = [f; μ]` that the end effector (or any frame) *exerts on the environment*,
//! expressed in world axes at the frame origin, is balanced by the joint torques (forces for
//! prismatic joints)
//!
//! ```text
//! τ = Jᵀ·γ
//! ```
//!
//! with J the world-aligned geometric Jacobian of that frame: by virtual work, `τᵀ·δq = γᵀ·δx`.
//! These are the torques the joints must supply to hold the wrench in static equilibrium
//! (gravity aside). The wrench the environment exerts on the robot is −γ. Conversely, a
//! measured τ implies the least-squares wrench `γ = (Jᵀ)†·τ` (the minimum-norm one when
//! n < 6, the best fit when the torques are not all explained by a wrench).

use nalgebra::{DVector, Matrix6xX, Vector6};

use super::jacobian::{compute_ee_jacobian, frame_jacobian_into_scratch, ReferenceFrame};
use super::overflow::check_result;
use super::task_space::{TaskSpace, RANK_TOLERANCE};
use crate::error::{check_finite, check_len, Result};
use crate::model::{Data, Model};

/// `τ = Jᵀ·γ` into `out` for the wrench `γ = [f; μ]` (N, N·m) and a world-aligned Jacobian.
pub fn joint_torques(
    j: &Matrix6xX<f64>,
    wrench: &Vector6<f64>,
    out: &mut DVector<f64>,
) -> Result<()> {
    torques_of_wrench(None, j, wrench, out, &[("wrench", wrench.as_slice())])
}

/// [`joint_torques`], with the inputs an overflow of `τ` is blamed on (the one of largest
/// magnitude is named).
fn torques_of_wrench(
    model: Option<&Model>,
    j: &Matrix6xX<f64>,
    wrench: &Vector6<f64>,
    out: &mut DVector<f64>,
    inputs: &[(&str, &[f64])],
) -> Result<()> {
    check_len("joint torques", out.len(), j.ncols())?;
    check_finite("wrench", wrench.as_slice())?;
    out.gemv_tr(1.0, j, wrench, 0.0);
    check_result(model, "joint torque", out.iter().copied(), inputs)
}

/// The joint torques that hold the wrench the end effector exerts on the environment, expressed
/// in world axes at the end-effector origin, at configuration `q` (module docs). Runs forward
/// kinematics.
///
/// ```
/// use arkad::kinematics::ee_joint_torques;
/// use arkad::model::robots::builtin;
/// use nalgebra::{DVector, Vector6};
///
/// // The planar 2R arm stretched along x pushing with 1 N along y: τ = [2, 1] N·m.
/// let model = builtin("planar2r").unwrap();
/// let mut data = model.data();
/// let mut tau = DVector::zeros(2);
/// ee_joint_torques(&model, &mut data, &[0.0, 0.0], &Vector6::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0), &mut tau).unwrap();
/// assert!((tau - DVector::from_vec(vec![2.0, 1.0])).amax() < 1e-15);
/// ```
pub fn ee_joint_torques(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    wrench: &Vector6<f64>,
    out: &mut DVector<f64>,
) -> Result<()> {
    compute_ee_jacobian(model, data, q)?;
    let inputs: [(&str, &[f64]); 2] = [("q", q), ("wrench", wrench.as_slice())];
    torques_of_wrench(Some(model), &data.jacobian.ee, wrench, out, &inputs)
}

/// The joint torques for a wrench exerted at frame `frame` (world axes at its origin); needs
/// [`forward_kinematics`](super::forward_kinematics); uses `data.jacobian.scratch`.
pub fn frame_joint_torques(
    model: &Model,
    data: &mut Data,
    frame: usize,
    wrench: &Vector6<f64>,
    out: &mut DVector<f64>,
) -> Result<()> {
    frame_jacobian_into_scratch(model, data, frame, ReferenceFrame::LocalWorldAligned)?;
    let inputs: [(&str, &[f64]); 2] = [("q", &data.joint_values), ("wrench", wrench.as_slice())];
    torques_of_wrench(Some(model), &data.jacobian.scratch, wrench, out, &inputs)
}

/// The least-squares wrench a torque vector implies, and how well it explains it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct WrenchEstimate {
    /// `γ = (Jᵀ)†·τ`, world axes at the end-effector origin (zero outside the task rows).
    pub wrench: Vector6<f64>,
    /// `‖Jᵀ·γ − τ‖`: the torque no end-effector wrench explains.
    pub residual: f64,
    /// Rank of the task Jacobian; below the task dimension, the wrench components along the
    /// lost directions are not observable and are returned as zero.
    pub rank: usize,
}

/// The minimum-norm least-squares end-effector wrench `(J_taskᵀ)†·τ` for measured joint
/// torques `tau` at `q`, over the rows `task` of the Jacobian. Runs forward kinematics; uses
/// `data.jacobian`; allocates nothing.
pub fn wrench_from_torques(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    tau: &DVector<f64>,
    task: TaskSpace,
) -> Result<WrenchEstimate> {
    check_len("tau", tau.len(), model.nq())?;
    check_finite("tau", tau.as_slice())?;
    compute_ee_jacobian(model, data, q)?;
    let svd = &mut data.jacobian.svd;
    svd.compute(&data.jacobian.ee, task)?;
    let inputs: [(&str, &[f64]); 2] = [("q", q), ("tau", tau.as_slice())];
    // NaN singular values (an overflow inside the SVD) would read as rank 0.
    check_result(
        Some(model),
        "singular value decomposition",
        svd.singular_values().iter().copied(),
        &inputs[..1],
    )?;
    let wrench = svd.solve_transposed(tau, RANK_TOLERANCE);
    let mut residual = 0.0;
    for (k, &t) in tau.iter().enumerate() {
        residual += (data.jacobian.ee.column(k).dot(&wrench) - t).powi(2);
    }
    check_result(
        Some(model),
        "least-squares wrench",
        wrench.iter().copied().chain([residual]),
        &inputs,
    )?;
    Ok(WrenchEstimate {
        wrench,
        residual: residual.sqrt(),
        rank: svd.rank(RANK_TOLERANCE),
    })
}
