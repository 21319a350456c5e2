//! The reachable workspace of the delta robot, sampled: every platform position where each
//! arm reaches within its actuator range ([`super::ik`]).
//!
//! Each arm alone reaches the positions within `a + b` of its shoulder (shifted by the
//! platform offset), so the default box is the intersection of the three balls' bounding boxes,
//! cut at the base plane `z = 0` (the platform hangs below the base).

use nalgebra::Vector3;

use super::ik::delta_ik;
use super::DeltaRobot;
use crate::error::Result;
use crate::parallel::workspace::{Workspace, WorkspaceSettings};

/// The box that encloses the reachable workspace (module docs).
pub fn delta_workspace_bounds(robot: &DeltaRobot) -> [[f64; 2]; 3] {
    let reach = robot.upper_arm() + robot.lower_arm();
    let mut out = [[f64::NEG_INFINITY, f64::INFINITY]; 3];
    for i in 0..3 {
        let c = robot.shoulder(i) - robot.platform_joint(i, &Vector3::zeros());
        for k in 0..3 {
            out[k][0] = out[k][0].max(c[k] - reach);
            out[k][1] = out[k][1].min(c[k] + reach);
        }
    }
    out[2][1] = out[2][1].min(0.0);
    out
}

/// Samples the reachable workspace (module docs).
///
/// Errors: invalid settings.
///
/// ```
/// use arkad::parallel::{delta_workspace, robots, WorkspaceSettings};
///
/// let delta = robots::delta("delta").unwrap();
/// let w = delta_workspace(&delta, &WorkspaceSettings { resolution: 20, ..Default::default() }).unwrap();
/// assert!(w.volume > 0.05 && w.volume < 1.0);
/// ```
pub fn delta_workspace(robot: &DeltaRobot, settings: &WorkspaceSettings) -> Result<Workspace> {
    settings.validate()?;
    let bounds = settings
        .bounds
        .unwrap_or_else(|| delta_workspace_bounds(robot));
    Ok(Workspace::sample(bounds, settings.resolution, |p| {
        delta_ik(robot, p).is_ok_and(|ik| ik.reachable())
    }))
}
