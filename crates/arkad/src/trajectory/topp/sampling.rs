//! The parameterised trajectory sampled in time: constant path acceleration on each grid
//! interval (toppra's `ParametrizeConstAccel`).
//!
//! On `[t_i, t_{i+1}]`, with `τ = t − t_i`:
//!
//! ```text
//! (S1) s = s_i + ṡ_i·τ + ½·u_i·τ²,   ṡ = ṡ_i + u_i·τ,   s̈ = u_i
//! (S2) q = q(s),   q̇ = q′(s)·ṡ,   q̈ = q′(s)·s̈ + q″(s)·ṡ²,   τ_joint = RNEA(q, q̇, q̈)
//! ```
//!
//! The constraints hold at the grid points; between them `q′(s)`, `q″(s)` and the torque
//! coefficients vary while `u_i` stays, so a limit can be overshot by a little, less as N
//! grows (`tests/trajectory_topp.rs` measures it).

use super::grid::JointPath;
use super::Parameterisation;
use crate::dynamics::{rnea, DynamicsOptions};
use crate::error::{Error, Result};
use crate::model::{Data, Model};

/// One instant of the sampled trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct ToppSample {
    /// Time (s).
    pub t: f64,
    /// Path position `s`.
    pub s: f64,
    /// Path velocity `ṡ`.
    pub sd: f64,
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations.
    pub qdd: Vec<f64>,
    /// Joint torques by the RNEA with `dynamics` (viscous friction included when asked).
    pub tau: Vec<f64>,
}

/// Samples a feasible parameterisation every `dt` seconds from 0, and at its end, (S1)–(S2).
/// `dynamics` chooses the torques' model; `model` must be the one the path was planned for.
pub fn sample(
    model: &Model,
    data: &mut Data,
    path: &JointPath,
    param: &Parameterisation,
    dt: f64,
    dynamics: &DynamicsOptions,
) -> Result<Vec<ToppSample>> {
    super::super::check_positive("sample period", dt)?;
    let Some(duration) = param.duration else {
        return Err(Error::invalid(
            "parameterisation",
            "infeasible, nothing to sample",
        ));
    };
    crate::error::check_len("path", path.dofs(), model.nq())?;
    let steps = (duration / dt).floor() as usize;
    let tail = duration - steps as f64 * dt > 1e-12 * duration.max(1.0);
    let times = (0..=steps)
        .map(|k| k as f64 * dt)
        .chain(tail.then_some(duration));
    let nq = model.nq();
    let mut out = Vec::with_capacity(steps + 2);
    // q′, q″ are scratch shared by every sample; each sample owns only its output vectors.
    let (mut dq, mut ddq) = (vec![0.0; nq], vec![0.0; nq]);
    let mut i = 0;
    let last = param.s.len() - 2;
    for t in times {
        while i < last && t >= param.t[i + 1] {
            i += 1;
        }
        let tau = (t - param.t[i]).min(param.t[i + 1] - param.t[i]);
        let u = param.sdd[i];
        let s = param.s[i] + param.sd[i] * tau + 0.5 * u * tau * tau;
        let sd = param.sd[i] + u * tau;
        let mut q = vec![0.0; nq];
        path.eval_into(s, &mut q, &mut dq, &mut ddq);
        let qd: Vec<f64> = dq.iter().map(|d| d * sd).collect();
        let qdd: Vec<f64> = dq
            .iter()
            .zip(&ddq)
            .map(|(d, dd)| d * u + dd * sd * sd)
            .collect();
        let torque = rnea(model, data, &q, &qd, &qdd, dynamics)?
            .as_slice()
            .to_vec();
        out.push(ToppSample {
            t,
            s,
            sd,
            q,
            qd,
            qdd,
            tau: torque,
        });
    }
    Ok(out)
}
