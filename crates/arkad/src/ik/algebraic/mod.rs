//! Algebraic inverse kinematics of a general 6R arm: every real solution (up to 16) from a
//! generalised eigenvalue problem — the third IK method, after the closed forms
//! ([`analytic`](super::analytic)) and the numeric iterations ([`NumericSolver`](super::NumericSolver)).
//!
//! | step | file | source |
//! |---|---|---|
//! | the arm as a standard DH chain | [`chain`] | Denavit & Hartenberg 1955 |
//! | the 14 Raghavan-Roth equations, coefficients by exact trigonometric interpolation | [`equations`] | Raghavan & Roth 1993, eqs. 9–14 |
//! | elimination of θ₁, θ₂, half-angle substitution, the 12 × 12 quadratic `Σ(x₃)` | [`elimination`] | Manocha & Canny 1994, eqs. 4–5, 14 |
//! | shifted half angle, 24 × 24 companion matrix | [`eigen`] | Manocha & Canny 1994, eqs. 15–17 |
//! | its eigenvalues: Hessenberg form, Francis double-shift QR | [`francis`] | Golub & Van Loan 2013, Alg. 7.4.2, 7.5.1–7.5.2 |
//! | θ₄, θ₅ from the null vector, θ₁, θ₂ by least squares, θ₆, Newton steps | [`backsubstitute`] | Manocha & Canny 1994, §V |
//!
//! Every candidate is then checked by the model's own forward kinematics: only configurations
//! whose residual is within [`ALGEBRAIC_POSITION_TOLERANCE`] (times the arm's length scale) and
//! [`ALGEBRAIC_ROTATION_TOLERANCE`] are returned, duplicates removed.
//!
//! # Degenerate cases
//!
//! The method needs the generic structure: Q of full rank 8 and a regular pencil `Σ(x₃)`.
//! Special geometries (a spherical wrist, three parallel axes — the Puma, UR and KUKA arms) or
//! special poses can break either; the solve then reports [`AlgebraicStatus::Degenerate`] with
//! the reason and returns no solution rather than guessing. A target that no real root reaches
//! is [`AlgebraicStatus::NoSolution`]. A model that is not a serial chain of six revolute joints
//! is an [`Error`] when the solver is built.
//!
//! ```
//! use arkad::ik::algebraic::{AlgebraicSolutions, AlgebraicSolver, AlgebraicStatus};
//! use arkad::kinematics::ee_pose;
//! use arkad::model::robots::builtin;
//!
//! let model = builtin("manocha-canny").unwrap();
//! let mut data = model.data();
//! let q = [0.3, -0.7, 1.1, 0.4, -1.3, 0.9];
//! let target = ee_pose(&model, &mut data, &q).unwrap();
//! let solver = AlgebraicSolver::new(&model).unwrap();
//! let mut out = AlgebraicSolutions::new();
//! solver.solve(&model, &mut data, &target, &[0.0; 6], &mut out).unwrap();
//! assert_eq!(out.status(), AlgebraicStatus::Solved);
//! assert!(out.iter().any(|s| s.q().iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-8)));
//! ```

pub mod backsubstitute;
pub mod chain;
pub mod eigen;
pub mod elimination;
pub mod equations;
pub mod francis;

use std::fmt;

use crate::error::{check_finite, check_len, Error, Result};
use crate::ik::analytic::geometry::ChainGeometry;
use crate::ik::analytic::{check_target, wrap_near, LIMIT_SLACK};
use crate::ik::pose_error::Task;
use crate::kinematics::forward::forward_pass;
use crate::kinematics::update_frames;
use crate::model::{Data, Model};
use crate::spatial::Transform;

pub use chain::DhChain;
use eigen::RootFailure;
use elimination::Matrix12;
use equations::Coefficients;

