//! Geometric diagrams (arrows, lines, arcs, dots, labels) drawn with plotters, as PNG or
//! SVG. A [`Diagram`] is data in its own coordinates (y up, one unit the same length on
//! both axes), so tests check the vectors behind the picture; [`png()`] and [`svg()`] draw it.

use crate::plot::{self, font};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Diagram colours: the plots' (Okabe–Ito, black last).
pub use crate::plot::draw::PALETTE;

/// A point in the diagram's coordinates.
pub type Point = (f64, f64);

/// One thing drawn; `colour` indexes [`PALETTE`].
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// An arrow from `from` to `to`, its label just beyond the head.
    Arrow {
        /// The tail.
        from: Point,
        /// The head.
        to: Point,
        /// Palette index.
        colour: usize,
        /// Text beyond the head.
        label: String,
    },
    /// A polyline, solid or dashed.
    Line {
        /// The vertices in order.
        points: Vec<Point>,
        /// Palette index.
        colour: usize,
        /// Dashed (construction lines).
        dashed: bool,
    },
    /// A circular arc about `centre` from angle `from` to `to` (radians, anticlockwise
    /// from +x), labelled just outside its middle.
    Arc {
        /// The centre.
        centre: Point,
        /// The radius.
        radius: f64,
        /// Start and end angles, radians.
        angles: (f64, f64),
        /// Palette index.
        colour: usize,
        /// The angle's name.
        label: String,
    },
    /// A filled dot, with a label beside it.
    Dot {
        /// Where.
        at: Point,
        /// Palette index.
        colour: usize,
        /// Text beside it.
        label: String,
        /// Which side of the dot the label sits on.
        side: Side,
    },
    /// Text centred at a point.
    Text {
        /// The centre of the text.
        at: Point,
        /// The text.
        text: String,
    },
}

/// Where a dot's label sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Above, to the right.
    UpperRight,
    /// Above, to the left.
    UpperLeft,
    /// Below, to the right.
    LowerRight,
    /// Above, centred.
    Above,
}

/// A titled diagram: shapes within a view box.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagram {
    /// The title.
    pub title: String,
    /// The x range shown.
    pub x: (f64, f64),
    /// The y range shown.
    pub y: (f64, f64),
    /// What is drawn, in order (later over earlier).
    pub shapes: Vec<Shape>,
}

impl Diagram {
    /// The tail and head of the first arrow whose label starts with `label` (for tests).
    pub fn arrow(&self, label: &str) -> Option<(Point, Point)> {
        self.shapes.iter().find_map(|s| match s {
            Shape::Arrow { from, to, label: l, .. } if l.starts_with(label) => Some((*from, *to)),
            _ => None,
        })
    }
}

/// The PNG file of `d` at `size`.
pub fn png(d: &Diagram, size: (u32, u32)) -> anyhow::Result<Vec<u8>> {
    font::register()?;
    plot::draw::png(d, size)
}

/// The SVG document of `d` at `size`.
pub fn svg(d: &Diagram, size: (u32, u32)) -> anyhow::Result<Vec<u8>> {
    font::register()?;
    plot::draw::svg(d, size)
}

impl plot::draw::Drawable for Diagram {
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

/// Maps diagram coordinates to backend pixels: the view box fitted, centred, below the title.
struct View {
    scale: f64,
    origin: (f64, f64),
    s: u32,
}

impl View {
    fn new(d: &Diagram, (w, h): (u32, u32), s: u32) -> View {
        let top = 40.0 * s as f64;
        let (bw, bh) = (d.x.1 - d.x.0, d.y.1 - d.y.0);
        let scale = (w as f64 / bw).min((h as f64 - top) / bh);
        let ox = (w as f64 - bw * scale) / 2.0 - d.x.0 * scale;
        let oy = top + (h as f64 - top - bh * scale) / 2.0 + d.y.1 * scale;
        View { scale, origin: (ox, oy), s }
    }

    fn px(&self, (x, y): Point) -> (i32, i32) {
        ((self.origin.0 + x * self.scale) as i32, (self.origin.1 - y * self.scale) as i32)
    }

    /// A length of `v` final-image pixels in backend pixels.
    fn len(&self, v: u32) -> u32 {
        v * self.s
    }
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, d: &Diagram, s: u32) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let view = View::new(d, root.dim_in_pixel(), s);
    let drawn: DrawResult<DB> = (|| {
        root.fill(&WHITE)?;
        let title = TextStyle::from((font::FAMILY, 19 * s)).pos(Pos::new(HPos::Center, VPos::Top));
        root.draw(&Text::new(
            d.title.clone(),
            (root.dim_in_pixel().0 as i32 / 2, 8 * s as i32),
            title,
        ))?;
        for shape in &d.shapes {
            draw_shape(&root, &view, shape)?;
        }
        root.present()
    })();
    drawn.map_err(|e| anyhow::anyhow!("drawing the diagram: {e}"))
}

