"""arkad.identify: on torques computed by the model itself, every method recovers them (the
residual is round-off), and the result has the fields of `arkad identify --json`."""

import numpy as np
import pytest

import arkad


def samples(m, n=400, seed=5):
    rng = np.random.default_rng(seed)
    q = rng.uniform(m.lower, m.upper, size=(n, m.nq))
    qd = rng.uniform(0.2, 1.0, size=(n, m.nq)) * rng.choice([-1.0, 1.0], size=(n, m.nq))
    qdd = rng.normal(size=(n, m.nq))
    return q, qd, qdd, m.rnea_batch(q, qd, qdd)


def test_identify_recovers_exact_torques(puma):
    q, qd, qdd, tau = samples(puma)
    r = arkad.identify(puma, q, qd, qdd, tau)
    assert r["robot"] == "puma560" and r["method"] == "ols"
    assert r["n_base"] == len(r["parameters"]) > 0
    assert set(r["parameters"][0]) == {"name", "expression", "value", "std", "relative_std"}
    assert {"rms_residual", "sigma", "condition_number", "rows", "consistency", "std_meaning"} <= set(r)
    # Noise-free torques: the residual is round-off of N·m torques.
    assert max(r["rms_residual"]) < 1e-8
    rigid = arkad.identify(puma, q, qd, qdd, puma.rnea_batch(q, qd, qdd, rigid=True), rigid=True)
    assert rigid["n_base"] < r["n_base"] and max(rigid["rms_residual"]) < 1e-8
    damped = arkad.identify(puma, q, qd, qdd, tau, method="damped", lambda_=1e-6)
    assert damped["lambda"] == 1e-6


def test_identify_errors(puma):
    q, qd, qdd, tau = samples(puma, n=20)
    with pytest.raises(ValueError, match=r"^tau: expected shape \(20, 6\), got \(19, 6\)$"):
        arkad.identify(puma, q, qd, qdd, tau[:19])
    with pytest.raises(ValueError, match="method"):
        arkad.identify(puma, q, qd, qdd, tau, method="magic")
    with pytest.raises(ValueError, match="lambda_"):
        arkad.identify(puma, q, qd, qdd, tau, lambda_=0.1)


def test_calibrate_recovers_a_changed_base():
    """Poses measured on the arm moved 2 mm along x: the calibration moves its base by that
    (the base's x is identifiable) and the position residual drops to round-off."""
    nominal = arkad.Model.builtin("puma560")
    text = nominal.to_toml()
    assert "base" in text or "convention" in text
    rng = np.random.default_rng(8)
    mid, half = 0.5 * (nominal.lower + nominal.upper), 0.4 * (nominal.upper - nominal.lower)
    q = rng.uniform(mid - half, mid + half, size=(40, nominal.nq))
    poses = nominal.fk_batch(q)
    poses[:, 0, 3] += 0.002
    calibrated, report = arkad.calibrate(nominal, q, poses)
    assert report["status"] == "converged" and report["kind"] == "pose"
    assert report["rms_position_before"] == pytest.approx(0.002, rel=1e-6)
    assert report["rms_position_after"] < 1e-9
    np.testing.assert_allclose(calibrated.fk_batch(q), poses, atol=1e-9)
    names = [p["name"] for p in report["parameters"]]
    assert len(names) == len(set(names)) > 6
    positions = poses[:, :3, 3]
    _, by_position = arkad.calibrate(nominal, q, positions)
    assert by_position["kind"] == "position" and by_position["rms_position_after"] < 1e-9
    with pytest.raises(ValueError):
        arkad.calibrate(arkad.Model.builtin("panda"), q[:, :6].repeat(2, axis=1)[:, :7], poses)
