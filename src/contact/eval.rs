//! The contact loop of one block: its pairs in batches, their gaps and
//! normals gathered first, then the law, the loads and (in a periodic
//! cell) the pairs' moments per chunk of grains.

use super::*;

mod lanes;

/// One block's share of the contact storage: disks `d0..d1` (`loads`
/// starts at `d0`) and their pairs.
pub(super) struct Block<'a> {
    pub(super) d0: usize,
    pub(super) d1: usize,
    pub(super) pairs: &'a mut [Pair],
    pub(super) forces: &'a mut [PairForce],
    pub(super) loads: &'a mut [DiskLoad],
    pub(super) boundary: &'a mut Vec<u32>,
}

/// Where a periodic block sums its pairs' moments: the first disks of its
/// chunks (from the block's first chunk on) and their sums.
pub(super) struct Moments<'a> {
    pub(super) chunk_disk: &'a [u32],
    pub(super) out: &'a mut [[Real; 7]],
}

impl Moments<'_> {
    pub(super) fn none() -> Moments<'static> {
        Moments {
            chunk_disk: &[],
            out: &mut [],
        }
    }
}

/// The frame of a scene without a cell (never read).
pub(super) const NO_CELL: CellFrame = CellFrame {
    h: Mat2::new(0.0, 0.0, 0.0, 0.0),
    l: Mat2::new(0.0, 0.0, 0.0, 0.0),
};

/// One block of pairs; `PERIODIC` meets each pair through its image
/// (`images`, parallel to the block's pairs), adds the image's velocity
/// `L·H·n` to the second disk's and sums the pairs' moments per chunk. A
/// batch whose pairs all meet in the cell itself (`n = 0`: most of them)
/// skips the images; its numbers are the same (the shift and velocity of
/// `n = 0` are zero).
pub(super) fn eval_block<const PERIODIC: bool>(
    block: Block,
    images: &[[i8; 2]],
    frame: &CellFrame,
    kin: &[DiskKin],
    law: &LawParams,
    moments: Moments,
) -> bool {
    let Moments { chunk_disk, out } = moments;
    out.fill([0.0; 7]);
    let Block {
        d0,
        d1,
        pairs,
        forces,
        loads,
        boundary,
    } = block;
    boundary.clear();
    loads.fill(DiskLoad::default());
    let mut sums = Sums {
        d0,
        d1,
        loads,
        boundary,
        deep: false,
        chunk_disk,
        out,
        chunk: 0,
        sum: [0.0; 6],
        touching: 0,
    };
    let mut gap = Gaps::default();
    if !PERIODIC {
        // Eight pairs at a time in lanes where the CPU has them, the rest
        // in batches.
        let done = lanes::eval::<false, false>(pairs, forces, &[], frame, kin, law, &mut sums);
        for (pairs, forces) in pairs[done..]
            .chunks_mut(BATCH)
            .zip(forces[done..].chunks_mut(BATCH))
        {
            gap.fill(pairs, kin);
            eval_batch::<false, false>(pairs, forces, &gap, kin, law, &frame.l, &mut sums);
        }
        return sums.deep;
    }
    for (c, (pairs, forces)) in pairs
        .chunks_mut(BATCH)
        .zip(forces.chunks_mut(BATCH))
        .enumerate()
    {
        let images = &images[c * BATCH..c * BATCH + pairs.len()];
        // In lanes where the CPU has them, the rest of the batch here;
        // every pair through its image if one meets through another cell.
        let through = images.iter().any(|n| *n != [0, 0]);
        let done = if through {
            lanes::eval::<true, true>(pairs, forces, images, frame, kin, law, &mut sums)
        } else {
            lanes::eval::<true, false>(pairs, forces, images, frame, kin, law, &mut sums)
        };
        let (pairs, forces, images) = (&mut pairs[done..], &mut forces[done..], &images[done..]);
        if !pairs.is_empty() {
            if through {
                gap.fill_periodic(pairs, images, &frame.h, kin);
                eval_batch::<true, true>(pairs, forces, &gap, kin, law, &frame.l, &mut sums);
            } else {
                gap.fill(pairs, kin);
                eval_batch::<true, false>(pairs, forces, &gap, kin, law, &frame.l, &mut sums);
            }
        }
    }
    if PERIODIC && sums.touching > 0 {
        sums.out[sums.chunk] = moments_of(sums.sum, sums.touching);
    }
    sums.deep
}

