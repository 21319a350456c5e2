//! Built-in robots, embedded in the library (no files needed at run time).
//!
//! The DH robots `puma560`, `stanford`, `panda-mdh` and `kr5` carry exactly the parameters of
//! Robotics Toolbox for Python 1.5.0 (`roboticstoolbox.models.DH.*`); `panda`, `ur5` and `iiwa`
//! are the URDFs the shared Pinocchio references were computed from (example-robot-data 6.0.0
//! and pybullet 3.2.7), reduced to the chain that ends at their default end effector.
//! `manocha-canny` is the general 6R arm of Manocha & Canny (1994, Table I), whose example pose
//! has 16 real IK solutions.

use std::path::Path;

use super::Model;
use crate::error::{Error, Result};

/// Where a built-in robot's description comes from.
#[derive(Debug, Clone, Copy)]
enum Source {
    Toml(&'static str),
    /// URDF text and the default end-effector frame.
    Urdf(&'static str, &'static str),
}

/// A built-in robot: its name, a one-line description, and its embedded description.
#[derive(Debug, Clone, Copy)]
pub struct Builtin {
    /// The name `builtin` takes.
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    source: Source,
}

impl Builtin {
    /// The embedded description text (TOML or URDF).
    pub fn text(&self) -> &'static str {
        match self.source {
            Source::Toml(t) | Source::Urdf(t, _) => t,
        }
    }

    /// The default end-effector frame of a URDF robot.
    pub fn default_ee(&self) -> Option<&'static str> {
        match self.source {
            Source::Toml(_) => None,
            Source::Urdf(_, ee) => Some(ee),
        }
    }

    /// Builds the whole model. URDF robots keep every joint (the Panda's fingers too); see
    /// [`builtin`] for the model reduced to the default chain.
    pub fn full_model(&self) -> Result<Model> {
        let source_name = format!("<built-in {}>", self.name);
        let model = match self.source {
            Source::Toml(text) => super::toml::from_toml_str(text, &source_name),
            Source::Urdf(text, _) => super::urdf::from_urdf_str(text, &source_name),
        }?;
        Ok(model
            .with_name(self.name)
            .with_description(self.description))
    }
}

macro_rules! toml_robot {
    ($name:literal, $file:literal, $description:literal) => {
        Builtin {
            name: $name,
            description: $description,
            source: Source::Toml(include_str!(concat!("data/", $file))),
        }
    };
}

/// Every built-in robot.
pub const BUILTINS: &[Builtin] = &[
    toml_robot!(
        "puma560",
        "puma560.toml",
        "Unimation Puma 560, 6R, standard DH, with motors and friction"
    ),
    toml_robot!(
        "stanford",
        "stanford.toml",
        "Stanford arm, RRPRRR, standard DH, with motor inertia"
    ),
    toml_robot!(
        "panda-mdh",
        "panda-mdh.toml",
        "Franka Emika Panda, 7R, modified DH, rigid bodies"
    ),
    toml_robot!(
        "kr5",
        "kr5.toml",
        "KUKA KR5, 6R, standard DH, kinematics only"
    ),
    toml_robot!(
        "manocha-canny",
        "manocha-canny.toml",
        "General 6R arm with 16 real IK solutions (Manocha & Canny 1994), kinematics only"
    ),
    Builtin {
        name: "panda",
        description:
            "Franka Emika Panda, 7R, URDF; end effector panda_hand_tcp, fingers locked at 0",
        source: Source::Urdf(include_str!("data/panda.urdf"), "panda_hand_tcp"),
    },
    Builtin {
        name: "ur5",
        description: "Universal Robots UR5, 6R, URDF; end effector tool0",
        source: Source::Urdf(include_str!("data/ur5.urdf"), "tool0"),
    },
    Builtin {
        name: "iiwa",
        description: "KUKA LBR iiwa 14, 7R, URDF (pybullet); end effector lbr_iiwa_link_7",
        source: Source::Urdf(include_str!("data/iiwa.urdf"), "lbr_iiwa_link_7"),
    },
    toml_robot!(
        "scara",
        "scara.toml",
        "SCARA, RRPR, 0.6 m reach (Adept Cobra s600 proportions)"
    ),
    toml_robot!(
        "gantry",
        "gantry.toml",
        "Cartesian gantry, PPP, 1.2 × 0.8 × 0.5 m"
    ),
    toml_robot!(
        "planar2r",
        "planar2r.toml",
        "Planar 2R arm, 1 m links (Siciliano et al. 2009, §7.3.2)"
    ),
    toml_robot!(
        "planar3r",
        "planar3r.toml",
        "Planar 3R arm, 0.5 m links (Siciliano et al. 2009, §3.7)"
    ),
];

