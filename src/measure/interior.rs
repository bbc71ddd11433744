//! Void ratio in an interior window: the box inset by a distance from every
//! wall, so that the looser packing against the walls (0.03–0.05 in e in a
//! box 12 D50 wide) does not count. Each grain contributes its solid area
//! times the fraction of its disk union inside the window: 1 or 0 for the
//! grains wholly inside or outside, and for the few the window's edge cuts,
//! the fraction of a fixed midpoint grid over the grain that lies in both
//! (deterministic, error about a hundredth of a grain's area).

use crate::math::Real;
use crate::sim::Simulation;

/// Grid points per side over a grain the window's edge cuts.
const GRID: usize = 48;

/// The interior window `[x0, x1, y0, y1]`: the walls' box inset by `inset`
/// (m) on every side, or `None` without walls or when nothing is left.
pub fn window(sim: &Simulation, inset: Real) -> Option<[Real; 4]> {
    let p = sim.walls()?.pos;
    let w = [p[0] + inset, p[1] - inset, p[2] + inset, p[3] - inset];
    (w[1] > w[0] && w[3] > w[2]).then_some(w)
}

/// Void ratio `(A_window − A_solid)/A_solid` inside the window inset by
/// `inset` (m) from every wall; `None` without walls, when the inset leaves
/// no window, or when no solid lies in it.
pub fn void_ratio(sim: &Simulation, inset: Real) -> Option<Real> {
    let win = window(sim, inset)?;
    let grains = sim.grains();
    let kin = &sim.disks().kin;
    let mut solid = 0.0;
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
            let (mut in_union, mut in_both) = (0usize, 0usize);
            for i in 0..GRID {
                let x = b[0] + (i as Real + 0.5) * (b[1] - b[0]) / GRID as Real;
                for j in 0..GRID {
                    let y = b[2] + (j as Real + 0.5) * (b[3] - b[2]) / GRID as Real;
                    let covered = disks
                        .iter()
                        .any(|d| (d.p.x - x).powi(2) + (d.p.y - y).powi(2) <= d.r * d.r);
                    if covered {
                        in_union += 1;
                        if x >= win[0] && x <= win[1] && y >= win[2] && y <= win[3] {
                            in_both += 1;
                        }
                    }
                }
            }
            in_both as Real / in_union.max(1) as Real
        };
        solid += fraction * grains.area[g];
    }
    let area = (win[1] - win[0]) * (win[3] - win[2]);
    (solid > 0.0).then(|| (area - solid) / solid)
}
