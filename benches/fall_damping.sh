#!/usr/bin/env bash
# The fall-damping study: dry pluviation of the six materials with the
# local damping while falling at 0.3 (grainlab's default) and 0.7 (the
# quasi-static value, which brakes the fall), every seed, then
# consolidation to 40 kPa; one preparation-study table per damping.
# usage: benches/fall_damping.sh [OUT_DIR] [SEEDS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-/tmp/grainlab-fall}; seeds=${2:-"1 2 3 4 5"}
for d in 0.3 0.7; do
  echo "## fall damping $d"
  PREPS=pluviation FALL_DAMPING=$d "$here/benches/prep_campaign.sh" "$out/damping_$d" "$seeds"
done
