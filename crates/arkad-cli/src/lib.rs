//! `arkad`: the command-line shell over the arkad library. The only crate that prints.
//!
//! The commands live in this library target so that their pure parts (the per-line answers of
//! the batch streams, the viewer's request handler, the report) can be called without a
//! process or a socket, by the fuzz targets and the Python package; `src/main.rs` only calls
//! [`run`].
//!
//! Exit codes: 0 success, 1 an I/O failure on output, 2 bad input (unknown robot, malformed
//! file, wrong joint count, …), 3 a solver found no solution.

#[macro_use]
mod output;
mod args;
mod bench;
mod commands;
mod joints;
mod render;
mod report;
mod stream;

use std::process::ExitCode;

/// The pure parts of the commands, callable without a process or a socket: what the fuzz
/// targets drive.
pub mod entry_points {
    /// The JSON-lines streams: the answer to one line (its bytes, without the end of line)
    /// of `arkad eval`, `arkad ik --batch` and `arkad otg --batch`, and the stream driver
    /// they share.
    pub mod streams {
        pub use crate::commands::collision::answer_line as collision_line;
        pub use crate::commands::eval::answer_line as eval_line;
        pub use crate::commands::ik::answer_line as ik_line;
        pub use crate::commands::otg::answer_line as otg_line;
        pub use crate::stream::{answer_lines, MAX_LINE_BYTES};
    }

    /// `arkad report`: the report built and written without printing (the Python package's
    /// `arkad.report`).
    pub mod report {
        pub use crate::report::{write, Settings, Subject, Summary};
    }

    /// `arkad view`: the viewer's state, its request handler, and the whole exchange of one
    /// connection from bytes to bytes.
    pub mod view {
        pub use crate::commands::view::{
            answer_bytes, handle, Request, Response, Viewer, MAX_BODY_BYTES,
        };
    }
}

use clap::{Parser, Subcommand};

/// What a command can fail with, and the exit code that goes with it.
#[derive(Debug)]
pub enum CliError {
    /// Bad input: exit 2.
    Input(String),
    /// A solver ran but found no solution: exit 3.
    NoSolution(String),
    /// Writing the output failed: exit 1.
    Output(String),
}

impl From<arkad::Error> for CliError {
    fn from(e: arkad::Error) -> Self {
        CliError::Input(e.to_string())
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Output(e.to_string())
    }
}

/// Result of a command.
pub type CliResult = Result<(), CliError>;

#[derive(Parser)]
#[command(
    name = "arkad",
    version,
    about = "Robot manipulator kinematics and dynamics"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Parsed once per run, so the size difference between the variants does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand)]
enum Command {
    /// List the built-in robots.
    Robots(commands::robots::Args),
    /// Print a robot model: DH table or joint list, limits, masses; optionally export it.
    Info(commands::info::Args),
    /// Direct kinematics: the end-effector pose at a configuration.
    Fk(commands::kinematics::fk::Args),
    /// Inverse kinematics: every analytic solution, or a numeric one within the joint limits.
    Ik(commands::ik::Args),
    /// Batch interface: JSON lines in on standard input, one JSON line out per line.
    Eval(commands::eval::Args),
    /// Self-collision and obstacle check: colliding pairs, distances, witness points.
    Collision(commands::collision::Args),
    /// Time the library's hot paths on this machine (ns per call).
    Bench(commands::bench::Args),
    /// The end-effector Jacobian: geometric (aligned, local or world frame) or analytical.
    Jacobian(commands::kinematics::jacobian::Args),
    /// Singularity analysis: rank, lost directions, null motions, boundary or internal.
    Singularity(commands::kinematics::singularity::Args),
    /// Statics: the joint torques that hold an end-effector wrench, or the wrench of torques.
    Statics(commands::kinematics::statics::Args),
    /// Manipulability measure and velocity/force ellipsoids; --svg draws the ellipses.
    Manipulability(commands::kinematics::manipulability::Args),
    /// Inverse dynamics at a state: τ and its parts (inertial, Coriolis, gravity, friction), M, C, g.
    Dynamics(commands::dynamics::Args),
    /// Forward dynamics: the joint accelerations a torque produces (ABA), optionally their derivatives.
    Fd(commands::dynamics::fd::Args),
    /// Simulate a robot under a torque law; CSV out, optional SVG plot.
    Simulate(commands::dynamics::simulate::Args),
    /// Parallel robots: Stewart-Gough platform (ik, fk, jacobian, workspace) and delta robot.
    Parallel(commands::parallel::Args),
    /// Degrees of freedom of a robot or mechanism: Grübler-Kutzbach and constraint rank.
    Mobility(commands::mobility::Args),
    /// Reachable workspace (volume, cross-sections) and, with --dexterous, its dexterity.
    Workspace(commands::workspace::Args),
    /// Point-to-point and multi-point joint trajectories: samples as a table, JSON or CSV; SVG plot.
    Traj(commands::traj::Args),
    /// Time-optimal jerk-limited state-to-state motion (JSON in, JSON out).
    Otg(commands::otg::Args),
    /// Operational-space path (line, arc, spline) with a timing law, Frenet frames and IK.
    Path(commands::path::Args),
    /// An optimised excitation trajectory for identification (Fourier series), sampled to CSV.
    Excite(commands::identification::excite::Args),
    /// Identify the dynamic parameters from a log: base parameters, σ, fit, validation.
    Identify(commands::identification::identify::Args),
    /// A self-contained HTML analysis report: model, workspace, trajectory, control, timing.
    Report(report::Args),
    /// Kinematic calibration: DH, base and tool errors from measured poses; report and TOML.
    Calibrate(commands::calibrate::Args),
    /// Interactive 3-D viewer in the browser: a local server on 127.0.0.1, sliders, live pose.
    View(commands::view::Args),
}

