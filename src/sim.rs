//! `Simulation` owns the state of one scene and advances it. One step runs
//! these stages, always in this order, each timed under its own name:
//!
//! 1. `update_neighbors` — rebuild the Verlet list when any disk (or wall)
//!    has moved far enough to break the skin guarantee;
//! 2. `compute_contacts` — the contact law on every candidate pair, summed
//!    into per-disk loads (parallel over blocks of grains);
//! 3. `integrate` — per block: finish the loads of disks shared with earlier
//!    blocks, add the wall contacts, take a leapfrog step of each grain and
//!    place its disks (parallel over the same blocks);
//! 4. `apply_controllers` — sum the wall forces, set wall speeds from their
//!    drives, move the walls; refresh the automatic time step when due;
//! 5. `measure` — the periodic energy-balance check for instability.
//!
//! Stages 2 and 3 are the only parallel ones; they run on a [`Team`] whose
//! helpers spin between stages instead of falling asleep.

use crate::contact::{law, law::LawParams, Contacts, Pair, WallCandidate};
use crate::control::drive_walls;
use crate::error::{InputError, SimError};
use crate::geometry::{find_wall_candidates, BroadPhase};
use crate::integrate::{contact_resultant, integrate_grains, place, GrainConsts, StepConsts};
use crate::math::{rotate, Real, Vec2};
use crate::model::{
    clump, DiskKin, DiskShape, Disks, GrainState, Grains, WallDrive, WallSide, Walls,
};
use crate::params::{Params, TimeStep};
use crate::scene::{GrainSpec, Scene};
use crate::team::{take_front, Team, MAX_BLOCKS};
use crate::timestep::TimeStepper;
use std::time::{Duration, Instant};

/// Smallest number of grains worth a parallel block of its own.
const MIN_BLOCK_GRAINS: usize = 2048;

/// Wall-clock time spent in each stage of the step since the start.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimers {
    /// Neighbour-list rebuilds.
    pub update_neighbors: Duration,
    /// Contact forces and time-step refresh.
    pub compute_contacts: Duration,
    /// Wall drives.
    pub apply_controllers: Duration,
    /// Force gathering, leapfrog and disk placement.
    pub integrate: Duration,
    /// Energy checks.
    pub measure: Duration,
}

/// One grain–grain contact point, for measurements and drawing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactView {
    /// First disk.
    pub disk_a: u32,
    /// Second disk.
    pub disk_b: u32,
    /// Grain of the first disk.
    pub grain_a: u32,
    /// Grain of the second disk.
    pub grain_b: u32,
    /// Contact point (m).
    pub point: Vec2,
    /// Unit normal from `a` to `b` at the current positions (for drawing).
    pub normal: Vec2,
    /// Force on `a` (N) as evaluated this step; `b` gets the opposite.
    pub force_on_a: Vec2,
    /// Normal force, compression positive (N), as evaluated.
    pub normal_force: Real,
    /// Shear force on `a` along the tangent `t = (−n_y, n_x)` (N).
    pub shear_force: Real,
    /// Overlap (m).
    pub overlap: Real,
}

/// Energy bookkeeping for the instability check.
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
struct EnergyGuard {
    /// Kinetic + elastic energy and gravitational potential at the baseline.
    baseline: Option<(Real, Real)>,
    /// Work done on the grains by walls and kinematic grains since then (J).
    work: Real,
    /// Absolute allowance for round-off (J).
    floor: Real,
}

/// A running DEM simulation.
#[derive(Debug)]
pub struct Simulation {
    params: Params,
    grains: Grains,
    disks: Disks,
    walls: Option<Walls>,
    contacts: Contacts,
    broad: BroadPhase,
    fresh_pairs: Vec<Pair>,
    fresh_walls: Vec<WallCandidate>,
    wall_build_pos: [Real; 4],
    skin: Real,
    max_disp2: Real,
    step: u64,
    time: Real,
    dt: Real,
    dt_limiter: u32,
    stepper: TimeStepper,
    guard: EnergyGuard,
    kinematic_list: Vec<u32>,
    team: Option<Team>,
    timers: StageTimers,
    rebuilds: u64,
    /// Whether this step rebuilt the neighbour list.
    rebuilt: bool,
}

