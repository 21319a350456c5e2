//! The dexterous workspace: reachable points tested with a set of orientations by inverse
//! kinematics (see the module docs of [`crate::workspace`]).

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

use super::ReachableWorkspace;
use crate::error::{Error, Result};
use crate::ik::{IkSettings, IkSolver, IkStatus};
use crate::kinematics::ee_pose;
use crate::model::Model;
use crate::spatial::Transform;

/// A pose counts as reached when the IK solution is within this of it, in m and rad.
pub const POSE_TOLERANCE: f64 = 1e-6;

/// Settings of [`dexterous_workspace`].
#[derive(Debug, Clone, PartialEq)]
pub struct DexterousSettings {
    /// At most this many reachable voxel centres are tested, evenly spread over the occupied
    /// voxels (default 300).
    pub points: usize,
    /// The inverse-kinematics settings (default: analytic where the structure allows it, else
    /// numeric with restarts).
    pub ik: IkSettings,
}

impl Default for DexterousSettings {
    fn default() -> Self {
        Self {
            points: 300,
            ik: IkSettings::default(),
        }
    }
}

/// A sampled dexterous workspace.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct DexterousWorkspace {
    /// The tested points (voxel centres of the reachable workspace), m.
    pub points: Vec<Vector3<f64>>,
    /// The fraction of [`orientation_set`] solved at each point.
    pub dexterity: Vec<f64>,
    /// Points solved with every orientation.
    pub dexterous_points: usize,
    /// Estimated dexterous volume, m³: the dexterous fraction of the tested points times the
    /// reachable volume.
    pub volume: f64,
    /// The mean dexterity over the tested points.
    pub mean_dexterity: f64,
}

/// The 24 rotations of the cube (the proper symmetries of a cube, the octahedral group): a
/// deterministic set spread evenly over SO(3), every rotation 90° or more from its neighbours.
pub fn orientation_set() -> Vec<Rotation3<f64>> {
    let mut out = Vec::with_capacity(24);
    let perms = [
        [0, 1, 2],
        [1, 2, 0],
        [2, 0, 1],
        [1, 0, 2],
        [0, 2, 1],
        [2, 1, 0],
    ];
    for p in perms {
        for signs in 0..8u8 {
            let s = |k: u8| if signs & (1 << k) != 0 { -1.0 } else { 1.0 };
            let mut m = Matrix3::zeros();
            for (r, &c) in p.iter().enumerate() {
                m[(r, c)] = s(r as u8);
            }
            if m.determinant() > 0.0 {
                out.push(Rotation3::from_matrix_unchecked(m));
            }
        }
    }
    out
}

/// Tests reachable points of `reachable` with every rotation of [`orientation_set`].
/// `progress` is called with the number of points done so far.
///
/// Errors: `points` is 0, or the IK settings are invalid.
pub fn dexterous_workspace(
    model: &Model,
    reachable: &ReachableWorkspace,
    settings: &DexterousSettings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<DexterousWorkspace> {
    if settings.points == 0 {
        return Err(Error::invalid("points", "0 (need at least 1)"));
    }
    IkSolver::new(model, settings.ik.clone())?;
    let occupied: Vec<usize> = (0..reachable.grid.len())
        .filter(|&i| reachable.hits[i] > 0)
        .collect();
    let stride = occupied.len().div_ceil(settings.points).max(1);
    let points: Vec<Vector3<f64>> = occupied
        .iter()
        .step_by(stride)
        .map(|&i| reachable.grid.centre(i))
        .collect();
    let rotations = orientation_set();
    let done = AtomicUsize::new(0);
    let dexterity: Vec<f64> = super::par::map_with_state(
        &points,
        || {
            let solver = IkSolver::new(model, settings.ik.clone()).expect("checked above");
            (solver, model.data())
        },
        |(solver, data), p| -> Result<f64> {
            let mut solved = 0;
            for r in &rotations {
                let target = Transform::from_parts(Translation3::from(*p), *r);
                if solver.solve(&target, None)?.status != IkStatus::Converged {
                    continue;
                }
                // The whole pose counts, whatever the model's IK task: a position-only
                // solver's "converged" says nothing about the orientation.
                let reached = ee_pose(model, data, solver.q())?;
                let position_error = (reached.translation.vector - p).norm();
                let rotation_error = reached.rotation.angle_to(r);
                if position_error <= POSE_TOLERANCE && rotation_error <= POSE_TOLERANCE {
                    solved += 1;
                }
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            Ok(solved as f64 / rotations.len() as f64)
        },
    )
    .into_iter()
    .collect::<Result<_>>()?;
    let dexterous_points = dexterity.iter().filter(|&&d| d == 1.0).count();
    let n = points.len().max(1) as f64;
    Ok(DexterousWorkspace {
        volume: dexterous_points as f64 / n * reachable.volume,
        mean_dexterity: dexterity.iter().sum::<f64>() / n,
        dexterous_points,
        dexterity,
        points,
    })
}
