//! Forward dynamics by the articulated-body algorithm (ABA).
//!
//! Featherstone 2008, RBDA Table 7.1 (Featherstone 1983), in body frames, with
//! `x_i = λ(i)_X_i(q_i)` (parent ← child) and `S_i`, `I_i` constant in body i's frame:
//!
//! ```text
//! pass 1, i = 1..n:  v_i = x_i⁻¹·v_λ(i) + S_i·q̇_i,   c_i = v_i × S_i·q̇_i
//!                    IA_i = I_i,   pA_i = v_i ×* I_i·v_i
//! pass 2, i = n..1:  U_i = IA_i·S_i,   D_i = S_iᵀ·U_i + G_i²·Jm_i,   u_i = τ_i − τ_f,i − S_iᵀ·pA_i
//!                    Ia = IA_i − U_i·U_iᵀ/D_i,   pa = pA_i + Ia·c_i + U_i·u_i/D_i
//!                    IA_λ(i) += x_i*·Ia·x_i⁻¹,   pA_λ(i) += x_i*·pa
//! pass 3, i = 1..n:  a_i = x_i⁻¹·a_λ(i) + c_i   (a_0 = [−g; 0]),
//!                    q̈_i = (u_i − U_iᵀ·a_i)/D_i,   a_i += S_i·q̈_i
//! ```
//!
//! Why body frames, not the world frame (where children's inertias add without a transform):
//! at the world origin a light wrist body far out on the arm has an inertia of size `m·|p|²`,
//! and `D_i = S_iᵀ·IA_i·S_i` — its own small inertia about its axis — is the difference of
//! such terms; the digits lost there (1e-4 of them on a mobile arm with 0.05 kg wrist links
//! 1.5 m from the origin) are amplified by every parent's projection `IA − U·Uᵀ/D`. In the
//! body's own frame nothing cancels (`tests/it/aba_precision.rs`).
//!
//! The motor inertia `G²·Jm` is a scalar added to `D_i` (what Pinocchio calls armature).

use nalgebra::{DVector, Matrix3};

use super::cholesky::forward_dynamics_cholesky;
use super::friction::joint_friction;
use super::{check_vector, singular_inertia, DynamicsOptions};
use crate::error::Result;
use crate::model::{Data, Model};
use crate::spatial::{ArticulatedInertia, Force, Motion, Transform};

/// Forward dynamics `q̈ = M⁻¹·(τ − h(q, q̇) − τ_f(q̇))` by the ABA, into `data.dynamics.qdd`.
///
/// `tau` (N·m or N) has [`Model::nq`] values. A model with mimic joints is solved by
/// [`forward_dynamics_cholesky`] instead (same result). An error if some joint moves no inertia
/// (M singular). Also fills the kinematics blocks of `data`; allocates nothing.
///
/// ```
/// use arkad::dynamics::{aba, rnea, DynamicsOptions};
/// let model = arkad::model::robots::builtin("puma560").unwrap();
/// let mut data = model.data();
/// let (q, qd, qdd) = ([0.1, 0.2, -0.3, 0.4, 0.5, 0.6], [0.5, -0.4, 0.3, 0.2, -0.1, 0.7], [1.0; 6]);
/// let o = DynamicsOptions::FULL;
/// let tau = rnea(&model, &mut data, &q, &qd, &qdd, &o).unwrap().clone();
/// let back = aba(&model, &mut data, &q, &qd, tau.as_slice(), &o).unwrap();
/// assert!(back.iter().all(|a| (a - 1.0).abs() < 1e-9));
/// ```
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    options: &DynamicsOptions,
) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    check_vector(model, "qd", qd)?;
    check_vector(model, "tau", tau)?;
    options.validate()?;
    if data.dynamics.consts.has_mimic {
        return forward_dynamics_cholesky(model, data, q, qd, tau, options);
    }
    passes(model, data, q, qd, tau, options)?;
    let d = &data.dynamics;
    super::check_result(model, "q̈", d.qdd.as_slice(), &[("qd", qd), ("tau", tau)])?;
    Ok(&d.qdd)
}