/// Looks up a built-in by name (`_` and `-` are interchangeable: `panda_mdh` works).
pub fn find(name: &str) -> Option<&'static Builtin> {
    let key = name.replace('_', "-");
    BUILTINS.iter().find(|b| b.name == key)
}

/// A built-in robot, reduced to the chain that ends at its default end effector (joints off
/// that chain, such as the Panda's fingers, locked at 0).
///
/// ```
/// let ur5 = arkad::model::robots::builtin("ur5").unwrap();
/// assert_eq!(ur5.nq(), 6);
/// ```
pub fn builtin(name: &str) -> Result<Model> {
    let b = find(name).ok_or_else(|| unknown_robot(name))?;
    let model = b.full_model()?;
    match b.default_ee() {
        Some(ee) => model.reduced_to_chain(ee, None),
        None => Ok(model),
    }
}

fn unknown_robot(name: &str) -> Error {
    Error::UnknownName {
        kind: "robot",
        name: name.to_string(),
        candidates: BUILTINS.iter().map(|b| b.name.to_string()).collect(),
    }
}

/// How a robot argument was resolved.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct Loaded {
    /// The model, reduced to the chosen chain.
    pub model: Model,
    /// The complete model before reduction (for listing frames).
    pub full: Model,
    /// What went wrong with the files the description names but the model does not need:
    /// unresolved or unreadable meshes (see [`Model::with_meshes`]), one line each.
    pub warnings: Vec<String>,
    /// The SRDF file read, if any (given, or found beside the package's `urdf/` folder).
    pub srdf: Option<std::path::PathBuf>,
    /// The URDF text a xacro description expanded to (what `--export urdf` of an unmodified
    /// xacro model writes).
    pub expansion: Option<String>,
}

impl Loaded {
    /// A model and the full model it was reduced from, with nothing else to report.
    pub fn new(model: Model, full: Model) -> Self {
        Self {
            model,
            full,
            warnings: Vec::new(),
            srdf: None,
            expansion: None,
        }
    }
}

/// How [`load_with`] reads a robot beyond its description: the end effector, the SRDF, the
/// meshes.
#[derive(Debug, Clone, Default)]
#[non_exhaustive]
pub struct LoadOptions {
    /// The end-effector frame (`--ee`).
    pub ee: Option<String>,
    /// A planning group of the SRDF whose tip is the end effector (`--group`, instead of `ee`).
    pub group: Option<String>,
    /// The SRDF file (`--srdf`); without it, `srdf/NAME.srdf` beside the description's
    /// `urdf/` folder is read when it exists ([`find_srdf`](super::srdf::find_srdf)).
    pub srdf: Option<std::path::PathBuf>,
    /// How package URIs resolve (the description file is set by [`load_with`]).
    pub packages: super::PackageResolver,
    /// Whether to read the mesh files (resolving them is cheap; reading them is not).
    pub read_meshes: bool,
    /// Whether to skip the reduction to a chain when neither `ee` nor `group` is given:
    /// [`Loaded::model`] is then the full model, branches and all (for listing geometry).
    pub keep_full: bool,
    /// `NAME=VALUE` pairs for a xacro description's `$(arg NAME)` (`--xacro-arg`).
    pub xacro_args: Vec<(String, String)>,
}

/// [`load`] with an SRDF, a planning group as end effector, and mesh files (see
/// [`LoadOptions`]). The SRDF's names are checked against the full model; the reduced model
/// carries it too.
pub fn load_with(robot: &str, options: &LoadOptions) -> Result<Loaded> {
    let described = describe(robot, options)?;
    let file = described.is_file.then(|| Path::new(robot));
    let mut loaded = load_described(described.full, described.default_ee, file, options)?;
    loaded.expansion = described.expansion;
    Ok(loaded)
}

