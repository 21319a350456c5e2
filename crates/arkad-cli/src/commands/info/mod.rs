//! `arkad info`: the model, its DH table or joint list, limits and masses, its SRDF; with
//! `--q`, the pose of every joint frame; with `--geometry`, each link's visual and collision
//! elements (`geometry.rs`); with `--export`, the model as TOML or URDF (for a xacro
//! description without --ee, --group, --tool, --payload or --gravity, its expansion).

mod geometry;

use arkad::kinematics::redundancy_class;
use arkad::kinematics::{forward_kinematics, update_frames};
use arkad::model::toml::to_toml_string;
use arkad::model::urdf::to_urdf_string;
use arkad::Model;
use serde_json::{json, Value};

use crate::args::{configuration, show_joint_value, OutputFormat, RobotArgs};
use crate::joints::JointNames;
use crate::output::{check_output_files, clean, opt, print_json, rows, PoseSummary};
use crate::{CliError, CliResult};

/// Export formats.
#[derive(Clone, Copy, clap::ValueEnum)]
enum Format {
    Toml,
    Urdf,
}

/// Options of `arkad info`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Also compute the pose of every joint frame at this configuration.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "state")]
    q: Option<String>,
    /// As --q, a group state of the SRDF.
    #[arg(long)]
    state: Option<String>,
    /// List each link's visual and collision elements (reading the mesh files) instead of
    /// the summary.
    #[arg(long, conflicts_with = "export")]
    geometry: bool,
    /// Read and print angles in degrees.
    #[arg(long)]
    deg: bool,
    /// Write the model as a description instead of printing the summary.
    #[arg(long, value_enum)]
    export: Option<Format>,
    /// With --export: the file to write (standard output without it).
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// The task's degrees of freedom for the redundancy class (default: the whole operational
    /// space of the structure, e.g. 6 for a spatial arm).
    #[arg(long)]
    task_dof: Option<usize>,
    #[command(flatten)]
    output: OutputFormat,
    #[command(flatten)]
    names: JointNames,
}

/// Prints or exports the model.
pub fn run(args: Args) -> CliResult {
    check_output_files([("--out", args.out.as_deref())])?;
    if args.geometry {
        let loaded = args.robot.load_with_meshes(args.deg)?;
        return geometry::print_geometry(&loaded.model, &loaded.warnings, args.output.json);
    }
    let loaded = args.robot.load(args.deg)?;
    let (model, expansion) = (loaded.model, loaded.expansion);
    if let Some(format) = args.export {
        let text = match (format, expansion) {
            (Format::Toml, _) => to_toml_string(&model),
            // A xacro description as written: its expansion, what ROS's xacro would print.
            (Format::Urdf, Some(urdf)) if args.robot.is_unmodified() => urdf,
            (Format::Urdf, _) => to_urdf_string(&model),
        };
        return match &args.out {
            Some(path) => std::fs::write(path, text)
                .map_err(|e| CliError::Output(format!("--out {}: {e}", path.display()))),
            None => {
                out!("{text}")?;
                Ok(())
            }
        };
    }
    let q = match (&args.q, &args.state) {
        (None, None) => None,
        (q, state) => Some(configuration(
            &model,
            q.as_deref(),
            state.as_deref(),
            args.deg,
        )?),
    };
    let redundancy = redundancy_class(&model, args.task_dof)?;
    if args.output.json {
        let mut v = info_json(&model, q.as_deref());
        v["srdf"] = geometry::semantics_json(&model);
        v["redundancy"] = json!({
            "class": redundancy.class.name(),
            "joints": redundancy.joints,
            "task_space": redundancy.task_space.to_string(),
            "task_dof": redundancy.task_dof,
            "degree": redundancy.degree,
        });
        args.names.apply(&model, &mut v, &["q"]);
        return print_json(&v);
    }
    print_summary(&model, args.deg)?;
    geometry::print_semantics(&model)?;
    outln!(
        "redundancy: {} for a {}-DOF task ({} joints, operational space {}; degree {})",
        redundancy.class,
        redundancy.task_dof,
        redundancy.joints,
        redundancy.task_space,
        redundancy.degree
    )?;
    if let Some(q) = q {
        print_poses(&model, &q, args.deg)?;
    }
    Ok(())
}

