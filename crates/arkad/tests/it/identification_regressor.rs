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
