//! Mobility of a mechanism: the Grübler-Kutzbach count and the rank of the loop constraints.
//!
//! **Grübler-Kutzbach** (Tsai 1999, *Robot Analysis*, eq. 1.3): with `λ` the dimension of the
//! motion space (6 spatial, 3 planar), `n` bodies including the fixed one, `j` joints of
//! `fᵢ` freedoms and `f_p` idle freedoms,
//!
//! ```text
//! M = λ·(n − j − 1) + Σ fᵢ − f_p
//! ```
//!
//! It counts equations, not their independence, so it fails for overconstrained mechanisms,
//! whose loop equations are dependent for geometric reasons (the parallel axes of a delta's
//! parallelograms, Bennett's linkage).
//!
//! **Rank of the constraint Jacobian** (Gogu 2005, "Mobility of mechanisms: a critical review",
//! *Mech. Mach. Theory* 40(9)): choose a spanning tree of the body graph; each of the
//! `L = j − n + 1` joints off the tree closes a loop, whose twists must sum to zero:
//! `K·q̇ = 0`, with `K` of size `6L × Σfᵢ`. The joint motions the loops allow form the null
//! space of `K`. Some of them move nothing but a link spinning about the line through its two
//! ball joints (the idle freedom of an S-S or S-P-S leg); the mobility is the dimension of the
//! motions that remain once those spins are projected out of every body's twist:
//! `M = rank(T·N)`, with `N` a basis of `null K` and `T` the map from joint rates to body
//! twists, each idle link's block projected orthogonally to its spin screw. The result holds at
//! the analysed configuration: at a singular one the rank can differ (that is what a
//! singularity is), so the builders use a generic configuration.
//!
//! Both are reported: the rank is the mobility; the count shows whether the mechanism is
//! overconstrained (count below the rank) or has redundant constraints.

use nalgebra::{DMatrix, Matrix6, Vector3, Vector6};

use super::{Mechanism, MechanismJointKind};
use crate::error::Result;

/// Singular values at or below `RANK_TOLERANCE · σ_max` count as zero. The twists are scaled by
/// the mechanism's size, so the entries are of order one; a generic configuration gives
/// singular values of order 0.01–1, and dependent equations round-off of order 1e-15.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// The mobility analysis of a [`Mechanism`] (see the module docs).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Mobility {
    /// The mobility `M = rank(T·N)`: the degrees of freedom at the analysed configuration,
    /// idle freedoms excluded.
    pub dof: usize,
    /// Bodies `n`, the fixed one included.
    pub bodies: usize,
    /// Joints `j`.
    pub joints: usize,
    /// Total joint freedoms `Σ fᵢ`.
    pub freedoms: usize,
    /// Independent loops `L = j − n + 1`.
    pub loops: usize,
    /// The motion-space dimension `λ` of the Grübler-Kutzbach count: 3 when every joint is
    /// revolute about one direction or prismatic across it (a planar mechanism), else 6.
    pub motion_space: usize,
    /// The Grübler-Kutzbach count `λ·(n − j − 1) + Σ fᵢ`, before idle freedoms.
    pub gruebler_count: isize,
    /// The idle freedoms found: one per link chain between two ball joints, plus one per
    /// revolute or cylindrical joint along that chain's line.
    pub idle_freedoms: usize,
    /// The rank of the loop-constraint Jacobian `K`.
    pub constraint_rank: usize,
    /// The dimension of `null K`: joint motions the loops allow, idle ones included.
    pub null_space: usize,
}

impl Mobility {
    /// The Grübler-Kutzbach mobility `λ·(n − j − 1) + Σ fᵢ − f_p`.
    pub fn gruebler(&self) -> isize {
        self.gruebler_count - self.idle_freedoms as isize
    }

    /// Whether the count disagrees with the rank: the mechanism is overconstrained (its loop
    /// equations are dependent) when the count is lower.
    pub fn count_fails(&self) -> bool {
        self.gruebler() != self.dof as isize
    }
}

/// A chain of links between two ball joints that can spin about the line through them.
struct IdleChain {
    bodies: Vec<usize>,
    /// The spin's unit twist, in the scaled coordinates of the analysis.
    screw: Vector6<f64>,
    freedoms: usize,
}

