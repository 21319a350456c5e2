//! Identities of the dynamics over random states on every built-in robot that has mass, with
//! motor inertia and friction (the full model) unless stated otherwise.
//!
//! Case counts come from `ARKAD_PROPTEST_CASES`; without it a few cases per property keep
//! `cargo test` fast. Each case draws a robot and a seed, so a failure prints both.
//! Tolerances: identities that are exact in exact arithmetic are checked to 1e-9 relative to
//! max(1, |value|); finite differences (central, step 1e-6) to 1e-5, about √step times the
//! second derivatives involved.

use arkad::dynamics::{
    aba, aba_derivatives, coriolis, coriolis_christoffel, crba, energy, forward_dynamics_cholesky,
    friction_torque, gravity, gravity_lagrange, kinetic_energy, mass_matrix_derivatives,
    mass_matrix_lagrange, minv, nonlinear_effects, potential_energy, rnea, rnea_derivatives,
    rnea_with_wrenches, DynamicsOptions, ExternalWrench, FrictionModel, WrenchSite,
};
use arkad::kinematics::compute_ee_jacobian;
use arkad::model::robots::{builtin, BUILTINS};
use arkad::Model;
use arkad_testkit::{assert_matrix_close_rel, random_in_limits, random_vector, rng};
use nalgebra::{DMatrix, DVector, Vector3};
use proptest::prelude::*;

const TOL: f64 = 1e-9;
const FD_STEP: f64 = 1e-6;
const FD_TOL: f64 = 1e-5;
const SMOOTH: DynamicsOptions = DynamicsOptions {
    motor_inertia: true,
    friction: FrictionModel::Smooth { epsilon: 0.05 },
};

/// `ARKAD_PROPTEST_CASES` when set, else `default`.
fn cases(default: u32) -> u32 {
    match std::env::var(arkad_testkit::strategies::CASES_ENV) {
        Ok(s) if !s.trim().is_empty() => arkad_testkit::cases(),
        _ => default,
    }
}

/// The built-ins that have mass (not kr5).
fn robots() -> Vec<Model> {
    BUILTINS
        .iter()
        .map(|b| builtin(b.name).unwrap())
        .filter(|m| m.total_mass() > 0.0)
        .collect()
}

struct State {
    q: DVector<f64>,
    qd: DVector<f64>,
    qdd: DVector<f64>,
    tau: DVector<f64>,
}

fn state(model: &Model, seed: u64) -> State {
    let mut g = rng(seed);
    let (lo, hi) = model.position_limits();
    let n = model.nq();
    State {
        q: random_in_limits(&mut g, lo.as_slice(), hi.as_slice()),
        qd: random_vector(&mut g, n, -2.0, 2.0),
        qdd: random_vector(&mut g, n, -5.0, 5.0),
        tau: random_vector(&mut g, n, -10.0, 10.0),
    }
}

