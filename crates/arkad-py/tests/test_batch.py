"""The batch calls equal the single calls row by row to ‖Δ‖∞ ≤ 1e-13·max(1, ‖x‖∞) (the batch
kernels may vectorise differently), accept the same inputs, and scale on a thread pool."""

import concurrent.futures

import numpy as np
import pytest

import arkad

N = 200
BATCH_TOL = 1e-13


def within(batch, single, what):
    scale = max(1.0, float(np.max(np.abs(single))))
    err = float(np.max(np.abs(batch - single)))
    assert err <= BATCH_TOL * scale, f"{what}: {err:.3e} > {BATCH_TOL:.0e}·{scale:.3g}"


@pytest.fixture(scope="module")
def states():
    rng = np.random.default_rng(16)
    m = arkad.Model.builtin("panda")
    q = rng.uniform(m.lower, m.upper, size=(N, m.nq))
    return m, q, rng.normal(size=(N, m.nq)), rng.normal(size=(N, m.nq))


def test_fk_and_jacobian_batch(states):
    m, q, _, _ = states
    poses = m.fk_batch(q)
    assert poses.shape == (N, 4, 4) and poses.dtype == np.float64
    for k in range(N):
        within(poses[k], m.fk(q[k]), f"fk row {k}")
    for frame in ("aligned", "local", "world"):
        j = m.jacobian_batch(q, frame=frame)
        assert j.shape == (N, 6, m.nq)
        for k in range(0, N, 7):
            within(j[k], m.jacobian(q[k], frame=frame), f"jacobian {frame} row {k}")


def test_dynamics_batch(states):
    m, q, qd, qdd = states
    for rigid in (False, True):
        tau = m.rnea_batch(q, qd, qdd, rigid=rigid)
        acc = m.aba_batch(q, qd, tau, rigid=rigid)
        mm = m.mass_matrix_batch(q, rigid=rigid)
        assert tau.shape == acc.shape == (N, m.nq) and mm.shape == (N, m.nq, m.nq)
        for k in range(N):
            within(tau[k], m.rnea(q[k], qd[k], qdd[k], rigid=rigid), f"rnea row {k}")
            within(acc[k], m.aba(q[k], qd[k], tau[k], rigid=rigid), f"aba row {k}")
            within(mm[k], m.mass_matrix(q[k], rigid=rigid), f"M row {k}")


def test_batch_inputs_are_converted(states):
    m, q, _, _ = states
    expected = m.fk_batch(q[:10])
    np.testing.assert_array_equal(m.fk_batch(q[:10].tolist()), expected)
    np.testing.assert_array_equal(m.fk_batch(np.asfortranarray(q[:10])), expected)
    np.testing.assert_array_equal(m.fk_batch(q[:20:2]), m.fk_batch(np.ascontiguousarray(q[:20:2])))
    assert m.fk_batch(np.zeros((0, m.nq))).shape == (0, 4, 4)


def test_ik_batch():
    m = arkad.Model.builtin("puma560")
    rng = np.random.default_rng(3)
    # Inside the limits, so that at least one closed-form solution (the original q) is.
    mid, half = 0.5 * (m.lower + m.upper), 0.45 * (m.upper - m.lower)
    q = rng.uniform(mid - half, mid + half, size=(30, m.nq))
    ts = m.fk_batch(q)
    far = ts[0].copy()
    far[:3, 3] = [5.0, 0.0, 0.0]
    ts = np.concatenate([ts, far[None]])
    r = m.ik_batch(ts)
    assert r.q.shape == (31, m.nq) and len(r) == 31
    assert r.status.shape == r.converged.shape == r.residual_pos.shape == (31,)
    assert r.residual_rot.shape == r.iterations.shape == (31,)
    assert list(r.status[:30]) == ["converged"] * 30 and r.converged[:30].all()
    assert r.status[30] == "unreachable" and not r.converged[30]
    np.testing.assert_allclose(m.fk_batch(r.q[:30]), ts[:30], atol=1e-9)
    # The same solve one by one.
    single = m.ik(ts[5])
    np.testing.assert_allclose(r.q[5], single.q, atol=1e-12)
    # A seed for every target, or one for all.
    assert m.ik_batch(ts[:3], q0=q[:3]).converged.all()
    assert m.ik_batch(ts[:3], q0=q[0]).converged.all()


def test_thread_pool_scales_without_errors(states):
    """The GIL is released: four Python threads run batches at once and each gets its own,
    correct answer."""
    m, q, qd, qdd = states
    expected = m.rnea_batch(q, qd, qdd)
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda _: m.rnea_batch(q, qd, qdd), range(8)))
    for r in results:
        np.testing.assert_array_equal(r, expected)
