//! Parallel robots: the Stewart-Gough platform (6-UPS) and the delta robot, as models in
//! their own right — not serial chains — with inverse and direct kinematics, Jacobians,
//! statics, singularities and workspaces.
//!
//! | file | what |
//! |---|---|
//! | [`stewart`] (`stewart/mod.rs`) | the Stewart model: attachment points, leg and joint limits, TOML, semi-regular 6-6 / 6-3 builders |
//! | [`stewart::ik`] | leg vectors and lengths, closed form |
//! | [`stewart::fk`] | direct kinematics: the leg-length check the solvers share ([`stewart::fk`]'s module root) |
//! | [`stewart::fk::newton`] | by Newton-Raphson from a guess (real time) |
//! | [`stewart::fk::homotopy`] | all 40 assemblies of a general platform by a parameter homotopy |
//! | [`stewart::fk::assembly_solver`] | all assemblies of one platform, fast: one start system per geometry, paths in the leg lengths |
//! | [`stewart::fk::elimination`] | all 16 assemblies of a 6-3 platform from a degree-16 polynomial |
//! | [`stewart::fk::assemblies`] | the all-solutions result, and the choice between the two methods |
//! | [`stewart::jacobian`] | `L̇ = J·(v, ω)`, statics `w = Jᵀτ` |
//! | [`stewart::singularity`] | `det J`, distance to singularity |
//! | [`stewart::workspace`] | constant-orientation workspace |
//! | [`delta`] (`delta/mod.rs`) | the delta model and its TOML |
//! | [`delta::ik`], [`delta::fk`] | closed-form inverse and direct kinematics |
//! | [`delta::jacobian`] | Jacobian, statics, parallel and serial singularities |
//! | [`delta::workspace`] | reachable workspace and its volume |
//! | `workspace.rs` | the sampled-grid workspace shared by both |
//! | [`robots`] | built-ins `stewart-6-6`, `stewart-6-3`, `delta`, and loading of TOML files |
//!
//! The path tracker and the polynomial root finder behind the all-solutions methods are
//! general numerics, crate-private in `numeric/`; the analyses over a sampled workspace and
//! along a straight motion that `arkad report` shows are in [`crate::analysis`]
//! (`crate::analysis::conditioning`, `crate::analysis::line_profile`).
//!
//! Solver outcomes — a pose whose legs are outside their limits, a position out of reach,
//! Newton not converging — are statuses inside `Ok`; malformed input is an [`crate::Error`].
//! The hot paths (both inverse kinematics, Newton's method, the delta's direct kinematics and
//! the Jacobians) work on fixed-size arrays and never allocate.
//!
//! # Direct kinematics of the Stewart platform: the methods compared
//!
//! Measured with `arkad bench stewart-6-6|stewart-6-3` (release) on the shared 2-core
//! development machine while other builds ran (load average ≈ 10, so absolute times are
//! inflated several-fold; the ratios hold); "complete" means every assembly is found.
//!
//! | method | here | time per solve | complete | certified | real-time use |
//! |---|---|---|---|---|---|
//! | Newton-Raphson | [`stewart::fk::newton`] | 1.4–2.8 µs (3–4 iterations from a guess 3 mm and 1° away) | no: one assembly, the one whose basin holds the guess | no | yes: bounded cost, and the previous cycle's pose is a good guess |
//! | elimination (6-3) | [`stewart::fk::elimination`] | ≈ 0.14 ms (32 determinant evaluations, 16 roots, back-substitution, Newton polish of each real one) | yes, 16 | no, but the degree is known | yes for special geometries; the eliminant must be derived per architecture |
//! | continuation (6-6) | [`stewart::fk::homotopy`] | ≈ 130–170 ms (40 paths), plus the start system once per process | yes, 40 with probability one | no (path jumping is guarded against, not excluded) | no; off-line analysis, design, all-solutions checks |
//! | continuation, one platform | [`stewart::fk::assembly_solver`] | median 1.3 ms (built-in, 28 paths) and 10–12.5 ms (Dietmaier's, 40 paths) per solve at load 13 (example `stewart_assemblies_timing`; ≈ 25 M instructions), plus one general continuation per geometry | yes, every isolated solution with probability one | no (as above) | near: bounded work, tens of ms on a loaded machine |
//! | Gröbner bases | not implemented | seconds and up with exact arithmetic (Faugère & Lazard, "Combinatorial classes of parallel manipulators", *Mech. Mach. Theory* 30(6), 1995; Rouillier 1995) | yes | yes (exact) | no |
//! | interval analysis | not implemented | milliseconds to seconds, real solutions only (Merlet, "Solving the forward kinematics of a Gough-type parallel manipulator with interval analysis", *IJRR* 23(3), 2004) | yes within a box | yes | with a bounded search region, close to it |
//!
//! Stability: Newton's method is quadratically convergent and fails only near singularities
//! (the Jacobian loses rank) or from a far guess. Elimination reduces the problem to
//! root-finding: well-conditioned roots come out to ~1e-10 and are polished to round-off,
//! but near-double roots (two assemblies about to merge, i.e. near a singularity) lose
//! half their digits, and the degree-16 polynomial's coefficients span many orders of
//! magnitude for unbalanced geometries. Continuation is robust to geometry but
//! probabilistic: a path may in principle jump to a neighbour, which the tracker detects when
//! two paths end at the same point and re-tracks with smaller steps.
//!
//! # References
//!
//! J.-P. Merlet, *Parallel Robots*, 2nd ed., Springer 2006 (the standard text); D. Stewart,
//! "A platform with six degrees of freedom", *Proc. IMechE* 180(1), 1965; R. Clavel, "DELTA, a
//! fast robot with parallel geometry", 1988; M. Raghavan, "The Stewart platform of general
//! geometry has 40 configurations", *ASME J. Mech. Des.* 115, 1993; P. Dietmaier, "The
//! Stewart-Gough platform of general geometry can have 40 real postures", *Advances in Robot
//! Kinematics: Analysis and Control*, Kluwer 1998, pp. 7–16.

pub mod delta;
#[cfg(feature = "toml")]
pub mod robots;
pub mod stewart;
pub(crate) mod workspace;

pub use delta::{
    delta_fk, delta_ik, delta_jacobian, delta_torques, delta_workspace, delta_workspace_bounds,
    DeltaFk, DeltaFkStatus, DeltaIk, DeltaIkStatus, DeltaJacobian, DeltaRobot,
    DELTA_FK_CHECK_TOLERANCE,
};
#[cfg(feature = "toml")]
pub use robots::{ParallelKind, ParallelRobot};
pub use stewart::{
    leg_forces, platform_wrench, pose_from_xyz_rpy, pose_to_xyz_rpy, stewart_fk_all,
    stewart_fk_elimination, stewart_fk_homotopy, stewart_fk_newton, stewart_ik, stewart_jacobian,
    stewart_singularity, stewart_workspace, stewart_workspace_bounds, AllSolutionsMethod,
    AllSolutionsSettings, Assembly, EliminationSettings, HomotopySettings, LegJoint,
    LimitViolation, NewtonFk, NewtonFkSettings, NewtonFkStatus, SemiRegular, SingularityMeasure,
    StewartAssemblies, StewartAssemblySolver, StewartIk, StewartIkStatus, StewartJointLimits,
    StewartPlatform, FK_CHECK_TOLERANCE,
};
pub use workspace::MAX_RESOLUTION;
pub use workspace::{Workspace, WorkspaceSettings};
