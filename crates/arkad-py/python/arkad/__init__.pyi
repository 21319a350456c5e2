"""Type stubs of arkad: every name, with the shapes of its arrays (n = Model.nq).

Inputs are any array-like of the stated shape (lists, float32 or int arrays, non-contiguous
views), converted to float64; outputs are new float64 arrays the caller owns. A wrong shape
raises ValueError naming the argument ("q: expected shape (7,), got (6,)"), non-finite input
ValueError, a model file error ModelError. SI units, radians; poses are 4×4 homogeneous
matrices; Jacobian rows linear then angular.
"""

import os
from typing import Any, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]
Frame = Literal["world", "local", "aligned"]
PathLike = Union[str, os.PathLike]

class ModelError(ValueError):
    """A robot description or data file could not be read; the message is the CLI's file:line one."""

class IkResult:
    """The outcome of Model.ik."""
    status: str
    """"converged", "max_iterations", "unreachable" or "degenerate"."""
    q: Array
    """(n,) the configuration found (the best one when not converged)."""
    residual_pos: float
    """Position residual (m)."""
    residual_rot: float
    """Orientation residual (rad)."""
    iterations: int
    """Numeric iterations over all attempts (0 for a closed form)."""
    converged: bool
    method: str
    within_limits: bool

class IkSolution:
    """One solution of Model.ik_all."""
    q: Array
    """(n,)"""
    label: str
    within_limits: bool
    residual_pos: float
    residual_rot: float

class IkBatch:
    """The outcomes of Model.ik_batch, one row per target."""
    q: Array
    """(N, n)"""
    status: npt.NDArray[np.str_]
    """(N,) as IkResult.status"""
    converged: npt.NDArray[np.bool_]
    """(N,)"""
    residual_pos: Array
    """(N,) m"""
    residual_rot: Array
    """(N,) rad"""
    iterations: npt.NDArray[np.uint64]
    """(N,)"""
    def __len__(self) -> int: ...

