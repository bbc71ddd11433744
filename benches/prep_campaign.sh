#!/usr/bin/env bash
# The preparation study of issue 4: for each of the six materials, dry
# pluviation + consolidation to 40 kPa with 3 seeds, and static compaction
# (seed 1), two runs at a time; prints a markdown table of void ratio,
# coordination and wall time per stage.
# usage: benches/prep_campaign.sh [OUT_DIR] [SEEDS]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-/tmp/grainlab-prep}; seeds=${2:-"1 2 3"}
(cd "$here" && cargo build --release --quiet)
bin=$here/target/release/grainlab
mkdir -p "$out/presets"
jobs=()
for m in glass_beads ottawa_rounded michigan_dune syncrude_tailings daytona_beach ottawa_angular; do
  for s in $seeds; do
    sed -e "s/^material = .*/material = \"$m\"/" -e "s/^seed = .*/seed = $s/" -e "s/^name = .*/name = \"$m pluviation seed $s\"/" \
      "$here/presets/ottawa_rounded_pluviation.toml" > "$out/presets/${m}_pluv_$s.toml"
    jobs+=("${m}_pluv_$s")
  done
  sed -e "s/^material = .*/material = \"$m\"/" -e "s/^name = .*/name = \"$m compaction\"/" \
    "$here/presets/ottawa_rounded_compaction.toml" > "$out/presets/${m}_comp_1.toml"
  jobs+=("${m}_comp_1")
done
printf '%s\n' "${jobs[@]}" | xargs -P 2 -I{} sh -c "'$bin' run '$out/presets/{}.toml' --out '$out/{}' --quiet --library '$here/shape_library' || echo 'FAILED {}'"
python3 - "$out" <<'PY'
import json, os, sys, statistics
out = sys.argv[1]
mats = ["glass_beads", "ottawa_rounded", "michigan_dune", "syncrude_tailings", "daytona_beach", "ottawa_angular"]
print("| material | pluviated + consolidated e (seeds) | mean e | Z | grains | wall s: pluviate / consolidate | compaction e at 40 kPa | cycles |")
print("|---|---|---|---|---|---|---|---|")
for m in mats:
    es, zs, gs, wp, wc = [], [], [], [], []
    for d in sorted(os.listdir(out)):
        if d.startswith(m + "_pluv_") and os.path.exists(f"{out}/{d}/summary.json"):
            s = json.load(open(f"{out}/{d}/summary.json"))
            if s["status"] != "finished":
                continue
            es.append(s["e"]); zs.append(s["z"]); gs.append(s["grains"])
            wp.append(s["stages"][0]["wall_s"]); wc.append(s["stages"][1]["wall_s"])
    c = json.load(open(f"{out}/{m}_comp_1/summary.json")) if os.path.exists(f"{out}/{m}_comp_1/summary.json") else None
    ce = f"{c['e']:.4f}" if c and c["status"] == "finished" else "failed"
    cc = c["stages"][-1]["cycles"] if c and c["status"] == "finished" else "-"
    if es:
        print(f"| {m} | {', '.join(f'{e:.4f}' for e in es)} | {statistics.mean(es):.4f} | {statistics.mean(zs):.2f} | {statistics.mean(gs):.0f} | {statistics.mean(wp):.1f} / {statistics.mean(wc):.1f} | {ce} | {cc} |")
PY
