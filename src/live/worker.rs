//! The worker thread: owns the preset, the run and every number of it;
//! steps the physics whenever it is not paused, handles commands between
//! chunks of steps, and publishes a [`Snapshot`] at most `fps` times a
//! second. It never waits for the console: it only sleeps on the command
//! channel when there is nothing to compute.

use super::command::{Command, Preparation};
use super::latest::{self, LatestReceiver, LatestSender};
use super::snapshot::{self, Event, EventKind, Phase, Shapes, Snapshot, Status};
use crate::io::output::{sample_svg, write_atomic};
use crate::io::preset::{PreparationSpec, Preset};
use crate::math::Real;
use crate::measure;
use crate::protocol::{Run, StageSpec, Status as RunStatus};
use crate::shapes::library::MATERIALS;
use crossbeam_channel::{unbounded, Receiver, RecvTimeoutError, Sender};
use std::path::PathBuf;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The worker thread's name.
pub const THREAD: &str = "grainlab-worker";

/// Contacts sent while force chains are shown.
pub const CHAIN_LIMIT: usize = 400;

/// How the worker starts.
#[derive(Debug, Clone)]
pub struct WorkerConfig {
    /// The preset (material and preparation change with the keys).
    pub preset: Preset,
    /// Shape library directory.
    pub library: PathBuf,
    /// Directory that resolves a preset's packing file.
    pub preset_dir: PathBuf,
    /// Snapshots per second, at most.
    pub fps: Real,
    /// Where `Save` writes.
    pub save_dir: PathBuf,
    /// Start paused.
    pub paused: bool,
    /// Send force chains from the start.
    pub chains: bool,
}

/// What the worker did, returned when it ends.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WorkerStats {
    /// Steps run.
    pub steps: u64,
    /// Wall time spent running (not paused), s.
    pub running_s: f64,
    /// Snapshots published.
    pub snapshots: u64,
    /// Snapshots that carried force chains.
    pub chain_copies: u64,
}

impl WorkerStats {
    /// Steps per second while running.
    pub fn steps_per_s(&self) -> f64 {
        self.steps as f64 / self.running_s.max(1e-9)
    }
}

/// The console's side of a worker.
pub struct WorkerHandle {
    /// Commands to the worker.
    pub commands: Sender<Command>,
    /// Snapshots from the worker, newest first.
    pub snapshots: LatestReceiver<Snapshot>,
    join: JoinHandle<WorkerStats>,
}

impl WorkerHandle {
    /// Sends a command (ignored once the worker has ended).
    pub fn send(&self, c: Command) {
        let _ = self.commands.send(c);
    }

    /// Asks the worker to stop and waits for it. A worker panic comes back
    /// as its message.
    pub fn finish(self) -> Result<WorkerStats, String> {
        let _ = self.commands.send(Command::Quit);
        self.join.join().map_err(|p| panic_message(&*p))
    }
}

/// The text of a panic payload.
pub fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Starts a worker on `cfg`. The first snapshot says whether the preset
/// built; a build error is shown as a failed run, not lost.
pub fn spawn(cfg: WorkerConfig) -> WorkerHandle {
    spawn_on(cfg, None)
}

/// Starts a worker on `run` (already built from `cfg.preset`, perhaps
/// advanced), or on a new build of the preset.
pub fn spawn_on(cfg: WorkerConfig, run: Option<Run>) -> WorkerHandle {
    let (commands, rx) = unbounded();
    let (tx, snapshots) = latest::channel();
    let join = std::thread::Builder::new()
        .name(THREAD.into())
        .spawn(move || {
            let tx2 = tx.clone_sender();
            let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(move || {
                let mut w = Worker::new(cfg, rx, tx, run);
                w.main();
                w.stats
            }));
            match result {
                Ok(stats) => stats,
                Err(p) => {
                    let msg = panic_message(&*p);
                    let _ = tx2.send(Snapshot {
                        sample: u64::MAX,
                        events: vec![Event {
                            kind: EventKind::Error,
                            text: format!("the worker panicked: {msg}"),
                        }],
                        status: Status {
                            phase: Phase::Failed,
                            ..Status::default()
                        },
                        ..Snapshot::default()
                    });
                    std::panic::resume_unwind(p)
                }
            }
        })
        .expect("the worker thread starts");
    WorkerHandle {
        commands,
        snapshots,
        join,
    }
}

