//! Contract: the worker behind the console.
//! * The latest-wins channel never blocks the sender, hands the receiver
//!   the newest snapshot, and loses no history rows or events on the way.
//! * Pause, single steps, CSR changes, by-hand increments, starting cycling,
//!   a new sample and a save do what the keys promise.
//! * Force chains are copied only while shown; shapes go once per sample.
//! * A run that fails, or a preset that cannot be built, is shown as a
//!   failed run with its message, not lost.

use grainlab::io::preset::Preset;
use grainlab::live::latest::{self, Merge};
use grainlab::live::{self, Command, EventKind, Phase, Preparation, Snapshot, WorkerConfig};
use grainlab::protocol::HistoryRow;
use grainlab::ui::App;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn lib() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/shape_library"))
}

/// A 2 mm box of circles, compacted to 40 kPa.
fn preset(extra: &str, by_hand: bool) -> Preset {
    with_preparation("method = \"compaction\"\nmax_cycles = 0", extra, by_hand)
}

/// A 2 mm box of circles, pluviated and consolidated to 40 kPa.
fn pluviated(extra: &str, by_hand: bool) -> Preset {
    with_preparation("method = \"pluviation\"", extra, by_hand)
}

fn with_preparation(preparation: &str, extra: &str, by_hand: bool) -> Preset {
    let text = format!(
        r#"
name = "worker test"
seed = 3
[sample]
material = "circles"
width = 2e-3
height = 2e-3
[preparation]
{preparation}
[consolidation]
p0 = 40e3
increment = 20e3
by_hand = {by_hand}
{extra}
[output]
record_every = 50
"#
    );
    Preset::parse(&text, Path::new("worker.toml")).unwrap()
}

fn config(preset: Preset, paused: bool, save: &Path) -> WorkerConfig {
    WorkerConfig {
        preset,
        library: lib(),
        preset_dir: PathBuf::from("."),
        fps: 50.0,
        save_dir: save.to_path_buf(),
        paused,
        chains: false,
    }
}

/// Feeds snapshots into `app` until `done` holds, or panics after 60 s.
fn wait(h: &live::WorkerHandle, app: &mut App, what: &str, done: impl Fn(&App) -> bool) {
    let t = Instant::now();
    loop {
        if let Some(s) = h.snapshots.recv_timeout(Duration::from_millis(50)).unwrap() {
            app.absorb(s);
        }
        if done(app) {
            return;
        }
        assert!(
            t.elapsed() < Duration::from_secs(600),
            "timed out waiting for {what}; status {:?}; log {:?}",
            app.status,
            app.log
        );
    }
}

fn logged(app: &App, text: &str) -> bool {
    app.log.iter().any(|e| e.text.contains(text))
}

fn row(step: u64) -> HistoryRow {
    HistoryRow {
        step,
        time: 0.0,
        stage: "x".into(),
        cycle: 0.0,
        eps_x: 0.0,
        eps_y: 0.0,
        gamma: 0.0,
        sigma_x: 0.0,
        sigma_y: 0.0,
        p: 1.0,
        q: 0.0,
        u: 0.0,
        r_u: 0.0,
        e: 0.0,
        z: 0.0,
        ubf: 0.0,
        ke: 0.0,
        dt: 0.0,
        csr: 0.0,
        ..HistoryRow::default()
    }
}

#[test]
fn latest_wins_keeps_rows_and_events() {
    let (tx, rx) = latest::channel::<Snapshot>();
    let t = Instant::now();
    for k in 0..10_000u64 {
        let mut s = Snapshot {
            sample: 1,
            rows: vec![row(k)],
            ..Snapshot::default()
        };
        s.status.steps = k;
        if k == 0 {
            s.shapes = Some(Default::default());
        }
        tx.send(s).unwrap();
    }
    assert!(t.elapsed() < Duration::from_secs(600), "the sender blocked");
    let s = rx.try_recv().unwrap().expect("a snapshot waits");
    assert_eq!(s.status.steps, 9_999, "the newest snapshot wins");
    let steps: Vec<u64> = s.rows.iter().map(|r| r.step).collect();
    assert_eq!(
        steps,
        (0..10_000).collect::<Vec<_>>(),
        "no row lost, in order"
    );
    assert!(s.shapes.is_some(), "shapes of the first snapshot are kept");
    assert!(rx.try_recv().unwrap().is_none(), "one slot");
}

