//! The fuzz targets of arkad's input readers, as plain functions of the input bytes.
//!
//! Each `fuzz_targets/NAME.rs` hands libFuzzer's input to the function `NAME` here, and
//! `tests/replay.rs` feeds every file of `corpus/NAME/` and `regressions/NAME/` through the same
//! function, so CI replays the corpora with a plain `cargo test` (no nightly flags, no libFuzzer).
//!
//! A target fails by panicking. Besides "no panic" in arkad itself, the targets check oracles:
//! a model that loads has finite kinematics and round-trips through the TOML and URDF exports
//! to the same kinematics ([`model::check_model`]); a parallel robot round-trips through its
//! TOML export ([`parallel`]); every answer of an accepted request is finite ([`streams`]); an
//! OTG answer respects its limits and reaches its target ([`streams::otg_json`]); the
//! command line's own stream answers hold no `null` outside an error record, and the viewer
//! answers every connection with HTTP ([`cli`]); an accepted mesh file has triangles whose
//! indices are in range and finite vertices ([`mesh`]); a xacro expansion is well-formed XML
//! within its caps ([`xacro`]).

pub mod cli;
pub mod csv;
pub mod mesh;
pub mod model;
pub mod parallel;
pub mod streams;
pub mod xacro;

pub use cli::{cli_eval, cli_ik, cli_otg, collision_batch, view_http};
pub use csv::csv;
pub use mesh::mesh;
pub use model::{toml_robot, urdf};
pub use parallel::{toml_mechanism, toml_parallel};
pub use streams::{eval_json, ik_json, otg_json};
pub use xacro::xacro;

/// The input as text, or `None` for bytes that are not UTF-8: every reader fuzzed here takes
/// `&str` (the CLI reads files with `read_to_string`, which rejects such bytes before parsing).
pub(crate) fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// Panics unless every value is finite; `what` names the result in the message.
pub(crate) fn assert_finite(what: &str, values: &[f64]) {
    if let Some(k) = values.iter().position(|x| !x.is_finite()) {
        panic!("{what}: non-finite value {} at index {k}", values[k]);
    }
}
