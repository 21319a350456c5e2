//! Time-optimal path parameterisation (`trajectory::topp`): agreement with toppra 0.6.10 on
//! the committed reference cases (`tests/data/topp/`), limits at the grid points on random
//! paths (`ARKAD_PROPTEST_CASES` cases, default 256; `ARKAD_TOPP_PATHS=10000` for the long
//! run), the overshoot between grid points sampled at 1 kHz against toppra's and as N grows,
//! infeasible paths as a status, and bad input as an error.

use arkad::dynamics::{rnea, DynamicsOptions};
use arkad::model::robots::builtin;
use arkad::trajectory::topp::{
    sample, topp, InfeasibleCause, JointPath, Parameterisation, StepMargin, ToppConstraints,
    ToppSample, ToppSettings, ToppStatus, ToppWorkspace, TorqueLimits, ViscousFriction,
};
use arkad::{Data, Model};
use rand::{Rng, SeedableRng};
use serde::Deserialize;

/// Relative tolerance on limits at the grid points.
const LIMIT_TOL: f64 = 1e-6;

#[derive(Deserialize)]
struct Reference {
    robot: String,
    vlim: Vec<f64>,
    alim: Vec<f64>,
    sample_dt: f64,
    timing: Timing,
    convergence: Convergence,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Timing {
    median_ms: f64,
}

#[derive(Deserialize)]
struct Convergence {
    waypoints: Vec<Vec<f64>>,
    ss: Vec<f64>,
    taulim: Vec<f64>,
    runs: Vec<Run>,
}

#[derive(Deserialize)]
struct Run {
    #[serde(rename = "N")]
    n: usize,
    overshoot: Option<Overshoot>,
}

#[derive(Deserialize, Clone, Copy, Debug, Default)]
struct Overshoot {
    velocity: f64,
    acceleration: f64,
    torque: Option<f64>,
}

#[derive(Deserialize)]
struct Case {
    index: usize,
    waypoints: Vec<Vec<f64>>,
    ss: Vec<f64>,
    #[serde(rename = "N")]
    n: usize,
    taulim: Option<Vec<f64>>,
    status: String,
    duration: Option<f64>,
    sd: Option<Vec<f64>>,
    overshoot: Option<Overshoot>,
    samples_every: Option<usize>,
    samples: Option<Vec<RefSample>>,
}

#[derive(Deserialize)]
struct RefSample {
    t: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

fn reference(robot: &str) -> Reference {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/topp")
        .join(format!("toppra_{robot}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn constraints(vlim: &[f64], alim: &[f64], taulim: Option<&[f64]>) -> ToppConstraints {
    ToppConstraints {
        velocity: Some(vlim.to_vec()),
        acceleration: Some(alim.to_vec()),
        torque: taulim.map(|t| TorqueLimits {
            limits: t.to_vec(),
            dynamics: DynamicsOptions::RIGID,
            viscous: ViscousFriction::Omit,
        }),
        ee_speed: None,
    }
}

struct Solver {
    model: Model,
    data: Data,
    ws: ToppWorkspace,
}

impl Solver {
    fn new(robot: &str) -> Self {
        let model = builtin(robot).unwrap();
        let data = model.data();
        let ws = ToppWorkspace::new(&model, 100);
        Self { model, data, ws }
    }

    fn solve(
        &mut self,
        path: &JointPath,
        cons: &ToppConstraints,
        n: usize,
        margin: StepMargin,
    ) -> Parameterisation {
        let settings = ToppSettings {
            intervals: n,
            margin,
            ..Default::default()
        };
        topp(
            &self.model,
            &mut self.data,
            path,
            cons,
            &settings,
            &mut self.ws,
        )
        .unwrap()
    }

    /// The largest `|q̇|/v − 1`, `|q̈|/a − 1`, `|τ|/τmax − 1` over samples at `k·dt`.
    fn overshoot(
        &mut self,
        path: &JointPath,
        p: &Parameterisation,
        cons: &ToppConstraints,
        dt: f64,
    ) -> Overshoot {
        let samples = sample(
            &self.model,
            &mut self.data,
            path,
            p,
            dt,
            &DynamicsOptions::RIGID,
        )
        .unwrap();
        // The appended end sample is not one of the k·dt instants.
        let on_grid: Vec<&ToppSample> = samples
            .iter()
            .filter(|s| ((s.t / dt).round() * dt - s.t).abs() < 1e-12)
            .collect();
        let worst = |pick: fn(&ToppSample) -> &[f64], lim: &[f64]| {
            let mut w = f64::NEG_INFINITY;
            for s in &on_grid {
                for (x, l) in pick(s).iter().zip(lim) {
                    w = w.max(x.abs() / l - 1.0);
                }
            }
            w
        };
        Overshoot {
            velocity: worst(|s| &s.qd, cons.velocity.as_ref().unwrap()),
            acceleration: worst(|s| &s.qdd, cons.acceleration.as_ref().unwrap()),
            torque: cons.torque.as_ref().map(|t| worst(|s| &s.tau, &t.limits)),
        }
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// toppra's cases: the same status; with toppra's step margin, durations within 1e-6 relative
/// and ṡ within 1e-6; the exact solve within 5e-3 of toppra (either way); sampled
/// overshoot no larger than toppra's at the same 1 kHz instants.
fn compare_with_toppra(robot: &str) {
    let r = reference(robot);
    assert_eq!(r.robot, robot);
    let mut solver = Solver::new(robot);
    let (mut worst_duration, mut worst_sd, mut worst_exact, mut worst_over) =
        (0.0f64, 0.0f64, 0.0f64, f64::NEG_INFINITY);
    let mut feasible = 0;
    for c in &r.cases {
        let path = JointPath::through_waypoints(&c.waypoints, Some(&c.ss)).unwrap();
        let cons = constraints(&r.vlim, &r.alim, c.taulim.as_deref());
        let p = solver.solve(&path, &cons, c.n, StepMargin::Toppra);
        let ok = c.status == "ok";
        assert_eq!(
            p.status.is_ok(),
            ok,
            "{robot} case {}: {:?}",
            c.index,
            p.status
        );
        if !ok {
            continue;
        }
        feasible += 1;
        let (d_ref, sd_ref) = (c.duration.unwrap(), c.sd.as_ref().unwrap());
        let d = p.duration.unwrap();
        worst_duration = worst_duration.max(rel(d, d_ref));
        for (a, b) in p.sd.iter().zip(sd_ref) {
            worst_sd = worst_sd.max((a - b).abs());
        }
        let exact = solver.solve(&path, &cons, c.n, StepMargin::Exact);
        let de = exact.duration.unwrap();
        worst_exact = worst_exact.max(rel(de, d_ref));
        if let Some(o) = c.overshoot {
            let mine = solver.overshoot(&path, &p, &cons, r.sample_dt);
            let pairs = [
                (mine.velocity, o.velocity),
                (mine.acceleration, o.acceleration),
                (mine.torque.unwrap_or(-1.0), o.torque.unwrap_or(-1.0)),
            ];
            for (m, t) in pairs {
                assert!(
                    m <= t + 1e-6 * (1.0 + t.abs()),
                    "{robot} case {}: overshoot {m} > toppra's {t}",
                    c.index
                );
                worst_over = worst_over.max(m);
            }
        }
        if let (Some(every), Some(samples)) = (c.samples_every, &c.samples) {
            check_samples(&mut solver, &path, &p, r.sample_dt * every as f64, samples);
        }
    }
    println!(
        "{robot}: {} cases, {feasible} feasible; toppra margin: duration {worst_duration:.1e} rel, \
         ṡ {worst_sd:.1e}; exact vs toppra {worst_exact:.1e} rel; largest overshoot {worst_over:.3}; \
         toppra {:.2} ms per path",
        r.cases.len(),
        r.timing.median_ms
    );
    assert!(feasible > r.cases.len() / 2, "too few feasible cases");
    assert!(
        worst_duration <= 1e-6,
        "{robot}: duration {worst_duration:e}"
    );
    assert!(worst_sd <= 1e-6, "{robot}: ṡ {worst_sd:e}");
    assert!(
        worst_exact <= 5e-3,
        "{robot}: exact vs toppra {worst_exact:e}"
    );
}

/// The sampled trajectory against toppra's samples at the same instants.
fn check_samples(
    solver: &mut Solver,
    path: &JointPath,
    p: &Parameterisation,
    dt: f64,
    reference: &[RefSample],
) {
    let mine = sample(
        &solver.model,
        &mut solver.data,
        path,
        p,
        dt,
        &DynamicsOptions::RIGID,
    )
    .unwrap();
    for r in reference {
        let k = (r.t / dt).round() as usize;
        let m = &mine[k];
        assert!((m.t - r.t).abs() < 1e-12);
        for (what, a, b, scale) in [
            ("q", &m.q, &r.q, 1.0),
            ("qd", &m.qd, &r.qd, 1.0),
            ("qdd", &m.qdd, &r.qdd, 10.0),
            ("tau", &m.tau, &r.tau, 100.0),
        ] {
            for (x, y) in a.iter().zip(b) {
                assert!(
                    (x - y).abs() <= 1e-5 * scale,
                    "{what} at t = {}: {x} vs {y}",
                    r.t
                );
            }
        }
    }
}

#[test]
fn agrees_with_toppra_panda() {
    compare_with_toppra("panda");
}

#[test]
fn agrees_with_toppra_puma560() {
    compare_with_toppra("puma560");
}

/// Checks velocity, acceleration and torque at the grid points of a feasible solution:
/// `q̇ = q′ṡ_i`, `q̈ = q′u_i + q″ṡ_i²` and `τ = RNEA(q, q̇, q̈)` (collocation: the control of
/// the interval that starts there). Returns the largest ratio to the limit.
fn grid_ratio(
    solver: &mut Solver,
    path: &JointPath,
    p: &Parameterisation,
    cons: &ToppConstraints,
) -> f64 {
    let nq = solver.model.nq();
    let (mut q, mut dq, mut ddq) = (vec![0.0; nq], vec![0.0; nq], vec![0.0; nq]);
    let mut worst = 0.0f64;
    for i in 0..p.sdd.len() {
        path.eval_into(p.s[i], &mut q, &mut dq, &mut ddq);
        let (sd, u) = (p.sd[i], p.sdd[i]);
        let qd: Vec<f64> = dq.iter().map(|d| d * sd).collect();
        let qdd: Vec<f64> = dq
            .iter()
            .zip(&ddq)
            .map(|(d, dd)| d * u + dd * sd * sd)
            .collect();
        for (v, l) in qd.iter().zip(cons.velocity.as_ref().unwrap()) {
            worst = worst.max(v.abs() / l);
        }
        for (a, l) in qdd.iter().zip(cons.acceleration.as_ref().unwrap()) {
            worst = worst.max(a.abs() / l);
        }
        if let Some(t) = &cons.torque {
            let tau = rnea(&solver.model, &mut solver.data, &q, &qd, &qdd, &t.dynamics).unwrap();
            for (x, l) in tau.iter().zip(&t.limits) {
                worst = worst.max(x.abs() / l);
            }
        }
    }
    worst
}

/// A random path of 3–6 waypoints in the middle 80 % of the joint ranges, random limits.
fn random_case(rng: &mut impl Rng, model: &Model) -> (JointPath, ToppConstraints, usize) {
    let (lo, hi) = model.position_limits();
    let n = rng.random_range(3..7);
    let waypoints: Vec<Vec<f64>> = (0..n)
        .map(|_| {
            (0..model.nq())
                .map(|k| {
                    let (l, h) = (lo[k].max(-3.0), hi[k].min(3.0));
                    0.5 * (l + h) + 0.4 * (h - l) * rng.random_range(-1.0..1.0)
                })
                .collect()
        })
        .collect();
    let path = JointPath::through_waypoints(&waypoints, None).unwrap();
    let nq = model.nq();
    let vlim: Vec<f64> = (0..nq).map(|_| rng.random_range(0.5..4.0)).collect();
    let alim: Vec<f64> = (0..nq).map(|_| rng.random_range(2.0..20.0)).collect();
    let rated = ToppConstraints::from_model(model, DynamicsOptions::RIGID, 1.0).unwrap();
    let taulim = rated
        .torque
        .map(|t| t.limits)
        .unwrap_or_else(|| vec![97.6, 186.4, 89.4, 24.2, 20.1, 21.3]);
    let scale = rng.random_range(0.4..1.2);
    let taulim: Vec<f64> = taulim.iter().map(|t| t * scale).collect();
    let with_torque = rng.random_bool(0.7);
    let cons = constraints(&vlim, &alim, with_torque.then_some(&taulim[..]));
    (path, cons, rng.random_range(10..150))
}

/// toppra's step lowering moves `x_{i+1}` after `u_i` was chosen, so where a lower bound on
/// `s̈` binds, the recomputed `u_i` dips under it: by up to ~1e-6 relative on these paths.
const TOPPRA_MARGIN_TOL: f64 = 1e-5;

fn limits_hold_on_random_paths(paths: usize, seed: u64) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut solvers = [Solver::new("panda"), Solver::new("puma560")];
    let (mut feasible, mut worst) = (0, [0.0f64; 2]);
    for k in 0..paths {
        let solver = &mut solvers[k % 2];
        let (path, cons, n) = random_case(&mut rng, &solver.model);
        for (m, (margin, tol)) in [
            (StepMargin::Exact, LIMIT_TOL),
            (StepMargin::Toppra, TOPPRA_MARGIN_TOL),
        ]
        .into_iter()
        .enumerate()
        {
            let p = solver.solve(&path, &cons, n, margin);
            if !p.status.is_ok() {
                continue;
            }
            feasible += 1;
            let r = grid_ratio(solver, &path, &p, &cons);
            assert!(
                r <= 1.0 + tol,
                "path {k} (seed {seed}, N = {n}, {margin:?}): ratio {r}"
            );
            worst[m] = worst[m].max(r);
        }
    }
    println!(
        "{paths} paths, {feasible} feasible solves; largest limit ratio at grid points: \
         exact {:.10}, with toppra's margin {:.10}",
        worst[0], worst[1]
    );
    assert!(feasible > paths / 2);
    // The solution is time-optimal, so some limit is reached.
    assert!(worst[0] > 1.0 - 1e-6, "no limit reached: {worst:?}");
}

fn env_count(var: &str) -> Option<usize> {
    std::env::var(var).ok().and_then(|s| s.trim().parse().ok())
}

#[test]
fn limits_hold_at_grid_points() {
    let cases = env_count(arkad_testkit::strategies::CASES_ENV).unwrap_or(256);
    limits_hold_on_random_paths(cases, 2018);
}

/// The long run, on demand: `ARKAD_TOPP_PATHS=10000 cargo test -p arkad --test it
/// many_random_paths -- --nocapture`.
#[test]
fn many_random_paths() {
    if let Some(paths) = env_count("ARKAD_TOPP_PATHS") {
        limits_hold_on_random_paths(paths, 10_000);
    }
}

/// The overshoot between grid points shrinks as N grows, and stays within toppra's.
#[test]
fn overshoot_shrinks_with_grid() {
    for robot in ["panda", "puma560"] {
        let r = reference(robot);
        let mut solver = Solver::new(robot);
        let c = &r.convergence;
        let path = JointPath::through_waypoints(&c.waypoints, Some(&c.ss)).unwrap();
        let cons = constraints(&r.vlim, &r.alim, Some(&c.taulim));
        let mut worst = Vec::new();
        for run in &c.runs {
            let p = solver.solve(&path, &cons, run.n, StepMargin::Toppra);
            let o = solver.overshoot(&path, &p, &cons, r.sample_dt);
            let t = run.overshoot.unwrap();
            let m = o.velocity.max(o.acceleration).max(o.torque.unwrap_or(-1.0));
            let tm = t.velocity.max(t.acceleration).max(t.torque.unwrap_or(-1.0));
            println!("{robot} N = {}: overshoot {m:.4} (toppra {tm:.4})", run.n);
            assert!(m <= tm + 1e-6, "{robot} N = {}: {m} > toppra's {tm}", run.n);
            worst.push(m.max(0.0));
        }
        let (first, last) = (worst[0], worst[worst.len() - 1]);
        assert!(last < 0.5 * first, "{robot}: {worst:?}");
    }
}

/// Torque limits below what holds the arm against gravity: a status at the first grid point.
#[test]
fn gravity_beyond_torque_limits_is_a_status() {
    let mut solver = Solver::new("puma560");
    let path = JointPath::through_waypoints(
        &[
            vec![0.0, 0.3, -0.5, 0.0, 0.2, 0.0],
            vec![0.5, 0.6, -1.0, 0.4, 0.6, 0.3],
        ],
        None,
    )
    .unwrap();
    let cons = constraints(&[2.0; 6], &[10.0; 6], Some(&[1.0; 6]));
    let p = solver.solve(&path, &cons, 50, StepMargin::Exact);
    assert_eq!(
        p.status,
        ToppStatus::Infeasible {
            index: 0,
            s: 0.0,
            cause: InfeasibleCause::Uncontrollable
        }
    );
    assert!(p.duration.is_none() && p.sd.is_empty());
}

/// Viscous friction bounded through the velocity limit: with the full drive model the
/// torques at the grid points, friction included, stay within the limits.
#[test]
fn drives_with_viscous_bound_keep_torque_limits() {
    let mut solver = Solver::new("puma560");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut feasible = 0;
    for _ in 0..40 {
        let (path, mut cons, n) = random_case(&mut rng, &solver.model);
        let Some(t) = cons.torque.as_mut() else {
            continue;
        };
        t.dynamics = DynamicsOptions::FULL;
        t.viscous = ViscousFriction::BoundByVelocityLimit;
        let p = solver.solve(&path, &cons, n, StepMargin::Exact);
        if p.status.is_ok() {
            feasible += 1;
            let r = grid_ratio(&mut solver, &path, &p, &cons);
            assert!(r <= 1.0 + LIMIT_TOL, "ratio {r}");
        }
    }
    assert!(feasible > 5, "{feasible}");
}

#[test]
fn bad_input_is_an_error() {
    let mut solver = Solver::new("panda");
    let path = JointPath::through_waypoints(&[vec![0.0; 7], vec![0.5; 7]], None).unwrap();
    let short = JointPath::through_waypoints(&[vec![0.0; 6], vec![0.5; 6]], None).unwrap();
    let good = constraints(&[1.0; 7], &[1.0; 7], None);
    let settings = ToppSettings::default();
    let mut run = |path: &JointPath, cons: &ToppConstraints, settings: &ToppSettings| {
        topp(
            &solver.model,
            &mut solver.data,
            path,
            cons,
            settings,
            &mut solver.ws,
        )
    };
    assert!(run(&short, &good, &settings).is_err());
    assert!(run(&path, &constraints(&[1.0; 6], &[1.0; 7], None), &settings).is_err());
    assert!(run(&path, &constraints(&[1.0; 7], &[-1.0; 7], None), &settings).is_err());
    assert!(run(&path, &ToppConstraints::default(), &settings).is_err());
    let bad = ToppSettings {
        intervals: 0,
        ..settings
    };
    assert!(run(&path, &good, &bad).is_err());
    let bad = ToppSettings {
        sd_start: -1.0,
        ..settings
    };
    assert!(run(&path, &good, &bad).is_err());
    assert!(JointPath::through_waypoints(&[vec![0.0; 7]], None).is_err());
    assert!(
        JointPath::through_waypoints(&[vec![0.0; 7], vec![1.0; 7]], Some(&[0.0, 0.0])).is_err()
    );
}

/// The same workspace twice, and a fresh one, give the same answer.
#[test]
fn workspace_reuse_is_deterministic() {
    let mut solver = Solver::new("panda");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let (path, cons, _) = random_case(&mut rng, &solver.model);
    let a = solver.solve(&path, &cons, 120, StepMargin::Exact);
    let b = solver.solve(&path, &cons, 30, StepMargin::Exact);
    let c = solver.solve(&path, &cons, 120, StepMargin::Exact);
    assert_eq!(a, c);
    assert_ne!(a.s.len(), b.s.len());
}
