//! The throughput benchmark of docs/performance.md ("The benchmark scene"): a settled packing
//! between four walls under gravity, linear contacts `k_n = k_s = 1e8 N/m`,
//! `μ = 0.25`, mass-weighted normal damping `γ_n = 333,942 s⁻¹`,
//! frictionless walls with the same `k_n`, `dt = 1.8249e-7 s`, Verlet skin
//! 4e-5 m — the scene the LAMMPS and YADE figures there were measured on.
//! With [`Boundary::Periodic`] the same grains fill a periodic cell of the
//! packing's box instead (no walls, no gravity); [`compare`] times the two
//! in alternating slices.

use crate::error::{InputError, SimError};
use crate::io::Packing;
use crate::math::{Real, Vec2};
use crate::params::{NormalDamping, Params, TimeStep};
use crate::protocol::recipe::{bounded, Boundary};
use crate::scene::Scene;
use crate::sim::Simulation;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// The reference scene's time step (s).
pub const BENCH_DT: Real = 1.8249e-7;
/// The reference scene's normal damping (1/s).
pub const BENCH_GAMMA_N: Real = 333_942.0;
/// The reference scene's Verlet skin (m).
pub const BENCH_SKIN: Real = 4e-5;
/// Neighbour builds timed after the timed steps.
pub const NEIGHBOUR_BUILDS: usize = 21;

/// What a benchmark run measured.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    /// Timed steps.
    pub steps: u64,
    /// Wall-clock seconds of the timed steps.
    pub wall_s: f64,
    /// Nanoseconds per disk per step.
    pub ns_per_particle_step: f64,
    /// Nanoseconds per grain per step.
    pub ns_per_grain_step: f64,
    /// Disk–disk contacts (overlap > 0) at the end.
    pub contacts: usize,
    /// Contacts × steps / second.
    pub contacts_per_s: f64,
    /// Threads asked for.
    pub threads: usize,
    /// Parallel blocks the engine actually split the step into (1: serial;
    /// scenes under 2,048 grains stay serial, where threads cost more than
    /// they save).
    pub parallel_blocks: usize,
    /// Disks.
    pub disks: usize,
    /// Grains.
    pub grains: usize,
    /// Neighbour-list builds during the timed steps.
    pub rebuilds: u64,
    /// Heap bytes held by the simulation per disk.
    pub heap_bytes_per_disk: f64,
    /// Candidate pairs in the Verlet list, at the end.
    pub candidate_pairs: usize,
    /// Of those, the pairs evaluated (not dormant: `contact::dormant`).
    pub evaluated_pairs: usize,
    /// Microseconds per neighbour build, the median of [`NEIGHBOUR_BUILDS`]
    /// builds forced after the timed steps: the broad phase, the merge that
    /// keeps the contacts' history, the walls' candidates and the dormant
    /// pairs (a step builds whenever a disk has moved half a skin).
    pub neighbour_build_us: f64,
    /// Nanoseconds per disk-step spent in each phase of the step.
    pub phase_ns_per_particle_step: PhaseNs,
    /// On several threads: each parallel block's start after its phase
    /// was handed out and its work, µs per step, in the contact phase and
    /// in the integration (the rest of the phase's time is the wait for
    /// the slowest block).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub block_us_per_step: Option<BlockUs>,
    /// Walls or a periodic cell.
    pub boundary: Boundary,
}

/// The parallel blocks of the two parallel phases, block by block.
#[derive(Debug, Clone, Serialize)]
pub struct BlockUs {
    /// The edges (µs) of each block's `start_counts`.
    pub start_edges_us: Vec<u64>,
    /// `compute_contacts`.
    pub compute_contacts: Vec<BlockTime>,
    /// `integrate` (with each block's wall contacts and re-summed boundary
    /// disks).
    pub integrate: Vec<BlockTime>,
}

/// One block of a phase, µs per step.
#[derive(Debug, Clone, Serialize)]
pub struct BlockTime {
    /// From the phase handed out to the block's start (member 0, the
    /// calling thread, takes block 0).
    pub start: f64,
    /// The block's work.
    pub work: f64,
    /// The steps by how late the block started: below each of
    /// `start_edges_us` in turn, and the last at or past them all.
    pub start_counts: Vec<u64>,
}

