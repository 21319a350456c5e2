#!/usr/bin/env python3
"""Recompute arkad's reference files (tests/data/reference/) or write one for a new robot.

Modes (see README.md next to this script):

  generate.py recompute FILE.json [--out NEW.json] [--compare]
      Reads a committed `pinocchio_*.json` (Pinocchio) or `rtb_*.json` (Robotics Toolbox)
      file, recomputes every quantity at the states it stores (q, qd, qdd, tau per sample) and
      writes a file of the same format. --compare prints, per quantity, the largest difference
      from the committed values.

  generate.py new --urdf PATH --ee FRAME [--lock JOINT ...] [--name NAME]
                  [--samples N] [--seed S] [--tau-range R] --out NEW.json
      Builds a Pinocchio model of a URDF robot, reduced to the chain from the root to FRAME
      (joints off the chain, and any --lock joint, locked at 0), draws N states as the
      committed files do and writes a `pinocchio_<name>.json`.

Floats are written with Python's repr (json.dumps), the shortest decimal that round-trips.
"""

import argparse
import hashlib
import json
import math
import os
import sys
import zlib

import numpy as np

# Paths inside reference files are relative to tests/data/ (the folder above reference/).
DATA_DIR = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data"))

PINOCCHIO_CONVENTIONS = {
    "units": "SI: m, kg, s, rad, N, N*m",
    "matrices": "row-major nested lists",
    "ee_pose": "4x4 homogeneous world_T_ee of ee_frame (data.oMf)",
    "joint_poses": "4x4 world_T_joint (data.oMi) for each joint in joint_names order, joint frame = URDF child-link frame, after the joint motion",
    "jacobian": "6 x n geometric Jacobian of ee_frame, LOCAL_WORLD_ALIGNED: rows 0-2 = linear velocity of the ee_frame origin in world axes, rows 3-5 = angular velocity in world axes",
    "jacobian_dot": "6 x n time derivative of 'jacobian' at (q, qd) (getFrameJacobianTimeVariation, LOCAL_WORLD_ALIGNED)",
    "M": "joint-space inertia (crba), symmetrised from the upper triangle",
    "rnea": "tau = M qdd + C qd + g, rigid bodies only",
    "g": "generalized gravity, = rnea(q, 0, 0)",
    "h": "nonlinear effects C(q,qd) qd + g(q)",
    "C": "Pinocchio's Coriolis matrix (computeCoriolisMatrix): C qd = h - g and dM/dt = C + C^T",
    "aba": "forward dynamics qdd = M^-1 (tau - h)",
    "manipulability": "product of the min(6,n) singular values of 'jacobian' (= sqrt(det(J J^T)) for n >= 6)",
    "singular_values": "singular values of 'jacobian', descending",
    "not_modelled": "URDF <dynamics damping/friction>, rotor inertia/armature, joint limits: none enter any quantity",
}

GRAVITY = [0.0, 0.0, -9.81]


def tolist(a):
    """A numpy array or scalar as plain Python floats (json writes them with repr)."""
    return np.asarray(a, dtype=float).tolist()


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


# ---------------------------------------------------------------------------------------------
# Pinocchio (URDF robots)
# ---------------------------------------------------------------------------------------------


def pinocchio_model(urdf_path, ee_frame, locked):
    """The reduced model (joints in `locked` frozen at their values) and its EE frame id."""
    import pinocchio as pin

    full = pin.buildModelFromUrdf(urdf_path)
    q_ref = pin.neutral(full)
    lock_ids = []
    for name, value in locked.items():
        jid = full.getJointId(name)
        if jid >= full.njoints:
            sys.exit(f"no joint {name!r} to lock in {urdf_path}")
        q_ref[full.joints[jid].idx_q] = value
        lock_ids.append(jid)
    model = pin.buildReducedModel(full, sorted(lock_ids), q_ref) if lock_ids else full
    model.gravity.linear = np.array(GRAVITY)
    if not model.existFrame(ee_frame):
        sys.exit(f"no frame {ee_frame!r} in {urdf_path}")
    if model.nq != model.nv or model.nv != model.njoints - 1:
        sys.exit("only 1-DOF joints (revolute, prismatic) are supported: continuous or "
                 "floating joints have nq != nv")
    return model, model.getFrameId(ee_frame)


