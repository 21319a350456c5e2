//! Algebraic IK of general 6R arms: the published 16-solution example of Manocha & Canny
//! (1994), random geometries and configurations, the special arms the elimination does not
//! cover, and bad input.
//!
//! Tolerances: every returned solution is checked here again by the model's forward kinematics
//! at 1e-9 m / 1e-9 rad (the solver's own acceptance is 1e-10 times the arm's length scale);
//! the generating configuration must be among the solutions to 1e-6 rad (modulo 2π) whenever
//! its root is well conditioned, by the measure of `AlgebraicSolver::conditioning`:
//! κ(θ₃) ≤ 1e6 rad (an error of κ·1e-16 rad at most before the Newton steps, far inside their
//! basin), a null-space gap σ₁₁/σ₁ ≥ 1e-6 of Σ̃(θ₃) (another solution with the same θ₃ makes
//! the null vector ambiguous) and a rank ratio ≥ 1e-8 of the eliminated 14 × 8 system.

use std::f64::consts::{PI, TAU};

use arkad::ik::algebraic::{
    AlgebraicSolutions, AlgebraicSolver, AlgebraicStatus, Degeneracy, RootConditioning,
};
use arkad::ik::rotation_angle;
use arkad::kinematics::ee_pose;
use arkad::model::robots::builtin;
use arkad::model::{DhConvention, DhLink, DhTable, Model};
use arkad::spatial::Transform;
use nalgebra::{Matrix3, Rotation3, Translation3};
use rand::Rng;

const FK_TOL: f64 = 1e-9;

fn wrapped_equal(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        let d = (x - y).rem_euclid(TAU);
        d.min(TAU - d) < tol
    })
}

fn cases(default: u32) -> u32 {
    match std::env::var(arkad_testkit::strategies::CASES_ENV) {
        Ok(s) if !s.trim().is_empty() => arkad_testkit::cases(),
        _ => default,
    }
}

fn check_residuals(model: &Model, target: &Transform, out: &AlgebraicSolutions, what: &str) {
    let mut data = model.data();
    for s in out.iter() {
        let pose = ee_pose(model, &mut data, s.q()).unwrap();
        let dp = (pose.translation.vector - target.translation.vector).norm();
        let dr = rotation_angle(&pose.rotation, &target.rotation);
        assert!(
            dp < FK_TOL && dr < FK_TOL,
            "{what}: residual {dp:e} m, {dr:e} rad"
        );
        assert!(s.residual_pos < FK_TOL && s.residual_rot < FK_TOL);
    }
}

/// Manocha & Canny 1994, Table III: the 16 solutions (degrees, two decimals) for their hand
/// pose.
const TABLE_III: [[f64; 6]; 16] = [
    [-96.28, -6.27, 179.96, 38.48, 52.55, -39.40],
    [-120.78, 172.33, -179.07, 31.33, -146.71, 142.82],
    [88.67, -176.72, -176.72, -63.24, 157.19, 140.43],
    [113.84, 5.30, -177.74, -55.92, -62.98, -43.37],
    [-178.12, 108.19, -147.73, -5.69, -164.67, 179.58],
    [168.32, -103.89, 146.60, -17.24, -171.87, 98.16],
    [-12.94, -105.09, -114.97, 3.02, 7.41, -79.42],
    [2.51, 108.07, 112.04, -10.52, 0.00, -0.10],
    [2.51, 108.07, -67.95, -169.47, 179.99, 179.89],
    [-12.94, -105.09, 65.02, 176.97, 172.58, 100.57],
    [168.32, -103.89, -33.39, -162.75, -8.12, -81.83],
    [-178.12, 108.19, 32.26, -174.30, -15.32, -0.41],
    [88.67, -176.72, 3.27, -116.75, 22.80, -39.56],
    [-96.28, -6.27, -0.03, 141.51, 127.44, 140.59],
    [-120.78, 172.33, 0.92, 148.66, -33.28, -37.17],
    [113.84, 5.30, 2.25, -124.07, -117.01, 136.62],
];

