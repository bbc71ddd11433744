//! `Simulation` owns the state of one scene and advances it. One step runs
//! these phases, always in this order, each timed under its own name:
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
//!    gradient, set from its drive between phases 2 and 3); refresh the
//!    automatic time step when due;
//! 5. `measure` — the periodic energy-balance check for instability.
//!
//! Phases 2 and 3 are the only parallel ones; they run on a [`Team`] whose
//! helpers spin between phases instead of falling asleep.

use crate::contact::{law, law::LawParams, CellFrame, Contacts, Pair, WallCandidate};
use crate::control::{drive_walls, Drive};
use crate::error::{InputError, SimError};
use crate::geometry::{find_wall_candidates, BroadPhase};
use crate::integrate::{contact_resultant, integrate_grains, place, GrainConsts, StepConsts};
use crate::math::{rotate, Mat2, Real, Vec2};
use crate::model::{
    clump, Boundary, Cell, DiskKin, DiskShape, Disks, GrainState, Grains, WallDrive, WallSide,
    Walls,
};
use crate::params::{LocalDampingOn, Params, TimeStep};
use crate::scene::{GrainSpec, Scene};
use crate::team::{take_front, BlockClock, Team, MAX_BLOCKS};
use crate::timestep::TimeStepper;
use std::time::{Duration, Instant};

/// The gap, as a fraction of the Verlet skin, beyond which a candidate pair
/// found at a neighbour build is left dormant (not evaluated) until the
/// grains' motion could close it (`contact::dormant`): no result depends
/// on it, only the work per step and how often pairs are woken.
const WAKE_MARGIN: Real = 0.25;

mod blocks;
mod build;
mod cell;
mod checkpoint;
mod checkpoint_check;
mod guard;
mod views;

use blocks::{finish_blocks, BlockCtx};
pub use checkpoint::Checkpoint;
pub use views::{ContactView, PhaseTimers};

use guard::EnergyGuard;

/// A running DEM simulation: its [`State`] and the [`Workspace`] a step
/// works in.
#[derive(Debug)]
pub struct Simulation {
    state: State,
    work: Workspace,
}

/// What a simulation is: everything a checkpoint stores and a fork copies.
/// The rest ([`Workspace`]) is rebuilt from it.
#[derive(Debug, Clone)]
struct State {
    params: Params,
    grains: Grains,
    disks: Disks,
    /// The walls or the periodic cell; none in an open scene.
    boundary: Option<Boundary>,
    /// The cell matrix at the last neighbour build.
    cell_build_h: Mat2,
    /// The candidate pairs with their history, and the last step's forces.
    contacts: Contacts,
    wall_build_pos: [Real; 4],
    skin: Real,
    max_disp2: Real,
    step: u64,
    time: Real,
    dt: Real,
    dt_limiter: u32,
    guard: EnergyGuard,
    rebuilds: u64,
}

impl State {
    fn walls(&self) -> Option<&Walls> {
        self.boundary.as_ref().and_then(Boundary::walls)
    }
    fn cell(&self) -> Option<&Cell> {
        self.boundary.as_ref().and_then(Boundary::cell)
    }
    fn walls_mut(&mut self) -> Option<&mut Walls> {
        self.boundary.as_mut().and_then(Boundary::walls_mut)
    }
    fn cell_mut(&mut self) -> Option<&mut Cell> {
        self.boundary.as_mut().and_then(Boundary::cell_mut)
    }
}

/// What a step works in besides the state: scratch buffers, the broad
/// phase, the thread team, the timers and what is derived from the state
/// once. It can be dropped and built afresh from the state at any time
/// ([`Workspace::new`]) without changing a bit of what follows.
#[derive(Debug, Default)]
struct Workspace {
    broad: BroadPhase,
    fresh_pairs: Vec<Pair>,
    fresh_images: Vec<[i8; 2]>,
    fresh_walls: Vec<WallCandidate>,
    /// Per chunk of grains, the clumps' arm moments of this step.
    cell_arm_moment: Vec<[Real; 4]>,
    stepper: TimeStepper,
    team: Option<Team>,
    timers: PhaseTimers,
    /// The team's blocks clocked, the contact phase's and the
    /// integration's ([`Simulation::clock_blocks`]).
    clocks: Option<Box<[BlockClock; 2]>>,
    /// The grains moved by hand, whose work the energy guard books.
    kinematic_list: Vec<u32>,
    /// The least width the cell may have: twice the largest grain's
    /// diameter and the skin (m).
    cell_min_width: Real,
    /// The longest reach of a candidate pair, `2·r_max + skin` (m; 0
    /// without a cell).
    cell_reach: Real,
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

