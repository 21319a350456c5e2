//! Kinematic singularities: where the task Jacobian loses rank, which operational-space
//! directions are lost, which joint motions produce no end-effector motion, and of which kind
//! the singularity is (Siciliano et al. 2009, §3.3).
//!
//! The analysis is the SVD `J_task = Σ σ_k·u_k·ṽ_kᵀ` of the rows of the end-effector Jacobian
//! (world-aligned at the end-effector origin) that the task uses ([`TaskSpace`]). The rank
//! counts the singular values above `rank_tolerance·σ_max`; the configuration is singular when
//! the rank is below `min(m, n)`, so that an arm with fewer joints than task rows is not
//! "always singular". The lost directions are the `u_k` beyond the rank and the null motions
//! span `ker J_task`.
//!
//! **Boundary or internal.** A lost direction u is a *boundary* singularity when the
//! end effector cannot move along ±u to second order either: the workspace image lies on one
//! side of the hyperplane ⊥ u (a fold of the map q ↦ x). With `ν` in `ker J`, the second-order
//! displacement along u of the motion `q + t·ν` is `½t²·uᵀ·J̇(q, ν)·ν`; the singularity is a
//! boundary one when the quadratic form `Q(ν) = uᵀ·J̇(q, ν)·ν` on `ker J` is semi-definite and
//! not zero (the arm outstretched or folded back), and *internal* when it is indefinite or
//! vanishes — the case of aligned joint axes, whose counter-rotation moves nothing at any
//! order. Pairs of collinear revolute axes (and parallel prismatic ones) are listed.
//!
//! **Spherical wrist.** For a 6R arm whose last three axes meet in a point (the wrist centre
//! p_W), the Jacobian at p_W is block-triangular, `[J11 0; J21 J22]`, and `det J = det J11 ·
//! det J22` (Siciliano et al. 2009, §3.3.1, eq. 3.42–3.43): the arm singularities are those
//! of J11 (linear velocity of p_W from joints 1–3) and the wrist singularities those of
//! `J22 = [z4 z5 z6]`. An arm singularity is an *elbow* singularity when columns 2 and 3 of J11
//! are parallel (p_W in the plane of axes 2 and 3: stretched out or folded back) and a
//! *shoulder* singularity when column 1 adds nothing to them (p_W on axis 1 for an arm without
//! shoulder offset).
//!
//! Planar 2R and 3R arms have the closed form `det J = a1·a2·sin θ2` ([`planar_determinant`]).

use nalgebra::{
    DMatrix, DVector, Matrix3, Matrix3x2, Matrix6, Matrix6xX, SymmetricEigen, Vector3, Vector6,
};

use super::jacobian::{
    compute_ee_jacobian, ee_jacobian_dot, ee_pose_from_joints, point_jacobian, ReferenceFrame,
};
use super::overflow::check_result;
use super::task_space::{TaskSpace, RANK_TOLERANCE};
use crate::error::{check_len, Error, Result};
use crate::model::{Data, DhConvention, JointKind, Model};

/// A lost direction's second-order form counts as zero when all its eigenvalues are at or
/// below `CURVATURE_TOLERANCE·σ_max` (1/m for a length scale of metres).
pub const CURVATURE_TOLERANCE: f64 = 1e-6;

/// Two axes count as parallel when the sine of their angle is at or below this, and as
/// collinear when, in addition, their distance is at or below this times the arm's reach.
pub const ALIGNMENT_TOLERANCE: f64 = 1e-9;

/// Options of [`analyze_singularity`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularitySettings {
    /// The task rows; `None` (the default) chooses them from the structure
    /// ([`TaskSpace::from_structure`]).
    pub task: Option<TaskSpace>,
    /// Relative rank tolerance: σ ≤ `rank_tolerance·σ_max` counts as zero. Default
    /// [`RANK_TOLERANCE`].
    pub rank_tolerance: f64,
}

impl Default for SingularitySettings {
    fn default() -> Self {
        Self {
            task: None,
            rank_tolerance: RANK_TOLERANCE,
        }
    }
}

