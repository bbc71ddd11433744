"""Writes the LAMMPS deck of presets/lammps_deck.toml for a packing (docs/physics.md §8):
no gravity, 2,000 steps at rest, then four frictionless granular walls moving
inward at strain rate RATE until the area strain reaches EV. Prints p (from
the pair virial over the walls' current area) and the area strain every 1000
steps. With `periodic`, the deck of presets/lammps_deck_periodic.toml: the
packing's box is a periodic cell, compressed by `fix deform` at the true
strain rate RATE on each axis (`remap x`), p over the cell's area.
usage: lammps_deck.py CSV OUT [RATE] [EV] [periodic]"""
import math, sys
from lammps_input import read_packing, write_data

src, out = sys.argv[1], sys.argv[2]
rate = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
ev = float(sys.argv[4]) if len(sys.argv) > 4 else 0.03
periodic = len(sys.argv) > 5 and sys.argv[5] == "periodic"
rows, (xlo, xhi, ylo, yhi) = read_packing(src)
W, H = xhi - xlo, yhi - ylo
rho, relax, dt = 2650.0, 2000, 1.8249e-7


def header(boundary):
    """The deck's first lines: the packing, the contact law, the integrator."""
    return f"""units si
dimension 2
boundary {boundary}
atom_style sphere
atom_modify map array
comm_modify vel yes
read_data {out}.data
set type 1 density/disc {rho}
pair_style gran/hooke/history 1e8 1e8 333942 0 0.25 0
pair_coeff * *
neighbor 4e-5 bin
neigh_modify delay 0 every 1 check yes
fix nve all nve/sphere disc
fix 2d all enforce2d
timestep {dt!r}
"""

# Walls at constant speed 0.5*rate*L: the area strain 1-(1-rate t)^2 reaches EV at
t_end = (1 - math.sqrt(1 - ev)) / rate
steps = relax + int(math.ceil(t_end / dt / 1000.0)) * 1000 + 1000
if periodic:
    # L = L0 exp(-rate t) on each axis: area strain 1 - exp(-2 rate t).
    t_end = -math.log(1 - ev) / (2 * rate)
    steps = int(math.ceil(t_end / dt / 1000.0)) * 1000 + 1000
    write_data(out + ".data", rows, (xlo, xhi, ylo, yhi))
    with open(out + ".in", "w") as f:
        f.write(header("p p p") + f"""compute st all stress/atom NULL pair
compute sxx all reduce sum c_st[1]
compute syy all reduce sum c_st[2]
variable area equal "lx*ly"
variable ev equal "1-v_area/({W!r}*{H!r})"
variable p equal "-(c_sxx+c_syy)/(2*v_area)"
thermo_style custom step v_ev v_p
thermo_modify format float %.10g
thermo 1000
run {relax}
fix squeeze all deform 1 x trate {-rate!r} y trate {-rate!r} remap x
run {steps}
""")
    sys.exit(0)
# The simulation box is a little larger than the walls, which move inward.
write_data(out + ".data", rows, (xlo, xhi, ylo, yhi), pad=1e-3)
move = f"0.5*{rate!r}*(step>{relax})*(step-{relax})*{dt!r}"
with open(out + ".in", "w") as f:
    f.write(header("f f p") + f"""variable dx equal "{move}*{W!r}"
variable dy equal "{move}*{H!r}"
variable mdx equal "-v_dx"
variable mdy equal "-v_dy"
region wl plane {xlo!r} 0 0 1 0 0 side in move v_dx NULL NULL units box
region wr plane {xhi!r} 0 0 -1 0 0 side in move v_mdx NULL NULL units box
region wb plane 0 {ylo!r} 0 0 1 0 side in move NULL v_dy NULL units box
region wt plane 0 {yhi!r} 0 0 -1 0 side in move NULL v_mdy NULL units box
fix fwl all wall/gran/region hooke 1e8 0 333942 0 0 0 region wl
fix fwr all wall/gran/region hooke 1e8 0 333942 0 0 0 region wr
fix fwb all wall/gran/region hooke 1e8 0 333942 0 0 0 region wb
fix fwt all wall/gran/region hooke 1e8 0 333942 0 0 0 region wt
compute st all stress/atom NULL pair
compute sxx all reduce sum c_st[1]
compute syy all reduce sum c_st[2]
variable area equal "({W!r}-2*v_dx)*({H!r}-2*v_dy)"
variable ev equal "1-v_area/({W!r}*{H!r})"
variable p equal "-(c_sxx+c_syy)/(2*v_area)"
thermo_style custom step v_ev v_p
thermo_modify format float %.10g
thermo 1000
run {steps}
""")
