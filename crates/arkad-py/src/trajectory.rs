//! Trajectories: the time-optimal jerk-limited generator (`otg`), the synchronised timing laws
//! of `arkad traj` (`double_s`, `trapezoid`, `poly`) and cubic splines (`spline`), all
//! returned as one `Trajectory` type.

use arkad::trajectory::otg::{
    ControlInterface, KinematicState, Otg, OtgInput, OtgStatus, OtgTrajectory, Synchronization,
};
use arkad::trajectory::{
    synchronise, CubicSpline, EndConditions, JointLaws, LawKind, Limits, Move, Point, Reversal,
    SyncOptions,
};
use numpy::PyArray1;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::convert::{self, Arg};
use crate::OrPy;

/// The trajectories a `Trajectory` can hold.
enum Law {
    Otg(OtgTrajectory),
    Laws(JointLaws<arkad::trajectory::JointLaw>),
    Spline(JointLaws<CubicSpline>),
}

impl Law {
    fn get(&self) -> &dyn arkad::trajectory::Trajectory {
        match self {
            Law::Otg(t) => t,
            Law::Laws(t) => t,
            Law::Spline(t) => t,
        }
    }
}

/// A multi-joint trajectory: `duration`, `dofs`, `at_time(t)`, `sample(dt)`.
#[pyclass(module = "arkad", frozen)]
pub struct Trajectory {
    law: Law,
}

impl Trajectory {
    fn points(&self, t: f64) -> Vec<Point> {
        let traj = self.law.get();
        let mut out = vec![Point::default(); traj.dofs()];
        traj.eval_into(t, &mut out);
        out
    }
}

#[pymethods]
impl Trajectory {
    /// Duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.law.get().duration()
    }

    /// Number of joints.
    #[getter]
    fn dofs(&self) -> usize {
        self.law.get().dofs()
    }

    /// Position, velocity and acceleration of every joint at time t: three (n,) arrays.
    fn at_time<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyTuple>> {
        if !t.is_finite() {
            return Err(PyValueError::new_err(format!("t: non-finite value {t}")));
        }
        let p = self.points(t);
        let col = |f: fn(&Point) -> f64| PyArray1::from_iter(py, p.iter().map(f));
        PyTuple::new(py, [col(|p| p.q), col(|p| p.qd), col(|p| p.qdd)])
    }

    /// Jerk of every joint at time t, (n,).
    fn jerk_at_time<'py>(&self, py: Python<'py>, t: f64) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.points(t).iter().map(|p| p.qddd))
    }

    /// Samples every dt seconds, end included: a dict of "t" (m,) and "q", "qd", "qdd",
    /// "qddd" (m, n), the samples of `arkad traj --json`.
    fn sample<'py>(&self, py: Python<'py>, dt: f64) -> PyResult<Bound<'py, PyDict>> {
        use arkad::trajectory::sample;
        let s = match &self.law {
            Law::Otg(t) => sample(t, dt),
            Law::Laws(t) => sample(t, dt),
            Law::Spline(t) => sample(t, dt),
        }
        .or_py()?;
        let (m, n) = (s.t.len(), self.dofs());
        let d = PyDict::new(py);
        d.set_item("t", convert::vector(py, &s.t))?;
        let fields: [(&str, Component); 4] = [
            ("q", |p| p.q),
            ("qd", |p| p.qd),
            ("qdd", |p| p.qdd),
            ("qddd", |p| p.qddd),
        ];
        for (name, f) in fields {
            let v: Vec<f64> = s.points.iter().flat_map(|r| r.iter().map(f)).collect();
            d.set_item(name, convert::array2(py, v, (m, n))?)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "arkad.Trajectory(dofs={}, duration={})",
            self.dofs(),
            self.duration()
        )
    }
}

/// One component of a sampled point.
type Component = fn(&Point) -> f64;

