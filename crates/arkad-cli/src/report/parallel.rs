//! The report of a parallel robot (Stewart platform, delta): the mechanism, an inverse/direct
//! kinematics check, the sampled workspace coloured by conditioning with its least-conditioned
//! points, and the timing; the trajectory and closed-loop sections say why they are empty
//! (arkad models these robots' kinematics, not their dynamics).

use arkad::analysis::{
    delta_conditioning, delta_line, delta_round_trip, stewart_conditioning, stewart_line,
    stewart_round_trip, LineProfile, RoundTrip,
};
use arkad::parallel::robots::{self, ParallelRobot};
use arkad::parallel::{
    delta_ik, delta_jacobian, delta_workspace, pose_to_xyz_rpy, stewart_fk_all, stewart_ik,
    stewart_singularity, stewart_workspace, AllSolutionsSettings, DeltaRobot, ParallelKind,
    StewartPlatform, Workspace, WorkspaceSettings,
};
use nalgebra::{Rotation3, Vector3};

use super::html::{num, opt, sci, Page, Table};
use super::{Settings, Summary, BENCH_REPS};
use crate::commands::workspace::bar;
use crate::render;
use crate::render::plot::{maps, series, MapPanel, Series};
use crate::CliError;
use arkad::analysis::DEMO_DT;

/// Round-trip samples of the kinematics check.
const ROUND_TRIPS: usize = 200;

/// Least-conditioned cells listed.
const LISTED: usize = 10;

fn sections() -> [(&'static str, &'static str); 5] {
    [
        ("model", "Mechanism"),
        ("kinematics", "Kinematics check"),
        ("workspace", "Workspace"),
        ("trajectory", "Trajectory"),
        ("closed-loop", "Closed loop"),
    ]
}

/// Builds the page of the built-in parallel robot `name`.
pub fn report(name: &str, args: &Settings) -> Result<(String, Summary), CliError> {
    let robot = robots::builtin(name)?;
    let mut nav = sections().to_vec();
    nav.push(("timing", "Timing"));
    let mut page = Page::new(&format!("arkad report: {name}"), &nav);
    // Cells per axis of the workspace grid: about `samples` cells in all.
    let resolution = ((args.samples as f64).cbrt().round() as usize).clamp(4, 100);
    let mut lines = Vec::new();
    match &robot {
        ParallelRobot::Stewart(p) => stewart(&mut page, p, resolution, args.seed, &mut lines)?,
        ParallelRobot::Delta(d) => delta(&mut page, d, resolution, args.seed, &mut lines)?,
    }
    let profile = match &robot {
        ParallelRobot::Stewart(p) => stewart_line(p, &Vector3::new(0.03, 0.0, 0.02), DEMO_DT)?,
        ParallelRobot::Delta(d) => delta_line(d, &Vector3::new(0.2, 0.0, -0.05), DEMO_DT)?,
    };
    let unit = match robot.kind() {
        ParallelKind::Stewart => ("leg lengths", "L (m)", "L̇ (m/s)", "leg"),
        ParallelKind::Delta => ("actuator angles", "θ (rad)", "θ̇ (rad/s)", "arm"),
    };
    trajectory(&mut page, name, &profile, unit)?;
    lines.push(format!(
        "trajectory: platform line {:.3} s, {} samples out of the limits",
        profile.t.last().copied().unwrap_or(0.0),
        profile.out_of_limits
    ));
    page.section("closed-loop", "Closed loop");
    page.note(&format!(
        "Not available for {name}: arkad models the kinematics of its parallel robots (no link inertias, no dynamics), so there are no joint torques to compute and no motion to simulate under control; the trajectory section shows the actuator motion and conditioning instead."
    ));
    page.end_section();
    let results = if args.bench_iters > 0 {
        crate::bench::parallel::measure(name, args.bench_iters, BENCH_REPS)?
    } else {
        Vec::new()
    };
    super::timing::section(&mut page, &results, args.bench_iters, BENCH_REPS, None);
    let page = page.finish(&format!(
        "Written by arkad {} (arkad report {name} --samples {} --seed {}).",
        env!("CARGO_PKG_VERSION"),
        args.samples,
        args.seed
    ));
    Ok((
        page,
        Summary {
            robot: format!(
                "{name} ({}, {} actuators)",
                robot.kind().name(),
                robot.kind().actuators()
            ),
            lines,
        },
    ))
}

