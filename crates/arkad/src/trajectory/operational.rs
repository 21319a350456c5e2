//! Operational-space trajectories: a path, a timing law `s(t)` on its arc length and an
//! orientation interpolated with the same progress `σ = s/L` (Siciliano et al. 2009, §4.3),
//! sampled with their Frenet frames and converted into joint space by inverse kinematics
//! (analytic when the robot has a closed form, else numeric, seeded by the previous sample so
//! that the branch stays continuous), with a report of joint-limit, velocity and acceleration
//! violations.

use nalgebra::{Translation3, Vector3};

use super::frenet::{frames_along, Frame};
use super::orientation::{OrientationInterp, OrientationPoint};
use super::path::Path;
use super::TimingLaw;
use crate::error::{Error, Result};
use crate::ik::{IkSettings, IkSolver, IkStatus};
use crate::spatial::Transform;
use crate::Model;

/// One Cartesian sample.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct CartesianSample {
    /// Time (s).
    pub t: f64,
    /// Arc length and its first two time derivatives.
    pub s: [f64; 3],
    /// Position (m).
    pub p: Vector3<f64>,
    /// Linear velocity `p′ṡ` (m/s).
    pub v: Vector3<f64>,
    /// Linear acceleration `p′s̈ + p″ṡ²` (m/s²).
    pub a: Vector3<f64>,
    /// Orientation and its rates.
    pub orientation: OrientationPoint,
    /// Frenet (or rotation-minimising) frame.
    pub frame: Frame,
}

/// A path with a timing law on its arc length and an orientation interpolation.
#[derive(Clone, Debug)]
pub struct CartesianTrajectory<P, L> {
    /// The geometric path.
    pub path: P,
    /// `s(t)` from 0 to the path length.
    pub law: L,
    /// Orientation from start to end.
    pub orientation: OrientationInterp,
}

impl<P: Path, L: TimingLaw> CartesianTrajectory<P, L> {
    /// Checks the law covers the path: `s(0) = 0`, `s(T) = L` (1e-9 relative).
    pub fn new(path: P, law: L, orientation: OrientationInterp) -> Result<Self> {
        let len = path.length();
        let (s0, s1) = (law.eval(0.0).q, law.eval(law.duration()).q);
        if s0.abs() > 1e-9 * len || (s1 - len).abs() > 1e-9 * len {
            return Err(Error::invalid(
                "timing law",
                format!("must go from s = 0 to the path length {len}, goes from {s0} to {s1}"),
            ));
        }
        Ok(Self {
            path,
            law,
            orientation,
        })
    }

    /// Samples every `dt` over `[0, T]`, the last at `T`.
    pub fn sample(&self, dt: f64) -> Result<Vec<CartesianSample>> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::invalid(
                "dt",
                format!("{dt} (must be finite and > 0)"),
            ));
        }
        let t_end = self.law.duration();
        let steps = (t_end / dt).floor();
        if steps > 1e7 {
            return Err(Error::invalid("dt", "more than 10⁷ samples"));
        }
        let mut ts: Vec<f64> = (0..=steps as usize).map(|k| k as f64 * dt).collect();
        if t_end - ts[ts.len() - 1] > 1e-12 * t_end.max(1.0) {
            ts.push(t_end);
        }
        let len = self.path.length();
        let laws: Vec<_> = ts.iter().map(|&t| self.law.eval(t)).collect();
        let s: Vec<f64> = laws.iter().map(|p| p.q.clamp(0.0, len)).collect();
        let frames = frames_along(&self.path, &s);
        Ok(ts
            .iter()
            .zip(&laws)
            .zip(&s)
            .zip(frames)
            .map(|(((&t, l), &s), frame)| {
                let pt = self.path.at(s);
                CartesianSample {
                    t,
                    s: [s, l.qd, l.qdd],
                    p: pt.p,
                    v: pt.dp * l.qd,
                    a: pt.dp * l.qdd + pt.ddp * l.qd * l.qd,
                    orientation: self.orientation.at(s / len, l.qd / len, l.qdd / len),
                    frame,
                }
            })
            .collect())
    }
}