impl SingularitySettings {
    /// Checks that the tolerance is in `[0, 1)`.
    pub fn validate(&self) -> Result<()> {
        if (0.0..1.0).contains(&self.rank_tolerance) {
            Ok(())
        } else {
            Err(Error::invalid(
                "rank tolerance",
                format!("{} is not in [0, 1)", self.rank_tolerance),
            ))
        }
    }
}

/// Whether a singularity lies on the workspace boundary or inside it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SingularityKind {
    /// The arm is outstretched or folded back: the end effector cannot cross the lost direction.
    Boundary,
    /// Inside the workspace: axes aligned, or a particular end-effector configuration.
    Internal,
}

impl SingularityKind {
    /// `"boundary"` or `"internal"`.
    pub fn name(self) -> &'static str {
        match self {
            SingularityKind::Boundary => "boundary",
            SingularityKind::Internal => "internal",
        }
    }
}

/// An operational-space direction the end effector cannot move along.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct LostDirection {
    /// Unit direction in the Jacobian's six coordinates (linear then angular; zero outside the
    /// task rows).
    pub direction: Vector6<f64>,
    /// Its singular value.
    pub singular_value: f64,
    /// Boundary or internal (module docs).
    pub kind: SingularityKind,
    /// Smallest and largest eigenvalue of the second-order form `Q` on `ker J`.
    pub curvature: [f64; 2],
}

/// The decoupled analysis of a 6R arm with a spherical wrist (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct WristPartition {
    /// World position of the wrist centre.
    pub wrist_centre: Vector3<f64>,
    /// Singular values of `J11` (wrist-centre velocity from joints 1–3), descending.
    pub arm_singular_values: Vector3<f64>,
    /// Singular values of `J22 = [z4 z5 z6]`, descending.
    pub wrist_singular_values: Vector3<f64>,
    /// Shoulder singularity: column 1 of J11 lies in the span of columns 2 and 3.
    pub shoulder: bool,
    /// Elbow singularity: columns 2 and 3 of J11 are parallel.
    pub elbow: bool,
    /// Wrist singularity: `z4, z5, z6` are coplanar (z4 and z6 aligned).
    pub wrist: bool,
}

impl WristPartition {
    /// The names of the singularities that occur: `"shoulder"`, `"elbow"`, `"wrist"`.
    pub fn names(&self) -> Vec<&'static str> {
        [
            (self.shoulder, "shoulder"),
            (self.elbow, "elbow"),
            (self.wrist, "wrist"),
        ]
        .into_iter()
        .filter_map(|(b, n)| b.then_some(n))
        .collect()
    }
}

/// Everything [`analyze_singularity`] finds at one configuration.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SingularityReport {
    /// The task rows analysed.
    pub task: TaskSpace,
    /// Numerical rank of the task Jacobian.
    pub rank: usize,
    /// The rank of a regular configuration, `min(m, n)`.
    pub full_rank: usize,
    /// The absolute cut-off `rank_tolerance·σ_max`.
    pub tolerance: f64,
    /// The `min(m, n)` singular values, descending.
    pub singular_values: Vec<f64>,
    /// `σ_max/σ_min` (infinite when σ_min = 0).
    pub condition_number: f64,
    /// `σ_min`.
    pub smallest_singular_value: f64,
    /// `det J_task` when the task Jacobian is square.
    pub determinant: Option<f64>,
    /// The operational-space directions lost at this configuration.
    pub lost_directions: Vec<LostDirection>,
    /// An orthonormal basis of the joint velocities that produce no task motion
    /// (`n − rank` of them: the self-motions of a redundant arm included).
    pub null_motions: Vec<DVector<f64>>,
    /// Pairs of configuration indices whose joint axes are collinear (revolute) or parallel
    /// (prismatic).
    pub aligned_axes: Vec<(usize, usize)>,
    /// The arm/wrist decomposition, for 6R arms with a spherical wrist and the full task.
    pub wrist_partition: Option<WristPartition>,
}