/// The platform's straight motion: actuator positions with their range, rates, conditioning.
fn trajectory(
    page: &mut Page,
    name: &str,
    l: &LineProfile,
    (what, pos, rate, actuator): (&str, &str, &str, &str),
) -> Result<(), CliError> {
    page.section("trajectory", "Demonstration trajectory");
    let [p0, p1] = l.endpoints;
    page.p(&format!(
        "The platform along a straight line from [{}] to [{}] m at the home orientation, double-S on the arc length ({} m/s, {} m/s², {} m/s³), {} s, sampled every {} s: {what} by inverse kinematics, their rates from the Jacobian, and the conditioning; {} samples out of the limits. {name} has no dynamics model in arkad, so no torques are shown.",
        v3(&p0, 4),
        v3(&p1, 4),
        l.path_limits[0],
        l.path_limits[1],
        l.path_limits[2],
        num(l.t.last().copied().unwrap_or(0.0), 4),
        DEMO_DT,
        l.out_of_limits
    ));
    let cond: Vec<Vec<f64>> = l.conditioning.iter().map(|c| vec![*c]).collect();
    let label = |k: usize| format!("{actuator} {}", k + 1);
    let panels = [
        Series {
            title: what,
            y_desc: pos,
            t: &l.t,
            values: &l.actuators,
            label: &label,
            limits: None,
            log: false,
            band: Some(l.actuator_range),
        },
        Series {
            title: "actuator rates",
            y_desc: rate,
            t: &l.t,
            values: &l.rates,
            label: &label,
            limits: None,
            log: false,
            band: None,
        },
        Series {
            title: "conditioning along the path",
            y_desc: "conditioning",
            t: &l.t,
            values: &cond,
            label: &|_| "conditioning".to_string(),
            limits: None,
            log: false,
            band: None,
        },
    ];
    let svg = series(&panels).map_err(|e| CliError::Output(format!("trajectory plot: {e}")))?;
    page.figure(
        "line-profile",
        &svg,
        &format!("Platform line: {what} with the actuator range dashed, their rates, and the conditioning."),
    );
    let min = l.conditioning.iter().copied().fold(f64::INFINITY, f64::min);
    page.p(&format!(
        "Smallest conditioning along the path: {}.",
        sci(min, 4)
    ));
    page.end_section();
    Ok(())
}

fn v3(v: &Vector3<f64>, d: usize) -> String {
    format!("{}, {}, {}", num(v.x, d), num(v.y, d), num(v.z, d))
}

fn round_trip_table(page: &mut Page, r: &RoundTrip, what: &str) {
    page.table(&Table {
        id: "round-trip",
        caption: what,
        header: vec!["measure".into(), "value".into()],
        rows: vec![
            vec!["samples inside the limits".into(), r.samples.to_string()],
            vec![
                "recovered by direct kinematics".into(),
                r.recovered.to_string(),
            ],
            vec![
                "largest position error (m)".into(),
                sci(r.max_position_error, 3),
            ],
            vec![
                "largest orientation error (rad)".into(),
                sci(r.max_rotation_error, 3),
            ],
            vec![
                "most Newton iterations".into(),
                r.max_iterations.to_string(),
            ],
        ],
    });
}

