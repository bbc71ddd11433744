//! The event log: stage changes, reversals, liquefaction, errors; the
//! newest at the bottom, one line each.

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
    let start = app.log.len().saturating_sub(rows);
    let lines: Vec<Line> = app
        .log
        .iter()
        .skip(start)
        .map(|e| {
            let style = match e.kind {
                EventKind::Error | EventKind::Liquefaction => theme.alarm(),
                EventKind::Info => theme.accent(),
                EventKind::Reversal => theme.dim(),
                EventKind::Stage => theme.text(),
            };
            Line::styled(e.text.clone(), style)
        })
        .collect();
    // One line an event, cut at the edge: the newest is always in view.
    let p = Paragraph::new(lines).block(
        Block::default()
            .borders(Borders::ALL)
            .title(" Log ")
            .title_style(theme.title()),
    );
    f.render_widget(p, area);
}
