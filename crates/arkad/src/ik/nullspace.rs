//! Secondary goals of redundant arms (Panda, iiwa), pursued in the null space of the task.
//!
//! Redundancy resolution `q̇ = J†·v + (I − J†J)·q̇₀` with `q̇₀ = k₀·(∂w/∂q)ᵀ` (Siciliano et al.
//! 2009, §3.5.1, eq. 3.54; Liégeois 1977), for an objective w to increase:
//!
//! - [`SecondaryObjective::Posture`]: `w = −½‖q − q_pref‖²`, stay near a preferred posture;
//! - [`SecondaryObjective::JointLimits`]: `w = −(1/2n)·Σ((q_i − q̄_i)/(q_iM − q_im))²`, away from
//!   the limits (eq. 3.57);
//! - [`SecondaryObjective::Manipulability`]: Yoshikawa's `w = √det(J·Jᵀ)` (eq. 3.56), away from
//!   singularities;
//! - [`SecondaryObjective::CollisionAvoidance`]: `w = −½ Σ_k max(0, d₀ − d_k)²` over the
//!   collision pairs closer than the activation distance d₀, away from collisions (the
//!   "avoid collision" goal of §3.5.1; [`CollisionAvoidance`]).
//!
//! In IK the primary task is first solved to tolerance; then each refinement step moves along
//! `(I − J†J)·k₀·∇w` (the projector from the SVD of the task Jacobian, so the first-order change
//! of the task is zero), re-converges the task from there with the numeric solver, and keeps
//! the new configuration only if it still meets the tolerances and w increased — so the
//! returned solution always satisfies the task, and the secondary goal only chooses among the
//! solutions. The step is halved after a failed step and the refinement ends when it falls
//! below 1e-9 rad or after `iterations` steps.

use nalgebra::DVector;

use super::numeric::{NumericSettings, NumericSolver};
use crate::collision::{AvoidanceData, CollisionAvoidance};
use crate::error::{check_finite, check_len, Error, Result};
use crate::kinematics::redundancy::{joint_limit_gradient, manipulability_gradient};
use crate::kinematics::{TaskSpace, RANK_TOLERANCE};
use crate::model::{Data, Model};
use crate::spatial::Transform;

/// What the null-space motion increases.
#[derive(Debug, Clone, PartialEq)]
pub enum SecondaryObjective {
    /// Stay near this configuration (length nq).
    Posture(DVector<f64>),
    /// Stay away from the joint limits.
    JointLimits,
    /// Stay away from singularities (Yoshikawa's manipulability of the task rows).
    Manipulability,
    /// Keep the collision pairs apart, pushing those closer than the activation distance.
    CollisionAvoidance(CollisionAvoidance),
}

/// A secondary goal and how hard to pursue it.
#[derive(Debug, Clone, PartialEq)]
pub struct SecondaryGoal {
    /// The objective.
    pub objective: SecondaryObjective,
    /// The gain k₀ of `q̇₀ = k₀·∇w` (default 1 for posture; the other objectives have small
    /// gradients, default 20 for joint limits, 5 for manipulability and 50 for collision
    /// avoidance).
    pub gain: f64,
    /// Refinement steps after the task converged (default 30).
    pub iterations: usize,
}

impl SecondaryGoal {
    /// Stay near `q_preferred`.
    pub fn posture(q_preferred: DVector<f64>) -> Self {
        Self {
            objective: SecondaryObjective::Posture(q_preferred),
            gain: 1.0,
            iterations: 30,
        }
    }

    /// Stay away from the joint limits.
    pub fn joint_limits() -> Self {
        Self {
            objective: SecondaryObjective::JointLimits,
            gain: 20.0,
            iterations: 30,
        }
    }

    /// Stay away from singularities.
    pub fn manipulability() -> Self {
        Self {
            objective: SecondaryObjective::Manipulability,
            gain: 5.0,
            iterations: 30,
        }
    }

    /// Keep the collision pairs of `avoidance` apart.
    pub fn collision_avoidance(avoidance: CollisionAvoidance) -> Self {
        Self {
            objective: SecondaryObjective::CollisionAvoidance(avoidance),
            gain: 50.0,
            iterations: 30,
        }
    }

    /// The buffers of [`gradient`](Self::gradient) (empty unless the objective needs some).
    pub fn data(&self) -> SecondaryData {
        SecondaryData {
            avoidance: match &self.objective {
                SecondaryObjective::CollisionAvoidance(a) => Some(a.data()),
                _ => None,
            },
        }
    }

    /// Checks the gain, for a posture its length and values, for collision avoidance that the
    /// checker is one of `model`.
    pub fn validate(&self, model: &Model) -> Result<()> {
        if !(self.gain.is_finite() && self.gain > 0.0) {
            return Err(Error::invalid(
                "secondary gain",
                format!("must be positive, got {}", self.gain),
            ));
        }
        if let SecondaryObjective::Posture(q) = &self.objective {
            check_len("preferred posture", q.len(), model.nq())?;
            check_finite("preferred posture", q.as_slice())?;
        }
        if let SecondaryObjective::CollisionAvoidance(a) = &self.objective {
            a.validate(model)?;
        }
        Ok(())
    }