impl Simulation {
    /// Builds a simulation from a scene, checking every input.
    pub fn new(scene: Scene) -> Result<Simulation, InputError> {
        let Scene {
            params,
            grains: specs,
            walls,
        } = scene;
        params.validate()?;
        if specs.is_empty() {
            return Err(InputError::Scene("the scene has no grains".into()));
        }
        let mut grains = Grains::default();
        let mut disks = Disks::default();
        grains.disk_start.push(0);
        for (g, spec) in specs.iter().enumerate() {
            spec.validate(g)?;
            let union_area = clump::union_moments(&spec.disks).area;
            let area = spec.true_area.unwrap_or(union_area);
            let mp = clump::mass_properties(
                &spec.disks,
                params.mass_model,
                params.density,
                params.thickness,
                Some(area),
            );
            let (sin, cos) = spec.theta.sin_cos();
            let pos = spec.pos + rotate(cos, sin, mp.centroid);
            let state = GrainState {
                pos,
                vel: spec.vel,
                theta: spec.theta,
                omega: spec.omega,
                cos,
                sin,
            };
            let fixed = CheckpointGrain {
                disks: spec
                    .disks
                    .iter()
                    .map(|d| DiskShape {
                        offset: d.offset - mp.centroid,
                        radius: d.radius,
                    })
                    .collect(),
                mass: mp.mass,
                inertia: mp.inertia,
                area,
                kinematic: spec.kinematic,
                paper_mass: clump::paper_disk_masses(
                    &spec.disks,
                    params.density,
                    params.thickness,
                    area,
                )
                .collect(),
            };
            push_grain(&mut grains, &mut disks, &fixed, state);
        }
        if let Some(w) = &walls {
            Walls::new(w.pos)?;
            for side in WallSide::ALL {
                validate_drive(side, w.drive[side as usize])?;
            }
        }
        let mean_d = 2.0 * disks.kin.iter().map(|k| k.r).sum::<Real>() / disks.len() as Real;
        let r_min = disks
            .kin
            .iter()
            .map(|k| k.r)
            .fold(Real::INFINITY, Real::min);
        let kinematic_list = (0..grains.len() as u32)
            .filter(|&g| grains.kinematic[g as usize])
            .collect();
        let n_disks = disks.len();
        let mut sim = Simulation {
            params,
            grains,
            disks,
            walls,
            contacts: Contacts::default(),
            broad: BroadPhase::default(),
            fresh_pairs: Vec::new(),
            fresh_walls: Vec::new(),
            wall_build_pos: [0.0; 4],
            skin: params.skin_factor * mean_d,
            max_disp2: 0.0,
            step: 0,
            time: 0.0,
            dt: 0.0,
            dt_limiter: 0,
            stepper: TimeStepper::default(),
            guard: EnergyGuard {
                floor: 1e-12 * params.kn * r_min * r_min,
                ..Default::default()
            },
            kinematic_list,
            team: None,
            timers: StageTimers::default(),
            rebuilds: 0,
            rebuilt: false,
        };
        for d in 0..n_disks {
            let g = sim.disks.grain[d] as usize;
            place(
                &mut sim.disks.kin[d],
                &sim.grains.state[g],
                sim.disks.offset[d],
            );
        }
        sim.contacts.loads.resize(n_disks, Default::default());
        sim.rebuild();
        sim.team = team(sim.contacts.blocks())?;
        sim.dt = match params.dt {
            TimeStep::Fixed(dt) => dt,
            TimeStep::Auto { factor, .. } => factor * sim.critical_step().0,
        };
        Ok(sim)
    }

