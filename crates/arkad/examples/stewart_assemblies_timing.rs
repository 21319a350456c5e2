//! Times [`StewartAssemblySolver::solve`] on the leg-length sets of the oracle file
//! (`tests/data/parallel/stewart_fk_oracle.txt`): per platform the median, 90th percentile
//! and worst ms per solve, and how many cases agree with the stored oracle (every real
//! assembly within 1e-9, as in `tests/it/parallel_assemblies.rs`). Run it in release, pinned:
//!
//! ```text
//! cargo build --release -p arkad --example stewart_assemblies_timing
//! taskset -c 1 target/release/examples/stewart_assemblies_timing tests/data/parallel/stewart_fk_oracle.txt [CASES]
//! ```

use std::time::Instant;

use arkad::parallel::{HomotopySettings, StewartAssemblySolver, StewartPlatform};
use arkad::spatial::Transform;
use nalgebra::{Quaternion, Translation3, UnitQuaternion, Vector3};

type Cases = Vec<([f64; 6], Vec<Transform>)>;

fn read(path: &str) -> Result<Vec<(StewartPlatform, Cases)>, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path)?;
    let mut out: Vec<(StewartPlatform, Cases)> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let mut words = line.split_whitespace();
        let head = words.next().unwrap_or_default();
        let name = if head == "platform" {
            words.next().unwrap_or_default()
        } else {
            ""
        };
        let v: Vec<f64> = words
            .map(|w| {
                w.parse()
                    .map_err(|_| format!("{path}:{}: bad number {w}", n + 1))
            })
            .collect::<Result<_, _>>()?;
        let at = || format!("{path}:{}: wrong count of numbers", n + 1);
        match head {
            "platform" if v.len() == 36 => {
                let point = |k: usize| Vector3::new(v[3 * k], v[3 * k + 1], v[3 * k + 2]);
                let platform = StewartPlatform::new(
                    name,
                    std::array::from_fn(point),
                    std::array::from_fn(|k| point(k + 6)),
                    [1e-3, 1e3],
                )?;
                out.push((platform, Vec::new()));
            }
            "case" if v.len() == 6 => {
                let lengths = v[..].try_into().map_err(|_| at())?;
                out.last_mut().ok_or_else(at)?.1.push((lengths, Vec::new()));
            }
            "pose" if v.len() == 7 => {
                let q = UnitQuaternion::from_quaternion(Quaternion::new(v[3], v[4], v[5], v[6]));
                let pose = Transform::from_parts(
                    Translation3::new(v[0], v[1], v[2]),
                    q.to_rotation_matrix(),
                );
                let case = out.last_mut().and_then(|p| p.1.last_mut()).ok_or_else(at)?;
                case.1.push(pose);
            }
            _ => return Err(at().into()),
        }
    }
    Ok(out)
}

fn same(a: &[Transform], b: &[Transform]) -> bool {
    let within = |p: &Transform, list: &[Transform]| {
        list.iter()
            .any(|q| (p.to_homogeneous() - q.to_homogeneous()).amax() <= 1e-9)
    };
    a.iter().all(|p| within(p, b)) && b.iter().all(|p| within(p, a))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: stewart_assemblies_timing ORACLE_FILE [CASES]")?;
    let limit: usize = args.next().map_or(Ok(usize::MAX), |s| s.parse())?;
    for (platform, cases) in read(&path)? {
        let solver = StewartAssemblySolver::new(&platform, &HomotopySettings::default())?;
        let mut ms = Vec::new();
        let mut agree = 0;
        for (lengths, poses) in cases.iter().take(limit) {
            let start = Instant::now();
            let got = solver.solve(lengths)?;
            ms.push(start.elapsed().as_secs_f64() * 1e3);
            let found: Vec<Transform> = got.assemblies.iter().map(|a| a.pose).collect();
            agree += usize::from(same(&found, poses));
        }
        ms.sort_by(f64::total_cmp);
        let at = |q: f64| ms[((ms.len() - 1) as f64 * q).round() as usize];
        println!(
            "{}: {} paths, {} cases, {agree} agree; ms per solve: median {:.3}, p90 {:.3}, max {:.3}",
            platform.name(),
            solver.start_solutions(),
            ms.len(),
            at(0.5),
            at(0.9),
            at(1.0)
        );
    }
    Ok(())
}
