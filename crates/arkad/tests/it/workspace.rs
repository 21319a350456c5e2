//! Reachable and dexterous workspaces of serial arms, against what their geometry implies.

use std::f64::consts::PI;

use arkad::model::robots::builtin;
use arkad::workspace::*;

fn sampled(robot: &str, samples: usize) -> ReachableWorkspace {
    let s = ReachableSettings {
        samples,
        ..Default::default()
    };
    reachable_workspace(&builtin(robot).unwrap(), &s, &|_| ()).unwrap()
}

#[test]
fn planar_2r_fills_the_disc_of_its_reach() {
    // Two 1 m links with full-turn joints reach the whole disc of radius 2 m.
    let w = sampled("planar2r", 100_000);
    assert!(w.max_reach <= 2.0 + 1e-12 && w.max_reach > 1.99);
    assert_eq!(w.grid.cells[2], 1, "a planar arm fills one voxel layer");
    // Occupied voxels × h² is the disc's area, plus the half-voxel rim the boundary adds.
    let area = w.volume / w.grid.size;
    let disc = 4.0 * PI;
    let rim = 2.0 * PI * 2.0 * w.grid.size;
    assert!(
        area > disc - 0.05 * disc && area < disc + rim,
        "area {area}"
    );
    let slab = w.cross_section(2, 0.0);
    assert_eq!(slab.len(), w.occupied);
    let diagonal = w.grid.size * 0.5 * 2f64.sqrt();
    assert!(slab.iter().all(|[x, y]| x.hypot(*y) <= 2.0 + diagonal));
}

#[test]
fn puma_stays_inside_its_reach_and_is_reproducible() {
    let a = sampled("puma560", 20_000);
    let b = sampled("puma560", 20_000);
    assert_eq!(a, b, "seeded sampling in fixed chunks");
    let h = a.grid.size * 3f64.sqrt() / 2.0;
    for i in (0..a.grid.len()).filter(|&i| a.hits[i] > 0) {
        assert!(a.grid.centre(i).norm() <= a.max_reach + h);
    }
    assert_eq!(a.hits.iter().map(|&h| h as usize).sum::<usize>(), 20_000);
    assert!(a.volume_half <= a.volume);
}

#[test]
fn dexterity_is_zero_for_a_planar_arm_and_partial_for_the_puma() {
    let planar = builtin("planar2r").unwrap();
    let w = sampled("planar2r", 20_000);
    let s = DexterousSettings {
        points: 20,
        ..Default::default()
    };
    let d = dexterous_workspace(&planar, &w, &s, &|_| ()).unwrap();
    assert_eq!(
        d.dexterous_points, 0,
        "out-of-plane orientations are never reached"
    );
    let puma = builtin("puma560").unwrap();
    let w = sampled("puma560", 50_000);
    let d = dexterous_workspace(
        &puma,
        &w,
        &DexterousSettings {
            points: 60,
            ..Default::default()
        },
        &|_| (),
    )
    .unwrap();
    assert!(d.dexterity.iter().all(|x| (0.0..=1.0).contains(x)));
    assert!(d.dexterous_points > 0 && d.dexterous_points < d.points.len());
    assert!(d.volume > 0.0 && d.volume < w.volume);
}

#[test]
fn orientation_set_is_the_cube_group() {
    let set = orientation_set();
    assert_eq!(set.len(), 24);
    for (i, a) in set.iter().enumerate() {
        assert!((a.matrix().determinant() - 1.0).abs() < 1e-15);
        for b in &set[i + 1..] {
            assert!(
                a.angle_to(b) > PI / 2.0 - 1e-12,
                "neighbours are 90° or more apart"
            );
        }
    }
}

#[test]
fn bad_settings_are_errors() {
    let arm = builtin("planar2r").unwrap();
    for s in [
        ReachableSettings {
            samples: 1,
            ..Default::default()
        },
        ReachableSettings {
            resolution: 1,
            ..Default::default()
        },
        ReachableSettings {
            resolution: 401,
            ..Default::default()
        },
    ] {
        assert!(reachable_workspace(&arm, &s, &|_| ()).is_err());
    }
    let w = sampled("planar2r", 1000);
    let s = DexterousSettings {
        points: 0,
        ..Default::default()
    };
    assert!(dexterous_workspace(&arm, &w, &s, &|_| ()).is_err());
}
