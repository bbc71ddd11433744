#!/usr/bin/env bash
# The AVX-512 lanes of the contact loop (src/contact/eval/lanes.rs) and of
# the integrator (src/integrate/lanes.rs) against the scalar code they
# replaced, in one run: builds HEAD as it is, with
# benches/lanes/not_ahead.patch (each group's loads added before the next
# group is evaluated, the contact lanes before c1c8f7c) and two_behind.patch
# (two groups evaluated ahead instead of one), with
# benches/lanes/no_prefetch.patch and prefetch_always.patch (the contact
# lanes never prefetching, and prefetching at every size instead of past
# 32,768 disks), with benches/lanes/integrator_scalar.patch (the
# integrator's lanes never chosen, walls or cell: clumps' disks placed
# one by one too), with benches/lanes/place_right_behind.patch (clumps'
# disks placed in lanes right behind their grains' step, not
# PLACE_BEHIND disks behind), with benches/lanes/place_transposed.patch
# (every eight disks' grain states transposed, not broadcast where the
# eight are of one grain or two), with benches/lanes/clumps_one_by_one.patch
# (every clump stepped by the grain loop, not eight at a time in lanes
# after their resultants) and torque_terms.patch (the eight clumps'
# disks' torque terms formed in lanes before their sums; tried and not
# kept), with
# benches/lanes/no_dormant.patch (every
# candidate pair evaluated, none left dormant) and wake_eighth.patch
# (pairs left dormant beyond an eighth of the skin, not a quarter), with
# benches/lanes/tiles.patch (a serial walled step past 32,768 grains in
# tiles of 2,048 grains, each tile's contacts then its integration, so a
# tile's disks are still in L2 when they are moved; tried and not kept,
# docs/performance.md), with benches/lanes/scatter_all.patch (every
# lane's loads added, zero where apart, instead of branching on the lanes
# in touch; tried and not kept) and with benches/lanes/scalar.patch
# (no lanes chosen: the step, and the neighbour search, as before them),
# then ROUNDS rounds, the
# variants in turn each round,
# of `grainlab bench --packing P --steps STEPS --json` on each packing.
# benches/lanes/moment_terms.patch (a periodic cell's six moment terms of
# each pair formed in the lanes, not pair by pair; tried and not kept)
# changes only the cell, which this script does not time: build it with
# patched_build (benches/patched_build.sh) and time it with GRAINLAB= in
# benches/periodic_speed.sh. benches/lanes/count_image_batches.patch is
# not a variant either: it counts a cell's batches with an image; nor is
# benches/lanes/count_broad_tests.patch, which counts the broad phase's
# tests, groups of lanes and runs of cells and prints them at exit.
# Prints each variant's medians and minima (ns per particle-step: whole
# step, contact loop, integrator). All give the same bits
# (benches/same_outputs.sh; the lanes' unit tests).
# VARIANTS="head ..." picks some of them.
# usage: benches/lanes.sh [ROUNDS] [STEPS] [PACKING.csv ...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
. "$here/benches/patched_build.sh"
bench_args lanes.sh 5 "$@"
[ ${#packings[@]} -gt 0 ] || packings=("$here/presets/packings/settled_2000.csv" "$here/benches/packings/settled_20000.csv" "$here/benches/packings/settled_100000.csv" "$here/presets/packings/settled_clump_2000.csv")
grep -q avx512f /proc/cpuinfo || echo "lanes.sh: this CPU has no AVX-512F; every variant runs the scalar loop" >&2
base=$here/target/bench/lanes
variants=${VARIANTS:-"head not_ahead two_behind no_prefetch prefetch_always integrator_scalar place_right_behind place_transposed clumps_one_by_one torque_terms no_dormant wake_eighth tiles scatter_all scalar"}
patch_variants "$base" "$here/benches/lanes" $variants
variant_tables "$base" "$rounds" "$steps" "$variants" "${packings[@]}"
