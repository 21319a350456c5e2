//! The integration tests of `arkad-cli`, gathered into one test binary: each binary under
//! `tests/` links the whole crate and its dependencies, and on the two-core machines the
//! project builds on the links dominated the build. Each former `tests/<name>.rs` is the module
//! `<name>` here; run one with `cargo test -p arkad-cli --test it <name>::`. `common` holds the
//! helpers they share (run the `arkad` binary, read its JSON, check its errors).
//!
//! Every test runs `arkad` as a child process and changes no process-wide state (temporary
//! files are named after the process and the test), so all of them share this binary,
//! including `view`, which starts `arkad view` servers on ports the system picks and drives
//! headless Chromium against them.

mod cli;
mod cli_calibrate;
mod cli_collision;
mod cli_collision_uses;
mod cli_eval_batch;
mod cli_geometry;
mod cli_hardening;
mod cli_ik_algebraic;
mod cli_joint_names;
mod cli_otg;
mod cli_topp;
mod cli_traj;
mod cli_xacro;
mod common;
mod hardening;
mod report;
mod view;
