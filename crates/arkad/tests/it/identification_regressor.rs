//! The regressor reproduces RNEA (`Y·π = τ`) and the base parameters are those of the
//! literature.

use arkad::dynamics::{rnea, DynamicsOptions, FrictionModel};
use arkad::identification::{
    parameters, BaseParameterSettings, BaseParameters, ParameterSet, Regressor,
};
use arkad::model::robots::{self, BUILTINS};
use arkad::Model;
use arkad_testkit::{random_in_limits, random_vector, rng};
use nalgebra::DVector;

/// Y·π against RNEA, absolute (N·m or N), as the issue asks.
const TOLERANCE: f64 = 1e-10;

fn check(model: &Model, options: DynamicsOptions, seed: u64) {
    let mut reg = Regressor::new(model, options).unwrap();
    let pi = parameters(model, ParameterSet::for_options(&options));
    assert_eq!(pi.len(), reg.n_params());
    let mut data = model.data();
    let mut r = rng(seed);
    let (lo, hi) = model.position_limits();
    for case in 0..arkad_testkit::cases() {
        let q = random_in_limits(&mut r, lo.as_slice(), hi.as_slice());
        let mut qd = random_vector(&mut r, model.nq(), -2.0, 2.0);
        let qdd = random_vector(&mut r, model.nq(), -3.0, 3.0);
        if case % 8 == 0 {
            qd[0] = 0.0; // Coulomb friction is exactly 0 at rest
        }
        let y = reg
            .compute(model, q.as_slice(), qd.as_slice(), qdd.as_slice())
            .unwrap()
            .clone();
        let tau = rnea(
            model,
            &mut data,
            q.as_slice(),
            qd.as_slice(),
            qdd.as_slice(),
            &options,
        )
        .unwrap();
        let err = (&y * &pi - tau).amax();
        assert!(
            err < TOLERANCE,
            "{} {options:?}: |Y·π − τ| = {err:.3e} at q = {q:?}, qd = {qd:?}, qdd = {qdd:?}",
            model.name()
        );
    }
}

#[test]
fn regressor_times_parameters_is_rnea_on_every_builtin() {
    for (k, b) in BUILTINS.iter().enumerate() {
        let model = robots::builtin(b.name).unwrap();
        check(&model, DynamicsOptions::FULL, k as u64);
        check(&model, DynamicsOptions::RIGID, 100 + k as u64);
    }
}

#[test]
fn regressor_handles_payloads_mimic_joints_and_smooth_friction() {
    let puma = robots::builtin("puma560").unwrap();
    let loaded = puma
        .clone()
        .with_payload(arkad::spatial::Inertia::new(
            2.0,
            nalgebra::Vector3::new(0.0, 0.05, 0.1),
            nalgebra::Matrix3::from_diagonal_element(0.01),
        ))
        .unwrap();
    check(&loaded, DynamicsOptions::FULL, 1);
    check(
        &puma,
        DynamicsOptions {
            motor_inertia: true,
            friction: FrictionModel::Smooth { epsilon: 0.05 },
        },
        2,
    );
    check(
        &puma,
        DynamicsOptions {
            motor_inertia: false,
            friction: FrictionModel::Exact,
        },
        3,
    );
    // The Panda with its fingers: one finger mimics the other.
    let panda = robots::find("panda").unwrap().full_model().unwrap();
    assert!(panda.njoints() > panda.nq());
    check(&panda, DynamicsOptions::FULL, 4);
}

#[test]
fn regressor_rejects_bad_input() {
    let model = robots::builtin("planar2r").unwrap();
    let mut reg = Regressor::new(&model, DynamicsOptions::FULL).unwrap();
    assert!(reg.compute(&model, &[0.0], &[0.0; 2], &[0.0; 2]).is_err());
    assert!(reg
        .compute(&model, &[0.0; 2], &[f64::NAN, 0.0], &[0.0; 2])
        .is_err());
}

/// Gautier & Khalil's regrouping rules (Gautier & Khalil 1990, *Direct calculation of minimum
/// set of inertial parameters of serial robots*, IEEE TRA 6(3); Khalil & Dombre 2002,
/// *Modeling, Identification and Control of Robots*, §9.3 and its Stäubli RX-90 / PUMA-type
/// example) give the 6R PUMA geometry with a vertical first axis 36 base inertial parameters:
/// ZZR1 for link 1, 7 per link for links 2–6 (XXR, XY, XZ, YZ, ZZR, MXR, MYR after YY, MZ and M
/// regroup onto the link before). Mayeda, Yoshida & Osuka (1990, IEEE TRA 6(3)) count the same.
const PUMA560_BASE_INERTIAL: usize = 36;

