#!/usr/bin/env python3
"""The packing screen's tables (docs/validation/paper.md, stage 1) from a
study directory of `grainlab study` (its contrasts.csv,
contrast_effects.csv, cells.csv, effects.csv and runs.csv): per cell the
levels as -/+ and the angular-minus-rounded contrast of e on the box and
the interior, on the disk union and on the outlines, with the study's
bootstrap 95 % intervals and whether the cell passes (>= the threshold
with an interval excluding zero on both box and interior); each material's
mean e per cell; the factors' effects on the contrast; and each factor's
main effect on each material's e. Runs, seeds and failures are counted
from runs.csv.

usage: benches/screen_table.py STUDY_DIR [RESPONSE ...]
       (responses default: e e_interior e_outline e_interior_outline)
"""
import csv, sys

out = sys.argv[1]
responses = sys.argv[2:] or ["e", "e_interior", "e_outline", "e_interior_outline"]
read = lambda f: list(csv.DictReader(open(f"{out}/{f}")))
runs, contrasts, ceffects, cells, effects = (read(f) for f in (
    "runs.csv", "contrasts.csv", "contrast_effects.csv", "cells.csv", "effects.csv"))
head = list(runs[0].keys())
factors = head[head.index("test") + 1:head.index("status")]
letters = "ABCDEFGHIJ"
# design.csv: one row per cell and factor, its level's index and TOML text.
design = read("design.csv")
levels = [[None, None] for _ in factors]
codes = {}
for d in design:
    f = letters.index(d["factor"])
    levels[f][int(d["index"])] = d["level"]
    codes.setdefault(d["cell"], []).append(d["index"])
seeds = sorted({int(r["seed"]) for r in runs if r["status"] == "finished"})
done = [r for r in runs if r["status"] == "finished"]
failed = [r for r in runs if r["status"] not in ("finished", "missing")]
missing = [r for r in runs if r["status"] == "missing"]
print(f"{len(done)} runs finished, {len(failed)} failed, {len(missing)} not run; seeds {seeds}")
for r in failed:
    print(f"- failed: {r['key']}: {r['status']}")
print()
print("| | factor | − | + |")
print("|---|---|---|---|")
for i, f in enumerate(factors):
    print(f"| {letters[i]} | `{f}` | {levels[i][0]} | {levels[i][1] if len(levels[i]) > 1 else ''} |")
print()


def sign_text(cell):
    return " ".join(letters[i] + ("+" if x == "1" else "−") for i, x in enumerate(codes[cell]))


def interval(row):
    if not row["estimate"]:
        return "—"
    return f"{float(row['estimate']):+.3f} [{float(row['lo95']):+.3f}, {float(row['hi95']):+.3f}]"


ncells = len({r["cell"] for r in runs})
print("Angular (plus) minus rounded (minus) e per cell, 95 % bootstrap intervals; "
      "**pass**: box and interior both at least the threshold with intervals excluding zero:")
print()
print("| cell | levels | " + " | ".join(responses) + " | pass |")
print("|---|---|" + "---|" * len(responses) + "---|")
for c in range(ncells):
    key = f"c{c:02}"
    got = {r["response"]: r for r in contrasts if r["cell"] == key}
    both = [got[k]["passes"] == "true" for k in ("e", "e_interior") if k in got]
    mark = "**pass**" if both and all(both) else ""
    print(f"| {key} | {sign_text(key)} | " + " | ".join(interval(got[k]) if k in got else "" for k in responses)
          + f" | {mark} |")
print()
mats = []
for r in cells:
    if r["material"] not in mats:
        mats.append(r["material"])
print("Each material's e (box, disk union) per cell, mean ± sd over the seeds:")
print()
print("| cell | " + " | ".join(mats) + " |")
print("|---|" + "---|" * len(mats))
for c in range(ncells):
    key = f"c{c:02}"
    vals = []
    for m in mats:
        r = next(x for x in cells if x["material"] == m and x["cell"] == key and x["response"] == "e")
        vals.append(f"{float(r['mean']):.3f} ± {float(r['sd']):.3f}" if r["sd"] else (f"{float(r['mean']):.3f}" if r["mean"] else "—"))
    print(f"| {key} | " + " | ".join(vals) + " |")
print()
print("Effects on the contrast (mean over the cells at + minus at −), 95 % bootstrap "
      "intervals; **bold**: the interval excludes zero:")
print()
print("| effect | fields | " + " | ".join(responses) + " | aliases |")
print("|---|---|" + "---|" * len(responses) + "---|")
names = []
for r in ceffects:
    if r["effect"] and r["effect"] not in names:
        names.append(r["effect"])
for n in names:
    row = {r["response"]: r for r in ceffects if r["effect"] == n}
    first = next(iter(row.values()))

    def cell_text(k):
        if k not in row:
            return ""
        t = interval(row[k])
        lo, hi = float(row[k]["lo95"]), float(row[k]["hi95"])
        return f"**{t}**" if lo > 0 or hi < 0 else t
    print(f"| {n} | {first['fields']} | " + " | ".join(cell_text(k) for k in responses) + f" | {first['aliases']} |")
print()
print("Main effects on each material's e (box, disk union), 95 % bootstrap intervals:")
print()
print("| factor | " + " | ".join(mats) + " |")
print("|---|" + "---|" * len(mats))
for i, f in enumerate(factors):
    vals = []
    for m in mats:
        r = next((x for x in effects if x["material"] == m and x["response"] == "e" and x["effect"] == letters[i]), None)
        vals.append(interval(r) if r else "—")
    print(f"| {letters[i]} `{f}` | " + " | ".join(vals) + " |")
