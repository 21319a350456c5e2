//! The self-collision section of a serial robot with collision geometry: configurations
//! drawn uniformly inside the joint limits (seeded), each checked pair by pair by
//! `arkad::collision` on the exact meshes with the SRDF's disabled pairs left out, and per
//! pair of joints the fraction of them in which links moved by those two joints collide.

use arkad::collision::{CollisionChecker, CollisionOptions};
use arkad::Model;
use rand::{Rng, SeedableRng};

use super::html::{num, Page, Table};
use crate::render::plot::joint_pair_map;
use crate::CliError;

/// At most this many configurations are checked (the workspace's `--samples`, capped): the
/// fractions are then within about 1.4 % (two standard errors at 50 %) of their limit, in
/// well under a second.
pub const MAX_SAMPLES: usize = 5_000;

/// The name of the world, which carries the links fixed to it.
const WORLD: &str = "world";

/// The sampled self-collisions.
pub struct SelfCollision {
    /// Configurations checked.
    pub samples: usize,
    /// Those in which some pair collides.
    pub colliding_samples: usize,
    /// The joints moving a link of some pair, parents first ([`WORLD`] for links fixed in it).
    pub joints: Vec<String>,
    /// `fraction[i][j]`: the fraction of samples in which a link moved by joint `i` collides
    /// with one moved by joint `j` (symmetric); `None` where no pair of such links is tested.
    pub fraction: Vec<Vec<Option<f64>>>,
    /// Per link pair tested: the links, the indices of their joints in `joints`, and the
    /// fraction of samples in which they collide.
    pub pairs: Vec<(String, String, usize, usize, f64)>,
}

/// Samples the self-collisions of `model`; `None` when it has no collision geometry, or a
/// collision mesh was not read (a built-in robot's, whose files are not shipped).
pub fn compute(
    model: &Model,
    samples: usize,
    seed: u64,
) -> Result<Option<SelfCollision>, CliError> {
    if model.geometry().iter().all(|g| g.collisions.is_empty()) {
        return Ok(None);
    }
    let Ok(checker) = CollisionChecker::new(model, &CollisionOptions::new()) else {
        return Ok(None);
    };
    let n = checker.pair_count();
    // Row of each pair's joints: the world first, then the joints in model order.
    let joint_of = |j: Option<usize>| j.map_or(0, |j| j + 1);
    let mut used = vec![false; model.njoints() + 1];
    for k in 0..n {
        let (a, b) = checker.pair_joints(k);
        used[joint_of(a)] = true;
        used[joint_of(b)] = true;
    }
    let row: Vec<Option<usize>> = {
        let mut next = 0;
        used.iter()
            .map(|&u| {
                u.then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect()
    };
    let joints: Vec<String> = (0..used.len())
        .filter(|&r| used[r])
        .map(|r| match r {
            0 => WORLD.to_string(),
            r => model.joints()[r - 1].name.clone(),
        })
        .collect();
    let index = |j: Option<usize>| row[joint_of(j)].expect("a joint of a pair has a row");
    let count = samples.min(MAX_SAMPLES);
    let (lo, hi) = model.position_limits();
    let bounds: Vec<(f64, f64)> = (0..model.nq())
        .map(|k| {
            let finite = lo[k].is_finite() && hi[k].is_finite();
            if finite {
                (lo[k], hi[k])
            } else {
                (-std::f64::consts::PI, std::f64::consts::PI)
            }
        })
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut data = checker.data();
    let mut q = vec![0.0; model.nq()];
    let mut per_pair = vec![0usize; n];
    let mut per_joints = vec![vec![0usize; joints.len()]; joints.len()];
    let mut hit = vec![vec![false; joints.len()]; joints.len()];
    let mut tested = hit.clone();
    for k in 0..n {
        let (a, b) = checker.pair_joints(k);
        let (i, j) = (index(a), index(b));
        tested[i][j] = true;
        tested[j][i] = true;
    }
    let mut colliding_samples = 0;
    for _ in 0..count {
        for (v, &(a, b)) in q.iter_mut().zip(&bounds) {
            *v = if a < b { rng.random_range(a..=b) } else { a };
        }
        let colliding = checker.colliding_pairs(&mut data, &q)?;
        if !colliding.is_empty() {
            colliding_samples += 1;
        }
        hit.iter_mut().for_each(|r| r.fill(false));
        for &k in colliding {
            per_pair[k] += 1;
            let (a, b) = checker.pair_joints(k);
            let (i, j) = (index(a), index(b));
            hit[i][j] = true;
            hit[j][i] = true;
        }
        for (counts, flags) in per_joints.iter_mut().zip(&hit) {
            for (c, &f) in counts.iter_mut().zip(flags) {
                *c += usize::from(f);
            }
        }
    }
    let share = |c: usize| c as f64 / count.max(1) as f64;
    let pairs = (0..n)
        .map(|k| {
            let (a, b) = checker.pair_names(k);
            let (ja, jb) = checker.pair_joints(k);
            (
                a.to_string(),
                b.to_string(),
                index(ja),
                index(jb),
                share(per_pair[k]),
            )
        })
        .collect();
    Ok(Some(SelfCollision {
        samples: count,
        colliding_samples,
        fraction: per_joints
            .iter()
            .zip(&tested)
            .map(|(r, t)| {
                r.iter()
                    .zip(t)
                    .map(|(&c, &t)| t.then(|| share(c)))
                    .collect()
            })
            .collect(),
        joints,
        pairs,
    }))
}

/// Writes the section.
pub fn section(page: &mut Page, model: &Model, s: &SelfCollision) -> Result<(), CliError> {
    page.section("self-collision", "Self-collision");
    page.p(&format!(
        "{} configurations drawn uniformly inside the joint limits (±π for a joint without limits), seeded; each checked on the exact collision meshes, every pair of links on different bodies but those the SRDF disables ({} pairs). {} of them ({} %) have a colliding pair.",
        s.samples,
        s.pairs.len(),
        s.colliding_samples,
        num(100.0 * s.colliding_samples as f64 / s.samples.max(1) as f64, 1)
    ));
    let svg = joint_pair_map(
        &format!("{}: colliding samples per joint pair", model.name()),
        &s.joints,
        &s.fraction,
    )
    .map_err(|e| CliError::Output(format!("self-collision plot: {e}")))?;
    page.figure(
        "self-collision-map",
        &svg,
        "Fraction of the sampled configurations in which a link moved by one joint collides with a link moved by the other (world: links fixed to it); blank cells have no pair tested.",
    );
    let mut order: Vec<usize> = (0..s.pairs.len()).collect();
    order.sort_by(|&x, &y| s.pairs[y].4.total_cmp(&s.pairs[x].4));
    page.table(&Table {
        id: "self-collision-pairs",
        caption: "Colliding samples per link pair, most frequent first",
        header: ["link a", "link b", "joints", "colliding samples (%)"]
            .map(String::from)
            .to_vec(),
        rows: order
            .iter()
            .map(|&k| {
                let (a, b, ja, jb, f) = &s.pairs[k];
                vec![
                    a.clone(),
                    b.clone(),
                    format!("{}–{}", s.joints[*ja], s.joints[*jb]),
                    num(100.0 * f, 2),
                ]
            })
            .collect(),
    });
    page.end_section();
    Ok(())
}
