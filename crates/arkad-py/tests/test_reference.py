"""The bindings against the reference data of the Rust tests (tests/data/reference): poses and
Jacobians to 1e-12 (absolute; the entries are O(1) m and rad), dynamics to 1e-9 relative to
max(1, |reference|), the tolerances of the Rust reference tests."""

import numpy as np
import pytest

import arkad
from conftest import (
    DATA,
    PINOCCHIO_ROBOTS,
    RTB_ROBOTS,
    assert_close,
    assert_close_rel,
    load_reference,
)

KINEMATICS_TOL = 1e-12
DYNAMICS_TOL = 1e-9


@pytest.mark.parametrize("robot", PINOCCHIO_ROBOTS)
def test_pinocchio(robot):
    ref = load_reference(f"pinocchio_{robot}")
    m = arkad.Model.from_urdf(DATA / ref["urdf"], ee=ref["ee_frame"])
    assert m.joint_names == ref["joint_names"]
    for k, s in enumerate(ref["samples"]):
        what = f"{robot} sample {k}"
        q, qd, qdd, tau = s["q"], s["qd"], s["qdd"], s["tau"]
        assert_close(m.fk(q), s["ee_pose"], KINEMATICS_TOL, f"{what}: fk")
        poses = m.joint_poses(q)
        assert_close(poses[: m.nq], s["joint_poses"], KINEMATICS_TOL, f"{what}: joint_poses")
        assert_close(m.jacobian(q), s["jacobian"], KINEMATICS_TOL, f"{what}: jacobian")
        assert_close(
            m.jacobian_dot(q, qd), s["jacobian_dot"], KINEMATICS_TOL, f"{what}: jacobian_dot"
        )
        assert_close_rel(m.manipulability(q), s["manipulability"], KINEMATICS_TOL, what)
        assert_close_rel(m.mass_matrix(q, rigid=True), s["M"], DYNAMICS_TOL, f"{what}: M")
        assert_close_rel(m.rnea(q, qd, qdd, rigid=True), s["rnea"], DYNAMICS_TOL, f"{what}: rnea")
        assert_close_rel(m.gravity(q), s["g"], DYNAMICS_TOL, f"{what}: g")
        assert_close_rel(m.nle(q, qd), s["h"], DYNAMICS_TOL, f"{what}: h")
        assert_close_rel(m.coriolis(q, qd), s["C"], DYNAMICS_TOL, f"{what}: C")
        assert_close_rel(m.aba(q, qd, tau, rigid=True), s["aba"], DYNAMICS_TOL, f"{what}: aba")
        assert_close_rel(
            m.minv(q, rigid=True), np.linalg.inv(s["M"]), 1e-8, f"{what}: minv"
        )  # against an inverse computed here: κ(M) ~ 1e3 costs about three digits


@pytest.mark.parametrize("robot", RTB_ROBOTS)
def test_robotics_toolbox(robot):
    ref = load_reference(f"rtb_{robot}")
    m = arkad.Model.builtin(robot)
    for k, s in enumerate(ref["samples"]):
        what = f"{robot} sample {k}"
        q, qd, qdd = s["q"], s["qd"], s["qdd"]
        assert_close(m.fk(q), s["fkine"], KINEMATICS_TOL, f"{what}: fkine")
        assert_close(m.jacobian(q), s["jacob0"], KINEMATICS_TOL, f"{what}: jacob0")
        if not ref["has_dynamics"]:
            continue
        assert_close_rel(m.mass_matrix(q), s["M"], DYNAMICS_TOL, f"{what}: M")
        assert_close_rel(m.mass_matrix(q, rigid=True), s["M_rigid"], DYNAMICS_TOL, what)
        assert_close_rel(m.rnea(q, qd, qdd), s["rne"], DYNAMICS_TOL, f"{what}: rne")
        assert_close_rel(m.rnea(q, qd, qdd, rigid=True), s["rne_rigid"], DYNAMICS_TOL, what)
        assert_close_rel(m.gravity(q), s["gravload"], DYNAMICS_TOL, f"{what}: gravload")
        assert_close_rel(m.coriolis(q, qd), s["coriolis"], DYNAMICS_TOL, f"{what}: coriolis")
        assert_close_rel(m.aba(q, qd, s["tau"]), s["accel"], DYNAMICS_TOL, f"{what}: accel")
        assert_close_rel(
            m.aba(q, qd, s["tau"], rigid=True), s["accel_rigid"], DYNAMICS_TOL, what
        )