/// Three slices of a grid workspace through the cell holding `through`, coloured by
/// `conditioning / max`, with `through` marked; and the least-conditioned cells.
fn workspace_part(
    page: &mut Page,
    name: &str,
    w: &Workspace,
    conditioning: &[f64],
    through: &Vector3<f64>,
    what: &str,
) -> Result<(), CliError> {
    let n = w.resolution;
    let h = w.cell_size();
    let index = |k: usize| {
        let t = (through[k] - w.bounds[k][0]) / h[k];
        (t.max(0.0) as usize).min(n - 1)
    };
    let (cx, cy, cz) = (index(0), index(1), index(2));
    let finite = || conditioning.iter().copied().filter(|v| v.is_finite());
    let max = finite().fold(f64::NEG_INFINITY, f64::max);
    let min = finite().fold(f64::INFINITY, f64::min);
    let span = (max - min).max(f64::MIN_POSITIVE);
    let zoom = w.reachable_bounds().unwrap_or(w.bounds);
    let names = ["x (m)", "y (m)", "z (m)"];
    let views: [(usize, usize, &str); 3] = [(0, 1, "top"), (0, 2, "front"), (1, 2, "side")];
    let panels: Vec<MapPanel> = views
        .iter()
        .enumerate()
        .map(|(k, &(u, v, title))| {
            let mut cells = Vec::new();
            for i in 0..n {
                for j in 0..n {
                    let (ix, iy, iz) = match k {
                        0 => (i, j, cz),
                        1 => (i, cy, j),
                        _ => (cx, i, j),
                    };
                    let c = conditioning[ix + n * (iy + n * iz)];
                    if c.is_finite() {
                        let p = w.point(ix, iy, iz);
                        cells.push(([p[u], p[v]], (c - min) / span));
                    }
                }
            }
            let normal = 3 - u - v;
            let cut = w.point(cx, cy, cz)[normal];
            MapPanel {
                title: format!(
                    "{name} {title}: {} = {} m",
                    &names[normal][..1],
                    num(cut, 3)
                ),
                axes: [names[u], names[v]],
                ranges: [zoom[u], zoom[v]],
                cell: [h[u], h[v]],
                cells,
                markers: vec![[through[u], through[v]]],
            }
        })
        .collect();
    let svg = maps(&panels).map_err(|e| CliError::Output(format!("workspace plot: {e}")))?;
    page.figure(
        "workspace-slices",
        &svg,
        &format!("Slices of the sampled workspace through the home position (cross), coloured by {what} (dark {}, yellow {}: the range over the reachable cells).", sci(min, 3), sci(max, 3)),
    );
    let mut order: Vec<usize> = (0..conditioning.len())
        .filter(|&i| conditioning[i].is_finite())
        .collect();
    order.sort_by(|&a, &b| conditioning[a].total_cmp(&conditioning[b]).then(a.cmp(&b)));
    page.table(&Table {
        id: "singular-configurations",
        caption: &format!("The {LISTED} least-conditioned reachable cells ({what})"),
        header: vec!["position (m)".into(), "conditioning".into()],
        rows: order
            .iter()
            .take(LISTED)
            .map(|&i| {
                let p = w.point(i % n, (i / n) % n, i / (n * n));
                vec![v3(&p, 4), sci(conditioning[i], 3)]
            })
            .collect(),
    });
    Ok(())
}