/// Parses the command line, runs the command and maps its outcome to the exit code.
pub fn run() -> ExitCode {
    quiet_mesh_reader_panics();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            let _ = e.print(); // --help, --version
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            // One readable line: clap's message without its usage block and hint.
            let text = e.render().to_string();
            let message: Vec<&str> = text
                .lines()
                .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect();
            eprintln!("{}", message.join(" "));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Robots(a) => commands::robots::run(a),
        Command::Info(a) => commands::info::run(a),
        Command::Fk(a) => commands::kinematics::fk::run(a),
        Command::Ik(a) => commands::ik::run(a),
        Command::Eval(a) => commands::eval::run(a),
        Command::Collision(a) => commands::collision::run(a),
        Command::Bench(a) => commands::bench::run(a),
        Command::Jacobian(a) => commands::kinematics::jacobian::run(a),
        Command::Singularity(a) => commands::kinematics::singularity::run(a),
        Command::Statics(a) => commands::kinematics::statics::run(a),
        Command::Manipulability(a) => commands::kinematics::manipulability::run(a),
        Command::Dynamics(a) => commands::dynamics::run(a),
        Command::Fd(a) => commands::dynamics::fd::run(a),
        Command::Simulate(a) => commands::dynamics::simulate::run(a),
        Command::Parallel(a) => commands::parallel::run(a),
        Command::Mobility(a) => commands::mobility::run(a),
        Command::Workspace(a) => commands::workspace::run(a),
        Command::Traj(a) => commands::traj::run(a),
        Command::Otg(a) => commands::otg::run(a),
        Command::Path(a) => commands::path::run(a),
        Command::Excite(a) => commands::identification::excite::run(a),
        Command::Identify(a) => commands::identification::identify::run(a),
        Command::Report(a) => report::run(a),
        Command::Calibrate(a) => commands::calibrate::run(a),
        Command::View(a) => commands::view::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Input(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(2)
        }
        Err(CliError::NoSolution(m)) => {
            eprintln!("no solution: {m}");
            ExitCode::from(3)
        }
        Err(CliError::Output(m)) => {
            // A closed pipe (`arkad eval … | head`) is not worth a message.
            if !m.contains("Broken pipe") {
                eprintln!("error: {m}");
            }
            ExitCode::from(1)
        }
    }
}

/// mesh-loader can panic on a malformed mesh file; the library catches the panic and reports
/// the file as a one-line warning, so the panic message is not printed as well (the CLI prints
/// one line per fault). Every other panic keeps the default report.
fn quiet_mesh_reader_panics() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let in_mesh_reader = info
            .location()
            .is_some_and(|l| l.file().contains("mesh-loader"));
        if !in_mesh_reader {
            default(info);
        }
    }));
}
