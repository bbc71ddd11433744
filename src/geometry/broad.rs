//! Broad phase: a uniform cell grid that finds every disk pair closer than
//! the skin, never testing all pairs. Each pair is looked for from its
//! larger disk, in the cells within that disk's reach (`2·r + skin`), so
//! the cells can be sized to the typical disk rather than the largest: a
//! clump's small corner disks look at few cells and the largest disks at
//! more (the size is the one of a few with the fewest expected visits).
//! The disks are copied into the grid in cell order, each row of a disk's
//! cells one contiguous run; the pairs found are sorted by `(i, j)` by
//! counting. The grid and scratch buffers are reused across rebuilds. In a
//! periodic cell the grid is laid over the cell in its own (fractional)
//! coordinates and wraps around, and each pair comes with the image of its
//! second disk.

use crate::contact::{Pair, WallCandidate};
use crate::math::{Mat2, Real, Vec2};
use crate::model::{Cell, DiskKin, Walls};
use std::ops::Range;

#[cfg(target_arch = "x86_64")]
mod lanes;

/// Two disks that would meet through two images of the cell at once: the
/// cell is too narrow for its grains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TwoImages {
    /// First disk.
    pub i: u32,
    /// Second disk.
    pub j: u32,
}

/// The disks in cell order, a field per array: what a search reads. In a
/// periodic cell `x`, `y` are the centres brought into the cell.
#[derive(Debug, Clone, Default)]
struct Sorted {
    x: Vec<Real>,
    y: Vec<Real>,
    r: Vec<Real>,
    disk: Vec<u32>,
    grain: Vec<u32>,
}

/// A pair found in a periodic cell, `lo < hi`, with the image of `hi`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord)]
struct Found {
    lo: u32,
    hi: u32,
    image: [i8; 2],
}

/// Reusable cell grid and scratch space.
#[derive(Debug, Clone, Default)]
pub struct BroadPhase {
    cell_start: Vec<u32>,
    fill: Vec<u32>,
    cell_of: Vec<u32>,
    sorted: Sorted,
    /// The pairs as found without images, each as the key `lo << 32 | hi`
    /// (the search writes past its count, so it is as long as it has been
    /// needed), and by key.
    keys: Vec<u64>,
    sorted_keys: Vec<u64>,
    /// The pairs as found in a periodic cell, and by `(lo, hi, image)`.
    found: Vec<Found>,
    pairs: Vec<Found>,
    /// Periodic: each disk's image of the cell, and its place in the cell.
    own: Vec<[i32; 2]>,
    wrapped: Vec<Vec2>,
}

/// The share of a cell by which a disk's reach, in cells, is rounded up:
/// positions rounded into cells never hide a pair at the edge of a reach.
/// Slots past a run's own that a test of the run may write.
const LOOK_ROOM: usize = 8;

const REACH_SLACK: Real = 1e-9;

/// Cells a disk's reach `reach` spans on an axis whose cells are `width`
/// wide: every disk within `reach` of it lies at most this many cells away.
#[inline(always)]
fn cells_within(reach: Real, width: Real) -> usize {
    // `ceil` without a call into libm (the baseline x86-64 has no rounding
    // instruction).
    let q = reach / width + REACH_SLACK;
    let t = q as usize;
    (t + ((t as Real) < q) as usize).max(1)
}

/// The grid's cell size for disks of radii `r` with skin `skin` in an area
/// `area` (judged on at most 128 of them, evenly spread): of the sizes
/// `(2·r_max + skin)·2^(−m/2)`, `m = 0..=8`, the one with the fewest
/// expected visits — each disk looks at the `(2k+1)²` cells within its
/// reach, `ρ·c²` disks each, and starts a run of cells `2k+1` times
/// (counted as `ROW_COST` disks each). The largest size holds the largest
/// disk's reach in one cell.
fn cell_size(kin: &[DiskKin], skin: Real, area: Real) -> Real {
    const ROW_COST: Real = 8.0;
    const SAMPLE: usize = 128;
    let rmax = kin.iter().map(|k| k.r).fold(0.0, Real::max);
    let largest = (2.0 * rmax + skin) * (1.0 + 1e-6);
    let density = kin.len() as Real / area.max(largest * largest);
    // Every disk of a small scene; an even sample of a large one.
    let sample = kin.iter().step_by(kin.len().div_ceil(SAMPLE).max(1));
    let mut best = (Real::INFINITY, largest);
    let mut size = largest;
    for _ in 0..=8 {
        // Σ (2k+1)² and Σ (2k+1), k rounded up from the reach in cells.
        let (inv, mut squares, mut spans) = (1.0 / size, 0.0, 0.0);
        for k in sample.clone() {
            let q = (2.0 * k.r + skin) * inv;
            let span =
                2.0 * ((q as usize + ((q as usize as Real) < q) as usize).max(1)) as Real + 1.0;
            (squares, spans) = (squares + span * span, spans + span);
        }
        let cost = squares * density * size * size + ROW_COST * spans;
        if cost < best.0 {
            best = (cost, size);
        }
        size *= std::f64::consts::FRAC_1_SQRT_2;
    }
    best.1
}

