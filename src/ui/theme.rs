//! Colours, and their absence under `NO_COLOR` (https://no-color.org):
//! every style of the console comes from here.

use ratatui::style::{Color, Modifier, Style};

/// Whether the environment asks for no colour.
pub fn no_color_env() -> bool {
    std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty())
}

/// The console's palette.
#[derive(Debug, Clone, Copy)]
pub struct Theme {
    color: bool,
}

impl Theme {
    /// With or without colours.
    pub fn new(color: bool) -> Theme {
        Theme { color }
    }

    fn fg(&self, c: Color) -> Style {
        if self.color {
            Style::default().fg(c)
        } else {
            Style::default()
        }
    }

    /// Plain text.
    pub fn text(&self) -> Style {
        Style::default()
    }
    /// Labels and axes.
    pub fn dim(&self) -> Style {
        if self.color {
            Style::default().fg(Color::DarkGray)
        } else {
            Style::default()
        }
    }
    /// Panel titles.
    pub fn title(&self) -> Style {
        Style::default().add_modifier(Modifier::BOLD)
    }
    /// Highlighted values (pending CSR, paused).
    pub fn accent(&self) -> Style {
        self.fg(Color::Yellow).add_modifier(Modifier::BOLD)
    }
    /// Errors and liquefaction.
    pub fn alarm(&self) -> Style {
        self.fg(Color::Red).add_modifier(Modifier::BOLD)
    }
    /// Good news (finished, within limits).
    pub fn ok(&self) -> Style {
        self.fg(Color::Green)
    }
    /// Grain outlines.
    pub fn grain(&self) -> Color {
        if self.color {
            Color::Rgb(190, 170, 120)
        } else {
            Color::Reset
        }
    }
    /// Walls.
    pub fn wall(&self) -> Color {
        if self.color {
            Color::White
        } else {
            Color::Reset
        }
    }
    /// Force-chain class `k` of 3 (0 weakest).
    pub fn chain(&self, k: usize) -> Color {
        if !self.color {
            return Color::Reset;
        }
        match k {
            0 => Color::Rgb(120, 60, 60),
            1 => Color::Rgb(220, 90, 40),
            _ => Color::Rgb(255, 40, 40),
        }
    }
    /// The stress path.
    pub fn path(&self) -> Color {
        if self.color {
            Color::Cyan
        } else {
            Color::Reset
        }
    }
    /// Reference lines (±tau_cyc, p0').
    pub fn reference(&self) -> Color {
        if self.color {
            Color::Yellow
        } else {
            Color::Reset
        }
    }
}
