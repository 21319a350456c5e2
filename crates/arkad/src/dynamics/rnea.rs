//! Inverse dynamics by the recursive Newton-Euler algorithm, in body frames.
//!
//! Featherstone 2008, RBDA Table 5.1 (Luh, Walker & Paul 1980; Siciliano et al. 2009, §7.5):
//!
//! ```text
//! forward pass, i = 1..n:   x_i = λ(i)_X_i(q_i)                 (parent ← child)
//!   (1) v_i = x_i⁻¹·v_λ(i) + s_i·q̇_i                            v_0 = 0
//!   (2) a_i = x_i⁻¹·a_λ(i) + s_i·q̈_i + v_i × s_i·q̇_i            a_0 = [−g; 0]
//!   (3) f_i = I_i·a_i + v_i ×* I_i·v_i
//! backward pass, i = n..1:
//!   (4) τ_i = s_iᵀ·f_i,   f_λ(i) += x_i*·f_i
//! drive:  τ_i += G_i²·Jm_i·q̈_i + τ_f,i(q̇_i)
//! ```
//!
//! Gravity enters as an upward acceleration of the base (1), so no body needs a weight term.
//! Every vector lives in its body's frame, where `s_i` and `I_i` are constant.

use nalgebra::{DVector, Vector3};

use super::friction::joint_friction;
use super::{check_result, check_vector, AxisSubspace, DynamicsData, DynamicsOptions};
use crate::error::{Error, Result};
use crate::kinematics::forward::{for_each_parent_from_child, forward_pass as kinematics_pass};
use crate::model::{Data, Model};
use crate::spatial::{Force, Motion, SpatialInertia};

/// Where an external wrench acts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WrenchSite {
    /// The end-effector frame with the tool transform (the `world_from_ee` pose).
    EndEffector,
    /// The origin of a named frame, by index ([`Model::frame_index`]).
    Frame(usize),
}

/// A wrench `h_e = [f; μ]` that the robot exerts on its environment at a site, in world axes,
/// the moment taken about the site's origin (Siciliano et al. 2009, eq. 7.107). It costs the
/// joints `Jᵀ·h_e`, with J the site's world-aligned geometric Jacobian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExternalWrench {
    /// Where it acts.
    pub site: WrenchSite,
    /// Force (N).
    pub force: Vector3<f64>,
    /// Moment about the site's origin (N·m).
    pub moment: Vector3<f64>,
}

/// Inverse dynamics `τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q) + τ_f(q̇)` (without an external wrench).
///
/// `q`, `qd`, `qdd` have [`Model::nq`] values (rad, rad/s, rad/s² or m, m/s, m/s²); the result
/// (N·m or N) is `data.dynamics.tau`. With [`DynamicsOptions::RIGID`] the drive terms
/// `G²·Jm·q̈ + τ_f` are left out. RBDA Table 5.1, in body frames; allocates nothing.
///
/// ```
/// use arkad::dynamics::{rnea, DynamicsOptions};
/// let model = arkad::model::robots::builtin("puma560").unwrap();
/// let mut data = model.data();
/// let tau = rnea(&model, &mut data, &[0.0; 6], &[0.0; 6], &[0.0; 6], &DynamicsOptions::FULL).unwrap();
/// assert!(tau[1].abs() > 10.0); // the shoulder holds the arm up
/// ```
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    options: &DynamicsOptions,
) -> Result<&'a DVector<f64>> {
    check_inputs(model, q, qd, qdd, options)?;
    let d = &mut data.dynamics;
    d.consts.gather(qd, &mut d.joint.qd);
    d.consts.gather(qdd, &mut d.joint.qdd);
    forward_pass::<true, true>(model, d, q);
    backward_pass(model, d);
    finish(model, d, options);
    check_result(model, "τ", d.tau.as_slice(), &[("qd", qd), ("qdd", qdd)])?;
    Ok(&d.tau)
}

