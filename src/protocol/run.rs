//! [`Run`]: a simulation and its list of stages, advanced in chunks of
//! steps, recording history. It can be advanced step by step, increment by
//! increment (consolidation by hand) or to the end, and checkpointed.

use super::history::HistoryRow;
use super::stage::StageSpec;
use crate::error::{InputError, SimError};
use crate::math::{Real, Vec2};
use crate::measure;
use crate::model::{Servo, WallDrive};
use crate::prep::build::{convert, Orientation};
use crate::scene::Scene;
use crate::shapes::library::MaterialFile;
use crate::sim::{Checkpoint, Simulation};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Steps between checks of a stage's end condition.
const CHUNK: u64 = 100;

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The integration went unstable.
    #[error("{0}")]
    Sim(#[from] SimError),
    /// A stage could not reach its end condition, or its scene is invalid.
    #[error("{stage}: {message}")]
    Stage {
        /// The stage.
        stage: String,
        /// What went wrong.
        message: String,
    },
}

/// What [`Run::advance`] left the run doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// More to do.
    Running,
    /// Consolidation by hand: an increment is held at equilibrium; call
    /// [`Run::next_increment`] to apply the next.
    WaitingForIncrement,
    /// Every stage is done.
    Finished,
}

/// The result of one finished stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageResult {
    /// Stage name.
    pub stage: String,
    /// Steps it took.
    pub steps: u64,
    /// Wall-clock seconds.
    pub wall_s: f64,
    /// Void ratio at its end.
    pub e: Real,
    /// Coordination number at its end.
    pub z: Real,
    /// Mean stress at its end (Pa).
    pub p: Real,
    /// Unload/reload cycles (compaction).
    pub cycles: u32,
    /// Grains at its end.
    pub grains: usize,
}

/// How a cyclic test ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Liquefaction {
    /// Cyclic stress ratio at the end.
    pub csr: Real,
    /// Consolidation stress p0' (Pa).
    pub p0: Real,
    /// Void ratio when cycling began.
    pub e0: Real,
    /// Load cycles run, in halves.
    pub cycles: Real,
    /// Which criterion fired: `R_u`, `strain`, or `none` (no liquefaction
    /// within the cycle limit).
    pub criterion: String,
    /// Largest inertial number reached.
    pub inertial_max: Real,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
struct StageState {
    /// Cyclic: +1 compressing vertically, −1 horizontally.
    direction: Real,
    /// Cyclic: reversals so far (half cycles).
    reversals: u32,
    /// Cyclic: the CSR in force.
    csr: Real,
    /// Cyclic: area kept constant (m²).
    area0: Real,
    /// Cyclic: area-weighted D50 of the sample (m).
    d50: Real,
    /// Cyclic: void ratio at the start.
    e0: Real,
    /// Cyclic: largest inertial number.
    inertial_max: Real,
    started: bool,
    steps: u64,
    /// Steps done in the current chunk: end conditions are checked only at
    /// whole chunks from the stage's start, however `advance` is called.
    chunk_done: u64,
    target: Real,
    unloading: bool,
    cycles: u32,
    scale: Real,
    level: u32,
    level_steps: u64,
    damping: Real,
    wall_s: f64,
}

/// A running protocol.
pub struct Run {
    sim: Simulation,
    material: Option<MaterialFile>,
    d: RunData,
}

/// Everything about a run but the simulation and the material: what a
/// checkpoint stores beside the simulation's own checkpoint.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct RunData {
    stages: Vec<StageSpec>,
    current: usize,
    state: StageState,
    history: Vec<HistoryRow>,
    record_every: u64,
    clock_steps: u64,
    clock_time: Real,
    p0: Real,
    reference: (Real, Real),
    results: Vec<StageResult>,
    events: Vec<String>,
    by_hand: bool,
    paused: bool,
    orientation: Orientation,
    seed: u64,
    pending_csr: Option<Real>,
    liquefaction: Option<Liquefaction>,
}

/// Everything needed to resume a run (the material is reloaded by key).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunCheckpoint {
    sim: Checkpoint,
    data: RunData,
}

fn stage_err(stage: &StageSpec, message: impl Into<String>) -> RunError {
    RunError::Stage {
        stage: stage.name().to_string(),
        message: message.into(),
    }
}