    /// One step: the phases in order.
    fn advance(&mut self) -> Result<(), SimError> {
        let t0 = Instant::now();
        self.update_neighbors()?;
        let t1 = Instant::now();
        let deep = self.compute_contacts();
        if let Some(Boundary::Cell(cell)) = &mut self.state.boundary {
            // This step's velocity gradient: the drive a protocol stage set, on the
            // stress of the last step.
            cell.set_rate(self.state.dt);
        }
        let t2 = Instant::now();
        self.integrate(deep)?;
        let t3 = Instant::now();
        self.apply_controllers()?;
        self.update_time_step();
        let t4 = Instant::now();
        self.measure()?;
        let t5 = Instant::now();
        self.work.timers.update_neighbors += t1 - t0;
        self.work.timers.compute_contacts += t2 - t1;
        self.work.timers.integrate += t3 - t2;
        self.work.timers.apply_controllers += t4 - t3;
        self.work.timers.measure += t5 - t4;
        self.state.step += 1;
        self.state.time += self.state.dt;
        Ok(())
    }

    fn update_neighbors(&mut self) -> Result<(), SimError> {
        let disp = self.state.max_disp2.sqrt();
        let wall_disp = match self.state.walls() {
            Some(w) => (0..4)
                .map(|k| (w.pos[k] - self.state.wall_build_pos[k]).abs())
                .fold(0.0, Real::max),
            None => 0.0,
        };
        // A cell's affine strain since the build changes a branch of length
        // up to the largest reach by at most ‖A − I‖ times that reach.
        let cell_disp = self.cell_displacement();
        self.work.rebuilt =
            2.0 * disp + cell_disp >= self.state.skin || disp + wall_disp >= self.state.skin;
        if self.work.rebuilt {
            self.rebuild()?;
        } else if self.state.contacts.wake(2.0 * disp, self.state.disks.len()) {
            self.set_blocks();
        }
        Ok(())
    }

    /// Rebuilds the candidate lists now, as a step does once a disk has
    /// moved half a skin: the forces that follow are the same (the
    /// benchmark's handle on the neighbour build, `grainlab bench`).
    pub fn rebuild_neighbours(&mut self) -> Result<(), SimError> {
        self.rebuild()
    }

    /// Rebuilds the candidate lists now, keeping contact history. In a
    /// periodic cell the grains are first brought back into the cell.
    fn rebuild(&mut self) -> Result<(), SimError> {
        if self.state.cell().is_some() {
            self.wrap_grains()?;
        }
        let damping = self.state.params.damping;
        let (kn, k_wall) = (self.state.params.kn, self.state.params.k_wall);
        let inv_mass = &self.state.grains.inv_mass;
        let grain_of = &self.state.disks.grain;
        let grain_radius = &self.state.disks.grain_radius;
        let damp = |i: usize, j: usize| {
            let s = inv_mass[grain_of[i] as usize] + inv_mass[grain_of[j] as usize];
            if s > 0.0 {
                damping.coefficient(1.0 / s, kn)
            } else {
                0.0
            }
        };
        let limit = |i: usize, j: usize| grain_radius[i].max(grain_radius[j]);
        match self.state.cell() {
            None => self.work.broad.find_pairs(
                &self.state.disks.kin,
                grain_of,
                self.state.skin,
                damp,
                limit,
                &mut self.work.fresh_pairs,
            ),
            Some(cell) => {
                let found = self.work.broad.find_periodic_pairs(
                    &self.state.disks.kin,
                    grain_of,
                    self.state.skin,
                    cell,
                    damp,
                    limit,
                    &mut self.work.fresh_pairs,
                    &mut self.work.fresh_images,
                );
                if found.is_err() {
                    let (wx, wy) = cell.widths();
                    return Err(SimError::CellTooNarrow {
                        step: self.state.step,
                        width: wx.min(wy),
                        needed: self.work.cell_min_width,
                    });
                }
                self.state.cell_build_h = cell.h;
            }
        }
        let n = self.state.disks.len();
        let fresh = &mut self.work.fresh_pairs;
        if self.state.cell().is_none() {
            let margin = WAKE_MARGIN * self.state.skin;
            let kin = &self.state.disks.kin;
            self.state
                .contacts
                .merge_pairs_sleeping(fresh, kin, margin, n);
        } else {
            self.state.contacts.merge_pairs(fresh, n);
        }
        self.state.contacts.set_images(&mut self.work.fresh_images);
        self.work.fresh_walls.clear();
        if let Some(w) = self.state.walls() {
            let mass = &self.state.grains.mass;
            let kinematic = &self.state.grains.kinematic;
            find_wall_candidates(
                &self.state.disks.kin,
                w,
                self.state.skin,
                |d| {
                    let g = grain_of[d] as usize;
                    if kinematic[g] {
                        0.0
                    } else {
                        damping.coefficient(mass[g], k_wall)
                    }
                },
                &mut self.work.fresh_walls,
            );
            self.state.wall_build_pos = w.pos;
        }
        self.state.contacts.set_walls(&mut self.work.fresh_walls, n);
        self.set_blocks();
        for k in self.state.disks.kin.iter_mut() {
            k.p0 = k.p;
        }
        self.state.max_disp2 = 0.0;
        self.state.rebuilds += 1;
        Ok(())
    }

