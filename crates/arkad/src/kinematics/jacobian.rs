//! Geometric Jacobians of points, frames, centres of mass and the end effector, and their time
//! derivatives.
//!
//! The geometric Jacobian maps joint velocities to the twist `[v; ω]` of a frame (linear rows
//! first, always). Column k sums, over the joints driven by `q[k]` (mimic joints share a
//! column, weighted by their multiplier), the joint's contribution (Siciliano et al. 2009,
//! §3.1.3, eq. 3.30):
//!
//! ```text
//! revolute:   [a_i × (p − p_i); a_i]        prismatic:   [a_i; 0]
//! ```
//!
//! with `a_i` the joint axis and `p_i` a point on it, both in world coordinates, and `p` the
//! frame origin. Every joint frame of an arkad model lies on its own axis after the motion
//! (`a_i = R_i·axis`, `p_i` the origin of `world_from_joint[i]`), which is `z_{i−1}` and the
//! origin of DH frame i−1 for standard DH, `z_i` and the origin of frame i for modified DH, and
//! the URDF `<axis>` rotated into the world for URDF joints.
//!
//! Three [`ReferenceFrame`]s, as in Pinocchio (Carpentier et al. 2019): at the frame origin
//! with world axes (the "base Jacobian"), in the frame's own axes, or the spatial (world)
//! twist, whose linear part is the velocity of the body point at the world origin.
//!
//! The time derivative follows from `ȧ_i = ω_i × a_i` and `ṗ_i = v_i` (the axis is fixed in
//! the body it moves, and the joint origin is on the axis):
//!
//! ```text
//! revolute:   [ (ω_i × a_i) × (p − p_i) + a_i × (ṗ − ṗ_i);  ω_i × a_i ]
//! prismatic:  [ ω_i × a_i; 0 ]
//! ```
//!
//! where ω_i and ṗ_i are body i's angular velocity and origin velocity from the base-to-tip
//! pass `ω_i = ω_λ + a_i·q̇_i` (revolute), `v_i = v_λ + ω_λ × (p_i − p_λ) + a_i·q̇_i`
//! (prismatic), λ the parent (Featherstone 2008, §3.6, eq. 3.33 in vector form).
//!
//! All functions need [`forward_kinematics`](super::forward_kinematics) first (only
//! `world_from_joint`; [`update_frames`](super::update_frames) is not needed) and allocate
//! nothing.

use std::str::FromStr;

use nalgebra::{
    DVector, DVectorView, Dyn, Matrix3xX, Matrix6xX, MatrixView, MatrixViewMut, Point3, Vector3,
    Vector6, U1, U3, U6,
};

use super::overflow::check_result;
use super::task_space::TaskSvd;
use crate::error::{check_finite, check_len, Error, Result};
use crate::model::{Data, JointKind, Model};
use crate::spatial::Transform;

/// The frame a Jacobian's twist is expressed in. Rows are always linear then angular.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ReferenceFrame {
    /// Velocity of the frame origin and angular velocity, both in world axes (Pinocchio's
    /// `LOCAL_WORLD_ALIGNED`; Siciliano's geometric Jacobian).
    #[default]
    LocalWorldAligned,
    /// The same twist in the frame's own axes, `[Rᵀ·v; Rᵀ·ω]` (Pinocchio's `LOCAL`, the body
    /// Jacobian).
    Local,
    /// The spatial twist in world axes, `[v + p × ω; ω]`: the velocity of the body point that
    /// is at the world origin (Pinocchio's `WORLD`, the spatial Jacobian).
    World,
}

impl ReferenceFrame {
    /// `"aligned"`, `"local"` or `"world"`.
    pub fn name(self) -> &'static str {
        match self {
            ReferenceFrame::LocalWorldAligned => "aligned",
            ReferenceFrame::Local => "local",
            ReferenceFrame::World => "world",
        }
    }
}

impl FromStr for ReferenceFrame {
    type Err = Error;

