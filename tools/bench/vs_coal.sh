#!/usr/bin/env bash
# Times arkad's panda self-collision entries (`arkad bench` keys collision_check and
# collision_distance) and Pinocchio 4.1 + coal 3.0.3 doing the same work (vs_coal.cpp) in
# alternating rounds, both pinned to one core, and prints the median over the rounds of the
# same-round ratio arkad / coal for each key.
#
#   bash tools/bench/vs_coal.sh                  # 5 rounds
#   ROUNDS=7 ITERS=20000 bash tools/bench/vs_coal.sh
#   ARKAD=target/debug/arkad bash tools/bench/vs_coal.sh   # another arkad binary (default:
#                                                          # target/release/arkad, built if absent)
#
# Also REPS (timed loops per figure, 3), PIN_CPU (the core, 1), COAL_VENV, BUILD_DIR, CXX.
#
# The same work on both sides: the panda of example-robot-data (tests/data/robots), chain to
# panda_hand_tcp with the fingers locked at 0, its exact collision meshes (coal: BVHModel<OBBRSS>
# over the STL triangles; arkad: MeshMode::Exact), every pair of links on different joints minus
# the SRDF's disable_collisions (44 geometry pairs, 20 link pairs), configurations uniform
# within the joint limits (a seeded pool of 256 on each side), forward kinematics and placement
# included in every call. collision_check stops at the first collision; collision_distance
# answers every pair with its witness points.
#
# Why alternating rounds: this kind of VM drifts 20-40 % between runs, so a ratio is only
# meaningful between figures taken minutes apart; each round runs arkad then coal (the order
# alternates every round) and the ratio of that round is kept.
#
# Pinocchio and coal come from their PyPI wheels (pin 4.1.0 pulls libcoal 3.0.3; cmeel-eigen
# and cmeel-urdfdom-headers are header-only build dependencies), installed once into a venv
# under target/ (COAL_VENV overrides), and the harness is compiled against the headers and
# shared libraries they ship under site-packages/cmeel.prefix (about a minute).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
VENV=${COAL_VENV:-$ROOT/target/coal-venv}
BUILD=${BUILD_DIR:-$ROOT/target/coal}
ROUNDS=${ROUNDS:-5}
if [ "$ROUNDS" -lt 1 ]; then
  echo "ROUNDS must be at least 1 (got $ROUNDS)" >&2
  exit 2
fi
ITERS=${ITERS:-20000}
REPS=${REPS:-3}
CPU=${PIN_CPU:-1}
ARKAD=${ARKAD:-$ROOT/target/release/arkad}
CXX=${CXX:-g++}
DESC=$ROOT/tests/data/robots/example-robot-data/robots/panda_description
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
fi
if ! "$VENV/bin/python" -c 'import importlib.metadata as m; assert m.version("pin") == "4.1.0" and m.version("coal") == "3.0.3" and m.version("cmeel-eigen") == "3.4.1"' 2>/dev/null; then
  "$VENV/bin/pip" install -q --disable-pip-version-check pin==4.1.0 cmeel-eigen==3.4.1 cmeel-urdfdom-headers==3.0.0
fi
SITE=$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
P="$SITE/cmeel.prefix"
mkdir -p "$BUILD"
# The definitions the wheels' CMake targets export (pinocchioTargets.cmake, coalTargets.cmake).
DEFS="-DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
  -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -DPINOCCHIO_WITH_COLLISION -DPINOCCHIO_WITH_HPP_FCL
  -DCOAL_BACKWARD_COMPATIBILITY_WITH_HPP_FCL -DCOAL_HAS_OCTOMAP -DCOAL_HAVE_OCTOMAP -DOCTOMAP_MAJOR_VERSION=1 -DOCTOMAP_MINOR_VERSION=10 -DOCTOMAP_PATCH_VERSION=0
  -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0"
INC="-isystem $P/include -isystem $P/include/eigen3 -isystem $P/include/urdfdom_headers"
LIBS="-L$P/lib -L$P/lib64 -Wl,-rpath,$P/lib -Wl,-rpath,$P/lib64 -lpinocchio_parsers -lpinocchio_collision -lpinocchio_default -lcoal -lboost_serialization -lboost_filesystem"
PEER="$BUILD/vs_coal"
if [ ! -x "$PEER" ] || [ "$ROOT/tools/bench/vs_coal.cpp" -nt "$PEER" ]; then
  echo "# building $PEER" >&2
  # shellcheck disable=SC2086
  "$CXX" -std=c++17 -O3 -DNDEBUG -w $DEFS $INC "$ROOT/tools/bench/vs_coal.cpp" -o "$PEER" $LIBS
fi
if [ ! -x "$ARKAD" ]; then
  (cd "$ROOT" && cargo build --release -p arkad-cli)
fi

run_arkad() {
  taskset -c "$CPU" "$ARKAD" bench "$DESC/urdf/panda.urdf" --ee panda_hand_tcp \
    --iters "$ITERS" --reps "$REPS" --ik-targets 0 --json \
    | python3 -c 'import json,sys; d=json.load(sys.stdin)["ns_per_call"]
for k in ("collision_check", "collision_distance"): print(k, d[k])'
}
run_coal() {
  taskset -c "$CPU" "$PEER" "$DESC/urdf/panda.urdf" "$DESC/srdf/panda.srdf" "$ROOT/tests/data/robots" \
    --iters "$ITERS" --reps "$REPS" --pool 256 --seed 20
}

for round in $(seq 1 "$ROUNDS"); do
  echo "# round $round of $ROUNDS (load: $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  if [ $((round % 2)) -eq 1 ]; then
    run_arkad >"$OUT/arkad.$round"; run_coal >"$OUT/coal.$round"
  else
    run_coal >"$OUT/coal.$round"; run_arkad >"$OUT/arkad.$round"
  fi
done

python3 - "$OUT" "$ROUNDS" <<'PY'
import statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
ratios, times, extra = {}, {}, {}
for r in range(1, rounds + 1):
    arkad = dict((k, float(v)) for k, v in (l.split() for l in open(f"{out}/arkad.{r}")))
    coal = dict((k, float(v)) for k, v in (l.split() for l in open(f"{out}/coal.{r}")))
    extra = coal
    for key, ns in arkad.items():
        ratios.setdefault(key, []).append(ns / coal[key])
        times.setdefault(key, []).append((ns, coal[key]))
print(f"panda self-collision, exact meshes, {int(extra['pairs'])} geometry pairs; coal's pool collides in {100 * extra['colliding_fraction']:.1f} % of configurations")
print(f"median of {rounds} same-round ratios arkad / (Pinocchio + coal), with the median ns per call of each")
print("| key | arkad (µs) | Pinocchio + coal (µs) | arkad / coal |")
print("|---|---:|---:|---:|")
for key in ("collision_check", "collision_distance"):
    a = statistics.median(t[0] for t in times[key]) / 1e3
    c = statistics.median(t[1] for t in times[key]) / 1e3
    print(f"| {key} | {a:.2f} | {c:.2f} | {statistics.median(ratios[key]):.4f} |")
PY