    /// Returns whether some pair overlaps by more than its limit (the larger
    /// equivalent grain radius).
    fn compute_contacts(&mut self) -> bool {
        let law = LawParams {
            limit: self.state.params.damping_limit,
            kn: self.state.params.kn,
            ks: self.state.params.ks,
            mu: self.state.params.mu,
            dt: self.state.dt,
        };
        let frame = self.state.cell().map(|c| CellFrame { h: c.h, l: c.l });
        self.state.contacts.evaluate(
            &self.state.disks.kin,
            &law,
            self.work.team.as_ref(),
            self.work.clocks.as_ref().map(|c| &c[0]),
            frame.as_ref(),
        )
    }

    /// Refreshes the automatic time step, from this step's contacts, for the
    /// next step.
    fn update_time_step(&mut self) {
        if let TimeStep::Auto { factor, .. } = self.state.params.dt {
            if self
                .state
                .step
                .is_multiple_of(self.state.params.dt_refresh as u64)
                || self.work.rebuilt
            {
                let (tc, g) = self.critical_step();
                self.state.dt = factor * tc;
                self.state.dt_limiter = g;
            }
        }
    }

    /// The critical time step of the current contacts, by the configured
    /// mode, and the grain that sets it.
    pub fn critical_step(&mut self) -> (Real, u32) {
        let mode = match self.state.params.dt {
            TimeStep::Auto { mode, .. } => mode,
            TimeStep::Fixed(_) => Default::default(),
        };
        let (tc, g) = self.work.stepper.critical(
            mode,
            &self.state.grains,
            &self.state.disks,
            &self.state.contacts,
            self.state.walls(),
            &self.state.params,
        );
        if tc.is_finite() {
            (tc, g)
        } else {
            // Every grain is kinematic: any step is stable; use the lightest.
            let m = self
                .state
                .grains
                .mass
                .iter()
                .cloned()
                .fold(Real::INFINITY, Real::min);
            ((m / self.state.params.kn).sqrt(), 0)
        }
    }

    fn apply_controllers(&mut self) -> Result<(), SimError> {
        if let Some(Boundary::Walls(walls)) = &mut self.state.boundary {
            walls.force = [0.0; 4];
            walls.elastic = [0.0; 4];
            walls.contacts = [0; 4];
            for (c, (f, delta)) in self
                .state
                .contacts
                .walls
                .iter()
                .zip(&self.state.contacts.wall_forces)
            {
                if *delta > 0.0 {
                    let w = c.wall as usize;
                    walls.force[w] += f.dot(&WallSide::from_index(w).inward());
                    walls.elastic[w] += self.state.params.k_wall * delta;
                    walls.contacts[w] += 1;
                }
            }
            self.state.guard.work += drive_walls(
                walls,
                self.state.params.k_wall,
                self.state.params.thickness,
                self.state.dt,
                self.state.step,
            )?;
        }
        if self.state.cell().is_some() {
            self.drive_cell()?;
        }
        Ok(())
    }

