//! Dynamics: inverse and forward dynamics, their derivatives, energy and simulation.
//!
//! The joint-space model (Siciliano et al. 2009, §7.1–7.3; Corke 2017, §9.1 for the drive):
//!
//! ```text
//! M(q)·q̈ + C(q, q̇)·q̇ + g(q) + τ_f(q̇) = τ − Jᵀ(q)·h_e
//! ```
//!
//! `M` includes the reflected motor inertia `G²·Jm` on its diagonal and
//! `τ_f = G²·B·q̇ + |G|·c(q̇)` is the torque each drive spends on friction (`friction.rs`), unless
//! [`DynamicsOptions`] leave them out ([`DynamicsOptions::RIGID`]); `h = C·q̇ + g` never
//! includes friction; `h_e` is the wrench the robot exerts on its environment.
//!
//! | file | computes | source |
//! |---|---|---|
//! | [`rnea`] | `τ(q, q̇, q̈)`, `g(q)`, `h(q, q̇)`, in body frames | Featherstone 2008, RBDA Table 5.1 |
//! | [`crba`] | `M(q)`, full and symmetric | RBDA Table 6.2 (composite rigid bodies) |
//! | `lagrange.rs` | `M(q)` and `g(q)` from link Jacobians | Siciliano et al. 2009, eq. 7.32, 7.39 |
//! | [`coriolis`] | `∂M/∂q`, `C(q, q̇)` from Christoffel symbols and recursively | Siciliano eq. 7.44–7.45 |
//! | [`aba`] | `q̈ = M⁻¹(τ − h − τ_f)` | RBDA Table 7.1 (articulated bodies) |
//! | `cholesky.rs` | the same by `M = L·Lᵀ` | Featherstone 2008, §6.3 |
//! | [`minv`] | `M⁻¹(q)` directly | Carpentier 2018, *Analytical inverse of the JSIM* |
//! | `derivatives.rs` | `∂τ/∂q`, `∂τ/∂q̇`, `∂q̈/∂q`, `∂q̈/∂q̇`, `∂q̈/∂τ` | Carpentier & Mansard 2018 |
//! | `friction.rs` | `τ_f(q̇)` | Corke 2017, §9.1.1 (Robotics Toolbox) |
//! | [`energy`] | kinetic and potential energy | Siciliano eq. 7.10, 7.24 |
//! | `integrate.rs` | Euler, semi-implicit Euler, RK4, Dormand-Prince 5(4) | Hairer et al. 1993, §II.1–II.6; Dormand & Prince 1980 |
//! | [`simulate`] | a robot under a torque law | — |
//!
//! Symbols in the algorithm bodies follow Featherstone's Tables 5.1 and 7.1: `s` the motion
//! subspace of a joint (constant in its body frame), `x` the transform parent ← child, `v`, `a`
//! body velocities and accelerations, `f` body forces, `ia`, `pa` articulated inertias and
//! bias forces, `u`, `d` the projections `IA·s` and `sᵀ·IA·s`. Spatial vectors are
//! [`Motion`] and [`Force`] (linear part first in
//! every public 6-vector). Algorithms marked *world* work in the world frame (as Pinocchio's
//! `WORLD` convention), where composite quantities add without transforms.
//!
//! **Mimic joints.** A joint with coupling `θ_i = m_i·q[k_i] + o_i` is handled exactly: joint
//! rates are `m_i·q̇[k_i]`, torques are summed `τ[k] = Σ m_i·τ_i`, and matrices are contracted,
//! `M = Gᵀ·M_θ·G`. The articulated-body recursions ([`aba`], [`minv`]) need one joint per
//! configuration variable; for a model with mimic joints they fall back to the Cholesky route.

pub(crate) mod aba;
pub(crate) mod cholesky;
pub(crate) mod coriolis;
pub(crate) mod crba;
pub(crate) mod derivatives;
pub(crate) mod energy;
pub(crate) mod friction;
pub(crate) mod integrate;
pub(crate) mod lagrange;
pub(crate) mod minv;
pub(crate) mod rnea;
pub(crate) mod simulate;

