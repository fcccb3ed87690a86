//! A setting's documented range, checked in one place: the error names the key as a scene
//! file writes it, and the scene loader, the command line and the renderers all report
//! it (the loader adds the file and line).

use glam::Vec3;
use std::ops::RangeInclusive;

/// A value outside its range: the key as a scene file names it, and what is wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct SettingError {
    /// The key, e.g. `max_depth`.
    pub key: &'static str,
    /// What is wrong, e.g. `must be in 0..=64, got 99`.
    pub message: String,
}

impl SettingError {
    /// The error of `key` with `message`.
    pub fn new(key: &'static str, message: impl Into<String>) -> Self {
        SettingError { key, message: message.into() }
    }
}

/// An error unless the integer `value` lies in `range`.
pub fn int_within(
    key: &'static str,
    value: u32,
    range: RangeInclusive<u32>,
) -> Result<(), SettingError> {
    if range.contains(&value) {
        return Ok(());
    }
    let message = format!("must be in {}..={}, got {value}", range.start(), range.end());
    Err(SettingError::new(key, message))
}

/// An error unless `value` is finite and satisfies `ok`; `what` names the range in the
/// message, e.g. `(0, inf)`.
pub fn within(
    key: &'static str,
    value: f32,
    what: &str,
    ok: impl FnOnce(f32) -> bool,
) -> Result<(), SettingError> {
    if !value.is_finite() {
        return Err(SettingError::new(key, format!("must be a finite number, got {value}")));
    }
    if !ok(value) {
        return Err(SettingError::new(key, format!("must be in {what}, got {value}")));
    }
    Ok(())
}

/// An error unless `value` is finite and `≥ 0`.
pub fn non_negative(key: &'static str, value: f32) -> Result<(), SettingError> {
    within(key, value, "[0, inf)", |v| v >= 0.0).map_err(|e| {
        if value < 0.0 {
            SettingError::new(key, format!("must not be negative, got {value}"))
        } else {
            e
        }
    })
}

/// An error unless every channel of `value` lies in `[0, 1]`.
pub fn unit_channels(key: &'static str, value: Vec3) -> Result<(), SettingError> {
    let v = value.to_array();
    if v.iter().all(|c| (0.0..=1.0).contains(c)) {
        return Ok(());
    }
    let shown = format!("[{}, {}, {}]", v[0], v[1], v[2]);
    Err(SettingError::new(key, format!("must be in [0, 1] in every channel, got {shown}")))
}
