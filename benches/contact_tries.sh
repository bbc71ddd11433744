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
. "$here/benches/patched_build.sh"
bench_args contact_tries.sh 7 "$@"
[ ${#packings[@]} -gt 0 ] || packings=("$here/presets/packings/settled_2000.csv" "$here/benches/packings/settled_20000.csv" "$here/presets/packings/settled_clump_2000.csv")
base=$here/target/bench/contact_tries
variants="head contacts_avx2 touching_first first_load_in_registers lanes integrator_plain"
# The patches are of the scalar contact loop before the lanes (commit
# 3befe8f), and are built on it; BASE=<commit> builds them on another.
BASE=${BASE:-3befe8f}
patch_variants "$base" "$here/benches/contact_tries" $variants
variant_tables "$base" "$rounds" "$steps" "$variants" "${packings[@]}"