/// The three passes (RBDA Table 7.1) into `data.dynamics.qdd`, on the widest instruction set
/// this machine has: the same code, compiled once for AVX2 (three-operand VEX instructions,
/// 4-wide registers) and once for the target's baseline. Without fused multiply-adds and with
/// LLVM keeping every operation's order, both give the same bits.
#[inline(always)]
fn passes(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    options: &DynamicsOptions,
) -> Result<()> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, just detected.
        return unsafe { passes_avx2(model, data, q, qd, tau, options) };
    }
    passes_inline(model, data, q, qd, tau, options)
}

/// [`passes_inline`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn passes_avx2(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    options: &DynamicsOptions,
) -> Result<()> {
    passes_inline(model, data, q, qd, tau, options)
}

/// The passes themselves.
#[inline(always)]
fn passes_inline(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    options: &DynamicsOptions,
) -> Result<()> {
    // The kinematics pass first (its sines and cosines in blocks), then the velocity pass as
    // a plain loop, which compiles into the AVX2 instantiation as a whole.
    crate::kinematics::forward::forward_pass(model, data, q);
    let Data {
        parent_from_joint,
        dynamics: d,
        ..
    } = data;
    let (b, ab, c) = (&mut d.body, &mut d.articulated, &d.consts);
    let joints = model.joints();
    for (i, j) in joints.iter().enumerate() {
        let x = &parent_from_joint[i];
        let mut v = match j.parent {
            Some(p) => b.v[p].inverse_transform(x),
            None => Motion::zero(),
        };
        let (s, axis) = (&c.s[i], c.axis[i]);
        axis.add_scaled(s, qd[i], &mut v);
        let inertia = &c.inertia[i];
        b.v[i] = v;
        ab.c[i] = axis.cross_scaled(&v, s, qd[i]);
        ab.ia[i] = ArticulatedInertia::from_rigid(inertia);
        ab.pa[i] = v.cross_force(&inertia.mul_motion(&v));
        ab.u[i] = tau[i] - joint_friction(&j.drive, qd[i], options.friction);
    }
    for (i, j) in joints.iter().enumerate().rev() {
        let s = &c.s[i];
        let u_force = c.axis[i].articulated_times(&ab.ia[i], s);
        let dd = c.axis[i].dot(s, &u_force)
            + if options.motor_inertia {
                c.armature[i]
            } else {
                0.0
            };
        if !(dd > 0.0) {
            return Err(singular_inertia(model, i, true));
        }
        let u = ab.u[i] - c.axis[i].dot(s, &ab.pa[i]);
        (ab.u_force[i], ab.d[i], ab.u[i]) = (u_force, dd, u);
        if let Some(p) = j.parent {
            let ia = project(&ab.ia[i], &u_force, 1.0 / dd);
            let pa = ab.pa[i] + ia.mul_motion(&ab.c[i]) + u_force * (u / dd);
            let x = &parent_from_joint[i];
            let moved = to_parent(&ia, x);
            ab.ia[p] += moved;
            ab.pa[p] += pa.transform(x);
        }
    }
    let a0 = Motion::new(-model.gravity(), nalgebra::Vector3::zeros());
    for (i, j) in joints.iter().enumerate() {
        let ap = match j.parent {
            Some(p) => b.a[p],
            None => a0,
        };
        let a = ap.inverse_transform(&parent_from_joint[i]) + ab.c[i];
        let qdd = (ab.u[i] - a.dot(&ab.u_force[i])) / ab.d[i];
        let mut a = a;
        c.axis[i].add_scaled(&c.s[i], qdd, &mut a);
        b.a[i] = a;
        d.qdd[i] = qdd;
    }
    Ok(())
}

