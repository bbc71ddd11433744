"""Reads alternating `grainlab bench --json` lines (walls, periodic, ...) and
prints each round and the median of the per-round speed ratios."""
import json, statistics, sys

rows = [json.loads(l) for l in sys.stdin if l.strip()]
pairs = list(zip(rows[0::2], rows[1::2]))
ratios = []
for k, (w, p) in enumerate(pairs, 1):
    a, b = w["ns_per_grain_step"], p["ns_per_grain_step"]
    ratios.append(b / a)
    print(f"round {k}: walls {a:.1f}, periodic {b:.1f} ns per grain-step, ratio {b / a:.3f}")
w, p = pairs[0]
print(f"{w['grains']} grains; contacts at the end: walls {w['contacts']}, periodic {p['contacts']}")
print(f"periodic / walls, ns per grain-step: median {statistics.median(ratios):.3f} "
      f"(range {min(ratios):.3f}-{max(ratios):.3f}) over {len(ratios)} rounds")