pub use aba::aba;
pub use cholesky::forward_dynamics_cholesky;
pub use coriolis::{coriolis, coriolis_christoffel, mass_matrix_derivatives};
pub use crba::crba;
pub use derivatives::{aba_derivatives, rnea_derivatives, AbaDerivatives, RneaDerivatives};
pub use energy::{energy, kinetic_energy, potential_energy, Energy};
pub use friction::DEFAULT_SMOOTHING;
pub use friction::{friction_torque, joint_friction, FrictionModel};
pub use integrate::{AdaptiveSettings, Integrator};
pub use integrate::{AdaptiveStep, SecondOrderSystem, Workspace};
pub use lagrange::{gravity_lagrange, mass_matrix_lagrange};
pub use minv::minv;
pub use rnea::{gravity, nonlinear_effects, rnea, rnea_with_wrenches, ExternalWrench, WrenchSite};
pub use simulate::LimitEvent;
pub use simulate::{
    simulate, JointTrajectory, LimitPolicy, Sample, SimulationReport, SimulationSettings,
    SimulationStatus, TorqueLaw,
};

use nalgebra::{DMatrix, DVector, Matrix6xX, Vector3};

use crate::error::{check_finite, check_len, Error, Result};
use crate::model::Model;
use crate::spatial::{ArticulatedInertia, Force, Motion, SpatialInertia, Transform};

/// Which parts of the drive model enter the dynamics.
///
/// The default, [`DynamicsOptions::FULL`], uses everything the model gives; [`DynamicsOptions::RIGID`]
/// (the CLI's `--rigid`) leaves out motor inertia and friction, which is what Pinocchio computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsOptions {
    /// Add the reflected motor inertia `G²·Jm` to the diagonal of `M` (default true).
    pub motor_inertia: bool,
    /// The friction torque `τ_f(q̇)` (default [`FrictionModel::Exact`]).
    pub friction: FrictionModel,
}

impl DynamicsOptions {
    /// Motor inertia and exact (discontinuous) friction, as Robotics Toolbox models them.
    pub const FULL: Self = Self {
        motor_inertia: true,
        friction: FrictionModel::Exact,
    };
    /// Rigid bodies only: no motor inertia, no friction.
    pub const RIGID: Self = Self {
        motor_inertia: false,
        friction: FrictionModel::Off,
    };

    /// Checks the friction settings (a smoothing width must be positive and finite).
    pub fn validate(&self) -> Result<()> {
        self.friction.validate()
    }
}

impl Default for DynamicsOptions {
    fn default() -> Self {
        Self::FULL
    }
}