/// Their hand pose `A_hand` (four decimals), the rotation made orthonormal.
fn manocha_canny_pose() -> Transform {
    let m = Matrix3::new(
        -0.7601, -0.6416, 0.1022, 0.1333, 0.0, 0.9910, -0.6359, 0.7669, 0.0855,
    );
    let svd = m.svd(true, true);
    let r = svd.u.unwrap() * svd.v_t.unwrap();
    Transform::from_parts(
        Translation3::new(-1.1401, 0.0, 0.0),
        Rotation3::from_matrix_unchecked(r),
    )
}

#[test]
fn the_manocha_canny_arm_has_all_16_published_solutions() {
    let model = builtin("manocha-canny").unwrap();
    let mut data = model.data();
    let solver = AlgebraicSolver::new(&model).unwrap();
    let target = manocha_canny_pose();
    let mut out = AlgebraicSolutions::new();
    solver
        .solve(&model, &mut data, &target, &[0.0; 6], &mut out)
        .unwrap();
    assert_eq!(out.status(), AlgebraicStatus::Solved);
    assert_eq!(out.len(), 16, "{:?}", out.diagnostics());
    check_residuals(&model, &target, &out, "manocha-canny");
    for (i, a) in out.iter().enumerate() {
        for b in &out.as_slice()[i + 1..] {
            assert!(!wrapped_equal(a.q(), b.q(), 1e-3), "distinct solutions");
        }
    }
    // Each published solution is found; the table's two decimals (0.005°) and the pose's four
    // (1e-4 in the matrix entries, about 0.01° in the angles) bound the agreement: 0.05° (the
    // largest difference observed is 0.016°).
    for row in TABLE_III {
        let q: Vec<f64> = row.iter().map(|d| d.to_radians()).collect();
        assert!(
            out.iter()
                .any(|s| wrapped_equal(s.q(), &q, 0.05_f64.to_radians())),
            "Table III row {row:?} not found"
        );
    }
}

/// A random general 6R arm: a ∈ [0.1, 1], d ∈ [−0.5, 0.5], twists with |sin α| ≥ 0.2 (no
/// nearly parallel consecutive axes).
fn random_arm(g: &mut impl Rng) -> Model {
    let links = (0..6)
        .map(|_| {
            let mut alpha: f64 = g.random_range(-PI..PI);
            while alpha.sin().abs() < 0.2 {
                alpha = g.random_range(-PI..PI);
            }
            DhLink::revolute(
                g.random_range(0.1..1.0),
                alpha,
                g.random_range(-0.5..0.5),
                0.0,
            )
        })
        .collect();
    Model::from_dh(
        "random",
        "",
        DhTable::new(DhConvention::Standard, links),
        None,
    )
    .unwrap()
}

fn well_conditioned(c: &RootConditioning) -> bool {
    c.condition <= 1e6 && c.gap >= 1e-6 && c.elimination_rank_ratio >= 1e-8
}

