//! The dynamic regressor `Y(q, q̇, q̈)`, with `τ = Y·π` linear in the parameters π
//! ([`params`](super::params) gives their order and reference point).
//!
//! Computed recursively in body frames, as RNEA is (Atkeson, An & Hollerbach 1986,
//! *Estimation of inertial parameters of manipulator loads and links*, IJRR 5(3); Featherstone
//! 2008, RBDA Table 5.1 for the passes):
//!
//! ```text
//! forward pass, i = 1..n (as RNEA):
//!   (1) v_i = x_i⁻¹·v_λ(i) + s_i·q̇_i,      a_i = x_i⁻¹·a_λ(i) + s_i·q̈_i + v_i × s_i·q̇_i,   a_0 = [−g; 0]
//! body force, linear in π_i = [m, h, Ī] (h = m·r, Ī about the origin):
//!   (2) f_i = I_i·a_i + v_i ×* I_i·v_i = A(v_i, a_i)·π_i,   with ã = a_lin + ω × v_lin, α = a_ang:
//!       f_lin = m·ã + α × h + ω × (ω × h)
//!       f_ang = Ī·α + ω × (Ī·ω) + h × ã
//! backward pass: body i's force reaches every ancestor j through the force transforms
//!   (3) τ_j += s_jᵀ·(ʲX_i*·A_i)·π_i         for j = i, λ(i), λ(λ(i)), …
//! drive (per joint, joint side):  τ_i += q̈_i·Ia_i + q̇_i·Fv_i + [q̇_i > 0]·Fcp_i + [q̇_i < 0]·Fcn_i
//! ```
//!
//! (2) is RNEA's body force written out (`v ×* I·v` expanded with the Jacobi identity), so
//! `Y·π` reproduces [`rnea`](crate::dynamics::rnea) to round-off. Mimic joints contribute
//! `m_i·τ_i` to their configuration variable, as in RNEA. Cost O(n·depth); no allocation.

use nalgebra::{DMatrix, DVector, Vector3};

use super::params::{ParameterSet, DRIVE_PARAMETERS, LINK_PARAMETERS};
use crate::dynamics::{DynamicsOptions, FrictionModel};
use crate::error::{check_finite, check_len, Result};
use crate::model::{JointKind, Model};
use crate::spatial::{Force, Motion, Transform};

/// The regressor and its workspace for one model, sized once ([`Regressor::new`]).
///
/// ```
/// use arkad::dynamics::{rnea, DynamicsOptions};
/// use arkad::identification::{parameters, ParameterSet, Regressor};
/// let model = arkad::model::robots::builtin("puma560").unwrap();
/// let mut reg = Regressor::new(&model, DynamicsOptions::FULL).unwrap();
/// let (q, qd, qdd) = ([0.1, -0.4, 0.3, 0.2, -0.5, 0.6], [0.3; 6], [-0.2; 6]);
/// let tau = reg.compute(&model, &q, &qd, &qdd).unwrap() * parameters(&model, ParameterSet::Full);
/// let mut data = model.data();
/// let expected = rnea(&model, &mut data, &q, &qd, &qdd, &DynamicsOptions::FULL).unwrap();
/// assert!((tau - expected).amax() < 1e-10);
/// ```
#[derive(Debug, Clone)]
pub struct Regressor {
    options: DynamicsOptions,
    set: ParameterSet,
    s: Vec<Motion>,
    x: Vec<Transform>,
    v: Vec<Motion>,
    a: Vec<Motion>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    y: DMatrix<f64>,
}

