//! The sampled workspace with the manipulability of every sample, and the near-singular
//! configurations met on the way.
//!
//! The configurations are the ones [`super::reachable_workspace`] draws for the same seed and
//! count (same chunks, same streams), so the two describe one sample set. At each, the
//! end-effector Jacobian's task rows ([`TaskSpace::from_structure`]) give Yoshikawa's measure
//! `w = σ1⋯σm` and the isotropy `σ_min/σ_max` (Yoshikawa 1985; Siciliano et al. 2009, §3.9).
//! Random samples almost never land exactly on a singularity, so the samples whose isotropy is
//! below [`ManipulabilitySettings::singular_isotropy`] are kept as *near-singular* and
//! classified by [`analyze_singularity`] with that isotropy as its relative rank tolerance:
//! the rank it reports is the rank at that tolerance, and the lost directions are the ones
//! the arm nearly loses there (Siciliano §3.3).

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::Vector3;

use super::reachable::{sample_chunk, CHUNK};
use crate::batch::BatchData;
use crate::error::{Error, Result};
use crate::kinematics::{
    analyze_singularity, isotropy, manipulability, ReferenceFrame, SingularityReport,
    SingularitySettings, TaskSpace,
};
use crate::model::Model;

/// Settings of [`manipulability_map`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManipulabilitySettings {
    /// Configurations to draw, uniformly inside the joint limits (default 50 000).
    pub samples: usize,
    /// Seed of the sampler (default 1, as [`super::ReachableSettings`]).
    pub seed: u64,
    /// Samples with `σ_min/σ_max` below this are near-singular (default 1e-3).
    pub singular_isotropy: f64,
    /// How many near-singular samples are analysed, the least isotropic first (default 12).
    pub max_singular: usize,
}

impl Default for ManipulabilitySettings {
    fn default() -> Self {
        Self {
            samples: 50_000,
            seed: 1,
            singular_isotropy: 1e-3,
            max_singular: 12,
        }
    }
}

impl ManipulabilitySettings {
    /// Checks `samples ≥ 2` and the isotropy threshold in `(0, 1)`.
    pub fn validate(&self) -> Result<()> {
        if self.samples < 2 {
            return Err(Error::invalid(
                "samples",
                format!("{} (need at least 2)", self.samples),
            ));
        }
        if !(self.singular_isotropy > 0.0 && self.singular_isotropy < 1.0) {
            return Err(Error::invalid(
                "singular isotropy",
                format!("{} is not in (0, 1)", self.singular_isotropy),
            ));
        }
        Ok(())
    }
}

/// A near-singular sample and its analysis.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct NearSingular {
    /// The configuration.
    pub q: Vec<f64>,
    /// The end-effector position there, m.
    pub position: Vector3<f64>,
    /// `σ_min/σ_max` of the task Jacobian.
    pub isotropy: f64,
    /// [`analyze_singularity`] with the relative rank tolerance
    /// [`ManipulabilitySettings::singular_isotropy`].
    pub report: SingularityReport,
}

/// The samples and their conditioning.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct ManipulabilityMap {
    /// The task rows of the measure.
    pub task: TaskSpace,
    /// End-effector position of each sample, m.
    pub positions: Vec<Vector3<f64>>,
    /// Yoshikawa's measure of each sample.
    pub manipulability: Vec<f64>,
    /// `σ_min/σ_max` of each sample.
    pub isotropy: Vec<f64>,
    /// How many samples were near-singular.
    pub near_singular_count: usize,
    /// The least isotropic of them (at most [`ManipulabilitySettings::max_singular`]), sorted
    /// by isotropy, ascending.
    pub near_singular: Vec<NearSingular>,
}

/// One cell of a projection of the map on a coordinate plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectedCell {
    /// Centre of the cell in the plane's two coordinates, m.
    pub centre: [f64; 2],
    /// The largest measure of the samples projected into the cell.
    pub max_manipulability: f64,
}

impl ManipulabilityMap {
    /// The largest measure of any sample.
    pub fn max_manipulability(&self) -> f64 {
        self.manipulability.iter().copied().fold(0.0, f64::max)
    }

    /// The mean measure of the samples.
    pub fn mean_manipulability(&self) -> f64 {
        self.manipulability.iter().sum::<f64>() / self.manipulability.len().max(1) as f64
    }

    /// The bounding box of the sampled positions, `[[x_min, x_max], …]`, m.
    pub fn bounds(&self) -> [[f64; 2]; 3] {
        let mut b = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
        for p in &self.positions {
            for a in 0..3 {
                b[a][0] = b[a][0].min(p[a]);
                b[a][1] = b[a][1].max(p[a]);
            }
        }
        b
    }

