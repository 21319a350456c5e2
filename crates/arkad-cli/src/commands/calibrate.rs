//! `arkad calibrate ROBOT --data poses.csv [--positions-only] --out calibrated.toml`: kinematic
//! calibration (`arkad::calibration`) of a DH robot from measured tool poses or positions.
//!
//! The CSV header is exactly `q1,…,qn,x,y,z` or `q1,…,qn,x,y,z,r11,…,r33` (metres, radians;
//! the rotation row by row); the joint columns may come in any order and be headed by joint
//! name (`q:NAME`, as `--simulate --names` writes them). Data without the rotation columns are position data whether or not
//! `--positions-only` is given; with it, measured rotations are ignored. `--out` writes the
//! calibrated robot as a DH-form TOML description (rows with Hayati's `beta`, corrected `base`
//! and `tool`), which every command reads, `arkad eval` included. `--select N` recommends the
//! N measured poses with the best observability (greedy, `O1`); `--validate FILE` reports the
//! errors before and after on other measured poses.
//!
//! `--simulate N` makes synthetic data instead of reading them: N random configurations of
//! ROBOT with errors drawn uniformly in ±`--length-error` (m) and ±`--angle-error` (deg), noise
//! `--position-sigma` / `--orientation-sigma`, seeded by `--seed`; it writes the CSV to `--data`
//! and the true (perturbed) robot to `--out`, as many validation poses to `--validate`, and
//! prints the true errors. Try it:
//!
//! ```text
//! arkad calibrate puma560 --simulate 60 --data poses.csv --validate check.csv --out truth.toml
//! arkad calibrate puma560 --data poses.csv --validate check.csv --out calibrated.toml
//! ```
//!
//! JSON: `"robot"`, `"poses"`, `"kind"` (`"pose"`/`"position"`), `"status"` (`converged`,
//! `max_iterations`, `stalled`, `failed`), `"iterations"`, `"unit_weight_sigma"`,
//! `"parameters"` (list of `{"name", "unit", "nominal", "calibrated", "error", "std",
//! "identified"}`), `"unidentifiable"` (list of `{"name", "reason", "same_effect_as"}`),
//! `"rms_position_before"`, `"rms_position_after"`, `"max_position_before"`,
//! `"max_position_after"` (m), `"rms_orientation_before"`, `"rms_orientation_after"` (rad, null
//! for position data), `"observability_index"` (Borm & Menq O1), `"min_singular_value"` (O3),
//! `"condition_number"`, `"out"`, and with `--select` `"selection"` (`{"rows", "observability_index",
//! "min_singular_value", "first_rows_observability_index"}`, rows 1-based data lines), and with
//! `--validate` `"validation"` (`{"poses", "rms_position_before", "rms_position_after",
//! "max_position_before", "max_position_after", "rms_orientation_before",
//! "rms_orientation_after"}`).
//! With `--simulate`: `"robot"`, `"poses"`, `"kind"`, `"data"`, `"out"`, `"errors"` (list of
//! `{"name", "unit", "error"}`).
//!
//! Exit codes: 2 for bad input (a malformed CSV names the file and line, a URDF robot is not
//! supported); 3 only when the iteration failed without a usable result (nothing is written).
//! A run that stops at the iteration limit or stalls still writes its result and says so in
//! `status`.

use std::path::PathBuf;

use arkad::calibration::{
    calibrate, residual_rms, select_poses, Calibration, CalibrationModel, CalibrationSettings,
    MeasurementKind,
};
use arkad::calibration::{
    measurements_from_table, measurements_to_csv_with, random_configurations, random_errors,
    simulate_measurements, Measurement,
};
use arkad::model::toml::to_toml_string;
use serde_json::{json, Value};

use crate::args::{check_cap, RobotArgs};
use crate::joints::{read_joint_table, JointNames};
use crate::output::{check_output_files, print_json};
use crate::{CliError, CliResult};

/// Synthetic measurements of `--simulate`: at most this many (calibrations use tens to
/// hundreds; the identification Jacobian holds six rows of every one).
const MAX_SIMULATED_POSES: f64 = 1e5;