struct Worker {
    cfg: WorkerConfig,
    preset: Preset,
    run: Option<Run>,
    rx: Receiver<Command>,
    tx: LatestSender<Snapshot>,
    sample: u64,
    paused: bool,
    phase: Phase,
    chains: bool,
    /// CSR cycling starts with (or the one pending while cycling).
    csr: Real,
    events: Vec<Event>,
    sent_rows: usize,
    sent_events: usize,
    shape_key: Option<(usize, usize, u64)>,
    reversals: Real,
    ended: bool,
    dirty: bool,
    last_publish: Option<Instant>,
    chunk: u64,
    rate: Rate,
    stats: WorkerStats,
}

/// Steps per second over windows of half a second of running.
#[derive(Debug, Default)]
struct Rate {
    steps: u64,
    seconds: f64,
    per_s: Real,
}

impl Rate {
    fn add(&mut self, steps: u64, seconds: f64) {
        self.steps += steps;
        self.seconds += seconds;
        // The first reading at once, then one per window.
        if self.seconds > 0.5 || (self.per_s == 0.0 && self.seconds > 0.0) {
            self.per_s = self.steps as Real / self.seconds;
        }
        if self.seconds > 0.5 {
            (self.steps, self.seconds) = (0, 0.0);
        }
    }
}

/// The cyclic stage a preset asks for, or the paper's defaults at CSR 0.16.
fn cyclic_template(preset: &Preset) -> StageSpec {
    preset
        .stages
        .iter()
        .find(|s| matches!(s, StageSpec::Cyclic { .. }))
        .cloned()
        .unwrap_or_else(|| {
            toml::from_str("kind = \"cyclic\"\ncsr = 0.16")
                .expect("the default cyclic stage parses")
        })
}

fn stage_csr(s: &StageSpec) -> Real {
    match s {
        StageSpec::Cyclic { csr, .. } => *csr,
        _ => 0.16,
    }
}

impl Worker {
    fn new(
        cfg: WorkerConfig,
        rx: Receiver<Command>,
        tx: LatestSender<Snapshot>,
        run: Option<Run>,
    ) -> Worker {
        let preset = cfg.preset.clone();
        let mut w = Worker {
            csr: stage_csr(&cyclic_template(&preset)),
            paused: cfg.paused,
            chains: cfg.chains,
            cfg,
            preset,
            run: None,
            rx,
            tx,
            sample: 0,
            phase: Phase::Running,
            events: Vec::new(),
            sent_rows: 0,
            sent_events: 0,
            shape_key: None,
            reversals: 0.0,
            ended: false,
            dirty: true,
            last_publish: None,
            chunk: 100,
            rate: Rate::default(),
            stats: WorkerStats::default(),
        };
        match run {
            Some(run) => {
                w.sample = 1;
                let text = w.describe("sample", &run);
                w.run = Some(run);
                w.info(EventKind::Stage, text);
            }
            None => w.rebuild(),
        }
        w
    }

    /// `what: material, preparation, N grains`.
    fn describe(&self, what: &str, run: &Run) -> String {
        format!(
            "{what}: {}, {}, {} grains",
            self.preset.sample.material,
            preparation_name(&self.preset.preparation),
            run.sim().grains().len()
        )
    }

    fn info(&mut self, kind: EventKind, text: impl Into<String>) {
        self.events.push(Event {
            kind,
            text: text.into(),
        });
        self.dirty = true;
    }

    fn rebuild(&mut self) {
        self.sample += 1;
        self.sent_rows = 0;
        self.sent_events = 0;
        self.shape_key = None;
        self.reversals = 0.0;
        self.ended = false;
        match self.preset.build(&self.cfg.library, &self.cfg.preset_dir) {
            Ok(run) => {
                let text = self.describe("new sample", &run);
                self.run = Some(run);
                self.phase = Phase::Running;
                self.info(EventKind::Stage, text);
            }
            Err(e) => {
                self.run = None;
                self.phase = Phase::Failed;
                self.info(EventKind::Error, e.to_string());
            }
        }
    }

