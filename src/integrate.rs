//! Integration: each grain gathers the forces of its member disks' contacts
//! in a fixed order, adds gravity and local non-viscous damping, and takes a
//! leapfrog (central-difference) step; then every disk is placed from its
//! grain. Only this module knows that grains are clumps.

use crate::contact::{DiskLoad, STRESS_CHUNK};
use crate::math::{cross, rotate, sign0, spin_velocity, Mat2, Real, Vec2};
use crate::model::{DiskKin, GrainState};

mod lanes;

/// Read-only grain data the integrator needs.
#[derive(Clone, Copy)]
pub struct GrainConsts<'a> {
    /// Mass (kg).
    pub mass: &'a [Real],
    /// 1/mass (0 for kinematic grains, which therefore keep their velocity).
    pub inv_mass: &'a [Real],
    /// 1/inertia (0 for kinematic grains).
    pub inv_inertia: &'a [Real],
    /// Member disk ranges.
    pub disk_start: &'a [u32],
    /// Owning grain of each disk (global indices).
    pub grain: &'a [u32],
}

/// The per-step constants of the integrator.
#[derive(Clone, Copy)]
pub struct StepConsts {
    /// Time step (s).
    pub dt: Real,
    /// Gravity (m/s²).
    pub gravity: Vec2,
    /// Local damping `alpha`.
    pub alpha: Real,
    /// Local damping never exceeds the contact forces (a grain in flight is
    /// not braked); else it scales with the unbalanced force, gravity
    /// included.
    pub damp_contacts_only: bool,
    /// In a periodic cell, its velocity gradient `L`: each grain's centre
    /// also moves with the mean field, `x ← x + dt·L·x`, and so does each
    /// disk's build position (then `p − p0` is the non-affine motion). A
    /// grain's state keeps the fluctuation `v − L·x`; its disks carry the
    /// whole velocity, the mean field `L·x` of the grain's centre included,
    /// which is what a rigid clump moving with it has. Each clump's arm moment `Σ arm ⊗ F` (the part of its stress
    /// the disk-centre branches miss) is summed per chunk of grains.
    pub affine: Option<Mat2>,
}

/// The resultant force and torque (about the centre of mass) of the contact
/// loads on grain `g`, whose state is `s` (`loads` starts at global disk
/// `d_base`). Gravity is not included.
#[inline(always)]
pub fn contact_resultant(
    g: usize,
    s: &GrainState,
    disk_start: &[u32],
    offset: &[Vec2],
    loads: &[DiskLoad],
    d_base: usize,
) -> (Vec2, Real) {
    let (d0, d1) = (disk_start[g] as usize, disk_start[g + 1] as usize);
    if d1 - d0 == 1 {
        let l = loads[d0 - d_base];
        return (l.f, l.t);
    }
    let mut f = Vec2::zeros();
    let mut t = 0.0;
    for d in d0..d1 {
        let l = loads[d - d_base];
        f += l.f;
        t += l.t + cross(rotate(s.cos, s.sin, offset[d]), l.f);
    }
    (f, t)
}

/// Local non-viscous damping of one degree of freedom: `F − α·|F|·sign(v)`.
#[inline(always)]
fn damped(f: Real, v: Real, alpha: Real) -> Real {
    f - alpha * f.abs() * sign0(v)
}

/// Local damping that never exceeds the contact force `fc` of the
/// unbalanced force `f`: `F − α·min(|F|, |F_c|)·sign(v)`. A grain in flight
/// (no contact force) falls freely; one at rest (no unbalanced force) is
/// not pushed about, as with [`damped`].
#[inline(always)]
fn damped_by(f: Real, fc: Real, v: Real, alpha: Real) -> Real {
    f - alpha * f.abs().min(fc.abs()) * sign0(v)
}

