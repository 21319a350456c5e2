//! Manipulability measures and ellipsoids against Pinocchio (`manipulability`,
//! `singular_values` of the full 6 × n Jacobian), Robotics Toolbox (`manipulability`,
//! Yoshikawa over all six rows), closed forms and the ellipsoid identities.
//!
//! Tolerance 1e-10 against the references (products of at most seven singular values of
//! order 1).

use arkad::kinematics::{
    analyze_manipulability, compute_ee_jacobian, condition_number, ee_manipulability, isotropy,
    manipulability, plane_ellipses, sub_ellipsoids, TaskSpace, TaskSvd,
};
use arkad::model::robots::{builtin, load};
use arkad::Model;
use arkad_testkit::strategies::config;
use arkad_testkit::{
    assert_close, assert_matrix_close, load_pinocchio, load_rtb, random_in_limits, rng,
    PINOCCHIO_ROBOTS, RTB_ROBOTS,
};
use nalgebra::{DVector, Matrix3, Matrix6xX};
use proptest::prelude::*;

const REF_TOL: f64 = 1e-10;

fn pinocchio_model(robot: &str) -> Model {
    let p = load_pinocchio(robot);
    match builtin(robot) {
        Ok(m) => m,
        Err(_) => {
            load(&p.urdf_path().to_string_lossy(), Some(&p.ee_frame))
                .unwrap()
                .model
        }
    }
}

#[test]
fn measures_match_pinocchio_and_robotics_toolbox() {
    let (mut worst_w, mut worst_s) = (0.0f64, 0.0f64);
    for robot in PINOCCHIO_ROBOTS {
        let p = load_pinocchio(robot);
        let model = pinocchio_model(robot);
        let mut data = model.data();
        for (k, s) in p.samples.iter().enumerate() {
            let w = ee_manipulability(&model, &mut data, s.q.as_slice(), TaskSpace::FULL).unwrap();
            worst_w = worst_w.max((w - s.manipulability).abs());
            assert_close(
                &format!("{robot} sample {k} manipulability"),
                w,
                s.manipulability,
                REF_TOL,
            );
            let got = DVector::from_column_slice(data.jacobian.svd.singular_values());
            worst_s = worst_s.max((&got - &s.singular_values).amax());
            assert_matrix_close(
                &format!("{robot} sample {k} singular values"),
                &got,
                &s.singular_values,
                REF_TOL,
            );
        }
    }
    for robot in RTB_ROBOTS {
        let r = load_rtb(robot);
        let model = builtin(robot).unwrap();
        let mut data = model.data();
        for (k, s) in r.samples.iter().enumerate() {
            let w = ee_manipulability(&model, &mut data, s.q.as_slice(), TaskSpace::FULL).unwrap();
            worst_w = worst_w.max((w - s.manipulability).abs());
            assert_close(
                &format!("{robot} sample {k} manipulability"),
                w,
                s.manipulability,
                REF_TOL,
            );
        }
    }
    eprintln!("max |w − reference| = {worst_w:e}, max |σ − Pinocchio| = {worst_s:e}");
}

#[test]
fn planar_2r_measure_is_a1_a2_sin_q2() {
    // Siciliano et al. (2009), eq. 3.109: w = a1·a2·|sin ϑ2|, largest at ϑ2 = ±π/2.
    let model = builtin("planar2r").unwrap();
    let mut data = model.data();
    let task = TaskSpace::from_structure(&model);
    for q2 in [-2.5, -1.0, 0.3, std::f64::consts::FRAC_PI_2, 2.9] {
        let w = ee_manipulability(&model, &mut data, &[0.7, q2], task).unwrap();
        assert_close("w", w, q2.sin().abs(), 1e-14);
    }
}