    fn main(&mut self) {
        loop {
            loop {
                match self.rx.try_recv() {
                    Ok(Command::Quit) => return,
                    Ok(c) => self.handle(c),
                    Err(crossbeam_channel::TryRecvError::Empty) => break,
                    Err(crossbeam_channel::TryRecvError::Disconnected) => return,
                }
            }
            if self.active() {
                self.advance(None);
                let due = self
                    .last_publish
                    .is_none_or(|t| t.elapsed().as_secs_f64() >= 1.0 / self.cfg.fps);
                if due {
                    self.publish();
                }
            } else {
                if self.dirty {
                    self.publish();
                }
                match self.rx.recv_timeout(Duration::from_millis(100)) {
                    Ok(Command::Quit) => return,
                    Ok(c) => self.handle(c),
                    Err(RecvTimeoutError::Timeout) => {}
                    Err(RecvTimeoutError::Disconnected) => return,
                }
            }
        }
    }

    fn active(&self) -> bool {
        !self.paused && self.phase == Phase::Running && self.run.is_some()
    }

    /// Runs `n` steps (or a chunk sized to about 10 ms) and records what
    /// happened.
    fn advance(&mut self, n: Option<u64>) {
        let Some(run) = self.run.as_mut() else {
            return;
        };
        let before = run.total_steps();
        let t0 = Instant::now();
        let result = run.advance(n.unwrap_or(self.chunk));
        let dt = t0.elapsed().as_secs_f64();
        let steps = run.total_steps() - before;
        self.stats.steps += steps;
        self.stats.running_s += dt;
        if n.is_none() {
            // Aim at 10 ms a chunk: commands are answered within a frame.
            let per_step = dt / steps.max(1) as f64;
            let want = (0.01 / per_step.max(1e-9)) as u64;
            self.chunk = want.clamp(10, 20_000);
        }
        self.rate.add(steps, dt);
        self.dirty = true;
        match result {
            Ok(RunStatus::Running) => {
                if self.phase == Phase::WaitingForIncrement {
                    self.phase = Phase::Running;
                }
            }
            Ok(RunStatus::WaitingForIncrement) => self.phase = Phase::WaitingForIncrement,
            Ok(RunStatus::Finished) => self.phase = Phase::Finished,
            Err(e) => {
                self.phase = Phase::Failed;
                self.info(EventKind::Error, format!("run stopped: {e}"));
            }
        }
        self.collect_events();
    }

    fn collect_events(&mut self) {
        let Some(run) = self.run.as_ref() else {
            return;
        };
        let mut new = Vec::new();
        for e in &run.events()[self.sent_events..] {
            let kind = if e.contains("CSR") {
                EventKind::Info
            } else {
                EventKind::Stage
            };
            new.push(Event {
                kind,
                text: e.clone(),
            });
        }
        self.sent_events = run.events().len();
        let cycles = run.cycles();
        if cycling(run) && cycles > self.reversals {
            self.reversals = cycles;
            let row = run.measure_now();
            new.push(Event {
                kind: EventKind::Reversal,
                text: format!(
                    "reversal {}: N = {:.1}, R_u = {:.3}, gamma = {:.2} %",
                    (cycles * 2.0) as u64,
                    cycles,
                    row.r_u,
                    row.gamma * 100.0
                ),
            });
        }
        if let (false, Some(l)) = (self.ended, run.liquefaction()) {
            self.ended = true;
            let text = match l.criterion.as_str() {
                "none" => format!(
                    "no liquefaction within {:.1} cycles at CSR {:.3}",
                    l.cycles, l.csr
                ),
                c => format!(
                    "liquefied ({c} criterion) after N = {:.1} cycles at CSR {:.3}",
                    l.cycles, l.csr
                ),
            };
            new.push(Event {
                kind: EventKind::Liquefaction,
                text,
            });
        }
        self.events.append(&mut new);
    }

