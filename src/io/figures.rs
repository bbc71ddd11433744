//! Line plots as SVG: the effective stress path p'–q (the paper's Fig. 9)
//! and R_u and γ against cycles, from a run's history.

use crate::protocol::HistoryRow;
use std::fmt::Write as _;

/// One series: points and a colour.
pub struct Series<'a> {
    /// Legend name.
    pub name: &'a str,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// CSS colour.
    pub colour: &'a str,
}

/// A plot with axes, ticks, labels and optional horizontal reference lines.
pub fn plot(
    title: &str,
    xlabel: &str,
    ylabel: &str,
    series: &[Series],
    hlines: &[(f64, &str)],
) -> String {
    let (w, h, l, r, t, b) = (640.0, 420.0, 70.0, 20.0, 36.0, 50.0);
    let pts = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    for &(y, _) in hlines {
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        y1 = y0 + 1.0;
    }
    let pad = 0.05 * (y1 - y0);
    let (y0, y1) = (y0 - pad, y1 + pad);
    let sx = |x: f64| l + (x - x0) / (x1 - x0) * (w - l - r);
    let sy = |y: f64| t + (y1 - y) / (y1 - y0) * (h - t - b);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
    );
    let _ = writeln!(
        s,
        r##"<rect width="100%" height="100%" fill="white"/><text x="{l}" y="22" font-size="14">{}</text>"##,
        esc(title)
    );
    let _ = writeln!(
        s,
        r##"<rect x="{l}" y="{t}" width="{}" height="{}" fill="none" stroke="#444"/>"##,
        w - l - r,
        h - t - b
    );
    for k in 0..=5 {
        let (fx, fy) = (
            x0 + (x1 - x0) * k as f64 / 5.0,
            y0 + (y1 - y0) * k as f64 / 5.0,
        );
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="middle">{}</text>"##,
            sx(fx),
            h - b + 16.0,
            tick(fx)
        );
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{}</text>"##,
            l - 6.0,
            sy(fy) + 4.0,
            tick(fy)
        );
    }
    let _ = writeln!(
        s,
        r##"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{}</text>"##,
        (l + w - r) / 2.0,
        h - 10.0,
        esc(xlabel)
    );
    let _ = writeln!(
        s,
        r##"<text x="16" y="{:.1}" font-size="12" text-anchor="middle" transform="rotate(-90 16 {:.1})">{}</text>"##,
        (t + h - b) / 2.0,
        (t + h - b) / 2.0,
        esc(ylabel)
    );
    for &(y, name) in hlines {
        let _ = writeln!(
            s,
            r##"<line x1="{l}" x2="{}" y1="{:.1}" y2="{:.1}" stroke="#999" stroke-dasharray="5,4"/><text x="{}" y="{:.1}" font-size="10" text-anchor="end" fill="#666">{}</text>"##,
            w - r,
            sy(y),
            sy(y),
            w - r - 4.0,
            sy(y) - 3.0,
            esc(name)
        );
    }
    for (k, se) in series.iter().enumerate() {
        let d: Vec<String> = se
            .points
            .iter()
            .map(|&(x, y)| format!("{:.1},{:.1}", sx(x), sy(y)))
            .collect();
        let _ = writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="{}" stroke-width="1.3"/>"##,
            d.join(" "),
            se.colour
        );
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" font-size="11" fill="{}">{}</text>"##,
            l + 8.0,
            t + 16.0 + 14.0 * k as f64,
            se.colour,
            esc(se.name)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn tick(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e4 || v.abs() < 1e-2) {
        format!("{v:.2e}")
    } else {
        format!("{v:.3}")
    }
}

fn esc(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The effective stress path of the cyclic stage (kPa), with ±τ_cyc and p0'.
pub fn stress_path(rows: &[HistoryRow], title: &str, p0: f64) -> String {
    let cyc: Vec<&HistoryRow> = rows.iter().filter(|r| r.stage == "cyclic").collect();
    let csr = cyc.last().map_or(0.0, |r| r.csr);
    let s = Series {
        name: "effective stress path",
        points: cyc.iter().map(|r| (r.p / 1e3, r.q / 1e3)).collect(),
        colour: "#b0202a",
    };
    let p0_mark = Series {
        name: "p0'",
        points: vec![(p0 / 1e3, -csr * p0 / 1e3), (p0 / 1e3, csr * p0 / 1e3)],
        colour: "#2b5d8a",
    };
    plot(
        title,
        "p' (kPa)",
        "q (kPa)",
        &[s, p0_mark],
        &[(csr * p0 / 1e3, "+τ_cyc"), (-csr * p0 / 1e3, "−τ_cyc")],
    )
}

/// R_u and shear strain (%) against load cycles.
pub fn ru_gamma(rows: &[HistoryRow], title: &str, ru_limit: f64, strain_limit: f64) -> String {
    let cyc: Vec<&HistoryRow> = rows.iter().filter(|r| r.stage == "cyclic").collect();
    let ru = Series {
        name: "R_u",
        points: cyc.iter().map(|r| (r.cycle, r.r_u)).collect(),
        colour: "#b0202a",
    };
    let g = Series {
        name: "|γ| / 15 %",
        points: cyc
            .iter()
            .map(|r| (r.cycle, r.gamma.abs() / strain_limit))
            .collect(),
        colour: "#2b5d8a",
    };
    plot(
        title,
        "load cycles N",
        "R_u  and  |γ|/γ_limit",
        &[ru, g],
        &[(ru_limit, "R_u limit"), (1.0, "strain limit")],
    )
}
