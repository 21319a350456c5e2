"""otg, the timing laws and splines, and the parallel robots."""

import numpy as np
import pytest

import arkad


def test_otg_reaches_the_target_in_time():
    traj = arkad.otg(
        current_position=[0.0, 1.0],
        current_velocity=[0.5, 0.0],
        target_position=[1.0, -1.0],
        max_velocity=[1.0, 2.0],
        max_acceleration=2.0,
        max_jerk=[10.0, 20.0],
    )
    assert traj.dofs == 2 and traj.duration > 0
    p, v, a = traj.at_time(0.0)
    np.testing.assert_allclose(p, [0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(v, [0.5, 0.0], atol=1e-12)
    p, v, a = traj.at_time(traj.duration)
    # The end state to 1e-9: the profile's segment times are found by root finding.
    np.testing.assert_allclose(p, [1.0, -1.0], atol=1e-9)
    np.testing.assert_allclose(v, [0.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(a, [0.0, 0.0], atol=1e-9)
    s = traj.sample(0.01)
    assert s["q"].shape == (len(s["t"]), 2)
    assert np.all(np.abs(s["qd"][:, 0]) <= 1.0 + 1e-9)
    slow = arkad.otg(
        current_position=[0.0], target_position=[1.0], max_velocity=1.0,
        max_acceleration=2.0, max_jerk=10.0, minimum_duration=5.0,
    )
    assert slow.duration == pytest.approx(5.0, abs=1e-9)
    with pytest.raises(ValueError, match="target_position"):
        arkad.otg(current_position=[0.0, 0.0], target_position=[1.0, 2.0, 3.0],
                  max_velocity=1.0, max_acceleration=1.0, max_jerk=1.0)


def test_otg_modes():
    common = dict(current_position=[0.0, 0.0], max_velocity=1.0, max_acceleration=2.0,
                  max_jerk=10.0)
    timed = arkad.otg(target_position=[1.0, 0.5], **common)
    phase = arkad.otg(target_position=[1.0, 0.5], synchronization="phase", **common)
    assert phase.duration == pytest.approx(timed.duration, rel=1e-12)
    # Straight line in joint space: the second joint at half the first's position throughout.
    p, _, _ = phase.at_time(0.4 * phase.duration)
    assert p[1] == pytest.approx(0.5 * p[0], abs=1e-12)
    alone = arkad.otg(target_position=[1.0, 0.5], synchronization="none", **common)
    assert alone.duration == pytest.approx(timed.duration, rel=1e-12)
    vel = arkad.otg(target_velocity=[0.5, -0.5], control_interface="velocity", **common)
    _, v, a = vel.at_time(vel.duration)
    np.testing.assert_allclose(v, [0.5, -0.5], atol=1e-9)
    np.testing.assert_allclose(a, 0.0, atol=1e-9)
    part = arkad.otg(target_position=[1.0, 5.0], enabled=[True, False], **common)
    assert part.duration == pytest.approx(arkad.otg(target_position=[1.0, 0.0], **common).duration)
    with pytest.raises(ValueError, match="synchronization"):
        arkad.otg(target_position=[1.0, 0.5], synchronization="both", **common)
    with pytest.raises(ValueError, match="target_position"):
        arkad.otg(**common)


def test_double_s_and_laws():
    t = arkad.double_s([0.0, 1.0], [1.0, -2.0], vmax=1.0, amax=2.0, jmax=10.0)
    p, v, _ = t.at_time(t.duration)
    np.testing.assert_allclose(p, [1.0, -2.0], atol=1e-9)
    np.testing.assert_allclose(v, 0.0, atol=1e-9)
    s = t.sample(0.001)
    assert np.max(np.abs(s["qd"])) <= 1.0 + 1e-9 and np.max(np.abs(s["qddd"])) <= 10.0 + 1e-6
    fixed = arkad.double_s([0.0], [1.0], vmax=1.0, amax=2.0, jmax=10.0, duration=4.0)
    assert fixed.duration == pytest.approx(4.0, abs=1e-12)
    assert arkad.trapezoid([0.0], [1.0], vmax=1.0, amax=3.0).duration > 0
    for order in (3, 5, 7):
        law = arkad.poly([0.0], [1.0], order=order, duration=2.0)
        np.testing.assert_allclose(law.at_time(2.0)[0], [1.0], atol=1e-12)
    with pytest.raises(ValueError, match="order"):
        arkad.poly([0.0], [1.0], order=4, duration=1.0)
    with pytest.raises(ValueError):
        arkad.double_s([0.0], [1.0], vmax=1.0, amax=2.0, jmax=10.0, duration=0.1)


def test_spline_interpolates():
    t = np.array([0.0, 1.0, 2.5, 4.0])
    q = np.array([[0.0, 1.0], [0.5, 0.8], [0.2, 0.1], [1.0, 0.0]])
    for bc in ("natural", "clamped", "virtual"):
        sp = arkad.spline(t, q, bc=bc)
        for k in range(4):
            np.testing.assert_allclose(sp.at_time(t[k])[0], q[k], atol=1e-12)
    np.testing.assert_allclose(arkad.spline(t, q, bc="clamped", v0=0.3).at_time(0.0)[1], [0.3, 0.3], atol=1e-12)
    with pytest.raises(ValueError, match="bc"):
        arkad.spline(t, q, bc="loose")


def test_stewart():
    s = arkad.Stewart.builtin("stewart-6-6")
    pose = [0.01, 0.0, 0.38, 0.0, 0.05, 0.0]
    ik = s.ik(pose)
    assert ik["lengths"].shape == (6,) and ik["within_limits"]
    fk = s.fk(ik["lengths"])
    assert fk["status"] == "converged"
    np.testing.assert_allclose(s.ik(fk["pose"])["lengths"], ik["lengths"], atol=1e-9)
    np.testing.assert_allclose(fk["pose"][:3, 3], pose[:3], atol=1e-9)
    three = arkad.Stewart.builtin("stewart-6-3")
    lengths = three.ik(three.home())["lengths"]
    all_ = three.fk_all(lengths)
    assert all_["poses"].shape[1:] == (4, 4) and len(all_["poses"]) >= 1
    assert any(np.allclose(p, three.home(), atol=1e-8) for p in all_["poses"])
    with pytest.raises(ValueError, match="lengths"):
        s.fk([0.3] * 5)


def test_delta():
    d = arkad.Delta.builtin("delta")
    ik = d.ik([0.1, 0.0, -0.75])
    assert ik["reachable"] and ik["angles"].shape == (3,)
    fk = d.fk(ik["angles"])
    assert fk["assembled"]
    np.testing.assert_allclose(fk["position"], [0.1, 0.0, -0.75], atol=1e-9)
    assert d.ik([5.0, 0.0, 0.0])["status"] == "unreachable"