class Model:
    """An immutable robot model; pickles through its TOML description."""
    @staticmethod
    def builtin(name: str) -> Model:
        """A built-in robot ("panda", "ur5", "iiwa", "puma560", "stanford", "panda-mdh", "kr5", "scara", "gantry", "planar2r", "planar3r")."""
    @staticmethod
    def load(robot: PathLike, ee: Optional[str] = None, *, group: Optional[str] = None, srdf: Optional[PathLike] = None, package_paths: Optional[dict[str, PathLike]] = None, meshes: bool = True, xacro_args: Optional[dict[str, str]] = None) -> Model:
        """A robot as the `arkad` command reads it (built-in name, .urdf, .xacro or .toml): its SRDF (`srdf`, or srdf/NAME.srdf beside the package's urdf/ folder), its mesh files (what CollisionChecker needs; package:// URIs by `package_paths` {name: folder}, then ARKAD_PACKAGE_PATH, ROS_PACKAGE_PATH, AMENT_PREFIX_PATH), `group`'s tip or `ee` as end effector. A pickled copy keeps neither meshes nor SRDF."""
    @staticmethod
    def from_urdf(path: PathLike, ee: Optional[str] = None) -> Model:
        """A URDF file; the model is the chain from the root to the link `ee`. Mesh files are not read (see `load`)."""
    @staticmethod
    def from_urdf_string(text: str, ee: Optional[str] = None) -> Model: ...
    @staticmethod
    def from_toml(path: PathLike, ee: Optional[str] = None) -> Model:
        """An arkad TOML description (DH or tree form)."""
    @staticmethod
    def from_toml_string(text: str, ee: Optional[str] = None) -> Model: ...
    @property
    def nq(self) -> int: ...
    @property
    def name(self) -> str: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def ee(self) -> str:
        """The end-effector frame's name."""
    @property
    def lower(self) -> Array:
        """(n,) lower position limits."""
    @property
    def upper(self) -> Array:
        """(n,) upper position limits."""
    @property
    def velocity_limits(self) -> Array:
        """(n,) |q̇| limits, inf where none."""
    @property
    def effort_limits(self) -> Array:
        """(n,) |τ| limits, inf where none."""
    @property
    def gravity_vector(self) -> Array:
        """(3,) gravity in the world frame (m/s²)."""
    def neutral(self) -> Array:
        """(n,) the middle of the limits (0 for unbounded joints)."""
    def fk(self, q: ArrayLike) -> Array:
        """q (n,) -> (4, 4) world_from_ee."""
    def joint_poses(self, q: ArrayLike) -> Array:
        """q (n,) -> (k, 4, 4): the frames of `arkad eval`'s joint_poses (k ≥ n)."""
    def jacobian(self, q: ArrayLike, frame: Frame = "aligned") -> Array:
        """q (n,) -> (6, n) geometric Jacobian of the end effector."""
    def analytic_jacobian(self, q: ArrayLike, representation: str) -> Array:
        """q (n,) -> (6, n) for "zyz", "rpy", "rotvec", "extrinsic-xyz", … (`arkad jacobian --analytic`)."""
    def jacobian_dot(self, q: ArrayLike, qd: ArrayLike, frame: Frame = "aligned") -> Array:
        """q, qd (n,) -> (6, n) J̇."""
    def manipulability(self, q: ArrayLike) -> float:
        """Product of the singular values of the full (6, n) Jacobian."""
    def singularity(self, q: ArrayLike) -> dict[str, Any]:
        """The fields of `arkad singularity --json`."""
    def rnea(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, rigid: bool = False) -> Array:
        """(n,) each -> (n,) τ; rigid leaves out motor inertia and friction."""
    def aba(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, rigid: bool = False) -> Array:
        """(n,) each -> (n,) q̈."""
    def mass_matrix(self, q: ArrayLike, rigid: bool = False) -> Array:
        """q (n,) -> (n, n) M."""
    def minv(self, q: ArrayLike, rigid: bool = False) -> Array:
        """q (n,) -> (n, n) M⁻¹."""
    def gravity(self, q: ArrayLike) -> Array:
        """q (n,) -> (n,) g."""
    def nle(self, q: ArrayLike, qd: ArrayLike) -> Array:
        """(n,) each -> (n,) h = C·q̇ + g."""
    def coriolis(self, q: ArrayLike, qd: ArrayLike) -> Array:
        """(n,) each -> (n, n) C."""
    def rnea_derivatives(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, rigid: bool = False) -> tuple[Array, Array, Array]:
        """-> (∂τ/∂q, ∂τ/∂q̇, M), each (n, n)."""
    def aba_derivatives(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, rigid: bool = False) -> tuple[Array, Array, Array]:
        """-> (∂q̈/∂q, ∂q̈/∂q̇, M⁻¹), each (n, n)."""
    def ik(self, T: ArrayLike, q0: Optional[ArrayLike] = None, method: str = "auto") -> IkResult:
        """T (4, 4), q0 (n,); method "auto", "analytic", "newton", "transpose", "dls" or "algebraic"."""
    def ik_all(self, T: ArrayLike, q0: Optional[ArrayLike] = None, method: str = "auto") -> list[IkSolution]: ...
    def fk_batch(self, Q: ArrayLike) -> Array:
        """Q (N, n) -> (N, 4, 4); releases the GIL, all cores."""
    def jacobian_batch(self, Q: ArrayLike, frame: Frame = "aligned") -> Array:
        """Q (N, n) -> (N, 6, n)."""
    def rnea_batch(self, Q: ArrayLike, QD: ArrayLike, QDD: ArrayLike, rigid: bool = False) -> Array:
        """(N, n) each -> (N, n)."""
    def aba_batch(self, Q: ArrayLike, QD: ArrayLike, TAU: ArrayLike, rigid: bool = False) -> Array:
        """(N, n) each -> (N, n)."""
    def mass_matrix_batch(self, Q: ArrayLike, rigid: bool = False) -> Array:
        """Q (N, n) -> (N, n, n)."""
    def ik_batch(self, Ts: ArrayLike, q0: Optional[ArrayLike] = None, method: str = "auto") -> IkBatch:
        """Ts (N, 4, 4), q0 (n,) or (N, n)."""
    def to_toml(self) -> str: ...
    def to_urdf(self) -> str: ...

class CollisionChecker:
    """Self-collision and obstacle checks of a model read with its meshes (`Model.load`): every pair of links on different bodies minus the SRDF's disabled ones, obstacles against every moving link."""
    def __init__(self, model: Model, scene: Optional[PathLike] = None, hull: bool = False) -> None:
        """`scene`: a TOML obstacle file (`arkad collision --scene`); `hull`: the meshes' convex hulls (faster, conservative) instead of their triangles."""
    @property
    def pairs(self) -> list[tuple[str, str]]:
        """The pairs tested, URDF link names, in the order of `distances`."""
    @property
    def hull(self) -> bool: ...
    def in_collision(self, q: ArrayLike) -> bool:
        """q (n,) -> whether any pair intersects (stops at the first)."""
    def colliding_pairs(self, q: ArrayLike) -> list[tuple[str, str]]:
        """q (n,) -> the intersecting pairs."""
    def distances(self, q: ArrayLike) -> list[dict[str, Any]]:
        """q (n,) -> one dict per pair, the pairs of `arkad collision --json`: "a", "b" (link names), "collision", "distance" (m, 0 when intersecting), "point_a", "point_b" ((3,) witness points, world frame)."""
    def min_distance(self, q: ArrayLike) -> tuple[float, Array, Optional[tuple[str, str]]]:
        """q (n,) -> (smallest distance m (0 when intersecting, inf with no pairs), (n,) ∂d/∂q (zero when intersecting), its pair)."""
    def in_collision_batch(self, Q: ArrayLike) -> npt.NDArray[np.bool_]:
        """Q (N, n) -> (N,) bool; releases the GIL, all cores."""
    def min_distance_batch(self, Q: ArrayLike) -> tuple[Array, Array]:
        """Q (N, n) -> (distances (N,), gradients (N, n)); releases the GIL, all cores."""
    def __len__(self) -> int: ...