    /// `aligned` (or `local_world_aligned`), `local`, `world`, case-insensitively.
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().replace('-', "_").as_str() {
            "aligned" | "local_world_aligned" | "lwa" => Ok(ReferenceFrame::LocalWorldAligned),
            "local" | "body" => Ok(ReferenceFrame::Local),
            "world" | "spatial" => Ok(ReferenceFrame::World),
            _ => Err(Error::invalid(
                "reference frame",
                format!("unknown frame '{s}' (expected aligned, local or world)"),
            )),
        }
    }
}

/// A 3 × n block of rows of a 6 × n Jacobian.
pub type RowsView<'a> = MatrixView<'a, f64, U3, Dyn, U1, U6>;
/// A mutable 3 × n block of rows of a 6 × n Jacobian.
pub type RowsViewMut<'a> = MatrixViewMut<'a, f64, U3, Dyn, U1, U6>;

/// The linear (rows 0–2) and angular (rows 3–5) blocks of a 6 × n Jacobian.
///
/// ```
/// use arkad::kinematics::JacobianExt;
/// use nalgebra::Matrix6xX;
///
/// let j = Matrix6xX::from_fn(2, |r, c| (10 * r + c) as f64);
/// assert_eq!(j.angular()[(0, 1)], 31.0);
/// ```
pub trait JacobianExt {
    /// Rows 0–2.
    fn linear(&self) -> RowsView<'_>;
    /// Rows 3–5.
    fn angular(&self) -> RowsView<'_>;
    /// Rows 0–2, mutable.
    fn linear_mut(&mut self) -> RowsViewMut<'_>;
    /// Rows 3–5, mutable.
    fn angular_mut(&mut self) -> RowsViewMut<'_>;
}

impl JacobianExt for Matrix6xX<f64> {
    fn linear(&self) -> RowsView<'_> {
        self.fixed_rows::<3>(0)
    }
    fn angular(&self) -> RowsView<'_> {
        self.fixed_rows::<3>(3)
    }
    fn linear_mut(&mut self) -> RowsViewMut<'_> {
        self.fixed_rows_mut::<3>(0)
    }
    fn angular_mut(&mut self) -> RowsViewMut<'_> {
        self.fixed_rows_mut::<3>(3)
    }
}

/// The differential-kinematics block of [`Data`] (`data.jacobian`).
///
/// | field | filled by |
/// |---|---|
/// | `ee` | [`compute_ee_jacobian`], [`compute_ee_jacobian_dot`] |
/// | `ee_dot` | [`compute_ee_jacobian_dot`] |
/// | `angular_velocity`, `origin_velocity` | [`body_velocities`] (and every J̇ function) |
/// | `svd` | [`TaskSvd::compute`], and the functions of `singularity`, `manipulability`, `redundancy`, `statics` that take `data` |
#[derive(Debug, Clone)]
pub struct JacobianData {
    /// End-effector Jacobian, world-aligned at the end-effector origin (6 × nq).
    pub ee: Matrix6xX<f64>,
    /// Its time derivative (6 × nq).
    pub ee_dot: Matrix6xX<f64>,
    /// World angular velocity ω_i of each body (per joint).
    pub angular_velocity: Vec<Vector3<f64>>,
    /// World velocity of each body's origin (per joint).
    pub origin_velocity: Vec<Vector3<f64>>,
    /// Singular value decomposition workspace for task Jacobians.
    pub svd: TaskSvd,
    /// Scratch Jacobians and joint vectors for the composite algorithms.
    pub(crate) scratch: Matrix6xX<f64>,
    pub(crate) scratch_dot: Matrix6xX<f64>,
    pub(crate) scratch_q: DVector<f64>,
}

impl JacobianData {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        let (n, nj) = (model.nq(), model.njoints());
        Self {
            ee: Matrix6xX::zeros(n),
            ee_dot: Matrix6xX::zeros(n),
            angular_velocity: vec![Vector3::zeros(); nj],
            origin_velocity: vec![Vector3::zeros(); nj],
            svd: TaskSvd::new(n),
            scratch: Matrix6xX::zeros(n),
            scratch_dot: Matrix6xX::zeros(n),
            scratch_q: DVector::zeros(n),
        }
    }
}