/// Per-phase time of the benchmark (ns per disk per step).
#[derive(Debug, Clone, Serialize)]
pub struct PhaseNs {
    /// `update_neighbors`.
    pub update_neighbors: f64,
    /// `compute_contacts`.
    pub compute_contacts: f64,
    /// `apply_controllers`.
    pub apply_controllers: f64,
    /// `integrate`.
    pub integrate: f64,
    /// `measure`.
    pub measure: f64,
}

/// The benchmark scene on a packing file: between its box's walls under
/// gravity, or in a periodic cell of the box without gravity.
pub fn scene(packing: &Path, threads: usize, boundary: Boundary) -> Result<Scene, InputError> {
    let p = Packing::read(packing, true)?;
    let grains = p.grains();
    let mean_d = 2.0 * p.disks.iter().map(|d| d.1).sum::<Real>() / p.disks.len() as Real;
    let params = Params {
        kn: 1e8,
        ks: 1e8,
        mu: 0.25,
        k_wall: 1e8,
        damping: NormalDamping::GammaN(BENCH_GAMMA_N),
        local_damping: 0.0,
        gravity: match boundary {
            Boundary::Walls => Vec2::new(0.0, -9.81),
            Boundary::Periodic => Vec2::zeros(),
        },
        dt: TimeStep::Fixed(BENCH_DT),
        skin_factor: BENCH_SKIN / mean_d,
        threads,
        ..Params::default()
    };
    Ok(bounded(
        Scene {
            params,
            grains,
            boundary: p.walls().map(Into::into),
        },
        boundary,
    ))
}

/// Builds the scene, runs `warmup` untimed steps, then times `steps`.
pub fn run(
    packing: &Path,
    steps: u64,
    warmup: u64,
    threads: usize,
    boundary: Boundary,
) -> Result<BenchReport, BenchError> {
    let mut timed = Timed::new(packing, warmup, threads, boundary)?;
    timed.run(steps)?;
    Ok(timed.report(boundary)?)
}

/// The same grains between walls and in a periodic cell, timed in
/// alternating slices of steps, so that both see the same machine. Both
/// without gravity, both boundaries at rest, so that only the boundary
/// differs. Each scene may have its own packing of the same grains: a
/// packing made between walls and put in a cell loses the wall layer's
/// contacts and unloads (the layers of two walls nest into each other
/// across the side), so a fair comparison gives the cell the grains as
/// consolidated in a cell (`benches/periodic_speed.sh`).
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The walled scene, without gravity, over all its slices.
    pub walls: BenchReport,
    /// The periodic scene over all its slices.
    pub periodic: BenchReport,
    /// Slices each scene was timed in.
    pub slices: u64,
    /// Periodic over walled ns per grain-step, all slices together.
    pub ratio: f64,
    /// The median over the slices of the same ratio, slice by slice.
    pub median_slice_ratio: f64,
}

/// Builds the walled scene on `packing` and the cell on `cell_packing`,
/// runs `warmup` untimed steps of each, then times `steps` of each in
/// `slices` alternating slices (walls, cell, walls, …).
pub fn compare(
    packing: &Path,
    cell_packing: &Path,
    steps: u64,
    warmup: u64,
    threads: usize,
    slices: u64,
) -> Result<Comparison, BenchError> {
    let slices = slices.clamp(1, steps);
    let mut weightless = scene(packing, threads, Boundary::Walls)?;
    weightless.params.gravity = Vec2::zeros();
    let mut walls = Timed::start(Simulation::new(weightless)?, warmup)?;
    let mut cell = Timed::new(cell_packing, warmup, threads, Boundary::Periodic)?;
    let mut ratios = Vec::with_capacity(slices as usize);
    for k in 0..slices {
        let n = steps * (k + 1) / slices - steps * k / slices;
        let w = walls.run(n)?;
        let c = cell.run(n)?;
        let per_grain = |t: f64, sim: &Simulation| t / sim.grains().len() as f64;
        ratios.push(per_grain(c, &cell.sim) / per_grain(w, &walls.sim));
    }
    let (walls, periodic) = (
        walls.report(Boundary::Walls)?,
        cell.report(Boundary::Periodic)?,
    );
    Ok(Comparison {
        ratio: periodic.ns_per_grain_step / walls.ns_per_grain_step,
        median_slice_ratio: crate::stats::median(&ratios),
        walls,
        periodic,
        slices,
    })
}