impl Run {
    /// A run of `stages` on `scene`. `material` is used by `convert` stages.
    pub fn new(
        scene: Scene,
        stages: Vec<StageSpec>,
        material: Option<MaterialFile>,
        orientation: Orientation,
        seed: u64,
        record_every: u64,
        by_hand: bool,
    ) -> Result<Run, InputError> {
        for (k, s) in stages.iter().enumerate() {
            s.validate(&format!("stage {} ({})", k + 1, s.name()))?;
        }
        if record_every == 0 {
            return Err(InputError::range(
                "output.record_every",
                0,
                "must be >= 1 (steps)",
            ));
        }
        let sim = Simulation::new(scene)?;
        let reference = sim.walls().map_or((1.0, 1.0), |w| (w.width(), w.height()));
        Ok(Run {
            sim,
            material,
            d: RunData {
                stages,
                current: 0,
                state: StageState::default(),
                history: Vec::new(),
                record_every,
                clock_steps: 0,
                clock_time: 0.0,
                p0: 0.0,
                reference,
                results: Vec::new(),
                events: Vec::new(),
                by_hand,
                paused: false,
                orientation,
                seed,
                pending_csr: None,
                liquefaction: None,
            },
        })
    }

    /// How the cyclic test ended, once it has.
    pub fn liquefaction(&self) -> Option<&Liquefaction> {
        self.d.liquefaction.as_ref()
    }

    /// Changes the cyclic stress ratio; it takes effect at the next reversal.
    pub fn set_csr(&mut self, csr: Real) {
        self.d.pending_csr = Some(csr);
    }

    /// A CSR change waiting for the next reversal.
    pub fn pending_csr(&self) -> Option<Real> {
        self.d.pending_csr
    }

    /// The CSR in force, while cycling.
    pub fn csr(&self) -> Real {
        self.d.state.csr
    }

    /// Load cycles so far in the current cyclic stage, in halves.
    pub fn cycles(&self) -> Real {
        self.d.state.reversals as Real / 2.0
    }

    /// Changes the simulation's time-step rule from now on.
    pub fn set_time_step(&mut self, ts: crate::params::TimeStep) {
        self.sim.set_time_step(ts);
    }

    /// The simulation.
    pub fn sim(&self) -> &Simulation {
        &self.sim
    }
    /// History rows so far.
    pub fn history(&self) -> &[HistoryRow] {
        &self.d.history
    }
    /// Results of the finished stages.
    pub fn results(&self) -> &[StageResult] {
        &self.d.results
    }
    /// Events (stage changes, increments, compaction cycles).
    pub fn events(&self) -> &[String] {
        &self.d.events
    }
    /// The stages.
    pub fn stages(&self) -> &[StageSpec] {
        &self.d.stages
    }
    /// Index of the current stage (`stages().len()` when finished).
    pub fn current(&self) -> usize {
        self.d.current
    }
    /// Steps since the start of the run.
    pub fn total_steps(&self) -> u64 {
        self.d.clock_steps + self.sim.step_count()
    }
    /// Simulated time since the start of the run (s).
    pub fn total_time(&self) -> Real {
        self.d.clock_time + self.sim.time()
    }
    /// The consolidation stress, once reached (Pa).
    pub fn p0(&self) -> Real {
        self.d.p0
    }
    /// The target of the current consolidation increment (Pa).
    pub fn current_target(&self) -> Real {
        self.d.state.target
    }

    /// A rough fraction of the current stage done, for progress bars.
    pub fn stage_progress(&self) -> f64 {
        let Some(stage) = self.d.stages.get(self.d.current) else {
            return 1.0;
        };
        let p = match *stage {
            StageSpec::Pluviate { max_steps, .. } | StageSpec::Relax { max_steps, .. } => {
                self.d.state.steps as f64 / max_steps as f64
            }
            StageSpec::Grow {
                steps, relax_steps, ..
            } => {
                (self.d.state.level as f64 + self.d.state.level_steps as f64 / relax_steps as f64)
                    / steps as f64
            }
            StageSpec::Convert => 0.0,
            StageSpec::Cyclic { max_cycles, .. } => self.cycles() / max_cycles,
            StageSpec::Consolidate { p0, .. } => {
                measure::wall_stresses(&self.sim).map_or(0.0, |s| s.iter().sum::<Real>() / 4.0 / p0)
            }
            StageSpec::Compact { max_cycles, .. } => {
                self.d.state.cycles as f64 / (max_cycles as f64 + 1.0)
            }
            StageSpec::Strain { strain, .. } => {
                let w = self
                    .sim
                    .walls()
                    .map_or((1.0, 1.0), |w| (w.width(), w.height()));
                (1.0 - w.0 / self.d.reference.0)
                    .abs()
                    .max((1.0 - w.1 / self.d.reference.1).abs())
                    / strain
            }
        };
        p.clamp(0.0, 1.0)
    }

