#!/usr/bin/env bash
# Undrained monotonic compression of every material after both
# preparations, every seed: the state's undrained peak q/p0' and its phase
# transformation (the smallest p'/p0' on the path), mean ± sd over seeds —
# the strength a cyclic test at a given CSR is up against.
# usage: benches/undrained_peaks.sh [OUT_DIR] [SEEDS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-/tmp/grainlab-undrained}; seeds=${2:-"1 2 3"}
mkdir -p "$out"
cat > "$out/undrained.toml" <<'TOML'

[[stage]]
kind = "undrained"
direction = "compression"
strain = 0.15
TOML
APPEND="$out/undrained.toml" "$here/benches/prep_campaign.sh" "$out" "$seeds"
python3 - "$out" "$seeds" <<'PY'
import json, os, sys, statistics as st
out, seeds = sys.argv[1], sys.argv[2].split()
mats = ["glass_beads", "ottawa_rounded", "michigan_dune", "syncrude_tailings", "daytona_beach", "ottawa_angular"]
ms = lambda v: f"{st.mean(v):.3f} ± {st.stdev(v):.3f}" if len(v) > 1 else f"{v[0]:.3f}"
print(f"{len(seeds)} seeds each ({', '.join(seeds)}); undrained compression to gamma = 15 % from p0' = 40 kPa")
print("| material | preparation | e at shear (box) | peak q/p0' | gamma at peak | PT p'/p0' | end q/p0' | runs |")
print("|---|---|---|---|---|---|---|---|")
for m in mats:
    for prep in ["pluviation", "compaction"]:
        rows = []
        for s in seeds:
            f = f"{out}/{m}_{prep}_{s}/summary.json"
            if os.path.exists(f):
                j = json.load(open(f))
                if j["status"] == "finished" and j.get("undrained"):
                    rows.append(j)
        if not rows:
            print(f"| {m} | {prep} | failed | | | | | 0 |")
            continue
        u = lambda k, x: [r["undrained"][k][x] / r["undrained"]["p0"] for r in rows]
        e0 = [r["stages"][-2]["e"] for r in rows]
        g = [r["undrained"]["peak"]["gamma"] for r in rows]
        print(f"| {m} | {prep} | {ms(e0)} | {ms(u('peak', 'q'))} | {st.mean(g):.3f} | "
              f"{ms(u('phase_transformation', 'p'))} | {ms(u('end', 'q'))} | {len(rows)} |")
PY
