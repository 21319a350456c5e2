//! The demonstration trajectory section: the double-S point-to-point move with its limits, the
//! Cartesian line by IK, the inverse-dynamics torques with the effort limits and the smallest
//! singular value along both (`arkad::analysis`).

use arkad::analysis::{joint_profile, CartesianLine, JointProfile, PointToPoint, DEMO_DT};
use arkad::Model;

use super::html::{num, sci, Page, Table};
use crate::render;
use crate::render::plot::{series, Series};
use crate::CliError;

/// Both demonstrations and their profiles.
pub struct Demo {
    /// The point-to-point move.
    pub ptp: PointToPoint,
    /// Its conditioning and torques.
    pub ptp_profile: JointProfile,
    /// The Cartesian line.
    pub line: CartesianLine,
    /// Its conditioning and torques.
    pub line_profile: JointProfile,
}

type Columns = (Vec<Vec<f64>>, Vec<Vec<f64>>, Vec<Vec<f64>>);

fn columns(ptp: &PointToPoint) -> Columns {
    let pick = |f: fn(&arkad::trajectory::Point) -> f64| -> Vec<Vec<f64>> {
        ptp.samples
            .points
            .iter()
            .map(|r| r.iter().map(f).collect())
            .collect()
    };
    (pick(|p| p.q), pick(|p| p.qd), pick(|p| p.qdd))
}

/// Plans both moves and evaluates them.
pub fn compute(model: &Model, has_dynamics: bool) -> Result<Demo, CliError> {
    let ptp = arkad::analysis::point_to_point(model)?;
    let (q, qd, qdd) = columns(&ptp);
    let ptp_profile = joint_profile(model, &q, &qd, &qdd, has_dynamics)?;
    let line = arkad::analysis::cartesian_line(model, &ptp.goal)?;
    let j = &line.joints;
    let line_profile = joint_profile(model, &j.q, &j.qd, &j.qdd, has_dynamics)?;
    Ok(Demo {
        ptp,
        ptp_profile,
        line,
        line_profile,
    })
}

fn plot_err(e: Box<dyn std::error::Error>) -> CliError {
    CliError::Output(format!("trajectory plot: {e}"))
}

fn joint_label(k: usize) -> String {
    format!("joint {}", k + 1)
}

