#!/usr/bin/env bash
# Changes to the step tried for issue 32, each timed against the committed
# tree: four to the contact loop, not kept, and the kept one undone.
# Builds one binary per variant from HEAD, as it is and with one patch of
# benches/contact_tries/ applied —
#   contacts_avx2.patch            the contact loop compiled for AVX2
#                                  (run-time detection), code unchanged;
#   touching_first.patch           each batch lists its pairs in contact
#                                  first (branch-free) and runs the law
#                                  only on them;
#   first_load_in_registers.patch  the current first disk's load is kept
#                                  in registers across its pairs instead
#                                  of added in memory pair by pair;
#   lanes.patch                    the whole law in lanes: each batch's
#                                  pair and disk data gathered into
#                                  arrays, the law over the arrays without
#                                  a branch (vectorised, AVX2), results
#                                  scattered back in pair order;
#   integrator_plain.patch         the one change kept, undone: the
#                                  integrator without its AVX2 build.
# Each keeps every result the same, bit for bit (the same operations in
# the same order). Then ROUNDS rounds, the variants in turn each round, of
# `grainlab bench --packing P --steps STEPS --json` on each packing, and
# prints each variant's medians and minima (ns per particle-step: whole
# step, contact loop, integrator).
# usage: benches/contact_tries.sh [ROUNDS] [STEPS] [PACKING.csv ...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-7}; steps=${2:-2000}; shift 2 || shift $# || true
[ "$rounds" -ge 1 ] 2>/dev/null || { echo "contact_tries.sh: ROUNDS must be 1 or more, not '$rounds'" >&2; exit 2; }
packings=("$@")
[ ${#packings[@]} -gt 0 ] || packings=("$here/presets/packings/settled_2000.csv" "$here/benches/packings/settled_20000.csv" "$here/presets/packings/settled_clump_2000.csv")
base=$here/target/bench/contact_tries
variants="head contacts_avx2 touching_first first_load_in_registers lanes integrator_plain"
. "$here/benches/patched_build.sh"
patch_variants "$base" "$here/benches/contact_tries" $variants
for csv in "${packings[@]}"; do
  variant_rounds "$base" "$rounds" "$steps" "$csv" $variants | python3 -c '
import json, statistics, sys
name, rows = sys.argv[1], {}
for line in sys.stdin:
    v, j = line.split(" ", 1)
    j = json.loads(j)
    p = j["phase_ns_per_particle_step"]
    rows.setdefault(v, []).append((j["ns_per_particle_step"], p["compute_contacts"], p["integrate"]))
print(f"{name}: ns per particle-step, median (min) over {len(next(iter(rows.values())))} rounds")
print("| variant | step | contact loop | integrator | step vs head |")
print("|---|---|---|---|---|")
head = statistics.median(x[0] for x in rows["head"])
for v, xs in rows.items():
    med = [statistics.median(x[k] for x in xs) for k in range(3)]
    low = [min(x[k] for x in xs) for k in range(3)]
    print(f"| {v} | " + " | ".join(f"{m:.2f} ({l:.2f})" for m, l in zip(med, low)) + f" | {med[0] / head:.2f} |")
' "$(basename "$csv" .csv)"
done
