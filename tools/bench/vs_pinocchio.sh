#!/usr/bin/env bash
# Times arkad and Pinocchio in alternating rounds, both pinned to one core, and prints the
# median over the rounds of the same-round ratio arkad / Pinocchio for each kernel.
#
#   bash tools/bench/vs_pinocchio.sh                 # 3 rounds, panda ur5 iiwa
#   ROUNDS=5 ROBOTS="panda ur5" ITERS=50000 bash tools/bench/vs_pinocchio.sh
#
# Why alternating rounds: this kind of VM drifts 20-40 % between runs, so a ratio is only
# meaningful between figures taken minutes apart; each round runs arkad then Pinocchio (the
# order alternates every round) and the ratio of that round is kept, never a ratio of
# medians over different times.
#
# Pinocchio is built (once, about 5 minutes) by ../shared/peers/pinocchio/run.sh (PEER_DIR
# overrides where that harness lives); arkad is the release binary built here.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
PEER_DIR=${PEER_DIR:-$ROOT/../shared/peers/pinocchio}
BUILD=${BUILD_DIR:-$ROOT/target/peers}
ROUNDS=${ROUNDS:-3}
ROBOTS=${ROBOTS:-"panda ur5 iiwa"}
ITERS=${ITERS:-20000}
REPS=${REPS:-3}
CPU=${PIN_CPU:-1}
ARKAD=${ARKAD:-$ROOT/target/release/arkad}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

if [ ! -x "$ARKAD" ]; then
  (cd "$ROOT" && cargo build --release -p arkad-cli)
fi
# Builds the peer if needed (a short run); its own timings of this call are discarded.
BUILD_DIR="$BUILD" ITERS=100 REPS=1 bash "$PEER_DIR/run.sh" >/dev/null

run_arkad() {
  for r in $ROBOTS; do
    taskset -c "$CPU" "$ARKAD" bench "$r" --iters "$ITERS" --reps "$REPS" --ik-targets 0 --json \
      | python3 -c 'import json,sys; d=json.load(sys.stdin)
for k,v in d["ns_per_call"].items(): print(d["robot"], k, v)'
  done
}
run_pinocchio() {
  # run.sh pins to $PIN_CPU itself and prints "| label | robot | algorithm | median | min | max |".
  BUILD_DIR="$BUILD" ITERS="$ITERS" REPS="$REPS" PIN_CPU="$CPU" bash "$PEER_DIR/run.sh" 2>/dev/null \
    | awk -F'|' 'NF > 6 && $5 ~ /[0-9]/ {gsub(/^ +| +$/, "", $3); gsub(/^ +| +$/, "", $4); gsub(/ /, "", $5); print $3 "\t" $4 "\t" $5}'
}

for round in $(seq 1 "$ROUNDS"); do
  echo "# round $round of $ROUNDS (load: $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  if [ $((round % 2)) -eq 1 ]; then
    run_arkad >"$OUT/arkad.$round"; run_pinocchio >"$OUT/pin.$round"
  else
    run_pinocchio >"$OUT/pin.$round"; run_arkad >"$OUT/arkad.$round"
  fi
done

python3 - "$OUT" "$ROUNDS" <<'PY'
import statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
# arkad key -> Pinocchio row (tests/data/peers/README.md: the same work on both sides).
PEER = {
    "fk": "fk",
    "jacobian": "frameJac(LWA) only",  # computeFrameJacobian(q, …): its own kinematics pass, as arkad's key
    "rnea": "rnea",
    "nle": "nonLinearEffects",
    "gravity": "computeGeneralizedGravity",
    "crba": "crba(LOCAL) [default]",
    "aba": "aba(WORLD)",
    "minv": "computeMinverse",
}
ratios, times = {}, {}
for r in range(1, rounds + 1):
    arkad, pin = {}, {}
    for line in open(f"{out}/arkad.{r}"):
        robot, key, ns = line.split()
        arkad[(robot, key)] = float(ns)
    for line in open(f"{out}/pin.{r}"):
        robot, algo, ns = line.rstrip("\n").split("\t")
        pin[(robot, algo)] = float(ns)
    for (robot, key), ns in arkad.items():
        p = pin.get((robot, PEER.get(key, "")))
        if p:
            ratios.setdefault((robot, key), []).append(ns / p)
            times.setdefault((robot, key), []).append((ns, p))
robots = sorted({r for r, _ in ratios}, key=lambda r: ["panda", "ur5", "iiwa"].index(r) if r in ["panda", "ur5", "iiwa"] else 9)
print(f"median of {rounds} same-round ratios arkad / Pinocchio (ns: arkad, Pinocchio medians)")
print("| key | " + " | ".join(robots) + " |")
print("|---|" + "---:|" * len(robots))
for key in PEER:
    cells = []
    for robot in robots:
        rs = ratios.get((robot, key))
        if not rs:
            cells.append("-")
            continue
        a = statistics.median(t[0] for t in times[(robot, key)])
        p = statistics.median(t[1] for t in times[(robot, key)])
        cells.append(f"{statistics.median(rs):.2f} ({a:.0f}, {p:.0f})")
    print(f"| {key} | " + " | ".join(cells) + " |")
PY