/// Writes the section.
pub fn section(
    page: &mut Page,
    model: &Model,
    d: &Demo,
    has_dynamics: bool,
) -> Result<(), CliError> {
    let ptp = &d.ptp;
    page.section("trajectory", "Demonstration trajectory");
    page.p(&format!(
        "A synchronised double-S (jerk-limited) point-to-point move from the home configuration, {} s, sampled every {} s; then a straight line of the end effector at constant orientation from the goal.",
        num(ptp.duration(), 4),
        DEMO_DT
    ));
    let source = |given: bool| if given { "model" } else { "default" };
    page.table(&Table {
        id: "ptp-moves",
        caption: "Point-to-point move: start, goal and the limits it was planned with (source: the model's limits, or the report's defaults)",
        header: ["joint", "start", "goal", "q̇ max", "q̈ max", "q⃛ max", "source"]
            .map(String::from)
            .to_vec(),
        rows: (0..model.nq())
            .map(|k| {
                let l = &ptp.limits[k];
                let from = ptp.limits_from_model[k];
                vec![
                    (k + 1).to_string(),
                    num(ptp.start[k], 6),
                    num(ptp.goal[k], 6),
                    num(l.velocity, 4),
                    num(l.acceleration, 4),
                    num(l.jerk, 4),
                    format!("{}/{}/{}", source(from[0]), source(from[1]), source(from[2])),
                ]
            })
            .collect(),
    });
    let (lo, hi) = model.position_limits();
    let range: Vec<[f64; 2]> = (0..model.nq()).map(|k| [lo[k], hi[k]]).collect();
    let svg = render::traj::svg(&ptp.samples, Some(&ptp.limits), Some(&range)).map_err(plot_err)?;
    page.figure(
        "ptp-kinematics",
        &svg,
        "Joint position, velocity, acceleration and jerk of the point-to-point move; dashed, in each joint's colour: its position limits and its ±velocity, acceleration and jerk limits.",
    );
    let effort: Vec<Option<f64>> = (0..model.nq())
        .map(|k| model.dof_joint(k).limits.effort)
        .collect();
    let t = &ptp.samples.t;
    let sigma: Vec<Vec<f64>> = d.ptp_profile.sigma_min.iter().map(|s| vec![*s]).collect();
    let min_sigma = d
        .ptp_profile
        .sigma_min
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let mut panels = vec![Series {
        title: "smallest singular value of the task Jacobian",
        y_desc: "σ_min",
        t,
        values: &sigma,
        label: &|_| "σ_min".to_string(),
        limits: None,
        log: false,
        band: None,
    }];
    if let Some(tau) = &d.ptp_profile.torque {
        panels.insert(
            0,
            Series {
                title: "joint torques from inverse dynamics (RNEA with drives and friction)",
                y_desc: "τ (N·m, N)",
                t,
                values: tau,
                label: &joint_label,
                limits: Some(&effort),
                log: false,
                band: None,
            },
        );
    }
    page.figure(
        "ptp-dynamics",
        &series(&panels).map_err(plot_err)?,
        "Point-to-point move: torques with the effort limits dashed (where the model has them), and the smallest singular value.",
    );
    page.p(&format!(
        "Smallest singular value along the move: {} (task rows {}).",
        sci(min_sigma, 4),
        d.ptp_profile.task
    ));
    let mid = ptp.samples.t.len() / 2;
    let row = &ptp.samples.points[mid];
    match &d.ptp_profile.torque {
        Some(tau) => {
            let peak: Vec<f64> = (0..model.nq())
                .map(|k| tau.iter().map(|r| r[k].abs()).fold(0.0, f64::max))
                .collect();
            page.table(&Table {
                id: "torque-sample",
                caption: &format!(
                    "State and torque at t = {} s (sample {mid}), and the peak |τ| over the move",
                    num(ptp.samples.t[mid], 6)
                ),
                header: ["joint", "q", "q̇", "q̈", "τ", "peak |τ|", "effort limit"]
                    .map(String::from)
                    .to_vec(),
                rows: (0..model.nq())
                    .map(|k| {
                        vec![
                            (k + 1).to_string(),
                            num(row[k].q, 9),
                            num(row[k].qd, 9),
                            num(row[k].qdd, 9),
                            num(tau[mid][k], 6),
                            num(peak[k], 6),
                            super::html::opt(effort[k], 4),
                        ]
                    })
                    .collect(),
            });
        }
        None => page.note(&format!(
            "No torques: {} has no inertias, so inverse dynamics has nothing to compute.",
            model.name()
        )),
    }
    let line = &d.line;
    let [p0, p1] = line.endpoints;
    let ik_failures = line
        .joints
        .violations
        .iter()
        .filter(|v| v.kind == "ik")
        .count();
    let others = line.joints.violations.len() - ik_failures;
    page.p(&format!(
        "Cartesian line from [{}, {}, {}] to [{}, {}, {}] m ({} m) at constant orientation, double-S on the arc length ({} m/s, {} m/s², {} m/s³), {} s; IK at each of {} samples seeded by the previous one: {} not converged, {} limit violations.",
        num(p0.x, 4),
        num(p0.y, 4),
        num(p0.z, 4),
        num(p1.x, 4),
        num(p1.y, 4),
        num(p1.z, 4),
        num((p1 - p0).norm(), 4),
        line.path_limits[0],
        line.path_limits[1],
        line.path_limits[2],
        num(line.duration, 4),
        line.samples.len(),
        ik_failures,
        others
    ));
    if let Some(v) = line.joints.violations.first() {
        page.note(&format!(
            "First violation at t = {} s: {}{} {}.",
            num(line.samples[v.sample].t, 4),
            v.kind,
            v.joint
                .map_or(String::new(), |j| format!(" (joint {})", j + 1)),
            v.detail
        ));
    }
    let lt = &line.joints.t;
    let lsigma: Vec<Vec<f64>> = d.line_profile.sigma_min.iter().map(|s| vec![*s]).collect();
    let mut panels = vec![
        Series {
            title: "joint positions from IK",
            y_desc: "q (rad, m)",
            t: lt,
            values: &line.joints.q,
            label: &joint_label,
            limits: None,
            log: false,
            band: None,
        },
        Series {
            title: "smallest singular value of the task Jacobian",
            y_desc: "σ_min",
            t: lt,
            values: &lsigma,
            label: &|_| "σ_min".to_string(),
            limits: None,
            log: false,
            band: None,
        },
    ];
    if let Some(tau) = &d.line_profile.torque {
        panels.push(Series {
            title: "joint torques from inverse dynamics (q̇, q̈ by finite differences)",
            y_desc: "τ (N·m, N)",
            t: lt,
            values: tau,
            label: &joint_label,
            limits: Some(&effort),
            log: false,
            band: None,
        });
    }
    page.figure(
        "line-profile",
        &series(&panels).map_err(plot_err)?,
        "Cartesian line: joint positions, smallest singular value and (with dynamics) torques with the effort limits dashed.",
    );
    if !has_dynamics {
        page.note("No torques along the line either: the model has no inertias.");
    }
    page.end_section();
    Ok(())
}