#[test]
fn random_arms_return_the_generating_configuration() {
    let n = cases(48);
    let mut g = arkad_testkit::rng(2026);
    let mut out = AlgebraicSolutions::new();
    let (mut ill, mut found, mut total_solutions) = (0, 0, 0);
    for case in 0..n {
        let model = random_arm(&mut g);
        let mut data = model.data();
        let solver = AlgebraicSolver::new(&model).unwrap();
        let q: Vec<f64> = (0..6).map(|_| g.random_range(-PI..PI)).collect();
        let target = ee_pose(&model, &mut data, &q).unwrap();
        solver
            .solve(&model, &mut data, &target, &[0.0; 6], &mut out)
            .unwrap();
        check_residuals(&model, &target, &out, &format!("case {case}"));
        total_solutions += out.len();
        let hit = out.iter().find(|s| wrapped_equal(s.q(), &q, 1e-6));
        let c = solver.conditioning(&target, &q).unwrap();
        if well_conditioned(&c) {
            let Some(hit) = hit else {
                panic!(
                    "case {case}: q = {q:?} missing; {:?}; {:?}; {} solutions",
                    c,
                    out.diagnostics(),
                    out.len()
                );
            };
            // The solve's κ (null vectors by inverse iteration at the computed root) is the
            // reference's (singular vectors at the exact root) to first order: 1e-3 relative
            // leaves room for the root's error times κ's derivative.
            assert!(
                (hit.condition - c.condition).abs() <= 1e-3 * c.condition,
                "case {case}: κ {} vs {}",
                hit.condition,
                c.condition
            );
        } else {
            ill += 1;
        }
        found += usize::from(hit.is_some());
        assert!(
            out.len() <= 16 && out.len().is_multiple_of(2) || !well_conditioned(&c),
            "case {case}: {} solutions",
            out.len()
        );
    }
    eprintln!(
        "{n} random arms: generating configuration found in {found}, {ill} ill-conditioned, {:.1} solutions on average",
        total_solutions as f64 / n as f64
    );
    assert!(ill * 10 <= n as usize, "{ill} of {n} ill-conditioned");
}

/// Special arms: puma560, ur5, kr5 (spherical wrist or three parallel axes) and a random arm
/// given a spherical wrist make `det Σ(x₃)` vanish identically; the solver says so and returns
/// nothing, where the analytic solvers (checked here to exist) handle them.
#[test]
fn special_geometries_are_reported_degenerate() {
    let mut g = arkad_testkit::rng(9);
    let wrist = {
        let mut links = random_arm(&mut g).dh().unwrap().links.clone();
        links[3].a = 0.0;
        links[4].a = 0.0;
        links[4].d = 0.0;
        Model::from_dh(
            "wrist",
            "",
            DhTable::new(DhConvention::Standard, links),
            None,
        )
        .unwrap()
    };
    let models = [
        builtin("puma560").unwrap(),
        builtin("ur5").unwrap(),
        builtin("kr5").unwrap(),
        wrist,
    ];
    let mut out = AlgebraicSolutions::new();
    for model in &models {
        assert!(
            arkad::ik::AnalyticSolver::detect(model).is_some(),
            "{}",
            model.name()
        );
        let mut data = model.data();
        let solver = AlgebraicSolver::new(model).unwrap();
        let (lo, hi) = model.position_limits();
        for _ in 0..5 {
            let q = arkad_testkit::random_in_limits(&mut g, lo.as_slice(), hi.as_slice());
            let target = ee_pose(model, &mut data, q.as_slice()).unwrap();
            solver
                .solve(model, &mut data, &target, &[0.0; 6], &mut out)
                .unwrap();
            assert_eq!(
                out.status(),
                AlgebraicStatus::Degenerate(Degeneracy::SingularPencil),
                "{}",
                model.name()
            );
            assert!(out.is_empty());
            assert!(out.diagnostics().leading_rcond < 1e-13);
        }
    }
}

/// One pair of parallel consecutive axes (α₂ = 0) keeps the pencil regular: still solved.
#[test]
fn one_pair_of_parallel_axes_still_solves() {
    let mut g = arkad_testkit::rng(11);
    let mut out = AlgebraicSolutions::new();
    for case in 0..cases(16) {
        let mut links = random_arm(&mut g).dh().unwrap().links.clone();
        links[1].alpha = 0.0;
        let model = Model::from_dh(
            "parallel",
            "",
            DhTable::new(DhConvention::Standard, links),
            None,
        )
        .unwrap();
        let mut data = model.data();
        let solver = AlgebraicSolver::new(&model).unwrap();
        let q: Vec<f64> = (0..6).map(|_| g.random_range(-PI..PI)).collect();
        let target = ee_pose(&model, &mut data, &q).unwrap();
        solver
            .solve(&model, &mut data, &target, &[0.0; 6], &mut out)
            .unwrap();
        check_residuals(&model, &target, &out, &format!("case {case}"));
        if well_conditioned(&solver.conditioning(&target, &q).unwrap()) {
            assert!(
                out.iter().any(|s| wrapped_equal(s.q(), &q, 1e-6)),
                "case {case}"
            );
        }
    }
}

