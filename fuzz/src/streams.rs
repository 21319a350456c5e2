//! The JSON lines of the batch streams `arkad eval`, `arkad ik --batch` and `arkad otg
//! --batch`, through the library calls each line makes: a line is parsed into the library's
//! inputs the way the command parses it, the calls are made, and every answer of a call that
//! accepted its input is checked.

use std::sync::OnceLock;

use arkad::dynamics::{
    aba, coriolis, crba, friction_torque, gravity, nonlinear_effects, rnea, DynamicsOptions,
};
use arkad::ik::{IkSettings, IkSolver, IkStatus};
use arkad::kinematics::{
    compute_ee_jacobian, compute_ee_jacobian_dot, forward_kinematics, manipulability,
    update_frames, TaskSpace,
};
use arkad::nalgebra::Matrix4;
use arkad::spatial::{Transform, TransformExt};
use arkad::trajectory::otg::{KinematicState, Otg, OtgInput, OtgStatus, OtgTrajectory};
use arkad::Model;
use serde_json::{Map, Value};

use crate::{assert_finite, text};

/// The robot the `eval` and `ik` lines are answered for: the Puma 560, whose built-in has
/// motor inertias and friction (so `eval` reaches every dynamics term) and a closed-form IK.
fn puma() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| match arkad::model::robots::builtin("puma560") {
        Ok(m) => m,
        Err(e) => panic!("the built-in puma560 does not load: {e}"),
    })
}

/// The line as a JSON object, or `None` where the command answers with an error record.
fn object(data: &[u8]) -> Option<Map<String, Value>> {
    match serde_json::from_str(text(data)?) {
        Ok(Value::Object(map)) => Some(map),
        _ => None,
    }
}

/// A list of numbers: `None` when absent, `Err` when it is not one (the command's error).
fn numbers(req: &Map<String, Value>, key: &str) -> Result<Option<Vec<f64>>, ()> {
    let Some(v) = req.get(key) else {
        return Ok(None);
    };
    let list = v.as_array().ok_or(())?;
    list.iter()
        .map(Value::as_f64)
        .collect::<Option<Vec<f64>>>()
        .map(Some)
        .ok_or(())
}

/// A vector key of an `eval` line, of the robot's length.
fn joint_vector(req: &Map<String, Value>, key: &str, n: usize) -> Result<Option<Vec<f64>>, ()> {
    match numbers(req, key)? {
        Some(v) if v.len() != n => Err(()),
        other => Ok(other),
    }
}

/// Target `eval_json`: one line of `arkad eval puma560`; every key of an answered line
/// (pose, Jacobian and its derivative, manipulability, M, g, h, C, friction, rnea, aba) must be
/// finite.
pub fn eval_json(data: &[u8]) {
    let Some(req) = object(data) else { return };
    let model = puma();
    let n = model.nq();
    let (Ok(Some(q)), Ok(qd), Ok(qdd), Ok(tau)) = (
        joint_vector(&req, "q", n),
        joint_vector(&req, "qd", n),
        joint_vector(&req, "qdd", n),
        joint_vector(&req, "tau", n),
    ) else {
        return;
    };
    let mut data = model.data();
    if forward_kinematics(model, &mut data, &q).is_err() {
        return;
    }
    update_frames(model, &mut data);
    assert_finite("eval: ee_pose", data.world_from_ee.to_matrix4().as_slice());
    let jacobian = match &qd {
        Some(qd) => compute_ee_jacobian_dot(model, &mut data, &q, qd).map(|_| ()),
        None => compute_ee_jacobian(model, &mut data, &q).map(|_| ()),
    };
    if jacobian.is_err() {
        return;
    }
    let j = data.jacobian.ee.clone();
    assert_finite("eval: jacobian", j.as_slice());
    if data.jacobian.svd.compute(&j, TaskSpace::FULL).is_ok() {
        assert_finite("eval: singular_values", data.jacobian.svd.singular_values());
        assert_finite(
            "eval: manipulability",
            &[manipulability(&data.jacobian.svd)],
        );
    }
    if qd.is_some() {
        assert_finite("eval: jacobian_dot", data.jacobian.ee_dot.as_slice());
    }
    let o = DynamicsOptions::FULL;
    if let Ok(m) = crba(model, &mut data, &q, &o) {
        assert_finite("eval: M", m.as_slice());
    }
    if let Ok(g) = gravity(model, &mut data, &q) {
        assert_finite("eval: g", g.as_slice());
    }
    let Some(qd) = qd else { return };
    if let Ok(h) = nonlinear_effects(model, &mut data, &q, &qd) {
        assert_finite("eval: h", h.as_slice());
    }
    if let Ok(c) = coriolis(model, &mut data, &q, &qd) {
        assert_finite("eval: C", c.as_slice());
    }
    if let Ok(f) = friction_torque(model, &mut data, &qd, o.friction) {
        assert_finite("eval: friction", f.as_slice());
    }
    if let Some(qdd) = qdd {
        if let Ok(tau) = rnea(model, &mut data, &q, &qd, &qdd, &o) {
            assert_finite("eval: rnea", tau.as_slice());
        }
    }
    if let Some(tau) = tau {
        if let Ok(qdd) = aba(model, &mut data, &q, &qd, &tau, &o) {
            assert_finite("eval: aba", qdd.as_slice());
        }
    }
}

