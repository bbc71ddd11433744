//! What the AVX-512 lanes of the contact loop and the integrator share:
//! whether this CPU runs them, and the register transposes that turn eight
//! 64-byte records in eight registers into eight registers of one field
//! each, and back.

/// Whether this CPU runs the lanes (AVX-512F, and POPCNT that every
/// AVX-512 CPU has, for the broad phase's count of pairs kept; detected
/// once).
pub(crate) fn available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        static HAS: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *HAS.get_or_init(|| {
            is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("popcnt")
        })
    }
    #[cfg(not(target_arch = "x86_64"))]
    false
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::*;

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::x86_64::*;

    /// An index vector for `_mm512_permutex2var_pd`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) fn idx(a: [i64; 8]) -> __m512i {
        // SAFETY: eight i64 read from an array.
        unsafe { _mm512_loadu_si512(a.as_ptr() as *const _) }
    }

    /// Two picks from the sixteen lanes of `a` then `b`, by `lo` and `hi`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) fn permute2(
        a: __m512d,
        b: __m512d,
        lo: [i64; 8],
        hi: [i64; 8],
    ) -> (__m512d, __m512d) {
        (
            _mm512_permutex2var_pd(a, idx(lo), b),
            _mm512_permutex2var_pd(a, idx(hi), b),
        )
    }

    /// The low halves of `a` and `b` side by side, and their high halves.
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) fn halves(a: __m512d, b: __m512d) -> (__m512d, __m512d) {
        permute2(
            a,
            b,
            [0, 1, 2, 3, 8, 9, 10, 11],
            [4, 5, 6, 7, 12, 13, 14, 15],
        )
    }

    /// The 8 × 8 transpose of `r`: register `k` of the result holds field
    /// `k` of the eight rows (its own inverse). Fields nobody reads cost
    /// nothing: their permutes are dropped.
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) fn transpose(r: [__m512d; 8]) -> [__m512d; 8] {
        // lXY, hXY: the even and the odd fields of rows X and Y, interleaved.
        let unpack = |x: __m512d, y: __m512d| (_mm512_unpacklo_pd(x, y), _mm512_unpackhi_pd(x, y));
        let (l01, h01) = unpack(r[0], r[1]);
        let (l23, h23) = unpack(r[2], r[3]);
        let (l45, h45) = unpack(r[4], r[5]);
        let (l67, h67) = unpack(r[6], r[7]);
        // aXY: fields X and Y of rows 0–3, then of 4–7 in bXY.
        let (lo, hi) = ([0, 1, 8, 9, 4, 5, 12, 13], [2, 3, 10, 11, 6, 7, 14, 15]);
        let (a04, a26) = permute2(l01, l23, lo, hi);
        let (a15, a37) = permute2(h01, h23, lo, hi);
        let (b04, b26) = permute2(l45, l67, lo, hi);
        let (b15, b37) = permute2(h45, h67, lo, hi);
        let (c0, c4) = halves(a04, b04);
        let (c1, c5) = halves(a15, b15);
        let (c2, c6) = halves(a26, b26);
        let (c3, c7) = halves(a37, b37);
        [c0, c1, c2, c3, c4, c5, c6, c7]
    }

    /// `x` with its sign bits and-ed with `mask` then xor-ed with `flip`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn sign_bits(x: __m512d, mask: i64, flip: i64) -> __m512d {
        let bits = _mm512_and_si512(_mm512_castpd_si512(x), _mm512_set1_epi64(mask));
        _mm512_castsi512_pd(_mm512_xor_si512(bits, _mm512_set1_epi64(flip)))
    }

    /// `-x`, exactly (the sign flipped).
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) fn neg(x: __m512d) -> __m512d {
        sign_bits(x, -1, i64::MIN)
    }

    /// `|x|` (the sign cleared).
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) fn abs(x: __m512d) -> __m512d {
        sign_bits(x, i64::MAX, 0)
    }

    /// The eight 64-byte rows at `p`.
    ///
    /// # Safety
    /// `p` must point at 64 readable f64.
    #[target_feature(enable = "avx512f")]
    #[inline]
    pub(crate) unsafe fn rows(p: *const f64) -> [__m512d; 8] {
        // SAFETY: the caller's 64 f64.
        std::array::from_fn(|k| unsafe { _mm512_loadu_pd(p.add(8 * k)) })
    }
}
