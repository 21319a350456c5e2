//! The constraints of the path parameterisation, as half-planes in `(u, x) = (s̈, ṡ²)`.
//!
//! Along the path `q̇ = q′·ṡ` and `q̈ = q′·s̈ + q″·ṡ²`, so (Pham & Pham 2018, §III, and
//! toppra's "collocation" discretisation: each constraint holds at the grid point itself, on
//! that point's `(u_i, x_i)`):
//!
//! ```text
//! (C1) velocity       |q′_j|·ṡ ≤ v_j            ⇔  x ≤ (v_j / |q′_j|)²
//! (C2) acceleration   −A_j ≤ q′_j·u + q″_j·x ≤ A_j
//! (C3) torque         −τ_j ≤ a_j·u + b_j·x + c_j ≤ τ_j,
//!        a = RNEA(q, 0, q′) − g(q) = M(q)·q′
//!        b = RNEA(q, q′, q″) − g(q) = M(q)·q″ + C(q, q′)·q′
//!        c = g(q)                                   (+ Coulomb, below)
//! (C4) end-effector speed  |J_v(q)·q′|·ṡ ≤ v_ee   ⇔  x ≤ (v_ee / |J_v·q′|)²
//! ```
//!
//! With drives ([`TorqueLimits::dynamics`]): the reflected motor inertia `G²·Jm` enters `M`,
//! hence `a` and `b` (the RNEA adds it); Coulomb friction is the constant `|G|·Tc` on the side
//! of the motion — `sign q̇_j = sign q′_j`, as `ṡ > 0` — and joins `c`. Viscous friction
//! `G²·B·q′_j·ṡ` is linear in `ṡ = √x`, which no half-plane in `(u, x)` holds exactly:
//! [`ViscousFriction::Omit`] leaves it out (the default; exact for rigid models and for
//! drives without viscous friction), [`ViscousFriction::BoundByVelocityLimit`] keeps it
//! conservatively by lowering both torque bounds at grid point `i` by `|G²·B·q′_j|·ṡ̄_i`, with
//! `ṡ̄_i` the largest path velocity the velocity constraints (C1, C4) allow there — so the
//! torque limits hold whatever `ṡ ≤ ṡ̄_i` the solution takes.

use super::lp2::HalfPlane;
use super::path_dynamics::{path_torque_coefficients, PathDynamicsScratch};
use crate::dynamics::{DynamicsOptions, FrictionModel};
use crate::error::{check_len, Error, Result};
use crate::kinematics::compute_ee_jacobian;
use crate::model::{Data, Model};

/// The largest `x = ṡ²` considered: a path velocity of 1e8 (toppra's `JVEL_MAXSD`), which
/// stands for "unbounded" where no constraint bounds the velocity, and keeps the arithmetic
/// finite.
pub const X_MAX: f64 = 1e16;

/// What to do with viscous friction, which is linear in `ṡ` (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ViscousFriction {
    /// Leave it out of the torque constraint (the default).
    #[default]
    Omit,
    /// Lower the torque bounds by its largest value under the path velocity limit; needs a
    /// velocity limit on every joint or an end-effector speed limit.
    BoundByVelocityLimit,
}

/// Joint torque limits `|τ_j| ≤ limits[j]` and the dynamics that produce τ.
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueLimits {
    /// One limit per joint (N·m or N), positive; `f64::INFINITY` for none.
    pub limits: Vec<f64>,
    /// Rigid bodies only ([`DynamicsOptions::RIGID`]), or with motor inertia and friction
    /// ([`DynamicsOptions::FULL`]).
    pub dynamics: DynamicsOptions,
    /// How viscous friction enters.
    pub viscous: ViscousFriction,
}