/// Body velocities in world axes: angular velocity and origin velocity, per joint.
#[derive(Clone, Copy)]
struct Velocities<'a> {
    angular: &'a [Vector3<f64>],
    origin: &'a [Vector3<f64>],
}

/// World axis and origin of joint i after the motion.
#[inline]
fn axis_and_origin(model: &Model, poses: &[Transform], i: usize) -> (Vector3<f64>, Vector3<f64>) {
    let pose = &poses[i];
    let joint = &model.joints()[i];
    // A frame axis is a column of the world rotation (the same values as the product).
    let axis = match joint.frame_axis() {
        Some(k) => pose.rotation.matrix().column(k).into_owned(),
        None => pose.rotation * joint.axis().as_ref(),
    };
    (axis, pose.translation.vector)
}

/// Adds the world-aligned columns of the joints from `body` to the root for the world point
/// `p` into `out`.
#[inline]
fn add_point_columns(
    model: &Model,
    poses: &[Transform],
    body: usize,
    p: &Vector3<f64>,
    out: &mut Matrix6xX<f64>,
) {
    let joints = model.joints();
    let columns = out.as_mut_slice();
    let mut next = Some(body);
    while let Some(i) = next {
        let joint = &joints[i];
        let (a, o) = axis_and_origin(model, poses, i);
        let m = joint.coupling.multiplier;
        let index = 6 * joint.coupling.index;
        let col: &mut [f64; 6] = (&mut columns[index..index + 6])
            .try_into()
            .expect("a Jacobian column has six rows");
        let (linear, angular) = match joint.kind {
            JointKind::Revolute => (a.cross(&(p - o)), a),
            JointKind::Prismatic => (a, Vector3::zeros()),
        };
        for k in 0..3 {
            col[k] += m * linear[k];
            col[k + 3] += m * angular[k];
        }
        next = joint.parent;
    }
}

/// The 6 × nq world-aligned geometric Jacobian of a point rigidly attached to body `joint`,
/// given in world coordinates: `[v_p; ω] = J·q̇` (Siciliano et al. 2009, eq. 3.30).
///
/// Needs [`forward_kinematics`](super::forward_kinematics). The point need not be the body
/// origin: it is any point moving with the body (a centre of mass, a contact point).
///
/// # Panics
/// If `out` does not have `nq` columns or `joint` is not a joint of the model.
///
/// ```
/// use arkad::kinematics::{forward_kinematics, point_jacobian};
/// use arkad::model::robots::builtin;
/// use nalgebra::{Matrix6xX, Vector3};
///
/// let model = builtin("planar2r").unwrap();
/// let mut data = model.data();
/// forward_kinematics(&model, &mut data, &[0.0, 0.0]).unwrap();
/// let mut j = Matrix6xX::zeros(2);
/// point_jacobian(&model, &data, 1, &Vector3::new(2.0, 0.0, 0.0), &mut j);
/// assert_eq!(j.column(0).as_slice(), &[0.0, 2.0, 0.0, 0.0, 0.0, 1.0]);
/// ```
pub fn point_jacobian(
    model: &Model,
    data: &Data,
    joint: usize,
    point_world: &Vector3<f64>,
    out: &mut Matrix6xX<f64>,
) {
    assert_eq!(
        out.ncols(),
        model.nq(),
        "point_jacobian: out must have nq columns"
    );
    out.fill(0.0);
    add_point_columns(model, &data.world_from_joint, joint, point_world, out);
}

/// The body a frame rides on and its world pose, from the joint poses.
fn frame_pose(
    model: &Model,
    poses: &[Transform],
    frame: usize,
) -> Result<(Option<usize>, Transform)> {
    let f = model.frames().get(frame).ok_or_else(|| {
        Error::invalid(
            "frame",
            format!(
                "index {frame} out of range ({} frames)",
                model.frames().len()
            ),
        )
    })?;
    let pose = match f.parent {
        Some(j) => poses[j] * f.joint_from_frame,
        None => f.joint_from_frame,
    };
    Ok((f.parent, pose))
}

