//! All assemblies of a Stewart-Gough platform for given leg lengths: the common result of the
//! two all-solutions methods, and the choice between them.
//!
//! - A 6-3 platform (three platform points, each shared by two legs) has at most 16 assemblies
//!   and is solved by elimination to a univariate polynomial of degree 16
//!   ([`super::elimination`]).
//! - Any other platform — the general 6-6 one has 40 complex assemblies (Raghavan 1993, Ronga &
//!   Vust 1995, Husty 1996) — is solved by polynomial continuation
//!   ([`super::homotopy`]).
//!
//! Both end the same way: every real solution is polished by Newton's method on the leg-length
//! equations ([`super::newton`]), checked against the leg and joint limits, and kept
//! once, mirror images included.

use super::elimination::{stewart_fk_elimination, EliminationSettings};
use super::homotopy::{stewart_fk_homotopy, HomotopySettings};
use super::newton::{stewart_fk_newton, NewtonFkSettings};
use crate::error::Result;
use crate::parallel::stewart::{LimitViolation, StewartPlatform};
use crate::spatial::Transform;

/// Two real solutions closer than this (max entry of the 4×4 pose difference, relative to the
/// platform scale for the translation) are the same assembly.
pub const SAME_ASSEMBLY_TOLERANCE: f64 = 1e-8;

/// Which all-solutions method produced a result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AllSolutionsMethod {
    /// Polynomial continuation from a generic start system (40 paths).
    Continuation,
    /// Elimination to a univariate polynomial of degree 16 (6-3 platforms).
    Elimination,
}

impl AllSolutionsMethod {
    /// `"continuation"` or `"elimination"`.
    pub fn name(self) -> &'static str {
        match self {
            AllSolutionsMethod::Continuation => "continuation",
            AllSolutionsMethod::Elimination => "elimination",
        }
    }
}

/// One real assembly.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Assembly {
    /// The platform pose, polished by Newton's method.
    pub pose: Transform,
    /// Whether every leg length and joint angle is within its limits.
    pub within_limits: bool,
    /// The first violated limit, if any.
    pub violation: Option<LimitViolation>,
    /// `max |‖lᵢ‖ − Lᵢ|` at `pose`, m.
    pub residual: f64,
}

/// Every assembly of a platform for a set of leg lengths.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct StewartAssemblies {
    /// The real assemblies, those within the limits first, then by decreasing height.
    pub assemblies: Vec<Assembly>,
    /// Number of distinct finite complex solutions found (real ones included): 40 for a generic
    /// 6-6 platform, 16 for a generic 6-3 one.
    pub complex_solutions: usize,
    /// The method used.
    pub method: AllSolutionsMethod,
    /// Paths tracked (continuation) or polynomial degree (elimination).
    pub paths: usize,
    /// Paths that did not end at a distinct finite nonsingular solution (continuation), or
    /// roots whose back-substitution failed (elimination).
    pub failed: usize,
}

/// Settings of [`stewart_fk_all`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AllSolutionsSettings {
    /// For platforms solved by continuation.
    pub homotopy: HomotopySettings,
    /// For 6-3 platforms.
    pub elimination: EliminationSettings,
}

impl AllSolutionsSettings {
    /// Checks both.
    pub fn validate(&self) -> Result<()> {
        self.homotopy.validate()?;
        self.elimination.validate()
    }
}

/// Every real assembly for the leg lengths `lengths`: elimination for 6-3 platforms,
/// continuation otherwise (module docs).
///
/// ```
/// use arkad::parallel::{pose_from_xyz_rpy, robots, stewart_fk_all, stewart_ik, AllSolutionsSettings};
///
/// let hexapod = robots::stewart("stewart-6-3").unwrap();
/// let pose = pose_from_xyz_rpy([0.01, 0.02, 0.36, 0.05, 0.0, -0.1]);
/// let lengths = stewart_ik(&hexapod, &pose).unwrap().lengths;
/// let all = stewart_fk_all(&hexapod, &lengths, &AllSolutionsSettings::default()).unwrap();
/// assert_eq!(all.complex_solutions, 16);
/// assert!(all.assemblies.iter().any(|a| (a.pose.to_homogeneous() - pose.to_homogeneous()).amax() < 1e-9));
/// ```
pub fn stewart_fk_all(
    platform: &StewartPlatform,
    lengths: &[f64; 6],
    settings: &AllSolutionsSettings,
) -> Result<StewartAssemblies> {
    settings.validate()?;
    if platform.shared_platform_points().is_some() {
        stewart_fk_elimination(platform, lengths, &settings.elimination)
    } else {
        stewart_fk_homotopy(platform, lengths, &settings.homotopy)
    }
}

/// Polishes an approximate real solution by Newton's method and checks the limits; `None` if
/// Newton does not converge from it.
pub(crate) fn polish(
    platform: &StewartPlatform,
    lengths: &[f64; 6],
    approx: &Transform,
    newton: &NewtonFkSettings,
) -> Option<Assembly> {
    let fk = stewart_fk_newton(platform, lengths, approx, newton).ok()?;
    // `converged` includes the IK check (`confirmed_by_ik`); checked again here so that an
    // assembly is never returned unconfirmed, whatever Newton settings were used.
    (fk.converged() && super::confirmed_by_ik(platform, &fk.pose, lengths)).then_some(Assembly {
        pose: fk.pose,
        within_limits: fk.violation.is_none(),
        violation: fk.violation,
        residual: fk.residual,
    })
}

/// Adds `a` to `list` unless an equal assembly is already there.
pub(crate) fn push_distinct(list: &mut Vec<Assembly>, a: Assembly, scale: f64) {
    let same = |b: &Assembly| {
        let d = a.pose.to_homogeneous() - b.pose.to_homogeneous();
        let rot = d.fixed_view::<3, 3>(0, 0).amax();
        let pos = d.fixed_view::<3, 1>(0, 3).amax() / scale.max(1e-3);
        rot.max(pos) < SAME_ASSEMBLY_TOLERANCE
    };
    if !list.iter().any(same) {
        list.push(a);
    }
}

/// Orders assemblies: within limits first, then by decreasing height.
pub(crate) fn sort_assemblies(list: &mut [Assembly]) {
    list.sort_by(|a, b| {
        b.within_limits
            .cmp(&a.within_limits)
            .then(b.pose.translation.z.total_cmp(&a.pose.translation.z))
    });
}