/// The most solutions of a 6R arm (Lee & Liang 1988; Raghavan & Roth 1993).
pub const MAX_ALGEBRAIC_SOLUTIONS: usize = 16;
/// A returned solution's position residual is at most this times the arm's length scale (m
/// per m): the eigenvalues give about 10 digits and the Newton steps the rest.
pub const ALGEBRAIC_POSITION_TOLERANCE: f64 = 1e-10;
/// A returned solution's orientation residual is at most this (rad).
pub const ALGEBRAIC_ROTATION_TOLERANCE: f64 = 1e-10;
/// Two solutions whose joint values differ by less than this (rad, modulo 2π) are one.
pub const DISTINCT_TOLERANCE: f64 = 1e-6;
/// Q counts as rank deficient when the ratio of the extreme diagonal entries of its QR factor
/// is below this.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// Why the elimination cannot be used on a target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Degeneracy {
    /// The 8 products of θ₁, θ₂ are linearly dependent in the 14 equations (Q has rank < 8).
    EliminationRank,
    /// `det Σ(x₃)` vanishes for every x₃: a singular matrix pencil.
    SingularPencil,
    /// The eigenvalue iteration did not converge.
    Eigenvalues,
}

impl Degeneracy {
    /// A short description.
    pub fn name(self) -> &'static str {
        match self {
            Degeneracy::EliminationRank => "rank-deficient elimination",
            Degeneracy::SingularPencil => "singular matrix pencil",
            Degeneracy::Eigenvalues => "eigenvalues did not converge",
        }
    }
}

/// The outcome of an algebraic solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AlgebraicStatus {
    /// At least one solution was found and checked.
    Solved,
    /// The method applied but no real root gives a configuration reaching the target.
    NoSolution,
    /// The elimination degenerates for this geometry or pose (see [`Degeneracy`]); no
    /// solution is returned.
    Degenerate(Degeneracy),
}

impl fmt::Display for AlgebraicStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AlgebraicStatus::Solved => f.write_str("solved"),
            AlgebraicStatus::NoSolution => f.write_str("no solution"),
            AlgebraicStatus::Degenerate(d) => write!(f, "degenerate ({})", d.name()),
        }
    }
}

/// One algebraic solution.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct AlgebraicSolution {
    /// Joint values.
    pub q: [f64; 6],
    /// Whether q lies inside the joint limits.
    pub within_limits: bool,
    /// Position residual of the model's forward kinematics at q (m).
    pub residual_pos: f64,
    /// Orientation residual (rad): the angle of `R_d·Rᵀ`.
    pub residual_rot: f64,
    /// Condition number κ of its root θ₃ (see [`backsubstitute`]): rad per unit relative
    /// perturbation of the equations.
    pub condition: f64,
}

impl AlgebraicSolution {
    /// The joint values.
    pub fn q(&self) -> &[f64] {
        &self.q
    }
}

/// Diagnostics of the last solve.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct AlgebraicDiagnostics {
    /// `min |r_kk| / max |r_kk|` of Q's QR factor (0 when rank deficient).
    pub elimination_rank_ratio: f64,
    /// Reciprocal condition number of the leading matrix of the shifted pencil.
    pub leading_rcond: f64,
    /// Eigenvalues accepted as real.
    pub real_roots: usize,
    /// Real roots whose back-substituted configuration failed the Newton steps or the
    /// forward-kinematics check.
    pub rejected: usize,
}

/// The solutions of one algebraic solve in a fixed buffer, with status and diagnostics.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct AlgebraicSolutions {
    len: usize,
    items: [AlgebraicSolution; MAX_ALGEBRAIC_SOLUTIONS],
    status: AlgebraicStatus,
    diagnostics: AlgebraicDiagnostics,
}

impl Default for AlgebraicSolutions {
    fn default() -> Self {
        Self::new()
    }
}

impl AlgebraicSolutions {
    /// An empty buffer.
    pub fn new() -> Self {
        let empty = AlgebraicSolution {
            q: [0.0; 6],
            within_limits: false,
            residual_pos: f64::INFINITY,
            residual_rot: f64::INFINITY,
            condition: f64::INFINITY,
        };
        Self {
            len: 0,
            items: [empty; MAX_ALGEBRAIC_SOLUTIONS],
            status: AlgebraicStatus::NoSolution,
            diagnostics: AlgebraicDiagnostics {
                elimination_rank_ratio: 0.0,
                leading_rcond: 0.0,
                real_roots: 0,
                rejected: 0,
            },
        }
    }