/// The end-effector body and pose: the end-effector frame times the tool.
fn ee_pose_of(model: &Model, poses: &[Transform]) -> (Option<usize>, Transform) {
    let (body, pose) =
        frame_pose(model, poses, model.ee_frame()).expect("the end-effector frame exists");
    (body, pose * model.tool())
}

/// Re-expresses world-aligned columns at `pose`'s origin in `reference`.
fn change_reference(reference: ReferenceFrame, pose: &Transform, j: &mut Matrix6xX<f64>) {
    let r = pose.rotation.matrix();
    let p = pose.translation.vector;
    for mut c in j.column_iter_mut() {
        let (lin, ang) = (
            c.fixed_rows::<3>(0).into_owned(),
            c.fixed_rows::<3>(3).into_owned(),
        );
        match reference {
            ReferenceFrame::LocalWorldAligned => {}
            ReferenceFrame::Local => {
                c.fixed_rows_mut::<3>(0).copy_from(&r.tr_mul(&lin));
                c.fixed_rows_mut::<3>(3).copy_from(&r.tr_mul(&ang));
            }
            ReferenceFrame::World => c.fixed_rows_mut::<3>(0).copy_from(&(lin + p.cross(&ang))),
        }
    }
}

/// The Jacobian of a pose on an optional body (zero for a frame fixed in the world).
fn pose_jacobian(
    model: &Model,
    poses: &[Transform],
    body: Option<usize>,
    pose: &Transform,
    reference: ReferenceFrame,
    out: &mut Matrix6xX<f64>,
) {
    out.fill(0.0);
    if let Some(b) = body {
        add_point_columns(model, poses, b, &pose.translation.vector, out);
        if reference != ReferenceFrame::LocalWorldAligned {
            change_reference(reference, pose, out);
        }
    }
}

/// The 6 × nq geometric Jacobian of frame `frame` (an index into [`Model::frames`]) in
/// `reference` (see the module docs). Needs [`forward_kinematics`](super::forward_kinematics).
pub fn frame_jacobian(
    model: &Model,
    data: &Data,
    frame: usize,
    reference: ReferenceFrame,
    out: &mut Matrix6xX<f64>,
) -> Result<()> {
    check_len("Jacobian columns", out.ncols(), model.nq())?;
    let (body, pose) = frame_pose(model, &data.world_from_joint, frame)?;
    pose_jacobian(model, &data.world_from_joint, body, &pose, reference, out);
    Ok(())
}

/// The 6 × nq geometric Jacobian of the end effector (the end-effector frame times the tool)
/// in `reference`. Needs [`forward_kinematics`](super::forward_kinematics).
pub fn ee_jacobian(
    model: &Model,
    data: &Data,
    reference: ReferenceFrame,
    out: &mut Matrix6xX<f64>,
) -> Result<()> {
    check_len("Jacobian columns", out.ncols(), model.nq())?;
    let (body, pose) = ee_pose_of(model, &data.world_from_joint);
    pose_jacobian(model, &data.world_from_joint, body, &pose, reference, out);
    check_result(
        Some(model),
        "Jacobian",
        out.iter().copied(),
        &[("q", &data.joint_values)],
    )
}

/// Forward kinematics and the world-aligned end-effector Jacobian at `q`, into
/// `data.jacobian.ee` (the `jacobian` of `arkad eval`).
///
/// ```
/// use arkad::kinematics::compute_ee_jacobian;
/// use arkad::model::robots::builtin;
///
/// let model = builtin("planar2r").unwrap();
/// let mut data = model.data();
/// let j = compute_ee_jacobian(&model, &mut data, &[0.0, 0.0]).unwrap();
/// assert_eq!(j.column(1).as_slice(), &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
/// ```
pub fn compute_ee_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a Matrix6xX<f64>> {
    super::forward_kinematics(model, data, q)?;
    // Only the end-effector origin enters the world-aligned Jacobian.
    let f = &model.frames()[model.ee_frame()];
    let local = f.joint_from_frame * Point3::from(model.tool().translation.vector);
    let out = &mut data.jacobian.ee;
    out.fill(0.0);
    if let Some(b) = f.parent {
        let p = (data.world_from_joint[b] * local).coords;
        add_point_columns(model, &data.world_from_joint, b, &p, out);
    }
    // The slice, not the matrix iterator (whose per-entry index arithmetic cost more than the
    // columns themselves).
    check_result(
        Some(model),
        "Jacobian",
        out.as_slice().iter().copied(),
        &[("q", q)],
    )?;
    Ok(out)
}

