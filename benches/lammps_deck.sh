#!/usr/bin/env bash
# presets/lammps_deck.toml against LAMMPS on the same input: the settled
# 2,000-disk packing, relaxed 2,000 steps, then compressed isotropically by
# four frictionless walls at 1 /s to 3 % area strain. Prints p against the
# area strain from both, at the same steps (the time step is the same fixed
# one), and the largest relative difference.
# With `periodic` first: presets/lammps_deck_periodic.toml, the same packing
# in a periodic cell compressed by the cell to 6 % (LAMMPS: fix deform,
# remap x).
# Needs Debian's `lammps` (apt-get install lammps) and python3.
# usage: benches/lammps_deck.sh [periodic] [OUTDIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
mode=walls; preset=lammps_deck; ev=0.03
if [ "${1:-}" = periodic ]; then mode=periodic; preset=lammps_deck_periodic; ev=0.06; shift; fi
out=${1:-$here/target/$preset}
command -v lmp >/dev/null || { echo "needs LAMMPS: apt-get install lammps" >&2; exit 1; }
mkdir -p "$out"
(cd "$here" && cargo build --release --quiet)
python3 "$here/benches/lammps_deck.py" "$here/presets/packings/settled_2000.csv" "$out/deck" 1.0 "$ev" "$mode"
t0=$(date +%s.%N)
lmp -in "$out/deck.in" -log "$out/lammps.log" -screen none
t1=$(date +%s.%N)
(cd "$here" && target/release/grainlab run "presets/$preset.toml" --out "$out/grainlab" --quiet)
t2=$(date +%s.%N)
python3 - "$out/lammps.log" "$out/grainlab/history.csv" "$t0" "$t1" "$t2" "$mode" > "$out/compare.txt" <<'PY'
import csv, sys
log, hist, t0, t1, t2, mode = sys.argv[1], sys.argv[2], *map(float, sys.argv[3:6]), sys.argv[6]
lmp = {}
lines = open(log).read().splitlines()
for k, l in enumerate(lines):
    if l.split()[:3] == ["Step", "v_ev", "v_p"]:
        for m in lines[k + 1:]:
            f = m.split()
            if len(f) != 3 or not f[0].isdigit():
                break
            lmp.setdefault(int(f[0]), (float(f[1]), float(f[2])))
gl = {}
for r in csv.DictReader(open(hist)):
    gl.setdefault(int(r["step"]), (float(r["eps_v_total"]), float(r["p_contacts"]), float(r["p"])))
common = sorted(s for s in gl if s in lmp)
where = "the walls' area; grainlab's wall stress" if mode == "walls" else "the cell's area; grainlab's cell stress"
print(f"p: mean stress of the grain-grain contacts (pair virial) over {where} beside it")
print(f"{'step':>7} {'eps_v LAMMPS':>13} {'eps_v grainlab':>15} {'p LAMMPS (kPa)':>15} {'p grainlab (kPa)':>17} {'rel. diff':>9} {'boundary (kPa)':>15}")
worst, rows = 0.0, 0
for s in common:
    (el, pl), (eg, pg, pw) = lmp[s], gl[s]
    d = (pg - pl) / pl if pl else float("nan")
    if pl > 1e3:
        worst = max(worst, abs(d))
    if s % (10000 if mode == "walls" else 5000) == 0 or s == common[-1]:
        print(f"{s:>7} {el:>13.5f} {eg:>15.5f} {pl / 1e3:>15.3f} {pg / 1e3:>17.3f} {100 * d:>8.2f}% {pw / 1e3:>15.3f}")
    rows += 1
print(f"{rows} common steps; largest |p difference| where p > 1 kPa: {100 * worst:.2f} %")
print(f"wall time: LAMMPS {t1 - t0:.1f} s, grainlab {t2 - t1:.1f} s (one run each, same machine)")
PY
cat "$out/compare.txt"