def off_chain_joints(urdf_path, ee_frame):
    """Joints of the URDF that are not on the chain from the root to `ee_frame`."""
    import pinocchio as pin

    full = pin.buildModelFromUrdf(urdf_path)
    if not full.existFrame(ee_frame):
        sys.exit(f"no frame {ee_frame!r} in {urdf_path}")
    on_chain = set(full.supports[full.frames[full.getFrameId(ee_frame)].parentJoint])
    return [full.names[j] for j in range(1, full.njoints) if j not in on_chain]


def pinocchio_header(model, fid, robot, urdf_rel, urdf_origin, locked, sampling):
    import pinocchio as pin

    frame = model.frames[fid]
    joints = []
    for j in range(1, model.njoints):
        iq, iv = model.joints[j].idx_q, model.joints[j].idx_v
        joints.append({
            "name": model.names[j],
            "pinocchio_type": model.joints[j].shortname(),
            "parent": model.names[model.parents[j]],
            "lower": float(model.lowerPositionLimit[iq]),
            "upper": float(model.upperPositionLimit[iq]),
            "effort": float(model.effortLimit[iv]),
            "velocity": float(model.velocityLimit[iv]),
        })
    return {
        "robot": robot,
        "urdf": urdf_rel,
        "urdf_sha256": sha256(os.path.join(DATA_DIR, urdf_rel)),
        "urdf_origin": urdf_origin,
        "ee_frame": frame.name,
        "ee_parent_joint": model.names[frame.parentJoint],
        "ee_frame_in_parent_joint": tolist(frame.placement.homogeneous),
        "n_joints": model.nv,
        "joint_names": list(model.names[1:]),
        "joints": joints,
        "locked_joints": locked,
        "gravity": GRAVITY,
        "source": f"pinocchio {pin.__version__}",
        "conventions": PINOCCHIO_CONVENTIONS,
        "sampling": sampling,
    }


def pinocchio_sample(model, data, fid, q, qd, qdd, tau):
    import pinocchio as pin

    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    q, qd, qdd, tau = (np.asarray(v, dtype=float) for v in (q, qd, qdd, tau))
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    ee_pose = data.oMf[fid].homogeneous.copy()
    joint_poses = [data.oMi[j].homogeneous.copy() for j in range(1, model.njoints)]
    jac = pin.computeFrameJacobian(model, data, q, fid, lwa).copy()
    pin.computeJointJacobiansTimeVariation(model, data, q, qd)
    pin.updateFramePlacements(model, data)
    jac_dot = pin.getFrameJacobianTimeVariation(model, data, fid, lwa).copy()
    m = pin.crba(model, data, q).copy()
    m = np.triu(m) + np.triu(m, 1).T
    rnea = pin.rnea(model, data, q, qd, qdd).copy()
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    h = pin.nonLinearEffects(model, data, q, qd).copy()
    c = pin.computeCoriolisMatrix(model, data, q, qd).copy()
    aba = pin.aba(model, data, q, qd, tau).copy()
    sv = np.linalg.svd(jac, compute_uv=False)[: min(6, model.nv)]
    return {
        "q": tolist(q), "qd": tolist(qd), "qdd": tolist(qdd), "tau": tolist(tau),
        "ee_pose": tolist(ee_pose),
        "joint_poses": [tolist(t) for t in joint_poses],
        "jacobian": tolist(jac),
        "jacobian_dot": tolist(jac_dot),
        "M": tolist(m), "rnea": tolist(rnea), "g": tolist(g), "h": tolist(h), "C": tolist(c),
        "aba": tolist(aba),
        "manipulability": float(np.prod(sv)),
        "singular_values": tolist(sv),
    }


def recompute_pinocchio(ref):
    urdf = os.path.join(DATA_DIR, ref["urdf"])
    model, fid = pinocchio_model(urdf, ref["ee_frame"], ref["locked_joints"])
    if list(model.names[1:]) != ref["joint_names"]:
        sys.exit(f"joint order differs: {list(model.names[1:])} vs {ref['joint_names']}")
    data = model.createData()
    out = pinocchio_header(model, fid, ref["robot"], ref["urdf"], ref["urdf_origin"],
                           ref["locked_joints"], ref["sampling"])
    out["samples"] = [pinocchio_sample(model, data, fid, s["q"], s["qd"], s["qdd"], s["tau"])
                      for s in ref["samples"]]
    return out


