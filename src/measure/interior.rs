//! Void ratio in an interior window: the box inset by a distance from every
//! wall, so that the looser packing against the walls (0.03–0.05 in e in a
//! box 12 D50 wide) does not count. Each grain contributes its solid area
//! times the fraction of it inside the window: 1 or 0 for the grains wholly
//! inside or outside, and for the few the window's edge cuts, the fraction
//! of its disks' area inside, each disk clipped by the window's edges in
//! closed form (circular segments). That is exact for single disks away
//! from the window's corners; for a clump it counts the member disks'
//! overlaps inside and out alike, so the fraction stays close. It costs a
//! few operations per disk, so every history row can afford it.

use crate::math::Real;
use crate::sim::Simulation;

/// The interior window `[x0, x1, y0, y1]`: the walls' box inset by `inset`
/// (m) on every side, or `None` without walls or when nothing is left.
pub fn window(sim: &Simulation, inset: Real) -> Option<[Real; 4]> {
    let p = sim.walls()?.pos;
    let w = [p[0] + inset, p[1] - inset, p[2] + inset, p[3] - inset];
    (w[1] > w[0] && w[3] > w[2]).then_some(w)
}

/// Void ratio `(A_window − A_solid)/A_solid` inside the window inset by
/// `inset` (m) from every wall; `None` without walls, when the inset leaves
/// no window, or when no solid lies in it. A periodic cell has no walls
/// to keep away from: its interior is the whole cell.
pub fn void_ratio(sim: &Simulation, inset: Real) -> Option<Real> {
    void_ratios(sim, inset)[0]
}

/// [`void_ratio`] on the grains' outline areas (`e_interior_outline`).
pub fn void_ratio_outline(sim: &Simulation, inset: Real) -> Option<Real> {
    void_ratios(sim, inset)[1]
}

/// [`void_ratio`] and [`void_ratio_outline`] from one pass over the
/// grains (each grain's share of the window found once, for both).
pub fn void_ratios(sim: &Simulation, inset: Real) -> [Option<Real>; 2] {
    if sim.cell().is_some() {
        return [super::void_ratio(sim), super::void_ratio_outline(sim)];
    }
    let Some(win) = window(sim, inset) else {
        return [None; 2];
    };
    let g = sim.grains();
    let area = (win[1] - win[0]) * (win[3] - win[2]);
    solids_in(sim, &win, [&g.area, &g.outline_area])
        .map(|solid| (solid > 0.0).then(|| (area - solid) / solid))
}

/// The grains' area inside the window `win` `[x0, x1, y0, y1]` (m²), for
/// each of `areas`: each grain's entry (its solid, or its outline) times
/// the fraction of its disks' area inside.
pub fn solids_in<const N: usize>(
    sim: &Simulation,
    win: &[Real; 4],
    areas: [&[Real]; N],
) -> [Real; N] {
    let grains = sim.grains();
    let kin = &sim.disks().kin;
    let mut solid = [0.0; N];
    for g in 0..grains.len() {
        let disks = &kin[grains.disks(g)];
        let mut b = [
            Real::INFINITY,
            Real::NEG_INFINITY,
            Real::INFINITY,
            Real::NEG_INFINITY,
        ];
        for d in disks {
            b = [
                b[0].min(d.p.x - d.r),
                b[1].max(d.p.x + d.r),
                b[2].min(d.p.y - d.r),
                b[3].max(d.p.y + d.r),
            ];
        }
        let fraction = if b[0] >= win[0] && b[1] <= win[1] && b[2] >= win[2] && b[3] <= win[3] {
            1.0
        } else if b[1] <= win[0] || b[0] >= win[1] || b[3] <= win[2] || b[2] >= win[3] {
            0.0
        } else {
            let (mut inside, mut all) = (0.0, 0.0);
            for d in disks {
                let area = std::f64::consts::PI * d.r * d.r;
                // Signed distances from the centre to each edge, inward positive.
                let h = [
                    d.p.x - win[0],
                    win[1] - d.p.x,
                    d.p.y - win[2],
                    win[3] - d.p.y,
                ];
                inside += if h.iter().filter(|&&h| h.abs() < d.r).count() >= 2 {
                    // Cut by two edges (a corner, or a window narrower than
                    // the disk): by a fixed grid over the disk.
                    area * grid_fraction(d.p.x, d.p.y, d.r, win)
                } else {
                    let cut: Real = h.iter().map(|&h| segment_outside(d.r, h)).sum();
                    (area - cut).clamp(0.0, area)
                };
                all += area;
            }
            inside / all
        };
        for (s, a) in solid.iter_mut().zip(areas) {
            *s += fraction * a[g];
        }
    }
    solid
}

/// The solid fraction of a walled sample in bands of a third of the box:
/// horizontal (`bottom`, `middle`, `top`) and vertical (`left`, `centre`,
/// `right`). Whether the fabric near the walls, the floor or the free
/// surface differs from the middle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Bands {
    /// The lowest third.
    pub bottom: Real,
    /// The middle third, horizontally.
    pub middle: Real,
    /// The highest third.
    pub top: Real,
    /// The third along the left wall.
    pub left: Real,
    /// The middle third, vertically.
    pub centre: Real,
    /// The third along the right wall.
    pub right: Real,
}

/// The solid in each grain's share of [`Bands`]: its disk union (what
/// contacts see) or its outline (what a scan of the grains counts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solid {
    /// The disk union of each clump.
    Union,
    /// The outline each clump was fitted to.
    Outline,
}

