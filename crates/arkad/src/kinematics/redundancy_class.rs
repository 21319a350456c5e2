//! The redundancy class of a robot for a task: how many more joints it has than the task needs.
//!
//! Siciliano et al. 2009, §2.10 and §3.5: with `n` joints, an operational space of dimension `r`
//! (the rows of the end-effector Jacobian the structure can move, [`TaskSpace::from_structure`])
//! and a task that needs `m ≤ r` of them,
//!
//! | class | condition | example |
//! |---|---|---|
//! | deficient | `n < m` | a 5R arm asked for a full 6-D pose |
//! | non-redundant | `n = m` | a 6R arm placing a tool in 6-D |
//! | functionally redundant | `m < n ≤ r` | a 6R arm welding (5-D task: the spin about the torch is free) |
//! | kinematically redundant | `r < n < 2r` | a 7R arm in 3-D space |
//! | hyper-redundant | `n ≥ 2r` | snake and tentacle robots |
//!
//! Kinematic redundancy is intrinsic to the structure (it holds for every task); functional
//! redundancy exists only relative to a task. "Hyper-redundant" (Chirikjian & Burdick 1994,
//! "a very large degree of redundancy") has no sharp threshold in the literature; arkad takes
//! twice the operational-space dimension. The degree of redundancy is `n − m`: the dimension of
//! the null space of the task Jacobian at a regular configuration.

use std::fmt;

use super::TaskSpace;
use crate::error::{Error, Result};
use crate::model::Model;

/// The classes of the table in the module documentation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RedundancyClass {
    /// Fewer joints than the task needs (`n < m`).
    Deficient,
    /// As many joints as the task needs (`n = m`).
    NonRedundant,
    /// More joints than the task needs, but no more than the operational space (`m < n ≤ r`).
    FunctionallyRedundant,
    /// More joints than the operational space (`r < n < 2r`).
    KinematicallyRedundant,
    /// At least twice as many joints as the operational space (`n ≥ 2r`).
    HyperRedundant,
}

impl RedundancyClass {
    /// The name used by the CLI and JSON (`"kinematically-redundant"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Deficient => "deficient",
            Self::NonRedundant => "non-redundant",
            Self::FunctionallyRedundant => "functionally-redundant",
            Self::KinematicallyRedundant => "kinematically-redundant",
            Self::HyperRedundant => "hyper-redundant",
        }
    }
}

impl fmt::Display for RedundancyClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A robot's redundancy for a task.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Redundancy {
    /// Number of joints `n`.
    pub joints: usize,
    /// The structure's operational space (its dimension is `r`).
    pub task_space: TaskSpace,
    /// The task's degrees of freedom `m`.
    pub task_dof: usize,
    /// The class.
    pub class: RedundancyClass,
    /// `n − m` (negative when deficient).
    pub degree: isize,
}

/// Classifies `model` for a task of `task_dof` degrees of freedom (the whole operational space
/// when `None`). Errors when `task_dof` is 0 or exceeds the operational-space dimension `r`
/// (such a task cannot be posed in the space the structure moves in).
///
/// ```
/// use arkad::kinematics::{redundancy_class, RedundancyClass};
/// use arkad::model::robots::builtin;
///
/// let panda = builtin("panda").unwrap();
/// assert_eq!(redundancy_class(&panda, None).unwrap().class, RedundancyClass::KinematicallyRedundant);
/// let ur5 = builtin("ur5").unwrap();
/// let welding = redundancy_class(&ur5, Some(5)).unwrap();
/// assert_eq!(welding.class, RedundancyClass::FunctionallyRedundant);
/// assert_eq!(welding.degree, 1);
/// ```
pub fn redundancy_class(model: &Model, task_dof: Option<usize>) -> Result<Redundancy> {
    let task_space = TaskSpace::from_structure(model);
    redundancy_in(model.nq(), task_space, task_dof)
}

/// [`redundancy_class`] for `n` joints in a given operational space.
pub fn redundancy_in(
    n: usize,
    task_space: TaskSpace,
    task_dof: Option<usize>,
) -> Result<Redundancy> {
    let r = task_space.dim();
    let m = task_dof.unwrap_or(r);
    if m == 0 || m > r {
        return Err(Error::invalid(
            "task DOF",
            format!(
                "{m} (must be between 1 and the operational-space dimension {r}: {task_space})"
            ),
        ));
    }
    let class = if n < m {
        RedundancyClass::Deficient
    } else if n == m {
        RedundancyClass::NonRedundant
    } else if n <= r {
        RedundancyClass::FunctionallyRedundant
    } else if n < 2 * r {
        RedundancyClass::KinematicallyRedundant
    } else {
        RedundancyClass::HyperRedundant
    };
    Ok(Redundancy {
        joints: n,
        task_space,
        task_dof: m,
        class,
        degree: n as isize - m as isize,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_class_of_the_table() {
        let full = TaskSpace::FULL;
        let c = |n, m| redundancy_in(n, full, m).unwrap().class;
        assert_eq!(c(5, None), RedundancyClass::Deficient);
        assert_eq!(c(6, None), RedundancyClass::NonRedundant);
        assert_eq!(c(6, Some(5)), RedundancyClass::FunctionallyRedundant);
        assert_eq!(c(7, None), RedundancyClass::KinematicallyRedundant);
        assert_eq!(c(7, Some(3)), RedundancyClass::KinematicallyRedundant);
        assert_eq!(c(11, None), RedundancyClass::KinematicallyRedundant);
        assert_eq!(c(12, None), RedundancyClass::HyperRedundant);
        assert_eq!(redundancy_in(5, full, None).unwrap().degree, -1);
        let planar: TaskSpace = "x,y,rz".parse().unwrap();
        assert_eq!(
            redundancy_in(3, planar, None).unwrap().class,
            RedundancyClass::NonRedundant
        );
        assert_eq!(
            redundancy_in(3, planar, Some(2)).unwrap().class,
            RedundancyClass::FunctionallyRedundant
        );
        assert_eq!(
            redundancy_in(4, planar, None).unwrap().class,
            RedundancyClass::KinematicallyRedundant
        );
    }

    #[test]
    fn impossible_tasks_are_errors() {
        assert!(redundancy_in(6, TaskSpace::FULL, Some(0)).is_err());
        assert!(redundancy_in(6, TaskSpace::FULL, Some(7)).is_err());
        assert!(redundancy_in(3, TaskSpace::POSITION, Some(4)).is_err());
    }
}