    /// Queues undrained cyclic shear with `spec` (a `cyclic` stage): it
    /// starts as soon as the sample is consolidated. The stages between the
    /// consolidation (or the current stage, if consolidation is over) and
    /// the end are dropped. Returns what was done, in words.
    pub fn queue_cycling(&mut self, spec: StageSpec) -> Result<String, String> {
        if !matches!(spec, StageSpec::Cyclic { .. }) {
            return Err(format!("a {} stage is not cyclic shear", spec.name()));
        }
        let is_cyclic = |s: &StageSpec| matches!(s, StageSpec::Cyclic { .. });
        if self.d.stages.get(self.d.current).is_some_and(is_cyclic) {
            return Err("already cycling".into());
        }
        if self.d.liquefaction.is_some() {
            return Err("this sample has been cycled: start a new one (p or c)".into());
        }
        let consolidation =
            self.d.stages.iter().rposition(|s| {
                matches!(s, StageSpec::Consolidate { .. } | StageSpec::Compact { .. })
            });
        let Some(k) = consolidation else {
            return Err("the run has no consolidation stage to cycle after".into());
        };
        let keep = if self.d.current <= k {
            k + 1
        } else {
            (self.d.current + 1).min(self.d.stages.len())
        };
        self.d.stages.truncate(keep);
        self.d.stages.push(spec);
        Ok(if self.d.current + 1 == self.d.stages.len() {
            "undrained cycling starts now".into()
        } else {
            format!(
                "undrained cycling queued after stage {} ({})",
                self.d.stages.len() - 1,
                self.d.stages[self.d.stages.len() - 2].name()
            )
        })
    }

    /// What the run will do next, in words, for people stepping through
    /// it by hand.
    pub fn plan(&self) -> String {
        let Some(stage) = self.d.stages.get(self.d.current) else {
            return "finished: start a new sample (p, c) or cycle it (u)".into();
        };
        let now = self.describe(stage);
        let next = self.d.stages[self.d.current + 1..]
            .iter()
            .find(|s| matches!(s, StageSpec::Consolidate { .. }));
        match next {
            Some(c) => format!("{now}; {}", self.describe(c)),
            None => now,
        }
    }

    fn describe(&self, stage: &StageSpec) -> String {
        let current = std::ptr::eq(stage, &self.d.stages[self.d.current]);
        let kpa = |x: Real| x / 1e3;
        match *stage {
            StageSpec::Consolidate {
                p0,
                increment,
                tolerance,
                ubf,
                ..
            } if current && self.d.paused => format!(
                "next increment: servo walls from {:.0} to {:.0} kPa of {:.0}, held until \
                 within {:.1} % and UBF < {:.0e} (press i)",
                kpa(self.d.state.target - increment),
                kpa(self.d.state.target),
                kpa(p0),
                tolerance * 100.0,
                ubf
            ),
            StageSpec::Consolidate {
                p0, increment, ..
            } if current && self.d.state.started => format!(
                "consolidating: walls servo to {:.0} kPa, in steps of {:.0} kPa up to {:.0} kPa",
                kpa(self.d.state.target),
                kpa(if increment > 0.0 { increment } else { p0 }),
                kpa(p0)
            ),
            StageSpec::Consolidate { p0, increment, .. } if increment > 0.0 => format!(
                "then {:.0} kPa steps to {:.0} kPa{}",
                kpa(increment),
                kpa(p0),
                if self.d.by_hand {
                    ", each started by hand (i)"
                } else {
                    ""
                }
            ),
            StageSpec::Consolidate { p0, .. } => format!("then consolidation to {:.0} kPa", kpa(p0)),
            StageSpec::Pluviate { ubf, .. } => format!(
                "pluviation: grains fall until UBF < {ubf:.0e}"
            ),
            StageSpec::Grow { from, steps, .. } => {
                format!("growing grains from {:.0} % to full size in {steps} steps", from * 100.0)
            }
            StageSpec::Convert => "converting circles to the material's grain shapes".into(),
            StageSpec::Relax { ubf, .. } => {
                format!("relaxing between fixed walls until UBF < {ubf:.0e}")
            }
            StageSpec::Compact {
                p0, target_e, max_cycles, ..
            } => format!(
                "static compaction at {:.0} kPa, unload/reload towards e = {target_e} ({} of {max_cycles} cycles)",
                kpa(p0),
                self.d.state.cycles
            ),
            StageSpec::Strain { strain, .. } => {
                format!("straining the box to {:.1} %", strain * 100.0)
            }
            StageSpec::Cyclic {
                ru_limit,
                strain_limit,
                ..
            } => format!(
                "undrained cyclic shear at CSR {:.3} until R_u >= {ru_limit} or |gamma| > {:.0} %",
                self.d.state.csr,
                strain_limit * 100.0
            ),
        }
    }