/// The world-aligned Jacobian of the world point `p` on body `body` into
/// `data.jacobian.scratch`. Needs forward kinematics.
pub(crate) fn point_jacobian_into_scratch(
    model: &Model,
    data: &mut Data,
    body: usize,
    p: &Vector3<f64>,
) {
    let out = &mut data.jacobian.scratch;
    out.fill(0.0);
    add_point_columns(model, &data.world_from_joint, body, p, out);
}

/// [`frame_jacobian`] into `data.jacobian.scratch`.
pub(crate) fn frame_jacobian_into_scratch(
    model: &Model,
    data: &mut Data,
    frame: usize,
    reference: ReferenceFrame,
) -> Result<()> {
    let (body, pose) = frame_pose(model, &data.world_from_joint, frame)?;
    pose_jacobian(
        model,
        &data.world_from_joint,
        body,
        &pose,
        reference,
        &mut data.jacobian.scratch,
    );
    Ok(())
}

/// The end-effector pose from the joint poses of the last forward kinematics.
pub(crate) fn ee_pose_from_joints(model: &Model, data: &Data) -> Transform {
    ee_pose_of(model, &data.world_from_joint).1
}

/// The world-aligned (or `reference`) end-effector Jacobian into `data.jacobian.scratch`;
/// returns the end-effector pose. Needs forward kinematics.
pub(crate) fn ee_jacobian_into_scratch(
    model: &Model,
    data: &mut Data,
    reference: ReferenceFrame,
) -> Transform {
    let (body, pose) = ee_pose_of(model, &data.world_from_joint);
    pose_jacobian(
        model,
        &data.world_from_joint,
        body,
        &pose,
        reference,
        &mut data.jacobian.scratch,
    );
    pose
}

/// World position of the centre of mass of body `joint` (payload included).
fn body_com(model: &Model, poses: &[Transform], joint: usize) -> Vector3<f64> {
    (poses[joint] * Point3::from(model.body_inertias()[joint].com)).coords
}

/// The 6 × nq world-aligned Jacobian of the centre of mass of body `joint`
/// (`model.body_inertias()[joint].com`, payload included): the link Jacobian
/// `[J_P^(ℓi); J_O^(ℓi)]` of the Lagrange formulation (Siciliano et al. 2009, §7.1.2,
/// eq. 7.16–7.18). Needs [`forward_kinematics`](super::forward_kinematics).
///
/// # Panics
/// As [`point_jacobian`].
pub fn link_com_jacobian(model: &Model, data: &Data, joint: usize, out: &mut Matrix6xX<f64>) {
    let com = body_com(model, &data.world_from_joint, joint);
    point_jacobian(model, data, joint, &com, out);
}

/// The 3 × nq Jacobian of the whole robot's centre of mass, `J_c = Σ m_i·J_P^(ℓi) / Σ m_i`
/// (payload included); zero when the robot has no mass. Needs
/// [`forward_kinematics`](super::forward_kinematics).
pub fn com_jacobian(model: &Model, data: &Data, out: &mut Matrix3xX<f64>) -> Result<()> {
    check_len("centre-of-mass Jacobian columns", out.ncols(), model.nq())?;
    out.fill(0.0);
    let total = model.total_mass();
    if total <= 0.0 {
        return Ok(());
    }
    let (joints, poses) = (model.joints(), &data.world_from_joint);
    for (b, inertia) in model.body_inertias().iter().enumerate() {
        let c = body_com(model, poses, b);
        let w = inertia.mass / total;
        let mut next = Some(b);
        while let Some(i) = next {
            let (a, o) = axis_and_origin(model, poses, i);
            let lin = match joints[i].kind {
                JointKind::Revolute => a.cross(&(c - o)),
                JointKind::Prismatic => a,
            };
            out.column_mut(joints[i].coupling.index).axpy(
                w * joints[i].coupling.multiplier,
                &lin,
                1.0,
            );
            next = joints[i].parent;
        }
    }
    Ok(())
}