    /// Advances one time step.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.run(1)
    }

    /// Advances `n` steps, stopping at the first error.
    pub fn run(&mut self, n: u64) -> Result<(), SimError> {
        for _ in 0..n {
            self.advance()?;
        }
        Ok(())
    }

    /// One step: the stages in order.
    fn advance(&mut self) -> Result<(), SimError> {
        let t0 = Instant::now();
        self.update_neighbors();
        let t1 = Instant::now();
        let deep = self.compute_contacts();
        let t2 = Instant::now();
        self.integrate(deep)?;
        let t3 = Instant::now();
        self.apply_controllers()?;
        self.update_time_step();
        let t4 = Instant::now();
        self.measure()?;
        let t5 = Instant::now();
        self.timers.update_neighbors += t1 - t0;
        self.timers.compute_contacts += t2 - t1;
        self.timers.integrate += t3 - t2;
        self.timers.apply_controllers += t4 - t3;
        self.timers.measure += t5 - t4;
        self.step += 1;
        self.time += self.dt;
        Ok(())
    }

    fn update_neighbors(&mut self) {
        let disp = self.max_disp2.sqrt();
        let wall_disp = match &self.walls {
            Some(w) => (0..4)
                .map(|k| (w.pos[k] - self.wall_build_pos[k]).abs())
                .fold(0.0, Real::max),
            None => 0.0,
        };
        self.rebuilt = 2.0 * disp >= self.skin || disp + wall_disp >= self.skin;
        if self.rebuilt {
            self.rebuild();
        }
    }

    /// Rebuilds the candidate lists now, keeping contact history.
    fn rebuild(&mut self) {
        let damping = self.params.damping;
        let (kn, k_wall) = (self.params.kn, self.params.k_wall);
        let inv_mass = &self.grains.inv_mass;
        let grain_of = &self.disks.grain;
        let grain_radius = &self.disks.grain_radius;
        self.broad.find_pairs(
            &self.disks.kin,
            grain_of,
            self.skin,
            |i, j| {
                let s = inv_mass[grain_of[i] as usize] + inv_mass[grain_of[j] as usize];
                if s > 0.0 {
                    damping.coefficient(1.0 / s, kn)
                } else {
                    0.0
                }
            },
            |i, j| grain_radius[i].max(grain_radius[j]),
            &mut self.fresh_pairs,
        );
        let n = self.disks.len();
        self.contacts.merge_pairs(&mut self.fresh_pairs, n);
        self.fresh_walls.clear();
        if let Some(w) = &self.walls {
            let mass = &self.grains.mass;
            let kinematic = &self.grains.kinematic;
            find_wall_candidates(
                &self.disks.kin,
                w,
                self.skin,
                |d| {
                    let g = grain_of[d] as usize;
                    if kinematic[g] {
                        0.0
                    } else {
                        damping.coefficient(mass[g], k_wall)
                    }
                },
                &mut self.fresh_walls,
            );
            self.wall_build_pos = w.pos;
        }
        self.contacts.set_walls(&mut self.fresh_walls, n);
        self.set_blocks();
        for k in self.disks.kin.iter_mut() {
            k.p0 = k.p;
        }
        self.max_disp2 = 0.0;
        self.rebuilds += 1;
    }

    /// Cuts the grains into one parallel block per thread, each of at least
    /// `MIN_BLOCK_GRAINS` grains (one block when single-threaded).
    fn set_blocks(&mut self) {
        let blocks = (self.grains.len() / MIN_BLOCK_GRAINS)
            .min(self.params.threads)
            .clamp(1, MAX_BLOCKS);
        self.contacts.set_blocks(blocks, &self.grains.disk_start);
    }

    /// Returns whether some pair overlaps by more than its limit (the larger
    /// equivalent grain radius).
    fn compute_contacts(&mut self) -> bool {
        let law = LawParams {
            kn: self.params.kn,
            ks: self.params.ks,
            mu: self.params.mu,
            dt: self.dt,
        };
        self.contacts
            .evaluate(&self.disks.kin, &law, self.team.as_ref())
    }

    /// Refreshes the automatic time step, from this step's contacts, for the
    /// next step.
    fn update_time_step(&mut self) {
        if let TimeStep::Auto { factor, .. } = self.params.dt {
            if self.step.is_multiple_of(self.params.dt_refresh as u64) || self.rebuilt {
                let (tc, g) = self.critical_step();
                self.dt = factor * tc;
                self.dt_limiter = g;
            }
        }
    }

    /// The critical time step of the current contacts, by the configured
    /// mode, and the grain that sets it.
    pub fn critical_step(&mut self) -> (Real, u32) {
        let mode = match self.params.dt {
            TimeStep::Auto { mode, .. } => mode,
            TimeStep::Fixed(_) => Default::default(),
        };
        let (tc, g) = self.stepper.critical(
            mode,
            &self.grains,
            &self.disks,
            &self.contacts,
            self.walls.as_ref(),
            &self.params,
        );
        if tc.is_finite() {
            (tc, g)
        } else {
            // Every grain is kinematic: any step is stable; use the lightest.
            let m = self
                .grains
                .mass
                .iter()
                .cloned()
                .fold(Real::INFINITY, Real::min);
            ((m / self.params.kn).sqrt(), 0)
        }
    }

    fn apply_controllers(&mut self) -> Result<(), SimError> {
        if let Some(walls) = &mut self.walls {
            walls.force = [0.0; 4];
            walls.elastic = [0.0; 4];
            walls.contacts = [0; 4];
            for (c, (f, delta)) in self.contacts.walls.iter().zip(&self.contacts.wall_forces) {
                if *delta > 0.0 {
                    let w = c.wall as usize;
                    walls.force[w] += f.dot(&WallSide::from_index(w).inward());
                    walls.elastic[w] += self.params.k_wall * delta;
                    walls.contacts[w] += 1;
                }
            }
            self.guard.work += drive_walls(
                walls,
                self.params.k_wall,
                self.params.thickness,
                self.dt,
                self.step,
            )?;
        }
        Ok(())
    }

    /// Phase 2 of the step, per block: boundary loads, wall contacts,
    /// leapfrog and disk placement. `deep` says whether compute_contacts
    /// found an overlap deeper than a grain radius.
    fn integrate(&mut self, deep: bool) -> Result<(), SimError> {
        let (mut loads, mut wall_forces) = self.contacts.take_outputs();
        let ctx = BlockCtx {
            contacts: &self.contacts,
            walls: self.walls.as_ref(),
            radius: &self.disks.radius,
            grain_radius: &self.disks.grain_radius,
            offset: &self.disks.offset,
            consts: GrainConsts {
                mass: &self.grains.mass,
                inv_mass: &self.grains.inv_mass,
                inv_inertia: &self.grains.inv_inertia,
                disk_start: &self.grains.disk_start,
            },
            step: StepConsts {
                dt: self.dt,
                gravity: self.params.gravity,
                alpha: self.params.local_damping,
            },
            k_wall: self.params.k_wall,
        };
        let out = finish_blocks(
            &ctx,
            self.team.as_ref(),
            &mut self.grains.state,
            &mut self.disks.kin,
            &mut loads,
            &mut wall_forces,
        );
        self.contacts.put_outputs(loads, wall_forces);
        if deep || out.deep_wall {
            return Err(self.deep_overlap_error());
        }
        for &g in &self.kinematic_list {
            let (f, t) = self.contact_resultant(g as usize);
            let s = &self.grains.state[g as usize];
            self.guard.work -= (f.dot(&s.vel) + t * s.omega) * self.dt;
        }
        if out.bad != u32::MAX {
            return Err(self.non_finite_error(out.bad));
        }
        self.max_disp2 = out.max_disp2;
        Ok(())
    }

    fn measure(&mut self) -> Result<(), SimError> {
        if !self.step.is_multiple_of(self.params.energy_check as u64) {
            return Ok(());
        }
        let energy = self.kinetic_energy() + self.elastic_energy();
        let pe_g = self.gravity_potential();
        match self.guard.baseline {
            None => {
                self.guard.baseline = Some((energy, pe_g));
                self.guard.work = 0.0;
            }
            Some((e0, pe0)) => {
                let budget = e0 + self.guard.work + (pe0 - pe_g);
                if energy > 2.0 * budget.max(0.0) + self.guard.floor {
                    let (grain, grain_kinetic) = (0..self.grains.len())
                        .map(|g| (g as u32, self.grains.kinetic_energy(g)))
                        .fold(
                            (0, Real::NEG_INFINITY),
                            |a, b| if b.1 > a.1 { b } else { a },
                        );
                    return Err(SimError::RunawayEnergy {
                        step: self.step,
                        grain,
                        grain_kinetic,
                        energy,
                        budget,
                    });
                }
            }
        }
        Ok(())
    }

    /// Forgets the energy baseline, e.g. after grains were removed or the
    /// scene was changed by hand; the next check takes a new one.
    pub fn reset_energy_baseline(&mut self) {
        self.guard.baseline = None;
        self.guard.work = 0.0;
    }

    fn non_finite_error(&self, g: u32) -> SimError {
        let s = &self.grains.state[g as usize];
        let (quantity, value) = if !(s.vel.x.is_finite() && s.vel.y.is_finite()) {
            (
                "velocity",
                if s.vel.x.is_finite() {
                    s.vel.y
                } else {
                    s.vel.x
                },
            )
        } else if !s.omega.is_finite() {
            ("spin", s.omega)
        } else if !(s.pos.x.is_finite() && s.pos.y.is_finite()) {
            (
                "position",
                if s.pos.x.is_finite() {
                    s.pos.y
                } else {
                    s.pos.x
                },
            )
        } else {
            ("orientation", s.theta)
        };
        SimError::NonFinite {
            step: self.step,
            grain: g,
            quantity,
            value,
        }
    }

    fn deep_overlap_error(&self) -> SimError {
        let mut worst: (Real, SimError) = (
            0.0,
            SimError::NonFinite {
                step: self.step,
                grain: 0,
                quantity: "overlap",
                value: Real::NAN,
            },
        );
        for (p, f) in self.contacts.pairs.iter().zip(&self.contacts.forces) {
            let r = p.limit;
            if f.delta / r > worst.0 || f.delta.is_nan() {
                worst = (
                    f.delta / r,
                    SimError::DeepOverlap {
                        step: self.step,
                        grain: self.disks.grain[p.i as usize],
                        other: format!("grain {}", self.disks.grain[p.j as usize]),
                        overlap: f.delta,
                        radius: r,
                    },
                );
            }
        }
        for (c, f) in self.contacts.walls.iter().zip(&self.contacts.wall_forces) {
            let r = self.disks.grain_radius[c.disk as usize];
            if f.1 / r > worst.0 {
                worst = (
                    f.1 / r,
                    SimError::DeepOverlap {
                        step: self.step,
                        grain: self.disks.grain[c.disk as usize],
                        other: format!("the {} wall", WallSide::from_index(c.wall as usize).name()),
                        overlap: f.1,
                        radius: r,
                    },
                );
            }
        }
        worst.1
    }

    // ---- measurements the engine itself needs -------------------------

    /// Translational + rotational kinetic energy of the free grains (J).
    pub fn kinetic_energy(&self) -> Real {
        (0..self.grains.len())
            .filter(|&g| !self.grains.kinematic[g])
            .map(|g| self.grains.kinetic_energy(g))
            .sum()
    }

    /// Elastic energy stored in the contact springs and wall contacts (J).
    pub fn elastic_energy(&self) -> Real {
        let p = &self.params;
        let mut e = 0.0;
        for (pair, f) in self.contacts.pairs.iter().zip(&self.contacts.forces) {
            if f.delta > 0.0 {
                e += 0.5 * p.kn * f.delta * f.delta;
                if p.ks > 0.0 {
                    e += 0.5 * pair.hist * pair.hist / p.ks;
                }
            }
        }
        for f in &self.contacts.wall_forces {
            e += 0.5 * p.k_wall * f.1 * f.1;
        }
        e
    }

    /// Gravitational potential energy `−Σ m·g·x` of the free grains (J).
    pub fn gravity_potential(&self) -> Real {
        let g = self.params.gravity;
        if g == Vec2::zeros() {
            return 0.0;
        }
        (0..self.grains.len())
            .filter(|&k| !self.grains.kinematic[k])
            .map(|k| -self.grains.mass[k] * g.dot(&self.grains.state[k].pos))
            .sum()
    }

    // ---- access --------------------------------------------------------

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }
    /// The grains.
    pub fn grains(&self) -> &Grains {
        &self.grains
    }
    /// Mutable grain state (for stages that set velocities by hand).
    pub fn grain_states_mut(&mut self) -> &mut [GrainState] {
        &mut self.grains.state
    }
    /// The disks.
    pub fn disks(&self) -> &Disks {
        &self.disks
    }
    /// The walls, if the scene has them.
    pub fn walls(&self) -> Option<&Walls> {
        self.walls.as_ref()
    }
    /// Mutable walls (to change their drives between steps).
    pub fn walls_mut(&mut self) -> Option<&mut Walls> {
        self.walls.as_mut()
    }
    /// Contact storage of the current step.
    pub fn contacts(&self) -> &Contacts {
        &self.contacts
    }
    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }
    /// Simulated time (s).
    pub fn time(&self) -> Real {
        self.time
    }
    /// Current time step (s).
    pub fn dt(&self) -> Real {
        self.dt
    }
    /// The grain that set the last automatic time step.
    pub fn dt_limiter(&self) -> u32 {
        self.dt_limiter
    }
    /// Time per stage so far.
    pub fn timers(&self) -> StageTimers {
        self.timers
    }
    /// Neighbour-list builds so far (including the first).
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }
    /// Verlet skin (m).
    pub fn skin(&self) -> Real {
        self.skin
    }

    /// The grain–grain contacts in touch (overlap > 0) this step.
    pub fn pair_contacts(&self) -> impl Iterator<Item = ContactView> + '_ {
        let kin = &self.disks.kin;
        self.contacts
            .pairs
            .iter()
            .zip(&self.contacts.forces)
            .filter(|(_, f)| f.delta > 0.0)
            .map(move |(p, f)| {
                let (a, b) = (kin[p.i as usize], kin[p.j as usize]);
                let normal = (b.p - a.p).normalize();
                ContactView {
                    disk_a: p.i,
                    disk_b: p.j,
                    grain_a: self.disks.grain[p.i as usize],
                    grain_b: self.disks.grain[p.j as usize],
                    point: a.p + (a.r - 0.5 * f.delta) * normal,
                    normal,
                    force_on_a: f.f,
                    normal_force: f.normal_force(p.hist, normal),
                    shear_force: p.hist,
                    overlap: f.delta,
                }
            })
    }

    /// The member disks of grain `k` in its frame.
    fn disk_shapes(&self, k: usize) -> Vec<DiskShape> {
        self.grains
            .disks(k)
            .map(|i| DiskShape {
                offset: self.disks.offset[i],
                radius: self.disks.radius[i],
            })
            .collect()
    }

    /// A checkpoint of the whole state.
    pub fn checkpoint(&self) -> Checkpoint {
        let g = &self.grains;
        let d = &self.disks;
        let specs = (0..g.len())
            .map(|k| CheckpointGrain {
                disks: self.disk_shapes(k),
                mass: g.mass[k],
                inertia: g.inertia[k],
                area: g.area[k],
                kinematic: g.kinematic[k],
                paper_mass: g.disks(k).map(|i| d.paper_mass[i]).collect(),
            })
            .collect();
        Checkpoint {
            params: self.params,
            specs,
            states: g.state.clone(),
            build_pos: d.kin.iter().map(|k| k.p0).collect(),
            walls: self.walls.clone(),
            wall_build_pos: self.wall_build_pos,
            pairs: self.contacts.pairs.clone(),
            wall_candidates: self.contacts.walls.clone(),
            skin: self.skin,
            max_disp2: self.max_disp2,
            step: self.step,
            time: self.time,
            dt: self.dt,
            dt_limiter: self.dt_limiter,
            guard: self.guard,
            rebuilds: self.rebuilds,
        }
    }

    /// Continues from a checkpoint.
    pub fn restore(c: Checkpoint) -> Result<Simulation, InputError> {
        c.params.validate()?;
        let mut grains = Grains::default();
        let mut disks = Disks::default();
        grains.disk_start.push(0);
        for (k, spec) in c.specs.iter().enumerate() {
            let s = c
                .states
                .get(k)
                .ok_or_else(|| InputError::Scene("checkpoint: grain states missing".into()))?;
            push_grain(&mut grains, &mut disks, spec, *s);
        }
        if c.build_pos.len() != disks.len() {
            return Err(InputError::Scene("checkpoint: disk count mismatch".into()));
        }
        for d in 0..disks.len() {
            let g = disks.grain[d] as usize;
            place(&mut disks.kin[d], &grains.state[g], disks.offset[d]);
            disks.kin[d].p0 = c.build_pos[d];
        }
        let kinematic_list = (0..grains.len() as u32)
            .filter(|&g| grains.kinematic[g as usize])
            .collect();
        let n = disks.len();
        let mut sim = Simulation {
            params: c.params,
            grains,
            disks,
            walls: c.walls,
            contacts: Contacts::default(),
            broad: BroadPhase::default(),
            fresh_pairs: c.pairs,
            fresh_walls: c.wall_candidates,
            wall_build_pos: c.wall_build_pos,
            skin: c.skin,
            max_disp2: c.max_disp2,
            step: c.step,
            time: c.time,
            dt: c.dt,
            dt_limiter: c.dt_limiter,
            stepper: TimeStepper::default(),
            guard: c.guard,
            kinematic_list,
            team: None,
            timers: StageTimers::default(),
            rebuilds: c.rebuilds,
            rebuilt: false,
        };
        sim.contacts.merge_pairs(&mut sim.fresh_pairs, n);
        sim.contacts.set_walls(&mut sim.fresh_walls, n);
        sim.contacts.loads.resize(n, Default::default());
        sim.set_blocks();
        sim.team = team(sim.contacts.blocks())?;
        Ok(sim)
    }

    /// The current configuration as a scene (poses and velocities kept,
    /// contact history dropped), e.g. to remove or resize grains.
    pub fn scene_now(&self) -> Scene {
        let g = &self.grains;
        let grains = (0..g.len())
            .map(|k| {
                let s = &g.state[k];
                GrainSpec {
                    disks: self.disk_shapes(k),
                    pos: s.pos,
                    theta: s.theta,
                    vel: s.vel,
                    omega: s.omega,
                    kinematic: g.kinematic[k],
                    true_area: Some(g.area[k]),
                }
            })
            .collect();
        Scene {
            params: self.params,
            grains,
            walls: self.walls.clone(),
        }
    }

    /// Changes the time-step rule (between steps); the new step applies at
    /// once.
    pub fn set_time_step(&mut self, ts: TimeStep) {
        self.params.dt = ts;
        match ts {
            TimeStep::Auto { factor, .. } => {
                let (tc, g) = self.critical_step();
                self.dt = factor * tc;
                self.dt_limiter = g;
            }
            TimeStep::Fixed(dt) => self.dt = dt,
        }
    }

    /// Switches gravity (between steps).
    pub fn set_gravity(&mut self, g: Vec2) {
        self.params.gravity = g;
        self.reset_energy_baseline();
    }

    /// The resultant contact force and torque on grain `g` in the last step
    /// (gravity not included; walls included).
    pub fn contact_resultant(&self, g: usize) -> (Vec2, Real) {
        contact_resultant(
            g,
            &self.grains.state[g],
            &self.grains.disk_start,
            &self.disks.offset,
            &self.contacts.loads,
            0,
        )
    }

    /// The resultant force on grain `g` in the last step: contacts and
    /// gravity (not on kinematic grains), before damping (N).
    pub fn unbalanced_force(&self, g: usize) -> Vec2 {
        let f = self.contact_resultant(g).0;
        if self.grains.kinematic[g] {
            f
        } else {
            f + self.grains.mass[g] * self.params.gravity
        }
    }

    /// Bytes of heap the simulation holds (state, contacts, scratch).
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        let g = &self.grains;
        let d = &self.disks;
        g.state.capacity() * size_of::<GrainState>()
            + (g.mass.capacity()
                + g.inv_mass.capacity()
                + g.inertia.capacity()
                + g.inv_inertia.capacity()
                + g.area.capacity())
                * 8
            + g.kinematic.capacity()
            + g.disk_start.capacity() * 4
            + d.kin.capacity() * size_of::<DiskKin>()
            + d.grain.capacity() * 4
            + d.offset.capacity() * 16
            + d.paper_mass.capacity() * 8
            + self.contacts.heap_bytes()
            + self.broad.heap_bytes()
            + self.fresh_pairs.capacity() * size_of::<Pair>()
            + self.fresh_walls.capacity() * size_of::<WallCandidate>()
    }
}