    /// Applies the next consolidation increment after a pause by hand.
    pub fn next_increment(&mut self) {
        self.d.paused = false;
    }

    /// Advances up to `max_steps` steps (stopping early at a pause or the end).
    pub fn advance(&mut self, max_steps: u64) -> Result<Status, RunError> {
        let start = self.total_steps();
        while self.total_steps() - start < max_steps {
            if self.d.current >= self.d.stages.len() {
                return Ok(Status::Finished);
            }
            if self.d.paused {
                return Ok(Status::WaitingForIncrement);
            }
            let t0 = Instant::now();
            let n = (CHUNK - self.d.state.chunk_done)
                .min(max_steps - (self.total_steps() - start))
                .max(1);
            let done = self.step_stage(n);
            self.d.state.wall_s += t0.elapsed().as_secs_f64();
            if done? {
                self.finish_stage();
            }
        }
        Ok(if self.d.current >= self.d.stages.len() {
            Status::Finished
        } else if self.d.paused {
            Status::WaitingForIncrement
        } else {
            Status::Running
        })
    }

    /// Runs until the current stage is done (one equilibrium, by hand), or
    /// a pause.
    pub fn advance_stage(&mut self) -> Result<Status, RunError> {
        let stage = self.d.current;
        while self.d.current == stage {
            match self.advance(CHUNK)? {
                Status::Running => {}
                s => return Ok(s),
            }
        }
        Ok(if self.d.current >= self.d.stages.len() {
            Status::Finished
        } else {
            Status::Running
        })
    }

    /// Runs to the end (or a pause).
    pub fn run_to_end(&mut self) -> Result<Status, RunError> {
        loop {
            match self.advance(u64::MAX / 4)? {
                Status::Running => continue,
                s => return Ok(s),
            }
        }
    }

    /// A history row measured now (not recorded).
    pub fn measure_now(&self) -> HistoryRow {
        let name = self
            .d
            .stages
            .get(self.d.current)
            .map_or("done", |s| s.name());
        let mut row = HistoryRow::measure(
            &self.sim,
            self.total_steps(),
            self.total_time(),
            name,
            self.cycles(),
            self.d.reference,
            self.d.p0,
        );
        row.csr = self.d.state.csr;
        row
    }

    fn record(&mut self) {
        let row = self.measure_now();
        self.d.history.push(row);
    }

    fn run_steps(&mut self, n: u64) -> Result<(), RunError> {
        let before = self.total_steps() / self.d.record_every;
        self.sim.run(n)?;
        self.d.state.steps += n;
        if self.total_steps() / self.d.record_every > before {
            self.record();
        }
        Ok(())
    }

    /// Replaces the simulation (grains removed or resized), keeping the clock.
    fn replace(&mut self, scene: Scene) -> Result<(), RunError> {
        let stage = self.d.stages[self.d.current].clone();
        self.d.clock_steps += self.sim.step_count();
        self.d.clock_time += self.sim.time();
        self.sim = Simulation::new(scene).map_err(|e| stage_err(&stage, e.to_string()))?;
        Ok(())
    }