/// Options of `arkad calibrate`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Measurements: CSV with header q1,…,qn,x,y,z[,r11,…,r33] or the joints by name,
    /// q:NAME, in any order (written by --simulate).
    #[arg(long)]
    data: PathBuf,
    /// Use the measured positions only (laser tracker), ignoring any rotation columns.
    #[arg(long)]
    positions_only: bool,
    /// Write the calibrated robot (with --simulate: the true robot) as TOML.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Validation measurements (same CSV form, other poses): RMS errors before and after;
    /// with --simulate, write as many validation poses of the same perturbed robot there.
    #[arg(long)]
    validate: Option<PathBuf>,
    /// Recommend the N measured poses that observe the parameters best.
    #[arg(long)]
    select: Option<usize>,
    /// Standard deviation of a measured position coordinate (m): the row weight.
    #[arg(long, default_value_t = 5e-5)]
    position_sigma: f64,
    /// Standard deviation of a measured rotation component (rad): the row weight.
    #[arg(long, default_value_t = 1e-4)]
    orientation_sigma: f64,
    /// Write N synthetic measurements of a randomly perturbed ROBOT to --data instead (at
    /// most 10⁵).
    #[arg(long)]
    simulate: Option<usize>,
    /// --simulate: bound of the length errors (m).
    #[arg(long, default_value_t = 1e-3)]
    length_error: f64,
    /// --simulate: bound of the angle errors (degrees).
    #[arg(long, default_value_t = 0.1)]
    angle_error: f64,
    /// --simulate: random seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    names: JointNames,
}

/// Reads a measurement file of `model`'s joints, headed `q1…` or `q:NAME`.
fn read_measurements(
    path: &std::path::Path,
    model: &arkad::Model,
) -> Result<(Vec<Measurement>, MeasurementKind), CliError> {
    let names = model.dof_names();
    Ok(measurements_from_table(
        &read_joint_table(path, &names)?,
        names.len(),
    )?)
}

fn unit(is_angle: bool) -> &'static str {
    if is_angle {
        "rad"
    } else {
        "m"
    }
}

fn kind_name(kind: MeasurementKind) -> &'static str {
    match kind {
        MeasurementKind::Pose => "pose",
        MeasurementKind::Position => "position",
    }
}

fn write(path: &PathBuf, text: &str) -> CliResult {
    std::fs::write(path, text).map_err(|e| CliError::Output(format!("{}: {e}", path.display())))
}

/// Runs `arkad calibrate`.
pub fn run(a: Args) -> CliResult {
    check_output_files([("--out", a.out.as_deref())])?;
    if a.simulate.is_some() {
        // --simulate writes its measurements to --data and --validate.
        check_output_files([
            ("--data", Some(a.data.as_path())),
            ("--validate", a.validate.as_deref()),
        ])?;
    }
    let model = a.robot.load(false)?.model;
    let cal = CalibrationModel::new(&model)?;
    let mut settings = CalibrationSettings::default();
    settings.scaling.position_sigma = a.position_sigma;
    settings.scaling.orientation_sigma = a.orientation_sigma;
    settings.validate()?;
    if let Some(n) = a.simulate {
        check_cap(
            "--simulate",
            n,
            n as f64,
            "measurements",
            MAX_SIMULATED_POSES,
        )?;
        return simulate(&a, &model, &cal, &settings, n);
    }
    let (data, file_kind) = read_measurements(&a.data, &model)?;
    let kind = if a.positions_only {
        MeasurementKind::Position
    } else {
        file_kind
    };
    // The solver's errors are about the measurements: say which file they came from.
    let c = calibrate(&cal, &data, kind, &settings)
        .map_err(|e| CliError::Input(format!("--data {}: {e}", a.data.display())))?;
    if !c.status.usable() {
        return Err(CliError::NoSolution(format!(
            "calibration failed after {} iterations (non-finite cost): nothing written",
            c.iterations
        )));
    }
    let validation = match &a.validate {
        None => None,
        Some(path) => {
            let (val, val_kind) = read_measurements(path, &model)?;
            if kind == MeasurementKind::Pose && val_kind == MeasurementKind::Position {
                return Err(CliError::Input(format!(
                    "{}: validation data have no rotations but the calibration used poses",
                    path.display()
                )));
            }
            let zero = vec![0.0; cal.parameters().len()];
            Some((
                val.len(),
                residual_rms(&cal, &zero, &val, kind)?,
                residual_rms(&cal, &c.errors, &val, kind)?,
            ))
        }
    };
    let selection = match a.select {
        None => None,
        Some(n) => {
            let zero = vec![0.0; cal.parameters().len()];
            let qs: Vec<Vec<f64>> = data.iter().map(|m| m.q.clone()).collect();
            let s = select_poses(
                &cal,
                &zero,
                &qs,
                n,
                &c.identifiability.identifiable,
                kind,
                &settings.scaling,
            )?;
            let first = arkad::calibration::identifiability(
                &cal,
                &zero,
                &qs[..n],
                kind,
                &settings.scaling,
            )?;
            Some((s, first.observability_index))
        }
    };
    if let Some(out) = &a.out {
        let calibrated = cal.model(&c.errors)?.with_description(format!(
            "{} — calibrated by arkad calibrate from {}",
            model.description(),
            a.data.display()
        ));
        write(out, &to_toml_string(&calibrated))?;
    }
    if a.json {
        let mut v = report_json(&a, &cal, &c, kind, data.len(), selection);
        if let Some((n, before, after)) = validation {
            v["validation"] = json!({
                "poses": n,
                "rms_position_before": before.position,
                "rms_position_after": after.position,
                "max_position_before": before.max_position,
                "max_position_after": after.max_position,
                "rms_orientation_before": before.orientation,
                "rms_orientation_after": after.orientation,
            });
        }
        return print_json(&v);
    }
    report(&a, &cal, &c, kind, data.len(), selection)?;
    if let Some((n, before, after)) = validation {
        let rot =
            |v: Option<f64>| v.map_or(String::new(), |v| format!(", orientation {v:.3e} rad"));
        outln!(
            "\nvalidation on {n} other poses: RMS before position {:.3e} m{} (max {:.3e} m)",
            before.position,
            rot(before.orientation),
            before.max_position
        )?;
        outln!(
            "                              RMS after  position {:.3e} m{} (max {:.3e} m)",
            after.position,
            rot(after.orientation),
            after.max_position
        )?;
    }
    Ok(())
}

