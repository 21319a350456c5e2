//! The IK part of `arkad bench`: solve rate and time per solve over random reachable targets
//! (issue protocol: targets are the poses of configurations uniform within the limits, solved
//! from the middle of every joint's range, with the limits enforced), and ns per call of the
//! analytic solvers.
//!
//! A solve counts as solved when forward kinematics of the returned q, recomputed here, is
//! within 1e-6 m and 1e-6 rad of the target and q is inside the limits. The numeric solver runs
//! with its defaults: damped least squares, a budget of attempts and iterations (no clock, so
//! the answers do not depend on the load; `arkad::ik::Budget`), tolerances 1e-9.

use std::hint::black_box;
use std::time::Instant;

use arkad::ik::{IkSettings, IkSolver, Method, Task};
use arkad::kinematics::ee_pose;
use arkad::spatial::Transform;
use arkad::Model;
use serde_json::{json, Value};

use crate::CliError;

/// The solved criterion of the module docs (m, rad).
const SOLVED_TOLERANCE: f64 = 1e-6;

/// Solve rate and time statistics of one method over the targets.
pub struct IkStats {
    /// `dls`, `analytic` or `algebraic`.
    pub method: &'static str,
    pub targets: usize,
    pub solved: usize,
    pub mean_us: f64,
    pub median_us: f64,
    pub p99_us: f64,
    pub max_us: f64,
    /// Numeric iterations per solve (all attempts): median, p99, max — the load-independent
    /// measure of the tail (0 for the closed forms).
    pub iterations: [usize; 3],
    /// Numeric attempts per solve: median, p99, max.
    pub attempts: [usize; 3],
}

impl IkStats {
    pub fn rate(&self) -> f64 {
        self.solved as f64 / self.targets.max(1) as f64
    }

    pub fn to_json(&self) -> Value {
        json!({
            "method": self.method,
            "targets": self.targets,
            "solved": self.solved,
            "solve_rate": self.rate(),
            "mean_us": self.mean_us,
            "median_us": self.median_us,
            "p99_us": self.p99_us,
            "max_us": self.max_us,
            "iterations": {"median": self.iterations[0], "p99": self.iterations[1], "max": self.iterations[2]},
            "attempts": {"median": self.attempts[0], "p99": self.attempts[1], "max": self.attempts[2]},
        })
    }

    pub fn to_text(&self) -> String {
        format!(
            "ik {:<9} {} targets: solve rate {:.2} % ({} unsolved), mean {:.1} µs, median {:.1} µs, p99 {:.1} µs, max {:.0} µs; iterations median {} p99 {} max {}, attempts median {} p99 {} max {}",
            self.method,
            self.targets,
            100.0 * self.rate(),
            self.targets - self.solved,
            self.mean_us,
            self.median_us,
            self.p99_us,
            self.max_us,
            self.iterations[0],
            self.iterations[1],
            self.iterations[2],
            self.attempts[0],
            self.attempts[1],
            self.attempts[2]
        )
    }
}

/// The target poses of the given configurations.
pub fn targets(model: &Model, pool: &[Vec<f64>]) -> Result<Vec<Transform>, CliError> {
    let mut data = model.data();
    pool.iter()
        .map(|q| ee_pose(model, &mut data, q).map_err(CliError::from))
        .collect()
}

/// Solves every target once from the middle of the limits with `method` (module docs).
pub fn stats(model: &Model, targets: &[Transform], method: Method) -> Result<IkStats, CliError> {
    let mut solver = IkSolver::new(model, IkSettings::with_method(method))?;
    // Outside the timed solves: the table would otherwise land in the first one that restarts.
    solver.prepare_restarts()?;
    let seed: Vec<f64> = model.neutral().iter().copied().collect();
    let task = Task::for_model(model);
    let mut data = model.data();
    let mut times = Vec::with_capacity(targets.len());
    let mut solved = 0;
    let mut iterations = Vec::with_capacity(targets.len());
    let mut attempts = Vec::with_capacity(targets.len());
    for target in targets {
        let start = Instant::now();
        let report = solver.solve(target, Some(&seed))?;
        times.push(start.elapsed().as_secs_f64() * 1e6);
        iterations.push(report.iterations);
        attempts.push(report.attempts);
        black_box(report);
        let pose = ee_pose(model, &mut data, solver.q())?;
        let (p, r) = task.residuals(&pose, target);
        if p < SOLVED_TOLERANCE
            && r < SOLVED_TOLERANCE
            && model.limit_violations(solver.q()).is_empty()
        {
            solved += 1;
        }
    }
    let mean = times.iter().sum::<f64>() / times.len().max(1) as f64;
    times.sort_by(f64::total_cmp);
    let at = |f: f64| {
        times
            .get(((times.len() as f64 * f) as usize).min(times.len().saturating_sub(1)))
            .copied()
            .unwrap_or(0.0)
    };
    Ok(IkStats {
        iterations: quantiles(&mut iterations),
        attempts: quantiles(&mut attempts),
        method: match method {
            Method::Analytic => "analytic",
            Method::Algebraic => "algebraic",
            _ => "dls",
        },
        targets: targets.len(),
        solved,
        mean_us: mean,
        median_us: at(0.5),
        p99_us: at(0.99),
        max_us: times.last().copied().unwrap_or(0.0),
    })
}

/// Median, p99 and max of `v` (sorted here; zeros when empty), at the same ranks as the times.
fn quantiles(v: &mut [usize]) -> [usize; 3] {
    v.sort_unstable();
    let at = |f: f64| {
        v.get(((v.len() as f64 * f) as usize).min(v.len().saturating_sub(1)))
            .copied()
            .unwrap_or(0)
    };
    [at(0.5), at(0.99), v.last().copied().unwrap_or(0)]
}

/// `n` configurations uniform within the limits (`Model::random_configurations`), seeded.
pub fn configurations(model: &Model, n: usize, seed: u64) -> Vec<Vec<f64>> {
    model.random_configurations(n, seed)
}

/// The published or measured IK figures of the peers (`tests/data/peers/README.md`) for the
/// robot, as text lines and a JSON object.
pub fn peers(robot: &str) -> Option<(Vec<String>, Value)> {
    let (k, trac) = match robot {
        "panda" => (
            Some((3.6, 45.0, 95.0, 32.0)),
            "99.5–99.7 % at 380–500 µs mean",
        ),
        "ur5" => (Some((5.3, 18.0, 94.0, 13.0)), "99.64 % at 360 µs mean"),
        "iiwa" => (None, "99.84 % at 310–350 µs mean"),
        _ => return None,
    };
    let mut lines = Vec::new();
    let mut v = json!({ "trac_ik_published": trac });
    if let Some((rate, mean, near_rate, near_mean)) = k {
        lines.push(format!(
            "peer k 0.32 JacobianIkSolver (same machine kind): from a random start {rate} % at {mean} µs mean; from the target ± 0.2 rad {near_rate} % at {near_mean} µs"
        ));
        v["k_random_start"] = json!({"solve_rate": rate / 100.0, "mean_us": mean});
        v["k_near_start"] = json!({"solve_rate": near_rate / 100.0, "mean_us": near_mean});
    }
    lines.push(format!(
        "peer TRAC-IK (published, other hardware, 5 ms budget): {trac}"
    ));
    Some((lines, v))
}