/// The workspace of the dynamics algorithms, one block per stage; a field of
/// [`Data`](crate::Data).
///
/// **Sizing.** Everything that grows linearly with the number of joints is sized by
/// [`DynamicsData::new`]. The quadratic and cubic blocks — the nq × nq matrices
/// (`mass_matrix`, `minv`, `coriolis`, `cholesky`, the four derivative matrices), the nq
/// matrices of `mass_matrix_derivatives` and the `njoints × njoints` columns of
/// [`minv`](minv::minv) (`articulated.pa_cols`, `a_cols`) — start empty and are sized by the
/// first algorithm that writes them, so that a pose of a 1000-joint chain does not pay for
/// 8 GB of ∂M/∂q it never computes. The rule: the first call of an algorithm on a `Data`
/// may allocate its blocks; every later call allocates nothing. A caller that may not
/// allocate even once (a real-time loop) calls [`DynamicsData::reserve_all`] (or
/// [`Data::reserve_all`](crate::Data::reserve_all)) up front. Until an algorithm has run,
/// its result fields are empty.
///
/// | block | filled by |
/// |---|---|
/// | `joint` | every algorithm (joint rates gathered from q̇, q̈, joint torques) |
/// | `body` | [`crba`](crba::crba) (`x`, `inertia`), [`rnea`](rnea::rnea), [`gravity`], [`nonlinear_effects`], [`kinetic_energy`], [`aba`](aba::aba) (`v`, `a`) |
/// | `world` | [`coriolis`](coriolis::coriolis), [`rnea_derivatives`], [`minv`](minv::minv), [`mass_matrix_derivatives`] |
/// | `articulated` | [`aba`](aba::aba), [`minv`](minv::minv) |
/// | results | the algorithm named in each field's documentation |
#[derive(Debug, Clone)]
pub struct DynamicsData {
    pub(crate) consts: ModelConstants,
    /// The model's nq, the side of the lazily sized square blocks.
    nq: usize,
    /// Joint-level rates and torques.
    pub joint: JointBlock,
    /// The body-frame Newton-Euler pass.
    pub body: BodyBlock,
    /// World-frame quantities and composites.
    pub world: WorldBlock,
    /// Articulated-body quantities.
    pub articulated: ArticulatedBlock,
    /// Joint torque τ ([`rnea`](rnea::rnea), [`rnea_derivatives`]).
    pub tau: DVector<f64>,
    /// Gravity torque g(q) ([`gravity`], [`gravity_lagrange`]).
    pub gravity: DVector<f64>,
    /// Nonlinear effects h = C·q̇ + g ([`nonlinear_effects`]).
    pub nle: DVector<f64>,
    /// Friction torque τ_f ([`friction_torque`]).
    pub friction: DVector<f64>,
    /// Joint acceleration q̈ ([`aba`](aba::aba), [`forward_dynamics_cholesky`]).
    pub qdd: DVector<f64>,
    /// Joint-space inertia M ([`crba`](crba::crba), [`mass_matrix_lagrange`], [`rnea_derivatives`]).
    pub mass_matrix: DMatrix<f64>,
    /// M⁻¹ ([`minv`](minv::minv), [`aba_derivatives`]).
    pub minv: DMatrix<f64>,
    /// Coriolis matrix C ([`coriolis`](coriolis::coriolis), [`coriolis_christoffel`], [`rnea_derivatives`]).
    pub coriolis: DMatrix<f64>,
    /// ∂M/∂q_k for each k ([`mass_matrix_derivatives`]; nq × nq × nq, so sized only by it).
    pub mass_matrix_derivatives: Vec<DMatrix<f64>>,
    /// ∂τ/∂q ([`rnea_derivatives`]).
    pub dtau_dq: DMatrix<f64>,
    /// ∂τ/∂q̇ ([`rnea_derivatives`]).
    pub dtau_dqd: DMatrix<f64>,
    /// ∂q̈/∂q ([`aba_derivatives`]).
    pub dqdd_dq: DMatrix<f64>,
    /// ∂q̈/∂q̇ ([`aba_derivatives`]).
    pub dqdd_dqd: DMatrix<f64>,
    /// The Cholesky factor L of M (lower triangle; [`forward_dynamics_cholesky`]).
    pub cholesky: DMatrix<f64>,
    /// A 6×nq Jacobian scratch ([`mass_matrix_lagrange`], [`gravity_lagrange`]).
    pub jacobian: Matrix6xX<f64>,
}

/// What the algorithms read from the model, laid out once.
#[derive(Debug, Clone)]
pub(crate) struct ModelConstants {
    /// Motion subspace of each joint in its body frame.
    pub s: Vec<Motion>,
    /// Which of `s` are exactly a frame axis.
    pub axis: Vec<AxisSubspace>,
    /// Each body's spatial inertia in its body frame (payload included).
    pub inertia: Vec<SpatialInertia>,
    /// Reflected motor inertia `G²·Jm` of each joint.
    pub armature: Vec<f64>,
    /// Configuration index `k_i` of each joint.
    pub index: Vec<usize>,
    /// Coupling multiplier `m_i` of each joint.
    pub multiplier: Vec<f64>,
    /// Whether the coupling is not the identity (`k_i = i`, `m_i = 1`): a mimic joint.
    pub has_mimic: bool,
}

/// A motion subspace that is exactly a frame axis, `[e_k; 0]` or `[0; e_k]`: its products
/// with forces and inertias are read off rather than multiplied out (the same values, since
/// the other terms are exact zeros).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum AxisSubspace {
    /// `[e_k; 0]` (prismatic along frame axis k).
    Linear(usize),
    /// `[0; e_k]` (revolute about frame axis k).
    Angular(usize),
    /// Any other.
    General,
}

impl AxisSubspace {
    fn classify(s: &Motion) -> Self {
        let unit = |v: &Vector3<f64>| {
            (0..3).find(|&k| (0..3).all(|i| v[i] == if i == k { 1.0 } else { 0.0 }))
        };
        let zero = |v: &Vector3<f64>| v.iter().all(|&x| x == 0.0);
        match (unit(&s.linear), unit(&s.angular)) {
            (Some(k), None) if zero(&s.angular) => Self::Linear(k),
            (None, Some(k)) if zero(&s.linear) => Self::Angular(k),
            _ => Self::General,
        }
    }