/// A robot argument read, before its SRDF, meshes and chain.
struct Described {
    /// The whole model of the description.
    full: Model,
    /// The built-in's end effector when none is asked for.
    default_ee: Option<&'static str>,
    /// Whether the argument is a file (the place its SRDF, meshes and packages are found from).
    is_file: bool,
    /// The URDF text of a xacro description.
    expansion: Option<String>,
}

/// Reads what a user typed as a robot, by its extension: `.urdf`/`.xml`, `.toml`, `.xacro`
/// (expanded with `options`' arguments, `$(find)` by its package resolver), else a built-in
/// name. `--xacro-arg` for anything but a xacro file is an error.
fn describe(robot: &str, options: &LoadOptions) -> Result<Described> {
    let path = Path::new(robot);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let file = |full| Described {
        full,
        default_ee: None,
        is_file: true,
        expansion: None,
    };
    if ext.as_deref() != Some("xacro") && !options.xacro_args.is_empty() {
        return Err(Error::invalid(
            "--xacro-arg",
            format!("'{robot}' is not a xacro description (.xacro)"),
        ));
    }
    Ok(match ext.as_deref() {
        Some("urdf") | Some("xml") => file(super::urdf::from_urdf_file(path)?),
        Some("toml") => file(super::toml::from_toml_file(path)?),
        Some("xacro") => {
            let urdf = expand_xacro(options, path, None)?;
            let full =
                super::urdf::from_urdf_str(&urdf, &format!("{} (expanded)", path.display()))?;
            Described {
                expansion: Some(urdf),
                ..file(full)
            }
        }
        _ => {
            let b = find(robot).ok_or_else(|| unknown_robot(robot))?;
            Described {
                full: b.full_model()?,
                default_ee: b.default_ee(),
                is_file: false,
                expansion: None,
            }
        }
    })
}

/// Expands the xacro description at `file` with `options`' arguments, `$(find)` by its
/// package resolver; with `text`, that text as if it were the file (its name only places
/// relative includes and the search for packages; errors name `source_name` instead).
fn expand_xacro(options: &LoadOptions, file: &Path, text: Option<(&str, &str)>) -> Result<String> {
    let packages = options.packages.clone().with_description_file(file);
    let find = |name: &str| packages.find_package(name);
    let mut xacro = super::xacro::XacroOptions::new().with_find_package(&find);
    for (n, v) in &options.xacro_args {
        xacro = xacro.with_arg(n.clone(), v.clone());
    }
    match text {
        None => super::xacro::expand_xacro_file(file, &xacro),
        Some((text, source_name)) => {
            if let Some(dir) = file.parent() {
                xacro = xacro.with_base_dir(dir);
            }
            super::xacro::expand_xacro_str(text, source_name, &xacro)
        }
    }
}

/// [`load_with`] for a description given as text (standard input): TOML when it does not
/// start with `<`, else xacro when it binds or uses the `xacro:` prefix, else URDF.
/// `source_name` names it in errors; relative paths, `$(find)` and meshes resolve as for a
/// file of that name in `dir`.
pub fn load_str(
    text: &str,
    source_name: &str,
    dir: &Path,
    options: &LoadOptions,
) -> Result<Loaded> {
    let anchor = dir.join(source_name);
    let is_xml = text
        .trim_start_matches('\u{feff}')
        .trim_start()
        .starts_with('<');
    let is_xacro = is_xml && super::xacro::looks_like_xacro(text);
    if !is_xacro && !options.xacro_args.is_empty() {
        let kind = if is_xml { "URDF" } else { "TOML" };
        return Err(Error::invalid(
            "--xacro-arg",
            format!("{source_name} holds {kind}, not xacro"),
        ));
    }
    let (full, expansion) = if !is_xml {
        (super::toml::from_toml_str(text, source_name)?, None)
    } else if is_xacro {
        let urdf = expand_xacro(options, &anchor, Some((text, source_name)))?;
        let full = super::urdf::from_urdf_str(&urdf, &format!("{source_name} (expanded)"))?;
        (full, Some(urdf))
    } else {
        (super::urdf::from_urdf_str(text, source_name)?, None)
    };
    let mut loaded = load_described(full, None, Some(&anchor), options)?;
    loaded.expansion = expansion;
    Ok(loaded)
}