impl Regressor {
    /// A regressor for `model` whose `Y·π` equals RNEA under `options`. The parameter set is
    /// [`ParameterSet::for_options`]: drive columns unless the options are rigid; a drive term
    /// the options leave out (motor inertia, or friction) gets a zero column.
    pub fn new(model: &Model, options: DynamicsOptions) -> Result<Self> {
        options.validate()?;
        let n = model.njoints();
        let set = ParameterSet::for_options(&options);
        let s = model
            .joints()
            .iter()
            .map(|j| {
                let axis = j.axis().into_inner();
                match j.kind {
                    JointKind::Revolute => Motion::new(Vector3::zeros(), axis),
                    JointKind::Prismatic => Motion::new(axis, Vector3::zeros()),
                }
            })
            .collect();
        Ok(Self {
            options,
            set,
            s,
            x: vec![Transform::identity(); n],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            y: DMatrix::zeros(model.nq(), set.count(model)),
        })
    }

    /// The parameter set of the columns.
    pub fn parameter_set(&self) -> ParameterSet {
        self.set
    }

    /// The dynamics options the regressor reproduces.
    pub fn options(&self) -> &DynamicsOptions {
        &self.options
    }

    /// Number of columns (the length of π).
    pub fn n_params(&self) -> usize {
        self.y.ncols()
    }

