#!/usr/bin/env bash
# How long an outline of N points (default 100,000) takes to describe and
# fit: a concave, elongated grain, written as x,y CSV (metres), then
# `grainlab shapes fit --outline` timed. The same grain as the 100,000-point
# case of tests/robustness.rs (outlines_are_judged_alike_at_every_scale_and_size).
# usage: benches/large_outline.sh [N]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
n=${1:-100000}
(cd "$here" && cargo build --release --quiet)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
python3 - "$n" > "$tmp/outline.csv" <<'PY'
import math, sys
n = int(sys.argv[1])
print("x,y")
for k in range(n):
    t = 2 * math.pi * k / n
    r = 1 + 0.2 * math.cos(3 * t) + 0.05 * math.sin(17 * t)
    print(f"{r * math.cos(t) * 1e-3},{0.7 * r * math.sin(t) * 1e-3}")
PY
start=$(date +%s.%N)
"$here/target/release/grainlab" shapes fit --outline "$tmp/outline.csv" | tail -3
end=$(date +%s.%N)
python3 -c "print(f'{$n} points: described and fitted in {$end - $start:.2f} s')"
