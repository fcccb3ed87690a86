//! A display device, one channel: `L` levels (codes 0..L), level j showing the
//! intensity D(j / (L − 1)) of its [`Transfer`] curve. The lecture's ladder is the case
//! L = n + 1 with D(k/n) = I_k.

use super::transfer::Transfer;

/// One channel of a device with `L` levels and their displayed intensities.
#[derive(Clone, Debug, PartialEq)]
pub struct Device {
    transfer: Transfer,
    /// D(j) for j in 0..L, increasing.
    shown: Vec<f32>,
}

impl Device {
    /// A device with `levels` (2 to 256) levels on `transfer`.
    pub fn new(transfer: Transfer, levels: u32) -> Self {
        debug_assert!((2..=256).contains(&levels));
        let top = (levels - 1) as f32;
        let shown = (0..levels).map(|j| transfer.decode(j as f32 / top)).collect();
        Device { transfer, shown }
    }

    /// Whether this is the plain 8-bit channel, the linear curve on 256 levels, whose
    /// file code for `i` is [`crate::output::quantize`]`(i)`.
    pub fn is_plain_8bit(&self) -> bool {
        self.transfer == Transfer::Linear && self.shown.len() == 256
    }

    /// The number of levels L.
    pub fn levels(&self) -> u32 {
        self.shown.len() as u32
    }

    /// The intensity level `j` shows, D(j).
    pub fn shown(&self, j: u8) -> f32 {
        self.shown[j as usize]
    }

    /// The 8-bit file value of level j: round(j · 255 / (L − 1)), evenly spaced codes; the
    /// display's own response turns them into D(j).
    pub fn byte(&self, j: u8) -> u8 {
        let top = self.shown.len() as u32 - 1;
        ((j as u32 * 255 + top / 2) / top) as u8
    }

    /// Each level's file byte, [`Device::byte`], by level (the entries past the top
    /// level repeat its byte).
    pub fn bytes(&self) -> [u8; 256] {
        let top = self.shown.len() - 1;
        std::array::from_fn(|j| self.byte(j.min(top) as u8))
    }

    /// The level nearest to `i` in code space, round(E(I) · (L − 1)): for the levels
    /// curve that is the nearest level in the ratio sense (nearest in log I). For the
    /// linear curve with L = 256 it is exactly `output::quantize`.
    pub fn nearest_code(&self, i: f32) -> u8 {
        (self.transfer.encode(i) * (self.shown.len() - 1) as f32).round() as u8
    }

    /// `i` clamped to what the device can show, [D(0), D(L − 1)]; NaN counts as 0.
    pub fn clamp(&self, i: f32) -> f32 {
        let i = if i.is_nan() { 0.0 } else { i };
        i.clamp(self.shown[0], self.shown[self.shown.len() - 1])
    }

    /// The levels around `i`: (j, f) with D(j) ≤ I ≤ D(j + 1) and I = D(j) + f (D(j+1) − D(j)),
    /// f ∈ [0, 1). At or above the top level, (L − 1, 0). `i` is clamped first.
    pub fn bracket(&self, i: f32) -> (u8, f32) {
        let i = self.clamp(i);
        let j = self.shown.partition_point(|&d| d <= i).saturating_sub(1);
        self.fraction(i, j)
    }

    /// (j, f) for clamped `i` with D(j) ≤ I < D(j + 1), or the top level.
    #[inline]
    fn fraction(&self, i: f32, j: usize) -> (u8, f32) {
        let top = self.shown.len() - 1;
        if j >= top {
            return (top as u8, 0.0);
        }
        let (lo, hi) = (self.shown[j], self.shown[j + 1]);
        (j as u8, ((i - lo) / (hi - lo)).clamp(0.0, 1.0))
    }

    /// The level nearest to `u` in intensity (used by error diffusion, whose `u` carries
    /// diffused error and may lie outside the device's range).
    pub fn nearest_shown(&self, u: f64) -> u8 {
        let top = self.shown.len() - 1;
        let p = self.shown.partition_point(|&d| (d as f64) <= u);
        if p == 0 {
            return 0;
        }
        if p > top {
            return top as u8;
        }
        let (lo, hi) = (self.shown[p - 1] as f64, self.shown[p] as f64);
        if u - lo < hi - u {
            (p - 1) as u8
        } else {
            p as u8
        }
    }
}

/// [`Device::bracket`] by table, for the spatial methods' per-pixel passes: the same
/// (j, f) for every `f32`, the level found in a bucket of floats (by their top 16 bits,
/// as [`CodeTable`]'s) that holds the last level at or below its least value, then by
/// the levels D(j + 1) ≤ I within it, rather than by a binary search over all L.
#[derive(Clone, Debug)]
pub struct Brackets<'a> {
    device: &'a Device,
    /// The last level j with D(j) ≤ the bucket's least value (0 below D(0)).
    bucket: Vec<u8>,
}

impl<'a> Brackets<'a> {
    /// The table of `device`'s levels.
    pub fn new(device: &'a Device) -> Self {
        // The last level at or below x is the number of levels above D(0) at or below it.
        Brackets { device, bucket: buckets(&device.shown[1..]) }
    }

