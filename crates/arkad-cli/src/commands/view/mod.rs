//! `arkad view ROBOT [--port 8080] [--traj FILE]`: an interactive 3-D viewer in the browser.
//!
//! A local HTTP server, bound to 127.0.0.1 only, serves one page (three.js, bundled and
//! embedded in the binary: no network needed) and a small JSON API. Every number on the page
//! comes from the library through the API; the page only places the transforms and points it
//! is given. Requests share one state: the current
//! configuration (starting at the middle of the limits) and the loaded trajectory.
//!
//! # API
//!
//! | request | answer |
//! |---|---|
//! | `GET /` | the page; `GET /viewer.js` its bundle |
//! | `GET /api/model` | `{"name", "description", "nq", "joints": [{"name", "kind", "unit", "lower", "upper", "min", "max"}], "ee_frame", "task", "length", "ellipsoid_seconds", "geometry"}` |
//! | `GET /api/mesh/ID` | the triangles of mesh `ID`, binary (`scene.rs`); 404 for any other path |
//! | `GET /api/state` | the state at the current configuration (below) |
//! | `POST /api/state` `{"q": [...]}` | sets every joint; the new state |
//! | `POST /api/joint` `{"joint": NAME, "value": V}` | moves one joint; the new state |
//! | `GET /api/trajectory` | the loaded trajectory (below), or `null` |
//! | `POST /api/trajectory[?name=FILE]`, CSV body | loads a trajectory; its frames |
//!
//! `lower`/`upper` are the position limits (`null` when absent); `min`/`max` the slider range:
//! the limits, ±π for a continuous revolute joint, ±1 m for an unbounded prismatic one.
//! `length` (m) is the total length of the stick figure at the start, the scale of the drawing;
//! the drawn velocity ellipsoid is the set of end-effector velocities reachable with ‖q̇‖ ≤ 1
//! times `ellipsoid_seconds` (s), chosen so that its largest radius is 15 % of `length` at
//! the start.
//!
//! `geometry` is `{"links": [{"link", "visuals": [E], "collisions": [E]}], "unresolved",
//! "visuals", "meshes"}`: every link with shapes (the library's `Model::geometry`), the links
//! with a visual mesh that was not found or not read (drawn as sticks, listed on the page), the
//! number of visual elements and of meshes served. An element E is `{"name", "type" ("box",
//! "cylinder", "sphere", "mesh"), "size", "radius", "length", "uri", "scale", "mesh" (its id,
//! `null` when not read), "origin" (4×4, link_from_geometry), "rgba" (the URDF material's,
//! or `null`: the mesh's own colours, else grey), "aabb" (link frame)}`. Mesh ids are the
//! server's own small integers, one per file read; nothing else under `/api/mesh/` names a
//! mesh, so no request reaches the file system.
//!
//! A state is `{"q", "joints": [{"origin", "axis", "pose"}], "links": [[start, end]], "ee",
//! "ee_rpy_deg", "manipulability": {"task", "measure", "condition_number", "singular_values"}, "ellipsoid":
//! {"axes", "radii", "world_from_ellipsoid"}, "warnings"}`, world coordinates in m: `joints`
//! are the joint frames (`pose`, 4×4 row-major, `world_from_joint` after the joint motion)
//! with their axes; `links` the stick figure ([`arkad::kinematics::skeleton`]); `ee` the
//! end-effector pose exactly as `arkad fk --json` prints it (`pose`, `position`, `rpy` in rad,
//! `quaternion_wxyz`, `axis_angle`) and `ee_rpy_deg` its roll, pitch, yaw in degrees; `manipulability` Yoshikawa's measure over the task rows
//! `arkad manipulability` uses by default; `ellipsoid` the translational velocity ellipsoid
//! (unit axes as lists, radii in m/s per rad/s of ‖q̇‖, descending) and the 4×4 placement of
//! the unit sphere that draws it at the end effector; `link_poses` the `world_from_link` of
//! each entry of `geometry.links`, `fallback_links` the sticks drawn for the unresolved links
//! (from each to the links hanging from it); `collision` the self-collision check
//! (`arkad::collision` on the exact meshes, the SRDF's pairs left out) as
//! `{"in_collision", "colliding_links": [link names], "colliding_pairs": [[a, b]],
//! "closest": {"a", "b", "distance", "point_a", "point_b"}}`, the numbers of
//! `arkad collision --json`'s closest pair, or `null` for a model without collision geometry
//! or with a collision mesh not read.
//!
//! A trajectory is a CSV written by `arkad traj --csv` or `arkad path --csv`: the columns `t`,
//! `q1…qn`, `qd1…`, `qdd1…` are found by name and must name the robot's n joints. Its answer is
//! `{"source", "duration", "samples", "frames": [{"t", "state"}], "warnings"}` with at most
//! 300 evenly spaced frames; samples outside a slider range are shown and warned about.
//!
//! A bad request gets a 4xx status and `{"error": message}`: 400 for malformed JSON, a wrong
//! count, an unknown joint or a value outside its range (the state is then unchanged), or a
//! malformed request; 403 for a Host header that is not the loopback server (DNS rebinding),
//! or for a request other than GET or HEAD whose `Origin` is not this server or whose
//! `Sec-Fetch-Site` is not `same-origin` (another site's page; requests without these headers,
//! from curl or scripts, are served); 404 for an unknown path, 405 for a wrong method, 408 for
//! a request not sent within 60 s (or a 10 s pause), 411 for a body without a
//! `Content-Length`, 413 for a body declared over 64 MiB (refused before it is read), 431 for
//! a head over 64 KiB or 64 headers; 503 when 256 connections are already open.
//!
//! Every connection is served on its own thread and answered with `Connection: close`; the
//! state is shared behind a lock, so a client that stalls holds up only itself.
//!
//! The page draws each link's visual shapes in their colours (URDF material, else the mesh
//! file's own, else grey), with toggles for visual, collision, skeleton, joint axes, frames,
//! ellipsoid and grid, and fits the camera to the robot once its meshes are in. Links in
//! collision are drawn red, and the closest pair and its distance are read out live. A mesh absent
//! or unreadable only leaves its link drawn as a stick.

mod api;
mod assets;
mod http;
mod routes;
mod scene;
mod server;

pub use api::Viewer;
pub use http::{answer_bytes, Request, Response, MAX_BODY_BYTES};
pub use routes::handle;

use std::path::PathBuf;

use crate::args::RobotArgs;
use crate::{CliError, CliResult};

/// Options of `arkad view`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// TCP port on 127.0.0.1; 0 picks a free one (the URL printed says which).
    #[arg(long, default_value_t = 8080)]
    port: u16,
    /// A trajectory CSV (from `arkad traj --csv` or `arkad path --csv`) to play back.
    #[arg(long)]
    traj: Option<PathBuf>,
}

/// Starts the server, prints its URL and serves until interrupted.
pub fn run(args: Args) -> CliResult {
    let loaded = args.robot.load_for_drawing(false)?;
    // A mesh that is not found only leaves its link drawn as a stick: a warning, not an error.
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    let model = loaded.model;
    let mut viewer = Viewer::new(model)?;
    if let Some(path) = &args.traj {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into(),
        );
        viewer
            .load_trajectory(&name, &text)
            .map_err(|e| CliError::Input(e.message))?;
    }
    let listening = server::bind(args.port).map_err(CliError::Input)?;
    outln!(
        "arkad view: {} at http://127.0.0.1:{}/ (Ctrl-C to stop)",
        args.robot.robot,
        listening.port
    )?;
    server::serve(listening, viewer);
    Ok(())
}
