//! Contacts: the Verlet list of candidate disk pairs (sorted by pair key,
//! with their shear history), the disk–wall candidates, the forces of the
//! current step, and per-disk index lists that let each grain gather its
//! forces in a fixed order, so any thread count gives the same bits.

mod dormant;
mod eval;
pub mod law;

use eval::{eval_block, Block, Moments, NO_CELL};

use crate::math::{Mat2, Real, Vec2};
use crate::model::{cell::image, DiskKin};
use crate::team::{take_front, BlockClock, Team};
use law::LawParams;

/// A candidate pair of disks `i < j` of different grains, with its history.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[repr(C)]
pub struct Pair {
    /// First disk.
    pub i: u32,
    /// Second disk.
    pub j: u32,
    /// Normal dashpot coefficient (N·s/m), mixed once for the pair.
    pub damp: Real,
    /// An overlap deeper than this (m) means the run has gone unstable: the
    /// larger equivalent radius of the two grains (a clump's small corner
    /// disks may be overlapped deeper than their own radius).
    pub limit: Real,
    /// Shear spring force on disk `i` along the tangent `t = (−n_y, n_x)`
    /// of the normal `n` from `i` to `j` (N): the contact history.
    pub hist: Real,
}

impl Pair {
    /// Sort key.
    #[inline(always)]
    pub fn key(&self) -> u64 {
        ((self.i as u64) << 32) | self.j as u64
    }
}

/// Result of one pair in one step.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[repr(C)]
pub struct PairForce {
    /// Force on disk `i` (N); disk `j` gets the opposite.
    pub f: Vec2,
    /// Overlap (m), 0 when apart.
    pub delta: Real,
}

impl PairForce {
    /// The normal force (compression positive, dashpot included) of this
    /// force given its shear part `fs` (the pair's history): `f` is
    /// `fs·t − F_n·n` with `t ⟂ n`, so `|F_n| = sqrt(|f|² − fs²)`; the sign
    /// is read off the normal `n` at any nearby configuration.
    pub fn normal_force(&self, fs: Real, n: Vec2) -> Real {
        let magnitude = (self.f.norm_squared() - fs * fs).max(0.0).sqrt();
        if self.f.dot(&n) > 0.0 {
            -magnitude
        } else {
            magnitude
        }
    }
}

/// The summed contact load on one disk in one step: force and torque about
/// the disk centre, pair contributions in increasing pair order, then walls.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[repr(C)]
pub struct DiskLoad {
    /// Force (N).
    pub f: Vec2,
    /// Torque about the disk centre (N·m).
    pub t: Real,
}

/// The grains, disks and wall candidates of one evaluation block.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockRange {
    /// Grain indices.
    pub grains: std::ops::Range<usize>,
    /// Disk indices.
    pub disks: std::ops::Range<usize>,
    /// Wall-candidate indices.
    pub walls: std::ops::Range<usize>,
}

/// A candidate contact of a disk with a wall.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WallCandidate {
    /// The disk.
    pub disk: u32,
    /// Wall index (see `WallSide`).
    pub wall: u32,
    /// Normal dashpot coefficient (N·s/m).
    pub damp: Real,
}

/// What the contact law needs of a periodic cell: the cell matrix (for
/// the images) and the velocity gradient the disks' velocities were last
/// set with (an image of the cell `n` moves at `L·H·n` relative to it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellFrame {
    /// Cell matrix `H` (m).
    pub h: Mat2,
    /// Velocity gradient `L` (1/s).
    pub l: Mat2,
}

