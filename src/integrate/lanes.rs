//! The integrator's single-disk grains in AVX-512 lanes: eight grains at a
//! time, their states, loads and disks' lines loaded whole and transposed
//! in registers (`crate::lanes`), the leapfrog step lane by lane with the
//! same operations in the same order as [`super::integrate_block`] takes
//! for one grain, so the same bits; and clumps' disks placed on their
//! stepped grains eight at a time, as [`super::place_disk`] places one.
//! In a periodic cell with its mean field too. Used where the CPU has
//! AVX-512F (detected at run time).

/// Grains a group of lanes holds.
#[cfg(target_arch = "x86_64")]
pub(super) const LANES: usize = 8;

#[cfg(target_arch = "x86_64")]
pub(super) use x86::{place, step};

/// The lanes on x86-64: AVX-512F intrinsics.
#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::super::*;
    use super::LANES;
    use crate::lanes::{abs, neg, permute2, rows, transpose};
    use std::arch::x86_64::{_mm512_add_pd as add, _mm512_mul_pd as mul, _mm512_sub_pd as sub, *};

    // The layouts the lanes read and write as f64 (`repr(C)`).
    const _: () = {
        use std::mem::{align_of, offset_of, size_of};
        assert!(size_of::<GrainState>() == 64 && offset_of!(GrainState, vel) == 16);
        assert!(offset_of!(GrainState, theta) == 32 && offset_of!(GrainState, omega) == 40);
        assert!(size_of::<DiskLoad>() == 24 && offset_of!(DiskLoad, t) == 16);
        assert!(size_of::<DiskKin>() == 64 && align_of::<DiskKin>() == 64);
        assert!(offset_of!(DiskKin, v) == 16 && offset_of!(DiskKin, w) == 32);
        assert!(offset_of!(DiskKin, p0) == 48);
    };

    /// Steps the eight single-disk grains `g..g + 8` (`states[..8]`),
    /// whose disks are `kin[..8]` with loads `loads[..8]`, as
    /// [`super::super::integrate_block`] does (`AFFINE`: with the cell's
    /// mean field, the velocity gradient `grad`); folds their squared
    /// displacements into `worst` in grain order and returns the lanes
    /// whose state became non-finite.
    ///
    /// With `CLUMPS` the eight grains are clumps instead, their contact
    /// resultants `sums` (force x, force y, torque; `kin` and `loads` are
    /// not read): each state is stepped, then its `cos θ` and `sin θ`
    /// formed anew where it spins (with [`f64::sin_cos`], one grain at a
    /// time, as the grain loop does), and written back whole; its disks
    /// are left to be placed.
    ///
    /// # Safety
    /// The CPU must have AVX-512F ([`crate::lanes::available`]).
    #[target_feature(enable = "avx512f")]
    #[allow(clippy::too_many_arguments)]
    pub(in crate::integrate) unsafe fn step<const AFFINE: bool, const CLUMPS: bool>(
        g: usize,
        states: &mut [GrainState],
        kin: &mut [DiskKin],
        loads: &[DiskLoad],
        sums: &[[Real; LANES]; 3],
        c: &GrainConsts,
        k: &StepConsts,
        grad: &Mat2,
        worst: &mut Real,
    ) -> u8 {
        let states = &mut states[..LANES];
        let (kin, loads) = if CLUMPS {
            (&mut kin[..0], &loads[..0])
        } else {
            (&mut kin[..LANES], &loads[..LANES])
        };
        let (mass, inv_mass, inv_inertia) = (
            &c.mass[g..g + LANES],
            &c.inv_mass[g..g + LANES],
            &c.inv_inertia[g..g + LANES],
        );
        // SAFETY: eight 64-byte states and (one-disk grains) kin lines,
        // eight 24-byte loads, eight of each constant (the slices above),
        // read as f64 (repr(C)); or the resultants' 24 f64.
        let (s, l, line, mass, inv_mass, inv_inertia) = unsafe {
            (
                transpose(rows(states.as_ptr() as *const f64)),
                if CLUMPS {
                    sums.map(|x| _mm512_loadu_pd(x.as_ptr()))
                } else {
                    load_columns(loads.as_ptr() as *const f64)
                },
                if CLUMPS {
                    [_mm512_setzero_pd(); LANES]
                } else {
                    transpose(rows(kin.as_ptr() as *const f64))
                },
                _mm512_loadu_pd(mass.as_ptr()),
                _mm512_loadu_pd(inv_mass.as_ptr()),
                _mm512_loadu_pd(inv_inertia.as_ptr()),
            )
        };
        let [mut px, mut py, mut vx, mut vy, mut theta, mut omega, mut cos, mut sin] = s;
        let [cx, cy, mut t] = l;
        let mut fx = add(cx, mul(mass, _mm512_set1_pd(k.gravity.x)));
        let mut fy = add(cy, mul(mass, _mm512_set1_pd(k.gravity.y)));
        if k.alpha != 0.0 {
            let alpha = _mm512_set1_pd(k.alpha);
            if k.damp_contacts_only {
                fx = damped_by(fx, cx, vx, alpha);
                fy = damped_by(fy, cy, vy, alpha);
            } else {
                fx = damped(fx, vx, alpha);
                fy = damped(fy, vy, alpha);
            }
            t = damped(t, omega, alpha);
        }
        let dt = _mm512_set1_pd(k.dt);
        let dt_inv_mass = mul(dt, inv_mass);
        vx = add(vx, mul(dt_inv_mass, fx));
        vy = add(vy, mul(dt_inv_mass, fy));
        // `dt * inv_inertia * t` is `(dt * inv_inertia) * t`.
        omega = add(omega, mul(mul(dt, inv_inertia), t));
        let (x0, y0) = (px, py);
        px = add(px, mul(dt, vx));
        py = add(py, mul(dt, vy));
        // The mean field `L·x` of a vector, as nalgebra takes `Mat2 * Vec2`
        // (column by column, no fused multiply-add).
        let field = |x: __m512d, y: __m512d| {
            let m = |a: f64| _mm512_set1_pd(a);
            (
                add(mul(m(grad[(0, 0)]), x), mul(m(grad[(0, 1)]), y)),
                add(mul(m(grad[(1, 0)]), x), mul(m(grad[(1, 1)]), y)),
            )
        };
        let (mut kvx, mut kvy, mut p0x, mut p0y) = (vx, vy, line[6], line[7]);
        if AFFINE {
            let (lx, ly) = field(x0, y0);
            px = add(px, mul(dt, lx));
            py = add(py, mul(dt, ly));
        }
        if AFFINE && !CLUMPS {
            // The disk carries the mean field at the grain's new centre;
            // its build position moves with the field.
            let (lx, ly) = field(px, py);
            (kvx, kvy) = (add(vx, lx), add(vy, ly));
            let (lx, ly) = field(p0x, p0y);
            (p0x, p0y) = (add(p0x, mul(dt, lx)), add(p0y, mul(dt, ly)));
        }
        theta = add(theta, mul(dt, omega));
        let sum = add(add(add(add(add(px, py), vx), vy), omega), theta);
        let bad = !_mm512_cmp_pd_mask::<_CMP_LT_OQ>(abs(sum), _mm512_set1_pd(Real::INFINITY));
        if CLUMPS {
            let spill = |x: __m512d| {
                let mut a = [0.0; LANES];
                _mm512_storeu_pd(a.as_mut_ptr(), x);
                a
            };
            let (th, om) = (spill(theta), spill(omega));
            let (mut cs, mut sn) = (spill(cos), spill(sin));
            for l in 0..LANES {
                if om[l] != 0.0 {
                    (sn[l], cs[l]) = th[l].sin_cos();
                }
            }
            (cos, sin) = (_mm512_loadu_pd(cs.as_ptr()), _mm512_loadu_pd(sn.as_ptr()));
            for (lane, row) in transpose([px, py, vx, vy, theta, omega, cos, sin])
                .into_iter()
                .enumerate()
            {
                // SAFETY: the eight states above.
                unsafe { _mm512_storeu_pd(states.as_mut_ptr().add(lane) as *mut f64, row) };
            }
            return bad;
        }
        let state_rows = transpose([px, py, vx, vy, theta, omega, cos, sin]);
        // The disk's centre, velocity and spin (and in a cell its build
        // position); its radius (field 5) is not written.
        let kin_rows = transpose([px, py, kvx, kvy, omega, omega, p0x, p0y]);
        let kin_fields = if AFFINE { 0xDF } else { 0x1F };
        for lane in 0..LANES {
            // SAFETY: the eight states and 64-byte aligned kin lines above.
            unsafe {
                _mm512_storeu_pd(states.as_mut_ptr().add(lane) as *mut f64, state_rows[lane]);
                _mm512_mask_store_pd(
                    kin.as_mut_ptr().add(lane) as *mut f64,
                    kin_fields,
                    kin_rows[lane],
                );
            }
        }
        let (dx, dy) = (sub(px, p0x), sub(py, p0y));
        let mut d2 = [0.0; LANES];
        _mm512_storeu_pd(d2.as_mut_ptr(), add(mul(dx, dx), mul(dy, dy)));
        for d in d2 {
            *worst = larger(*worst, d);
        }
        bad
    }

    /// Places the eight disks `kin[..8]` (offsets `offset[..8]`, owning
    /// grains `grain[..8]`, global indices) on their grains' stepped
    /// states (`states` starts at grain `first`) as
    /// [`super::super::place_disk`] does; returns `worst` with their
    /// squared displacements folded in (the largest, whatever the order).
    ///
    /// # Safety
    /// The CPU must have AVX-512F ([`crate::lanes::available`]).
    #[target_feature(enable = "avx512f")]
    #[allow(clippy::too_many_arguments)]
    pub(in crate::integrate) unsafe fn place<const AFFINE: bool>(
        first: usize,
        states: &[GrainState],
        grain: &[u32],
        kin: &mut [DiskKin],
        offset: &[Vec2],
        k: &StepConsts,
        grad: &Mat2,
        worst: Real,
    ) -> Real {
        let (grain, kin, offset) = (&grain[..LANES], &mut kin[..LANES], &offset[..LANES]);
        // The grains' states, a field per register (theta left out). The
        // disks of a run are in grain order, so eight of them mostly
        // belong to one clump or two: then each field is one value or two,
        // broadcast and blended, and the 8 × 8 transpose, which the lanes'
        // shuffles are mostly spent on, is left for eight disks of three
        // grains or more. (Written here, not in a function: one returning
        // eight registers is not inlined, and passes them through memory.)
        let state = |lane: usize| &states[grain[lane] as usize - first];
        // SAFETY: eight u32 (the slice is `grain[..8]`).
        let g = _mm512_cvtepu32_epi64(unsafe { _mm256_loadu_si256(grain.as_ptr() as *const _) });
        let lanes_of =
            |lane: usize| _mm512_cmpeq_epi64_mask(g, _mm512_set1_epi64(grain[lane] as i64));
        let of_b = lanes_of(LANES - 1);
        let [px, py, vx, vy, _, omega, cos, sin] = if (lanes_of(0) | of_b) == 0xFF {
            let (a, b) = (state(0), state(LANES - 1));
            let field =
                |x: Real, y: Real| _mm512_mask_blend_pd(of_b, _mm512_set1_pd(x), _mm512_set1_pd(y));
            let zero = _mm512_setzero_pd();
            [
                field(a.pos.x, b.pos.x),
                field(a.pos.y, b.pos.y),
                field(a.vel.x, b.vel.x),
                field(a.vel.y, b.vel.y),
                zero,
                field(a.omega, b.omega),
                field(a.cos, b.cos),
                field(a.sin, b.sin),
            ]
        } else {
            // SAFETY: eight 64-byte states, read as f64 (repr(C)).
            transpose(std::array::from_fn(|lane| unsafe {
                _mm512_loadu_pd(state(lane) as *const GrainState as *const f64)
            }))
        };
        // SAFETY: eight 64-byte kin lines and sixteen f64 of offsets (the
        // slices above), read as f64 (repr(C)).
        let (line, o) = unsafe {
            let o = offset.as_ptr() as *const f64;
            (
                transpose(rows(kin.as_ptr() as *const f64)),
                [_mm512_loadu_pd(o), _mm512_loadu_pd(o.add(8))],
            )
        };
        let (ox, oy) = permute2(
            o[0],
            o[1],
            [0, 2, 4, 6, 8, 10, 12, 14],
            [1, 3, 5, 7, 9, 11, 13, 15],
        );
        // `rotate`, then `spin_velocity`'s `(−ω·a_y, ω·a_x)`.
        let ax = sub(mul(cos, ox), mul(sin, oy));
        let ay = add(mul(sin, ox), mul(cos, oy));
        let (qx, qy) = (add(px, ax), add(py, ay));
        let (mut kvx, mut kvy) = (add(vx, mul(neg(omega), ay)), add(vy, mul(omega, ax)));
        let (mut p0x, mut p0y) = (line[6], line[7]);
        if AFFINE {
            let m = |a: f64| _mm512_set1_pd(a);
            let field = |x: __m512d, y: __m512d| {
                (
                    add(mul(m(grad[(0, 0)]), x), mul(m(grad[(0, 1)]), y)),
                    add(mul(m(grad[(1, 0)]), x), mul(m(grad[(1, 1)]), y)),
                )
            };
            let (lx, ly) = field(px, py);
            (kvx, kvy) = (add(kvx, lx), add(kvy, ly));
            let dt = m(k.dt);
            let (lx, ly) = field(p0x, p0y);
            (p0x, p0y) = (add(p0x, mul(dt, lx)), add(p0y, mul(dt, ly)));
        }
        let kin_rows = transpose([qx, qy, kvx, kvy, omega, omega, p0x, p0y]);
        let kin_fields = if AFFINE { 0xDF } else { 0x1F };
        for (lane, row) in kin_rows.into_iter().enumerate() {
            // SAFETY: the eight 64-byte aligned kin lines above.
            unsafe {
                _mm512_mask_store_pd(kin.as_mut_ptr().add(lane) as *mut f64, kin_fields, row);
            }
        }
        let (dx, dy) = (sub(qx, p0x), sub(qy, p0y));
        let mut d2 = [0.0; LANES];
        _mm512_storeu_pd(d2.as_mut_ptr(), add(mul(dx, dx), mul(dy, dy)));
        d2.into_iter().fold(worst, larger)
    }

    /// The force, then the torque, of eight 24-byte loads at `p`.
    ///
    /// # Safety
    /// `p` must point at 24 readable f64.
    #[target_feature(enable = "avx512f")]
    #[inline]
    unsafe fn load_columns(p: *const f64) -> [__m512d; 3] {
        // SAFETY: the caller's 24 f64.
        let z = unsafe {
            [
                _mm512_loadu_pd(p),
                _mm512_loadu_pd(p.add(8)),
                _mm512_loadu_pd(p.add(16)),
            ]
        };
        // z: [x0 y0 t0 x1 y1 t1 x2 y2] [t2 x3 y3 t3 x4 y4 t4 x5] [y5 t5 x6 y6 t6 x7 y7 t7].
        let (x, y) = permute2(
            z[0],
            z[1],
            [0, 3, 6, 9, 12, 15, 0, 0],
            [1, 4, 7, 10, 13, 0, 0, 0],
        );
        let (t, _) = permute2(z[0], z[1], [2, 5, 8, 11, 14, 0, 0, 0], [0; 8]);
        let (x, _) = permute2(x, z[2], [0, 1, 2, 3, 4, 5, 10, 13], [0; 8]);
        let (y, t) = (
            permute2(y, z[2], [0, 1, 2, 3, 4, 8, 11, 14], [0; 8]).0,
            permute2(t, z[2], [0, 1, 2, 3, 4, 9, 12, 15], [0; 8]).0,
        );
        [x, y, t]
    }

    /// [`sign0`] in lanes: 1, −1, or 0 (NaN too).
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn sign0_lanes(v: __m512d) -> __m512d {
        let zero = _mm512_setzero_pd();
        let pos = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(v, zero);
        let neg = _mm512_cmp_pd_mask::<_CMP_LT_OQ>(v, zero);
        let s = _mm512_mask_blend_pd(neg, zero, _mm512_set1_pd(-1.0));
        _mm512_mask_blend_pd(pos, s, _mm512_set1_pd(1.0))
    }

    /// [`damped`] in lanes: `f − (α·|f|)·sign0(v)`.
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn damped(f: __m512d, v: __m512d, alpha: __m512d) -> __m512d {
        sub(f, mul(mul(alpha, abs(f)), sign0_lanes(v)))
    }

    /// [`damped_by`] in lanes: `f − (α·min(|f|, |f_c|))·sign0(v)`, the
    /// `min` as Rust compiles it on x86 (`b` where `a` is NaN).
    #[target_feature(enable = "avx512f")]
    #[inline]
    fn damped_by(f: __m512d, fc: __m512d, v: __m512d, alpha: __m512d) -> __m512d {
        let (a, b) = (abs(f), abs(fc));
        let m = _mm512_min_pd(b, a);
        let m = _mm512_mask_blend_pd(_mm512_cmp_pd_mask::<_CMP_UNORD_Q>(a, a), m, b);
        sub(f, mul(mul(alpha, m), sign0_lanes(v)))
    }
}
