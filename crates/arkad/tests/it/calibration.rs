//! Kinematic calibration: the parameterisation against the DH model and the TOML writer, the
//! analytic identification Jacobian against finite differences, the identifiable set, pose
//! selection, and recovery of simulated errors.
//!
//! Tolerances: forward kinematics of the parameterisation, the calibrated model, its DH table
//! and its TOML text agree to 1e-12 (products of a few dozen rotations, round-off 1e-15 per
//! factor). The Jacobian matches central differences with step 1e-6 to 1e-7 (truncation
//! h²·‖f‴‖ ≈ 1e-12, round-off ε/h ≈ 1e-10 per metre of lever arm). Recovery: with the noise
//! the measurements were made with, each identified error lies within 4.5 standard deviations
//! of the truth (for ~30 Gaussian estimates the chance that one leaves 4.5σ is 2e-4), and
//! the Mahalanobis distance `eᵀΣ⁻¹e` is below the 99.9 % quantile of χ²(m).

use arkad::calibration::{
    calibrate, identifiability, identification_jacobian, select_poses, CalibrationModel,
    CalibrationSettings, CalibrationStatus, MeasurementKind, Scaling,
};
use arkad::calibration::{
    measurements_from_csv, measurements_to_csv, random_configurations, random_errors,
    simulate_measurements,
};
use arkad::kinematics::ee_pose;
use arkad::model::robots::builtin;
use arkad::model::toml::{from_toml_str, to_toml_string};
use arkad::spatial::{log_so3, Transform, TransformExt};
use arkad::Error;

const DH_ROBOTS: [&str; 6] = [
    "puma560",
    "kr5",
    "stanford",
    "panda-mdh",
    "planar3r",
    "planar2r",
];
const MM: f64 = 1e-3;
const DEG01: f64 = 0.1 * std::f64::consts::PI / 180.0;

/// The model with a tool point off every wrist axis: with the tool at the wrist centre (the
/// built-ins' identity tool) position data cannot see the wrist joints at all.
fn with_offset_tool(robot: &str) -> arkad::Model {
    builtin(robot).unwrap().with_tool(Transform::from_xyz_rpy(
        [0.03, -0.02, 0.12],
        [0.1, 0.0, 0.2],
    ))
}

fn pose_distance(a: &arkad::spatial::Transform, b: &arkad::spatial::Transform) -> f64 {
    (a.to_homogeneous() - b.to_homogeneous()).abs().max()
}

#[test]
fn parameterisation_matches_the_dh_model_and_its_toml() {
    for robot in DH_ROBOTS {
        let model = builtin(robot).unwrap();
        let cal = CalibrationModel::new(&model).unwrap();
        let zero = vec![0.0; cal.parameters().len()];
        // Large errors, so that every factor is exercised away from its nominal value.
        let p = random_errors(&cal, 0.05, 0.05, 7);
        let calibrated = cal.model(&p).unwrap();
        let text = to_toml_string(&calibrated);
        let back = from_toml_str(&text, "calibrated").unwrap();
        let table = cal.table(&p).unwrap();
        let (mut d0, mut d1) = (model.data(), calibrated.data());
        let mut d2 = back.data();
        for q in random_configurations(&model, 20, 3) {
            let nominal = ee_pose(&model, &mut d0, &q).unwrap();
            assert!(
                pose_distance(&cal.pose(&zero, &q).unwrap(), &nominal) < 1e-12,
                "{robot}"
            );
            let t = cal.pose(&p, &q).unwrap();
            let m = ee_pose(&calibrated, &mut d1, &q).unwrap();
            let f = ee_pose(&back, &mut d2, &q).unwrap();
            assert!(
                pose_distance(&t, &m) < 1e-12,
                "{robot}: model {}",
                pose_distance(&t, &m)
            );
            assert!(
                pose_distance(&t, &table.fkine(&q).unwrap()) < 1e-12,
                "{robot}: table"
            );
            assert!(
                pose_distance(&m, &f) < 1e-12,
                "{robot}: toml {}",
                pose_distance(&m, &f)
            );
        }
        let hayati = cal.parameters().iter().any(|x| x.name.ends_with(".beta"));
        assert_eq!(
            hayati,
            text.contains("beta ="),
            "{robot}: beta written iff used"
        );
    }
}

