//! Figures drawn with plotters, each written as SVG and PNG: a [`Plot`]
//! of curves, markers and run-outs on linear or logarithmic axes (decade
//! ticks), its legend outside the data, and the text in DejaVu Sans built
//! into the binary, so a PNG looks the same on a machine without fonts.
//! The run's figures are in [`cyclic`], the sample's in [`sample`].

pub mod cyclic;
pub mod sample;

pub use cyclic::{ru_gamma, stress_path};

use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::Once;

/// The font every figure uses, registered with plotters once.
pub(crate) const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        for style in [FontStyle::Normal, FontStyle::Bold] {
            let _ = plotters::style::register_font(FONT, style, FONT_BYTES);
        }
    });
}

/// A figure, drawn twice from the same description.
pub struct Figure {
    /// The SVG text.
    pub svg: String,
    /// The PNG bytes.
    pub png: Vec<u8>,
}

/// What draws into an area of either backend.
pub trait Draw {
    /// Draws into `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// A drawing error as text.
pub fn err<E: std::fmt::Debug>(e: E) -> String {
    format!("figure: {e:?}")
}

/// Draws `fig` at `size` pixels as SVG and as PNG.
pub fn render(fig: &impl Draw, size: (u32, u32)) -> Result<Figure, String> {
    register_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        fig.draw(&root)?;
        root.present().map_err(err)?;
    }
    let mut rgb = vec![0u8; 3 * size.0 as usize * size.1 as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        fig.draw(&root)?;
        root.present().map_err(err)?;
    }
    let mut png = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut png, size.0, size.1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        // The default level: within 2 % of the best's size on the run's
        // figures, at a third of its time, which was 8 % of a short
        // cyclic run's (docs/performance.md, "What the figures cost").
        enc.set_compression(png::Compression::Default);
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut w = enc.write_header().map_err(err)?;
        w.write_image_data(&rgb).map_err(err)?;
    }
    Ok(Figure { svg, png })
}

/// Writes `NAME.svg` and `NAME.png` into `dir`, each atomically.
pub fn write(dir: &std::path::Path, name: &str, fig: &Figure) -> std::io::Result<()> {
    super::output::write_atomic(&dir.join(format!("{name}.svg")), &fig.svg)?;
    super::output::write_atomic_bytes(&dir.join(format!("{name}.png")), &fig.png)
}

/// Series colours (colour-blind safe, Okabe–Ito).
pub const COLOURS: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// A marker shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Marker {
    /// Filled circle.
    Circle,
    /// Filled triangle.
    Triangle,
    /// Filled square.
    Square,
    /// Cross.
    Cross,
    /// Hollow circle.
    Ring,
    /// Hollow square.
    Box,
}

/// The marker of the k-th series.
pub fn marker(k: usize) -> Marker {
    [
        Marker::Circle,
        Marker::Triangle,
        Marker::Square,
        Marker::Cross,
        Marker::Ring,
        Marker::Box,
    ][k % 6]
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Look {
    /// A solid line.
    Line,
    /// A dashed line.
    Dashed,
    /// Markers only.
    Markers(Marker),
    /// A line through markers.
    LineMarkers(Marker),
    /// Arrows pointing right: tests that ran out without failing, at the
    /// last count reached.
    RunOut,
}

/// One series of a plot.
pub struct Series {
    /// Legend entry (empty: none).
    pub name: String,
    /// Points, in the axes' units.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub colour: RGBColor,
    /// How it is drawn.
    pub look: Look,
}

/// An axis: label with its unit, scale and, optionally, fixed bounds.
pub struct Axis {
    /// Label with the unit, e.g. `p' (kPa)`.
    pub label: String,
    /// Logarithmic, with decade ticks.
    pub log: bool,
    /// Bounds; `None` from the data.
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// A linear axis fitted to the data.
    pub fn linear(label: &str) -> Axis {
        Axis {
            label: label.into(),
            log: false,
            range: None,
        }
    }
    /// A logarithmic axis fitted to the data.
    pub fn log(label: &str) -> Axis {
        Axis {
            label: label.into(),
            log: true,
            range: None,
        }
    }
    /// With fixed bounds.
    pub fn range(mut self, lo: f64, hi: f64) -> Axis {
        self.range = Some((lo, hi));
        self
    }
}

/// A plot: a title, two axes, the series, and a note under the legend.
pub struct Plot {
    /// Title (shrunk to fit the width).
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Series, drawn in order.
    pub series: Vec<Series>,
    /// Lines of text under the legend.
    pub notes: Vec<String>,
}

/// Plots one above the other, sharing the width (and, when their x axes
/// are alike, the reading of it).
pub struct Stack(pub Vec<Plot>);

impl Draw for Stack {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let n = self.0.len().max(1);
        let (_, h) = root.dim_in_pixel();
        let mut rest = root.clone();
        for (k, p) in self.0.iter().enumerate() {
            let (this, below) = if k + 1 < n {
                rest.split_vertically(
                    h as i32 * (k as i32 + 1) / n as i32 - h as i32 * k as i32 / n as i32,
                )
            } else {
                (rest.clone(), rest.clone())
            };
            p.draw(&this)?;
            rest = below;
        }
        Ok(())
    }
}