fn stewart(
    page: &mut Page,
    p: &StewartPlatform,
    resolution: usize,
    seed: u64,
    lines: &mut Vec<String>,
) -> Result<(), CliError> {
    let home = *p.home();
    page.section("model", "The mechanism");
    let [lmin, lmax] = p.leg_limits();
    let jl = p.joint_limits();
    page.p(&format!(
        "{}: {}. A 6-UPS Stewart-Gough platform: six legs of variable length join base points (base frame) to platform points (platform frame); {}. Leg lengths {}–{} m; joint cone limits universal {}, spherical {} rad; characteristic length {} m (scales rotations in the conditioning).",
        p.name(),
        p.description(),
        if p.shared_platform_points().is_some() {
            "platform points meet in pairs (6-3)"
        } else {
            "six distinct platform points (6-6)"
        },
        num(lmin, 4),
        num(lmax, 4),
        opt(jl.universal, 4),
        opt(jl.spherical, 4),
        num(p.characteristic_length(), 4)
    ));
    page.table(&Table {
        id: "stewart-geometry",
        caption: "Attachment points (m)",
        header: vec!["leg".into(), "base point".into(), "platform point".into()],
        rows: (0..6)
            .map(|i| {
                vec![
                    (i + 1).to_string(),
                    v3(&p.base_points()[i], 6),
                    v3(&p.platform_points()[i], 6),
                ]
            })
            .collect(),
    });
    let xyz_rpy = pose_to_xyz_rpy(&home);
    let ik = stewart_ik(p, &home)?;
    page.table(&Table {
        id: "home-pose",
        caption: "Home pose (x, y, z m; roll, pitch, yaw rad) and its leg lengths by inverse kinematics (m)",
        header: vec!["quantity".into(), "value".into()],
        rows: vec![
            vec![
                "pose".into(),
                xyz_rpy.iter().map(|v| num(*v, 6)).collect::<Vec<_>>().join(", "),
            ],
            vec![
                "leg lengths".into(),
                ik.lengths.iter().map(|v| num(*v, 6)).collect::<Vec<_>>().join(", "),
            ],
        ],
    });
    page.figure(
        "sketch",
        &render::parallel::stewart(p, &home, &format!("{} at home", p.name())),
        "The platform at its home pose in three orthographic views: base (grey), platform (blue), legs (orange).",
    );
    page.end_section();

    page.section("kinematics", "Kinematics check");
    let trip = stewart_round_trip(p, ROUND_TRIPS, seed)?;
    round_trip_table(
        page,
        &trip,
        "Round trip over seeded poses within ±2 cm and ±3° of home: leg lengths by IK, then Newton's direct kinematics from a guess 3 mm and 1° off",
    );
    let all = stewart_fk_all(p, &ik.lengths, &AllSolutionsSettings::default())?;
    let within = all.assemblies.iter().filter(|a| a.within_limits).count();
    let residual = all
        .assemblies
        .iter()
        .map(|a| a.residual)
        .fold(0.0, f64::max);
    page.table(&Table {
        id: "assemblies",
        caption: "Every assembly for the home leg lengths",
        header: vec!["measure".into(), "value".into()],
        rows: vec![
            vec!["method".into(), all.method.name().to_string()],
            vec![
                "complex solutions".into(),
                all.complex_solutions.to_string(),
            ],
            vec!["real assemblies".into(), all.assemblies.len().to_string()],
            vec!["within the limits".into(), within.to_string()],
            vec!["largest leg residual (m)".into(), sci(residual, 3)],
        ],
    });
    let s = stewart_singularity(p, &home)?;
    page.p(&format!(
        "At home: det J = {} m³, homogeneous Jacobian σ_min = {}, σ_max = {}, inverse condition {}{}.",
        sci(s.det, 4),
        sci(s.sigma_min, 4),
        sci(s.sigma_max, 4),
        sci(s.inverse_condition, 4),
        if s.singular { " (singular)" } else { "" }
    ));
    page.end_section();

    page.section(
        "workspace",
        "Constant-orientation workspace and conditioning",
    );
    let orientation: Rotation3<f64> = home.rotation;
    let settings = WorkspaceSettings {
        resolution,
        bounds: None,
    };
    let w = stewart_workspace(p, &orientation, &settings)?;
    let progress = bar(resolution.pow(3));
    let c = stewart_conditioning(p, &orientation, &w, &|d| progress.set_position(d as u64))?;
    progress.finish_and_clear();
    page.p(&format!(
        "Positions of the platform centre reachable at the home orientation with every leg and joint within its limits, on a {resolution}³ grid: volume {} m³ ({} of {} cells).",
        num(w.volume, 5),
        w.reachable_cells,
        resolution.pow(3)
    ));
    workspace_part(
        page,
        p.name(),
        &w,
        &c,
        &home.translation.vector,
        "the inverse condition number of the homogeneous Jacobian",
    )?;
    page.end_section();
    lines.push(format!(
        "kinematics: {} of {} round trips recovered (max error {:.1e} m), {} assemblies at home",
        trip.recovered,
        trip.samples,
        trip.max_position_error,
        all.assemblies.len()
    ));
    lines.push(format!(
        "workspace: {resolution}³ cells, volume {:.5} m³",
        w.volume
    ));
    Ok(())
}

