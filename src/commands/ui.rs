//! `grainlab ui`: the lab console on a preset, and `--bench`, which
//! measures what the console costs the physics and the link.

use super::Fail;
use crate::cli::UiArgs;
use grainlab::io::preset::{Preset, DEFAULT_PRESET};
use grainlab::live::{self, WorkerConfig};
use grainlab::protocol::{Run, StageSpec};
use grainlab::shapes::library;
use grainlab::ui::console::{self, Counting};
use grainlab::ui::{theme, App};
use ratatui::backend::CrosstermBackend;
use ratatui::layout::Rect;
use ratatui::{Terminal, TerminalOptions, Viewport};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// `grainlab ui`.
pub fn ui(a: UiArgs) -> Result<(), Fail> {
    let arg = a.preset.unwrap_or_else(|| PathBuf::from(DEFAULT_PRESET));
    let (mut preset, preset_dir) = Preset::open(&arg)?;
    preset.allow_large(a.allow_large);
    let lib = library::library_dir(a.library.as_deref())?;
    // Consolidation by hand opens paused, so the class sees the first step.
    let paused = a.paused || preset.consolidation.as_ref().is_some_and(|c| c.by_hand);
    let cfg = WorkerConfig {
        preset,
        library: lib,
        preset_dir,
        fps: a.fps,
        save_dir: a.save_dir,
        paused,
        chains: a.chains,
    };
    if let Some(seconds) = a.bench {
        return bench(cfg, seconds);
    }
    // Build once here, so a preset that cannot be built is a plain error
    // (exit code 2) before the screen changes.
    let run = cfg.preset.build(&cfg.library, &cfg.preset_dir)?;
    use std::io::IsTerminal;
    if !(std::io::stdin().is_terminal() && std::io::stdout().is_terminal()) {
        return Err(Fail::Input(format!(
            "the console needs a terminal (stdin and stdout are not one); headless: grainlab run {} --out DIR",
            arg.display()
        )));
    }
    let color = !theme::no_color_env();
    let r = console::run_on(cfg, Some(run), color).map_err(Fail::Run)?;
    note!(
        "grainlab console: {:.1} s, {} frames, {:.1} KB/s to the terminal; physics {:.0} steps/s over {} steps",
        r.seconds,
        r.frames,
        r.bytes_per_s() / 1e3,
        r.steps_per_s,
        r.steps
    );
    Ok(())
}

