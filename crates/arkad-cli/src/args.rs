//! Options shared by the commands: the robot and its variants, joint values, output format.
//!
//! Each group is flattened (`#[command(flatten)]`) where the command lists those flags, so a
//! flag shared by several commands is declared, documented and parsed once. A command whose
//! flag says something of its own (what its JSON holds, which angles `--deg` converts) keeps
//! its own field.

use std::io::Read;
use std::path::Path;

use arkad::model::robots::{self, LoadOptions, Loaded};
use arkad::model::{JointKind, PackageResolver};
use arkad::spatial::{Inertia, Transform, TransformExt};
use arkad::Model;
use nalgebra::{Matrix3, Vector3};

use crate::CliError;

/// The robot argument and the options that modify the model.
#[derive(clap::Args, Debug, Clone)]
pub struct RobotArgs {
    /// A built-in robot name (see `arkad robots`), a .urdf, .xacro (.urdf.xacro) or .toml
    /// file, or `-`: a URDF, xacro or TOML description on standard input (told apart by
    /// content).
    pub robot: String,
    /// A xacro argument NAME=VALUE for `$(arg NAME)` (repeatable; xacro robots only).
    #[arg(long = "xacro-arg", value_name = "NAME=VALUE")]
    pub xacro_arg: Vec<String>,
    /// End-effector frame (URDF models): the chain from the root to it is the model.
    #[arg(long)]
    pub ee: Option<String>,
    /// Tool transform after the end-effector frame: x,y,z,roll,pitch,yaw (m, rad; degrees
    /// with --deg). Replaces the tool of a DH description.
    #[arg(long, allow_hyphen_values = true)]
    pub tool: Option<String>,
    /// Point-mass payload at the tool frame: m,cx,cy,cz (kg, m in the tool frame).
    #[arg(long, allow_hyphen_values = true)]
    pub payload: Option<String>,
    /// Gravity in the world frame: gx,gy,gz (m/s²).
    #[arg(long, allow_hyphen_values = true)]
    pub gravity: Option<String>,
    /// Where package NAME is: resolves package://NAME/… URIs (repeatable; searched before
    /// ARKAD_PACKAGE_PATH, ROS_PACKAGE_PATH, AMENT_PREFIX_PATH and the folders above the file).
    #[arg(long = "package-path", value_name = "NAME=DIR")]
    pub package_path: Vec<String>,
    /// The SRDF (planning groups, group states, end effectors, disabled collision pairs);
    /// by default srdf/NAME.srdf beside the description's urdf/ folder, when it exists.
    #[arg(long)]
    pub srdf: Option<std::path::PathBuf>,
    /// A planning group of the SRDF whose tip is the end effector (instead of --ee).
    #[arg(long, conflicts_with = "ee")]
    pub group: Option<String>,
}

/// `--json`, where it means the command's result as one JSON value instead of text.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct OutputFormat {
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// `--deg`, where it converts only the joint values read.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct AngleUnits {
    /// Read joint values in degrees for revolute joints.
    #[arg(long)]
    pub deg: bool,
}

/// The configuration `--q` (or `--state`) of the commands that analyse one configuration.
#[derive(clap::Args, Debug, Clone)]
pub struct Configuration {
    /// Joint values, comma separated, root to tip (rad or m; degrees for revolute joints with --deg).
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present = "state",
        conflicts_with = "state"
    )]
    pub q: Option<String>,
    /// A group state of the SRDF instead of --q (joints it does not name: mid-range).
    #[arg(long)]
    pub state: Option<String>,
}

impl Configuration {
    /// The configuration for `model`: --q (see [`parse_q`]) or the SRDF group state --state.
    pub fn resolve(&self, model: &Model, deg: bool) -> Result<Vec<f64>, CliError> {
        configuration(model, self.q.as_deref(), self.state.as_deref(), deg)
    }
}

/// `--q TEXT` or `--state NAME` for `model` (one of them given; clap enforces it).
pub fn configuration(
    model: &Model,
    q: Option<&str>,
    state: Option<&str>,
    deg: bool,
) -> Result<Vec<f64>, CliError> {
    match (q, state) {
        (Some(t), _) => parse_q(model, "--q", t, deg),
        (None, Some(s)) => Ok(model.group_state_q(s)?),
        (None, None) => Err(CliError::Input("give --q or --state".into())),
    }
}

/// The joint positions and velocities of the dynamics commands; each command adds the third
/// vector it needs (`--qdd` or `--tau`).
#[derive(clap::Args, Debug, Clone)]
pub struct StateArgs {
    /// Joint positions, comma separated (rad or m).
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present = "state",
        conflicts_with = "state"
    )]
    pub q: Option<String>,
    /// A group state of the SRDF instead of --q.
    #[arg(long)]
    pub state: Option<String>,
    /// Joint velocities (rad/s or m/s); zero when omitted.
    #[arg(long, allow_hyphen_values = true)]
    pub qd: Option<String>,
}