    /// `device.bracket(i)`, exactly.
    #[inline]
    pub fn of(&self, i: f32) -> (u8, f32) {
        let (d, i) = (self.device, self.device.clamp(i)); // within [D(0), D(L − 1)] ⊂ [0, 1]
        let mut j = self.bucket[bucket_of(i)] as usize;
        while j + 1 < d.shown.len() && d.shown[j + 1] <= i {
            j += 1;
        }
        d.fraction(i, j)
    }
}

/// [`Device::nearest_code`] by table, for the stage's per-pixel pass: the same level for
/// every `f32`, without a transfer curve's `powf` or `ln` per value.
///
/// The code is a non-decreasing function of I on [0, 1] (E is increasing) and constant
/// outside it (clamped; NaN counts as 0). So it is fixed by its thresholds t_j, the least
/// I with code ≥ j, each found by the formula itself in a search over the floats around
/// its closed form. The floats of [0, 1] are split into buckets by their top 16 bits
/// (exponent and 7 bits of mantissa): a bucket holds the code of its least value, and the
/// thresholds within it then step it up — one at most in all but the steepest parts of a
/// curve. Building it costs about as much as 5,000 values by the formula (0.04 ms).
/// (Over every float of [0, 1], once: the table and the formula agree for the linear,
/// gamma 2.2, sRGB and levels (I_0 = 0.02) curves on 256 levels, and levels (I_0 = 0.9)
/// on 16.)
#[derive(Clone, Debug)]
pub struct CodeTable {
    /// The code at each bucket's least value.
    bucket: Vec<u8>,
    /// `up[j]` = t_(j+1), the least I with code > j; `+∞` for the top level and for
    /// levels no I reaches.
    up: Vec<f32>,
    /// Each level's file byte, [`Device::byte`].
    bytes: [u8; 256],
}

impl CodeTable {
    /// The table of `device`'s codes.
    pub fn new(device: &Device) -> Self {
        let one = 1.0f32.to_bits();
        let top = device.levels() as usize - 1;
        let up: Vec<f32> = (1..=top + 1).map(|j| least_reaching(device, j, one)).collect();
        // A bucket's code is the number of thresholds at or below its least value.
        CodeTable { bucket: buckets(&up), up, bytes: device.bytes() }
    }

    /// `device.nearest_code(i)`, exactly.
    #[inline]
    pub fn code(&self, i: f32) -> u8 {
        // `> 0` sends NaN, −0 and negatives to 0, as the curve's clamp does.
        let i = if i > 0.0 { i.min(1.0) } else { 0.0 };
        let mut j = self.bucket[bucket_of(i)];
        while i >= self.up[j as usize] {
            j += 1;
        }
        j
    }

    /// The file byte of `i`'s level, `device.byte(device.nearest_code(i))`.
    #[inline]
    pub fn byte(&self, i: f32) -> u8 {
        self.bytes[self.code(i) as usize]
    }
}

/// The bucket of a float in [0, 1]: its top 16 bits (exponent and 7 bits of mantissa),
/// `0..=0x3f80`.
#[inline]
fn bucket_of(i: f32) -> usize {
    (i.to_bits() >> 16) as usize
}

/// For each bucket of the floats of [0, 1], how many of the non-decreasing `thresholds`
/// (at most 255 of them below `+∞`) lie at or below its least value.
fn buckets(thresholds: &[f32]) -> Vec<u8> {
    let mut n = 0;
    let mut count = |x: f32| {
        while n < thresholds.len() && thresholds[n] <= x {
            n += 1;
        }
        n as u8
    };
    (0..=bucket_of(1.0) as u32).map(|b| count(f32::from_bits(b << 16))).collect()
}

/// The least float in [0, 1] (its bits at most `one`) whose code is at least `j`, or `+∞`
/// if none is: a search over the floats' bits (which order non-negative floats) from the
/// level's boundary in code space, D((j − ½)/(L − 1)), in steps doubling until they
/// bracket it, then by bisection — the formula decides, the estimate only starts it.
fn least_reaching(device: &Device, j: usize, one: u32) -> f32 {
    let reaches = |bits: u32| device.nearest_code(f32::from_bits(bits)) as usize >= j;
    let top = device.levels() as usize - 1;
    if j > top || !reaches(one) {
        return f32::INFINITY;
    }
    if reaches(0) {
        return 0.0;
    }
    let guess = device.transfer.decode((j as f32 - 0.5) / top as f32).to_bits().min(one);
    // Steps doubling away from the guess until code(lo) < j ≤ code(hi): they end at 0
    // (whose code is below j) going down, at `one` (whose code reaches j) going up.
    let (mut lo, mut hi, mut step) = (guess, guess, 1u32);
    if reaches(guess) {
        while reaches(lo) {
            (hi, lo) = (lo, lo.saturating_sub(step));
            step = step.saturating_mul(2);
        }
    } else {
        while !reaches(hi) {
            (lo, hi) = (hi, hi.saturating_add(step).min(one));
            step = step.saturating_mul(2);
        }
    }
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if reaches(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    f32::from_bits(hi)
}
