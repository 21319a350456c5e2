"""The Model API: properties, input conversion, identities between the calls, IK, pickling
and the description round trips."""

import concurrent.futures
import pickle

import numpy as np
import pytest

import arkad
from conftest import DATA

Q = [0.1, -0.2, 0.3, -1.5, 0.2, 1.2, 0.5]
QD = [0.3, -0.1, 0.2, 0.4, -0.5, 0.6, -0.2]
QDD = [1.0, -0.5, 0.2, 0.1, 0.3, -0.4, 0.7]


def test_properties(panda):
    assert panda.nq == 7
    assert panda.name == "panda"
    assert panda.joint_names == [f"panda_joint{k}" for k in range(1, 8)]
    for limits in (panda.lower, panda.upper, panda.velocity_limits, panda.effort_limits):
        assert limits.shape == (7,) and limits.dtype == np.float64
    assert np.all(panda.lower < panda.upper)
    np.testing.assert_array_equal(panda.neutral(), 0.5 * (panda.lower + panda.upper))
    # A model without velocity limits reports inf.
    assert np.all(np.isinf(arkad.Model.builtin("planar2r").velocity_limits))
    assert "panda" in repr(panda) and "nq=7" in repr(panda)


def test_shapes(panda):
    assert panda.fk(Q).shape == (4, 4)
    assert panda.joint_poses(Q).shape[1:] == (4, 4) and panda.joint_poses(Q).shape[0] >= 7
    for frame in ("world", "local", "aligned"):
        assert panda.jacobian(Q, frame=frame).shape == (6, 7)
        assert panda.jacobian_dot(Q, QD, frame=frame).shape == (6, 7)
    assert panda.analytic_jacobian(Q, "zyz").shape == (6, 7)
    for f in (panda.mass_matrix, panda.minv):
        assert f(Q).shape == (7, 7)
    assert panda.coriolis(Q, QD).shape == (7, 7)
    for v in (panda.gravity(Q), panda.nle(Q, QD), panda.rnea(Q, QD, QDD), panda.aba(Q, QD, QDD)):
        assert v.shape == (7,) and v.dtype == np.float64


def test_inputs_are_converted(panda):
    """Lists, float32 and int arrays and non-contiguous views give the float64 answer; the
    float32 case only to float32 resolution of its input (the input itself is rounded)."""
    exact = panda.fk(np.array(Q))
    np.testing.assert_array_equal(panda.fk(Q), exact)
    np.testing.assert_array_equal(panda.fk(tuple(Q)), exact)
    wide = np.zeros((7, 3))
    wide[:, 1] = Q
    np.testing.assert_array_equal(panda.fk(wide[:, 1]), exact)
    np.testing.assert_allclose(panda.fk(np.array(Q, dtype=np.float32)), exact, atol=1e-6)
    ints = np.array([0, 0, 0, -2, 0, 2, 1])
    np.testing.assert_array_equal(panda.fk(ints), panda.fk(ints.astype(float)))
    # Outputs are new arrays the caller owns.
    a, b = panda.fk(Q), panda.fk(Q)
    a[0, 0] = 42.0
    assert b[0, 0] != 42.0 and a.flags.writeable


def test_arguments_read_in_place_and_results_owned(panda):
    """A float64 argument is read where it lies, at each call (nothing keeps an old copy), and
    is never written; every result is a fresh C-ordered array owning its buffer."""
    q = np.array(Q)
    before = panda.fk(q)
    q[3] = -1.0
    after = panda.fk(q)
    np.testing.assert_array_equal(after, panda.fk(np.array(q)))
    assert not np.array_equal(before, after)
    np.testing.assert_array_equal(q, [0.1, -0.2, 0.3, -1.0, 0.2, 1.2, 0.5])
    rows = [np.stack([v, v]) for v in (q, QD, QDD)]
    results = [panda.fk(q), panda.jacobian(q), panda.rnea(q, QD, QDD), panda.mass_matrix(q),
               panda.fk_batch(rows[0]), panda.rnea_batch(*rows)]
    for r in results:
        assert r.dtype == np.float64 and r.flags.c_contiguous
        assert r.flags.owndata and r.base is None


def test_single_calls_from_threads(panda):
    """Threads sharing one Model get the answers of sequential calls (each call has a whole
    workspace to itself)."""
    rng = np.random.default_rng(7)
    qs = rng.uniform(panda.lower, panda.upper, size=(64, 7))
    expected = [panda.rnea(q, QD, QDD) for q in qs]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        got = list(pool.map(lambda q: panda.rnea(q, QD, QDD), qs))
    for e, g in zip(expected, got):
        np.testing.assert_array_equal(g, e)


def test_dynamics_identities(panda):
    """ABA inverts RNEA; M q̈ + h = τ (rigid); the derivatives' blocks are M and M⁻¹; all to
    1e-9 relative, the reference tolerance of dynamics."""
    for rigid in (False, True):
        tau = panda.rnea(Q, QD, QDD, rigid=rigid)
        np.testing.assert_allclose(panda.aba(Q, QD, tau, rigid=rigid), QDD, rtol=0, atol=1e-9)
    m = panda.mass_matrix(Q, rigid=True)
    np.testing.assert_allclose(
        m @ QDD + panda.nle(Q, QD), panda.rnea(Q, QD, QDD, rigid=True), atol=1e-9
    )
    np.testing.assert_allclose(panda.coriolis(Q, QD) @ QD, panda.nle(Q, QD) - panda.gravity(Q), atol=1e-9)
    np.testing.assert_allclose(panda.minv(Q) @ panda.mass_matrix(Q), np.eye(7), atol=1e-9)
    dq, dqd, mm = panda.rnea_derivatives(Q, QD, QDD)
    assert dq.shape == dqd.shape == (7, 7)
    np.testing.assert_allclose(mm, panda.mass_matrix(Q), atol=1e-12)
    da, dad, minv = panda.aba_derivatives(Q, QD, QDD)
    assert da.shape == dad.shape == (7, 7)
    np.testing.assert_allclose(minv, panda.minv(Q), atol=1e-9)
    # ∂τ/∂q against central differences: error O(h²) ≈ 1e-10 scaled by the third derivative.
    h = 1e-6
    fd = np.column_stack(
        [
            (panda.rnea(np.add(Q, h * e), QD, QDD) - panda.rnea(np.subtract(Q, h * e), QD, QDD))
            / (2 * h)
            for e in np.eye(7)
        ]
    )
    np.testing.assert_allclose(dq, fd, atol=1e-6)


