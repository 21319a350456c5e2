//! Writes the oracle file of the all-assemblies test (`tests/it/parallel_assemblies.rs`):
//! every real assembly by the general continuation (`stewart_fk_homotopy`, default settings)
//! for 1000 random leg-length sets of the built-in 6-6 platform and of Dietmaier's 40-real
//! platform. The oracle takes 100+ ms a case, so run it in release (some minutes):
//!
//! ```text
//! cargo run --release -p arkad --example stewart_fk_oracle -- tests/data/parallel/stewart_fk_oracle.txt
//! ```
//!
//! The cases: for the built-in platform the leg lengths of poses within ±5 cm and ±10° of home
//! with every leg inside its limits; for Dietmaier's, his published lengths each scaled by a
//! factor in [0.97, 1.03]; both from ChaCha8 generators seeded below. The file holds each
//! platform's geometry, so the test rebuilds exactly what was solved.

use std::fmt::Write as _;

use arkad::parallel::{
    pose_from_xyz_rpy, pose_to_xyz_rpy, robots, stewart_fk_homotopy, stewart_ik, HomotopySettings,
    StewartPlatform,
};
use nalgebra::UnitQuaternion;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use arkad_testkit::parallel::dietmaier;

/// Cases per platform.
const CASES: usize = 1000;

fn cases(platform: &StewartPlatform, dietmaier_lengths: Option<[f64; 6]>) -> Vec<[f64; 6]> {
    let mut rng = ChaCha8Rng::seed_from_u64(0x57E4_0019);
    let mut out = Vec::with_capacity(CASES);
    if let Some(base) = dietmaier_lengths {
        while out.len() < CASES {
            out.push(base.map(|l| l * rng.random_range(0.97..1.03)));
        }
        return out;
    }
    let home = pose_to_xyz_rpy(platform.home());
    while out.len() < CASES {
        let mut p = home;
        for (k, v) in p.iter_mut().enumerate() {
            let range = if k < 3 { 0.05 } else { 10f64.to_radians() };
            *v += rng.random_range(-range..range);
        }
        let lengths = stewart_ik(platform, &pose_from_xyz_rpy(p))
            .expect("finite pose")
            .lengths;
        if platform.length_violation(&lengths).is_none() {
            out.push(lengths);
        }
    }
    out
}

fn numbers(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(" ")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .ok_or("usage: stewart_fk_oracle OUT_FILE")?;
    let (dietmaier, dietmaier_lengths) = dietmaier();
    let builtin = robots::stewart("stewart-6-6")?;
    let mut text = String::new();
    writeln!(
        text,
        "# Every real assembly by arkad's general continuation (stewart_fk_homotopy, default\n\
         # settings) for {CASES} random leg-length sets of each platform, written by\n\
         # `cargo run --release -p arkad --example stewart_fk_oracle -- FILE`.\n\
         # `platform NAME` and its 6 base then 6 platform points (m, x y z each), then per\n\
         # case `case L1 … L6` (m) and one `pose x y z qw qx qy qz` (m; the unit quaternion\n\
         # of the platform's rotation) per real assembly."
    )?;
    for (platform, lengths) in [(&builtin, None), (&dietmaier, Some(dietmaier_lengths))] {
        let points: Vec<f64> = platform
            .base_points()
            .iter()
            .chain(platform.platform_points())
            .flat_map(|p| [p.x, p.y, p.z])
            .collect();
        writeln!(text, "platform {} {}", platform.name(), numbers(&points))?;
        for l in cases(platform, lengths) {
            let all = stewart_fk_homotopy(platform, &l, &HomotopySettings::default())?;
            writeln!(text, "case {}", numbers(&l))?;
            for a in &all.assemblies {
                let t = a.pose.translation.vector;
                let q = UnitQuaternion::from_rotation_matrix(&a.pose.rotation);
                writeln!(
                    text,
                    "pose {}",
                    numbers(&[t.x, t.y, t.z, q.w, q.i, q.j, q.k])
                )?;
            }
        }
    }
    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&out, text)?;
    Ok(())
}
