//! Manipulability: Yoshikawa's measure, the condition number, and the velocity and force
//! ellipsoids (Yoshikawa, "Manipulability of robotic mechanisms", IJRR 4(2), 1985; Siciliano
//! et al. 2009, §3.9).
//!
//! With `J_task = U·Σ·Vᵀ`:
//!
//! - measure `w = sqrt(det(J·Jᵀ)) = σ1·σ2⋯σm` (n ≥ m), and `σ1⋯σn = sqrt(det(Jᵀ·J))` for n < m;
//! - condition number `κ = σ_max/σ_min`, isotropy index `1/κ ∈ [0, 1]`;
//! - velocity ellipsoid `vᵀ(J·Jᵀ)⁻¹v = 1`, the image of the unit sphere ‖q̇‖ = 1: principal
//!   axes `u_k`, radii `σ_k` (eq. 3.105);
//! - force ellipsoid `γᵀ(J·Jᵀ)γ = 1`, the wrenches balanced by ‖τ‖ = 1: the same axes, radii
//!   `1/σ_k` (eq. 3.107; infinite along a lost direction, where the structure bears any
//!   force).
//!
//! Linear and angular velocities have different units, so the translational (`J_P`) and
//! rotational (`J_O`) ellipsoids are computed from their own 3 × n blocks, not read off the
//! 6-D ellipsoid. [`PlaneEllipse`] gives the translational ellipses in the coordinate planes.

use nalgebra::{Matrix2, Matrix3, Matrix6xX, SymmetricEigen, Vector2, Vector3, Vector6};

use super::jacobian::compute_ee_jacobian;
use super::overflow::check_result;
use super::task_space::{TaskSpace, TaskSvd};
use crate::error::{Error, Result};
use crate::model::{Data, Model};

/// Yoshikawa's measure from a decomposition: the product of its `min(m, n)` singular values.
pub fn manipulability(svd: &TaskSvd) -> f64 {
    svd.singular_values().iter().product()
}

/// `σ_max/σ_min` over the `min(m, n)` singular values (infinite when σ_min = 0).
pub fn condition_number(svd: &TaskSvd) -> f64 {
    let s = svd.singular_values();
    match (s.first(), s.last()) {
        (Some(&hi), Some(&lo)) if lo > 0.0 => hi / lo,
        _ => f64::INFINITY,
    }
}

/// The isotropy index `σ_min/σ_max ∈ [0, 1]` (1 for an isotropic configuration, 0 at a
/// singularity).
pub fn isotropy(svd: &TaskSvd) -> f64 {
    let s = svd.singular_values();
    match (s.first(), s.last()) {
        (Some(&hi), Some(&lo)) if hi > 0.0 => lo / hi,
        _ => 0.0,
    }
}

/// Forward kinematics, the end-effector Jacobian and Yoshikawa's measure of its rows `task`
/// at `q`. Allocates nothing.
///
/// ```
/// use arkad::kinematics::{ee_manipulability, TaskSpace};
/// use arkad::model::robots::builtin;
///
/// let model = builtin("planar2r").unwrap();
/// let mut data = model.data();
/// // w = a1·a2·|sin q2| for the planar 2R arm (Siciliano et al. 2009, eq. 3.109).
/// let w = ee_manipulability(&model, &mut data, &[0.2, 0.5], TaskSpace::from_rows([true, true, false, false, false, false]).unwrap()).unwrap();
/// assert!((w - 0.5f64.sin()).abs() < 1e-14);
/// ```
pub fn ee_manipulability(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    task: TaskSpace,
) -> Result<f64> {
    compute_ee_jacobian(model, data, q)?;
    data.jacobian.svd.compute(&data.jacobian.ee, task)?;
    let w = manipulability(&data.jacobian.svd);
    check_result(Some(model), "manipulability", [w], &[("q", q)])?;
    Ok(w)
}

/// A 3-D ellipsoid: unit principal axes (the columns of `axes`) and radii.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Ellipsoid {
    /// Principal axes as columns, in the order of `radii`.
    pub axes: Matrix3<f64>,
    /// Radii (semi-axis lengths); `f64::INFINITY` where a force ellipsoid is unbounded.
    pub radii: Vector3<f64>,
}

/// The velocity ellipsoid of a 3 × n block and its dual force ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct EllipsoidPair {
    /// Radii σ_k, descending (m/s or rad/s per unit ‖q̇‖).
    pub velocity: Ellipsoid,
    /// The same axes with radii 1/σ_k (N or N·m per unit ‖τ‖).
    pub force: Ellipsoid,
}

/// The ellipsoids of the linear ([`TaskSpace::POSITION`]) or angular
/// ([`TaskSpace::ORIENTATION`]) rows of `j`, computed in `svd`. Allocates nothing.
pub fn sub_ellipsoids(
    j: &Matrix6xX<f64>,
    part: TaskSpace,
    svd: &mut TaskSvd,
) -> Result<EllipsoidPair> {
    let offset = match part {
        TaskSpace::POSITION => 0,
        TaskSpace::ORIENTATION => 3,
        _ => {
            return Err(Error::invalid(
                "sub-ellipsoid",
                "is either the position or the orientation block",
            ))
        }
    };
    svd.compute(j, part)?;
    let s = svd.singular_values();
    let mut axes = Matrix3::zeros();
    let mut radii = Vector3::zeros();
    for k in 0..3 {
        axes.set_column(k, &svd.left_vector(k).fixed_rows::<3>(offset));
        radii[k] = s.get(k).copied().unwrap_or(0.0);
    }
    Ok(EllipsoidPair {
        velocity: Ellipsoid { axes, radii },
        force: Ellipsoid {
            axes,
            radii: radii.map(|r| 1.0 / r),
        },
    })
}

