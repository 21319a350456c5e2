//! Structure detection: which closed form, if any, solves a model — decided from its geometry
//! (joint kinds, parallel, perpendicular and intersecting axes of the product-of-exponentials
//! form, or the DH parameters), never from its name.
//!
//! The candidates are tried in this order, and the first that matches and passes the check
//! below is used:
//!
//! 1. [`puma`](super::puma) — a standard DH table with the Puma 560 pattern;
//! 2. [`opw`](super::opw) — axis 1 ⊥ axis 2 ∥ axis 3 ⊥ axis 4, spherical wrist;
//! 3. [`ur`](super::ur) — axes 2 ∥ 3 ∥ 4, axes 5 and 6 intersecting;
//! 4. [`pieper`](super::pieper) — RRR or RRP, then a spherical wrist;
//! 5. [`scara`](super::scara), [`planar`](super::planar), [`gantry`](super::gantry).
//!
//! **Check.** A match is accepted only when the solver reproduces, from their forward
//! kinematics, four configurations spread over the joint ranges: one of its solutions must
//! equal each configuration modulo 2π (to 1e-6) with a residual below 1e-9 of the arm's size.
//! A structure test that passed on a geometry the closed form does not cover (a tolerance edge
//! case) therefore falls through to the next candidate, and finally to the numeric solvers.

use std::f64::consts::PI;

use super::geometry::ChainGeometry;
use super::{AnalyticSolutions, AnalyticSolver, Structure};
use crate::kinematics::ee_pose;
use crate::model::{JointKind, Model};

/// Fractions of the joint ranges at which the check samples configurations.
const CHECK_FRACTIONS: [f64; 4] = [0.5, 0.19, 0.73, 0.41];

/// The analytic solver for `model`, if its geometry matches one (see the module docs).
pub fn detect(model: &Model) -> Option<AnalyticSolver> {
    if model.nq() == 0 || model.nq() > super::MAX_ANALYTIC_DOF {
        return None;
    }
    let g = ChainGeometry::from_model(model)?;
    let builders: [&dyn Fn() -> Option<Structure>; 7] = [
        &|| super::puma::PumaSolver::from_model(model).map(Structure::Puma),
        &|| super::opw::OpwSolver::from_geometry(&g).map(Structure::Opw),
        &|| super::ur::UrSolver::from_geometry(&g).map(Structure::Ur),
        &|| super::pieper::PieperSolver::from_geometry(&g).map(Structure::Pieper),
        &|| super::scara::ScaraSolver::from_geometry(&g).map(Structure::Scara),
        &|| super::planar::PlanarSolver::from_geometry(&g).map(Structure::Planar),
        &|| super::gantry::GantrySolver::from_geometry(&g).map(Structure::Gantry),
    ];
    builders
        .iter()
        .filter_map(|b| b())
        .map(|s| AnalyticSolver::from_structure(model, s))
        .find(|solver| reproduces(model, solver, &g))
}

/// All candidate structures that match `model`'s geometry and pass the check, in dispatch
/// order (for comparing the closed forms with each other).
pub fn candidates(model: &Model) -> Vec<AnalyticSolver> {
    let Some(g) = ChainGeometry::from_model(model) else {
        return Vec::new();
    };
    if model.nq() > super::MAX_ANALYTIC_DOF {
        return Vec::new();
    }
    let structures = [
        super::puma::PumaSolver::from_model(model).map(Structure::Puma),
        super::opw::OpwSolver::from_geometry(&g).map(Structure::Opw),
        super::ur::UrSolver::from_geometry(&g).map(Structure::Ur),
        super::pieper::PieperSolver::from_geometry(&g).map(Structure::Pieper),
        super::scara::ScaraSolver::from_geometry(&g).map(Structure::Scara),
        super::planar::PlanarSolver::from_geometry(&g).map(Structure::Planar),
        super::gantry::GantrySolver::from_geometry(&g).map(Structure::Gantry),
    ];
    structures
        .into_iter()
        .flatten()
        .map(|s| AnalyticSolver::from_structure(model, s))
        .filter(|solver| reproduces(model, solver, &g))
        .collect()
}

/// The check of the module docs.
fn reproduces(model: &Model, solver: &AnalyticSolver, g: &ChainGeometry) -> bool {
    let n = model.nq();
    let mut data = model.data();
    let mut out = AnalyticSolutions::new(n);
    let seed = vec![0.0; n];
    let tol = 1e-9 * g.scale();
    CHECK_FRACTIONS.iter().all(|&f| {
        let q: Vec<f64> = (0..n)
            .map(|k| {
                let l = &model.dof_joint(k).limits;
                let (lo, hi) = if l.is_bounded() {
                    (l.lower, l.upper)
                } else if model.dof_joint(k).kind == JointKind::Revolute {
                    (-PI, PI)
                } else {
                    (-1.0, 1.0)
                };
                lo + (hi - lo) * ((f + 0.137 * k as f64) % 1.0)
            })
            .collect();
        let Ok(target) = ee_pose(model, &mut data, &q) else {
            return false;
        };
        if solver
            .solve(model, &mut data, &target, &seed, &mut out)
            .is_err()
        {
            return false;
        }
        out.iter().any(|s| {
            s.residual_pos <= tol
                && s.residual_rot <= 1e-9
                && s.q().iter().zip(&q).enumerate().all(|(k, (a, b))| {
                    let d = a - b;
                    let d = if model.dof_joint(k).kind == JointKind::Revolute {
                        crate::ik::wrap_angle(d)
                    } else {
                        d
                    };
                    d.abs() < 1e-6
                })
        })
    })
}
