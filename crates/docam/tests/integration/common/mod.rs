//! Helpers shared by the integration tests of this crate.

use docam::image::{Image, PixelFormat};

/// A deterministic pseudo-random image (xorshift): the hardest content for interpolation and
/// compression.
pub fn noise(width: u32, height: u32, format: PixelFormat, seed: u64) -> Image {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    Image::from_fn(width, height, format, |_, _, p| {
        for c in p {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            *c = (s >> 32) as u8;
        }
    })
    .unwrap()
}