#[test]
fn ellipsoids_have_the_singular_axes_and_reciprocal_force_radii() {
    let mut g = rng(31);
    for name in ["panda-mdh", "puma560", "scara", "planar2r", "gantry"] {
        let model = builtin(name).unwrap();
        let mut data = model.data();
        let (lo, hi) = model.position_limits();
        let q = random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
        let task = TaskSpace::from_structure(&model);
        let r = analyze_manipulability(&model, &mut data, q.as_slice(), task).unwrap();
        let j = compute_ee_jacobian(&model, &mut data, q.as_slice())
            .unwrap()
            .clone();
        for (part, pair, offset) in [
            (TaskSpace::POSITION, r.translational, 0),
            (TaskSpace::ORIENTATION, r.rotational, 3),
        ] {
            let block = j.fixed_rows::<3>(offset).into_owned();
            let a = &block * block.transpose();
            let (u, radii) = (pair.velocity.axes, pair.velocity.radii);
            // J·Jᵀ = U·diag(σ²)·Uᵀ: the axes and radii of vᵀ(JJᵀ)⁻¹v = 1.
            let rebuilt = u * Matrix3::from_diagonal(&radii.map(|x| x * x)) * u.transpose();
            assert_matrix_close(
                &format!("{name} {part}: U Σ² Uᵀ = J Jᵀ"),
                &rebuilt,
                &a,
                1e-12,
            );
            assert_matrix_close(
                "orthonormal axes",
                &(u.transpose() * u),
                &Matrix3::identity(),
                1e-12,
            );
            assert_eq!(pair.force.axes, u);
            for k in 0..3 {
                assert_eq!(pair.force.radii[k], 1.0 / radii[k]);
            }
            let mut svd = TaskSvd::new(model.nq());
            assert_eq!(sub_ellipsoids(&j, part, &mut svd).unwrap(), pair);
        }
        assert!(sub_ellipsoids(&j, TaskSpace::FULL, &mut TaskSvd::new(model.nq())).is_err());
        assert_close(
            "measure",
            r.measure,
            r.singular_values.iter().product(),
            1e-15,
        );
        let s = &r.singular_values;
        assert_close("isotropy", r.isotropy, s[s.len() - 1] / s[0], 1e-15);
        assert_close(
            "isotropy · condition number",
            r.isotropy * r.condition_number,
            1.0,
            1e-12,
        );
        // The principal axes of the task ellipsoid are orthonormal in the task rows.
        for (a, x) in r.axes.iter().enumerate() {
            for (b, y) in r.axes.iter().enumerate() {
                assert_close("axes", x.dot(y), if a == b { 1.0 } else { 0.0 }, 1e-12);
            }
        }
        // Plane ellipses: λ(A) of the 2 × 2 block of J_P·J_Pᵀ, velocity radii √λ, force 1/√λ.
        let block = j.fixed_rows::<3>(0).into_owned();
        let a = &block * block.transpose();
        for e in plane_ellipses(&j) {
            let [p, c] = e.plane;
            let m = nalgebra::Matrix2::new(a[(p, p)], a[(p, c)], a[(c, p)], a[(c, c)]);
            let v = e.axes
                * nalgebra::Matrix2::from_diagonal(&e.velocity_radii.map(|x| x * x))
                * e.axes.transpose();
            assert_matrix_close(&format!("{name} plane {p}{c}"), &v, &m, 1e-12);
            for k in 0..2 {
                if e.velocity_radii[k] > 1e-12 {
                    assert_close(
                        "force radius",
                        e.force_radii[k] * e.velocity_radii[k],
                        1.0,
                        1e-12,
                    );
                } else {
                    assert!(e.force_radii[k] > 1e6, "{name}: an unbounded force radius");
                }
            }
        }
        assert_eq!(r.planes, plane_ellipses(&j));
    }
}

#[test]
fn degenerate_directions_have_zero_velocity_and_unbounded_force_radii() {
    // The planar arm cannot move along z: its translational ellipsoid is flat.
    let model = builtin("planar2r").unwrap();
    let mut data = model.data();
    let r = analyze_manipulability(
        &model,
        &mut data,
        &[0.3, 1.0],
        TaskSpace::from_structure(&model),
    )
    .unwrap();
    assert!(r.translational.velocity.radii[2] < 1e-15);
    assert!(r.translational.force.radii[2] > 1e15);
    let mut svd = TaskSvd::new(2);
    svd.compute(&Matrix6xX::zeros(2), TaskSpace::FULL).unwrap();
    assert_eq!(
        (manipulability(&svd), condition_number(&svd), isotropy(&svd)),
        (0.0, f64::INFINITY, 0.0)
    );
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn manipulability_is_the_root_of_det_j_jt(q in arkad_testkit::strategies::vector_in(6, -2.5, 2.5)) {
        let model = builtin("kr5").unwrap();
        let mut data = model.data();
        let w = ee_manipulability(&model, &mut data, q.as_slice(), TaskSpace::FULL).unwrap();
        let j = &data.jacobian.ee;
        let det = (j * j.transpose()).determinant();
        prop_assert!((w - det.max(0.0).sqrt()).abs() < 1e-9 * (1.0 + w));
    }
}
