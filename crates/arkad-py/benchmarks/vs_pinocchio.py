"""arkad's Python bindings against Pinocchio's, per call from Python with NumPy in and out.

    python3 crates/arkad-py/benchmarks/vs_pinocchio.py [--robots panda,ur5,iiwa] [--calls 20000]
        [--batch 100000] [--rounds 7] [--pin-cpu 1]

Run with any python3: the script makes its own venv under target/python/bench, installs
pin==4.1.0, numpy and this package (pip install ./crates/arkad-py) into it, and re-runs itself
there. Rigid-body dynamics on both sides (rigid=True; Pinocchio models no drives). Single calls:
m.fk vs forwardKinematics + updateFramePlacement + .homogeneous, m.jacobian vs
computeFrameJacobian(LOCAL_WORLD_ALIGNED), m.rnea vs rnea, m.aba vs aba. Batches: fk_batch,
jacobian_batch, rnea_batch, aba_batch over N configurations vs a Python loop over the same
Pinocchio calls. Each measurement alternates arkad and Pinocchio in rounds (this VM drifts
20-40 % and is shared): the table gives each side's best round, the ratio of those bests and
the median of the rounds' own ratios, arkad time / Pinocchio time, and the speed-up that
median means. The single calls run pinned to one core (--pin-cpu, -1 for none); the batches
use every core (rayon's pool starts before the pinning). The load average is printed before
and after.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[3]
VENV = ROOT / "target" / "python" / "bench"
PIN = "pin==4.1.0"


def ensure_venv():
    """Re-executes this script inside its own venv, creating it on first use."""
    python = VENV / "bin" / "python"
    if pathlib.Path(sys.prefix).resolve() == VENV.resolve():
        return
    if not python.exists():
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
    pip = [str(python), "-m", "pip", "install", "-q", "--disable-pip-version-check"]
    subprocess.run(pip + [PIN, "numpy"], check=True)
    env = dict(os.environ, CARGO_TARGET_DIR=str(ROOT / "target" / "python" / "cargo"))
    subprocess.run(pip + ["--force-reinstall", "--no-deps", str(ROOT / "crates" / "arkad-py")],
                   check=True, env=env)
    os.execv(str(python), [str(python), __file__] + sys.argv[1:])


def rounds_of(rounds, fns):
    """Alternates the functions `rounds` times; the times (s) of each round, one per function."""
    times = []
    for _ in range(rounds):
        row = []
        for f in fns:
            t0 = time.perf_counter()
            f()
            row.append(time.perf_counter() - t0)
        times.append(row)
    return times


def summary(times, count):
    """Best time per call of each side, the ratio of the bests and the median round ratio."""
    ours, theirs = min(t[0] for t in times) / count, min(t[1] for t in times) / count
    return ours, theirs, ours / theirs, statistics.median(t[0] / t[1] for t in times)


def models(robot):
    import numpy as np
    import pinocchio as pin

    import arkad

    with open(ROOT / "tests" / "data" / "reference" / f"pinocchio_{robot}.json") as f:
        ref = json.load(f)
    urdf = str(ROOT / "tests" / "data" / ref["urdf"])
    full = pin.buildModelFromUrdf(urdf)
    locked = [full.getJointId(n) for n in ref.get("locked_joints", [])]
    model = pin.buildReducedModel(full, locked, pin.neutral(full)) if locked else full
    fid = model.getFrameId(ref["ee_frame"])
    m = arkad.Model.from_urdf(urdf, ee=ref["ee_frame"])
    assert m.nq == model.nq, (m.nq, model.nq)
    return m, model, model.createData(), fid, np


def run(robot, calls, batch, rounds, pin_cpu):
    import pinocchio as pin

    m, model, data, fid, np = models(robot)
    rng = np.random.default_rng(1)
    n = m.nq
    Q = rng.uniform(m.lower, m.upper, size=(batch, n))
    V, A = rng.normal(size=(batch, n)), rng.normal(size=(batch, n))
    TAU = m.rnea_batch(Q, V, A, rigid=True)
    q, v, a, tau = Q[0], V[0], A[0], TAU[0]
    lwa = pin.LOCAL_WORLD_ALIGNED

    def pin_fk(q):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacement(model, data, fid)
        return data.oMf[fid].homogeneous

    def pin_jac(q):
        return pin.computeFrameJacobian(model, data, q, fid, lwa)

    # The two libraries agree before they are timed.
    assert np.allclose(m.fk(q), pin_fk(q), atol=1e-12)
    assert np.allclose(m.jacobian(q), pin_jac(q), atol=1e-12)
    assert np.allclose(m.rnea(q, v, a, rigid=True), pin.rnea(model, data, q, v, a), rtol=1e-9, atol=1e-9)
    assert np.allclose(m.aba(q, v, tau, rigid=True), pin.aba(model, data, q, v, tau), rtol=1e-9, atol=1e-9)

    def loop(f):
        return lambda: [f() for _ in range(calls)]

    single = [
        ("fk", loop(lambda: m.fk(q)), loop(lambda: pin_fk(q))),
        ("jacobian", loop(lambda: m.jacobian(q)), loop(lambda: pin_jac(q))),
        ("rnea", loop(lambda: m.rnea(q, v, a, rigid=True)), loop(lambda: pin.rnea(model, data, q, v, a))),
        ("aba", loop(lambda: m.aba(q, v, tau, rigid=True)), loop(lambda: pin.aba(model, data, q, v, tau))),
    ]
    rows = []
    everywhere = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    if pin_cpu >= 0 and everywhere is not None:
        os.sched_setaffinity(0, {pin_cpu})
    for name, ours, theirs in single:
        rows.append((robot, name) + summary(rounds_of(rounds, [ours, theirs]), calls))
    if everywhere is not None:
        os.sched_setaffinity(0, everywhere)
    batches = [
        ("fk_batch", lambda: m.fk_batch(Q), lambda: [pin_fk(Q[i]) for i in range(batch)]),
        ("jacobian_batch", lambda: m.jacobian_batch(Q), lambda: [pin_jac(Q[i]) for i in range(batch)]),
        ("rnea_batch", lambda: m.rnea_batch(Q, V, A, rigid=True),
         lambda: [pin.rnea(model, data, Q[i], V[i], A[i]) for i in range(batch)]),
        ("aba_batch", lambda: m.aba_batch(Q, V, TAU, rigid=True),
         lambda: [pin.aba(model, data, Q[i], V[i], TAU[i]) for i in range(batch)]),
    ]
    for name, ours, theirs in batches:
        rows.append((robot, name) + summary(rounds_of(rounds, [ours, theirs]), batch))
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--robots", default="panda,ur5,iiwa")
    p.add_argument("--calls", type=int, default=20000)
    p.add_argument("--batch", type=int, default=100000)
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--pin-cpu", type=int, default=1 if (os.cpu_count() or 1) > 1 else -1)
    args = p.parse_args()
    ensure_venv()
    import pinocchio as pin

    import arkad

    print(f"arkad {arkad.__version__}, Pinocchio {pin.__version__}, {os.cpu_count()} cores, "
          f"load {load()}; single calls x{args.calls} (pinned to cpu {args.pin_cpu}), "
          f"batches of {args.batch}, {args.rounds} alternating rounds")
    print(f"{'robot':<8} {'call':<15} {'arkad ns':>10} {'pin ns':>10} {'best':>6} {'median':>7} "
          f"{'speed-up':>9}")
    for robot in args.robots.split(","):
        for r, name, ours, theirs, best, median in run(robot, args.calls, args.batch, args.rounds,
                                                       args.pin_cpu):
            print(f"{r:<8} {name:<15} {ours * 1e9:>10.0f} {theirs * 1e9:>10.0f} {best:>6.2f} "
                  f"{median:>7.2f} {1 / median:>8.1f}x", flush=True)
    print(f"load {load()}")


def load():
    """The 1, 5 and 15 minute load averages."""
    return " ".join(f"{x:.1f}" for x in os.getloadavg()) if hasattr(os, "getloadavg") else "?"


if __name__ == "__main__":
    main()