/// Integrates the grains `first..first+states.len()` from their disks'
/// loads, then places their disks (`kin` and `loads` start at global disk
/// `d_base`, the range's first; `offset` is indexed by global disk). Returns the
/// first grain whose state became non-finite (or `u32::MAX`) and the largest
/// squared disk displacement since the last neighbour build. In a periodic
/// cell, `arm_moment` (from the chunk of grain `first`) receives each
/// clump's `Σ arm ⊗ F` (`[xx, xy, yx, yy]`).
#[allow(clippy::too_many_arguments)]
pub fn integrate_grains(
    first: usize,
    states: &mut [GrainState],
    kin: &mut [DiskKin],
    c: GrainConsts,
    offset: &[Vec2],
    loads: &[DiskLoad],
    d_base: usize,
    k: StepConsts,
    arm_moment: &mut [[Real; 4]],
) -> (u32, Real) {
    let in_lanes = crate::lanes::available();
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above.
        return unsafe {
            integrate_avx2(
                first, states, kin, c, offset, loads, d_base, k, arm_moment, in_lanes,
            )
        };
    }
    integrate_any(
        first, states, kin, c, offset, loads, d_base, k, arm_moment, in_lanes,
    )
}

/// [`integrate_grains`] compiled with AVX2: the same operations in the
/// same order, so the same bits (no fused multiply-adds).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
fn integrate_avx2(
    first: usize,
    states: &mut [GrainState],
    kin: &mut [DiskKin],
    c: GrainConsts,
    offset: &[Vec2],
    loads: &[DiskLoad],
    d_base: usize,
    k: StepConsts,
    arm_moment: &mut [[Real; 4]],
    in_lanes: bool,
) -> (u32, Real) {
    integrate_any(
        first, states, kin, c, offset, loads, d_base, k, arm_moment, in_lanes,
    )
}

/// [`integrate_grains`] for any CPU (inlined into the AVX2 variant);
/// `in_lanes`: runs of eight single-disk grains in AVX-512 lanes.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn integrate_any(
    first: usize,
    states: &mut [GrainState],
    kin: &mut [DiskKin],
    c: GrainConsts,
    offset: &[Vec2],
    loads: &[DiskLoad],
    d_base: usize,
    k: StepConsts,
    arm_moment: &mut [[Real; 4]],
    in_lanes: bool,
) -> (u32, Real) {
    match k.affine {
        None => integrate_block::<false>(
            first,
            states,
            kin,
            c,
            offset,
            loads,
            d_base,
            k,
            Mat2::zeros(),
            arm_moment,
            in_lanes,
        ),
        Some(l) => integrate_block::<true>(
            first, states, kin, c, offset, loads, d_base, k, l, arm_moment, in_lanes,
        ),
    }
}