/// Appends a grain (state and fixed part, disk offsets about its centre of
/// mass) and its disks.
fn push_grain(grains: &mut Grains, disks: &mut Disks, g: &CheckpointGrain, state: GrainState) {
    let k = grains.len() as u32;
    grains.state.push(state);
    grains.mass.push(g.mass);
    grains.inertia.push(g.inertia);
    grains
        .inv_mass
        .push(if g.kinematic { 0.0 } else { 1.0 / g.mass });
    grains
        .inv_inertia
        .push(if g.kinematic { 0.0 } else { 1.0 / g.inertia });
    grains.area.push(g.area);
    grains.kinematic.push(g.kinematic);
    let r_grain = (g.area / std::f64::consts::PI).sqrt();
    for (d, m) in g.disks.iter().zip(&g.paper_mass) {
        disks.grain.push(k);
        disks.offset.push(d.offset);
        disks.paper_mass.push(*m);
        disks.radius.push(d.radius);
        disks.grain_radius.push(r_grain.max(d.radius));
        disks.kin.push(DiskKin {
            r: d.radius,
            ..Default::default()
        });
    }
    grains.disk_start.push(disks.len() as u32);
}

/// A team of one member per parallel block (none for one block: a scene
/// too small to split starts no thread). The block count is fixed for the
/// life of a simulation: it follows the grain count and `threads`.
fn team(blocks: usize) -> Result<Option<Team>, InputError> {
    if blocks <= 1 {
        return Ok(None);
    }
    Team::new(blocks)
        .map(Some)
        .map_err(|e| InputError::Scene(format!("cannot start {blocks} threads: {e}")))
}