/// Analyses the mobility of `mechanism` at its configuration (see the module docs).
///
/// ```
/// use arkad::mechanism::{four_bar, mobility};
///
/// let m = mobility(&four_bar()).unwrap();
/// assert_eq!(m.dof, 1);
/// assert_eq!((m.motion_space, m.gruebler()), (3, 1));
/// ```
pub fn mobility(mechanism: &Mechanism) -> Result<Mobility> {
    let joints = mechanism.joints();
    let nb = mechanism.bodies().len();
    let scale = joints
        .iter()
        .map(|j| j.point.norm())
        .fold(0.0, f64::max)
        .max(1e-6);
    let mut offsets = Vec::with_capacity(joints.len());
    let mut freedoms = 0;
    for j in joints {
        offsets.push(freedoms);
        freedoms += j.kind.freedoms();
    }
    // Joint screws with the linear part divided by the size: a mechanism and its scaled copy
    // give the same matrices.
    let screws: Vec<Vec<Vector6<f64>>> = joints
        .iter()
        .map(|j| {
            j.screws()
                .into_iter()
                .map(|s| {
                    let mut s = s;
                    s.fixed_rows_mut::<3>(0).unscale_mut(scale);
                    s
                })
                .collect()
        })
        .collect();

    // Body twists from joint rates along the spanning tree: T_b = T_parent ± S_joint.
    let (via, order) = mechanism.spanning_tree();
    let mut t = DMatrix::<f64>::zeros(6 * nb, freedoms);
    for &b in order.iter().skip(1) {
        let k = via[b].expect("every body but the fixed one is reached through a joint");
        let j = &joints[k];
        let (parent, sign) = if j.bodies[1] == b {
            (j.bodies[0], 1.0)
        } else {
            (j.bodies[1], -1.0)
        };
        let from_parent = t.rows(6 * parent, 6).clone_owned();
        t.rows_mut(6 * b, 6).copy_from(&from_parent);
        for (c, s) in screws[k].iter().enumerate() {
            let mut col = t.view_mut((6 * b, offsets[k] + c), (6, 1));
            col += s * sign;
        }
    }
    // One loop per joint off the tree: T_b − T_a − S_joint = 0.
    let closing: Vec<usize> = (0..joints.len())
        .filter(|k| !via.contains(&Some(*k)))
        .collect();
    let loops = closing.len();
    let mut constraints = DMatrix::<f64>::zeros((6 * loops).max(freedoms), freedoms);
    for (l, &k) in closing.iter().enumerate() {
        let [a, b] = joints[k].bodies;
        let mut rows = t.rows(6 * b, 6) - t.rows(6 * a, 6);
        for (c, s) in screws[k].iter().enumerate() {
            let mut col = rows.column_mut(offsets[k] + c);
            col -= s;
        }
        constraints.rows_mut(6 * l, 6).copy_from(&rows);
    }
    let (constraint_rank, null_basis) = rank_and_null_space(constraints);

    let chains = idle_chains(mechanism, scale);
    for chain in &chains {
        let projector = Matrix6::identity() - chain.screw * chain.screw.transpose();
        for &b in &chain.bodies {
            let block = projector * t.rows(6 * b, 6);
            t.rows_mut(6 * b, 6).copy_from(&block);
        }
    }
    let dof = if null_basis.ncols() == 0 {
        0
    } else {
        rank(&(t.rows(6, 6 * (nb - 1)) * &null_basis))
    };
    let motion_space = if is_planar(mechanism) { 3 } else { 6 };
    let gruebler_count =
        motion_space as isize * (nb as isize - joints.len() as isize - 1) + freedoms as isize;
    Ok(Mobility {
        dof,
        bodies: nb,
        joints: joints.len(),
        freedoms,
        loops,
        motion_space,
        gruebler_count,
        idle_freedoms: chains.iter().map(|c| c.freedoms).sum(),
        constraint_rank,
        null_space: null_basis.ncols(),
    })
}

