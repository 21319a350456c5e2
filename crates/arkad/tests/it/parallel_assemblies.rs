//! The fast all-assemblies solver of a Stewart platform ([`StewartAssemblySolver`]: one start
//! system per geometry, 40 paths in the leg lengths per solve) against the general
//! continuation ([`stewart_fk_homotopy`]) as the oracle, on random leg-length sets of the
//! built-in 6-6 platform and of Dietmaier's.
//!
//! The oracle takes 100+ ms a case, so its answers for 1000 cases of each platform are stored
//! in `tests/data/parallel/stewart_fk_oracle.txt` with the platforms' geometry (format and
//! provenance in `tests/data/README.md`), written by the example `stewart_fk_oracle` in
//! release:
//!
//! ```text
//! cargo run --release -p arkad --example stewart_fk_oracle -- tests/data/parallel/stewart_fk_oracle.txt
//! ```
//!
//! By default the first 25 cases of each platform are checked; `ARKAD_STEWART_ORACLE_CASES`
//! sets how many (`all` for the 1000). A case agrees when both give the same real assemblies,
//! each pose of one within 1e-9 (largest entry of the 4 × 4 difference) of a pose of the
//! other; the issue's bar is agreement in ≥ 99.9 % of the cases, and every disagreement is
//! printed.

use std::path::PathBuf;

use arkad::parallel::{robots, HomotopySettings, StewartAssemblySolver, StewartPlatform};
use arkad::spatial::Transform;
use nalgebra::{Quaternion, Translation3, UnitQuaternion, Vector3};

/// Cases per platform in the stored file.
const STORED_CASES: usize = 1000;
/// Cases per platform checked by default.
const DEFAULT_CASES: usize = 25;
/// Two poses are the same assembly when no entry of their 4 × 4 matrices differs by more.
const SAME_POSE: f64 = 1e-9;

fn oracle_path() -> PathBuf {
    arkad_testkit::data_dir().join("parallel/stewart_fk_oracle.txt")
}

/// One stored case: the leg lengths and the oracle's real assemblies
/// (stored as `x y z qw qx qy qz`, the unit quaternion's matrix exact to rounding).
struct Case {
    lengths: [f64; 6],
    poses: Vec<Transform>,
}

/// The platforms of the file (leg limits wide open: they only flag assemblies) with their
/// cases.
fn read_oracle() -> Vec<(StewartPlatform, Vec<Case>)> {
    let path = oracle_path();
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (write it with the example stewart_fk_oracle)",
            path.display()
        )
    });
    let mut out: Vec<(StewartPlatform, Vec<Case>)> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let at = || format!("{}:{}", path.display(), n + 1);
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let mut words = line.split_whitespace();
        let head = words.next().unwrap();
        let name = (head == "platform").then(|| words.next().unwrap().to_string());
        let numbers: Vec<f64> = words
            .map(|w| {
                w.parse()
                    .unwrap_or_else(|_| panic!("{}: bad number {w}", at()))
            })
            .collect();
        match head {
            "platform" => {
                let point =
                    |k: usize| Vector3::new(numbers[3 * k], numbers[3 * k + 1], numbers[3 * k + 2]);
                let platform = StewartPlatform::new(
                    name.unwrap(),
                    std::array::from_fn(point),
                    std::array::from_fn(|k| point(k + 6)),
                    [1e-3, 1e3],
                )
                .unwrap_or_else(|e| panic!("{}: {e}", at()));
                out.push((platform, Vec::new()));
            }
            "case" => {
                let lengths: [f64; 6] = numbers[..]
                    .try_into()
                    .unwrap_or_else(|_| panic!("{}", at()));
                out.last_mut().unwrap().1.push(Case {
                    lengths,
                    poses: Vec::new(),
                });
            }
            "pose" => {
                let [x, y, z, w, i, j, k]: [f64; 7] = numbers[..]
                    .try_into()
                    .unwrap_or_else(|_| panic!("{}", at()));
                let q = UnitQuaternion::from_quaternion(Quaternion::new(w, i, j, k));
                let cases = &mut out.last_mut().unwrap().1;
                cases.last_mut().unwrap().poses.push(Transform::from_parts(
                    Translation3::new(x, y, z),
                    q.to_rotation_matrix(),
                ));
            }
            other => panic!("{}: unknown line kind {other}", at()),
        }
    }
    out
}

fn contains(poses: &[Transform], pose: &Transform) -> bool {
    poses
        .iter()
        .any(|p| (p.to_homogeneous() - pose.to_homogeneous()).amax() <= SAME_POSE)
}

#[test]
fn assembly_solver_matches_the_stored_oracle() {
    let per_platform = match std::env::var("ARKAD_STEWART_ORACLE_CASES").ok().as_deref() {
        Some("all") => STORED_CASES,
        Some(v) => v
            .parse()
            .expect("ARKAD_STEWART_ORACLE_CASES: a count or `all`"),
        None => DEFAULT_CASES,
    };
    let stored = read_oracle();
    let names: Vec<&str> = stored.iter().map(|(p, _)| p.name()).collect();
    assert_eq!(names, ["stewart-6-6", "dietmaier-1998"]);
    // The stored built-in platform is today's.
    let builtin = robots::stewart("stewart-6-6").unwrap();
    assert_eq!(stored[0].0.base_points(), builtin.base_points());
    assert_eq!(stored[0].0.platform_points(), builtin.platform_points());
    let mut checked = 0;
    let mut failures = Vec::new();
    for (platform, cases) in &stored {
        let name = platform.name();
        let solver = StewartAssemblySolver::new(platform, &HomotopySettings::default()).unwrap();
        // Dietmaier's platform is general (40); the built-in one is special (28).
        let generic = if name == "dietmaier-1998" { 40 } else { 28 };
        assert_eq!(solver.start_solutions(), generic, "{name}");
        assert_eq!(cases.len(), STORED_CASES, "{name}: stored cases");
        for (k, case) in cases.iter().take(per_platform).enumerate() {
            let got = solver.solve(&case.lengths).unwrap();
            let poses: Vec<Transform> = got.assemblies.iter().map(|a| a.pose).collect();
            checked += 1;
            let missing = case.poses.iter().filter(|p| !contains(&poses, p)).count();
            let extra = poses.iter().filter(|p| !contains(&case.poses, p)).count();
            if missing + extra > 0 {
                failures.push(format!(
                    "{name} case {k} lengths {:?}: oracle {} real, solver {} ({missing} missing, {extra} extra; {} paths failed)",
                    case.lengths,
                    case.poses.len(),
                    poses.len(),
                    got.failed
                ));
            }
        }
    }
    for f in &failures {
        eprintln!("disagreement: {f}");
    }
    eprintln!(
        "{} of {checked} cases agree with the oracle",
        checked - failures.len()
    );
    // ≥ 99.9 % agreement: none in the default 50, at most 2 in the full 2000.
    assert!(
        failures.len() * 1000 <= checked,
        "{} of {checked} cases disagree",
        failures.len()
    );
}