#[test]
fn a_snapshot_of_a_new_sample_drops_the_old_rows_not_the_events() {
    let mut new = Snapshot {
        sample: 2,
        ..Snapshot::default()
    };
    let old = Snapshot {
        sample: 1,
        rows: vec![row(1)],
        events: vec![live::Event {
            kind: EventKind::Info,
            text: "old".into(),
        }],
        ..Snapshot::default()
    };
    new.absorb(old);
    assert!(new.rows.is_empty());
    assert_eq!(new.events.len(), 1);
}

/// Steps a paused worker 2000 at a time until `done` holds.
fn step_until(h: &live::WorkerHandle, app: &mut App, what: &str, done: impl Fn(&App) -> bool) {
    for _ in 0..400 {
        if done(app) {
            return;
        }
        let steps = app.status.steps;
        h.send(Command::Step(2000));
        wait(h, app, what, |a| {
            a.status.steps > steps || a.status.phase != Phase::Paused
        });
    }
    panic!("never reached {what}: {:?}", app.status);
}

#[test]
fn pause_step_csr_and_cycling() {
    let dir = tempfile::tempdir().unwrap();
    let h = live::spawn(config(
        preset(
            "[[stage]]\nkind = \"cyclic\"\ncsr = 0.1\nmax_cycles = 3",
            false,
        ),
        true,
        dir.path(),
    ));
    let mut app = App::new(true, false);
    wait(&h, &mut app, "the first snapshot", |a| a.shapes.is_some());
    assert_eq!(app.status.phase, Phase::Paused);
    assert_eq!(app.status.steps, 0, "a paused worker does not step");
    assert!(app.chains.is_none(), "no force chains unless shown");
    h.send(Command::Step(1));
    wait(&h, &mut app, "one step", |a| a.status.steps == 1);
    h.send(Command::Step(100));
    wait(&h, &mut app, "a hundred steps", |a| a.status.steps == 101);
    h.send(Command::AdjustCsr(0.01));
    wait(&h, &mut app, "the CSR change", |a| {
        (a.status.csr.unwrap() - 0.11).abs() < 1e-12
    });
    assert!(
        app.status.pending_csr.is_none(),
        "not cycling: nothing pending"
    );
    h.send(Command::ForceChains(true));
    step_until(&h, &mut app, "force chains", |a| {
        a.chains.as_ref().is_some_and(|c| !c.is_empty())
    });
    let chains = app.chains.as_ref().unwrap();
    assert!(chains.len() <= live::worker::CHAIN_LIMIT);
    let strongest = chains.iter().map(|c| c.strength).fold(0.0, f64::max);
    assert!(
        (strongest - 1.0).abs() < 1e-12,
        "strength is relative to the strongest"
    );
    h.send(Command::ForceChains(false));
    step_until(&h, &mut app, "cycling", |a| a.status.cycling);
    assert!(app.chains.is_none(), "chains off: none sent");
    assert!(
        (app.status.csr.unwrap() - 0.11).abs() < 1e-12,
        "cycling starts at the new CSR"
    );
    h.send(Command::AdjustCsr(0.01));
    wait(&h, &mut app, "a pending CSR", |a| {
        a.status.pending_csr.is_some()
    });
    assert!((app.status.pending_csr.unwrap() - 0.12).abs() < 1e-12);
    assert!(
        (app.status.csr.unwrap() - 0.11).abs() < 1e-12,
        "not before the reversal"
    );
    step_until(&h, &mut app, "the change at a reversal", |a| {
        logged(a, "0.110 -> 0.120")
    });
    assert!(app.log.iter().any(|e| e.kind == EventKind::Reversal));
    h.send(Command::TogglePause);
    wait(&h, &mut app, "the end", |a| {
        a.status.phase == Phase::Finished
    });
    assert!(
        app.log.iter().any(|e| e.kind == EventKind::Liquefaction),
        "how cycling ended is logged"
    );
    // After the test the status shows the CSR that ran, not the preset's.
    assert!(
        (app.status.csr.unwrap() - 0.12).abs() < 1e-12,
        "the CSR that ran: {:?}",
        app.status.csr
    );
    assert!(
        !app.status.plan.contains("(u)"),
        "a cycled sample is not offered cycling: {}",
        app.status.plan
    );
    assert!(
        app.path.len() > 10,
        "the stress path arrived: {}",
        app.path.len()
    );
    let stats = h.finish().unwrap();
    assert!(stats.chain_copies > 0 && stats.chain_copies < stats.snapshots);
}