fn delta(
    page: &mut Page,
    d: &DeltaRobot,
    resolution: usize,
    seed: u64,
    lines: &mut Vec<String>,
) -> Result<(), CliError> {
    let home = *d.home();
    page.section("model", "The mechanism");
    let [amin, amax] = d.angle_limits();
    page.p(&format!(
        "{}: {}. A Clavel delta: three rotary actuators on the base, each driving an upper arm; parallelogram lower arms carry a platform that translates without rotating.",
        d.name(),
        d.description()
    ));
    let ik = delta_ik(d, &home)?;
    page.table(&Table {
        id: "delta-geometry",
        caption: "Dimensions (m), actuator range and home (rad, m)",
        header: vec!["quantity".into(), "value".into()],
        rows: vec![
            vec!["base radius".into(), num(d.base_radius(), 6)],
            vec!["platform radius".into(), num(d.platform_radius(), 6)],
            vec!["upper arm".into(), num(d.upper_arm(), 6)],
            vec!["lower arm".into(), num(d.lower_arm(), 6)],
            vec![
                "actuator range".into(),
                format!("{}, {}", num(amin, 6), num(amax, 6)),
            ],
            vec!["home position".into(), v3(&home, 6)],
            vec![
                "home actuator angles".into(),
                ik.angles
                    .iter()
                    .map(|v| num(*v, 6))
                    .collect::<Vec<_>>()
                    .join(", "),
            ],
        ],
    });
    page.figure(
        "sketch",
        &render::parallel::delta(d, &ik.angles, &home, &format!("{} at home", d.name())),
        "The delta at its home position in three orthographic views.",
    );
    page.end_section();

    page.section("kinematics", "Kinematics check");
    let trip = delta_round_trip(d, ROUND_TRIPS, seed)?;
    round_trip_table(
        page,
        &trip,
        "Round trip over seeded positions within ±0.3 m (x, y), ±0.2 m (z) of home: actuator angles by IK, then the closed-form direct kinematics",
    );
    let j = delta_jacobian(d, &ik.angles, &home)?;
    page.p(&format!(
        "At home: parallel-singularity distance {}, serial-singularity distance {}.",
        sci(j.parallel_distance, 4),
        sci(j.serial_distance, 4)
    ));
    page.end_section();

    page.section("workspace", "Workspace and conditioning");
    let settings = WorkspaceSettings {
        resolution,
        bounds: None,
    };
    let w = delta_workspace(d, &settings)?;
    let progress = bar(resolution.pow(3));
    let c = delta_conditioning(d, &w, &|k| progress.set_position(k as u64))?;
    progress.finish_and_clear();
    page.p(&format!(
        "Platform positions reachable with every actuator within its range, on a {resolution}³ grid: volume {} m³ ({} of {} cells).",
        num(w.volume, 5),
        w.reachable_cells,
        resolution.pow(3)
    ));
    workspace_part(
        page,
        d.name(),
        &w,
        &c,
        &home,
        "the smaller of the parallel and serial singularity distances",
    )?;
    page.end_section();
    lines.push(format!(
        "kinematics: {} of {} round trips recovered (max error {:.1e} m)",
        trip.recovered, trip.samples, trip.max_position_error
    ));
    lines.push(format!(
        "workspace: {resolution}³ cells, volume {:.5} m³",
        w.volume
    ));
    Ok(())
}
