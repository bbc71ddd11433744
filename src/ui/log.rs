//! The event log: stage changes, reversals, liquefaction, errors; the
//! newest at the bottom, each wrapped to the panel's width.

use super::app::App;
use super::theme::Theme;
use crate::live::EventKind;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Block, Borders, Paragraph};
use ratatui::Frame;

/// Draws the panel into `area`.
pub fn render(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let rows = area.height.saturating_sub(2) as usize;
    let width = area.width.saturating_sub(2).max(1) as usize;
    // Wrap the newest events until the panel is full; older ones scroll off.
    let mut lines: Vec<Line> = Vec::new();
    for e in app.log.iter().rev() {
        if lines.len() >= rows {
            break;
        }
        let style = match e.kind {
            EventKind::Error | EventKind::Liquefaction => theme.alarm(),
            EventKind::Info => theme.accent(),
            EventKind::Reversal => theme.dim(),
            EventKind::Stage => theme.text(),
        };
        let opts = textwrap::Options::new(width).subsequent_indent(" ");
        for l in textwrap::wrap(&e.text, opts).iter().rev() {
            lines.push(Line::styled(l.to_string(), style));
        }
    }
    lines.truncate(rows);
    lines.reverse();
    let p = Paragraph::new(lines).block(
        Block::default()
            .borders(Borders::ALL)
            .title(" Log ")
            .title_style(theme.title()),
    );
    f.render_widget(p, area);
}