/// Whether disk `b` is looked for from disk `a` (radii `rb`, `ra`): the
/// larger disk looks, the lower index of two equal ones.
#[inline(always)]
fn looks_for(ra: Real, da: u32, rb: Real, db: u32) -> bool {
    (rb < ra) | ((rb == ra) & (db > da))
}

/// The key of pair `(lo, hi)`: in key order, the pairs are in `(lo, hi)`
/// order.
#[inline(always)]
fn key(a: u32, b: u32) -> u64 {
    ((a.min(b) as u64) << 32) | a.max(b) as u64
}

/// Tests disk `a` of `s` against the disks `run` (in a grid without
/// images), writing the key of each pair found at `found[count]` on;
/// returns the new count. `found` has room for every disk of the run and
/// [`LOOK_ROOM`] more. Every disk is tested and written, kept or not, with
/// no branch on the outcome; the test is the one `(p_j − p_i)·(p_j − p_i)
/// < (r_i + r_j + skin)²` of the two disks in either order (the same bits).
#[inline(always)]
fn look(
    s: &Sorted,
    a: usize,
    run: Range<usize>,
    skin: Real,
    found: &mut [u64],
    count: usize,
) -> usize {
    let (pa, ra, da, ga) = (Vec2::new(s.x[a], s.y[a]), s.r[a], s.disk[a], s.grain[a]);
    let mut count = count;
    for b in run {
        let (rb, db) = (s.r[b], s.disk[b]);
        let reach = ra + rb + skin;
        let near = (Vec2::new(s.x[b], s.y[b]) - pa).norm_squared() < reach * reach;
        found[count] = key(da, db);
        count += (near & looks_for(ra, da, rb, db) & (s.grain[b] != ga)) as usize;
    }
    count
}

impl BroadPhase {
    /// Appends to `out` (cleared first), sorted by `(i, j)`, every pair of
    /// disks `i < j` of different grains whose gap is below `skin`. `damp`
    /// gives the dashpot coefficient of a new pair.
    pub fn find_pairs(
        &mut self,
        kin: &[DiskKin],
        grain_of: &[u32],
        skin: Real,
        damp: impl Fn(usize, usize) -> Real,
        limit: impl Fn(usize, usize) -> Real,
        out: &mut Vec<Pair>,
    ) {
        let in_lanes = crate::lanes::available();
        self.find_pairs_in(in_lanes, kin, grain_of, skin, damp, limit, out);
    }