/// What a block's pairs add to as they are evaluated: its disks' loads
/// (`loads` from disk `d0`; a pair's second disk past `d1` goes to
/// `boundary`), whether an overlap went too deep, and in a periodic cell
/// the current chunk's moments and contacts, kept in registers and stored
/// into `out` when the pairs pass on to the next chunk (and at the end).
struct Sums<'a> {
    d0: usize,
    d1: usize,
    loads: &'a mut [DiskLoad],
    boundary: &'a mut Vec<u32>,
    deep: bool,
    chunk_disk: &'a [u32],
    out: &'a mut [[Real; 7]],
    chunk: usize,
    sum: [Real; 6],
    touching: u32,
}

impl Sums<'_> {
    /// Adds a pair in contact to its disks' loads: force `f` and torque
    /// `ti` on disk `i`, `−f` and `tj` on disk `j` (marked in `boundary`
    /// when it is past the block).
    #[inline(always)]
    fn add(&mut self, i: usize, j: usize, f: Vec2, ti: Real, tj: Real) {
        let li = &mut self.loads[i - self.d0];
        li.f += f;
        li.t += ti;
        if j < self.d1 {
            let lj = &mut self.loads[j - self.d0];
            lj.f -= f;
            lj.t += tj;
        } else {
            self.boundary.push(j as u32);
        }
    }

    /// Adds a pair in contact to the moments of its first disk `i`'s
    /// chunk: `l ⊗ f` (`l` from disk `i`'s centre to the other's, as met),
    /// the stiffness sums `k_n (l_x n_x)²` and `k_n (l_y n_y)²`, and one
    /// contact. Pairs come in order of `i`: a pair past the current chunk
    /// stores it and moves on.
    #[inline(always)]
    fn moment(&mut self, i: usize, l: Vec2, n: Vec2, f: Vec2, kn: Real) {
        if i as u32 >= self.chunk_disk[self.chunk + 1] {
            self.out[self.chunk] = moments_of(self.sum, self.touching);
            (self.sum, self.touching) = ([0.0; 6], 0);
            while i as u32 >= self.chunk_disk[self.chunk + 1] {
                self.chunk += 1;
            }
        }
        let (lx, ly) = (l.x, l.y);
        let m = &mut self.sum;
        m[0] += lx * f.x;
        m[1] += lx * f.y;
        m[2] += ly * f.x;
        m[3] += ly * f.y;
        m[4] += kn * (lx * n.x) * (lx * n.x);
        m[5] += kn * (ly * n.y) * (ly * n.y);
        self.touching += 1;
    }
}

/// One batch of a block's pairs, their gaps in `gap`; `PERIODIC` sums
/// the moments, `IMAGES` meets each pair through its image (shift in
/// `gap`, velocity `l·shift`).
#[inline(always)]
fn eval_batch<const PERIODIC: bool, const IMAGES: bool>(
    pairs: &mut [Pair],
    forces: &mut [PairForce],
    gap: &Gaps,
    kin: &[DiskKin],
    law: &LawParams,
    l: &Mat2,
    s: &mut Sums,
) {
    for (slot, (p, f)) in pairs.iter_mut().zip(forces.iter_mut()).enumerate() {
        let (i, j) = (p.i as usize, p.j as usize);
        let (a, b) = (&kin[i], &kin[j]);
        let n = Vec2::new(gap.nx[slot], gap.ny[slot]);
        // The image moves at L·H·n relative to the disk itself.
        let image = IMAGES.then(|| (l, Vec2::new(gap.sx[slot], gap.sy[slot])));
        *f = law::disk_image(p, a, b, image, n, gap.overlap[slot], law);
        if f.delta > 0.0 {
            s.deep |= f.delta > p.limit;
            if PERIODIC {
                s.moment(i, Vec2::new(gap.dx[slot], gap.dy[slot]), n, f.f, law.kn);
            }
            let (ti, tj) = law::arm_torques(a.r, b.r, f.delta, p.hist);
            s.add(i, j, f.f, ti, tj);
        }
    }
}