    /// `Y(q, q̇, q̈)`, `nq × n_params`, for the model given to [`Regressor::new`].
    /// Inputs have [`Model::nq`] finite values each.
    pub fn compute(
        &mut self,
        model: &Model,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<&DMatrix<f64>> {
        check_sample(model, q, qd, qdd)?;
        check_len("regressor joints", self.x.len(), model.njoints())?;
        self.forward_pass(model, q, qd, qdd);
        self.y.fill(0.0);
        self.backward_pass(model);
        if self.set.has_drives() {
            self.drive_columns(model);
        }
        Ok(&self.y)
    }

    /// Equation (1): body velocities and accelerations.
    fn forward_pass(&mut self, model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) {
        let a0 = Motion::new(-model.gravity(), Vector3::zeros());
        for (i, j) in model.joints().iter().enumerate() {
            let x = j.parent_from_child(j.value(q));
            let m = j.coupling.multiplier;
            let (qdi, qddi) = (m * qd[j.coupling.index], m * qdd[j.coupling.index]);
            let (v_parent, a_parent) = match j.parent {
                Some(p) => (
                    self.v[p].inverse_transform(&x),
                    self.a[p].inverse_transform(&x),
                ),
                None => (Motion::zero(), a0.inverse_transform(&x)),
            };
            let vj = self.s[i] * qdi;
            let v = v_parent + vj;
            self.a[i] = a_parent + self.s[i] * qddi + v.cross(&vj);
            self.v[i] = v;
            self.x[i] = x;
            self.qd[i] = qdi;
            self.qdd[i] = qddi;
        }
    }

    /// Equations (2) and (3): each body's 6×10 block, carried to every ancestor.
    fn backward_pass(&mut self, model: &Model) {
        let joints = model.joints();
        for i in 0..joints.len() {
            let mut block = body_block(&self.v[i], &self.a[i]);
            let mut j = i;
            loop {
                let (k, m) = (joints[j].coupling.index, joints[j].coupling.multiplier);
                for (c, f) in block.iter().enumerate() {
                    self.y[(k, i * LINK_PARAMETERS + c)] += m * self.s[j].dot(f);
                }
                let Some(p) = joints[j].parent else { break };
                for f in block.iter_mut() {
                    *f = f.transform(&self.x[j]);
                }
                j = p;
            }
        }
    }

    /// The drive columns `[q̈, q̇, [q̇ > 0], [q̇ < 0]]` of each joint (the smoothed Coulomb
    /// model of [`FrictionModel::Smooth`] gives `tanh(q̇/ε)` on each side instead of the step).
    fn drive_columns(&mut self, model: &Model) {
        let base = model.njoints() * LINK_PARAMETERS;
        for (i, j) in model.joints().iter().enumerate() {
            let (k, m) = (j.coupling.index, j.coupling.multiplier);
            let (qd, qdd) = (self.qd[i], self.qdd[i]);
            let c = base + i * DRIVE_PARAMETERS;
            if self.options.motor_inertia {
                self.y[(k, c)] += m * qdd;
            }
            let [viscous, positive, negative] = friction_columns(qd, self.options.friction);
            self.y[(k, c + 1)] += m * viscous;
            self.y[(k, c + 2)] += m * positive;
            self.y[(k, c + 3)] += m * negative;
        }
    }
}

/// The friction columns `[q̇, [q̇ > 0], [q̇ < 0]]` of one joint at joint rate `qd` (with
/// [`FrictionModel::Smooth`], `tanh(q̇/ε)` on each side instead of the step; zeros when
/// friction is off). Shared with the batched regressor.
pub(crate) fn friction_columns(qd: f64, friction: FrictionModel) -> [f64; 3] {
    match friction {
        FrictionModel::Off => [0.0; 3],
        FrictionModel::Exact => [
            qd,
            f64::from(u8::from(qd > 0.0)),
            f64::from(u8::from(qd < 0.0)),
        ],
        FrictionModel::Smooth { epsilon } => {
            let t = (qd / epsilon).tanh();
            if qd >= 0.0 {
                [qd, t, 0.0]
            } else {
                [qd, 0.0, -t]
            }
        }
    }
}

/// The 10 columns of `A(v, a)` in equation (2), each a body force.
fn body_block(v: &Motion, a: &Motion) -> [Force; LINK_PARAMETERS] {
    let (w, alpha) = (v.angular, a.angular);
    let at = a.linear + w.cross(&v.linear);
    let e = [Vector3::x(), Vector3::y(), Vector3::z()];
    let first_moment = |k: usize| {
        Force::new(
            alpha.cross(&e[k]) + w.cross(&w.cross(&e[k])),
            e[k].cross(&at),
        )
    };
    // Ī = Σ p·E_p over the symmetric basis E_xx, E_xy, E_xz, E_yy, E_yz, E_zz.
    let rotational = |r: usize, c: usize| {
        let ea = |x: &Vector3<f64>| {
            let mut out = Vector3::zeros();
            out[r] += x[c];
            if r != c {
                out[c] += x[r];
            }
            out
        };
        Force::new(Vector3::zeros(), ea(&alpha) + w.cross(&ea(&w)))
    };
    [
        Force::new(at, Vector3::zeros()),
        first_moment(0),
        first_moment(1),
        first_moment(2),
        rotational(0, 0),
        rotational(0, 1),
        rotational(0, 2),
        rotational(1, 1),
        rotational(1, 2),
        rotational(2, 2),
    ]
}

/// `Y(q, q̇, q̈)` in one call (allocates a [`Regressor`]; use that in loops).
pub fn regressor(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    options: DynamicsOptions,
) -> Result<DMatrix<f64>> {
    let mut r = Regressor::new(model, options)?;
    Ok(r.compute(model, q, qd, qdd)?.clone())
}

/// Samples per call of the batched regressor when a log's regressors are stacked.
const LOG_CHUNK: usize = 64;

/// Doubles of regressor blocks held at once (8 MB): a robot so large that fewer blocks than
/// lanes fit takes the single call, sample by sample.
const LOG_BUDGET: usize = 1 << 20;

/// The regressors of a whole log, a chunk of samples at a time through the batched kernel
/// ([`batch::regressor`](crate::batch::regressor), the samples in SIMD lanes), each sample's
/// `nq × n_params` block row-major. Inputs are checked as [`Regressor::compute`] checks them,
/// sample by sample in order, so that a bad sample is reported as the single call reports it.
pub(crate) struct LogRegressors<'a> {
    model: &'a Model,
    single: Regressor,
    batch: Option<crate::batch::BatchData>,
    /// Stacked `q`, `qd`, `qdd` of the current chunk.
    inputs: [Vec<f64>; 3],
    /// The chunk's blocks.
    out: Vec<f64>,
    /// The chunk's first sample and its count.
    first: usize,
    count: usize,
    chunk: usize,
}

