//! The R_u gauge with the liquefaction line, and the shear-strain readout
//! against its limit: one line each, drawn with text so they read the same
//! with or without colour.

use super::app::App;
use super::theme::Theme;
use crate::math::Real;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph};
use ratatui::Frame;

/// A bar of `width` cells filled to `value/full`, with `|` at `mark/full`.
pub fn bar(value: Real, mark: Real, full: Real, width: usize) -> String {
    let fill = if value.is_finite() {
        ((value / full).clamp(0.0, 1.0) * width as Real).round() as usize
    } else {
        0
    };
    let m = ((mark / full).clamp(0.0, 1.0) * width as Real).round() as usize;
    (0..width)
        .map(|k| {
            if k == m.min(width - 1) {
                '│'
            } else if k < fill {
                '█'
            } else {
                '░'
            }
        })
        .collect()
}

/// Draws both gauges into `area` (3 rows with borders... or 2 without).
pub fn render(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let st = &app.status;
    let block = Block::default()
        .borders(Borders::ALL)
        .title(" Liquefaction ")
        .title_style(theme.title());
    let inner = block.inner(area);
    f.render_widget(block, area);
    let label = 9usize;
    let tail = 16usize;
    let width = (inner.width as usize).saturating_sub(label + tail).max(4);
    let ru_style = if st.r_u >= st.ru_limit {
        theme.alarm()
    } else {
        theme.text()
    };
    let g = st.gamma.abs();
    let g_style = if g >= st.strain_limit {
        theme.alarm()
    } else {
        theme.text()
    };
    let ru_full = 1.0;
    let g_full = st.strain_limit * 1.2;
    let lines = vec![
        Line::from(vec![
            Span::styled(format!("{:<label$}", " R_u"), theme.dim()),
            Span::styled(bar(st.r_u, st.ru_limit, ru_full, width), ru_style),
            Span::styled(format!(" {:>5.3} / {:.2}", st.r_u, st.ru_limit), ru_style),
        ]),
        Line::from(vec![
            Span::styled(format!("{:<label$}", " |gamma|"), theme.dim()),
            Span::styled(bar(g, st.strain_limit, g_full, width), g_style),
            Span::styled(
                format!(" {:>5.2} / {:.0} %", g * 100.0, st.strain_limit * 100.0),
                g_style,
            ),
        ]),
    ];
    f.render_widget(Paragraph::new(lines), inner);
}
