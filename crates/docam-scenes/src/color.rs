//! Colours: sRGB bytes as specified in scenes, and linear light in which the renderer mixes
//! samples (IEC 61966-2-1 transfer function).

use serde::{Deserialize, Serialize};

/// An sRGB colour, one byte per channel (red, green, blue). Serialized as `[r, g, b]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Rgb8(pub [u8; 3]);

/// A colour in linear light, each channel in [0, 1] for displayable colours.
pub(crate) type Linear = [f32; 3];

impl Rgb8 {
    /// The colour in linear light.
    ///
    /// ```
    /// use docam_scenes::Rgb8;
    /// assert_eq!(Rgb8([255, 0, 255]).to_linear(), [1.0, 0.0, 1.0]);
    /// ```
    #[must_use]
    pub fn to_linear(self) -> [f32; 3] {
        self.0.map(|c| srgb_to_linear(f64::from(c) / 255.0) as f32)
    }
}

/// BT.601 luma of an RGB colour (0–255 per channel).
#[must_use]
pub(crate) fn luma([r, g, b]: [f64; 3]) -> f64 {
    0.299 * r + 0.587 * g + 0.114 * b
}

/// The sRGB decoding of an encoded value in [0, 1] to linear light.
#[must_use]
pub(crate) fn srgb_to_linear(v: f64) -> f64 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB encoding of linear light in [0, 1].
#[must_use]
pub(crate) fn linear_to_srgb(v: f64) -> f64 {
    if v <= 0.003_130_8 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Entries of the encoding table: linear light in steps of 1 / (`ENCODE_STEPS` − 1).
const ENCODE_STEPS: usize = 1 << 16;

/// A table from linear light to sRGB code values (0–255 as f32, not rounded), so encoding a
/// pixel is a lookup.
pub(crate) struct Encoder {
    table: Vec<f32>,
}

impl Encoder {
    /// The table, built once per render.
    pub(crate) fn new() -> Self {
        let scale = 1.0 / (ENCODE_STEPS - 1) as f64;
        let table = (0..ENCODE_STEPS)
            .map(|i| (255.0 * linear_to_srgb(i as f64 * scale)) as f32)
            .collect();
        Self { table }
    }

    /// The sRGB code value (0–255, unrounded) of linear light `v`, clamped to [0, 1] first.
    #[inline]
    pub(crate) fn encode(&self, v: f32) -> f32 {
        let i = (v.clamp(0.0, 1.0) * (ENCODE_STEPS - 1) as f32 + 0.5) as usize;
        self.table.get(i).copied().unwrap_or(255.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encoding_inverts_decoding_for_every_byte() {
        let enc = Encoder::new();
        for c in 0..=255u8 {
            let lin = Rgb8([c, c, c]).to_linear()[0];
            assert_eq!(enc.encode(lin).round() as u8, c);
        }
    }
}
