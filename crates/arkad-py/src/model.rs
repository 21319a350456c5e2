//! `arkad.Model`: an immutable robot model with one `Data` workspace for the single calls.

use std::collections::BTreeMap;
use std::ops::{Deref, DerefMut};
use std::path::Path;
use std::sync::{Mutex, MutexGuard, TryLockError};

use arkad::dynamics::{self, DynamicsOptions};
use arkad::kinematics::{
    self, compute_ee_jacobian, ee_analytic_jacobian, ee_jacobian, ee_jacobian_dot,
    forward_kinematics, update_frames, Orientation, ReferenceFrame, SingularitySettings, TaskSpace,
};
use arkad::model::robots;
use arkad::{Data, Model};
use nalgebra::Matrix6xX;
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::convert::{self, Arg};
use crate::ik::{self, IkBatch, IkResult, IkSolution};
use crate::{batch, OrPy};

/// A robot model (immutable) and the workspace of its single calls.
#[pyclass(name = "Model", module = "arkad", frozen)]
pub struct PyModel {
    pub(crate) model: Model,
    data: Mutex<Data>,
}

/// The workspace of one single call: the model's own, or a fresh one while another thread
/// holds that.
enum DataGuard<'a> {
    Shared(MutexGuard<'a, Data>),
    Own(Box<Data>),
}

impl Deref for DataGuard<'_> {
    type Target = Data;
    fn deref(&self) -> &Data {
        match self {
            Self::Shared(d) => d,
            Self::Own(d) => d,
        }
    }
}

impl DerefMut for DataGuard<'_> {
    fn deref_mut(&mut self) -> &mut Data {
        match self {
            Self::Shared(d) => d,
            Self::Own(d) => d,
        }
    }
}

/// The drive terms selected by `rigid`.
pub(crate) fn options(rigid: bool) -> DynamicsOptions {
    if rigid {
        DynamicsOptions::RIGID
    } else {
        DynamicsOptions::FULL
    }
}

/// Parses a Jacobian frame argument.
pub(crate) fn reference_frame(frame: &str) -> PyResult<ReferenceFrame> {
    // The default, as the signatures spell it, without the library's normalising parse (two
    // allocations, as much as the Jacobian's own output array).
    if frame == "aligned" {
        return Ok(ReferenceFrame::LocalWorldAligned);
    }
    frame
        .parse()
        .map_err(|e| PyValueError::new_err(format!("frame: {e}")))
}

/// Errors of the end-effector choice name the keyword `ee` (the library names the CLI's `--ee`).
fn ee_error(e: arkad::Error) -> PyErr {
    let err = crate::py_err(e);
    Python::attach(|py| {
        let mut text = err.value(py).to_string().replace("--ee", "ee");
        if !text.starts_with("invalid ee") {
            text = format!("ee: {text}");
        }
        if err.is_instance_of::<crate::ModelError>(py) {
            crate::ModelError::new_err(text)
        } else {
            PyValueError::new_err(text)
        }
    })
}

/// Errors of `Model.load` name its keywords, not the command line's flags (an unknown `ee`
/// frame, named by the library without a flag, gets `ee: ` as `from_urdf`'s does).
fn load_error(e: arkad::Error, ee: Option<&str>) -> PyErr {
    let err = crate::py_err(e);
    Python::attach(|py| {
        let mut text = err.value(py).to_string();
        if ee.is_some_and(|ee| text.contains(&format!("'{ee}'")) && !text.contains("--ee")) {
            text = format!("ee: {text}");
        }
        for (flag, keyword) in [
            ("--ee", "ee"),
            ("--group", "group"),
            ("--srdf", "srdf"),
            ("--xacro-arg", "xacro_args"),
        ] {
            text = text.replace(flag, keyword);
        }
        if err.is_instance_of::<crate::ModelError>(py) {
            crate::ModelError::new_err(text)
        } else {
            PyValueError::new_err(text)
        }
    })
}

impl PyModel {
    pub(crate) fn new(model: Model) -> Self {
        let data = Mutex::new(model.data());
        Self { model, data }
    }

