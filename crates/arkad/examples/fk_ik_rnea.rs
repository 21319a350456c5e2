//! Forward kinematics, inverse kinematics and inverse dynamics on a built-in robot.
//!
//! `cargo run -p arkad --example fk_ik_rnea [ROBOT]` (default `panda`): the end-effector pose at
//! a configuration, an IK solve back to that pose from the middle of the joint limits, a check
//! that FK of the solution reaches the pose, and the RNEA torques at the solution. It asserts
//! its own results, so running it is a test (CI runs it).

use arkad::dynamics::{rnea, DynamicsOptions};
use arkad::ik::{IkSettings, IkSolver, IkStatus};
use arkad::kinematics::ee_pose;
use arkad::model::robots;

fn main() -> Result<(), arkad::Error> {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "panda".to_string());
    let model = robots::builtin(&name)?;
    let mut data = model.data();
    let n = model.nq();

    // A configuration inside the limits: 30 % of the way from the lower to the upper limit.
    let q: Vec<f64> = model
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.lower, j.limits.upper);
            if lo.is_finite() && hi.is_finite() {
                lo + 0.3 * (hi - lo)
            } else {
                0.3
            }
        })
        .collect();
    let target = ee_pose(&model, &mut data, &q)?;
    let p = target.translation.vector;
    println!("{name}: {n} joints; FK at q = {q:.4?}");
    println!("  end effector at [{:.4}, {:.4}, {:.4}] m", p.x, p.y, p.z);

    let mut solver = IkSolver::new(&model, IkSettings::default())?;
    let report = solver.solve(&target, None)?;
    let q_ik = solver.q().to_vec();
    println!(
        "  IK ({:?}): {:?}, position residual {:.2e} m, orientation {:.2e} rad",
        report.method, report.status, report.residual_pos, report.residual_rot
    );
    assert_eq!(report.status, IkStatus::Converged);

    // FK of the IK solution reaches the target (whichever of the solutions IK picked).
    let reached = ee_pose(&model, &mut data, &q_ik)?;
    let err = (reached.to_homogeneous() - target.to_homogeneous()).amax();
    println!("  FK(IK(pose)) differs from the pose by {err:.2e}");
    assert!(
        err < 1e-8,
        "FK of the IK solution is {err:e} from the target"
    );

    let qd = vec![0.1; n];
    let qdd = vec![0.5; n];
    let tau = rnea(
        &model,
        &mut data,
        &q_ik,
        &qd,
        &qdd,
        &DynamicsOptions::default(),
    )?
    .clone();
    println!("  RNEA torques at the solution: {:.4?} N·m", tau.as_slice());
    assert!(tau.iter().all(|t| t.is_finite()));
    Ok(())
}