#[test]
fn identification_jacobian_matches_finite_differences() {
    let h = 1e-6;
    for robot in DH_ROBOTS {
        let model = builtin(robot).unwrap();
        let cal = CalibrationModel::new(&model).unwrap();
        let p = random_errors(&cal, 0.02, 0.02, 11);
        for q in random_configurations(&model, 5, 5) {
            let j = identification_jacobian(&cal, &p, &q, MeasurementKind::Pose).unwrap();
            for k in 0..p.len() {
                let (mut pp, mut pm) = (p.clone(), p.clone());
                pp[k] += h;
                pm[k] -= h;
                let (a, b) = (cal.pose(&pp, &q).unwrap(), cal.pose(&pm, &q).unwrap());
                let dp = (a.translation.vector - b.translation.vector) / (2.0 * h);
                let dw = log_so3(&(a.rotation * b.rotation.inverse())) / (2.0 * h);
                for r in 0..3 {
                    assert!((j[(r, k)] - dp[r]).abs() < 1e-7, "{robot} {k} lin {r}");
                    assert!((j[(r + 3, k)] - dw[r]).abs() < 1e-7, "{robot} {k} ang {r}");
                }
            }
            let jp = identification_jacobian(&cal, &p, &q, MeasurementKind::Position).unwrap();
            assert_eq!(jp, j.rows(0, 3).into_owned());
        }
    }
}

fn names(cal: &CalibrationModel, idx: impl IntoIterator<Item = usize>) -> Vec<String> {
    idx.into_iter()
        .map(|k| cal.parameters()[k].name.clone())
        .collect()
}

#[test]
fn the_unidentifiable_parameters_are_the_classic_ones() {
    // (robot, identifiable with pose data): 4R + 2P + 6 (Everett, Driels & Mooring 1987).
    for (robot, expected) in [
        ("puma560", 30),
        ("kr5", 30),
        ("stanford", 28),
        ("panda-mdh", 34),
    ] {
        let model = with_offset_tool(robot);
        let cal = CalibrationModel::new(&model).unwrap();
        let zero = vec![0.0; cal.parameters().len()];
        let qs = random_configurations(&model, 40, 1);
        let s = Scaling::default();
        let pose = identifiability(&cal, &zero, &qs, MeasurementKind::Pose, &s).unwrap();
        assert_eq!(pose.identifiable.len(), expected, "{robot}");
        let zero_sv = pose
            .all_singular_values
            .iter()
            .filter(|&&v| v < 1e-8 * pose.all_singular_values[0])
            .count();
        assert_eq!(zero_sv, pose.unidentifiable.len(), "{robot}: SVD rank");
        assert!(pose.observability_index > 0.0 && pose.condition_number.is_finite());
        let pos = identifiability(&cal, &zero, &qs, MeasurementKind::Position, &s).unwrap();
        assert_eq!(pos.identifiable.len(), expected - 3, "{robot}: positions");
        let blind: Vec<String> = names(
            &cal,
            pos.unidentifiable
                .iter()
                .filter(|u| u.reason.contains("tool orientation"))
                .map(|u| u.parameter),
        );
        assert_eq!(blind, ["tool.yaw", "tool.pitch", "tool.roll"], "{robot}");
    }
    // The Puma's own tool point is the wrist centre: position data see none of rows 4 to 6.
    let model = builtin("puma560").unwrap();
    let cal = CalibrationModel::new(&model).unwrap();
    let zero = vec![0.0; cal.parameters().len()];
    let qs = random_configurations(&model, 40, 1);
    let pos = identifiability(
        &cal,
        &zero,
        &qs,
        MeasurementKind::Position,
        &Scaling::default(),
    );
    let pos = pos.unwrap();
    assert_eq!(pos.identifiable.len(), 21);
    assert!(pos
        .unidentifiable
        .iter()
        .filter(|u| cal.parameters()[u.parameter].name.starts_with("link5."))
        .all(|u| u.reason.contains("moves nothing")));
    let model = builtin("puma560").unwrap();
    let cal = CalibrationModel::new(&model).unwrap();
    let zero = vec![0.0; cal.parameters().len()];
    let qs = random_configurations(&model, 40, 1);
    let a = identifiability(&cal, &zero, &qs, MeasurementKind::Pose, &Scaling::default()).unwrap();
    let lost = names(&cal, a.unidentifiable.iter().map(|u| u.parameter));
    assert_eq!(
        lost,
        // Row 6 has α = 0 (flange parallel to axis 6), so it carries β rather than d.
        [
            "link1.theta",
            "link1.d",
            "link6.theta",
            "link6.a",
            "link6.alpha",
            "link6.beta"
        ]
    );
    let why = |name: &str| {
        let u = a
            .unidentifiable
            .iter()
            .find(|u| cal.parameters()[u.parameter].name == name)
            .unwrap();
        names(&cal, u.same_effect_as.iter().map(|x| x.0))
    };
    assert_eq!(why("link1.theta"), ["base.yaw"]);
    assert_eq!(why("link1.d"), ["base.z"]);
    assert!(why("link6.a").iter().all(|n| n.starts_with("tool.")));
    // The Puma's parallel axes 2 and 3: row 2 carries β instead of d.
    assert!(cal.parameters().iter().any(|p| p.name == "link2.beta"));
    assert!(!cal.parameters().iter().any(|p| p.name == "link2.d"));
}

