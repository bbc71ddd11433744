//! Broad phase: a uniform cell grid (cell ≥ largest disk diameter + skin)
//! that finds every disk pair closer than the skin, never testing all pairs.
//! The grid and scratch buffers are reused across rebuilds. In a periodic
//! cell the grid is laid over the cell in its own (fractional) coordinates
//! and wraps around, and each pair comes with the image of its second disk.

use crate::contact::{Pair, WallCandidate};
use crate::math::{Mat2, Real, Vec2};
use crate::model::{Cell, DiskKin, Walls};

/// Two disks that would meet through two images of the cell at once: the
/// cell is too narrow for its grains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TwoImages {
    /// First disk.
    pub i: u32,
    /// Second disk.
    pub j: u32,
}

/// Reusable cell grid and scratch space.
#[derive(Debug, Clone, Default)]
pub struct BroadPhase {
    cell_start: Vec<u32>,
    cell_items: Vec<u32>,
    cell_of: Vec<u32>,
    near: Vec<u32>,
    /// Periodic: each disk's image of the cell, and its place in the cell.
    own: Vec<[i32; 2]>,
    wrapped: Vec<Vec2>,
    near_images: Vec<(u32, [i8; 2])>,
}

impl BroadPhase {
    /// Appends to `out` (cleared first), sorted by `(i, j)`, every pair of
    /// disks `i < j` of different grains whose gap is below `skin`. `damp`
    /// gives the dashpot coefficient of a new pair.
    #[allow(clippy::too_many_arguments)]
    pub fn find_pairs(
        &mut self,
        kin: &[DiskKin],
        grain_of: &[u32],
        skin: Real,
        damp: impl Fn(usize, usize) -> Real,
        limit: impl Fn(usize, usize) -> Real,
        out: &mut Vec<Pair>,
    ) {
        out.clear();
        let n = kin.len();
        if n < 2 {
            return;
        }
        let mut lo = Vec2::repeat(Real::INFINITY);
        let mut hi = Vec2::repeat(Real::NEG_INFINITY);
        let mut rmax: Real = 0.0;
        for k in kin {
            lo = lo.inf(&k.p);
            hi = hi.sup(&k.p);
            rmax = rmax.max(k.r);
        }
        let span = hi - lo;
        // Cell at least one largest diameter + skin; coarser if the grid would
        // have far more cells than disks (sparse, spread-out scenes).
        let mut cell = 2.0 * rmax + skin;
        let min_cell = ((span.x.max(cell) * span.y.max(cell)) / (4.0 * n as Real)).sqrt();
        cell = cell.max(min_cell);
        // A scene far longer than wide (or with a disk far away) could still
        // ask for more cells than memory holds: coarser cells find the same
        // pairs, so the grid is capped. Never reached by a packed sample.
        let cap = 16.0 * n as Real + 1024.0;
        while (span.x / cell + 1.0) * (span.y / cell + 1.0) > cap {
            cell *= 2.0;
        }
        let nx = ((span.x / cell) as usize + 1).max(1);
        let ny = ((span.y / cell) as usize + 1).max(1);
        let ncell = nx * ny;

        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        self.cell_of.clear();
        for k in kin {
            let cx = (((k.p.x - lo.x) / cell) as usize).min(nx - 1);
            let cy = (((k.p.y - lo.y) / cell) as usize).min(ny - 1);
            let c = (cy * nx + cx) as u32;
            self.cell_of.push(c);
            self.cell_start[c as usize + 1] += 1;
        }
        self.sort_into_cells(ncell);

        for i in 0..n {
            let a = kin[i];
            let c = self.cell_of[i] as usize;
            let (cx, cy) = (c % nx, c / nx);
            self.near.clear();
            for yy in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                for xx in cx.saturating_sub(1)..=(cx + 1).min(nx - 1) {
                    let cc = yy * nx + xx;
                    for &j in &self.cell_items
                        [self.cell_start[cc] as usize..self.cell_start[cc + 1] as usize]
                    {
                        if (j as usize) <= i || grain_of[j as usize] == grain_of[i] {
                            continue;
                        }
                        let b = kin[j as usize];
                        let reach = a.r + b.r + skin;
                        if (b.p - a.p).norm_squared() < reach * reach {
                            self.near.push(j);
                        }
                    }
                }
            }
            self.near.sort_unstable();
            for &j in &self.near {
                out.push(Pair {
                    i: i as u32,
                    j,
                    damp: damp(i, j as usize),
                    limit: limit(i, j as usize),
                    hist: 0.0,
                });
            }
        }
    }

    /// The periodic counterpart of [`BroadPhase::find_pairs`]: every pair
    /// `i < j` of different grains whose gap is below `skin` through some
    /// image of the cell, with that image `n` in `images` (the branch is
    /// `p_j + H·n − p_i`). Disks may lie outside the cell. An error when a
    /// pair is that close through two images.
    #[allow(clippy::too_many_arguments)]
    pub fn find_periodic_pairs(
        &mut self,
        kin: &[DiskKin],
        grain_of: &[u32],
        skin: Real,
        cell: &Cell,
        damp: impl Fn(usize, usize) -> Real,
        limit: impl Fn(usize, usize) -> Real,
        out: &mut Vec<Pair>,
        images: &mut Vec<[i8; 2]>,
    ) -> Result<(), TwoImages> {
        out.clear();
        images.clear();
        let n = kin.len();
        if n < 2 {
            return Ok(());
        }
        let h: Mat2 = cell.h;
        let inv = h.try_inverse().unwrap_or_else(Mat2::zeros);
        let rmax = kin.iter().map(|k| k.r).fold(0.0, Real::max);
        let (wx, wy) = cell.widths();
        let mut size = 2.0 * rmax + skin;
        let cap = 16.0 * n as Real + 1024.0;
        while (wx / size).floor().max(1.0) * (wy / size).floor().max(1.0) > cap {
            size *= 2.0;
        }
        let nx = ((wx / size) as usize).max(1);
        let ny = ((wy / size) as usize).max(1);
        let ncell = nx * ny;

        // Each disk's own image (which copy of the cell holds it), its
        // position brought into the cell, and its grid cell.
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        self.cell_of.clear();
        self.own.clear();
        self.wrapped.clear();
        for k in kin {
            let (m, q) = cell.wrap(&inv, k.p);
            let s = inv * q;
            let cx = ((s.x * nx as Real) as usize).min(nx - 1);
            let cy = ((s.y * ny as Real) as usize).min(ny - 1);
            let c = (cy * nx + cx) as u32;
            self.cell_of.push(c);
            self.own.push(m);
            self.wrapped.push(q);
            self.cell_start[c as usize + 1] += 1;
        }
        self.sort_into_cells(ncell);

        let mut near: Vec<(u32, [i8; 2])> = std::mem::take(&mut self.near_images);
        for i in 0..n {
            let (pi, ri) = (self.wrapped[i], kin[i].r);
            let c = self.cell_of[i] as usize;
            let (cx, cy) = ((c % nx) as i64, (c / nx) as i64);
            near.clear();
            for dy in -1..=1i64 {
                let (ky, yy) = wrap_index(cy + dy, ny);
                for dx in -1..=1i64 {
                    let (kx, xx) = wrap_index(cx + dx, nx);
                    let cc = yy * nx + xx;
                    let shift = h * Vec2::new(kx as Real, ky as Real);
                    for &j in &self.cell_items
                        [self.cell_start[cc] as usize..self.cell_start[cc + 1] as usize]
                    {
                        let ju = j as usize;
                        if ju <= i || grain_of[ju] == grain_of[i] {
                            continue;
                        }
                        let reach = ri + kin[ju].r + skin;
                        if (self.wrapped[ju] + shift - pi).norm_squared() < reach * reach {
                            let (mi, mj) = (self.own[i], self.own[ju]);
                            let img = [
                                (kx as i32 + mi[0] - mj[0]) as i8,
                                (ky as i32 + mi[1] - mj[1]) as i8,
                            ];
                            near.push((j, img));
                        }
                    }
                }
            }
            near.sort_unstable();
            if let Some(w) = near.windows(2).find(|w| w[0].0 == w[1].0) {
                let j = w[0].0;
                self.near_images = near;
                return Err(TwoImages { i: i as u32, j });
            }
            for &(j, img) in near.iter() {
                out.push(Pair {
                    i: i as u32,
                    j,
                    damp: damp(i, j as usize),
                    limit: limit(i, j as usize),
                    hist: 0.0,
                });
                images.push(img);
            }
        }
        self.near_images = near;
        Ok(())
    }

    /// From the counts in `cell_start[c + 1]` and each disk's cell, the
    /// cells' start offsets and their disks in `cell_items` (a counting
    /// sort, disks in index order within a cell).
    fn sort_into_cells(&mut self, ncell: usize) {
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_items.clear();
        self.cell_items.resize(self.cell_of.len(), 0);
        let mut fill = self.cell_start.clone();
        for (d, &c) in self.cell_of.iter().enumerate() {
            self.cell_items[fill[c as usize] as usize] = d as u32;
            fill[c as usize] += 1;
        }
    }

    /// Bytes held by the grid and scratch buffers.
    pub fn heap_bytes(&self) -> usize {
        (self.cell_start.capacity()
            + self.cell_items.capacity()
            + self.cell_of.capacity()
            + self.near.capacity())
            * 4
            + self.own.capacity() * 8
            + self.wrapped.capacity() * 16
            + self.near_images.capacity() * 8
    }
}