    /// `sᵀ·f`, with `s` the subspace this classifies.
    #[inline]
    pub(crate) fn dot(self, s: &Motion, f: &Force) -> f64 {
        match self {
            Self::Linear(k) => f.linear[k],
            Self::Angular(k) => f.angular[k],
            Self::General => s.dot(f),
        }
    }

    /// `m += s·k`, with `s` the subspace this classifies: one entry for a frame axis.
    #[inline(always)]
    pub(crate) fn add_scaled(self, s: &Motion, k: f64, m: &mut Motion) {
        match self {
            Self::Linear(i) => m.linear[i] += k,
            Self::Angular(i) => m.angular[i] += k,
            Self::General => *m += *s * k,
        }
    }

    /// `m × (s·k)` (Featherstone eq. 2.31), with `s` the subspace this classifies. For a frame
    /// axis, with (i, a, b) cyclic, `u × e_i = u[b]·e_a − u[a]·e_b`: four products, not
    /// eighteen.
    #[inline(always)]
    pub(crate) fn cross_scaled(self, m: &Motion, s: &Motion, k: f64) -> Motion {
        let across = |u: &Vector3<f64>, i: usize| {
            let (a, b) = cyclic(i);
            let mut out = Vector3::zeros();
            out[a] = u[b] * k;
            out[b] = -(u[a] * k);
            out
        };
        match self {
            Self::Linear(i) => Motion::new(across(&m.angular, i), Vector3::zeros()),
            Self::Angular(i) => Motion::new(across(&m.linear, i), across(&m.angular, i)),
            Self::General => m.cross(&(*s * k)),
        }
    }

    /// `s` in frame A, given `a_from_b` (s is in B; [`Motion::transform`]): for a frame axis
    /// the rotated axis is a column of the rotation.
    #[inline(always)]
    pub(crate) fn transform(self, s: &Motion, a_from_b: &Transform) -> Motion {
        let r = a_from_b.rotation.matrix();
        match self {
            Self::Linear(i) => Motion::new(r.column(i).into_owned(), Vector3::zeros()),
            Self::Angular(i) => {
                let angular = r.column(i).into_owned();
                Motion::new(a_from_b.translation.vector.cross(&angular), angular)
            }
            Self::General => s.transform(a_from_b),
        }
    }

    /// `IA·s`, with `s` the subspace this classifies: for a frame axis, a column of `IA`.
    #[inline(always)]
    pub(crate) fn articulated_times(self, ia: &ArticulatedInertia, s: &Motion) -> Force {
        match self {
            // [A, B; Bᵀ, D]·[e_i; 0] = [A·e_i; Bᵀ·e_i], and Bᵀ·e_i is row i of B.
            Self::Linear(i) => Force::new(ia.a.column(i).into_owned(), ia.b.row(i).transpose()),
            Self::Angular(i) => {
                Force::new(ia.b.column(i).into_owned(), ia.d.column(i).into_owned())
            }
            Self::General => ia.mul_motion(s),
        }
    }

    /// `I·s = [m·v + ω × h; Ī·ω + h × v]`, with `s` the subspace this classifies.
    #[inline(always)]
    pub(crate) fn inertia_times(self, i: &SpatialInertia, s: &Motion) -> Force {
        let h = &i.first_moment;
        // With (k, a, b) cyclic, e_k × h = h[a]·e_b − h[b]·e_a.
        match self {
            Self::Linear(k) => {
                let (a, b) = cyclic(k);
                let mut linear = Vector3::zeros();
                linear[k] = i.mass;
                let mut angular = Vector3::zeros();
                angular[a] = h[b];
                angular[b] = -h[a];
                Force::new(linear, angular)
            }
            Self::Angular(k) => {
                let (a, b) = cyclic(k);
                let mut linear = Vector3::zeros();
                linear[a] = -h[b];
                linear[b] = h[a];
                Force::new(linear, i.rotational.column(k).into_owned())
            }
            Self::General => i.mul_motion(s),
        }
    }

