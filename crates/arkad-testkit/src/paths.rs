//! Locating the shared data directory (reference files and URDFs).

use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// Name of the environment variable that overrides the location of the `shared/` directory.
///
/// It must point at the `shared/` directory itself (the one holding `reference/` and
/// `robots/`). Use an absolute path: cargo runs each test binary with the current directory
/// set to the crate under test, so a relative path means something different in each crate.
pub const SHARED_DIR_ENV: &str = "ARKAD_SHARED_DIR";

/// The default `shared/` directory: `<workspace root>/../shared`, found from this crate's
/// manifest directory (`crates/arkad-testkit` → `../../../shared`).
fn default_shared_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared")
}

fn shared_dir_from(env_value: Option<OsString>) -> PathBuf {
    let dir = match env_value {
        Some(v) if !v.is_empty() => PathBuf::from(v),
        _ => default_shared_dir(),
    };
    // Clean up the `..` components for readable messages; keep the raw path if it does not
    // exist, so that the eventual "file not found" panic names what was tried.
    std::fs::canonicalize(&dir).unwrap_or(dir)
}

/// The `shared/` directory that holds `reference/` and `robots/urdf/`.
///
/// This is `$ARKAD_SHARED_DIR` if that variable is set and non-empty, and otherwise
/// `<workspace root>/../shared` (the CI layout, with `shared/` cloned beside the repository).
/// The path is canonicalised when it exists. Nothing is checked here; the loaders panic with
/// the full path if a file is missing.
pub fn shared_dir() -> PathBuf {
    shared_dir_from(std::env::var_os(SHARED_DIR_ENV))
}

/// The directory of the reference JSON files: `shared_dir()/reference`.
pub fn reference_dir() -> PathBuf {
    shared_dir().join("reference")
}

/// The path of a robot's URDF: `shared_dir()/robots/urdf/<name>.urdf`, e.g.
/// `urdf_path("panda")`.
pub fn urdf_path(name: &str) -> PathBuf {
    shared_dir()
        .join("robots")
        .join("urdf")
        .join(format!("{name}.urdf"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_points_beside_the_workspace() {
        let d = shared_dir_from(None);
        assert!(d.ends_with("shared"), "{}", d.display());
        // Same directory whether or not the variable is set to the empty string.
        assert_eq!(shared_dir_from(Some(OsString::new())), d);
    }

    #[test]
    fn env_override_is_used_verbatim_when_missing() {
        let d = shared_dir_from(Some(OsString::from("/nonexistent/arkad/shared")));
        assert_eq!(d, PathBuf::from("/nonexistent/arkad/shared"));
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
