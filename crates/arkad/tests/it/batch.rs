//! The batched kernels (`arkad::batch`) against the single calls they batch, on every
//! instruction set this machine supports (the portable one always), for batch sizes around
//! the lane count and a large one.
//!
//! Tolerance: `‖Δ‖∞ ≤ 1e-13·max(1, ‖x‖∞)` per configuration, x the single call's result. The
//! batch follows the single call's formulas with the same sines and cosines; what differs is
//! the rounding of fused multiply-adds (AVX paths of fk, Jacobian, RNEA, CRBA) and of a few
//! re-associated products (the end-effector placement times the tool taken first): a few ulps
//! per operation, grown by the chain length. The ABA keeps the single call's rounding (no
//! fused multiply-adds), since its q̈ would amplify any change by cond(M): with fused ones
//! the mobile arm (cond 5e6) differed by 6.7e-13 and the Puma 560 by 1.2e-13.

use arkad::batch::{self, BatchData, Isa};
use arkad::dynamics::{self, DynamicsOptions, FrictionModel};
use arkad::kinematics::{self, ReferenceFrame};
use arkad::model::robots;
use arkad::Model;
use arkad_testkit::{rng, urdf_path};
use nalgebra::Matrix6xX;
use rand::Rng;

const TOL: f64 = 1e-13;

/// A 4-joint arm with general (not frame-aligned) axes, a prismatic joint and a mimic joint
/// with a multiplier and an offset.
const MIMIC_URDF: &str = r#"<robot name="mimic_arm">
  <link name="base"/>
  <link name="l1"><inertial><mass value="2.0"/><origin xyz="0.02 0.01 0.15"/>
    <inertia ixx="0.03" iyy="0.025" izz="0.01" ixy="0.001" ixz="-0.002" iyz="0.0015"/></inertial></link>
  <link name="l2"><inertial><mass value="1.5"/><origin xyz="0.2 0.0 0.01"/>
    <inertia ixx="0.01" iyy="0.04" izz="0.035" ixy="0.0" ixz="0.001" iyz="0.0"/></inertial></link>
  <link name="l3"><inertial><mass value="0.8"/><origin xyz="0.0 0.05 0.1"/>
    <inertia ixx="0.006" iyy="0.005" izz="0.004" ixy="0.0002" ixz="0.0" iyz="0.0003"/></inertial></link>
  <link name="l4"><inertial><mass value="0.3"/><origin xyz="0.03 0.0 0.02"/>
    <inertia ixx="0.001" iyy="0.0012" izz="0.0009" ixy="0.0" ixz="0.0" iyz="0.0"/></inertial></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0.1 0 0.2"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/><dynamics damping="0.3" friction="0.2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0.05 0.3" rpy="0 0.3 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0.4"/><axis xyz="0.3 0.2 0.9327379053088815"/>
    <limit lower="-0.2" upper="0.2" effort="100" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.1" rpy="0.2 0.1 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
    <mimic joint="j2" multiplier="-0.5" offset="0.1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l4"/><child link="tool"/>
    <origin xyz="0.05 0.02 0.1" rpy="0.3 -0.2 0.1"/></joint>
</robot>"#;

/// The robots of the comparison: the test URDFs, a mimic arm, the mobile arm's tree (with its
/// locked branches merged, and whole), the Panda with its mimic fingers, and every built-in.
fn models() -> Vec<Model> {
    let mut out: Vec<Model> = ["panda", "ur5", "iiwa"]
        .iter()
        .map(|r| Model::from_urdf(urdf_path(r)).expect("test URDF loads"))
        .collect();
    out.push(Model::from_urdf_str(MIMIC_URDF, "mimic_arm").expect("mimic arm loads"));
    let mobile = Model::from_urdf(urdf_path("mobile_arm")).expect("mobile arm loads");
    out.push(
        mobile
            .clone()
            .reduced_to_chain("tool_link", None)
            .expect("chain"),
    );
    out.push(mobile);
    out.push(
        robots::find("panda")
            .expect("panda is built in")
            .full_model()
            .expect("full panda"),
    );
    for b in robots::BUILTINS {
        out.push(robots::builtin(b.name).expect("built-in loads"));
    }
    out
}

