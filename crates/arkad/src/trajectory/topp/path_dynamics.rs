//! The torque coefficients of (C3) at one grid point, by one fused Newton-Euler pass.
//!
//! Along the path, `τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q)` with `q̇ = q′·ṡ`, `q̈ = q′·s̈ + q″·ṡ²` is
//! `a·s̈ + b·ṡ² + c` (Pham & Pham 2018, eq. 5), and each coefficient is one RNEA (Featherstone
//! 2008, RBDA Table 5.1) by the linearity of τ in `q̈`, in `q̇ ⊗ q̇` and in gravity:
//!
//! ```text
//! (D1) a = M·q′            = RNEA(q, 0,  q′)  without gravity
//! (D2) b = M·q″ + C(q,q′)·q′ = RNEA(q, q′, q″)  without gravity
//! (D3) c = g(q)            = RNEA(q, 0,  0)   with gravity
//! ```
//!
//! The three share the joint transforms `λ(i)_X_i(q)` — the sines and cosines that cost most
//! of an RNEA — so one forward pass carries three accelerations and one velocity, and one
//! backward pass three forces:
//!
//! ```text
//! forward, i = 1..n:   v_i  = X⁻¹·v_λ  + s_i·q′_i
//!                      α_i  = X⁻¹·α_λ  + s_i·q′_i                      (D1)
//!                      β_i  = X⁻¹·β_λ  + s_i·q″_i + v_i × s_i·q′_i      (D2)
//!                      γ_i  = X⁻¹·γ_λ,  γ_0 = [−g; 0]                  (D3)
//!                      f_α = I·α,  f_β = I·β + v ×* I·v,  f_γ = I·γ
//! backward, i = n..1:  (a, b, c)_i = s_iᵀ·(f_α, f_β, f_γ),  f_λ += X*·f
//! drive:               a_i += G²·Jm·q′_i,  b_i += G²·Jm·q″_i  (motor inertia, when asked)
//! ```
//!
//! The same sums as three separate RNEA calls, in a third of the transforms.

use crate::model::{Data, Model};
use crate::spatial::{Force, Motion, Transform};
use nalgebra::Vector3;

/// Per-joint scratch of the fused pass (sized by the model's joint count).
#[derive(Clone, Debug, Default)]
pub(crate) struct PathDynamicsScratch {
    /// Joint-level `q′_i`, `q″_i` (coupling applied).
    dq: Vec<f64>,
    ddq: Vec<f64>,
    x: Vec<Transform>,
    v: Vec<Motion>,
    alpha: Vec<Motion>,
    beta: Vec<Motion>,
    gamma: Vec<Motion>,
    f_alpha: Vec<Force>,
    f_beta: Vec<Force>,
    f_gamma: Vec<Force>,
}

impl PathDynamicsScratch {
    /// Sizes the scratch for `joints` joints (allocating only when growing).
    pub fn resize(&mut self, joints: usize) {
        self.dq.resize(joints, 0.0);
        self.ddq.resize(joints, 0.0);
        self.x.resize(joints, Transform::identity());
        for m in [
            &mut self.v,
            &mut self.alpha,
            &mut self.beta,
            &mut self.gamma,
        ] {
            m.resize(joints, Motion::zero());
        }
        for f in [&mut self.f_alpha, &mut self.f_beta, &mut self.f_gamma] {
            f.resize(joints, Force::zero());
        }
    }
}

/// Writes `a`, `b`, `c` of (D1)–(D3) (each `nq` values) for the point `(q, q′, q″)`; the
/// reflected motor inertia enters `a` and `b` when `motor_inertia`. Inputs are checked by the
/// caller; allocates nothing once `scratch` is sized.
#[allow(clippy::too_many_arguments)]
pub(crate) fn path_torque_coefficients(
    model: &Model,
    data: &Data,
    point: (&[f64], &[f64], &[f64]),
    motor_inertia: bool,
    scratch: &mut PathDynamicsScratch,
    a: &mut [f64],
    b: &mut [f64],
    c: &mut [f64],
) {
    let (q, dq, ddq) = point;
    let consts = &data.dynamics.consts;
    consts.gather(dq, &mut scratch.dq);
    consts.gather(ddq, &mut scratch.ddq);
    forward_pass(model, data, q, scratch);
    backward_pass(model, scratch);
    for v in [&mut *a, &mut *b, &mut *c] {
        v.fill(0.0);
    }
    let w = &*scratch;
    for i in 0..model.njoints() {
        let s = &consts.s[i];
        let (mut ta, mut tb) = (s.dot(&w.f_alpha[i]), s.dot(&w.f_beta[i]));
        if motor_inertia {
            ta += consts.armature[i] * w.dq[i];
            tb += consts.armature[i] * w.ddq[i];
        }
        let (k, m) = (consts.index[i], consts.multiplier[i]);
        a[k] += m * ta;
        b[k] += m * tb;
        c[k] += m * s.dot(&w.f_gamma[i]);
    }
}

/// The forward recursion of the module docs: transforms, `v`, `α`, `β`, `γ` and the body forces.
#[inline]
fn forward_pass(model: &Model, data: &Data, q: &[f64], w: &mut PathDynamicsScratch) {
    let consts = &data.dynamics.consts;
    let gamma0 = Motion::new(-model.gravity(), Vector3::zeros());
    for (i, j) in model.joints().iter().enumerate() {
        let x = j.parent_from_child(j.value(q));
        let (v_p, alpha_p, beta_p, gamma_p) = match j.parent {
            Some(p) => (
                w.v[p].inverse_transform(&x),
                w.alpha[p].inverse_transform(&x),
                w.beta[p].inverse_transform(&x),
                w.gamma[p].inverse_transform(&x),
            ),
            None => (
                Motion::zero(),
                Motion::zero(),
                Motion::zero(),
                gamma0.inverse_transform(&x),
            ),
        };
        let s = consts.s[i];
        let vj = s * w.dq[i];
        let v = v_p + vj;
        let alpha = alpha_p + vj;
        let beta = beta_p + s * w.ddq[i] + v.cross(&vj);
        let inertia = &consts.inertia[i];
        w.f_alpha[i] = inertia.mul_motion(&alpha);
        w.f_beta[i] = inertia.mul_motion(&beta) + v.cross_force(&inertia.mul_motion(&v));
        w.f_gamma[i] = inertia.mul_motion(&gamma_p);
        w.x[i] = x;
        w.v[i] = v;
        w.alpha[i] = alpha;
        w.beta[i] = beta;
        w.gamma[i] = gamma_p;
    }
}

/// The backward recursion: each subtree's three forces carried to the parent.
#[inline]
fn backward_pass(model: &Model, w: &mut PathDynamicsScratch) {
    for (i, j) in model.joints().iter().enumerate().rev() {
        if let Some(p) = j.parent {
            let x = &w.x[i];
            let (fa, fb, fg) = (
                w.f_alpha[i].transform(x),
                w.f_beta[i].transform(x),
                w.f_gamma[i].transform(x),
            );
            w.f_alpha[p] += fa;
            w.f_beta[p] += fb;
            w.f_gamma[p] += fg;
        }
    }
}
