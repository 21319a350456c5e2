//! Test support for `arkad` (dev-only, not published).
//!
//! # What is here
//!
//! * **Reference data** ([`reference`](mod@reference)): typed loaders for the JSON files in
//!   `tests/data/reference/` — [`load_pinocchio`] (URDF robots, [`PINOCCHIO_ROBOTS`]) and
//!   [`load_rtb`] (DH robots, [`RTB_ROBOTS`]) — plus [`data_dir`], [`reference_dir`] and
//!   [`urdf_path`] to find the data.
//! * **Comparisons** ([`compare`]): [`max_abs_diff`] and [`assert_matrix_close`] for any
//!   nalgebra matrix or vector, with informative failure messages.
//! * **Seeded randomness** ([`random`]): [`rng`], [`random_in_limits`], [`random_vector`].
//! * **proptest support** ([`strategies`]): [`cases`] / [`config`] (case count from
//!   `ARKAD_PROPTEST_CASES`, default 64) and the strategies [`angle`], [`unit_vector3`],
//!   [`vector_in`], [`vector_in_limits`].
//!
//! # Where the data is
//!
//! In the repository: `tests/data/` at the workspace root (with `reference/` and `robots/`),
//! found from this crate's `CARGO_MANIFEST_DIR`. Nothing outside the repository is read, so a
//! fresh clone passes its own tests; `tests/data/README.md` gives each file's provenance.
//!
//! # Conventions
//!
//! * **Row-major in the files, nalgebra inside.** The files store every matrix as a row-major
//!   nested list, `m[i][j]` = row i, column j. nalgebra stores matrices column-major, so the
//!   loaders never copy the flat data: [`serde_nested`] builds each matrix element by element,
//!   and `sample.M[(i, j)]` in Rust is `M[i][j]` in the file. Poses are `Matrix4<f64>`
//!   homogeneous transforms `[[R, p], [0 0 0 1]]`: the translation is column 3
//!   (`pose.fixed_view::<3, 1>(0, 3)`) and the last row is `[0, 0, 0, 1]`.
//! * Vectors (q, qd, qdd, tau, torques) are `DVector<f64>` in joint order; Jacobians are
//!   6×n `DMatrix<f64>` with the **linear** rows 0–2 first and angular rows 3–5, in world axes.
//! * SI units; gravity is `[0, 0, -9.81]` m/s² in the world/base frame.
//! * Struct field names are exactly the JSON keys (so `M`, `C`, `I`, `Jm`, `M_rigid`, ...);
//!   `tests/data/reference/README.md` defines each quantity.
//!
//! # Example
//!
//! ```
//! use arkad_testkit::{assert_matrix_close, load_pinocchio};
//!
//! let panda = load_pinocchio("panda");
//! let s = &panda.samples[0];
//! assert_eq!(s.jacobian.shape(), (6, panda.n_joints));
//! assert_matrix_close("rnea", &s.rnea, &(&s.M * &s.qdd + &s.h), 1e-9);
//! ```

#![warn(missing_docs)]

pub mod compare;
pub mod models;
pub mod parallel;
pub mod paths;
pub mod random;
pub mod reference;
pub mod serde_nested;
pub mod strategies;

pub use compare::{
    assert_close, assert_matrix_close, assert_matrix_close_rel, max_abs_diff, max_abs_diff_at,
};
pub use models::dh_table;
pub use paths::{data_dir, reference_dir, urdf_path};
pub use random::{random_in_limits, random_vector, rng, sampling_interval};
pub use reference::{
    load_pinocchio, load_pinocchio_file, load_rtb, load_rtb_file, pinocchio_path, rtb_path,
    DhConvention, DhJointType, IkineA, IkinePose, IkineSolution, PinocchioJoint, PinocchioRef,
    PinocchioSample, RtbLink, RtbRef, RtbSample, Sampling, PINOCCHIO_ROBOTS, RTB_ROBOTS,
};
pub use strategies::{angle, cases, config, unit_vector3, vector_in, vector_in_limits};

/// The generator type returned by [`rng`].
pub use rand_chacha::ChaCha8Rng;