    /// Phase 2 of the step, per block: boundary loads, wall contacts,
    /// leapfrog and disk placement. `deep` says whether compute_contacts
    /// found an overlap deeper than a grain radius.
    fn integrate(&mut self, deep: bool) -> Result<(), SimError> {
        let (mut loads, mut wall_forces) = self.state.contacts.take_outputs();
        let ctx = BlockCtx {
            contacts: &self.state.contacts,
            walls: self.state.boundary.as_ref().and_then(Boundary::walls),
            radius: &self.state.disks.radius,
            grain_radius: &self.state.disks.grain_radius,
            offset: &self.state.disks.offset,
            consts: GrainConsts {
                mass: &self.state.grains.mass,
                inv_mass: &self.state.grains.inv_mass,
                inv_inertia: &self.state.grains.inv_inertia,
                disk_start: &self.state.grains.disk_start,
                grain: &self.state.disks.grain,
            },
            step: StepConsts {
                dt: self.state.dt,
                gravity: self.state.params.gravity,
                alpha: self.state.params.local_damping,
                damp_contacts_only: self.state.params.local_damping_on == LocalDampingOn::Contacts,
                affine: self.state.cell().map(|c| c.l),
            },
            k_wall: self.state.params.k_wall,
            damping_limit: self.state.params.damping_limit,
            clock: self.work.clocks.as_ref().map(|c| &c[1]),
        };
        let out = finish_blocks(
            &ctx,
            self.work.team.as_ref(),
            &mut self.state.grains.state,
            &mut self.state.disks.kin,
            &mut loads,
            &mut wall_forces,
            &mut self.work.cell_arm_moment,
        );
        self.state.contacts.put_outputs(loads, wall_forces);
        if deep || out.deep_wall {
            return Err(self.deep_overlap_error());
        }
        for &g in &self.work.kinematic_list {
            let (f, t) = self.contact_resultant(g as usize);
            let s = &self.state.grains.state[g as usize];
            self.state.guard.work -= (f.dot(&s.vel) + t * s.omega) * self.state.dt;
        }
        if out.bad != u32::MAX {
            return Err(self.non_finite_error(out.bad));
        }
        self.state.max_disp2 = out.max_disp2;
        Ok(())
    }

    // ---- access --------------------------------------------------------

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.state.params
    }
    /// The grains.
    pub fn grains(&self) -> &Grains {
        &self.state.grains
    }
    /// Mutable grain state (for protocol stages that set velocities by hand).
    pub fn grain_states_mut(&mut self) -> &mut [GrainState] {
        &mut self.state.grains.state
    }
    /// The disks.
    pub fn disks(&self) -> &Disks {
        &self.state.disks
    }
    /// The walls or the periodic cell, if the scene has one.
    pub fn boundary(&self) -> Option<&Boundary> {
        self.state.boundary.as_ref()
    }
    /// Drives the boundary from the next step on (nothing in an open
    /// scene).
    pub fn drive(&mut self, drive: Drive) {
        if let Some(b) = &mut self.state.boundary {
            drive.apply(b, self.state.dt);
        }
    }
    /// The walls, if the scene has them.
    pub fn walls(&self) -> Option<&Walls> {
        self.state.walls()
    }
    /// Mutable walls (to change their drives between steps).
    pub fn walls_mut(&mut self) -> Option<&mut Walls> {
        self.state.walls_mut()
    }
    /// The periodic cell, if the scene is one.
    pub fn cell(&self) -> Option<&Cell> {
        self.state.cell()
    }
    /// The mutable cell (to change its drive between steps).
    pub fn cell_mut(&mut self) -> Option<&mut Cell> {
        self.state.cell_mut()
    }
    /// Contact storage of the current step.
    pub fn contacts(&self) -> &Contacts {
        &self.state.contacts
    }
    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.state.step
    }
    /// Simulated time (s).
    pub fn time(&self) -> Real {
        self.state.time
    }
    /// Current time step (s).
    pub fn dt(&self) -> Real {
        self.state.dt
    }
    /// The grain that set the last automatic time step.
    pub fn dt_limiter(&self) -> u32 {
        self.state.dt_limiter
    }

    /// Changes the time-step rule (between steps); the new step applies at
    /// once.
    pub fn set_time_step(&mut self, ts: TimeStep) {
        self.state.params.dt = ts;
        match ts {
            TimeStep::Auto { factor, .. } => {
                let (tc, g) = self.critical_step();
                self.state.dt = factor * tc;
                self.state.dt_limiter = g;
            }
            TimeStep::Fixed(dt) => self.state.dt = dt,
        }
    }

    /// Changes the friction coefficient of every contact from the next
    /// step (friction-controlled compaction); shear springs above the new
    /// Coulomb limit slip back to it.
    pub fn set_friction(&mut self, mu: Real) {
        debug_assert!(mu.is_finite() && mu >= 0.0);
        self.state.params.mu = mu;
    }

    /// Switches gravity (between steps).
    pub fn set_gravity(&mut self, g: Vec2) {
        self.state.params.gravity = g;
        self.reset_energy_baseline();
    }
}
