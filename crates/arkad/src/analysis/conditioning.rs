//! Checks and maps over a parallel robot's workspace: the conditioning of every reachable cell
//! of a sampled workspace, and a seeded inverse/direct kinematics round trip.
//!
//! - Stewart platform: the inverse condition number `σ_min/σ_max` of the homogeneous Jacobian
//!   ([`stewart_singularity`]; Merlet, *Parallel Robots*, 2006, §6.3, on conditioning indices),
//!   and the round trip IK → Newton direct kinematics from a guess 3 mm and 1° off.
//! - Delta robot: `min(parallel, serial distance)` of [`delta_jacobian`] (0 at either kind of
//!   singularity; Gosselin & Angeles 1990), and the round trip IK → closed-form direct
//!   kinematics.
//!
//! Samples are drawn from a seeded generator, so the results are reproducible.

use nalgebra::{Rotation3, Translation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::Result;
use crate::parallel::delta_fk;
use crate::parallel::delta_ik;
use crate::parallel::delta_jacobian;
use crate::parallel::stewart_ik;
use crate::parallel::stewart_singularity;
use crate::parallel::DeltaRobot;
use crate::parallel::Workspace;
use crate::parallel::{pose_from_xyz_rpy, pose_to_xyz_rpy, StewartPlatform};
use crate::parallel::{stewart_fk_newton, NewtonFkSettings};
use crate::spatial::Transform;

/// The conditioning of each cell of `w` (index `ix + n·(iy + n·iz)`), NaN where unreachable:
/// the Stewart platform at orientation `orientation`. `progress` gets the cells done.
pub fn stewart_conditioning(
    platform: &StewartPlatform,
    orientation: &Rotation3<f64>,
    w: &Workspace,
    progress: &dyn Fn(usize),
) -> Result<Vec<f64>> {
    cells(w, progress, |p| {
        let pose = Transform::from_parts(Translation3::from(*p), *orientation);
        Ok(stewart_singularity(platform, &pose)?.inverse_condition)
    })
}

/// The conditioning of each cell of a delta workspace `w`, NaN where unreachable.
pub fn delta_conditioning(
    robot: &DeltaRobot,
    w: &Workspace,
    progress: &dyn Fn(usize),
) -> Result<Vec<f64>> {
    cells(w, progress, |p| {
        let ik = delta_ik(robot, p)?;
        let j = delta_jacobian(robot, &ik.angles, p)?;
        Ok(j.parallel_distance.min(j.serial_distance))
    })
}

fn cells(
    w: &Workspace,
    progress: &dyn Fn(usize),
    mut f: impl FnMut(&Vector3<f64>) -> Result<f64>,
) -> Result<Vec<f64>> {
    let n = w.resolution;
    let mut out = vec![f64::NAN; n * n * n];
    for iz in 0..n {
        for iy in 0..n {
            for ix in 0..n {
                if w.is_reachable(ix, iy, iz) {
                    out[ix + n * (iy + n * iz)] = f(&w.point(ix, iy, iz))?;
                }
            }
        }
        progress((iz + 1) * n * n);
    }
    Ok(out)
}

/// The outcome of a round trip over seeded samples.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct RoundTrip {
    /// Samples tried (inside the limits).
    pub samples: usize,
    /// Direct kinematics found the pose (converged, or assembled).
    pub recovered: usize,
    /// Largest position error of the recovered ones, m.
    pub max_position_error: f64,
    /// Largest orientation error, rad (0 for the delta, whose platform only translates).
    pub max_rotation_error: f64,
    /// Most Newton iterations (0 for the delta's closed form).
    pub max_iterations: usize,
}

/// `count` poses within ±2 cm and ±3° of the home pose with the legs inside their limits:
/// leg lengths by IK, then Newton's direct kinematics from the pose moved by up to 3 mm and 1°.
pub fn stewart_round_trip(
    platform: &StewartPlatform,
    count: usize,
    seed: u64,
) -> Result<RoundTrip> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let home = pose_to_xyz_rpy(platform.home());
    let settings = NewtonFkSettings::default();
    let mut out = RoundTrip {
        samples: 0,
        recovered: 0,
        max_position_error: 0.0,
        max_rotation_error: 0.0,
        max_iterations: 0,
    };
    let mut tries = 0;
    while out.samples < count && tries < 100 * count.max(1) {
        tries += 1;
        let jitter = |rng: &mut ChaCha8Rng, v: [f64; 6], dp: f64, da: f64| {
            let mut v = v;
            for (k, x) in v.iter_mut().enumerate() {
                let r = if k < 3 { dp } else { da.to_radians() };
                *x += rng.random_range(-r..r);
            }
            v
        };
        let p = jitter(&mut rng, home, 0.02, 3.0);
        let pose = pose_from_xyz_rpy(p);
        let ik = stewart_ik(platform, &pose)?;
        if platform.length_violation(&ik.lengths).is_some() {
            continue;
        }
        out.samples += 1;
        let guess = pose_from_xyz_rpy(jitter(&mut rng, p, 0.003, 1.0));
        let fk = stewart_fk_newton(platform, &ik.lengths, &guess, &settings)?;
        if fk.converged() {
            out.recovered += 1;
            out.max_iterations = out.max_iterations.max(fk.iterations);
            out.max_position_error = out
                .max_position_error
                .max((fk.pose.translation.vector - pose.translation.vector).norm());
            out.max_rotation_error = out
                .max_rotation_error
                .max(fk.pose.rotation.angle_to(&pose.rotation));
        }
    }
    Ok(out)
}

/// `count` positions within ±0.3 m (x, y) and ±0.2 m (z) of the home position that the arms
/// reach within their range: actuator angles by IK, then the closed-form direct kinematics.
pub fn delta_round_trip(robot: &DeltaRobot, count: usize, seed: u64) -> Result<RoundTrip> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let home = *robot.home();
    let mut out = RoundTrip {
        samples: 0,
        recovered: 0,
        max_position_error: 0.0,
        max_rotation_error: 0.0,
        max_iterations: 0,
    };
    let mut tries = 0;
    while out.samples < count && tries < 100 * count.max(1) {
        tries += 1;
        let p = home
            + Vector3::new(
                rng.random_range(-0.3..0.3),
                rng.random_range(-0.3..0.3),
                rng.random_range(-0.2..0.2),
            );
        let ik = delta_ik(robot, &p)?;
        if !ik.reachable() {
            continue;
        }
        out.samples += 1;
        let fk = delta_fk(robot, &ik.angles)?;
        if fk.assembled() {
            out.recovered += 1;
            out.max_position_error = out.max_position_error.max((fk.position - p).norm());
        }
    }
    Ok(out)
}