/// The steps of [`load_with`] and [`load_str`] after the description is read: the SRDF,
/// the meshes (resolved against `file`, the description's path, when there is one), and the
/// chain to the end effector (`default_ee` when `options` names none).
fn load_described(
    mut full: Model,
    default_ee: Option<&str>,
    file: Option<&Path>,
    options: &LoadOptions,
) -> Result<Loaded> {
    let srdf = match (&options.srdf, file) {
        (Some(p), _) => Some(p.clone()),
        (None, Some(f)) => super::srdf::find_srdf(f, full.name()),
        (None, None) => None,
    };
    if let Some(p) = &srdf {
        let semantics = super::srdf::from_srdf_file(p, &full)?;
        full = full.with_semantics(semantics);
    }
    let mut warnings = Vec::new();
    if options.read_meshes {
        let mut resolver = options.packages.clone();
        if let Some(f) = file {
            resolver = resolver.with_description_file(f);
        }
        let (with_meshes, report) = full.with_meshes(&resolver);
        full = with_meshes;
        warnings = report.warnings;
    }
    let group_tip = match &options.group {
        Some(g) => {
            if options.ee.is_some() {
                return Err(Error::invalid(
                    "--group",
                    "give either --group or --ee, not both",
                ));
            }
            Some(full.group_tip(g)?)
        }
        None => None,
    };
    let ee = options.ee.as_deref().or(group_tip.as_deref());
    let mut loaded = if options.keep_full && ee.is_none() {
        Loaded::new(full.clone(), full)
    } else {
        chain(full, ee, default_ee)?
    };
    loaded.warnings = warnings;
    loaded.srdf = srdf;
    Ok(loaded)
}

/// Resolves what a user typed as a robot: a built-in name, a path to a `.urdf`, a `.toml` or a
/// `.xacro` (its `$(find)` by the environment and the folders above it); then picks the end
/// effector.
///
/// For tree models (URDF) the result is reduced to the chain from the root to `ee` (or to the
/// built-in's default end effector, or to the last link when the links form one chain; a
/// branching URDF without `ee` is an error listing the leaf links). DH models have their tool
/// frame as end effector and reject `ee`.
pub fn load(robot: &str, ee: Option<&str>) -> Result<Loaded> {
    let described = describe(robot, &LoadOptions::default())?;
    chain(described.full, ee, described.default_ee)
}

/// Picks the end effector of a loaded model, as [`load`] does: a DH model keeps its tool frame
/// (and rejects `ee`); a tree model is reduced to the chain from the root to `ee`, else to
/// `default_ee`, else to its one leaf link (an error listing the leaf links when it branches).
pub fn chain(full: Model, ee: Option<&str>, default_ee: Option<&str>) -> Result<Loaded> {
    if full.dh().is_some() {
        if let Some(ee) = ee {
            return Err(Error::invalid(
                "--ee",
                format!("'{}' is a DH model: its end effector is the tool frame, so --ee {ee} does not apply", full.name()),
            ));
        }
        return Ok(Loaded::new(full.clone(), full));
    }
    let ee_name = match ee.or(default_ee) {
        Some(e) => e.to_string(),
        None => {
            let leaves = full.leaf_frames();
            if leaves.len() == 1 {
                full.frames()[leaves[0]].name.clone()
            } else if full.njoints() == 0 || !full.is_tree_branching() {
                full.frames()[full.ee_frame()].name.clone()
            } else {
                return Err(Error::invalid(
                    "--ee",
                    format!(
                        "'{}' branches: choose the end effector with --ee (leaf links: {})",
                        full.name(),
                        leaves
                            .iter()
                            .map(|&k| full.frames()[k].name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }
    };
    let model = full.reduced_to_chain(&ee_name, None)?;
    Ok(Loaded::new(model, full))
}
