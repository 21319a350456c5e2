//! Simulator in the loop: simulate a built-in robot with known parameters along an optimised
//! excitation trajectory (computed-torque control), add torque noise, identify, and check the
//! recovered base parameters and the torques predicted on a second trajectory.
//!
//! Tolerances, as functions of the torque noise σ (N·m): each base parameter within
//! `5·σ_πi` of its true value, with `σ_πi = σ·sqrt((Ȳ_bᵀȲ_b)⁻¹ᵢᵢ)` the standard deviation the
//! estimator reports (proportional to σ; 5σ makes a false alarm among ~60 parameters unlikely
//! below 10⁻⁴); the estimated noise within 15 % of σ; the validation RMS per joint within
//! [0.85·σ, 1.2·σ] (the noise of the new log, plus the small error of the parameters).
//! Without noise the parameters are recovered to 1e-6 (relative), the rounding of the
//! simulation's torques.

use std::ops::ControlFlow;

use arkad::dynamics::{simulate, DynamicsOptions, JointTrajectory, SimulationSettings, TorqueLaw};
use arkad::identification::{
    estimate, optimize_excitation, parameters, BaseParameterSettings, BaseParameters,
    EstimationSettings, ExcitationSettings, FourierTrajectory, LambdaChoice, Method, Observations,
    ParameterSet, Samples,
};
use arkad::Model;
use nalgebra::DVector;
use rand::Rng;

const DT: f64 = 2e-3;