/// The rank of `a` (at least as many rows as columns) and a basis of its null space.
fn rank_and_null_space(a: DMatrix<f64>) -> (usize, DMatrix<f64>) {
    let n = a.ncols();
    if n == 0 {
        return (0, DMatrix::zeros(0, 0));
    }
    let svd = a.svd(false, true);
    let v_t = svd.v_t.expect("requested");
    let top = svd.singular_values.max();
    let zero: Vec<usize> = (0..n)
        .filter(|&k| svd.singular_values[k] <= RANK_TOLERANCE * top.max(1e-300))
        .collect();
    let mut basis = DMatrix::zeros(n, zero.len());
    for (c, &k) in zero.iter().enumerate() {
        basis.set_column(c, &v_t.row(k).transpose());
    }
    (n - zero.len(), basis)
}

fn rank(a: &DMatrix<f64>) -> usize {
    if a.is_empty() {
        return 0;
    }
    let s = a.clone().svd(false, false).singular_values;
    let top = s.max();
    if top == 0.0 {
        return 0;
    }
    s.iter().filter(|&&v| v > RANK_TOLERANCE * top).count()
}

/// Planar: every joint revolute about one direction `n`, or prismatic (or fixed) across it.
fn is_planar(mechanism: &Mechanism) -> bool {
    let joints = mechanism.joints();
    let Some(normal) = joints
        .iter()
        .find(|j| j.kind == MechanismJointKind::Revolute)
        .map(|j| j.axes[0])
    else {
        return false;
    };
    joints.iter().all(|j| match j.kind {
        MechanismJointKind::Revolute => j.axes[0].cross(&normal).norm() < 1e-9,
        MechanismJointKind::Prismatic => j.axes[0].dot(&normal).abs() < 1e-9,
        MechanismJointKind::Fixed => true,
        _ => false,
    })
}

/// Chains of bodies, each with exactly two joints, that run from one ball joint to another,
/// with only joints along the line between the balls in between: they can spin about it.
fn idle_chains(mechanism: &Mechanism, scale: f64) -> Vec<IdleChain> {
    let joints = mechanism.joints();
    let nb = mechanism.bodies().len();
    let incident = |b: usize| -> Vec<usize> {
        (0..joints.len())
            .filter(|&k| joints[k].bodies.contains(&b))
            .collect()
    };
    let binary: Vec<bool> = (0..nb).map(|b| b != 0 && incident(b).len() == 2).collect();
    let mut seen = vec![false; nb];
    let mut chains = Vec::new();
    for start in 0..nb {
        if !binary[start] || seen[start] {
            continue;
        }
        let mut bodies = vec![start];
        seen[start] = true;
        let mut i = 0;
        while i < bodies.len() {
            for k in incident(bodies[i]) {
                for &o in &joints[k].bodies {
                    if binary[o] && !seen[o] {
                        seen[o] = true;
                        bodies.push(o);
                    }
                }
            }
            i += 1;
        }
        let inside = |b: usize| bodies.contains(&b);
        let (ends, interior): (Vec<usize>, Vec<usize>) = (0..joints.len())
            .filter(|&k| joints[k].bodies.iter().any(|&b| inside(b)))
            .partition(|&k| !joints[k].bodies.iter().all(|&b| inside(b)));
        if ends.len() != 2
            || ends
                .iter()
                .any(|&k| joints[k].kind != MechanismJointKind::Spherical)
        {
            continue;
        }
        let (p1, p2) = (joints[ends[0]].point, joints[ends[1]].point);
        let line = p2 - p1;
        if line.norm() < 1e-9 * scale {
            continue;
        }
        let u = line.normalize();
        let on_line = |p: &Vector3<f64>, a: &Vector3<f64>| {
            a.cross(&u).norm() < 1e-9 && (p - p1).cross(&u).norm() < 1e-9 * scale
        };
        let mut spins = 1;
        let along = interior.iter().all(|&k| {
            let j = &joints[k];
            match j.kind {
                MechanismJointKind::Fixed => true,
                MechanismJointKind::Prismatic => j.axes[0].cross(&u).norm() < 1e-9,
                MechanismJointKind::Revolute | MechanismJointKind::Cylindrical => {
                    spins += 1;
                    on_line(&j.point, &j.axes[0])
                }
                _ => false,
            }
        });
        if !along {
            continue;
        }
        let v = p1.cross(&u) / scale;
        let screw = Vector6::new(v.x, v.y, v.z, u.x, u.y, u.z).normalize();
        chains.push(IdleChain {
            bodies,
            screw,
            freedoms: spins,
        });
    }
    chains
}
