//! Parallel robots: `arkad.Stewart` (Stewart-Gough platforms) and `arkad.Delta`. Results are
//! dicts with the fields of `arkad parallel … --json`; a pose out of reach or a solve that
//! does not converge is a field of the result, never an exception.

use arkad::parallel::{
    delta_fk, delta_ik, pose_from_xyz_rpy, robots, stewart_fk_all, stewart_fk_newton, stewart_ik,
    AllSolutionsSettings, DeltaFkStatus, DeltaIkStatus, DeltaRobot, NewtonFkSettings,
    NewtonFkStatus, StewartPlatform,
};
use arkad::spatial::Transform;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{self, Arg};
use crate::OrPy;

/// A platform pose: a (4, 4) matrix or (6,) x, y, z, roll, pitch, yaw.
fn pose(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Transform> {
    let a = Arg::new(obj, name)?;
    if a.shape() == [6] {
        let v = a.values(&[Some(6)])?;
        return Ok(pose_from_xyz_rpy([v[0], v[1], v[2], v[3], v[4], v[5]]));
    }
    convert::transform_from_rows(a.values(&[Some(4), Some(4)])?, name)
}

/// A fixed-size vector argument.
fn fixed<const N: usize>(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<[f64; N]> {
    let a = Arg::new(obj, name)?;
    let v = a.values(&[Some(N)])?;
    Ok(std::array::from_fn(|i| v[i]))
}

/// A Stewart-Gough platform.
#[pyclass(name = "Stewart", module = "arkad", frozen)]
pub struct Stewart {
    platform: StewartPlatform,
}

#[pymethods]
impl Stewart {
    /// A built-in platform ("stewart-6-6", "stewart-6-3") or a platform TOML file.
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        Ok(Self {
            platform: robots::stewart(name).or_py()?,
        })
    }

    /// The home pose, (4, 4).
    fn home<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        convert::pose(py, self.platform.home()).into_any()
    }

    /// Inverse kinematics of a pose ((4, 4) or (6,) x, y, z, roll, pitch, yaw): "lengths" (6,),
    /// "legs" (6, 3), "within_limits".
    fn ik<'py>(&self, py: Python<'py>, pose: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let p = self::pose(pose, "pose")?;
        let ik = stewart_ik(&self.platform, &p).or_py()?;
        let d = PyDict::new(py);
        d.set_item("lengths", convert::vector(py, &ik.lengths))?;
        let legs: Vec<f64> = ik.legs.iter().flat_map(|l| l.iter().copied()).collect();
        d.set_item("legs", convert::array2(py, legs, (6, 3))?)?;
        d.set_item("within_limits", ik.within_limits())?;
        Ok(d)
    }

    /// Direct kinematics by Newton's method from `guess` (default: home): "pose" (4, 4),
    /// "iterations", "residual" (m), "status" ("converged", "not_converged", "singular"),
    /// "within_limits".
    #[pyo3(signature = (lengths, guess=None))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        lengths: &Bound<'py, PyAny>,
        guess: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let lengths = fixed::<6>(lengths, "lengths")?;
        let guess = match guess {
            Some(g) => pose(g, "guess")?,
            None => *self.platform.home(),
        };
        let fk = stewart_fk_newton(
            &self.platform,
            &lengths,
            &guess,
            &NewtonFkSettings::default(),
        )
        .or_py()?;
        let d = PyDict::new(py);
        d.set_item("pose", convert::pose(py, &fk.pose))?;
        d.set_item("iterations", fk.iterations)?;
        d.set_item("residual", fk.residual)?;
        let status = match fk.status {
            NewtonFkStatus::Converged => "converged",
            NewtonFkStatus::NotConverged => "not_converged",
            NewtonFkStatus::Singular => "singular",
        };
        d.set_item("status", status)?;
        d.set_item("within_limits", fk.violation.is_none())?;
        Ok(d)
    }

    /// Every assembly for the leg lengths: "poses" (k, 4, 4), "within_limits" (k,),
    /// "complex_solutions".
    fn fk_all<'py>(
        &self,
        py: Python<'py>,
        lengths: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let lengths = fixed::<6>(lengths, "lengths")?;
        let all =
            stewart_fk_all(&self.platform, &lengths, &AllSolutionsSettings::default()).or_py()?;
        let d = PyDict::new(py);
        d.set_item(
            "poses",
            convert::poses(py, all.assemblies.iter().map(|a| &a.pose))?,
        )?;
        let within: Vec<bool> = all.assemblies.iter().map(|a| a.within_limits).collect();
        d.set_item("within_limits", within)?;
        d.set_item("complex_solutions", all.complex_solutions)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("arkad.Stewart('{}')", self.platform.name())
    }
}

/// A delta robot.
#[pyclass(name = "Delta", module = "arkad", frozen)]
pub struct Delta {
    robot: DeltaRobot,
}

#[pymethods]
impl Delta {
    /// The built-in "delta" or a delta TOML file.
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        Ok(Self {
            robot: robots::delta(name).or_py()?,
        })
    }

    /// Actuator angles for a platform position (3,): "angles" (3,), "status" ("reachable",
    /// "out_of_limits", "unreachable", "mirror_assembly": the angles assemble the platform
    /// elsewhere), "reachable".
    fn ik<'py>(&self, py: Python<'py>, p: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let p = fixed::<3>(p, "p")?;
        let ik = delta_ik(&self.robot, &Vector3::from(p)).or_py()?;
        let d = PyDict::new(py);
        d.set_item("angles", convert::vector(py, &ik.angles))?;
        let status = match ik.status {
            DeltaIkStatus::Reachable => "reachable",
            DeltaIkStatus::OutOfLimits { .. } => "out_of_limits",
            DeltaIkStatus::Unreachable { .. } => "unreachable",
            DeltaIkStatus::MirrorAssembly { .. } => "mirror_assembly",
        };
        d.set_item("status", status)?;
        d.set_item("reachable", ik.reachable())?;
        Ok(d)
    }

    /// The platform position for actuator angles (3,): "position" (3,), "conditioning",
    /// "status" ("assembled", "out_of_limits", "unreachable", "singular", "check_failed": the
    /// inverse kinematics does not reproduce the angles at the computed position), "assembled".
    fn fk<'py>(&self, py: Python<'py>, angles: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let angles = fixed::<3>(angles, "angles")?;
        let fk = delta_fk(&self.robot, &angles).or_py()?;
        let d = PyDict::new(py);
        d.set_item("position", convert::vector(py, fk.position.as_slice()))?;
        d.set_item("conditioning", fk.conditioning)?;
        let status = match fk.status {
            DeltaFkStatus::Assembled => "assembled",
            DeltaFkStatus::OutOfLimits { .. } => "out_of_limits",
            DeltaFkStatus::Unreachable => "unreachable",
            DeltaFkStatus::Singular => "singular",
            DeltaFkStatus::CheckFailed { .. } => "check_failed",
        };
        d.set_item("status", status)?;
        d.set_item("assembled", fk.assembled())?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("arkad.Delta('{}')", self.robot.name())
    }
}

/// Adds the parallel-robot classes to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Stewart>()?;
    m.add_class::<Delta>()?;
    Ok(())
}
