//! The lecture's interpolation constructions on one triangle, with the values the
//! renderers' own weights give ([`crossing`], the screen-space scan of
//! [`crate::shade::polygon_scan`]): Gouraud's intensities at the edge points 4, 5 and the
//! scan-line point p, and Phong's normals interpolated along an edge and a scan line.

use super::diagram::{Diagram, Point, Shape, Side};
use crate::shade::polygon_scan::crossing;
use glam::Vec2;

/// The triangle's vertices 1, 2, 3 (y up; vertex 1 on top, as in the lecture's figure).
pub const VERTICES: [Vec2; 3] = [Vec2::new(0.3, 2.0), Vec2::new(-1.3, 0.0), Vec2::new(1.5, 0.6)];
/// The vertex intensities I_1, I_2, I_3 of the Gouraud construction.
pub const INTENSITIES: [f32; 3] = [0.9, 0.3, 0.6];
/// The scan line's y.
pub const SCAN_Y: f32 = 1.1;
/// Where p lies between 4 and 5, as a fraction of x_5 − x_4.
pub const P_FRACTION: f32 = 0.6;

/// The points 4 (on edge 1–2) and 5 (on edge 1–3) where the scan line crosses the
/// triangle, each with its weight t from vertex 1: the value there is (1 − t) A_1 + t A_k.
pub fn edge_points() -> [(Vec2, f32); 2] {
    [1, 2].map(|k| {
        let c = crossing(0, k, VERTICES[0], VERTICES[k as usize], SCAN_Y)
            .expect("the scan line crosses both edges from vertex 1");
        (Vec2::new(c.x, SCAN_Y), c.t)
    })
}

/// The scan-line point p and its weight from 4 towards 5: the same linear weight as an
/// edge's, `(x_p − x_4)/(x_5 − x_4)`, got by scanning the segment 4–5 across x.
pub fn scan_point(x4: f32, x5: f32) -> (Vec2, f32) {
    let xp = x4 + P_FRACTION * (x5 - x4);
    let c =
        crossing(4, 5, Vec2::new(0.0, x4), Vec2::new(0.0, x5), xp).expect("p lies between 4 and 5");
    (Vec2::new(xp, SCAN_Y), c.t)
}

/// `(1 − t) a + t b`.
fn mix(a: f32, b: f32, t: f32) -> f32 {
    (1.0 - t) * a + t * b
}

/// The Gouraud values: I_4, I_5 and I_p.
pub fn gouraud_values() -> (f32, f32, f32) {
    let [(p4, t4), (p5, t5)] = edge_points();
    let i4 = mix(INTENSITIES[0], INTENSITIES[1], t4);
    let i5 = mix(INTENSITIES[0], INTENSITIES[2], t5);
    let (_, tp) = scan_point(p4.x, p5.x);
    (i4, i5, mix(i4, i5, tp))
}

fn pt(v: Vec2) -> Point {
    (v.x as f64, v.y as f64)
}

fn outline() -> Shape {
    let mut points: Vec<Point> = VERTICES.iter().map(|&v| pt(v)).collect();
    points.push(points[0]);
    Shape::Line { points, colour: 7, dashed: false }
}

fn dot(at: Vec2, colour: usize, label: String, side: Side) -> Shape {
    Shape::Dot { at: pt(at), colour, label, side }
}

fn scan_line() -> Shape {
    Shape::Line {
        points: vec![(-1.7, SCAN_Y as f64), (1.9, SCAN_Y as f64)],
        colour: 6,
        dashed: true,
    }
}