/// The `"pose"` of an `ik --batch` line: a 4×4 list of lists read as the command reads it.
fn pose(req: &Map<String, Value>) -> Option<Transform> {
    let rows = req.get("pose")?.as_array()?;
    if rows.len() != 4 {
        return None;
    }
    let mut m = Matrix4::zeros();
    for (i, row) in rows.iter().enumerate() {
        let row = row.as_array()?;
        if row.len() != 4 {
            return None;
        }
        for (j, v) in row.iter().enumerate() {
            m[(i, j)] = v.as_f64()?;
        }
    }
    Transform::try_from_matrix4(&m).ok()
}

/// Where a converged IK answer must put the end effector: well inside what the solver's
/// default tolerances accept, and far above rounding.
pub const IK_POSITION_CHECK: f64 = 1e-6;

/// Target `ik_json`: one line of `arkad ik puma560 --batch`; a converged answer must be finite
/// and its FK must reach the pose.
pub fn ik_json(data: &[u8]) {
    let Some(req) = object(data) else { return };
    let model = puma();
    let Some(target) = pose(&req) else { return };
    let seed = match req.get("seed") {
        None | Some(Value::Null) => None,
        Some(_) => match numbers(&req, "seed") {
            Ok(Some(s)) if s.len() == model.nq() => Some(s),
            _ => return,
        },
    };
    let Ok(mut solver) = IkSolver::new(model, IkSettings::default()) else {
        panic!("the default IK settings are refused");
    };
    let Ok(report) = solver.solve(&target, seed.as_deref()) else {
        return;
    };
    let q = solver.q().to_vec();
    assert_finite("ik: q", &q);
    assert_finite("ik: residuals", &[report.residual_pos, report.residual_rot]);
    if report.status != IkStatus::Converged {
        return;
    }
    let mut data = model.data();
    if let Err(e) = forward_kinematics(model, &mut data, &q) {
        panic!("fk of the converged ik answer {q:?} fails: {e}");
    }
    update_frames(model, &mut data);
    let reached = data.world_from_ee;
    let dp = (reached.translation.vector - target.translation.vector).norm();
    let scale = 1.0 + target.translation.vector.norm();
    let dr = (reached.rotation.matrix() - target.rotation.matrix()).norm();
    assert!(
        dp <= IK_POSITION_CHECK * scale && dr <= IK_POSITION_CHECK,
        "ik converged to {q:?}, whose fk misses the target by {dp:e} m, {dr:e} in rotation"
    );
}

/// A kinematic state of an `otg --batch` line; missing velocity or acceleration is zero.
fn state(req: &Map<String, Value>, key: &str) -> Option<KinematicState> {
    let s = req.get(key)?.as_object()?;
    if !only_keys(s, &["position", "velocity", "acceleration"]) {
        return None;
    }
    let position = numbers(s, "position").ok()??;
    let zeros = vec![0.0; position.len()];
    Some(KinematicState {
        velocity: numbers(s, "velocity")
            .ok()?
            .unwrap_or_else(|| zeros.clone()),
        acceleration: numbers(s, "acceleration").ok()?.unwrap_or(zeros),
        position,
    })
}

/// Whether every key is one of `allowed`: the command reads its lines with
/// `deny_unknown_fields`, so a misspelt key is an error record there, not a default.
fn only_keys(map: &Map<String, Value>, allowed: &[&str]) -> bool {
    map.keys().all(|k| allowed.contains(&k.as_str()))
}

fn otg_input(req: &Map<String, Value>) -> Option<OtgInput> {
    let keys = [
        "current",
        "target",
        "max_velocity",
        "max_acceleration",
        "max_jerk",
        "minimum_duration",
    ];
    if !only_keys(req, &keys) {
        return None;
    }
    let minimum_duration = match req.get("minimum_duration") {
        None => None,
        Some(v) => Some(v.as_f64()?),
    };
    Some(OtgInput {
        current: state(req, "current")?,
        target: state(req, "target")?,
        max_velocity: numbers(req, "max_velocity").ok()??,
        max_acceleration: numbers(req, "max_acceleration").ok()??,
        max_jerk: numbers(req, "max_jerk").ok()??,
        minimum_duration,
        ..OtgInput::default()
    })
}

/// Slack on the OTG limits and on reaching the target, relative to each bound (or to the
/// size of the target state): the profiles are closed forms evaluated in floating point, and
/// the durations come from root finding to near machine precision.
pub const OTG_TOLERANCE: f64 = 1e-6;

/// The rounding of a sample time, relative to the time (a few thousand ulps).
pub const TIME_ROUNDING: f64 = 1e-12;