#[test]
fn greedy_pose_selection_beats_random_poses() {
    let model = builtin("puma560").unwrap();
    let cal = CalibrationModel::new(&model).unwrap();
    let zero = vec![0.0; cal.parameters().len()];
    let s = Scaling::default();
    let candidates = random_configurations(&model, 300, 21);
    let a = identifiability(&cal, &zero, &candidates, MeasurementKind::Pose, &s).unwrap();
    let count = 12;
    let sel = select_poses(
        &cal,
        &zero,
        &candidates,
        count,
        &a.identifiable,
        MeasurementKind::Pose,
        &s,
    )
    .unwrap();
    assert_eq!(sel.indices.len(), count);
    let chosen: Vec<Vec<f64>> = sel.indices.iter().map(|&i| candidates[i].clone()).collect();
    let check = identifiability(&cal, &zero, &chosen, MeasurementKind::Pose, &s).unwrap();
    assert!(
        (check.observability_index - sel.observability_index).abs()
            < 1e-9 * sel.observability_index
    );
    for seed in 0..10 {
        let random = random_configurations(&model, count, 100 + seed);
        let r = identifiability(&cal, &zero, &random, MeasurementKind::Pose, &s).unwrap();
        assert!(
            sel.observability_index > r.observability_index,
            "seed {seed}: greedy O1 {} vs random {}",
            sel.observability_index,
            r.observability_index
        );
    }
}

/// χ²(m) 99.9 % quantile by the Wilson-Hilferty approximation (good to ~1 % for m ≥ 10).
fn chi2_999(m: usize) -> f64 {
    let m = m as f64;
    let z = 3.0902;
    m * (1.0 - 2.0 / (9.0 * m) + z * (2.0 / (9.0 * m)).sqrt()).powi(3)
}