    /// `sᵀ·(a_from_b*·f)` for a force `f` in frame B: only the entry of the transformed force
    /// that `s` picks is formed.
    #[inline(always)]
    pub(crate) fn dot_transformed(self, s: &Motion, f: &Force, a_from_b: &Transform) -> f64 {
        let r = a_from_b.rotation.matrix();
        let row =
            |k: usize, v: &Vector3<f64>| r[(k, 0)] * v[0] + r[(k, 1)] * v[1] + r[(k, 2)] * v[2];
        match self {
            Self::Linear(k) => row(k, &f.linear),
            Self::Angular(k) => {
                // n_A = R·n + p × (R·f), entry k.
                let (a, b) = cyclic(k);
                let p = &a_from_b.translation.vector;
                row(k, &f.angular) + p[a] * row(b, &f.linear) - p[b] * row(a, &f.linear)
            }
            Self::General => s.dot(&f.transform(a_from_b)),
        }
    }
}

/// The other two axes `(a, b)` with `(k, a, b)` a cyclic permutation of `(0, 1, 2)`.
#[inline(always)]
fn cyclic(k: usize) -> (usize, usize) {
    match k {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    }
}

/// Joint-level rates and torques (one entry per joint; with mimic joints there are more joints
/// than configuration variables).
#[derive(Debug, Clone)]
pub struct JointBlock {
    /// Joint velocities `m_i·q̇[k_i]`.
    pub qd: Vec<f64>,
    /// Joint accelerations `m_i·q̈[k_i]`.
    pub qdd: Vec<f64>,
    /// Rigid-body joint torques `sᵢ·fᵢ`.
    pub tau: Vec<f64>,
}

/// The body-frame Newton-Euler pass (RBDA Table 5.1): every vector in its body's frame.
#[derive(Debug, Clone)]
pub struct BodyBlock {
    /// `parent_from_child(q)` of each joint (Featherstone's `X_λ(i)←i`).
    pub x: Vec<Transform>,
    /// Body velocities.
    pub v: Vec<Motion>,
    /// Body accelerations, gravity entered as a base acceleration `−g`.
    pub a: Vec<Motion>,
    /// Body forces: `I·a + v ×* I·v`, then the whole subtree's after the backward pass.
    pub f: Vec<Force>,
    /// Composite inertia `IC_i` of the subtree of body i, in body i's frame
    /// ([`crba`](crba::crba)).
    pub inertia: Vec<SpatialInertia>,
    /// The force columns `IC_c·S_c` of body i's subtree carried into body i's frame
    /// ([`crba`](crba::crba) on a serial chain).
    pub columns: Vec<Force>,
}

/// World-frame quantities (all spatial vectors at the world origin, in world axes).
#[derive(Debug, Clone)]
pub struct WorldBlock {
    /// Motion subspace `S_i` of each joint.
    pub s: Vec<Motion>,
    /// Body velocities `v_i`.
    pub v: Vec<Motion>,
    /// Body accelerations `a_i` (gravity entered as a base acceleration).
    pub a: Vec<Motion>,
    /// Composite inertia `IC_i` of the subtree of body i.
    pub inertia: Vec<SpatialInertia>,
    /// Time derivative of the composite inertia, `Σ İ_j` over the subtree.
    pub inertia_rate: Vec<SpatialInertia>,
    /// Composite momentum `Σ I_j·v_j` over the subtree.
    pub momentum: Vec<Force>,
    /// Composite force `F_i = Σ (I_j·a_j + v_j ×* I_j·v_j)` over the subtree.
    pub force: Vec<Force>,
    /// `ψ_i = S_i × v_λ(i)` (so that `Ṡ_i = −ψ_i`).
    pub psi: Vec<Motion>,
    /// `φ_i = S_i × a_λ(i) − ψ_i × v_λ(i)`.
    pub phi: Vec<Motion>,
    /// `α_i = IC_i·S_i`.
    pub alpha: Vec<Force>,
    /// `β_i = BC_iᵀ·S_i`, `BC_i` the composite Coriolis matrix of Echeandia & Wensing (2021).
    pub beta: Vec<Force>,
    /// `γ_i = BC_i·S_i − IC_i·ψ_i`.
    pub gamma: Vec<Force>,
    /// `ρ_i = S_i ×* F_i − IC_i·φ_i − 2·BC_i·ψ_i`.
    pub rho: Vec<Force>,
}

