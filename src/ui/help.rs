//! The help overlay: every key, from [`super::keys::KEYS`].

use super::keys::KEYS;
use super::theme::Theme;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph};
use ratatui::Frame;

/// Draws the overlay centred in `area`.
pub fn render(f: &mut Frame, area: Rect, theme: &Theme) {
    let w = 52.min(area.width);
    let h = (KEYS.len() as u16 + 4).min(area.height);
    let r = Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    };
    let mut lines: Vec<Line> = KEYS
        .iter()
        .map(|(k, what)| {
            Line::from(vec![
                Span::styled(format!(" {k:<8}"), theme.accent()),
                Span::styled(what.to_string(), theme.text()),
            ])
        })
        .collect();
    lines.push(Line::styled(" any key closes this", theme.dim()));
    f.render_widget(Clear, r);
    f.render_widget(
        Paragraph::new(lines).block(
            Block::default()
                .borders(Borders::ALL)
                .title(" Keys ")
                .title_style(theme.title()),
        ),
        r,
    );
}