/// Contact storage, rebuilt with the neighbour list.
#[derive(Debug, Clone, Default)]
pub struct Contacts {
    /// Candidate pairs, sorted by `(i, j)`.
    pub pairs: Vec<Pair>,
    /// In a periodic cell, per pair the image `n` of the cell its second
    /// disk is met in: the branch is `p_j + H·n − p_i`. Empty otherwise.
    pub images: Vec<[i8; 2]>,
    /// Forces of the current step, one per pair.
    pub forces: Vec<PairForce>,
    /// Candidate pairs too far apart at the neighbour build to touch yet
    /// (`dormant`), sorted by pair key, not evaluated; their gaps then, and
    /// the smallest of those: see [`Contacts::merge_pairs_sleeping`].
    dormant: Vec<Pair>,
    dormant_gap: Vec<Real>,
    next_wake: Real,
    /// The gap beyond a pair's reach that makes it dormant (m).
    wake_margin: Real,
    /// The lists a wake merges into (their last contents are stale).
    spare_pairs: Vec<Pair>,
    spare_forces: Vec<PairForce>,
    /// Per disk `d`, `disk_pairs[disk_pair_start[d]..disk_pair_start[d+1]]`
    /// lists `pair << 1 | side` (side 1 when `d` is the pair's `j`), in
    /// increasing pair order.
    pub disk_pair_start: Vec<u32>,
    /// See `disk_pair_start`.
    pub disk_pairs: Vec<u32>,
    /// Disk–wall candidates, sorted by disk.
    pub walls: Vec<WallCandidate>,
    /// Force on the disk and overlap of each wall candidate this step.
    pub wall_forces: Vec<(Vec2, Real)>,
    /// Per disk, its wall candidates `wall_start[d]..wall_start[d+1]`.
    pub wall_start: Vec<u32>,
    /// Per disk, the summed load of this step.
    pub loads: Vec<DiskLoad>,
    /// Evaluation blocks, aligned to grains: block `b` holds grains
    /// `block_grain[b]..block_grain[b+1]`, their disks
    /// `block_disk[b]..block_disk[b+1]`, the pairs whose first disk is one of
    /// them and the wall candidates of those disks.
    block_grain: Vec<u32>,
    block_disk: Vec<u32>,
    block_pair: Vec<u32>,
    block_wall: Vec<u32>,
    /// Per block, the later-block disks its pairs touched this step.
    boundary: Vec<Vec<u32>>,
    cursor: Vec<u32>,
    /// Periodic: the first disk of each chunk of [`STRESS_CHUNK`] grains
    /// (and one past the last), each block's first chunk, and per chunk
    /// this step's pair moment `Σ l ⊗ f` over the pairs whose first disk is
    /// in it (`[xx, xy, yx, yy]`, `l` between the disk centres) with the
    /// stiffness sums `Σ k_n (l_x n_x)², Σ k_n (l_y n_y)²` and the number
    /// of pairs in contact. Blocks start on
    /// chunk boundaries, so every chunk is summed in pair order by one
    /// block whatever the thread count.
    chunk_disk: Vec<u32>,
    block_chunk: Vec<u32>,
    /// See `chunk_disk`.
    pub chunk_moment: Vec<[Real; 7]>,
}

/// Grains per chunk of the periodic cell's stress sums.
pub const STRESS_CHUNK: usize = 512;

impl Contacts {
    /// Replaces the candidate pairs by `fresh` (sorted, zero history),
    /// carrying the history of pairs present in both lists, and rebuilds the
    /// per-disk index lists for `n_disks` disks.
    pub fn merge_pairs(&mut self, fresh: &mut Vec<Pair>, n_disks: usize) {
        self.carry_history(fresh);
        self.index_pairs(n_disks);
    }

    /// [`Contacts::merge_pairs`], then the pairs whose gap at the disks'
    /// centres `kin` (the build's) exceeds `margin` (m) set aside, dormant
    /// (`contact::dormant`): the lists indexed once. Not in a periodic
    /// cell, whose strain moves image pairs without moving their disks.
    pub fn merge_pairs_sleeping(
        &mut self,
        fresh: &mut Vec<Pair>,
        kin: &[DiskKin],
        margin: Real,
        n_disks: usize,
    ) {
        self.carry_history(fresh);
        self.sleep_far(kin, margin, n_disks);
    }

