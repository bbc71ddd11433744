//! The contact loop of a block in AVX-512 lanes: eight pairs at a time,
//! their records and their disks' lines loaded whole and transposed in
//! registers, the gap, normal and law evaluated lane by lane with the same
//! operations in the same order as the scalar loop, so the same bits; the
//! loads (and in a periodic cell the chunk's moments) are then added pair
//! by pair in pair order, as there, one group behind the evaluation so
//! that a group's long chains overlap the previous group's additions.
//! Used where the CPU has AVX-512F (detected at run time); in a periodic
//! cell too, a batch with a pair that meets through an image taking every
//! pair's image, as the scalar loop does.

use super::*;

/// Evaluates the pairs eight at a time into `s` where the CPU has
/// AVX-512F; with `MOMENTS` sums the periodic cell's moments of their
/// pairs, and with `IMAGES` meets each pair through its image (`images`,
/// parallel to `pairs`, in the cell `frame`) as [`eval_batch`] does.
/// Returns how many it did (a multiple of eight: the rest, and all of
/// them elsewhere, are the batches').
#[inline]
#[cfg_attr(not(target_arch = "x86_64"), allow(unused_variables))]
pub(super) fn eval<const MOMENTS: bool, const IMAGES: bool>(
    pairs: &mut [Pair],
    forces: &mut [PairForce],
    images: &[[i8; 2]],
    frame: &CellFrame,
    kin: &[DiskKin],
    law: &LawParams,
    s: &mut Sums,
) -> usize {
    #[cfg(target_arch = "x86_64")]
    if crate::lanes::available() {
        let cell = Images { images, frame };
        // SAFETY: the CPU has AVX-512F.
        return unsafe {
            if kin.len() > PREFETCH_DISKS {
                x86::eval::<MOMENTS, IMAGES, true>(pairs, forces, cell, kin, law, s)
            } else {
                x86::eval::<MOMENTS, IMAGES, false>(pairs, forces, cell, kin, law, s)
            }
        };
    }
    0
}

/// The images the pairs meet through and the cell they are images in.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
struct Images<'a> {
    images: &'a [[i8; 2]],
    frame: &'a CellFrame,
}

/// Disks beyond which the lanes prefetch the disk lines of the group
/// `AHEAD` (2) groups on: past 2 MiB of lines (32,768 disks, twice the
/// 1 MiB L2 cache of a core of this project's machines), where a group's
/// lines mostly come from L3 or memory and the core cannot look far
/// enough ahead by itself (8–15 % off the 100,000-disk step). Below it
/// the prefetches gave nothing steady (from 9 % faster to 9 % slower on
/// 2,000 and 20,000 disks, whose lines are 0.13 and 1.3 MB), so the
/// threshold is where they were measured to pay. docs/performance.md
/// has the runs.
#[cfg(target_arch = "x86_64")]
const PREFETCH_DISKS: usize = 32_768;

