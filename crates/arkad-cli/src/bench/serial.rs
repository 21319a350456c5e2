//! The serial-robot entries of `arkad bench` and of the report's timing section: ns per call of
//! the library's kinematics, dynamics and analytic-IK hot paths on this machine.
//!
//! Method (the one `tests/data/peers/README.md` uses for its peer figures): a pool of 1,000 random
//! configurations uniform within the joint limits (seeded), a warm-up, then `reps` timed loops
//! of `iters` calls cycling through the pool; the figure is the median loop's time per call.

use std::hint::black_box;

use arkad::ik::algebraic::{AlgebraicSolutions, AlgebraicSolver, AlgebraicStatus};
use arkad::ik::{AnalyticSolutions, AnalyticSolver};
use arkad::kinematics::forward_kinematics;
use arkad::kinematics::{compute_ee_jacobian, compute_ee_jacobian_dot};
use arkad::Model;

use crate::CliError;

const POOL: usize = 1000;

/// Random configurations within the limits (`Model::random_configurations`).
fn pool(model: &Model) -> Vec<Vec<f64>> {
    super::ik::configurations(model, POOL, 1)
}

/// Median ns per call of `f` over the configuration pool.
fn time(iters: usize, reps: usize, pool: &[Vec<f64>], mut f: impl FnMut(&[f64])) -> f64 {
    super::median_ns(10_000, iters, reps, pool, |q| f(q))
}

/// The timed hot paths of one serial model: `(key, what, ns per call)`, and whether the
/// dynamics entries are there (a model without inertia has none).
pub struct Timings {
    /// `(key, what, median ns per call)` in the order of the table.
    pub results: Vec<(&'static str, &'static str, f64)>,
    /// Whether the model has dynamics (else the dynamics entries are left out).
    pub has_dynamics: bool,
}

