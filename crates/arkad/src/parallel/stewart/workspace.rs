//! The constant-orientation workspace of a Stewart-Gough platform: every position of the
//! platform centre reachable with a fixed orientation, within the leg and joint limits
//! (Gosselin, "Determination of the workspace of 6-DOF parallel manipulators", *ASME J. Mech.
//! Des.* 112, 1990; Merlet 2006, §7.3).
//!
//! At orientation `R`, leg `i` needs `‖t + R·pᵢ − bᵢ‖ ∈ [L_min, L_max]`: the position `t` lies
//! in a spherical shell about `bᵢ − R·pᵢ`, and the workspace is the intersection of the six
//! shells, cut by the joint-angle limits. It is sampled on a grid
//! (`workspace.rs`); by default the box is the intersection of the six shells'
//! bounding boxes, which contains the workspace.

use nalgebra::Rotation3;

use super::ik::leg_vectors;
use super::StewartPlatform;
use crate::error::{Error, Result};
use crate::parallel::workspace::{Workspace, WorkspaceSettings};
use crate::spatial::Transform;

/// The box that encloses the constant-orientation workspace at `orientation`: the intersection
/// of the bounding boxes of the balls `‖t − (bᵢ − R·pᵢ)‖ ≤ L_max`; `None` when empty.
pub fn stewart_workspace_bounds(
    platform: &StewartPlatform,
    orientation: &Rotation3<f64>,
) -> Option<[[f64; 2]; 3]> {
    let lmax = platform.leg_limits()[1];
    let mut out = [[f64::NEG_INFINITY, f64::INFINITY]; 3];
    for i in 0..6 {
        let c = platform.base_points()[i] - orientation * platform.platform_points()[i];
        for k in 0..3 {
            out[k][0] = out[k][0].max(c[k] - lmax);
            out[k][1] = out[k][1].min(c[k] + lmax);
        }
    }
    out.iter().all(|[lo, hi]| lo < hi).then_some(out)
}

/// Samples the constant-orientation workspace at `orientation` (module docs).
///
/// Errors: invalid settings, or an empty default box (no position reaches every leg).
///
/// ```
/// use arkad::parallel::{robots, stewart_workspace, WorkspaceSettings};
/// use nalgebra::Rotation3;
///
/// let hexapod = robots::stewart("stewart-6-6").unwrap();
/// let settings = WorkspaceSettings { resolution: 16, ..Default::default() };
/// let w = stewart_workspace(&hexapod, &Rotation3::identity(), &settings).unwrap();
/// assert!(w.volume > 0.0);
/// ```
pub fn stewart_workspace(
    platform: &StewartPlatform,
    orientation: &Rotation3<f64>,
    settings: &WorkspaceSettings,
) -> Result<Workspace> {
    settings.validate()?;
    let bounds = match settings.bounds {
        Some(b) => b,
        None => stewart_workspace_bounds(platform, orientation).ok_or_else(|| {
            Error::invalid(
                "orientation",
                "no position reaches every leg at this orientation",
            )
        })?,
    };
    let [lo, hi] = platform.leg_limits();
    Ok(Workspace::sample(bounds, settings.resolution, |t| {
        let pose = Transform::from_parts((*t).into(), *orientation);
        let legs = leg_vectors(platform, &pose);
        legs.iter().all(|l| (lo..=hi).contains(&l.norm()))
            && platform.joint_violation(&pose, &legs).is_none()
    }))
}
