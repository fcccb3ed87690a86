//! `DisplaySpec`: the `[display]` table of a scene file (and the command-line flags of
//! [`super::DisplayArgs`]), validated into a runnable stage.

use super::device::Device;
use super::diffusion::Kernel;
use super::dither::OrderedDither;
use super::halftone::HalftonePattern;
use super::levels::{check_i0, check_n};
use super::transfer::Transfer;
use super::DisplayError;
use serde::Deserialize;

/// How computed intensities become code values (see [`super::transfer`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TransferKind {
    /// Clamp to [0, 1] and scale: the default.
    #[default]
    Linear,
    /// Gamma correction I^(1/γ); needs `gamma`.
    Gamma,
    /// The sRGB transfer curve.
    Srgb,
    /// The lecture's ratio-spaced levels; needs `levels` (n) and `i0` (I_0).
    Levels,
}

/// How code values become the device's few levels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MethodKind {
    /// Each pixel to its nearest level: the default.
    #[default]
    None,
    /// n × n halftone cells (`pattern` = n, default 3); the image grows n times each way.
    Halftone,
    /// Ordered dither with a Bayer matrix (`bayer` = 2^k, default 4).
    Ordered,
    /// Floyd–Steinberg error diffusion.
    FloydSteinberg,
    /// Jarvis–Judice–Ninke error diffusion.
    #[serde(alias = "jjn", alias = "jarvis-judice-ninke")]
    Jarvis,
    /// Stucki error diffusion.
    Stucki,
}

/// The black level I_0: one for all channels or one per channel (the lecture's I_B0 …).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(untagged, expecting = "a number or three numbers [R, G, B]")]
pub enum BlackLevel {
    /// The same I_0 for every channel.
    One(f32),
    /// I_0 for R, G and B.
    PerChannel([f32; 3]),
}

impl BlackLevel {
    /// I_0 of channel `c` (0 = R, 1 = G, 2 = B).
    pub fn channel(self, c: usize) -> f32 {
        match self {
            BlackLevel::One(i0) => i0,
            BlackLevel::PerChannel(i0) => i0[c],
        }
    }
}

/// The display stage: a transfer curve, then a method that maps to the device's levels.
///
/// ```toml
/// [display]
/// transfer = "levels"      # linear | gamma | srgb | levels
/// levels = 8               # n, for "levels": n + 1 levels I_k = I_0^((n-k)/n)
/// i0 = [0.01, 0.01, 0.02]  # I_0, for "levels": one number or [R, G, B]
/// # gamma = 2.2            # γ, for "gamma"
/// method = "floyd-steinberg"  # none | halftone | ordered | floyd-steinberg | jarvis | stucki
/// serpentine = true        # error diffusion only
/// # pattern = 3            # halftone cell n × n (1 to 16)
/// # bayer = 4              # ordered: matrix size 2^k (1 to 64)
/// # output_levels = 2      # m levels per pixel per channel (not with "levels")
/// grey = false             # reduce to luminance first (one channel, for PBM/PGM)
/// ```
///
/// The default is today's behaviour, byte for byte `Image8::from_linear`:
/// round(clamp(I, 0, 1) · 255), NaN → 0.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DisplaySpec {
    /// The transfer curve.
    pub transfer: TransferKind,
    /// γ for `transfer = "gamma"`.
    pub gamma: Option<f32>,
    /// n for `transfer = "levels"` (1 to 255).
    pub levels: Option<u32>,
    /// I_0 for `transfer = "levels"`, in (0, 1).
    pub i0: Option<BlackLevel>,
    /// The method.
    pub method: MethodKind,
    /// Halftone cell size n (1 to 16); default 3.
    pub pattern: Option<u32>,
    /// Bayer matrix size 2^k (1 to 64); default 4.
    pub bayer: Option<u32>,
    /// Error diffusion: scan alternate rows right to left.
    pub serpentine: bool,
    /// m, levels per pixel per channel (2 to 256). Default 256 for `method = "none"`,
    /// 2 (bilevel) for the others. Not allowed with `transfer = "levels"`, whose device
    /// has exactly n + 1 levels.
    pub output_levels: Option<u32>,
    /// Reduce to linear luminance Y = 0.2126 R + 0.7152 G + 0.0722 B first.
    pub grey: bool,
}

/// A validated display stage.
#[derive(Clone, Debug)]
pub(crate) struct Resolved {
    /// One device per output channel (1 with `grey`, else 3).
    pub devices: Vec<Device>,
    /// The method.
    pub method: Method,
    /// Reduce to luminance first.
    pub grey: bool,
}

/// A validated method.
#[derive(Clone, Debug)]
pub(crate) enum Method {
    None,
    Halftone(HalftonePattern),
    Ordered(OrderedDither),
    Diffusion { kernel: Kernel, serpentine: bool },
}

impl DisplaySpec {
    /// Checks every key; the error names the key at fault.
    pub fn validate(&self) -> Result<(), DisplayError> {
        self.resolve().map(|_| ())
    }