/// The translational ellipses in one coordinate plane: the velocity ellipse is the projection
/// of the velocity ellipsoid onto the plane (the in-plane velocities reachable with ‖q̇‖ ≤ 1),
/// with shape matrix `A = P·J_P·J_Pᵀ·Pᵀ`; the force ellipse is the section of the force
/// ellipsoid by the plane (`fᵀ·A·f = 1` for in-plane forces). Both have the axes of `A` and
/// reciprocal radii, as in space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneEllipse {
    /// The two world axes spanning the plane (0 = x, 1 = y, 2 = z).
    pub plane: [usize; 2],
    /// Unit principal axes in plane coordinates, as columns.
    pub axes: Matrix2<f64>,
    /// Velocity radii `sqrt(λ_k(A))`.
    pub velocity_radii: Vector2<f64>,
    /// Force radii `1/sqrt(λ_k(A))`.
    pub force_radii: Vector2<f64>,
}

/// The translational ellipses in the x-y, x-z and y-z planes from the linear rows of `j`.
pub fn plane_ellipses(j: &Matrix6xX<f64>) -> [PlaneEllipse; 3] {
    let mut a = Matrix3::zeros();
    for c in j.column_iter() {
        let l = c.fixed_rows::<3>(0);
        a += l * l.transpose();
    }
    [[0, 1], [0, 2], [1, 2]].map(|[r, c]| {
        let m = Matrix2::new(a[(r, r)], a[(r, c)], a[(c, r)], a[(c, c)]);
        let eig = SymmetricEigen::new(m);
        let lambda = eig.eigenvalues.map(|l| l.max(0.0));
        PlaneEllipse {
            plane: [r, c],
            axes: eig.eigenvectors,
            velocity_radii: lambda.map(f64::sqrt),
            force_radii: lambda.map(|l| 1.0 / l.sqrt()),
        }
    })
}

/// Everything `arkad manipulability` prints.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ManipulabilityReport {
    /// The task rows.
    pub task: TaskSpace,
    /// Yoshikawa's measure of the task Jacobian.
    pub measure: f64,
    /// `σ_max/σ_min`.
    pub condition_number: f64,
    /// `σ_min/σ_max`.
    pub isotropy: f64,
    /// Singular values of the task Jacobian, descending.
    pub singular_values: Vec<f64>,
    /// The principal axes of the task velocity ellipsoid (left singular vectors, in the six
    /// Jacobian coordinates), in the order of `singular_values`.
    pub axes: Vec<Vector6<f64>>,
    /// Translational velocity and force ellipsoids (from `J_P`).
    pub translational: EllipsoidPair,
    /// Rotational velocity and force ellipsoids (from `J_O`).
    pub rotational: EllipsoidPair,
    /// Translational ellipses in the x-y, x-z and y-z planes.
    pub planes: [PlaneEllipse; 3],
}

/// The manipulability measures and ellipsoids of the end effector at `q` for the rows `task`.
/// Runs forward kinematics; uses `data.jacobian`.
pub fn analyze_manipulability(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    task: TaskSpace,
) -> Result<ManipulabilityReport> {
    compute_ee_jacobian(model, data, q)?;
    let (j, svd) = (&data.jacobian.ee, &mut data.jacobian.svd);
    let translational = sub_ellipsoids(j, TaskSpace::POSITION, svd)?;
    let rotational = sub_ellipsoids(j, TaskSpace::ORIENTATION, svd)?;
    svd.compute(j, task)?;
    let report = ManipulabilityReport {
        task,
        measure: manipulability(svd),
        condition_number: condition_number(svd),
        isotropy: isotropy(svd),
        singular_values: svd.singular_values().to_vec(),
        axes: (0..svd.singular_values().len())
            .map(|k| svd.left_vector(k))
            .collect(),
        translational,
        rotational,
        planes: plane_ellipses(j),
    };
    check_report(model, &report, q)?;
    Ok(report)
}

/// The overflow check of a report: every value that is finite for finite inputs (the
/// condition number and the force radii are infinite at a singularity, by definition).
fn check_report(model: &Model, r: &ManipulabilityReport, q: &[f64]) -> Result<()> {
    let pairs = [&r.translational, &r.rotational];
    let values = std::iter::once(r.measure)
        .chain(r.singular_values.iter().copied())
        .chain(r.axes.iter().flat_map(|a| a.iter().copied()))
        .chain(pairs.into_iter().flat_map(|p| {
            p.velocity
                .radii
                .iter()
                .chain(p.velocity.axes.iter())
                .copied()
        }))
        .chain(
            r.planes
                .iter()
                .flat_map(|e| e.velocity_radii.iter().chain(e.axes.iter()).copied()),
        );
    check_result(Some(model), "manipulability", values, &[("q", q)])
}