    /// Replaces the candidate pairs by `fresh`, carrying the history of
    /// pairs present in both lists; the forces zeroed, none dormant.
    fn carry_history(&mut self, fresh: &mut Vec<Pair>) {
        let mut old = 0;
        for p in fresh.iter_mut() {
            let key = p.key();
            while old < self.pairs.len() && self.pairs[old].key() < key {
                old += 1;
            }
            if old < self.pairs.len() && self.pairs[old].key() == key {
                p.hist = self.pairs[old].hist;
            }
        }
        std::mem::swap(&mut self.pairs, fresh);
        self.forces.clear();
        self.forces.resize(self.pairs.len(), PairForce::default());
        self.dormant.clear();
        self.dormant_gap.clear();
        self.next_wake = Real::INFINITY;
    }

    /// Rebuilds the per-disk index lists of the pairs (and zeroes the
    /// loads) for `n_disks` disks.
    fn index_pairs(&mut self, n_disks: usize) {
        // Counting sort of pair ends per disk; pairs are visited in order, so
        // each disk's list is in increasing pair order.
        self.disk_pair_start.clear();
        self.disk_pair_start.resize(n_disks + 1, 0);
        for p in &self.pairs {
            self.disk_pair_start[p.i as usize + 1] += 1;
            self.disk_pair_start[p.j as usize + 1] += 1;
        }
        for d in 0..n_disks {
            self.disk_pair_start[d + 1] += self.disk_pair_start[d];
        }
        self.disk_pairs.clear();
        self.disk_pairs.resize(2 * self.pairs.len(), 0);
        self.loads.clear();
        self.loads.resize(n_disks, DiskLoad::default());
        let cursor = &mut self.cursor;
        cursor.clear();
        cursor.extend_from_slice(&self.disk_pair_start[..n_disks]);
        for (k, p) in self.pairs.iter().enumerate() {
            let k = k as u32;
            let ci = &mut cursor[p.i as usize];
            self.disk_pairs[*ci as usize] = k << 1;
            *ci += 1;
            let cj = &mut cursor[p.j as usize];
            self.disk_pairs[*cj as usize] = (k << 1) | 1;
            *cj += 1;
        }
    }

    /// Splits the grains into `blocks` contiguous blocks of about equal size
    /// (call after `merge_pairs` and `set_walls`). `disk_start` gives each
    /// grain's first disk. Results do not depend on the blocking.
    pub fn set_blocks(&mut self, blocks: usize, disk_start: &[u32]) {
        let n_grains = disk_start.len() - 1;
        let nb = blocks.clamp(1, n_grains.max(1));
        self.block_grain.clear();
        self.block_disk.clear();
        self.block_pair.clear();
        self.block_wall.clear();
        self.block_chunk.clear();
        self.chunk_disk.clear();
        let chunks = n_grains.div_ceil(STRESS_CHUNK).max(1);
        for c in 0..=chunks {
            self.chunk_disk
                .push(disk_start[(c * STRESS_CHUNK).min(n_grains)]);
        }
        self.chunk_moment.resize(chunks, [0.0; 7]);
        for b in 0..=nb {
            // Inner block boundaries fall on chunk boundaries (blocks are
            // far larger than a chunk); results do not depend on them.
            let g = if b == 0 || b == nb {
                b * n_grains / nb
            } else {
                (b * n_grains / nb) / STRESS_CHUNK * STRESS_CHUNK
            };
            self.block_chunk.push(g.div_ceil(STRESS_CHUNK) as u32);
            let d = disk_start[g];
            self.block_grain.push(g as u32);
            self.block_disk.push(d);
            self.block_pair
                .push(self.pairs.partition_point(|p| p.i < d) as u32);
            self.block_wall
                .push(self.walls.partition_point(|w| w.disk < d) as u32);
        }
        self.boundary.resize_with(nb, Vec::new);
    }

    /// The chunks of [`STRESS_CHUNK`] grains of block `b`.
    pub fn block_chunks(&self, b: usize) -> std::ops::Range<usize> {
        self.block_chunk[b] as usize..self.block_chunk[b + 1] as usize
    }

    /// Number of chunks of [`STRESS_CHUNK`] grains.
    pub fn chunks(&self) -> usize {
        self.chunk_moment.len()
    }