/// `n` random rows of `nq` values in `[-lim, lim]`.
fn random_rows(r: &mut impl Rng, n: usize, nq: usize, lim: f64) -> Vec<f64> {
    (0..n * nq)
        .map(|_| lim * (2.0 * r.random::<f64>() - 1.0))
        .collect()
}

/// Asserts `‖got − want‖∞ ≤ TOL·max(1, ‖want‖∞)`.
fn assert_row(what: &str, model: &Model, isa: Isa, k: usize, got: &[f64], want: &[f64]) {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let err = got
        .iter()
        .zip(want)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        err <= TOL * scale,
        "{what} of {} on {}: configuration {k} differs by {err:e} (scale {scale:e})",
        model.name(),
        isa.name()
    );
}

/// Every kernel on `n` random states of `model`, each row against the single call.
fn compare(model: &Model, isa: Isa, n: usize, seed: u64, options: &DynamicsOptions) {
    let nq = model.nq();
    let mut r = rng(seed);
    let q = random_rows(&mut r, n, nq, 3.0);
    let qd = random_rows(&mut r, n, nq, 2.0);
    let qdd = random_rows(&mut r, n, nq, 2.0);
    let mut batch = BatchData::with_isa(model, isa).expect("supported");
    assert_eq!(batch.isa(), isa);
    let mut data = model.data();
    let row = |x: &[f64], k: usize| x[k * nq..(k + 1) * nq].to_vec();

    let mut poses = vec![0.0; 16 * n];
    batch::fk(model, &mut batch, &q, &mut poses).expect("fk");
    for k in 0..n {
        let pose = kinematics::ee_pose(model, &mut data, &row(&q, k)).expect("single fk");
        let m = pose.to_homogeneous();
        let want: Vec<f64> = (0..16).map(|e| m[(e / 4, e % 4)]).collect();
        assert_row("fk", model, isa, k, &poses[16 * k..16 * (k + 1)], &want);
    }

    for reference in [
        ReferenceFrame::LocalWorldAligned,
        ReferenceFrame::Local,
        ReferenceFrame::World,
    ] {
        let mut jac = vec![0.0; 6 * nq * n];
        batch::jacobian(model, &mut batch, &q, reference, &mut jac).expect("jacobian");
        let mut j = Matrix6xX::zeros(nq);
        for k in 0..n {
            kinematics::forward_kinematics(model, &mut data, &row(&q, k)).expect("single fk");
            kinematics::ee_jacobian(model, &data, reference, &mut j).expect("single jacobian");
            let want: Vec<f64> = (0..6 * nq).map(|e| j[(e / nq, e % nq)]).collect();
            let what = format!("{} jacobian", reference.name());
            assert_row(
                &what,
                model,
                isa,
                k,
                &jac[6 * nq * k..6 * nq * (k + 1)],
                &want,
            );
        }
    }

    let mut tau = vec![0.0; nq * n];
    batch::rnea(model, &mut batch, [&q, &qd, &qdd], options, &mut tau).expect("rnea");
    for k in 0..n {
        let want = dynamics::rnea(
            model,
            &mut data,
            &row(&q, k),
            &row(&qd, k),
            &row(&qdd, k),
            options,
        )
        .expect("single rnea");
        assert_row(
            "rnea",
            model,
            isa,
            k,
            &tau[nq * k..nq * (k + 1)],
            want.as_slice(),
        );
    }

    let mut m = vec![0.0; nq * nq * n];
    batch::crba(model, &mut batch, &q, options, &mut m).expect("crba");
    for k in 0..n {
        let want = dynamics::crba(model, &mut data, &row(&q, k), options).expect("single crba");
        let want: Vec<f64> = (0..nq * nq).map(|e| want[(e / nq, e % nq)]).collect();
        assert_row(
            "crba",
            model,
            isa,
            k,
            &m[nq * nq * k..nq * nq * (k + 1)],
            &want,
        );
    }

    let mut qdd_out = vec![0.0; nq * n];
    // τ from RNEA keeps the solve as well conditioned as the arm itself.
    let solved = batch::aba(model, &mut batch, [&q, &qd, &tau], options, &mut qdd_out);
    if model.total_mass() <= 0.0 {
        // A kinematics-only model: M is singular, an error naming the first configuration.
        let e = solved.expect_err("singular M").to_string();
        assert!(
            e.contains("configuration 0") && e.contains("singular"),
            "{e}"
        );
        return;
    }
    solved.expect("aba");
    for k in 0..n {
        let want = dynamics::aba(
            model,
            &mut data,
            &row(&q, k),
            &row(&qd, k),
            &row(&tau, k),
            options,
        )
        .expect("single aba");
        let got = &qdd_out[nq * k..nq * (k + 1)];
        assert_row("aba", model, isa, k, got, want.as_slice());
    }
}