fn angle_unit(deg: bool) -> &'static str {
    if deg {
        "deg"
    } else {
        "rad"
    }
}

fn print_summary(model: &Model, deg: bool) -> CliResult {
    let k = |v: f64| if deg { v.to_degrees() } else { v };
    outln!("{}: {}", model.name(), model.description())?;
    let ee = &model.frames()[model.ee_frame()].name;
    let g = model.gravity();
    outln!(
        "{} joints, end effector {ee}, gravity [{}, {}, {}] m/s², total mass {:.4} kg",
        model.nq(),
        g.x,
        g.y,
        g.z,
        model.total_mass()
    )?;
    if let Some(dh) = model.dh() {
        let formula = match dh.convention {
            arkad::model::DhConvention::Standard => "A = Rz(θ)·Tz(d)·Tx(a)·Rx(α)",
            arkad::model::DhConvention::Modified => "A = Rx(α)·Tx(a)·Rz(θ)·Tz(d)",
        };
        outln!(
            "\n{} DH table ({formula}; lengths in m, angles in {}):",
            dh.convention.name(),
            angle_unit(deg)
        )?;
        outln!(
            "{:>3} {:<9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10} {:>10}",
            "j",
            "type",
            "a",
            "alpha",
            "d",
            "theta",
            "offset",
            "qmin",
            "qmax"
        )?;
        for (i, l) in dh.links.iter().enumerate() {
            let (lo, hi) = (
                show_joint_value(model, i, l.limits.lower, deg),
                show_joint_value(model, i, l.limits.upper, deg),
            );
            outln!(
                "{:>3} {:<9} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>10.4} {:>10.4}{}",
                i + 1,
                l.kind.name(),
                l.a,
                k(l.alpha),
                l.d,
                k(l.theta),
                show_joint_value(model, i, l.offset, deg),
                lo,
                hi,
                if l.flip { "  (flipped)" } else { "" }
            )?;
        }
        if dh.links.iter().any(|l| l.beta != 0.0) {
            let betas: Vec<String> = dh
                .links
                .iter()
                .map(|l| format!("{:.6}", k(l.beta)))
                .collect();
            outln!("Hayati β about y per row: {}", betas.join(", "))?;
        }
    } else {
        outln!("\njoints (root to tip):")?;
        outln!(
            "{:>3} {:<24} {:<9} {:<24} {:>10} {:>10} {:>8} {:>8}",
            "j",
            "name",
            "type",
            "axis (joint frame)",
            "qmin",
            "qmax",
            "qd max",
            "effort"
        )?;
        for k_ in 0..model.nq() {
            let j = model.dof_joint(k_);
            let a = j.axis();
            outln!(
                "{:>3} {:<24} {:<9} {:<24} {:>10.4} {:>10.4} {:>8} {:>8}",
                k_ + 1,
                j.name,
                j.kind.name(),
                format!("[{:.3}, {:.3}, {:.3}]", clean(a.x), clean(a.y), clean(a.z)),
                show_joint_value(model, k_, j.limits.lower, deg),
                show_joint_value(model, k_, j.limits.upper, deg),
                opt(j.limits.velocity),
                opt(j.limits.effort),
            )?;
        }
    }
    outln!("\ndynamics (body inertias in the joint frames; drive parameters motor side):")?;
    outln!(
        "{:>3} {:>9} {:>26} {:>10} {:>9} {:>10} {:>18}",
        "j",
        "m (kg)",
        "centre of mass (m)",
        "Jm",
        "G",
        "B",
        "Tc"
    )?;
    let bodies = model.body_inertias();
    for (i, j) in model.joints().iter().enumerate() {
        let b = &bodies[i];
        let d = &j.drive;
        outln!(
            "{:>3} {:>9.4} {:>26} {:>10.3e} {:>9.4} {:>10.3e} {:>18}",
            i + 1,
            b.mass,
            format!(
                "[{:.4}, {:.4}, {:.4}]",
                clean(b.com.x),
                clean(b.com.y),
                clean(b.com.z)
            ),
            d.motor_inertia,
            d.gear_ratio,
            d.viscous,
            format!("[{}, {}]", d.coulomb[0], d.coulomb[1])
        )?;
    }
    Ok(())
}