#[test]
fn shapes_go_once_and_chains_only_when_shown() {
    let dir = tempfile::tempdir().unwrap();
    let h = live::spawn(config(pluviated("", false), true, dir.path()));
    let mut app = App::new(true, false);
    let mut with_shapes = 0;
    let mut snapshots = 0;
    for k in 0..20 {
        h.send(Command::Step(20));
        let t = Instant::now();
        while app.status.steps < 20 * (k + 1) {
            if let Some(s) = h.snapshots.recv_timeout(Duration::from_millis(50)).unwrap() {
                assert!(s.chains.is_none(), "no chains unless shown");
                with_shapes += s.shapes.is_some() as u32;
                snapshots += 1;
                app.absorb(s);
            }
            assert!(t.elapsed() < Duration::from_secs(600), "{:?}", app.status);
        }
    }
    assert_eq!(app.status.stage, "pluviate");
    assert_eq!(with_shapes, 1, "shapes once in {snapshots} snapshots");
    assert_eq!(app.poses.len(), app.status.grains, "poses every time");
    let stats = h.finish().unwrap();
    assert_eq!(stats.chain_copies, 0);
}

#[test]
fn consolidation_by_hand_waits_for_each_increment() {
    let dir = tempfile::tempdir().unwrap();
    let h = live::spawn(config(pluviated("", true), true, dir.path()));
    let mut app = App::new(true, false);
    wait(&h, &mut app, "the first snapshot", |a| a.status.stages > 0);
    assert!(
        app.status.plan.contains("each started by hand (i)"),
        "{}",
        app.status.plan
    );
    h.send(Command::TogglePause);
    // The first increment waits for i too, nothing loaded yet.
    wait(&h, &mut app, "the first increment waiting", |a| {
        a.status.phase == Phase::WaitingForIncrement
    });
    assert!(
        app.status
            .plan
            .contains("first increment: servo walls to 20 kPa of 40"),
        "the first increment is said: {}",
        app.status.plan
    );
    assert_eq!(app.status.p0, 0.0, "not consolidated");
    let steps = app.status.steps;
    std::thread::sleep(Duration::from_millis(300));
    while let Some(s) = h.snapshots.try_recv().unwrap() {
        app.absorb(s);
    }
    assert_eq!(app.status.steps, steps, "waiting for i means not stepping");
    h.send(Command::NextIncrement);
    wait(&h, &mut app, "the first increment held", |a| {
        a.status.phase == Phase::WaitingForIncrement && a.status.plan.contains("from 20 to 40 kPa")
    });
    assert!(
        (app.status.p - 20e3).abs() < 0.02 * 20e3,
        "held at 20 kPa: {}",
        app.status.p
    );
    let steps = app.status.steps;
    std::thread::sleep(Duration::from_millis(300));
    while let Some(s) = h.snapshots.try_recv().unwrap() {
        app.absorb(s);
    }
    assert_eq!(app.status.steps, steps, "waiting means not stepping");
    h.send(Command::NextIncrement);
    wait(&h, &mut app, "the end", |a| {
        a.status.phase == Phase::Finished
    });
    assert!((app.status.p0 - 40e3).abs() < 1e-9);
    assert_eq!(app.status.csr, None, "no cyclic stage: no CSR shown");
    assert!(
        app.status.plan.contains("cycle it at CSR 0.160 (u"),
        "the plan says at which CSR u would cycle: {}",
        app.status.plan
    );
    h.finish().unwrap();
}

