//! Dynamics against Pinocchio (`pinocchio_*.json`, rigid bodies) and Robotics Toolbox
//! (`rtb_*.json`, with motor inertia and friction, and `*_rigid` without), entry by entry to
//! 1e-9 relative to max(1, |reference|).
//!
//! Every algorithm that computes a reference quantity is checked: M by CRBA, by the Lagrange
//! sum, and as a by-product of the derivatives; g by the world-frame recursion and by the
//! Lagrange sum; C by the recursive algorithm and by the Christoffel symbols; q̈ by ABA and by
//! Cholesky; M⁻¹ against the inverse of the reference M.

use arkad::dynamics::{
    aba, coriolis, coriolis_christoffel, crba, forward_dynamics_cholesky, friction_torque, gravity,
    gravity_lagrange, mass_matrix_lagrange, minv, nonlinear_effects, rnea, rnea_derivatives,
    DynamicsOptions, FrictionModel,
};
use arkad::model::robots::{builtin, load};
use arkad::{Data, Model};
use arkad_testkit::{
    assert_matrix_close_rel, load_pinocchio, load_rtb, PINOCCHIO_ROBOTS, RTB_ROBOTS,
};
use nalgebra::{DMatrix, DVector};

const TOL: f64 = 1e-9;

/// Largest scaled error seen, per quantity, printed with `--nocapture`.
fn scaled_error(got: &DMatrix<f64>, expected: &DMatrix<f64>) -> f64 {
    got.iter()
        .zip(expected.iter())
        .map(|(g, e)| (g - e).abs() / e.abs().max(1.0))
        .fold(0.0, f64::max)
}

struct Checker {
    robot: String,
    worst: Vec<(String, f64)>,
}

impl Checker {
    fn check(&mut self, what: &str, s: usize, got: DMatrix<f64>, expected: &DMatrix<f64>) {
        assert_matrix_close_rel(
            &format!("{} sample {s}: {what}", self.robot),
            &got,
            expected,
            TOL,
        );
        let e = scaled_error(&got, expected);
        match self.worst.iter_mut().find(|(w, _)| w == what) {
            Some((_, m)) => *m = m.max(e),
            None => self.worst.push((what.to_string(), e)),
        }
    }

    fn vec(&mut self, what: &str, s: usize, got: &DVector<f64>, expected: &DVector<f64>) {
        self.check(
            what,
            s,
            DMatrix::from_column_slice(got.len(), 1, got.as_slice()),
            &DMatrix::from_column_slice(expected.len(), 1, expected.as_slice()),
        );
    }

    fn report(&self) {
        let list: Vec<String> = self
            .worst
            .iter()
            .map(|(w, e)| format!("{w} {e:.1e}"))
            .collect();
        println!("{}: max scaled error: {}", self.robot, list.join(", "));
    }
}

fn pinocchio_model(robot: &str, ee: &str) -> Model {
    let r = load_pinocchio(robot);
    load(r.urdf_path().to_str().unwrap(), Some(ee))
        .unwrap_or_else(|e| panic!("{robot}: {e}"))
        .model
}

#[test]
fn pinocchio_references_rigid() {
    let rigid = DynamicsOptions::RIGID;
    for robot in PINOCCHIO_ROBOTS {
        let r = load_pinocchio(robot);
        let model = pinocchio_model(robot, &r.ee_frame);
        assert_eq!(
            model.dof_names(),
            r.joint_names.iter().map(String::as_str).collect::<Vec<_>>(),
            "{robot}: joint order"
        );
        let mut data = model.data();
        let mut c = Checker {
            robot: robot.into(),
            worst: Vec::new(),
        };
        for (s, x) in r.samples.iter().enumerate() {
            let (q, qd, qdd, tau) = (
                x.q.as_slice(),
                x.qd.as_slice(),
                x.qdd.as_slice(),
                x.tau.as_slice(),
            );
            c.check(
                "M (crba)",
                s,
                crba(&model, &mut data, q, &rigid).unwrap().clone(),
                &x.M,
            );
            c.check(
                "M (lagrange)",
                s,
                mass_matrix_lagrange(&model, &mut data, q, &rigid)
                    .unwrap()
                    .clone(),
                &x.M,
            );
            c.vec(
                "rnea",
                s,
                rnea(&model, &mut data, q, qd, qdd, &rigid).unwrap(),
                &x.rnea,
            );
            c.vec("g", s, gravity(&model, &mut data, q).unwrap(), &x.g);
            c.vec(
                "g (lagrange)",
                s,
                gravity_lagrange(&model, &mut data, q).unwrap(),
                &x.g,
            );
            c.vec(
                "h",
                s,
                nonlinear_effects(&model, &mut data, q, qd).unwrap(),
                &x.h,
            );
            c.check(
                "C",
                s,
                coriolis(&model, &mut data, q, qd).unwrap().clone(),
                &x.C,
            );
            c.check(
                "C (christoffel)",
                s,
                coriolis_christoffel(&model, &mut data, q, qd)
                    .unwrap()
                    .clone(),
                &x.C,
            );
            c.vec(
                "aba",
                s,
                aba(&model, &mut data, q, qd, tau, &rigid).unwrap(),
                &x.aba,
            );
            c.vec(
                "aba (cholesky)",
                s,
                forward_dynamics_cholesky(&model, &mut data, q, qd, tau, &rigid).unwrap(),
                &x.aba,
            );
            c.check(
                "minv",
                s,
                minv(&model, &mut data, q, &rigid).unwrap().clone(),
                &x.M.clone().try_inverse().unwrap(),
            );
            let d = rnea_derivatives(&model, &mut data, q, qd, qdd, &rigid).unwrap();
            let (tau_d, m_d) = (d.tau.clone(), d.dtau_dqdd.clone());
            c.vec("rnea (derivatives pass)", s, &tau_d, &x.rnea);
            c.check("M (derivatives pass)", s, m_d, &x.M);
        }
        c.report();
    }
}