/// Width of the legend column, px.
const LEGEND_W: u32 = 210;

impl Draw for Plot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let (w, _) = root.dim_in_pixel();
        let title_h = if self.title.is_empty() { 0 } else { 34 };
        let (top, body) = root.split_vertically(title_h);
        if !self.title.is_empty() {
            draw_title(&top, &self.title)?;
        }
        let (plot, legend) = body.split_horizontally(w.saturating_sub(LEGEND_W));
        self.draw_axes(&plot)?;
        draw_legend(&legend, &self.series, &self.notes)
    }
}

/// The title, centred, in the largest size up to 18 px that fits.
pub(crate) fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let mut size = 18.0;
    let (tw, th) = loop {
        let font: TextStyle = (FONT, size).into_font().into();
        let (tw, th) = area.estimate_text_size(title, &font).map_err(err)?;
        if tw + 20 <= w || size <= 9.0 {
            break (tw, th);
        }
        size -= 1.0;
    };
    let x = (w.saturating_sub(tw) / 2) as i32;
    let y = (h.saturating_sub(th) / 2) as i32;
    area.draw(&Text::new(
        title.to_string(),
        (x, y),
        (FONT, size).into_font().color(&BLACK),
    ))
    .map_err(err)
}

/// The bounds of `values` on an axis, padded, or the axis's own.
fn bounds(axis: &Axis, values: impl Iterator<Item = f64>) -> (f64, f64) {
    if let Some(r) = axis.range {
        return r;
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!axis.log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if axis.log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if axis.log {
        // Out to the decades around the data.
        (
            10f64.powf(lo.log10().floor()),
            10f64.powf((hi.log10() + 1e-9).ceil().max(lo.log10().floor() + 1.0)),
        )
    } else {
        let pad = 0.05 * (hi - lo).max(hi.abs().max(1e-12) * 1e-3);
        (lo - pad, hi + pad)
    }
}

/// A tick label: short, without trailing zeros.
pub(crate) fn tick(v: f64) -> String {
    // Key points computed as sums of steps can miss 0 by rounding.
    if v.abs() < 1e-12 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.0e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

impl Plot {
    fn draw_axes<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let x = bounds(
            &self.x,
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0)),
        );
        let y = bounds(
            &self.y,
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1)),
        );
        let mut b = ChartBuilder::on(area);
        b.margin(8).x_label_area_size(46).y_label_area_size(64);
        // One generic body for the four combinations of scales.
        macro_rules! body {
            ($xr:expr, $yr:expr) => {{
                let mut chart = b.build_cartesian_2d($xr, $yr).map_err(err)?;
                chart
                    .configure_mesh()
                    .x_desc(self.x.label.as_str())
                    .y_desc(self.y.label.as_str())
                    .x_label_formatter(&|v| tick(*v))
                    .y_label_formatter(&|v| tick(*v))
                    .label_style((FONT, 13))
                    .axis_desc_style((FONT, 15))
                    .light_line_style(RGBColor(238, 238, 238))
                    .bold_line_style(RGBColor(215, 215, 215))
                    .draw()
                    .map_err(err)?;
                for s in &self.series {
                    series(&mut chart, s)?;
                }
                Ok(())
            }};
        }
        match (self.x.log, self.y.log) {
            (false, false) => body!(x.0..x.1, y.0..y.1),
            (true, false) => body!((x.0..x.1).log_scale(), y.0..y.1),
            (false, true) => body!(x.0..x.1, (y.0..y.1).log_scale()),
            (true, true) => body!((x.0..x.1).log_scale(), (y.0..y.1).log_scale()),
        }
    }
}