#[test]
fn start_cycling_after_a_preset_without_a_cyclic_stage() {
    let dir = tempfile::tempdir().unwrap();
    // Paused and stepped by hand: running free, a short cyclic stage could
    // end before the second request arrives.
    let h = live::spawn(config(preset("", false), true, dir.path()));
    let mut app = App::new(true, false);
    h.send(Command::StartCycling);
    wait(&h, &mut app, "cycling queued", |a| {
        logged(a, "undrained cycling queued")
    });
    step_until(&h, &mut app, "cycling", |a| a.status.cycling);
    h.send(Command::StartCycling);
    wait(&h, &mut app, "a refusal", |a| {
        logged(a, "cannot cycle: already cycling")
    });
    h.finish().unwrap();
}

#[test]
fn new_sample_material_and_save() {
    let dir = tempfile::tempdir().unwrap();
    let h = live::spawn(config(preset("", false), true, dir.path()));
    let mut app = App::new(true, false);
    wait(&h, &mut app, "the first sample", |a| {
        a.sample == 1 && a.shapes.is_some()
    });
    h.send(Command::NextMaterial);
    wait(&h, &mut app, "a glass-bead sample", |a| {
        a.sample == 2 && a.status.material == "glass_beads"
    });
    h.send(Command::NewSample(Preparation::Pluviation));
    wait(&h, &mut app, "a pluviated sample", |a| {
        a.sample == 3 && a.status.preparation == "pluviation" && a.status.stage == "pluviate"
    });
    h.send(Command::Step(10));
    h.send(Command::Save);
    wait(&h, &mut app, "the save", |a| logged(a, "saved"));
    let saved: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(saved.len(), 1, "{saved:?}");
    for f in [
        "preset.toml",
        "checkpoint.json",
        "sample.svg",
        "history.csv",
    ] {
        assert!(
            saved[0].join(f).exists(),
            "{f} missing in {}",
            saved[0].display()
        );
    }
    let back = Preset::read(&saved[0].join("preset.toml")).unwrap();
    assert_eq!(back.sample.material, "glass_beads");
    assert!(
        // No cyclic stage: no CSR to name.
        back.name
            .starts_with("glass_beads, pluviation: saved from the console at step"),
        "the saved preset names what was saved, not the preset opened: {}",
        back.name
    );
    h.finish().unwrap();
}

#[test]
fn failures_are_shown_not_lost() {
    let dir = tempfile::tempdir().unwrap();
    // Twice the critical time step blows up within steps.
    let h = live::spawn(config(
        preset("[engine]\ndt = { factor = 2.0 }", false),
        false,
        dir.path(),
    ));
    let mut app = App::new(true, false);
    wait(&h, &mut app, "the failure", |a| {
        a.status.phase == Phase::Failed
    });
    assert!(
        app.log
            .iter()
            .any(|e| e.kind == EventKind::Error && e.text.contains("run stopped")),
        "{:?}",
        app.log
    );
    h.finish().unwrap();
    // A preset whose material does not exist cannot be built.
    let mut p = preset("", false);
    p.sample.material = "no_such_sand".into();
    let h = live::spawn(config(p, false, dir.path()));
    let mut app = App::new(true, false);
    wait(&h, &mut app, "the build error", |a| {
        a.status.phase == Phase::Failed
    });
    assert!(logged(&app, "no_such_sand"), "{:?}", app.log);
    h.finish().unwrap();
}