    /// [`BroadPhase::find_pairs`], in lanes or not (`in_lanes` only where
    /// the CPU has AVX-512F).
    #[allow(clippy::too_many_arguments)]
    fn find_pairs_in(
        &mut self,
        in_lanes: bool,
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
        for k in kin {
            lo = lo.inf(&k.p);
            hi = hi.sup(&k.p);
        }
        let span = hi - lo;
        let mut cell = cell_size(kin, skin, span.x * span.y);
        // Coarser if the grid would have far more cells than disks (sparse,
        // spread-out scenes).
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

        self.cell_of.clear();
        for k in kin {
            let cx = (((k.p.x - lo.x) / cell) as usize).min(nx - 1);
            let cy = (((k.p.y - lo.y) / cell) as usize).min(ny - 1);
            self.cell_of.push((cy * nx + cx) as u32);
        }
        self.sort_into_cells(nx * ny, kin, grain_of, |d| kin[d].p);
        #[cfg(target_arch = "x86_64")]
        let found = if in_lanes {
            assert!(crate::lanes::available(), "lanes without AVX-512F");
            // SAFETY: the CPU has AVX-512F (checked).
            unsafe { self.search_in_lanes(nx, ny, cell, skin) }
        } else {
            self.search::<false>(nx, ny, cell, skin)
        };
        #[cfg(not(target_arch = "x86_64"))]
        let found = {
            let _ = in_lanes;
            self.search::<false>(nx, ny, cell, skin)
        };
        sort_by_first(
            &self.keys[..found],
            |k| (k >> 32) as u32,
            n,
            &mut self.fill,
            &mut self.sorted_keys,
        );
        out.extend(self.sorted_keys.iter().map(|&k| {
            let (i, j) = ((k >> 32) as u32, k as u32);
            Pair {
                i,
                j,
                damp: damp(i as usize, j as usize),
                limit: limit(i as usize, j as usize),
                hist: 0.0,
            }
        }));
    }

    /// [`BroadPhase::search`] with the lanes.
    ///
    /// # Safety
    /// The CPU must have AVX-512F and POPCNT ([`crate::lanes::available`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,popcnt")]
    unsafe fn search_in_lanes(&mut self, nx: usize, ny: usize, cell: Real, skin: Real) -> usize {
        self.search::<true>(nx, ny, cell, skin)
    }