/// A benchmark scene after its warm-up, and the wall-clock seconds and
/// steps timed on it so far.
struct Timed {
    sim: Simulation,
    rebuilds0: u64,
    timers0: crate::sim::PhaseTimers,
    wall_s: f64,
    steps: u64,
}

impl Timed {
    fn new(
        packing: &Path,
        warmup: u64,
        threads: usize,
        boundary: Boundary,
    ) -> Result<Timed, BenchError> {
        Timed::start(Simulation::new(scene(packing, threads, boundary)?)?, warmup)
    }

    fn start(mut sim: Simulation, warmup: u64) -> Result<Timed, BenchError> {
        sim.run(warmup)?;
        sim.clock_blocks();
        Ok(Timed {
            rebuilds0: sim.rebuilds(),
            timers0: sim.timers(),
            sim,
            wall_s: 0.0,
            steps: 0,
        })
    }

    /// Times `steps` more steps; returns their wall-clock seconds.
    fn run(&mut self, steps: u64) -> Result<f64, SimError> {
        let t0 = Instant::now();
        self.sim.run(steps)?;
        let t = t0.elapsed().as_secs_f64();
        self.wall_s += t;
        self.steps += steps;
        Ok(t)
    }

    /// The report of the steps timed, then of [`NEIGHBOUR_BUILDS`]
    /// neighbour builds timed.
    fn report(&mut self, boundary: Boundary) -> Result<BenchReport, SimError> {
        let mut report = self.report_steps(boundary);
        let mut builds = Vec::with_capacity(NEIGHBOUR_BUILDS);
        for _ in 0..NEIGHBOUR_BUILDS {
            let t0 = Instant::now();
            self.sim.rebuild_neighbours()?;
            builds.push(t0.elapsed().as_secs_f64() * 1e6);
        }
        builds.sort_by(f64::total_cmp);
        report.neighbour_build_us = builds[NEIGHBOUR_BUILDS / 2];
        Ok(report)
    }

    fn report_steps(&self, boundary: Boundary) -> BenchReport {
        let (sim, steps, wall_s) = (&self.sim, self.steps, self.wall_s);
        let contacts = sim.contacts().active_pairs();
        let (disks, grains) = (sim.disks().len(), sim.grains().len());
        let ns = wall_s * 1e9 / steps as f64;
        let (t1, per) = (sim.timers(), 1e9 / (steps as f64 * disks as f64));
        let t0 = &self.timers0;
        let phase = |a: std::time::Duration, b: std::time::Duration| (a - b).as_secs_f64() * per;
        BenchReport {
            steps,
            wall_s,
            ns_per_particle_step: ns / disks as f64,
            ns_per_grain_step: ns / grains as f64,
            contacts,
            contacts_per_s: contacts as f64 * steps as f64 / wall_s,
            threads: sim.params().threads,
            parallel_blocks: sim.contacts().blocks(),
            disks,
            grains,
            rebuilds: sim.rebuilds() - self.rebuilds0,
            heap_bytes_per_disk: sim.heap_bytes() as f64 / disks as f64,
            candidate_pairs: sim.contacts().candidate_pairs(),
            evaluated_pairs: sim.contacts().pairs.len(),
            neighbour_build_us: 0.0,
            phase_ns_per_particle_step: PhaseNs {
                update_neighbors: phase(t1.update_neighbors, t0.update_neighbors),
                compute_contacts: phase(t1.compute_contacts, t0.compute_contacts),
                apply_controllers: phase(t1.apply_controllers, t0.apply_controllers),
                integrate: phase(t1.integrate, t0.integrate),
                measure: phase(t1.measure, t0.measure),
            },
            block_us_per_step: sim.block_clocks().and_then(|[c, i]| {
                let times = |c: &crate::team::BlockClock| {
                    let t = c.mean_us().into_iter().zip(c.start_counts());
                    let time = |((start, work), start_counts)| BlockTime {
                        start,
                        work,
                        start_counts,
                    };
                    t.map(time).collect()
                };
                (c.phases() > 0).then(|| BlockUs {
                    start_edges_us: crate::team::START_EDGES_US.to_vec(),
                    compute_contacts: times(c),
                    integrate: times(i),
                })
            }),
            boundary,
        }
    }
}

/// Why a benchmark did not finish.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// Bad packing or parameters.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The run went unstable.
    #[error(transparent)]
    Sim(#[from] SimError),
}
