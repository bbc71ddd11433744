//! Terminal drawing of one grain with braille characters (2×4 dots per
//! character): the outline and the circles of its disks.

use super::library::GrainRecord;
use crate::math::Vec2;
use std::f64::consts::TAU;

/// Draws a grain `cols` characters wide (the height follows, about square).
pub fn braille(g: &GrainRecord, cols: usize) -> String {
    let rows = cols / 2;
    let (w, h) = (2 * cols, 4 * rows);
    let mut dots = vec![false; w * h];
    let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
    for p in &g.outline {
        lo = lo.inf(&Vec2::new(p[0], p[1]));
        hi = hi.sup(&Vec2::new(p[0], p[1]));
    }
    let span = (hi - lo).max() * 1.05;
    let mid = (lo + hi) / 2.0;
    let mut plot = |p: Vec2| {
        let x = ((p.x - mid.x) / span + 0.5) * (w - 1) as f64;
        // A character cell is about twice as tall as wide: 4 dots over 2.
        let y = (0.5 - (p.y - mid.y) / span) * (h - 1) as f64;
        if x >= 0.0 && y >= 0.0 && (x as usize) < w && (y as usize) < h {
            dots[y as usize * w + x as usize] = true;
        }
    };
    let n = g.outline.len();
    for i in 0..n {
        let (a, b) = (
            Vec2::new(g.outline[i][0], g.outline[i][1]),
            Vec2::new(g.outline[(i + 1) % n][0], g.outline[(i + 1) % n][1]),
        );
        for k in 0..8 {
            plot(a + (b - a) * (k as f64 / 8.0));
        }
    }
    for d in &g.disks {
        let steps = 64;
        for k in 0..steps {
            let t = TAU * k as f64 / steps as f64;
            plot(Vec2::new(d[0] + d[2] * t.cos(), d[1] + d[2] * t.sin()));
        }
    }
    // Braille dot bits: columns 0/1, rows 0..3.
    const BITS: [[u32; 2]; 4] = [[0x01, 0x08], [0x02, 0x10], [0x04, 0x20], [0x40, 0x80]];
    let mut lines = Vec::new();
    for r in 0..rows {
        let mut out = String::new();
        for c in 0..cols {
            let mut bits = 0;
            for (dy, row) in BITS.iter().enumerate() {
                for (dx, bit) in row.iter().enumerate() {
                    if dots[(4 * r + dy) * w + 2 * c + dx] {
                        bits |= bit;
                    }
                }
            }
            out.push(char::from_u32(0x2800 + bits).expect("braille range"));
        }
        lines.push(out);
    }
    // Drop the empty rows above and below the grain.
    let blank = |l: &String| l.chars().all(|c| c == '\u{2800}');
    let first = lines.iter().position(|l| !blank(l)).unwrap_or(0);
    let last = lines.iter().rposition(|l| !blank(l)).unwrap_or(0);
    lines[first..=last]
        .iter()
        .map(|l| format!("{l}\n"))
        .collect()
}
