#!/usr/bin/env bash
# What bounds the contact loop (issue 32)? Probes, not candidates: each
# patch of benches/contact_probes/ takes one kind of work out of the loop
# or makes it cheaper, whatever that does to the numbers, so the change in
# the loop's time says how much that work costs —
#   f32_normals.patch     the batched square root and division in f32
#                         (shorter latency, twice the throughput of f64):
#                         does the divider bound the loop?
#   no_force_store.patch  the pair forces not stored (the loads still
#                         summed; the energy check, which reads the
#                         forces, off): do the stores bound it?
#   law_twice.patch       the law evaluated once more on a copy of each
#                         pair, its result thrown away (std::hint::black_box):
#                         what one more law costs, the motion unchanged;
#   touching_only.patch   the bench's Verlet skin 1e-7 m instead of 4e-5,
#                         so nearly every candidate pair is in contact:
#                         the cost of a pair in contact, and (against the
#                         committed loop) of one apart;
#   no_bounds_checks.patch  the disks and loads indexed without bounds
#                         checks (unsafe, unsound for a bad pair list):
#                         what the checks' instructions cost.
# Builds HEAD and HEAD with each patch (benches/patched_build.sh), measures
# the core's clock from a chain of dependent additions (one cycle each),
# then ROUNDS rounds of `grainlab bench --packing P --steps STEPS --json`,
# the variants in turn. Prints per variant the contact loop's median ns per
# disk-step, the candidate pairs and pairs in contact, ns and cycles per
# candidate pair. "In contact" is each variant's count at its last step
# (no_force_store counts none: the count reads the stored forces).
# usage: benches/contact_probes.sh [ROUNDS] [STEPS] [PACKING.csv ...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
. "$here/benches/patched_build.sh"
bench_args contact_probes.sh 5 "$@"
[ ${#packings[@]} -gt 0 ] || packings=("$here/presets/packings/settled_2000.csv" "$here/benches/packings/settled_20000.csv")
base=$here/target/bench/contact_probes
variants="head f32_normals no_force_store law_twice touching_only no_bounds_checks"
# The patches are of the scalar contact loop before the lanes (commit
# 3befe8f), and are built on it; BASE=<commit> builds them on another.
BASE=${BASE:-3befe8f}
patch_variants "$base" "$here/benches/contact_probes" $variants
# The clock: 4·10⁹ dependent one-cycle additions.
cat >"$base/clock.c" <<'EOF'
#include <stdio.h>
#include <time.h>
int main(void) {
    struct timespec a, b;
    long x = 0, n = 1000000000;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (long i = 0; i < n; i++)
        __asm__ volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0" : "+r"(x));
    clock_gettime(CLOCK_MONOTONIC, &b);
    double s = (b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec);
    printf("%.3f\n", 4.0 * n / s / 1e9);
    return x == 0;
}
EOF
command -v cc >/dev/null || { echo "contact_probes.sh: needs a C compiler (cc) for the clock probe: apt-get install -y gcc" >&2; exit 2; }
cc -O1 -o "$base/clock" "$base/clock.c"
ghz=$("$base/clock")
echo "core clock: $ghz GHz (dependent additions)"
for csv in "${packings[@]}"; do
  variant_rounds "$base" "$rounds" "$steps" "$csv" $variants | python3 -c '
import json, statistics, sys
name, ghz, rows = sys.argv[1], float(sys.argv[2]), {}
for line in sys.stdin:
    v, j = line.split(" ", 1)
    j = json.loads(j)
    rows.setdefault(v, []).append((j["phase_ns_per_particle_step"]["compute_contacts"], j["disks"], j["candidate_pairs"], j["contacts"]))
n = len(rows["head"])
print(f"{name}: contact loop, median over {n} rounds")
print("| variant | ns per disk-step | vs head | candidate pairs | in contact | ns per pair | cycles per pair |")
print("|---|---|---|---|---|---|---|")
head = statistics.median(x[0] for x in rows["head"])
for v, xs in rows.items():
    ns = statistics.median(x[0] for x in xs)
    disks, pairs, touching = xs[-1][1], xs[-1][2], xs[-1][3]
    per_pair = ns * disks / pairs
    print(f"| {v} | {ns:.2f} | {ns / head:.2f} | {pairs} | {touching} | {per_pair:.2f} | {per_pair * ghz:.1f} |")
' "$(basename "$csv" .csv)" "$ghz"
done