/// What phase 2 reads.
struct BlockCtx<'a> {
    contacts: &'a Contacts,
    walls: Option<&'a Walls>,
    radius: &'a [Real],
    grain_radius: &'a [Real],
    offset: &'a [Vec2],
    consts: GrainConsts<'a>,
    step: StepConsts,
    k_wall: Real,
}

/// What phase 2 found.
#[derive(Clone, Copy)]
struct BlockOut {
    bad: u32,
    max_disp2: Real,
    deep_wall: bool,
}

impl BlockOut {
    fn join(self, o: BlockOut) -> BlockOut {
        BlockOut {
            bad: self.bad.min(o.bad),
            max_disp2: self.max_disp2.max(o.max_disp2),
            deep_wall: self.deep_wall || o.deep_wall,
        }
    }
}

/// Phase 2 over all blocks, on the team when there is one. Each block is
/// computed by the same code whatever the thread count.
fn finish_blocks(
    ctx: &BlockCtx,
    team: Option<&Team>,
    mut states: &mut [GrainState],
    mut kin: &mut [DiskKin],
    mut loads: &mut [crate::contact::DiskLoad],
    mut wall_forces: &mut [(Vec2, Real)],
) -> BlockOut {
    let parts = (0..ctx.contacts.blocks()).map(move |b| {
        let r = ctx.contacts.block(b);
        (
            take_front(&mut states, r.grains.len()),
            take_front(&mut kin, r.disks.len()),
            take_front(&mut loads, r.disks.len()),
            take_front(&mut wall_forces, r.walls.len()),
        )
    });
    crate::team::blocks(
        team,
        parts,
        |b, (s, k, l, w)| finish_block(ctx, b, s, k, l, w),
        BlockOut::join,
    )
    .expect("at least one block")
}

