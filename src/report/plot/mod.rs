//! Drawing: line panels on linear or log axes ([`lines`]), pairwise scatter
//! projections ([`scatter`]) and strip charts ([`strips`]) as PNG, through
//! plotters' bitmap backend with an embedded DejaVu font, so every machine
//! draws the same pictures. Each takes the data
//! of one figure and draws it; none computes what the figure shows.
//!
//! Every figure is drawn at [`SUPERSAMPLE`] times its size and averaged down,
//! so lines and text are anti-aliased: a dense time history (15 000 samples
//! across 1 100 pixels) reads as a smooth curve instead of a staircase of
//! pixel-snapped one-pixel segments.

mod lines;
mod scatter;
mod strips;

use std::path::Path;

use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;

use crate::error::{Error, Result};
use crate::style::Rgb;

pub use lines::{grid, lines_and_flags, stacked, Axes, Flags, Panel};
pub use scatter::{pairwise, Points};
pub use strips::{strips, Category};

/// Width and height of every figure in pixels.
pub const SIZE: (u32, u32) = (1200, 800);

/// How many times larger than [`SIZE`] a figure is drawn before it is averaged down.
pub const SUPERSAMPLE: u32 = 3;

/// A length in output pixels, in drawing pixels.
const fn px(v: i32) -> i32 {
    v * SUPERSAMPLE as i32
}

/// A line width in output pixels, in drawing pixels.
const fn width(v: u32) -> u32 {
    v * SUPERSAMPLE
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

fn color(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn register_fonts() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> Error + '_ {
    move |e| Error::Drawing {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Draws a figure at [`SUPERSAMPLE`]× into memory, averages it down to [`SIZE`]
/// and writes the PNG.
fn render(path: &Path, title: &str, draw: impl FnOnce(&Area) -> Result<()>) -> Result<()> {
    register_fonts();
    let (w, h) = (SIZE.0 * SUPERSAMPLE, SIZE.1 * SUPERSAMPLE);
    let mut big = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut big, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err(path))?;
        // The title in a band of its own, centred on its middle line (plotters'
        // `titled` anchors the glyphs' top, which the enlarged font overshoots).
        let (band, body) = root.split_vertically(px(44));
        let style = TextStyle::from(("sans-serif", px(26)).into_font())
            .pos(Pos::new(HPos::Center, VPos::Center));
        band.draw(&Text::new(
            title.to_string(),
            (px(SIZE.0 as i32) / 2, px(24)),
            style,
        ))
        .map_err(err(path))?;
        draw(&body)?;
        root.present().map_err(err(path))?;
    }
    let s = SUPERSAMPLE as usize;
    let (ow, oh) = (SIZE.0 as usize, SIZE.1 as usize);
    let mut small = vec![0u8; ow * oh * 3];
    for y in 0..oh {
        for x in 0..ow {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..s {
                    let row = (y * s + dy) * w as usize;
                    for dx in 0..s {
                        sum += big[(row + x * s + dx) * 3 + c] as u32;
                    }
                }
                let n = (s * s) as u32;
                small[(y * ow + x) * 3 + c] = ((sum + n / 2) / n) as u8;
            }
        }
    }
    let mut out = BitMapBackend::new(path, SIZE);
    out.blit_bitmap((0, 0), SIZE, &small).map_err(err(path))?;
    out.present().map_err(err(path))?;
    Ok(())
}

/// A named line of `(x, y)` points.
pub struct Line<'a> {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: Rgb,
    /// The points.
    pub points: &'a [(f64, f64)],
    /// Drawn thinner and lighter when true (a reference such as the baseline).
    pub faint: bool,
}

/// A shaded band: its colour and `(x, low, high)` points.
pub type Band = (Rgb, Vec<(f64, f64, f64)>);

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-300 {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Draws a line one element per segment: plotters fills a wide polyline as one
/// polygon around the whole path, and where a jagged signal makes that polygon
/// cross itself the overlaps are left unfilled (a hollow, doubled line). A
/// single segment's outline is a convex quad and fills solid; a dot of the
/// line's width at each vertex rounds the joints.
fn draw_segments<X, Y>(
    chart: &mut ChartContext<'_, BitMapBackend<'_>, Cartesian2d<X, Y>>,
    pts: &[(f64, f64)],
    style: ShapeStyle,
    path: &Path,
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let w = style.stroke_width as i32;
    chart
        .draw_series(
            pts.windows(2)
                .map(|s| PathElement::new(vec![s[0], s[1]], style)),
        )
        .map_err(err(path))?;
    if w > 2 {
        let joint = ShapeStyle {
            filled: true,
            ..style
        };
        chart
            .draw_series(pts.iter().map(|p| Circle::new(*p, w / 2, joint)))
            .map_err(err(path))?;
    }
    Ok(())
}

/// Tick labels with as many decimals as the axis span needs (about eight ticks).
fn ticks(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let span = (hi - lo).abs().max(1e-300);
    let big = lo.abs().max(hi.abs());
    let step = span / 8.0;
    let decimals = (-step.log10()).ceil().clamp(0.0, 10.0) as usize;
    move |v: &f64| {
        if !(1e-3..1e5).contains(&big) {
            format!("{v:.1e}")
        } else if v.abs() < step * 1e-6 {
            "0".into()
        } else {
            format!("{v:.decimals$}")
        }
    }
}

/// The house style of a chart's mesh: label and axis-description sizes in
/// output pixels, light grey grid lines (`bold` the major ones) and a black axis.
fn house_mesh<'m, 'a, 'b, X, Y, XT, YT, DB: DrawingBackend>(
    mesh: &'m mut MeshStyle<'a, 'b, X, Y, DB>,
    (labels, descriptions): (i32, i32),
    bold: RGBColor,
) -> &'m mut MeshStyle<'a, 'b, X, Y, DB>
where
    X: Ranged<ValueType = XT> + ValueFormatter<XT>,
    Y: Ranged<ValueType = YT> + ValueFormatter<YT>,
{
    mesh.label_style(("sans-serif", px(labels)))
        .axis_desc_style(("sans-serif", px(descriptions)))
        .bold_line_style(bold.stroke_width(width(1)))
        .light_line_style(RGBColor(240, 240, 240).stroke_width(width(1)))
        .axis_style(BLACK.stroke_width(width(1)))
        // Ticks long enough to read as ticks: at the default size, drawn at
        // the supersampled scale, they shrink to a stray dot after each label.
        .set_all_tick_mark_size(px(5))
}