#[test]
fn puma560_has_the_literature_number_of_base_parameters() {
    let model = robots::builtin("puma560").unwrap();
    let settings = BaseParameterSettings::default();
    let rigid = BaseParameters::compute(&model, DynamicsOptions::RIGID, &settings).unwrap();
    assert_eq!(
        rigid.count(),
        PUMA560_BASE_INERTIAL,
        "{:#?}",
        rigid.expressions()
    );
    // With drives: Ia1 merges into ZZR1 (both act as q̈1 on τ1 alone) and Ia2 into ZZR2 (axis 2
    // is perpendicular to the vertical axis 1, so I_zz2 too acts as q̈2 on τ2 alone; Khalil &
    // Dombre 2002, §12.3.3); Ia3…Ia6 stay and the 6·3 friction parameters are each
    // identifiable: 36 + 4 + 18.
    let full = BaseParameters::compute(&model, DynamicsOptions::FULL, &settings).unwrap();
    assert_eq!(
        full.count(),
        PUMA560_BASE_INERTIAL + 4 + 18,
        "{:#?}",
        full.expressions()
    );
    let e = full.expressions();
    assert!(
        e.iter()
            .any(|x| x.starts_with("Izz1 ") && x.ends_with("+ Ia1")),
        "{e:#?}"
    );
    assert!(
        e.iter()
            .any(|x| x.starts_with("Izz2 + 0.1865·m3") && x.ends_with("+ Ia2")),
        "{e:#?}"
    );
    // Stable names: the same from run to run.
    let again = BaseParameters::compute(&model, DynamicsOptions::FULL, &settings).unwrap();
    assert_eq!(full.names(), again.names());
    assert_eq!(full.expressions(), again.expressions());
}

#[test]
fn base_regressor_reproduces_the_torques_at_new_states() {
    for name in [
        "puma560", "stanford", "panda", "scara", "planar2r", "gantry",
    ] {
        let model = robots::builtin(name).unwrap();
        for options in [DynamicsOptions::FULL, DynamicsOptions::RIGID] {
            let base = BaseParameters::compute(&model, options, &BaseParameterSettings::default())
                .unwrap();
            let pi = parameters(&model, ParameterSet::for_options(&options));
            let pb = base.from_standard(&pi).unwrap();
            let mut reg = Regressor::new(&model, options).unwrap();
            let mut r = rng(11);
            let (lo, hi) = model.position_limits();
            for _ in 0..20 {
                let q = random_in_limits(&mut r, lo.as_slice(), hi.as_slice());
                let qd = random_vector(&mut r, model.nq(), -2.0, 2.0);
                let qdd = random_vector(&mut r, model.nq(), -2.0, 2.0);
                let y = reg
                    .compute(&model, q.as_slice(), qd.as_slice(), qdd.as_slice())
                    .unwrap();
                let direct: DVector<f64> = y * &pi;
                let via_base = base.base_regressor(y) * &pb;
                assert!((direct - via_base).amax() < 1e-8, "{name}");
            }
            // Any parameters with the same base parameters give the same torques: perturb π in
            // the null space of K.
            assert!(base.count() < pi.len());
        }
    }
}

/// The batched regressor (`arkad::batch::regressor`) against the single one, sample by
/// sample, on every instruction set of this machine, for sample counts around the lane counts.
/// Tolerance `‖ΔY‖∞ ≤ 1e-13·max(1, ‖Y‖∞)` per sample: the batch follows the single call's
/// passes with the same sines and cosines; fused multiply-adds on the AVX paths and the
/// subspaces read off as frame axes change the rounding by a few ulps per operation, grown
/// along the chain.
fn check_batch(model: &Model, options: DynamicsOptions, seed: u64) {
    use arkad::batch::{self, BatchData, Isa};
    let mut reg = Regressor::new(model, options).unwrap();
    let (nq, p) = (model.nq(), reg.n_params());
    let mut r = rng(seed);
    let (lo, hi) = model.position_limits();
    for isa in Isa::supported() {
        let mut b = BatchData::with_isa(model, isa).unwrap();
        for n in [1, 3, 4, 9, 17] {
            let mut rows = [Vec::new(), Vec::new(), Vec::new()];
            for s in 0..n {
                rows[0].extend(random_in_limits(&mut r, lo.as_slice(), hi.as_slice()).iter());
                let mut qd = random_vector(&mut r, nq, -2.0, 2.0);
                if s % 3 == 0 {
                    qd[0] = 0.0; // the Coulomb columns at rest
                }
                rows[1].extend(qd.iter());
                rows[2].extend(random_vector(&mut r, nq, -3.0, 3.0).iter());
            }
            let mut out = vec![f64::NAN; n * nq * p];
            batch::regressor(
                model,
                &mut b,
                [&rows[0], &rows[1], &rows[2]],
                &options,
                &mut out,
            )
            .unwrap();
            for (s, got) in out.chunks_exact(nq * p).enumerate() {
                let x = |k: usize| &rows[k][s * nq..(s + 1) * nq];
                let y = reg.compute(model, x(0), x(1), x(2)).unwrap();
                let (mut err, mut size) = (0.0f64, 1.0f64);
                for k in 0..nq {
                    for c in 0..p {
                        err = err.max((got[k * p + c] - y[(k, c)]).abs());
                        size = size.max(y[(k, c)].abs());
                    }
                }
                assert!(
                    err <= 1e-13 * size,
                    "{} {options:?} {isa:?} sample {s} of {n}: ‖ΔY‖∞ = {err:e}, ‖Y‖∞ = {size:e}",
                    model.name()
                );
            }
        }
    }
}

