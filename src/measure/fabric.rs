//! The contact fabric beyond Z: the mechanical coordination number with
//! rattlers removed, and the fraction of contacts that slide.
//!
//! A rattler is a grain with fewer than two contacts (with other grains or
//! walls) that are not themselves with rattlers; rattlers are removed
//! repeatedly until none is left. `Z_m = 2·(grain pairs in contact among
//! the rest)/(grains left)`, a pair touching at several points counting
//! once, as for `Z`.

use crate::math::Real;
use crate::sim::Simulation;

/// The fabric of a sample.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Fabric {
    /// Mechanical coordination number, rattlers removed (0 when all rattle).
    pub z_mechanical: Real,
    /// Grains removed as rattlers.
    pub rattlers: usize,
    /// Fraction of grain–grain contact points at the Coulomb limit
    /// (`|F_s| ≥ μ·F_n`, to round-off); 0 without contacts.
    pub sliding_fraction: Real,
}

/// The fabric now.
pub fn fabric(sim: &Simulation) -> Fabric {
    let n = sim.grains().len();
    let mu = sim.params().mu;
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    let (mut points, mut sliding) = (0usize, 0usize);
    for c in sim.pair_contacts() {
        pairs.push((c.grain_a.min(c.grain_b), c.grain_a.max(c.grain_b)));
        points += 1;
        if c.normal_force > 0.0 && c.shear_force.abs() >= mu * c.normal_force * (1.0 - 1e-9) {
            sliding += 1;
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    // Wall contacts hold a grain too: one per wall and grain.
    let mut walls: Vec<(u32, u32)> = Vec::new();
    let contacts = sim.contacts();
    let grain_of = &sim.disks().grain;
    for (w, f) in contacts.walls.iter().zip(&contacts.wall_forces) {
        if f.1 > 0.0 {
            walls.push((grain_of[w.disk as usize], w.wall));
        }
    }
    walls.sort_unstable();
    walls.dedup();
    let mut degree = vec![0u32; n];
    for &(a, b) in &pairs {
        degree[a as usize] += 1;
        degree[b as usize] += 1;
    }
    for &(g, _) in &walls {
        degree[g as usize] += 1;
    }
    let mut removed = vec![false; n];
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
    for &(a, b) in &pairs {
        neighbours[a as usize].push(b);
        neighbours[b as usize].push(a);
    }
    let mut queue: Vec<usize> = (0..n).filter(|&g| degree[g] < 2).collect();
    while let Some(g) = queue.pop() {
        if removed[g] {
            continue;
        }
        removed[g] = true;
        for &o in &neighbours[g] {
            let o = o as usize;
            if !removed[o] {
                degree[o] -= 1;
                if degree[o] < 2 {
                    queue.push(o);
                }
            }
        }
    }
    let left = removed.iter().filter(|r| !**r).count();
    let kept = pairs
        .iter()
        .filter(|&&(a, b)| !removed[a as usize] && !removed[b as usize])
        .count();
    Fabric {
        z_mechanical: if left > 0 {
            2.0 * kept as Real / left as Real
        } else {
            0.0
        },
        rattlers: n - left,
        sliding_fraction: if points > 0 {
            sliding as Real / points as Real
        } else {
            0.0
        },
    }
}
