//! The sample panel: a braille canvas of the grain outlines (member disks,
//! arcs inside a sibling disk left out), the walls — or the periodic cell,
//! with each grain that crosses a side drawn in pieces, wrapped round to
//! the opposite side — and the force chains over them in three classes by
//! magnitude, the strongest drawn thicker. Zoom and pan act on the box.

use super::app::App;
use super::theme::Theme;
use crate::live::snapshot::Pose;
use crate::live::Shapes;
use crate::math::{Mat2, Real, Vec2};
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::{Canvas, Line, Painter, Shape};
use ratatui::widgets::{Block, Borders};
use ratatui::Frame;

/// Chains weaker than this fraction of the strongest are not drawn.
const CHAIN_FLOOR: Real = 0.15;

/// Draws the panel into `area`.
pub fn render(f: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let st = &app.status;
    let title = format!(
        " Sample: {} · {} grains{}{} ",
        st.material,
        app.poses.len(),
        if app.show_chains {
            " · force chains"
        } else {
            ""
        },
        if app.zoom > 1.0 {
            format!(" · zoom {:.1}×", app.zoom)
        } else {
            String::new()
        }
    );
    let block = Block::default()
        .borders(Borders::ALL)
        .title(title)
        .title_style(theme.title());
    let inner = block.inner(area);
    f.render_widget(block, area);
    if inner.width < 2 || inner.height < 2 {
        return;
    }
    let Some(bounds) = box_bounds(app) else {
        return;
    };
    let (xb, yb) = view(bounds, app.zoom, app.pan, inner.width, inner.height);
    let dot = (xb[1] - xb[0]) / (2.0 * inner.width as Real);
    let canvas = Canvas::default()
        .marker(Marker::Braille)
        .x_bounds(xb)
        .y_bounds(yb)
        .paint(|ctx| {
            if let Some(shapes) = app.shapes.as_deref() {
                if shapes.grains() == app.poses.len() {
                    ctx.draw(&Outlines {
                        shapes,
                        poses: &app.poses,
                        dot,
                        color: theme.grain(),
                        // Without colour, dotted outlines keep chains legible.
                        dotted: !app.color && app.chains.is_some(),
                        cell: app.cell.and_then(|h| Some((h, h.try_inverse()?))),
                    });
                }
            }
            if let Some(w) = app.walls {
                let c = theme.wall();
                for (x1, y1, x2, y2) in [
                    (w[0], w[2], w[1], w[2]),
                    (w[1], w[2], w[1], w[3]),
                    (w[1], w[3], w[0], w[3]),
                    (w[0], w[3], w[0], w[2]),
                ] {
                    ctx.draw(&Line {
                        x1,
                        y1,
                        x2,
                        y2,
                        color: c,
                    });
                }
            }
            if let Some(h) = app.cell {
                let c = theme.wall();
                let (a1, a2) = (h.column(0).into_owned(), h.column(1).into_owned());
                let corners = [Vec2::zeros(), a1, a1 + a2, a2];
                for k in 0..4 {
                    let (p, q) = (corners[k], corners[(k + 1) % 4]);
                    ctx.draw(&Line {
                        x1: p.x,
                        y1: p.y,
                        x2: q.x,
                        y2: q.y,
                        color: c,
                    });
                }
            }
            if let Some(chains) = app.chains.as_ref() {
                ctx.layer();
                for c in chains.iter().filter(|c| c.strength >= CHAIN_FLOOR) {
                    let class = ((c.strength * 3.0) as usize).min(2);
                    let color = theme.chain(class);
                    let offsets: &[Real] = if class == 2 { &[-0.5, 0.5] } else { &[0.0] };
                    for seg in [(c.a, c.point), (c.point, c.b)] {
                        let d = seg.1 - seg.0;
                        let n = Vec2::new(-d.y, d.x) / d.norm().max(1e-300) * dot;
                        for &o in offsets {
                            ctx.draw(&Line {
                                x1: seg.0.x + o * n.x,
                                y1: seg.0.y + o * n.y,
                                x2: seg.1.x + o * n.x,
                                y2: seg.1.y + o * n.y,
                                color,
                            });
                        }
                    }
                }
            }
        });
    f.render_widget(canvas, inner);
}

/// The box to show: the walls, the periodic cell's bounding box, or the
/// grains' extent without either.
fn box_bounds(app: &App) -> Option<[Real; 4]> {
    if let Some(w) = app.walls {
        // While a pluviated sample falls, its box is far taller than the
        // grains: follow them, between the side walls and from the floor.
        if !app.status.has_box {
            if let Some(g) = grain_extent(app) {
                return Some([w[0], w[1], w[2], g[3].min(w[3]).max(w[2] + (w[1] - w[0]))]);
            }
        }
        return Some(w);
    }
    if let Some(h) = app.cell {
        return Some(crate::model::cell::bounding_box(&h));
    }
    grain_extent(app)
}

