//! Batched kernels: direct kinematics, the end-effector Jacobian, RNEA, CRBA and ABA of many
//! configurations at once, the configurations in SIMD lanes.
//!
//! Each kernel takes `N` configurations as one row-major `N × nq` slice and writes `N` rows of
//! results into a caller slice. Inside, `L` configurations at a time sit in the lanes of
//! `[f64; L]` (structure of arrays, `lane.rs`): every number of the single-call algorithm
//! becomes `L` numbers computed by one vector instruction. The width and instruction set are
//! chosen at run time ([`Isa::detect`], `is_x86_feature_detected!`): 8 lanes with AVX-512F,
//! 4 with AVX2 and FMA, and a portable path of 4 plain lanes on any other machine or target.
//! A last group of fewer than `L` configurations is padded with copies of its first one.
//!
//! | file | computes | per configuration, like |
//! |---|---|---|
//! | `fk.rs`, [`fk()`](fk) | the end-effector pose | [`ee_pose`](crate::kinematics::ee_pose) |
//! | `jacobian.rs`, [`jacobian()`](jacobian) | the end-effector Jacobian in a [`ReferenceFrame`] | [`ee_jacobian`](crate::kinematics::ee_jacobian) |
//! | `rnea.rs`, [`rnea()`](rnea) | inverse dynamics τ | [`rnea`](crate::dynamics::rnea) |
//! | `crba.rs`, [`crba()`](crba) | the joint-space inertia M | [`crba`](crate::dynamics::crba) |
//! | `aba.rs`, [`aba()`](aba) | forward dynamics q̈ | [`aba`](crate::dynamics::aba) |
//! | `regressor.rs`, [`regressor()`](regressor()) | the dynamic regressor Y | [`Regressor::compute`](crate::identification::Regressor::compute) |
//!
//! Each follows the single call's algorithm and formulas (the same source, cited there) on
//! lanes, so the results agree with it to round-off: the sines and cosines are the single
//! call's own (`numeric/sincos.rs`, fdlibm's Cody-Waite reduction and minimax
//! kernels) taken over the lanes, and the AVX paths fuse multiply-adds. The tests hold every
//! kernel to `‖Δ‖∞ ≤ 1e-13·max(1, ‖x‖∞)` per configuration against the single call.
//!
//! Every joint type a [`Model`] has is supported (revolute and prismatic about any axis,
//! continuous, locked joints merged, mimic joints by their coupling), with one exception: the
//! articulated-body recursion needs one joint per configuration variable, so on a model with
//! mimic joints [`aba`] runs the single call for each configuration (as that call itself then
//! solves by Cholesky).
//!
//! A non-finite input is an error naming the configuration (row) and element, as the single
//! call names the element; a result that overflows the double range is an error naming the
//! configuration. [`BatchData`] is made once per model; after that (and after the first
//! [`crba`], which sizes its nq × nq lanes, or [`BatchData::reserve_all`]) no call allocates.
//!
//! ```
//! use arkad::batch::{self, BatchData};
//! let model = arkad::model::robots::builtin("ur5").unwrap();
//! let mut batch = BatchData::new(&model);
//! let q = vec![0.3; 5 * model.nq()]; // five configurations
//! let mut poses = vec![0.0; 5 * 16];
//! batch::fk(&model, &mut batch, &q, &mut poses).unwrap();
//! let mut data = model.data();
//! let single = arkad::kinematics::ee_pose(&model, &mut data, &q[..6]).unwrap();
//! assert!((poses[3] - single.translation.x).abs() < 1e-13);
//! ```

pub(crate) mod aba;
pub(crate) mod crba;
pub(crate) mod dispatch;
pub(crate) mod fk;
pub(crate) mod jacobian;
pub(crate) mod lane;
pub(crate) mod regressor;
pub(crate) mod rnea;

pub use dispatch::Isa;
pub use regressor::regressor;

use nalgebra::Vector3;