impl SingularityReport {
    /// Whether the rank is below `min(m, n)`.
    pub fn is_singular(&self) -> bool {
        self.rank < self.full_rank
    }
}

/// `det` of a square task Jacobian (the task rows of `j`), through a 6 × 6 block-diagonal
/// embedding `diag(J_task, I)`; an error unless `m = n`.
pub fn task_determinant(j: &Matrix6xX<f64>, task: TaskSpace) -> Result<f64> {
    let m = task.dim();
    check_len("task Jacobian columns (square task Jacobian)", j.ncols(), m)?;
    let mut a = Matrix6::identity();
    for (i, r) in task.indices().enumerate() {
        for c in 0..m {
            a[(i, c)] = j[(r, c)];
        }
    }
    Ok(a.determinant())
}

/// Analyses the end-effector Jacobian at `q` (module docs). Runs forward kinematics; uses
/// `data.jacobian`. Allocates the report.
///
/// ```
/// use arkad::kinematics::{analyze_singularity, SingularityKind, SingularitySettings};
/// use arkad::model::robots::builtin;
///
/// let model = builtin("planar2r").unwrap();
/// let mut data = model.data();
/// let r = analyze_singularity(&model, &mut data, &[0.3, 0.0], &SingularitySettings::default()).unwrap();
/// assert!(r.is_singular());
/// assert_eq!(r.lost_directions[0].kind, SingularityKind::Boundary);
/// ```
pub fn analyze_singularity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    settings: &SingularitySettings,
) -> Result<SingularityReport> {
    settings.validate()?;
    let task = settings
        .task
        .unwrap_or_else(|| TaskSpace::from_structure(model));
    let n = model.nq();
    compute_ee_jacobian(model, data, q)?;
    let j = data.jacobian.ee.clone();
    data.jacobian.svd.compute(&j, task)?;
    let svd = &data.jacobian.svd;
    // Entries near the top of the double range overflow inside the SVD: stop before the
    // analysis reads NaN singular values as a rank.
    check_result(
        Some(model),
        "singular value decomposition",
        svd.singular_values().iter().copied(),
        &[("q", q)],
    )?;
    let singular_values = svd.singular_values().to_vec();
    let full_rank = singular_values.len();
    let rank = svd.rank(settings.rank_tolerance);
    let sigma_max = singular_values.first().copied().unwrap_or(0.0);
    let tolerance = settings.rank_tolerance * sigma_max;
    let smallest = singular_values.last().copied().unwrap_or(0.0);
    let lost: Vec<(Vector6<f64>, f64)> = (rank..full_rank)
        .map(|k| (svd.left_vector(k), svd.singular_values()[k]))
        .collect();
    let null_motions = null_space_basis(&j, task, tolerance);
    let lost_directions = lost
        .into_iter()
        .map(|(u, s)| {
            let curvature = second_order_form(model, data, &u, &null_motions)?;
            let bound = CURVATURE_TOLERANCE * sigma_max.max(f64::MIN_POSITIVE);
            let kind = if curvature[1].abs().max(curvature[0].abs()) > bound
                && (curvature[0] >= -bound || curvature[1] <= bound)
            {
                SingularityKind::Boundary
            } else {
                SingularityKind::Internal
            };
            Ok(LostDirection {
                direction: u,
                singular_value: s,
                kind,
                curvature,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let wrist_partition = if task == TaskSpace::FULL {
        wrist_partition(model, data, settings.rank_tolerance)
    } else {
        None
    };
    let report = SingularityReport {
        task,
        rank,
        full_rank,
        tolerance,
        condition_number: if smallest > 0.0 {
            sigma_max / smallest
        } else {
            f64::INFINITY
        },
        smallest_singular_value: smallest,
        determinant: (task.dim() == n)
            .then(|| task_determinant(&j, task))
            .transpose()?,
        singular_values,
        lost_directions,
        null_motions,
        aligned_axes: aligned_axes(model, data),
        wrist_partition,
    };
    check_report(model, &report, q)?;
    Ok(report)
}

/// The overflow check of a report: every value that is finite for finite inputs (the
/// condition number is infinite at a singularity, by definition).
fn check_report(model: &Model, r: &SingularityReport, q: &[f64]) -> Result<()> {
    let values = r
        .singular_values
        .iter()
        .copied()
        .chain(r.determinant)
        .chain(r.lost_directions.iter().flat_map(|l| {
            l.direction
                .iter()
                .chain(&l.curvature)
                .copied()
                .chain([l.singular_value])
        }))
        .chain(r.null_motions.iter().flat_map(|v| v.iter().copied()));
    check_result(Some(model), "singularity analysis", values, &[("q", q)])
}

/// Orthonormal basis of `ker J_task`: the right singular vectors of the zero-padded square
/// matrix with singular values at or below `tolerance`.
fn null_space_basis(j: &Matrix6xX<f64>, task: TaskSpace, tolerance: f64) -> Vec<DVector<f64>> {
    let n = j.ncols();
    let size = n.max(task.dim());
    let mut a = DMatrix::zeros(size, n);
    for (i, r) in task.indices().enumerate() {
        a.row_mut(i).copy_from(&j.row(r));
    }
    let svd = a.svd(false, true);
    let v_t = svd.v_t.expect("computed");
    (0..n)
        .filter(|&k| svd.singular_values[k] <= tolerance)
        .map(|k| v_t.row(k).transpose())
        .collect()
}

/// Smallest and largest eigenvalue of `Q_ab = ½·uᵀ(J̇(ν_a)·ν_b + J̇(ν_b)·ν_a)` on the null
/// motions; `[0, 0]` when there are none.
fn second_order_form(
    model: &Model,
    data: &mut Data,
    u: &Vector6<f64>,
    basis: &[DVector<f64>],
) -> Result<[f64; 2]> {
    let k = basis.len();
    if k == 0 {
        return Ok([0.0, 0.0]);
    }
    let n = model.nq();
    let (mut j, mut jd) = (Matrix6xX::zeros(n), Matrix6xX::zeros(n));
    let mut rows = Vec::with_capacity(k);
    for nu in basis {
        ee_jacobian_dot(
            model,
            data,
            ReferenceFrame::LocalWorldAligned,
            nu.as_slice(),
            &mut j,
            &mut jd,
        )?;
        rows.push(u.transpose() * &jd);
    }
    let q = DMatrix::from_fn(k, k, |a, b| {
        0.5 * ((&rows[a] * &basis[b])[0] + (&rows[b] * &basis[a])[0])
    });
    let eig = SymmetricEigen::new(q).eigenvalues;
    Ok([eig.min(), eig.max()])
}

/// Pairs of configuration indices with collinear revolute or parallel prismatic axes on the
/// end-effector chain.
fn aligned_axes(model: &Model, data: &Data) -> Vec<(usize, usize)> {
    let chain = model.chain_to_frame(model.ee_frame());
    let ee = ee_pose_from_joints(model, data);
    let axis = |i: usize| {
        let p = &data.world_from_joint[i];
        (
            p.rotation * model.joints()[i].axis().as_ref(),
            p.translation.vector,
        )
    };
    let reach = chain
        .iter()
        .map(|&i| (axis(i).1 - ee.translation.vector).norm())
        .fold(1.0, f64::max);
    let mut pairs = Vec::new();
    for (x, &i) in chain.iter().enumerate() {
        for &k in &chain[x + 1..] {
            let (ji, jk) = (&model.joints()[i], &model.joints()[k]);
            if ji.kind != jk.kind || ji.coupling.index == jk.coupling.index {
                continue;
            }
            let ((ai, oi), (ak, ok)) = (axis(i), axis(k));
            let parallel = ai.cross(&ak).norm() <= ALIGNMENT_TOLERANCE;
            let collinear = (ok - oi).cross(&ai).norm() <= ALIGNMENT_TOLERANCE * reach;
            if parallel && (ji.kind == JointKind::Prismatic || collinear) {
                pairs.push((ji.coupling.index, jk.coupling.index));
            }
        }
    }
    pairs
}

/// The arm/wrist decomposition when the end-effector chain is six revolute joints with
/// distinct indices whose last three axes meet in a point.
fn wrist_partition(model: &Model, data: &Data, rank_tolerance: f64) -> Option<WristPartition> {
    let chain = model.chain_to_frame(model.ee_frame());
    let joints = model.joints();
    let distinct = chain.iter().enumerate().all(|(x, &i)| {
        chain[..x]
            .iter()
            .all(|&k| joints[k].coupling.index != joints[i].coupling.index)
    });
    if chain.len() != 6
        || model.nq() != 6
        || !distinct
        || chain.iter().any(|&i| joints[i].kind != JointKind::Revolute)
    {
        return None;
    }
    let line = |i: usize| {
        let p = &data.world_from_joint[i];
        (p.rotation * joints[i].axis().as_ref(), p.translation.vector)
    };
    let ((a4, o4), (a5, o5), (a6, o6)) = (line(chain[3]), line(chain[4]), line(chain[5]));
    // Closest points of lines 4 and 5: o4 + s·a4 and o5 + t·a5.
    let n = a4.cross(&a5);
    if n.norm() <= ALIGNMENT_TOLERANCE {
        return None;
    }
    let d = o5 - o4;
    let nn = n.norm_squared();
    let s = d.cross(&a5).dot(&n) / nn;
    let t = d.cross(&a4).dot(&n) / nn;
    let (c4, c5) = (o4 + a4 * s, o5 + a5 * t);
    let scale = (o4 - data.world_from_joint[chain[0]].translation.vector)
        .norm()
        .max(1.0);
    let off_6 = (c4 - o6).cross(&a6).norm();
    if (c4 - c5).norm() > ALIGNMENT_TOLERANCE * scale || off_6 > ALIGNMENT_TOLERANCE * scale {
        return None;
    }
    let centre = c4;
    let mut jw = Matrix6xX::zeros(6);
    point_jacobian(model, data, chain[5], &centre, &mut jw);
    let col = |i: usize| joints[chain[i]].coupling.index;
    let lin = |i: usize| jw.fixed_view::<3, 1>(0, col(i)).into_owned();
    let j11 = Matrix3::from_columns(&[lin(0), lin(1), lin(2)]);
    let j22 = Matrix3::from_columns(&[a4, a5, a6]);
    let sv = |m: Matrix3<f64>| {
        let mut s = m.singular_values();
        s.as_mut_slice().sort_by(|a, b| b.total_cmp(a));
        s
    };
    let rank = |s: &[f64]| {
        s.iter()
            .filter(|&&v| v > rank_tolerance * s[0] && v > 0.0)
            .count()
    };
    let (s11, s22) = (sv(j11), sv(j22));
    let mut s23: Vec<f64> = Matrix3x2::from_columns(&[lin(1), lin(2)])
        .singular_values()
        .iter()
        .copied()
        .collect();
    s23.sort_by(|a, b| b.total_cmp(a));
    let (r11, r23) = (rank(s11.as_slice()), rank(&s23));
    Some(WristPartition {
        wrist_centre: centre,
        arm_singular_values: s11,
        wrist_singular_values: s22,
        shoulder: r11 == r23,
        elbow: r23 < 2,
        wrist: rank(s22.as_slice()) < 3,
    })
}

/// The link lengths `a1, a2` and the offset of joint 2 of a planar 2R or 3R arm (standard DH,
/// revolute joints, all twists zero).
fn planar_parameters(model: &Model) -> Result<(f64, f64, f64)> {
    let dh = model
        .dh()
        .filter(|t| t.convention == DhConvention::Standard && (2..=3).contains(&t.links.len()))
        .filter(|t| {
            t.links.iter().all(|l| {
                l.kind == JointKind::Revolute && l.alpha == 0.0 && l.beta == 0.0 && !l.flip
            })
        })
        .ok_or_else(|| {
            Error::invalid(
                "planar arm",
                format!(
                    "'{}' is not a planar 2R or 3R arm (standard DH, revolute joints, α = 0)",
                    model.name()
                ),
            )
        })?;
    Ok((dh.links[0].a, dh.links[1].a, dh.links[1].offset))
}

/// The closed-form determinant of a planar arm's square task Jacobian: `det J = a1·a2·sin θ2`
/// with `θ2 = q2 + offset2`, for a 2R arm positioning its tip (`x, y`) and for a 3R arm with
/// task `x, y, rz` (the third link does not enter: moving the reference point to joint 3 leaves
/// the determinant unchanged; Siciliano et al. 2009, §3.3, eq. 3.41).
pub fn planar_determinant(model: &Model, q: &[f64]) -> Result<f64> {
    check_len("q", q.len(), model.nq())?;
    let (a1, a2, offset) = planar_parameters(model)?;
    Ok(a1 * a2 * (q[1] + offset).sin())
}

/// The values of `q2` in `(−π, π]` where a planar 2R or 3R arm is singular: `θ2 = 0`
/// (outstretched) and `θ2 = π` (folded back), less the DH offset.
pub fn planar_singular_configurations(model: &Model) -> Result<[f64; 2]> {
    let (_, _, offset) = planar_parameters(model)?;
    let wrap = |x: f64| {
        let y = x.rem_euclid(2.0 * std::f64::consts::PI);
        if y > std::f64::consts::PI {
            y - 2.0 * std::f64::consts::PI
        } else {
            y
        }
    };
    Ok([wrap(-offset), wrap(std::f64::consts::PI - offset)])
}

/// The JSON shape of `arkad singularity --json` (without its `robot` key), shared by the CLI
/// and the Python bindings: a non-finite condition number is `null`, vectors are lists, the
/// task is its text form (`x,y,z,rx,ry,rz`), the kind and the wrist singularities are names.
#[cfg(feature = "serde")]
impl serde::Serialize for SingularityReport {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("SingularityReport", 13)?;
        st.serialize_field("singular", &self.is_singular())?;
        st.serialize_field("task", &self.task.to_string())?;
        st.serialize_field("rank", &self.rank)?;
        st.serialize_field("full_rank", &self.full_rank)?;
        st.serialize_field("tolerance", &self.tolerance)?;
        st.serialize_field("singular_values", &self.singular_values)?;
        let condition = self
            .condition_number
            .is_finite()
            .then_some(self.condition_number);
        st.serialize_field("condition_number", &condition)?;
        st.serialize_field("smallest_singular_value", &self.smallest_singular_value)?;
        st.serialize_field("determinant", &self.determinant)?;
        st.serialize_field("lost_directions", &self.lost_directions)?;
        let null: Vec<&[f64]> = self.null_motions.iter().map(|v| v.as_slice()).collect();
        st.serialize_field("null_motions", &null)?;
        st.serialize_field("aligned_axes", &self.aligned_axes)?;
        st.serialize_field("wrist_partition", &self.wrist_partition)?;
        st.end()
    }
}

/// `{"direction", "singular_value", "kind", "curvature"}`, as in [`SingularityReport`]'s JSON.
#[cfg(feature = "serde")]
impl serde::Serialize for LostDirection {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("LostDirection", 4)?;
        st.serialize_field("direction", self.direction.as_slice())?;
        st.serialize_field("singular_value", &self.singular_value)?;
        st.serialize_field("kind", self.kind.name())?;
        st.serialize_field("curvature", &self.curvature)?;
        st.end()
    }
}

/// `{"wrist_centre", "arm_singular_values", "wrist_singular_values", "singularities"}`, as in
/// [`SingularityReport`]'s JSON.
#[cfg(feature = "serde")]
impl serde::Serialize for WristPartition {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("WristPartition", 4)?;
        st.serialize_field("wrist_centre", self.wrist_centre.as_slice())?;
        st.serialize_field("arm_singular_values", self.arm_singular_values.as_slice())?;
        st.serialize_field(
            "wrist_singular_values",
            self.wrist_singular_values.as_slice(),
        )?;
        st.serialize_field("singularities", &self.names())?;
        st.end()
    }
}