    /// Every disk in the grid of `nx × ny` cells `cell` wide looks for its
    /// pairs in the cells within its reach, a run of cells per row (`LANES`:
    /// eight disks of a run at a time); the pairs go into `keys`, their
    /// count returned.
    #[inline(always)]
    fn search<const LANES: bool>(&mut self, nx: usize, ny: usize, cell: Real, skin: Real) -> usize {
        let mut count = 0;
        for c in 0..nx * ny {
            let (cx, cy) = (c % nx, c / nx);
            for a in self.cell_start[c] as usize..self.cell_start[c + 1] as usize {
                let k = cells_within(2.0 * self.sorted.r[a] + skin, cell);
                let (x0, x1) = (cx.saturating_sub(k), (cx + k).min(nx - 1));
                for yy in cy.saturating_sub(k)..=(cy + k).min(ny - 1) {
                    let run = self.cell_start[yy * nx + x0] as usize
                        ..self.cell_start[yy * nx + x1 + 1] as usize;
                    if self.keys.len() < count + run.len() + LOOK_ROOM {
                        self.keys.resize(2 * (count + run.len() + LOOK_ROOM), 0);
                    }
                    #[cfg(target_arch = "x86_64")]
                    if LANES {
                        // SAFETY: `LANES` only from `search_in_lanes`.
                        count = unsafe {
                            lanes::look(&self.sorted, a, run, skin, &mut self.keys, count)
                        };
                        continue;
                    }
                    count = look(&self.sorted, a, run, skin, &mut self.keys, count);
                }
            }
        }
        count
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
        let (wx, wy) = cell.widths();
        let mut size = cell_size(kin, skin, wx * wy);
        let cap = 16.0 * n as Real + 1024.0;
        while (wx / size).floor().max(1.0) * (wy / size).floor().max(1.0) > cap {
            size *= 2.0;
        }
        let nx = ((wx / size) as usize).max(1);
        let ny = ((wy / size) as usize).max(1);
        // The cells' widths across the cell's sides.
        let (sx, sy) = (wx / nx as Real, wy / ny as Real);

        // Each disk's own image (which copy of the cell holds it), its
        // position brought into the cell, and its grid cell.
        self.cell_of.clear();
        self.own.clear();
        let mut wrapped = std::mem::take(&mut self.wrapped);
        wrapped.clear();
        for k in kin {
            let (m, q) = cell.wrap(&inv, k.p);
            let s = inv * q;
            let cx = ((s.x * nx as Real) as usize).min(nx - 1);
            let cy = ((s.y * ny as Real) as usize).min(ny - 1);
            self.cell_of.push((cy * nx + cx) as u32);
            self.own.push(m);
            wrapped.push(q);
        }
        self.sort_into_cells(nx * ny, kin, grain_of, |d| wrapped[d]);
        self.wrapped = wrapped;

        self.found.clear();
        let s = &self.sorted;
        for c in 0..nx * ny {
            let (cx, cy) = ((c % nx) as i64, (c / nx) as i64);
            for a in self.cell_start[c] as usize..self.cell_start[c + 1] as usize {
                let (pa, ra, da, ga) = (Vec2::new(s.x[a], s.y[a]), s.r[a], s.disk[a], s.grain[a]);
                let reach_a = 2.0 * ra + skin;
                let (kx, ky) = (
                    cells_within(reach_a, sx) as i64,
                    cells_within(reach_a, sy) as i64,
                );
                for dy in -ky..=ky {
                    let (my, yy) = wrap_index(cy + dy, ny);
                    let mut x = cx - kx;
                    while x <= cx + kx {
                        // A run of cells in one copy of the cell.
                        let (mx, xx) = wrap_index(x, nx);
                        let len = (nx - xx).min((cx + kx - x + 1) as usize);
                        x += len as i64;
                        let m = Vec2::new(mx as Real, my as Real);
                        for b in self.cell_start[yy * nx + xx] as usize
                            ..self.cell_start[yy * nx + xx + len] as usize
                        {
                            let (rb, db) = (s.r[b], s.disk[b]);
                            if !looks_for(ra, da, rb, db) || s.grain[b] == ga {
                                continue;
                            }
                            // The branch from the lower disk to the image
                            // of the higher, as that disk would see it.
                            let pb = Vec2::new(s.x[b], s.y[b]);
                            let (lo, hi, copy) = if da < db {
                                ((pa, ra, da), (pb, rb, db), m)
                            } else {
                                ((pb, rb, db), (pa, ra, da), -m)
                            };
                            let reach = lo.1 + hi.1 + skin;
                            if (hi.0 + h * copy - lo.0).norm_squared() < reach * reach {
                                let (oi, oj) = (self.own[lo.2 as usize], self.own[hi.2 as usize]);
                                self.found.push(Found {
                                    lo: lo.2,
                                    hi: hi.2,
                                    image: [
                                        (copy.x as i32 + oi[0] - oj[0]) as i8,
                                        (copy.y as i32 + oi[1] - oj[1]) as i8,
                                    ],
                                });
                            }
                        }
                    }
                }
            }
        }
        sort_by_first(&self.found, |f| f.lo, n, &mut self.fill, &mut self.pairs);
        if let Some(w) = self
            .pairs
            .windows(2)
            .find(|w| (w[0].lo, w[0].hi) == (w[1].lo, w[1].hi))
        {
            return Err(TwoImages {
                i: w[0].lo,
                j: w[0].hi,
            });
        }
        for f in &self.pairs {
            out.push(Pair {
                i: f.lo,
                j: f.hi,
                damp: damp(f.lo as usize, f.hi as usize),
                limit: limit(f.lo as usize, f.hi as usize),
                hist: 0.0,
            });
            images.push(f.image);
        }
        Ok(())
    }

    /// From each disk's cell in `cell_of`, the cells' start offsets in
    /// `cell_start` and their disks in `sorted`, centred at `at(disk)` (a
    /// counting sort, disks in index order within a cell).
    fn sort_into_cells(
        &mut self,
        ncell: usize,
        kin: &[DiskKin],
        grain_of: &[u32],
        at: impl Fn(usize) -> Vec2,
    ) {
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        let n = kin.len();
        let s = &mut self.sorted;
        for v in [&mut s.x, &mut s.y, &mut s.r] {
            v.clear();
            v.resize(n, 0.0);
        }
        for v in [&mut s.disk, &mut s.grain] {
            v.clear();
            v.resize(n, 0);
        }
        self.fill.clear();
        self.fill.extend_from_slice(&self.cell_start);
        for (d, &c) in self.cell_of.iter().enumerate() {
            let at_d = at(d);
            let slot = self.fill[c as usize] as usize;
            (s.x[slot], s.y[slot], s.r[slot]) = (at_d.x, at_d.y, kin[d].r);
            (s.disk[slot], s.grain[slot]) = (d as u32, grain_of[d]);
            self.fill[c as usize] += 1;
        }
    }