/// The box around every grain.
fn grain_extent(app: &App) -> Option<[Real; 4]> {
    let shapes = app.shapes.as_deref()?;
    let mut b = [Real::MAX, Real::MIN, Real::MAX, Real::MIN];
    for (g, p) in app.poses.iter().enumerate().take(shapes.grains()) {
        let r = (shapes.start[g]..shapes.start[g + 1])
            .map(|k| shapes.offset[k as usize].norm() + shapes.radius[k as usize])
            .fold(0.0, Real::max);
        b = [
            b[0].min(p.pos.x - r),
            b[1].max(p.pos.x + r),
            b[2].min(p.pos.y - r),
            b[3].max(p.pos.y + r),
        ];
    }
    (b[0] < b[1] && b[2] < b[3]).then_some(b)
}

/// Canvas bounds showing `b` zoomed and panned, with square braille dots
/// (a cell is 2×4 dots and about twice as tall as wide).
pub fn view(
    b: [Real; 4],
    zoom: Real,
    pan: (Real, Real),
    cols: u16,
    rows: u16,
) -> ([Real; 2], [Real; 2]) {
    let (w, h) = ((b[1] - b[0]) * 1.04, (b[3] - b[2]) * 1.04);
    let c = (
        0.5 * (b[0] + b[1]) + pan.0 * (b[1] - b[0]),
        0.5 * (b[2] + b[3]) + pan.1 * (b[3] - b[2]),
    );
    let (dx, dy) = (2.0 * cols as Real, 4.0 * rows as Real);
    let s = (w / dx).max(h / dy) / zoom;
    let (hw, hh) = (0.5 * s * dx, 0.5 * s * dy);
    ([c.0 - hw, c.0 + hw], [c.1 - hh, c.1 + hh])
}

/// Grain outlines: the arcs of each member disk outside its siblings.
struct Outlines<'a> {
    shapes: &'a Shapes,
    poses: &'a [Pose],
    /// Metres per braille dot.
    dot: Real,
    color: Color,
    dotted: bool,
    /// A periodic cell's matrix and its inverse: each grain is drawn at
    /// its nine nearest images, only inside the cell.
    cell: Option<(Mat2, Mat2)>,
}

/// The lattice shifts a grain is drawn at: itself only without a cell,
/// its nearest images in one.
const IMAGES: [(Real, Real); 9] = [
    (0.0, 0.0),
    (-1.0, -1.0),
    (0.0, -1.0),
    (1.0, -1.0),
    (-1.0, 0.0),
    (1.0, 0.0),
    (-1.0, 1.0),
    (0.0, 1.0),
    (1.0, 1.0),
];

impl Shape for Outlines<'_> {
    fn draw(&self, painter: &mut Painter) {
        let (xb, yb) = painter.bounds();
        let (xb, yb) = (*xb, *yb);
        let sh = self.shapes;
        let mut centres: Vec<(Vec2, Real)> = Vec::with_capacity(32);
        let images = if self.cell.is_some() {
            &IMAGES[..]
        } else {
            &IMAGES[..1]
        };
        let inside_cell = |p: Vec2| match self.cell {
            Some((_, inv)) => {
                let s = inv * p;
                (0.0..1.0).contains(&s.x) && (0.0..1.0).contains(&s.y)
            }
            None => true,
        };
        for ((g, pose), &(i, j)) in self
            .poses
            .iter()
            .enumerate()
            .flat_map(|gp| images.iter().map(move |ij| (gp, ij)))
        {
            let shift = self
                .cell
                .map_or(Vec2::zeros(), |(h, _)| h * Vec2::new(i, j));
            let range = sh.start[g] as usize..sh.start[g + 1] as usize;
            centres.clear();
            centres.extend(range.map(|k| {
                let o = sh.offset[k];
                let c = pose.pos
                    + shift
                    + Vec2::new(
                        pose.cos * o.x - pose.sin * o.y,
                        pose.sin * o.x + pose.cos * o.y,
                    );
                (c, sh.radius[k])
            }));
            for (k, &(c, r)) in centres.iter().enumerate() {
                if c.x + r < xb[0] || c.x - r > xb[1] || c.y + r < yb[0] || c.y - r > yb[1] {
                    continue;
                }
                let n = ((std::f64::consts::TAU * r / self.dot).ceil() as usize).clamp(6, 720);
                let stride = if self.dotted { 2 } else { 1 };
                for i in (0..n).step_by(stride) {
                    let a = std::f64::consts::TAU * i as Real / n as Real;
                    let p = c + Vec2::new(a.cos(), a.sin()) * r;
                    let inside = centres
                        .iter()
                        .enumerate()
                        .any(|(j, &(cj, rj))| j != k && (p - cj).norm_squared() < rj * rj * 0.98);
                    if inside || !inside_cell(p) {
                        continue;
                    }
                    if let Some((x, y)) = painter.get_point(p.x, p.y) {
                        painter.paint(x, y, self.color);
                    }
                }
            }
        }
    }
}
