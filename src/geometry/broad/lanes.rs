//! The broad phase's test of a disk against a run of cells in AVX-512
//! lanes: eight disks of the run at a time, each lane the scalar
//! [`super::look`]'s test with the same operations in the same order, so
//! the same pairs. Used where the CPU has AVX-512F (detected at run time).

use super::{Sorted, LOOK_ROOM};
use crate::math::Real;
use std::arch::x86_64::{_mm512_add_pd as add, _mm512_mul_pd as mul, _mm512_sub_pd as sub, *};
use std::ops::Range;

/// [`super::look`] in lanes: disk `a` of `s` against the disks `run`, the
/// key of each pair found written at `found[count]` on (`found` has room
/// for the run and [`LOOK_ROOM`] more); returns the new count. The keys
/// kept are packed in a register and stored eight at a time, with no
/// branch on how many.
///
/// # Safety
/// The CPU must have AVX-512F and POPCNT ([`crate::lanes::available`]).
#[target_feature(enable = "avx512f,popcnt")]
#[inline]
pub(super) unsafe fn look(
    s: &Sorted,
    a: usize,
    run: Range<usize>,
    skin: Real,
    found: &mut [u64],
    mut count: usize,
) -> usize {
    let (ra, da, ga) = (s.r[a], s.disk[a], s.grain[a]);
    let (ax, ay, vra) = (
        _mm512_set1_pd(s.x[a]),
        _mm512_set1_pd(s.y[a]),
        _mm512_set1_pd(ra),
    );
    let vskin = _mm512_set1_pd(skin);
    let (vda, vga) = (_mm512_set1_epi32(da as i32), _mm512_set1_epi32(ga as i32));
    let (x, y, r) = (&s.x[run.clone()], &s.y[run.clone()], &s.r[run.clone()]);
    let (disk, grain) = (&s.disk[run.clone()], &s.grain[run]);
    let mut b = 0;
    while b < x.len() {
        let len = (x.len() - b).min(8);
        let lanes = (0xffu16 >> (8 - len)) as u8;
        // SAFETY: the masked lanes read only `b..b + len`, inside the run.
        let (bx, by, rb, db, gb) = unsafe {
            (
                _mm512_maskz_loadu_pd(lanes, x.as_ptr().add(b)),
                _mm512_maskz_loadu_pd(lanes, y.as_ptr().add(b)),
                _mm512_maskz_loadu_pd(lanes, r.as_ptr().add(b)),
                _mm512_maskz_loadu_epi32(lanes as u16, disk.as_ptr().add(b) as *const i32),
                _mm512_maskz_loadu_epi32(lanes as u16, grain.as_ptr().add(b) as *const i32),
            )
        };
        let (dx, dy) = (sub(bx, ax), sub(by, ay));
        let reach = add(add(vra, rb), vskin);
        let d2 = add(mul(dx, dx), mul(dy, dy));
        let near = _mm512_mask_cmp_pd_mask(lanes, d2, mul(reach, reach), _CMP_LT_OQ);
        let smaller = _mm512_cmp_pd_mask(rb, vra, _CMP_LT_OQ);
        let equal = _mm512_cmp_pd_mask(rb, vra, _CMP_EQ_OQ);
        let later = _mm512_cmpgt_epu32_mask(db, vda) as u8;
        let other = _mm512_cmpneq_epi32_mask(gb, vga) as u8;
        let keep = near & (smaller | (equal & later)) & other;
        // The keys `lo << 32 | hi`, the kept ones packed to the front.
        let wide = |v: __m512i| _mm512_cvtepu32_epi64(_mm512_castsi512_si256(v));
        let lo = wide(_mm512_min_epu32(db, vda));
        let hi = wide(_mm512_max_epu32(db, vda));
        let keys =
            _mm512_maskz_compress_epi64(keep, _mm512_or_si512(_mm512_slli_epi64(lo, 32), hi));
        let slots = &mut found[count..count + LOOK_ROOM];
        // SAFETY: eight u64 written into `slots`.
        unsafe { _mm512_storeu_si512(slots.as_mut_ptr() as *mut _, keys) };
        count += keep.count_ones() as usize;
        b += len;
    }
    count
}