/// [`rnea`] with external wrenches: `τ = M·q̈ + C·q̇ + g + τ_f + Σ Jᵀ·h_e`. Also fills the
/// kinematics blocks of `data` (world poses).
pub fn rnea_with_wrenches<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    wrenches: &[ExternalWrench],
    options: &DynamicsOptions,
) -> Result<&'a DVector<f64>> {
    check_inputs(model, q, qd, qdd, options)?;
    for w in wrenches {
        if let WrenchSite::Frame(k) = w.site {
            if k >= model.frames().len() {
                return Err(Error::invalid(
                    "wrench site",
                    format!("frame {k} does not exist ({} frames)", model.frames().len()),
                ));
            }
        }
        crate::error::check_finite("wrench", w.force.as_slice())?;
        crate::error::check_finite("wrench", w.moment.as_slice())?;
    }
    kinematics_pass(model, data, q);
    let d = &mut data.dynamics;
    d.consts.gather(qd, &mut d.joint.qd);
    d.consts.gather(qdd, &mut d.joint.qdd);
    forward_pass::<true, true>(model, d, q);
    for w in wrenches {
        let (frame, tool) = match w.site {
            WrenchSite::EndEffector => (&model.frames()[model.ee_frame()], *model.tool()),
            WrenchSite::Frame(k) => (&model.frames()[k], crate::spatial::Transform::identity()),
        };
        let Some(i) = frame.parent else { continue };
        let world_from_body = &data.world_from_joint[i];
        let site = (world_from_body * frame.joint_from_frame * tool)
            .translation
            .vector;
        // The wrench moved to the world origin, then into body coordinates.
        let at_origin = Force::new(w.force, w.moment + site.cross(&w.force));
        d.body.f[i] += at_origin.inverse_transform(world_from_body);
    }
    backward_pass(model, d);
    finish(model, d, options);
    let mut largest = [0.0_f64];
    for w in wrenches {
        largest[0] = largest[0].max(w.force.amax()).max(w.moment.amax());
    }
    check_result(
        model,
        "τ",
        d.tau.as_slice(),
        &[("qd", qd), ("qdd", qdd), ("wrench", &largest)],
    )?;
    Ok(&d.tau)
}

/// Gravity torque `g(q)` = RNEA(q, 0, 0), into `data.dynamics.gravity`.
///
/// Computed in the world frame from composite masses and first moments: with `mC_i`, `hC_i`
/// the mass and first moment of body i's subtree, the subtree's weight is the wrench
/// `−F_i = [mC_i·g; hC_i × g]` and `g_i = S_iᵀ·F_i` (RBDA §5.3 with a = [−g; 0]).
pub fn gravity<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    kinematics_pass(model, data, q);
    let Data {
        world_from_joint,
        dynamics: d,
        ..
    } = data;
    let g = model.gravity();
    let (w, c) = (&mut d.world, &d.consts);
    for (i, x) in world_from_joint.iter().enumerate() {
        let body = &c.inertia[i];
        let h = &mut w.inertia[i];
        h.mass = body.mass;
        h.first_moment = x.rotation * body.first_moment + x.translation.vector * body.mass;
    }
    // The previous body's subtree mass and first moment when its parent is the next body
    // handled (a serial chain), kept in registers and added last, as in memory.
    let mut from_child: Option<(f64, Vector3<f64>)> = None;
    for (i, j) in model.joints().iter().enumerate().rev() {
        let (mut mass, mut h) = (w.inertia[i].mass, w.inertia[i].first_moment);
        if let Some((m, hc)) = from_child.take() {
            mass += m;
            h += hc;
            w.inertia[i].mass = mass;
            w.inertia[i].first_moment = h;
        }
        let s = c.axis[i].transform(&c.s[i], &world_from_joint[i]);
        d.joint.tau[i] = s.dot(&Force::new(-g * mass, g.cross(&h)));
        if let Some(p) = j.parent {
            if p + 1 == i {
                from_child = Some((mass, h));
            } else {
                w.inertia[p].mass += mass;
                w.inertia[p].first_moment += h;
            }
        }
    }
    d.gravity.fill(0.0);
    for (i, t) in d.joint.tau.iter().enumerate() {
        d.gravity[c.index[i]] += c.multiplier[i] * t;
    }
    check_result(model, "g(q)", d.gravity.as_slice(), &[])?;
    Ok(&d.gravity)
}