/// Phase 2 of one block (the slices start at the block's first grain, disk
/// and wall candidate).
fn finish_block(
    ctx: &BlockCtx,
    b: usize,
    states: &mut [GrainState],
    kin: &mut [DiskKin],
    loads: &mut [crate::contact::DiskLoad],
    wall_forces: &mut [(Vec2, Real)],
) -> BlockOut {
    let range = ctx.contacts.block(b);
    let d0 = range.disks.start;
    ctx.contacts.fix_boundary(b, loads, ctx.radius);
    let mut deep_wall = false;
    if let Some(walls) = ctx.walls {
        let cands = &ctx.contacts.walls[range.walls.clone()];
        for (c, out) in cands.iter().zip(wall_forces.iter_mut()) {
            let d = c.disk as usize;
            let k = &kin[d - d0];
            let w = c.wall as usize;
            let n_in = WallSide::from_index(w).inward();
            *out = law::disk_wall(
                k,
                walls.distance(w, k.p),
                n_in,
                walls.speed[w],
                ctx.k_wall,
                c.damp,
            );
            loads[d - d0].f += out.0;
            deep_wall |= out.1 > ctx.grain_radius[d];
        }
    }
    // The integrator indexes loads by global disk: hand it a view that
    // starts at the block's first disk.
    let (bad, max_disp2) = integrate_grains(
        range.grains.start,
        states,
        kin,
        ctx.consts,
        ctx.offset,
        loads,
        d0,
        ctx.step,
    );
    BlockOut {
        bad,
        max_disp2,
        deep_wall,
    }
}

