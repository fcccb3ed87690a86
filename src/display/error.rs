//! The errors of the display stage. Each names the `[display]` key (or command-line
//! flag) at fault, so the scene loader can name the key's own line.

use std::fmt;

/// A bad display specification or a bad image handed to [`super::apply`].
#[derive(Debug, Clone, PartialEq)]
pub enum DisplayError {
    /// `i0` (the black level I_0) must lie strictly between 0 and 1.
    BlackLevel {
        /// The value given.
        value: f32,
    },
    /// `levels` (n) must be at least 1: the ladder has n + 1 levels.
    TooFewLevels {
        /// The value given.
        n: u32,
    },
    /// `levels` (n) must be at most 255: each level needs its own 8-bit code.
    TooManyLevels {
        /// The value given.
        n: u32,
    },
    /// `gamma` must be a finite number greater than 0.
    Gamma {
        /// The value given.
        gamma: f32,
    },
    /// `pattern` (the halftone cell size n) must be 1 to 16.
    PatternSize {
        /// The value given.
        n: u32,
    },
    /// `bayer` must be 2^k with 0 <= k <= 6.
    BayerSize {
        /// The value given.
        size: u32,
    },
    /// `output_levels` (m, levels per pixel per channel) must be 2 to 256.
    OutputLevels {
        /// The value given.
        m: u32,
    },
    /// A key the chosen transfer or method needs is missing.
    Missing {
        /// The missing key.
        key: &'static str,
        /// What needs it.
        why: &'static str,
    },
    /// A key that does not fit the rest of the specification (it belongs to another
    /// transfer or method, or contradicts another key).
    Conflict {
        /// The key given.
        key: &'static str,
        /// Why it does not apply.
        why: String,
    },
    /// The pixel slice does not hold `width × height` pixels.
    PixelCount {
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
        /// Pixels given.
        len: usize,
    },
    /// The output image (halftoning enlarges it n times each way) is too large.
    TooLarge {
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
        /// The halftone pattern size.
        n: u32,
    },
}

impl DisplayError {
    /// The `[display]` key at fault (`i0`, `levels`, …), if the error is about one.
    pub fn key(&self) -> Option<&'static str> {
        Some(match self {
            DisplayError::BlackLevel { .. } => "i0",
            DisplayError::TooFewLevels { .. } | DisplayError::TooManyLevels { .. } => "levels",
            DisplayError::Gamma { .. } => "gamma",
            DisplayError::PatternSize { .. } | DisplayError::TooLarge { .. } => "pattern",
            DisplayError::BayerSize { .. } => "bayer",
            DisplayError::OutputLevels { .. } => "output_levels",
            DisplayError::Missing { key, .. } | DisplayError::Conflict { key, .. } => key,
            DisplayError::PixelCount { .. } => return None,
        })
    }

    /// What is wrong, without the key.
    pub fn detail(&self) -> String {
        match self {
            DisplayError::BlackLevel { value } => format!(
                "the black level I_0 must lie strictly between 0 and 1 (monitors: 0.005 to \
                 0.025), got {value}"
            ),
            DisplayError::TooFewLevels { n } => {
                format!("need n >= 1 (the ladder I_0 .. I_n has n + 1 levels), got {n}")
            }
            DisplayError::TooManyLevels { n } => {
                format!("at most 255 (each of the n + 1 levels needs its own 8-bit code), got {n}")
            }
            DisplayError::Gamma { gamma } => format!(
                "γ must be a finite number greater than 0 (typically 1.8 to 2.6), got {gamma}"
            ),
            DisplayError::PatternSize { n } => format!(
                "the halftone pattern size n must be 1 to 16 (n × n pixels a cell), got {n}"
            ),
            DisplayError::BayerSize { size } => format!(
                "the Bayer matrix size must be 2^k with k <= 6 (1, 2, 4, 8, 16, 32 or 64), \
                 got {size}"
            ),
            DisplayError::OutputLevels { m } => {
                format!("need 2 <= m <= 256 levels per pixel (2 = bilevel), got {m}")
            }
            DisplayError::Missing { why, .. } => format!("is missing: {why}"),
            DisplayError::Conflict { why, .. } => why.clone(),
            DisplayError::PixelCount { width, height, len } => {
                format!("the image is {width} × {height} but {len} pixels were given")
            }
            DisplayError::TooLarge { width, height, n } => format!(
                "a {width} × {height} image halftoned with n = {n} becomes {} × {} = {} \
                 pixels, more than the limit of {}; lower the halftone pattern size or the \
                 image size",
                *width as u64 * *n as u64,
                *height as u64 * *n as u64,
                *width as u64 * *height as u64 * (*n as u64).pow(2),
                super::MAX_OUTPUT_PIXELS
            ),
        }
    }
}

impl fmt::Display for DisplayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.key() {
            Some(key) => write!(f, "display.{key}: {}", self.detail()),
            None => write!(f, "display: {}", self.detail()),
        }
    }
}

impl std::error::Error for DisplayError {}