fn col(v: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

/// Central differences of a vector function along each coordinate: column k is ∂f/∂x_k.
fn jacobian_fd(x: &DVector<f64>, f: impl FnMut(&DVector<f64>) -> DVector<f64>) -> DMatrix<f64> {
    jacobian_fd_step(x, FD_STEP, f)
}

fn jacobian_fd_step(
    x: &DVector<f64>,
    step: f64,
    mut f: impl FnMut(&DVector<f64>) -> DVector<f64>,
) -> DMatrix<f64> {
    let n = x.len();
    let mut out = DMatrix::zeros(f(x).len(), n);
    for k in 0..n {
        let (mut a, mut b) = (x.clone(), x.clone());
        a[k] += step;
        b[k] -= step;
        out.set_column(k, &((f(&a) - f(&b)) / (2.0 * step)));
    }
    out
}

fn check_identities(model: &Model, seed: u64) {
    let name = format!("{} seed {seed}", model.name());
    let s = state(model, seed);
    let (q, qd, qdd, tau) = (
        s.q.as_slice(),
        s.qd.as_slice(),
        s.qdd.as_slice(),
        s.tau.as_slice(),
    );
    let mut data = model.data();
    let full = DynamicsOptions::FULL;
    for o in [full, DynamicsOptions::RIGID] {
        let m = crba(model, &mut data, q, &o).unwrap().clone();
        assert_matrix_close_rel(&format!("{name}: M symmetric"), &m, &m.transpose(), 0.0);
        assert!(
            m.clone().cholesky().is_some(),
            "{name}: M positive definite"
        );
        assert_matrix_close_rel(
            &format!("{name}: Lagrange M"),
            mass_matrix_lagrange(model, &mut data, q, &o).unwrap(),
            &m,
            TOL,
        );
        assert_matrix_close_rel(
            &format!("{name}: minv"),
            &(minv(model, &mut data, q, &o).unwrap() * &m),
            &DMatrix::identity(m.nrows(), m.ncols()),
            TOL,
        );
        let c = coriolis(model, &mut data, q, qd).unwrap().clone();
        let g = gravity(model, &mut data, q).unwrap().clone();
        let tf = friction_torque(model, &mut data, qd, o.friction)
            .unwrap()
            .clone();
        let t = rnea(model, &mut data, q, qd, qdd, &o).unwrap().clone();
        assert_matrix_close_rel(
            &format!("{name}: RNEA = Mq̈ + Cq̇ + g + τ_f"),
            &col(&t),
            &col(&(&m * &s.qdd + &c * &s.qd + &g + &tf)),
            TOL,
        );
        let back = aba(model, &mut data, q, qd, t.as_slice(), &o)
            .unwrap()
            .clone();
        assert_matrix_close_rel(
            &format!("{name}: ABA(RNEA) = q̈"),
            &col(&back),
            &col(&s.qdd),
            1e-8,
        );
        let fd = aba(model, &mut data, q, qd, tau, &o).unwrap().clone();
        let chol = forward_dynamics_cholesky(model, &mut data, q, qd, tau, &o)
            .unwrap()
            .clone();
        assert_matrix_close_rel(
            &format!("{name}: ABA = Cholesky"),
            &col(&fd),
            &col(&chol),
            1e-8,
        );
        let ke = kinetic_energy(model, &mut data, q, qd, &o).unwrap();
        let quad = 0.5 * s.qd.dot(&(&m * &s.qd));
        assert!(
            (ke - quad).abs() <= TOL * quad.max(1.0),
            "{name}: T = {ke}, ½q̇ᵀMq̇ = {quad}"
        );
    }
    let c = coriolis(model, &mut data, q, qd).unwrap().clone();
    assert_matrix_close_rel(
        &format!("{name}: C (Christoffel) = C (recursive)"),
        coriolis_christoffel(model, &mut data, q, qd).unwrap(),
        &c,
        TOL,
    );
    let g = gravity(model, &mut data, q).unwrap().clone();
    assert_matrix_close_rel(
        &format!("{name}: g = RNEA(q, 0, 0)"),
        &col(&g),
        &col(rnea(
            model,
            &mut data,
            q,
            &vec![0.0; q.len()],
            &vec![0.0; q.len()],
            &full,
        )
        .unwrap()),
        TOL,
    );
    assert_matrix_close_rel(
        &format!("{name}: g (Lagrange)"),
        &col(gravity_lagrange(model, &mut data, q).unwrap()),
        &col(&g),
        TOL,
    );
    let h = nonlinear_effects(model, &mut data, q, qd).unwrap().clone();
    assert_matrix_close_rel(
        &format!("{name}: h = Cq̇ + g"),
        &col(&h),
        &col(&(&c * &s.qd + &g)),
        TOL,
    );

    // ∂M/∂q analytically, against differences of the CRBA; then Ṁ − 2C skew.
    let dm = mass_matrix_derivatives(model, &mut data, q)
        .unwrap()
        .to_vec();
    let rigid = DynamicsOptions::RIGID;
    let mut mdot = DMatrix::zeros(q.len(), q.len());
    for (k, dmk) in dm.iter().enumerate() {
        let (mut a, mut b) = (s.q.clone(), s.q.clone());
        a[k] += FD_STEP;
        b[k] -= FD_STEP;
        let ma = crba(model, &mut data, a.as_slice(), &rigid)
            .unwrap()
            .clone();
        let fd = (ma - crba(model, &mut data, b.as_slice(), &rigid).unwrap()) / (2.0 * FD_STEP);
        assert_matrix_close_rel(&format!("{name}: ∂M/∂q{k}"), dmk, &fd, FD_TOL);
        mdot += dmk * s.qd[k];
    }
    let skew = &mdot - &c * 2.0;
    assert_matrix_close_rel(
        &format!("{name}: Ṁ − 2C skew"),
        &skew,
        &(-skew.transpose()),
        TOL,
    );

    // Energy: ∂T/∂q̇ = M q̇, ∂U/∂q = g, and the power balance dE/dt = q̇ᵀ(τ − τ_f).
    let m = crba(model, &mut data, q, &full).unwrap().clone();
    let dt_dqd = jacobian_fd(&s.qd, |v| {
        DVector::from_element(
            1,
            kinetic_energy(model, &mut data.clone(), q, v.as_slice(), &full).unwrap(),
        )
    });
    assert_matrix_close_rel(
        &format!("{name}: ∂T/∂q̇ = Mq̇"),
        &dt_dqd.transpose(),
        &col(&(&m * &s.qd)),
        FD_TOL,
    );
    let du_dq = jacobian_fd(&s.q, |v| {
        DVector::from_element(
            1,
            potential_energy(model, &mut data.clone(), v.as_slice()).unwrap(),
        )
    });
    assert_matrix_close_rel(
        &format!("{name}: ∂U/∂q = g"),
        &du_dq.transpose(),
        &col(&g),
        FD_TOL,
    );
    let qdd_fd = aba(model, &mut data, q, qd, tau, &full).unwrap().clone();
    let e = |h: f64| {
        energy(
            model,
            &mut data.clone(),
            (&s.q + &s.qd * h).as_slice(),
            (&s.qd + &qdd_fd * h).as_slice(),
            &full,
        )
        .unwrap()
        .total()
    };
    let power = (e(FD_STEP) - e(-FD_STEP)) / (2.0 * FD_STEP);
    let tf = friction_torque(model, &mut data, qd, FrictionModel::Exact)
        .unwrap()
        .clone();
    let expected = s.qd.dot(&(&s.tau - &tf));
    assert!(
        (power - expected).abs() <= FD_TOL * expected.abs().max(1.0),
        "{name}: dE/dt = {power}, q̇ᵀ(τ − τ_f) = {expected}"
    );

    // Same Data twice gives the same answer.
    let a = rnea(model, &mut data, q, qd, qdd, &full).unwrap().clone();
    crba(model, &mut data, &vec![0.0; q.len()], &full).unwrap();
    assert_eq!(
        &a,
        rnea(model, &mut data, q, qd, qdd, &full).unwrap(),
        "{name}: repeated call"
    );
}

fn check_derivatives(model: &Model, seed: u64) {
    let name = format!("{} seed {seed}", model.name());
    let s = state(model, seed);
    let mut data = model.data();
    let (q, qd, qdd) = (s.q.as_slice(), s.qd.as_slice(), s.qdd.as_slice());
    let o = SMOOTH;
    let d = rnea_derivatives(model, &mut data, q, qd, qdd, &o).unwrap();
    let (t, dq, dv, da) = (
        d.tau.clone(),
        d.dtau_dq.clone(),
        d.dtau_dqd.clone(),
        d.dtau_dqdd.clone(),
    );
    let mut work = model.data();
    assert_matrix_close_rel(
        &format!("{name}: τ of the derivatives pass"),
        &col(&t),
        &col(rnea(model, &mut work, q, qd, qdd, &o).unwrap()),
        TOL,
    );
    assert_matrix_close_rel(
        &format!("{name}: ∂τ/∂q̈ = M"),
        &da,
        crba(model, &mut work, q, &o).unwrap(),
        TOL,
    );
    let fd_q = jacobian_fd(&s.q, |x| {
        rnea(model, &mut work, x.as_slice(), qd, qdd, &o)
            .unwrap()
            .clone()
    });
    assert_matrix_close_rel(&format!("{name}: ∂τ/∂q"), &dq, &fd_q, FD_TOL);
    let fd_v = jacobian_fd(&s.qd, |x| {
        rnea(model, &mut work, q, x.as_slice(), qdd, &o)
            .unwrap()
            .clone()
    });
    assert_matrix_close_rel(&format!("{name}: ∂τ/∂q̇"), &dv, &fd_v, FD_TOL);

    // τ that gives the drawn q̈ keeps q̈ of order 1, so that round-off in the differences of
    // ABA (amplified by the conditioning of M, up to 1e4 for the wrists) stays below 1e-6.
    let tau = t.as_slice();
    let d = aba_derivatives(model, &mut data, q, qd, tau, &o).unwrap();
    let (a, dq, dv, dt) = (
        d.qdd.clone(),
        d.dqdd_dq.clone(),
        d.dqdd_dqd.clone(),
        d.dqdd_dtau.clone(),
    );
    assert_matrix_close_rel(
        &format!("{name}: q̈ of the ABA derivatives"),
        &col(&a),
        &col(aba(model, &mut work, q, qd, tau, &o).unwrap()),
        TOL,
    );
    assert_matrix_close_rel(
        &format!("{name}: ∂q̈/∂τ = M⁻¹"),
        &dt,
        minv(model, &mut work, q, &o).unwrap(),
        TOL,
    );
    let fd_q = jacobian_fd_step(&s.q, 1e-5, |x| {
        aba(model, &mut work, x.as_slice(), qd, tau, &o)
            .unwrap()
            .clone()
    });
    assert_matrix_close_rel(&format!("{name}: ∂q̈/∂q"), &dq, &fd_q, FD_TOL);
    let fd_v = jacobian_fd_step(&s.qd, 1e-5, |x| {
        aba(model, &mut work, q, x.as_slice(), tau, &o)
            .unwrap()
            .clone()
    });
    assert_matrix_close_rel(&format!("{name}: ∂q̈/∂q̇"), &dv, &fd_v, FD_TOL);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(16)))]

    #[test]
    fn identities_hold_on_every_robot(seed in any::<u64>()) {
        for model in robots() {
            check_identities(&model, seed);
        }
    }

    #[test]
    fn derivatives_match_finite_differences(seed in any::<u64>()) {
        for model in robots() {
            check_derivatives(&model, seed);
        }
    }
}

