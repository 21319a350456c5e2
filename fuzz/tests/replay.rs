//! Replays every committed input through the function its fuzz target calls: the minimised
//! corpora (`corpus/TARGET/`) and the inputs that once failed (`regressions/TARGET/`). This is
//! what CI runs: it needs neither libFuzzer nor nightly flags, and it fails, naming the files,
//! if any input panics again (an arkad panic or a broken oracle).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// A fuzz target's function.
type Target = fn(&[u8]);

/// Each target's name (its folder under `corpus/` and `regressions/`) and function.
const TARGETS: &[(&str, Target)] = &[
    ("urdf", arkad_fuzz::urdf),
    ("toml_robot", arkad_fuzz::toml_robot),
    ("toml_parallel", arkad_fuzz::toml_parallel),
    ("toml_mechanism", arkad_fuzz::toml_mechanism),
    ("csv", arkad_fuzz::csv),
    ("eval_json", arkad_fuzz::eval_json),
    ("ik_json", arkad_fuzz::ik_json),
    ("otg_json", arkad_fuzz::otg_json),
    ("cli_eval", arkad_fuzz::cli_eval),
    ("cli_ik", arkad_fuzz::cli_ik),
    ("cli_otg", arkad_fuzz::cli_otg),
    ("collision_batch", arkad_fuzz::collision_batch),
    ("view_http", arkad_fuzz::view_http),
    ("mesh", arkad_fuzz::mesh),
    ("xacro", arkad_fuzz::xacro),
];

/// The files of `folder`, sorted so that failures list in a stable order; none if absent.
fn files(folder: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return Vec::new();
    };
    let mut all: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    all.sort();
    all
}

/// Runs `target` on every file of `folder`; returns how many ran and the ones that panicked.
fn replay(folder: &Path, target: Target) -> (usize, Vec<String>) {
    let mut failures = Vec::new();
    let inputs = files(folder);
    for path in &inputs {
        let bytes = std::fs::read(path).unwrap();
        if let Err(panic) = catch_unwind(AssertUnwindSafe(|| target(&bytes))) {
            let message = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failures.push(format!("{}: {message}", path.display()));
        }
    }
    (inputs.len(), failures)
}

fn replay_all(kind: &str) -> usize {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(kind);
    let mut total = 0;
    let mut failures = Vec::new();
    for (name, target) in TARGETS {
        let (count, failed) = replay(&root.join(name), *target);
        total += count;
        failures.extend(failed);
    }
    assert!(
        failures.is_empty(),
        "{} of {total} {kind} inputs fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
    total
}

#[test]
fn corpora_replay_without_failures() {
    // The corpora are committed; an empty replay would mean they went missing.
    assert!(replay_all("corpus") > 0, "no corpus files found");
}

#[test]
fn regressions_replay_without_failures() {
    replay_all("regressions");
}

#[test]
fn every_target_has_a_corpus() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus");
    for (name, _) in TARGETS {
        assert!(
            !files(&root.join(name)).is_empty(),
            "corpus/{name} is empty"
        );
    }
}