/// Articulated-body quantities (RBDA Table 7.1): in each body's frame for [`aba`](aba::aba),
/// in the world frame for [`minv`](minv::minv).
#[derive(Debug, Clone)]
pub struct ArticulatedBlock {
    /// Articulated inertia `IA_i`.
    pub ia: Vec<ArticulatedInertia>,
    /// Bias force `pA_i`.
    pub pa: Vec<Force>,
    /// `U_i = IA_i·S_i`.
    pub u_force: Vec<Force>,
    /// `D_i = S_iᵀ·U_i` (+ motor inertia).
    pub d: Vec<f64>,
    /// `u_i = τ_i − S_iᵀ·pA_i`.
    pub u: Vec<f64>,
    /// Velocity-product acceleration `c_i = v_i × S_i·q̇_i`.
    pub c: Vec<Motion>,
    /// [`minv`](minv::minv): bias forces of unit torques, `njoints × njoints`, row-major by
    /// joint (empty until `minv` runs on a model without mimic joints).
    pub pa_cols: Vec<Force>,
    /// [`minv`](minv::minv): accelerations of unit torques, `njoints × njoints`, row-major by
    /// joint (empty until `minv` runs on a model without mimic joints).
    pub a_cols: Vec<Motion>,
}

impl DynamicsData {
    /// Buffers sized for `model`: every linear block; the quadratic ones start empty.
    pub fn new(model: &Model) -> Self {
        let (n, nq) = (model.njoints(), model.nq());
        let joints = model.joints();
        let s = joints
            .iter()
            .map(|j| {
                let axis = j.axis().into_inner();
                match j.kind {
                    crate::model::JointKind::Revolute => {
                        Motion::new(nalgebra::Vector3::zeros(), axis)
                    }
                    crate::model::JointKind::Prismatic => {
                        Motion::new(axis, nalgebra::Vector3::zeros())
                    }
                }
            })
            .collect();
        let s: Vec<Motion> = s;
        let consts = ModelConstants {
            axis: s.iter().map(AxisSubspace::classify).collect(),
            s,
            inertia: model
                .body_inertias()
                .iter()
                .map(SpatialInertia::from_inertia)
                .collect(),
            armature: joints.iter().map(|j| j.drive.reflected_inertia()).collect(),
            index: joints.iter().map(|j| j.coupling.index).collect(),
            multiplier: joints.iter().map(|j| j.coupling.multiplier).collect(),
            has_mimic: n != nq
                || joints
                    .iter()
                    .enumerate()
                    .any(|(i, j)| j.coupling.index != i || j.coupling.multiplier != 1.0),
        };
        let motions = || vec![Motion::zero(); n];
        let forces = || vec![Force::zero(); n];
        // Sized on first use (see the type's documentation).
        let empty = || DMatrix::zeros(0, 0);
        Self {
            consts,
            nq,
            joint: JointBlock {
                qd: vec![0.0; n],
                qdd: vec![0.0; n],
                tau: vec![0.0; n],
            },
            body: BodyBlock {
                x: vec![Transform::identity(); n],
                v: motions(),
                a: motions(),
                f: forces(),
                inertia: vec![SpatialInertia::zero(); n],
                columns: forces(),
            },
            world: WorldBlock {
                s: motions(),
                v: motions(),
                a: motions(),
                inertia: vec![SpatialInertia::zero(); n],
                inertia_rate: vec![SpatialInertia::zero(); n],
                momentum: forces(),
                force: forces(),
                psi: motions(),
                phi: motions(),
                alpha: forces(),
                beta: forces(),
                gamma: forces(),
                rho: forces(),
            },
            articulated: ArticulatedBlock {
                ia: vec![ArticulatedInertia::default(); n],
                pa: forces(),
                u_force: forces(),
                d: vec![0.0; n],
                u: vec![0.0; n],
                c: motions(),
                pa_cols: Vec::new(),
                a_cols: Vec::new(),
            },
            tau: DVector::zeros(nq),
            gravity: DVector::zeros(nq),
            nle: DVector::zeros(nq),
            friction: DVector::zeros(nq),
            qdd: DVector::zeros(nq),
            mass_matrix: empty(),
            minv: empty(),
            coriolis: empty(),
            mass_matrix_derivatives: Vec::new(),
            dtau_dq: empty(),
            dtau_dqd: empty(),
            dqdd_dq: empty(),
            dqdd_dqd: empty(),
            cholesky: empty(),
            jacobian: Matrix6xX::zeros(nq),
        }
    }