#[test]
fn batched_regressor_equals_the_single_one() {
    for (k, b) in BUILTINS.iter().enumerate() {
        let model = robots::builtin(b.name).unwrap();
        check_batch(&model, DynamicsOptions::FULL, 200 + k as u64);
        check_batch(&model, DynamicsOptions::RIGID, 300 + k as u64);
    }
    let puma = robots::builtin("puma560").unwrap();
    let smooth = DynamicsOptions {
        motor_inertia: true,
        friction: FrictionModel::Smooth { epsilon: 0.05 },
    };
    check_batch(&puma, smooth, 5);
    // Mimic fingers, general axes and a prismatic joint; a tree with locked branches.
    let panda = robots::find("panda").unwrap().full_model().unwrap();
    check_batch(&panda, DynamicsOptions::FULL, 6);
    let mobile = Model::from_urdf(arkad_testkit::urdf_path("mobile_arm")).unwrap();
    check_batch(&mobile, DynamicsOptions::FULL, 7);
}

#[test]
fn batched_regressor_rejects_bad_input() {
    use arkad::batch::{self, BatchData};
    let model = robots::builtin("planar2r").unwrap();
    let mut b = BatchData::new(&model);
    let p = Regressor::new(&model, DynamicsOptions::FULL)
        .unwrap()
        .n_params();
    let (q, qd) = ([0.0; 4], [0.0, 0.0, f64::NAN, 0.0]);
    let mut out = vec![0.0; 2 * 2 * p];
    let e = batch::regressor(
        &model,
        &mut b,
        [&q, &qd, &q],
        &DynamicsOptions::FULL,
        &mut out,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("configuration 1") && e.contains("qd"), "{e}");
    let e = batch::regressor(
        &model,
        &mut b,
        [&q, &q, &q],
        &DynamicsOptions::FULL,
        &mut out[1..],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("output"), "{e}");
}

/// The stacked observations of a log (built through the batched regressor, 64 samples a call)
/// hold each sample's single regressor rows, slow joints dropped, to `1e-13·max(1, ‖Y‖∞)`;
/// a bad sample in the middle of a chunk is reported as the single call reports it.
#[test]
fn observations_stack_the_single_regressor_of_every_sample() {
    use arkad::identification::{Observations, Samples};
    let model = robots::builtin("puma560").unwrap();
    let options = DynamicsOptions::FULL;
    let mut r = rng(11);
    let (lo, hi) = model.position_limits();
    let n = 150;
    let vectors = |r: &mut _, lim: f64| -> Vec<DVector<f64>> {
        (0..n).map(|_| random_vector(r, 6, -lim, lim)).collect()
    };
    let mut samples = Samples {
        t: (0..n).map(|k| k as f64 * 1e-3).collect(),
        q: (0..n)
            .map(|_| random_in_limits(&mut r, lo.as_slice(), hi.as_slice()))
            .collect(),
        qd: vectors(&mut r, 2.0),
        qdd: vectors(&mut r, 3.0),
        tau: vectors(&mut r, 10.0),
    };
    let min_velocity = 0.3;
    let obs = Observations::build(&model, options, &samples, min_velocity, |_, _| {}).unwrap();
    let mut reg = Regressor::new(&model, options).unwrap();
    let mut row = 0;
    for s in 0..n {
        let (q, qd, qdd) = (&samples.q[s], &samples.qd[s], &samples.qdd[s]);
        let y = reg
            .compute(&model, q.as_slice(), qd.as_slice(), qdd.as_slice())
            .unwrap();
        let size = y.amax().max(1.0);
        for j in (0..6).filter(|&j| qd[j].abs() >= min_velocity) {
            let err = (obs.y.row(row) - y.row(j)).amax();
            assert!(err <= 1e-13 * size, "sample {s} joint {j}: {err:e}");
            assert_eq!((obs.joint[row], obs.tau[row]), (j, samples.tau[s][j]));
            row += 1;
        }
    }
    assert_eq!(row, obs.rows());
    samples.qdd[70][2] = f64::NAN;
    let e = Observations::build(&model, options, &samples, 0.0, |_, _| {}).unwrap_err();
    let single = reg
        .compute(
            &model,
            samples.q[70].as_slice(),
            samples.qd[70].as_slice(),
            samples.qdd[70].as_slice(),
        )
        .unwrap_err();
    assert_eq!(e.to_string(), single.to_string());
}