fn print_poses(model: &Model, q: &[f64], deg: bool) -> CliResult {
    for w in model.limit_violations(q) {
        eprintln!("warning: {w}");
    }
    let mut data = model.data();
    forward_kinematics(model, &mut data, q)?;
    update_frames(model, &mut data);
    outln!(
        "\nat q = [{}] ({}):",
        (0..q.len())
            .map(|k| format!("{:.4}", show_joint_value(model, k, q[k], deg)))
            .collect::<Vec<_>>()
            .join(", "),
        angle_unit(deg)
    )?;
    outln!(
        "{:<24} {:>10} {:>10} {:>10}",
        "frame",
        "x (m)",
        "y (m)",
        "z (m)"
    )?;
    for (k, pose) in data.joint_poses(model).enumerate() {
        let name = &model.frames()[model.link_frames()[k]].name;
        let p = pose.translation.vector;
        outln!(
            "{name:<24} {:>10.5} {:>10.5} {:>10.5}",
            clean(p.x),
            clean(p.y),
            clean(p.z)
        )?;
    }
    outln!("\nend-effector pose:")?;
    out!(
        "{}",
        PoseSummary::new(&data.world_from_ee, deg).to_text(deg)
    )?;
    Ok(())
}

fn info_json(model: &Model, q: Option<&[f64]>) -> Value {
    let joints: Vec<Value> = (0..model.nq())
        .map(|k| {
            let j = model.dof_joint(k);
            let l = &j.limits;
            let lim = |v: f64| if v.is_finite() { json!(v) } else { Value::Null };
            json!({
                "name": j.name,
                "type": j.kind.name(),
                "axis": [j.axis().x, j.axis().y, j.axis().z],
                "lower": lim(l.lower),
                "upper": lim(l.upper),
                "velocity": l.velocity,
                "acceleration": l.acceleration,
                "jerk": l.jerk,
                "effort": l.effort,
                "motor_inertia": j.drive.motor_inertia,
                "gear_ratio": j.drive.gear_ratio,
                "viscous": j.drive.viscous,
                "coulomb": j.drive.coulomb,
            })
        })
        .collect();
    let bodies: Vec<Value> = model
        .body_inertias()
        .iter()
        .map(|b| json!({"mass": b.mass, "com": [b.com.x, b.com.y, b.com.z]}))
        .collect();
    let mut v = json!({
        "name": model.name(),
        "description": model.description(),
        "nq": model.nq(),
        "ee_frame": model.frames()[model.ee_frame()].name,
        "tool": rows(model.tool()),
        "gravity": [model.gravity().x, model.gravity().y, model.gravity().z],
        "total_mass": model.total_mass(),
        "joints": joints,
        "bodies": bodies,
    });
    if let Some(dh) = model.dh() {
        let links: Vec<Value> = dh
            .links
            .iter()
            .map(|l| json!({"joint": l.kind.name(), "a": l.a, "alpha": l.alpha, "d": l.d, "theta": l.theta, "beta": l.beta, "offset": l.offset, "flip": l.flip}))
            .collect();
        v["dh"] =
            json!({"convention": dh.convention.name(), "links": links, "base": rows(&dh.base)});
    }
    if let Some(q) = q {
        let mut data = model.data();
        if forward_kinematics(model, &mut data, q).is_ok() {
            update_frames(model, &mut data);
            v["q"] = json!(q);
            v["joint_poses"] = json!(data.joint_poses(model).map(rows).collect::<Vec<_>>());
            v["ee_pose"] = json!(rows(&data.world_from_ee));
            v["warnings"] = json!(model.limit_violations(q));
        }
    }
    v
}