/// An (n,) argument, or a scalar for every joint; `default` when absent.
fn per_joint(
    obj: Option<&Bound<'_, PyAny>>,
    name: &'static str,
    n: usize,
    default: f64,
) -> PyResult<Vec<f64>> {
    let Some(obj) = obj else {
        return Ok(vec![default; n]);
    };
    if let Ok(x) = obj.extract::<f64>() {
        if !x.is_finite() {
            return Err(PyValueError::new_err(format!(
                "{name}: non-finite value {x}"
            )));
        }
        return Ok(vec![x; n]);
    }
    Ok(Arg::new(obj, name)?.values(&[Some(n)])?.to_vec())
}

/// An (n,) argument of any length; its n.
fn joints(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<f64>> {
    let a = Arg::new(obj, name)?;
    Ok(a.values(&[None])?.to_vec())
}

/// Time-optimal jerk-limited motion from the current to the target state (the Ruckig
/// problem); velocities and accelerations default to 0, limits may be scalars.
/// `synchronization` is "time" (default), "phase" or "none"; `control_interface` is
/// "position" (default) or "velocity" (then `target_position` may be left out); `enabled`
/// lists the joints planned (default all).
#[pyfunction]
#[pyo3(signature = (*, current_position, max_velocity, max_acceleration, max_jerk,
    target_position=None, current_velocity=None, current_acceleration=None,
    target_velocity=None, target_acceleration=None, minimum_duration=None,
    synchronization="time", control_interface="position", enabled=None))]
#[allow(clippy::too_many_arguments)]
fn otg(
    current_position: &Bound<'_, PyAny>,
    max_velocity: &Bound<'_, PyAny>,
    max_acceleration: &Bound<'_, PyAny>,
    max_jerk: &Bound<'_, PyAny>,
    target_position: Option<&Bound<'_, PyAny>>,
    current_velocity: Option<&Bound<'_, PyAny>>,
    current_acceleration: Option<&Bound<'_, PyAny>>,
    target_velocity: Option<&Bound<'_, PyAny>>,
    target_acceleration: Option<&Bound<'_, PyAny>>,
    minimum_duration: Option<f64>,
    synchronization: &str,
    control_interface: &str,
    enabled: Option<Vec<bool>>,
) -> PyResult<Trajectory> {
    let synchronization = match synchronization {
        "time" => Synchronization::Time,
        "phase" => Synchronization::Phase,
        "none" => Synchronization::None,
        other => {
            return Err(PyValueError::new_err(format!(
                "synchronization: '{other}' (expected \"time\", \"phase\" or \"none\")"
            )))
        }
    };
    let control_interface = match control_interface {
        "position" => ControlInterface::Position,
        "velocity" => ControlInterface::Velocity,
        other => {
            return Err(PyValueError::new_err(format!(
                "control_interface: '{other}' (expected \"position\" or \"velocity\")"
            )))
        }
    };
    let p0 = joints(current_position, "current_position")?;
    let n = p0.len();
    let target_position = match target_position {
        Some(t) => per_joint(Some(t), "target_position", n, 0.0)?,
        // The velocity interface ignores the target position.
        None if control_interface == ControlInterface::Velocity => p0.clone(),
        None => {
            return Err(PyValueError::new_err(
                "target_position: required with control_interface=\"position\"",
            ))
        }
    };
    let input = OtgInput {
        current: KinematicState {
            velocity: per_joint(current_velocity, "current_velocity", n, 0.0)?,
            acceleration: per_joint(current_acceleration, "current_acceleration", n, 0.0)?,
            position: p0,
        },
        target: KinematicState {
            position: target_position,
            velocity: per_joint(target_velocity, "target_velocity", n, 0.0)?,
            acceleration: per_joint(target_acceleration, "target_acceleration", n, 0.0)?,
        },
        max_velocity: per_joint(Some(max_velocity), "max_velocity", n, 0.0)?,
        max_acceleration: per_joint(Some(max_acceleration), "max_acceleration", n, 0.0)?,
        max_jerk: per_joint(Some(max_jerk), "max_jerk", n, 0.0)?,
        minimum_duration,
        synchronization,
        control_interface,
        enabled: enabled.unwrap_or_default(),
    };
    let mut traj = OtgTrajectory::new(n);
    match Otg::new(n).calculate(&input, &mut traj).or_py()? {
        OtgStatus::Solved => Ok(Trajectory {
            law: Law::Otg(traj),
        }),
        OtgStatus::Failed { joint } => Err(PyRuntimeError::new_err(format!(
            "joint {}: no profile found (numerical failure)",
            joint + 1
        ))),
    }
}

