//! Statics: `τ = Jᵀγ` against virtual work, and the least-squares wrench of a torque vector.

use arkad::kinematics::{
    compute_ee_jacobian, ee_joint_torques, frame_joint_torques, joint_torques, update_frames,
    wrench_from_torques, TaskSpace,
};
use arkad::model::robots::builtin;
use arkad_testkit::{assert_close, assert_matrix_close, random_in_limits, random_vector, rng};
use nalgebra::{DMatrix, DVector, Matrix6xX, Vector6};

/// `τ = Jᵀγ` by virtual work: `τ·δq = γ·(J·δq)` for any δq.
#[test]
fn joint_torques_balance_the_wrench_by_virtual_work() {
    let mut g = rng(32);
    for name in ["puma560", "panda-mdh", "stanford", "planar3r"] {
        let model = builtin(name).unwrap();
        let mut data = model.data();
        let n = model.nq();
        let (lo, hi) = model.position_limits();
        let q = random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
        let gamma = Vector6::from_column_slice(random_vector(&mut g, 6, -10.0, 10.0).as_slice());
        let mut tau = DVector::zeros(n);
        ee_joint_torques(&model, &mut data, q.as_slice(), &gamma, &mut tau).unwrap();
        let j = data.jacobian.ee.clone();
        for _ in 0..3 {
            let dq = random_vector(&mut g, n, -1.0, 1.0);
            assert_close("virtual work", tau.dot(&dq), gamma.dot(&(&j * &dq)), 1e-12);
        }
        // The same through a frame: the end-effector frame with the tool is the end effector.
        if model.tool() == &arkad::spatial::Transform::identity() {
            update_frames(&model, &mut data);
            let mut via_frame = DVector::zeros(n);
            frame_joint_torques(&model, &mut data, model.ee_frame(), &gamma, &mut via_frame)
                .unwrap();
            assert_matrix_close("frame torques", &via_frame, &tau, 1e-12);
        }
        // The least-squares wrench of those torques is the wrench, when J has full row rank.
        let est =
            wrench_from_torques(&model, &mut data, q.as_slice(), &tau, TaskSpace::FULL).unwrap();
        if n >= 6 {
            assert_matrix_close(
                &format!("{name}: wrench from torques"),
                &est.wrench,
                &gamma,
                1e-8,
            );
            assert!(est.residual < 1e-9);
        } else {
            // Fewer joints than wrench components: the minimum-norm wrench explains τ exactly.
            let mut back = DVector::zeros(n);
            joint_torques(&j, &est.wrench, &mut back).unwrap();
            assert_matrix_close("Jᵀγ* = τ", &back, &tau, 1e-10);
            assert!(est.wrench.norm() <= gamma.norm() + 1e-12);
        }
    }
    assert!(joint_torques(
        &Matrix6xX::zeros(3),
        &Vector6::zeros(),
        &mut DVector::zeros(2)
    )
    .is_err());
}

#[test]
fn a_torque_no_wrench_explains_leaves_a_residual() {
    // A 7R arm: a torque along the self-motion produces no end-effector wrench.
    let model = builtin("panda-mdh").unwrap();
    let mut data = model.data();
    let q = [0.1, -0.3, 0.2, -2.0, 0.3, 1.6, 0.5];
    let j = compute_ee_jacobian(&model, &mut data, &q).unwrap().clone();
    let a = DMatrix::from_fn(7, 7, |i, k| if i < 6 { j[(i, k)] } else { 0.0 });
    let svd = a.svd(false, true);
    let null = svd.v_t.unwrap().row(svd.singular_values.imin()).transpose();
    let est = wrench_from_torques(&model, &mut data, &q, &null, TaskSpace::FULL).unwrap();
    assert!(est.wrench.norm() < 1e-12);
    assert_close("residual", est.residual, 1.0, 1e-12);
}
