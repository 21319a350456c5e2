"""Shared fixtures: the repository's test data (tests/data, the same files the Rust tests read)."""

import json
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
DATA = ROOT / "tests" / "data"
REFERENCE = DATA / "reference"
PINOCCHIO_ROBOTS = ["panda", "ur5", "iiwa", "double_pendulum"]
RTB_ROBOTS = ["puma560", "stanford", "panda_mdh", "kr5"]


def load_reference(name):
    with open(REFERENCE / f"{name}.json") as f:
        return json.load(f)


def assert_close(got, expected, tol, what):
    """|got − expected|∞ ≤ tol, absolute."""
    got, expected = np.asarray(got, dtype=float), np.asarray(expected, dtype=float)
    assert got.shape == expected.shape, f"{what}: shape {got.shape} != {expected.shape}"
    err = np.max(np.abs(got - expected), initial=0.0)
    assert err <= tol, f"{what}: error {err:.3e} > {tol:.1e}"


def assert_close_rel(got, expected, tol, what):
    """Entry by entry |got − expected| ≤ tol·max(1, |expected|)."""
    got, expected = np.asarray(got, dtype=float), np.asarray(expected, dtype=float)
    assert got.shape == expected.shape, f"{what}: shape {got.shape} != {expected.shape}"
    err = np.max(np.abs(got - expected) / np.maximum(1.0, np.abs(expected)), initial=0.0)
    assert err <= tol, f"{what}: scaled error {err:.3e} > {tol:.1e}"


@pytest.fixture(scope="session")
def panda():
    import arkad

    return arkad.Model.builtin("panda")


@pytest.fixture(scope="session")
def puma():
    import arkad

    return arkad.Model.builtin("puma560")
