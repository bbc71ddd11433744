#!/usr/bin/env python3
"""Prints the tables of a stage-2 study of the paper screen
(docs/validation/paper.md): per material, the prepared sample's void
ratio and, for compaction, how many samples reached the target and where
the others ended; then the undrained compression to 15 %: the peak, the
phase transformation (the least p' on the path) and the end state, as
ratios to p0', mean ± sd and the range over the seeds.

It reads the study's runs.csv in STUDY_DIR and each finished run's
summary.json there, or in the RUN_DIRs (a `grainlab study merge` view
of a study still running keeps its tables apart from the runs).

usage: benches/strength_table.py STUDY_DIR [RUN_DIR ...]
"""
import csv, json, os, re, statistics, sys

out = sys.argv[1]
homes = sys.argv[2:] or [out]
runs = list(csv.DictReader(open(f"{out}/runs.csv")))
# Stage 3 runs its cyclic tests into the same directory: the tables here
# are those of the undrained tests (one per sample) when there are any.
if any(r["test"].startswith("undrained") for r in runs):
    runs = [r for r in runs if r["test"].startswith("undrained")]
ORDER = ["glass_beads", "ottawa_rounded", "michigan_dune",
         "syncrude_tailings", "daytona_beach", "ottawa_angular"]
by = {}
for r in runs:
    if r["status"] != "finished":
        continue
    home = next(h for h in homes if os.path.exists(f"{h}/{r['key']}/summary.json"))
    s = json.load(open(f"{home}/{r['key']}/summary.json"))
    by.setdefault(r["material"], []).append(s)
failed = [r for r in runs if r["status"] not in ("finished", "missing")]
missing = [r for r in runs if r["status"] == "missing"]
done = sum(len(v) for v in by.values())
print(f"{done} runs finished, {len(failed)} failed, {len(missing)} not run")
for r in failed:
    print(f"- failed: {r['key']}: {r['status']}")
print()


def stat(v, digits=3):
    if not v:
        return "—"
    m = statistics.mean(v)
    sd = statistics.stdev(v) if len(v) > 1 else 0.0
    return f"{m:.{digits}f} ± {sd:.{digits}f} ({min(v):.{digits}f}–{max(v):.{digits}f})"


def compacted(s):
    """The compaction event: (e on its measure, 'reached' | 'looser' | 'denser'), or None."""
    for ev in s.get("events", []):
        m = re.search(r"compacted to e = ([0-9.]+); target .* (reached|not reached \((\w+)\))$", ev)
        if m:
            return float(m.group(1)), m.group(3) or "reached"
    return None


materials = [m for m in ORDER if m in by] + sorted(m for m in by if m not in ORDER)
compaction = any(compacted(s) for v in by.values() for s in v)
head = "| material | runs | e (box) | e (interior) |"
line = "|---|---|---|---|"
if compaction:
    head += " compaction: reached / looser / denser | e at the end of compaction | e of those denser |"
    line += "---|---|---|"
print(head)
print(line)
for m in materials:
    v = by[m]
    row = f"| {m} | {len(v)} | {stat([s['e'] for s in v])} | {stat([s['e_interior'] for s in v])} |"
    if compaction:
        c = [compacted(s) for s in v if compacted(s)]
        n = {k: sum(1 for x in c if x[1] == k) for k in ("reached", "looser", "denser")}
        below = [x[0] for x in c if x[1] == "denser"]
        below = f"{min(below):.3f}–{max(below):.3f}" if below else "—"
        row += f" {n['reached']} / {n['looser']} / {n['denser']} | {stat([x[0] for x in c])} | {below} |"
    print(row)
print()
print("Undrained compression to 15 %, ratios to p0' (mean ± sd (min–max) over the seeds):")
print()
print("| material | peak q/p0' | γ at peak | least p'/p0' (phase transformation) | γ there | end q/p0' | end p'/p0' |")
print("|---|---|---|---|---|---|---|")
for m in materials:
    u = [s for s in by[m] if "undrained" in s]
    if not u:
        continue
    g = lambda k, f: [s["undrained"][k][f] / (s["undrained"]["p0"] if f in "pq" else 1) for s in u]
    print(f"| {m} | {stat(g('peak', 'q'))} | {stat(g('peak', 'gamma'))} | "
          f"{stat(g('phase_transformation', 'p'))} | {stat(g('phase_transformation', 'gamma'))} | "
          f"{stat(g('end', 'q'))} | {stat(g('end', 'p'))} |")

# How the samples failed: collapse (least p' below 1 % of p0'), recovery
# (end p' above half of p0'), an early peak (at γ ≤ 1 %); the e of those
# that recover against their material's range.
print()
print("| material | collapse (least p' < 0.01 p0') | recover (end p' > 0.5 p0'), at e | early peak (γ ≤ 1 %), q/p0' |")
print("|---|---|---|---|")
tot = [0, 0, 0, 0]
for m in materials:
    u = [s for s in by[m] if "undrained" in s]
    if not u:
        continue
    ratio = lambda s, k, f: s["undrained"][k][f] / s["undrained"]["p0"]
    collapse = sum(1 for s in u if ratio(s, "phase_transformation", "p") < 0.01)
    rec = [s["e"] for s in u if ratio(s, "end", "p") > 0.5]
    early = [ratio(s, "peak", "q") for s in u if s["undrained"]["peak"]["gamma"] <= 0.01]
    tot = [tot[0] + len(u), tot[1] + collapse, tot[2] + len(rec), tot[3] + len(early)]
    rec_e = ", ".join(f"{e:.3f}" for e in sorted(rec))
    span = f"{min(s['e'] for s in u):.3f}–{max(s['e'] for s in u):.3f}"
    early_q = f"{min(early):.3f}–{max(early):.3f}" if early else "—"
    print(f"| {m} | {collapse} of {len(u)} | {len(rec)} of {len(u)}{f' ({rec_e}; all {span})' if rec else ''} | "
          f"{len(early)} of {len(u)}{f' ({early_q})' if early else ''} |")
if tot[0]:
    print(f"| all | {tot[1]} of {tot[0]} | {tot[2]} of {tot[0]} | {tot[3]} of {tot[0]} |")
