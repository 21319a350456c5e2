//! The reachable workspace by sampling the joint space (see the module docs of
//! [`crate::workspace`]).

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::VoxelGrid;
use crate::batch::BatchData;
use crate::collision::CollisionChecker;
use crate::error::{Error, Result};
use crate::model::Model;

/// Configurations drawn per parallel chunk (each chunk has its own seed).
pub(crate) const CHUNK: usize = 4096;

/// The generator of chunk `c`: its own stream, so results do not depend on the thread count.
pub(crate) fn chunk_rng(seed: u64, c: usize) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed ^ (c as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15))
}

/// The `count` configurations of chunk `c` (row-major, `count × nq`), drawn from its own
/// stream ([`chunk_rng`]).
pub(crate) fn sample_chunk(model: &Model, seed: u64, c: usize, count: usize) -> Result<Vec<f64>> {
    let mut rng = chunk_rng(seed, c);
    let nq = model.nq();
    let mut qs = vec![0.0; count * nq];
    for q in qs.chunks_exact_mut(nq.max(1)) {
        model.sample_configuration(&mut rng, q)?;
    }
    Ok(qs)
}

/// Settings of [`reachable_workspace`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachableSettings {
    /// Configurations to draw (default 200 000).
    pub samples: usize,
    /// Voxels along the longest side of the bounding box (default 40).
    pub resolution: usize,
    /// Seed of the sampler.
    pub seed: u64,
}

impl Default for ReachableSettings {
    fn default() -> Self {
        Self {
            samples: 200_000,
            resolution: 40,
            seed: 1,
        }
    }
}

/// A sampled reachable workspace.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ReachableWorkspace {
    /// The voxel grid over the bounding box of the sampled end-effector positions.
    pub grid: VoxelGrid,
    /// How many samples fell in each voxel.
    pub hits: Vec<u32>,
    /// Voxels hit at least once.
    pub occupied: usize,
    /// Estimated volume, m³: occupied voxels × voxel volume.
    pub volume: f64,
    /// The same estimate from the first half of the samples, m³ (close to `volume` once the
    /// sampling has settled).
    pub volume_half: f64,
    /// The farthest sampled end-effector position from the base origin, m.
    pub max_reach: f64,
    /// Samples used: those drawn, less the colliding ones dropped.
    pub samples: usize,
    /// Colliding samples dropped by [`reachable_workspace_collision_free`] (0 otherwise).
    pub dropped: usize,
}

impl ReachableWorkspace {
    /// Whether the voxel holding `p` was reached.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        self.grid.index(p).is_some_and(|i| self.hits[i] > 0)
    }

    /// The occupied voxels of the slab `|coordinate axis − at| ≤ h/2` (axis 0 x, 1 y, 2 z), as
    /// the centres' two other coordinates: a cross-section.
    pub fn cross_section(&self, axis: usize, at: f64) -> Vec<[f64; 2]> {
        let (u, v) = match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        (0..self.grid.len())
            .filter(|&i| self.hits[i] > 0)
            .map(|i| self.grid.centre(i))
            .filter(|c| (c[axis] - at).abs() <= 0.5 * self.grid.size)
            .map(|c| [c[u], c[v]])
            .collect()
    }
}

