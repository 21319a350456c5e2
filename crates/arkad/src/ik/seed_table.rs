//! A table of configurations spread over the joint space with their end-effector poses: the
//! restarts of numeric IK start from the entries whose pose is nearest the target, before any
//! random restart.
//!
//! Starting a local solver from the stored configuration nearest the target in task space is
//! the classic remedy for the long tail of random restarts (a "seed database", as in
//! Sugihara, "Solvability-unconcerned inverse kinematics by the Levenberg-Marquardt method",
//! *IEEE Trans. Robotics* 27(5), 2011, §V, where restarts from nearby configurations converge
//! in a few iterations). The table is built once per solver from the solver's own seeded
//! ChaCha8 generator, so it is the same on every machine.
//!
//! # Distance
//!
//! Between a stored pose `(R, p)` and the target `(R*, p*)`:
//! `d = ‖p − p*‖²/ℓ² + (3 − tr(Rᵀ R*))` for a full pose task, where `3 − tr(RᵀR*) =
//! 2(1 − cos θ) ≈ θ²` for the angle θ between the two orientations, and `ℓ` is the RMS distance
//! of the stored positions from their centroid (one metre of the arm's workspace weighs like
//! a radian). Other tasks use their own residuals, `d = (p_res/ℓ)² + r_res²`
//! ([`Task::residuals`]).

use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;

use super::pose_error::Task;
use crate::error::Result;
use crate::kinematics::forward::forward_pass;
use crate::model::{Data, Model};
use crate::spatial::Transform;

/// The stored configurations and poses, and the scratch of the nearest-entry search.
///
/// The poses are kept column by column (`columns[c][k]`: the three position coordinates, then
/// the nine entries of the rotation matrix in column-major order, of entry k), so that the
/// distances to a target are one pass of independent multiply-adds over contiguous arrays
/// (the issue-19 tail: the ranking is paid in every solve that restarts).
#[derive(Debug, Clone)]
pub(crate) struct SeedTable {
    nq: usize,
    q: Vec<f64>,
    poses: Vec<Transform>,
    columns: [Vec<f64>; 12],
    inv_length2: f64,
    /// The distance of every entry to the target of the last [`SeedTable::rank`].
    distance: Vec<f64>,
    /// `(distance, entry)` of the last [`SeedTable::rank`], the nearest first.
    order: Vec<(f64, u32)>,
    nearest: usize,
}

impl SeedTable {
    /// `size` configurations drawn by [`Model::sample_configuration`] from `rng`, with their
    /// end-effector poses (`data` is scratch).
    pub(crate) fn build(
        model: &Model,
        data: &mut Data,
        size: usize,
        rng: &mut ChaCha8Rng,
    ) -> Result<Self> {
        let nq = model.nq();
        let mut q = vec![0.0; size * nq];
        let mut poses = Vec::with_capacity(size);
        for chunk in q.chunks_exact_mut(nq.max(1)).take(size) {
            model.sample_configuration(rng, chunk)?;
            forward_pass(model, data, chunk);
            poses.push(super::numeric::ee_pose_from_joints(model, data));
        }
        let centroid = poses
            .iter()
            .fold(Vector3::zeros(), |c, p| c + p.translation.vector)
            / size.max(1) as f64;
        let spread = poses
            .iter()
            .map(|p| (p.translation.vector - centroid).norm_squared())
            .sum::<f64>()
            / size.max(1) as f64;
        let columns = std::array::from_fn(|c| {
            poses
                .iter()
                .map(|p| match c {
                    0..=2 => p.translation.vector[c],
                    _ => p.rotation.matrix().as_slice()[c - 3],
                })
                .collect()
        });
        Ok(Self {
            nq,
            q,
            poses,
            columns,
            distance: vec![0.0; size],
            inv_length2: if spread > 0.0 { 1.0 / spread } else { 1.0 },
            order: vec![(0.0, 0); size],
            nearest: 0,
        })
    }

    /// Number of entries.
    pub(crate) fn len(&self) -> usize {
        self.poses.len()
    }

    /// Orders the `count` entries nearest `target` (module docs), the nearest first (ties by
    /// index), for [`SeedTable::ranked`]: the distance of every entry in one pass (for a pose
    /// task over the column storage: `3 − tr(RᵀR*)` is the dot product of the two matrices),
    /// then one pass keeping the `count` best in order by insertion. Allocates nothing.
    pub(crate) fn rank(&mut self, task: &Task, target: &Transform, count: usize) {
        let count = count.min(self.order.len());
        self.nearest = 0;
        if count == 0 {
            return;
        }
        match task {
            Task::Pose => self.pose_distances(target),
            _ => {
                for (d, pose) in self.distance.iter_mut().zip(&self.poses) {
                    let (p, r) = task.residuals(pose, target);
                    *d = p * p * self.inv_length2 + r * r;
                }
            }
        }
        let before =
            |a: &(f64, u32), b: &(f64, u32)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).is_lt();
        let mut len = 0;
        // Above the count-th best so far: out (the common case, one comparison).
        let mut worst = f64::INFINITY;
        for (k, &d) in self.distance.iter().enumerate() {
            if d > worst {
                continue;
            }
            let item = (d, k as u32);
            if len == count && !before(&item, &self.order[count - 1]) {
                continue;
            }
            let mut i = len.min(count - 1);
            while i > 0 && before(&item, &self.order[i - 1]) {
                self.order[i] = self.order[i - 1];
                i -= 1;
            }
            self.order[i] = item;
            len = (len + 1).min(count);
            if len == count {
                worst = self.order[count - 1].0;
            }
        }
        self.nearest = len;
    }

    /// `‖p − p*‖²/ℓ² + max(0, 3 − Σ R_ij R*_ij)` of every entry into `distance`.
    fn pose_distances(&mut self, target: &Transform) {
        let p = target.translation.vector;
        let r = target.rotation.matrix().as_slice();
        let len = self.distance.len();
        // Every column cut to the same length, so that the loop below has no bounds checks.
        let c: [&[f64]; 12] = std::array::from_fn(|i| &self.columns[i][..len]);
        let out = &mut self.distance[..len];
        for k in 0..len {
            let (x, y, z) = (c[0][k] - p[0], c[1][k] - p[1], c[2][k] - p[2]);
            let dp = (x * x + y * y + z * z) * self.inv_length2;
            let dot = c[3][k] * r[0]
                + c[4][k] * r[1]
                + c[5][k] * r[2]
                + c[6][k] * r[3]
                + c[7][k] * r[4]
                + c[8][k] * r[5]
                + c[9][k] * r[6]
                + c[10][k] * r[7]
                + c[11][k] * r[8];
            out[k] = dp + (3.0 - dot).max(0.0);
        }
    }

    /// The configuration of the `i`-th nearest entry of the last [`SeedTable::rank`], if it
    /// ranked that many.
    pub(crate) fn ranked(&self, i: usize) -> Option<&[f64]> {
        (i < self.nearest).then(|| {
            let k = self.order[i].1 as usize;
            &self.q[k * self.nq..(k + 1) * self.nq]
        })
    }
}
