//! The batched dynamic regressor `Y(q, q̇, q̈)` of `N` samples, the samples in SIMD lanes.
//!
//! The passes of the single [`Regressor`](crate::identification::Regressor) (Atkeson, An &
//! Hollerbach 1986; Featherstone 2008, RBDA Table 5.1; the equations are numbered as there):
//!
//! ```text
//! (1) forward, i = 1..n:  v_i = x_i⁻¹·v_λ(i) + s_i·q̇_i,  a_i = x_i⁻¹·a_λ(i) + v_i × s_i·q̇_i + s_i·q̈_i
//! (2) body i's 10 columns A(v_i, a_i), each a body force (ã = a_lin + ω × v_lin, α = a_ang):
//!       mass:           [ã; 0]
//!       first moment k: [α × e_k + ω × (ω × e_k);  e_k × ã]
//!       rotational E:   [0;  E·α + ω × (E·ω)]      (E over the symmetric basis xx, xy, … zz)
//! (3) Y[k_j, cols of i] += m_j·s_jᵀ·(ʲX_i*·A_i)   for j = i, λ(i), λ(λ(i)), …
//! drive (per joint):  [q̈, q̇, [q̇ > 0], [q̇ < 0]] in the joint's four drive columns
//! ```
//!
//! The six rotational columns have no linear part, and a force transform keeps a zero linear
//! part zero (`f_A = R·0`, `n_A = R·n + p × 0`): they travel up the chain as torques alone,
//! a rotation each, where the single call transforms whole forces of zeros (the same numbers).
//! Each sample's `nq × n_params` block is written row-major, as the single call's matrix reads
//! row by row.

use super::dispatch::{Block, Kernel};
use super::lane::{Force, Motion, Vec3, V};
use super::rnea::{add_subspace, cross_subspace, cyclic, subspace_dot};
use super::{fk, BatchData, Consts, Io, Subspace};
use crate::dynamics::DynamicsOptions;
use crate::error::Result;
use crate::identification::params::{ParameterSet, DRIVE_PARAMETERS, LINK_PARAMETERS};
use crate::identification::regressor::friction_columns;
use crate::model::Model;

/// The regressors of `N` samples, as [`Regressor::compute`](crate::identification::Regressor::compute)
/// for a regressor made with `options` (its columns: [`ParameterSet::for_options`]): `q`,
/// `qd`, `qdd` are `N × nq` row-major; `out` gets `N` blocks of `nq × n_params`, each
/// row-major (`out[s·nq·p + k·p + c]` is `Y[k, c]` of sample `s`). An error names the sample
/// (configuration) and element of a non-finite input, or the sample whose regressor
/// overflows.
///
/// ```
/// use arkad::batch::{self, BatchData};
/// use arkad::dynamics::DynamicsOptions;
/// use arkad::identification::Regressor;
/// let model = arkad::model::robots::builtin("puma560").unwrap();
/// let mut b = BatchData::new(&model);
/// let (q, qd, qdd) = (vec![0.2; 12], vec![0.3; 12], vec![-0.1; 12]); // two samples
/// let mut single = Regressor::new(&model, DynamicsOptions::FULL).unwrap();
/// let p = single.n_params();
/// let mut y = vec![0.0; 2 * 6 * p];
/// batch::regressor(&model, &mut b, [&q, &qd, &qdd], &DynamicsOptions::FULL, &mut y).unwrap();
/// let one = single.compute(&model, &q[6..], &qd[6..], &qdd[6..]).unwrap();
/// assert!((y[6 * p + 2 * p + 5] - one[(2, 5)]).abs() < 1e-12);
/// ```
pub fn regressor(
    model: &Model,
    batch: &mut BatchData,
    [q, qd, qdd]: [&[f64]; 3],
    options: &DynamicsOptions,
    out: &mut [f64],
) -> Result<()> {
    let width = model.nq() * ParameterSet::for_options(options).count(model);
    let (n, _) = super::check_states(
        model,
        batch,
        [("q", q), ("qd", qd), ("qdd", qdd)],
        options,
        (out, width),
    )?;
    let mut io = Io::new(model, n, q, out);
    (io.qd, io.third, io.options) = (qd, qdd, *options);
    batch.run::<Regressor>(&mut io)?;
    super::check_rows(io.out, width, "Y", &[("q", q), ("qd", qd), ("qdd", qdd)])
}

/// The batched regressor kernel.
pub(crate) struct Regressor;

impl Kernel for Regressor {
    #[inline(always)]
    fn run<const L: usize, const F: bool>(
        c: &Consts,
        s: &mut Block<L, F>,
        io: &mut Io,
    ) -> Result<()> {
        let nq = c.nq;
        let set = ParameterSet::for_options(&io.options);
        let p = set.count(io.model);
        let width = nq * p;
        let a0 = c.base_acceleration();
        for first in (0..io.n).step_by(L) {
            let lanes = L.min(io.n - first);
            io.gather_state(c, first, lanes, s);
            forward_pass(c, s, &a0);
            let rows = &mut io.out[width * first..width * (first + lanes)];
            rows.fill(0.0);
            for i in 0..c.joints.len() {
                link_columns(c, s, i, p, rows);
            }
            if set.has_drives() {
                drive_columns(c, s, &io.options, p, rows);
            }
        }
        Ok(())
    }
}