use crate::dynamics::DynamicsOptions;
use crate::error::{Error, Result};
use crate::kinematics::ReferenceFrame;
use crate::model::{Data, JointKind, Model};
use crate::spatial::{SpatialInertia, Transform};
use dispatch::{Kernel, Scratch};

/// How a joint's transform follows its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum JointMotion {
    /// Rotation about frame axis k: columns `(i, j)` of the placement rotate in their plane.
    RotateColumns(usize, usize),
    /// Rotation about another unit axis (Rodrigues' formula).
    Rotate([f64; 3]),
    /// Translation along the axis.
    Translate([f64; 3]),
}

/// A motion subspace that is a frame axis, read off rather than multiplied out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Subspace {
    /// `[e_k; 0]`.
    Linear(usize),
    /// `[0; e_k]`.
    Angular(usize),
    /// `[lin; ang]`, any other.
    General([f64; 3], [f64; 3]),
}

/// What the kernels read of one joint, laid out once.
#[derive(Debug, Clone)]
pub(crate) struct JointConst {
    pub(crate) parent: Option<usize>,
    pub(crate) placement: Transform,
    pub(crate) motion: JointMotion,
    pub(crate) s: Subspace,
    pub(crate) index: usize,
    pub(crate) multiplier: f64,
    pub(crate) offset: f64,
    pub(crate) armature: f64,
    pub(crate) inertia: SpatialInertia,
}

/// What the kernels read of the model.
#[derive(Debug, Clone)]
pub(crate) struct Consts {
    pub(crate) joints: Vec<JointConst>,
    pub(crate) nq: usize,
    /// The joints from the root to the end-effector body, root first.
    pub(crate) chain: Vec<usize>,
    /// The end-effector body, `None` for a frame fixed in the world.
    pub(crate) ee_body: Option<usize>,
    /// `body_from_ee`: the end-effector frame's placement times the tool.
    pub(crate) body_from_ee: Transform,
    /// Whether some joint is a mimic (coupling other than `q[i]`).
    pub(crate) has_mimic: bool,
    pub(crate) gravity: Vector3<f64>,
}

/// The frame axis `v` is exactly, if any.
fn unit_axis(v: &Vector3<f64>) -> Option<usize> {
    (0..3).find(|&k| (0..3).all(|i| v[i] == if i == k { 1.0 } else { 0.0 }))
}

impl Consts {
    /// The base's spatial acceleration `a_0 = [−g; 0]` on every lane: gravity as a fictitious
    /// upward acceleration of the base (Featherstone 2008, §5.3), as the single calls start.
    #[inline(always)]
    pub(crate) fn base_acceleration<const L: usize, const F: bool>(&self) -> lane::Motion<L, F> {
        let g = &self.gravity;
        lane::Motion {
            lin: lane::Vec3::splat(&[-g[0], -g[1], -g[2]]),
            ang: lane::Vec3::zero(),
        }
    }

    fn new(model: &Model) -> Self {
        let joints: Vec<JointConst> = model
            .joints()
            .iter()
            .zip(model.body_inertias())
            .map(|(j, inertia)| {
                let axis = j.axis().into_inner();
                let a = [axis[0], axis[1], axis[2]];
                let (motion, s) = match j.kind {
                    JointKind::Revolute => (
                        match unit_axis(&axis) {
                            Some(0) => JointMotion::RotateColumns(1, 2),
                            Some(1) => JointMotion::RotateColumns(2, 0),
                            Some(_) => JointMotion::RotateColumns(0, 1),
                            None => JointMotion::Rotate(a),
                        },
                        unit_axis(&axis).map_or(Subspace::General([0.0; 3], a), Subspace::Angular),
                    ),
                    JointKind::Prismatic => (
                        JointMotion::Translate(a),
                        unit_axis(&axis).map_or(Subspace::General(a, [0.0; 3]), Subspace::Linear),
                    ),
                };
                JointConst {
                    parent: j.parent,
                    placement: j.parent_from_joint,
                    motion,
                    s,
                    index: j.coupling.index,
                    multiplier: j.coupling.multiplier,
                    offset: j.coupling.offset,
                    armature: j.drive.reflected_inertia(),
                    inertia: SpatialInertia::from_inertia(inertia),
                }
            })
            .collect();
        // As the single call decides (an offset alone keeps one joint per variable).
        let has_mimic = joints.len() != model.nq()
            || joints
                .iter()
                .enumerate()
                .any(|(i, j)| j.index != i || j.multiplier != 1.0);
        let ee = &model.frames()[model.ee_frame()];
        Self {
            nq: model.nq(),
            chain: model.chain_to_frame(model.ee_frame()),
            ee_body: ee.parent,
            body_from_ee: ee.joint_from_frame * model.tool(),
            has_mimic,
            gravity: *model.gravity(),
            joints,
        }
    }
}

