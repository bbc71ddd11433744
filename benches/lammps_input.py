"""Writes a LAMMPS data file and input script for a packing (docs/physics.md §8) in the
benchmark scene of docs/performance.md. usage: lammps_input.py CSV OUT STEPS
(`read_packing` and `write_data` are shared with lammps_deck.py.)"""
import csv, math, os, sys

RHO = 2650.0


def read_packing(src):
    """The rows of a packing CSV and its box (xmin, xmax, ymin, ymax)."""
    rows = list(csv.DictReader(open(src)))
    box = tuple(map(float, open(os.path.splitext(src)[0] + ".box").read().split()))
    return rows, box


def write_data(path, rows, box, pad=0.0):
    """A LAMMPS data file of the packing, in a simulation box `pad` larger
    than the packing's box on every side."""
    xmin, xmax, ymin, ymax = box
    clumps = "grain" in rows[0]
    with open(path, "w") as f:
        f.write("grainlab benchmark packing\n\n%d atoms\n1 atom types\n\n" % len(rows))
        f.write("%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # %s\n\n"
                % (xmin - pad, xmax + pad, ymin - pad, ymax + pad, "hybrid" if clumps else "sphere"))
        for k, r in enumerate(rows, 1):
            x, y, rad = float(r["x"]), float(r["y"]), float(r["r"])
            if clumps:
                # hybrid sphere molecular: id type x y z diameter density molecule
                f.write("%d 1 %.17g %.17g 0 %.17g %.17g %d\n" % (k, x, y, 2 * rad, RHO, int(r["grain"])))
            else:
                # sphere: id type diameter density x y z; 2d density is mass/area
                f.write("%d 1 %.17g %.17g %.17g %.17g 0\n" % (k, 2 * rad, RHO, x, y))


def main():
    src, out, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
    rows, (xmin, xmax, ymin, ymax) = read_packing(src)
    clumps = "grain" in rows[0]
    rho = RHO
    write_data(out + ".data", rows, (xmin, xmax, ymin, ymax))
    style = "hybrid sphere molecular" if clumps else "sphere"
    integrate = ("mass 1 1.0\nfix rig all rigid/small molecule\nneigh_modify exclude molecule/intra all"
                 if clumps else "fix nve all nve/sphere disc")
    with open(out + ".in", "w") as f:
        f.write(f"""units si
dimension 2
boundary f f p
atom_style {style}
atom_modify map array
comm_modify vel yes
read_data {out}.data
set type 1 density/disc {rho}
pair_style gran/hooke/history 1e8 1e8 333942 0 0.25 0
pair_coeff * *
neighbor 4e-5 bin
neigh_modify delay 0 every 1 check yes
{integrate}
fix 2d all enforce2d
fix grav all gravity 9.81 vector 0 -1 0
fix wx all wall/gran hooke 1e8 0 333942 0 0 0 xplane {xmin!r} {xmax!r}
fix wy all wall/gran hooke 1e8 0 333942 0 0 0 yplane {ymin!r} {ymax!r}
timestep 1.8249e-7
thermo_style custom step atoms
thermo {steps}
run {steps}
""")



if __name__ == "__main__":
    main()