fn label_style(view: &View, colour: RGBColor) -> TextStyle<'static> {
    let style = TextStyle::from((font::FAMILY, view.len(15)));
    TextStyle { color: colour.to_backend_color(), ..style }
        .pos(Pos::new(HPos::Center, VPos::Center))
}

fn draw_shape<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &View,
    shape: &Shape,
) -> DrawResult<DB> {
    match shape {
        Shape::Arrow { from, to, colour, label } => {
            draw_arrow(root, view, (*from, *to), PALETTE[*colour % 8], label)
        }
        Shape::Line { points, colour, dashed } => {
            let style = PALETTE[*colour % 8].stroke_width(view.len(1) + view.len(1) / 2);
            let pts: Vec<_> = points.iter().map(|&p| view.px(p)).collect();
            if *dashed {
                root.draw(&DashedPathElement::new(
                    pts,
                    view.len(7) as i32,
                    view.len(5) as i32,
                    style,
                ))
            } else {
                root.draw(&PathElement::new(pts, style))
            }
        }
        Shape::Arc { centre, radius, angles, colour, label } => {
            draw_arc(root, view, (*centre, *radius), *angles, PALETTE[*colour % 8], label)
        }
        Shape::Dot { at, colour, label, side } => {
            let c = PALETTE[*colour % 8];
            let (x, y) = view.px(*at);
            root.draw(&Circle::new((x, y), view.len(4), c.filled()))?;
            let off = view.len(6) as i32;
            let (h, v, dx, dy) = match side {
                Side::UpperRight => (HPos::Left, VPos::Bottom, off, -off),
                Side::UpperLeft => (HPos::Right, VPos::Bottom, -off, -off),
                Side::LowerRight => (HPos::Left, VPos::Top, off, off),
                Side::Above => (HPos::Center, VPos::Bottom, 0, -off),
            };
            let style = label_style(view, c).pos(Pos::new(h, v));
            root.draw(&Text::new(label.clone(), (x + dx, y + dy), style))
        }
        Shape::Text { at, text } => {
            root.draw(&Text::new(text.clone(), view.px(*at), label_style(view, PALETTE[7])))
        }
    }
}

/// A line with a filled triangular head, and its label beyond the head.
fn draw_arrow<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &View,
    (from, to): (Point, Point),
    colour: RGBColor,
    label: &str,
) -> DrawResult<DB> {
    let (a, b) = (view.px(from), view.px(to));
    let (dx, dy) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
    let length = dx.hypot(dy).max(1.0);
    let (ux, uy) = (dx / length, dy / length);
    let head = view.len(14) as f64;
    let base = (b.0 as f64 - ux * head, b.1 as f64 - uy * head);
    let side = |k: f64| ((base.0 - uy * k) as i32, (base.1 + ux * k) as i32);
    let shaft_end = (base.0 as i32, base.1 as i32);
    root.draw(&PathElement::new(vec![a, shaft_end], colour.stroke_width(view.len(2))))?;
    let half = head * 0.4;
    root.draw(&Polygon::new(vec![b, side(half), side(-half)], colour.filled()))?;
    let gap = view.len(16) as f64;
    let at = ((b.0 as f64 + ux * gap) as i32, (b.1 as f64 + uy * gap) as i32);
    root.draw(&Text::new(label.to_string(), at, label_style(view, colour)))
}

/// An arc of a circle, drawn as a polyline, labelled outside its middle.
fn draw_arc<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &View,
    (centre, radius): (Point, f64),
    (a0, a1): (f64, f64),
    colour: RGBColor,
    label: &str,
) -> DrawResult<DB> {
    let at = |t: f64, r: f64| (centre.0 + r * t.cos(), centre.1 + r * t.sin());
    let pts: Vec<_> =
        (0..=48).map(|k| view.px(at(a0 + (a1 - a0) * k as f64 / 48.0, radius))).collect();
    root.draw(&PathElement::new(pts, colour.stroke_width(view.len(1) + view.len(1) / 2)))?;
    let mid = view.px(at((a0 + a1) / 2.0, radius + 0.09));
    root.draw(&Text::new(label.to_string(), mid, label_style(view, colour)))
}
