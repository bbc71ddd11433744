//! Where the panels go: side by side from 120 columns, stacked in two rows
//! below that, down to 80×24; smaller terminals get a one-line notice.

use super::app::App;
use super::theme::Theme;
use super::{gauges, help, log, sample, status, stress_path};
use ratatui::layout::{Constraint, Direction, Layout, Rect};
use ratatui::text::Line;
use ratatui::widgets::Paragraph;
use ratatui::Frame;

/// The smallest terminal the console lays out.
pub const MIN_SIZE: (u16, u16) = (80, 24);

/// The panels' rectangles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Panels {
    /// Sample canvas.
    pub sample: Rect,
    /// Stress path.
    pub stress: Rect,
    /// R_u and gamma gauges.
    pub gauges: Rect,
    /// Status.
    pub status: Rect,
    /// Event log.
    pub log: Rect,
}

/// The panels of a terminal of `area`, `None` below [`MIN_SIZE`].
pub fn panels(area: Rect) -> Option<Panels> {
    if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
        return None;
    }
    let split = |d: Direction, r: Rect, c: &[Constraint]| -> Vec<Rect> {
        Layout::default()
            .direction(d)
            .constraints(c.to_vec())
            .split(r)
            .to_vec()
    };
    use Constraint::{Length, Min, Percentage};
    if area.width >= 120 {
        let cols = split(
            Direction::Horizontal,
            area,
            &[Percentage(52), Percentage(48)],
        );
        let right = split(
            Direction::Vertical,
            cols[1],
            &[Min(10), Length(4), Length(8), Length(7)],
        );
        Some(Panels {
            sample: cols[0],
            stress: right[0],
            gauges: right[1],
            status: right[2],
            log: right[3],
        })
    } else {
        let rows = split(Direction::Vertical, area, &[Min(10), Length(12)]);
        let top = split(
            Direction::Horizontal,
            rows[0],
            &[Percentage(50), Percentage(50)],
        );
        // The status lines need 56 columns; the log takes what is left.
        let bottom = split(Direction::Horizontal, rows[1], &[Length(56), Min(20)]);
        let left = split(Direction::Vertical, bottom[0], &[Length(4), Length(8)]);
        Some(Panels {
            sample: top[0],
            stress: top[1],
            gauges: left[0],
            status: left[1],
            log: bottom[1],
        })
    }
}

/// Draws the whole console.
pub fn draw(f: &mut Frame, app: &App) {
    let theme = Theme::new(app.color);
    let area = f.area();
    let Some(p) = panels(area) else {
        let msg = format!(
            "grainlab needs at least {}×{} (this is {}×{}); q quits",
            MIN_SIZE.0, MIN_SIZE.1, area.width, area.height
        );
        f.render_widget(Paragraph::new(Line::from(msg)), area);
        return;
    };
    sample::render(f, p.sample, app, &theme);
    stress_path::render(f, p.stress, app, &theme);
    gauges::render(f, p.gauges, app, &theme);
    status::render(f, p.status, app, &theme);
    log::render(f, p.log, app, &theme);
    if app.show_help {
        help::render(f, area, &theme);
    }
}