/// Simulates, calibrates, and checks recovery and validation; returns the validation RMS
/// position error before and after (m).
fn simulate(robot: &str, kind: MeasurementKind, perturb_all: bool, seed: u64) -> (f64, f64) {
    let model = with_offset_tool(robot);
    let cal = CalibrationModel::new(&model).unwrap();
    let settings = CalibrationSettings::default();
    let s = settings.scaling;
    let qs = random_configurations(&model, 60, seed);
    let zero = vec![0.0; cal.parameters().len()];
    let a = identifiability(&cal, &zero, &qs, kind, &s).unwrap();
    let mut truth = random_errors(&cal, MM, DEG01, seed + 1);
    if !perturb_all {
        for u in &a.unidentifiable {
            truth[u.parameter] = 0.0;
        }
    }
    let data = simulate_measurements(
        &cal,
        &truth,
        &qs,
        kind,
        s.position_sigma,
        s.orientation_sigma,
        seed + 2,
    )
    .unwrap();
    let c = calibrate(&cal, &data, kind, &settings).unwrap();
    assert_eq!(c.status, CalibrationStatus::Converged, "{robot}");
    assert!(c.iterations < 20, "{robot}: {} iterations", c.iterations);
    assert!(
        (0.7..1.4).contains(&c.unit_weight_sigma),
        "{robot}: ŝ {}",
        c.unit_weight_sigma
    );
    if !perturb_all {
        let free = &c.identifiability.identifiable;
        let e = nalgebra::DVector::from_iterator(
            free.len(),
            free.iter().map(|&k| c.errors[k] - truth[k]),
        );
        for (i, &k) in free.iter().enumerate() {
            let std = c.std[k].unwrap();
            assert!(
                e[i].abs() <= 4.5 * std,
                "{robot} {}: estimate {} truth {} std {std}",
                cal.parameters()[k].name,
                c.errors[k],
                truth[k]
            );
        }
        let d2 = (e.transpose() * c.covariance.clone().try_inverse().unwrap() * &e)[(0, 0)];
        assert!(d2 < chi2_999(free.len()), "{robot}: Mahalanobis² {d2}");
    }
    // Validation on other configurations, against the exact poses of the true robot.
    let val = random_configurations(&model, 40, seed + 3);
    let (mut before, mut after) = (0.0, 0.0);
    for q in &val {
        let t = cal.pose(&truth, q).unwrap().translation.vector;
        before += (cal.pose(&zero, q).unwrap().translation.vector - t).norm_squared();
        after += (cal.pose(&c.errors, q).unwrap().translation.vector - t).norm_squared();
    }
    let n = val.len() as f64;
    let (before, after) = ((before / n).sqrt(), (after / n).sqrt());
    assert!(before > 5.0 * MM / 10.0, "{robot}: before {before}");
    assert!(
        after < s.position_sigma,
        "{robot}: after {after} vs noise {}",
        s.position_sigma
    );
    (before, after)
}

#[test]
fn simulated_errors_are_recovered_within_the_noise() {
    for robot in ["puma560", "kr5", "stanford", "panda-mdh"] {
        for kind in [MeasurementKind::Pose, MeasurementKind::Position] {
            simulate(robot, kind, false, 40);
        }
    }
}

#[test]
fn errors_of_unidentifiable_parameters_are_absorbed() {
    // Every parameter perturbed: the identified ones absorb the rest exactly, so the
    // calibrated model still predicts the true poses to within the noise.
    for robot in ["puma560", "stanford", "panda-mdh"] {
        simulate(robot, MeasurementKind::Pose, true, 50);
        simulate(robot, MeasurementKind::Position, true, 60);
    }
}

#[test]
fn bad_input_is_rejected() {
    let ur5 = builtin("ur5").unwrap();
    assert!(matches!(
        CalibrationModel::new(&ur5),
        Err(Error::InvalidArgument { .. })
    ));
    let model = builtin("planar2r").unwrap();
    let cal = CalibrationModel::new(&model).unwrap();
    let qs = random_configurations(&model, 1, 1);
    let zero = vec![0.0; cal.parameters().len()];
    let data = simulate_measurements(&cal, &zero, &qs, MeasurementKind::Pose, 0.0, 0.0, 1).unwrap();
    assert!(matches!(
        calibrate(
            &cal,
            &data,
            MeasurementKind::Pose,
            &CalibrationSettings::default()
        ),
        Err(Error::InvalidArgument { .. })
    ));
    let csv = measurements_to_csv(&data, MeasurementKind::Pose);
    let (back, kind) = measurements_from_csv(&csv, "m.csv", 2).unwrap();
    assert_eq!((back, kind), (data.clone(), MeasurementKind::Pose));
    let cases = [
        ("q1,q2,x,y\n", 1),
        ("q1,q2,x,y,z\n0,0,1,2,3\n0,0,1,2\n", 3),
        ("q1,q2,x,y,z\n# comment\n0,0,1,2,3\n0,zero,1,2,3\n", 4),
        ("q1,q2,x,y,z\n", 1),
    ];
    for (text, line) in cases {
        match measurements_from_csv(text, "m.csv", 2) {
            Err(Error::Csv { line: l, .. }) => assert_eq!(l, line, "{text}"),
            other => panic!("{text}: {other:?}"),
        }
    }
}