    /// Grains and walls scaled by `factor` about each grain's centre, at rest.
    fn rescaled(&self, factor: Real) -> Scene {
        let mut scene = self.sim.scene_now();
        for g in scene.grains.iter_mut() {
            for d in g.disks.iter_mut() {
                d.offset *= factor;
                d.radius *= factor;
            }
            g.true_area = g.true_area.map(|a| a * factor * factor);
            g.vel = Vec2::zeros();
            g.omega = 0.0;
        }
        scene
    }

    fn set_servo(&mut self, target: Real, max_speed: Real) {
        if let Some(w) = self.sim.walls_mut() {
            w.drive = [WallDrive::Servo(Servo {
                target,
                gain: 0.5,
                max_speed,
            }); 4];
        }
    }

    fn at_equilibrium(&self, target: Real, tolerance: Real, ubf: Real) -> bool {
        let Some(s) = measure::wall_stresses(&self.sim) else {
            return false;
        };
        let (sx, sy) = (0.5 * (s[0] + s[1]), 0.5 * (s[2] + s[3]));
        (sx - target).abs() <= tolerance * target
            && (sy - target).abs() <= tolerance * target
            && measure::unbalanced_force_ratio(&self.sim) < ubf
    }

    fn settled(&self, ubf: Real) -> bool {
        let c = measure::coordination(&self.sim);
        c.z >= 1.0 && measure::unbalanced_force_ratio(&self.sim) < ubf
    }

    /// `n` steps of the current stage (at most to the end of its chunk);
    /// true when the stage is done.
    fn step_stage(&mut self, n: u64) -> Result<bool, RunError> {
        let stage = self.d.stages[self.d.current].clone();
        if !self.d.state.started {
            self.d.state.started = true;
            self.d.reference = self
                .sim
                .walls()
                .map_or((1.0, 1.0), |w| (w.width(), w.height()));
            self.d.events.push(format!(
                "step {}: stage {} ({}) begins",
                self.total_steps(),
                self.d.current + 1,
                stage.name()
            ));
            self.enter(&stage)?;
            self.record();
        }
        if stage == StageSpec::Convert {
            return Ok(true);
        }
        if let StageSpec::Cyclic { .. } = stage {
            for _ in 0..n {
                if self.cyclic_step(&stage)? {
                    return Ok(true);
                }
            }
            return Ok(false);
        }
        self.run_steps(n)?;
        self.d.state.chunk_done += n;
        if self.d.state.chunk_done < CHUNK {
            return Ok(false);
        }
        self.d.state.chunk_done = 0;
        let chunk = CHUNK;
        match stage {
            StageSpec::Pluviate {
                height,
                ubf,
                max_steps,
                ..
            } => {
                if self.settled(ubf) {
                    self.crop(height)?;
                    return Ok(true);
                }
                if self.d.state.steps >= max_steps {
                    return Err(stage_err(&stage, format!("grains did not settle in {max_steps} steps (unbalanced-force ratio {:.2e})", measure::unbalanced_force_ratio(&self.sim))));
                }
                Ok(false)
            }
            StageSpec::Grow {
                from,
                steps,
                relax_steps,
            } => {
                self.d.state.level_steps += chunk;
                if self.d.state.level_steps >= relax_steps {
                    if self.d.state.level >= steps {
                        return Ok(true);
                    }
                    self.d.state.level += 1;
                    self.d.state.level_steps = 0;
                    let next = from + (1.0 - from) * self.d.state.level as Real / steps as Real;
                    let scene = self.rescaled(next / self.d.state.scale);
                    self.d.state.scale = next;
                    self.replace(scene)?;
                }
                Ok(false)
            }
            StageSpec::Convert | StageSpec::Cyclic { .. } => Ok(true),
            StageSpec::Relax { ubf, max_steps } => Ok(measure::unbalanced_force_ratio(&self.sim)
                < ubf
                || self.d.state.steps >= max_steps),
            StageSpec::Consolidate {
                p0,
                increment,
                tolerance,
                ubf,
                max_speed,
                max_steps,
            } => {
                if self.at_equilibrium(self.d.state.target, tolerance, ubf) {
                    if self.d.state.target >= p0 {
                        self.d.p0 = p0;
                        return Ok(true);
                    }
                    self.d.events.push(format!(
                        "step {}: increment to {:.0} Pa reached, e = {:.4}",
                        self.total_steps(),
                        self.d.state.target,
                        measure::void_ratio(&self.sim).unwrap_or(Real::NAN)
                    ));
                    self.record();
                    self.d.state.target = (self.d.state.target + increment).min(p0);
                    self.set_servo(self.d.state.target, max_speed);
                    if self.d.by_hand {
                        self.d.paused = true;
                    }
                }
                if self.d.state.steps >= max_steps {
                    return Err(stage_err(
                        &stage,
                        self.not_reached(self.d.state.target, max_steps),
                    ));
                }
                Ok(false)
            }
            StageSpec::Compact {
                p0,
                target_e,
                unload,
                max_cycles,
                tolerance,
                ubf,
                max_speed,
                max_steps,
            } => {
                if self.at_equilibrium(self.d.state.target, tolerance, ubf) {
                    if self.d.state.unloading {
                        self.d.state.unloading = false;
                        self.d.state.target = p0;
                        self.set_servo(p0, max_speed);
                    } else {
                        let e = measure::void_ratio(&self.sim).unwrap_or(Real::NAN);
                        self.d.events.push(format!(
                            "step {}: at {:.0} Pa after {} unload/reload cycles, e = {:.4}",
                            self.total_steps(),
                            p0,
                            self.d.state.cycles,
                            e
                        ));
                        self.record();
                        if e <= target_e || self.d.state.cycles >= max_cycles {
                            self.d.p0 = p0;
                            return Ok(true);
                        }
                        self.d.state.cycles += 1;
                        self.d.state.unloading = true;
                        self.d.state.target = unload;
                        self.set_servo(unload, max_speed);
                    }
                }
                if self.d.state.steps >= max_steps {
                    return Err(stage_err(
                        &stage,
                        self.not_reached(self.d.state.target, max_steps),
                    ));
                }
                Ok(false)
            }
            StageSpec::Strain { strain, .. } => {
                let w = self
                    .sim
                    .walls()
                    .map_or((1.0, 1.0), |w| (w.width(), w.height()));
                let ex = (1.0 - w.0 / self.d.reference.0).abs();
                let ey = (1.0 - w.1 / self.d.reference.1).abs();
                Ok(ex.max(ey) >= strain)
            }
        }
    }