    /// The objective w(q) and its gradient into `out`. Manipulability runs forward kinematics
    /// (it overwrites `data`); collision avoidance works in `scratch` (from
    /// [`data`](Self::data); an empty one is filled at the first call).
    pub fn gradient(
        &self,
        model: &Model,
        data: &mut Data,
        scratch: &mut SecondaryData,
        q: &[f64],
        task: TaskSpace,
        out: &mut DVector<f64>,
    ) -> Result<f64> {
        match &self.objective {
            SecondaryObjective::Posture(pref) => {
                let mut w = 0.0;
                for i in 0..q.len() {
                    let d = q[i] - pref[i];
                    out[i] = -d;
                    w -= 0.5 * d * d;
                }
                Ok(w)
            }
            SecondaryObjective::JointLimits => joint_limit_gradient(model, q, out),
            SecondaryObjective::Manipulability => {
                manipulability_gradient(model, data, q, task, out)
            }
            SecondaryObjective::CollisionAvoidance(a) => {
                let d = scratch.avoidance.get_or_insert_with(|| a.data());
                a.gradient(d, q, out)
            }
        }
    }
}

/// The buffers a [`SecondaryGoal`]'s gradient needs beside the kinematics `Data` (those of
/// collision avoidance), made by [`SecondaryGoal::data`]; one per thread.
#[derive(Debug, Clone, Default)]
pub struct SecondaryData {
    avoidance: Option<AvoidanceData>,
}

impl SecondaryData {
    /// The collision-avoidance buffers, after a gradient of that objective.
    pub fn avoidance(&self) -> Option<&AvoidanceData> {
        self.avoidance.as_ref()
    }
}

/// Buffers of the refinement.
#[derive(Debug, Clone)]
pub(crate) struct Refinement {
    scratch: SecondaryData,
    grad: DVector<f64>,
    step: DVector<f64>,
    keep: DVector<f64>,
}

impl Refinement {
    pub(crate) fn new(n: usize, goal: Option<&SecondaryGoal>) -> Self {
        Self {
            scratch: goal.map(SecondaryGoal::data).unwrap_or_default(),
            grad: DVector::zeros(n),
            step: DVector::zeros(n),
            keep: DVector::zeros(n),
        }
    }

    /// Refines the converged configuration in `ns.q` (module docs), accepting only steps to
    /// configurations that are `admissible` (free of collisions, when the IK asks for that);
    /// returns the iterations of the numeric solver spent. On return `ns.q` still meets the
    /// tolerances.
    // The solver's parts are separate borrows of the IkSolver that owns them.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn run(
        &mut self,
        ns: &mut NumericSolver,
        model: &Model,
        data: &mut Data,
        settings: &NumericSettings,
        target: &Transform,
        goal: &SecondaryGoal,
        admissible: &mut dyn FnMut(&[f64]) -> Result<bool>,
    ) -> Result<usize> {
        let task = ns.task().task_space();
        let mut iterations = 0;
        let mut gain = goal.gain;
        let mut w = goal.gradient(
            model,
            data,
            &mut self.scratch,
            ns.q().as_slice(),
            task,
            &mut self.grad,
        )?;
        for _ in 0..goal.iterations {
            self.keep.copy_from(ns.q());
            self.step.copy_from(&self.grad);
            self.step *= gain;
            data.jacobian.svd.compute(&ns.jt, task)?;
            data.jacobian
                .svd
                .project_onto_null_space(&mut self.step, RANK_TOLERANCE);
            let m = self.step.amax();
            if m > settings.max_step {
                self.step *= settings.max_step / m;
            }
            if self.step.amax() < 1e-9 {
                break;
            }
            self.step += &self.keep;
            let attempt = ns.run(model, data, settings, target, self.step.as_slice());
            iterations += attempt.iterations;
            let w_new = if attempt.converged && admissible(ns.q().as_slice())? {
                goal.gradient(
                    model,
                    data,
                    &mut self.scratch,
                    ns.q().as_slice(),
                    task,
                    &mut self.step,
                )?
            } else {
                f64::NEG_INFINITY
            };
            if w_new > w {
                w = w_new;
                self.grad.copy_from(&self.step);
                continue;
            }
            // Back to the last good configuration (it converges in zero iterations).
            self.step.copy_from(&self.keep);
            let back = ns.run(model, data, settings, target, self.step.as_slice());
            debug_assert!(back.converged);
            goal.gradient(
                model,
                data,
                &mut self.scratch,
                ns.q().as_slice(),
                task,
                &mut self.grad,
            )?;
            gain *= 0.5;
            if gain < 1e-6 * goal.gain {
                break;
            }
        }
        Ok(iterations)
    }
}