/// Times the kinematics, dynamics and analytic-IK hot paths of `model` (`arkad bench` and the
/// timing section of `arkad report`).
pub fn measure(model: &Model, iters: usize, reps: usize) -> Result<Timings, CliError> {
    if iters == 0 {
        return Err(CliError::Input("--iters must be at least 1".into()));
    }
    let pool = pool(model);
    let mut data = model.data();
    let mut results: Vec<(&str, &str, f64)> = Vec::new();
    let fk = time(iters, reps, &pool, |q| {
        forward_kinematics(model, &mut data, q).expect("pool configurations are valid");
        black_box(&data.world_from_joint);
    });
    results.push(("fk", "forward kinematics, all joint frames", fk));
    let jacobian = time(iters, reps, &pool, |q| {
        black_box(compute_ee_jacobian(model, &mut data, q).expect("pool configurations are valid"));
    });
    results.push((
        "jacobian",
        "end-effector Jacobian, world-aligned, from q (FK included)",
        jacobian,
    ));
    let qd: Vec<f64> = (0..model.nq())
        .map(|k| (0.7 * k as f64 + 0.3).sin())
        .collect();
    let jacobian_dot = time(iters, reps, &pool, |q| {
        black_box(
            compute_ee_jacobian_dot(model, &mut data, q, &qd)
                .expect("pool configurations are valid"),
        );
    });
    results.push((
        "jacobian_dot",
        "end-effector J and dJ/dt from q, qd (FK included)",
        jacobian_dot,
    ));
    if let Ok(cal) = arkad::calibration::CalibrationModel::new(model) {
        let p = vec![0.0; cal.parameters().len()];
        let pose = arkad::calibration::MeasurementKind::Pose;
        let t = time(iters, reps, &pool, |q| {
            black_box(
                arkad::calibration::identification_jacobian(&cal, &p, q, pose)
                    .expect("pool configurations are valid"),
            );
        });
        results.push((
            "calib_jacobian",
            "identification Jacobian of one pose, all parameters (DH models)",
            t,
        ));
    }
    let states = super::dynamics::states(model, &pool);
    // A model without inertia (kr5 is kinematics only) has a singular M: its forward dynamics
    // are undefined, so the dynamics entries are left out rather than timed on errors.
    let rigid = arkad::dynamics::DynamicsOptions::RIGID;
    let has_dynamics = arkad::dynamics::minv(model, &mut data, &pool[0], &rigid).is_ok();
    if has_dynamics {
        for (key, what, f) in super::dynamics::cases() {
            results.push((
                key,
                what,
                time(iters, reps, &states, |x| f(model, &mut data, x)),
            ));
        }
    }
    let batch_states: &[Vec<f64>] = if has_dynamics { &states } else { &[] };
    results.extend(super::batch::measure(
        model,
        &pool,
        batch_states,
        iters,
        reps,
    ));
    if has_dynamics {
        results.extend(super::regressor::measure(model, &states, iters, reps));
    }
    let ik_targets = super::ik::targets(model, &pool)?;
    if let Some(analytic) = AnalyticSolver::detect(model) {
        let seed: Vec<f64> = model.neutral().iter().copied().collect();
        let mut out = AnalyticSolutions::new(model.nq());
        let mut i = 0;
        let all = time(iters, reps, &pool, |_| {
            i = (i + 1) % ik_targets.len();
            analytic
                .solve(model, &mut data, &ik_targets[i], &seed, &mut out)
                .expect("pool targets are valid");
            black_box(&out);
        });
        results.push((
            "ik_analytic",
            "every analytic IK solution, wrapped, with residuals and limit status",
            all,
        ));
        let raw = time(iters, reps, &pool, |_| {
            i = (i + 1) % ik_targets.len();
            analytic
                .solve_raw(&ik_targets[i], &seed, &mut out)
                .expect("pool targets are valid");
            black_box(&out);
        });
        results.push((
            "ik_analytic_raw",
            "every analytic IK solution, closed form alone",
            raw,
        ));
    }
    // The algebraic solver is timed on 6R arms whose elimination is regular (not on the Puma,
    // UR or KUKA arms, where it reports a degenerate pencil at once).
    let algebraic = AlgebraicSolver::new(model).ok().filter(|solver| {
        let mut out = AlgebraicSolutions::new();
        let seed = vec![0.0; model.nq()];
        solver
            .solve(model, &mut data, &ik_targets[0], &seed, &mut out)
            .is_ok_and(|_| !matches!(out.status(), AlgebraicStatus::Degenerate(_)))
    });
    if let Some(solver) = &algebraic {
        let seed: Vec<f64> = model.neutral().iter().copied().collect();
        let mut out = AlgebraicSolutions::new();
        let mut i = 0;
        // Each solve costs tens of µs: a tenth of the iterations keeps the bench short.
        let iters = (iters / 10).max(1);
        let t = time(iters, reps, &pool, |_| {
            i = (i + 1) % ik_targets.len();
            solver
                .solve(model, &mut data, &ik_targets[i], &seed, &mut out)
                .expect("pool targets are valid");
            black_box(&out);
        });
        results.push((
            "ik_algebraic",
            "every real IK solution of a general 6R arm (eigenproblem, Newton steps, FK check)",
            t,
        ));
    }
    Ok(Timings {
        results,
        has_dynamics,
    })
}

/// Pinocchio 4.1.0's ns per call for the same work on this machine kind
/// (`tests/data/peers/README.md`: panda, ur5, iiwa; the Jacobian is `computeFrameJacobian`,
/// LOCAL_WORLD_ALIGNED, from q with FK included; `crba` is Pinocchio's upper triangle against
/// arkad's full matrix). Compare only figures from the same run.
pub fn pinocchio_ns(robot: &str, key: &str) -> Option<f64> {
    let row: [f64; 3] = match key {
        "fk" => [270.0, 244.0, 267.0],
        "jacobian" => [419.0, 376.0, 410.0],
        "rnea" => [1091.0, 966.0, 1063.0],
        "nle" => [911.0, 883.0, 910.0],
        "gravity" => [557.0, 486.0, 560.0],
        // Pinocchio's crba fills the upper triangle only; arkad's the full symmetric M.
        "crba" => [489.0, 427.0, 473.0],
        "aba" => [1957.0, 1634.0, 1966.0],
        "minv" => [1410.0, 1158.0, 1412.0],
        _ => return None,
    };
    ["panda", "ur5", "iiwa"]
        .iter()
        .position(|r| *r == robot)
        .map(|i| row[i])
}
