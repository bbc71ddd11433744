#!/usr/bin/env bash
# Speed of the periodic cell against the walled box on the same grains in
# the same state. Once (kept in target/bench/): the settled packing is
# consolidated between its walls to 40 kPa without gravity, and that
# packing again in a periodic cell of its box to 40 kPa (a walled packing
# put in a cell unloads: the wall layers nest into each other across the
# side), so both are jammed at the same stress by their own boundary.
# Then ROUNDS runs of `grainlab bench --periodic`, each timing the two
# (no gravity, boundaries at rest) in 20 alternating slices of STEPS
# steps, so that both see the same machine. Prints each round and the
# median of the rounds' ratios of ns per grain-step.
# ROUNDS = 0 only makes the two packings.
# usage: benches/periodic_speed.sh [ROUNDS] [STEPS] [PACKING.csv]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-5}; steps=${2:-2000}
packing=$(realpath "${3:-$here/benches/packings/settled_20000.csv}")
(cd "$here" && cargo build --release --quiet)
bin=${GRAINLAB:-$here/target/release/grainlab}
work=$here/target/bench/jammed_$(basename "$packing" .csv)
# jam NAME BOUNDARY PACKING: consolidates PACKING to 40 kPa in $work/NAME.
jam() {
  [ -f "$work/$1/final_packing.csv" ] && return
  mkdir -p "$work"
  read -r x0 x1 y0 y1 < "${3%.csv}.box"
  cat > "$work/$1.toml" <<TOML
name = "$(basename "$3") consolidated to 40 kPa, $2, no gravity"
seed = 1
[sample]
material = "circles"
width = $(python3 -c "print($x1 - $x0)")
height = $(python3 -c "print($y1 - $y0)")
boundary = "$2"
[engine]   # the benchmark scene's contact law and step
kn = 1e8
ks_ratio = 1.0
mu = 0.25
k_wall_ratio = 1.0
local_damping = 0.0
damping = { gamma_n = 333942 }
dt = { fixed = 1.8249e-7 }
[preparation]
method = "packing"
file = "$3"
[[stage]]
kind = "consolidate"
p0 = 40e3
[output]
record_every = 1000
svg = false
TOML
  rm -rf "$work/$1"
  "$bin" run "$work/$1.toml" --out "$work/$1" --quiet
}
jam walls walls "$packing"
jam cell periodic "$work/walls/final_packing.csv"
[ "$rounds" -gt 0 ] || exit 0
for r in $(seq "$rounds"); do
  "$bin" bench --packing "$work/walls/final_packing.csv" --steps "$steps" --json --periodic \
    --cell-packing "$work/cell/final_packing.csv"
done | python3 "$here/benches/periodic_speed.py"
