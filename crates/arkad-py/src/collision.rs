//! `arkad.CollisionChecker`: the library's [`CollisionChecker`] of a model read with its
//! meshes (`Model.load`), one [`CollisionData`] for the single calls, and batch calls that
//! release the GIL and spread the rows over rayon's workers, one `CollisionData` per worker.

use std::path::PathBuf;
use std::sync::{Mutex, TryLockError};

use arkad::collision::{CollisionChecker, CollisionData, CollisionOptions, MeshMode, Scene};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::convert::{self, Arg};
use crate::model::PyModel;
use crate::OrPy;

/// Rows per rayon task: one row is 10–100 µs, so a few rows already outweigh the scheduling;
/// small enough that two cores share a batch of a hundred rows.
const CHUNK_ROWS: usize = 8;

/// What `min_distance` returns: the distance, its gradient (nq,), the pair's names.
type MinDistance<'py> = (f64, Bound<'py, PyArray1<f64>>, Option<(String, String)>);

/// What `min_distance_batch` returns: the distances (N,) and the gradients (N, nq).
type MinDistances<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// The collision geometry of a model and the pairs to test, built once.
#[pyclass(name = "CollisionChecker", module = "arkad", frozen)]
pub struct PyCollisionChecker {
    checker: CollisionChecker,
    data: Mutex<CollisionData>,
}

impl PyCollisionChecker {
    /// Runs `f` with the preallocated buffers, or fresh ones while another thread holds them
    /// (never waiting; every query overwrites what it reads, so a poisoned lock is usable).
    fn with_data<R>(&self, f: impl FnOnce(&mut CollisionData) -> R) -> R {
        match self.data.try_lock() {
            Ok(mut d) => f(&mut d),
            Err(TryLockError::Poisoned(p)) => f(&mut p.into_inner()),
            Err(TryLockError::WouldBlock) => f(&mut self.checker.data()),
        }
    }

    /// A `q` argument's nq values.
    fn joints<'a>(&self, q: &'a Arg<'_>) -> PyResult<&'a [f64]> {
        q.values(&[Some(self.checker.model().nq())])
    }

    /// The link names of pair `k`.
    fn names(&self, k: usize) -> (String, String) {
        let (a, b) = self.checker.pair_names(k);
        (a.to_string(), b.to_string())
    }

    /// A `Q` argument: N and its (N, nq) values.
    fn rows<'a>(&self, q: &'a Arg<'_>) -> PyResult<(usize, &'a [f64])> {
        let values = q.values(&[None, Some(self.checker.model().nq())])?;
        Ok((q.shape()[0], values))
    }

    /// Runs `row(data, q, out)` for every row of `q` (nq values) with its `width` values of
    /// `out`, on all cores with the GIL released, one `CollisionData` per worker. The first
    /// error stops the batch and names its row.
    fn each_row<T: Send>(
        &self,
        py: Python<'_>,
        q: &[f64],
        out: &mut [T],
        width: usize,
        row: impl Fn(&mut CollisionData, &[f64], &mut [T]) -> arkad::Result<()> + Sync,
    ) -> PyResult<()> {
        let nq = self.checker.model().nq();
        if out.is_empty() {
            return Ok(());
        }
        py.detach(|| {
            out.par_chunks_mut(width * CHUNK_ROWS)
                .enumerate()
                .try_for_each_init(
                    || self.checker.data(),
                    |d, (c, chunk)| {
                        for (i, o) in chunk.chunks_exact_mut(width).enumerate() {
                            let r = c * CHUNK_ROWS + i;
                            row(d, &q[r * nq..(r + 1) * nq], o).map_err(|e| {
                                arkad::Error::invalid(format!("Q row {r}"), e.to_string())
                            })?;
                        }
                        Ok(())
                    },
                )
        })
        .or_py()
    }
}

#[pymethods]
impl PyCollisionChecker {
    /// The checker of `model`'s collision geometry (read by `Model.load`, whose SRDF's
    /// disabled pairs apply) and the obstacles of the TOML `scene` file; `hull` tests the
    /// meshes' convex hulls instead of their triangles (faster, conservative).
    #[new]
    #[pyo3(signature = (model, scene=None, hull=false))]
    fn new(model: &PyModel, scene: Option<PathBuf>, hull: bool) -> PyResult<Self> {
        let model = &model.model;
        if model.geometry().iter().all(|g| g.collisions.is_empty()) {
            return Err(PyValueError::new_err(format!(
                "model '{}' has no collision geometry",
                model.name()
            )));
        }
        let mut options = CollisionOptions::new();
        options.mesh_mode = if hull {
            MeshMode::ConvexHull
        } else {
            MeshMode::Exact
        };
        if let Some(path) = scene {
            options.scene = Scene::from_file(&path).or_py()?;
        }
        let checker = CollisionChecker::new(model, &options).or_py()?;
        let data = Mutex::new(checker.data());
        Ok(Self { checker, data })
    }