/// The workspace of the batched kernels for one model: the model's constants laid out for
/// the lanes and the scratch of one group of `L` configurations, whatever the batch size.
/// Made once per model and thread ([`BatchData::new`]); the kernels allocate nothing.
#[derive(Debug, Clone)]
pub struct BatchData {
    isa: Isa,
    pub(crate) consts: Consts,
    scratch: Scratch,
    /// The single call's workspace, for [`aba`] on a model with mimic joints.
    single: Option<Box<Data>>,
}

impl BatchData {
    /// The workspace for `model` on the best instruction set of this machine
    /// ([`Isa::detect`]).
    pub fn new(model: &Model) -> Self {
        Self::build(model, Isa::detect())
    }

    /// The workspace for `model` on a chosen instruction set (to compare them, or to force
    /// the portable path); an error if this machine does not have it.
    pub fn with_isa(model: &Model, isa: Isa) -> Result<Self> {
        if !isa.is_supported() {
            return Err(Error::invalid(
                "instruction set",
                format!("{} is not supported by this machine", isa.name()),
            ));
        }
        Ok(Self::build(model, isa))
    }

    fn build(model: &Model, isa: Isa) -> Self {
        let consts = Consts::new(model);
        let single = consts.has_mimic.then(|| Box::new(model.data()));
        Self {
            scratch: Scratch::new(isa, model.njoints(), model.nq()),
            consts,
            isa,
            single,
        }
    }

    /// The instruction set the kernels run on.
    pub fn isa(&self) -> Isa {
        self.isa
    }

    /// The number of configurations computed together (the lane count).
    pub fn lanes(&self) -> usize {
        self.isa.lanes()
    }

    /// Sizes the nq × nq lanes that [`crba`] otherwise sizes on its first call, so that no
    /// call allocates at all.
    pub fn reserve_all(&mut self) {
        self.scratch.reserve_square(self.consts.nq);
    }

    /// Checks that this workspace was made for `model` (its sizes).
    fn check_model(&self, model: &Model) -> Result<()> {
        if self.consts.joints.len() != model.njoints() || self.consts.nq != model.nq() {
            return Err(Error::invalid(
                "batch data",
                format!(
                    "made for a model of {} joints and nq = {}, used with '{}' ({} joints, nq = {})",
                    self.consts.joints.len(),
                    self.consts.nq,
                    model.name(),
                    model.njoints(),
                    model.nq()
                ),
            ));
        }
        Ok(())
    }
}

/// The inputs and output of one batched call, as the kernels read them.
pub(crate) struct Io<'a> {
    pub(crate) model: &'a Model,
    /// Number of configurations.
    pub(crate) n: usize,
    pub(crate) q: &'a [f64],
    /// q̇ (rnea, aba).
    pub(crate) qd: &'a [f64],
    /// q̈ (rnea) or τ (aba).
    pub(crate) third: &'a [f64],
    pub(crate) options: DynamicsOptions,
    pub(crate) reference: ReferenceFrame,
    pub(crate) out: &'a mut [f64],
}