/// [`integrate_grains`], with the mean field `l` when `AFFINE`; runs of
/// eight single-disk grains in lanes when `in_lanes` (the CPU has
/// AVX-512F).
#[allow(clippy::too_many_arguments)]
#[cfg_attr(not(target_arch = "x86_64"), allow(unused_variables))]
#[inline(always)]
fn integrate_block<const AFFINE: bool>(
    first: usize,
    states: &mut [GrainState],
    kin: &mut [DiskKin],
    c: GrainConsts,
    offset: &[Vec2],
    loads: &[DiskLoad],
    d_base: usize,
    k: StepConsts,
    l: Mat2,
    arm_moment: &mut [[Real; 4]],
    in_lanes: bool,
) -> (u32, Real) {
    let mut bad = u32::MAX;
    let mut worst: Real = 0.0;
    arm_moment.fill([0.0; 4]);
    let c0 = first / STRESS_CHUNK;
    // In lanes, the disks of a run of clumps are placed eight at a time,
    // `PLACE_BEHIND` disks behind the last clump stepped:
    // `pending..placed_to` are stepped clumps' disks not yet placed
    // (global indices).
    let (mut pending, mut placed_to) = (0, 0);
    let mut o = 0;
    while o < states.len() {
        // The stepped clumps' disks, all but the last few, in lanes.
        worst = place_behind::<AFFINE>(
            first,
            states,
            kin,
            &c,
            offset,
            d_base,
            &k,
            &l,
            &mut pending,
            placed_to,
            worst,
        );
        let g = first + o;
        let (d0, d1) = (c.disk_start[g] as usize, c.disk_start[g + 1] as usize);
        if pending < placed_to && d1 - d0 == 1 {
            let run = pending..placed_to;
            worst = place_run::<AFFINE>(first, states, kin, &c, offset, d_base, &k, &l, run, worst);
            pending = placed_to;
        }
        #[cfg(target_arch = "x86_64")]
        if in_lanes
            && o + lanes::LANES <= states.len()
            && c.disk_start[g + lanes::LANES] - c.disk_start[g] == lanes::LANES as u32
        {
            let d = c.disk_start[g] as usize - d_base;
            // SAFETY: the CPU has AVX-512F (`crate::lanes::available`).
            let b = unsafe {
                lanes::step::<AFFINE, false>(
                    g,
                    &mut states[o..],
                    &mut kin[d..],
                    &loads[d..],
                    &[[0.0; lanes::LANES]; 3],
                    &c,
                    &k,
                    &l,
                    &mut worst,
                )
            };
            if b != 0 && bad == u32::MAX {
                bad = (g + b.trailing_zeros() as usize) as u32;
            }
            o += lanes::LANES;
            continue;
        }
        // Eight clumps: their resultants summed one by one, their states
        // stepped in lanes, their disks placed behind as below.
        #[cfg(target_arch = "x86_64")]
        if in_lanes
            && o + lanes::LANES <= states.len()
            && (g..g + lanes::LANES).all(|h| c.disk_start[h + 1] - c.disk_start[h] > 1)
        {
            let mut sums = [[0.0; lanes::LANES]; 3];
            for (lane, s) in states[o..o + lanes::LANES].iter().enumerate() {
                let h = g + lane;
                if AFFINE {
                    let m = &mut arm_moment[h / STRESS_CHUNK - c0];
                    add_arm_moment(m, s, c.disk_start, h, offset, loads, d_base);
                }
                let (f, t) = contact_resultant(h, s, c.disk_start, offset, loads, d_base);
                (sums[0][lane], sums[1][lane], sums[2][lane]) = (f.x, f.y, t);
            }
            // SAFETY: the CPU has AVX-512F (`crate::lanes::available`).
            let b = unsafe {
                lanes::step::<AFFINE, true>(
                    g,
                    &mut states[o..],
                    &mut kin[..0],
                    &loads[..0],
                    &sums,
                    &c,
                    &k,
                    &l,
                    &mut worst,
                )
            };
            if b != 0 && bad == u32::MAX {
                bad = (g + b.trailing_zeros() as usize) as u32;
            }
            if pending == placed_to {
                pending = d0;
            }
            placed_to = c.disk_start[g + lanes::LANES] as usize;
            o += lanes::LANES;
            continue;
        }
        let s = &mut states[o];
        o += 1;
        if AFFINE && d1 - d0 > 1 {
            let m = &mut arm_moment[g / STRESS_CHUNK - c0];
            add_arm_moment(m, s, c.disk_start, g, offset, loads, d_base);
        }
        let (mut f, mut t) = contact_resultant(g, s, c.disk_start, offset, loads, d_base);
        let contact = f;
        f += c.mass[g] * k.gravity;
        if k.alpha != 0.0 {
            f = if k.damp_contacts_only {
                Vec2::new(
                    damped_by(f.x, contact.x, s.vel.x, k.alpha),
                    damped_by(f.y, contact.y, s.vel.y, k.alpha),
                )
            } else {
                Vec2::new(damped(f.x, s.vel.x, k.alpha), damped(f.y, s.vel.y, k.alpha))
            };
            t = damped(t, s.omega, k.alpha);
        }
        s.vel += (k.dt * c.inv_mass[g]) * f;
        s.omega += k.dt * c.inv_inertia[g] * t;
        let x0 = s.pos;
        s.pos += k.dt * s.vel;
        if AFFINE {
            s.pos += k.dt * (l * x0);
        }
        s.theta += k.dt * s.omega;
        if d1 - d0 == 1 {
            let kd = &mut kin[d0 - d_base];
            kd.p = s.pos;
            kd.v = s.vel;
            kd.w = s.omega;
            if AFFINE {
                kd.v += l * s.pos;
                kd.p0 += k.dt * (l * kd.p0);
            }
            worst = larger(worst, (kd.p - kd.p0).norm_squared());
        } else {
            if s.omega != 0.0 {
                (s.sin, s.cos) = s.theta.sin_cos();
            }
            if in_lanes {
                if pending == placed_to {
                    pending = d0;
                }
                placed_to = d1;
            } else {
                for d in d0..d1 {
                    worst = larger(
                        worst,
                        place_disk::<AFFINE>(&mut kin[d - d_base], s, offset[d], &k, &l),
                    );
                }
            }
        }
        if !(s.pos.x + s.pos.y + s.vel.x + s.vel.y + s.omega + s.theta).is_finite()
            && bad == u32::MAX
        {
            bad = g as u32;
        }
    }
    let run = pending..placed_to;
    worst = place_run::<AFFINE>(first, states, kin, &c, offset, d_base, &k, &l, run, worst);
    (bad, worst)
}

