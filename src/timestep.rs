//! The critical time step (docs/physics.md §1, the paper's Eq. 2 as the paper corrects
//! it). Per clump: `tc = min(sqrt(m/K_t), sqrt(I/K_r))` with `K_t` the sum of
//! `k_n + k_s` over the grain's contacts (`k_wall` for a wall contact; one
//! `k_n` when it has none) and `K_r = Σ k_s·|r_c|² + k_n·(r_c × n)²` over
//! contacts at arm `r_c` from the centre of mass (a grain without contacts
//! gets `K_r = k_n·ρ²`, ρ its largest extent). `K_t` is never taken below
//! one `k_n`: a grain touching only a wall (`k_wall = 0.1·k_n`) may touch a
//! grain at the next step, long before the next refresh. Per disk (`disk`
//! mode, the paper's over-conservative bound): the paper's scaled disk mass
//! against the disk's own contact stiffness, again at least one `k_n`.
//! A viscous dashpot shortens either: the leapfrog's stable step of a
//! damped oscillator is `2(sqrt(1 + ζ²) − ζ)/ω` against `2/ω`, ζ the
//! mode's damping ratio. Each mode's ζ is measured on the grain's own
//! dashpots, `C_t = Σ c` against `K_t` and `C_r = Σ c·(r_c × n)²` against
//! `K_r` (`ζ = C/(2·sqrt(M·K))`, M the mass or the moment of inertia),
//! and never taken below the single contact's β
//! ([`crate::params::NormalDamping::step_scale`]): a clump whose contacts
//! sit far out from its centre has a rotational ζ well above β. Local
//! damping acts on a force the dashpot is part of, `α·|F|` against the
//! motion, so on a dashpot-dominated mode it adds `α` of the dashpot:
//! ζ is taken `(1 + α)` times over (docs/physics.md §1). Without a
//! dashpot every scale is exactly 1.

use crate::contact::Contacts;
use crate::math::{cross, Real};
use crate::model::{Disks, Grains, WallSide, Walls};
use crate::params::{leapfrog_scale, DtMode, NormalDamping, Params};

/// Scratch stiffness and dashpot sums, reused at each refresh.
#[derive(Debug, Clone, Default)]
pub struct TimeStepper {
    kt: Vec<Real>,
    kr: Vec<Real>,
    ct: Vec<Real>,
    cr: Vec<Real>,
}

/// The stable step's scale of a mode of inertia `m`, stiffness `k` and
/// dashpot `c` (amplified by local damping `alpha`), never below that of
/// the single contact's damping ratio `floor`.
fn damped_scale(m: Real, k: Real, c: Real, alpha: Real, floor: Real) -> Real {
    leapfrog_scale(((1.0 + alpha) * c / (2.0 * (m * k).sqrt())).max(floor))
}

impl TimeStepper {
    /// The smallest critical step over all free grains (or disks) and the
    /// grain that sets it. `Real::INFINITY` when every grain is kinematic.
    pub fn critical(
        &mut self,
        mode: DtMode,
        grains: &Grains,
        disks: &Disks,
        contacts: &Contacts,
        walls: Option<&Walls>,
        params: &Params,
    ) -> (Real, u32) {
        let per_disk = mode == DtMode::Disk;
        let alpha = params.local_damping;
        let n = if per_disk { disks.len() } else { grains.len() };
        self.kt.clear();
        self.kt.resize(n, 0.0);
        self.kr.clear();
        self.kr.resize(n, 0.0);
        let damped = params.damping != NormalDamping::None;
        if damped {
            self.ct.clear();
            self.ct.resize(n, 0.0);
            self.cr.clear();
            self.cr.resize(n, 0.0);
        }
        let kpair = params.kn + params.ks;
        let slot = |d: usize| if per_disk { d } else { disks.grain[d] as usize };
        for (p, f) in contacts.pairs.iter().zip(&contacts.forces) {
            if f.delta <= 0.0 {
                continue;
            }
            let (a, b) = (disks.kin[p.i as usize], disks.kin[p.j as usize]);
            let n_ = (b.p - a.p).normalize();
            let c = a.p + (a.r - 0.5 * f.delta) * n_;
            for d in [p.i as usize, p.j as usize] {
                let s = slot(d);
                self.kt[s] += kpair;
                if damped {
                    self.ct[s] += p.damp;
                }
                if !per_disk {
                    let rc = c - grains.state[s].pos;
                    let arm2 = cross(rc, n_).powi(2);
                    self.kr[s] += params.ks * rc.norm_squared() + params.kn * arm2;
                    if damped {
                        self.cr[s] += p.damp * arm2;
                    }
                }
            }
        }
        if walls.is_some() {
            for (w, f) in contacts.walls.iter().zip(&contacts.wall_forces) {
                if f.1 <= 0.0 {
                    continue;
                }
                let d = w.disk as usize;
                let s = slot(d);
                self.kt[s] += params.k_wall;
                if damped {
                    self.ct[s] += w.damp;
                }
                if !per_disk {
                    let n_in = WallSide::from_index(w.wall as usize).inward();
                    let c = disks.kin[d].p - disks.kin[d].r * n_in;
                    let rc = c - grains.state[s].pos;
                    let arm2 = cross(rc, n_in).powi(2);
                    self.kr[s] += params.k_wall * arm2;
                    if damped {
                        self.cr[s] += w.damp * arm2;
                    }
                }
            }
        }
        let mut best = (Real::INFINITY, 0u32);
        if per_disk {
            for d in 0..n {
                if grains.kinematic[disks.grain[d] as usize] {
                    continue;
                }
                let k = if self.kt[d] > 0.0 {
                    self.kt[d]
                } else {
                    params.kn
                };
                let m = disks.paper_mass[d];
                let mut tc = (m / k).sqrt();
                if damped {
                    let floor = params.damping.fraction(m, params.kn);
                    tc *= damped_scale(m, k, self.ct[d], alpha, floor);
                }
                if tc < best.0 {
                    best = (tc, disks.grain[d]);
                }
            }
            return best;
        }
        for g in 0..n {
            if grains.kinematic[g] {
                continue;
            }
            let (kt, kr) = if self.kt[g] > 0.0 {
                (self.kt[g].max(params.kn), self.kr[g])
            } else {
                let reach = grains
                    .disks(g)
                    .map(|d| disks.offset[d].norm() + disks.kin[d].r)
                    .fold(0.0, Real::max);
                (params.kn, params.kn * reach * reach)
            };
            let (m, i) = (grains.mass[g], grains.inertia[g]);
            let mut tc = (m / kt).sqrt();
            let mut tr = if kr > 0.0 {
                (i / kr).sqrt()
            } else {
                Real::INFINITY
            };
            if damped {
                let floor = params.damping.fraction(m, params.kn);
                tc *= damped_scale(m, kt, self.ct[g], alpha, floor);
                if kr > 0.0 {
                    tr *= damped_scale(i, kr, self.cr[g], alpha, floor);
                }
            }
            let tc = tc.min(tr);
            if tc < best.0 {
                best = (tc, g as u32);
            }
        }
        best
    }
}
