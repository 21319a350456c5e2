//! Precision of the articulated-body algorithm on a badly conditioned chain (issue 18): the
//! arm of a mobile manipulator, `tests/data/robots/urdf/mobile_arm.urdf` reduced to its
//! `tool_link` chain (a prismatic torso carrying 20 kg, six revolute joints with bodies down to
//! 0.05 kg, the head, a second arm stub and the fingers locked and merged), cond(M) up to 3.5e6
//! over the states drawn.
//!
//! Two measures over seeded random states, with M from CRBA and h from RNEA (`nonlinear_effects`):
//! - the backward error `‖M·q̈ + h − τ‖∞ / (‖M‖∞·‖q̈‖∞ + ‖h‖∞ + ‖τ‖∞)`, the residual formed in
//!   double-double so that only ABA's own rounding shows: at most 1e-15 (a backward-stable
//!   solve leaves a few units of 1.1e-16);
//! - agreement with a solve of the same `M·x = τ − h` done in higher precision (LU with partial
//!   pivoting, refined with double-double residuals until the correction stops shrinking): at
//!   most 1e-11 relative, what a solve that is stable for this scaling of M gives (a
//!   normwise-stable one would be allowed cond(M)·1e-16 ≈ 1e-9).
//!
//! Measured (seed 18, 200 states): backward error up to 4.6e-19, agreement up to 3.0e-16. The
//! world-frame ABA arkad had before differed from the refined solve by 1.4e-11 at the first
//! state already (its backward error was 4.1e-18: the loss is in the forward error).

use arkad::dynamics::{aba, crba, nonlinear_effects, DynamicsOptions};
use arkad::Model;
use arkad_testkit::random::random_configuration;
use arkad_testkit::{random_vector, rng, urdf_path};
use nalgebra::{DMatrix, DVector};

const RIGID: DynamicsOptions = DynamicsOptions::RIGID;
const BACKWARD_TOL: f64 = 1e-15;
const AGREEMENT_TOL: f64 = 1e-11;
const STATES: usize = 200;

fn model() -> Model {
    Model::from_urdf(urdf_path("mobile_arm"))
        .expect("the test URDF loads")
        .reduced_to_chain("tool_link", None)
        .expect("tool_link is a link of it")
}

/// `a + b` as an unevaluated sum `(s, e)` (Knuth's TwoSum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `b − M·x − h` with every product and sum carried in double-double, rounded once.
fn residual(
    m: &DMatrix<f64>,
    x: &DVector<f64>,
    h: &DVector<f64>,
    b: &DVector<f64>,
) -> DVector<f64> {
    DVector::from_fn(x.len(), |i, _| {
        let (mut hi, mut lo) = two_sum(b[i], -h[i]);
        for j in 0..x.len() {
            let p = -m[(i, j)] * x[j];
            let p_err = (-m[(i, j)]).mul_add(x[j], -p);
            let (s, e) = two_sum(hi, p);
            hi = s;
            lo += e + p_err;
        }
        hi + lo
    })
}

/// `x` with `M·x = τ − h` to nearly double precision (LU, iterative refinement).
fn refined_solve(m: &DMatrix<f64>, h: &DVector<f64>, tau: &DVector<f64>) -> DVector<f64> {
    let lu = m.clone().lu();
    let mut x = lu.solve(&(tau - h)).expect("M is invertible");
    for _ in 0..10 {
        let dx = lu.solve(&residual(m, &x, h, tau)).expect("M is invertible");
        x += &dx;
        if dx.amax() <= 1e-17 * x.amax() {
            break;
        }
    }
    x
}

#[test]
fn aba_is_backward_stable_and_accurate_on_a_badly_conditioned_chain() {
    let model = model();
    assert_eq!(
        model.nq(),
        7,
        "the torso and six arm joints; the branches are locked"
    );
    let mut data = model.data();
    let mut r = rng(18);
    let (mut worst_backward, mut worst_agreement, mut worst_cond) = (0.0_f64, 0.0_f64, 0.0_f64);
    for k in 0..STATES {
        let q = random_configuration(&mut r, &model);
        let qd = random_vector(&mut r, model.nq(), -1.0, 1.0);
        let tau = random_vector(&mut r, model.nq(), -1.0, 1.0);
        let m = crba(&model, &mut data, q.as_slice(), &RIGID)
            .unwrap()
            .clone();
        let h = nonlinear_effects(&model, &mut data, q.as_slice(), qd.as_slice())
            .unwrap()
            .clone();
        let qdd = aba(
            &model,
            &mut data,
            q.as_slice(),
            qd.as_slice(),
            tau.as_slice(),
            &RIGID,
        )
        .unwrap()
        .clone();
        let norm_inf = |a: &DMatrix<f64>| {
            (0..a.nrows())
                .map(|i| a.row(i).iter().map(|v| v.abs()).sum::<f64>())
                .fold(0.0, f64::max)
        };
        let res = residual(&m, &qdd, &h, &tau).amax();
        let backward = res / (norm_inf(&m) * qdd.amax() + h.amax() + tau.amax());
        let exact = refined_solve(&m, &h, &tau);
        let agreement = (&qdd - &exact).amax() / exact.amax();
        let svd = m.singular_values();
        worst_cond = worst_cond.max(svd.max() / svd.min());
        assert!(
            backward <= BACKWARD_TOL && agreement <= AGREEMENT_TOL,
            "state {k}: q = {q:?}, qd = {qd:?}, tau = {tau:?}: backward error {backward:e}, \
             relative difference from the refined solve {agreement:e}"
        );
        worst_backward = worst_backward.max(backward);
        worst_agreement = worst_agreement.max(agreement);
    }
    // The chain is as badly conditioned as the case it stands for.
    assert!(worst_cond > 1e6, "cond(M) up to {worst_cond:e} only");
    eprintln!(
        "mobile_arm: cond(M) up to {worst_cond:.1e}, backward error up to {worst_backward:.1e}, \
         agreement up to {worst_agreement:.1e}"
    );
}