    /// The status of the last solve.
    pub fn status(&self) -> AlgebraicStatus {
        self.status
    }

    /// Diagnostics of the last solve.
    pub fn diagnostics(&self) -> &AlgebraicDiagnostics {
        &self.diagnostics
    }

    /// Number of solutions.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The solutions, by increasing θ₃ condition number.
    pub fn as_slice(&self) -> &[AlgebraicSolution] {
        &self.items[..self.len]
    }

    /// Iterates over the solutions.
    pub fn iter(&self) -> std::slice::Iter<'_, AlgebraicSolution> {
        self.as_slice().iter()
    }
}

/// Conditioning of one configuration's root, for judging whether a solve can be expected to
/// find it (see [`AlgebraicSolver::conditioning`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct RootConditioning {
    /// κ of θ₃ (rad per unit relative perturbation; infinite at a double root).
    pub condition: f64,
    /// Second smallest over largest singular value of `Σ̃(θ₃)` (near 0: another solution has
    /// the same θ₃).
    pub gap: f64,
    /// `min |r_kk| / max |r_kk|` of Q.
    pub elimination_rank_ratio: f64,
}

/// The algebraic IK solver of a 6R model (module docs). Immutable; a solve allocates nothing.
#[derive(Debug, Clone)]
pub struct AlgebraicSolver {
    chain: DhChain,
    lhs: [Coefficients; 3],
    /// The spurious roots' deflation ([`eigen`]), `None` on arms where it does not separate.
    deflation: Option<eigen::Deflation>,
    revolute_lower: [f64; 6],
    revolute_upper: [f64; 6],
    task: Task,
    scale: f64,
}

/// One target's eliminated system.
struct System {
    hand: Transform,
    rhs: Coefficients,
    elim: elimination::Elimination,
    sigma: [Matrix12; 3],
    /// Frobenius norms of `sigma`, for the roots' condition numbers.
    norms: [f64; 3],
}

impl AlgebraicSolver {
    /// The solver for a serial chain of six revolute joints; an error for any other model.
    pub fn new(model: &Model) -> Result<Self> {
        let g = ChainGeometry::from_model(model).ok_or_else(|| {
            Error::invalid(
                "model",
                format!(
                    "'{}' is not a serial chain whose joints each drive one variable",
                    model.name()
                ),
            )
        })?;
        let chain = DhChain::from_geometry(&g)?;
        let lhs = equations::lhs(&chain);
        let (lower, upper) = model.position_limits();
        Ok(Self {
            deflation: eigen::Deflation::new(&lhs),
            lhs,
            revolute_lower: std::array::from_fn(|k| lower[k]),
            revolute_upper: std::array::from_fn(|k| upper[k]),
            task: Task::for_model(model),
            scale: g.scale(),
            chain,
        })
    }

    /// The DH form of the arm the equations are written for.
    pub fn chain(&self) -> &DhChain {
        &self.chain
    }

    fn system(&self, target: &Transform) -> System {
        let hand = self.chain.hand(target);
        let rhs = equations::rhs(&self.chain, &hand);
        let elim = elimination::eliminate(&rhs);
        let sigma = elimination::sigma(&self.lhs, &rhs, &elim.null);
        System {
            hand,
            rhs,
            elim,
            norms: backsubstitute::norms(&sigma),
            sigma,
        }
    }

