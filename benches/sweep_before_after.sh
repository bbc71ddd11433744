#!/usr/bin/env bash
# The wall time of a sweep built from two commits, run side by side (issue
# 32: `sweep_paper` before and after the engine work). Each commit is built
# in its own target directory under target/bench/sweep_before_after/, then
# both run the same shard of the sweep at the same time, one job each, so
# both see the same machine: on a shared 2-core machine that is fairer than
# running one after the other, whose hours differ by 20-50 %. Prints each
# side's wall time and their ratio, and checks that the two wrote the same
# tables (csr_n.csv, csr_n_summary.csv, crr.csv, undrained.csv), bit for
# bit, as a change that keeps the same bits must.
#
# usage: benches/sweep_before_after.sh BEFORE AFTER [SWEEP.toml] [K/N]
#   BEFORE, AFTER  commits (AFTER may be WORKTREE: the tree as it is)
#   SWEEP.toml     default presets/sweep_paper.toml
#   K/N            the shard both run (default 1/5: with 5 seeds, every
#                  fifth sample is one seed of every material and
#                  preparation); "all" for the whole sweep
# PIN=01 (or 10) in the environment pins BEFORE to CPU 0 and AFTER to CPU
# 1 (or the other way round) with taskset, to tell the commits apart from
# the cores they happened to get.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
[ $# -ge 2 ] || { echo "usage: $0 BEFORE AFTER [SWEEP.toml] [K/N|all]" >&2; exit 2; }
before=$1; after=$2; sweep=${3:-$here/presets/sweep_paper.toml}; shard=${4:-1/5}
[ -f "$sweep" ] || { echo "sweep_before_after.sh: no sweep file $sweep" >&2; exit 2; }
case $shard in
  all) shard_args=() ;;
  */*) shard_args=(--shard "$shard") ;;
  *) echo "sweep_before_after.sh: K/N must be like 1/5, or all, not '$shard'" >&2; exit 2 ;;
esac
base=$here/target/bench/sweep_before_after
. "$here/benches/patched_build.sh"

bin_b=$(commit_binary "$base" "$before"); bin_a=$(commit_binary "$base" "$after")
run=$base/run-$(date +%Y%m%d-%H%M%S)
mkdir -p "$run"
pin=${PIN:-}
case $pin in
  "") cpu_before=(); cpu_after=() ;;
  01) cpu_before=(taskset -c 0); cpu_after=(taskset -c 1) ;;
  10) cpu_before=(taskset -c 1); cpu_after=(taskset -c 0) ;;
  *) echo "sweep_before_after.sh: PIN must be 01 or 10, not '$pin'" >&2; exit 2 ;;
esac
timed() {  # $1 side, $2 binary, then the pinning command if any
  local t0 t1 side=$1 bin=$2; shift 2
  t0=$(date +%s.%N)
  "$@" "$bin" sweep "$sweep" --out "$run/$side" "${shard_args[@]}" --jobs 1 >"$run/$side.log" 2>&1
  t1=$(date +%s.%N)
  echo "$t0 $t1" >"$run/$side.time"
}
timed before "$bin_b" "${cpu_before[@]}" & pid_b=$!
timed after "$bin_a" "${cpu_after[@]}" & pid_a=$!
wait $pid_b || { echo "the BEFORE sweep failed: $run/before.log" >&2; exit 1; }
wait $pid_a || { echo "the AFTER sweep failed: $run/after.log" >&2; exit 1; }
python3 - "$run" "$before" "$after" "$(basename "$sweep")" "$shard" "${pin:-none}" <<'EOF'
import os, sys
run, before, after, sweep, shard, pin = sys.argv[1:]
t = {}
for side in ("before", "after"):
    t0, t1 = map(float, open(os.path.join(run, side + ".time")).read().split())
    t[side] = t1 - t0
print(f"{sweep}, shard {shard}, one job each, side by side, pinned {pin} ({run}):")
print(f"  before ({before}): {t['before']:.0f} s")
print(f"  after  ({after}): {t['after']:.0f} s")
print(f"  after / before: {t['after'] / t['before']:.3f}")
same = True
for name in ("csr_n.csv", "csr_n_summary.csv", "crr.csv", "undrained.csv"):
    a, b = (os.path.join(run, s, name) for s in ("before", "after"))
    there = (os.path.exists(a), os.path.exists(b))
    if there == (False, False):
        continue  # a sweep that writes no such table (no undrained tests)
    if there != (True, True):
        same = False
        print(f"  {name}: only {'before' if there[0] else 'after'} wrote it")
        continue
    eq = open(a, "rb").read() == open(b, "rb").read()
    same &= eq
    print(f"  {name}: {'the same bits' if eq else 'DIFFERS'}")
sys.exit(0 if same else 1)
EOF
