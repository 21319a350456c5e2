//! `arkad jacobian`: the end-effector Jacobian at a configuration, geometric in one of three
//! reference frames or analytical for an orientation representation; and the differential
//! kinematics keys of `arkad eval`.

use arkad::kinematics::{
    compute_ee_jacobian, compute_ee_jacobian_dot, ee_analytic_jacobian, ee_jacobian,
    forward_kinematics, manipulability, Orientation, ReferenceFrame, TaskSpace,
};
use arkad::model::JointKind;
use arkad::{Data, Model};
use nalgebra::{DVectorView, Matrix6xX, Vector6};
use serde_json::{json, Map, Value};

use crate::args::{Configuration, OutputFormat, RobotArgs};
use crate::output::{clean, print_json};
use crate::{CliError, CliResult};

/// Options of `arkad jacobian`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    config: Configuration,
    /// Reference frame of the twist: aligned (end-effector origin, world axes), local
    /// (end-effector axes) or world (spatial twist).
    #[arg(long, default_value = "aligned")]
    frame: String,
    /// Analytical Jacobian for an orientation representation: an Euler sequence such as zyz
    /// (intrinsic) or extrinsic-xyz, rpy, or rotvec. Uses the world-aligned frame.
    #[arg(long)]
    analytic: Option<String>,
    /// Read q and print the orientation angles in degrees (the Jacobian stays per radian).
    #[arg(long)]
    deg: bool,
    #[command(flatten)]
    output: OutputFormat,
}

