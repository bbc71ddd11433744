//! The sample as a figure (the paper's Fig. 8): grains (their disks), the
//! walls and the force chains — each grain–grain contact a line from one
//! grain's centre through the contact point to the other's, as thick as
//! its force — with a scale bar and a legend of forces.

use super::{draw_title, err, render, Draw, Figure, FONT};
use crate::math::{Real, Vec2};
use crate::sim::Simulation;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Chains below this fraction of the strongest force are not drawn.
const CHAIN_FLOOR: Real = 0.05;

/// What the sample figure draws, copied out of the simulation.
struct Sample {
    title: String,
    /// `[xmin, xmax, ymin, ymax]` (m).
    bounds: [Real; 4],
    walls: bool,
    disks: Vec<(Vec2, Real)>,
    /// Centre A, contact point, centre B, force (N).
    chains: Vec<(Vec2, Vec2, Vec2, Real)>,
}

/// Width of a chain of `f` (relative to the strongest), px.
fn width(f: Real) -> f64 {
    0.6 + 5.0 * f
}

/// A length for the scale bar: 1, 2 or 5 × 10^k m, about a fifth of `span`.
pub fn scale_bar(span: Real) -> Real {
    let target = span / 5.0;
    let e = 10f64.powf(target.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * e)
        .find(|&l| l <= target)
        .unwrap_or(e)
}

/// A length in mm or µm, short.
fn length(l: Real) -> String {
    if l >= 1e-3 {
        format!("{} mm", super::tick(l * 1e3))
    } else {
        format!("{} µm", super::tick(l * 1e6))
    }
}

/// A force, three significant digits, in N.
fn force(f: Real) -> String {
    if (1e-2..1e4).contains(&f) {
        let digits = (2 - f.log10().floor() as i32).max(0) as usize;
        format!("{f:.digits$} N")
    } else {
        format!("{f:.2e} N")
    }
}

impl Draw for Sample {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (w, _) = root.dim_in_pixel();
        let (top, body) = root.split_vertically(34);
        draw_title(&top, &self.title)?;
        let (area, legend) = body.split_horizontally(w.saturating_sub(230));
        let (aw, ah) = area.dim_in_pixel();
        let [x0, x1, y0, y1] = self.bounds;
        // `sample` draws only a finite box of positive size.
        let (bw, bh) = (x1 - x0, y1 - y0);
        let m = 14.0;
        let s = ((aw as f64 - 2.0 * m) / bw).min((ah as f64 - 2.0 * m) / bh);
        let tx = |x: Real| (m + (x - x0) * s) as i32;
        let ty = |y: Real| (m + (y1 - y) * s) as i32;
        // Only what can be seen is drawn: a disk or chain far outside the
        // box (a grain thrown out by an unstable run) would be rasterised
        // at a size no figure has.
        let (lo, hi) = (Vec2::new(x0 - bw, y0 - bh), Vec2::new(x1 + bw, y1 + bh));
        let seen = |p: &Vec2| p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
        // Solid colours (no transparency) keep the PNG small.
        let sand = RGBColor(232, 221, 199).filled();
        let rim = RGBColor(160, 138, 90).stroke_width(1);
        for &(p, r) in self.disks.iter().filter(|(p, r)| seen(p) && *r < bw + bh) {
            area.draw(&Circle::new((tx(p.x), ty(p.y)), r * s, sand))
                .map_err(err)?;
            area.draw(&Circle::new((tx(p.x), ty(p.y)), r * s, rim))
                .map_err(err)?;
        }
        let fmax = self.chains.iter().map(|c| c.3).fold(0.0, Real::max);
        let chain = RGBColor(184, 54, 62);
        for &(a, c, b, f) in self
            .chains
            .iter()
            .filter(|c| seen(&c.0) && seen(&c.1) && seen(&c.2))
        {
            let rel = f / fmax;
            let style = chain.stroke_width(width(rel).round().max(1.0) as u32);
            area.draw(&PathElement::new(
                vec![(tx(a.x), ty(a.y)), (tx(c.x), ty(c.y)), (tx(b.x), ty(b.y))],
                style,
            ))
            .map_err(err)?;
        }
        if self.walls {
            area.draw(&Rectangle::new(
                [(tx(x0), ty(y1)), (tx(x1), ty(y0))],
                RGBColor(50, 50, 50).stroke_width(2),
            ))
            .map_err(err)?;
        }
        // The legend: scale bar, then forces.
        let font = (FONT, 13).into_font().color(&BLACK);
        let bar = scale_bar(bw.max(bh));
        let len = (bar * s).round() as i32;
        let y = 30;
        legend
            .draw(&PathElement::new(
                vec![(10, y), (10 + len, y)],
                BLACK.stroke_width(3),
            ))
            .map_err(err)?;
        for x in [10, 10 + len] {
            legend
                .draw(&PathElement::new(
                    vec![(x, y - 5), (x, y + 5)],
                    BLACK.stroke_width(2),
                ))
                .map_err(err)?;
        }
        legend
            .draw(&Text::new(length(bar), (10, y + 10), font.clone()))
            .map_err(err)?;
        let mut y = y + 50;
        legend
            .draw(&Text::new("contact force", (10, y), font.clone()))
            .map_err(err)?;
        y += 14;
        let small = (FONT, 12).into_font().color(&RGBColor(80, 80, 80));
        legend
            .draw(&Text::new(
                "(N per metre of thickness)",
                (10, y),
                small.clone(),
            ))
            .map_err(err)?;
        y += 24;
        if fmax > 0.0 {
            for rel in [1.0, 0.5, 0.2, CHAIN_FLOOR] {
                let style = chain.stroke_width(width(rel).round().max(1.0) as u32);
                legend
                    .draw(&PathElement::new(vec![(10, y), (50, y)], style))
                    .map_err(err)?;
                legend
                    .draw(&Text::new(force(rel * fmax), (60, y - 7), font.clone()))
                    .map_err(err)?;
                y += 24;
            }
            legend
                .draw(&Text::new(
                    format!("weaker than {:.0} % of the", 100.0 * CHAIN_FLOOR),
                    (10, y),
                    small.clone(),
                ))
                .map_err(err)?;
            legend
                .draw(&Text::new(
                    "strongest: not drawn",
                    (10, y + 15),
                    small.clone(),
                ))
                .map_err(err)?;
        } else {
            legend
                .draw(&Text::new("no grain contacts", (10, y), font))
                .map_err(err)?;
        }
        Ok(())
    }
}

