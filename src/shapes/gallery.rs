//! A gallery of library grains (the paper's Fig. 1): each outline with its
//! fitted disks, in a grid, labelled with its id, sphericity SF,
//! angularity AF and area coverage on two short lines that fit their cell.
//! Drawn as SVG and PNG like every figure ([`crate::io::figures`]).

use super::library::GrainRecord;
use crate::io::figures::{draw_title, err, render, Draw, Figure, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Side of a grid cell, px.
const CELL: u32 = 150;
/// Height of the labels under each grain, px.
const LABEL_H: u32 = 32;

struct Gallery<'a> {
    title: String,
    grains: &'a [&'a GrainRecord],
    columns: usize,
}

impl Draw for Gallery<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (top, body) = root.split_vertically(34);
        draw_title(&top, &self.title)?;
        // A unit-area grain spans about ±1.2 at most.
        let scale = (CELL - LABEL_H) as f64 / 2.6;
        let disk_fill = RGBColor(205, 221, 238).filled();
        let disk_line = RGBColor(43, 93, 138).stroke_width(1);
        let outline = RGBColor(34, 34, 34).stroke_width(2);
        let font = (FONT, 11).into_font().color(&BLACK);
        for (k, g) in self.grains.iter().enumerate() {
            let x0 = (k % self.columns) as i32 * CELL as i32;
            let y0 = (k / self.columns) as i32 * CELL as i32;
            let (cx, cy) = (
                x0 as f64 + CELL as f64 / 2.0,
                y0 as f64 + (CELL - LABEL_H) as f64 / 2.0,
            );
            let at = |x: f64, y: f64| ((cx + scale * x) as i32, (cy - scale * y) as i32);
            for d in &g.disks {
                body.draw(&Circle::new(at(d[0], d[1]), scale * d[2], disk_fill))
                    .map_err(err)?;
                body.draw(&Circle::new(at(d[0], d[1]), scale * d[2], disk_line))
                    .map_err(err)?;
            }
            let mut pts: Vec<(i32, i32)> = g.outline.iter().map(|p| at(p[0], p[1])).collect();
            if let Some(&p) = pts.first() {
                pts.push(p);
            }
            body.draw(&PathElement::new(pts, outline)).map_err(err)?;
            let lines = [
                format!("#{}  cov {:.1} %", g.id, 100.0 * g.coverage),
                format!("SF {:.1} %  AF {:.1} %", g.descriptors.sf, g.descriptors.af),
            ];
            for (j, l) in lines.iter().enumerate() {
                let style: TextStyle = font.clone();
                let (tw, _) = body.estimate_text_size(l, &style).map_err(err)?;
                let x = x0 + (CELL as i32 - tw as i32) / 2;
                let y = y0 + (CELL - LABEL_H) as i32 + 2 + 14 * j as i32;
                body.draw(&Text::new(l.clone(), (x, y), style))
                    .map_err(err)?;
            }
        }
        Ok(())
    }
}

/// The gallery of `grains` in `columns`, titled `title`.
pub fn gallery(title: &str, grains: &[&GrainRecord], columns: usize) -> Result<Figure, String> {
    let columns = columns.max(1);
    let rows = grains.len().div_ceil(columns).max(1);
    let fig = Gallery {
        title: title.into(),
        grains,
        columns,
    };
    render(&fig, (columns as u32 * CELL, rows as u32 * CELL + 34))
}