#[test]
fn an_end_effector_wrench_costs_j_transpose_h() {
    for model in robots() {
        let s = state(&model, 11);
        let (q, qd, qdd) = (s.q.as_slice(), s.qd.as_slice(), s.qdd.as_slice());
        let mut data = model.data();
        let free = rnea(&model, &mut data, q, qd, qdd, &DynamicsOptions::FULL)
            .unwrap()
            .clone();
        let w = ExternalWrench {
            site: WrenchSite::EndEffector,
            force: Vector3::new(3.0, -2.0, 5.0),
            moment: Vector3::new(0.4, 0.1, -0.7),
        };
        let loaded =
            rnea_with_wrenches(&model, &mut data, q, qd, qdd, &[w], &DynamicsOptions::FULL)
                .unwrap()
                .clone();
        let j = compute_ee_jacobian(&model, &mut data, q).unwrap().clone();
        let h = nalgebra::Vector6::new(
            w.force.x, w.force.y, w.force.z, w.moment.x, w.moment.y, w.moment.z,
        );
        assert_matrix_close_rel(
            model.name(),
            &col(&(loaded - free)),
            &col(&(j.transpose() * h)),
            TOL,
        );
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let model = builtin("puma560").unwrap();
    let mut data = model.data();
    let z = [0.0; 6];
    let e = rnea(&model, &mut data, &z, &z[..5], &z, &DynamicsOptions::FULL).unwrap_err();
    assert_eq!(e.to_string(), "qd: expected 6 values, got 5");
    let e = aba(
        &model,
        &mut data,
        &z,
        &z,
        &[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0],
        &DynamicsOptions::FULL,
    )
    .unwrap_err();
    assert!(e.to_string().contains("element 0 is NaN"), "{e}");
    let bad = DynamicsOptions {
        friction: FrictionModel::Smooth { epsilon: -1.0 },
        ..DynamicsOptions::FULL
    };
    assert!(rnea(&model, &mut data, &z, &z, &z, &bad).is_err());
    let kr5 = builtin("kr5").unwrap();
    let mut data = kr5.data();
    let e = aba(&kr5, &mut data, &z, &z, &z, &DynamicsOptions::RIGID).unwrap_err();
    assert!(e.to_string().contains("singular"), "{e}");
    assert!(minv(&kr5, &mut data, &z, &DynamicsOptions::RIGID).is_err());
}

/// A spatial 3R arm whose third joint follows the second, `θ₃ = 0.5·q₂ + 0.1`, with drives.
fn arm_urdf(mimic: bool) -> String {
    let link = |name: &str, m: f64, c: &str| {
        format!(
            r#"<link name="{name}"><inertial><origin xyz="{c}" rpy="0.1 0.2 0.3"/><mass value="{m}"/>
               <inertia ixx="0.02" ixy="0.001" ixz="0.002" iyy="0.03" iyz="-0.001" izz="0.025"/></inertial></link>"#
        )
    };
    let joint = |name: &str, parent: &str, child: &str, xyz: &str, axis: &str, extra: &str| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
               <origin xyz="{xyz}" rpy="0.2 -0.1 0.3"/><axis xyz="{axis}"/><limit lower="-3" upper="3" effort="10" velocity="2"/>
               <dynamics damping="0.3" friction="0.2"/>{extra}</joint>"#
        )
    };
    let mimic = if mimic {
        r#"<mimic joint="j2" multiplier="0.5" offset="0.1"/>"#
    } else {
        ""
    };
    format!(
        r#"<robot name="arm"><link name="base"/>{}{}{}{}{}{}</robot>"#,
        link("l1", 2.0, "0.1 0 0.05"),
        link("l2", 1.5, "0.2 0.01 0"),
        link("l3", 0.8, "0.1 -0.02 0.03"),
        joint("j1", "base", "l1", "0 0 0.3", "0 0 1", ""),
        joint("j2", "l1", "l2", "0.1 0 0.2", "0 1 0", ""),
        joint("j3", "l2", "l3", "0.4 0 0", "0.3 1 0.2", mimic),
    )
}

