//! The integration tests of `arkad`, gathered into one test binary: each binary under
//! `tests/` links the whole crate and its dev-dependencies, and on the two-core machines the
//! project builds on, linking some thirty of them cost more time than compiling the tests. Each
//! former `tests/<name>.rs` is the module `<name>` here; run one with
//! `cargo test -p arkad --test it <name>::`.
//!
//! Kept as a binary of its own: `tests/no_allocation.rs`. Its counting `#[global_allocator]`
//! serves the whole binary: here every other test would allocate through it while it counts;
//! alone, it sees only the hot paths it checks and the harness. Add a new test file here as a
//! module unless it likewise changes process-wide state (a global allocator, environment
//! variables, the current directory, signal handlers) or needs `harness = false`.
//!
//! Proptest keeps the seeds of past failures in `tests/proptest-regressions/<name>.txt`: with
//! this `main.rs` beside the modules, its default `FileFailurePersistence::SourceParallel`
//! resolves `tests/it/<name>.rs` to that file, and replays its seeds before new cases.

mod aba_precision;
mod analytic_jacobian;
mod batch;
mod calibration;
mod collision;
mod collision_uses;
mod dynamics_identities;
mod dynamics_reference;
mod dynamics_simulation;
mod forward_kinematics;
mod geometry;
mod hardening;
mod identification_loop;
mod identification_regressor;
mod ik_algebraic;
mod ik_analytic;
mod ik_numeric;
mod jacobian;
mod manipulability;
mod mobility;
mod orientation;
mod parallel_assemblies;
mod parallel_delta;
mod parallel_elimination;
mod parallel_homotopy;
mod parallel_stewart;
mod readme;
mod redundancy;
mod singularity;
mod srdf;
mod statics;
mod trajectory_laws;
mod trajectory_micro_interpolation;
mod trajectory_multipoint;
mod trajectory_otg;
mod trajectory_otg_modes;
mod trajectory_paths;
mod trajectory_topp;
mod urdf;
mod workspace;
mod xacro;
