#!/usr/bin/env bash
# Times arkad's OTG and Ruckig's C++ core on the same problem files in alternating rounds, both
# pinned to one core, and prints the median over the rounds of the same-round ratio
# arkad / Ruckig for each file.
#
#   bash tools/bench/vs_ruckig.sh                    # 5 rounds, 5 loops each
#   ROUNDS=7 REPS=3 bash tools/bench/vs_ruckig.sh
#
# The problem files (10 000 7-joint problems: state to state and rest to rest) and the C++
# harness come from ../shared/peers/ruckig/run.sh (PEER_DIR overrides where it lives), run
# once here with BUILD_DIR set (the shared folder is read-only); both programs then time
# exactly those problems: per file the median over the loops of the mean ns per calculate.
# Why alternating rounds: this kind of VM drifts 20-40 % between runs, so only a ratio of
# figures taken seconds apart means something.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
PEER_DIR=${PEER_DIR:-$ROOT/../shared/peers/ruckig}
BUILD=${BUILD_DIR:-$ROOT/target/ruckig-peer}
ROUNDS=${ROUNDS:-5}
REPS=${REPS:-5}
CPU=${PIN_CPU:-1}
ARKAD=${ARKAD:-$ROOT/target/release/arkad}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT

if [ ! -x "$ARKAD" ]; then
  (cd "$ROOT" && cargo build --release -p arkad-cli)
fi
FILES=("$BUILD/problems.random.txt" "$BUILD/problems.rest2rest.txt")
if [ ! -f "${FILES[0]}" ] || [ ! -x "$BUILD/bench_cpp_generic" ]; then
  # Writes the problem files and builds the harness (its own timings of this run are dropped).
  BUILD_DIR="$BUILD" REPS=1 bash "$PEER_DIR/run.sh" >/dev/null
fi

run_arkad() {
  taskset -c "$CPU" "$ARKAD" bench --otg-problems "${FILES[0]}" --otg-problems "${FILES[1]}" \
    --reps "$REPS" --json \
    | python3 -c 'import json,sys,os
for r in json.load(sys.stdin)["otg_problems"]: print(os.path.basename(r["file"]), r["ns_per_call"])'
}
run_ruckig() {
  # Rows "| label | set (7-DoF, n=N) | calculate, Ruckig<7> (std::array) | median | min | max |".
  taskset -c "$CPU" "$BUILD/bench_cpp_generic" --reps "$REPS" --label ruckig "${FILES[@]}" 2>/dev/null \
    | awk -F'|' '$4 ~ /Ruckig<7>/ {split($3, s, " "); gsub(/ /, "", $5); print "problems." s[1] ".txt", $5}'
}

for round in $(seq 1 "$ROUNDS"); do
  echo "# round $round of $ROUNDS (load: $(cut -d' ' -f1-3 /proc/loadavg))" >&2
  if [ $((round % 2)) -eq 1 ]; then
    run_arkad >"$OUT/arkad.$round"; run_ruckig >"$OUT/ruckig.$round"
  else
    run_ruckig >"$OUT/ruckig.$round"; run_arkad >"$OUT/arkad.$round"
  fi
done

python3 - "$OUT" "$ROUNDS" <<'PY'
import statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
ratios, times = {}, {}
for r in range(1, rounds + 1):
    a = dict(l.split() for l in open(f"{out}/arkad.{r}"))
    k = dict(l.split() for l in open(f"{out}/ruckig.{r}"))
    for f, ns in a.items():
        if f in k:
            ratios.setdefault(f, []).append(float(ns) / float(k[f]))
            times.setdefault(f, []).append((float(ns), float(k[f])))
print(f"median of {rounds} same-round ratios arkad / Ruckig C++ (ns per calculate: arkad, Ruckig medians)")
print("| problems | ratio | arkad ns | Ruckig ns | ratios |")
print("|---|---:|---:|---:|---|")
for f in sorted(ratios):
    rs = ratios[f]
    a = statistics.median(t[0] for t in times[f])
    k = statistics.median(t[1] for t in times[f])
    print(f"| {f} | {statistics.median(rs):.2f} | {a:.0f} | {k:.0f} | {' '.join(f'{x:.2f}' for x in rs)} |")
PY