/// The synchronised point-to-point laws of `arkad traj`.
#[allow(clippy::too_many_arguments)]
fn ptp(
    kind: LawKind,
    q0: &Bound<'_, PyAny>,
    q1: &Bound<'_, PyAny>,
    v0: Option<&Bound<'_, PyAny>>,
    v1: Option<&Bound<'_, PyAny>>,
    vmax: Option<&Bound<'_, PyAny>>,
    amax: Option<&Bound<'_, PyAny>>,
    jmax: Option<&Bound<'_, PyAny>>,
    duration: Option<f64>,
    allow_reversal: bool,
) -> PyResult<Trajectory> {
    let q0 = joints(q0, "q0")?;
    let n = q0.len();
    let q1 = per_joint(Some(q1), "q1", n, 0.0)?;
    let (v0, v1) = (per_joint(v0, "v0", n, 0.0)?, per_joint(v1, "v1", n, 0.0)?);
    let vmax = per_joint(vmax, "vmax", n, f64::INFINITY)?;
    let amax = per_joint(amax, "amax", n, f64::INFINITY)?;
    let jmax = per_joint(jmax, "jmax", n, f64::INFINITY)?;
    let moves: Vec<Move> = (0..n)
        .map(|k| Move {
            q0: q0[k],
            q1: q1[k],
            v0: v0[k],
            v1: v1[k],
        })
        .collect();
    let limits: Vec<Limits> = (0..n)
        .map(|k| Limits::new(vmax[k], amax[k], jmax[k]))
        .collect();
    let options = SyncOptions {
        duration,
        phase: false,
        reversal: if allow_reversal {
            Reversal::Allowed
        } else {
            Reversal::Forbidden
        },
    };
    let laws = synchronise(kind, &moves, &limits, options).or_py()?;
    Ok(Trajectory {
        law: Law::Laws(laws),
    })
}

/// A double-S (jerk-limited, seven-phase) move of every joint from q0 to q1, synchronised to
/// finish together: at the minimum time under the limits, or exactly `duration`.
#[pyfunction]
#[pyo3(signature = (q0, q1, *, vmax, amax, jmax, v0=None, v1=None, duration=None,
    allow_reversal=false))]
#[allow(clippy::too_many_arguments)]
fn double_s(
    q0: &Bound<'_, PyAny>,
    q1: &Bound<'_, PyAny>,
    vmax: &Bound<'_, PyAny>,
    amax: &Bound<'_, PyAny>,
    jmax: &Bound<'_, PyAny>,
    v0: Option<&Bound<'_, PyAny>>,
    v1: Option<&Bound<'_, PyAny>>,
    duration: Option<f64>,
    allow_reversal: bool,
) -> PyResult<Trajectory> {
    ptp(
        LawKind::DoubleS,
        q0,
        q1,
        v0,
        v1,
        Some(vmax),
        Some(amax),
        Some(jmax),
        duration,
        allow_reversal,
    )
}

/// A trapezoidal-velocity move of every joint, synchronised (limits vmax, amax).
#[pyfunction]
#[pyo3(signature = (q0, q1, *, vmax=None, amax=None, v0=None, v1=None, duration=None))]
fn trapezoid(
    q0: &Bound<'_, PyAny>,
    q1: &Bound<'_, PyAny>,
    vmax: Option<&Bound<'_, PyAny>>,
    amax: Option<&Bound<'_, PyAny>>,
    v0: Option<&Bound<'_, PyAny>>,
    v1: Option<&Bound<'_, PyAny>>,
    duration: Option<f64>,
) -> PyResult<Trajectory> {
    ptp(
        LawKind::Trapezoidal,
        q0,
        q1,
        v0,
        v1,
        vmax,
        amax,
        None,
        duration,
        false,
    )
}

