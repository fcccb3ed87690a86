//! Fixed-point edge functions with a top-left fill rule.
//!
//! Vertices are snapped to `1/2^SUBPIXEL_BITS` of a pixel. For the edge from `p_i` to
//! `p_j`, `E(x, y) = (x_j − x_i)(y − y_i) − (y_j − y_i)(x − x_i)` is exact in 64-bit
//! integers, so two triangles sharing an edge see exactly opposite values there: with the
//! top-left rule deciding the ties, every pixel centre on a shared edge belongs to exactly
//! one of them (watertight, nothing drawn twice).

/// Sub-pixel precision of vertex positions, in bits.
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed-point units.
pub const ONE: i64 = 1 << SUBPIXEL_BITS;
/// Half a pixel: pixel centres lie at `col · ONE + HALF`.
pub const HALF: i64 = ONE / 2;

/// A screen position snapped to fixed point (rounded half away from zero; written with a
/// truncating cast so it compiles to two instructions instead of a call to `roundf`).
#[inline]
pub fn snap(v: f32) -> i64 {
    let t = v * ONE as f32;
    (t + 0.5f32.copysign(t)) as i64
}

/// Twice the signed area of the triangle `p` (fixed-point, y down): negative when it is
/// front-facing (counter-clockwise in y-up terms), zero when it is degenerate.
#[inline(always)]
pub fn area2(p: [(i64, i64); 3]) -> i64 {
    (p[1].0 - p[0].0) * (p[2].1 - p[0].1) - (p[1].1 - p[0].1) * (p[2].0 - p[0].0)
}

/// The three edge functions `E_i(X, Y) = a_i X + b_i Y + c_i` of a triangle, oriented so
/// that the inside is `E_i ≥ 0` for all `i`; the fill-rule bias is folded into `c_i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edges {
    /// `a_i = −(y_j − y_i)`, the step per fixed-point unit in x.
    pub a: [i64; 3],
    /// `b_i = x_j − x_i`, the step per fixed-point unit in y.
    pub b: [i64; 3],
    /// `c_i`, with the top-left bias.
    pub c: [i64; 3],
}

impl Edges {
    /// Edge functions of the triangle `p` (fixed-point, y down), with twice its signed
    /// area (negative when the vertices run counter-clockwise in y-up terms, i.e. the
    /// triangle is front-facing). `None` for a degenerate (zero-area) triangle.
    #[inline(always)]
    pub fn new(p: [(i64, i64); 3]) -> Option<(Edges, i64)> {
        let area2 = area2(p);
        if area2 == 0 {
            return None;
        }
        // Orient so that the inside is positive: reverse the winding if needed.
        let order = if area2 > 0 { [0, 1, 2] } else { [0, 2, 1] };
        let mut e = Edges { a: [0; 3], b: [0; 3], c: [0; 3] };
        for k in 0..3 {
            let (pi, pj) = (p[order[k]], p[order[(k + 1) % 3]]);
            let (a, b) = (-(pj.1 - pi.1), pj.0 - pi.0);
            let top_left = a > 0 || (a == 0 && b > 0);
            e.a[k] = a;
            e.b[k] = b;
            e.c[k] = -(a * pi.0 + b * pi.1) - i64::from(!top_left);
        }
        Some((e, area2))
    }

    /// The three values at fixed-point point `(x, y)`.
    #[inline]
    pub fn at(&self, x: i64, y: i64) -> [i64; 3] {
        [0, 1, 2].map(|k| self.a[k] * x + self.b[k] * y + self.c[k])
    }
}