/// Nonlinear effects `h(q, q̇) = C(q, q̇)·q̇ + g(q)` = RNEA(q, q̇, 0) of the rigid bodies (no
/// friction), into `data.dynamics.nle`.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
) -> Result<&'a DVector<f64>> {
    model.check_q("q", q)?;
    check_vector(model, "qd", qd)?;
    let d = &mut data.dynamics;
    d.consts.gather(qd, &mut d.joint.qd);
    forward_pass::<true, false>(model, d, q);
    backward_pass(model, d);
    d.nle.fill(0.0);
    for (i, t) in d.joint.tau.iter().enumerate() {
        d.nle[d.consts.index[i]] += d.consts.multiplier[i] * t;
    }
    check_result(model, "h(q, q̇)", d.nle.as_slice(), &[("qd", qd)])?;
    Ok(&d.nle)
}

fn check_inputs(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    options: &DynamicsOptions,
) -> Result<()> {
    model.check_q("q", q)?;
    check_vector(model, "qd", qd)?;
    check_vector(model, "qdd", qdd)?;
    options.validate()
}

/// Equations (1)–(3), with velocity terms when `VEL` and joint accelerations when `ACC`
/// (read from `d.joint`).
#[inline]
pub(crate) fn forward_pass<const VEL: bool, const ACC: bool>(
    model: &Model,
    d: &mut DynamicsData,
    q: &[f64],
) {
    let DynamicsData {
        consts,
        joint,
        body,
        ..
    } = d;
    let a0 = Motion::new(-model.gravity(), Vector3::zeros());
    // The previous body's velocity and acceleration, kept in registers: on a serial chain they
    // are the parent's, and reading them back from the stores just made would wait on those.
    let (mut previous_v, mut previous_a) = (Motion::zero(), Motion::zero());
    for_each_parent_from_child(model, q, |i, j, _, x| {
        let (v, a) = match j.parent {
            Some(p) => {
                let (vp, ap) = if p + 1 == i {
                    (previous_v, previous_a)
                } else {
                    (body.v[p], body.a[p])
                };
                let v = if VEL {
                    vp.inverse_transform(&x)
                } else {
                    Motion::zero()
                };
                (v, ap.inverse_transform(&x))
            }
            None => (Motion::zero(), a0.inverse_transform(&x)),
        };
        let qd = if VEL { joint.qd[i] } else { 0.0 };
        let qdd = if ACC { joint.qdd[i] } else { 0.0 };
        let (s, inertia) = (&consts.s[i], &consts.inertia[i]);
        let (v, a, f) = match consts.axis[i] {
            AxisSubspace::Angular(0) => body_terms::<VEL, ACC, 0>(s, inertia, qd, qdd, v, a),
            AxisSubspace::Angular(1) => body_terms::<VEL, ACC, 1>(s, inertia, qd, qdd, v, a),
            AxisSubspace::Angular(2) => body_terms::<VEL, ACC, 2>(s, inertia, qd, qdd, v, a),
            AxisSubspace::Linear(0) => body_terms::<VEL, ACC, 3>(s, inertia, qd, qdd, v, a),
            AxisSubspace::Linear(1) => body_terms::<VEL, ACC, 4>(s, inertia, qd, qdd, v, a),
            AxisSubspace::Linear(2) => body_terms::<VEL, ACC, 5>(s, inertia, qd, qdd, v, a),
            _ => body_terms::<VEL, ACC, GENERAL>(s, inertia, qd, qdd, v, a),
        };
        body.x[i] = x;
        body.v[i] = v;
        body.a[i] = a;
        body.f[i] = f;
        (previous_v, previous_a) = (v, a);
    });
}

