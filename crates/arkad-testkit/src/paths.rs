//! Locating the test data vendored in the repository (reference files and robot descriptions).
//!
//! Everything the tests read lives in `tests/data/` at the workspace root, so a fresh clone
//! passes its own tests with nothing beside it; `tests/data/README.md` gives each file's
//! provenance and licence.

use std::path::{Path, PathBuf};

/// The workspace root, found from this crate's manifest directory (`crates/arkad-testkit`).
fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The test data directory `<workspace root>/tests/data`, which holds `reference/` and
/// `robots/`.
///
/// The path is canonicalised when it exists (readable messages, no `..`). Nothing is checked
/// here; the loaders panic with the full path if a file is missing.
pub fn data_dir() -> PathBuf {
    let dir = workspace_root().join("tests").join("data");
    // Keep the raw path if it does not exist, so the eventual "file not found" panic names
    // what was tried.
    std::fs::canonicalize(&dir).unwrap_or(dir)
}

/// The directory of the reference JSON files: `data_dir()/reference`.
pub fn reference_dir() -> PathBuf {
    data_dir().join("reference")
}

/// The path of a robot's URDF: `data_dir()/robots/urdf/<name>.urdf`, e.g.
/// `urdf_path("panda")`.
pub fn urdf_path(name: &str) -> PathBuf {
    data_dir()
        .join("robots")
        .join("urdf")
        .join(format!("{name}.urdf"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_dir_is_inside_the_workspace() {
        let d = data_dir();
        assert!(d.ends_with("tests/data"), "{}", d.display());
        let root = std::fs::canonicalize(workspace_root()).expect("the workspace root exists");
        assert!(
            d.starts_with(&root),
            "{} not under {}",
            d.display(),
            root.display()
        );
        assert!(
            d.join("README.md").is_file(),
            "{} has no README.md",
            d.display()
        );
    }

    #[test]
    fn reference_and_urdf_paths_exist() {
        let r = reference_dir();
        assert!(r.is_dir(), "reference dir {} not found", r.display());
        for name in ["panda", "ur5", "iiwa", "double_pendulum"] {
            let p = urdf_path(name);
            assert!(p.is_file(), "URDF {} not found", p.display());
        }
    }
}
