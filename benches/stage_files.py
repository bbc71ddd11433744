#!/usr/bin/env python3
"""Writes the study files of stages 2 and 3 of the paper screen
(docs/validation/paper.md) for cells of the packing screen picked by
benches/screen_pick.py, from the screen's design.csv (the levels, as TOML):

- presets/studies/strength_CELL_pluviation.toml: the cell's five settings
  fixed ([set]) on the pluviation base, the paper's six materials, 5
  seeds, undrained compression to 15 %;
- presets/studies/size_CELL.toml: the cell's settings at 5 and 10 mm on
  Glass Beads and Ottawa Angular, one seed;
- presets/studies/strength_CELL_compaction.toml: the cell's grain and
  collision settings (fit, outlines, dashpot; the release and the
  deposition friction belong to the fall) on the compaction base with the
  paper's 40 <-> 5 kPa cycles (mu_factor = 1), the same materials, seeds
  and test;
- with --winner, for stage 3: presets/paper_MATERIAL_pluviation.toml and
  presets/paper_MATERIAL_compaction.toml (the same runs as presets of
  their own), presets/paper_ottawa_rounded_cyclic.toml and
  presets/paper_daytona_beach_cyclic.toml (the Fig. 9 pair), and
  presets/studies/paper_pluviation.toml and paper_compaction.toml: the
  strength studies with the paper's CSR ladder added, run into the
  strength studies' directories so their undrained tests are not run again.

usage: benches/stage_files.py SCREEN_DIR CELL [--winner]
"""
import os, sys

screen, cell = sys.argv[1], sys.argv[2]
winner = "--winner" in sys.argv[3:]
root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
import csv
factors, codes = [], {}  # factors: (field, [level TOML]); codes: cell -> level indices
for d in csv.DictReader(open(f"{screen}/design.csv")):
    f = "ABCDEFGHIJ".index(d["factor"])
    if f == len(factors):
        factors.append((d["field"], [None, None]))
    factors[f][1][int(d["index"])] = d["level"]
    codes.setdefault(d["cell"], []).append(d["index"])
if cell not in codes:
    sys.exit(f"stage_files.py: {cell} is not a cell of {screen}/design.csv")
chosen = [(f, lv[int(i)]) for (f, lv), i in zip(factors, codes[cell])]
letters = "ABCDEFGHIJ"
signs = " ".join(letters[k] + ("+" if i == "1" else "−") for k, i in enumerate(codes[cell]))
FALL = ("preparation.release", "preparation.mu_prep")
MATERIALS = [
    ("glass_beads", "Glass Beads"), ("ottawa_rounded", "Ottawa Rounded Sand"),
    ("michigan_dune", "Michigan Dune Sand"), ("syncrude_tailings", "Syncrude Tailings Sand"),
    ("daytona_beach", "Daytona Beach Sand"), ("ottawa_angular", "Ottawa Angular Sand"),
]
CSR = "[0.03, 0.05, 0.08, 0.1, 0.12, 0.16, 0.2]"
RESPONSES = ('["e", "e_interior", "e_outline", "e_interior_outline", "undrained.peak.q",\n'
             '             "undrained.phase_transformation.p", "undrained.end.q"]')


def write(path, text):
    path = os.path.join(root, path)
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)
    print("wrote", os.path.relpath(path, root))


def settings(prep):
    return [(f, v) for f, v in chosen if prep == "pluviation" or f not in FALL]


def study(prep, csr):
    base = "ottawa_rounded_pluviation" if prep == "pluviation" else "ottawa_rounded_compaction"
    lines = [f'"{f}" = {v}' for f, v in settings(prep)]
    if prep == "compaction":
        lines.append('"preparation.mu_factor" = 1.0   # the paper\'s 40 <-> 5 kPa cycles')
    stage = "3, the paper's design" if csr else "2, strength and compaction"
    test = f"csr = {CSR}\nmax_cycles = 50\n" if csr else ""
    return f"""# Stage {stage}, of issue 31 (docs/validation/paper.md):
# {prep} with the settings of the packing screen's cell {cell} ({signs}),
# picked by benches/screen_pick.py; written by benches/stage_files.py.
#   grainlab study presets/studies/{'paper' if csr else 'strength_' + cell}_{prep}.toml --out runs/strength_{cell}_{prep} --jobs 2
name = "{'paper design' if csr else 'strength'}, screen cell {cell}, {prep}"
base = "{base}"
materials = [{", ".join(f'"{m}"' for m, _ in MATERIALS)}]
seeds = 5
undrained = ["compression"]
{test}responses = {RESPONSES}

[contrast]
plus = ["syncrude_tailings", "daytona_beach", "ottawa_angular"]
minus = ["glass_beads", "michigan_dune", "ottawa_rounded"]
threshold = 0.02

[set]
""" + "\n".join(lines) + "\n"


for prep in ("pluviation", "compaction"):
    write(f"presets/studies/strength_{cell}_{prep}.toml", study(prep, False))