    /// Number of evaluation blocks (0 before the first neighbour build).
    pub fn blocks(&self) -> usize {
        self.block_disk.len().saturating_sub(1)
    }

    /// Block `b`'s grain, disk and wall-candidate ranges.
    pub fn block(&self, b: usize) -> BlockRange {
        BlockRange {
            grains: self.block_grain[b] as usize..self.block_grain[b + 1] as usize,
            disks: self.block_disk[b] as usize..self.block_disk[b + 1] as usize,
            walls: self.block_wall[b] as usize..self.block_wall[b + 1] as usize,
        }
    }

    /// Evaluates the contact law on every candidate pair and sums each
    /// disk's pair loads in increasing pair order, block by block — on the
    /// team when given one. Returns whether any overlap exceeds its pair's
    /// limit.
    ///
    /// Each block scatters its pairs into its own disks. A pair touching a
    /// disk of a later block only marks that disk; [`Contacts::fix_boundary`]
    /// later re-sums marked disks from the stored forces by
    /// [`Contacts::gather`], in the same order as one serial scatter. Pairs
    /// not in touch add exact zeros and change no sum, so they mark nothing.
    ///
    /// In a periodic cell (`frame`), each pair is met through its image.
    /// `clock` times the blocks run on a team.
    pub fn evaluate(
        &mut self,
        kin: &[DiskKin],
        law: &LawParams,
        team: Option<&Team>,
        clock: Option<&BlockClock>,
        frame: Option<&CellFrame>,
    ) -> bool {
        let nb = self.blocks();
        let (bd, bp) = (&self.block_disk, &self.block_pair);
        let (mut pairs, mut forces, mut loads) = (
            &mut self.pairs[..],
            &mut self.forces[..],
            &mut self.loads[..],
        );
        let mut images = &self.images[..];
        let periodic = frame.is_some();
        let (bc, chunk_disk) = (&self.block_chunk, &self.chunk_disk[..]);
        let mut moments = &mut self.chunk_moment[..];
        let mut boundary = self.boundary[..nb].iter_mut();
        let parts = (0..nb).map(move |b| {
            let np = (bp[b + 1] - bp[b]) as usize;
            let nd = (bd[b + 1] - bd[b]) as usize;
            let (img, rest) = images.split_at(if periodic { np } else { 0 });
            images = rest;
            let nc = if periodic {
                (bc[b + 1] - bc[b]) as usize
            } else {
                0
            };
            (
                take_front(&mut pairs, np),
                take_front(&mut forces, np),
                take_front(&mut loads, nd),
                img,
                take_front(&mut moments, nc),
                boundary.next().expect("one boundary list per block"),
            )
        });
        crate::team::blocks(
            team,
            clock,
            parts,
            |b, (p, f, l, img, m, boundary)| {
                let block = Block {
                    d0: bd[b] as usize,
                    d1: bd[b + 1] as usize,
                    pairs: p,
                    forces: f,
                    loads: l,
                    boundary,
                };
                match frame {
                    None => eval_block::<false>(block, &[], &NO_CELL, kin, law, Moments::none()),
                    Some(fr) => {
                        let c0 = bc[b] as usize;
                        let moments = Moments {
                            chunk_disk: &chunk_disk[c0..],
                            out: m,
                        };
                        eval_block::<true>(block, img, fr, kin, law, moments)
                    }
                }
            },
            |a, b| a || b,
        )
        .unwrap_or(false)
    }

    /// Replaces the per-pair images (parallel to the pairs just merged).
    pub fn set_images(&mut self, fresh: &mut Vec<[i8; 2]>) {
        std::mem::swap(&mut self.images, fresh);
    }

    /// The lattice vector of pair `k`'s image under `h` (zero without a cell).
    #[inline]
    pub fn image_shift(&self, k: usize, h: Option<&Mat2>) -> Vec2 {
        match (h, self.images.get(k)) {
            (Some(h), Some(&n)) => image(h, n),
            _ => Vec2::zeros(),
        }
    }

