//! Transfer curves: the display's response D(c), the intensity it shows for a code value
//! c ∈ [0, 1], and the encoding E = D⁻¹ that turns a computed intensity I into the code
//! that makes the display show I.
//!
//! | curve | response D(c) | encoding E(I) |
//! |---|---|---|
//! | linear | c | clamp(I, 0, 1) |
//! | gamma γ | c^γ | I^(1/γ) |
//! | sRGB | c/12.92 below 0.04045, else ((c + 0.055)/1.055)^2.4 | 12.92 I below 0.0031308, else 1.055 I^(1/2.4) − 0.055 |
//! | levels (I_0) | I_0^(1 − c) | 1 − ln I / ln I_0 |
//!
//! The last is the lecture's ratio-spaced ladder written as a curve: code k/n shows
//! I_0^((n−k)/n) = I_k, so equal code steps are equal intensity *ratios* r.

/// A display response curve (per channel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transfer {
    /// D(c) = c: the classic clamp-and-scale.
    Linear,
    /// D(c) = c^γ: a CRT-like power law; the encoding is gamma correction I^(1/γ).
    Gamma(f32),
    /// The IEC 61966-2-1 sRGB curve.
    Srgb,
    /// The lecture's levels: D(c) = I_0^(1 − c); black shows I_0, not 0.
    Levels {
        /// The display's black level I_0, 0 < I_0 < 1.
        i0: f32,
    },
}

impl Transfer {
    /// E(I): the code in [0, 1] that shows intensity `i`. Clamps; NaN counts as 0.
    /// For levels, every I ≤ I_0 (including 0) gives code 0: the display cannot go
    /// darker than its black level.
    pub fn encode(self, i: f32) -> f32 {
        if i.is_nan() {
            return self.encode(0.0);
        }
        let i = i.clamp(0.0, 1.0);
        match self {
            Transfer::Linear => i,
            Transfer::Gamma(gamma) => i.powf(1.0 / gamma),
            Transfer::Srgb => srgb_encode(i).min(1.0),
            Transfer::Levels { i0 } if i <= i0 => 0.0,
            Transfer::Levels { i0 } => (1.0 - i.ln() / i0.ln()).clamp(0.0, 1.0),
        }
    }

    /// D(c): the intensity the display shows for code `c` ∈ [0, 1].
    pub fn decode(self, c: f32) -> f32 {
        let c = c.clamp(0.0, 1.0);
        match self {
            Transfer::Linear => c,
            Transfer::Gamma(gamma) => c.powf(gamma),
            Transfer::Srgb => srgb_decode(c).min(1.0),
            Transfer::Levels { i0 } => i0.powf(1.0 - c),
        }
    }
}

/// The sRGB encoding of a linear intensity in [0, 1] (IEC 61966-2-1).
pub fn srgb_encode(i: f32) -> f32 {
    if i <= 0.003_130_8 {
        12.92 * i
    } else {
        1.055 * i.powf(1.0 / 2.4) - 0.055
    }
}

/// The sRGB response: the linear intensity of an encoded value in [0, 1].
pub fn srgb_decode(c: f32) -> f32 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}