#[test]
fn other_models_and_bad_input_are_errors() {
    for name in ["panda", "stanford", "planar3r", "scara"] {
        assert!(
            AlgebraicSolver::new(&builtin(name).unwrap()).is_err(),
            "{name}"
        );
    }
    let model = builtin("manocha-canny").unwrap();
    let mut data = model.data();
    let solver = AlgebraicSolver::new(&model).unwrap();
    let mut out = AlgebraicSolutions::new();
    let target = manocha_canny_pose();
    assert!(solver
        .solve(&model, &mut data, &target, &[0.0; 5], &mut out)
        .is_err());
    let mut bad = target;
    bad.translation.vector.x = f64::NAN;
    assert!(solver
        .solve(&model, &mut data, &bad, &[0.0; 6], &mut out)
        .is_err());
}

/// A target beyond the reach of every configuration has no real root that checks out.
#[test]
fn an_unreachable_target_has_no_solution() {
    let model = builtin("manocha-canny").unwrap();
    let mut data = model.data();
    let solver = AlgebraicSolver::new(&model).unwrap();
    let mut out = AlgebraicSolutions::new();
    let mut target = manocha_canny_pose();
    target.translation.vector.x = 10.0;
    solver
        .solve(&model, &mut data, &target, &[0.0; 6], &mut out)
        .unwrap();
    assert_eq!(out.status(), AlgebraicStatus::NoSolution);
    assert!(out.is_empty());
}

/// The deflated 16 × 16 problem (the spurious roots x₃ = ±i removed by their known invariant
/// subspace, `eigen::Deflation`) has the full 24 × 24 companion's real roots, on random arms
/// and poses: both by the same backward-stable QR on well-separated random roots, whose
/// half angles then agree to about 1e-12 rad; 1e-8 rad allows for an ill-conditioned root.
#[test]
fn the_deflated_eigenproblem_keeps_every_real_root() {
    use arkad::ik::algebraic::{eigen, elimination, equations};
    let mut g = arkad_testkit::rng(19);
    let (mut compared, mut worst) = (0, 0.0_f64);
    for case in 0..cases(24) {
        let model = random_arm(&mut g);
        let solver = AlgebraicSolver::new(&model).unwrap();
        let chain = solver.chain();
        let lhs = equations::lhs(chain);
        let deflation = eigen::Deflation::new(&lhs).expect("a general arm deflates");
        let mut data = model.data();
        let q: Vec<f64> = (0..6).map(|_| g.random_range(-PI..PI)).collect();
        let target = ee_pose(&model, &mut data, &q).unwrap();
        let rhs = equations::rhs(chain, &chain.hand(&target));
        let elim = elimination::eliminate(&rhs);
        let sigma = elimination::sigma(&lhs, &rhs, &elim.null);
        let (Ok(full), Ok(reduced)) = (
            eigen::roots(&sigma, None),
            eigen::roots(&sigma, Some(&deflation)),
        ) else {
            panic!("case {case}: no roots");
        };
        let sorted = |r: &eigen::Roots| {
            let mut v = r.half[..r.len].to_vec();
            v.sort_by(f64::total_cmp);
            v
        };
        let (a, b) = (sorted(&full), sorted(&reduced));
        assert_eq!(a.len(), b.len(), "case {case}: {a:?} vs {b:?}");
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-8, "case {case}: {a:?} vs {b:?}");
            worst = worst.max((x - y).abs());
        }
        compared += a.len();
    }
    eprintln!("{compared} real roots compared, largest difference {worst:e} rad");
    assert!(compared >= 24, "{compared} roots compared");
}