/// Gouraud's scan-line construction: I_4 and I_5 along the edges, I_p along the scan line.
pub fn gouraud_scanline() -> Diagram {
    let [(p4, _), (p5, _)] = edge_points();
    let (p, _) = scan_point(p4.x, p5.x);
    let (i4, i5, ip) = gouraud_values();
    let [i1, i2, i3] = INTENSITIES;
    let shapes = vec![
        outline(),
        scan_line(),
        dot(VERTICES[0], 7, format!("1  I₁ = {i1:.2}"), Side::UpperRight),
        dot(VERTICES[1], 7, format!("2  I₂ = {i2:.2}"), Side::UpperLeft),
        dot(VERTICES[2], 7, format!("3  I₃ = {i3:.2}"), Side::UpperRight),
        dot(p4, 0, format!("4  I₄ = {i4:.3}"), Side::UpperLeft),
        dot(p5, 0, format!("5  I₅ = {i5:.3}"), Side::UpperRight),
        dot(p, 1, format!("p  I_p = {ip:.3}"), Side::Above),
        Shape::Text {
            at: (0.2, -0.3),
            text: "I₄ = (y₄ − y₂)/(y₁ − y₂) I₁ + (y₁ − y₄)/(y₁ − y₂) I₂".into(),
        },
        Shape::Text {
            at: (0.2, -0.55),
            text: "I_p = (x₅ − x_p)/(x₅ − x₄) I₄ + (x_p − x₄)/(x₅ − x₄) I₅".into(),
        },
        Shape::Text { at: (-1.45, SCAN_Y as f64 + 0.12), text: "scan line".into() },
    ];
    let title = "Gouraud shading: intensity interpolation along the edges and the scan line".into();
    Diagram { title, x: (-2.2, 2.4), y: (-0.7, 2.25), shapes }
}

/// Vertex normals N_1, N_2, N_3 of the Phong construction (in the diagram's plane).
pub fn vertex_normals() -> [Vec2; 3] {
    [Vec2::new(0.2, 1.0), Vec2::new(-1.0, 0.15), Vec2::new(1.0, 0.35)].map(Vec2::normalize)
}

/// The unit normal `(1 − t) N_a + t N_b`, normalised, as Phong shading interpolates it.
pub fn normal_at(a: Vec2, b: Vec2, t: f32) -> Vec2 {
    (a * (1.0 - t) + b * t).normalize()
}

fn normal_arrow(at: Vec2, n: Vec2, colour: usize, label: &str) -> Shape {
    Shape::Arrow { from: pt(at), to: pt(at + n * 0.45), colour, label: label.into() }
}

/// Phong's normal interpolation: along edge 1–2 at several y, then along the scan line
/// between 4 and 5.
pub fn phong_normals() -> Diagram {
    let n = vertex_normals();
    let mut shapes = vec![outline(), scan_line()];
    for f in [0.25, 0.8] {
        let y = VERTICES[1].y + (VERTICES[0].y - VERTICES[1].y) * f;
        let Some(c) = crossing(0, 1, VERTICES[0], VERTICES[1], y) else { continue };
        shapes.push(normal_arrow(Vec2::new(c.x, y), normal_at(n[0], n[1], c.t), 5, ""));
    }
    let [(p4, t4), (p5, t5)] = edge_points();
    let (n4, n5) = (normal_at(n[0], n[1], t4), normal_at(n[0], n[2], t5));
    for k in 1..4 {
        let f = k as f32 / 4.0;
        let at = Vec2::new(p4.x + f * (p5.x - p4.x), SCAN_Y);
        shapes.push(normal_arrow(at, normal_at(n4, n5, f), 2, if k == 2 { "N" } else { "" }));
    }
    for (k, v) in VERTICES.iter().enumerate() {
        shapes.push(normal_arrow(*v, n[k], 7, &format!("N{}", ['₁', '₂', '₃'][k])));
    }
    shapes.push(normal_arrow(p4, n4, 0, "N₄"));
    shapes.push(normal_arrow(p5, n5, 0, "N₅"));
    shapes.push(Shape::Text {
        at: (0.2, -0.35),
        text: "N = (y − y₂)/(y₁ − y₂) N₁ + (y₁ − y)/(y₁ − y₂) N₂, then normalised".into(),
    });
    let title = "Phong shading: normals interpolated along an edge and a scan line".into();
    Diagram { title, x: (-2.0, 2.3), y: (-0.55, 2.75), shapes }
}
