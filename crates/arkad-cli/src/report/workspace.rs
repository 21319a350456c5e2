//! The workspace section of a serial robot: the sampled reachable workspace
//! (`arkad::workspace::reachable_workspace`), its projections on the three coordinate planes
//! coloured by Yoshikawa's manipulability (`arkad::workspace::manipulability_map`, the same
//! samples), and the near-singular configurations met on the way.

use arkad::workspace::{
    manipulability_map, reachable_workspace, ManipulabilityMap, ManipulabilitySettings,
    ReachableSettings, ReachableWorkspace,
};
use arkad::Model;

use super::html::{num, sci, Page, Table};
use crate::commands::workspace::bar;
use crate::render::plot::{maps, MapPanel};
use crate::CliError;

/// The sampled workspace and its conditioning.
pub struct Sampled {
    /// Volume, extent.
    pub reachable: ReachableWorkspace,
    /// Manipulability of the same samples.
    pub map: ManipulabilityMap,
}

/// Samples both (with a progress bar on a terminal).
pub fn sample(model: &Model, samples: usize, seed: u64) -> Result<Sampled, CliError> {
    let progress = bar(2 * samples);
    progress.set_message("sampling the workspace");
    let settings = ReachableSettings {
        samples,
        seed,
        ..ReachableSettings::default()
    };
    let reachable =
        reachable_workspace(model, &settings, &|done| progress.set_position(done as u64))?;
    let m = ManipulabilitySettings {
        samples,
        seed,
        ..ManipulabilitySettings::default()
    };
    let map = manipulability_map(model, &m, &|done| {
        progress.set_position((samples + done) as u64)
    })?;
    progress.finish_and_clear();
    Ok(Sampled { reachable, map })
}

/// Writes the section.
pub fn section(page: &mut Page, model: &Model, s: &Sampled) -> Result<(), CliError> {
    let w = &s.reachable;
    let map = &s.map;
    page.section("workspace", "Reachable workspace and manipulability");
    page.p(&format!(
        "{} configurations drawn uniformly inside the joint limits (±π for a joint without limits), seeded; voxels of {} m. Volume {} m³ ({} voxels; {} m³ from half the samples), farthest point {} m from the base.",
        w.samples,
        num(w.grid.size, 4),
        num(w.volume, 4),
        w.occupied,
        num(w.volume_half, 4),
        num(w.max_reach, 4)
    ));
    let names = ["x", "y", "z"];
    let b = map.bounds();
    page.table(&Table {
        id: "workspace-extent",
        caption: "Extent of the sampled end-effector positions (m)",
        header: vec!["axis".into(), "min".into(), "max".into()],
        rows: (0..3)
            .map(|a| vec![names[a].to_string(), num(b[a][0], 4), num(b[a][1], 4)])
            .collect(),
    });
    let w_max = map.max_manipulability();
    page.p(&format!(
        "Manipulability w = σ1⋯σm of the task rows {} of the end-effector Jacobian: largest {}, mean {} over the samples. Each cell of the projections shows the largest w of the samples projected into it (colour scale from 0, dark, to {}, yellow); crosses mark the near-singular samples listed below.",
        map.task,
        sci(w_max, 4),
        sci(map.mean_manipulability(), 4),
        sci(w_max, 4)
    ));
    let cell = w.grid.size;
    let panels: Vec<MapPanel> = [(2usize, "x–y (top)"), (1, "x–z (front)"), (0, "y–z (side)")]
        .iter()
        .map(|&(normal, title)| {
            let (u, v) = match normal {
                0 => (1, 2),
                1 => (0, 2),
                _ => (0, 1),
            };
            MapPanel {
                title: format!("{}: projection on {title}", model.name()),
                axes: [names[u], names[v]].map(|n| match n {
                    "x" => "x (m)",
                    "y" => "y (m)",
                    _ => "z (m)",
                }),
                ranges: [b[u], b[v]],
                cell: [cell, cell],
                cells: map
                    .projection(normal, cell)
                    .iter()
                    .map(|c| {
                        (
                            c.centre,
                            c.max_manipulability / w_max.max(f64::MIN_POSITIVE),
                        )
                    })
                    .collect(),
                markers: map
                    .near_singular
                    .iter()
                    .map(|n| [n.position[u], n.position[v]])
                    .collect(),
            }
        })
        .collect();
    let svg = maps(&panels).map_err(|e| CliError::Output(format!("workspace plot: {e}")))?;
    page.figure(
        "workspace-projections",
        &svg,
        "Projections of the sampled workspace on the coordinate planes, coloured by the largest manipulability per cell.",
    );
    page.p(&format!(
        "{} of {} samples are near-singular (σ_min/σ_max < {}); the {} least isotropic, analysed with that ratio as the rank tolerance:",
        map.near_singular_count,
        map.positions.len(),
        ManipulabilitySettings::default().singular_isotropy,
        map.near_singular.len()
    ));
    page.table(&Table {
        id: "singular-configurations",
        caption: "Near-singular configurations found while sampling",
        header: [
            "q (rad, m)",
            "σ_min/σ_max",
            "rank",
            "lost directions",
            "arm/wrist",
            "aligned axes",
        ]
        .map(String::from)
        .to_vec(),
        rows: map
            .near_singular
            .iter()
            .map(|n| {
                let r = &n.report;
                let lost: Vec<&str> = r.lost_directions.iter().map(|d| d.kind.name()).collect();
                let kinds = r
                    .wrist_partition
                    .as_ref()
                    .map(|w| w.names().join(", "))
                    .unwrap_or_default();
                let aligned: Vec<String> = r
                    .aligned_axes
                    .iter()
                    .map(|(a, b)| format!("{}–{}", a + 1, b + 1))
                    .collect();
                vec![
                    n.q.iter()
                        .map(|v| num(*v, 4))
                        .collect::<Vec<_>>()
                        .join(", "),
                    sci(n.isotropy, 3),
                    format!("{} of {}", r.rank, r.full_rank),
                    lost.join(", "),
                    kinds,
                    aligned.join(", "),
                ]
            })
            .collect(),
    });
    page.end_section();
    Ok(())
}