#[test]
fn every_kernel_equals_the_single_call_on_every_instruction_set() {
    let isas: Vec<Isa> = Isa::supported().collect();
    assert!(isas.contains(&Isa::Portable) && isas.contains(&Isa::detect()));
    for (m, model) in models().iter().enumerate() {
        for &isa in &isas {
            let l = isa.lanes();
            for (s, n) in [1, l - 1, l, l + 1, 2 * l + 3].into_iter().enumerate() {
                let seed = 1800 + 100 * m as u64 + s as u64;
                compare(model, isa, n, seed, &DynamicsOptions::RIGID);
            }
            compare(model, isa, 9, 77 + m as u64, &DynamicsOptions::FULL);
            let smooth = DynamicsOptions {
                motor_inertia: true,
                friction: FrictionModel::Smooth { epsilon: 0.05 },
            };
            compare(model, isa, 5, 99 + m as u64, &smooth);
        }
    }
}

#[test]
fn a_thousand_configurations_match_on_the_arms() {
    for name in ["panda", "ur5", "iiwa"] {
        let model = Model::from_urdf(urdf_path(name)).expect("test URDF loads");
        for isa in Isa::supported() {
            compare(&model, isa, 1000, 18, &DynamicsOptions::RIGID);
        }
    }
}

#[test]
fn bad_input_names_the_configuration() {
    let model = robots::builtin("ur5").expect("ur5");
    for isa in Isa::supported() {
        let mut batch = BatchData::with_isa(&model, isa).expect("supported");
        let mut q = vec![0.1; 6 * 7];
        q[6 * 5 + 2] = f64::NAN;
        let mut out = vec![0.0; 16 * 7];
        let e = batch::fk(&model, &mut batch, &q, &mut out)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("configuration 5") && e.contains("element 2"),
            "{e}"
        );
        let good = vec![0.1; 6 * 7];
        let mut qd = good.clone();
        qd[6 * 6] = f64::INFINITY;
        let mut tau = vec![0.0; 6 * 7];
        let o = DynamicsOptions::RIGID;
        let e = batch::rnea(&model, &mut batch, [&good, &qd, &good], &o, &mut tau)
            .unwrap_err()
            .to_string();
        assert!(e.contains("qd") && e.contains("configuration 6"), "{e}");
        let e = batch::fk(&model, &mut batch, &good[..13], &mut out)
            .unwrap_err()
            .to_string();
        assert!(e.contains("q"), "{e}");
        let e = batch::fk(&model, &mut batch, &good, &mut out[..15])
            .unwrap_err()
            .to_string();
        assert!(e.contains("output"), "{e}");
        let gantry = robots::builtin("gantry").expect("gantry");
        let e = BatchData::new(&gantry);
        let err = batch::fk(&model, &mut e.clone(), &good, &mut vec![0.0; 16 * 7]);
        assert!(err.is_err(), "batch data of another model");
    }
}