/// A chunk's moments and its number of pairs in contact, as stored (the
/// count as a float: the same bits as adding 1.0 for each pair).
#[inline(always)]
fn moments_of(s: [Real; 6], touching: u32) -> [Real; 7] {
    [s[0], s[1], s[2], s[3], s[4], s[5], Real::from(touching)]
}

/// Pairs whose gaps are computed together.
const BATCH: usize = 32;

/// The unit normals and overlaps of a batch of pairs, as arrays, computed
/// in two loops — the gather, then the square roots and divisions over
/// plain arrays, which the core overlaps from pair to pair instead of
/// waiting on each pair's chain in turn (batching made the 20,000-disk
/// benchmark 16 % faster).
struct Gaps {
    dx: [Real; BATCH],
    dy: [Real; BATCH],
    rsum: [Real; BATCH],
    nx: [Real; BATCH],
    ny: [Real; BATCH],
    overlap: [Real; BATCH],
    /// Periodic: the image's lattice shift `H·n` of each pair.
    sx: [Real; BATCH],
    sy: [Real; BATCH],
}

impl Default for Gaps {
    fn default() -> Gaps {
        // Unit gaps, so slots past the last pair stay finite.
        Gaps {
            dx: [1.0; BATCH],
            dy: [0.0; BATCH],
            rsum: [0.0; BATCH],
            nx: [0.0; BATCH],
            ny: [0.0; BATCH],
            overlap: [0.0; BATCH],
            sx: [0.0; BATCH],
            sy: [0.0; BATCH],
        }
    }
}

impl Gaps {
    /// The unit normals and overlaps of `pairs` (at most `BATCH`).
    #[inline(always)]
    fn fill(&mut self, pairs: &[Pair], kin: &[DiskKin]) {
        for (k, p) in pairs.iter().enumerate() {
            let (a, b) = (&kin[p.i as usize], &kin[p.j as usize]);
            self.dx[k] = b.p.x - a.p.x;
            self.dy[k] = b.p.y - a.p.y;
            self.rsum[k] = a.r + b.r;
        }
        self.normals();
    }

    /// [`Gaps::fill`] with each second disk at its image `h·n`.
    #[inline(always)]
    fn fill_periodic(&mut self, pairs: &[Pair], images: &[[i8; 2]], h: &Mat2, kin: &[DiskKin]) {
        for (k, (p, &n)) in pairs.iter().zip(images).enumerate() {
            let (a, b) = (&kin[p.i as usize], &kin[p.j as usize]);
            let shift = image(h, n);
            self.sx[k] = shift.x;
            self.sy[k] = shift.y;
            self.dx[k] = b.p.x + shift.x - a.p.x;
            self.dy[k] = b.p.y + shift.y - a.p.y;
            self.rsum[k] = a.r + b.r;
        }
        self.normals();
    }