/// Everything needed to continue a simulation exactly where it stopped:
/// restoring it and stepping gives the same bits as never stopping.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Checkpoint {
    params: Params,
    specs: Vec<CheckpointGrain>,
    states: Vec<GrainState>,
    build_pos: Vec<Vec2>,
    walls: Option<Walls>,
    wall_build_pos: [Real; 4],
    pairs: Vec<Pair>,
    wall_candidates: Vec<WallCandidate>,
    skin: Real,
    max_disp2: Real,
    step: u64,
    time: Real,
    dt: Real,
    dt_limiter: u32,
    guard: EnergyGuard,
    rebuilds: u64,
}

/// The fixed part of one grain in a checkpoint.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct CheckpointGrain {
    disks: Vec<DiskShape>,
    mass: Real,
    inertia: Real,
    area: Real,
    kinematic: bool,
    paper_mass: Vec<Real>,
}

fn validate_drive(side: WallSide, drive: WallDrive) -> Result<(), InputError> {
    let name = side.name();
    match drive {
        WallDrive::Fixed => Ok(()),
        WallDrive::Velocity(v) if v.is_finite() => Ok(()),
        WallDrive::Velocity(v) => Err(InputError::range(
            &format!("walls.{name}.velocity"),
            v,
            "must be finite (m/s)",
        )),
        WallDrive::Servo(s) => {
            if !(s.target.is_finite() && s.target > 0.0) {
                return Err(InputError::range(
                    &format!("walls.{name}.servo.target"),
                    s.target,
                    "must be finite and > 0 (Pa)",
                ));
            }
            if !(s.gain.is_finite() && s.gain > 0.0 && s.gain <= 1.0) {
                return Err(InputError::range(
                    &format!("walls.{name}.servo.gain"),
                    s.gain,
                    "must be in (0, 1]",
                ));
            }
            if !(s.max_speed.is_finite() && s.max_speed > 0.0) {
                return Err(InputError::range(
                    &format!("walls.{name}.servo.max_speed"),
                    s.max_speed,
                    "must be finite and > 0 (m/s)",
                ));
            }
            Ok(())
        }
    }
}