    fn handle(&mut self, c: Command) {
        self.dirty = true;
        match c {
            Command::Quit => {}
            Command::TogglePause => {
                self.paused = !self.paused;
                let t = if self.paused { "paused" } else { "resumed" };
                self.info(EventKind::Info, t);
            }
            Command::Step(n) => {
                if !self.paused {
                    self.info(EventKind::Info, "single steps need a pause first (space)");
                } else if matches!(self.phase, Phase::Running) {
                    self.advance(Some(n));
                } else {
                    self.info(EventKind::Info, "nothing to step: the run is not running");
                }
            }
            Command::AdjustCsr(d) => self.adjust_csr(d),
            Command::NewSample(p) => {
                self.preset.preparation =
                    Preset::preparation_named(p.key()).expect("both preparations are named");
                self.rebuild();
            }
            Command::NextMaterial => {
                let now = MATERIALS
                    .iter()
                    .position(|m| m.key == self.preset.sample.material);
                let next = now.map_or(0, |k| (k + 1) % MATERIALS.len());
                self.preset.sample.material = MATERIALS[next].key.to_string();
                if matches!(self.preset.preparation, PreparationSpec::Packing { .. }) {
                    self.preset.preparation =
                        Preset::preparation_named(Preparation::Pluviation.key())
                            .expect("pluviation is named");
                }
                self.rebuild();
            }
            Command::NextIncrement => match self.run.as_mut() {
                Some(run) if self.phase == Phase::WaitingForIncrement => {
                    run.next_increment();
                    self.phase = Phase::Running;
                    // Asking for the increment is asking the physics to go on.
                    self.paused = false;
                    let t = format!(
                        "next increment: target {:.0} kPa",
                        run.current_target() / 1e3
                    );
                    self.info(EventKind::Info, t);
                }
                _ => self.info(
                    EventKind::Info,
                    "no increment is waiting (consolidation by hand pauses after each)",
                ),
            },
            Command::StartCycling => {
                let mut spec = cyclic_template(&self.preset);
                if let StageSpec::Cyclic { csr, .. } = &mut spec {
                    *csr = self.csr;
                }
                let msg = match self.run.as_mut() {
                    Some(run) => run.queue_cycling(spec),
                    None => Err("no sample".into()),
                };
                match msg {
                    Ok(t) => {
                        if self.phase == Phase::Finished {
                            self.phase = Phase::Running;
                        }
                        self.info(EventKind::Stage, format!("{t} at CSR {:.3}", self.csr));
                    }
                    Err(t) => self.info(EventKind::Info, format!("cannot cycle: {t}")),
                }
            }
            Command::ForceChains(on) => self.chains = on,
            Command::Save => self.save(),
        }
    }

    fn adjust_csr(&mut self, d: Real) {
        let Some(run) = self.run.as_mut() else {
            return;
        };
        let base = if cycling(run) {
            run.pending_csr().unwrap_or(run.csr())
        } else {
            self.csr
        };
        let new = ((base + d) * 1000.0).round() / 1000.0;
        let new = new.clamp(0.01, 2.0);
        self.csr = new;
        run.set_csr(new);
        let t = if cycling(run) {
            format!("CSR {new:.3} pending: applies at the next reversal")
        } else {
            format!("CSR {new:.3} for cycling")
        };
        self.info(EventKind::Info, t);
    }

    fn save(&mut self) {
        let Some(run) = self.run.as_ref() else {
            return self.info(EventKind::Error, "nothing to save");
        };
        let dir = self.cfg.save_dir.join(format!(
            "{}-{}-step{}",
            self.preset.sample.material,
            preparation_name(&self.preset.preparation),
            run.total_steps()
        ));
        let write = || -> std::io::Result<()> {
            std::fs::create_dir_all(&dir)?;
            let preset = toml::to_string(&self.preset).map_err(std::io::Error::other)?;
            write_atomic(&dir.join("preset.toml"), &preset)?;
            let ck = serde_json::to_string(&run.checkpoint()).map_err(std::io::Error::other)?;
            write_atomic(&dir.join("checkpoint.json"), &ck)?;
            let title = format!("{} at step {}", self.preset.name, run.total_steps());
            write_atomic(&dir.join("sample.svg"), &sample_svg(run.sim(), &title))?;
            write_atomic(
                &dir.join("history.csv"),
                &crate::io::output::history_csv(run),
            )
        };
        match write() {
            Ok(()) => {
                let t = format!(
                    "saved {} (sample.svg; `grainlab resume` continues it)",
                    dir.display()
                );
                self.info(EventKind::Info, t)
            }
            Err(e) => self.info(EventKind::Error, format!("save to {}: {e}", dir.display())),
        }
    }