/// Runs `$body` with `$e` bound to the element of marker `$m` at `$p`
/// (its shape in pixels around the point), in either coordinate system.
macro_rules! with_marker {
    ($m:expr, $p:expr, $colour:expr, |$e:ident| $body:expr) => {{
        let fill = $colour.filled();
        let line = $colour.stroke_width(2);
        let at = EmptyElement::at($p);
        match $m {
            Marker::Circle => {
                let $e = at + Circle::new((0, 0), 5, fill);
                $body
            }
            Marker::Ring => {
                let $e = at + Circle::new((0, 0), 5, line);
                $body
            }
            Marker::Triangle => {
                let $e = at + Polygon::new(vec![(0, -6), (-6, 5), (6, 5)], fill);
                $body
            }
            Marker::Square => {
                let $e = at + Rectangle::new([(-5, -5), (5, 5)], fill);
                $body
            }
            Marker::Box => {
                let $e = at + Rectangle::new([(-5, -5), (5, 5)], line);
                $body
            }
            Marker::Cross => {
                let $e = at
                    + PathElement::new(vec![(-5, -5), (5, 5)], line)
                    + PathElement::new(vec![(-5, 5), (5, -5)], line);
                $body
            }
        }
    }};
}

/// A run-out arrow at `$p`, pointing right.
macro_rules! arrow {
    ($p:expr, $colour:expr) => {{
        let line = $colour.stroke_width(2);
        EmptyElement::at($p)
            + PathElement::new(vec![(0, 0), (16, 0)], line)
            + PathElement::new(vec![(10, -5), (16, 0), (10, 5)], line)
    }};
}

/// Draws one series into a chart.
fn series<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    s: &Series,
) -> Result<(), String>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let pts: Vec<(f64, f64)> = s
        .points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let line = s.colour.stroke_width(2);
    match s.look {
        Look::Line | Look::LineMarkers(_) => {
            chart
                .draw_series(LineSeries::new(pts.iter().copied(), line))
                .map_err(err)?;
        }
        Look::Dashed => {
            chart
                .draw_series(DashedLineSeries::new(pts.iter().copied(), 8, 5, line))
                .map_err(err)?;
        }
        Look::RunOut => {
            for &p in &pts {
                chart
                    .draw_series(std::iter::once(arrow!(p, s.colour)))
                    .map_err(err)?;
            }
        }
        Look::Markers(_) => {}
    }
    if let Look::Markers(m) | Look::LineMarkers(m) = s.look {
        for &p in &pts {
            with_marker!(m, p, s.colour, |e| chart
                .draw_series(std::iter::once(e))
                .map_err(err)?);
        }
    }
    Ok(())
}

/// The legend, in its own column beside the plot: a sample of each named
/// series, then the notes, wrapped.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[Series],
    notes: &[String],
) -> Result<(), String> {
    let font = (FONT, 13).into_font().color(&BLACK);
    let mut y = 24;
    for s in series.iter().filter(|s| !s.name.is_empty()) {
        let line = s.colour.stroke_width(2);
        match s.look {
            Look::Line | Look::LineMarkers(_) => {
                area.draw(&PathElement::new(vec![(6, y), (36, y)], line))
                    .map_err(err)?;
            }
            Look::Dashed => {
                area.draw(&PathElement::new(vec![(6, y), (16, y)], line))
                    .map_err(err)?;
                area.draw(&PathElement::new(vec![(24, y), (36, y)], line))
                    .map_err(err)?;
            }
            Look::RunOut => area.draw(&arrow!((10, y), s.colour)).map_err(err)?,
            Look::Markers(_) => {}
        }
        if let Look::Markers(m) | Look::LineMarkers(m) = s.look {
            with_marker!(m, (21, y), s.colour, |e| area.draw(&e).map_err(err)?);
        }
        for (k, l) in textwrap::wrap(&s.name, 22).iter().enumerate() {
            area.draw(&Text::new(
                l.to_string(),
                (44, y - 7 + 16 * k as i32),
                font.clone(),
            ))
            .map_err(err)?;
            if k > 0 {
                y += 16;
            }
        }
        y += 22;
    }
    y += 8;
    let small = (FONT, 12).into_font().color(&RGBColor(80, 80, 80));
    for n in notes {
        for l in textwrap::wrap(n, 30) {
            area.draw(&Text::new(l.to_string(), (6, y), small.clone()))
                .map_err(err)?;
            y += 15;
        }
        y += 6;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(0.5), "0.5");
        assert_eq!(tick(10.0), "10");
        assert_eq!(tick(-4.224), "-4.224");
        assert_eq!(tick(1e-5), "1e-5");
        assert_eq!(tick(-1.1e-16), "0");
    }

    #[test]
    fn log_bounds_are_decades() {
        let a = Axis::log("N");
        assert_eq!(bounds(&a, [0.5, 31.0].into_iter()), (0.1, 100.0));
        assert_eq!(bounds(&a, [1.0, 1.0].into_iter()), (1.0, 10.0));
    }
}
