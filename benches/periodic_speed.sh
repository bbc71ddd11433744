#!/usr/bin/env bash
# Speed of the periodic cell against the walled box on the same grains:
# `grainlab bench` on a packing between its walls (under gravity) and with
# `--periodic` (its box made a periodic cell, no gravity), alternating,
# ROUNDS rounds; prints each round and the median of the per-round ratios
# of ns per grain-step (the machine is shared and noisy: compare in one run).
# usage: benches/periodic_speed.sh [ROUNDS] [STEPS] [PACKING.csv]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
rounds=${1:-7}; steps=${2:-1000}
packing=${3:-$here/../shared/data/settled_20000.csv}
(cd "$here" && cargo build --release --quiet)
bin=$here/target/release/grainlab
for r in $(seq "$rounds"); do
  w=$("$bin" bench --packing "$packing" --steps "$steps" --json)
  p=$("$bin" bench --packing "$packing" --steps "$steps" --json --periodic)
  echo "$w"; echo "$p"
done | python3 "$here/benches/periodic_speed.py"