/// [`Bands`] of a walled sample on one [`Solid`]; `None` without walls.
pub fn bands(sim: &Simulation, solid: Solid) -> Option<Bands> {
    let [x0, x1, y0, y1] = sim.walls()?.pos;
    let area = match solid {
        Solid::Union => &sim.grains().area,
        Solid::Outline => &sim.grains().outline_area,
    };
    let fraction =
        |win: [Real; 4]| solids_in(sim, &win, [area])[0] / ((win[1] - win[0]) * (win[3] - win[2]));
    let (dx, dy) = ((x1 - x0) / 3.0, (y1 - y0) / 3.0);
    Some(Bands {
        bottom: fraction([x0, x1, y0, y0 + dy]),
        middle: fraction([x0, x1, y0 + dy, y1 - dy]),
        top: fraction([x0, x1, y1 - dy, y1]),
        left: fraction([x0, x0 + dx, y0, y1]),
        centre: fraction([x0 + dx, x1 - dx, y0, y1]),
        right: fraction([x1 - dx, x1, y0, y1]),
    })
}

/// Grid points per side over a disk two window edges cut.
const GRID: usize = 64;

/// The fraction of the disk at `(x, y)` of radius `r` inside `win`, by a
/// midpoint grid over its bounding square. Each grid row's offset from the
/// centre, squared, and whether it lies in the window's height are formed
/// once, not at every point (the same values: the same operations), and
/// the points counted without a branch; the counts are integers, so the
/// fraction is the point-by-point test's to the bit.
fn grid_fraction(x: Real, y: Real, r: Real, win: &[Real; 4]) -> Real {
    let at = |c: Real, k: usize| c - r + (k as Real + 0.5) * 2.0 * r / GRID as Real;
    let (mut dy2, mut in_y) = ([0.0; GRID], [false; GRID]);
    for j in 0..GRID {
        let py = at(y, j);
        dy2[j] = (py - y).powi(2);
        in_y[j] = py >= win[2] && py <= win[3];
    }
    let r2 = r * r;
    let (mut disk, mut both) = (0usize, 0usize);
    for i in 0..GRID {
        let px = at(x, i);
        let (dx2, in_x) = ((px - x).powi(2), px >= win[0] && px <= win[1]);
        for j in 0..GRID {
            let inside = dx2 + dy2[j] <= r2;
            disk += inside as usize;
            both += (inside & in_x & in_y[j]) as usize;
        }
    }
    both as Real / disk.max(1) as Real
}

/// The area of a disk of radius `r` beyond a straight edge at signed
/// distance `h` from its centre (positive: the centre is on the inner side).
fn segment_outside(r: Real, h: Real) -> Real {
    if h >= r {
        0.0
    } else if h <= -r {
        std::f64::consts::PI * r * r
    } else {
        // Segment of height r − h: r²·acos(h/r) − h·sqrt(r² − h²).
        r * r * (h / r).acos() - h * (r * r - h * h).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::{grid_fraction, segment_outside, Real, GRID};
    use std::f64::consts::PI;

    /// The grid's fraction point by point, as it was first written.
    fn grid_fraction_by_point(x: Real, y: Real, r: Real, win: &[Real; 4]) -> Real {
        let (mut disk, mut both) = (0usize, 0usize);
        for i in 0..GRID {
            let px = x - r + (i as Real + 0.5) * 2.0 * r / GRID as Real;
            for j in 0..GRID {
                let py = y - r + (j as Real + 0.5) * 2.0 * r / GRID as Real;
                if (px - x).powi(2) + (py - y).powi(2) <= r * r {
                    disk += 1;
                    if px >= win[0] && px <= win[1] && py >= win[2] && py <= win[3] {
                        both += 1;
                    }
                }
            }
        }
        both as Real / disk.max(1) as Real
    }

    /// The grid counts the points of the point-by-point test, bit for bit,
    /// on disks cut by a window's corner, by two opposite edges, wholly in
    /// and wholly out, with edges through grid points; and a quarter disk
    /// is a quarter to the grid's resolution.
    #[test]
    fn the_grid_counts_the_points_one_by_one() {
        let win = [0.0, 1.0, 0.0, 2.0];
        let mut cases = vec![
            (0.0, 0.0, 0.3),
            (1.0, 2.0, 0.25),
            (0.5, 1.0, 0.7),
            (0.5, 1.0, 0.1),
            (5.0, 5.0, 0.2),
            (0.02, 1.98, 1e-3),
            (-0.1, 0.05, 0.15),
        ];
        // Both edges through grid points: column 40 at x = 1, row 20 at
        // y = 2, exactly (all in binary fractions).
        cases.push((0.8671875, 2.1796875, 0.5));
        for k in 0..40 {
            let k = k as Real;
            let (x, y) = (
                0.05 * (k * 1.7).sin() + (k % 2.0),
                2.0 * (k % 3.0) / 2.0 + 0.1 * k.cos(),
            );
            cases.push((x, y, 0.05 + 0.01 * k));
        }
        for (x, y, r) in cases {
            let (fast, slow) = (
                grid_fraction(x, y, r, &win),
                grid_fraction_by_point(x, y, r, &win),
            );
            assert_eq!(
                fast.to_bits(),
                slow.to_bits(),
                "disk ({x}, {y}) r {r}: {fast} vs {slow}"
            );
        }
        let quarter = grid_fraction(0.0, 0.0, 0.3, &win);
        assert!((quarter - 0.25).abs() < 0.02, "a quarter disk: {quarter}");
    }

    #[test]
    fn segments_of_a_unit_disk() {
        assert_eq!(segment_outside(1.0, 2.0), 0.0);
        assert!((segment_outside(1.0, 0.0) - PI / 2.0).abs() < 1e-15);
        assert!((segment_outside(1.0, -3.0) - PI).abs() < 1e-15);
        let (a, b) = (segment_outside(1.0, 0.3), segment_outside(1.0, -0.3));
        assert!((a + b - PI).abs() < 1e-14, "complementary segments");
    }
}
