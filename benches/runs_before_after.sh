#!/usr/bin/env bash
# The wall time of headless runs of presets built from two commits, in
# turn: ROUNDS rounds, each running every preset with BEFORE then AFTER
# (`grainlab run --quiet`, the whole run: building the sample, preparing,
# consolidating, any cyclic test, writing the outputs and figures). Each
# commit is built once under target/bench/runs_before_after/. Prints each
# preset's median and minimum seconds on both sides and their ratio, and
# checks that both wrote the same history.csv, bit for bit, each round.
#
# usage: benches/runs_before_after.sh BEFORE AFTER ROUNDS PRESET...
#   BEFORE, AFTER  commits (AFTER may be WORKTREE: the tree as it is)
#   PRESET         a preset file or a built-in preset's name
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
[ $# -ge 4 ] || { echo "usage: $0 BEFORE AFTER ROUNDS PRESET..." >&2; exit 2; }
before=$1; after=$2; rounds=$3; shift 3
[ "$rounds" -ge 1 ] 2>/dev/null || { echo "runs_before_after.sh: ROUNDS must be 1 or more, not '$rounds'" >&2; exit 2; }
base=$here/target/bench/runs_before_after
. "$here/benches/patched_build.sh"
bin_b=$(commit_binary "$base" "$before"); bin_a=$(commit_binary "$base" "$after")
run=$base/run-$(date +%Y%m%d-%H%M%S)
mkdir -p "$run"
for preset in "$@"; do
  name=$(basename "$preset" .toml)
  for r in $(seq "$rounds"); do
    for side in before after; do
      bin=$bin_b; [ $side = after ] && bin=$bin_a
      out=$run/$name-$side
      rm -rf "$out"
      t0=$(date +%s.%N)
      "$bin" run --quiet --out "$out" "$preset" >"$out.log" 2>&1 || { echo "the $side run of $preset failed: $out.log" >&2; exit 1; }
      t1=$(date +%s.%N)
      echo "$name $side $t0 $t1" >>"$run/times"
    done
    cmp -s "$run/$name-before/history.csv" "$run/$name-after/history.csv" || { echo "$name: the histories differ (round $r)" >&2; exit 1; }
  done
done
python3 - "$run/times" "$before" "$after" "$rounds" <<'PY'
import statistics, sys
times, before, after, rounds = sys.argv[1:]
t = {}
for line in open(times):
    name, side, t0, t1 = line.split()
    t.setdefault(name, {}).setdefault(side, []).append(float(t1) - float(t0))
print(f"seconds per run, median (min) over {rounds} rounds, before = {before}, after = {after}; the same history.csv each round")
print("| preset | before | after | after / before |")
print("|---|---|---|---|")
for name, s in t.items():
    b, a = statistics.median(s["before"]), statistics.median(s["after"])
    print(f"| {name} | {b:.2f} ({min(s['before']):.2f}) | {a:.2f} ({min(s['after']):.2f}) | {a / b:.3f} |")
PY