    /// One step of undrained cyclic shear; true when the test ends.
    fn cyclic_step(&mut self, stage: &StageSpec) -> Result<bool, RunError> {
        let StageSpec::Cyclic {
            max_cycles,
            ru_limit,
            strain_limit,
            inertial,
            min_speed,
            ..
        } = *stage
        else {
            unreachable!("cyclic_step runs cyclic stages")
        };
        let p0 = self.d.p0;
        let st = measure::wall_stresses(&self.sim).unwrap_or([0.0; 4]);
        let (sx, sy) = (0.5 * (st[0] + st[1]), 0.5 * (st[2] + st[3]));
        let (p, tau) = (0.5 * (sx + sy), 0.5 * (sy - sx));
        // Reverse at the peak; a CSR change takes effect here.
        if self.d.state.direction * tau >= self.d.state.csr * p0 {
            self.d.state.direction = -self.d.state.direction;
            self.d.state.reversals += 1;
            if let Some(c) = self.d.pending_csr.take() {
                self.d.events.push(format!(
                    "step {}: CSR {:.3} -> {:.3} at reversal {}",
                    self.total_steps(),
                    self.d.state.csr,
                    c,
                    self.d.state.reversals
                ));
                self.d.state.csr = c;
            }
            self.record();
            if self.cycles() >= max_cycles {
                self.end_cyclic("none");
                return Ok(true);
            }
        }
        let tau_cyc = self.d.state.csr * p0;
        let (a, b) = self
            .sim
            .walls()
            .map(|w| (w.width(), w.height()))
            .expect("cyclic stages have walls");
        // Fastest shear rate from the inertial-number limit, at the current
        // mean stress (floored so that a liquefying sample still moves).
        let rho = self.sim.params().density;
        let gdot_max = inertial / (self.d.state.d50 * (rho / p.max(0.05 * p0)).sqrt());
        let frac = ((tau_cyc - self.d.state.direction * tau) / tau_cyc).clamp(min_speed, 1.0);
        let gdot = frac * gdot_max;
        self.d.state.inertial_max = self
            .d
            .state
            .inertial_max
            .max(gdot * self.d.state.d50 * (rho / p.max(0.05 * p0)).sqrt());
        // γ̇ = ε̇y − ε̇x = 2Vy/b + 2Vx/a with Vx = (b/a)Vy (constant area).
        let vy = gdot / (2.0 / b + 2.0 * b / (a * a));
        let dt = self.sim.dt();
        let s = self.d.state.direction;
        // Side walls: exactly the speed that keeps the area at A0 after this step.
        let b_next = b - 2.0 * s * vy * dt;
        let vx_out = (self.d.state.area0 / b_next - a) / (2.0 * dt);
        if let Some(w) = self.sim.walls_mut() {
            w.drive = [
                WallDrive::Velocity(-vx_out),
                WallDrive::Velocity(-vx_out),
                WallDrive::Velocity(s * vy),
                WallDrive::Velocity(s * vy),
            ];
        }
        let before = self.total_steps() / self.d.record_every;
        self.sim.run(1)?;
        self.d.state.steps += 1;
        if self.total_steps() / self.d.record_every > before {
            self.record();
        }
        let st = measure::wall_stresses(&self.sim).unwrap_or([0.0; 4]);
        let p = 0.25 * st.iter().sum::<Real>();
        let (a, b) = self
            .sim
            .walls()
            .map(|w| (w.width(), w.height()))
            .expect("walls");
        let gamma = (1.0 - b / self.d.reference.1) - (1.0 - a / self.d.reference.0);
        if (p0 - p) / p0 >= ru_limit {
            self.end_cyclic("R_u");
            return Ok(true);
        }
        if gamma.abs() > strain_limit {
            self.end_cyclic("strain");
            return Ok(true);
        }
        Ok(false)
    }