/// A symmetric 3×3 matrix from its upper triangle `e(i, j)`, `i ≤ j`: the lower triangle is
/// the mirror, so the result is exactly symmetric and nothing below the diagonal is computed.
#[inline(always)]
fn symmetric(e: impl Fn(usize, usize) -> f64) -> Matrix3<f64> {
    let (xy, xz, yz) = (e(0, 1), e(0, 2), e(1, 2));
    Matrix3::new(e(0, 0), xy, xz, xy, e(1, 1), yz, xz, yz, e(2, 2))
}

/// The projection `IA − k·U·Uᵀ` (RBDA eq. 7.39, `k = 1/D`) on the 21 distinct entries of the
/// symmetric 6×6: the upper triangles of the blocks A and D, and all of B.
#[inline(always)]
pub(super) fn project(ia: &ArticulatedInertia, u: &Force, k: f64) -> ArticulatedInertia {
    let (l, n) = (u.linear * k, &u.angular);
    let (ul, un) = (&u.linear, n * k);
    ArticulatedInertia {
        a: symmetric(|i, j| ia.a[(i, j)] - l[i] * ul[j]),
        b: ia.b - l * n.transpose(),
        d: symmetric(|i, j| ia.d[(i, j)] - un[i] * n[j]),
    }
}

/// `R·S·Rᵀ` for a symmetric S: `T = R·S`, then only the upper triangle of `T·Rᵀ`.
#[inline(always)]
fn rotate_symmetric(r: &Matrix3<f64>, s: &Matrix3<f64>) -> Matrix3<f64> {
    let t = r * s;
    symmetric(|i, j| t[(i, 0)] * r[(j, 0)] + t[(i, 1)] * r[(j, 1)] + t[(i, 2)] * r[(j, 2)])
}

/// The articulated inertia of a child in its parent's frame, `x*·IA·x⁻¹` with
/// `x = parent_from_child = (R, p)` (RBDA eq. 2.66), written for its structure rather than
/// as 6×6 products. With the blocks rotated, `A' = R·A·Rᵀ`, `B' = R·B·Rᵀ`, `D' = R·D·Rᵀ`,
/// and `P = S(p)`: `x* = [[1, 0], [P, 1]]·diag(R, R)` and `x⁻¹ = diag(Rᵀ, Rᵀ)·[[1, −P], [0, 1]]`,
/// so
///
/// ```text
/// A_p = A',   B_p = B' − A'·P,   D_p = D' + P·B_p − B'ᵀ·P
/// ```
///
/// where row r of `A'·P` is `(a'_r × p)ᵀ` (A' symmetric), column j of `P·B_p` is
/// `p × b_p,j`, and row i of `B'ᵀ·P` is `(b'_i × p)ᵀ` (`b'_i` column i of B'): cross products,
/// not 3×3 products, and of D_p only the upper triangle (it is symmetric).
#[inline(always)]
pub(super) fn to_parent(ia: &ArticulatedInertia, x: &Transform) -> ArticulatedInertia {
    let r: &Matrix3<f64> = x.rotation.matrix();
    let p = &x.translation.vector;
    let a = rotate_symmetric(r, &ia.a);
    let b = r * ia.b * r.transpose();
    let d = rotate_symmetric(r, &ia.d);
    let mut bp = b;
    for k in 0..3 {
        let ap = a.column(k).cross(p);
        for j in 0..3 {
            bp[(k, j)] -= ap[j];
        }
    }
    let pb = Matrix3::from_columns(&[
        p.cross(&bp.column(0)),
        p.cross(&bp.column(1)),
        p.cross(&bp.column(2)),
    ]);
    let bt = Matrix3::from_rows(&[
        b.column(0).cross(p).transpose(),
        b.column(1).cross(p).transpose(),
        b.column(2).cross(p).transpose(),
    ]);
    ArticulatedInertia {
        a,
        b: bp,
        d: symmetric(|i, j| d[(i, j)] + pb[(i, j)] - bt[(i, j)]),
    }
}
