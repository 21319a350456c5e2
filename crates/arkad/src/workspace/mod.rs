//! Workspaces of serial arms: the reachable workspace (where the end effector can be) and the
//! dexterous workspace (where it can be with every orientation), sampled.
//!
//! Siciliano et al. 2009, §2.11; Craig 2005, §4.2. Both are estimated on a voxel grid:
//!
//! - [`reachable_workspace`] draws configurations uniformly inside the joint limits (seeded, so
//!   the result is reproducible), maps them through the direct kinematics, and marks the voxels
//!   the end effector visits. The volume is the number of marked voxels times their volume:
//!   boundary voxels count whole (an overestimate of order `area · h`), and voxels that no
//!   sample happened to hit count zero (an underestimate that vanishes as samples grow; the
//!   report gives the volume at half the samples to show how far it has settled).
//! - [`dexterous_workspace`] takes reachable voxel centres and asks the inverse kinematics for
//!   a set of orientations spread over SO(3) at each; the **dexterity** of a point is the
//!   fraction of orientations solved, and the dexterous workspace is the set of points with
//!   dexterity 1.
//!
//! Sampling runs in parallel with `rayon` (the default feature of that name; sequential without it), in fixed chunks with their own seeds, so the result
//! does not depend on the number of threads.

pub(crate) mod dexterous;
pub(crate) mod manipulability_map;
mod par;
pub(crate) mod reachable;

pub use dexterous::POSE_TOLERANCE;
pub use dexterous::{dexterous_workspace, orientation_set, DexterousSettings, DexterousWorkspace};
pub use manipulability_map::{
    manipulability_map, ManipulabilityMap, ManipulabilitySettings, NearSingular, ProjectedCell,
};
pub use reachable::{
    reachable_workspace, reachable_workspace_collision_free, ReachableSettings, ReachableWorkspace,
};

/// A regular grid of voxels over a box.
#[derive(Debug, Clone, PartialEq)]
pub struct VoxelGrid {
    /// The box `[[x_min, x_max], [y_min, y_max], [z_min, z_max]]`, m.
    pub bounds: [[f64; 2]; 3],
    /// Voxels per axis.
    pub cells: [usize; 3],
    /// Edge length of a voxel (the same on every axis), m.
    pub size: f64,
}

impl VoxelGrid {
    /// A grid of cubic voxels of edge `size` covering `bounds`.
    pub fn covering(bounds: [[f64; 2]; 3], size: f64) -> Self {
        // One more voxel than the range needs, so that the maximum lies strictly inside.
        let cells = bounds.map(|[lo, hi]| ((hi - lo) / size).floor() as usize + 1);
        let bounds = std::array::from_fn(|a| {
            let [lo, hi] = bounds[a];
            let pad = 0.5 * (cells[a] as f64 * size - (hi - lo));
            [lo - pad, hi + pad]
        });
        Self {
            bounds,
            cells,
            size,
        }
    }

    /// Number of voxels.
    pub fn len(&self) -> usize {
        self.cells.iter().product()
    }

    /// Whether the grid has no voxel (never, for a grid built by [`VoxelGrid::covering`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The index of the voxel holding `p`, if inside the box.
    pub fn index(&self, p: &nalgebra::Vector3<f64>) -> Option<usize> {
        let mut ijk = [0usize; 3];
        for a in 0..3 {
            let t = (p[a] - self.bounds[a][0]) / self.size;
            if !(t >= 0.0) || t >= self.cells[a] as f64 {
                return None;
            }
            ijk[a] = t as usize;
        }
        Some(ijk[0] + self.cells[0] * (ijk[1] + self.cells[1] * ijk[2]))
    }

    /// The centre of voxel `index`.
    pub fn centre(&self, index: usize) -> nalgebra::Vector3<f64> {
        let i = index % self.cells[0];
        let j = (index / self.cells[0]) % self.cells[1];
        let k = index / (self.cells[0] * self.cells[1]);
        nalgebra::Vector3::from_fn(|a, _| {
            self.bounds[a][0] + ([i, j, k][a] as f64 + 0.5) * self.size
        })
    }

    /// The volume of one voxel, m³.
    pub fn voxel_volume(&self) -> f64 {
        self.size.powi(3)
    }
}
