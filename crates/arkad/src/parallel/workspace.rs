//! Workspaces sampled on a regular grid: which points a parallel robot's platform reaches, and
//! the volume they fill.
//!
//! The box `bounds` is divided into `n × n × n` cells and each cell's centre is tested; the
//! volume is the number of reachable centres times the cell volume (the midpoint rule, whose
//! error for a region with a smooth boundary falls like `1/n`; Merlet, *Parallel Robots*, 2006,
//! §7.2, on discretisation methods for workspaces).

use nalgebra::Vector3;

use crate::error::{Error, Result};

/// Settings of the workspace samplers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceSettings {
    /// Cells per axis (default 40, so 64 000 samples).
    pub resolution: usize,
    /// The box `[[x_min, x_max], [y_min, y_max], [z_min, z_max]]`, m; `None` (default) uses a
    /// box that encloses the workspace, derived from the robot's dimensions.
    pub bounds: Option<[[f64; 2]; 3]>,
}

impl Default for WorkspaceSettings {
    fn default() -> Self {
        Self {
            resolution: 40,
            bounds: None,
        }
    }
}

/// Finest allowed grid (cells per axis).
pub const MAX_RESOLUTION: usize = 400;

impl WorkspaceSettings {
    /// Checks the resolution (2 ≤ n ≤ [`MAX_RESOLUTION`]) and the box.
    pub fn validate(&self) -> Result<()> {
        if !(2..=MAX_RESOLUTION).contains(&self.resolution) {
            return Err(Error::invalid(
                "resolution",
                format!(
                    "expected 2 to {MAX_RESOLUTION} cells per axis, got {}",
                    self.resolution
                ),
            ));
        }
        if let Some(b) = self.bounds {
            if b.iter()
                .any(|[lo, hi]| !(lo.is_finite() && hi.is_finite() && lo < hi))
            {
                return Err(Error::invalid("bounds", "each axis needs finite min < max"));
            }
        }
        Ok(())
    }
}

/// A sampled workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    /// The sampled box, m.
    pub bounds: [[f64; 2]; 3],
    /// Cells per axis.
    pub resolution: usize,
    /// Whether each cell centre is reachable, index `ix + n·(iy + n·iz)`.
    pub reachable: Vec<bool>,
    /// Number of reachable cells.
    pub reachable_cells: usize,
    /// Estimated volume, m³.
    pub volume: f64,
}

impl Workspace {
    /// Samples `f` at every cell centre of `bounds`.
    pub(crate) fn sample(
        bounds: [[f64; 2]; 3],
        resolution: usize,
        mut f: impl FnMut(&Vector3<f64>) -> bool,
    ) -> Self {
        let n = resolution;
        let mut reachable = vec![false; n * n * n];
        let mut count = 0;
        let mut w = Self {
            bounds,
            resolution: n,
            reachable: Vec::new(),
            reachable_cells: 0,
            volume: 0.0,
        };
        for iz in 0..n {
            for iy in 0..n {
                for ix in 0..n {
                    let ok = f(&w.point(ix, iy, iz));
                    reachable[ix + n * (iy + n * iz)] = ok;
                    count += ok as usize;
                }
            }
        }
        w.reachable = reachable;
        w.reachable_cells = count;
        w.volume = count as f64 * w.cell_volume();
        w
    }

    /// The edge lengths of a cell, m.
    pub fn cell_size(&self) -> [f64; 3] {
        self.bounds
            .map(|[lo, hi]| (hi - lo) / self.resolution as f64)
    }

    /// The volume of a cell, m³.
    pub fn cell_volume(&self) -> f64 {
        self.cell_size().iter().product()
    }

    /// The centre of cell `(ix, iy, iz)`.
    pub fn point(&self, ix: usize, iy: usize, iz: usize) -> Vector3<f64> {
        let h = self.cell_size();
        Vector3::new(
            self.bounds[0][0] + (ix as f64 + 0.5) * h[0],
            self.bounds[1][0] + (iy as f64 + 0.5) * h[1],
            self.bounds[2][0] + (iz as f64 + 0.5) * h[2],
        )
    }

    /// Whether cell `(ix, iy, iz)` is reachable.
    pub fn is_reachable(&self, ix: usize, iy: usize, iz: usize) -> bool {
        let n = self.resolution;
        self.reachable[ix + n * (iy + n * iz)]
    }

    /// The layer `iz` with the most reachable cells (the widest horizontal slice).
    pub fn widest_layer(&self) -> usize {
        let n = self.resolution;
        (0..n)
            .max_by_key(|&iz| {
                (0..n * n)
                    .filter(|&k| self.reachable[k + n * n * iz])
                    .count()
            })
            .unwrap_or(0)
    }

    /// The bounding box of the reachable cells (their centres ± half a cell), if any.
    pub fn reachable_bounds(&self) -> Option<[[f64; 2]; 3]> {
        let n = self.resolution;
        let h = self.cell_size();
        let mut out = [[f64::INFINITY, f64::NEG_INFINITY]; 3];
        for iz in 0..n {
            for iy in 0..n {
                for ix in 0..n {
                    if self.is_reachable(ix, iy, iz) {
                        let p = self.point(ix, iy, iz);
                        for k in 0..3 {
                            out[k][0] = out[k][0].min(p[k] - 0.5 * h[k]);
                            out[k][1] = out[k][1].max(p[k] + 0.5 * h[k]);
                        }
                    }
                }
            }
        }
        (self.reachable_cells > 0).then_some(out)
    }
}
