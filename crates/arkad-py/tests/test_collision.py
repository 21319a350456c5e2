"""arkad.CollisionChecker on the vendored panda description: the same answers as
`arkad collision --json`, the gradient against finite differences, the batch calls against
the single ones, and the errors."""

import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import arkad

from conftest import DATA, load_reference

PANDA = DATA / "robots/example-robot-data/robots/panda_description/urdf/panda.urdf"
# The SRDF's default state: free, the closest pair a few centimetres apart.
HOME = [0.0, -0.785398, 0.0, -2.35619, 0.0, 1.5707, 0.785398]
# Folded onto the base: the hand meets link 0 or 1.
FOLDED = [0.0, 1.7, 0.0, -3.0, 0.0, 0.0, 0.0]


@pytest.fixture(scope="module")
def model():
    return arkad.Model.load(PANDA, ee="panda_hand_tcp")


@pytest.fixture(scope="module")
def checker(model):
    return arkad.CollisionChecker(model)


def samples(count):
    """The first `count` configurations of the coal reference (tests/data/reference)."""
    return [np.array(s["q"]) for s in load_reference("collision_panda")["samples"][:count]]


def arkad_bin():
    """The `arkad` command of the same build (tests/python.rs sets ARKAD_BIN)."""
    path = os.environ.get("ARKAD_BIN") or shutil.which("arkad")
    if path is None:
        pytest.skip("no arkad command (ARKAD_BIN unset)")
    return path


def cli_collision(q, *extra):
    out = subprocess.run(
        [arkad_bin(), "collision", str(PANDA), "--ee", "panda_hand_tcp", "--q",
         ",".join(repr(float(x)) for x in q), "--json", *extra],
        capture_output=True, text=True, check=True,
    )
    return json.loads(out.stdout)


def test_load_reads_the_meshes_and_the_srdf(model, checker):
    assert model.nq == 7 and model.ee == "panda_hand_tcp"
    # The reference's 20 link pairs: the SRDF beside the package's urdf/ folder was read.
    assert len(checker) == 20 and len(checker.pairs) == 20
    assert not checker.hull
    # Without the meshes there is nothing to place.
    bare = arkad.Model.from_urdf(PANDA, ee="panda_hand_tcp")
    with pytest.raises(ValueError, match="mesh"):
        arkad.CollisionChecker(bare)
    with pytest.raises(ValueError, match="no collision geometry"):
        arkad.CollisionChecker(arkad.Model.builtin("puma560"))
    with pytest.raises(ValueError, match="^ee: unknown frame 'no_such_link'"):
        arkad.Model.load(PANDA, ee="no_such_link")
    with pytest.raises(ValueError, match="unknown group .no_such_group."):
        arkad.Model.load(PANDA, group="no_such_group")
    with pytest.raises(arkad.ModelError, match="no_such.srdf"):
        arkad.Model.load(PANDA, srdf=PANDA.parent / "no_such.srdf")


@pytest.mark.parametrize("hull", [False, True])
def test_distances_are_the_cli_answers(model, hull):
    """Each pair of each configuration: names, verdict, distance and witness points to 1e-12
    (the same library computes both; JSON round-trips a float64 exactly)."""
    checker = arkad.CollisionChecker(model, hull=hull)
    extra = ["--hull"] if hull else []
    for q in [HOME, FOLDED] + samples(4):
        expected = cli_collision(q, *extra)
        got = checker.distances(q)
        assert len(got) == len(expected["pairs"])
        for p, e in zip(got, expected["pairs"]):
            assert (p["a"], p["b"], p["collision"]) == (e["a"], e["b"], e["collision"])
            assert abs(p["distance"] - e["distance"]) <= 1e-12
            assert p["point_a"].shape == (3,) and p["point_b"].shape == (3,)
            assert np.max(np.abs(p["point_a"] - e["point_a"])) <= 1e-12
            assert np.max(np.abs(p["point_b"] - e["point_b"])) <= 1e-12
        assert checker.in_collision(q) == expected["in_collision"]
        colliding = [(e["a"], e["b"]) for e in expected["pairs"] if e["collision"]]
        assert checker.colliding_pairs(q) == colliding
        d, g, pair = checker.min_distance(q)
        assert abs(d - expected["min_distance"]) <= 1e-12
        assert g.shape == (7,)
        assert pair in checker.pairs