/// The number of configurations in a row-major `N × nq` slice, each value checked finite;
/// an error names the configuration and element.
fn rows(nq: usize, what: &str, values: &[f64], n: Option<usize>) -> Result<usize> {
    let n = match (n, nq) {
        (Some(n), _) => n,
        (None, 0) => 0,
        (None, _) => values.len() / nq,
    };
    if values.len() != n * nq {
        return Err(Error::invalid(
            what,
            format!(
                "{} values are not {} configurations of nq = {nq}",
                values.len(),
                if n * nq > values.len() || nq == 0 {
                    n.to_string()
                } else {
                    format!("a whole number of ({n}.{}…)", values.len() % nq)
                }
            ),
        ));
    }
    if let Some(k) = first_non_finite(values) {
        return Err(Error::invalid(
            what,
            format!(
                "configuration {}: element {} is {} (must be finite)",
                k / nq,
                k % nq,
                values[k]
            ),
        ));
    }
    Ok(n)
}

/// The index of the first value of `x` that is not finite. The common all-finite case is
/// decided by a sum of `v·0` (0 for a finite v, NaN otherwise) in four independent partial
/// sums, a loop the compiler vectorises (a search stops at each element), and only a slice
/// that fails it is searched.
fn first_non_finite(x: &[f64]) -> Option<usize> {
    let mut acc = [0.0; 4];
    let mut chunks = x.chunks_exact(4);
    for c in &mut chunks {
        for (a, v) in acc.iter_mut().zip(c) {
            *a += v * 0.0;
        }
    }
    for (a, v) in acc.iter_mut().zip(chunks.remainder()) {
        *a += v * 0.0;
    }
    if acc.iter().all(|a| *a == 0.0) {
        return None;
    }
    x.iter().position(|v| !v.is_finite())
}

/// Checks the output slice: `n` rows of `width`.
fn check_out(out: &[f64], n: usize, width: usize) -> Result<()> {
    if out.len() != n * width {
        return Err(Error::invalid(
            "output",
            format!(
                "{} values, expected {n} configurations × {width} = {}",
                out.len(),
                n * width
            ),
        ));
    }
    Ok(())
}

