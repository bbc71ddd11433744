#!/usr/bin/env bash
# Runs LAMMPS and grainlab on the same packings, interleaved, in the scene of
# docs/performance.md ("The benchmark scene"), and prints the median of the per-round ratios (the
# machines are shared and noisy: compare in one run, as ratios).
# Needs Debian's `lammps` (apt-get install lammps) and python3.
# usage: benches/lammps_compare.sh [STEPS] [ROUNDS] [PACKING.csv ...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
steps=${1:-2000}; rounds=${2:-3}; shift 2 || shift $# || true
packings=("$@")
[ ${#packings[@]} -gt 0 ] || packings=("$here/presets/packings/settled_2000.csv" "$here/benches/packings/settled_20000.csv" "$here/presets/packings/settled_clump_2000.csv")
command -v lmp >/dev/null || { echo "needs LAMMPS: apt-get install lammps" >&2; exit 1; }
bin=$here/target/release/grainlab
(cd "$here" && cargo build --release --quiet)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for csv in "${packings[@]}"; do
  name=$(basename "$csv" .csv)
  python3 "$here/benches/lammps_input.py" "$csv" "$tmp/$name" "$steps"
  for r in $(seq "$rounds"); do
    lmp -in "$tmp/$name.in" -log "$tmp/$name.$r.log" -screen none
    "$bin" bench --packing "$csv" --steps "$steps" --json > "$tmp/$name.$r.t1.json"
    "$bin" bench --packing "$csv" --steps "$steps" --threads 2 --json > "$tmp/$name.$r.t2.json"
  done
  python3 - "$tmp" "$name" "$rounds" <<'PY'
import json, re, statistics, sys
tmp, name, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
rows = []
for r in range(1, rounds + 1):
    log = open(f"{tmp}/{name}.{r}.log").read()
    t, steps, atoms = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", log)[-1]
    o1 = json.load(open(f"{tmp}/{name}.{r}.t1.json"))
    o2 = json.load(open(f"{tmp}/{name}.{r}.t2.json"))
    per = o1["grains"]  # per grain (= per disk for round grains)
    lmp = float(t) * 1e9 / int(steps) / per
    rows.append((lmp, o1["ns_per_grain_step"], lmp / o1["ns_per_grain_step"], o1["wall_s"] / o2["wall_s"], o1["heap_bytes_per_disk"]))
med = lambda k: statistics.median(x[k] for x in rows)
rng = lambda k: f"{min(x[k] for x in rows):.2f}-{max(x[k] for x in rows):.2f}"
unit = "grain" if o1["grains"] != o1["disks"] else "disk"
print(f"{name:20s} LAMMPS {med(0):6.1f}  grainlab {med(1):6.1f} ns per {unit}-step | "
      f"grainlab/LAMMPS speed {med(2):4.2f}x ({rng(2)}) | 2 threads/1 thread {med(3):4.2f}x ({rng(3)}) | "
      f"{med(4):.0f} heap B/disk | {rounds} rounds")
PY
done