def test_jacobian_frames_and_rates(panda):
    """local = diag(Rᵀ, Rᵀ)·aligned; J̇ against a central difference along q̇."""
    r = panda.fk(Q)[:3, :3]
    ja, jl = panda.jacobian(Q), panda.jacobian(Q, frame="local")
    np.testing.assert_allclose(jl[:3], r.T @ ja[:3], atol=1e-12)
    np.testing.assert_allclose(jl[3:], r.T @ ja[3:], atol=1e-12)
    h = 1e-6
    fd = (panda.jacobian(np.add(Q, h * np.array(QD))) - panda.jacobian(np.subtract(Q, h * np.array(QD)))) / (2 * h)
    np.testing.assert_allclose(panda.jacobian_dot(Q, QD), fd, atol=1e-7)
    # The analytical Jacobian keeps the linear rows.
    np.testing.assert_allclose(panda.analytic_jacobian(Q, "rpy")[:3], ja[:3], atol=0)


def test_manipulability_and_singularity(puma):
    s = np.linalg.svd(puma.jacobian([0.1, 0.5, -1.0, 0.2, 0.3, 0.4]), compute_uv=False)
    assert puma.manipulability([0.1, 0.5, -1.0, 0.2, 0.3, 0.4]) == pytest.approx(np.prod(s), rel=1e-12)
    r = puma.singularity([0, 0.5, -1, 0, 0, 0])  # q5 = 0: the wrist is singular
    assert r["robot"] == "puma560"
    assert r["singular"] is True and r["rank"] == 5 and r["full_rank"] == 6
    assert "wrist" in r["wrist_partition"]["singularities"]
    assert puma.singularity([0.1, 0.5, -1.0, 0.2, 0.3, 0.4])["singular"] is False


def test_ik(puma):
    q = np.array([0.1, 0.5, -1.0, 0.2, 0.3, 0.4])
    t = puma.fk(q)
    r = puma.ik(t)
    assert r.status == "converged" and r.converged
    assert r.q.shape == (6,)
    np.testing.assert_allclose(puma.fk(r.q), t, atol=1e-9)
    assert r.residual_pos < 1e-9 and r.residual_rot < 1e-9 and r.iterations >= 0
    sols = puma.ik_all(t)
    assert len(sols) == 8
    for s in sols:
        np.testing.assert_allclose(puma.fk(s.q), t, atol=1e-9)
        assert isinstance(s.label, str) and isinstance(s.within_limits, bool)
    far = t.copy()
    far[:3, 3] = [5.0, 0.0, 0.0]
    assert puma.ik(far).status == "unreachable"


def test_ik_numeric_status(panda):
    t = panda.fk(Q)
    r = panda.ik(t, q0=np.add(Q, 0.05), method="dls")
    assert r.status == "converged"
    np.testing.assert_allclose(panda.fk(r.q), t, atol=1e-6)
    far = t.copy()
    far[:3, 3] = [3.0, 0.0, 0.0]
    assert panda.ik(far).status in ("max_iterations", "unreachable")


@pytest.mark.parametrize("name", ["panda", "puma560", "ur5"])
def test_pickle_and_descriptions_round_trip(name):
    """Pickling (TOML inside), to_toml and to_urdf give the same kinematics and dynamics to
    round-off of the decimal export (1e-12)."""
    m = arkad.Model.builtin(name)
    q = m.neutral() + 0.1
    qd = np.full(m.nq, 0.2)
    for back in (
        pickle.loads(pickle.dumps(m)),
        arkad.Model.from_toml_string(m.to_toml()),
    ):
        assert back.nq == m.nq and back.joint_names == m.joint_names
        np.testing.assert_allclose(back.fk(q), m.fk(q), atol=1e-12)
        np.testing.assert_allclose(back.rnea(q, qd, qd), m.rnea(q, qd, qd), atol=1e-9)
    urdf = arkad.Model.from_urdf_string(m.to_urdf(), ee=m.ee)
    np.testing.assert_allclose(urdf.fk(q), m.fk(q), atol=1e-12)


def test_file_loaders(tmp_path):
    path = DATA / "robots" / "urdf" / "ur5.urdf"
    m = arkad.Model.from_urdf(path, ee="tool0")
    assert m.nq == 6 and m.ee == "tool0"
    same = arkad.Model.from_urdf_string(path.read_text(), ee="tool0")
    np.testing.assert_array_equal(m.fk(m.neutral()), same.fk(m.neutral()))
    toml = tmp_path / "ur5.toml"
    toml.write_text(m.to_toml())
    np.testing.assert_allclose(arkad.Model.from_toml(toml).fk(m.neutral()), m.fk(m.neutral()), atol=1e-12)
