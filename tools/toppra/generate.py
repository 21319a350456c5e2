#!/usr/bin/env python3
"""Reference data for arkad's TOPP-RA (`trajectory::topp`) from toppra 0.6.10.

Draws random waypoint paths for panda and puma560 and parameterises each with toppra, with
joint velocity and acceleration limits, and again with joint torque limits added (rigid-body
inverse dynamics by Pinocchio). Writes `toppra_panda.json` and `toppra_puma560.json`
(see tests/data/topp/README.md for the fields).

toppra setup, identical for every case:
  path     SplineInterpolator(ss, waypoints, bc_type="natural")
  grid     np.linspace(ss[0], ss[-1], N + 1)
  limits   JointVelocityConstraint, JointAccelerationConstraint and JointTorqueConstraint
           (fs_coef = 0), both second-order ones with DiscretizationType.Collocation
  solver   TOPPRA(..., solver_wrapper="seidel", parametrizer="ParametrizeConstAccel"),
           compute_parameterization(0, 0)

Usage (from the workspace root):
  python3 -m venv target/toppra-venv
  target/toppra-venv/bin/pip install -r tools/toppra/requirements.txt
  cargo run -p arkad-cli -- info puma560 --export urdf > tests/data/topp/puma560.urdf
  target/toppra-venv/bin/python tools/toppra/generate.py
"""

import argparse
import hashlib
import importlib.metadata
import json
import pathlib
import time

import numpy as np
import pinocchio as pin
import toppra
import toppra.algorithm as algo
import toppra.constraint as constraint
from toppra.parametrizer import ParametrizeConstAccel

ROOT = pathlib.Path(__file__).resolve().parents[2]
COLLOCATION = constraint.DiscretizationType.Collocation
GRIDS = [30, 60, 100, 150]
SAMPLE_DT = 1e-3
CONVERGENCE_GRIDS = [25, 50, 100, 200, 400]

ROBOTS = {
    # Franka's published joint limits: velocity and effort are the URDF's, acceleration the
    # datasheet's.
    "panda": {
        "urdf": "crates/arkad/src/model/robots/data/panda.urdf",
        "locked": ["panda_finger_joint1", "panda_finger_joint2"],
        "vlim": [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61],
        "alim": [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0],
        "taulim": [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0],
        "scale": (0.3, 0.8),
    },
    # arkad's puma560 exported as URDF (rigid bodies); the limits are chosen here, the torques
    # are the Puma 560's rated joint torques as Robotics Toolbox lists them.
    "puma560": {
        "urdf": "tests/data/topp/puma560.urdf",
        "locked": [],
        "vlim": [2.0, 2.0, 2.0, 4.0, 4.0, 4.0],
        "alim": [10.0, 10.0, 10.0, 20.0, 20.0, 20.0],
        "taulim": [97.6, 186.4, 89.4, 24.2, 20.1, 21.3],
        "scale": (0.1, 0.45),
    },
}


def load(robot):
    """The Pinocchio model of a robot, with its locked joints at 0."""
    spec = ROBOTS[robot]
    path = ROOT / spec["urdf"]
    text = path.read_text()
    if robot == "puma560":
        # urdfdom needs effort and velocity on every limit, which arkad writes only when the
        # model has them: give each joint its limits here, in joint order.
        parts = text.split("<limit ")
        for k in range(1, len(parts)):
            parts[k] = f'effort="{spec["taulim"][k - 1]}" velocity="{spec["vlim"][k - 1]}" ' + parts[k]
        text = "<limit ".join(parts)
    model = pin.buildModelFromXML(text)
    if spec["locked"]:
        ids = [model.getJointId(n) for n in spec["locked"]]
        model = pin.buildReducedModel(model, ids, pin.neutral(model))
    return model, path


def draw_path(rng, model, k):
    """Random waypoints within the middle 80 % of the joint ranges; every other path has
    uneven s values (sorted random gaps), the others s_k = k/(n-1)."""
    n = int(rng.integers(3, 7))
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    mid, half = 0.5 * (lo + hi), 0.4 * (hi - lo)
    waypoints = mid + half * rng.uniform(-1.0, 1.0, size=(n, model.nq))
    if k % 2 == 1:
        gaps = rng.uniform(0.5, 1.5, size=n - 1)
        ss = np.concatenate([[0.0], np.cumsum(gaps) / gaps.sum()])
        ss[-1] = 1.0
    else:
        ss = np.linspace(0.0, 1.0, n)
    return waypoints, ss


def solve(model, data, waypoints, ss, grid, vlim, alim, taulim):
    """toppra on one case: (sd or None, duration or None, seconds, instance path)."""
    start = time.perf_counter()
    path = toppra.SplineInterpolator(ss, waypoints, bc_type="natural")
    vl = np.array([[-v, v] for v in vlim])
    al = np.array([[-a, a] for a in alim])
    cons = [
        constraint.JointVelocityConstraint(vl),
        constraint.JointAccelerationConstraint(al, discretization_scheme=COLLOCATION),
    ]
    if taulim is not None:
        tl = np.array([[-t, t] for t in taulim])

        def inv_dyn(q, qd, qdd):
            return pin.rnea(model, data, q, qd, qdd)

        cons.append(
            constraint.JointTorqueConstraint(
                inv_dyn, tl, np.zeros(model.nq), discretization_scheme=COLLOCATION
            )
        )
    gridpoints = np.linspace(ss[0], ss[-1], grid + 1)
    instance = algo.TOPPRA(
        cons, path, gridpoints=gridpoints, solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)
    elapsed = time.perf_counter() - start
    if sd is None or np.isnan(sd).any():
        return None, None, elapsed, path, gridpoints
    duration = float(ParametrizeConstAccel(path, gridpoints, sd).duration)
    return sd, duration, elapsed, path, gridpoints