/// Equation (1): `x`, `v`, `a` of every body.
#[inline(always)]
fn forward_pass<const L: usize, const F: bool>(c: &Consts, s: &mut Block<L, F>, a0: &Motion<L, F>) {
    for (i, j) in c.joints.iter().enumerate() {
        let x = fk::parent_from_child(j, s.theta[i]);
        let (mut v, mut a) = match j.parent {
            Some(p) => (s.v[p].inverse_transform(&x), s.a[p].inverse_transform(&x)),
            None => (Motion::zero(), a0.inverse_transform(&x)),
        };
        let qd = s.qd[i];
        add_subspace(&mut v, &j.s, qd);
        add_subspace(&mut a, &j.s, s.third[i]);
        a = a.add(&cross_subspace(&v, &j.s, qd));
        s.x[i] = x;
        s.v[i] = v;
        s.a[i] = a;
    }
}

/// `u × e_k`.
#[inline(always)]
fn cross_unit<const L: usize, const F: bool>(u: &Vec3<L, F>, k: usize) -> Vec3<L, F> {
    let (a, b) = cyclic(k);
    let mut r = Vec3::zero();
    r.0[a] = u.0[b];
    r.0[b] = -u.0[a];
    r
}

/// `E·x` for the symmetric basis matrix `E` with ones at `(r, c)` and `(c, r)`.
#[inline(always)]
fn basis_times<const L: usize, const F: bool>(x: &Vec3<L, F>, r: usize, c: usize) -> Vec3<L, F> {
    let mut out = Vec3::zero();
    out.0[r] += x.0[c];
    if r != c {
        out.0[c] += x.0[r];
    }
    out
}

/// The index pairs of the rotational parameters, in π order (xx, xy, xz, yy, yz, zz).
const ROTATIONAL: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

/// `sᵀ·[0; n]`.
#[inline(always)]
fn torque_dot<const L: usize, const F: bool>(s: &Subspace, n: &Vec3<L, F>) -> V<L, F> {
    match *s {
        Subspace::Linear(_) => V::zero(),
        Subspace::Angular(i) => n.0[i],
        Subspace::General(_, ang) => Vec3::splat(&ang).dot(n),
    }
}

/// Equations (2) and (3) for body `i`: its ten columns, carried to every ancestor and added
/// into the ancestors' rows of each lane's block in `rows`.
#[inline(always)]
fn link_columns<const L: usize, const F: bool>(
    c: &Consts,
    s: &Block<L, F>,
    i: usize,
    p: usize,
    rows: &mut [f64],
) {
    let (v, a) = (&s.v[i], &s.a[i]);
    let (w, alpha) = (v.ang, a.ang);
    let at = a.lin + w.cross(&v.lin);
    // The mass and first-moment columns (whole forces), the rotational ones (torques).
    let mut forces = [Force {
        lin: at,
        ang: Vec3::zero(),
    }; 4];
    for (k, f) in forces[1..].iter_mut().enumerate() {
        f.lin = cross_unit(&alpha, k) + w.cross(&cross_unit(&w, k));
        f.ang = -cross_unit(&at, k);
    }
    let mut torques =
        ROTATIONAL.map(|(r, col)| basis_times(&alpha, r, col) + w.cross(&basis_times(&w, r, col)));
    let width = c.nq * p;
    let mut j = i;
    loop {
        let joint = &c.joints[j];
        let m = V::splat(joint.multiplier);
        let mut y = [V::zero(); LINK_PARAMETERS];
        for (o, f) in y.iter_mut().zip(&forces) {
            *o = m * subspace_dot(&joint.s, f);
        }
        for (o, n) in y[4..].iter_mut().zip(&torques) {
            *o = m * torque_dot(&joint.s, n);
        }
        let at = joint.index * p + i * LINK_PARAMETERS;
        for (l, block) in rows.chunks_exact_mut(width).enumerate() {
            for (o, x) in block[at..at + LINK_PARAMETERS].iter_mut().zip(&y) {
                *o += x.0[l];
            }
        }
        let Some(parent) = joint.parent else { break };
        let x = &s.x[j];
        for f in &mut forces {
            *f = f.transform(x);
        }
        for n in &mut torques {
            *n = x.r.mul_vec(n);
        }
        j = parent;
    }
}

/// The drive columns `[q̈, q̇, [q̇ > 0], [q̇ < 0]]` of each joint, lane by lane, as the single
/// call fills them.
#[inline(always)]
fn drive_columns<const L: usize, const F: bool>(
    c: &Consts,
    s: &Block<L, F>,
    options: &DynamicsOptions,
    p: usize,
    rows: &mut [f64],
) {
    let base = c.joints.len() * LINK_PARAMETERS;
    let width = c.nq * p;
    for (i, j) in c.joints.iter().enumerate() {
        let at = j.index * p + base + i * DRIVE_PARAMETERS;
        for (l, block) in rows.chunks_exact_mut(width).enumerate() {
            let cols = &mut block[at..at + DRIVE_PARAMETERS];
            if options.motor_inertia {
                cols[0] += j.multiplier * s.third[i].0[l];
            }
            let friction = friction_columns(s.qd[i].0[l], options.friction);
            for (o, x) in cols[1..].iter_mut().zip(friction) {
                *o += j.multiplier * x;
            }
        }
    }
}