    /// The conditioning of the root θ₃ of configuration `q` for the target it reaches (its
    /// forward kinematics `target`): how well a solve can resolve that solution.
    pub fn conditioning(&self, target: &Transform, q: &[f64]) -> Result<RootConditioning> {
        check_len("q", q.len(), 6)?;
        check_finite("q", q)?;
        check_target(target)?;
        let sys = self.system(target);
        let theta = self.chain.theta(q);
        let (condition, gap, _) = backsubstitute::conditioning(&sys.sigma, 0.5 * theta[2]);
        Ok(RootConditioning {
            condition,
            gap,
            elimination_rank_ratio: sys.elim.rank_ratio,
        })
    }

    /// Every real solution for the end-effector pose `target` (`world_from_ee`) into `out`,
    /// each checked by the model's forward kinematics (module docs). `seed` picks among 2π
    /// equivalents of each angle, as for the analytic solvers. `data` must belong to `model`.
    pub fn solve(
        &self,
        model: &Model,
        data: &mut Data,
        target: &Transform,
        seed: &[f64],
        out: &mut AlgebraicSolutions,
    ) -> Result<()> {
        check_len("seed", seed.len(), 6)?;
        check_len("joints of the model", model.nq(), 6)?;
        check_finite("seed", seed)?;
        check_target(target)?;
        out.len = 0;
        out.diagnostics = AlgebraicDiagnostics {
            elimination_rank_ratio: 0.0,
            leading_rcond: 0.0,
            real_roots: 0,
            rejected: 0,
        };
        let sys = self.system(target);
        out.diagnostics.elimination_rank_ratio = sys.elim.rank_ratio;
        if !(sys.elim.rank_ratio >= RANK_TOLERANCE) {
            out.status = AlgebraicStatus::Degenerate(Degeneracy::EliminationRank);
            return Ok(());
        }
        let roots = match eigen::roots(&sys.sigma, self.deflation.as_ref()) {
            Ok(r) => r,
            Err(RootFailure::SingularPencil(rcond)) => {
                out.diagnostics.leading_rcond = rcond;
                out.status = AlgebraicStatus::Degenerate(Degeneracy::SingularPencil);
                return Ok(());
            }
            Err(RootFailure::NoConvergence) => {
                out.status = AlgebraicStatus::Degenerate(Degeneracy::Eigenvalues);
                return Ok(());
            }
        };
        out.diagnostics.leading_rcond = roots.leading_rcond;
        out.diagnostics.real_roots = roots.len;
        for &half in &roots.half[..roots.len] {
            let candidate = backsubstitute::back_substitute(
                &self.chain,
                &sys.hand,
                &sys.sigma,
                &sys.norms,
                &self.lhs,
                &sys.rhs,
                &sys.elim,
                half,
            );
            let accepted =
                candidate.is_some_and(|c| self.accept(model, data, target, seed, &c, out));
            if !accepted {
                out.diagnostics.rejected += 1;
            }
        }
        out.items[..out.len].sort_by(|a, b| a.condition.total_cmp(&b.condition));
        out.status = if out.len > 0 {
            AlgebraicStatus::Solved
        } else {
            AlgebraicStatus::NoSolution
        };
        Ok(())
    }