/// The base-to-tip velocity pass: `data.jacobian.angular_velocity[i]` (ω_i) and
/// `origin_velocity[i]` (velocity of body i's origin), world axes, for joint velocities `qd`
/// (Featherstone 2008, §3.6). Needs [`forward_kinematics`](super::forward_kinematics).
pub fn body_velocities(model: &Model, data: &mut Data, qd: &[f64]) -> Result<()> {
    check_len("qd", qd.len(), model.nq())?;
    check_finite("qd", qd)?;
    let JacobianData {
        angular_velocity,
        origin_velocity,
        ..
    } = &mut data.jacobian;
    velocity_pass(
        model,
        &data.world_from_joint,
        qd,
        angular_velocity,
        origin_velocity,
    );
    Ok(())
}

fn velocity_pass(
    model: &Model,
    poses: &[Transform],
    qd: &[f64],
    ws: &mut [Vector3<f64>],
    vs: &mut [Vector3<f64>],
) {
    for (i, joint) in model.joints().iter().enumerate() {
        let (a, o) = axis_and_origin(model, poses, i);
        let rate = joint.coupling.multiplier * qd[joint.coupling.index];
        let (mut w, mut v) = match joint.parent {
            Some(p) => (
                ws[p],
                vs[p] + ws[p].cross(&(o - poses[p].translation.vector)),
            ),
            None => (Vector3::zeros(), Vector3::zeros()),
        };
        match joint.kind {
            JointKind::Revolute => w += a * rate,
            JointKind::Prismatic => v += a * rate,
        }
        ws[i] = w;
        vs[i] = v;
    }
}

/// `∂J/∂q_k` of the world-aligned end-effector Jacobian (its J̇ for `q̇ = e_k`) into
/// `data.jacobian.scratch_dot`, J into `scratch`. Needs forward kinematics.
pub(crate) fn ee_jacobian_partial(model: &Model, data: &mut Data, k: usize) {
    let poses = &data.world_from_joint;
    let JacobianData {
        angular_velocity,
        origin_velocity,
        scratch,
        scratch_dot,
        scratch_q,
        ..
    } = &mut data.jacobian;
    scratch_q.fill(0.0);
    scratch_q[k] = 1.0;
    velocity_pass(
        model,
        poses,
        scratch_q.as_slice(),
        angular_velocity,
        origin_velocity,
    );
    let (body, pose) = ee_pose_of(model, poses);
    let vel = Velocities {
        angular: &angular_velocity[..],
        origin: &origin_velocity[..],
    };
    pose_jacobian_dot(
        model,
        poses,
        vel,
        body,
        &pose,
        ReferenceFrame::LocalWorldAligned,
        scratch,
        scratch_dot,
    );
}

