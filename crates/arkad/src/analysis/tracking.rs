//! A closed-loop check: the robot simulated along a reference under computed-torque control,
//! `τ = RNEA(q, q̇, q̈_r + K_d·ė + K_p·e)` with `e = q_r − q` (Siciliano et al. 2009, §8.5.3,
//! eq. 8.57), started off the reference. With the controller's model equal to the plant's the
//! error obeys `ë + K_d·ė + K_p·e = 0`; the gains give a critically damped error of natural
//! frequency ω (`K_p = ω²`, `K_d = 2ω`), so the initial offset decays as `(1 + ωt)·e^(−ωt)`
//! and what remains measures the integration and the reference's interpolation.

use std::ops::ControlFlow;

use nalgebra::DVector;

use crate::dynamics::{simulate, JointTrajectory, SimulationSettings, SimulationStatus, TorqueLaw};
use crate::error::{Error, Result};
use crate::trajectory::sample::Samples;
use crate::Model;

/// Settings of [`ctc_tracking`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingSettings {
    /// Natural frequency of the error dynamics ω (rad/s; default 10).
    pub natural_frequency: f64,
    /// Initial offset from the reference on every joint (rad or m; default 0.02).
    pub initial_offset: f64,
    /// Simulated time after the reference ends (s; default 0.5).
    pub settle: f64,
    /// Integration step, RK4 (s; default 1e-3).
    pub dt: f64,
}

impl Default for TrackingSettings {
    fn default() -> Self {
        Self {
            natural_frequency: 10.0,
            initial_offset: 0.02,
            settle: 0.5,
            dt: 1e-3,
        }
    }
}

/// The simulated tracking.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Tracking {
    /// Output times (s).
    pub t: Vec<f64>,
    /// `q_r(t) − q(t)` per output time, per joint.
    pub error: Vec<Vec<f64>>,
    /// `K_p` and `K_d` (the same on every joint).
    pub gains: [f64; 2],
    /// Largest `|e|` over the joints in the second half of the reference and after (the
    /// initial offset has decayed by then).
    pub max_error_late: f64,
    /// Largest `|e|` over the joints at the last output time.
    pub final_error: f64,
    /// How the simulation ended.
    pub status: SimulationStatus,
}

impl Tracking {
    /// Largest `|e|` over the joints and the whole run.
    pub fn max_error(&self) -> f64 {
        self.error
            .iter()
            .flatten()
            .map(|e| e.abs())
            .fold(0.0, f64::max)
    }
}

/// Simulates the reference `samples` (positions, velocities, accelerations) under
/// computed-torque control from `q_r(0) + offset` at rest (module docs).
pub fn ctc_tracking(
    model: &Model,
    samples: &Samples,
    settings: &TrackingSettings,
) -> Result<Tracking> {
    let w = settings.natural_frequency;
    if !(w.is_finite() && w > 0.0) {
        return Err(Error::invalid(
            "natural frequency",
            format!("{w} (must be finite and > 0)"),
        ));
    }
    let n = model.nq();
    let column = |f: fn(&crate::trajectory::Point) -> f64| -> Vec<DVector<f64>> {
        samples
            .points
            .iter()
            .map(|r| DVector::from_iterator(n, r.iter().map(f)))
            .collect()
    };
    let reference = JointTrajectory::new(
        samples.t.clone(),
        &column(|p| p.q),
        &column(|p| p.qd),
        &column(|p| p.qdd),
    )?;
    let t_end = samples.t.last().copied().unwrap_or(0.0);
    let (kp, kd) = (w * w, 2.0 * w);
    let law = TorqueLaw::ComputedTorque {
        reference: reference.clone(),
        kp: DVector::from_element(n, kp),
        kd: DVector::from_element(n, kd),
    };
    let sim = SimulationSettings {
        duration: t_end + settings.settle,
        dt: settings.dt,
        ..SimulationSettings::default()
    };
    let mut qr = vec![0.0; n];
    let (mut qdr, mut qddr) = (vec![0.0; n], vec![0.0; n]);
    reference.sample(0.0, &mut qr, &mut qdr, &mut qddr);
    let q0: Vec<f64> = qr.iter().map(|v| v + settings.initial_offset).collect();
    let mut out = Tracking {
        t: Vec::new(),
        error: Vec::new(),
        gains: [kp, kd],
        max_error_late: 0.0,
        final_error: 0.0,
        status: SimulationStatus::Completed,
    };
    let mut data = model.data();
    let report = simulate(model, &mut data, &q0, &vec![0.0; n], &law, &sim, |s| {
        reference.sample(s.t, &mut qr, &mut qdr, &mut qddr);
        let e: Vec<f64> = qr.iter().zip(s.q).map(|(r, q)| r - q).collect();
        let peak = e.iter().map(|v| v.abs()).fold(0.0, f64::max);
        if s.t >= 0.5 * t_end {
            out.max_error_late = out.max_error_late.max(peak);
        }
        out.final_error = peak;
        out.t.push(s.t);
        out.error.push(e);
        ControlFlow::Continue(())
    })?;
    out.status = report.status;
    Ok(out)
}
