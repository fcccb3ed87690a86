//! Drawing a [`Figure`] with plotters. PNGs are drawn at [`SUPERSAMPLE`]× the size and
//! box-filtered down, because plotters' bitmap lines are not anti-aliased.

use super::{font, Figure, Legend, Panel, Stroke};
use crate::output::{self, Image8};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::ops::Range;

/// Linear supersampling factor of PNG output.
pub const SUPERSAMPLE: u32 = 3;

/// Curve colours, distinct for common colour-vision deficiencies (Okabe–Ito, black last);
/// the diagrams of `illum figures` use them too.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
    RGBColor(0, 0, 0),
];

/// Something drawn with plotters on any backend: a plot ([`Figure`]) or a diagram.
pub trait Drawable {
    /// Draws on `root`, lines and text `s` times their nominal size (the supersampling).
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
        s: u32,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static;
}

impl Drawable for Figure {
    fn draw_on<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, Shift>,
        s: u32,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        draw(root, self, s)
    }
}

/// The PNG file of `d` at `size`: drawn at [`SUPERSAMPLE`]× and box-filtered down.
pub fn png(d: &impl Drawable, (w, h): (u32, u32)) -> anyhow::Result<Vec<u8>> {
    let s = SUPERSAMPLE;
    let mut big = vec![0u8; (w * s) as usize * (h * s) as usize * 3];
    d.draw_on(BitMapBackend::with_buffer(&mut big, (w * s, h * s)).into_drawing_area(), s)?;
    let image = Image8 { width: w, height: h, channels: 3, data: downsample(&big, (w, h), s) };
    let mut file = Vec::new();
    output::write_png(&mut file, &image)?;
    Ok(file)
}

/// The SVG document of `d` at `size`.
pub fn svg(d: &impl Drawable, size: (u32, u32)) -> anyhow::Result<Vec<u8>> {
    let mut svg = String::new();
    d.draw_on(SVGBackend::with_string(&mut svg, size).into_drawing_area(), 1)?;
    Ok(svg.into_bytes())
}

/// The mean of each `s × s` block of an RGB image `s` times the size `(w, h)`.
fn downsample(big: &[u8], (w, h): (u32, u32), s: u32) -> Vec<u8> {
    let (w, h, s) = (w as usize, h as usize, s as usize);
    let mut out = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let sum: u32 = (0..s * s)
                    .map(|k| big[((y * s + k / s) * w * s + x * s + k % s) * 3 + c] as u32)
                    .sum();
                out.push(((sum + (s * s) as u32 / 2) / (s * s) as u32) as u8);
            }
        }
    }
    out
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws `fig` on `root`; every length is in 1/`s` pixels of the final image.
fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
    s: u32,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let drawn: DrawResult<DB> = (|| {
        root.fill(&WHITE)?;
        // A top margin: the ab_glyph backend draws text a little above its layout box.
        let body = root.margin(6 * s, 0, 0, 0).titled(&fig.title, (font::FAMILY, 20 * s))?;
        let areas = body.split_evenly((fig.panels.len().max(1), 1));
        for (area, panel) in areas.iter().zip(&fig.panels) {
            draw_panel(area, panel, s)?;
        }
        root.present()
    })();
    drawn.map_err(|e| anyhow::anyhow!("drawing the plot: {e}"))
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    s: u32,
) -> DrawResult<DB> {
    let (x, y) = ranges(panel);
    let mut chart = ChartBuilder::on(area)
        .margin(10 * s)
        .x_label_area_size(40 * s)
        .y_label_area_size(58 * s)
        .build_cartesian_2d(x, y.clone())?;
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_labels(10)
        .y_labels(if area.dim_in_pixel().1 < 250 * s { 5 } else { 10 })
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((font::FAMILY, 13 * s))
        .axis_desc_style((font::FAMILY, 15 * s))
        .set_all_tick_mark_size(4 * s)
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(222, 222, 222).stroke_width(s))
        .axis_style(RGBColor(60, 60, 60).stroke_width(s))
        .draw()?;
    for (i, series) in panel.series.iter().enumerate() {
        let style = PALETTE[series.colour.unwrap_or(i) % PALETTE.len()].stroke_width(2 * s);
        for (k, run) in clip_runs(&series.points, &y).into_iter().enumerate() {
            let anno = match series.stroke {
                Stroke::Solid => chart.draw_series(LineSeries::new(run.clone(), style))?,
                Stroke::Dashed => {
                    chart.draw_series(DashedLineSeries::new(run.clone(), 8 * s, 5 * s, style))?
                }
            };
            // One legend entry per series, however many runs clipping made.
            if k == 0 && !series.label.is_empty() {
                let stroke = series.stroke;
                anno.label(&series.label).legend(move |p| legend_line(p, s, style, stroke));
            }
            if series.dots {
                chart.draw_series(run.iter().map(|&p| Circle::new(p, 3 * s, style.filled())))?;
            }
        }
    }
    draw_markers(&mut chart, panel, &y, s)?;
    let entries = panel.series.iter().filter(|c| !c.label.is_empty()).count()
        + panel.markers.iter().filter(|m| !m.label.is_empty()).count();
    if entries == 0 {
        return Ok(());
    }
    let position = match panel.legend {
        Legend::UpperRight => SeriesLabelPosition::UpperRight,
        Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
        Legend::LowerRight => SeriesLabelPosition::LowerRight,
        Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
        Legend::MiddleLeft => SeriesLabelPosition::MiddleLeft,
        Legend::At(x, y) => {
            let (px, py) = chart.backend_coord(&(x, y));
            let (ox, oy) = chart.plotting_area().get_base_pixel();
            SeriesLabelPosition::Coordinate(px - ox, py - oy)
        }
    };
    chart
        .configure_series_labels()
        .position(position)
        .margin(6 * s)
        .legend_area_size(30 * s)
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(180, 180, 180).stroke_width(s))
        .label_font((font::FAMILY, if entries > 5 { 12 } else { 13 } * s))
        .draw()
}

