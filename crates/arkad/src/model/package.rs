//! Where the files a robot description names are: `package://NAME/rest`, `file://` and
//! relative URIs, resolved the way ROS tools do, with arkad's own search path first
//! ([`PackageResolver`]).

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The environment variable of arkad's own package path: `NAME=DIR` pairs separated by `:`.
pub const ARKAD_PACKAGE_PATH: &str = "ARKAD_PACKAGE_PATH";

/// Resolves `package://` and file URIs of one robot description.
///
/// [`PackageResolver::find_package`] looks for a package `NAME`, in this order:
///
/// 1. the directories given explicitly ([`PackageResolver::with_package`]: the CLI's
///    `--package-path NAME=DIR`, repeatable), then those of the `ARKAD_PACKAGE_PATH`
///    variable (`NAME=DIR` pairs separated by `:`);
/// 2. each directory of `ROS_PACKAGE_PATH` (ROS 1, `:`-separated) and each prefix of
///    `AMENT_PREFIX_PATH` (ROS 2): the directory itself or one below it (`DIR/*`, searched
///    one level deep as `rospack` does for a package's own folder) whose `package.xml` has
///    `<name>NAME</name>`, or `PREFIX/share/NAME` (the ament layout);
/// 3. a directory called `NAME` among the ancestors of the description file, or beside one
///    of them (a package checked out next to the one being read).
///
/// `file://PATH` is `PATH` (absolute, or relative to the description file's directory, as is a
/// URI without a scheme). A file that does not exist is not resolved: the caller gets every
/// path tried, to name in its warning.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PackageResolver {
    /// Explicit `NAME → DIR` mappings, first given first.
    packages: Vec<(String, PathBuf)>,
    /// The mappings of `ARKAD_PACKAGE_PATH`, searched after the explicit ones.
    env_packages: Vec<(String, PathBuf)>,
    /// ROS 1 package path directories.
    ros_package_path: Vec<PathBuf>,
    /// ROS 2 ament prefixes.
    ament_prefix_path: Vec<PathBuf>,
    /// The description file the URIs are relative to.
    description_file: Option<PathBuf>,
}

/// Why a URI did not resolve: every candidate path that was tried, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Unresolved {
    /// The URI as written.
    pub uri: String,
    /// The paths tried (none when the package was not found anywhere, see `packages_tried`).
    pub tried: Vec<PathBuf>,
}

impl PackageResolver {
    /// A resolver with no package directories and no description file.
    pub fn new() -> Self {
        Self::default()
    }

    /// A resolver reading `ARKAD_PACKAGE_PATH`, `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`
    /// from the environment. A malformed `ARKAD_PACKAGE_PATH` entry (no `=`) is an error
    /// naming the variable.
    pub fn from_env() -> Result<Self> {
        let var = |name: &str| std::env::var_os(name).map(|v| v.to_string_lossy().into_owned());
        Self::from_variables(
            var(ARKAD_PACKAGE_PATH).as_deref(),
            var("ROS_PACKAGE_PATH").as_deref(),
            var("AMENT_PREFIX_PATH").as_deref(),
        )
    }

    /// A resolver from the values of the three variables (`None`: unset), as [`from_env`]
    /// reads them; for tests and for hosts that pass their own environment.
    ///
    /// [`from_env`]: Self::from_env
    pub fn from_variables(
        arkad: Option<&str>,
        ros_package_path: Option<&str>,
        ament_prefix_path: Option<&str>,
    ) -> Result<Self> {
        let mut r = Self::new();
        for pair in arkad.unwrap_or("").split(':').filter(|p| !p.is_empty()) {
            let (name, dir) =
                parse_pair(pair).map_err(|why| Error::invalid(ARKAD_PACKAGE_PATH, why))?;
            r.env_packages.push((name, dir));
        }
        let dirs = |v: Option<&str>| -> Vec<PathBuf> {
            v.unwrap_or("")
                .split(':')
                .filter(|p| !p.is_empty())
                .map(PathBuf::from)
                .collect()
        };
        r.ros_package_path = dirs(ros_package_path);
        r.ament_prefix_path = dirs(ament_prefix_path);
        Ok(r)
    }

    /// The resolver with package `name` at `dir`, searched after the explicit mappings given
    /// before it and before those of `ARKAD_PACKAGE_PATH`.
    pub fn with_package(mut self, name: impl Into<String>, dir: impl Into<PathBuf>) -> Self {
        self.packages.push((name.into(), dir.into()));
        self
    }