/// The code of [`static_axis`] for a subspace that is not a frame axis.
const GENERAL: usize = 6;

/// The subspace of code `AXIS`: 0–2 revolute about frame axis `AXIS`, 3–5 prismatic along
/// frame axis `AXIS − 3`, [`GENERAL`] any other (read from `s`). A constant, so that the
/// entries a frame axis picks are known when compiling: an index known only at run time sends
/// the vectors it indexes through the stack.
#[inline(always)]
fn static_axis<const AXIS: usize>() -> AxisSubspace {
    match AXIS {
        0..=2 => AxisSubspace::Angular(AXIS),
        3..=5 => AxisSubspace::Linear(AXIS - 3),
        _ => AxisSubspace::General,
    }
}

/// The joint's terms of equations (1)–(3) for body velocity `v` and acceleration `a` carried
/// from the parent (`x⁻¹·v_λ`, `x⁻¹·a_λ`): returns `(v_i, a_i, f_i)`.
#[inline(always)]
fn body_terms<const VEL: bool, const ACC: bool, const AXIS: usize>(
    s: &Motion,
    inertia: &SpatialInertia,
    qd: f64,
    qdd: f64,
    mut v: Motion,
    mut a: Motion,
) -> (Motion, Motion, Force) {
    let axis = static_axis::<AXIS>();
    if VEL {
        axis.add_scaled(s, qd, &mut v);
        a += axis.cross_scaled(&v, s, qd);
    }
    if ACC {
        axis.add_scaled(s, qdd, &mut a);
    }
    let mut f = inertia.mul_motion(&a);
    if VEL {
        f += v.cross_force(&inertia.mul_motion(&v));
    }
    (v, a, f)
}

/// `sᵀ·f` (equation 4), the entry a frame axis picks named in the code rather than indexed,
/// so that `f` stays in registers.
#[inline(always)]
fn joint_torque(axis: AxisSubspace, s: &Motion, f: &Force) -> f64 {
    match axis {
        AxisSubspace::Angular(0) => f.angular.x,
        AxisSubspace::Angular(1) => f.angular.y,
        AxisSubspace::Angular(2) => f.angular.z,
        AxisSubspace::Linear(0) => f.linear.x,
        AxisSubspace::Linear(1) => f.linear.y,
        AxisSubspace::Linear(2) => f.linear.z,
        _ => s.dot(f),
    }
}

/// Equation (4): joint torques into `d.joint.tau`, forces accumulated towards the root.
#[inline]
pub(crate) fn backward_pass(model: &Model, d: &mut DynamicsData) {
    let (body, joint, c) = (&mut d.body, &mut d.joint, &d.consts);
    // The force the previous body passes to its parent when that is the next body handled (a
    // serial chain): kept in registers rather than added to the parent's stored force and read
    // back at once. It is added last, as it would have been in memory.
    let mut from_child: Option<Force> = None;
    for (i, j) in model.joints().iter().enumerate().rev() {
        let mut f = body.f[i];
        if let Some(t) = from_child.take() {
            f += t;
        }
        body.f[i] = f;
        joint.tau[i] = joint_torque(c.axis[i], &c.s[i], &f);
        if let Some(p) = j.parent {
            let t = f.transform(&body.x[i]);
            if p + 1 == i {
                from_child = Some(t);
            } else {
                body.f[p] += t;
            }
        }
    }
}

/// Adds the drive terms and sums joint torques into `d.tau`.
fn finish<'a>(
    model: &Model,
    d: &'a mut DynamicsData,
    options: &DynamicsOptions,
) -> &'a DVector<f64> {
    let c = &d.consts;
    d.tau.fill(0.0);
    for (i, j) in model.joints().iter().enumerate() {
        let mut t = d.joint.tau[i] + joint_friction(&j.drive, d.joint.qd[i], options.friction);
        if options.motor_inertia {
            t += c.armature[i] * d.joint.qdd[i];
        }
        d.tau[c.index[i]] += c.multiplier[i] * t;
    }
    &d.tau
}