/// Fills the world-aligned J (`j`) and J̇ (`jd`) of the world point `p` on body `body`, given
/// the body velocities.
fn point_jacobian_and_dot(
    model: &Model,
    poses: &[Transform],
    vel: Velocities<'_>,
    body: usize,
    p: &Vector3<f64>,
    j: &mut Matrix6xX<f64>,
    jd: &mut Matrix6xX<f64>,
) {
    j.fill(0.0);
    jd.fill(0.0);
    let joints = model.joints();
    let pdot = vel.origin[body] + vel.angular[body].cross(&(p - poses[body].translation.vector));
    let mut next = Some(body);
    while let Some(i) = next {
        let joint = &joints[i];
        let (a, o) = axis_and_origin(model, poses, i);
        let adot = vel.angular[i].cross(&a);
        let (m, k) = (joint.coupling.multiplier, joint.coupling.index);
        let (mut c, mut cd) = (
            j.fixed_view_mut::<6, 1>(0, k),
            jd.fixed_view_mut::<6, 1>(0, k),
        );
        match joint.kind {
            JointKind::Revolute => {
                let r = p - o;
                c.fixed_rows_mut::<3>(0).axpy(m, &a.cross(&r), 1.0);
                c.fixed_rows_mut::<3>(3).axpy(m, &a, 1.0);
                let lin = adot.cross(&r) + a.cross(&(pdot - vel.origin[i]));
                cd.fixed_rows_mut::<3>(0).axpy(m, &lin, 1.0);
                cd.fixed_rows_mut::<3>(3).axpy(m, &adot, 1.0);
            }
            JointKind::Prismatic => {
                c.fixed_rows_mut::<3>(0).axpy(m, &a, 1.0);
                cd.fixed_rows_mut::<3>(0).axpy(m, &adot, 1.0);
            }
        }
        next = joint.parent;
    }
}

/// The world-aligned J̇ of a point rigidly attached to body `joint` (world coordinates) into
/// `out`, J into `j`. Needs [`forward_kinematics`](super::forward_kinematics) and
/// [`body_velocities`].
///
/// # Panics
/// If `j` or `out` does not have `nq` columns or `joint` is not a joint of the model.
pub fn point_jacobian_dot(
    model: &Model,
    data: &Data,
    joint: usize,
    point_world: &Vector3<f64>,
    j: &mut Matrix6xX<f64>,
    out: &mut Matrix6xX<f64>,
) {
    assert!(
        out.ncols() == model.nq() && j.ncols() == model.nq(),
        "point_jacobian_dot: outputs must have nq columns"
    );
    let vel = Velocities {
        angular: &data.jacobian.angular_velocity,
        origin: &data.jacobian.origin_velocity,
    };
    point_jacobian_and_dot(
        model,
        &data.world_from_joint,
        vel,
        joint,
        point_world,
        j,
        out,
    );
}

/// J and J̇ of a pose on an optional body in `reference`, given the body velocities.
#[allow(clippy::too_many_arguments)]
fn pose_jacobian_dot(
    model: &Model,
    poses: &[Transform],
    vel: Velocities<'_>,
    body: Option<usize>,
    pose: &Transform,
    reference: ReferenceFrame,
    j: &mut Matrix6xX<f64>,
    jd: &mut Matrix6xX<f64>,
) {
    let Some(b) = body else {
        j.fill(0.0);
        jd.fill(0.0);
        return;
    };
    let p = pose.translation.vector;
    point_jacobian_and_dot(model, poses, vel, b, &p, j, jd);
    if reference == ReferenceFrame::LocalWorldAligned {
        return;
    }
    let w = vel.angular[b];
    let v = vel.origin[b] + w.cross(&(p - poses[b].translation.vector));
    let r = pose.rotation.matrix();
    for (c, mut cd) in j.column_iter().zip(jd.column_iter_mut()) {
        let (lin, ang) = (c.fixed_rows::<3>(0), c.fixed_rows::<3>(3));
        let (lin_d, ang_d) = (
            cd.fixed_rows::<3>(0).into_owned(),
            cd.fixed_rows::<3>(3).into_owned(),
        );
        if reference == ReferenceFrame::Local {
            // d/dt (Rᵀ·x) = Rᵀ·(ẋ − ω × x).
            cd.fixed_rows_mut::<3>(0)
                .copy_from(&r.tr_mul(&(lin_d - w.cross(&lin))));
            cd.fixed_rows_mut::<3>(3)
                .copy_from(&r.tr_mul(&(ang_d - w.cross(&ang))));
        } else {
            // d/dt (lin + p × ang) = lin_d + ṗ × ang + p × ang_d.
            cd.fixed_rows_mut::<3>(0)
                .copy_from(&(lin_d + v.cross(&ang) + p.cross(&ang_d)));
        }
    }
    change_reference(reference, pose, j);
}

