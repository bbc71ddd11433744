//! The status panel: material, stage and its progress, the pace (and a
//! "run to" under way), what comes next, e, Z, p', q, cycle N and CSR of
//! the cyclic test (and a pending change), dt, steps/s, simulated time, and
//! whether the physics is paused.

use super::app::App;
use super::theme::Theme;
use crate::live::Phase;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph, Wrap};
use ratatui::Frame;

/// A number of steps per second, short.
pub fn rate(x: f64) -> String {
    if x >= 1e6 {
        format!("{:.2}M", x / 1e6)
    } else if x >= 1e3 {
        format!("{:.1}k", x / 1e3)
    } else {
        format!("{x:.0}")
    }
}

/// A time in engineering units.
pub fn time(t: f64) -> String {
    if t >= 1.0 {
        format!("{t:.3} s")
    } else if t >= 1e-3 {
        format!("{:.3} ms", t * 1e3)
    } else {
        format!("{:.2} µs", t * 1e6)
    }
}

/// Draws the panel into `area`. The lines come in order of importance,
/// so that a short panel (80×24) cuts the least needed: what is happening
/// and what comes next (wrapped, never cut), the result, the state, the
/// cycle, then the engine.
pub fn render(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let st = &app.status;
    let (phase, phase_style) = match (st.phase, app.worker_gone.is_some()) {
        (_, true) => ("■ STOPPED", theme.alarm()),
        _ if app.sample == 0 => ("○ starting", theme.dim()),
        (Phase::Running, _) => ("▶ running", theme.ok()),
        (Phase::Paused, _) => ("⏸ PAUSED", theme.accent()),
        (Phase::WaitingForIncrement, _) => ("⏸ WAITING for i (n steps)", theme.accent()),
        (Phase::Finished, _) => ("■ finished", theme.ok()),
        (Phase::Failed, _) => ("✖ FAILED (see log)", theme.alarm()),
    };
    let kv = |k: &str, v: String| {
        vec![
            Span::styled(format!("{k} "), theme.dim()),
            Span::styled(format!("{v}  "), theme.text()),
        ]
    };
    let done = st
        .progress
        .map(|p| format!(" {:.0} %", (p * 100.0).round()))
        .unwrap_or_default();
    let mut l1 = vec![Span::styled(format!("{phase}  "), phase_style)];
    l1.extend(kv(
        "stage",
        format!("{}/{} {}{done}", st.stage_index, st.stages, st.stage),
    ));
    if let Some(rtf) = st.pace {
        l1.push(Span::styled(format!("pace {rtf:.0e}×  "), theme.accent()));
    }
    if let Some(to) = st.running_to {
        l1.push(Span::styled(format!("→ {to}  "), theme.accent()));
    }
    let ratio = |x: f64| {
        if st.has_box && x.is_finite() {
            format!("{x:.4}")
        } else {
            "–".into()
        }
    };
    let mut l2 = Vec::new();
    l2.extend(kv("e", ratio(st.e)));
    // The interior window's e beside the box's; R_u is on its gauge.
    l2.extend(kv("e_in", ratio(st.e_interior)));
    l2.extend(kv("Z", format!("{:.2}", st.z)));
    l2.extend(kv("p'", format!("{:.1} kPa", st.p / 1e3)));
    l2.extend(kv("q", format!("{:.1} kPa", st.q / 1e3)));
    let mut l3 = Vec::new();
    // N and CSR only for a run with a cyclic test, and then the CSR that
    // ran or will run.
    if let Some(csr) = st.csr {
        l3.extend(kv("N", format!("{:.2}", st.cycle)));
        l3.push(Span::styled("CSR ", theme.dim()));
        l3.push(Span::styled(format!("{csr:.3}"), theme.text()));
        if let Some(p) = st.pending_csr {
            l3.push(Span::styled(format!(" → {p:.3} pending"), theme.accent()));
        }
        l3.push(Span::raw("  "));
    }
    l3.extend(kv("gamma", format!("{:.2} %", st.gamma * 100.0)));
    let mut l4 = Vec::new();
    l4.extend(kv("dt", format!("{:.2e} s", st.dt)));
    l4.extend(kv("steps/s", rate(st.steps_per_s)));
    l4.extend(kv("t", time(st.time)));
    l4.extend(kv("step", st.steps.to_string()));
    // No trailing gap after a line's last value, so that a full line does
    // not wrap onto an empty one.
    for l in [&mut l1, &mut l2, &mut l3, &mut l4] {
        if let Some(last) = l.last_mut() {
            last.content = last.content.trim_end().to_string().into();
        }
    }
    let mut lines = vec![
        Line::from(l1),
        Line::from(vec![
            Span::styled("plan ", theme.dim()),
            Span::styled(st.plan.clone(), theme.text()),
        ]),
    ];
    if let Some(r) = &st.result {
        let style = if r.starts_with("liquefied") {
            theme.alarm()
        } else {
            theme.ok()
        };
        lines.push(Line::styled(format!("RESULT: {r}"), style));
    }
    lines.extend([Line::from(l2), Line::from(l3), Line::from(l4)]);
    let title = format!(" {} · {} ", st.material, st.preparation);
    let p = Paragraph::new(lines).wrap(Wrap { trim: true }).block(
        Block::default()
            .borders(Borders::ALL)
            .title(title)
            .title_style(theme.title()),
    );
    f.render_widget(p, area);
}