    /// The size of the image this stage makes of a `width × height` one (halftoning
    /// with an n × n pattern makes it n times larger each way), or an error naming
    /// `pattern` beyond [`super::MAX_OUTPUT_PIXELS`]. Checked before rendering.
    pub fn output_size(&self, width: u32, height: u32) -> Result<(u32, u32), DisplayError> {
        let n = match self.resolve()?.method {
            Method::Halftone(pattern) => pattern.size(),
            _ => 1,
        };
        let too_large = DisplayError::TooLarge { width, height, n };
        match (width.checked_mul(n), height.checked_mul(n)) {
            (Some(w), Some(h)) if w as u64 * h as u64 <= super::MAX_OUTPUT_PIXELS => Ok((w, h)),
            _ => Err(too_large),
        }
    }

    /// Validates and builds the stage.
    pub(crate) fn resolve(&self) -> Result<Resolved, DisplayError> {
        self.check_unused_keys()?;
        let method = self.method()?;
        let channels = if self.grey { 1 } else { 3 };
        let levels = self.device_levels()?;
        let devices = (0..channels)
            .map(|c| Ok(Device::new(self.transfer(c)?, levels)))
            .collect::<Result<_, DisplayError>>()?;
        Ok(Resolved { devices, method, grey: self.grey })
    }

    /// Keys that belong to a transfer or method other than the chosen one are errors:
    /// they were most likely meant to take effect.
    fn check_unused_keys(&self) -> Result<(), DisplayError> {
        use MethodKind as M;
        use TransferKind as T;
        let diffusion = matches!(self.method, M::FloydSteinberg | M::Jarvis | M::Stucki);
        let keys = [
            ("gamma", self.gamma.is_some(), self.transfer == T::Gamma, "transfer = \"gamma\""),
            ("levels", self.levels.is_some(), self.transfer == T::Levels, "transfer = \"levels\""),
            ("i0", self.i0.is_some(), self.transfer == T::Levels, "transfer = \"levels\""),
            (
                "pattern",
                self.pattern.is_some(),
                self.method == M::Halftone,
                "method = \"halftone\"",
            ),
            ("bayer", self.bayer.is_some(), self.method == M::Ordered, "method = \"ordered\""),
            ("serpentine", self.serpentine, diffusion, "an error-diffusion method"),
        ];
        match keys.into_iter().find(|&(_, given, used, _)| given && !used) {
            Some((key, _, _, owner)) => {
                Err(DisplayError::Conflict { key, why: format!("applies only with {owner}") })
            }
            None => Ok(()),
        }
    }

    /// The transfer curve of channel `c`.
    fn transfer(&self, c: usize) -> Result<Transfer, DisplayError> {
        Ok(match self.transfer {
            TransferKind::Linear => Transfer::Linear,
            TransferKind::Srgb => Transfer::Srgb,
            TransferKind::Gamma => Transfer::Gamma(self.gamma()?),
            TransferKind::Levels => Transfer::Levels { i0: self.i0(c)? },
        })
    }

    fn gamma(&self) -> Result<f32, DisplayError> {
        let why = "transfer = \"gamma\" needs γ";
        let gamma = self.gamma.ok_or(DisplayError::Missing { key: "gamma", why })?;
        if gamma.is_finite() && gamma > 0.0 {
            Ok(gamma)
        } else {
            Err(DisplayError::Gamma { gamma })
        }
    }

    fn i0(&self, c: usize) -> Result<f32, DisplayError> {
        let why = "transfer = \"levels\" needs the black level I_0";
        let i0 = self.i0.ok_or(DisplayError::Missing { key: "i0", why })?;
        if let (true, BlackLevel::PerChannel(_)) = (self.grey, i0) {
            let why = "give one number: with grey = true the display has one black level";
            return Err(DisplayError::Conflict { key: "i0", why: why.into() });
        }
        (0..3).try_for_each(|c| check_i0(i0.channel(c)))?;
        Ok(i0.channel(c))
    }

    /// L, the levels per pixel per channel.
    fn device_levels(&self) -> Result<u32, DisplayError> {
        if self.transfer == TransferKind::Levels {
            if self.output_levels.is_some() {
                let why = "not allowed with transfer = \"levels\", whose device has n + 1 levels";
                return Err(DisplayError::Conflict { key: "output_levels", why: why.into() });
            }
            let why = "transfer = \"levels\" needs n (the ladder has n + 1 levels)";
            let n = self.levels.ok_or(DisplayError::Missing { key: "levels", why })?;
            check_n(n)?;
            return if n > 255 { Err(DisplayError::TooManyLevels { n }) } else { Ok(n + 1) };
        }
        let default = if self.method == MethodKind::None { 256 } else { 2 };
        match self.output_levels.unwrap_or(default) {
            m @ 2..=256 => Ok(m),
            m => Err(DisplayError::OutputLevels { m }),
        }
    }

    fn method(&self) -> Result<Method, DisplayError> {
        let serpentine = self.serpentine;
        Ok(match self.method {
            MethodKind::None => Method::None,
            MethodKind::Halftone => {
                Method::Halftone(HalftonePattern::new(self.pattern.unwrap_or(3))?)
            }
            MethodKind::Ordered => Method::Ordered(OrderedDither::new(self.bayer.unwrap_or(4))?),
            MethodKind::FloydSteinberg => {
                Method::Diffusion { kernel: Kernel::FLOYD_STEINBERG, serpentine }
            }
            MethodKind::Jarvis => {
                Method::Diffusion { kernel: Kernel::JARVIS_JUDICE_NINKE, serpentine }
            }
            MethodKind::Stucki => Method::Diffusion { kernel: Kernel::STUCKI, serpentine },
        })
    }
}
