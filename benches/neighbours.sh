#!/usr/bin/env bash
# The neighbour build (src/geometry/broad.rs and the list merge after it)
# against the broad phase it replaced, in one run: builds HEAD as it is,
# with benches/lanes/grid_before.patch (the broad phase before 85195ca:
# cells one largest disk's reach wide, each disk looking for its pairs in
# the nine cells about it, one disk at a time) and with
# benches/lanes/broad_scalar.patch (the new grid, its search never in
# lanes), then ROUNDS rounds, the variants in turn each round, of
# `grainlab bench --packing P --steps STEPS --json` on each packing, and
# prints each variant's median and minimum `neighbour_build_us` (the
# median of 21 builds forced after the timed steps), in µs per build and
# ns per disk. All find the same pairs (the broad phase's unit tests;
# benches/same_outputs.sh 85195ca against the commit before).
# The default packings: the four of benches/lammps_compare.sh and
# benches/packings/ottawa_angular_185.csv, a real sample's clumps (185
# grains of Ottawa angular sand in 2,220 disks of radii 4e-6 to 2.2e-4 m:
# the final_packing.csv and .box of `grainlab run --out D
# presets/ottawa_angular_compaction.toml`). The bench scene's skin is
# 4e-5 m on every packing (a real run's: a tenth of the mean disk
# diameter, 1.5e-5 m on that sample).
# VARIANTS="head ..." picks some of them, or others: skip_empty
# (benches/lanes/skip_empty.patch: the lanes skip the store of a run that
# keeps nothing; tried and not kept, docs/performance.md).
# usage: benches/neighbours.sh [ROUNDS] [STEPS] [PACKING.csv ...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
. "$here/benches/patched_build.sh"
bench_args neighbours.sh 5 "${1:-5}" "${2:-200}" "${@:3}"
[ ${#packings[@]} -gt 0 ] || packings=("$here/benches/packings/ottawa_angular_185.csv" "$here/presets/packings/settled_clump_2000.csv" "$here/presets/packings/settled_2000.csv" "$here/benches/packings/settled_20000.csv" "$here/benches/packings/settled_100000.csv")
base=$here/target/bench/lanes
variants=${VARIANTS:-"head grid_before broad_scalar"}
patch_variants "$base" "$here/benches/lanes" $variants
for csv in "${packings[@]}"; do
  # shellcheck disable=SC2086 # the variants are words
  variant_rounds "$base" "$rounds" "$steps" "$csv" $variants |
    python3 -c '
import json, statistics, sys
name, rows = sys.argv[1], {}
for line in sys.stdin:
    v, j = line.split(" ", 1)
    j = json.loads(j)
    rows.setdefault(v, []).append((j["neighbour_build_us"], j["disks"]))
n = len(next(iter(rows.values())))
print(f"{name}: µs per neighbour build, median (min) over {n} rounds")
print("| variant | µs per build | ns per disk | vs head |")
print("|---|---|---|---|")
head = statistics.median(x[0] for x in rows["head"]) if "head" in rows else None
for v, xs in rows.items():
    med, low, disks = statistics.median(x[0] for x in xs), min(x[0] for x in xs), xs[0][1]
    ratio = f"{med / head:.2f}" if head else "—"
    print(f"| {v} | {med:.1f} ({low:.1f}) | {med * 1e3 / disks:.1f} | {ratio} |")
' "$(basename "$csv" .csv)"
done
