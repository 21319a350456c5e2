"""Every error of the API: wrong shapes name the argument and the expected shape, file errors
are arkad.ModelError (a ValueError) with the CLI's file:line message, non-finite input is a
ValueError; a solve that does not converge is a status (tested in test_model)."""

import numpy as np
import pytest

import arkad
from conftest import DATA


def test_wrong_shapes(panda):
    with pytest.raises(ValueError, match=r"^q: expected shape \(7,\), got \(6,\)$"):
        panda.fk(np.zeros(6))
    with pytest.raises(ValueError, match=r"^qd: expected shape \(7,\), got \(7, 1\)$"):
        panda.rnea(np.zeros(7), np.zeros((7, 1)), np.zeros(7))
    with pytest.raises(ValueError, match=r"^tau: expected shape \(7,\), got \(3,\)$"):
        panda.aba(np.zeros(7), np.zeros(7), np.zeros(3))
    with pytest.raises(ValueError, match=r"^T: expected shape \(4, 4\), got \(3, 4\)$"):
        panda.ik(np.zeros((3, 4)))
    with pytest.raises(ValueError, match=r"^q0: expected shape \(7,\), got \(2,\)$"):
        panda.ik(panda.fk(panda.neutral()), q0=[0.0, 1.0])
    with pytest.raises(ValueError, match=r"^Q: expected shape \(N, 7\), got \(10,\)$"):
        panda.fk_batch(np.zeros(10))
    with pytest.raises(ValueError, match=r"^QD: expected shape \(5, 7\), got \(4, 7\)$"):
        panda.rnea_batch(np.zeros((5, 7)), np.zeros((4, 7)), np.zeros((5, 7)))
    with pytest.raises(ValueError, match=r"^Ts: expected shape \(N, 4, 4\), got \(4, 4\)$"):
        panda.ik_batch(np.eye(4))
    with pytest.raises(ValueError, match=r"^q: expected an array of numbers"):
        panda.fk(["a"] * 7)


def test_non_finite_input(panda):
    q = np.zeros(7)
    q[3] = np.nan
    with pytest.raises(ValueError, match=r"^q: non-finite value NaN at flat index 3$"):
        panda.fk(q)
    with pytest.raises(ValueError, match="non-finite"):
        panda.rnea(np.zeros(7), np.full(7, np.inf), np.zeros(7))
    big = np.zeros((3, 7))
    big[2, 0] = np.inf
    with pytest.raises(ValueError, match=r"^Q: non-finite value inf at flat index 14$"):
        panda.fk_batch(big)
    t = np.eye(4)
    t[0, 3] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        panda.ik(t)


def test_bad_names(panda):
    with pytest.raises(ValueError, match="frame"):
        panda.jacobian(panda.neutral(), frame="tool")
    with pytest.raises(ValueError, match="representation"):
        panda.analytic_jacobian(panda.neutral(), "abc")
    with pytest.raises(ValueError, match="method"):
        panda.ik(np.eye(4), method="magic")
    with pytest.raises(ValueError, match="unknown robot"):
        arkad.Model.builtin("no-such-robot")


def test_model_errors(tmp_path):
    assert issubclass(arkad.ModelError, ValueError)
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="r">\n  <link name="a"/>\n  <joint name="j" type="revolute">\n'
                   '    <parent link="a"/>\n    <child link="missing"/>\n  </joint>\n</robot>\n')
    with pytest.raises(arkad.ModelError, match=r"bad\.urdf:5: joint 'j': child link 'missing' does not exist$"):
        arkad.Model.from_urdf(bad)
    with pytest.raises(arkad.ModelError, match=r"<string>:1: "):
        arkad.Model.from_urdf_string("<robot><link></robot>")
    with pytest.raises(arkad.ModelError, match="nothing.urdf"):
        arkad.Model.from_urdf(tmp_path / "nothing.urdf")
    toml = tmp_path / "bad.toml"
    toml.write_text('name = "x"\nconvention = "standard"\n[[links]]\njoint = "spiral"\n')
    with pytest.raises(arkad.ModelError, match=r"bad\.toml:"):
        arkad.Model.from_toml(toml)
    with pytest.raises(ValueError, match=r"^ee: unknown frame 'no_such_link'"):
        arkad.Model.from_urdf(DATA / "robots" / "urdf" / "panda.urdf", ee="no_such_link")
    with pytest.raises(ValueError, match=r"^invalid ee: .* branches: choose the end effector with ee"):
        arkad.Model.from_urdf(DATA / "robots" / "urdf" / "panda.urdf")
