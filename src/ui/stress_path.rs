//! The stress-path panel: p'–q in kPa (braille), the history so far, the
//! ±tau_cyc lines while they mean something, and p0' marked. Once cyclic
//! shear begins it shows that stage's path alone, at its scale. `v` turns
//! it into the e–p' view: the compression curve of consolidation, drawn
//! row by row (each increment by hand adds its equilibrium).

use super::app::App;
use super::theme::Theme;
use crate::math::Real;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Block, Borders, Chart, Dataset, GraphType};
use ratatui::Frame;

/// Points drawn at most (the path is thinned evenly beyond this).
const MAX_POINTS: usize = 3000;

/// Draws the panel into `area`.
pub fn render(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    if app.show_e_p {
        return render_e_p(f, area, app, theme);
    }
    let st = &app.status;
    let kpa = 1e-3;
    let path = &app.path[app.cyclic_from.unwrap_or(0).min(app.path.len())..];
    let stride = path.len().div_ceil(MAX_POINTS).max(1);
    let mut pts: Vec<(f64, f64)> = path
        .iter()
        .step_by(stride)
        .map(|r| (r[0] * kpa, r[1] * kpa))
        .collect();
    if let Some(last) = path.last() {
        pts.push((last[0] * kpa, last[1] * kpa));
    }
    let p0 = st.p0 * kpa;
    let tau = st.csr.unwrap_or(0.0) * p0;
    let pmax = pts.iter().map(|p| p.0).fold(p0, Real::max).max(st.p * kpa);
    let qmax = pts
        .iter()
        .map(|p| p.1.abs())
        .fold(1.3 * tau, Real::max)
        .max(st.q.abs() * kpa);
    let x_hi = nice(1.1 * pmax.max(1.0));
    let y_hi = nice(1.15 * qmax.max(1.0));
    let tau_hi = [(0.0, tau), (x_hi, tau)];
    let tau_lo = [(0.0, -tau), (x_hi, -tau)];
    let p0_mark = [(p0, -0.08 * y_hi), (p0, 0.08 * y_hi)];
    let now = [pts.last().copied().unwrap_or((st.p * kpa, st.q * kpa))];
    // The legend goes under the chart, outside the data, in the colours
    // of the lines it names.
    let mut legend = vec![
        Span::styled("── ", Style::default().fg(theme.path())),
        Span::styled("path ", theme.dim()),
        Span::styled("█ ", theme.accent()),
        Span::styled("now ", theme.dim()),
    ];
    let mut sets = vec![Dataset::default()
        .marker(Marker::Braille)
        .graph_type(GraphType::Line)
        .style(Style::default().fg(theme.path()))
        .data(&pts)];
    if p0 > 0.0 {
        let reference = Style::default().fg(theme.reference());
        // ±τcyc only for a run with a cyclic test.
        if st.csr.is_some() {
            legend.extend([
                Span::styled("── ", reference),
                Span::styled(format!("±τcyc {tau:.1} "), theme.dim()),
            ]);
        }
        legend.extend([
            Span::styled("│ ", reference),
            Span::styled(format!("p0' {p0:.0} "), theme.dim()),
        ]);
        if st.csr.is_some() {
            for line in [&tau_hi, &tau_lo] {
                sets.push(
                    Dataset::default()
                        .marker(Marker::Braille)
                        .graph_type(GraphType::Line)
                        .style(Style::default().fg(theme.reference()))
                        .data(line),
                );
            }
        }
        sets.push(
            Dataset::default()
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(Style::default().fg(theme.reference()))
                .data(&p0_mark),
        );
    }
    sets.push(
        Dataset::default()
            .marker(Marker::Block)
            .graph_type(GraphType::Scatter)
            .style(theme.accent())
            .data(&now),
    );
    let chart = Chart::new(sets)
        .block(panel(
            if app.cyclic_from.is_some() {
                " Stress path  q–p' (kPa), cyclic shear "
            } else {
                " Stress path  q–p' (kPa) "
            },
            legend,
            theme,
        ))
        .x_axis(p_axis(x_hi, theme))
        .y_axis(
            Axis::default()
                .title("q")
                .style(theme.dim())
                .bounds([-y_hi, y_hi])
                .labels([
                    format!("{:.0}", -y_hi),
                    "0".to_string(),
                    format!("{y_hi:.0}"),
                ]),
        )
        .legend_position(None);
    f.render_widget(chart, area);
}

/// The e–p' view: void ratio against mean stress over the whole history
/// (p' from 0 to its largest, e over its range), the state now marked.
fn render_e_p(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let st = &app.status;
    let kpa = 1e-3;
    let stride = app.path.len().div_ceil(MAX_POINTS).max(1);
    let mut pts: Vec<(f64, f64)> = app
        .path
        .iter()
        .step_by(stride)
        .filter(|r| r[4].is_finite())
        .map(|r| (r[0] * kpa, r[4]))
        .collect();
    if st.has_box && st.e.is_finite() && st.p > 0.0 {
        pts.push((st.p * kpa, st.e));
    }
    let now = [pts.last().copied().unwrap_or((0.0, 0.0))];
    let pmax = pts.iter().map(|p| p.0).fold(st.p0 * kpa, Real::max);
    let x_hi = nice(1.1 * pmax.max(1.0));
    let (lo, hi) = pts
        .iter()
        .fold((Real::MAX, Real::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (0.2, 0.3) };
    let pad = (0.1 * (hi - lo)).max(0.002);
    let (y_lo, y_hi) = (lo - pad, hi + pad);
    let legend = vec![
        Span::styled("── ", Style::default().fg(theme.path())),
        Span::styled("e against p' ", theme.dim()),
        Span::styled("█ ", theme.accent()),
        Span::styled("now ", theme.dim()),
        Span::styled("(v: q–p')", theme.dim()),
    ];
    let sets = vec![
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(Style::default().fg(theme.path()))
            .data(&pts),
        Dataset::default()
            .marker(Marker::Block)
            .graph_type(GraphType::Scatter)
            .style(theme.accent())
            .data(&now),
    ];
    let chart = Chart::new(sets)
        .block(panel(" Compression  e–p' (kPa) ", legend, theme))
        .x_axis(p_axis(x_hi, theme))
        .y_axis(
            Axis::default()
                .title("e")
                .style(theme.dim())
                .bounds([y_lo, y_hi])
                .labels([format!("{y_lo:.3}"), format!("{y_hi:.3}")]),
        )
        .legend_position(None);
    f.render_widget(chart, area);
}

/// The panel's frame: its title, and its legend under the chart.
fn panel<'a>(title: &'a str, legend: Vec<Span<'a>>, theme: &Theme) -> Block<'a> {
    Block::default()
        .borders(Borders::ALL)
        .title(title)
        .title_style(theme.title())
        .title_bottom(Line::from(legend))
}

/// The p' axis (kPa), from 0 to `x_hi`, of both views.
fn p_axis<'a>(x_hi: Real, theme: &Theme) -> Axis<'a> {
    Axis::default()
        .title("p'")
        .style(theme.dim())
        .bounds([0.0, x_hi])
        .labels([
            "0".to_string(),
            format!("{:.0}", x_hi / 2.0),
            format!("{x_hi:.0}"),
        ])
}

/// `x` rounded up to 1, 2 or 5 times a power of ten.
pub fn nice(x: Real) -> Real {
    let e = 10f64.powf(x.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * e >= x {
            return m * e;
        }
    }
    10.0 * e
}
