//! The console's terminal loop: raw mode and the alternate screen, restored
//! on quit, on panic and on worker errors; keys to commands; a redraw at
//! most `fps` times a second, only when something changed. Counts the bytes
//! written to the terminal, so their rate over SSH can be reported.

use super::app::App;
use super::keys::{action, Action};
use super::layout::draw;
use crate::live::{self, Command, WorkerConfig};
use crossterm::event::{self, Event as TermEvent};
use crossterm::execute;
use crossterm::terminal::{self, EnterAlternateScreen, LeaveAlternateScreen};
use ratatui::backend::CrosstermBackend;
use ratatui::Terminal;
use std::io::{self, Write};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// A writer that counts what passes through it.
pub struct Counting<W> {
    inner: W,
    /// Bytes written so far.
    pub bytes: Arc<AtomicU64>,
}

impl<W: Write> Counting<W> {
    /// Counts what goes to `inner`.
    pub fn new(inner: W) -> Counting<W> {
        Counting {
            inner,
            bytes: Arc::new(AtomicU64::new(0)),
        }
    }
}

impl<W: Write> Write for Counting<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.bytes.fetch_add(n as u64, Ordering::Relaxed);
        Ok(n)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

/// What a console session measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsoleReport {
    /// Seconds the console was open.
    pub seconds: f64,
    /// Frames drawn.
    pub frames: u64,
    /// Bytes written to the terminal.
    pub bytes: u64,
    /// Physics steps per second while running.
    pub steps_per_s: f64,
    /// Steps run.
    pub steps: u64,
}

impl ConsoleReport {
    /// Bytes per second written to the terminal.
    pub fn bytes_per_s(&self) -> f64 {
        self.bytes as f64 / self.seconds.max(1e-9)
    }
}

/// Puts the terminal back: raw mode off, main screen, cursor shown.
pub fn restore_terminal() {
    let _ = terminal::disable_raw_mode();
    let _ = execute!(io::stdout(), LeaveAlternateScreen, crossterm::cursor::Show);
}

/// The console's frame loop on any backend, fed by `handle`: used by the
/// terminal and by the console benchmark. Returns when the user quits or
/// `until` passes; `poll` waits for input up to the given time and returns
/// the actions it read.
pub fn frame_loop<B: ratatui::backend::Backend>(
    terminal: &mut Terminal<B>,
    handle: &live::WorkerHandle,
    app: &mut App,
    fps: f64,
    until: Option<Instant>,
    mut poll: impl FnMut(Duration) -> io::Result<Option<Vec<Action>>>,
) -> io::Result<u64> {
    let frame = Duration::from_secs_f64(1.0 / fps);
    let mut frames = 0;
    let mut dirty = true;
    let mut next = Instant::now();
    loop {
        if until.is_some_and(|t| Instant::now() >= t) {
            return Ok(frames);
        }
        let wait = next.saturating_duration_since(Instant::now());
        // Any input, a resize included, means a redraw.
        if let Some(actions) = poll(wait)? {
            dirty = true;
            for a in actions {
                if app.show_help {
                    app.show_help = false;
                    continue;
                }
                match a {
                    Action::Quit => return Ok(frames),
                    Action::Send(c) => handle.send(c),
                    Action::ToggleChains => {
                        app.show_chains = !app.show_chains;
                        handle.send(Command::ForceChains(app.show_chains));
                    }
                    Action::Pan(x, y) => app.pan_by(x, y),
                    Action::Zoom(z) => app.zoom_by(z),
                    Action::ToggleHelp => app.show_help = true,
                    Action::ToggleEpView => app.show_e_p = !app.show_e_p,
                    Action::Unbound => {}
                }
            }
        }
        if Instant::now() >= next {
            if draw_frame(terminal, handle, app, dirty)? {
                frames += 1;
            }
            dirty = false;
            next = Instant::now() + frame;
        }
    }
}

/// One frame: the newest snapshot in, a redraw if it or `dirty` changed
/// anything. Returns whether it drew.
fn draw_frame<B: ratatui::backend::Backend>(
    terminal: &mut Terminal<B>,
    handle: &live::WorkerHandle,
    app: &mut App,
    dirty: bool,
) -> io::Result<bool> {
    let fresh = match handle.snapshots.try_recv() {
        Ok(Some(s)) => {
            app.absorb(s);
            true
        }
        Ok(None) => false,
        Err(_) => {
            app.worker_ended("the worker stopped; q quits".into());
            true
        }
    };
    if !(dirty || fresh) {
        return Ok(false);
    }
    terminal
        .draw(|f| draw(f, app))
        .map_err(|e| io::Error::other(e.to_string()))?;
    Ok(true)
}

/// Runs the console on the terminal until the user quits, on `run` (built
/// from `cfg.preset`) or a new build of the preset.
pub fn run_on(
    cfg: WorkerConfig,
    run: Option<crate::protocol::Run>,
    color: bool,
) -> Result<ConsoleReport, String> {
    let fps = cfg.fps;
    let chains = cfg.chains;
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        // The worker's panics (and its engine team's, which are resumed in
        // the worker) are caught and shown in the console; any other leaves
        // the console, so the terminal comes back first.
        let name = std::thread::current().name().unwrap_or("").to_owned();
        if name != live::worker::THREAD && !name.starts_with(crate::team::THREAD_PREFIX) {
            restore_terminal();
            hook(info);
        }
    }));
    terminal::enable_raw_mode().map_err(|e| format!("cannot put the terminal in raw mode: {e}"))?;
    let out = Counting::new(io::stdout());
    let bytes = out.bytes.clone();
    let started = Instant::now();
    let result = (|| -> Result<(u64, live::WorkerHandle), String> {
        let mut out = out;
        execute!(out, EnterAlternateScreen, crossterm::cursor::Hide).map_err(|e| e.to_string())?;
        let mut terminal = Terminal::new(CrosstermBackend::new(out)).map_err(|e| e.to_string())?;
        let handle = live::spawn_on(cfg, run);
        let mut app = App::new(color, chains);
        // The end-to-end test's way to check that a panic puts the
        // terminal back: set, the console panics at its first input poll.
        let panic_test = std::env::var_os("GRAINLAB_TEST_PANIC").is_some();
        let frames = frame_loop(&mut terminal, &handle, &mut app, fps, None, |wait| {
            if panic_test {
                panic!("GRAINLAB_TEST_PANIC is set: the console panics on purpose");
            }
            if !event::poll(wait)? {
                return Ok(None);
            }
            // Every waiting event; a resize alone still redraws.
            let mut actions = Vec::new();
            loop {
                if let TermEvent::Key(k) = event::read()? {
                    actions.extend(action(k));
                }
                if !event::poll(Duration::ZERO)? {
                    return Ok(Some(actions));
                }
            }
        })
        .map_err(|e| e.to_string())?;
        Ok((frames, handle))
    })();
    let seconds = started.elapsed().as_secs_f64();
    restore_terminal();
    let _ = std::panic::take_hook();
    let (frames, handle) = result?;
    let stats = handle
        .finish()
        .map_err(|m| format!("the worker panicked: {m}"))?;
    Ok(ConsoleReport {
        seconds,
        frames,
        bytes: bytes.load(Ordering::Relaxed),
        steps_per_s: stats.steps_per_s(),
        steps: stats.steps,
    })
}
