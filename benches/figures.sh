#!/usr/bin/env bash
# Regenerates every figure the README and docs/ show, as PNG, into figures/:
#   figures/teaching/   the default preset (teaching_liquefaction, seed 1):
#                       stress path, R_u and gamma against N, the sample
#   figures/fig9/       the paper's Fig. 9 pair (benches/fig9.sh, 5 seeds),
#                       today's defaults (seed 1's figures) and issue 31's
#                       winning settings (seed 3's: the seed that builds R_u)
#   figures/csr_n/      CSR-N per preparation, from finished sweep
#                       directories (SWEEP_DIR...; default runs/paper5),
#                       each merged again (no physics rerun)
#   figures/accuracy/   error against wall time (grainlab accuracy --quick)
#   figures/shapes/     two materials of the shape library
# usage: benches/figures.sh [SWEEP_DIR...]      (about 10 min on 2 cores, with
#                                             the machine otherwise idle)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
(cd "$here" && cargo build --release --quiet)
bin=$here/target/release/grainlab
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
f=$here/figures
mkdir -p "$f/teaching" "$f/csr_n" "$f/accuracy" "$f/shapes"

"$bin" run teaching_liquefaction --out "$tmp/teaching" --quiet
for n in stress_path ru_gamma sample; do cp "$tmp/teaching/$n.png" "$f/teaching/"; done

bash "$here/benches/fig9.sh" "$tmp/fig9" "1 2 3 4 5" > "$tmp/fig9.md"
bash "$here/benches/fig9.sh" "$tmp/fig9_paper" "1 2 3 4 5" paper_ 3 > "$tmp/fig9_paper.md"

for sweep in "${@:-$here/runs/paper5}"; do
  if [ -f "$sweep/csr_n.csv" ]; then
    "$bin" sweep merge "$sweep"
    cp "$sweep"/csr_n_*.png "$f/csr_n/"
  else
    echo "no sweep in $sweep (grainlab sweep sweep_paper --out $sweep: about 70 min); its figures kept" >&2
  fi
done

"$bin" accuracy --quick --out "$tmp/acc"
cp "$tmp/acc"/*.png "$f/accuracy/"

for m in glass_beads ottawa_angular; do
  "$bin" shapes svg "$m" -o "$tmp/$m.svg" > /dev/null
  cp "$tmp/$m.png" "$f/shapes/"
done
echo "figures regenerated in $f"