    fn end_cyclic(&mut self, criterion: &str) {
        let l = Liquefaction {
            csr: self.d.state.csr,
            p0: self.d.p0,
            e0: self.d.state.e0,
            cycles: self.cycles(),
            criterion: criterion.to_string(),
            inertial_max: self.d.state.inertial_max,
        };
        self.d.events.push(match criterion {
            "none" => format!(
                "step {}: no liquefaction in {} cycles at CSR {:.3}",
                self.total_steps(),
                l.cycles,
                l.csr
            ),
            c => format!(
                "step {}: liquefied by {c} after {} cycles at CSR {:.3}",
                self.total_steps(),
                l.cycles,
                l.csr
            ),
        });
        self.d.liquefaction = Some(l);
    }

    fn not_reached(&self, target: Real, max_steps: u64) -> String {
        let s = measure::wall_stresses(&self.sim).unwrap_or([0.0; 4]);
        format!(
            "did not reach {target:.0} Pa at equilibrium in {max_steps} steps: wall stresses {:.0?} Pa, unbalanced-force ratio {:.2e}",
            s,
            measure::unbalanced_force_ratio(&self.sim)
        )
    }

    fn enter(&mut self, stage: &StageSpec) -> Result<(), RunError> {
        match *stage {
            StageSpec::Pluviate { damping, .. } => {
                let mut scene = self.sim.scene_now();
                self.d.state.damping = scene.params.local_damping;
                scene.params.local_damping = damping;
                scene.params.gravity = Vec2::new(0.0, -9.81);
                self.replace(scene)?;
            }
            StageSpec::Grow { from, .. } => {
                self.d.state.scale = from;
                let scene = self.rescaled(from);
                self.replace(scene)?;
            }
            StageSpec::Convert => {
                let mut scene = self.sim.scene_now();
                let circles: Vec<(Vec2, Real)> = scene
                    .grains
                    .iter()
                    .map(|g| {
                        (
                            g.pos,
                            2.0 * (g
                                .true_area
                                .unwrap_or(std::f64::consts::PI * g.disks[0].radius.powi(2))
                                / std::f64::consts::PI)
                                .sqrt(),
                        )
                    })
                    .collect();
                scene.grains = convert(
                    &circles,
                    self.material.as_ref(),
                    self.d.orientation,
                    self.d.seed ^ self.d.current as u64,
                );
                self.replace(scene)?;
            }
            StageSpec::Relax { .. } => {
                if let Some(w) = self.sim.walls_mut() {
                    w.drive = [WallDrive::Fixed; 4];
                }
            }
            StageSpec::Consolidate {
                p0,
                increment,
                max_speed,
                ..
            } => {
                self.d.state.target = if increment > 0.0 {
                    increment.min(p0)
                } else {
                    p0
                };
                self.set_servo(self.d.state.target, max_speed);
            }
            StageSpec::Compact { p0, max_speed, .. } => {
                self.d.state.target = p0;
                self.set_servo(p0, max_speed);
            }
            StageSpec::Cyclic { csr, .. } => {
                if self.d.p0 <= 0.0 {
                    return Err(stage_err(
                        stage,
                        "needs a consolidated sample: put a consolidate or compact stage before it",
                    ));
                }
                let Some(w) = self.sim.walls() else {
                    return Err(stage_err(stage, "needs walls"));
                };
                self.d.state.area0 = w.area();
                self.d.state.direction = 1.0;
                self.d.state.csr = self.d.pending_csr.take().unwrap_or(csr);
                let d: Vec<Real> = self
                    .sim
                    .grains()
                    .area
                    .iter()
                    .map(|a| 2.0 * (a / std::f64::consts::PI).sqrt())
                    .collect();
                self.d.state.d50 = crate::prep::psd::area_quantile(&d, 0.5);
                self.d.state.e0 = measure::void_ratio(&self.sim).unwrap_or(Real::NAN);
            }
            StageSpec::Strain { rate_x, rate_y, .. } => {
                if let Some(w) = self.sim.walls_mut() {
                    let (vx, vy) = (0.5 * rate_x * w.width(), 0.5 * rate_y * w.height());
                    w.drive = [
                        WallDrive::Velocity(vx),
                        WallDrive::Velocity(vx),
                        WallDrive::Velocity(vy),
                        WallDrive::Velocity(vy),
                    ];
                }
            }
        }
        Ok(())
    }