    /// The samples projected along coordinate axis `normal` (0 x, 1 y, 2 z) onto a square grid
    /// of cells of edge `cell` over the plane of the two other axes (in increasing order):
    /// every cell holding a sample, with the largest measure in it, in row-major cell order.
    pub fn projection(&self, normal: usize, cell: f64) -> Vec<ProjectedCell> {
        let (u, v) = match normal {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        let b = self.bounds();
        let cell = cell.max(1e-9);
        let cells = |a: usize| ((b[a][1] - b[a][0]) / cell).floor() as usize + 1;
        let (nu, nv) = (cells(u), cells(v));
        let mut best = vec![f64::NEG_INFINITY; nu * nv];
        for (p, &w) in self.positions.iter().zip(&self.manipulability) {
            let i = (((p[u] - b[u][0]) / cell) as usize).min(nu - 1);
            let j = (((p[v] - b[v][0]) / cell) as usize).min(nv - 1);
            best[i + nu * j] = best[i + nu * j].max(w);
        }
        best.iter()
            .enumerate()
            .filter(|(_, w)| w.is_finite())
            .map(|(k, &w)| ProjectedCell {
                centre: [
                    b[u][0] + ((k % nu) as f64 + 0.5) * cell,
                    b[v][0] + ((k / nu) as f64 + 0.5) * cell,
                ],
                max_manipulability: w,
            })
            .collect()
    }
}

/// Samples the joint space and evaluates the manipulability at each sample (module docs).
/// `progress` is called with the number of samples done so far (from worker threads).
///
/// ```
/// use arkad::model::robots::builtin;
/// use arkad::workspace::{manipulability_map, ManipulabilitySettings};
///
/// let arm = builtin("planar2r").unwrap();
/// let s = ManipulabilitySettings { samples: 5_000, ..Default::default() };
/// let m = manipulability_map(&arm, &s, &|_| ()).unwrap();
/// // w = a1·a2·|sin q2| ≤ 1 for the unit-link planar 2R arm.
/// assert!(m.max_manipulability() <= 1.0 + 1e-12 && m.max_manipulability() > 0.99);
/// ```
pub fn manipulability_map(
    model: &Model,
    settings: &ManipulabilitySettings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<ManipulabilityMap> {
    settings.validate()?;
    let task = TaskSpace::from_structure(model);
    let chunks = settings.samples.div_ceil(CHUNK);
    let done = AtomicUsize::new(0);
    type Chunk = Vec<(Vec<f64>, Vector3<f64>, f64, f64)>;
    let parts: Vec<Chunk> = super::par::map_indices(chunks, |c| -> Result<Chunk> {
        let count = CHUNK.min(settings.samples - c * CHUNK);
        let qs = sample_chunk(model, settings.seed, c, count)?;
        // Poses and Jacobians of the chunk at once, in SIMD lanes (`crate::batch`); the SVDs
        // one by one.
        let nq = model.nq();
        let mut batch = BatchData::new(model);
        let (mut poses, mut jacobians) = (vec![0.0; 16 * count], vec![0.0; 6 * nq * count]);
        crate::batch::fk(model, &mut batch, &qs, &mut poses)?;
        let aligned = ReferenceFrame::LocalWorldAligned;
        crate::batch::jacobian(model, &mut batch, &qs, aligned, &mut jacobians)?;
        let mut data = model.data();
        let mut out = Vec::with_capacity(count);
        for k in 0..count {
            let j = &jacobians[6 * nq * k..6 * nq * (k + 1)];
            let ee = &mut data.jacobian.ee;
            for (e, x) in ee.iter_mut().enumerate() {
                // Column-major storage: entry e is (e % 6, e / 6).
                *x = j[(e % 6) * nq + e / 6];
            }
            data.jacobian.svd.compute(&data.jacobian.ee, task)?;
            let svd = &data.jacobian.svd;
            let p = &poses[16 * k..16 * (k + 1)];
            let position = Vector3::new(p[3], p[7], p[11]);
            let q = qs[nq * k..nq * (k + 1)].to_vec();
            out.push((q, position, manipulability(svd), isotropy(svd)));
        }
        progress(done.fetch_add(count, Ordering::Relaxed) + count);
        Ok(out)
    })
    .into_iter()
    .collect::<Result<_>>()?;
    let all: Chunk = parts.into_iter().flatten().collect();
    let mut low: Vec<usize> = (0..all.len())
        .filter(|&i| all[i].3 < settings.singular_isotropy)
        .collect();
    let near_singular_count = low.len();
    low.sort_by(|&a, &b| all[a].3.total_cmp(&all[b].3).then(a.cmp(&b)));
    low.truncate(settings.max_singular);
    let analysis = SingularitySettings {
        task: Some(task),
        rank_tolerance: settings.singular_isotropy,
    };
    let mut data = model.data();
    let near_singular = low
        .iter()
        .map(|&i| {
            let (q, p, _, iso) = &all[i];
            Ok(NearSingular {
                q: q.clone(),
                position: *p,
                isotropy: *iso,
                report: analyze_singularity(model, &mut data, q, &analysis)?,
            })
        })
        .collect::<Result<_>>()?;
    Ok(ManipulabilityMap {
        task,
        positions: all.iter().map(|s| s.1).collect(),
        manipulability: all.iter().map(|s| s.2).collect(),
        isotropy: all.iter().map(|s| s.3).collect(),
        near_singular_count,
        near_singular,
    })
}
