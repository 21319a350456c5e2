//! Inverse differential kinematics: the pseudo-inverses against their defining identities and
//! closed forms, damped least squares, the null-space projector (the end-effector twist is
//! unchanged by null-space motion to 1e-12), and the gradients of the secondary objectives
//! against central differences (h = 1e-6, compared to 1e-7).

use arkad::kinematics::{
    compute_ee_jacobian, damped_least_squares, ee_manipulability, joint_limit_gradient,
    joint_velocities, manipulability_gradient, null_space_motion, null_space_projector,
    obstacle_gradient, pseudo_inverse, right_pseudo_inverse, weighted_pseudo_inverse,
    DampingSettings, TaskSpace, TaskSvd, RANK_TOLERANCE,
};
use arkad::model::robots::builtin;
use arkad::{Error, Model};
use arkad_testkit::strategies::config;
use arkad_testkit::{
    assert_close, assert_matrix_close, assert_matrix_close_rel, random_in_limits, random_vector,
    rng,
};
use nalgebra::{DMatrix, DVector, Matrix6xX, MatrixXx6, Vector3, Vector6};
use proptest::prelude::*;

const H: f64 = 1e-6;

/// The task rows of `j` as a dense m × n matrix.
fn task_matrix(j: &Matrix6xX<f64>, task: TaskSpace) -> DMatrix<f64> {
    let rows: Vec<usize> = task.indices().collect();
    DMatrix::from_fn(rows.len(), j.ncols(), |i, c| j[(rows[i], c)])
}

/// The task columns of an n × 6 pseudo-inverse as a dense n × m matrix.
fn task_columns(p: &MatrixXx6<f64>, task: TaskSpace) -> DMatrix<f64> {
    let rows: Vec<usize> = task.indices().collect();
    DMatrix::from_fn(p.nrows(), rows.len(), |i, c| p[(i, rows[c])])
}

fn jacobian_at(model: &Model, q: &[f64]) -> Matrix6xX<f64> {
    let mut data = model.data();
    compute_ee_jacobian(model, &mut data, q).unwrap().clone()
}

#[test]
fn pseudo_inverses_satisfy_the_penrose_conditions() {
    let mut g = rng(21);
    for name in [
        "panda-mdh",
        "puma560",
        "planar3r",
        "planar2r",
        "scara",
        "stanford",
    ] {
        let model = builtin(name).unwrap();
        let task = TaskSpace::from_structure(&model);
        let (lo, hi) = model.position_limits();
        let n = model.nq();
        for _ in 0..5 {
            let q = random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
            let j = jacobian_at(&model, q.as_slice());
            let mut svd = TaskSvd::new(n);
            svd.compute(&j, task).unwrap();
            let mut pinv = MatrixXx6::zeros(n);
            pseudo_inverse(&svd, RANK_TOLERANCE, &mut pinv).unwrap();
            let (a, p) = (task_matrix(&j, task), task_columns(&pinv, task));
            assert_matrix_close(&format!("{name}: J J† J = J"), &(&a * &p * &a), &a, 1e-11);
            assert_matrix_close(&format!("{name}: J† J J† = J†"), &(&p * &a * &p), &p, 1e-9);
            let (ap, pa) = (&a * &p, &p * &a);
            assert_matrix_close("J J† symmetric", &ap, &ap.transpose(), 1e-11);
            assert_matrix_close("J† J symmetric", &pa, &pa.transpose(), 1e-11);
            let reference = a.clone().pseudo_inverse(1e-12).unwrap();
            assert_matrix_close_rel(&format!("{name}: J† vs nalgebra"), &p, &reference, 1e-9);
            // Full row rank: the closed form Jᵀ(J·Jᵀ)⁻¹ agrees.
            let mut closed = MatrixXx6::zeros(n);
            right_pseudo_inverse(&j, task, &mut closed).unwrap();
            assert_matrix_close_rel(&format!("{name}: Jᵀ(JJᵀ)⁻¹"), &closed, &pinv, 1e-9);
            // Weighted: W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹, written out densely.
            let w: Vec<f64> = (0..n).map(|k| 0.5 + k as f64).collect();
            let w_inv =
                DMatrix::from_diagonal(&DVector::from_iterator(n, w.iter().map(|x| 1.0 / x)));
            let expected =
                &w_inv * a.transpose() * (&a * &w_inv * a.transpose()).try_inverse().unwrap();
            let mut weighted = MatrixXx6::zeros(n);
            weighted_pseudo_inverse(&j, task, &w, &mut weighted).unwrap();
            assert_matrix_close_rel(
                &format!("{name}: W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹"),
                &task_columns(&weighted, task),
                &expected,
                1e-9,
            );
            // Columns outside the task are zero.
            for r in (0..6).filter(|&r| !task.contains(r)) {
                assert_eq!(pinv.column(r).amax(), 0.0);
            }
        }
    }
}