/// The constraints of one parameterisation; `None` leaves a family out. Per-joint limits are
/// symmetric, positive, and `f64::INFINITY` where a joint has none.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ToppConstraints {
    /// Joint speed limits `|q̇_j| ≤ velocity[j]` (rad/s or m/s), (C1).
    pub velocity: Option<Vec<f64>>,
    /// Joint acceleration limits `|q̈_j| ≤ acceleration[j]`, (C2).
    pub acceleration: Option<Vec<f64>>,
    /// Joint torque limits, (C3).
    pub torque: Option<TorqueLimits>,
    /// End-effector linear speed limit (m/s) at the tool point, (C4).
    pub ee_speed: Option<f64>,
}

impl ToppConstraints {
    /// The model's own limits: joint velocity, acceleration and effort (`qdlim`, `qddlim`,
    /// `taulim` or the URDF's), each family present when any joint has a value, the
    /// efforts scaled by `torque_scale` (1 for the rated torques); torques with `dynamics`.
    pub fn from_model(model: &Model, dynamics: DynamicsOptions, torque_scale: f64) -> Result<Self> {
        super::super::check_positive("torque scale", torque_scale)?;
        let family = |pick: &dyn Fn(usize) -> Option<f64>| {
            let v: Vec<Option<f64>> = (0..model.nq()).map(pick).collect();
            v.iter()
                .any(Option::is_some)
                .then(|| v.iter().map(|x| x.unwrap_or(f64::INFINITY)).collect())
        };
        let limits = |k: usize| model.dof_joint(k).limits;
        Ok(Self {
            velocity: family(&|k| limits(k).velocity),
            acceleration: family(&|k| limits(k).acceleration),
            torque: family(&|k| limits(k).effort.map(|e| e * torque_scale)).map(|limits| {
                TorqueLimits {
                    limits,
                    dynamics,
                    viscous: ViscousFriction::Omit,
                }
            }),
            ee_speed: None,
        })
    }

    /// Checks sizes (`nq` values per family) and that every limit is positive.
    pub fn validate(&self, nq: usize) -> Result<()> {
        let mut any = self.ee_speed.is_some();
        for (what, v) in [
            ("velocity limits", self.velocity.as_deref()),
            ("acceleration limits", self.acceleration.as_deref()),
            (
                "torque limits",
                self.torque.as_ref().map(|t| t.limits.as_slice()),
            ),
        ] {
            let Some(v) = v else { continue };
            any = true;
            check_len(what, v.len(), nq)?;
            if let Some(k) = v.iter().position(|x| x.is_nan() || *x <= 0.0) {
                return Err(Error::invalid(
                    what,
                    format!("element {k} is {} (must be > 0)", v[k]),
                ));
            }
        }
        if let Some(v) = self.ee_speed {
            super::super::check_positive("end-effector speed limit", v)?;
        }
        if !any {
            return Err(Error::invalid("constraints", "none given"));
        }
        if let Some(t) = &self.torque {
            t.dynamics.validate()?;
            let bounded = self.ee_speed.is_some()
                || self
                    .velocity
                    .as_ref()
                    .is_some_and(|v| v.iter().all(|x| x.is_finite()));
            if t.viscous == ViscousFriction::BoundByVelocityLimit && !bounded {
                return Err(Error::invalid(
                    "viscous friction",
                    "bounding it needs a velocity limit on every joint or an end-effector speed limit",
                ));
            }
        }
        Ok(())
    }
}

/// Scratch for the torque rows (sized by the model, so filling allocates nothing).
#[derive(Clone, Debug, Default)]
pub(crate) struct RowScratch {
    dynamics: PathDynamicsScratch,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    viscous: Vec<f64>,
}

impl RowScratch {
    pub fn resize(&mut self, nq: usize, joints: usize) {
        self.dynamics.resize(joints);
        for v in [&mut self.a, &mut self.b, &mut self.c, &mut self.viscous] {
            v.clear();
            v.resize(nq, 0.0);
        }
    }
}