/// What a joint did wrong at one sample.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct Violation {
    /// Sample index.
    pub sample: usize,
    /// Joint (0-based), `None` for an IK failure.
    pub joint: Option<usize>,
    /// "position", "velocity", "acceleration" or "ik".
    pub kind: &'static str,
    /// The value and the limit, or the IK status.
    pub detail: String,
}

/// The joint trajectory of a sampled Cartesian one.
#[derive(Clone, Debug, PartialEq)]
pub struct JointPath {
    /// Sample times.
    pub t: Vec<f64>,
    /// Joint positions per sample.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities (central differences of `q`, one-sided at the ends).
    pub qd: Vec<Vec<f64>>,
    /// Joint accelerations (second differences of `q`).
    pub qdd: Vec<Vec<f64>>,
    /// Every violation, in sample order.
    pub violations: Vec<Violation>,
}

/// IK along the samples (seeded with `seed`, then with the previous solution), and the
/// violations of the model's position, velocity and acceleration limits. An IK sample that
/// does not converge is reported as a violation and keeps the best configuration found.
pub fn to_joint_space(
    model: &Model,
    samples: &[CartesianSample],
    seed: &[f64],
) -> Result<JointPath> {
    model.check_q("seed", seed)?;
    let mut solver = IkSolver::new(model, IkSettings::default())?;
    let n = model.nq();
    let mut out = JointPath {
        t: samples.iter().map(|s| s.t).collect(),
        q: Vec::with_capacity(samples.len()),
        qd: Vec::new(),
        qdd: Vec::new(),
        violations: Vec::new(),
    };
    let mut prev = seed.to_vec();
    for (i, s) in samples.iter().enumerate() {
        let target = Transform::from_parts(Translation3::from(s.p), s.orientation.rotation);
        let report = solver.solve(&target, Some(&prev))?;
        if report.status != IkStatus::Converged {
            out.violations.push(Violation {
                sample: i,
                joint: None,
                kind: "ik",
                detail: format!(
                    "{} (residual {:.3e} m, {:.3e} rad)",
                    report.status.name(),
                    report.residual_pos,
                    report.residual_rot
                ),
            });
        }
        prev = solver.q().to_vec();
        out.q.push(prev.clone());
    }
    let m = samples.len();
    for i in 0..m {
        let (a, b) = (i.saturating_sub(1), (i + 1).min(m - 1));
        let mut qd = vec![0.0; n];
        let mut qdd = vec![0.0; n];
        if b > a {
            let dt = out.t[b] - out.t[a];
            for k in 0..n {
                qd[k] = (out.q[b][k] - out.q[a][k]) / dt;
            }
        }
        if i > 0 && i + 1 < m {
            let (h0, h1) = (out.t[i] - out.t[i - 1], out.t[i + 1] - out.t[i]);
            for k in 0..n {
                let (d0, d1) = (
                    (out.q[i][k] - out.q[i - 1][k]) / h0,
                    (out.q[i + 1][k] - out.q[i][k]) / h1,
                );
                qdd[k] = 2.0 * (d1 - d0) / (h0 + h1);
            }
        }
        out.qd.push(qd);
        out.qdd.push(qdd);
    }
    for i in 0..m {
        for k in 0..n {
            let lim = &model.dof_joint(k).limits;
            let checks = [
                ("position", out.q[i][k], lim.lower, lim.upper),
                (
                    "velocity",
                    out.qd[i][k],
                    -lim.velocity.unwrap_or(f64::INFINITY),
                    lim.velocity.unwrap_or(f64::INFINITY),
                ),
                (
                    "acceleration",
                    out.qdd[i][k],
                    -lim.acceleration.unwrap_or(f64::INFINITY),
                    lim.acceleration.unwrap_or(f64::INFINITY),
                ),
            ];
            for (kind, v, lo, hi) in checks {
                if v < lo || v > hi {
                    out.violations.push(Violation {
                        sample: i,
                        joint: Some(k),
                        kind,
                        detail: format!("{v} outside [{lo}, {hi}]"),
                    });
                }
            }
        }
    }
    Ok(out)
}