impl StateArgs {
    /// The joint positions for `model`: --q or the SRDF group state --state.
    pub fn positions(&self, model: &Model) -> Result<Vec<f64>, CliError> {
        configuration(model, self.q.as_deref(), self.state.as_deref(), false)
    }
}

/// Samples of a time series a command computes or writes (`--dt` over a duration): at most
/// this many, as the library's operational paths. 10⁷ samples are 2.8 hours at 1 kHz.
pub const MAX_TIME_SAMPLES: f64 = 1e7;

/// Configurations sampled for a workspace (`workspace --samples`, `report --samples`): at
/// most this many, 100 times the default of `arkad workspace`; their points take 480 MB.
pub const MAX_WORKSPACE_SAMPLES: f64 = 2e7;

/// Calls of one timed loop times its repetitions (`bench --iters × --reps`, `report
/// --bench-iters × 3`): at most this many, some minutes for the slowest entry.
pub const MAX_TIMED_CALLS: f64 = 1e8;

/// Refuses up front a size argument that would exhaust memory or time: `flag`, given as
/// `value`, implies `size` `what`, which is above `cap`. One line naming all four (exit 2).
pub fn check_cap(
    flag: &str,
    value: impl std::fmt::Display,
    size: f64,
    what: &str,
    cap: f64,
) -> Result<(), CliError> {
    over_cap(flag, value, size, what, cap).map_or(Ok(()), |m| Err(CliError::Input(m)))
}

/// The message of [`check_cap`], `None` within the cap.
pub fn over_cap(
    flag: &str,
    value: impl std::fmt::Display,
    size: f64,
    what: &str,
    cap: f64,
) -> Option<String> {
    if size <= cap {
        return None;
    }
    let size = if size.is_finite() {
        format!("{size:.3e}")
    } else {
        "unboundedly many".to_string()
    };
    Some(format!(
        "{flag} {value}: {size} {what}, above the cap of {cap:e}"
    ))
}

/// Parses a comma-separated list of numbers.
pub fn parse_list(what: &str, text: &str) -> Result<Vec<f64>, CliError> {
    text.split(',')
        .map(|s| {
            let s = s.trim();
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| CliError::Input(format!("{what}: '{s}' is not a finite number")))
        })
        .collect()
}

fn parse_fixed<const N: usize>(what: &str, text: &str, names: &str) -> Result<[f64; N], CliError> {
    let v = parse_list(what, text)?;
    v.clone().try_into().map_err(|_| {
        CliError::Input(format!(
            "{what}: expected {N} values ({names}), got {}",
            v.len()
        ))
    })
}

/// Largest robot description read from standard input (64 MiB).
const MAX_STDIN_BYTES: u64 = 64 << 20;

impl RobotArgs {
    /// How package URIs resolve: the --package-path pairs, then the environment
    /// (`ARKAD_PACKAGE_PATH`, `ROS_PACKAGE_PATH`, `AMENT_PREFIX_PATH`).
    pub fn package_resolver(&self) -> Result<PackageResolver, CliError> {
        let mut r = PackageResolver::from_env()?;
        for pair in &self.package_path {
            r = r.with_package_pair("--package-path", pair)?;
        }
        Ok(r)
    }

    /// Loads the robot and applies --tool, --payload and --gravity; mesh files are not read.
    pub fn load(&self, deg: bool) -> Result<Loaded, CliError> {
        self.load_robot(deg, false, false)
    }

    /// [`load`](Self::load), reading the mesh files too; what could not be read is in
    /// [`Loaded::warnings`] (for `--json` outputs), not printed. Without --ee or --group
    /// the model is the full tree, not reduced to a chain.
    pub fn load_with_meshes(&self, deg: bool) -> Result<Loaded, CliError> {
        self.load_robot(deg, true, true)
    }

    /// [`load`](Self::load) (the same chain), reading the mesh files too, for the commands
    /// that draw the robot (`view`, `report`); what could not be read is in
    /// [`Loaded::warnings`].
    pub fn load_for_drawing(&self, deg: bool) -> Result<Loaded, CliError> {
        self.load_robot(deg, true, false)
    }

    /// Refuses `-` as the robot for `command`, which reads its own data from standard input.
    pub fn reject_stdin(&self, command: &str) -> Result<(), CliError> {
        if self.robot == "-" {
            return Err(CliError::Input(format!(
                "ROBOT '-': {command} reads its requests from standard input, so the robot cannot come from there too; give a file"
            )));
        }
        Ok(())
    }

    /// Whether the model is the description as written: no --ee, --group, --tool, --payload
    /// or --gravity (what `info --export urdf` of a xacro file writes as the expansion).
    pub fn is_unmodified(&self) -> bool {
        self.ee.is_none()
            && self.group.is_none()
            && self.tool.is_none()
            && self.payload.is_none()
            && self.gravity.is_none()
    }