#[test]
fn the_closed_form_rejects_a_rank_deficient_jacobian() {
    let model = builtin("puma560").unwrap();
    let j = jacobian_at(&model, &[0.2, 0.5, -0.8, 0.4, 0.0, -0.3]);
    let mut out = MatrixXx6::zeros(6);
    let e = right_pseudo_inverse(&j, TaskSpace::FULL, &mut out).unwrap_err();
    assert!(matches!(e, Error::Singular { .. }), "{e}");
    assert!(weighted_pseudo_inverse(
        &j,
        TaskSpace::FULL,
        &[1.0, 1.0, 1.0, 1.0, 0.0, 1.0],
        &mut out
    )
    .is_err());
    // The SVD pseudo-inverse still works and drops the lost direction.
    let mut svd = TaskSvd::new(6);
    svd.compute(&j, TaskSpace::FULL).unwrap();
    assert_eq!(svd.rank(RANK_TOLERANCE), 5);
    pseudo_inverse(&svd, RANK_TOLERANCE, &mut out).unwrap();
    assert!(out.amax() < 1e3);
}

/// `q̇ = J†v + (I − J†J)·q̇₀` reproduces v, and its null-space part moves nothing.
fn check_null_space_motion(model: &Model, q: &[f64], v: &Vector6<f64>, qd0: &DVector<f64>) {
    let n = model.nq();
    let task = TaskSpace::FULL;
    let j = jacobian_at(model, q);
    let mut svd = TaskSvd::new(n);
    svd.compute(&j, task).unwrap();
    let (mut qd, mut primary) = (DVector::zeros(n), DVector::zeros(n));
    null_space_motion(&svd, v, qd0, RANK_TOLERANCE, &mut qd).unwrap();
    svd.solve(v, RANK_TOLERANCE, &mut primary);
    assert_matrix_close("J·q̇ = v", &(&j * &qd), v, 1e-12);
    assert_matrix_close(
        "the null-space motion leaves the twist unchanged",
        &(&j * &qd),
        &(&j * &primary),
        1e-12,
    );
    let mut projector = DMatrix::zeros(n, n);
    null_space_projector(&svd, RANK_TOLERANCE, &mut projector).unwrap();
    assert_matrix_close(
        "N·q̇₀ = q̇ − J†v",
        &(&projector * qd0),
        &(&qd - &primary),
        1e-12,
    );
    assert_matrix_close("J·N = 0", &(&j * &projector), &Matrix6xX::zeros(n), 1e-12);
    assert_matrix_close(
        "N idempotent",
        &(&projector * &projector),
        &projector,
        1e-12,
    );
}

#[test]
fn null_space_motion_keeps_the_end_effector_twist() {
    let mut g = rng(22);
    for name in ["panda-mdh", "panda", "iiwa"] {
        let model = builtin(name).unwrap();
        let (lo, hi) = model.position_limits();
        for _ in 0..10 {
            let q = random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
            let v = random_vector(&mut g, 6, -1.0, 1.0);
            let qd0 = random_vector(&mut g, 7, -2.0, 2.0);
            check_null_space_motion(
                &model,
                q.as_slice(),
                &Vector6::from_column_slice(v.as_slice()),
                &qd0,
            );
        }
    }
}

#[test]
fn damped_least_squares_damps_only_near_singularities() {
    let model = builtin("puma560").unwrap();
    let settings = DampingSettings::default();
    let v = Vector6::new(0.1, -0.2, 0.05, 0.3, 0.1, -0.2);
    let mut svd = TaskSvd::new(6);
    let (mut dls, mut exact) = (DVector::zeros(6), DVector::zeros(6));
    // Regular: no damping, the exact solution.
    let j = jacobian_at(&model, &[0.2, 0.5, -0.8, 0.4, 1.0, -0.3]);
    svd.compute(&j, TaskSpace::FULL).unwrap();
    let s = damped_least_squares(&svd, &v, &settings, &mut dls).unwrap();
    svd.solve(&v, RANK_TOLERANCE, &mut exact);
    assert_eq!(s.damping, 0.0);
    assert_matrix_close("undamped DLS = J⁻¹v", &dls, &exact, 1e-12);
    // Near the wrist singularity: damped, bounded, and the formula Jᵀ(JJᵀ + λ²I)⁻¹v holds.
    for q5 in [1e-3, 1e-6, 0.0] {
        let j = jacobian_at(&model, &[0.2, 0.5, -0.8, 0.4, q5, -0.3]);
        svd.compute(&j, TaskSpace::FULL).unwrap();
        let s = damped_least_squares(&svd, &v, &settings, &mut dls).unwrap();
        assert!(s.damping > 0.09 && s.damping <= 0.1, "{s:?}");
        assert!(dls.norm() < 100.0, "{dls}");
        let a = task_matrix(&j, TaskSpace::FULL);
        let m = &a * a.transpose() + DMatrix::identity(6, 6) * s.damping.powi(2);
        let expected =
            a.transpose() * m.try_inverse().unwrap() * DVector::from_column_slice(v.as_slice());
        assert_matrix_close("Jᵀ(JJᵀ + λ²I)⁻¹v", &dls, &expected, 1e-10);
    }
    assert_close(
        "λ² schedule",
        settings.damping_squared(0.025),
        0.75 * 0.01,
        1e-15,
    );
    assert!(DampingSettings {
        threshold: 0.0,
        ..settings
    }
    .validate()
    .is_err());
    assert!(damped_least_squares(
        &svd,
        &v,
        &DampingSettings {
            max_damping: -1.0,
            ..settings
        },
        &mut dls
    )
    .is_err());
}

