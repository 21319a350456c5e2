//! The task space of a Jacobian (which of its six rows a task uses) and the singular value
//! decomposition of those rows, computed in a preallocated workspace.
//!
//! A robot's task uses the rows of the end-effector Jacobian that its structure can move: all
//! six for a spatial 6R or 7R arm, `x, y, ωz` for a planar arm in the x-y plane, `x, y, z` for a
//! gantry ([`TaskSpace::from_structure`]). The decomposition `J_task = U·Σ·Vᵀ` of the selected
//! `m × n` rows is the basis of the singularity analysis, the manipulability measures, the
//! pseudo-inverses and the statics (Siciliano et al. 2009, §3.3 and §3.5; Yoshikawa 1985).
//!
//! [`TaskSvd`] uses the one-sided Jacobi method (Hestenes 1958; Demmel & Veselić, "Jacobi's
//! method is more accurate than QR", SIAM J. Matrix Anal. Appl. 13(4), 1992): the `m ≤ 6`
//! columns of `G = J_taskᵀ` (n × m) are rotated in pairs until they are orthogonal,
//! `G·W = B`. Then `σ_k = ‖b_k‖`, the left singular vectors (operational-space directions) are
//! the columns of the `m × m` rotation `W`, and the right singular vectors (joint-space
//! directions) are `b_k/σ_k`: `J_task = W·Σ·(B·Σ⁻¹)ᵀ`. It keeps small singular values to high
//! relative accuracy and needs no buffer beyond the `n × 6` block allocated once.

use std::fmt;
use std::str::FromStr;

use nalgebra::{DMatrix, DVector, Matrix6, Matrix6xX, Vector6};

use crate::error::{check_len, Error, Result};
use crate::model::Model;

/// Singular values at or below `RANK_TOLERANCE · σ_max` count as zero: in the rank, the
/// singularity verdict and the pseudo-inverses. A configuration that is singular in exact
/// arithmetic gives `σ_min/σ_max` of order 1e-16; one that is 1e-9 rad away from it is regular.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// The names of the Jacobian rows, linear then angular, as [`TaskSpace`] parses and prints them.
pub const ROW_NAMES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// Which rows of a 6 × n Jacobian (`vx, vy, vz, ωx, ωy, ωz`) a task uses.
///
/// ```
/// use arkad::kinematics::TaskSpace;
///
/// let t: TaskSpace = "x,y,rz".parse().unwrap();
/// assert_eq!(t.dim(), 3);
/// assert_eq!(t.to_string(), "x,y,rz");
/// assert_eq!(TaskSpace::FULL.dim(), 6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TaskSpace {
    rows: [bool; 6],
}

impl TaskSpace {
    /// All six rows.
    pub const FULL: TaskSpace = TaskSpace { rows: [true; 6] };
    /// The linear-velocity rows `x, y, z`.
    pub const POSITION: TaskSpace = TaskSpace {
        rows: [true, true, true, false, false, false],
    };
    /// The angular-velocity rows `rx, ry, rz`.
    pub const ORIENTATION: TaskSpace = TaskSpace {
        rows: [false, false, false, true, true, true],
    };

    /// The rows marked `true` (order `x, y, z, rx, ry, rz`); at least one must be.
    pub fn from_rows(rows: [bool; 6]) -> Result<Self> {
        if rows.iter().any(|&r| r) {
            Ok(Self { rows })
        } else {
            Err(Error::invalid("task space", "selects no row"))
        }
    }

    /// The row mask.
    pub fn rows(&self) -> [bool; 6] {
        self.rows
    }

    /// Number of rows `m`.
    pub fn dim(&self) -> usize {
        self.rows.iter().filter(|&&r| r).count()
    }