    /// Checks a candidate by forward kinematics and adds it unless it duplicates one; whether
    /// it was a valid configuration.
    fn accept(
        &self,
        model: &Model,
        data: &mut Data,
        target: &Transform,
        seed: &[f64],
        c: &backsubstitute::Candidate,
        out: &mut AlgebraicSolutions,
    ) -> bool {
        let mut q = [0.0; 6];
        let mut inside = true;
        for k in 0..6 {
            let (lo, hi) = (self.revolute_lower[k], self.revolute_upper[k]);
            let mut v = wrap_near(c.theta[k] - self.chain.offset[k], seed[k], lo, hi);
            if v < lo && v >= lo - LIMIT_SLACK {
                v = lo;
            }
            if v > hi && v <= hi + LIMIT_SLACK {
                v = hi;
            }
            inside &= v >= lo && v <= hi;
            q[k] = v;
        }
        forward_pass(model, data, &q);
        update_frames(model, data);
        let (p, r) = self.task.residuals(&data.world_from_ee, target);
        if !(p <= ALGEBRAIC_POSITION_TOLERANCE * self.scale.max(1.0)
            && r <= ALGEBRAIC_ROTATION_TOLERANCE)
        {
            return false;
        }
        let same = |s: &AlgebraicSolution| {
            s.q.iter()
                .zip(&q)
                .all(|(a, b)| crate::ik::wrap_angle(a - b).abs() < DISTINCT_TOLERANCE)
        };
        if let Some(existing) = out.items[..out.len].iter_mut().find(|s| same(s)) {
            if c.condition < existing.condition {
                existing.condition = c.condition;
            }
            return true;
        }
        if out.len == MAX_ALGEBRAIC_SOLUTIONS {
            return true;
        }
        out.items[out.len] = AlgebraicSolution {
            q,
            within_limits: inside,
            residual_pos: p,
            residual_rot: r,
            condition: c.condition,
        };
        out.len += 1;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dh::{DhConvention, DhLink, DhTable};

    fn arm(rows: &[(f64, f64, f64)]) -> Model {
        let links: Vec<DhLink> = rows
            .iter()
            .map(|&(a, alpha, d)| DhLink::revolute(a, alpha, d, 0.0))
            .collect();
        Model::from_dh(
            "test",
            "",
            DhTable::new(DhConvention::Standard, links),
            None,
        )
        .unwrap()
    }

    #[test]
    fn the_dh_chain_reproduces_the_models_forward_kinematics() {
        let model = arm(&[
            (0.3, 1.2, 0.1),
            (0.7, -0.4, 0.2),
            (0.1, 0.9, -0.3),
            (0.5, 1.9, 0.05),
            (0.2, -1.1, 0.4),
            (0.15, 0.6, 0.1),
        ]);
        let solver = AlgebraicSolver::new(&model).unwrap();
        let mut data = model.data();
        let q = [0.4, -1.2, 2.1, 0.3, -0.8, 1.7];
        let world = crate::kinematics::ee_pose(&model, &mut data, &q).unwrap();
        let c = solver.chain();
        let mut dh = c.forward(&c.theta(&q));
        dh.translation.vector *= c.scale;
        let rebuilt = c.world_from_base * dh * c.frame6_from_ee;
        assert!((rebuilt.to_homogeneous() - world.to_homogeneous()).norm() < 1e-12);
    }

    #[test]
    fn the_interpolated_equations_hold_at_any_angles() {
        let model = arm(&[
            (0.3, 1.2, 0.1),
            (0.7, -0.4, 0.2),
            (0.1, 0.9, -0.3),
            (0.5, 1.9, 0.05),
            (0.2, -1.1, 0.4),
            (0.15, 0.6, 0.1),
        ]);
        let solver = AlgebraicSolver::new(&model).unwrap();
        let c = solver.chain();
        let theta = [0.4, -1.2, 2.1, 0.3, -0.8, 1.7];
        let t345 = c.link(2, theta[2]) * c.link(3, theta[3]) * c.link(4, theta[4]);
        let exact = equations::features(
            &(t345.rotation * nalgebra::Vector3::z()),
            &t345.translation.vector,
        );
        let m45 = equations::phi2(theta[3], theta[4]);
        let f3 = equations::phi(theta[2]);
        for (e, &want) in exact.iter().enumerate() {
            let got: f64 = (0..3)
                .map(|a| {
                    (0..9)
                        .map(|k| solver.lhs[a][(e, k)] * f3[a] * m45[k])
                        .sum::<f64>()
                })
                .sum();
            assert!((got - want).abs() < 1e-12, "equation {e}: {got} vs {want}");
        }
        // The right side at the same configuration equals the left.
        let hand = c.forward(&theta);
        let rhs = equations::rhs(c, &hand);
        let m12 = equations::phi2(theta[0], theta[1]);
        for (e, &want) in exact.iter().enumerate() {
            let got: f64 = (0..9).map(|k| rhs[(e, k)] * m12[k]).sum();
            assert!((got - want).abs() < 1e-12, "equation {e}: {got} vs {want}");
        }
    }
}