/// A polynomial move of degree 3, 5 or 7 (`order`), synchronised; rest to rest unless v0, v1.
#[pyfunction]
#[pyo3(signature = (q0, q1, *, order=5, duration=None, vmax=None, amax=None, jmax=None,
    v0=None, v1=None))]
#[allow(clippy::too_many_arguments)]
fn poly(
    q0: &Bound<'_, PyAny>,
    q1: &Bound<'_, PyAny>,
    order: u32,
    duration: Option<f64>,
    vmax: Option<&Bound<'_, PyAny>>,
    amax: Option<&Bound<'_, PyAny>>,
    jmax: Option<&Bound<'_, PyAny>>,
    v0: Option<&Bound<'_, PyAny>>,
    v1: Option<&Bound<'_, PyAny>>,
) -> PyResult<Trajectory> {
    let kind = match order {
        3 => LawKind::Cubic,
        5 => LawKind::Quintic,
        7 => LawKind::Septic,
        o => {
            return Err(PyValueError::new_err(format!(
                "order: expected 3, 5 or 7, got {o}"
            )))
        }
    };
    ptp(kind, q0, q1, v0, v1, vmax, amax, jmax, duration, false)
}

/// A cubic spline per joint through the points q (m, n) at the times t (m,), as `arkad traj
/// spline`: bc "natural", "clamped" (v0, v1) or "virtual" (v0, v1, a0, a1).
#[pyfunction]
#[pyo3(signature = (t, q, *, bc="natural", v0=None, v1=None, a0=None, a1=None))]
#[allow(clippy::too_many_arguments)]
fn spline(
    t: &Bound<'_, PyAny>,
    q: &Bound<'_, PyAny>,
    bc: &str,
    v0: Option<&Bound<'_, PyAny>>,
    v1: Option<&Bound<'_, PyAny>>,
    a0: Option<&Bound<'_, PyAny>>,
    a1: Option<&Bound<'_, PyAny>>,
) -> PyResult<Trajectory> {
    let t = joints(t, "t")?;
    let q = Arg::new(q, "q")?;
    let rows = q.values(&[Some(t.len()), None])?;
    let n = q.shape()[1];
    let (v0, v1) = (per_joint(v0, "v0", n, 0.0)?, per_joint(v1, "v1", n, 0.0)?);
    let (a0, a1) = (per_joint(a0, "a0", n, 0.0)?, per_joint(a1, "a1", n, 0.0)?);
    let mut laws = Vec::with_capacity(n);
    for j in 0..n {
        let qj: Vec<f64> = rows.iter().skip(j).step_by(n).copied().collect();
        let end = match bc {
            "natural" => EndConditions::Natural,
            "clamped" => EndConditions::Clamped {
                v0: v0[j],
                v1: v1[j],
            },
            "virtual" => EndConditions::Virtual {
                v0: v0[j],
                v1: v1[j],
                a0: a0[j],
                a1: a1[j],
            },
            other => {
                return Err(PyValueError::new_err(format!(
                    "bc: expected 'natural', 'clamped' or 'virtual', got '{other}'"
                )))
            }
        };
        laws.push(CubicSpline::new(&t, &qj, end).or_py()?);
    }
    Ok(Trajectory {
        law: Law::Spline(JointLaws { laws }),
    })
}

/// Adds the trajectory functions and class to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Trajectory>()?;
    m.add_function(wrap_pyfunction!(otg, m)?)?;
    m.add_function(wrap_pyfunction!(double_s, m)?)?;
    m.add_function(wrap_pyfunction!(trapezoid, m)?)?;
    m.add_function(wrap_pyfunction!(poly, m)?)?;
    m.add_function(wrap_pyfunction!(spline, m)?)?;
    Ok(())
}