    /// Indices of the selected rows, ascending.
    pub fn indices(&self) -> impl Iterator<Item = usize> + '_ {
        (0..6).filter(|&r| self.rows[r])
    }

    /// Whether row `r` (0–5) is selected.
    pub fn contains(&self, r: usize) -> bool {
        self.rows[r]
    }

    /// The task space a robot's structure gives its end effector.
    ///
    /// The rows of the end-effector Jacobian that are not identically zero: the Jacobian is
    /// evaluated at four fixed configurations spread over the joint ranges and a row counts
    /// when it exceeds `1e-9·max|J|` at one of them. A planar arm in the x-y plane gives
    /// `x, y, rz`, a gantry `x, y, z`, a SCARA `x, y, z, rz`, a spatial arm all six. When that
    /// leaves more rows than joints and the joints can at most position the end effector
    /// (n ≤ number of linear rows), only the linear rows are kept: a planar 2R arm positions
    /// its tip in `x, y`. Override it with [`TaskSpace::from_rows`] or by parsing a list.
    pub fn from_structure(model: &Model) -> TaskSpace {
        let n = model.nq();
        let mut data = model.data();
        let mut j = Matrix6xX::zeros(n);
        let mut peak = [0.0f64; 6];
        let mut scale = 0.0f64;
        for s in [0.5, 0.19, 0.73, 0.41] {
            let q: Vec<f64> = (0..n)
                .map(|k| {
                    let l = &model.dof_joint(k).limits;
                    let (lo, hi) = if l.is_bounded() {
                        (l.lower, l.upper)
                    } else {
                        (-3.0, 3.0)
                    };
                    lo + (hi - lo) * ((s + 0.137 * k as f64) % 1.0)
                })
                .collect();
            if super::compute_ee_jacobian(model, &mut data, &q).is_err() {
                continue;
            }
            super::ee_jacobian(
                model,
                &data,
                super::ReferenceFrame::LocalWorldAligned,
                &mut j,
            )
            .expect("sized for the model");
            for (r, p) in peak.iter_mut().enumerate() {
                *p = p.max(j.row(r).amax());
            }
            scale = scale.max(j.amax());
        }
        let rows = peak.map(|p| p > 1e-9 * scale);
        let linear = rows[..3].iter().filter(|&&r| r).count();
        let dim = rows.iter().filter(|&&r| r).count();
        let rows = if dim > n && n <= linear {
            [rows[0], rows[1], rows[2], false, false, false]
        } else {
            rows
        };
        TaskSpace::from_rows(rows).unwrap_or(TaskSpace::FULL)
    }
}

impl fmt::Display for TaskSpace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = self.indices().map(|r| ROW_NAMES[r]).collect();
        f.write_str(&names.join(","))
    }
}

impl FromStr for TaskSpace {
    type Err = Error;

    /// A comma-separated list of rows: `x, y, z` (or `vx, vy, vz`) and `rx, ry, rz` (or
    /// `wx, wy, wz`); `all`, `position` and `orientation` name the usual sets.
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "all" | "full" => return Ok(Self::FULL),
            "position" => return Ok(Self::POSITION),
            "orientation" => return Ok(Self::ORIENTATION),
            _ => {}
        }
        let mut rows = [false; 6];
        for name in s.split(',') {
            let r = match name.trim().to_ascii_lowercase().as_str() {
                "x" | "vx" => 0,
                "y" | "vy" => 1,
                "z" | "vz" => 2,
                "rx" | "wx" => 3,
                "ry" | "wy" => 4,
                "rz" | "wz" => 5,
                other => {
                    return Err(Error::invalid(
                        "task space",
                        format!("unknown row '{other}' (expected x, y, z, rx, ry, rz)"),
                    ))
                }
            };
            rows[r] = true;
        }
        Self::from_rows(rows)
    }
}

