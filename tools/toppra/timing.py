#!/usr/bin/env python3
"""Same-run speed of arkad's TOPP-RA against toppra 0.6.10 on the same paths.

The case is the `topp` entry of `arkad bench`: 20 panda paths of 5 waypoints, N = 100 grid
intervals, joint velocity, acceleration and torque limits (60 % of rated), rigid-body
dynamics; `arkad bench panda --only topp --json` prints the figure and the case (waypoints
and limits), and this script solves the very same problems with toppra, set up as
generate.py does (natural spline, collocation, seidel, ParametrizeConstAccel; Pinocchio's
RNEA for the torques).

Rounds alternate: arkad's benchmark (a subprocess), then toppra over the pool; both pinned to
one core (`taskset -c 1` for arkad, `sched_setaffinity` for this process), so that the VM's
drift affects both alike. Each toppra figure is the median over the pool of the time from
building the constraints to the parameterisation (the spline, like arkad's `JointPath`, is
built outside the timing). Prints each round's two figures and ratio, then the median ratio.

Usage (from the workspace root, the venv of tests/data/topp/README.md):
  cargo build --release -p arkad-cli
  target/toppra-venv/bin/python tools/toppra/timing.py            # --rounds 5 --cpu 1
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import time

import numpy as np
import pinocchio as pin
import toppra
import toppra.algorithm as algo
import toppra.constraint as constraint

from generate import COLLOCATION, load

ROOT = pathlib.Path(__file__).resolve().parents[2]


def arkad_round(binary, cpu, reps):
    """One `arkad bench --only topp` run: (ns per call, the case it timed)."""
    out = subprocess.run(
        ["taskset", "-c", str(cpu), str(binary), "bench", "panda", "--only", "topp",
         "--json", "--reps", str(reps)],
        check=True, capture_output=True, text=True,
    ).stdout
    topp = json.loads(out)["topp"]
    return topp["ns_per_call"], topp["case"]


def toppra_problem(waypoints, case):
    """The spline and grid of one path (built outside the timing); s_k = k/(n-1) as arkad's."""
    ss = np.linspace(0.0, 1.0, len(waypoints))
    path = toppra.SplineInterpolator(ss, np.array(waypoints), bc_type="natural")
    return path, np.linspace(0.0, 1.0, case["grid"] + 1)


def toppra_solve(model, data, path, gridpoints, case):
    """Constraints to parameterisation, as generate.py's solve; returns sd (or None)."""
    vl = np.array([[-v, v] for v in case["vlim"]])
    al = np.array([[-a, a] for a in case["alim"]])
    tl = np.array([[-t, t] for t in case["taulim"]])

    def inv_dyn(q, qd, qdd):
        return pin.rnea(model, data, q, qd, qdd)

    cons = [
        constraint.JointVelocityConstraint(vl),
        constraint.JointAccelerationConstraint(al, discretization_scheme=COLLOCATION),
        constraint.JointTorqueConstraint(
            inv_dyn, tl, np.zeros(model.nq), discretization_scheme=COLLOCATION
        ),
    ]
    instance = algo.TOPPRA(
        cons, path, gridpoints=gridpoints, solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)
    return sd


def toppra_round(model, data, problems, case, repeats):
    """Median seconds per path over the pool, each path timed `repeats` times (best kept)."""
    per_path = []
    for path, gridpoints in problems:
        best = float("inf")
        for _ in range(repeats):
            start = time.perf_counter()
            toppra_solve(model, data, path, gridpoints, case)
            best = min(best, time.perf_counter() - start)
        per_path.append(best)
    return statistics.median(per_path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--cpu", type=int, default=1)
    parser.add_argument("--reps", type=int, default=5, help="arkad bench --reps")
    parser.add_argument("--repeats", type=int, default=3, help="toppra timings per path")
    parser.add_argument("--binary", default=str(ROOT / "target/release/arkad"))
    args = parser.parse_args()
    os.sched_setaffinity(0, {args.cpu})
    model, _ = load("panda")
    data = model.createData()
    _, case = arkad_round(args.binary, args.cpu, 1)
    problems = [toppra_problem(w, case) for w in case["paths"]]
    feasible = sum(toppra_solve(model, data, p, g, case) is not None for p, g in problems)
    print(f"{len(problems)} panda paths, N = {case['grid']}: toppra finds {feasible} "
          f"feasible, arkad {case['feasible']}")
    ratios = []
    for r in range(args.rounds):
        ns, _ = arkad_round(args.binary, args.cpu, args.reps)
        seconds = toppra_round(model, data, problems, case, args.repeats)
        ratio = seconds * 1e9 / ns
        ratios.append(ratio)
        print(f"round {r + 1}: arkad {ns / 1e3:9.1f} µs   toppra {seconds * 1e3:8.3f} ms   "
              f"ratio {ratio:7.1f}")
    print(f"median ratio toppra / arkad: {statistics.median(ratios):.1f} "
          f"(min {min(ratios):.1f}, max {max(ratios):.1f}) over {args.rounds} rounds")


if __name__ == "__main__":
    main()