/// Grid index `c` (one cell past either end at most) wrapped into
/// `0..n`, and the number of cell copies it crossed.
#[inline(always)]
fn wrap_index(c: i64, n: usize) -> (i64, usize) {
    (c.div_euclid(n as i64), c.rem_euclid(n as i64) as usize)
}

/// Appends to `out` (cleared first) every disk whose gap to a wall is below
/// `skin`, sorted by disk then wall.
pub fn find_wall_candidates(
    kin: &[DiskKin],
    walls: &Walls,
    skin: Real,
    damp: impl Fn(usize) -> Real,
    out: &mut Vec<WallCandidate>,
) {
    out.clear();
    for (d, k) in kin.iter().enumerate() {
        for w in 0..4 {
            if walls.distance(w, k.p) - k.r < skin {
                out.push(WallCandidate {
                    disk: d as u32,
                    wall: w as u32,
                    damp: damp(d),
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_finds_exactly_the_brute_force_pairs() {
        // A deterministic scatter of disks of three sizes.
        let mut kin = Vec::new();
        let mut s: u64 = 7;
        for _ in 0..400 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let x = (s >> 11) as Real / (1u64 << 53) as Real;
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let y = (s >> 11) as Real / (1u64 << 53) as Real;
            let r = [0.01, 0.02, 0.05][(s % 3) as usize];
            kin.push(DiskKin {
                p: Vec2::new(x, y),
                r,
                ..Default::default()
            });
        }
        let grain: Vec<u32> = (0..400).map(|d| d / 2).collect();
        let mut bp = BroadPhase::default();
        let mut got = Vec::new();
        bp.find_pairs(&kin, &grain, 0.005, |_, _| 0.0, |_, _| 1.0, &mut got);
        let mut want = Vec::new();
        for i in 0..400 {
            for j in i + 1..400 {
                let reach = kin[i].r + kin[j].r + 0.005;
                if grain[i] != grain[j] && (kin[j].p - kin[i].p).norm_squared() < reach * reach {
                    want.push((i as u32, j as u32));
                }
            }
        }
        let got: Vec<(u32, u32)> = got.iter().map(|p| (p.i, p.j)).collect();
        assert_eq!(got, want);
    }

    #[test]
    fn periodic_grid_finds_exactly_the_brute_force_pairs_through_images() {
        // A scatter in a sheared cell, some disks outside it, and a cell
        // only a few grid cells wide: every pair through every image.
        let mut cell = Cell::rectangle(1.0, 0.8).unwrap();
        cell.h[(0, 1)] = 0.3;
        let mut kin = Vec::new();
        let mut s: u64 = 11;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as Real / (1u64 << 53) as Real
        };
        for _ in 0..300 {
            let (u, v) = (1.2 * next() - 0.1, 1.2 * next() - 0.1);
            let r = [0.01, 0.02, 0.04][(next() * 3.0) as usize];
            kin.push(DiskKin {
                p: cell.h * Vec2::new(u, v),
                r,
                ..Default::default()
            });
        }
        let grain: Vec<u32> = (0..300).map(|d| d / 3).collect();
        let skin = 0.01;
        let mut bp = BroadPhase::default();
        let (mut got, mut images) = (Vec::new(), Vec::new());
        bp.find_periodic_pairs(
            &kin,
            &grain,
            skin,
            &cell,
            |_, _| 0.0,
            |_, _| 1.0,
            &mut got,
            &mut images,
        )
        .unwrap();
        let mut want = Vec::new();
        for i in 0..300 {
            for j in i + 1..300 {
                if grain[i] == grain[j] {
                    continue;
                }
                for nx in -3..=3i8 {
                    for ny in -3..=3i8 {
                        let b = kin[j].p + cell.image([nx, ny]) - kin[i].p;
                        let reach = kin[i].r + kin[j].r + skin;
                        if b.norm_squared() < reach * reach {
                            want.push((i as u32, j as u32, [nx, ny]));
                        }
                    }
                }
            }
        }
        let got: Vec<_> = got
            .iter()
            .zip(&images)
            .map(|(p, n)| (p.i, p.j, *n))
            .collect();
        assert!(got.iter().any(|g| g.2 != [0, 0]), "pairs across the sides");
        assert_eq!(got, want);
    }
}