/// Singular value decomposition of the task rows of a 6 × n Jacobian, in a workspace sized
/// once for n joints (see the module docs for the method). After [`TaskSvd::compute`], the
/// singular values are in descending order with their left (task-space) and right
/// (joint-space) vectors. Allocates nothing after [`TaskSvd::new`].
///
/// ```
/// use arkad::kinematics::{TaskSpace, TaskSvd};
/// use nalgebra::Matrix6xX;
///
/// let mut j = Matrix6xX::zeros(2);
/// j[(0, 0)] = 3.0;
/// j[(1, 1)] = 4.0;
/// let mut svd = TaskSvd::new(2);
/// svd.compute(&j, TaskSpace::POSITION).unwrap();
/// assert_eq!(svd.singular_values(), &[4.0, 3.0]);
/// assert_eq!(svd.rank(1e-9), 2);
/// ```
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct TaskSvd {
    task: TaskSpace,
    /// Task-row indices `0..m` of the task space.
    rows: [usize; 6],
    m: usize,
    /// `G·W = B`: column k is `σ_k` times the k-th right singular vector.
    b: DMatrix<f64>,
    /// The rotation `W`: column k (top m entries) is the k-th left singular vector.
    w: Matrix6<f64>,
    sigma: Vector6<f64>,
}

/// Sweeps of the Jacobi method before it stops; 6 columns converge in fewer than 10.
const MAX_SWEEPS: usize = 40;

impl TaskSvd {
    /// A workspace for Jacobians with `nq` columns.
    pub fn new(nq: usize) -> Self {
        Self {
            task: TaskSpace::FULL,
            rows: [0, 1, 2, 3, 4, 5],
            m: 0,
            b: DMatrix::zeros(nq, 6),
            w: Matrix6::identity(),
            sigma: Vector6::zeros(),
        }
    }

    /// Decomposes the rows `task` of `j` (6 × n, n as given to [`TaskSvd::new`]).
    pub fn compute(&mut self, j: &Matrix6xX<f64>, task: TaskSpace) -> Result<()> {
        let n = self.b.nrows();
        check_len("Jacobian columns", j.ncols(), n)?;
        self.task = task;
        self.m = 0;
        for r in task.indices() {
            self.rows[self.m] = r;
            for i in 0..n {
                self.b[(i, self.m)] = j[(r, i)];
            }
            self.m += 1;
        }
        let m = self.m;
        self.w = Matrix6::identity();
        for _ in 0..MAX_SWEEPS {
            let mut rotated = false;
            for p in 0..m {
                for q in p + 1..m {
                    rotated |= self.rotate(p, q);
                }
            }
            if !rotated {
                break;
            }
        }
        for k in 0..m {
            self.sigma[k] = self.b.column(k).norm();
        }
        // Selection sort, descending, moving the vectors with their values.
        for k in 0..m {
            let best = (k..m)
                .max_by(|&a, &c| self.sigma[a].total_cmp(&self.sigma[c]))
                .unwrap_or(k);
            if best != k {
                self.sigma.swap_rows(k, best);
                self.b.swap_columns(k, best);
                self.w.swap_columns(k, best);
            }
        }
        Ok(())
    }

    /// One Jacobi rotation making columns p and q of B orthogonal; false when they already are.
    fn rotate(&mut self, p: usize, q: usize) -> bool {
        let (bp, bq) = (self.b.column(p), self.b.column(q));
        let alpha = bp.norm_squared();
        let beta = bq.norm_squared();
        let gamma = bp.dot(&bq);
        if gamma == 0.0 || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() {
            return false;
        }
        let zeta = (beta - alpha) / (2.0 * gamma);
        let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
        let c = 1.0 / (1.0 + t * t).sqrt();
        let s = c * t;
        for i in 0..self.b.nrows() {
            let (x, y) = (self.b[(i, p)], self.b[(i, q)]);
            self.b[(i, p)] = c * x - s * y;
            self.b[(i, q)] = s * x + c * y;
        }
        for i in 0..self.m {
            let (x, y) = (self.w[(i, p)], self.w[(i, q)]);
            self.w[(i, p)] = c * x - s * y;
            self.w[(i, q)] = s * x + c * y;
        }
        true
    }

    /// The task space of the last decomposition.
    pub fn task(&self) -> TaskSpace {
        self.task
    }

    /// Number of task rows `m`.
    pub fn task_dim(&self) -> usize {
        self.m
    }

    /// Number of joints `n`.
    pub fn nq(&self) -> usize {
        self.b.nrows()
    }

