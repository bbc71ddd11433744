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
//!    drives, move the walls (or: the periodic cell's stress from this
//!    step's contacts and its deformation by this step's velocity
//!    gradient, set from its drive between stages 2 and 3); refresh the
//!    automatic time step when due;
//! 5. `measure` — the periodic energy-balance check for instability.
//!
//! Stages 2 and 3 are the only parallel ones; they run on a [`Team`] whose
//! helpers spin between stages instead of falling asleep.

use crate::contact::{law, law::LawParams, CellFrame, Contacts, Pair, WallCandidate};
use crate::control::drive_walls;
use crate::error::{InputError, SimError};
use crate::geometry::{find_wall_candidates, BroadPhase};
use crate::integrate::{contact_resultant, integrate_grains, place, GrainConsts, StepConsts};
use crate::math::{rotate, Mat2, Real, Vec2};
use crate::model::{
    clump, Cell, DiskKin, DiskShape, Disks, GrainState, Grains, WallDrive, WallSide, Walls,
};
use crate::params::{Params, TimeStep};
use crate::scene::{GrainSpec, Scene};
use crate::team::{take_front, Team, MAX_BLOCKS};
use crate::timestep::TimeStepper;
use std::time::{Duration, Instant};

mod blocks;
mod build;
mod cell;
mod checkpoint;
mod checkpoint_check;
mod guard;
mod views;

use blocks::{finish_blocks, BlockCtx};
pub use checkpoint::Checkpoint;
pub use views::{ContactView, StageTimers};

use guard::EnergyGuard;

/// A running DEM simulation.
#[derive(Debug)]
pub struct Simulation {
    params: Params,
    grains: Grains,
    disks: Disks,
    walls: Option<Walls>,
    /// The periodic cell, when the scene is one (never with walls).
    cell: Option<Cell>,
    /// The cell matrix at the last neighbour build.
    cell_build_h: Mat2,
    /// Per chunk of grains, the clumps' arm moments of this step.
    cell_arm_moment: Vec<[Real; 4]>,
    /// The least width the cell may have: twice the largest grain's
    /// diameter and the skin (m).
    cell_min_width: Real,
    /// The longest reach of a candidate pair, `2·r_max + skin` (m; 0
    /// without a cell).
    cell_reach: Real,
    contacts: Contacts,
    broad: BroadPhase,
    fresh_pairs: Vec<Pair>,
    fresh_images: Vec<[i8; 2]>,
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
        self.update_neighbors()?;
        let t1 = Instant::now();
        let deep = self.compute_contacts();
        if let Some(cell) = &mut self.cell {
            // This step's velocity gradient: the drive a stage set, on the
            // stress of the last step.
            cell.set_rate(self.dt);
        }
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

    fn update_neighbors(&mut self) -> Result<(), SimError> {
        let disp = self.max_disp2.sqrt();
        let wall_disp = match &self.walls {
            Some(w) => (0..4)
                .map(|k| (w.pos[k] - self.wall_build_pos[k]).abs())
                .fold(0.0, Real::max),
            None => 0.0,
        };
        // A cell's affine strain since the build changes a branch of length
        // up to the largest reach by at most ‖A − I‖ times that reach.
        let cell_disp = self.cell_displacement();
        self.rebuilt = 2.0 * disp + cell_disp >= self.skin || disp + wall_disp >= self.skin;
        if self.rebuilt {
            self.rebuild()?;
        }
        Ok(())
    }

    /// Rebuilds the candidate lists now, keeping contact history. In a
    /// periodic cell the grains are first brought back into the cell.
    fn rebuild(&mut self) -> Result<(), SimError> {
        if self.cell.is_some() {
            self.wrap_grains()?;
        }
        let damping = self.params.damping;
        let (kn, k_wall) = (self.params.kn, self.params.k_wall);
        let inv_mass = &self.grains.inv_mass;
        let grain_of = &self.disks.grain;
        let grain_radius = &self.disks.grain_radius;
        let damp = |i: usize, j: usize| {
            let s = inv_mass[grain_of[i] as usize] + inv_mass[grain_of[j] as usize];
            if s > 0.0 {
                damping.coefficient(1.0 / s, kn)
            } else {
                0.0
            }
        };
        let limit = |i: usize, j: usize| grain_radius[i].max(grain_radius[j]);
        match &self.cell {
            None => self.broad.find_pairs(
                &self.disks.kin,
                grain_of,
                self.skin,
                damp,
                limit,
                &mut self.fresh_pairs,
            ),
            Some(cell) => {
                let found = self.broad.find_periodic_pairs(
                    &self.disks.kin,
                    grain_of,
                    self.skin,
                    cell,
                    damp,
                    limit,
                    &mut self.fresh_pairs,
                    &mut self.fresh_images,
                );
                if found.is_err() {
                    let (wx, wy) = cell.widths();
                    return Err(SimError::CellTooNarrow {
                        step: self.step,
                        width: wx.min(wy),
                        needed: self.cell_min_width,
                    });
                }
                self.cell_build_h = cell.h;
            }
        }
        let n = self.disks.len();
        self.contacts.merge_pairs(&mut self.fresh_pairs, n);
        self.contacts.set_images(&mut self.fresh_images);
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
        Ok(())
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
        let frame = self.cell.as_ref().map(|c| CellFrame { h: c.h, l: c.l });
        self.contacts
            .evaluate(&self.disks.kin, &law, self.team.as_ref(), frame.as_ref())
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
        if self.cell.is_some() {
            self.drive_cell()?;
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
                affine: self.cell.as_ref().map(|c| c.l),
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
            &mut self.cell_arm_moment,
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
    /// The periodic cell, if the scene is one.
    pub fn cell(&self) -> Option<&Cell> {
        self.cell.as_ref()
    }
    /// The mutable cell (to change its drive between steps).
    pub fn cell_mut(&mut self) -> Option<&mut Cell> {
        self.cell.as_mut()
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

    /// Changes the friction coefficient of every contact from the next
    /// step (friction-controlled compaction); shear springs above the new
    /// Coulomb limit slip back to it.
    pub fn set_friction(&mut self, mu: Real) {
        debug_assert!(mu.is_finite() && mu >= 0.0);
        self.params.mu = mu;
    }

    /// Switches gravity (between steps).
    pub fn set_gravity(&mut self, g: Vec2) {
        self.params.gravity = g;
        self.reset_energy_baseline();
    }
}