    /// The workspace: the preallocated one, so that a single call allocates no `Data`; a fresh
    /// one when another thread is using it (never waiting for it, with or without the GIL). A
    /// panic in an earlier call cannot leave it unusable (every algorithm overwrites what it
    /// reads).
    fn data(&self) -> DataGuard<'_> {
        match self.data.try_lock() {
            Ok(d) => DataGuard::Shared(d),
            Err(TryLockError::Poisoned(p)) => DataGuard::Shared(p.into_inner()),
            Err(TryLockError::WouldBlock) => DataGuard::Own(Box::new(self.model.data())),
        }
    }

    /// An (nq,) argument.
    fn joint_vector<'a>(&self, arg: &'a Arg<'_>) -> PyResult<&'a [f64]> {
        arg.values(&[Some(self.model.nq())])
    }

    /// A per-joint limit, `inf` where the model has none.
    fn limit<'py>(
        &self,
        py: Python<'py>,
        f: impl Fn(&arkad::model::JointLimits) -> Option<f64>,
    ) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = (0..self.model.nq())
            .map(|k| f(&self.model.dof_joint(k).limits).unwrap_or(f64::INFINITY))
            .collect();
        PyArray1::from_vec(py, v)
    }
}

/// Reduces a loaded URDF model to the chain ending at `ee` (see `robots::chain`).
fn chain(full: Model, ee: Option<&str>) -> PyResult<PyModel> {
    let loaded = robots::chain(full, ee, None).map_err(ee_error)?;
    Ok(PyModel::new(loaded.model))
}

/// A TOML model keeps the end effector its file names unless `ee` picks another.
fn toml_chain(full: Model, ee: Option<&str>) -> PyResult<PyModel> {
    let own = full.frames()[full.ee_frame()].name.clone();
    let loaded = robots::chain(full, ee, Some(&own)).map_err(ee_error)?;
    Ok(PyModel::new(loaded.model))
}