/// The sample figure of `sim`, titled `title`; `None` when its box is
/// degenerate (inverted or not finite: a run gone unstable), which has no
/// picture — the run's other outputs are written all the same.
pub fn sample(sim: &Simulation, title: &str) -> Result<Option<Figure>, String> {
    let disks: Vec<(Vec2, Real)> = sim.disks().kin.iter().map(|d| (d.p, d.r)).collect();
    let cell_bounds = sim.cell().map(|c| crate::model::cell::bounding_box(&c.h));
    let bounds = match (sim.walls(), cell_bounds) {
        (Some(w), _) => w.pos,
        (None, Some(b)) => b,
        (None, None) => {
            let mut b = [
                Real::INFINITY,
                Real::NEG_INFINITY,
                Real::INFINITY,
                Real::NEG_INFINITY,
            ];
            for &(p, r) in &disks {
                b = [
                    b[0].min(p.x - r),
                    b[1].max(p.x + r),
                    b[2].min(p.y - r),
                    b[3].max(p.y + r),
                ];
            }
            if b[0].is_finite() {
                b
            } else {
                [0.0, 1.0, 0.0, 1.0]
            }
        }
    };
    let contacts: Vec<_> = sim.pair_contacts().collect();
    let fmax = contacts
        .iter()
        .map(|c| c.force_on_a.norm())
        .fold(0.0, Real::max);
    let states = &sim.grains().state;
    let chains = contacts
        .iter()
        .filter(|c| fmax > 0.0 && c.force_on_a.norm() >= CHAIN_FLOOR * fmax)
        .map(|c| {
            (
                states[c.grain_a as usize].pos,
                c.point,
                states[c.grain_b as usize].pos + c.image,
                c.force_on_a.norm(),
            )
        })
        .collect();
    let fig = Sample {
        title: title.into(),
        bounds,
        walls: sim.walls().is_some(),
        disks,
        chains,
    };
    let [x0, x1, y0, y1] = bounds;
    if !(bounds.iter().all(|b| b.is_finite()) && x1 > x0 && y1 > y0) {
        return Ok(None);
    }
    let aspect = ((y1 - y0) / (x1 - x0)).clamp(0.3, 3.0);
    let side = 640.0;
    let (w, h) = if aspect <= 1.0 {
        (side, side * aspect)
    } else {
        (side / aspect, side)
    };
    render(
        &fig,
        (
            (w + 2.0 * 14.0 + 230.0) as u32,
            (h + 2.0 * 14.0 + 34.0) as u32,
        ),
    )
    .map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_bars_are_round_lengths() {
        assert_eq!(scale_bar(5e-3), 1e-3);
        assert!((scale_bar(16e-3) - 2e-3).abs() < 1e-15);
        assert!((scale_bar(3e-3) - 5e-4).abs() < 1e-15);
        assert_eq!(length(1e-3), "1 mm");
        assert_eq!(length(5e-4), "500 µm");
        assert_eq!(force(6.647), "6.65 N");
        assert_eq!(force(0.3323), "0.332 N");
        assert_eq!(force(1234.0), "1234 N");
    }
}