/// Simulates `model` following `traj` for one period under computed-torque control, logging
/// every sample with Gaussian noise of standard deviation `noise` on the torques.
fn simulated_log(model: &Model, traj: &FourierTrajectory, noise: f64, seed: u64) -> Samples {
    let n = model.nq();
    let period = traj.period();
    let steps = (period / DT).round() as usize;
    let (mut times, mut qs, mut qds, mut qdds) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 0..=steps {
        let t = k as f64 * DT;
        traj.evaluate(t, &mut q, &mut qd, &mut qdd);
        times.push(t);
        qs.push(DVector::from_column_slice(&q));
        qds.push(DVector::from_column_slice(&qd));
        qdds.push(DVector::from_column_slice(&qdd));
    }
    let reference = JointTrajectory::new(times, &qs, &qds, &qdds).unwrap();
    let law = TorqueLaw::ComputedTorque {
        reference,
        kp: DVector::from_element(n, 400.0),
        kd: DVector::from_element(n, 40.0),
    };
    let settings = SimulationSettings {
        duration: period,
        dt: DT,
        ..SimulationSettings::default()
    };
    let mut data = model.data();
    let mut rng = arkad_testkit::rng(seed);
    let mut gauss = move || rng.sample::<f64, _>(rand_distr::StandardNormal);
    let mut log = Samples {
        t: Vec::new(),
        q: Vec::new(),
        qd: Vec::new(),
        qdd: Vec::new(),
        tau: Vec::new(),
    };
    let report = simulate(
        model,
        &mut data,
        qs[0].as_slice(),
        qds[0].as_slice(),
        &law,
        &settings,
        |s| {
            log.t.push(s.t);
            log.q.push(DVector::from_column_slice(s.q));
            log.qd.push(DVector::from_column_slice(s.qd));
            log.qdd.push(DVector::from_column_slice(s.qdd));
            log.tau.push(DVector::from_iterator(
                n,
                s.tau.iter().map(|t| t + noise * gauss()),
            ));
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    assert_eq!(report.status, arkad::dynamics::SimulationStatus::Completed);
    log
}

fn excitation(model: &Model, base: &BaseParameters, seed: u64) -> FourierTrajectory {
    let settings = ExcitationSettings {
        duration: 6.0,
        harmonics: 4,
        samples: 60,
        iterations: 80,
        seed,
        ..ExcitationSettings::default()
    };
    let r = optimize_excitation(model, base, &settings, |_, _| {}).unwrap();
    assert!(r.limits_ok, "{r:?}");
    assert!(r.condition.is_finite());
    r.trajectory
}

#[test]
fn identification_recovers_the_parameters_of_a_simulated_robot() {
    let model = arkad::model::robots::builtin("puma560").unwrap();
    let options = DynamicsOptions::FULL;
    let base = BaseParameters::compute(&model, options, &BaseParameterSettings::default()).unwrap();
    let truth = base
        .from_standard(&parameters(&model, ParameterSet::Full))
        .unwrap();
    let prior = parameters(&model, ParameterSet::Full);
    let (ident, valid) = (excitation(&model, &base, 1), excitation(&model, &base, 2));
    let noise = 0.05;
    let obs = Observations::build(
        &model,
        options,
        &simulated_log(&model, &ident, noise, 10),
        arkad::identification::DEFAULT_MIN_VELOCITY,
        |_, _| {},
    )
    .unwrap();
    let val = Observations::build(
        &model,
        options,
        &simulated_log(&model, &valid, noise, 11),
        0.0,
        |_, _| {},
    )
    .unwrap();

    let ols = estimate(&obs, &base, &prior, &EstimationSettings::default()).unwrap();
    let names = base.names();
    for i in 0..base.count() {
        let err = (ols.base[i] - truth[i]).abs();
        assert!(
            err <= 5.0 * ols.base_std[i],
            "{}: {} vs {} (σ {})",
            names[i],
            ols.base[i],
            truth[i],
            ols.base_std[i]
        );
    }
    for j in 0..model.nq() {
        assert!(
            (ols.sigma[j] / noise - 1.0).abs() < 0.15,
            "joint {j}: σ = {}",
            ols.sigma[j]
        );
    }
    let rms = |e: &arkad::identification::Estimate| {
        val.rms_per_joint(&(&val.tau - e.predict(&base, &val)))
    };
    for (j, r) in rms(&ols).iter().enumerate() {
        assert!(
            *r > 0.85 * noise && *r < 1.2 * noise,
            "OLS validation RMS of joint {j}: {r}"
        );
    }
    // The other methods fit as well.
    for method in [Method::Wls, Method::Damped, Method::Consistent] {
        let settings = EstimationSettings {
            method,
            lambda: LambdaChoice::Gcv,
            ..EstimationSettings::default()
        };
        let e = estimate(&obs, &base, &prior, &settings).unwrap();
        for (j, r) in rms(&e).iter().enumerate() {
            assert!(
                *r > 0.85 * noise && *r < 1.2 * noise,
                "{method:?} validation RMS of joint {j}: {r}"
            );
        }
        if method == Method::Consistent {
            assert!(
                e.consistency.links.iter().all(|l| l.consistent),
                "{:?}",
                e.consistency.links
            );
        }
    }
}

#[test]
fn noiseless_identification_is_exact() {
    let model = arkad::model::robots::builtin("planar2r").unwrap();
    let options = DynamicsOptions::FULL;
    let base = BaseParameters::compute(&model, options, &BaseParameterSettings::default()).unwrap();
    let prior = parameters(&model, ParameterSet::Full);
    let truth = base.from_standard(&prior).unwrap();
    let obs = Observations::build(
        &model,
        options,
        &simulated_log(&model, &excitation(&model, &base, 3), 0.0, 1),
        0.0,
        |_, _| {},
    )
    .unwrap();
    let ols = estimate(&obs, &base, &prior, &EstimationSettings::default()).unwrap();
    assert!(
        (&ols.base - &truth).amax() < 1e-6 * (1.0 + truth.amax()),
        "{}",
        (&ols.base - &truth).amax()
    );
}

/// Static samples excite only gravity: OLS refuses them, the damped estimate fits them and
/// changes the prior only within the row space of Ȳ (the prior fills every other direction),
/// for each way of choosing λ.
#[test]
fn damped_least_squares_works_where_ols_refuses() {
    let model = arkad::model::robots::builtin("planar2r").unwrap();
    let options = DynamicsOptions::RIGID;
    let base = BaseParameters::compute(&model, options, &BaseParameterSettings::default()).unwrap();
    let truth = parameters(&model, ParameterSet::Rigid);
    let mut data = model.data();
    let mut samples = Samples {
        t: Vec::new(),
        q: Vec::new(),
        qd: Vec::new(),
        qdd: Vec::new(),
        tau: Vec::new(),
    };
    let mut r = arkad_testkit::rng(5);
    for k in 0..40 {
        let q = DVector::from_fn(2, |_, _| r.random_range(-3.0..3.0));
        let zero = DVector::zeros(2);
        let tau = arkad::dynamics::rnea(
            &model,
            &mut data,
            q.as_slice(),
            zero.as_slice(),
            zero.as_slice(),
            &options,
        )
        .unwrap()
        .clone();
        samples.t.push(k as f64 * 0.1);
        samples.q.push(q);
        samples.qd.push(zero.clone());
        samples.qdd.push(zero);
        samples.tau.push(tau);
    }
    let obs = Observations::build(&model, options, &samples, 0.0, |_, _| {}).unwrap();
    let prior = truth.map(|v| 1.3 * v + 0.01);
    let err = estimate(&obs, &base, &prior, &EstimationSettings::default()).unwrap_err();
    assert!(err.to_string().contains("condition number"), "{err}");
    let svd = obs.y.clone().svd(false, true);
    let vt = svd.v_t.unwrap();
    let smax = svd.singular_values.max();
    for lambda in [
        LambdaChoice::Gcv,
        LambdaChoice::LCurve,
        LambdaChoice::Fixed(1e-6),
    ] {
        let settings = EstimationSettings {
            method: Method::Damped,
            lambda,
            ..EstimationSettings::default()
        };
        let e = estimate(&obs, &base, &prior, &settings).unwrap();
        let pi = e.standard.clone().unwrap();
        let step = &pi - &prior;
        // The step has no component along the right singular vectors Ȳ does not see.
        for (i, s) in svd.singular_values.iter().enumerate() {
            if *s < 1e-10 * smax {
                let along = vt.row(i).dot(&step.transpose());
                assert!(
                    along.abs() < 1e-9 * (1.0 + step.norm()),
                    "{lambda:?}: {along}"
                );
            }
        }
        // The fit to the (noise-free) data is no worse than the prior's, and good for a
        // small λ.
        let fit = (&obs.tau - &obs.y * &pi).norm();
        let prior_fit = (&obs.tau - &obs.y * &prior).norm();
        assert!(fit < prior_fit, "{lambda:?}: {fit} vs {prior_fit}");
        if lambda == LambdaChoice::Fixed(1e-6) {
            assert!(fit < 1e-6 * obs.tau.norm(), "{fit}");
        }
        assert!(e.lambda.unwrap() >= 0.0);
    }
}

/// A log with positions and torques only: q̇ and q̈ come from the zero-phase filter and central
/// differences, rows at rest are dropped for Coulomb friction, and the identified model still
/// predicts the torques to within 1 % of their RMS (the differentiation error, O(Δt²·ω²), and
/// the filter's attenuation near the trajectory's top harmonic are of that order).
#[test]
fn identification_from_positions_only() {
    use arkad::identification::{prepare, JointLog, PreprocessSettings};
    let model = arkad::model::robots::builtin("planar2r").unwrap();
    let options = DynamicsOptions::FULL;
    let base = BaseParameters::compute(&model, options, &BaseParameterSettings::default()).unwrap();
    let prior = parameters(&model, ParameterSet::Full);
    let full = simulated_log(&model, &excitation(&model, &base, 3), 0.0, 1);
    let log = JointLog {
        t: full.t.clone(),
        q: full.q.clone(),
        qd: None,
        qdd: None,
        tau: full.tau.clone(),
    };
    let samples = prepare(&log, &PreprocessSettings::default()).unwrap();
    assert_eq!(
        samples.len(),
        full.len() - 2,
        "differentiation drops the end samples"
    );
    let decimated = prepare(
        &log,
        &PreprocessSettings {
            decimate: 2,
            ..PreprocessSettings::default()
        },
    )
    .unwrap();
    assert_eq!(decimated.len(), samples.len().div_ceil(2));
    let min_velocity = arkad::identification::DEFAULT_MIN_VELOCITY;
    let obs = Observations::build(&model, options, &samples, min_velocity, |_, _| {}).unwrap();
    let slow = samples
        .qd
        .iter()
        .map(|qd| qd.iter().filter(|v| v.abs() < min_velocity).count())
        .sum::<usize>();
    assert!(slow > 0, "the trajectory starts and ends at rest");
    assert_eq!(obs.rows(), samples.len() * model.nq() - slow);
    let ols = estimate(&obs, &base, &prior, &EstimationSettings::default()).unwrap();
    let exact = Observations::build(&model, options, &full, 0.0, |_, _| {}).unwrap();
    let rms = exact.rms_per_joint(&(&exact.tau - ols.predict(&base, &exact)));
    let scale = exact.rms_per_joint(&exact.tau);
    for j in 0..model.nq() {
        assert!(
            rms[j] < 1e-2 * scale[j],
            "joint {j}: {} vs {}",
            rms[j],
            scale[j]
        );
    }
}