class Trajectory:
    """A multi-joint trajectory of n joints."""
    @property
    def duration(self) -> float: ...
    @property
    def dofs(self) -> int: ...
    def at_time(self, t: float) -> tuple[Array, Array, Array]:
        """-> (position, velocity, acceleration), each (n,)."""
    def jerk_at_time(self, t: float) -> Array:
        """(n,)"""
    def sample(self, dt: float) -> dict[str, Array]:
        """"t" (m,), "q", "qd", "qdd", "qddd" (m, n)."""

def otg(
    *,
    current_position: ArrayLike,
    max_velocity: ArrayLike,
    max_acceleration: ArrayLike,
    max_jerk: ArrayLike,
    target_position: Optional[ArrayLike] = None,
    current_velocity: Optional[ArrayLike] = None,
    current_acceleration: Optional[ArrayLike] = None,
    target_velocity: Optional[ArrayLike] = None,
    target_acceleration: Optional[ArrayLike] = None,
    minimum_duration: Optional[float] = None,
    synchronization: Literal["time", "phase", "none"] = "time",
    control_interface: Literal["position", "velocity"] = "position",
    enabled: Optional[Sequence[bool]] = None,
) -> Trajectory:
    """Time-optimal jerk-limited state to state; (n,) arrays, limits also scalars.
    target_position is required with control_interface="position"."""

def double_s(q0: ArrayLike, q1: ArrayLike, *, vmax: ArrayLike, amax: ArrayLike, jmax: ArrayLike, v0: Optional[ArrayLike] = None, v1: Optional[ArrayLike] = None, duration: Optional[float] = None, allow_reversal: bool = False) -> Trajectory:
    """Synchronised double-S moves, (n,) each (limits also scalars)."""

def trapezoid(q0: ArrayLike, q1: ArrayLike, *, vmax: Optional[ArrayLike] = None, amax: Optional[ArrayLike] = None, v0: Optional[ArrayLike] = None, v1: Optional[ArrayLike] = None, duration: Optional[float] = None) -> Trajectory: ...

def poly(q0: ArrayLike, q1: ArrayLike, *, order: int = 5, duration: Optional[float] = None, vmax: Optional[ArrayLike] = None, amax: Optional[ArrayLike] = None, jmax: Optional[ArrayLike] = None, v0: Optional[ArrayLike] = None, v1: Optional[ArrayLike] = None) -> Trajectory:
    """Polynomial moves of degree 3, 5 or 7."""

def spline(t: ArrayLike, q: ArrayLike, *, bc: Literal["natural", "clamped", "virtual"] = "natural", v0: Optional[ArrayLike] = None, v1: Optional[ArrayLike] = None, a0: Optional[ArrayLike] = None, a1: Optional[ArrayLike] = None) -> Trajectory:
    """t (m,), q (m, n): a cubic spline per joint."""

class Stewart:
    """A Stewart-Gough platform; poses are (4, 4) or (6,) x, y, z, roll, pitch, yaw."""
    @staticmethod
    def builtin(name: str) -> Stewart:
        """"stewart-6-6", "stewart-6-3" or a platform TOML file."""
    def home(self) -> Array:
        """(4, 4)"""
    def ik(self, pose: ArrayLike) -> dict[str, Any]:
        """"lengths" (6,), "legs" (6, 3), "within_limits"."""
    def fk(self, lengths: ArrayLike, guess: Optional[ArrayLike] = None) -> dict[str, Any]:
        """Newton from guess (default home): "pose" (4, 4), "iterations", "residual", "status", "within_limits"."""
    def fk_all(self, lengths: ArrayLike) -> dict[str, Any]:
        """Every assembly: "poses" (k, 4, 4), "within_limits" (k,), "complex_solutions"."""

class Delta:
    """A delta robot."""
    @staticmethod
    def builtin(name: str) -> Delta:
        """"delta" or a delta TOML file."""
    def ik(self, p: ArrayLike) -> dict[str, Any]:
        """p (3,) -> "angles" (3,), "status", "reachable"."""
    def fk(self, angles: ArrayLike) -> dict[str, Any]:
        """angles (3,) -> "position" (3,), "conditioning", "status", "assembled"."""

def report(model: Union[Model, str], out_dir: Union[str, "os.PathLike[str]"], samples: int = 50000, seed: int = 1, bench_iters: int = 10000) -> str:
    """The HTML report of `arkad report` for a Model (or a built-in parallel robot's name) into
    out_dir; returns the path of the index.html written. bench_iters=0 skips the timing."""

def identify(model: Model, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, tau: ArrayLike, method: Literal["ols", "wls", "damped", "consistent"] = "ols", lambda_: Union[float, str, None] = None, rigid: bool = False, min_velocity: float = ...) -> dict[str, Any]:
    """q, qd, qdd, tau (N, n): the fields of `arkad identify --json`."""

def calibrate(model: Model, q: ArrayLike, poses: ArrayLike) -> tuple[Model, dict[str, Any]]:
    """q (N, n), poses (N, 4, 4) or positions (N, 3): the calibrated DH model and a report."""
