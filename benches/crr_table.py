"""CRR at N = 15 per material and preparation from a sweep's crr.csv, beside
the same samples' undrained compression peak and phase transformation and
the material's mean angularity factor AF (from `grainlab shapes list
--json`), and Spearman's rank correlation of CRR with AF per preparation.
A study's directory works too: a one-cell study's preparations carry
the sweep's labels, a study of several cells adds the cell
(`pluviation_c03`, ...).
usage: crr_table.py SWEEP_DIR [GRAINLAB_BINARY]"""
import csv, json, subprocess, sys

out = sys.argv[1]
binary = sys.argv[2] if len(sys.argv) > 2 else "target/release/grainlab"
af = {}
for line in subprocess.run([binary, "shapes", "list", "--json"], capture_output=True, text=True, check=True).stdout.splitlines():
    j = json.loads(line)
    af[j["material"]] = j["af_mean"]
rows = list(csv.DictReader(open(f"{out}/crr.csv")))
KNOWN = ["pluviation", "compaction", "compaction_cycles"]


def in_order(labels):
    """A sweep's preparations in their usual order, then any others (a study's cells)."""
    return [p for p in KNOWN if p in labels] + sorted(set(labels) - set(KNOWN))


preps = in_order({r["preparation"] for r in rows})


def ranks(v):
    order = sorted(range(len(v)), key=lambda k: v[k])
    r = [0.0] * len(v)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
            j += 1
        for k in order[i:j + 1]:
            r[k] = (i + j) / 2 + 1
        i = j + 1
    return r


def spearman(x, y):
    rx, ry = ranks(x), ranks(y)
    n = len(x)
    mx, my = sum(rx) / n, sum(ry) / n
    cov = sum((a - mx) * (b - my) for a, b in zip(rx, ry))
    return cov / (sum((a - mx) ** 2 for a in rx) * sum((b - my) ** 2 for b in ry)) ** 0.5


print("| preparation | material | AF % | points | CRR(N=15) | 95 % interval | undrained peak q/p0' | PT p'/p0' |")
print("|---|---|---|---|---|---|---|---|")
def interval(r):
    """The 95 % interval, or why crr.csv gives none."""
    if r.get("CRR15_lo"):
        return f"{float(r['CRR15_lo']):.3f}–{float(r['CRR15_hi']):.3f}"
    return r.get("CRR15_interval", "none")


for prep in preps:
    xs, ys = [], []
    for r in sorted((r for r in rows if r["preparation"] == prep), key=lambda r: af.get(r["material"], 0)):
        a = af.get(r["material"], float("nan"))
        und = f"{float(r['peak_q_p0']):.3f} | {float(r['pt_p_p0']):.3f}" if r.get("peak_q_p0") else "| "
        if r["CRR15"]:
            xs.append(a)
            ys.append(float(r["CRR15"]))
            print(f"| {prep} | {r['material']} | {a:.1f} | {r['points']} | {float(r['CRR15']):.3f} | {interval(r)} | {und} |")
        else:
            print(f"| {prep} | {r['material']} | {a:.1f} | {r['points']} | no fit (fewer than two distinct N) | | {und} |")
    if len(xs) >= 3:
        print(f"\n{prep}: Spearman rank correlation of CRR(N=15) with AF = {spearman(xs, ys):+.2f} over {len(xs)} materials\n")

# The undrained tests per seed: bimodal states hide in a mean.
und = list(csv.DictReader(open(f"{out}/undrained.csv"))) if __import__("os").path.exists(f"{out}/undrained.csv") else []
if und:
    print("| material | preparation | peak q/p0', per seed | PT p'/p0', per seed |")
    print("|---|---|---|---|")
    for prep in in_order({u["preparation"] for u in und}):
        for m in sorted({u["material"] for u in und}, key=lambda m: af.get(m, 0)):
            r = sorted((u for u in und if u["material"] == m and u["preparation"] == prep and u["direction"] == "compression"), key=lambda u: int(u["seed"]))
            if r:
                peak = " ".join(f"{float(u['peak_q_p0']):.2f}" for u in r)
                pt = " ".join(f"{float(u['pt_p_p0']):.2f}" for u in r)
                print(f"| {m} | {prep} | {peak} | {pt} |")