/// The rows of a 6 × n matrix as nested lists (row-major, as `arkad eval` writes matrices).
pub fn matrix_rows(m: &Matrix6xX<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// Prints a 6 × n matrix with labelled rows and the configuration names as columns.
pub fn print_matrix(model: &Model, m: &Matrix6xX<f64>, row_names: &[&str; 6]) -> CliResult {
    let names = model.dof_names();
    let header: Vec<String> = names
        .iter()
        .map(|n| format!("{:>12}", truncate(n, 12)))
        .collect();
    outln!("{:>8} {}", "", header.join(" "))?;
    for (r, name) in row_names.iter().enumerate() {
        let row: Vec<String> = m
            .row(r)
            .iter()
            .map(|v| format!("{:>12.6}", clean(*v)))
            .collect();
        outln!("{name:>8} {}", row.join(" "))?;
    }
    Ok(())
}

fn truncate(s: &str, n: usize) -> &str {
    s.char_indices().nth(n).map_or(s, |(i, _)| &s[..i])
}

/// Joint units per column, `rad` or `m`.
fn column_units(model: &Model) -> String {
    (0..model.nq())
        .map(|k| {
            if model.dof_joint(k).kind == JointKind::Revolute {
                "rad"
            } else {
                "m"
            }
        })
        .collect::<Vec<_>>()
        .join(",")
}

/// Prints the Jacobian.
pub fn run(args: Args) -> CliResult {
    let model = args.robot.load(args.deg)?.model;
    let q = args.config.resolve(&model, args.deg)?;
    let warnings = model.limit_violations(&q);
    let reference: ReferenceFrame = args.frame.parse()?;
    let analytic: Option<Orientation> = args.analytic.as_deref().map(str::parse).transpose()?;
    if analytic.is_some() && reference != ReferenceFrame::LocalWorldAligned {
        return Err(CliError::Input(
            "--analytic uses the world-aligned frame; drop --frame".into(),
        ));
    }
    let mut data = model.data();
    forward_kinematics(&model, &mut data, &q)?;
    let mut j = Matrix6xX::zeros(model.nq());
    let phi = match analytic {
        Some(o) => Some((o, ee_analytic_jacobian(&model, &mut data, o, &mut j)?)),
        None => {
            ee_jacobian(&model, &data, reference, &mut j)?;
            None
        }
    };
    let k = if args.deg {
        180.0 / std::f64::consts::PI
    } else {
        1.0
    };
    if args.output.json {
        let mut v = json!({
            "robot": model.name(),
            "frame": reference.name(),
            "jacobian": matrix_rows(&j),
            "columns": model.dof_names(),
            "warnings": warnings,
        });
        if let Some((o, angles)) = phi {
            v["analytic"] = json!(o.to_string());
            v["angles"] = json!(angles.iter().map(|a| a * k).collect::<Vec<_>>());
        }
        return print_json(&v);
    }
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let what = match (phi, reference) {
        (Some((o, _)), _) => format!("analytical Jacobian ({o} rates), at the end-effector origin"),
        (None, ReferenceFrame::LocalWorldAligned) => {
            "geometric Jacobian at the end-effector origin, world axes".into()
        }
        (None, ReferenceFrame::Local) => {
            "geometric Jacobian at the end-effector origin, end-effector axes".into()
        }
        (None, ReferenceFrame::World) => "spatial Jacobian (world frame)".into(),
    };
    outln!(
        "{} {what}; columns per {}:",
        model.name(),
        column_units(&model)
    )?;
    let rows = if phi.is_some() {
        ["vx", "vy", "vz", "dphi1", "dphi2", "dphi3"]
    } else {
        ["vx", "vy", "vz", "wx", "wy", "wz"]
    };
    print_matrix(&model, &j, &rows)?;
    if let Some((o, angles)) = phi {
        let unit = if args.deg { "deg" } else { "rad" };
        outln!(
            "{o} angles ({unit}): {:.6}  {:.6}  {:.6}",
            angles[0] * k,
            angles[1] * k,
            angles[2] * k
        )?;
    }
    Ok(())
}

/// The differential-kinematics keys of `arkad eval` at `q` (and `qd`, `qdd` when given):
/// `jacobian`, `manipulability`, `singular_values`, and with `qd` `jacobian_dot`, `ee_twist`,
/// and with both `ee_acceleration`. Matrices are row-major nested lists. `batched` is the
/// Jacobian (6 × nq, row-major) when the group's batched call computed it (lines without
/// `qd`: with it, J comes with J̇).
pub fn eval_keys(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: Option<&[f64]>,
    qdd: Option<&[f64]>,
    batched: Option<&[f64]>,
    reply: &mut Map<String, Value>,
) -> Result<(), String> {
    let err = |e: arkad::Error| e.to_string();
    match (qd, batched) {
        (Some(qd), _) => {
            compute_ee_jacobian_dot(model, data, q, qd).map_err(err)?;
        }
        (None, Some(rows)) => {
            let j = &mut data.jacobian.ee;
            for (r, row) in rows.chunks_exact(j.ncols().max(1)).enumerate() {
                for (c, x) in row.iter().enumerate() {
                    j[(r, c)] = *x;
                }
            }
        }
        (None, None) => {
            compute_ee_jacobian(model, data, q).map_err(err)?;
        }
    }
    let j = &data.jacobian.ee;
    data.jacobian.svd.compute(j, TaskSpace::FULL).map_err(err)?;
    reply.insert("jacobian".into(), json!(matrix_rows(j)));
    reply.insert(
        "manipulability".into(),
        json!(manipulability(&data.jacobian.svd)),
    );
    reply.insert(
        "singular_values".into(),
        json!(data.jacobian.svd.singular_values()),
    );
    let Some(qd) = qd else { return Ok(()) };
    let (jd, n) = (&data.jacobian.ee_dot, qd.len());
    let twist: Vector6<f64> = j * DVectorView::from_slice(qd, n);
    reply.insert("jacobian_dot".into(), json!(matrix_rows(jd)));
    reply.insert("ee_twist".into(), json!(twist.as_slice()));
    if let Some(qdd) = qdd {
        let acc: Vector6<f64> =
            j * DVectorView::from_slice(qdd, n) + jd * DVectorView::from_slice(qd, n);
        reply.insert("ee_acceleration".into(), json!(acc.as_slice()));
    }
    Ok(())
}