def test_folded_collides_and_home_is_free(checker):
    assert checker.in_collision(FOLDED)
    assert checker.colliding_pairs(FOLDED)
    d, g, _ = checker.min_distance(FOLDED)
    assert d == 0.0 and not g.any()
    assert not checker.in_collision(HOME)
    assert checker.colliding_pairs(HOME) == []
    assert checker.min_distance(HOME)[0] > 0.0


def test_min_distance_gradient_matches_finite_differences(checker):
    """Central differences with h = 1e-6 on samples whose closest pair is at least 1 cm from
    the next (the minimum is smooth there): O(h²) plus 1e-16/h of rounding, to 1e-6; a switch
    of the closest feature inside ±h would show as O(1)."""
    h, checked = 1e-6, 0
    for q in samples(40):
        d, g, pair = checker.min_distance(q)
        others = [p["distance"] for p in checker.distances(q) if (p["a"], p["b"]) != pair]
        if d < 1e-2 or min(others) - d < 1e-2:
            continue
        for i in range(7):
            step = np.zeros(7)
            step[i] = h
            fd = (checker.min_distance(q + step)[0] - checker.min_distance(q - step)[0]) / (2 * h)
            assert abs(fd - g[i]) <= 1e-6, f"joint {i}: fd {fd} vs {g[i]}"
        checked += 1
    assert checked >= 10, f"only {checked} samples checked"


def test_batches_are_the_single_calls(checker):
    Q = np.array([HOME, FOLDED] + samples(30))
    hits = checker.in_collision_batch(Q)
    assert hits.dtype == np.bool_ and hits.shape == (len(Q),)
    assert list(hits) == [checker.in_collision(q) for q in Q]
    assert hits.any() and not hits.all()
    d, g = checker.min_distance_batch(Q)
    assert d.shape == (len(Q),) and g.shape == (len(Q), 7)
    for k, q in enumerate(Q):
        dk, gk, _ = checker.min_distance(q)
        assert d[k] == dk and np.array_equal(g[k], gk)
    # Any array-like, and no rows.
    assert list(checker.in_collision_batch(Q[:3].tolist())) == list(hits[:3])
    empty = checker.min_distance_batch(np.zeros((0, 7)))
    assert empty[0].shape == (0,) and empty[1].shape == (0, 7)


def test_bad_input_is_a_value_error(checker):
    with pytest.raises(ValueError, match=r"q: expected shape \(7,\), got \(6,\)"):
        checker.in_collision(np.zeros(6))
    with pytest.raises(ValueError, match="q: non-finite"):
        checker.distances([0, 0, np.nan, 0, 0, 0, 0])
    with pytest.raises(ValueError, match=r"Q: expected shape \(N, 7\), got \(3, 6\)"):
        checker.in_collision_batch(np.zeros((3, 6)))
    with pytest.raises(ValueError, match="Q: non-finite"):
        checker.min_distance_batch(np.full((2, 7), np.inf))


def test_scene_obstacles_are_checked(model, tmp_path):
    """A ball at the tool centre point of HOME: the hand meets it there; the CLI agrees."""
    T = model.fk(HOME)
    scene = tmp_path / "ball.toml"
    x, y, z = (float(v) for v in T[:3, 3])
    scene.write_text(
        f'[[obstacle]]\nname = "ball"\nshape = "sphere"\nradius = 0.05\nxyz = [{x!r}, {y!r}, {z!r}]\n'
    )
    checker = arkad.CollisionChecker(model, scene=scene)
    assert len(checker) > 20
    hits = checker.colliding_pairs(HOME)
    assert hits and all("ball" in pair for pair in hits)
    expected = cli_collision(HOME, "--scene", str(scene))
    assert [(e["a"], e["b"]) for e in expected["pairs"] if e["collision"]] == hits
    bad = tmp_path / "bad.toml"
    bad.write_text('[[obstacle]]\nname = "x"\nshape = "box"\n')
    with pytest.raises(ValueError, match="bad.toml"):
        arkad.CollisionChecker(model, scene=bad)