def new_pinocchio(args):
    urdf = os.path.abspath(args.urdf)
    try:
        urdf_rel = os.path.relpath(urdf, DATA_DIR)
    except ValueError:
        urdf_rel = urdf
    if urdf_rel.startswith(".."):
        sys.exit(f"copy the URDF into {DATA_DIR} first (reference files name it relative to it)")
    robot = args.name or os.path.splitext(os.path.basename(urdf))[0]
    lock = sorted(set(off_chain_joints(urdf, args.ee)) | set(args.lock))
    locked = {name: 0.0 for name in lock}
    model, fid = pinocchio_model(urdf, args.ee, locked)
    data = model.createData()
    lower, upper = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    unlimited = [model.names[j + 1] for j in range(model.nv) if not lower[j] < upper[j]]
    q_note = "uniform in [lower, upper] of 'joints'"
    if unlimited:
        q_note += f"; U[-pi, pi] for joints without URDF limits: {unlimited}"
    for j in range(model.nv):
        if not lower[j] < upper[j]:
            lower[j], upper[j] = -math.pi, math.pi
    sampling = {
        "seed": args.seed,
        "rng": "numpy.random.default_rng([seed, zlib.crc32(robot)]); per sample q, qd, qdd, tau",
        "q": q_note,
        "qd": [-2.0, 2.0],
        "qdd": [-5.0, 5.0],
        "tau": [-args.tau_range, args.tau_range],
    }
    out = pinocchio_header(model, fid, robot, urdf_rel, args.origin, locked, sampling)
    rng = np.random.default_rng([args.seed, zlib.crc32(robot.encode())])
    n = model.nv
    samples = []
    for _ in range(args.samples):
        q = rng.uniform(lower, upper)
        qd = rng.uniform(-2.0, 2.0, n)
        qdd = rng.uniform(-5.0, 5.0, n)
        tau = rng.uniform(-args.tau_range, args.tau_range, n)
        samples.append(pinocchio_sample(model, data, fid, q, qd, qdd, tau))
    out["samples"] = samples
    return out


# ---------------------------------------------------------------------------------------------
# Robotics Toolbox (DH robots)
# ---------------------------------------------------------------------------------------------


def rtb_robot(model_expr):
    """The toolbox model named by a file's `model` field, e.g. `roboticstoolbox.models.DH.Puma560()`."""
    import roboticstoolbox as rtb

    prefix = "roboticstoolbox.models.DH."
    if not (model_expr.startswith(prefix) and model_expr.endswith("()")):
        sys.exit(f"unknown model {model_expr!r}")
    robot = getattr(rtb.models.DH, model_expr[len(prefix):-2])()
    robot.gravity = np.array(GRAVITY)
    return robot


def rigid_copy(robot):
    """The same model with motor inertia and friction removed (Jm = B = Tc = 0)."""
    r = robot.nofriction(coulomb=True, viscous=True)
    for link in r.links:
        link.Jm = 0.0
    r.gravity = robot.gravity
    return r


def rtb_sample(robot, rigid, has_dynamics, q, qd, qdd, tau):
    q, qd, qdd, tau = (np.asarray(v, dtype=float) for v in (q, qd, qdd, tau))
    out = {
        "q": tolist(q), "qd": tolist(qd), "qdd": tolist(qdd), "tau": tolist(tau),
        "fkine": tolist(robot.fkine(q).A),
        "jacob0": tolist(robot.jacob0(q)),
        "manipulability": float(robot.manipulability(q, method="yoshikawa", axes="all")),
    }
    if has_dynamics:
        out.update({
            "M": tolist(robot.inertia(q)),
            "M_rigid": tolist(rigid.inertia(q)),
            "rne": tolist(robot.rne(q, qd, qdd)),
            "rne_rigid": tolist(rigid.rne(q, qd, qdd)),
            "gravload": tolist(robot.gravload(q)),
            "coriolis": tolist(rigid.coriolis(q, qd)),
            "friction": tolist(robot.friction(qd)),
            "accel": tolist(robot.accel(q, qd, tau)),
            "accel_rigid": tolist(rigid.accel(q, qd, tau)),
        })
    return out


def recompute_ikine_a(robot, ikine):
    poses = []
    for p in ikine["poses"]:
        from spatialmath import SE3

        pose = SE3(np.array(p["pose"]), check=False)
        solutions = []
        for s in p["solutions"]:
            sol = robot.ikine_a(pose, config=s["config"])
            q = np.asarray(sol.q, dtype=float)
            # Wrap only what lies outside [-pi, pi): a modulo would move in-range values by an ulp.
            q = np.where(q >= math.pi, q - 2 * math.pi, np.where(q < -math.pi, q + 2 * math.pi, q))
            # Sum of squared differences of the 4x4 matrices: a check, not compared.
            residual = float(np.sum((robot.fkine(q).A - pose.A) ** 2))
            qlim = robot.qlim
            within = bool(np.all((q >= qlim[0]) & (q <= qlim[1])))
            solutions.append({"config": s["config"], "success": bool(sol.success),
                              "q": tolist(q), "residual": residual, "within_qlim": within})
        poses.append({**p, "solutions": solutions})
    return {**ikine, "poses": poses}


