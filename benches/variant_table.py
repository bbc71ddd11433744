"""Reads "VARIANT JSON" lines of `grainlab bench --json` (benches/
patched_build.sh's variant_rounds) and prints each variant's medians and
minima in ns per particle-step: whole step, contact loop, integrator, and
the step against the first variant ("head").
usage: ... | python3 benches/variant_table.py NAME
"""

import json, statistics, sys
name, rows = sys.argv[1], {}
for line in sys.stdin:
    v, j = line.split(" ", 1)
    j = json.loads(j)
    p = j["phase_ns_per_particle_step"]
    rows.setdefault(v, []).append((j["ns_per_particle_step"], p["compute_contacts"], p["integrate"]))
print(f"{name}: ns per particle-step, median (min) over {len(next(iter(rows.values())))} rounds")
print("| variant | step | contact loop | integrator | step vs head |")
print("|---|---|---|---|---|")
head = statistics.median(x[0] for x in rows["head"])
for v, xs in rows.items():
    med = [statistics.median(x[k] for x in xs) for k in range(3)]
    low = [min(x[k] for x in xs) for k in range(3)]
    print(f"| {v} | " + " | ".join(f"{m:.2f} ({l:.2f})" for m, l in zip(med, low)) + f" | {med[0] / head:.2f} |")
