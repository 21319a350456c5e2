//! A time-optimal, jerk-limited, synchronised state-to-state move of three joints.
//!
//! `cargo run -p arkad --example otg_move`: from a moving start state to a target at rest, under
//! velocity, acceleration and jerk limits; prints the duration and samples along the motion,
//! and asserts that the samples stay within the limits and end at the target (CI runs it).

use arkad::trajectory::otg::{KinematicState, Otg, OtgInput, OtgStatus, OtgTrajectory};

fn main() -> Result<(), arkad::Error> {
    let input = OtgInput {
        current: KinematicState {
            position: vec![0.0, -0.5, 1.0],
            velocity: vec![0.2, 0.0, -0.3],
            acceleration: vec![0.0, 0.0, 0.0],
        },
        target: KinematicState::at_rest(vec![1.2, 0.4, -0.8]),
        max_velocity: vec![1.0, 1.5, 2.0],
        max_acceleration: vec![2.0, 3.0, 4.0],
        max_jerk: vec![10.0, 15.0, 20.0],
        minimum_duration: None,
        ..OtgInput::default()
    };
    let n = input.dofs();
    let mut otg = Otg::new(n);
    let mut traj = OtgTrajectory::new(n);
    let status = otg.calculate(&input, &mut traj)?;
    assert_eq!(status, OtgStatus::Solved);
    println!(
        "duration {:.6} s (every joint arrives together)",
        traj.duration
    );

    let (mut q, mut qd, mut qdd, mut qddd) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    // Round-off margin on the limit checks.
    let eps = 1e-9;
    let steps = 10;
    for k in 0..=steps {
        let t = traj.duration * k as f64 / steps as f64;
        traj.eval_into(t, &mut q, &mut qd, &mut qdd, &mut qddd);
        println!("  t = {t:.4}  q = {q:+.4?}  qd = {qd:+.4?}");
        for j in 0..n {
            assert!(
                qd[j].abs() <= input.max_velocity[j] + eps,
                "joint {j} too fast at {t}"
            );
            assert!(
                qdd[j].abs() <= input.max_acceleration[j] + eps,
                "joint {j} at {t}"
            );
            assert!(qddd[j].abs() <= input.max_jerk[j] + eps, "joint {j} at {t}");
        }
    }
    for j in 0..n {
        assert!(
            (q[j] - input.target.position[j]).abs() < 1e-9,
            "joint {j} misses the target"
        );
        assert!(qd[j].abs() < 1e-9, "joint {j} still moving");
    }
    Ok(())
}