/// The time derivative J̇(q, q̇) of [`frame_jacobian`] in `reference`, computed analytically
/// (module docs), into `out`; `j` receives J in the same frame. Needs
/// [`forward_kinematics`](super::forward_kinematics); runs [`body_velocities`] itself.
pub fn frame_jacobian_dot(
    model: &Model,
    data: &mut Data,
    frame: usize,
    reference: ReferenceFrame,
    qd: &[f64],
    j: &mut Matrix6xX<f64>,
    out: &mut Matrix6xX<f64>,
) -> Result<()> {
    check_len("Jacobian columns", out.ncols(), model.nq())?;
    check_len("Jacobian columns", j.ncols(), model.nq())?;
    body_velocities(model, data, qd)?;
    let (body, pose) = frame_pose(model, &data.world_from_joint, frame)?;
    let vel = Velocities {
        angular: &data.jacobian.angular_velocity,
        origin: &data.jacobian.origin_velocity,
    };
    pose_jacobian_dot(
        model,
        &data.world_from_joint,
        vel,
        body,
        &pose,
        reference,
        j,
        out,
    );
    Ok(())
}

/// The time derivative J̇(q, q̇) of [`ee_jacobian`] in `reference`, into `out`; `j` receives J.
/// Needs [`forward_kinematics`](super::forward_kinematics); runs [`body_velocities`] itself.
pub fn ee_jacobian_dot(
    model: &Model,
    data: &mut Data,
    reference: ReferenceFrame,
    qd: &[f64],
    j: &mut Matrix6xX<f64>,
    out: &mut Matrix6xX<f64>,
) -> Result<()> {
    check_len("Jacobian columns", out.ncols(), model.nq())?;
    check_len("Jacobian columns", j.ncols(), model.nq())?;
    body_velocities(model, data, qd)?;
    let (body, pose) = ee_pose_of(model, &data.world_from_joint);
    let vel = Velocities {
        angular: &data.jacobian.angular_velocity,
        origin: &data.jacobian.origin_velocity,
    };
    pose_jacobian_dot(
        model,
        &data.world_from_joint,
        vel,
        body,
        &pose,
        reference,
        j,
        out,
    );
    Ok(())
}

/// Forward kinematics, the velocity pass, and the world-aligned end-effector J and J̇ at
/// `(q, q̇)`, into `data.jacobian.ee` and `data.jacobian.ee_dot` (the `jacobian` and
/// `jacobian_dot` of `arkad eval`); returns J̇. The end-effector acceleration (origin, world
/// axes) is `J·q̈ + J̇·q̇`.
pub fn compute_ee_jacobian_dot<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'a Matrix6xX<f64>> {
    super::forward_kinematics(model, data, q)?;
    body_velocities(model, data, qd)?;
    let poses = &data.world_from_joint;
    let (body, pose) = ee_pose_of(model, poses);
    let JacobianData {
        ee,
        ee_dot,
        angular_velocity,
        origin_velocity,
        ..
    } = &mut data.jacobian;
    let vel = Velocities {
        angular: &angular_velocity[..],
        origin: &origin_velocity[..],
    };
    pose_jacobian_dot(
        model,
        poses,
        vel,
        body,
        &pose,
        ReferenceFrame::LocalWorldAligned,
        ee,
        ee_dot,
    );
    let inputs: [(&str, &[f64]); 2] = [("q", q), ("qd", qd)];
    check_result(
        Some(model),
        "Jacobian",
        ee.as_slice().iter().copied(),
        &inputs,
    )?;
    check_result(
        Some(model),
        "Jacobian derivative",
        ee_dot.as_slice().iter().copied(),
        &inputs,
    )?;
    Ok(ee_dot)
}

/// The twist `J·q̇` (linear then angular, in the Jacobian's frame).
pub fn twist(j: &Matrix6xX<f64>, qd: &[f64]) -> Result<Vector6<f64>> {
    check_len("qd", qd.len(), j.ncols())?;
    Ok(j * DVectorView::from_slice(qd, qd.len()))
}
