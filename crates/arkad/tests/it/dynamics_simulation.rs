//! Integrators and simulation: convergence orders, dense output, energy conservation, the
//! torque laws, joint limits and the reference CSV.

use std::ops::ControlFlow;

use arkad::dynamics::{
    gravity, simulate, AdaptiveSettings, DynamicsOptions, Integrator, JointTrajectory, LimitPolicy,
    SimulationSettings, SimulationStatus, TorqueLaw,
};
use arkad::dynamics::{AdaptiveStep, SecondOrderSystem, Workspace};
use arkad::model::robots::builtin;
use arkad::{Model, Result};
use nalgebra::DVector;

/// The harmonic oscillator q̈ = −q, with q(t) = cos t from q(0) = 1, q̇(0) = 0.
struct Oscillator;

impl SecondOrderSystem for Oscillator {
    fn acceleration(&mut self, _: f64, q: &[f64], _: &[f64], qdd: &mut [f64]) -> Result<()> {
        qdd[0] = -q[0];
        Ok(())
    }
}

fn oscillator_error(method: Integrator, h: f64) -> f64 {
    let mut ws = Workspace::new(1);
    let mut x = [1.0, 0.0];
    let steps = (1.0 / h).round() as usize;
    for k in 0..steps {
        ws.fixed_step(method, &mut Oscillator, k as f64 * h, &mut x, h)
            .unwrap();
    }
    (x[0] - 1f64.cos()).abs().max((x[1] + 1f64.sin()).abs())
}

#[test]
fn fixed_step_methods_converge_at_their_order() {
    for (method, order) in [
        (Integrator::Euler, 1.0),
        (Integrator::SemiImplicitEuler, 1.0),
        (Integrator::Rk4, 4.0),
    ] {
        let (coarse, fine) = (
            oscillator_error(method, 0.01),
            oscillator_error(method, 0.005),
        );
        let observed = (coarse / fine).log2();
        assert!(
            (observed - order).abs() < 0.1,
            "{method}: observed order {observed}"
        );
    }
}

#[test]
fn dormand_prince_meets_its_tolerance_and_its_dense_output_is_4th_order() {
    let settings = AdaptiveSettings {
        rtol: 1e-10,
        atol: 1e-12,
        ..AdaptiveSettings::default()
    };
    let mut ws = Workspace::new(1);
    let (mut x, mut t, mut h) = ([1.0, 0.0], 0.0, 0.1f64);
    let mut out = [0.0; 2];
    let mut worst_dense: f64 = 0.0;
    while t < 10.0 {
        let AdaptiveStep::Accepted { h: taken, h_next } = ws
            .adaptive_step(&mut Oscillator, t, &mut x, h.min(10.0 - t), &settings)
            .unwrap()
        else {
            panic!("step too small")
        };
        for theta in [0.25, 0.5, 0.75] {
            ws.dense_output(theta, &mut out);
            worst_dense = worst_dense.max((out[0] - (t + theta * taken).cos()).abs());
        }
        (t, h) = (t + taken, h_next);
    }
    assert!(
        (x[0] - 10f64.cos()).abs() < 1e-8,
        "end error {}",
        (x[0] - 10f64.cos()).abs()
    );
    assert!(worst_dense < 1e-8, "dense output error {worst_dense}");
    // Loose tolerance, big steps: the interpolant stays close (a wrong coefficient gives ~1e-3).
    let loose = AdaptiveSettings {
        rtol: 1e-5,
        atol: 1e-7,
        ..AdaptiveSettings::default()
    };
    let (mut x, mut t, mut h, mut worst) = ([1.0, 0.0], 0.0, 0.5f64, 0.0f64);
    while t < 10.0 {
        let AdaptiveStep::Accepted { h: taken, h_next } = ws
            .adaptive_step(&mut Oscillator, t, &mut x, h.min(10.0 - t), &loose)
            .unwrap()
        else {
            panic!("step too small")
        };
        ws.dense_output(0.5, &mut out);
        worst = worst.max((out[0] - (t + 0.5 * taken).cos()).abs());
        (t, h) = (t + taken, h_next);
    }
    assert!(worst < 1e-4, "loose dense output error {worst}");
}