fn report_json(
    a: &Args,
    cal: &CalibrationModel,
    c: &Calibration,
    kind: MeasurementKind,
    poses: usize,
    selection: Option<(arkad::calibration::PoseSelection, f64)>,
) -> Value {
    let params: Vec<Value> = cal
        .parameters()
        .iter()
        .enumerate()
        .map(|(k, p)| {
            json!({"name": p.name, "unit": unit(p.is_angle), "nominal": p.nominal,
                "calibrated": p.nominal + c.errors[k], "error": c.errors[k], "std": c.std[k],
                "identified": c.std[k].is_some()})
        })
        .collect();
    let lost: Vec<Value> = c
        .identifiability
        .unidentifiable
        .iter()
        .map(|u| {
            let same: Vec<&str> = u
                .same_effect_as
                .iter()
                .map(|&(k, _)| cal.parameters()[k].name.as_str())
                .collect();
            json!({"name": cal.parameters()[u.parameter].name, "reason": u.reason, "same_effect_as": same})
        })
        .collect();
    let id = &c.identifiability;
    let mut v = json!({
        "robot": a.robot.robot,
        "poses": poses,
        "kind": kind_name(kind),
        "status": c.status.name(),
        "iterations": c.iterations,
        "unit_weight_sigma": c.unit_weight_sigma,
        "parameters": params,
        "unidentifiable": lost,
        "rms_position_before": c.before.position,
        "rms_position_after": c.after.position,
        "max_position_before": c.before.max_position,
        "max_position_after": c.after.max_position,
        "rms_orientation_before": c.before.orientation,
        "rms_orientation_after": c.after.orientation,
        "observability_index": id.observability_index,
        "min_singular_value": id.min_singular_value,
        "condition_number": id.condition_number,
        "out": a.out.as_ref().map(|p| p.display().to_string()),
    });
    if let Some((s, first)) = selection {
        v["selection"] = json!({
            "rows": s.indices.iter().map(|i| i + 1).collect::<Vec<_>>(),
            "observability_index": s.observability_index,
            "min_singular_value": s.min_singular_value,
            "first_rows_observability_index": first,
        });
    }
    v
}