#[pymethods]
impl PyModel {
    /// A built-in robot by name (`arkad robots` lists them), e.g. "panda", "puma560".
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        Ok(Self::new(robots::builtin(name).or_py()?))
    }

    /// A URDF file; `ee` picks the end-effector link (the model is the chain to it).
    #[staticmethod]
    #[pyo3(signature = (path, ee=None))]
    fn from_urdf(path: std::path::PathBuf, ee: Option<&str>) -> PyResult<Self> {
        chain(arkad::model::urdf::from_urdf_file(&path).or_py()?, ee)
    }

    /// A robot as the `arkad` command takes it (a built-in name, a `.urdf`, `.xacro` or
    /// `.toml` file), read as the command reads it (`robots::load_with`): the SRDF (`srdf`, or
    /// `srdf/NAME.srdf` beside the package's `urdf/` folder), the mesh files (`meshes`; what
    /// the collision checker needs) with package URIs resolved by `package_paths` (name →
    /// folder) before the environment, a planning `group`'s tip or `ee` as end effector.
    #[staticmethod]
    #[pyo3(signature = (robot, ee=None, *, group=None, srdf=None, package_paths=None, meshes=true, xacro_args=None))]
    #[allow(clippy::too_many_arguments)] // Python's keyword arguments, one per CLI flag.
    fn load(
        robot: std::path::PathBuf,
        ee: Option<String>,
        group: Option<String>,
        srdf: Option<std::path::PathBuf>,
        package_paths: Option<BTreeMap<String, std::path::PathBuf>>,
        meshes: bool,
        xacro_args: Option<BTreeMap<String, String>>,
    ) -> PyResult<Self> {
        let mut options = robots::LoadOptions::default();
        options.ee.clone_from(&ee);
        options.group = group;
        options.srdf = srdf;
        options.read_meshes = meshes;
        options.xacro_args = xacro_args.unwrap_or_default().into_iter().collect();
        let mut packages =
            arkad::model::PackageResolver::from_env().map_err(|e| load_error(e, None))?;
        for (name, dir) in package_paths.unwrap_or_default() {
            packages = packages.with_package(name, dir);
        }
        options.packages = packages;
        let robot = robot
            .to_str()
            .ok_or_else(|| PyValueError::new_err(format!("robot: {robot:?} is not UTF-8")))?;
        let loaded =
            robots::load_with(robot, &options).map_err(|e| load_error(e, ee.as_deref()))?;
        Ok(Self::new(loaded.model))
    }

    /// URDF text; `ee` as in `from_urdf`.
    #[staticmethod]
    #[pyo3(signature = (text, ee=None))]
    fn from_urdf_string(text: &str, ee: Option<&str>) -> PyResult<Self> {
        chain(
            arkad::model::urdf::from_urdf_str(text, "<string>").or_py()?,
            ee,
        )
    }

    /// An arkad TOML description file (DH or tree form).
    #[staticmethod]
    #[pyo3(signature = (path, ee=None))]
    fn from_toml(path: std::path::PathBuf, ee: Option<&str>) -> PyResult<Self> {
        toml_chain(
            arkad::model::toml::from_toml_file(Path::new(&path)).or_py()?,
            ee,
        )
    }

    /// An arkad TOML description as text (what `to_toml` writes).
    #[staticmethod]
    #[pyo3(signature = (text, ee=None))]
    fn from_toml_string(text: &str, ee: Option<&str>) -> PyResult<Self> {
        toml_chain(
            arkad::model::toml::from_toml_str(text, "<string>").or_py()?,
            ee,
        )
    }

    /// Number of joint coordinates.
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// The joints of q, root to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model
            .dof_names()
            .into_iter()
            .map(str::to_string)
            .collect()
    }

    /// The end-effector frame's name.
    #[getter]
    fn ee(&self) -> &str {
        &self.model.frames()[self.model.ee_frame()].name
    }

    /// Lower position limits, (nq,).
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.limit(py, |l| Some(l.lower))
    }

    /// Upper position limits, (nq,).
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.limit(py, |l| Some(l.upper))
    }

    /// Speed limits |q̇|, (nq,), inf where none.
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.limit(py, |l| l.velocity)
    }

    /// Effort limits |τ|, (nq,), inf where none.
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.limit(py, |l| l.effort)
    }

    /// Gravity in the world frame, (3,).
    #[getter]
    fn gravity_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.model.gravity().as_slice())
    }

    /// The middle of the limits (0 for unbounded joints), (nq,).
    fn neutral<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.model.neutral().as_slice())
    }

    /// The end-effector pose world_from_ee at q, (4, 4).
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = Arg::new(q, "q")?;
        let t =
            kinematics::ee_pose(&self.model, &mut self.data(), self.joint_vector(&q)?).or_py()?;
        Ok(convert::pose(py, &t))
    }

    /// The world pose of each joint's frame (those of `arkad eval`'s joint_poses), (k, 4, 4).
    fn joint_poses<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let q = Arg::new(q, "q")?;
        let mut data = self.data();
        forward_kinematics(&self.model, &mut data, self.joint_vector(&q)?).or_py()?;
        update_frames(&self.model, &mut data);
        let poses: Vec<_> = data.joint_poses(&self.model).collect();
        convert::poses(py, poses.into_iter())
    }

    /// The end-effector geometric Jacobian, (6, nq), linear rows first; frame "aligned"
    /// (origin, world axes), "local" (end-effector axes) or "world" (spatial).
    #[pyo3(signature = (q, frame="aligned"))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let reference = reference_frame(frame)?;
        let q = Arg::new(q, "q")?;
        let q = self.joint_vector(&q)?;
        let mut data = self.data();
        if reference == ReferenceFrame::LocalWorldAligned {
            let j = compute_ee_jacobian(&self.model, &mut data, q).or_py()?;
            return Ok(convert::jacobian(py, j));
        }
        forward_kinematics(&self.model, &mut data, q).or_py()?;
        let mut j = Matrix6xX::zeros(self.model.nq());
        ee_jacobian(&self.model, &data, reference, &mut j).or_py()?;
        Ok(convert::jacobian(py, &j))
    }

    /// The analytical Jacobian for an orientation representation ("zyz", "rpy", "rotvec",
    /// "extrinsic-xyz", … as `arkad jacobian --analytic`), (6, nq).
    fn analytic_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        representation: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let o: Orientation = representation
            .parse()
            .map_err(|e| PyValueError::new_err(format!("representation: {e}")))?;
        let q = Arg::new(q, "q")?;
        let mut data = self.data();
        forward_kinematics(&self.model, &mut data, self.joint_vector(&q)?).or_py()?;
        let mut j = Matrix6xX::zeros(self.model.nq());
        ee_analytic_jacobian(&self.model, &mut data, o, &mut j).or_py()?;
        Ok(convert::jacobian(py, &j))
    }

    /// The time derivative J̇(q, q̇) of `jacobian(q, frame)`, (6, nq).
    #[pyo3(signature = (q, qd, frame="aligned"))]
    fn jacobian_dot<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let reference = reference_frame(frame)?;
        let (q, qd) = (Arg::new(q, "q")?, Arg::new(qd, "qd")?);
        let (q, qd) = (self.joint_vector(&q)?, self.joint_vector(&qd)?);
        let mut data = self.data();
        forward_kinematics(&self.model, &mut data, q).or_py()?;
        let mut j = Matrix6xX::zeros(self.model.nq());
        let mut jd = Matrix6xX::zeros(self.model.nq());
        ee_jacobian_dot(&self.model, &mut data, reference, qd, &mut j, &mut jd).or_py()?;
        Ok(convert::jacobian(py, &jd))
    }

    /// Yoshikawa's measure: the product of the singular values of the full 6 × nq Jacobian
    /// (the `manipulability` of `arkad eval`).
    fn manipulability(&self, q: &Bound<'_, PyAny>) -> PyResult<f64> {
        let q = Arg::new(q, "q")?;
        kinematics::ee_manipulability(
            &self.model,
            &mut self.data(),
            self.joint_vector(&q)?,
            TaskSpace::FULL,
        )
        .or_py()
    }

    /// The singularity analysis: a dict with the fields of `arkad singularity --json`.
    fn singularity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = Arg::new(q, "q")?;
        let r = kinematics::analyze_singularity(
            &self.model,
            &mut self.data(),
            self.joint_vector(&q)?,
            &SingularitySettings::default(),
        )
        .or_py()?;
        let mut value = serde_json::to_value(&r)
            .map_err(|e| PyValueError::new_err(format!("singularity: {e}")))?;
        value["robot"] = self.model.name().into();
        convert::json_to_py(py, &value)
    }

    /// Inverse dynamics τ(q, q̇, q̈), (nq,); `rigid` leaves out motor inertia and friction.
    #[pyo3(signature = (q, qd, qdd, rigid=false))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd, qdd) = (
            Arg::new(q, "q")?,
            Arg::new(qd, "qd")?,
            Arg::new(qdd, "qdd")?,
        );
        let mut data = self.data();
        let tau = dynamics::rnea(
            &self.model,
            &mut data,
            self.joint_vector(&q)?,
            self.joint_vector(&qd)?,
            self.joint_vector(&qdd)?,
            &options(rigid),
        )
        .or_py()?;
        Ok(convert::vector(py, tau.as_slice()))
    }

    /// Forward dynamics q̈(q, q̇, τ) by ABA, (nq,); `rigid` as in `rnea`.
    #[pyo3(signature = (q, qd, tau, rigid=false))]
    fn aba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd, tau) = (
            Arg::new(q, "q")?,
            Arg::new(qd, "qd")?,
            Arg::new(tau, "tau")?,
        );
        let mut data = self.data();
        let qdd = dynamics::aba(
            &self.model,
            &mut data,
            self.joint_vector(&q)?,
            self.joint_vector(&qd)?,
            self.joint_vector(&tau)?,
            &options(rigid),
        )
        .or_py()?;
        Ok(convert::vector(py, qdd.as_slice()))
    }

    /// The joint-space inertia matrix M(q) by CRBA, (nq, nq); `rigid` leaves out G²·Jm.
    #[pyo3(signature = (q, rigid=false))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = Arg::new(q, "q")?;
        let mut data = self.data();
        let m = dynamics::crba(
            &self.model,
            &mut data,
            self.joint_vector(&q)?,
            &options(rigid),
        )
        .or_py()?;
        Ok(convert::matrix(py, m))
    }

    /// M(q)⁻¹, (nq, nq); `rigid` as in `mass_matrix`.
    #[pyo3(signature = (q, rigid=false))]
    fn minv<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = Arg::new(q, "q")?;
        let mut data = self.data();
        let m = dynamics::minv(
            &self.model,
            &mut data,
            self.joint_vector(&q)?,
            &options(rigid),
        )
        .or_py()?;
        Ok(convert::matrix(py, m))
    }

    /// The gravity torque g(q), (nq,).
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = Arg::new(q, "q")?;
        let mut data = self.data();
        let g = dynamics::gravity(&self.model, &mut data, self.joint_vector(&q)?).or_py()?;
        Ok(convert::vector(py, g.as_slice()))
    }

    /// The nonlinear effects h = C(q, q̇)·q̇ + g(q) (no friction), (nq,).
    fn nle<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd) = (Arg::new(q, "q")?, Arg::new(qd, "qd")?);
        let mut data = self.data();
        let h = dynamics::nonlinear_effects(
            &self.model,
            &mut data,
            self.joint_vector(&q)?,
            self.joint_vector(&qd)?,
        )
        .or_py()?;
        Ok(convert::vector(py, h.as_slice()))
    }

    /// The Coriolis matrix C(q, q̇) with Ṁ = C + Cᵀ, (nq, nq).
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (q, qd) = (Arg::new(q, "q")?, Arg::new(qd, "qd")?);
        let mut data = self.data();
        let c = dynamics::coriolis(
            &self.model,
            &mut data,
            self.joint_vector(&q)?,
            self.joint_vector(&qd)?,
        )
        .or_py()?;
        Ok(convert::matrix(py, c))
    }

    /// The analytic derivatives of RNEA: (∂τ/∂q, ∂τ/∂q̇, M), each (nq, nq).
    #[pyo3(signature = (q, qd, qdd, rigid=false))]
    fn rnea_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let (q, qd, qdd) = (
            Arg::new(q, "q")?,
            Arg::new(qd, "qd")?,
            Arg::new(qdd, "qdd")?,
        );
        let mut data = self.data();
        let d = dynamics::rnea_derivatives(
            &self.model,
            &mut data,
            self.joint_vector(&q)?,
            self.joint_vector(&qd)?,
            self.joint_vector(&qdd)?,
            &options(rigid),
        )
        .or_py()?;
        PyTuple::new(
            py,
            [
                convert::matrix(py, d.dtau_dq),
                convert::matrix(py, d.dtau_dqd),
                convert::matrix(py, d.dtau_dqdd),
            ],
        )
    }

    /// The analytic derivatives of ABA: (∂q̈/∂q, ∂q̈/∂q̇, M⁻¹), each (nq, nq).
    #[pyo3(signature = (q, qd, tau, rigid=false))]
    fn aba_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let (q, qd, tau) = (
            Arg::new(q, "q")?,
            Arg::new(qd, "qd")?,
            Arg::new(tau, "tau")?,
        );
        let mut data = self.data();
        let d = dynamics::aba_derivatives(
            &self.model,
            &mut data,
            self.joint_vector(&q)?,
            self.joint_vector(&qd)?,
            self.joint_vector(&tau)?,
            &options(rigid),
        )
        .or_py()?;
        PyTuple::new(
            py,
            [
                convert::matrix(py, d.dqdd_dq),
                convert::matrix(py, d.dqdd_dqd),
                convert::matrix(py, d.dqdd_dtau),
            ],
        )
    }

    /// Inverse kinematics of the (4, 4) target T from q0 (default: the middle of the limits);
    /// a solve that does not converge is a status of the result, not an exception.
    #[pyo3(signature = (T, q0=None, method="auto"))]
    #[allow(non_snake_case)]
    fn ik(
        &self,
        T: &Bound<'_, PyAny>,
        q0: Option<&Bound<'_, PyAny>>,
        method: &str,
    ) -> PyResult<IkResult> {
        ik::solve(&self.model, T, q0, method)
    }

    /// Every solution of T: all closed-form ones, or the distinct converged restarts.
    #[pyo3(signature = (T, q0=None, method="auto"))]
    #[allow(non_snake_case)]
    fn ik_all(
        &self,
        T: &Bound<'_, PyAny>,
        q0: Option<&Bound<'_, PyAny>>,
        method: &str,
    ) -> PyResult<Vec<IkSolution>> {
        ik::solve_all(&self.model, T, q0, method)
    }

    /// `fk` of every row of Q (N, nq): (N, 4, 4). Releases the GIL; all cores.
    #[allow(non_snake_case)]
    fn fk_batch<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        batch::fk(py, &self.model, Q)
    }

    /// `jacobian` of every row of Q (N, nq): (N, 6, nq).
    #[pyo3(signature = (Q, frame="aligned"))]
    #[allow(non_snake_case)]
    fn jacobian_batch<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        batch::jacobian(py, &self.model, Q, reference_frame(frame)?)
    }

    /// `rnea` of every row of Q, QD, QDD (each (N, nq)): (N, nq).
    #[pyo3(signature = (Q, QD, QDD, rigid=false))]
    #[allow(non_snake_case)]
    fn rnea_batch<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
        QD: &Bound<'py, PyAny>,
        QDD: &Bound<'py, PyAny>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        batch::rnea(py, &self.model, [Q, QD, QDD], options(rigid))
    }

    /// `aba` of every row of Q, QD, TAU (each (N, nq)): (N, nq).
    #[pyo3(signature = (Q, QD, TAU, rigid=false))]
    #[allow(non_snake_case)]
    fn aba_batch<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
        QD: &Bound<'py, PyAny>,
        TAU: &Bound<'py, PyAny>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        batch::aba(py, &self.model, [Q, QD, TAU], options(rigid))
    }

    /// `mass_matrix` of every row of Q (N, nq): (N, nq, nq).
    #[pyo3(signature = (Q, rigid=false))]
    #[allow(non_snake_case)]
    fn mass_matrix_batch<'py>(
        &self,
        py: Python<'py>,
        Q: &Bound<'py, PyAny>,
        rigid: bool,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        batch::mass_matrix(py, &self.model, Q, options(rigid))
    }

    /// `ik` of every target of Ts (N, 4, 4), from q0 ((nq,) for all or (N, nq)).
    #[pyo3(signature = (Ts, q0=None, method="auto"))]
    #[allow(non_snake_case)]
    fn ik_batch(
        &self,
        py: Python<'_>,
        Ts: &Bound<'_, PyAny>,
        q0: Option<&Bound<'_, PyAny>>,
        method: &str,
    ) -> PyResult<IkBatch> {
        ik::solve_batch(py, &self.model, Ts, q0, method)
    }

    /// The model as arkad TOML (`Model.from_toml_string` reads it back).
    fn to_toml(&self) -> String {
        arkad::model::toml::to_toml_string(&self.model)
    }

    /// The model as URDF (`Model.from_urdf_string` reads it back).
    fn to_urdf(&self) -> String {
        arkad::model::urdf::to_urdf_string(&self.model)
    }

    fn __repr__(&self) -> String {
        format!(
            "arkad.Model('{}', nq={}, ee='{}')",
            self.model.name(),
            self.model.nq(),
            self.ee()
        )
    }

    /// Pickling goes through the TOML description, which holds every parameter of the model.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let rebuild = py.get_type::<PyModel>().getattr("from_toml_string")?;
        Ok((rebuild, (self.to_toml(),)))
    }
}
