#!/usr/bin/env bash
# Changes tried on the AVX-512 lanes for issue 32 and not kept, each timed
# against the tree they were made on (BASE, af98d0b: both lanes, before
# the prefetch). Builds one binary per variant, as it is and with one patch
# of benches/lanes_tries/ applied —
#   first_load_held.patch      the first disk's load held in registers
#                              while its pairs add to it, stored when the
#                              first disk changes;
#   all_lanes_added.patch      the loads of all eight lanes added, +0 for
#                              the pairs apart, instead of a loop over the
#                              lanes in contact;
#   first_disk_window.patch    the first disks picked by a permute from a
#                              window of sixteen consecutive disks,
#                              transposed once per eight disks;
#   vector_bounds_check.patch  one vector compare of the eight pairs'
#                              indices instead of sixteen scalar checks;
#   cuts_by_time.patch         the blocks' cuts moved every 50 steps
#                              halfway towards the share each member's
#                              measured speed earns (2 threads);
#   cuts_by_work.patch         the blocks cut by a count of work (each
#                              grain's disks plus twice its pairs) at each
#                              neighbour rebuild (2 threads).
# Each keeps every result the same, bit for bit. Then ROUNDS rounds, the
# variants in turn each round, of `grainlab bench --packing P --steps
# STEPS --json` on each packing: the four lane variants on one thread, the
# two cut variants with --threads 2; prints each variant's medians and
# minima (ns per particle-step: whole step, contact loop, integrator).
# usage: benches/lanes_tries.sh [ROUNDS] [STEPS] [PACKING.csv ...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
. "$here/benches/patched_build.sh"
bench_args lanes_tries.sh 5 "$@"
[ ${#packings[@]} -gt 0 ] || packings=("$here/presets/packings/settled_2000.csv" "$here/benches/packings/settled_20000.csv" "$here/benches/packings/settled_100000.csv")
export BASE=${BASE:-af98d0b}
base=$here/target/bench/lanes_tries
lanes="head first_load_held all_lanes_added first_disk_window vector_bounds_check"
cuts="head cuts_by_time cuts_by_work"
# shellcheck disable=SC2086 # the variants are words
patch_variants "$base" "$here/benches/lanes_tries" $lanes cuts_by_time cuts_by_work
echo "one thread:"
variant_tables "$base" "$rounds" "$steps" "$lanes" "${packings[@]}"
echo "two threads:"
BENCH_ARGS="--threads 2" variant_tables "$base" "$rounds" "$steps" "$cuts" "${packings[@]}"
