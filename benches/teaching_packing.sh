#!/usr/bin/env bash
# Regenerates the teaching preset's shipped packing,
# presets/packings/teaching_ottawa_rounded.{csv,box}: 3 mm x 3 mm of
# Ottawa Rounded sand, seed 1, dry-pluviated by grainlab (the run writes
# the sample as pluviated, before consolidation, as pluviated_packing.*).
# Usage: benches/teaching_packing.sh   (from the checkout; ~20 s)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/pluviate.toml" <<'TOML'
name = "Teaching sample: pluviation"
seed = 1
[sample]
material = "ottawa_rounded"
width = 3e-3
height = 3e-3
[preparation]
method = "pluviation"
TOML
./target/release/grainlab run "$tmp/pluviate.toml" --out "$tmp/out" --quiet
for ext in csv box; do
  cp "$tmp/out/pluviated_packing.$ext" "presets/packings/teaching_ottawa_rounded.$ext"
done
echo "wrote presets/packings/teaching_ottawa_rounded.{csv,box} ($(($(wc -l < presets/packings/teaching_ottawa_rounded.csv) - 1)) disks)"