/// Adds clump `g`'s arm moment `Σ arm ⊗ F` (its disks' arms from its
/// state `s`, its loads from global disk `d_base`) to `m`
/// (`[xx, xy, yx, yy]`).
#[inline(always)]
fn add_arm_moment(
    m: &mut [Real; 4],
    s: &GrainState,
    disk_start: &[u32],
    g: usize,
    offset: &[Vec2],
    loads: &[DiskLoad],
    d_base: usize,
) {
    for d in disk_start[g] as usize..disk_start[g + 1] as usize {
        let (a, f) = (rotate(s.cos, s.sin, offset[d]), loads[d - d_base].f);
        m[0] += a.x * f.x;
        m[1] += a.x * f.y;
        m[2] += a.y * f.x;
        m[3] += a.y * f.y;
    }
}

/// Places the stepped clumps' disks `pending..placed_to` (global indices)
/// in lanes, eight at a time, all but the last [`PLACE_BEHIND`] and a
/// few; moves `pending` past them and returns `worst` with their squared
/// displacements folded in. Only the lanes move `placed_to`.
#[allow(clippy::too_many_arguments)]
#[cfg_attr(not(target_arch = "x86_64"), allow(unused_variables))]
#[inline(always)]
fn place_behind<const AFFINE: bool>(
    first: usize,
    states: &[GrainState],
    kin: &mut [DiskKin],
    c: &GrainConsts,
    offset: &[Vec2],
    d_base: usize,
    k: &StepConsts,
    l: &Mat2,
    pending: &mut usize,
    placed_to: usize,
    mut worst: Real,
) -> Real {
    #[cfg(target_arch = "x86_64")]
    while placed_to - *pending >= lanes::LANES + PLACE_BEHIND {
        let d = *pending - d_base;
        // SAFETY: only the lanes, run where the CPU has AVX-512F, move
        // `placed_to`.
        worst = unsafe {
            lanes::place::<AFFINE>(
                first,
                states,
                &c.grain[*pending..],
                &mut kin[d..],
                &offset[*pending..],
                k,
                l,
                worst,
            )
        };
        *pending += lanes::LANES;
    }
    worst
}

/// How many disks behind the last clump stepped its run's disks are
/// placed in lanes. The lanes read each grain's state as one 64-byte load;
/// just after the grain's step its state is still in narrower stores on
/// their way to the cache, which such a load must wait out (no store
/// forwarding from several stores): placed right behind the step, the
/// lanes gain nothing over the disk-by-disk placement
/// (`VARIANTS="head place_right_behind integrator_scalar" benches/lanes.sh
/// 15 4000 presets/packings/settled_clump_2000.csv`, docs/performance.md).
const PLACE_BEHIND: usize = 24;

/// Places the disks `run` (global indices) on their stepped grains, one by
/// one; returns `worst` with their squared displacements folded in.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn place_run<const AFFINE: bool>(
    first: usize,
    states: &[GrainState],
    kin: &mut [DiskKin],
    c: &GrainConsts,
    offset: &[Vec2],
    d_base: usize,
    k: &StepConsts,
    l: &Mat2,
    run: std::ops::Range<usize>,
    mut worst: Real,
) -> Real {
    for d in run {
        let s = &states[c.grain[d] as usize - first];
        worst = larger(
            worst,
            place_disk::<AFFINE>(&mut kin[d - d_base], s, offset[d], k, l),
        );
    }
    worst
}