/// The first configuration whose row of `out` is not finite: an error naming it and the
/// largest input of that row, the one to make smaller.
fn check_rows(out: &[f64], width: usize, what: &str, inputs: &[(&str, &[f64])]) -> Result<()> {
    let Some(k) = first_non_finite(out) else {
        return Ok(());
    };
    let row = k / width.max(1);
    let nq = inputs.first().map_or(0, |(_, v)| v.len()) / (out.len() / width.max(1)).max(1);
    let largest = |v: &[f64]| {
        v[row * nq..(row + 1) * nq]
            .iter()
            .fold(0.0_f64, |m, x| m.max(x.abs()))
    };
    let (name, size) = inputs
        .iter()
        .map(|(name, v)| (*name, largest(v)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or(("q", 0.0));
    Err(Error::invalid(
        name,
        format!(
            "configuration {row}: {what} overflows the double range (it is not finite) with |{name}| up to {size:e}: give smaller values"
        ),
    ))
}

/// Direct kinematics of `N` configurations: the end-effector pose (the end-effector frame
/// times the tool, as [`ee_pose`](crate::kinematics::ee_pose)) of each row of `q` (`N × nq`,
/// row-major, rad or m) into `out` (`N × 16`: each pose as a row-major 4 × 4 homogeneous
/// matrix). Only the joints on the chain to the end effector are computed.
pub fn fk(model: &Model, batch: &mut BatchData, q: &[f64], out: &mut [f64]) -> Result<()> {
    batch.check_model(model)?;
    let n = rows(
        model.nq(),
        "q",
        q,
        (model.nq() == 0).then_some(out.len() / 16),
    )?;
    check_out(out, n, 16)?;
    let mut io = Io::new(model, n, q, out);
    batch.run::<fk::Fk>(&mut io)?;
    check_rows(io.out, 16, "the pose", &[("q", q)])
}

/// The end-effector Jacobians (`6 × nq` each, rows linear then angular, written row-major) of
/// `N` configurations (`q`: `N × nq`, row-major) in `reference`, as
/// [`ee_jacobian`](crate::kinematics::ee_jacobian) after forward kinematics; `out` has
/// `N × 6 × nq` values.
pub fn jacobian(
    model: &Model,
    batch: &mut BatchData,
    q: &[f64],
    reference: ReferenceFrame,
    out: &mut [f64],
) -> Result<()> {
    batch.check_model(model)?;
    let width = 6 * model.nq();
    let n = rows(model.nq(), "q", q, None)?;
    check_out(out, n, width)?;
    let mut io = Io::new(model, n, q, out);
    io.reference = reference;
    batch.run::<jacobian::Jacobian>(&mut io)?;
    check_rows(io.out, width, "the Jacobian", &[("q", q)])
}

/// The checks of a dynamics batch: `batch` made for `model`, valid `options`, three named
/// `N × nq` inputs with the first one's N, and `out` of `N × width`; returns `(N, nq)`.
fn check_states(
    model: &Model,
    batch: &BatchData,
    [(first, x0), (second, x1), (third, x2)]: [(&str, &[f64]); 3],
    options: &DynamicsOptions,
    (out, width): (&[f64], usize),
) -> Result<(usize, usize)> {
    batch.check_model(model)?;
    options.validate()?;
    let nq = model.nq();
    let n = rows(nq, first, x0, None)?;
    rows(nq, second, x1, Some(n))?;
    rows(nq, third, x2, Some(n))?;
    check_out(out, n, width)?;
    Ok((n, nq))
}

/// Inverse dynamics of `N` states, as [`rnea`](crate::dynamics::rnea) (drive terms as
/// `options` say): `q`, `qd`, `qdd` are `N × nq` row-major; `out` (`N × nq`) gets τ.
pub fn rnea(
    model: &Model,
    batch: &mut BatchData,
    [q, qd, qdd]: [&[f64]; 3],
    options: &DynamicsOptions,
    out: &mut [f64],
) -> Result<()> {
    let (n, nq) = check_states(
        model,
        batch,
        [("q", q), ("qd", qd), ("qdd", qdd)],
        options,
        (out, model.nq()),
    )?;
    let mut io = Io::new(model, n, q, out);
    (io.qd, io.third, io.options) = (qd, qdd, *options);
    batch.run::<rnea::Rnea>(&mut io)?;
    check_rows(io.out, nq, "τ", &[("q", q), ("qd", qd), ("qdd", qdd)])
}

/// The joint-space inertia matrices of `N` configurations, as
/// [`crba`](crate::dynamics::crba): `q` is `N × nq` row-major; `out` (`N × nq × nq`) gets
/// each full symmetric M, row-major. The first call sizes the nq × nq lanes.
pub fn crba(
    model: &Model,
    batch: &mut BatchData,
    q: &[f64],
    options: &DynamicsOptions,
    out: &mut [f64],
) -> Result<()> {
    batch.check_model(model)?;
    options.validate()?;
    let nq = model.nq();
    let n = rows(nq, "q", q, None)?;
    check_out(out, n, nq * nq)?;
    batch.reserve_all();
    let mut io = Io::new(model, n, q, out);
    io.options = *options;
    batch.run::<crba::Crba>(&mut io)?;
    check_rows(io.out, nq * nq, "M", &[("q", q)])
}

/// Forward dynamics of `N` states, as [`aba`](crate::dynamics::aba): `q`, `qd`, `tau` are
/// `N × nq` row-major; `out` (`N × nq`) gets q̈. An error names the first configuration where
/// a joint moves no inertia (M singular). On a model with mimic joints each configuration
/// goes to the single call (see the module docs).
pub fn aba(
    model: &Model,
    batch: &mut BatchData,
    [q, qd, tau]: [&[f64]; 3],
    options: &DynamicsOptions,
    out: &mut [f64],
) -> Result<()> {
    let (n, nq) = check_states(
        model,
        batch,
        [("q", q), ("qd", qd), ("tau", tau)],
        options,
        (out, model.nq()),
    )?;
    if let Some(data) = batch.single.as_deref_mut() {
        for (k, row) in out.chunks_exact_mut(nq.max(1)).enumerate() {
            let r = k * nq..(k + 1) * nq;
            let (q, qd, tau) = (&q[r.clone()], &qd[r.clone()], &tau[r]);
            let qdd = crate::dynamics::aba(model, data, q, qd, tau, options)
                .map_err(|e| at_configuration(k, e))?;
            row.copy_from_slice(qdd.as_slice());
        }
        return Ok(());
    }
    let mut io = Io::new(model, n, q, out);
    (io.qd, io.third, io.options) = (qd, tau, *options);
    batch.run::<aba::Aba>(&mut io)?;
    check_rows(io.out, nq, "q̈", &[("q", q), ("qd", qd), ("tau", tau)])
}

/// The single call's error, prefixed by the configuration it came from.
fn at_configuration(k: usize, e: Error) -> Error {
    match e {
        Error::InvalidArgument { what, why } => Error::InvalidArgument {
            what,
            why: format!("configuration {k}: {why}"),
        },
        Error::Model(m) => Error::Model(format!("configuration {k}: {m}")),
        other => other,
    }
}

impl<'a> Io<'a> {
    fn new(model: &'a Model, n: usize, q: &'a [f64], out: &'a mut [f64]) -> Self {
        Self {
            model,
            n,
            q,
            qd: &[],
            third: &[],
            options: DynamicsOptions::RIGID,
            reference: ReferenceFrame::LocalWorldAligned,
            out,
        }
    }

    /// Gathers rows `first..first + lanes` of the state inputs into the block's lanes: `q`
    /// (with the joint offsets) into `theta`, `qd` into `qd`, the third input into `third`.
    #[inline(always)]
    pub(crate) fn gather_state<const L: usize, const F: bool>(
        &self,
        consts: &Consts,
        first: usize,
        lanes: usize,
        block: &mut dispatch::Block<L, F>,
    ) {
        Self::gather(consts, self.q, first, lanes, true, &mut block.theta);
        Self::gather(consts, self.qd, first, lanes, false, &mut block.qd);
        Self::gather(consts, self.third, first, lanes, false, &mut block.third);
    }

    /// Copies rows `first..first + lanes` of the `N × nq` slice `x` into joint lanes
    /// `out[i] = m_i·x[k_i]` (+ `o_i` when `offset`), the lanes past `lanes` repeating the
    /// group's first configuration.
    #[inline(always)]
    pub(crate) fn gather<const L: usize, const F: bool>(
        consts: &Consts,
        x: &[f64],
        first: usize,
        lanes: usize,
        offset: bool,
        out: &mut [lane::V<L, F>],
    ) {
        let nq = consts.nq;
        let add = |j: &JointConst| if offset { j.offset } else { 0.0 };
        for l in 0..L {
            let row = first + if l < lanes { l } else { 0 };
            let row = &x[row * nq..(row + 1) * nq];
            if consts.has_mimic {
                for (o, j) in out.iter_mut().zip(&consts.joints) {
                    o.0[l] = j.multiplier * row[j.index] + add(j);
                }
            } else {
                // One joint per variable, in order, multiplier 1: `1·x + o` is `x + o`.
                for ((o, j), v) in out.iter_mut().zip(&consts.joints).zip(row) {
                    o.0[l] = v + add(j);
                }
            }
        }
    }
}

impl BatchData {
    /// Runs kernel `K` on the instruction set of this workspace.
    fn run<K: Kernel>(&mut self, io: &mut Io) -> Result<()> {
        dispatch::run::<K>(&self.consts, &mut self.scratch, io)
    }
}
