#!/usr/bin/env bash
# Runs LAMMPS and grainlab on the same packings in one session, the scene of
# shared/data/README.md, and prints ns per particle-step for both and their
# ratio. Needs Debian's `lammps` (apt-get install lammps) and python3.
# usage: benches/lammps_compare.sh [STEPS] [PACKING.csv ...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
steps=${1:-2000}; shift || true
data=${DATA:-$here/../shared/data}
packings=("$@")
[ ${#packings[@]} -gt 0 ] || packings=("$data/settled_2000.csv" "$data/settled_20000.csv" "$data/settled_clump_2000.csv")
bin=$here/target/release/grainlab
[ -x "$bin" ] || (cd "$here" && cargo build --release --quiet)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for csv in "${packings[@]}"; do
  name=$(basename "$csv" .csv)
  python3 "$here/benches/lammps_input.py" "$csv" "$tmp/$name" "$steps"
  lmp -in "$tmp/$name.in" -log "$tmp/$name.log" -screen none
  ours1=$("$bin" bench --packing "$csv" --steps "$steps" --json)
  ours2=$("$bin" bench --packing "$csv" --steps "$steps" --threads 2 --json)
  python3 - "$name" "$tmp/$name.log" "$ours1" "$ours2" <<'PY'
import json, re, sys
name, log, o1, o2 = sys.argv[1], open(sys.argv[2]).read(), json.loads(sys.argv[3]), json.loads(sys.argv[4])
t, steps, atoms = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", log)[-1]
per_step = float(t) * 1e9 / int(steps)
# LAMMPS counts atoms (disks); per grain for clumps.
lmp = per_step / (o1["grains"] if o1["grains"] != o1["disks"] else int(atoms))
ours = o1["ns_per_grain_step"]
unit = "grain" if o1["grains"] != o1["disks"] else "disk"
print(f"{name:20s} LAMMPS {lmp:7.1f}  grainlab {ours:7.1f} ns per {unit}-step: "
      f"{lmp / ours:4.2f}x faster; 2 threads {o1['wall_s'] / o2['wall_s']:4.2f}x one thread; "
      f"{o1['heap_bytes_per_disk']:.0f} heap bytes per disk")
PY
done
