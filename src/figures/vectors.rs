//! The lecture's vector diagrams, drawn from the library's own laws: the specular
//! vectors N, L, R, V, H at a surface point (R from [`reflect`], H from [`halfway`]), and
//! Snell's law with the transmitted vector T (from [`transmit`]).

use super::diagram::{Diagram, Point, Shape};
use crate::lighting::specular::{halfway, reflect};
use crate::trace::refract::transmit;
use glam::Vec3;

/// The angle of incidence θ of the vector diagram, degrees (L from N).
pub const THETA: f32 = 40.0;
/// The viewer's angle from N on the reflected side, degrees (beyond R: φ = this − θ).
pub const VIEW_ANGLE: f32 = 60.0;
/// The refractive indices of Snell's-law diagram: η_i above the surface, η_r below.
pub const ETAS: (f32, f32) = (1.0, 1.5);

/// The unit vector at `degrees` from +y (N) towards +x, in the diagram's plane.
fn at_angle(degrees: f32) -> Vec3 {
    let t = degrees.to_radians();
    Vec3::new(t.sin(), t.cos(), 0.0)
}

fn point(v: Vec3) -> Point {
    (v.x as f64, v.y as f64)
}

/// The angle of `v` in the plane, radians anticlockwise from +x.
fn polar(v: Vec3) -> f64 {
    (v.y as f64).atan2(v.x as f64)
}

/// The angle between unit vectors, degrees.
pub fn angle_between(a: Vec3, b: Vec3) -> f32 {
    a.dot(b).clamp(-1.0, 1.0).acos().to_degrees()
}

fn arrow(v: Vec3, colour: usize, label: &str) -> Shape {
    Shape::Arrow { from: (0.0, 0.0), to: point(v), colour, label: label.into() }
}

fn arc(a: Vec3, b: Vec3, radius: f64, colour: usize, label: String) -> Shape {
    let (pa, pb) = (polar(a), polar(b));
    Shape::Arc { centre: (0.0, 0.0), radius, angles: (pa.min(pb), pa.max(pb)), colour, label }
}

fn surface(half_width: f64) -> Shape {
    Shape::Line { points: vec![(-half_width, 0.0), (half_width, 0.0)], colour: 7, dashed: false }
}

/// The specular vectors at a surface point: N up, L at θ on one side, R = 2(N·L)N − L,
/// V beyond R (φ from R), H = (L + V)/|L + V| at α = φ/2 from N, since V is
/// coplanar with L and R.
pub fn specular_vectors() -> Diagram {
    let n = Vec3::Y;
    let l = at_angle(-THETA);
    let r = reflect(n, l);
    let v = at_angle(VIEW_ANGLE);
    let h = halfway(l, v);
    let (theta, phi, alpha) = (angle_between(n, l), angle_between(v, r), angle_between(n, h));
    let shapes = vec![
        surface(1.3),
        arc(n, l, 0.3, 1, "θ".into()),
        arc(n, r, 0.3, 0, "θ".into()),
        arc(r, v, 0.7, 2, "φ".into()),
        arc(n, h, 0.5, 3, "α".into()),
        arrow(n, 7, "N"),
        arrow(l, 1, "L"),
        arrow(r, 0, "R"),
        arrow(v, 2, "V"),
        arrow(h, 3, "H"),
        Shape::Text { at: (0.0, -0.12), text: "surface point".into() },
        Shape::Text {
            at: (0.0, -0.27),
            text: format!(
                "θ = {theta:.0}°, φ = {phi:.0}°, α = {alpha:.0}° = φ/2 (V coplanar with L and R)"
            ),
        },
        Shape::Text { at: (0.0, -0.39), text: "R = (2N·L)N − L,   H = (L + V)/|L + V|".into() },
    ];
    let title = "Specular reflection: N, L, R, V and the halfway vector H".into();
    Diagram { title, x: (-1.4, 1.4), y: (-0.46, 1.2), shapes }
}

/// Snell's law at a surface between η_i (above) and η_r (below): L towards the light at
/// θ_i, T = (η_i/η_r cos θ_i − cos θ_r) N − (η_i/η_r) L at θ_r from −N.
pub fn snell() -> Diagram {
    let (eta_i, eta_r) = ETAS;
    let n = Vec3::Y;
    let l = at_angle(-50.0);
    let t = transmit(n, l, eta_i, eta_r).unwrap_or(-n);
    let (theta_i, theta_r) = (angle_between(n, l), angle_between(-n, t));
    let (sin_i, sin_r) = (theta_i.to_radians().sin(), theta_r.to_radians().sin());
    let normal_line =
        Shape::Line { points: vec![(0.0, -1.15), (0.0, 0.0)], colour: 6, dashed: true };
    let shapes = vec![
        surface(1.4),
        normal_line,
        Shape::Text { at: (1.05, 0.12), text: format!("η_i = {eta_i}") },
        Shape::Text { at: (1.05, -0.12), text: format!("η_r = {eta_r}") },
        arc(n, l, 0.4, 1, "θᵢ".into()),
        arc(-n, t, 0.5, 0, "θᵣ".into()),
        arrow(n, 7, "N"),
        arrow(l, 1, "L"),
        arrow(t, 0, "T"),
        Shape::Text {
            at: (0.0, -1.25),
            text: format!("θᵢ = {theta_i:.1}°, θᵣ = {theta_r:.1}°: sin θᵣ = {sin_r:.3} = (η_i/η_r) sin θᵢ = {:.3} × {sin_i:.3}", eta_i / eta_r),
        },
        Shape::Text {
            at: (0.0, -1.37),
            text: "T = ((η_i/η_r) cos θᵢ − cos θᵣ) N − (η_i/η_r) L".into(),
        },
    ];
    let title = "Snell's law and the transmitted vector T".into();
    Diagram { title, x: (-1.45, 1.45), y: (-1.45, 1.2), shapes }
}
