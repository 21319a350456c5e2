//! The time-optimal move section: the demonstration's point-to-point path (home to goal, a
//! straight line in joint space) parameterised by TOPP-RA under the same velocity and
//! acceleration limits as the double-S move plus the model's torque limits, beside the
//! double-S move, with its torques against their limits (`arkad::trajectory::topp`).

use arkad::analysis::{PointToPoint, DEMO_DT};
use arkad::dynamics::DynamicsOptions;
use arkad::trajectory::topp::{
    sample, topp, JointPath, Parameterisation, ToppConstraints, ToppSample, ToppSettings,
    ToppStatus, ToppWorkspace, ViscousFriction,
};
use arkad::Model;

use super::html::{num, opt, Page, Table};
use super::trajectory::Demo;
use crate::render::topp::{svg, ToppLimits};
use crate::CliError;

/// Grid intervals of the report's solve.
const GRID: usize = 100;

/// The TOPP move of the demonstration path.
pub struct ToppDemo {
    /// The constraints it was planned with.
    pub constraints: ToppConstraints,
    /// The parameterisation.
    pub param: Parameterisation,
    /// Sampled every [`DEMO_DT`] (empty when infeasible).
    pub samples: Vec<ToppSample>,
}

/// Plans the move: the double-S move's velocity and acceleration limits, the model's efforts
/// as torque limits (drives and friction included, viscous friction bounded through the
/// velocity limit); `None` for a model without inertias, where torques mean nothing.
pub fn compute(
    model: &Model,
    ptp: &PointToPoint,
    has_dynamics: bool,
) -> Result<Option<ToppDemo>, CliError> {
    if !has_dynamics {
        return Ok(None);
    }
    let path = JointPath::through_waypoints(&[ptp.start.clone(), ptp.goal.clone()], None)?;
    let mut constraints = ToppConstraints::from_model(model, DynamicsOptions::FULL, 1.0)?;
    constraints.velocity = Some(ptp.limits.iter().map(|l| l.velocity).collect());
    constraints.acceleration = Some(ptp.limits.iter().map(|l| l.acceleration).collect());
    let bounded = constraints
        .velocity
        .as_ref()
        .is_some_and(|v| v.iter().all(|x| x.is_finite()));
    if let Some(t) = constraints.torque.as_mut() {
        if bounded {
            t.viscous = ViscousFriction::BoundByVelocityLimit;
        }
    }
    let mut data = model.data();
    let mut ws = ToppWorkspace::new(model, GRID);
    let settings = ToppSettings {
        intervals: GRID,
        ..ToppSettings::default()
    };
    let param = topp(model, &mut data, &path, &constraints, &settings, &mut ws)?;
    let samples = if param.status.is_ok() {
        sample(
            model,
            &mut data,
            &path,
            &param,
            DEMO_DT,
            &DynamicsOptions::FULL,
        )?
    } else {
        Vec::new()
    };
    Ok(Some(ToppDemo {
        constraints,
        param,
        samples,
    }))
}

/// Writes the section.
pub fn section(
    page: &mut Page,
    model: &Model,
    demo: &Demo,
    t: Option<&ToppDemo>,
) -> Result<(), CliError> {
    page.section("topp", "Time-optimal move (TOPP-RA)");
    let Some(t) = t else {
        page.note(&format!(
            "No time-optimal move: {} has no inertias, so there are no torques to limit.",
            model.name()
        ));
        page.end_section();
        return Ok(());
    };
    let double_s = demo.ptp.duration();
    match (t.param.status, t.param.duration) {
        (ToppStatus::Ok, Some(duration)) => {
            page.p(&format!(
                "The demonstration's start and goal joined by a straight line in joint space, parameterised time-optimally by reachability analysis (Pham & Pham, IEEE T-RO 2018) on {GRID} grid intervals, under the double-S move's velocity and acceleration limits and the model's effort limits (with drives: motor inertia and Coulomb friction in the torques, viscous friction bounded through the velocity limit): {} s against the double-S move's {} s ({} %).",
                num(duration, 4),
                num(double_s, 4),
                num(100.0 * duration / double_s, 3)
            ));
        }
        (ToppStatus::Infeasible { index, s, cause }, _) => {
            page.note(&format!(
                "No time-optimal move on this path: infeasible at grid point {index} (s = {}, {cause:?}); the double-S move takes {} s but ignores the torque limits.",
                num(s, 4),
                num(double_s, 4)
            ));
            page.end_section();
            return Ok(());
        }
        _ => {}
    }
    let c = &t.constraints;
    let limits = ToppLimits {
        velocity: c.velocity.as_deref(),
        acceleration: c.acceleration.as_deref(),
        torque: c.torque.as_ref().map(|t| t.limits.as_slice()),
    };
    let figure =
        svg(&t.samples, &limits).map_err(|e| CliError::Output(format!("TOPP plot: {e}")))?;
    page.figure(
        "topp-move",
        &figure,
        "The time-optimal move: joint velocity, acceleration and torque (inverse dynamics with drives and friction), with ± each joint's limit dashed in its colour; between grid points the constant path acceleration may overshoot a limit slightly.",
    );
    let peak = |rows: &mut dyn Iterator<Item = &[f64]>, k: usize| {
        rows.map(|r| r[k].abs()).fold(0.0, f64::max)
    };
    let ptp_tau = demo.ptp_profile.torque.as_ref();
    page.table(&Table {
        id: "topp-torques",
        caption: "Peak |τ| of the double-S and the time-optimal moves against the effort limits",
        header: [
            "joint",
            "double-S peak |τ|",
            "TOPP peak |τ|",
            "effort limit",
            "TOPP peak |q̇| / limit",
        ]
        .map(String::from)
        .to_vec(),
        rows: (0..model.nq())
            .map(|k| {
                let limit = limits.torque.map(|l| l[k]).filter(|l| l.is_finite());
                let vel = limits.velocity.map_or(f64::INFINITY, |l| l[k]);
                vec![
                    (k + 1).to_string(),
                    ptp_tau.map_or("-".into(), |tau| {
                        num(peak(&mut tau.iter().map(|r| r.as_slice()), k), 6)
                    }),
                    num(peak(&mut t.samples.iter().map(|s| s.tau.as_slice()), k), 6),
                    opt(limit, 4),
                    num(
                        peak(&mut t.samples.iter().map(|s| s.qd.as_slice()), k) / vel,
                        4,
                    ),
                ]
            })
            .collect(),
    });
    page.end_section();
    Ok(())
}