/// Pushes `lo ≤ a·u + b·x + c ≤ hi` for `lo = −hi` as two half-planes; an infinite bound adds
/// nothing.
#[inline]
fn push_two_sided(rows: &mut Vec<HalfPlane>, a: f64, b: f64, c: f64, bound: f64) {
    if bound.is_finite() {
        rows.push(HalfPlane { a, b, g: bound - c });
        rows.push(HalfPlane {
            a: -a,
            b: -b,
            g: bound + c,
        });
    }
}

/// The largest `x` that (C1) and (C4) allow at a point.
fn velocity_bound(
    model: &Model,
    data: &mut Data,
    cons: &ToppConstraints,
    q: &[f64],
    dq: &[f64],
) -> Result<f64> {
    let mut x_hi = X_MAX;
    if let Some(v) = &cons.velocity {
        for (&d, &vj) in dq.iter().zip(v) {
            if d != 0.0 && vj.is_finite() {
                x_hi = x_hi.min((vj / d).powi(2));
            }
        }
    }
    if let Some(v) = cons.ee_speed {
        let j = compute_ee_jacobian(model, data, q)?;
        let mut w = [0.0; 3];
        for (k, &d) in dq.iter().enumerate() {
            for (r, wr) in w.iter_mut().enumerate() {
                *wr += j[(r, k)] * d;
            }
        }
        let speed = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        if speed > 0.0 {
            x_hi = x_hi.min((v / speed).powi(2));
        }
    }
    Ok(x_hi)
}

/// Fills `rows` with the half-planes (C2), (C3) of one grid point and returns the largest `x`
/// (C1), (C4) allow there.
pub(crate) fn fill_rows(
    model: &Model,
    data: &mut Data,
    cons: &ToppConstraints,
    point: (&[f64], &[f64], &[f64]),
    scratch: &mut RowScratch,
    rows: &mut Vec<HalfPlane>,
) -> Result<f64> {
    let (q, dq, ddq) = point;
    rows.clear();
    let x_hi = velocity_bound(model, data, cons, q, dq)?;
    if let Some(acc) = &cons.acceleration {
        for j in 0..dq.len() {
            push_two_sided(rows, dq[j], ddq[j], 0.0, acc[j]);
        }
    }
    if let Some(t) = &cons.torque {
        torque_coefficients(model, data, t, q, dq, ddq, scratch)?;
        let bounded_sd = x_hi.sqrt();
        let s = &*scratch;
        for j in 0..dq.len() {
            let margin = match t.viscous {
                ViscousFriction::Omit => 0.0,
                ViscousFriction::BoundByVelocityLimit => s.viscous[j].abs() * bounded_sd,
            };
            push_two_sided(rows, s.a[j], s.b[j], s.c[j], t.limits[j] - margin);
        }
    }
    Ok(x_hi)
}

/// `a`, `b`, `c` of (C3) and the viscous coefficient per unit `ṡ`, into `scratch`.
fn torque_coefficients(
    model: &Model,
    data: &mut Data,
    t: &TorqueLimits,
    q: &[f64],
    dq: &[f64],
    ddq: &[f64],
    s: &mut RowScratch,
) -> Result<()> {
    // Friction is added below, where its dependence on ṡ is known.
    model.check_q("q", q)?;
    path_torque_coefficients(
        model,
        data,
        (q, dq, ddq),
        t.dynamics.motor_inertia,
        &mut s.dynamics,
        &mut s.a,
        &mut s.b,
        &mut s.c,
    );
    s.viscous.fill(0.0);
    if t.dynamics.friction == FrictionModel::Off {
        return Ok(());
    }
    for j in model.joints() {
        let (k, m) = (j.coupling.index, j.coupling.multiplier);
        let joint_rate = m * dq[k];
        let g = j.drive.gear_ratio;
        let coulomb = if joint_rate > 0.0 {
            j.drive.coulomb[0]
        } else if joint_rate < 0.0 {
            j.drive.coulomb[1]
        } else {
            0.0
        };
        s.c[k] += m * g.abs() * coulomb;
        s.viscous[k] += m * g * g * j.drive.viscous * joint_rate;
    }
    Ok(())
}