    /// Pluviation's end: drop grains above `height`, put the top wall on the
    /// highest grain left, switch gravity off and damping back.
    fn crop(&mut self, height: Real) -> Result<(), RunError> {
        let mut scene = self.sim.scene_now();
        let before = scene.grains.len();
        scene.grains.retain(|g| g.pos.y <= height);
        if scene.grains.is_empty() {
            return Err(stage_err(
                &self.d.stages[self.d.current],
                "no grain settled below the sample height",
            ));
        }
        let mut top: Real = 0.0;
        for g in scene.grains.iter_mut() {
            g.vel = Vec2::zeros();
            g.omega = 0.0;
            let (s, c) = g.theta.sin_cos();
            for d in &g.disks {
                top = top.max(g.pos.y + s * d.offset.x + c * d.offset.y + d.radius);
            }
        }
        if let Some(w) = scene.walls.as_mut() {
            w.pos[3] = top;
            w.speed = [0.0; 4];
        }
        scene.params.gravity = Vec2::zeros();
        scene.params.local_damping = self.d.state.damping;
        self.d.events.push(format!(
            "step {}: settled; kept {} of {} grains below {:.3} mm; top wall at {:.3} mm",
            self.total_steps(),
            scene.grains.len(),
            before,
            height * 1e3,
            top * 1e3
        ));
        self.replace(scene)
    }

    fn finish_stage(&mut self) {
        self.record();
        let stage = &self.d.stages[self.d.current];
        let s = measure::wall_stresses(&self.sim).unwrap_or([0.0; 4]);
        self.d.results.push(StageResult {
            stage: stage.name().to_string(),
            steps: self.d.state.steps,
            wall_s: self.d.state.wall_s,
            e: measure::void_ratio(&self.sim).unwrap_or(Real::NAN),
            z: measure::coordination(&self.sim).z,
            p: s.iter().sum::<Real>() / 4.0,
            cycles: self.d.state.cycles,
            grains: self.sim.grains().len(),
        });
        self.d.events.push(format!(
            "step {}: stage {} ({}) done",
            self.total_steps(),
            self.d.current + 1,
            stage.name()
        ));
        self.d.current += 1;
        self.d.state = StageState::default();
    }

    /// A checkpoint of the whole run.
    pub fn checkpoint(&self) -> RunCheckpoint {
        RunCheckpoint {
            sim: self.sim.checkpoint(),
            data: self.d.clone(),
        }
    }

    /// Resumes a checkpoint; `material` as given to [`Run::new`].
    pub fn restore(c: RunCheckpoint, material: Option<MaterialFile>) -> Result<Run, InputError> {
        Ok(Run {
            sim: Simulation::restore(c.sim)?,
            material,
            d: c.data,
        })
    }
}