/// Samples of an OTG answer checked against its limits.
pub const OTG_SAMPLES: usize = 64;

/// Target `otg_json`: one line of `arkad otg --batch`; a solved trajectory must have a finite
/// duration no shorter than the minimum, keep the jerk (and, from a start within them, the
/// velocity and acceleration) within the limits at every sample, and end at the target.
pub fn otg_json(data: &[u8]) {
    let Some(req) = object(data) else { return };
    let Some(input) = otg_input(&req) else { return };
    let n = input.dofs();
    if n > 16 {
        // The stream answers any width; the fuzzer only needs a few joints to reach every
        // branch of the per-joint profiles.
        return;
    }
    let mut otg = Otg::new(n);
    let mut traj = OtgTrajectory::new(n);
    let Ok(OtgStatus::Solved) = otg.calculate(&input, &mut traj) else {
        return;
    };
    let d = traj.duration;
    assert!(d.is_finite() && d >= 0.0, "otg: duration {d}");
    if let Some(min) = input.minimum_duration {
        assert!(
            d >= min * (1.0 - OTG_TOLERANCE),
            "otg: duration {d} < minimum {min}"
        );
    }
    let (mut q, mut qd, mut qdd, mut qddd) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let within = |x: f64, bound: f64| x.abs() <= bound * (1.0 + OTG_TOLERANCE);
    // A sample time carries a rounding of about ulp(t), so a quantity whose derivative is
    // bounded by `rate` may overshoot by rate·ulp(t); the slack is a few thousand ulps.
    let within_at = |x: f64, bound: f64, rate: f64, t: f64| {
        x.abs() <= bound * (1.0 + OTG_TOLERANCE) + rate * (1.0 + t) * TIME_ROUNDING
    };
    // From a start at the limits, the velocity the start acceleration implies once the jerk
    // has brought it to zero (v₀ + a₀|a₀|/(2 j_max), as `OtgInput` states for the target) may
    // still exceed the velocity limit: such a start brakes first, and only the jerk is bounded.
    let starts_within: Vec<bool> = (0..n)
        .map(|k| {
            let (v, a) = (input.current.velocity[k], input.current.acceleration[k]);
            let implied = v + a * a.abs() / (2.0 * input.max_jerk[k]);
            within(v, input.max_velocity[k])
                && within(implied, input.max_velocity[k])
                && within(a, input.max_acceleration[k])
        })
        .collect();
    for s in 0..=OTG_SAMPLES {
        let t = d * s as f64 / OTG_SAMPLES as f64;
        traj.eval_into(t, &mut q, &mut qd, &mut qdd, &mut qddd);
        for k in 0..n {
            let sample = [q[k], qd[k], qdd[k], qddd[k]];
            assert_finite(&format!("otg: joint {} at t = {t}", k + 1), &sample);
            assert!(
                within(qddd[k], input.max_jerk[k]),
                "otg: joint {} jerk {} > {} at t = {t} of {d}",
                k + 1,
                qddd[k],
                input.max_jerk[k]
            );
            if starts_within[k] {
                assert!(
                    within_at(qd[k], input.max_velocity[k], input.max_acceleration[k], t),
                    "otg: joint {} velocity {} > {} at t = {t} of {d}",
                    k + 1,
                    qd[k],
                    input.max_velocity[k]
                );
                assert!(
                    within_at(qdd[k], input.max_acceleration[k], input.max_jerk[k], t),
                    "otg: joint {} acceleration {} > {} at t = {t} of {d}",
                    k + 1,
                    qdd[k],
                    input.max_acceleration[k]
                );
            }
        }
    }
    check_arrival(&input, &traj);
}

/// The state at the end equals the target, relative to the size of the move and its limits.
fn check_arrival(input: &OtgInput, traj: &OtgTrajectory) {
    let n = input.dofs();
    let (mut q, mut qd, mut qdd, mut qddd) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    traj.eval_into(traj.duration, &mut q, &mut qd, &mut qdd, &mut qddd);
    let (c, g) = (&input.current, &input.target);
    for k in 0..n {
        let span = 1.0 + c.position[k].abs() + g.position[k].abs();
        // Each quantity's slack: relative to its scale, plus the rounding of the end time
        // times the bound on its rate (see `within_at` in `otg_json`).
        let d = 1.0 + traj.duration;
        let checks = [
            ("position", q[k], g.position[k], span, input.max_velocity[k]),
            (
                "velocity",
                qd[k],
                g.velocity[k],
                input.max_velocity[k],
                input.max_acceleration[k],
            ),
            (
                "acceleration",
                qdd[k],
                g.acceleration[k],
                input.max_acceleration[k],
                input.max_jerk[k],
            ),
        ];
        for (what, got, want, scale, rate) in checks {
            assert!(
                (got - want).abs()
                    <= OTG_TOLERANCE * (scale + want.abs()) + rate * d * TIME_ROUNDING,
                "otg: joint {} ends at {what} {got}, target {want} (duration {})",
                k + 1,
                traj.duration
            );
        }
    }
}
