"""Walls against periodic cells, per material, from sweep directories: the
grains, the void ratio (box and interior) and mechanical coordination Z_m at
the start of cycling (means over the seeds, from each sample's first
cyclic history row), how many runs liquefied and how many flowed before the
first reversal (N <= 0.5), and CRR at N = 15 with its 95 % bootstrap
interval from the sweep's crr.csv, fitted to the liquefied runs with N = 0
counted as 0.5 ("fit points").
usage: walls_vs_periodic.py [--prep=PREPARATION] LABEL=DIR[,SHARD_DIR...] ...
(the first directory holds the merged csr_n.csv and crr.csv; job directories
are looked for in all of them)"""
import csv, glob, json, os, statistics, sys

args = [a for a in sys.argv[1:] if not a.startswith("--prep=")]
only = [a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--prep=")]
print("| material | sample | grains | e box | e interior | Z_m | liquefied | N ≤ 0.5 | fit points | CRR(N=15) | 95 % interval |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for arg in args:
    label, ds = arg.split("=", 1)
    d, *shards = ds.split(",")
    crr = {(r["material"], r["preparation"]): r for r in csv.DictReader(open(f"{d}/crr.csv"))}
    runs = list(csv.DictReader(open(f"{d}/csr_n.csv")))
    for (material, prep) in sorted({(r["material"], r["preparation"]) for r in runs}):
        if only and prep not in only:
            continue
        mine = [r for r in runs if (r["material"], r["preparation"]) == (material, prep)]
        starts, grains = {}, set()
        jobs = [j for x in [d, *shards] for j in glob.glob(f"{x}/{material}_{prep}_csr*_seed*")]
        for job in sorted(jobs):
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
        fit = (c["points"], f"{float(c['CRR15']):.3f}", (f"{float(c['CRR15_lo']):.3f}–{float(c['CRR15_hi']):.3f}" if c.get("CRR15_lo") else c.get("CRR15_interval", "none"))) \
            if c and c["CRR15"] not in ("", "nan", "NaN") else (c["points"] if c else "0", "—", "—")
        g = "/".join(str(x) for x in sorted(grains))
        print(f"| {material} | {label}, {prep} | {g} | {mean(0):.3f} | {mean(1):.3f} | {mean(2):.2f} | "
              f"{liq}/{len(mine)} | {flow}/{len(mine)} | {fit[0]} | {fit[1]} | {fit[2]} |")
