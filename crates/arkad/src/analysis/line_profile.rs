//! A demonstration motion of a parallel robot: the platform along a straight line at the home
//! orientation, timed by a double-S law on the arc length, with the actuator positions by
//! inverse kinematics, their rates from the Jacobian and the conditioning at each sample.
//!
//! Stewart platform: leg lengths `L` and `L̇ = J·(v, ω)` with ω = 0 ([`stewart_jacobian`];
//! Merlet, *Parallel Robots*, 2006, §4.1), conditioning the inverse condition number of the
//! homogeneous Jacobian. Delta: actuator angles θ and `θ̇ = J⁻¹·v` (`ṗ = J·θ̇`,
//! [`delta_jacobian`]), conditioning the smaller singularity distance.

use nalgebra::{Translation3, Vector3, Vector6};

use crate::error::Result;
use crate::parallel::delta_ik;
use crate::parallel::delta_jacobian;
use crate::parallel::stewart::singularity::measure;
use crate::parallel::stewart_ik;
use crate::parallel::stewart_jacobian;
use crate::parallel::DeltaRobot;
use crate::parallel::StewartPlatform;
use crate::spatial::Transform;
use crate::trajectory::double_s::Move;
use crate::trajectory::line::Line;
use crate::trajectory::path::Path;
use crate::trajectory::sync::{synchronise, LawKind, SyncOptions};
use crate::trajectory::{Limits, TimingLaw};

/// The sampled motion.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct LineProfile {
    /// Start and end of the platform's line, m.
    pub endpoints: [Vector3<f64>; 2],
    /// Speed, acceleration and jerk limits of the law on the arc length.
    pub path_limits: [f64; 3],
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Actuator positions per sample (m for legs, rad for arms; NaN where out of reach).
    pub actuators: Vec<Vec<f64>>,
    /// Actuator rates per sample.
    pub rates: Vec<Vec<f64>>,
    /// Conditioning per sample (module docs).
    pub conditioning: Vec<f64>,
    /// Samples whose position is out of reach or outside the limits.
    pub out_of_limits: usize,
    /// The actuator range `[min, max]`.
    pub actuator_range: [f64; 2],
}

/// Path limits: 0.1 m/s, 0.4 m/s², 4 m/s³.
const LIMITS: [f64; 3] = [0.1, 0.4, 4.0];

fn plan(
    from: Vector3<f64>,
    to: Vector3<f64>,
    dt: f64,
    mut at: impl FnMut(&Vector3<f64>, &Vector3<f64>) -> Result<(Vec<f64>, Vec<f64>, f64, bool)>,
    range: [f64; 2],
) -> Result<LineProfile> {
    let line = Line::new(from, to)?;
    let [v, a, j] = LIMITS;
    let law = synchronise(
        LawKind::DoubleS,
        &[Move::rest(0.0, line.length())],
        &[Limits::new(v, a, j)],
        SyncOptions::default(),
    )?
    .laws
    .remove(0);
    let duration = law.duration();
    let steps = (duration / dt).ceil() as usize;
    let mut out = LineProfile {
        endpoints: [from, to],
        path_limits: LIMITS,
        t: Vec::with_capacity(steps + 1),
        actuators: Vec::with_capacity(steps + 1),
        rates: Vec::with_capacity(steps + 1),
        conditioning: Vec::with_capacity(steps + 1),
        out_of_limits: 0,
        actuator_range: range,
    };
    for k in 0..=steps {
        let t = (k as f64 * dt).min(duration);
        let s = law.eval(t);
        let pt = line.at(s.q);
        let (x, xd, c, ok) = at(&pt.p, &(pt.dp * s.qd))?;
        out.t.push(t);
        out.actuators.push(x);
        out.rates.push(xd);
        out.conditioning.push(c);
        out.out_of_limits += (!ok) as usize;
    }
    Ok(out)
}

/// The Stewart platform from its home pose to home + `offset` (m), sampled every `dt`.
pub fn stewart_line(
    platform: &StewartPlatform,
    offset: &Vector3<f64>,
    dt: f64,
) -> Result<LineProfile> {
    let home = *platform.home();
    let from = home.translation.vector;
    plan(
        from,
        from + offset,
        dt,
        |p, v| {
            let pose = Transform::from_parts(Translation3::from(*p), home.rotation);
            let ik = stewart_ik(platform, &pose)?;
            let j = stewart_jacobian(platform, &pose)?;
            let twist = Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
            let rates = j * twist;
            Ok((
                ik.lengths.to_vec(),
                rates.iter().copied().collect(),
                measure(platform, &j).inverse_condition,
                ik.within_limits(),
            ))
        },
        platform.leg_limits(),
    )
}

/// The delta from its home position to home + `offset` (m), sampled every `dt`.
pub fn delta_line(robot: &DeltaRobot, offset: &Vector3<f64>, dt: f64) -> Result<LineProfile> {
    let from = *robot.home();
    plan(
        from,
        from + offset,
        dt,
        |p, v| {
            let ik = delta_ik(robot, p)?;
            if ik.angles.iter().any(|a| !a.is_finite()) {
                return Ok((vec![f64::NAN; 3], vec![f64::NAN; 3], f64::NAN, false));
            }
            let j = delta_jacobian(robot, &ik.angles, p)?;
            let rates = j
                .jacobian
                .and_then(|m| m.lu().solve(v))
                .map_or(vec![f64::NAN; 3], |r| r.iter().copied().collect());
            Ok((
                ik.angles.to_vec(),
                rates,
                j.parallel_distance.min(j.serial_distance),
                ik.reachable(),
            ))
        },
        robot.angle_limits(),
    )
}
