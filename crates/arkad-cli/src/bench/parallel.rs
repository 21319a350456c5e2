//! `arkad bench stewart-6-6|stewart-6-3|delta`: ns per call of the parallel-robot algorithms.
//!
//! The method of `bench/mod.rs`: a seeded pool of 1,000 random inputs, a warm-up, then `reps`
//! timed loops; the median loop's time per call. Stewart poses are drawn within ±2 cm and ±3°
//! of the home pose and kept when their legs are within the limits; Newton starts from the
//! true pose moved by ~3 mm and ~1°, as in a control loop. The all-solutions methods run
//! `max(1, iters/10_000)` calls per loop (the general continuation of a 6-6 platform, the
//! slow oracle, `max(1, iters/100_000)`).

use std::hint::black_box;

use arkad::parallel::robots::{self, ParallelRobot};
use arkad::parallel::{
    delta_fk, delta_ik, delta_jacobian, pose_from_xyz_rpy, pose_to_xyz_rpy, stewart_fk_all,
    stewart_fk_newton, stewart_ik, stewart_jacobian, AllSolutionsSettings, NewtonFkSettings,
    StewartAssemblySolver,
};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};

use crate::CliError;

const POOL: usize = 1000;

fn time<T>(iters: usize, reps: usize, pool: &[T], f: impl FnMut(&T)) -> f64 {
    super::median_ns(10_000, iters, reps, pool, f)
}

/// Times the algorithms of the built-in parallel robot `name` (`arkad bench` and the timing
/// section of `arkad report`): `(key, what, median ns per call)`.
pub fn measure(
    name: &str,
    iters: usize,
    reps: usize,
) -> Result<Vec<(&'static str, &'static str, f64)>, CliError> {
    if iters == 0 {
        return Err(CliError::Input("--iters must be at least 1".into()));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut results: Vec<(&str, &str, f64)> = Vec::new();
    match robots::builtin(name)? {
        ParallelRobot::Stewart(platform) => {
            let home = pose_to_xyz_rpy(platform.home());
            let mut poses = Vec::new();
            while poses.len() < POOL {
                let mut p = home;
                for (k, v) in p.iter_mut().enumerate() {
                    let r = if k < 3 { 0.02 } else { 3f64.to_radians() };
                    *v += rng.random_range(-r..r);
                }
                let pose = pose_from_xyz_rpy(p);
                let ik = stewart_ik(&platform, &pose)?;
                if platform.length_violation(&ik.lengths).is_none() {
                    let mut g = p;
                    for (k, v) in g.iter_mut().enumerate() {
                        let r = if k < 3 { 0.003 } else { 1f64.to_radians() };
                        *v += rng.random_range(-r..r);
                    }
                    poses.push((pose, ik.lengths, pose_from_xyz_rpy(g)));
                }
            }
            let settings = NewtonFkSettings::default();
            results.push((
                "stewart_ik",
                "inverse kinematics, leg vectors and lengths",
                time(iters, reps, &poses, |(pose, _, _)| {
                    black_box(stewart_ik(&platform, pose).expect("valid pose"));
                }),
            ));
            results.push((
                "stewart_jacobian",
                "6×6 Jacobian",
                time(iters, reps, &poses, |(pose, _, _)| {
                    black_box(stewart_jacobian(&platform, pose).expect("valid pose"));
                }),
            ));
            results.push((
                "stewart_fk_newton",
                "Newton direct kinematics from a guess 3 mm / 1° away",
                time(iters, reps, &poses, |(_, l, guess)| {
                    black_box(stewart_fk_newton(&platform, l, guess, &settings).expect("valid"));
                }),
            ));
            let all_settings = AllSolutionsSettings::default();
            if platform.shared_platform_points().is_some() {
                results.push((
                    "stewart_fk_all",
                    "all assemblies, elimination (6-3, degree 16)",
                    time((iters / 10_000).max(1), reps, &poses[..10], |(_, l, _)| {
                        black_box(stewart_fk_all(&platform, l, &all_settings).expect("valid"));
                    }),
                ));
            } else {
                // The general continuation (the oracle): its generic start system is built
                // by the first call, kept out of the timing.
                stewart_fk_all(&platform, &poses[0].1, &all_settings)?;
                results.push((
                    "stewart_fk_all",
                    "all assemblies, general continuation (40 paths, all parameters)",
                    time((iters / 100_000).max(1), reps, &poses[..10], |(_, l, _)| {
                        black_box(stewart_fk_all(&platform, l, &all_settings).expect("valid"));
                    }),
                ));
                // The start system of this geometry is solved once, outside the timing.
                let solver = StewartAssemblySolver::new(&platform, &all_settings.homotopy)?;
                results.push((
                    "stewart_fk_assemblies",
                    "all assemblies, StewartAssemblySolver (40 paths in the leg lengths)",
                    time((iters / 10_000).max(1), reps, &poses[..10], |(_, l, _)| {
                        black_box(solver.solve(l).expect("valid"));
                    }),
                ));
            }
        }
        ParallelRobot::Delta(robot) => {
            let home = *robot.home();
            let mut cases = Vec::new();
            while cases.len() < POOL {
                let p = home
                    + Vector3::new(
                        rng.random_range(-0.3..0.3),
                        rng.random_range(-0.3..0.3),
                        rng.random_range(-0.2..0.2),
                    );
                let ik = delta_ik(&robot, &p)?;
                if ik.reachable() {
                    cases.push((p, ik.angles));
                }
            }
            results.push((
                "delta_ik",
                "inverse kinematics, three arms",
                time(iters, reps, &cases, |(p, _)| {
                    black_box(delta_ik(&robot, p).expect("valid"));
                }),
            ));
            results.push((
                "delta_fk",
                "direct kinematics, three spheres",
                time(iters, reps, &cases, |(_, a)| {
                    black_box(delta_fk(&robot, a).expect("valid"));
                }),
            ));
            results.push((
                "delta_jacobian",
                "3×3 Jacobian and singularity distances",
                time(iters, reps, &cases, |(p, a)| {
                    black_box(delta_jacobian(&robot, a, p).expect("valid"));
                }),
            ));
        }
    }
    Ok(results)
}