    /// Re-sums, into `loads` (block `c`'s slice), the disks of block `c`
    /// that pairs of earlier blocks touched.
    pub fn fix_boundary(&self, c: usize, loads: &mut [DiskLoad], radius: &[Real]) {
        let (d0, d1) = (self.block_disk[c] as usize, self.block_disk[c + 1] as usize);
        for list in &self.boundary[..c] {
            for &d in list {
                let d = d as usize;
                if (d0..d1).contains(&d) {
                    loads[d - d0] = self.gather(d, radius);
                }
            }
        }
    }

    /// Takes out the per-step output buffers (loads and wall forces) so they
    /// can be written while the rest is read; give them back with
    /// [`Contacts::put_outputs`]. Moves no data.
    pub fn take_outputs(&mut self) -> (Vec<DiskLoad>, Vec<(Vec2, Real)>) {
        (
            std::mem::take(&mut self.loads),
            std::mem::take(&mut self.wall_forces),
        )
    }

    /// Returns the buffers of [`Contacts::take_outputs`].
    pub fn put_outputs(&mut self, loads: Vec<DiskLoad>, wall_forces: Vec<(Vec2, Real)>) {
        self.loads = loads;
        self.wall_forces = wall_forces;
    }

    /// Replaces the wall candidates (sorted by disk) and their index.
    pub fn set_walls(&mut self, fresh: &mut Vec<WallCandidate>, n_disks: usize) {
        std::mem::swap(&mut self.walls, fresh);
        self.wall_forces.clear();
        self.wall_forces
            .resize(self.walls.len(), (Vec2::zeros(), 0.0));
        self.wall_start.clear();
        self.wall_start.resize(n_disks + 1, 0);
        for c in &self.walls {
            self.wall_start[c.disk as usize + 1] += 1;
        }
        for d in 0..n_disks {
            self.wall_start[d + 1] += self.wall_start[d];
        }
    }

    /// The load of disk `d` gathered from the stored pair forces, in
    /// increasing pair order — the same sum, bit for bit, as scattering the
    /// pairs in order (`a − b` is `a + (−b)` in IEEE arithmetic).
    #[inline(always)]
    pub fn gather(&self, d: usize, radius: &[Real]) -> DiskLoad {
        let mut l = DiskLoad::default();
        let (lo, hi) = (
            self.disk_pair_start[d] as usize,
            self.disk_pair_start[d + 1] as usize,
        );
        for &e in &self.disk_pairs[lo..hi] {
            let k = (e >> 1) as usize;
            let (p, pf) = (&self.pairs[k], &self.forces[k]);
            if pf.delta <= 0.0 {
                continue;
            }
            let (ti, tj) =
                law::arm_torques(radius[p.i as usize], radius[p.j as usize], pf.delta, p.hist);
            if e & 1 == 0 {
                l.f += pf.f;
                l.t += ti;
            } else {
                l.f -= pf.f;
                l.t += tj;
            }
        }
        l
    }

    /// Number of disk pairs in contact (overlap > 0) this step.
    pub fn active_pairs(&self) -> usize {
        self.forces.iter().filter(|f| f.delta > 0.0).count()
    }

    /// Bytes held by contact storage.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.pairs.capacity() * size_of::<Pair>()
            + self.forces.capacity() * size_of::<PairForce>()
            + (self.disk_pair_start.capacity()
                + self.disk_pairs.capacity()
                + self.wall_start.capacity())
                * 4
            + self.walls.capacity() * size_of::<WallCandidate>()
            + self.wall_forces.capacity() * size_of::<(Vec2, Real)>()
            + self.loads.capacity() * size_of::<DiskLoad>()
            + self.cursor.capacity() * 4
            + self.images.capacity() * 2
            + self.dormant.capacity() * size_of::<Pair>()
            + self.dormant_gap.capacity() * size_of::<Real>()
            + self.spare_pairs.capacity() * size_of::<Pair>()
            + self.spare_forces.capacity() * size_of::<PairForce>()
    }
}
