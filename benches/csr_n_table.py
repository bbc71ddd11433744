"""The N-to-liquefaction table of a sweep: per material and preparation,
the mean e0 (box) and, per CSR, N for each seed in order ("—": no
liquefaction within the cycle limit; 0: before the first reversal).
usage: csr_n_table.py SWEEP_DIR"""
import csv, sys
from collections import defaultdict

rows = list(csv.DictReader(open(f"{sys.argv[1]}/csr_n.csv")))
order = ["glass_beads", "ottawa_rounded", "michigan_dune", "syncrude_tailings", "daytona_beach", "ottawa_angular"]
cells, e0 = defaultdict(lambda: defaultdict(list)), defaultdict(list)
csrs = sorted({float(r["csr"]) for r in rows})
for r in sorted(rows, key=lambda r: int(r["seed"])):
    k = (r["material"], r["preparation"])
    cells[k][float(r["csr"])].append("—" if r["criterion"] == "none" else f"{float(r['N']):g}")
    if float(r["csr"]) == csrs[0]:
        e0[k].append(float(r["e0"]))
seeds = sorted({int(r["seed"]) for r in rows})
print(f"seeds {'/'.join(map(str, seeds))}")
print("| material | preparation | e0 | " + " | ".join(f"CSR {c:g}" for c in csrs) + " |")
print("|---|---|---|" + "---|" * len(csrs))
for prep in sorted({k[1] for k in cells}, key=lambda p: (p != "pluviation", p)):
    for m in sorted({k[0] for k in cells if k[1] == prep}, key=lambda m: order.index(m) if m in order else 99):
        k = (m, prep)
        print(f"| {m} | {prep} | {sum(e0[k]) / len(e0[k]):.3f} | " + " | ".join("/".join(cells[k][c]) for c in csrs) + " |")
