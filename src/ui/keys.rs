//! Keys to actions: every key of the console, and nothing else, is here.

use crate::live::{Command, Preparation};
use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

/// What a key asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// A command for the worker.
    Send(Command),
    /// Force chains on or off (view and worker).
    ToggleChains,
    /// Pan the sample view by fractions of its size.
    Pan(f64, f64),
    /// Zoom the sample view by a factor.
    Zoom(f64),
    /// Help overlay on or off.
    ToggleHelp,
    /// The stress-path panel: q–p' or e–p'.
    ToggleEpView,
    /// Leave the console.
    Quit,
    /// A key with no action of its own (it closes the help).
    Unbound,
}

/// The keys, for the help overlay: `(key, what it does)`.
pub const KEYS: &[(&str, &str)] = &[
    ("space", "pause / resume"),
    ("< / >", "slower / faster (pace: × real time)"),
    ("r", "run to the next load reversal, pause"),
    ("e", "run to the end of the stage, pause"),
    ("n / N", "one step / a hundred steps (paused)"),
    ("+ / -", "CSR ± 0.01 (at the next reversal)"),
    ("p", "new dry-pluviation sample"),
    ("c", "new static-compaction sample"),
    ("i", "next consolidation increment (by hand)"),
    ("u", "start undrained cycling"),
    ("m", "next material"),
    ("f", "force chains on / off"),
    ("v", "stress path: q–p' or e–p'"),
    ("arrows", "pan the sample"),
    ("z / Z", "zoom in / out"),
    ("s", "save a snapshot (SVG + state)"),
    ("?", "this help"),
    ("q", "quit"),
];

/// The action of a key press; `None` for key releases.
pub fn action(k: KeyEvent) -> Option<Action> {
    if k.kind == KeyEventKind::Release {
        return None;
    }
    if k.modifiers.contains(KeyModifiers::CONTROL) {
        return Some(match k.code {
            KeyCode::Char('c') => Action::Quit,
            _ => Action::Unbound,
        });
    }
    Some(match k.code {
        KeyCode::Char(' ') => Action::Send(Command::TogglePause),
        KeyCode::Char('n') => Action::Send(Command::Step(1)),
        KeyCode::Char('<') | KeyCode::Char(',') => Action::Send(Command::Pace(1)),
        KeyCode::Char('>') | KeyCode::Char('.') => Action::Send(Command::Pace(-1)),
        KeyCode::Char('r') => Action::Send(Command::RunToReversal),
        KeyCode::Char('e') => Action::Send(Command::RunToStageEnd),
        KeyCode::Char('v') => Action::ToggleEpView,
        KeyCode::Char('N') => Action::Send(Command::Step(100)),
        KeyCode::Char('+') | KeyCode::Char('=') => Action::Send(Command::AdjustCsr(0.01)),
        KeyCode::Char('-') | KeyCode::Char('_') => Action::Send(Command::AdjustCsr(-0.01)),
        KeyCode::Char('p') => Action::Send(Command::NewSample(Preparation::Pluviation)),
        KeyCode::Char('c') => Action::Send(Command::NewSample(Preparation::Compaction)),
        KeyCode::Char('i') => Action::Send(Command::NextIncrement),
        KeyCode::Char('u') => Action::Send(Command::StartCycling),
        KeyCode::Char('m') => Action::Send(Command::NextMaterial),
        KeyCode::Char('s') => Action::Send(Command::Save),
        KeyCode::Char('f') => Action::ToggleChains,
        KeyCode::Left => Action::Pan(-0.1, 0.0),
        KeyCode::Right => Action::Pan(0.1, 0.0),
        KeyCode::Up => Action::Pan(0.0, 0.1),
        KeyCode::Down => Action::Pan(0.0, -0.1),
        KeyCode::Char('z') => Action::Zoom(1.5),
        KeyCode::Char('Z') => Action::Zoom(1.0 / 1.5),
        KeyCode::Char('?') | KeyCode::Char('h') | KeyCode::F(1) => Action::ToggleHelp,
        KeyCode::Char('q') => Action::Quit,
        _ => Action::Unbound,
    })
}