    #[inline(always)]
    fn normals(&mut self) {
        for k in 0..BATCH {
            let (dx, dy) = (self.dx[k], self.dy[k]);
            let dist = (dx * dx + dy * dy).sqrt();
            let inv = 1.0 / dist;
            self.nx[k] = dx * inv;
            self.ny[k] = dy * inv;
            self.overlap[k] = self.rsum[k] - dist;
        }
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// 4 × 4 disks of radii 1–1.04 on a jittered lattice of pitch 1.9 (so
    /// neighbours overlap by different amounts), moving and spinning.
    fn disks() -> Vec<DiskKin> {
        lattice(4)
    }

    /// `side` × `side` disks as [`disks`].
    pub(super) fn lattice(side: usize) -> Vec<DiskKin> {
        (0..side * side)
            .map(|k| {
                let (x, y) = ((k % side) as Real, (k / side) as Real);
                let jitter = 0.05 * ((k * 7 % 5) as Real - 2.0);
                let p = Vec2::new(1.9 * x + jitter, 1.9 * y - 0.5 * jitter);
                DiskKin {
                    p,
                    v: Vec2::new(0.3 * y - 0.1, -0.2 * x + 0.05 * jitter),
                    w: 0.7 - 0.1 * x * y,
                    r: 1.0 + 0.02 * (k % 3) as Real,
                    p0: p,
                }
            })
            .collect()
    }

    /// A law with friction and an unclipped dashpot.
    pub(in crate::contact) fn law() -> LawParams {
        LawParams {
            kn: 1e3,
            ks: 800.0,
            mu: 0.3,
            dt: 1e-3,
            limit: false,
        }
    }

    /// Every pair of the disks closer than 2.5, with some shear history.
    fn pairs(kin: &[DiskKin]) -> Vec<Pair> {
        let mut out = Vec::new();
        for i in 0..kin.len() {
            for j in i + 1..kin.len() {
                if (kin[j].p - kin[i].p).norm() < 2.5 {
                    out.push(Pair {
                        i: i as u32,
                        j: j as u32,
                        damp: 0.3,
                        limit: 1.0,
                        hist: 0.01 * (i as Real - j as Real),
                    });
                }
            }
        }
        out
    }

    /// A batch whose pairs all meet in the cell itself goes the way
    /// without images; this checks that the way with images, on the same
    /// batch, gives the same bits: forces, histories, loads and moments,
    /// in a sheared cell that is deforming.
    #[test]
    fn a_batch_without_images_gives_the_bits_of_the_image_path() {
        let (kin, law) = (disks(), law());
        let (h, l) = (
            Mat2::new(40.0, 3.0, -2.0, 38.0),
            Mat2::new(-0.3, 0.2, 0.15, 0.25),
        );
        let run = |images: bool| {
            let mut pairs = pairs(&kin);
            assert!(pairs.len() <= BATCH, "one batch");
            let mut forces = vec![PairForce::default(); pairs.len()];
            let mut loads = vec![DiskLoad::default(); kin.len()];
            let (mut boundary, mut out) = (Vec::new(), [[0.0; 7]; 1]);
            let mut s = Sums {
                d0: 0,
                d1: kin.len(),
                loads: &mut loads,
                boundary: &mut boundary,
                deep: false,
                chunk_disk: &[0, u32::MAX],
                out: &mut out,
                chunk: 0,
                sum: [0.0; 6],
                touching: 0,
            };
            let mut gap = Gaps::default();
            if images {
                gap.fill_periodic(&pairs, &vec![[0, 0]; pairs.len()], &h, &kin);
                eval_batch::<true, true>(&mut pairs, &mut forces, &gap, &kin, &law, &l, &mut s);
            } else {
                gap.fill(&pairs, &kin);
                eval_batch::<true, false>(&mut pairs, &mut forces, &gap, &kin, &law, &l, &mut s);
            }
            let (sum, touching) = (s.sum, s.touching);
            let bits = |v: &[Real]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let mut all = Vec::new();
            for (p, f) in pairs.iter().zip(&forces) {
                all.extend(bits(&[p.hist, f.f.x, f.f.y, f.delta]));
            }
            for d in &loads {
                all.extend(bits(&[d.f.x, d.f.y, d.t]));
            }
            all.extend(bits(&sum));
            (all, touching)
        };
        let (with, touching) = run(true);
        assert!(touching >= 12, "the lattice's neighbours touch: {touching}");
        assert_eq!(run(false), (with, touching));
    }

    /// Each disk's load after the contact loop is the sum of its pairs'
    /// forces in increasing pair order, bit for bit — the order
    /// [`Contacts::gather`] re-sums in, which the blocks' boundaries and
    /// the thread count rely on.
    #[test]
    fn every_load_is_its_pairs_in_pair_order() {
        let (kin, law) = (disks(), law());
        let radius: Vec<Real> = kin.iter().map(|k| k.r).collect();
        let disk_start: Vec<u32> = (0..=kin.len() as u32).collect();
        let mut c = Contacts::default();
        c.merge_pairs(&mut pairs(&kin), kin.len());
        c.set_walls(&mut Vec::new(), kin.len());
        c.set_blocks(1, &disk_start);
        c.evaluate(&kin, &law, None, None, None);
        assert!(c.active_pairs() >= 12, "the lattice's neighbours touch");
        let bits = |l: &DiskLoad| [l.f.x.to_bits(), l.f.y.to_bits(), l.t.to_bits()];
        let gathered: Vec<_> = (0..kin.len())
            .map(|d| bits(&c.gather(d, &radius)))
            .collect();
        let summed: Vec<_> = c.loads.iter().map(bits).collect();
        assert_eq!(summed, gathered);
    }
}