impl<'a> LogRegressors<'a> {
    /// The stacker for `model` under `options` (the columns of [`Regressor::new`]).
    pub(crate) fn new(model: &'a Model, options: DynamicsOptions) -> Result<Self> {
        let single = Regressor::new(model, options)?;
        let block = model.nq() * single.n_params();
        let chunk = (LOG_BUDGET / block.max(1)).min(LOG_CHUNK);
        let batch = crate::batch::BatchData::new(model);
        let batch = (model.nq() > 0 && chunk >= batch.lanes()).then_some(batch);
        Ok(Self {
            model,
            single,
            batch,
            inputs: Default::default(),
            out: Vec::new(),
            first: 0,
            count: 0,
            chunk,
        })
    }

    /// The single regressor (its parameter set and size).
    pub(crate) fn regressor(&self) -> &Regressor {
        &self.single
    }

    /// `Y` of sample `s` of `(q, q̇, q̈)`, row-major `nq × n_params`. Samples are meant to be
    /// asked for in order: asking past the current chunk computes the next one from `s`.
    pub(crate) fn sample(
        &mut self,
        s: usize,
        [q, qd, qdd]: [&[DVector<f64>]; 3],
    ) -> Result<&[f64]> {
        let (nq, p) = (self.model.nq(), self.single.n_params());
        let Some(batch) = self.batch.as_mut() else {
            return self.one(s, [q, qd, qdd]);
        };
        if !(self.first..self.first + self.count).contains(&s) {
            // The valid samples from s on; the first invalid one starts a later chunk, which
            // reports it.
            check_sample(
                self.model,
                q[s].as_slice(),
                qd[s].as_slice(),
                qdd[s].as_slice(),
            )?;
            let end = (s + self.chunk).min(q.len());
            let mut count = 1;
            while s + count < end {
                let k = s + count;
                let ok = check_sample(
                    self.model,
                    q[k].as_slice(),
                    qd[k].as_slice(),
                    qdd[k].as_slice(),
                );
                if ok.is_err() {
                    break;
                }
                count += 1;
            }
            for (buf, x) in self.inputs.iter_mut().zip([q, qd, qdd]) {
                buf.clear();
                buf.extend(x[s..s + count].iter().flat_map(|v| v.iter().copied()));
            }
            self.out.resize(count * nq * p, 0.0);
            let [a, b, c] = &self.inputs;
            let options = *self.single.options();
            if crate::batch::regressor(self.model, batch, [a, b, c], &options, &mut self.out)
                .is_err()
            {
                // Inputs so large that some block overflows: the single call, which leaves
                // the overflow to the fit as it always did.
                self.count = 0;
                return self.one(s, [q, qd, qdd]);
            }
            (self.first, self.count) = (s, count);
        }
        let k = s - self.first;
        Ok(&self.out[k * nq * p..(k + 1) * nq * p])
    }

    /// Sample `s` by the single call, into the buffer of blocks.
    fn one(&mut self, s: usize, [q, qd, qdd]: [&[DVector<f64>]; 3]) -> Result<&[f64]> {
        let (nq, p) = (self.model.nq(), self.single.n_params());
        let y = self.single.compute(
            self.model,
            q[s].as_slice(),
            qd[s].as_slice(),
            qdd[s].as_slice(),
        )?;
        self.out.clear();
        self.out
            .extend((0..nq).flat_map(|k| (0..p).map(move |c| y[(k, c)])));
        self.count = 0;
        Ok(&self.out)
    }
}

/// The input checks of [`Regressor::compute`].
fn check_sample(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<()> {
    model.check_q("q", q)?;
    for (what, v) in [("qd", qd), ("qdd", qdd)] {
        check_len(what, v.len(), model.nq())?;
        check_finite(what, v)?;
    }
    Ok(())
}