    /// The resolver with a `NAME=DIR` mapping as the CLI's `--package-path` takes it; an
    /// error names `flag` when there is no `=` or either side is empty.
    pub fn with_package_pair(self, flag: &str, pair: &str) -> Result<Self> {
        let (name, dir) = parse_pair(pair).map_err(|why| Error::invalid(flag, why))?;
        Ok(self.with_package(name, dir))
    }

    /// The resolver for URIs of the description file `file` (relative paths and the search
    /// of ancestor directories start from its directory).
    pub fn with_description_file(mut self, file: impl Into<PathBuf>) -> Self {
        self.description_file = Some(file.into());
        self
    }

    /// The description file, if one was given.
    pub fn description_file(&self) -> Option<&Path> {
        self.description_file.as_deref()
    }

    /// The directory of package `name`, searched in the order of the [type
    /// documentation](PackageResolver); `None` when no candidate exists.
    pub fn find_package(&self, name: &str) -> Option<PathBuf> {
        self.package_candidates(name)
            .into_iter()
            .find(|d| d.is_dir())
    }

    /// Every directory that could hold package `name`, in search order (existing or not,
    /// except for the `package.xml` scan, which lists only the matches).
    fn package_candidates(&self, name: &str) -> Vec<PathBuf> {
        let mut out: Vec<PathBuf> = self
            .packages
            .iter()
            .chain(&self.env_packages)
            .filter(|(n, _)| n == name)
            .map(|(_, d)| d.clone())
            .collect();
        for dir in &self.ros_package_path {
            out.extend(manifest_matches(dir, name));
        }
        for prefix in &self.ament_prefix_path {
            out.extend(manifest_matches(prefix, name));
            out.push(prefix.join("share").join(name));
        }
        if let Some(dir) = self.base_dir() {
            for a in dir.ancestors() {
                if a.file_name().is_some_and(|f| f == name) {
                    out.push(a.to_path_buf());
                }
                out.push(a.join(name));
            }
        }
        out
    }

    /// The directory relative URIs are resolved against: the description file's.
    fn base_dir(&self) -> Option<PathBuf> {
        let f = self.description_file.as_ref()?;
        let dir = f.parent().unwrap_or(Path::new(""));
        Some(if dir.as_os_str().is_empty() {
            PathBuf::from(".")
        } else {
            dir.to_path_buf()
        })
    }

    /// The existing file `uri` names, or every path tried.
    pub fn resolve(&self, uri: &str) -> std::result::Result<PathBuf, Unresolved> {
        let tried: Vec<PathBuf> = if let Some(rest) = uri.strip_prefix("package://") {
            let (pkg, rel) = rest.split_once('/').unwrap_or((rest, ""));
            let mut seen = Vec::new();
            for d in self.package_candidates(pkg) {
                let p = d.join(rel);
                if !seen.contains(&p) {
                    seen.push(p);
                }
            }
            seen
        } else {
            let path = uri.strip_prefix("file://").unwrap_or(uri);
            let p = Path::new(path);
            vec![match self.base_dir() {
                Some(base) if p.is_relative() => base.join(p),
                _ => p.to_path_buf(),
            }]
        };
        match tried.iter().find(|p| p.is_file()) {
            Some(p) => Ok(p.clone()),
            None => Err(Unresolved {
                uri: uri.to_string(),
                tried,
            }),
        }
    }
}

/// `NAME=DIR`, both non-empty.
fn parse_pair(pair: &str) -> std::result::Result<(String, PathBuf), String> {
    match pair.split_once('=') {
        Some((n, d)) if !n.trim().is_empty() && !d.trim().is_empty() => {
            Ok((n.trim().to_string(), PathBuf::from(d.trim())))
        }
        _ => Err(format!(
            "'{pair}' is not NAME=DIR (a package name, '=', its directory)"
        )),
    }
}

/// `dir` and the directories directly below it whose `package.xml` declares `<name>NAME</name>`.
fn manifest_matches(dir: &Path, name: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if manifest_name(dir).as_deref() == Some(name) {
        out.push(dir.to_path_buf());
    }
    if let Ok(entries) = std::fs::read_dir(dir) {
        let mut subs: Vec<PathBuf> = entries
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect();
        subs.sort();
        out.extend(
            subs.into_iter()
                .filter(|s| manifest_name(s).as_deref() == Some(name)),
        );
    }
    out
}

/// The `<name>` of `dir/package.xml`, if it has one.
fn manifest_name(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("package.xml")).ok()?;
    let start = text.find("<name>")? + "<name>".len();
    let end = start + text[start..].find("</name>")?;
    Some(text[start..end].trim().to_string())
}