#[test]
fn run_to_the_next_reversal_and_to_the_end_of_a_stage_then_pause() {
    let dir = tempfile::tempdir().unwrap();
    let h = live::spawn(config(
        preset(
            "[[stage]]\nkind = \"cyclic\"\ncsr = 0.05\nmax_cycles = 5",
            false,
        ),
        true,
        dir.path(),
    ));
    let mut app = App::new(true, false);
    wait(&h, &mut app, "the first snapshot", |a| a.status.stages > 0);
    assert_eq!(app.status.phase, Phase::Paused);
    let first = app.status.stage_index;
    h.send(Command::RunToStageEnd);
    wait(&h, &mut app, "the end of the first stage", |a| {
        logged(a, "paused at the end of stage 1")
    });
    wait(&h, &mut app, "paused", |a| a.status.phase == Phase::Paused);
    assert_eq!(app.status.stage_index, first + 1, "stopped between stages");
    // From before cycling: the first reversal of the cyclic stage ahead.
    h.send(Command::RunToReversal);
    wait(&h, &mut app, "the first reversal", |a| {
        logged(a, "paused at reversal 1 (N = 0.5)")
    });
    wait(&h, &mut app, "paused", |a| a.status.phase == Phase::Paused);
    assert!(app.status.cycling);
    assert!(
        (app.status.cycle - 0.5).abs() < 1e-12,
        "N = 0.5 at the reversal"
    );
    h.send(Command::RunToReversal);
    wait(&h, &mut app, "the second reversal", |a| {
        logged(a, "paused at reversal 2 (N = 1.0)")
    });
    wait(&h, &mut app, "paused", |a| a.status.phase == Phase::Paused);
    assert!(
        (app.status.cycle - 1.0).abs() < 1e-12,
        "{}",
        app.status.cycle
    );
    // Exactly at the reversal: the last row is the reversal's.
    assert_eq!(
        app.log
            .iter()
            .filter(|e| e.kind == EventKind::Reversal)
            .count(),
        2
    );
    h.finish().unwrap();
}

#[test]
fn slow_motion_keeps_to_its_pace_and_no_reversal_without_cycling() {
    let dir = tempfile::tempdir().unwrap();
    let h = live::spawn(config(preset("", false), true, dir.path()));
    let mut app = App::new(true, false);
    wait(&h, &mut app, "the first snapshot", |a| a.status.stages > 0);
    assert_eq!(app.status.pace, None, "full speed by default");
    for _ in 0..live::PACES.len() + 2 {
        h.send(Command::Pace(1));
    }
    let slowest = live::PACES[live::PACES.len() - 1].unwrap();
    wait(&h, &mut app, "the slowest pace", |a| {
        a.status.pace == Some(slowest)
    });
    h.send(Command::TogglePause);
    wait(&h, &mut app, "some steps", |a| a.status.steps >= 2);
    // The pace bounds simulated time by wall time (a slow machine only
    // makes it fall behind, never run ahead).
    let (t0, wall) = (app.status.time, Instant::now());
    wait(&h, &mut app, "more steps", |a| a.status.steps >= 6);
    let (dt_sim, dt_wall) = (app.status.time - t0, wall.elapsed().as_secs_f64());
    assert!(
        dt_sim <= slowest * dt_wall + 2.0 * app.status.dt,
        "{dt_sim} s simulated in {dt_wall} s at {slowest}× real time"
    );
    // Paused first: at full speed this small run could end before the
    // request arrives, and an ended run refuses it for another reason.
    h.send(Command::TogglePause);
    wait(&h, &mut app, "paused", |a| a.status.phase == Phase::Paused);
    h.send(Command::Pace(-100));
    wait(&h, &mut app, "full speed again", |a| {
        a.status.pace.is_none()
    });
    assert_eq!(app.status.csr, None, "no cyclic test, no CSR");
    h.send(Command::RunToReversal);
    wait(&h, &mut app, "a refusal", |a| {
        logged(a, "no load reversal ahead")
    });
    h.finish().unwrap();
}