def overshoot(model, data, path, gridpoints, sd, vlim, alim, taulim, keep_every=0):
    """toppra's own samples every SAMPLE_DT: the largest |q̇|/v − 1, |q̈|/a − 1, |τ|/τmax − 1
    over joints and instants (negative: never reached), and optionally every keep_every-th
    sample."""
    traj = ParametrizeConstAccel(path, gridpoints, sd)
    count = int(np.floor(traj.duration / SAMPLE_DT))
    ts = np.arange(count + 1) * SAMPLE_DT
    q, qd, qdd = traj(ts, 0), traj(ts, 1), traj(ts, 2)
    tau = np.array([pin.rnea(model, data, a, b, c) for a, b, c in zip(q, qd, qdd)])
    over = {
        "velocity": float(np.max(np.abs(qd) / np.array(vlim)) - 1.0),
        "acceleration": float(np.max(np.abs(qdd) / np.array(alim)) - 1.0),
    }
    if taulim is not None:
        over["torque"] = float(np.max(np.abs(tau) / np.array(taulim)) - 1.0)
    samples = None
    if keep_every:
        idx = range(0, count + 1, keep_every)
        samples = [
            {"t": float(ts[i]), "q": q[i].tolist(), "qd": qd[i].tolist(),
             "qdd": qdd[i].tolist(), "tau": tau[i].tolist()}
            for i in idx
        ]
    return over, samples


def generate(robot, paths, seed):
    model, urdf = load(robot)
    data = model.createData()
    spec = ROBOTS[robot]
    rng = np.random.default_rng(seed)
    cases, times = [], []
    for k in range(paths):
        waypoints, ss = draw_path(rng, model, k)
        grid = GRIDS[k % len(GRIDS)]
        for with_torque in (False, True):
            # Torque limits scaled down at random so that they bind (and sometimes cannot be
            # met at all).
            scale = float(rng.uniform(*spec["scale"])) if with_torque else None
            taulim = [t * scale for t in spec["taulim"]] if with_torque else None
            sd, duration, elapsed, path, gp = solve(
                model, data, waypoints, ss, grid, spec["vlim"], spec["alim"], taulim
            )
            case = {
                "index": len(cases), "path": k, "waypoints": waypoints.tolist(),
                "ss": ss.tolist(), "N": grid, "torque_scale": scale,
                "taulim": taulim, "status": "ok" if sd is not None else "infeasible",
                "duration": duration, "sd": None if sd is None else sd.tolist(),
                "seconds": elapsed,
            }
            if sd is not None:
                keep = 50 if k == 0 and with_torque else 0
                over, samples = overshoot(
                    model, data, path, gp, sd, spec["vlim"], spec["alim"], taulim, keep
                )
                case["overshoot"] = over
                if samples is not None:
                    case["samples_every"] = keep
                    case["samples"] = samples
            if with_torque and grid == 100:
                times.append(elapsed)
            cases.append(case)
    convergence = convergence_block(model, data, spec, rng)
    feasible = sum(c["status"] == "ok" for c in cases)
    print(f"{robot}: {len(cases)} cases, {feasible} feasible; toppra with torque, N = 100: "
          f"median {1e3 * np.median(times):.2f} ms per path")
    return {
        "generator": "tools/toppra/generate.py",
        "versions": {"toppra": importlib.metadata.version("toppra"), "pin": pin.__version__,
                     "numpy": np.__version__},
        "robot": robot, "urdf": spec["urdf"],
        "urdf_sha256": hashlib.sha256(urdf.read_bytes()).hexdigest(),
        "locked_joints": spec["locked"], "seed": seed,
        "vlim": spec["vlim"], "alim": spec["alim"], "taulim_rated": spec["taulim"],
        "sample_dt": SAMPLE_DT,
        "timing": {"what": "toppra per path, constraints to parameterisation, torque limits, N = 100",
                   "median_ms": 1e3 * float(np.median(times)), "paths": len(times)},
        "convergence": convergence,
        "cases": cases,
    }


def convergence_block(model, data, spec, rng):
    """One path with torque limits at growing N: toppra's overshoot between grid points."""
    waypoints, ss = draw_path(rng, model, 0)
    taulim = [0.6 * t for t in spec["taulim"]]
    out = {"waypoints": waypoints.tolist(), "ss": ss.tolist(), "taulim": taulim, "runs": []}
    for grid in CONVERGENCE_GRIDS:
        sd, duration, _, path, gp = solve(
            model, data, waypoints, ss, grid, spec["vlim"], spec["alim"], taulim
        )
        run = {"N": grid, "duration": duration}
        if sd is not None:
            run["overshoot"], _ = overshoot(
                model, data, path, gp, sd, spec["vlim"], spec["alim"], taulim
            )
        out["runs"].append(run)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--paths", type=int, default=200)
    parser.add_argument("--seed", type=int, default=21)
    parser.add_argument("--out", default=str(ROOT / "tests/data/topp"))
    args = parser.parse_args()
    for i, robot in enumerate(ROBOTS):
        doc = generate(robot, args.paths, args.seed + i)
        out = pathlib.Path(args.out) / f"toppra_{robot}.json"
        out.write_text(json.dumps(doc, separators=(",", ":")) + "\n")
        print(f"wrote {out} ({out.stat().st_size // 1024} KiB)")


if __name__ == "__main__":
    main()