/// Puts a clump's disk at its place on its stepped grain `s` (in a cell
/// with the mean field `l`, which its velocity carries and its build
/// position moves with); returns its squared displacement since the
/// neighbour build.
#[inline(always)]
fn place_disk<const AFFINE: bool>(
    kd: &mut DiskKin,
    s: &GrainState,
    off: Vec2,
    k: &StepConsts,
    l: &Mat2,
) -> Real {
    place(kd, s, off);
    if AFFINE {
        kd.v += l * s.pos;
        kd.p0 += k.dt * (l * kd.p0);
    }
    (kd.p - kd.p0).norm_squared()
}

/// The larger of `a` and `b`, `a` when `b` is NaN (a non-finite grain is
/// reported on its own). One instruction, where `f64::max`'s NaN rules make
/// a chain of four on the loop's critical path.
#[inline(always)]
fn larger(a: Real, b: Real) -> Real {
    if b > a {
        b
    } else {
        a
    }
}

/// Puts a disk at its place on its grain.
#[inline(always)]
pub fn place(kd: &mut DiskKin, s: &GrainState, off: Vec2) {
    let arm = rotate(s.cos, s.sin, off);
    kd.p = s.pos + arm;
    kd.v = s.vel + spin_velocity(s.omega, arm);
    kd.w = s.omega;
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;

    /// One step of `states` and `kin` from grain 0 by [`integrate_any`]
    /// (by [`integrate_avx2`] when `avx2`: the CPU must have AVX2), in
    /// lanes when `in_lanes`: the bits of what it returns and writes and of
    /// the arm moments.
    #[allow(clippy::too_many_arguments)]
    fn step_bits(
        avx2: bool,
        in_lanes: bool,
        states: &mut [GrainState],
        kin: &mut [DiskKin],
        c: GrainConsts,
        offset: &[Vec2],
        loads: &[DiskLoad],
        k: StepConsts,
    ) -> Vec<u64> {
        let mut arm = [[0.0; 4]; 1];
        let (bad, worst) = if avx2 {
            // SAFETY: the caller's CPU has AVX2.
            unsafe { integrate_avx2(0, states, kin, c, offset, loads, 0, k, &mut arm, in_lanes) }
        } else {
            integrate_any(0, states, kin, c, offset, loads, 0, k, &mut arm, in_lanes)
        };
        let mut bits = bits_of(bad, worst, states, kin);
        bits.extend(arm[0].map(Real::to_bits));
        bits
    }

    /// The bits of what the integrator returns and writes.
    fn bits_of(bad: u32, worst: Real, states: &[GrainState], kin: &[DiskKin]) -> Vec<u64> {
        let mut bits = vec![bad as u64, worst.to_bits()];
        for s in states {
            bits.extend(
                [
                    s.pos.x, s.pos.y, s.vel.x, s.vel.y, s.theta, s.omega, s.cos, s.sin,
                ]
                .map(Real::to_bits),
            );
        }
        for d in kin {
            bits.extend([d.p.x, d.p.y, d.v.x, d.v.y, d.w, d.r, d.p0.x, d.p0.y].map(Real::to_bits));
        }
        bits
    }

    /// Runs of eight single-disk grains in lanes, runs of eight clumps
    /// stepped in lanes, and clumps' disks placed eight at a time, give the
    /// bits of the grain-by-grain loop: states, disks, the displacement and
    /// the first non-finite grain, on 9 disks, a run of 17 clumps of 2–16
    /// disks (two runs of eight stepped in lanes, one of them with a clump
    /// that does not spin, the last clump not; nine groups of their disks
    /// placed in lanes, of one grain, two or three, the rest not), 10 disks
    /// (a run in lanes, two not), a clump of 9, a disk and eight clumps
    /// stepped in lanes that end the block,
    /// with and without local damping of either kind and a cell's mean
    /// field, one grain held (no inverse mass) and one, a disk or a clump
    /// placed in lanes, gone non-finite.
    #[test]
    fn the_lanes_give_the_bits_of_the_grain_loop() {
        if !crate::lanes::available() {
            eprintln!("no AVX-512F on this CPU: the lanes are not used, nothing to compare");
            return;
        }
        // Disks 0–8; a run of 17 clumps (grains 9–25), disks 9–104, whose
        // first 72 disks are placed in lanes (`PLACE_BEHIND` disks behind
        // their grains' step: nine groups, the first and fourth of one
        // grain's disks, the third, seventh and eighth of two grains') and
        // the rest one by one; disks (grains 26–35); a clump of 9, one by
        // one; a disk; eight clumps.
        let mut disk_start: Vec<u32> = (0..=9).collect();
        for size in [12, 3, 2, 16, 4, 5, 3, 6, 9, 4, 5, 2, 7, 5, 4, 3, 6] {
            disk_start.push(disk_start.last().unwrap() + size);
        }
        let end = *disk_start.last().unwrap();
        disk_start.extend(end + 1..=end + 10);
        let end = *disk_start.last().unwrap();
        disk_start.extend([end + 9, end + 10]);
        // Eight clumps that end the block, stepped in lanes (grains 38–45).
        for size in [2, 3, 2, 4, 2, 3, 5, 2] {
            disk_start.push(disk_start.last().unwrap() + size);
        }
        let n = disk_start.len() - 1;
        let disks = *disk_start.last().unwrap() as usize;
        let grain: Vec<u32> = (0..n)
            .flat_map(|g| vec![g as u32; (disk_start[g + 1] - disk_start[g]) as usize])
            .collect();
        let offset: Vec<Vec2> = (0..disks)
            .map(|d| {
                let d = d as Real;
                Vec2::new(0.3 * (0.9 * d).sin(), 0.25 * (1.7 * d).cos())
            })
            .collect();
        let loads: Vec<DiskLoad> = (0..disks)
            .map(|d| DiskLoad {
                f: Vec2::new(0.3 - 0.07 * d as Real, 0.05 * d as Real - 0.2),
                t: 0.01 * (d as Real - 7.5),
            })
            .collect();
        let mass: Vec<Real> = (0..n).map(|g| 1.0 + 0.1 * g as Real).collect();
        let mut inv_mass: Vec<Real> = mass.iter().map(|m| 1.0 / m).collect();
        inv_mass[3] = 0.0;
        let mut inv_inertia: Vec<Real> = (0..n).map(|g| 3.0 - 0.1 * g as Real).collect();
        // A clump stepped in lanes that does not turn keeps its `cos θ` and
        // `sin θ` as they are (set below, not those of `θ`).
        inv_inertia[13] = 0.0;
        let consts = GrainConsts {
            mass: &mass,
            inv_mass: &inv_mass,
            inv_inertia: &inv_inertia,
            disk_start: &disk_start,
            grain: &grain,
        };
        let state = |g: usize| {
            let theta = 0.3 * g as Real;
            GrainState {
                pos: Vec2::new(g as Real, 0.5 * g as Real),
                // At rest on even grains, so the step's increments show
                // bit for bit.
                vel: Vec2::new(
                    (g % 2) as Real * (0.1 - 0.02 * g as Real),
                    (g % 2) as Real * (0.3 * (g % 3) as Real - 0.3),
                ),
                theta,
                omega: 0.7 - 0.1 * g as Real,
                cos: theta.cos(),
                sin: theta.sin(),
            }
        };
        let field = Mat2::new(0.13, 0.021, -0.037, -0.11);
        for affine in [None, Some(field)] {
            for broken in [None, Some(28), Some(11)] {
                for alpha in [0.0, 0.7] {
                    for damp_contacts_only in [false, true] {
                        let k = StepConsts {
                            dt: 1.37e-3,
                            gravity: Vec2::new(0.0, -9.81),
                            alpha,
                            damp_contacts_only,
                            affine,
                        };
                        let run = |in_lanes: bool| {
                            let mut states: Vec<GrainState> = (0..n).map(state).collect();
                            if let Some(g) = broken {
                                states[g].vel.x = Real::INFINITY;
                            }
                            (states[13].omega, states[13].cos, states[13].sin) = (0.0, 0.6, 0.8);
                            let mut kin: Vec<DiskKin> = (0..disks)
                                .map(|d| DiskKin {
                                    p: Vec2::zeros(),
                                    v: Vec2::zeros(),
                                    w: 0.0,
                                    r: 0.1,
                                    // The largest displacements on lanes.
                                    p0: match d {
                                        5 => Vec2::new(-50.0, 3.0),
                                        15 => Vec2::new(40.0, -60.0),
                                        _ => Vec2::new(0.01 * d as Real, -0.02),
                                    },
                                })
                                .collect();
                            let (s, d) = (&mut states, &mut kin);
                            step_bits(false, in_lanes, s, d, consts, &offset, &loads, k)
                        };
                        let lanes = run(true);
                        assert_eq!(lanes[0], broken.map_or(u32::MAX as u64, |g| g as u64));
                        assert_eq!(
                            lanes,
                            run(false),
                            "affine {affine:?}, broken {broken:?}, alpha {alpha}, \
                             contacts only {damp_contacts_only}"
                        );
                    }
                }
            }
        }
    }

    /// The integrator compiled with AVX2 (what runs on a CPU that has
    /// it) and for any CPU give the same bits: states, disks, the
    /// displacement and the arm moments, on a disk and two clumps, with
    /// and without local damping and a cell's mean field. On a machine
    /// with AVX2 this is the only place the plain build runs, so a change
    /// that made the two differ (an intrinsic, a fused multiply-add in one
    /// of them) shows here and not only on another CPU.
    #[test]
    fn the_avx2_build_gives_the_bits_of_the_plain_one() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: one build only, nothing to compare");
            return;
        }
        let disk_start = [0u32, 1, 4, 6];
        let grain = [0u32, 1, 1, 1, 2, 2];
        let offset: Vec<Vec2> = [
            (0.0, 0.0),
            (0.3, 0.1),
            (-0.2, 0.25),
            (-0.1, -0.35),
            (0.2, 0.0),
            (-0.2, 0.0),
        ]
        .iter()
        .map(|&(x, y)| Vec2::new(x, y))
        .collect();
        let loads: Vec<DiskLoad> = (0..6)
            .map(|d| DiskLoad {
                f: Vec2::new(0.3 - 0.1 * d as Real, 0.05 * d as Real - 0.2),
                t: 0.01 * (d as Real - 2.5),
            })
            .collect();
        let (mass, inv_mass, inv_inertia) =
            ([1.0, 2.5, 1.7], [1.0, 0.4, 1.0 / 1.7], [3.0, 1.1, 1.9]);
        let consts = GrainConsts {
            mass: &mass,
            inv_mass: &inv_mass,
            inv_inertia: &inv_inertia,
            disk_start: &disk_start,
            grain: &grain,
        };
        let state = |g: usize| {
            let theta = 0.3 * g as Real;
            GrainState {
                pos: Vec2::new(g as Real, 0.5 * g as Real),
                vel: Vec2::new(0.1 - 0.2 * g as Real, 0.3),
                theta,
                omega: 0.7 - 0.4 * g as Real,
                cos: theta.cos(),
                sin: theta.sin(),
            }
        };
        for affine in [None, Some(Mat2::new(0.1, 0.02, -0.03, -0.1))] {
            for alpha in [0.0, 0.7] {
                for damp_contacts_only in [false, true] {
                    let k = StepConsts {
                        dt: 1e-3,
                        gravity: Vec2::new(0.0, -9.81),
                        alpha,
                        damp_contacts_only,
                        affine,
                    };
                    let run = |avx2: bool| {
                        let mut states: Vec<GrainState> = (0..3).map(state).collect();
                        let mut kin = vec![
                            DiskKin {
                                p: Vec2::zeros(),
                                v: Vec2::zeros(),
                                w: 0.0,
                                r: 0.1,
                                p0: Vec2::new(0.01, -0.02),
                            };
                            6
                        ];
                        // The CPU has AVX2, checked above.
                        step_bits(
                            avx2,
                            false,
                            &mut states,
                            &mut kin,
                            consts,
                            &offset,
                            &loads,
                            k,
                        )
                    };
                    assert_eq!(
                        run(true),
                        run(false),
                        "affine {affine:?}, alpha {alpha}, contacts only {damp_contacts_only}"
                    );
                }
            }
        }
    }
}