    /// The link pairs tested, URDF names (obstacles by their scene names), in the order of
    /// `distances`.
    #[getter]
    fn pairs(&self) -> Vec<(String, String)> {
        (0..self.checker.pair_count())
            .map(|k| self.names(k))
            .collect()
    }

    /// Whether the meshes are tested as convex hulls.
    #[getter]
    fn hull(&self) -> bool {
        self.checker.mesh_mode() == MeshMode::ConvexHull
    }

    /// Whether any pair intersects at q (stops at the first that does).
    fn in_collision(&self, q: &Bound<'_, PyAny>) -> PyResult<bool> {
        let q = Arg::new(q, "q")?;
        let q = self.joints(&q)?;
        self.with_data(|d| self.checker.in_collision(d, q)).or_py()
    }

    /// The pairs that intersect at q, as (a, b) link names.
    fn colliding_pairs(&self, q: &Bound<'_, PyAny>) -> PyResult<Vec<(String, String)>> {
        let q = Arg::new(q, "q")?;
        let q = self.joints(&q)?;
        let pairs = self
            .with_data(|d| self.checker.colliding_pairs(d, q).map(<[usize]>::to_vec))
            .or_py()?;
        Ok(pairs.into_iter().map(|k| self.names(k)).collect())
    }

    /// One dict per pair: "a", "b" (link names), "collision", "distance" (m, 0 when
    /// intersecting), "point_a", "point_b" ((3,) witness points, world frame) — the pairs of
    /// `arkad collision --json`.
    fn distances<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let q = Arg::new(q, "q")?;
        let q = self.joints(&q)?;
        let pairs = self
            .with_data(|d| self.checker.distances(d, q).map(<[_]>::to_vec))
            .or_py()?;
        pairs
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let (a, b) = self.checker.pair_names(k);
                let dict = PyDict::new(py);
                dict.set_item("a", a)?;
                dict.set_item("b", b)?;
                dict.set_item("collision", p.collision)?;
                dict.set_item("distance", p.distance)?;
                dict.set_item("point_a", convert::vector(py, p.point_a.coords.as_slice()))?;
                dict.set_item("point_b", convert::vector(py, p.point_b.coords.as_slice()))?;
                Ok(dict)
            })
            .collect()
    }

    /// The smallest pair distance at q (m; 0 when a pair intersects, inf with no pairs), its
    /// gradient ∂d/∂q ((nq,), from the witness-point Jacobians; zero when intersecting) and
    /// the pair (a, b), None with no pairs.
    fn min_distance<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<MinDistance<'py>> {
        let q = Arg::new(q, "q")?;
        let q = self.joints(&q)?;
        let (distance, gradient, pair) = self
            .with_data(|d| {
                let m = self.checker.min_distance(d, q)?;
                Ok((
                    m.distance,
                    convert::vector(py, m.gradient.as_slice()),
                    m.pair,
                ))
            })
            .or_py()?;
        Ok((distance, gradient, pair.map(|k| self.names(k))))
    }

    /// `in_collision` of every row of Q (N, nq), (N,) bool; releases the GIL, all cores.
    fn in_collision_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let q = Arg::shared(q, "Q")?;
        let (n, values) = self.rows(&q)?;
        let mut out = vec![false; n];
        self.each_row(py, values, &mut out, 1, |d, q, o| {
            o[0] = self.checker.in_collision(d, q)?;
            Ok(())
        })?;
        Ok(PyArray1::from_vec(py, out))
    }

    /// `min_distance` of every row of Q (N, nq): the distances (N,) and the gradients
    /// (N, nq); releases the GIL, all cores.
    fn min_distance_batch<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<MinDistances<'py>> {
        let q = Arg::shared(q, "Q")?;
        let (n, values) = self.rows(&q)?;
        let nq = self.checker.model().nq();
        // Per row: the distance, then the gradient; split into the two arrays afterwards.
        let mut out = vec![0.0; n * (nq + 1)];
        self.each_row(py, values, &mut out, nq + 1, |d, q, o| {
            let m = self.checker.min_distance(d, q)?;
            o[0] = m.distance;
            o[1..].copy_from_slice(m.gradient.as_slice());
            Ok(())
        })?;
        let distances: Vec<f64> = out.iter().step_by(nq + 1).copied().collect();
        let gradients: Vec<f64> = out
            .chunks_exact(nq + 1)
            .flat_map(|row| row[1..].iter().copied())
            .collect();
        Ok((
            PyArray1::from_vec(py, distances),
            convert::array2(py, gradients, (n, nq))?,
        ))
    }

    fn __len__(&self) -> usize {
        self.checker.pair_count()
    }

    fn __repr__(&self) -> String {
        format!(
            "arkad.CollisionChecker('{}', pairs={}, hull={})",
            self.checker.model().name(),
            self.checker.pair_count(),
            self.hull()
        )
    }
}

/// Adds the class to the module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCollisionChecker>()
}
