#!/usr/bin/env python3
"""How many grains each group of eight consecutive disks spans, on a packing
file (docs/performance.md, "The clumps' disks placed in lanes"): the
placement's lanes broadcast the states of a group of one grain or two and
transpose the rest. Groups are counted from the first disk, as the lanes
take a run of clumps that starts there (every grain a clump).

usage: benches/place_groups.py PACKING.csv ...
"""
import csv
import sys
from collections import Counter

if len(sys.argv) < 2:
    sys.exit(__doc__)
for path in sys.argv[1:]:
    with open(path) as f:
        grain = [int(row["grain"]) for row in csv.DictReader(f)]
    spans = Counter(len(set(grain[i:i + 8])) for i in range(0, len(grain) - 7, 8))
    total = sum(spans.values())
    few = sum(n for k, n in spans.items() if k <= 2)
    parts = ", ".join(f"{n} of {k} grain{'s' if k > 1 else ''}" for k, n in sorted(spans.items()))
    print(f"{path}: {total} groups: {parts}; one or two grains: {100 * few / total:.0f} %")
