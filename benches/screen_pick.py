#!/usr/bin/env python3
"""The rule that picks stage 2's cells from the packing screen
(docs/validation/paper.md, "Which cells go on", stated before the
results), applied to a study directory's contrasts.csv: a cell passes when
contrasts.csv says it passes on both the box (`e`) and the interior
(`e_interior`): the angular-minus-rounded contrast at least the study's
threshold with an interval excluding zero, on at least two runs of every
material; the cells are ranked by the smaller of the two lower
interval bounds; stage 2 takes the passing cells if one or two pass, the
best two of them if more do, the best two of all if none does. Prints the
ranking and the pick with each cell's levels.

usage: benches/screen_pick.py STUDY_DIR
"""
import csv, sys

out = sys.argv[1]
rows = list(csv.DictReader(open(f"{out}/contrasts.csv")))
cells = {}
for r in rows:
    if r["response"] in ("e", "e_interior") and r["estimate"]:
        c = cells.setdefault(r["cell"], {"levels": r["levels"]})
        c[r["response"]] = (float(r["estimate"]), float(r["lo95"]), float(r["hi95"]), r["passes"] == "true")
ranked = []
for k, c in cells.items():
    if "e" not in c or "e_interior" not in c:
        continue
    passes = all(c[m][3] for m in ("e", "e_interior"))
    ranked.append((min(c["e"][1], c["e_interior"][1]), k, passes, c))
ranked.sort(key=lambda x: (-x[0], x[1]))
print("| rank | cell | box e contrast | interior e contrast | smaller lower bound | passes | levels |")
print("|---|---|---|---|---|---|---|")
for i, (lo, k, p, c) in enumerate(ranked):
    f = lambda m: f"{c[m][0]:+.3f} [{c[m][1]:+.3f}, {c[m][2]:+.3f}]"
    print(f"| {i + 1} | {k} | {f('e')} | {f('e_interior')} | {lo:+.3f} | {'yes' if p else 'no'} | {c['levels']} |")
passing = [x for x in ranked if x[2]]
pick = (passing if passing else ranked)[:2]
why = (f"{len(passing)} cells pass" + (", the best two of them" if len(passing) > 2 else "")) if passing \
    else "no cell passes: the best two"
print()
print(f"stage 2 takes: {', '.join(x[1] for x in pick)} ({why})")