/// Samples the reachable workspace of the end effector's origin. `progress` is called with
/// the number of samples done so far (from worker threads).
///
/// Errors: `samples < 2` or `resolution` outside 2..=400.
///
/// ```
/// use arkad::model::robots::builtin;
/// use arkad::workspace::{reachable_workspace, ReachableSettings};
///
/// let arm = builtin("planar2r").unwrap();
/// let s = ReachableSettings { samples: 20_000, ..Default::default() };
/// let w = reachable_workspace(&arm, &s, &|_| ()).unwrap();
/// assert!(w.max_reach <= 2.0 + 1e-9 && w.occupied > 0);
/// ```
pub fn reachable_workspace(
    model: &Model,
    settings: &ReachableSettings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<ReachableWorkspace> {
    sample_workspace(model, settings, None, progress)
}

/// [`reachable_workspace`] of the collision-free configurations only: each drawn sample that
/// `checker` finds in collision (self-collision, or with the scene's obstacles) is dropped and
/// counted in [`ReachableWorkspace::dropped`]. The same samples are drawn as without the
/// check, so the kept ones are a subset of [`reachable_workspace`]'s. Errors: those of
/// [`reachable_workspace`], and a checker built for a model with other joints.
pub fn reachable_workspace_collision_free(
    model: &Model,
    checker: &CollisionChecker,
    settings: &ReachableSettings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<ReachableWorkspace> {
    let theirs = checker.model();
    if theirs.nq() != model.nq() || theirs.dof_names() != model.dof_names() {
        return Err(Error::invalid(
            "collision checker",
            format!(
                "built for '{}' ({} joints), not for '{}' ({} joints)",
                theirs.name(),
                theirs.nq(),
                model.name(),
                model.nq()
            ),
        ));
    }
    sample_workspace(model, settings, Some(checker), progress)
}

/// The sampling of both: every chunk draws its configurations, drops the colliding ones when
/// there is a checker, and maps the rest through the direct kinematics.
fn sample_workspace(
    model: &Model,
    settings: &ReachableSettings,
    checker: Option<&CollisionChecker>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<ReachableWorkspace> {
    if settings.samples < 2 {
        return Err(Error::invalid(
            "samples",
            format!("{} (need at least 2)", settings.samples),
        ));
    }
    if !(2..=400).contains(&settings.resolution) {
        return Err(Error::invalid(
            "resolution",
            format!(
                "{} (expected 2 to 400 voxels along the longest side)",
                settings.resolution
            ),
        ));
    }
    let chunks = settings.samples.div_ceil(CHUNK);
    let done = AtomicUsize::new(0);
    let points: Vec<Vec<Vector3<f64>>> =
        super::par::map_indices(chunks, |c| -> Result<Vec<Vector3<f64>>> {
            let count = CHUNK.min(settings.samples - c * CHUNK);
            let qs = sample_chunk(model, settings.seed, c, count)?;
            // The end-effector poses of the chunk at once, in SIMD lanes (`crate::batch`).
            let mut poses = vec![0.0; 16 * count];
            crate::batch::fk(model, &mut BatchData::new(model), &qs, &mut poses)?;
            let mut collision = checker.map(CollisionChecker::data);
            let mut out = Vec::with_capacity(count);
            for (q, p) in qs
                .chunks_exact(model.nq().max(1))
                .zip(poses.chunks_exact(16))
            {
                if let (Some(c), Some(d)) = (checker, collision.as_mut()) {
                    if c.in_collision(d, q)? {
                        continue;
                    }
                }
                out.push(Vector3::new(p[3], p[7], p[11]));
            }
            progress(done.fetch_add(count, Ordering::Relaxed) + count);
            Ok(out)
        })
        .into_iter()
        .collect::<Result<_>>()?;
    let all: Vec<Vector3<f64>> = points.into_iter().flatten().collect();
    if all.is_empty() {
        return Err(Error::invalid(
            "samples",
            format!(
                "all {} configurations drawn collide: no collision-free sample",
                settings.samples
            ),
        ));
    }
    let mut bounds = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
    for p in &all {
        for a in 0..3 {
            bounds[a][0] = bounds[a][0].min(p[a]);
            bounds[a][1] = bounds[a][1].max(p[a]);
        }
    }
    let longest = bounds.iter().map(|[a, b]| b - a).fold(0.0, f64::max);
    let size = if longest > 0.0 {
        longest / settings.resolution as f64
    } else {
        1e-3
    };
    let grid = VoxelGrid::covering(bounds, size);
    let mut hits = vec![0u32; grid.len()];
    let half = all.len() / 2;
    let mut occupied_half = 0;
    for (k, p) in all.iter().enumerate() {
        if k == half {
            occupied_half = hits.iter().filter(|&&h| h > 0).count();
        }
        if let Some(i) = grid.index(p) {
            hits[i] = hits[i].saturating_add(1);
        }
    }
    let occupied = hits.iter().filter(|&&h| h > 0).count();
    Ok(ReachableWorkspace {
        volume: occupied as f64 * grid.voxel_volume(),
        volume_half: occupied_half as f64 * grid.voxel_volume(),
        max_reach: all.iter().map(|p| p.norm()).fold(0.0, f64::max),
        grid,
        hits,
        occupied,
        samples: all.len(),
        dropped: settings.samples - all.len(),
    })
}