/// The legend's sample of a curve: a 22 px line, dashed like the curve.
fn legend_line<'a, DB: DrawingBackend + 'a>(
    (x, y): (i32, i32),
    s: u32,
    style: ShapeStyle,
    stroke: Stroke,
) -> impl IntoDynElement<'a, DB, (i32, i32)> {
    let px = |v: i32| v * s as i32;
    let (first, second) = match stroke {
        Stroke::Solid => ((0, 22), (0, 22)),
        Stroke::Dashed => ((0, 9), (13, 22)),
    };
    EmptyElement::at((x, y))
        + PathElement::new(vec![(px(first.0), 0), (px(first.1), 0)], style)
        + PathElement::new(vec![(px(second.0), 0), (px(second.1), 0)], style)
}

fn draw_markers<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    panel: &Panel,
    y: &Range<f64>,
    s: u32,
) -> DrawResult<DB> {
    let style = RGBColor(70, 70, 70).stroke_width(s);
    let mut labelled: Vec<&str> = Vec::new();
    for m in &panel.markers {
        let line = [(m.x, y.start), (m.x, y.end)];
        let anno = chart.draw_series(DashedLineSeries::new(line, 5 * s, 4 * s, style))?;
        if !m.label.is_empty() && !labelled.contains(&m.label.as_str()) {
            labelled.push(&m.label);
            anno.label(&m.label).legend(move |p| legend_line(p, s, style, Stroke::Dashed));
        }
    }
    Ok(())
}

/// A tick label: at most 3 decimals, trailing zeros dropped, no `-0`.
fn tick(v: &f64) -> String {
    let text = format!("{v:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" => "0".to_string(),
        t => t.to_string(),
    }
}

/// The axes' ranges: as given, or the finite data's extent (y padded by 5 %).
fn ranges(panel: &Panel) -> (Range<f64>, Range<f64>) {
    let finite: Vec<(f64, f64)> = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let (x0, x1) = panel.x_range.unwrap_or_else(|| extent(finite.iter().map(|p| p.0)));
    let (y0, y1) = panel.y_range.unwrap_or_else(|| {
        let (lo, hi) = extent(finite.iter().map(|p| p.1));
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    });
    (widen(x0, x1), widen(y0, y1))
}

/// The least and greatest value, `(0, 1)` if there are none.
fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo.is_finite() {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

/// A range that plotters can draw: a degenerate one is widened by ±1.
fn widen(lo: f64, hi: f64) -> Range<f64> {
    if hi > lo {
        lo..hi
    } else {
        lo - 1.0..hi + 1.0
    }
}

/// The polyline `points` cut to `y.start ≤ y ≤ y.end` (dropping non-finite points): the
/// runs inside, each extended to where it crosses the boundary.
pub fn clip_runs(points: &[(f64, f64)], y: &Range<f64>) -> Vec<Vec<(f64, f64)>> {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let inside = |p: &(f64, f64)| finite(p) && (y.start..=y.end).contains(&p.1);
    let crossing = |a: (f64, f64), b: (f64, f64)| {
        let edge = if a.1.max(b.1) > y.end { y.end } else { y.start };
        let t = (edge - a.1) / (b.1 - a.1);
        (a.0 + t * (b.0 - a.0), edge)
    };
    let (mut runs, mut run) = (Vec::new(), Vec::new());
    let mut prev: Option<(f64, f64)> = None;
    for &p in points {
        match prev {
            Some(q) if finite(&p) && inside(&p) != inside(&q) => run.push(crossing(q, p)),
            _ => {}
        }
        if inside(&p) {
            run.push(p);
        } else if !run.is_empty() {
            runs.push(std::mem::take(&mut run));
        }
        prev = finite(&p).then_some(p);
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}