/// The lanes on x86-64: AVX-512F intrinsics.
#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::*;
    use crate::lanes::{halves, idx, neg, permute2, transpose};
    use std::arch::x86_64::*;

    /// Pairs a group of lanes holds.
    const LANES: usize = 8;

    /// Groups ahead whose disk lines are prefetched.
    const AHEAD: usize = 2;

    // The layouts the lanes read and write as f64 (`repr(C)`).
    const _: () = {
        use std::mem::{align_of, offset_of, size_of};
        assert!(size_of::<Pair>() == 32 && offset_of!(Pair, damp) == 8);
        assert!(offset_of!(Pair, limit) == 16 && offset_of!(Pair, hist) == 24);
        assert!(size_of::<PairForce>() == 24 && offset_of!(PairForce, delta) == 16);
        assert!(size_of::<DiskKin>() == 64 && align_of::<DiskKin>() == 64);
        assert!(offset_of!(DiskKin, v) == 16 && offset_of!(DiskKin, w) == 32);
        assert!(offset_of!(DiskKin, r) == 40);
    };

    /// [`super::eval`] on a CPU with AVX-512F; `PREFETCH` prefetches the
    /// disk lines of the group [`AHEAD`] groups on.
    ///
    /// # Safety
    /// The CPU must have AVX-512F.
    #[target_feature(enable = "avx512f")]
    pub(super) unsafe fn eval<const MOMENTS: bool, const IMAGES: bool, const PREFETCH: bool>(
        pairs: &mut [Pair],
        forces: &mut [PairForce],
        cell: Images,
        kin: &[DiskKin],
        law: &LawParams,
        s: &mut Sums,
    ) -> usize {
        let groups = pairs.len() / LANES;
        let c = Consts::new(law, &cell.frame.l);
        // Group `g` is evaluated before group `g − 1`'s loads are added:
        // those additions branch on the irregular runs of pairs in touch,
        // and a mispredicted branch discards only what comes after it, so
        // the next group's loads, square roots and divisions overlap them.
        let mut ready = [Ready::default(); 2];
        for g in 0..=groups {
            let k0 = g * LANES;
            if g < groups {
                if PREFETCH {
                    let at = (k0 + AHEAD * LANES).min(pairs.len() - LANES);
                    for p in &pairs[at..at + LANES] {
                        // A hint: it reads nothing and cannot fault, wherever it points.
                        let line = |d: u32| kin.as_ptr().wrapping_add(d as usize) as *const i8;
                        _mm_prefetch::<_MM_HINT_T0>(line(p.i));
                        _mm_prefetch::<_MM_HINT_T0>(line(p.j));
                    }
                }
                let group = &mut pairs[k0..k0 + LANES];
                let r = &mut ready[g % 2];
                for (l, p) in group.iter().enumerate() {
                    assert!((p.i as usize) < kin.len() && (p.j as usize) < kin.len());
                    r.ij[l] = (p.i as usize, p.j as usize);
                }
                // SAFETY: eight 32-byte records, read as 32 f64 (repr(C)); the
                // disks are in `kin` (checked above), 64-byte aligned lines.
                let (rec, a, b) = unsafe {
                    (
                        records(group.as_ptr() as *const f64),
                        columns(kin.as_ptr(), r.ij.map(|x| x.0)),
                        columns(kin.as_ptr(), r.ij.map(|x| x.1)),
                    )
                };
                let shift = IMAGES.then(|| shifts(&cell.images[k0..k0 + LANES], &cell.frame.h));
                let out = law_lanes(&rec, &a, &b, shift, &c);
                let forces = &mut forces[k0..k0 + LANES];
                // SAFETY: the same eight records, and eight 24-byte forces as 24 f64
                // (repr(C)).
                unsafe {
                    store_histories(group.as_mut_ptr() as *mut f64, &rec, out.hist);
                    store_forces(forces.as_mut_ptr() as *mut f64, &out);
                }
                _mm512_storeu_pd(r.fx.as_mut_ptr(), out.fx);
                _mm512_storeu_pd(r.fy.as_mut_ptr(), out.fy);
                _mm512_storeu_pd(r.ti.as_mut_ptr(), out.ti);
                _mm512_storeu_pd(r.tj.as_mut_ptr(), out.tj);
                if MOMENTS {
                    _mm512_storeu_pd(r.dx.as_mut_ptr(), out.dx);
                    _mm512_storeu_pd(r.dy.as_mut_ptr(), out.dy);
                    _mm512_storeu_pd(r.nx.as_mut_ptr(), out.nx);
                    _mm512_storeu_pd(r.ny.as_mut_ptr(), out.ny);
                }
                r.touching = out.touching;
                s.deep |= out.deep != 0;
            }
            if g == 0 {
                continue;
            }
            let r = &ready[(g - 1) % 2];
            let mut touching = r.touching;
            while touching != 0 {
                let l = touching.trailing_zeros() as usize;
                touching &= touching - 1;
                let (i, j) = r.ij[l];
                let f = Vec2::new(r.fx[l], r.fy[l]);
                if MOMENTS {
                    let (arm, n) = (Vec2::new(r.dx[l], r.dy[l]), Vec2::new(r.nx[l], r.ny[l]));
                    s.moment(i, arm, n, f, law.kn);
                }
                s.add(i, j, f, r.ti[l], r.tj[l]);
            }
        }
        groups * LANES
    }

    /// The law's constants and the cell's velocity gradient `L`, broadcast.
    struct Consts {
        kn: __m512d,
        mu: __m512d,
        ks_dt: __m512d,
        limit: bool,
        /// `L` row by row.
        l: [__m512d; 4],
    }

    impl Consts {
        #[target_feature(enable = "avx512f")]
        fn new(law: &LawParams, l: &Mat2) -> Consts {
            Consts {
                kn: _mm512_set1_pd(law.kn),
                mu: _mm512_set1_pd(law.mu),
                // `ks * dt * vt` is `(ks * dt) * vt`.
                ks_dt: _mm512_set1_pd(law.ks * law.dt),
                limit: law.limit,
                l: [l[(0, 0)], l[(0, 1)], l[(1, 0)], l[(1, 1)]].map(|x| _mm512_set1_pd(x)),
            }
        }
    }

    /// The lattice shifts `h·n` of eight images, as [`image`] computes
    /// them, as columns.
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn shifts(images: &[[i8; 2]], h: &Mat2) -> (__m512d, __m512d) {
        let (mut sx, mut sy) = ([0.0; LANES], [0.0; LANES]);
        for (l, &n) in images[..LANES].iter().enumerate() {
            let s = image(h, n);
            (sx[l], sy[l]) = (s.x, s.y);
        }
        // SAFETY: eight f64 each.
        unsafe { (_mm512_loadu_pd(sx.as_ptr()), _mm512_loadu_pd(sy.as_ptr())) }
    }

    /// Eight pairs' records as loaded (two a register), and their dashpots,
    /// overlap limits and histories.
    struct Records {
        z: [__m512d; 4],
        damp: __m512d,
        limit: __m512d,
        hist: __m512d,
    }

    /// Eight disks' centres, velocities, spins and radii.
    struct Columns {
        px: __m512d,
        py: __m512d,
        vx: __m512d,
        vy: __m512d,
        w: __m512d,
        r: __m512d,
    }

    /// A group evaluated, waiting for its loads to be added: its disks,
    /// forces and arm torques, the lanes in touch, and with moments the
    /// separations and normals.
    #[derive(Clone, Copy, Default)]
    struct Ready {
        ij: [(usize, usize); LANES],
        fx: [Real; LANES],
        fy: [Real; LANES],
        ti: [Real; LANES],
        tj: [Real; LANES],
        dx: [Real; LANES],
        dy: [Real; LANES],
        nx: [Real; LANES],
        ny: [Real; LANES],
        touching: u8,
    }

    /// What the law gives eight pairs: their separations and normals, new
    /// histories, forces, overlaps (0 apart) and arm torques; the lanes in
    /// touch (overlap > 0) and whether one is deeper than its limit.
    struct LawOut {
        /// The centres' separations and the unit normals.
        dx: __m512d,
        dy: __m512d,
        nx: __m512d,
        ny: __m512d,
        hist: __m512d,
        fx: __m512d,
        fy: __m512d,
        delta: __m512d,
        ti: __m512d,
        tj: __m512d,
        touching: u8,
        deep: u8,
    }

    /// The dashpot, limit and history of eight `repr(C)` pair records
    /// `[i | j, damp, limit, hist]` at `p`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    unsafe fn records(p: *const f64) -> Records {
        let (z0, z1, z2, z3) = unsafe {
            (
                _mm512_loadu_pd(p),
                _mm512_loadu_pd(p.add(8)),
                _mm512_loadu_pd(p.add(16)),
                _mm512_loadu_pd(p.add(24)),
            )
        };
        // a: ij 0–3, damp 0–3; b: limit 0–3, hist 0–3; c, d the same of 4–7.
        let (lo, hi) = ([0, 4, 8, 12, 1, 5, 9, 13], [2, 6, 10, 14, 3, 7, 11, 15]);
        let (a, b) = permute2(z0, z1, lo, hi);
        let (c, d) = permute2(z2, z3, lo, hi);
        let (_, damp) = halves(a, c);
        let (limit, hist) = halves(b, d);
        Records {
            z: [z0, z1, z2, z3],
            damp,
            limit,
            hist,
        }
    }

    /// Writes the eight records of `rec` back to `p` with their histories
    /// from `hist`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    unsafe fn store_histories(p: *mut f64, rec: &Records, hist: __m512d) {
        for (k, z) in rec.z.iter().enumerate() {
            let h = 8 + 2 * k as i64;
            let z = _mm512_permutex2var_pd(*z, idx([0, 1, 2, h, 4, 5, 6, h + 1]), hist);
            // SAFETY: the caller's eight records.
            unsafe { _mm512_storeu_pd(p.add(8 * k), z) };
        }
    }

    /// Writes the eight forces `[fx, fy, delta]` of `out` to `p`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    unsafe fn store_forces(p: *mut f64, out: &LawOut) {
        let xy = [
            idx([0, 8, 0, 1, 9, 0, 2, 10]),
            idx([0, 3, 11, 0, 4, 12, 0, 5]),
            idx([13, 0, 6, 14, 0, 7, 15, 0]),
        ];
        let d = [
            idx([0, 1, 8, 3, 4, 9, 6, 7]),
            idx([10, 1, 2, 11, 4, 5, 12, 7]),
            idx([0, 13, 2, 3, 14, 5, 6, 15]),
        ];
        for k in 0..3 {
            let t = _mm512_permutex2var_pd(out.fx, xy[k], out.fy);
            let z = _mm512_permutex2var_pd(t, d[k], out.delta);
            // SAFETY: the caller's eight forces.
            unsafe { _mm512_storeu_pd(p.add(8 * k), z) };
        }
    }

    /// The first six fields of the eight disks `d` of `kin`, as columns: an
    /// 8 × 8 transpose of their lines.
    #[target_feature(enable = "avx512f")]
    #[inline]
    unsafe fn columns(kin: *const DiskKin, d: [usize; 8]) -> Columns {
        // SAFETY: the caller's disks are in `kin`, each a 64-byte aligned line.
        let r = d.map(|k| unsafe { _mm512_load_pd(kin.add(k) as *const f64) });
        let [px, py, vx, vy, w, r, _, _] = transpose(r);
        Columns {
            px,
            py,
            vx,
            vy,
            w,
            r,
        }
    }

    /// `x.max(0.0)` as Rust compiles it on x86: `x` where it is not below
    /// zero (a zero of either sign kept), zero where it is NaN.
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn max0(x: __m512d) -> __m512d {
        let zero = _mm512_setzero_pd();
        let m = _mm512_max_pd(zero, x);
        _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_UNORD_Q>(x, x), m, zero)
    }

    /// The gap, normal and law of eight pairs, as [`super::Gaps::normals`]
    /// and [`law::disk_image`] compute them for one; with `shift`, each
    /// second disk met at its image shifted by it, moving at `L·shift`
    /// more (`L·x` formed as nalgebra forms `Mat2 * Vec2`: column by
    /// column, no fused multiply-add).
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn law_lanes(
        p: &Records,
        a: &Columns,
        b: &Columns,
        shift: Option<(__m512d, __m512d)>,
        c: &Consts,
    ) -> LawOut {
        use std::arch::x86_64::{
            _mm512_add_pd as add, _mm512_div_pd as div, _mm512_mul_pd as mul, _mm512_sub_pd as sub,
        };
        let zero = _mm512_setzero_pd();
        let (bx, by, bvx, bvy) = match shift {
            Some((sx, sy)) => (
                add(b.px, sx),
                add(b.py, sy),
                add(b.vx, add(mul(c.l[0], sx), mul(c.l[1], sy))),
                add(b.vy, add(mul(c.l[2], sx), mul(c.l[3], sy))),
            ),
            None => (b.px, b.py, b.vx, b.vy),
        };
        let dx = sub(bx, a.px);
        let dy = sub(by, a.py);
        let rsum = add(a.r, b.r);
        let dist = _mm512_sqrt_pd(add(mul(dx, dx), mul(dy, dy)));
        let inv = div(_mm512_set1_pd(1.0), dist);
        let (nx, ny) = (mul(dx, inv), mul(dy, inv));
        let delta = sub(rsum, dist);
        // The law runs where `!(delta <= 0)`; loads are added where `delta > 0`.
        let law_on = _mm512_cmp_pd_mask::<_CMP_NLE_UQ>(delta, zero);
        let touching = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(delta, zero);
        let half_delta = mul(_mm512_set1_pd(0.5), delta);
        let ri = sub(a.r, half_delta);
        let rj = sub(b.r, half_delta);
        let dvx = sub(bvx, a.vx);
        let dvy = sub(bvy, a.vy);
        let vn = add(mul(dvx, nx), mul(dvy, ny));
        let vt = sub(
            add(mul(neg(dvx), ny), mul(dvy, nx)),
            add(mul(ri, a.w), mul(rj, b.w)),
        );
        let fn_ = sub(mul(c.kn, delta), mul(p.damp, vn));
        let fn_ = if c.limit { max0(fn_) } else { fn_ };
        let cap = mul(c.mu, max0(fn_));
        // `clamp(-cap, cap)`: below the floor, then above the ceiling.
        let x = add(p.hist, mul(c.ks_dt, vt));
        let ncap = neg(cap);
        let x = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_LT_OQ>(x, ncap), x, ncap);
        let fs = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(x, cap), x, cap);
        let fx = sub(mul(neg(fs), ny), mul(fn_, nx));
        let fy = sub(mul(fs, nx), mul(fn_, ny));
        let on = |v| _mm512_mask_blend_pd(law_on, zero, v);
        LawOut {
            dx,
            dy,
            nx,
            ny,
            hist: on(fs),
            fx: on(fx),
            fy: on(fy),
            delta: on(delta),
            ti: mul(ri, fs),
            tj: mul(rj, fs),
            touching,
            deep: touching & _mm512_cmp_pd_mask::<_CMP_GT_OQ>(delta, p.limit),
        }
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        /// 12 × 12 disks of the scalar loop's tests; every pair closer
        /// than 2.6, with histories from none to past the friction cap
        /// either way.
        fn scene() -> (Vec<DiskKin>, Vec<Pair>) {
            let kin = crate::contact::eval::tests::lattice(12);
            let mut pairs = Vec::new();
            for i in 0..kin.len() {
                for j in i + 1..kin.len() {
                    if (kin[j].p - kin[i].p).norm() < 2.6 {
                        let k = pairs.len() as Real;
                        pairs.push(Pair {
                            i: i as u32,
                            j: j as u32,
                            damp: 0.2 + 0.01 * (k % 7.0),
                            limit: if k % 11.0 == 0.0 { 1e-3 } else { 1.0 },
                            hist: 4.0 * ((k * 0.37).sin()),
                        });
                    }
                }
            }
            (kin, pairs)
        }

        /// How a pass runs: in lanes (prefetching or not) or by the scalar
        /// loop, with or without the periodic cell's moments, and with
        /// them, the pairs met in the cell itself or through images.
        #[derive(Clone, Copy, Debug)]
        struct Way {
            lanes: bool,
            prefetch: bool,
            moments: bool,
            images: bool,
        }

        /// A sheared cell small beside the lattice's pitch (the images
        /// stay near their disks, so as many pairs touch) and a velocity
        /// gradient with every entry set.
        const FRAME: CellFrame = CellFrame {
            h: Mat2::new(0.01, 0.002, -0.003, 0.015),
            l: Mat2::new(0.13, 0.021, -0.037, -0.11),
        };

        /// The pairs' histories, forces and overlaps, the loads, the chunks'
        /// moments, the boundary and the deep flag after one pass, with the
        /// block's disks ending at `d1` (and chunks at disks 40 and 90).
        fn pass(way: Way, law: &LawParams, d1: usize) -> (Vec<u64>, Vec<u32>, bool) {
            let (kin, mut pairs) = scene();
            pairs.retain(|p| (p.i as usize) < d1);
            let mut forces = vec![PairForce::default(); pairs.len()];
            let mut loads = vec![DiskLoad::default(); d1];
            let (mut boundary, mut out) = (Vec::new(), [[0.0; 7]; 3]);
            let mut s = Sums {
                d0: 0,
                d1,
                loads: &mut loads,
                boundary: &mut boundary,
                deep: false,
                chunk_disk: &[0, 40, 90, u32::MAX],
                out: &mut out,
                chunk: 0,
                sum: [0.0; 6],
                touching: 0,
            };
            // Every image of the nine next to the cell, and the cell itself.
            let images: Vec<[i8; 2]> = (0..pairs.len())
                .map(|k| [(k % 3) as i8 - 1, (k / 3 % 3) as i8 - 1])
                .collect();
            let (p, f) = (&mut pairs[..], &mut forces[..]);
            let cell = Images {
                images: &images,
                frame: &FRAME,
            };
            // SAFETY: called only where the CPU has AVX-512F.
            let done = unsafe {
                match (way.lanes, way.moments, way.images, way.prefetch) {
                    (false, ..) => 0,
                    (true, false, _, false) => {
                        eval::<false, false, false>(p, f, cell, &kin, law, &mut s)
                    }
                    (true, false, _, true) => {
                        eval::<false, false, true>(p, f, cell, &kin, law, &mut s)
                    }
                    (true, true, false, false) => {
                        eval::<true, false, false>(p, f, cell, &kin, law, &mut s)
                    }
                    (true, true, false, true) => {
                        eval::<true, false, true>(p, f, cell, &kin, law, &mut s)
                    }
                    (true, true, true, false) => {
                        eval::<true, true, false>(p, f, cell, &kin, law, &mut s)
                    }
                    (true, true, true, true) => {
                        eval::<true, true, true>(p, f, cell, &kin, law, &mut s)
                    }
                }
            };
            let mut gap = Gaps::default();
            for (k, (p, f)) in pairs[done..]
                .chunks_mut(BATCH)
                .zip(forces[done..].chunks_mut(BATCH))
                .enumerate()
            {
                if way.images {
                    let images = &images[done + k * BATCH..];
                    gap.fill_periodic(p, &images[..p.len()], &FRAME.h, &kin);
                    eval_batch::<true, true>(p, f, &gap, &kin, law, &FRAME.l, &mut s);
                } else if way.moments {
                    gap.fill(p, &kin);
                    eval_batch::<true, false>(p, f, &gap, &kin, law, &NO_CELL.l, &mut s);
                } else {
                    gap.fill(p, &kin);
                    eval_batch::<false, false>(p, f, &gap, &kin, law, &NO_CELL.l, &mut s);
                }
            }
            if s.touching > 0 {
                s.out[s.chunk] = moments_of(s.sum, s.touching);
            }
            let deep = s.deep;
            let mut bits = Vec::new();
            for (p, f) in pairs.iter().zip(&forces) {
                bits.extend([p.hist, f.f.x, f.f.y, f.delta].map(f64::to_bits));
            }
            for l in &loads {
                bits.extend([l.f.x, l.f.y, l.t].map(f64::to_bits));
            }
            // The chunks before disk 70 have pairs in contact: moments
            // summed, or none.
            assert!(
                out[..2].iter().all(|m| (m[6] > 0.0) == way.moments),
                "{out:?}"
            );
            for m in &out {
                bits.extend(m.map(f64::to_bits));
            }
            (bits, boundary, deep)
        }

        #[test]
        fn the_lanes_give_the_bits_of_the_scalar_loop() {
            if !crate::lanes::available() {
                eprintln!("no AVX-512F on this CPU: the lanes are not used, nothing to compare");
                return;
            }
            let (kin, pairs) = scene();
            assert!(pairs.len() % LANES != 0, "a tail for the scalar loop");
            let touching = pairs
                .iter()
                .filter(|p| (kin[p.j as usize].p - kin[p.i as usize].p).norm() < 2.0)
                .count();
            assert!(
                touching > 40 && touching < pairs.len() - 40,
                "{touching} of {}",
                pairs.len()
            );
            for limit in [false, true] {
                for mu in [0.0, 0.3] {
                    let law = LawParams {
                        kn: 1e3,
                        ks: 800.0,
                        mu,
                        dt: 1e-3,
                        limit,
                    };
                    let ways = [(kin.len(), false), (70, false), (kin.len(), true)];
                    let ways = ways
                        .into_iter()
                        .flat_map(|w| [(w, false, false), (w, true, false), (w, true, true)]);
                    for ((d1, prefetch), moments, images) in ways {
                        let lanes = Way {
                            lanes: true,
                            prefetch,
                            moments,
                            images,
                        };
                        let (bits, boundary, deep) = pass(lanes, &law, d1);
                        assert!(deep, "some overlap deeper than its limit");
                        assert_eq!(d1 == kin.len(), boundary.is_empty());
                        let scalar = Way {
                            lanes: false,
                            ..lanes
                        };
                        assert_eq!(
                            (bits, boundary, deep),
                            pass(scalar, &law, d1),
                            "limit {limit}, mu {mu}, d1 {d1}, {lanes:?}"
                        );
                    }
                }
            }
        }
    }
}