#[test]
fn mimic_joints_contract_the_dynamics_of_the_free_arm() {
    let coupled = Model::from_urdf_str(&arm_urdf(true), "mimic arm").unwrap();
    let free = Model::from_urdf_str(&arm_urdf(false), "free arm").unwrap();
    assert_eq!((coupled.nq(), coupled.njoints(), free.nq()), (2, 3, 3));
    let gm = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.5]);
    let o = SMOOTH;
    let (mut dc, mut df) = (coupled.data(), free.data());
    for seed in 0..cases(8) as u64 {
        let s = state(&coupled, seed);
        let (q, qd, qdd) = (s.q.as_slice(), s.qd.as_slice(), s.qdd.as_slice());
        let theta = &gm * &s.q + DVector::from_column_slice(&[0.0, 0.0, 0.1]);
        let (thd, thdd) = (&gm * &s.qd, &gm * &s.qdd);
        let (th, thd, thdd) = (theta.as_slice(), thd.as_slice(), thdd.as_slice());
        let contract = |m: &DMatrix<f64>| gm.transpose() * m * &gm;
        let m = crba(&coupled, &mut dc, q, &o).unwrap().clone();
        assert_matrix_close_rel(
            "M",
            &m,
            &contract(crba(&free, &mut df, th, &o).unwrap()),
            TOL,
        );
        assert_matrix_close_rel(
            "M (Lagrange)",
            mass_matrix_lagrange(&coupled, &mut dc, q, &o).unwrap(),
            &m,
            TOL,
        );
        let t = rnea(&coupled, &mut dc, q, qd, qdd, &o).unwrap().clone();
        assert_matrix_close_rel(
            "τ",
            &col(&t),
            &col(&(gm.transpose() * rnea(&free, &mut df, th, thd, thdd, &o).unwrap())),
            TOL,
        );
        assert_matrix_close_rel(
            "g",
            &col(gravity(&coupled, &mut dc, q).unwrap()),
            &col(&(gm.transpose() * gravity(&free, &mut df, th).unwrap())),
            TOL,
        );
        assert_matrix_close_rel(
            "g (Lagrange)",
            &col(gravity_lagrange(&coupled, &mut dc, q).unwrap()),
            &col(&(gm.transpose() * gravity(&free, &mut df, th).unwrap())),
            TOL,
        );
        let c = coriolis(&coupled, &mut dc, q, qd).unwrap().clone();
        assert_matrix_close_rel(
            "C",
            &c,
            &contract(coriolis(&free, &mut df, th, thd).unwrap()),
            TOL,
        );
        assert_matrix_close_rel(
            "C (Christoffel)",
            coriolis_christoffel(&coupled, &mut dc, q, qd).unwrap(),
            &c,
            TOL,
        );
        assert_matrix_close_rel(
            "ABA(RNEA)",
            &col(aba(&coupled, &mut dc, q, qd, t.as_slice(), &o).unwrap()),
            &col(&s.qdd),
            1e-8,
        );
        assert_matrix_close_rel(
            "minv",
            &(minv(&coupled, &mut dc, q, &o).unwrap() * &m),
            &DMatrix::identity(2, 2),
            TOL,
        );
        let ke = kinetic_energy(&coupled, &mut dc, q, qd, &o).unwrap();
        assert!((ke - kinetic_energy(&free, &mut df, th, thd, &o).unwrap()).abs() < TOL);
        check_derivatives(&coupled, seed);
        check_identities(&coupled, seed);
    }
}
