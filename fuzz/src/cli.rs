//! The command line's own per-line and per-request functions (`arkad_cli::entry_points`):
//! the answers of the `eval`, `ik --batch`, `otg --batch` and `collision --batch` streams and
//! the viewer's HTTP exchange, from bytes to bytes, exactly as the commands run them.

use std::sync::{Mutex, OnceLock};

use arkad::ik::{IkSettings, IkSolver};
use arkad::Model;
use arkad_cli::entry_points::{streams, view};
use serde_json::Value;

/// The robot the stream lines are answered for (see [`crate::streams`]).
fn puma() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| match arkad::model::robots::builtin("puma560") {
        Ok(m) => m,
        Err(e) => panic!("the built-in puma560 does not load: {e}"),
    })
}

/// Panics if an answer holds a `null` outside an error record: serde_json writes NaN and
/// infinities as `null`, so a null is a non-finite answer (issue 15, "No NaN or null with
/// exit 0"). `path` names the place in the answer.
fn assert_no_null(value: &Value, path: &str) {
    match value {
        Value::Null => panic!("null in the answer at {path}"),
        Value::Array(items) => {
            for (k, v) in items.iter().enumerate() {
                assert_no_null(v, &format!("{path}[{k}]"));
            }
        }
        Value::Object(map) => {
            if map.contains_key("error") {
                return;
            }
            for (k, v) in map {
                assert_no_null(v, &format!("{path}.{k}"));
            }
        }
        _ => {}
    }
}

/// Target `cli_eval`: one line through `arkad eval puma560`'s answer.
pub fn cli_eval(data: &[u8]) {
    let model = puma();
    let mut workspace = model.data();
    let answer = streams::eval_line(model, &mut workspace, data, false);
    assert_no_null(&answer, "eval");
}

/// Target `cli_ik`: one line through `arkad ik puma560 --batch --all`'s answer.
pub fn cli_ik(data: &[u8]) {
    let model = puma();
    let Ok(mut solver) = IkSolver::new(model, IkSettings::default()) else {
        panic!("the default IK settings are refused");
    };
    let answer = streams::ik_line(model, &mut solver, data, true);
    assert_no_null(&answer, "ik");
}

/// Target `cli_otg`: one line through `arkad otg --batch`'s answer; a duration is finite and
/// not negative.
pub fn cli_otg(data: &[u8]) {
    let answer = streams::otg_line(data, None);
    assert_no_null(&answer, "otg");
    if let Some(d) = answer.get("duration") {
        let d = d.as_f64().unwrap_or(f64::NAN);
        assert!(d.is_finite() && d >= 0.0, "otg: duration {d}");
    }
}

/// A three-link arm whose collision geometry is one of each primitive (box, cylinder,
/// sphere), so that every pair kind of the checker is exercised at fuzzing speed.
const COLLISION_ARM: &str = r#"<robot name="fuzz_arm">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="upper"><collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.04" length="0.4"/></geometry></collision></link>
  <link name="fore"><collision><origin xyz="0 0 0.15"/><geometry><sphere radius="0.06"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.05"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"#;

/// Target `collision_batch`: one line through `arkad collision --batch`'s answer for
/// [`COLLISION_ARM`]; no `null` outside an error record, and a distance is never negative.
pub fn collision_batch(data: &[u8]) {
    use arkad::collision::{CollisionChecker, CollisionData, CollisionOptions};
    static CHECKER: OnceLock<(CollisionChecker, Mutex<CollisionData>)> = OnceLock::new();
    let (checker, d) = CHECKER.get_or_init(|| {
        let model = match arkad::model::urdf::from_urdf_str(COLLISION_ARM, "fuzz_arm.urdf") {
            Ok(m) => m,
            Err(e) => panic!("the fuzz arm does not load: {e}"),
        };
        match CollisionChecker::new(&model, &CollisionOptions::new()) {
            Ok(c) => {
                let d = Mutex::new(c.data());
                (c, d)
            }
            Err(e) => panic!("the fuzz arm's checker is refused: {e}"),
        }
    });
    let mut d = d.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let answer = streams::collision_line(checker, &mut d, data);
    assert_no_null(&answer, "collision");
    if let Some(m) = answer.get("min_distance").and_then(Value::as_f64) {
        assert!(m >= 0.0, "collision: min_distance {m}");
    }
}

/// The port the viewer believes it serves on (its `Host` check compares with it).
const PORT: u16 = 8080;

/// Target `view_http`: the bytes of one connection through the viewer's exchange; what comes
/// back is HTTP responses (or nothing, for a connection that sent nothing).
pub fn view_http(data: &[u8]) {
    static VIEWER: OnceLock<Mutex<view::Viewer>> = OnceLock::new();
    let viewer = VIEWER.get_or_init(|| match view::Viewer::new(puma().clone()) {
        Ok(v) => Mutex::new(v),
        Err(e) => panic!("the viewer refuses puma560: {e}"),
    });
    let output = view::answer_bytes(viewer, PORT, data);
    assert!(
        output.is_empty() || output.starts_with(b"HTTP/1.1 "),
        "the viewer answered with something that is not HTTP: {:?}",
        String::from_utf8_lossy(&output[..output.len().min(80)])
    );
}