# The sample-size check: the cell at 5 and 10 mm, the two ends of the
# shape range, one seed (the cost rule of stage 2).
write(f"presets/studies/size_{cell}.toml", f"""# Stage 2 of issue 31, the sample-size check (docs/validation/paper.md):
# the packing screen's cell {cell} ({signs}) at 5 mm and 10 mm, Glass Beads
# and Ottawa Angular, one seed (the stage's cost rule); written by
# benches/stage_files.py.
#   grainlab study presets/studies/size_{cell}.toml --out runs/size_{cell} --jobs 2
name = "sample size, screen cell {cell}"
base = "ottawa_rounded_pluviation"
materials = ["glass_beads", "ottawa_angular"]
seeds = [1]
responses = ["e", "e_interior", "e_outline", "e_interior_outline"]

[contrast]
plus = ["ottawa_angular"]
minus = ["glass_beads"]
threshold = 0.02

[set]
""" + "\n".join(f'"{f}" = {v}' for f, v in settings("pluviation")) + """

[[factor]]
field = "sample"
levels = [{ width = 5e-3, height = 5e-3 }, { width = 1e-2, height = 1e-2 }]
""")

if not winner:
    sys.exit(0)


def describe(prep):
    """What the run does, in the words of the base presets' descriptions."""
    got = dict(settings(prep))
    fit = "clumps inscribed in the outlines" if "inscribed" in got.get("sample.fit", "") else "area-matched clumps"
    outlines = "concave" if "concave" in got.get("sample.outlines", "") else "convex"
    beta = "a limited dashpot (beta = 0.7)" if "0.7" in got.get("engine.damping", "") else "elastic impacts"
    if prep == "pluviation":
        fall = "rained in one at a time" if "rain" in got.get("preparation.release", "") else "released from a suspended cloud"
        mu = " at deposition friction 0.5, restored to 0.25" if "0.5" in got.get("preparation.mu_prep", "") else ""
        return (f"{outlines.capitalize()} outlines, {fit}, {beta}; grains {fall}{mu}, settle, are cropped "
                f"at 5 mm, then consolidated to 40 kPa by servo walls.")
    return (f"{outlines.capitalize()} outlines, {fit}, {beta}; circles at e = 0.3 converted to the shapes, "
            f"compacted towards e = 0.245 by the paper's 40 <-> 5 kPa cycles (at most 10), consolidated to 40 kPa.")


def preset(material, title, prep, base_text, cyclic=None):
    """The base preset's text with the material, a name and the settings
    inserted under their sections."""
    out, pending = [], {}
    for f, v in settings(prep):
        sec, key = f.split(".", 1)
        pending.setdefault(sec, []).append(f"{key} = {v}")
    if prep == "compaction":
        base_text = base_text.replace("mu_factor = 0.97    # friction ladder; 1: the paper's unload/reload cycles",
                                      "mu_factor = 1.0     # the paper's 40 <-> 5 kPa unload/reload cycles")
    for line in base_text.splitlines():
        if line.startswith("name = "):
            line = f'name = "{title} — {prep}, the paper screen\'s settings (cell {cell})"'
        if line.startswith("description = "):
            line = f'description = "{describe(prep)}"'
        if line.startswith("material = "):
            line = f'material = "{material}"'
        if line.startswith("csr = ") and cyclic:
            line = f"csr = {cyclic}          # tau_cyc / p0'"
        out.append(line)
        sec = line.strip()[1:-1] if line.startswith("[") and not line.startswith("[[") else None
        if sec in pending:
            out.extend(pending.pop(sec))
    for sec, keys in pending.items():
        # Sections the base does not have go before [consolidation].
        at = out.index("[consolidation]")
        out[at:at] = [f"[{sec}]"] + keys + [""]
    head = (f"# {title}, {prep} with the settings of the packing screen's cell {cell}\n"
            f"# ({signs}: {'; '.join(f'{f} = {v}' for f, v in settings(prep))}),\n"
            f"# the winning settings of issue 31's stage 3 (docs/validation/paper.md);\n"
            f"# written by benches/stage_files.py from the base preset below.\n")
    return head + "\n".join(l for l in out if not l.startswith("#")) + "\n"


plu = open(os.path.join(root, "presets/ottawa_rounded_pluviation.toml")).read()
com = open(os.path.join(root, "presets/ottawa_rounded_compaction.toml")).read()
cyc = open(os.path.join(root, "presets/ottawa_rounded_cyclic.toml")).read()
for m, title in MATERIALS:
    write(f"presets/paper_{m}_pluviation.toml", preset(m, title, "pluviation", plu))
    write(f"presets/paper_{m}_compaction.toml", preset(m, title, "compaction", com))
write("presets/paper_ottawa_rounded_cyclic.toml",
      preset("ottawa_rounded", "Ottawa Rounded Sand", "compaction", cyc, "0.05"))
write("presets/paper_daytona_beach_cyclic.toml",
      preset("daytona_beach", "Daytona Beach Sand", "compaction", cyc, "0.16"))
for prep in ("pluviation", "compaction"):
    write(f"presets/studies/paper_{prep}.toml", study(prep, True))
