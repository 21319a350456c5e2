//! Serial and tree models: the URDF reader and arkad's TOML robot descriptions, with the
//! round-trip oracle every model that loads must pass.

use arkad::kinematics::{forward_kinematics, update_frames};
use arkad::model::{toml as robot_toml, urdf};
use arkad::spatial::Transform;
use arkad::Model;

use crate::{assert_finite, text};

/// Models with more degrees of freedom skip the kinematic oracle: `Model::data()` is O(nq³)
/// in memory today (issue 15, "Memory and time proportional to the work", being fixed on the
/// library branch), and a few kilobytes of input can declare hundreds of joints. Loading them
/// is still fuzzed.
pub const MAX_ORACLE_DOF: usize = 24;

/// Agreement asked of the kinematics after an export and a reload, relative to the size of
/// the poses: both exports write every float with `{:?}` (shortest round-trip form), so what
/// remains is the rounding of re-composing the same transforms, a few ulps per joint.
pub const ROUND_TRIP_TOLERANCE: f64 = 1e-9;

/// Target `urdf`: [`urdf::from_urdf_str`] on the input, then [`check_model`].
pub fn urdf(data: &[u8]) {
    let Some(xml) = text(data) else { return };
    if let Ok(model) = urdf::from_urdf_str(xml, "fuzz.urdf") {
        check_model(&model);
    }
}

/// Target `toml_robot`: [`robot_toml::from_toml_str`] (DH and tree forms) on the input, then
/// [`check_model`].
pub fn toml_robot(data: &[u8]) {
    let Some(toml) = text(data) else { return };
    if let Ok(model) = robot_toml::from_toml_str(toml, "fuzz.toml") {
        check_model(&model);
    }
}

/// The oracle of a model that loaded: finite poses at a few configurations inside its
/// limits, and the same poses after `--export toml` and after `--export urdf` (the library
/// calls behind them) read back.
pub fn check_model(model: &Model) {
    if model.nq() > MAX_ORACLE_DOF {
        return;
    }
    let configurations = configurations(model);
    let poses = poses(model, &configurations, "loaded model");

    let toml = robot_toml::to_toml_string(model);
    let back = robot_toml::from_toml_str(&toml, "export.toml")
        .unwrap_or_else(|e| panic!("the TOML export does not load back: {e}\n{toml}"));
    compare(
        &poses,
        &poses_of(&back, &configurations, "TOML export"),
        "TOML export",
    );

    let xml = urdf::to_urdf_string(model);
    let back = urdf::from_urdf_str(&xml, "export.urdf")
        .unwrap_or_else(|e| panic!("the URDF export does not load back: {e}\n{xml}"));
    compare(
        &poses,
        &poses_of(&back, &configurations, "URDF export"),
        "URDF export",
    );
}

/// The neutral configuration and three more spread over the limits (or over [−2, 2] for an
/// unbounded joint), deterministic so that a failure replays.
fn configurations(model: &Model) -> Vec<Vec<f64>> {
    let (lo, hi) = model.position_limits();
    let mut all = vec![model.neutral().as_slice().to_vec()];
    for round in 1..=3 {
        let q = (0..model.nq())
            .map(|k| {
                let s = (1.7 * round as f64 + 0.9 * k as f64).sin();
                if lo[k].is_finite() && hi[k].is_finite() {
                    lo[k] + (hi[k] - lo[k]) * (0.5 + 0.5 * s)
                } else {
                    2.0 * s
                }
            })
            .collect();
        all.push(q);
    }
    all
}

/// What is compared: the end-effector pose and every frame's pose by name, per configuration.
type Poses = Vec<Vec<(String, Transform)>>;

fn poses(model: &Model, configurations: &[Vec<f64>], what: &str) -> Poses {
    let mut data = model.data();
    configurations
        .iter()
        .map(|q| {
            forward_kinematics(model, &mut data, q)
                .unwrap_or_else(|e| panic!("{what}: fk at {q:?} failed: {e}"));
            update_frames(model, &mut data);
            let mut all = vec![("<end effector>".to_string(), data.world_from_ee)];
            let frames = model.frames().iter().map(|f| f.name.clone());
            all.extend(frames.zip(data.world_from_frame.iter().copied()));
            for (_, t) in &all {
                let m = t.to_homogeneous();
                assert_finite(&format!("{what}: a pose at q = {q:?}"), m.as_slice());
            }
            all
        })
        .collect()
}

/// The poses of a reloaded model, which must have the same joints and frames.
fn poses_of(back: &Model, configurations: &[Vec<f64>], what: &str) -> Poses {
    assert!(
        configurations.first().is_none_or(|q| q.len() == back.nq()),
        "{what}: {} degrees of freedom after the round trip, {} before",
        back.nq(),
        configurations.first().map_or(0, Vec::len)
    );
    poses(back, configurations, what)
}

fn compare(before: &Poses, after: &Poses, what: &str) {
    for (c, (a, b)) in before.iter().zip(after).enumerate() {
        // Frames are matched by name: an export may list them in another order.
        for (name, x) in a {
            let Some((_, y)) = b.iter().find(|(n, _)| n == name) else {
                panic!("{what}: frame '{name}' is missing after the round trip");
            };
            let scale = 1.0 + x.translation.vector.norm().max(y.translation.vector.norm());
            let dp = (x.translation.vector - y.translation.vector).norm();
            let dr = (x.rotation.matrix() - y.rotation.matrix()).norm();
            assert!(
                dp <= ROUND_TRIP_TOLERANCE * scale && dr <= ROUND_TRIP_TOLERANCE,
                "{what}: frame '{name}' at configuration {c} differs by {dp:e} m, {dr:e} in rotation\nbefore {x:?}\nafter {y:?}"
            );
        }
    }
}