    /// Bytes held by the grid and scratch buffers.
    pub fn heap_bytes(&self) -> usize {
        let s = &self.sorted;
        (self.cell_start.capacity() + self.fill.capacity() + self.cell_of.capacity()) * 4
            + (s.x.capacity() + s.y.capacity() + s.r.capacity()) * 8
            + (s.disk.capacity() + s.grain.capacity()) * 4
            + (self.keys.capacity() + self.sorted_keys.capacity()) * 8
            + (self.found.capacity() + self.pairs.capacity()) * std::mem::size_of::<Found>()
            + self.own.capacity() * 8
            + self.wrapped.capacity() * 16
    }
}

/// `found` into `out` in order: counted by `first` (a disk, below `n`),
/// then each disk's few sorted (`fill` is scratch).
fn sort_by_first<T: Copy + Default + Ord>(
    found: &[T],
    first: impl Fn(&T) -> u32,
    n: usize,
    fill: &mut Vec<u32>,
    out: &mut Vec<T>,
) {
    fill.clear();
    fill.resize(n + 1, 0);
    for f in found {
        fill[first(f) as usize + 1] += 1;
    }
    for d in 0..n {
        fill[d + 1] += fill[d];
    }
    out.clear();
    out.resize(found.len(), T::default());
    for f in found {
        let at = &mut fill[first(f) as usize];
        out[*at as usize] = *f;
        *at += 1;
    }
    // Placing moved each `fill[d]` from where disk d's pairs begin to where
    // they end.
    let mut start = 0;
    for &end in &fill[..n] {
        out[start..end as usize].sort_unstable();
        start = end as usize;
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

    /// A deterministic stream in `[0, 1)`.
    fn stream(seed: u64) -> impl FnMut() -> Real {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as Real / (1u64 << 53) as Real
        }
    }

    fn disk(p: Vec2, r: Real) -> DiskKin {
        DiskKin {
            p,
            r,
            ..Default::default()
        }
    }

    /// Every pair by testing all, with the test the broad phase promises.
    fn brute_force(kin: &[DiskKin], grain: &[u32], skin: Real) -> Vec<(u32, u32)> {
        let mut want = Vec::new();
        for i in 0..kin.len() {
            for j in i + 1..kin.len() {
                let reach = kin[i].r + kin[j].r + skin;
                if grain[i] != grain[j] && (kin[j].p - kin[i].p).norm_squared() < reach * reach {
                    want.push((i as u32, j as u32));
                }
            }
        }
        want
    }

    /// The pairs of the grid, in lanes (where the CPU has them) and not;
    /// fails unless both are `want`.
    fn assert_grid_finds(kin: &[DiskKin], grain: &[u32], skin: Real, want: &[(u32, u32)]) {
        let mut paths = vec![false];
        if crate::lanes::available() {
            paths.push(true);
        }
        for in_lanes in paths {
            let mut bp = BroadPhase::default();
            let mut got = Vec::new();
            bp.find_pairs_in(in_lanes, kin, grain, skin, |_, _| 0.0, |_, _| 1.0, &mut got);
            let got: Vec<(u32, u32)> = got.iter().map(|p| (p.i, p.j)).collect();
            assert_eq!(got, want, "in lanes: {in_lanes}");
        }
    }

    #[test]
    fn grid_finds_exactly_the_brute_force_pairs() {
        // A scatter of disks of three sizes, two disks a grain.
        let mut next = stream(7);
        let kin: Vec<DiskKin> = (0..400)
            .map(|_| {
                let p = Vec2::new(next(), next());
                disk(p, [0.01, 0.02, 0.05][(next() * 3.0) as usize])
            })
            .collect();
        let grain: Vec<u32> = (0..400).map(|d| d / 2).collect();
        let want = brute_force(&kin, &grain, 0.005);
        assert!(want.len() > 400, "{} pairs", want.len());
        assert_grid_finds(&kin, &grain, 0.005, &want);
    }

    #[test]
    fn grid_finds_the_pairs_of_sizes_a_hundred_apart_and_of_clumps() {
        // Radii spread evenly in log from 5e-4 to 5e-2 (the grid's cells
        // sized to the typical disk: the largest look many cells away),
        // and clumps: eight overlapping disks of a grain about a centre,
        // many equal radii (ties broken by index).
        let mut next = stream(3);
        let mut kin: Vec<DiskKin> = (0..600)
            .map(|_| {
                disk(
                    Vec2::new(next(), next()),
                    5e-4 * (100.0 as Real).powf(next()),
                )
            })
            .collect();
        let mut grain: Vec<u32> = (0..600).collect();
        for g in 0..80u32 {
            let c = Vec2::new(next(), next());
            for k in 0..8 {
                let a = k as Real * 0.785;
                let r = [0.004, 0.008, 0.016][k % 3];
                kin.push(disk(c + 0.01 * Vec2::new(a.cos(), a.sin()), r));
                grain.push(1000 + g);
            }
        }
        for skin in [1e-4, 2e-3] {
            let want = brute_force(&kin, &grain, skin);
            assert!(want.len() > 600, "{} pairs", want.len());
            assert_grid_finds(&kin, &grain, skin, &want);
        }
    }

    /// `x` moved by `ulps` units in its last place.
    fn ulps(x: Real, ulps: i64) -> Real {
        Real::from_bits((x.to_bits() as i64 + ulps) as u64)
    }

    #[test]
    fn pairs_at_the_very_edge_of_reach_are_judged_as_the_brute_force_judges() {
        // Pairs set apart by their reach to within a few ulps, far from one
        // another, near an axis (so that the branch's rounding is as fine
        // as the reach's): which count turns on the rounding of the test
        // `d² < (r_i + r_j + skin)²`, the same in the grid in either order
        // of the two disks, in lanes or not.
        let mut next = stream(5);
        let (mut kin, skin) = (Vec::new(), 1e-4);
        for k in 0..800 {
            let (ri, rj) = (1e-3 * (1.0 + next()), 1e-3 * (1.0 + next()));
            let reach = ri + rj + skin;
            let off = (k % 7) as i64 - 3;
            let along = 0.02 * (k / 2) as Real;
            let (pi, pj) = if k % 2 == 0 {
                (Vec2::new(along, 0.0), Vec2::new(along, ulps(reach, off)))
            } else {
                (
                    Vec2::new(0.0, 1.0 + along),
                    Vec2::new(ulps(reach, off), 1.0 + along),
                )
            };
            // The larger disk first or second.
            if k % 4 < 2 {
                kin.extend([disk(pi, ri), disk(pj, rj)]);
            } else {
                kin.extend([disk(pj, rj), disk(pi, ri)]);
            }
        }
        let grain: Vec<u32> = (0..kin.len() as u32).collect();
        let want = brute_force(&kin, &grain, skin);
        assert!(
            want.len() > 100 && want.len() < 700,
            "{} of 800 pairs counted: the edge not reached",
            want.len()
        );
        assert_grid_finds(&kin, &grain, skin, &want);
    }

    /// Every pair through every image by testing all, as the periodic
    /// broad phase promises (the branch from the lower disk).
    fn brute_force_periodic(
        kin: &[DiskKin],
        grain: &[u32],
        skin: Real,
        cell: &Cell,
    ) -> Vec<(u32, u32, [i8; 2])> {
        let mut want = Vec::new();
        for i in 0..kin.len() {
            for j in i + 1..kin.len() {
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
        want
    }

    fn periodic_pairs(
        kin: &[DiskKin],
        grain: &[u32],
        skin: Real,
        cell: &Cell,
    ) -> Result<Vec<(u32, u32, [i8; 2])>, TwoImages> {
        let mut bp = BroadPhase::default();
        let (mut got, mut images) = (Vec::new(), Vec::new());
        bp.find_periodic_pairs(
            kin,
            grain,
            skin,
            cell,
            |_, _| 0.0,
            |_, _| 1.0,
            &mut got,
            &mut images,
        )?;
        Ok(got
            .iter()
            .zip(&images)
            .map(|(p, n)| (p.i, p.j, *n))
            .collect())
    }

    #[test]
    fn periodic_grid_finds_exactly_the_brute_force_pairs_through_images() {
        // A scatter in a sheared cell, some disks outside it, and a cell
        // only a few grid cells wide: every pair through every image; then
        // sizes spread forty-fold, so that the largest disks look through
        // runs of cells that wrap around the cell.
        let mut cell = Cell::rectangle(1.0, 0.8).unwrap();
        cell.h[(0, 1)] = 0.3;
        for (radii, skin) in [([0.01, 0.02, 0.04], 0.01), ([0.002, 0.01, 0.08], 0.001)] {
            let mut next = stream(11);
            let kin: Vec<DiskKin> = (0..300)
                .map(|_| {
                    let (u, v) = (1.2 * next() - 0.1, 1.2 * next() - 0.1);
                    disk(cell.h * Vec2::new(u, v), radii[(next() * 3.0) as usize])
                })
                .collect();
            let grain: Vec<u32> = (0..300).map(|d| d / 3).collect();
            let got = periodic_pairs(&kin, &grain, skin, &cell).unwrap();
            assert!(got.iter().any(|g| g.2 != [0, 0]), "pairs across the sides");
            assert_eq!(got, brute_force_periodic(&kin, &grain, skin, &cell));
        }
    }

    #[test]
    fn pairs_at_the_edge_of_reach_through_an_image_are_judged_from_the_lower_disk() {
        // Pairs across the cell's sides, their branch through the image
        // within a few ulps of their reach: the branch is `p_j + H·n − p_i`
        // from the lower disk whichever disk looks (its rounding differs
        // from `p_j − (p_i − H·n)`); and pairs inside at the edge of
        // `r_i + r_j + skin`.
        let cell = Cell::rectangle(1.0, 1.0).unwrap();
        let mut next = stream(17);
        let (mut kin, skin) = (Vec::new(), 1e-4);
        for k in 0..180 {
            let (ri, rj) = (1e-3 * (1.0 + next()), 1e-3 * (1.0 + next()));
            let along = 0.02 + 0.01 * (k / 3) as Real;
            let near_side = 1e-4 + 1e-3 * next();
            let reach = ri + rj + skin;
            let far_side = ulps(1.0 + (near_side - reach), (k % 9) as i64 - 4);
            // Across the sides x = 0 and 1, or y = 0 and 1, or inside the
            // cell along its side y = 0 (where the reach's rounding tells).
            let (pi, pj) = match k % 3 {
                0 => (Vec2::new(near_side, along), Vec2::new(far_side, along)),
                1 => (Vec2::new(along, near_side), Vec2::new(along, far_side)),
                _ => {
                    let x = 0.7 + 0.005 * (k / 3) as Real;
                    (
                        Vec2::new(x, 0.0),
                        Vec2::new(x, ulps(reach, (k % 7) as i64 - 3)),
                    )
                }
            };
            if k % 4 < 2 {
                kin.extend([disk(pi, ri), disk(pj, rj)]);
            } else {
                kin.extend([disk(pj, rj), disk(pi, ri)]);
            }
        }
        let grain: Vec<u32> = (0..kin.len() as u32).collect();
        let want: Vec<_> = brute_force_periodic(&kin, &grain, skin, &cell)
            .into_iter()
            .collect();
        assert!(
            want.len() > 40 && want.len() < 140,
            "{} of 180 pairs counted: the edge not reached",
            want.len()
        );
        assert_eq!(periodic_pairs(&kin, &grain, skin, &cell).unwrap(), want);
    }

    #[test]
    fn a_cell_one_grid_cell_wide_finds_each_image_once_or_says_two() {
        // A cell barely wider than a reach: the grid is one or two cells
        // across, the runs wrap onto themselves, and a pair near through
        // two images is an error naming it.
        let cell = Cell::rectangle(0.05, 0.3).unwrap();
        let mut next = stream(13);
        let kin: Vec<DiskKin> = (0..40)
            .map(|_| disk(cell.h * Vec2::new(next(), next()), 0.004 + 0.004 * next()))
            .collect();
        let grain: Vec<u32> = (0..40).collect();
        let got = periodic_pairs(&kin, &grain, 0.001, &cell).unwrap();
        assert!(
            got.iter().any(|g| g.2[0] != 0),
            "pairs across the narrow sides"
        );
        assert_eq!(got, brute_force_periodic(&kin, &grain, 0.001, &cell));
        let wide = [
            disk(Vec2::new(0.01, 0.1), 0.02),
            disk(Vec2::new(0.035, 0.1), 0.02),
        ];
        assert_eq!(
            periodic_pairs(&wide, &[0, 1], 0.001, &cell),
            Err(TwoImages { i: 0, j: 1 })
        );
    }
}