    fn publish(&mut self) {
        self.dirty = false;
        self.last_publish = Some(Instant::now());
        let mut snap = Snapshot {
            sample: self.sample,
            events: std::mem::take(&mut self.events),
            ..Snapshot::default()
        };
        let chains = self.chains;
        let phase = if self.paused && self.phase == Phase::Running {
            Phase::Paused
        } else {
            self.phase
        };
        if let Some(run) = self.run.as_ref() {
            let sim = run.sim();
            let key = (
                sim.grains().len(),
                sim.disks().len(),
                sim.disks().radius.iter().sum::<Real>().to_bits(),
            );
            if self.shape_key != Some(key) {
                self.shape_key = Some(key);
                snap.shapes = Some(Arc::new(Shapes::of(sim)));
            }
            snap.poses = snapshot::poses(sim);
            snap.walls = sim.walls().map(|w| w.pos);
            if chains {
                snap.chains = Some(snapshot::chains(sim, CHAIN_LIMIT));
                self.stats.chain_copies += 1;
            }
            snap.rows = run.history()[self.sent_rows.min(run.history().len())..].to_vec();
            self.sent_rows = run.history().len();
            snap.status = self.status(run, phase);
        } else {
            snap.status = Status {
                material: self.preset.sample.material.clone(),
                preparation: preparation_name(&self.preset.preparation).into(),
                phase,
                ..Status::default()
            };
        }
        self.stats.snapshots += 1;
        let _ = self.tx.send(snap);
    }

    fn status(&self, run: &Run, phase: Phase) -> Status {
        let sim = run.sim();
        let row = run.measure_now();
        let cyc = run
            .stages()
            .iter()
            .find(|s| matches!(s, StageSpec::Cyclic { .. }));
        let (ru_limit, strain_limit) = match cyc {
            Some(StageSpec::Cyclic {
                ru_limit,
                strain_limit,
                ..
            }) => (*ru_limit, *strain_limit),
            _ => (0.9, 0.15),
        };
        let is_cycling = cycling(run);
        Status {
            material: self.preset.sample.material.clone(),
            preparation: preparation_name(&self.preset.preparation).into(),
            stage: run
                .stages()
                .get(run.current())
                .map_or("done", |s| s.name())
                .into(),
            stage_index: (run.current() + 1).min(run.stages().len()),
            stages: run.stages().len(),
            progress: run.stage_progress(),
            plan: run.plan(),
            e: measure::void_ratio(sim).unwrap_or(Real::NAN),
            z: measure::coordination(sim).z,
            p: row.p,
            q: row.q,
            r_u: row.r_u,
            gamma: if is_cycling { row.gamma } else { 0.0 },
            cycle: run.cycles(),
            csr: if is_cycling { run.csr() } else { self.csr },
            pending_csr: if is_cycling { run.pending_csr() } else { None },
            p0: run.p0(),
            ru_limit,
            strain_limit,
            dt: sim.dt(),
            steps_per_s: self.rate.per_s,
            time: run.total_time(),
            steps: run.total_steps(),
            grains: sim.grains().len(),
            phase,
            cycling: is_cycling,
        }
    }
}

fn cycling(run: &Run) -> bool {
    matches!(
        run.stages().get(run.current()),
        Some(StageSpec::Cyclic { .. })
    )
}

fn preparation_name(p: &PreparationSpec) -> &'static str {
    match p {
        PreparationSpec::Pluviation { .. } => "pluviation",
        PreparationSpec::Compaction { .. } => "compaction",
        PreparationSpec::Packing { .. } => "packing",
    }
}
