//! A URDF robot reduced to the chain that ends at a chosen frame (the CLI's `--ee`).
//!
//! `cargo run -p arkad --example urdf_chain [FILE.urdf] [--ee FRAME]`; without arguments it loads
//! the Panda of the repository's test data and ends the chain at `panda_hand_tcp`, which locks
//! the two finger joints. It prints the chain's joints and the end-effector pose at the middle
//! of the limits, and asserts its own results (CI runs it).

use std::path::PathBuf;

use arkad::kinematics::ee_pose;
use arkad::model::urdf::from_urdf_file;

fn main() -> Result<(), arkad::Error> {
    let mut file = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/robots/urdf/panda.urdf"
    ));
    let mut ee = "panda_hand_tcp".to_string();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        if arg == "--ee" {
            ee = args
                .next()
                .ok_or_else(|| arkad::Error::invalid("--ee", "needs a frame name"))?;
        } else {
            file = PathBuf::from(arg);
        }
    }

    let full = from_urdf_file(&file)?;
    let chain = full.reduced_to_chain(&ee, None)?;
    println!(
        "{}: {} joints in the file, {} on the chain to {ee}",
        file.display(),
        full.nq(),
        chain.nq()
    );
    for j in chain.joints() {
        println!(
            "  {:24} [{:.4}, {:.4}]",
            j.name, j.limits.lower, j.limits.upper
        );
    }
    assert!(chain.nq() <= full.nq());

    let q: Vec<f64> = chain
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = (j.limits.lower, j.limits.upper);
            if lo.is_finite() && hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                0.0
            }
        })
        .collect();
    let mut data = chain.data();
    let pose = ee_pose(&chain, &mut data, &q)?;
    let p = pose.translation.vector;
    println!(
        "  {ee} at the middle of the limits: [{:.4}, {:.4}, {:.4}] m",
        p.x, p.y, p.z
    );
    assert!(p.iter().all(|v| v.is_finite()));
    Ok(())
}
