#!/usr/bin/env bash
# The paper's Fig. 9 pair: Ottawa Rounded compacted at CSR 0.05 and Daytona
# Beach compacted at CSR 0.16, each with every seed, two at a time. PREFIX
# picks the pair: "" (the default) runs presets/ottawa_rounded_cyclic.toml
# and daytona_beach_cyclic.toml (today's defaults), "paper_" runs
# presets/paper_ottawa_rounded_cyclic.toml and paper_daytona_beach_cyclic.toml
# (issue 31's winning settings, cell c06). Copies FIGURE_SEED's (default:
# the first of SEEDS) stress path and R_u figures (PNG) to figures/fig9/ as
# <preset>_stress_path.png and <preset>_ru_gamma.png, and prints, per run,
# the void ratio cycling began at, the cycles to liquefaction, and R_u at
# the end of each cycle.
# usage: benches/fig9.sh [OUT_DIR] [SEEDS] [PREFIX] [FIGURE_SEED]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-/tmp/grainlab-fig9}; seeds=${2:-"1 2 3 4 5"}; prefix=${3:-}
case "$prefix" in ""|paper_) ;; *) echo "fig9.sh: PREFIX must be \"\" or \"paper_\", not \"$prefix\"" >&2; exit 2;; esac
pair="${prefix}ottawa_rounded_cyclic ${prefix}daytona_beach_cyclic"
(cd "$here" && cargo build --release --quiet)
bin=$here/target/release/grainlab
mkdir -p "$out/presets" "$here/figures/fig9"
jobs=()
t0=$(date +%s)
for p in $pair; do
  for s in $seeds; do
    sed -e "s/^seed = .*/seed = $s/" "$here/presets/$p.toml" > "$out/presets/${p}_$s.toml"
    jobs+=("${p}_$s")
  done
done
printf '%s\n' "${jobs[@]}" | xargs -P 2 -I{} sh -c "'$bin' run '$out/presets/{}.toml' --out '$out/{}' --quiet --library '$here/shape_library' || echo 'FAILED {}'"
echo "$(( $(date +%s) - t0 )) s for ${#jobs[@]} runs, two at a time"
first=${4:-${seeds%% *}}
for p in $pair; do
  cp "$out/${p}_$first/stress_path.png" "$here/figures/fig9/${p}_stress_path.png"
  cp "$out/${p}_$first/ru_gamma.png" "$here/figures/fig9/${p}_ru_gamma.png"
done
python3 - "$out" "$seeds" "$pair" <<'PY'
import csv, json, sys
out, seeds, pair = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
print("| preset | seed | e at cycling (box / interior) | N | criterion | R_u at the end of cycles 1, 2, 3, … |")
print("|---|---|---|---|---|---|")
for p in pair:
    for s in seeds:
        d = f"{out}/{p}_{s}"
        j = json.load(open(f"{d}/summary.json"))
        rows = [r for r in csv.DictReader(open(f"{d}/history.csv")) if r["stage"] == "cyclic"]
        ends, k = [], 1
        for a, b in zip(rows, rows[1:]):
            if float(a["cycle"]) < k <= float(b["cycle"]):
                ends.append(f"{float(b['R_u']):.2f}")
                k += 1
        liq = j.get("liquefaction") or {}
        n = liq.get("cycles")
        print(f"| {p} | {s} | {j['stages'][-2]['e']:.4f} / {j['stages'][-2]['e_interior']:.4f} | "
              f"{'-' if n is None else f'{n:.2f}'} | {liq.get('criterion', '-')} | {' '.join(ends[:12])}{' …' if len(ends) > 12 else ''} |")
PY
