"""Walls against periodic cells, per material, from sweep directories: the
grains, the void ratio (box and interior) and mechanical coordination Z_m at
the start of cycling (means over the seeds, from each sample's first
cyclic history row), how many runs liquefied and how many flowed before the
first reversal (N <= 0.5), and CRR at N = 15 with its 95 % bootstrap
interval from the sweep's crr.csv.
usage: walls_vs_periodic.py [--prep=PREPARATION] LABEL=SWEEP_DIR [LABEL=SWEEP_DIR ...]"""
import csv, glob, json, os, statistics, sys

args = [a for a in sys.argv[1:] if not a.startswith("--prep=")]
only = [a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--prep=")]
print("| material | sample | grains | e box | e interior | Z_m | liquefied | N ≤ 0.5 | CRR(N=15) | 95 % interval |")
print("|---|---|---|---|---|---|---|---|---|---|")
rows = []
for arg in args:
    label, d = arg.split("=", 1)
    crr = {(r["material"], r["preparation"]): r for r in csv.DictReader(open(f"{d}/crr.csv"))}
    runs = list(csv.DictReader(open(f"{d}/csr_n.csv")))
    for (material, prep) in sorted({(r["material"], r["preparation"]) for r in runs}):
        if only and prep not in only:
            continue
        mine = [r for r in runs if (r["material"], r["preparation"]) == (material, prep)]
        starts, grains = {}, set()
        for job in glob.glob(f"{d}/{material}_{prep}_csr*_seed*"):
            seed = job.rsplit("seed", 1)[1]
            if seed in starts or not os.path.exists(f"{job}/history.csv"):
                continue
            h = list(csv.DictReader(open(f"{job}/history.csv")))
            c = [x for x in h if x["stage"] == "cyclic"]
            if c:
                starts[seed] = (float(c[0]["e"]), float(c[0]["e_interior"]), float(c[0]["Z_mechanical"]))
            grains.add(json.load(open(f"{job}/summary.json"))["grains"])
        if not starts:
            continue
        mean = lambda k: statistics.mean(s[k] for s in starts.values())
        liq = sum(r["criterion"] != "none" for r in mine)
        flow = sum(r["criterion"] != "none" and float(r["N"]) <= 0.5 for r in mine)
        c = crr.get((material, prep))
        fit = (f"{float(c['CRR15']):.3f}", f"{float(c['CRR15_lo']):.3f}–{float(c['CRR15_hi']):.3f}") \
            if c and c["CRR15"] not in ("", "nan", "NaN") else ("—", "—")
        g = "/".join(str(x) for x in sorted(grains))
        print(f"| {material} | {label}, {prep} | {g} | {mean(0):.3f} | {mean(1):.3f} | {mean(2):.2f} | "
              f"{liq}/{len(mine)} | {flow}/{len(mine)} | {fit[0]} | {fit[1]} |")