#[test]
fn joint_velocities_reproduce_the_twist_or_report_the_residual() {
    let model = builtin("puma560").unwrap();
    let mut data = model.data();
    let mut qd = DVector::zeros(6);
    let v = Vector6::new(0.1, -0.2, 0.05, 0.3, 0.1, -0.2);
    let q = [0.2, 0.5, -0.8, 0.4, 1.0, -0.3];
    let s = joint_velocities(&model, &mut data, &q, &v, TaskSpace::FULL, &mut qd).unwrap();
    assert_eq!(s.rank, 6);
    assert!(s.residual < 1e-13);
    assert_matrix_close("J q̇ = v", &(jacobian_at(&model, &q) * &qd), &v, 1e-13);
    let s = joint_velocities(
        &model,
        &mut data,
        &[0.2, 0.5, -0.8, 0.4, 0.0, -0.3],
        &v,
        TaskSpace::FULL,
        &mut qd,
    )
    .unwrap();
    assert_eq!(s.rank, 5);
    assert!(s.residual > 1e-3, "{s:?}");
}

/// Central differences of a scalar function of q.
fn fd_gradient(q: &[f64], f: &mut dyn FnMut(&[f64]) -> f64) -> DVector<f64> {
    DVector::from_fn(q.len(), |k, _| {
        let mut qp = q.to_vec();
        qp[k] += H;
        let mut qm = q.to_vec();
        qm[k] -= H;
        (f(&qp) - f(&qm)) / (2.0 * H)
    })
}

#[test]
fn secondary_objective_gradients_match_differences() {
    let mut g = rng(23);
    for name in [
        "panda-mdh",
        "puma560",
        "planar3r",
        "planar2r",
        "stanford",
        "scara",
    ] {
        let model = builtin(name).unwrap();
        let task = TaskSpace::from_structure(&model);
        let mut data = model.data();
        let n = model.nq();
        let (lo, hi) = model.position_limits();
        let mut grad = DVector::zeros(n);
        for _ in 0..5 {
            let q = random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
            let w =
                manipulability_gradient(&model, &mut data, q.as_slice(), task, &mut grad).unwrap();
            let mut d2 = model.data();
            assert_close(
                "w",
                w,
                ee_manipulability(&model, &mut d2, q.as_slice(), task).unwrap(),
                1e-14,
            );
            let fd = fd_gradient(q.as_slice(), &mut |x| {
                ee_manipulability(&model, &mut d2, x, task).unwrap()
            });
            assert_matrix_close(&format!("{name}: ∂w/∂q"), &grad, &fd, 1e-7);

            joint_limit_gradient(&model, q.as_slice(), &mut grad).unwrap();
            let fd = fd_gradient(q.as_slice(), &mut |x| {
                joint_limit_gradient(&model, x, &mut DVector::zeros(n)).unwrap()
            });
            assert_matrix_close(&format!("{name}: joint-limit gradient"), &grad, &fd, 1e-7);

            let obstacle = Vector3::new(0.3, -0.2, 0.4);
            let found =
                obstacle_gradient(&model, &mut data, q.as_slice(), &obstacle, &mut grad).unwrap();
            let fd = fd_gradient(q.as_slice(), &mut |x| {
                obstacle_gradient(&model, &mut d2, x, &obstacle, &mut DVector::zeros(n))
                    .unwrap()
                    .distance
            });
            assert_matrix_close(&format!("{name}: obstacle gradient"), &grad, &fd, 1e-6);
            assert_close(
                "nearest point distance",
                (found.point - obstacle).norm(),
                found.distance,
                1e-15,
            );
        }
    }
    // The joint-limit objective is largest, 0, at the centre of the ranges.
    let model = builtin("panda-mdh").unwrap();
    let mut grad = DVector::zeros(7);
    let w = joint_limit_gradient(&model, model.neutral().as_slice(), &mut grad).unwrap();
    assert_eq!((w, grad.amax()), (0.0, 0.0));
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn null_space_motion_never_disturbs_the_task(
        q in arkad_testkit::strategies::vector_in(7, -1.5, 1.5),
        v in arkad_testkit::strategies::vector_in(6, -1.0, 1.0),
        qd0 in arkad_testkit::strategies::vector_in(7, -3.0, 3.0),
    ) {
        let model = builtin("panda-mdh").unwrap();
        let mut q = q;
        q[3] = q[3].min(-0.1); // the elbow of the Panda stays bent
        check_null_space_motion(&model, q.as_slice(), &Vector6::from_column_slice(v.as_slice()), &qd0);
    }
}
