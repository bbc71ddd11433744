//! SVG drawings of library grains: outlines with their fitted disks (the
//! paper's Fig. 1), laid out on a grid.

use super::library::GrainRecord;
use std::fmt::Write;

/// Draws grains in a grid of `columns`, each in a cell of `cell` pixels.
pub fn grains_svg(title: &str, grains: &[&GrainRecord], columns: usize, cell: f64) -> String {
    let rows = grains.len().div_ceil(columns.max(1));
    let (w, h) = (columns as f64 * cell, rows as f64 * cell + 30.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="8" y="20" font-family="sans-serif" font-size="14">{}</text>"#,
        escape(title)
    );
    // A unit-area grain spans about ±1.2 at most.
    let scale = cell / 2.6;
    for (k, g) in grains.iter().enumerate() {
        let (cx, cy) = (
            (k % columns) as f64 * cell + cell / 2.0,
            30.0 + (k / columns) as f64 * cell + cell / 2.0,
        );
        let pts: Vec<String> = g
            .outline
            .iter()
            .map(|p| format!("{:.2},{:.2}", cx + scale * p[0], cy - scale * p[1]))
            .collect();
        for d in &g.disks {
            let _ = writeln!(
                s,
                r##"<circle cx="{:.2}" cy="{:.2}" r="{:.2}" fill="#8fb3d9" fill-opacity="0.35" stroke="#2b5d8a" stroke-width="0.8"/>"##,
                cx + scale * d[0],
                cy - scale * d[1],
                scale * d[2]
            );
        }
        let _ = writeln!(
            s,
            r##"<polygon points="{}" fill="none" stroke="#222" stroke-width="1.2"/>"##,
            pts.join(" ")
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-family="sans-serif" font-size="10" text-anchor="middle">#{} SF {:.1} AF {:.1} cov {:.1}%</text>"#,
            cx,
            cy + cell / 2.0 - 4.0,
            g.id,
            g.descriptors.sf,
            g.descriptors.af,
            100.0 * g.coverage
        );
    }
    s.push_str("</svg>\n");
    s
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