fn check_rtb(model: &Model, data: &mut Data, c: &mut Checker, r: &arkad_testkit::RtbRef) {
    let (full, rigid) = (DynamicsOptions::FULL, DynamicsOptions::RIGID);
    for (s, x) in r.samples.iter().enumerate() {
        let (q, qd, qdd, tau) = (
            x.q.as_slice(),
            x.qd.as_slice(),
            x.qdd.as_slice(),
            x.tau.as_slice(),
        );
        let m = x.M.as_ref().unwrap();
        c.check("M", s, crba(model, data, q, &full).unwrap().clone(), m);
        c.check(
            "M (lagrange)",
            s,
            mass_matrix_lagrange(model, data, q, &full).unwrap().clone(),
            m,
        );
        c.check(
            "M_rigid",
            s,
            crba(model, data, q, &rigid).unwrap().clone(),
            x.M_rigid.as_ref().unwrap(),
        );
        c.vec(
            "rne",
            s,
            rnea(model, data, q, qd, qdd, &full).unwrap(),
            x.rne.as_ref().unwrap(),
        );
        c.vec(
            "rne_rigid",
            s,
            rnea(model, data, q, qd, qdd, &rigid).unwrap(),
            x.rne_rigid.as_ref().unwrap(),
        );
        c.vec(
            "rne (derivatives pass)",
            s,
            &rnea_derivatives(model, data, q, qd, qdd, &full)
                .unwrap()
                .tau
                .clone(),
            x.rne.as_ref().unwrap(),
        );
        c.vec(
            "accel",
            s,
            aba(model, data, q, qd, tau, &full).unwrap(),
            x.accel.as_ref().unwrap(),
        );
        c.vec(
            "accel (cholesky)",
            s,
            forward_dynamics_cholesky(model, data, q, qd, tau, &full).unwrap(),
            x.accel.as_ref().unwrap(),
        );
        c.vec(
            "accel_rigid",
            s,
            aba(model, data, q, qd, tau, &rigid).unwrap(),
            x.accel_rigid.as_ref().unwrap(),
        );
        c.vec(
            "gravload",
            s,
            gravity(model, data, q).unwrap(),
            x.gravload.as_ref().unwrap(),
        );
        c.check(
            "coriolis",
            s,
            coriolis(model, data, q, qd).unwrap().clone(),
            x.coriolis.as_ref().unwrap(),
        );
        c.check(
            "coriolis (christoffel)",
            s,
            coriolis_christoffel(model, data, q, qd).unwrap().clone(),
            x.coriolis.as_ref().unwrap(),
        );
        c.vec(
            "friction",
            s,
            &-friction_torque(model, data, qd, FrictionModel::Exact).unwrap(),
            x.friction.as_ref().unwrap(),
        );
        c.check(
            "minv",
            s,
            minv(model, data, q, &full).unwrap().clone(),
            &m.clone().try_inverse().unwrap(),
        );
    }
}

#[test]
fn robotics_toolbox_references_full_and_rigid() {
    for robot in RTB_ROBOTS {
        let r = load_rtb(robot);
        if !r.has_dynamics {
            continue;
        }
        let model = builtin(robot).unwrap();
        let mut data = model.data();
        let mut c = Checker {
            robot: robot.into(),
            worst: Vec::new(),
        };
        check_rtb(&model, &mut data, &mut c, &r);
        c.report();
    }
}
