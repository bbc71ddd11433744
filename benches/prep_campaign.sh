#!/usr/bin/env bash
# The preparation study: for each of the six materials, dry pluviation +
# consolidation to 40 kPa and static compaction, each with every seed, two
# runs at a time; prints a markdown table of the void ratio over the box and
# in the interior window (mean ± sd over seeds), Z, Z without rattlers, the
# rattlers, the sliding fraction and the compaction cycles.
# usage: benches/prep_campaign.sh [OUT_DIR] [SEEDS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-/tmp/grainlab-prep}; seeds=${2:-"1 2 3"}
(cd "$here" && cargo build --release --quiet)
bin=$here/target/release/grainlab
mkdir -p "$out/presets"
jobs=()
t0=$(date +%s)
for m in glass_beads ottawa_rounded michigan_dune syncrude_tailings daytona_beach ottawa_angular; do
  for prep in pluviation compaction; do
    for s in $seeds; do
      sed -e "s/^material = .*/material = \"$m\"/" -e "s/^seed = .*/seed = $s/" -e "s/^name = .*/name = \"$m $prep seed $s\"/" \
        "$here/presets/ottawa_rounded_$prep.toml" > "$out/presets/${m}_${prep}_$s.toml"
      jobs+=("${m}_${prep}_$s")
    done
  done
done
printf '%s\n' "${jobs[@]}" | xargs -P 2 -I{} sh -c "'$bin' run '$out/presets/{}.toml' --out '$out/{}' --quiet --library '$here/shape_library' || echo 'FAILED {}'"
echo "$(( $(date +%s) - t0 )) s for ${#jobs[@]} runs, two at a time"
python3 - "$out" "$seeds" <<'PY'
import json, os, sys, statistics as st
out, seeds = sys.argv[1], sys.argv[2].split()
mats = ["glass_beads", "ottawa_rounded", "michigan_dune", "syncrude_tailings", "daytona_beach", "ottawa_angular"]
ms = lambda v: f"{st.mean(v):.4f} ± {st.stdev(v):.4f}" if len(v) > 1 else f"{v[0]:.4f}"
print(f"{len(seeds)} seeds each ({', '.join(seeds)}); e at 40 kPa")
print("| material | preparation | e box | e interior | Z | Z_m | rattlers | sliding | grains | cycles |")
print("|---|---|---|---|---|---|---|---|---|---|")
for m in mats:
    for prep in ["pluviation", "compaction"]:
        rows = []
        for s in seeds:
            f = f"{out}/{m}_{prep}_{s}/summary.json"
            if os.path.exists(f):
                j = json.load(open(f))
                if j["status"] == "finished":
                    rows.append(j)
        if not rows:
            print(f"| {m} | {prep} | failed | | | | | | | |")
            continue
        g = lambda k: [r[k] for r in rows]
        fb = lambda k: [r["fabric"][k] for r in rows]
        cyc = [r["stages"][-1]["cycles"] for r in rows] if prep == "compaction" else None
        print(f"| {m} | {prep} | {ms(g('e'))} | {ms(g('e_interior'))} | {st.mean(g('z')):.2f} | "
              f"{st.mean(fb('z_mechanical')):.2f} | {st.mean(fb('rattlers')):.1f} | {st.mean(fb('sliding_fraction')):.3f} | "
              f"{st.mean(g('grains')):.0f} | {'-' if cyc is None else '/'.join(map(str, cyc))} |")
PY
