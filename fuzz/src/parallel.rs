//! Parallel robots (Stewart-Gough platforms, delta robots) and mechanisms from their TOML
//! descriptions.

use arkad::mechanism::{from_mechanism_toml_str, mobility};
use arkad::parallel::delta::{delta_fk, delta_ik, DeltaRobot};
use arkad::parallel::stewart::{stewart_ik, StewartPlatform};

use crate::{assert_finite, text};

/// Agreement asked of a parallel robot's answers after its TOML export is read back (the
/// export writes every float in shortest round-trip form), and of the delta's FK of its IK
/// answer, relative to the size of the robot.
pub const PARALLEL_TOLERANCE: f64 = 1e-9;

/// Target `toml_parallel`: the input as a Stewart platform and as a delta robot (the CLI picks
/// one by the `kind` key; trying both reaches both readers from one corpus).
pub fn toml_parallel(data: &[u8]) {
    let Some(toml) = text(data) else { return };
    if let Ok(platform) = StewartPlatform::from_toml_str(toml, "fuzz.toml") {
        check_stewart(&platform);
    }
    if let Ok(robot) = DeltaRobot::from_toml_str(toml, "fuzz.toml") {
        check_delta(&robot);
    }
}

/// Leg lengths at the home pose: finite, and the same after the TOML round trip.
fn check_stewart(platform: &StewartPlatform) {
    let Ok(ik) = stewart_ik(platform, platform.home()) else {
        return;
    };
    assert_finite("stewart ik at home: leg lengths", &ik.lengths);
    let toml = platform.to_toml();
    let back = StewartPlatform::from_toml_str(&toml, "export.toml")
        .unwrap_or_else(|e| panic!("the Stewart TOML export does not load back: {e}\n{toml}"));
    let again = stewart_ik(&back, back.home())
        .unwrap_or_else(|e| panic!("stewart ik at home fails after the round trip: {e}"));
    let scale = 1.0 + platform.characteristic_length().abs();
    for (a, b) in ik.lengths.iter().zip(&again.lengths) {
        assert!(
            (a - b).abs() <= PARALLEL_TOLERANCE * scale,
            "stewart leg lengths at home differ after the TOML round trip: {:?} vs {:?}",
            ik.lengths,
            again.lengths
        );
    }
}

/// The IK at the home position: finite angles, the same after the TOML round trip, and — when
/// it says reachable — angles whose FK puts the platform back at home (issue 15, "Wrong
/// answers").
fn check_delta(robot: &DeltaRobot) {
    let home = *robot.home();
    let Ok(ik) = delta_ik(robot, &home) else {
        return;
    };
    assert_finite("delta ik at home: angles", &ik.angles);
    let toml = robot.to_toml();
    let back = DeltaRobot::from_toml_str(&toml, "export.toml")
        .unwrap_or_else(|e| panic!("the delta TOML export does not load back: {e}\n{toml}"));
    let again = delta_ik(&back, back.home())
        .unwrap_or_else(|e| panic!("delta ik at home fails after the round trip: {e}"));
    for (a, b) in ik.angles.iter().zip(&again.angles) {
        assert!(
            (a - b).abs() <= PARALLEL_TOLERANCE * (1.0 + a.abs()),
            "delta ik angles at home differ after the TOML round trip: {:?} vs {:?}",
            ik.angles,
            again.angles
        );
    }
    if !ik.reachable() {
        return;
    }
    let fk = delta_fk(robot, &ik.angles)
        .unwrap_or_else(|e| panic!("delta fk of the ik answer {:?} fails: {e}", ik.angles));
    let scale = 1.0 + home.norm() + robot.base_radius().abs();
    assert!(
        (fk.position - home).norm() <= 1e-6 * scale,
        "delta ik at home {home:?} gives angles {:?} whose fk is {:?}",
        ik.angles,
        fk.position
    );
}

/// Target `toml_mechanism`: [`from_mechanism_toml_str`], then [`mobility`] of what loads.
pub fn toml_mechanism(data: &[u8]) {
    let Some(toml) = text(data) else { return };
    if let Ok(mechanism) = from_mechanism_toml_str(toml, "fuzz.toml") {
        // Bad geometry is an `Err` or a count; a panic or hang is the finding.
        let _ = mobility(&mechanism);
    }
}