    /// The `min(m, n)` singular values, descending.
    pub fn singular_values(&self) -> &[f64] {
        &self.sigma.as_slice()[..self.m.min(self.nq())]
    }

    /// The number of singular values above `rel_tol · σ_max`.
    pub fn rank(&self, rel_tol: f64) -> usize {
        let s = self.singular_values();
        let cut = rel_tol * s.first().copied().unwrap_or(0.0);
        s.iter().filter(|&&v| v > cut && v > 0.0).count()
    }

    /// The k-th left singular vector (an operational-space direction, unit) in the six
    /// Jacobian coordinates, zero in the rows outside the task; k < m (the vectors past
    /// `min(m, n)` span the directions no joint motion reaches).
    pub fn left_vector(&self, k: usize) -> Vector6<f64> {
        let mut u = Vector6::zeros();
        for i in 0..self.m {
            u[self.rows[i]] = self.w[(i, k)];
        }
        u
    }

    /// The k-th right singular vector (a joint-space direction, unit) into `out`; zero when
    /// `σ_k = 0`.
    pub fn right_vector(&self, k: usize, out: &mut DVector<f64>) {
        let s = self.sigma[k];
        out.copy_from(&self.b.column(k));
        if s > 0.0 {
            *out /= s;
        }
    }

    /// `σ_k` times the k-th right singular vector: the k-th column of `J_taskᵀ·U`.
    pub fn scaled_right_vector(&self, k: usize) -> nalgebra::DVectorView<'_, f64> {
        self.b.column(k)
    }

    /// The task-space coordinates `u_kᵀ·v` of a six-vector (only task rows enter).
    fn left_dot(&self, k: usize, v: &Vector6<f64>) -> f64 {
        (0..self.m).map(|i| self.w[(i, k)] * v[self.rows[i]]).sum()
    }

    /// `out = Σ_k f(σ_k)·(u_kᵀ·v)·b_k` over the first `count` singular triplets: the common
    /// shape of the pseudo-inverse (`f = 1/σ²`) and damped least-squares (`1/(σ² + λ²)`)
    /// solutions, `b_k = σ_k·ṽ_k`.
    pub(crate) fn combine(
        &self,
        v: &Vector6<f64>,
        count: usize,
        f: impl Fn(f64) -> f64,
        out: &mut DVector<f64>,
    ) {
        out.fill(0.0);
        for k in 0..count {
            let c = f(self.sigma[k]) * self.left_dot(k, v);
            out.axpy(c, &self.b.column(k), 1.0);
        }
    }

    /// The minimum-norm least-squares solution `J_task†·v` of `J_task·x = v` (v in the six
    /// Jacobian coordinates; its rows outside the task are ignored), with singular values at or
    /// below `rel_tol·σ_max` dropped.
    pub fn solve(&self, v: &Vector6<f64>, rel_tol: f64, out: &mut DVector<f64>) {
        self.combine(v, self.rank(rel_tol), |s| 1.0 / (s * s), out);
    }

    /// Removes from `x` its component in the row space of `J_task`: `x ← (I − J†J)·x`, the
    /// projection onto the null space (singular values at or below `rel_tol·σ_max` count as
    /// zero).
    pub fn project_onto_null_space(&self, x: &mut DVector<f64>, rel_tol: f64) {
        for k in 0..self.rank(rel_tol) {
            let b = self.b.column(k);
            let c = b.dot(x) / (self.sigma[k] * self.sigma[k]);
            x.axpy(-c, &b, 1.0);
        }
    }

    /// `(J_taskᵀ)†·τ`: the minimum-norm least-squares solution γ of `J_taskᵀ·γ = τ`, in the six
    /// Jacobian coordinates (zero outside the task rows).
    pub fn solve_transposed(&self, tau: &DVector<f64>, rel_tol: f64) -> Vector6<f64> {
        let mut g = Vector6::zeros();
        for k in 0..self.rank(rel_tol) {
            let c = self.b.column(k).dot(tau) / (self.sigma[k] * self.sigma[k]);
            g += self.left_vector(k) * c;
        }
        g
    }
}