/// Runs a simulation and returns the samples as rows `t, q…, qd…, qdd…, tau…, energy`.
fn run(
    model: &Model,
    q0: &[f64],
    law: &TorqueLaw,
    settings: &SimulationSettings,
) -> (arkad::dynamics::SimulationReport, Vec<Vec<f64>>) {
    let mut data = model.data();
    let mut rows = Vec::new();
    let report = simulate(
        model,
        &mut data,
        q0,
        &vec![0.0; q0.len()],
        law,
        settings,
        |s| {
            let mut r = vec![s.t];
            r.extend(s.q.iter().chain(s.qd).chain(s.qdd).chain(s.tau));
            r.push(s.energy.total());
            rows.push(r);
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    (report, rows)
}

#[test]
fn free_fall_conserves_energy_with_rk4_and_rk45_and_samples_every_dt() {
    let model = builtin("puma560").unwrap();
    let q0 = [0.3, -0.5, 0.8, -1.2, 0.4, 0.9];
    for integrator in Integrator::ALL {
        let settings = SimulationSettings {
            duration: 1.0,
            dt: 1e-3,
            integrator,
            options: DynamicsOptions::RIGID,
            limits: LimitPolicy::Report,
            ..SimulationSettings::default()
        };
        let (report, rows) = run(&model, &q0, &TorqueLaw::Zero, &settings);
        assert_eq!(report.status, SimulationStatus::Completed);
        assert_eq!(rows.len(), 1001, "{integrator}");
        assert!(
            rows.iter()
                .enumerate()
                .all(|(k, r)| r[0] == k as f64 * 1e-3),
            "{integrator}: sample times"
        );
        let drift = (rows.last().unwrap().last().unwrap() - rows[0].last().unwrap()).abs();
        let bound = match integrator {
            Integrator::Euler | Integrator::SemiImplicitEuler => 1.0,
            Integrator::Rk4 | Integrator::DormandPrince45 => 1e-6,
        };
        assert!(drift < bound, "{integrator}: energy drift {drift}");
    }
}

#[test]
fn friction_dissipates_energy() {
    let model = builtin("puma560").unwrap();
    let q0 = [0.3, -0.5, 0.8, -1.2, 0.4, 0.9];
    let mut o = DynamicsOptions::FULL;
    o.friction = arkad::dynamics::FrictionModel::Smooth { epsilon: 1e-3 };
    let settings = SimulationSettings {
        duration: 1.0,
        options: o,
        ..SimulationSettings::default()
    };
    let (_, rows) = run(&model, &q0, &TorqueLaw::Zero, &settings);
    let energy: Vec<f64> = rows.iter().map(|r| *r.last().unwrap()).collect();
    assert!(
        energy.windows(2).all(|w| w[1] <= w[0] + 1e-9),
        "energy must not grow under friction"
    );
    assert!(energy[0] - energy.last().unwrap() > 1.0);
}

#[test]
fn pd_with_gravity_compensation_reaches_its_set_point() {
    let model = builtin("puma560").unwrap();
    let target = DVector::from_vec(vec![0.3, -0.4, 0.2, -0.8, 0.1, 1.5]);
    let law = TorqueLaw::Pd {
        target: target.clone(),
        kp: DVector::from_element(6, 100.0),
        kd: DVector::from_element(6, 20.0),
        gravity_compensation: true,
    };
    let mut o = DynamicsOptions::FULL;
    o.friction = arkad::dynamics::FrictionModel::Off;
    let settings = SimulationSettings {
        duration: 6.0,
        dt: 2e-3,
        options: o,
        ..SimulationSettings::default()
    };
    let (report, rows) = run(&model, &[0.0, -0.3, 0.0, -0.5, 0.0, 1.2], &law, &settings);
    assert_eq!(report.status, SimulationStatus::Completed);
    let last = rows.last().unwrap();
    let err = (0..6)
        .map(|k| (last[1 + k] - target[k]).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-4, "set-point error {err}");
    // At rest at the set point the torque is the gravity torque.
    let mut data = model.data();
    let g = gravity(&model, &mut data, &last[1..7]).unwrap();
    assert!(
        (0..6).all(|k| (last[1 + 18 + k] - g[k]).abs() < 1e-2),
        "holding torque"
    );
}

#[test]
fn a_blow_up_ends_the_run_as_diverged() {
    // Gains far beyond what a 2 ms step of explicit Euler can integrate.
    let model = builtin("panda-mdh").unwrap();
    let law = TorqueLaw::Pd {
        target: DVector::zeros(7),
        kp: DVector::from_element(7, 1e6),
        kd: DVector::from_element(7, 1e4),
        gravity_compensation: false,
    };
    let settings = SimulationSettings {
        duration: 1.0,
        dt: 2e-3,
        integrator: Integrator::Euler,
        ..SimulationSettings::default()
    };
    let (report, _) = run(&model, &[0.1; 7], &law, &settings);
    assert!(
        matches!(report.status, SimulationStatus::Diverged { .. }),
        "{:?}",
        report.status
    );
}

/// The CSV of `q_r(t) = q0 + a·sin(ωt)` with its derivatives, and a `qddd` column to ignore.
fn reference_csv(q0: &[f64], a: f64, w: f64, duration: f64, dt: f64) -> String {
    let n = q0.len();
    let mut cols = vec!["t".to_string()];
    for p in ["q", "qd", "qdd", "qddd"] {
        cols.extend((1..=n).map(|k| format!("{p}{k}")));
    }
    let mut text = cols.join(",") + "\n";
    let steps = (duration / dt).round() as usize;
    for i in 0..=steps {
        let t = i as f64 * dt;
        let (s, c) = (w * t).sin_cos();
        let mut row = vec![t];
        row.extend(q0.iter().map(|q| q + a * s));
        row.extend(std::iter::repeat_n(a * w * c, n));
        row.extend(std::iter::repeat_n(-a * w * w * s, n));
        row.extend(std::iter::repeat_n(-a * w * w * w * c, n));
        text += &(row
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(",")
            + "\n");
    }
    text
}

#[test]
fn computed_torque_control_tracks_a_csv_reference() {
    let model = builtin("puma560").unwrap();
    let q0 = [0.1, -0.3, 0.4, 0.2, -0.5, 0.3];
    let reference =
        JointTrajectory::from_csv_str(&reference_csv(&q0, 0.3, 2.0, 3.0, 1e-3), 6, "reference")
            .unwrap();
    let law = TorqueLaw::ComputedTorque {
        reference,
        kp: DVector::from_element(6, 100.0),
        kd: DVector::from_element(6, 20.0),
    };
    let mut o = DynamicsOptions::FULL;
    o.friction = arkad::dynamics::FrictionModel::Smooth { epsilon: 1e-3 };
    let settings = SimulationSettings {
        duration: 2.0,
        options: o,
        ..SimulationSettings::default()
    };
    let start: Vec<f64> = q0.iter().map(|q| q + 0.05).collect();
    let (report, rows) = run(&model, &start, &law, &settings);
    assert_eq!(report.status, SimulationStatus::Completed);
    let last = rows.last().unwrap();
    let t = last[0];
    let err = (0..6)
        .map(|k| (last[1 + k] - (q0[k] + 0.3 * (2.0 * t).sin())).abs())
        .fold(0.0, f64::max);
    // The error decays as e^{−10 t}(1 + 10 t)·0.05 ≈ 2e-9; interpolation of the reference
    // between its 1 ms samples leaves ~1e-7.
    assert!(err < 1e-5, "tracking error {err}");
}

#[test]
fn joint_limits_stop_report_or_clamp() {
    let model = builtin("puma560").unwrap();
    // Joint 2 (limits −π/4 … 5π/4) falls below its lower limit under gravity.
    let q0 = [0.0, -0.7, 0.0, 0.0, 0.0, 0.0];
    let base = SimulationSettings {
        duration: 1.0,
        options: DynamicsOptions::RIGID,
        ..SimulationSettings::default()
    };
    let stop = SimulationSettings {
        limits: LimitPolicy::Stop,
        ..base
    };
    let (report, rows) = run(&model, &q0, &TorqueLaw::Zero, &stop);
    let SimulationStatus::JointLimit { index, time } = report.status else {
        panic!("{:?}", report.status)
    };
    assert_eq!(index, 1);
    assert!(time > 0.0 && time < 1.0 && rows.len() == report.samples);
    assert!(rows.iter().all(|r| r[2] >= -std::f64::consts::FRAC_PI_4));
    let (report, _) = run(&model, &q0, &TorqueLaw::Zero, &base);
    assert_eq!(report.status, SimulationStatus::Completed);
    assert!(
        report.limit_events.iter().any(|e| e.index == 1),
        "{:?}",
        report.limit_events
    );
    let clamp = SimulationSettings {
        limits: LimitPolicy::Clamp,
        ..base
    };
    for integrator in [Integrator::Rk4, Integrator::DormandPrince45] {
        let (report, rows) = run(
            &model,
            &q0,
            &TorqueLaw::Zero,
            &SimulationSettings {
                integrator,
                ..clamp
            },
        );
        assert_eq!(report.status, SimulationStatus::Completed);
        assert!(
            rows.iter().all(|r| r[2] >= -std::f64::consts::FRAC_PI_4),
            "{integrator}: clamped"
        );
        assert_eq!(
            report.limit_events.iter().filter(|e| e.index == 1).count(),
            1,
            "{integrator}: one excursion"
        );
    }
}

#[test]
fn reference_csv_columns_are_found_by_name() {
    let text = "# a comment\nqd1,t,q1,qdd1,extra\n0.5,0,1,0,9\n\n0.5,1,1.5,0,9\n";
    let r = JointTrajectory::from_csv_str(text, 1, "r.csv").unwrap();
    let (mut q, mut qd, mut qdd) = ([0.0], [0.0], [0.0]);
    r.sample(0.5, &mut q, &mut qd, &mut qdd);
    assert_eq!((q[0], qd[0], qdd[0]), (1.25, 0.5, 0.0));
    r.sample(7.0, &mut q, &mut qd, &mut qdd);
    assert_eq!(q[0], 1.5);
    let e = JointTrajectory::from_csv_str("t,q1,qd1\n0,1,2\n", 1, "r.csv").unwrap_err();
    assert_eq!(
        e.to_string(),
        "r.csv:1: no column 'qdd1' in the header (t,q1,qd1)"
    );
    let e =
        JointTrajectory::from_csv_str("t,q1,qd1,qdd1\n0,1,2,3\n0,1,x,3\n", 1, "r.csv").unwrap_err();
    assert_eq!(
        e.to_string(),
        "r.csv:3:3: column 'qd1': 'x' is not a finite number"
    );
    let e =
        JointTrajectory::from_csv_str("t,q1,qd1,qdd1\n1,1,2,3\n0,1,2,3\n", 1, "r.csv").unwrap_err();
    assert!(e.to_string().contains("increase strictly"), "{e}");
}

#[test]
fn bad_settings_are_errors() {
    let model = builtin("planar2r").unwrap();
    let mut data = model.data();
    let bad = SimulationSettings {
        dt: 0.0,
        ..SimulationSettings::default()
    };
    let e = simulate(
        &model,
        &mut data,
        &[0.0; 2],
        &[0.0; 2],
        &TorqueLaw::Zero,
        &bad,
        |_| ControlFlow::Continue(()),
    )
    .unwrap_err();
    assert!(e.to_string().contains("dt"), "{e}");
    let law = TorqueLaw::Constant(DVector::zeros(3));
    let e = simulate(
        &model,
        &mut data,
        &[0.0; 2],
        &[0.0; 2],
        &law,
        &SimulationSettings::default(),
        |_| ControlFlow::Continue(()),
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "tau: expected 2 values, got 3");
}

/// The table in the `simulate` module docs: total-energy drift of 10 s of free fall, printed
/// with `--nocapture`: explicit Euler drifts, RK4 and RK45 barely.
#[test]
fn energy_drift_over_ten_seconds() {
    let model = builtin("puma560").unwrap();
    let q0 = [0.3, -0.5, 0.8, -1.2, 0.4, 0.9];
    println!("| integrator | steps | energy drift after 10 s (J) |");
    let mut drifts = Vec::new();
    for integrator in Integrator::ALL {
        let settings = SimulationSettings {
            duration: 10.0,
            dt: 1e-3,
            integrator,
            options: DynamicsOptions::RIGID,
            limits: LimitPolicy::Report,
            ..SimulationSettings::default()
        };
        let (report, rows) = run(&model, &q0, &TorqueLaw::Zero, &settings);
        assert_eq!(report.status, SimulationStatus::Completed);
        let e: Vec<f64> = rows.iter().map(|r| *r.last().unwrap()).collect();
        let drift = e.last().unwrap() - e[0];
        println!("| {integrator} | {} | {drift:+.3e} |", report.steps);
        drifts.push((integrator, drift.abs()));
    }
    let of = |i: Integrator| drifts.iter().find(|(j, _)| *j == i).unwrap().1;
    assert!(
        of(Integrator::Rk4) < 1e-7,
        "rk4 drift {}",
        of(Integrator::Rk4)
    );
    assert!(of(Integrator::DormandPrince45) < 1e-5);
    assert!(
        of(Integrator::Euler) > 1e6 * of(Integrator::Rk4),
        "Euler drifts"
    );
    assert!(of(Integrator::SemiImplicitEuler) < of(Integrator::Euler));
}
