#!/usr/bin/env bash
# Why compaction cannot bring Michigan Dune, Syncrude and Daytona to
# e = 0.245 at mu = 0.25: the loosest state each holds at 40 kPa.
#  - descent: compacted at mu_prep = 0.6, then the friction ladder (x0.97 a
#    rung, each rung an equilibrium at 40 kPa) past mu = 0.25 (target set
#    to 0.15 so that the ladder does not stop): e when mu first drops to
#    0.25 or below, quasi-statically from above;
#  - slow: compacted at mu = 0.25 with the servo's speed cap 10x lower
#    (0.002 m/s against 0.02).
# usage: benches/compaction_limit.sh [OUT_DIR] [SEEDS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-/tmp/grainlab-compaction-limit}; seeds=${2:-"1 2 3"}
bin="$here/target/release/grainlab"
mkdir -p "$out"
(cd "$here" && cargo build --release --quiet)
mats="michigan_dune syncrude_tailings daytona_beach"
base="$here/presets/daytona_beach_compaction.toml"
t0=$(date +%s)
for m in $mats; do
  for s in $seeds; do
    sed -e "s/^seed = 1/seed = $s/; s/material = \"daytona_beach\"/material = \"$m\"/" \
        -e "s/^target_void_ratio = 0.245/target_void_ratio = 0.15\nmu_prep = 0.6/" \
        "$base" > "$out/${m}_descent_$s.toml"
    sed -e "s/^seed = 1/seed = $s/; s/material = \"daytona_beach\"/material = \"$m\"/" \
        -e "s/^mu_factor = 0.97/mu_factor = 1.0/; s/^max_cycles = 10/max_cycles = 0/" \
        -e "s/^p0 = 40e3/p0 = 40e3\nmax_speed = 0.002/" \
        "$base" > "$out/${m}_slow_$s.toml"
  done
done
ls "$out"/*.toml | xargs -P 2 -I{} sh -c '[ -f "${1%.toml}/summary.json" ] || "$2" run "$1" --out "${1%.toml}" --quiet' _ {} "$bin"
echo "$(( $(date +%s) - t0 )) s for $(ls "$out"/*.toml | wc -l) runs, two at a time"
python3 - "$out" "$seeds" "$mats" <<'PY'
import json, re, sys, statistics as st
out, seeds, mats = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
ms = lambda v: f"{st.mean(v):.4f} ± {st.stdev(v):.4f}" if len(v) > 1 else f"{v[0]:.4f}"
rung = re.compile(r"e = ([0-9.]+) above the target; friction lowered to mu = ([0-9.]+)")
print(f"{len(seeds)} seeds each ({', '.join(seeds)}); e over the box at 40 kPa")
print("| material | e at mu = 0.6 | e when the ladder reaches mu = 0.25 | mu where e first <= 0.245 | e at mu = 0.25, servo capped at 0.002 m/s |")
print("|---|---|---|---|---|")
for m in mats:
    first, at25, cross, slow = [], [], [], []
    for s in seeds:
        j = json.load(open(f"{out}/{m}_descent_{s}/summary.json"))
        rungs = [(float(e), float(mu) / 0.97) for e, mu in (rung.findall(str(j["events"])))]
        first.append(rungs[0][0])
        at25 += [e for e, mu in rungs if mu <= 0.25 + 1e-9][:1]
        cross += [mu for e, mu in rungs if e <= 0.245][:1]
        slow.append(json.load(open(f"{out}/{m}_slow_{s}/summary.json"))["e"])
    print(f"| {m} | {ms(first)} | {ms(at25)} | {ms(cross) if cross else 'never'} | {ms(slow)} |")
PY