    fn load_robot(
        &self,
        deg: bool,
        read_meshes: bool,
        keep_full: bool,
    ) -> Result<Loaded, CliError> {
        let mut options = LoadOptions::default();
        options.ee.clone_from(&self.ee);
        options.group.clone_from(&self.group);
        options.srdf.clone_from(&self.srdf);
        options.packages = self.package_resolver()?;
        options.read_meshes = read_meshes;
        options.keep_full = keep_full;
        options.xacro_args = self.xacro_args()?;
        let mut loaded = if self.robot == "-" {
            self.load_stdin(&options)?
        } else {
            robots::load_with(&self.robot, &options)?
        };
        // A file's doubtful numbers are the user's to know of; the built-ins' are documented.
        if self.robot == "-" || Path::new(&self.robot).is_file() {
            for w in loaded.full.warnings() {
                eprintln!("warning: {w}");
            }
        }
        let mut model = loaded.model.clone();
        if let Some(t) = &self.tool {
            let [x, y, z, r, p, w] = parse_fixed::<6>("--tool", t, "x,y,z,roll,pitch,yaw")?;
            let k = if deg {
                std::f64::consts::PI / 180.0
            } else {
                1.0
            };
            model = model.with_tool(Transform::from_xyz_rpy([x, y, z], [r * k, p * k, w * k]));
        }
        if let Some(p) = &self.payload {
            let [m, cx, cy, cz] = parse_fixed::<4>("--payload", p, "m,cx,cy,cz")?;
            if m < 0.0 {
                return Err(CliError::Input(format!("--payload: negative mass {m}")));
            }
            model =
                model.with_payload(Inertia::new(m, Vector3::new(cx, cy, cz), Matrix3::zeros()))?;
        }
        if let Some(g) = &self.gravity {
            model =
                model.with_gravity(Vector3::from(parse_fixed::<3>("--gravity", g, "gx,gy,gz")?))?;
        }
        loaded.model = model;
        Ok(loaded)
    }

    /// `-` as the robot: a URDF, xacro or TOML description on standard input, told apart by
    /// content (TOML does not start with `<`; xacro binds or uses the `xacro:` prefix).
    /// Relative paths and `$(find …)` resolve against the working directory.
    fn load_stdin(&self, options: &LoadOptions) -> Result<Loaded, CliError> {
        let mut text = String::new();
        std::io::stdin()
            .take(MAX_STDIN_BYTES + 1)
            .read_to_string(&mut text)
            .map_err(|e| CliError::Input(format!("ROBOT '-': standard input: {e}")))?;
        if text.len() as u64 > MAX_STDIN_BYTES {
            return Err(CliError::Input(format!(
                "ROBOT '-': standard input holds more than {MAX_STDIN_BYTES} bytes"
            )));
        }
        if text.trim().is_empty() {
            return Err(CliError::Input("ROBOT '-': standard input is empty".into()));
        }
        let dir = std::env::current_dir().unwrap_or_default();
        Ok(robots::load_str(&text, "<stdin>", &dir, options)?)
    }

    /// The `--xacro-arg NAME=VALUE` pairs.
    fn xacro_args(&self) -> Result<Vec<(String, String)>, CliError> {
        self.xacro_arg
            .iter()
            .map(|a| match a.split_once('=') {
                Some((n, v)) if !n.trim().is_empty() => Ok((n.trim().to_string(), v.to_string())),
                _ => Err(CliError::Input(format!(
                    "--xacro-arg '{a}': expected NAME=VALUE"
                ))),
            })
            .collect()
    }
}

/// Parses a configuration for `model` given with `flag` (`--q`, `--seed`, `--q0`, …, named in
/// the errors), converting revolute joints from degrees with `deg`.
pub fn parse_q(model: &Model, flag: &str, text: &str, deg: bool) -> Result<Vec<f64>, CliError> {
    let mut q = parse_list(flag, text)?;
    if q.len() != model.nq() {
        return Err(CliError::Input(format!(
            "{flag}: {} has {} joints ({}), got {} values",
            model.name(),
            model.nq(),
            model.dof_names().join(", "),
            q.len()
        )));
    }
    if deg {
        for (k, v) in q.iter_mut().enumerate() {
            if model.dof_joint(k).kind == JointKind::Revolute {
                *v = v.to_radians();
            }
        }
    }
    Ok(q)
}

/// Converts a joint value for display (degrees for revolute joints with `deg`).
pub fn show_joint_value(model: &Model, k: usize, v: f64, deg: bool) -> f64 {
    if deg && model.dof_joint(k).kind == JointKind::Revolute {
        v.to_degrees()
    } else {
        v
    }
}