    /// Sizes every block that is otherwise sized on first use (the nq × nq matrices, ∂M/∂q and
    /// the columns of [`minv`](minv::minv)), so that no later call of any algorithm allocates:
    /// for callers that may not allocate even on the first call. Memory: about
    /// `8·nq³ + 200·njoints² + 80·nq²` bytes.
    pub fn reserve_all(&mut self) {
        let (nq, nj) = (self.nq, self.consts.index.len());
        for m in [
            &mut self.mass_matrix,
            &mut self.minv,
            &mut self.coriolis,
            &mut self.dtau_dq,
            &mut self.dtau_dqd,
            &mut self.dqdd_dq,
            &mut self.dqdd_dqd,
            &mut self.cholesky,
        ] {
            square(m, nq);
        }
        self.mass_matrix_derivatives_sized();
        self.articulated.columns_sized(nj);
    }

    /// `mass_matrix_derivatives`, sized to nq matrices of nq × nq on first use.
    pub(crate) fn mass_matrix_derivatives_sized(&mut self) {
        let nq = self.nq;
        if self.mass_matrix_derivatives.len() != nq {
            self.mass_matrix_derivatives = vec![DMatrix::zeros(nq, nq); nq];
        }
    }
}

impl ArticulatedBlock {
    /// `pa_cols` and `a_cols`, sized to `n × n` on first use.
    pub(crate) fn columns_sized(&mut self, n: usize) {
        if self.pa_cols.len() != n * n {
            self.pa_cols = vec![Force::zero(); n * n];
            self.a_cols = vec![Motion::zero(); n * n];
        }
    }
}

/// Sizes a lazily allocated block to `n × n` (zeros) unless it has that shape already: the
/// first use allocates, later uses are free (see [`DynamicsData`]'s sizing rule).
#[inline]
pub(crate) fn square(m: &mut DMatrix<f64>, n: usize) {
    if m.shape() != (n, n) {
        *m = DMatrix::zeros(n, n);
    }
}

impl ModelConstants {
    /// Gathers joint values of a configuration-space rate: `out_i = m_i·x[k_i]`.
    #[inline]
    pub(crate) fn gather(&self, x: &[f64], out: &mut [f64]) {
        for ((o, &k), &m) in out.iter_mut().zip(&self.index).zip(&self.multiplier) {
            *o = m * x[k];
        }
    }

    /// Adds joint-level entry (i, j) of a matrix into the configuration-space matrix:
    /// `out[k_i, k_j] += m_i·m_j·value` (the contraction `Gᵀ·A·G`).
    #[inline]
    pub(crate) fn add(&self, out: &mut DMatrix<f64>, i: usize, j: usize, value: f64) {
        out[(self.index[i], self.index[j])] += self.multiplier[i] * self.multiplier[j] * value;
    }
}

/// Checks that a result computed from finite inputs is finite: inputs near the top of the
/// double range (q̇ = 1e200 squares to infinity, gravity 1e308 times a mass) overflow, and
/// the answer would be NaN. The error names the input of largest magnitude among `inputs`
/// (the gravity of the model included), the one to make smaller. Allocates only on error.
pub(crate) fn check_result(
    model: &Model,
    result: &str,
    values: &[f64],
    inputs: &[(&str, &[f64])],
) -> Result<()> {
    if values.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    let gravity = ("gravity", model.gravity().as_slice());
    let largest = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let (name, values) = inputs
        .iter()
        .copied()
        .chain(std::iter::once(gravity))
        .max_by(|a, b| largest(a.1).total_cmp(&largest(b.1)))
        .unwrap_or(gravity);
    Err(Error::invalid(
        name,
        format!(
            "{result} overflows the double range (it is not finite) with |{name}| up to {:e}: give smaller values",
            largest(values)
        ),
    ))
}

/// Checks a configuration-space vector argument: `nq` finite values.
pub(crate) fn check_vector(model: &Model, what: &str, v: &[f64]) -> Result<()> {
    check_len(what, v.len(), model.nq())?;
    check_finite(what, v)
}

/// The error for a configuration variable (or joint, with `joint = true`) about whose axis
/// nothing has inertia, which makes M singular.
pub(crate) fn singular_inertia(model: &Model, index: usize, joint: bool) -> Error {
    let name = if joint {
        &model.joints()[index].name
    } else {
        &model.dof_joint(index).name
    };
    Error::Model(format!(
        "{}: joint '{name}' moves no inertia about its axis, so the joint-space inertia matrix is singular",
        model.name()
    ))
}