fn report(
    a: &Args,
    cal: &CalibrationModel,
    c: &Calibration,
    kind: MeasurementKind,
    poses: usize,
    selection: Option<(arkad::calibration::PoseSelection, f64)>,
) -> CliResult {
    let id = &c.identifiability;
    outln!(
        "calibrate {}: {poses} {} measurements, {} of {} parameters identifiable",
        a.robot.robot,
        kind_name(kind),
        id.identifiable.len(),
        cal.parameters().len()
    )?;
    outln!(
        "status {} after {} iterations, unit-weight σ {:.3}",
        c.status.name(),
        c.iterations,
        c.unit_weight_sigma
    )?;
    let rot = |v: Option<f64>| v.map_or(String::new(), |v| format!(", orientation {v:.3e} rad"));
    outln!(
        "residual RMS before: position {:.3e} m{} (max {:.3e} m)",
        c.before.position,
        rot(c.before.orientation),
        c.before.max_position
    )?;
    outln!(
        "residual RMS after:  position {:.3e} m{} (max {:.3e} m)",
        c.after.position,
        rot(c.after.orientation),
        c.after.max_position
    )?;
    outln!(
        "observability: O1 (Borm & Menq) {:.4}, O3 (smallest singular value) {:.4}, condition {:.1}",
        id.observability_index,
        id.min_singular_value,
        id.condition_number
    )?;
    outln!(
        "\n{:<14} {:>4} {:>14} {:>14} {:>12} {:>10}",
        "parameter",
        "unit",
        "nominal",
        "calibrated",
        "error",
        "std"
    )?;
    for (k, p) in cal.parameters().iter().enumerate() {
        let Some(std) = c.std[k] else { continue };
        outln!(
            "{:<14} {:>4} {:>14.8} {:>14.8} {:>12.4e} {:>10.2e}",
            p.name,
            unit(p.is_angle),
            p.nominal,
            p.nominal + c.errors[k],
            c.errors[k],
            std
        )?;
    }
    if !id.unidentifiable.is_empty() {
        outln!("\nnot identifiable from these measurements (held at nominal):")?;
        for u in &id.unidentifiable {
            outln!("  {:<14} {}", cal.parameters()[u.parameter].name, u.reason)?;
        }
    }
    if let Some((s, first)) = selection {
        let rows: Vec<String> = s.indices.iter().map(|i| (i + 1).to_string()).collect();
        outln!(
            "\nrecommended {} poses (data rows): {}\n  O1 {:.4} (the first {} rows: {:.4}), O3 {:.4}",
            s.indices.len(),
            rows.join(","),
            s.observability_index,
            s.indices.len(),
            first,
            s.min_singular_value
        )?;
    }
    if let Some(out) = &a.out {
        outln!("\nwrote {}", out.display())?;
    }
    Ok(())
}

fn simulate(
    a: &Args,
    model: &arkad::Model,
    cal: &CalibrationModel,
    settings: &CalibrationSettings,
    n: usize,
) -> CliResult {
    if n == 0 {
        return Err(CliError::Input("--simulate: need at least one pose".into()));
    }
    for (what, v) in [
        ("--length-error", a.length_error),
        ("--angle-error", a.angle_error),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(CliError::Input(format!(
                "{what}: {v} must be finite and ≥ 0"
            )));
        }
    }
    let kind = if a.positions_only {
        MeasurementKind::Position
    } else {
        MeasurementKind::Pose
    };
    let qs = random_configurations(model, n, a.seed);
    let truth = random_errors(cal, a.length_error, a.angle_error.to_radians(), a.seed + 1);
    let data = simulate_measurements(
        cal,
        &truth,
        &qs,
        kind,
        settings.scaling.position_sigma,
        settings.scaling.orientation_sigma,
        a.seed + 2,
    )?;
    let names = model.dof_names();
    let headings = a.names.headings(&names);
    write(&a.data, &measurements_to_csv_with(&data, kind, headings))?;
    if let Some(path) = &a.validate {
        let qv = random_configurations(model, n, a.seed + 3);
        let val = simulate_measurements(
            cal,
            &truth,
            &qv,
            kind,
            settings.scaling.position_sigma,
            settings.scaling.orientation_sigma,
            a.seed + 4,
        )?;
        write(path, &measurements_to_csv_with(&val, kind, headings))?;
    }
    if let Some(out) = &a.out {
        let t = cal.model(&truth)?.with_description(format!(
            "{} with simulated errors (arkad calibrate --simulate, seed {})",
            model.description(),
            a.seed
        ));
        write(out, &to_toml_string(&t))?;
    }
    if a.json {
        let errors: Vec<Value> = cal
            .parameters()
            .iter()
            .zip(&truth)
            .map(|(p, e)| json!({"name": p.name, "unit": unit(p.is_angle), "error": e}))
            .collect();
        return print_json(&json!({
            "robot": a.robot.robot, "poses": n, "kind": kind_name(kind),
            "data": a.data.display().to_string(),
            "out": a.out.as_ref().map(|p| p.display().to_string()),
            "errors": errors,
        }));
    }
    outln!(
        "wrote {n} simulated {} measurements of {} to {} (noise {} m, {} rad)",
        kind_name(kind),
        a.robot.robot,
        a.data.display(),
        settings.scaling.position_sigma,
        settings.scaling.orientation_sigma
    )?;
    if let Some(path) = &a.validate {
        outln!("wrote {n} validation measurements to {}", path.display())?;
    }
    if let Some(out) = &a.out {
        outln!("wrote the true robot to {}", out.display())?;
    }
    outln!("true errors:")?;
    for (p, e) in cal.parameters().iter().zip(&truth) {
        outln!("  {:<14} {:>12.4e} {}", p.name, e, unit(p.is_angle))?;
    }
    Ok(())
}