def recompute_rtb(ref):
    import roboticstoolbox as rtb
    import spatialmath

    robot = rtb_robot(ref["model"])
    rigid = rigid_copy(robot)
    out = {k: v for k, v in ref.items() if k not in ("samples", "ikine_a")}
    out["base"] = tolist(robot.base.A)
    out["tool"] = tolist(robot.tool.A)
    out["source"] = f"roboticstoolbox-python {rtb.__version__}, spatialmath-python {spatialmath.__version__}"
    out["samples"] = [rtb_sample(robot, rigid, ref["has_dynamics"],
                                 s["q"], s["qd"], s["qdd"], s["tau"]) for s in ref["samples"]]
    if "ikine_a" in ref:
        out["ikine_a"] = recompute_ikine_a(robot, ref["ikine_a"])
    return out


# ---------------------------------------------------------------------------------------------
# Comparison and entry point
# ---------------------------------------------------------------------------------------------


def compare(old, new):
    """Largest absolute and relative difference per per-sample quantity; returns the worst."""
    worst = 0.0
    keys = [k for k in old["samples"][0] if k not in ("q", "qd", "qdd", "tau")]
    for k in keys:
        a = np.array([np.asarray(s[k], dtype=float) for s in old["samples"]])
        b = np.array([np.asarray(s[k], dtype=float) for s in new["samples"]])
        diff = np.abs(a - b)
        rel = float(np.max(diff / np.maximum(1.0, np.abs(a))))
        worst = max(worst, rel)
        print(f"  {k:16s} max |diff| {float(np.max(diff)):.3e}   max |diff|/max(1,|x|) {rel:.3e}")
    if "ikine_a" in old:
        ik_worst = 0.0
        for po, pn in zip(old["ikine_a"]["poses"], new["ikine_a"]["poses"]):
            for so, sn in zip(po["solutions"], pn["solutions"]):
                # Modulo 2*pi: the committed files hold some angles of exactly +pi, the wrap
                # here gives -pi for them; both are the same joint position.
                e = np.array(so["q"]) - np.array(sn["q"])
                d = float(np.max(np.abs(np.arctan2(np.sin(e), np.cos(e)))))
                ik_worst = max(ik_worst, d)
        worst = max(worst, ik_worst)
        print(f"  ikine_a q        max |diff| modulo 2 pi {ik_worst:.3e}")
    return worst


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="mode", required=True)
    rec = sub.add_parser("recompute", help="recompute a committed reference file")
    rec.add_argument("file")
    rec.add_argument("--out", help="where to write the recomputed file")
    rec.add_argument("--compare", action="store_true",
                     help="print the difference from the committed values")
    new = sub.add_parser("new", help="write a Pinocchio reference file for a new URDF robot")
    new.add_argument("--urdf", required=True, help="URDF inside tests/data/")
    new.add_argument("--ee", required=True, help="end-effector frame (link) name")
    new.add_argument("--lock", nargs="*", default=[], help="more joints to lock at 0")
    new.add_argument("--name", help="robot name (default: the URDF file's stem)")
    new.add_argument("--origin", default="", help="where the URDF came from (urdf_origin)")
    new.add_argument("--samples", type=int, default=20)
    new.add_argument("--seed", type=int, default=1)
    new.add_argument("--tau-range", type=float, default=10.0,
                     help="tau is uniform in [-R, R] (the committed files use 10)")
    new.add_argument("--out", required=True)
    args = parser.parse_args()

    if args.mode == "recompute":
        with open(args.file) as f:
            ref = json.load(f)
        if "urdf" in ref and "joint_names" in ref:
            out = recompute_pinocchio(ref)
        elif "links" in ref and "model" in ref:
            out = recompute_rtb(ref)
        else:
            sys.exit(f"{args.file}: neither a pinocchio_*.json nor an rtb_*.json file")
        if args.compare:
            print(f"{args.file}:")
            print(f"  worst relative difference {compare(ref, out):.3e}")
        if args.out:
            with open(args.out, "w") as f:
                json.dump(out, f, indent=1)
                f.write("\n")
    else:
        out = new_pinocchio(args)
        with open(args.out, "w") as f:
            json.dump(out, f, indent=1)
            f.write("\n")


if __name__ == "__main__":
    main()
