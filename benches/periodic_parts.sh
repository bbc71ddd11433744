#!/usr/bin/env bash
# What the periodic cell's extra time per grain-step is made of. Builds
# four binaries from the committed tree (HEAD): as it is, and with the
# patches of benches/periodic_parts/ applied alone and together —
#   no_stress_sums.patch   the contact loop skips the cell's Love–Weber
#                          sums (moments, stiffness, contact count);
#   no_affine_motion.patch the integrator skips the affine motion
#                          (x += dt·L·x, the mean field in the disks'
#                          velocities, the moving skin reference).
# Neither changes what `bench --periodic` computes on its own terms: the
# cell is held still there (L = 0, the affine terms add zeros) and the
# stress it would sum is not read. Each is one-off: a deforming cell needs
# both. Then ROUNDS rounds, the four binaries in turn each round, of
# `grainlab bench --periodic` on the two jammed packings of
# benches/periodic_speed.sh (made first if missing), and prints every
# round and each binary's medians (whole step, contact stage, integrator).
# usage: benches/periodic_parts.sh [ROUNDS] [STEPS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-5}; steps=${2:-1000}
base=$here/target/bench/periodic_parts
work=$here/target/bench/jammed_settled_20000
[ -f "$work/cell/final_packing.csv" ] || "$here/benches/periodic_speed.sh" 0
rev=$(git -C "$here" rev-parse --short=12 HEAD)
declare -A patches=(
  [head]=""
  [no_stress_sums]="no_stress_sums.patch"
  [no_affine_motion]="no_affine_motion.patch"
  [neither]="no_stress_sums.patch no_affine_motion.patch"
)
variants="head no_stress_sums no_affine_motion neither"
. "$here/benches/patched_build.sh"
for v in $variants; do
  files=()
  for p in ${patches[$v]}; do files+=("$here/benches/periodic_parts/$p"); done
  patched_build "$base/$rev/$v" "$base/target" "${files[@]}"
done
for r in $(seq "$rounds"); do
  for v in $variants; do
    printf '%s ' "$v"
    "$base/$rev/$v/grainlab" bench --packing "$work/walls/final_packing.csv" --steps "$steps" \
      --json --periodic --cell-packing "$work/cell/final_packing.csv"
  done
done | python3 "$here/benches/periodic_parts.py"