/// Runs the preset headless until it cycles (or ends), then `seconds` each
/// headless, with the console at 120×40, and with the console showing
/// force chains, from that same state.
fn bench(mut cfg: WorkerConfig, seconds: f64) -> Result<(), Fail> {
    // Held in cycling past the liquefaction criteria, so that every
    // measurement window is spent cycling.
    for s in cfg.preset.stages.iter_mut() {
        if let StageSpec::Cyclic(c) = s {
            (c.max_cycles, c.ru_limit, c.strain_limit) = (1e5, 1.0, 0.99);
        }
    }
    if !cfg
        .preset
        .stages
        .iter()
        .any(|s| matches!(s, StageSpec::Cyclic(_)))
    {
        return Err(Fail::Input(format!(
            "{}: --bench needs a preset with a cyclic stage",
            cfg.preset.name
        )));
    }
    let build = || cfg.preset.build(&cfg.library, &cfg.preset_dir);
    let mut run = build()?;
    let t0 = Instant::now();
    while !matches!(run.current_stage(), Some(StageSpec::Cyclic(_)) | None) {
        run.advance(10_000).map_err(|e| Fail::Run(e.to_string()))?;
    }
    let start = run.checkpoint();
    let cycling = run.current() < run.stages().len();
    say!(
        "{}: {} grains, {} at step {} after {:.1} s",
        cfg.preset.name,
        run.sim().grains().len(),
        if cycling { "cycling" } else { "finished" },
        run.total_steps(),
        t0.elapsed().as_secs_f64()
    );
    let material = cfg.preset.material(&cfg.library)?;
    let restore = || Run::restore(start.clone(), material.clone());
    // Rounds of the three windows, each from the same state, so that a
    // machine whose load changes during the bench shows it as spread
    // between rounds instead of as a bias of one mode; each compared with
    // its own round's headless window. Every rate is the steps done over
    // the window's wall time.
    const ROUNDS: usize = 5;
    let mut rates = [[0.0; ROUNDS]; 3];
    let mut bytes_per_s = [[0.0; ROUNDS]; 2];
    let mut frames = [[0u64; ROUNDS]; 2];
    for r in 0..ROUNDS {
        // Each round in another order, so that a drift of the machine
        // within a round favours no mode.
        for m in (0..3).map(|k| (k + r) % 3) {
            if m == 0 {
                let mut run = restore()?;
                let (t, s0) = (Instant::now(), run.total_steps());
                while t.elapsed().as_secs_f64() < seconds {
                    match run.advance(1000).map_err(|e| Fail::Run(e.to_string()))? {
                        grainlab::protocol::Status::Running => {}
                        _ => break,
                    }
                }
                rates[0][r] = (run.total_steps() - s0) as f64 / t.elapsed().as_secs_f64();
                continue;
            }
            let (k, chains) = (m - 1, m == 2);
            let run = restore()?;
            let mut c = cfg.clone();
            c.chains = chains;
            c.paused = false;
            let out = Counting::new(std::io::sink());
            let bytes = out.bytes.clone();
            let mut terminal = Terminal::with_options(
                CrosstermBackend::new(out),
                TerminalOptions {
                    viewport: Viewport::Fixed(Rect::new(0, 0, 120, 40)),
                },
            )
            .map_err(|e| Fail::Run(e.to_string()))?;
            let mut app = App::new(true, chains);
            let t = Instant::now();
            let handle = live::spawn_on(c, Some(run));
            frames[k][r] = console::frame_loop(
                &mut terminal,
                &handle,
                &mut app,
                cfg.fps,
                Some(t + Duration::from_secs_f64(seconds)),
                |wait| {
                    std::thread::sleep(wait);
                    Ok(None)
                },
            )
            .map_err(|e| Fail::Run(e.to_string()))?;
            let stats = handle.finish().map_err(Fail::Run)?;
            let secs = t.elapsed().as_secs_f64();
            rates[k + 1][r] = stats.steps as f64 / secs;
            bytes_per_s[k][r] = bytes.load(std::sync::atomic::Ordering::Relaxed) as f64 / secs;
        }
    }
    let range = |x: &[f64]| {
        let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = x.iter().copied().fold(0.0, f64::max);
        (lo, hi)
    };
    let median = |x: &[f64]| {
        let mut v = x.to_vec();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (lo, hi) = range(&rates[0]);
    say!(
        "{ROUNDS} rounds of {seconds} s windows from the same state; rates are steps over wall time"
    );
    say!("headless:          {lo:>8.0}–{hi:<8.0} steps/s");
    for (k, name) in ["console", "console + chains"].into_iter().enumerate() {
        // Each round's console window against that round's headless one.
        let ratio: Vec<f64> = (0..ROUNDS)
            .map(|r| 100.0 * rates[k + 1][r] / rates[0][r])
            .collect();
        let (rl, rh) = range(&ratio);
        let rm = median(&ratio);
        let (bl, bh) = range(&bytes_per_s[k]);
        let (fl, fh) = (
            frames[k].iter().min().copied().unwrap_or(0),
            frames[k].iter().max().copied().unwrap_or(0),
        );
        say!(
            "{name:<17}: {rm:.1} % of headless (rounds {rl:.1}–{rh:.1} %), {fl}–{fh} frames at {} fps, {:.1}–{:.1} KB/s",
            cfg.fps,
            bl / 1e3,
            bh / 1e3
        );
    }
    Ok(())
}
