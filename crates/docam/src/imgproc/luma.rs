//! Luma and chroma of sRGB code values by ITU-R BT.601, in f32 and in 8-bit fixed point.

use crate::image::Image;

/// The BT.601 weights of R′, G′ and B′ in the luma Y′.
pub(crate) const WEIGHTS: [f32; 3] = [0.299, 0.587, 0.114];

/// [`WEIGHTS`] in 256ths, rounded: 77, 150, 29 (they sum to 256).
const WEIGHTS_X256: [u32; 3] = [
    (WEIGHTS[0] * 256.0 + 0.5) as u32,
    (WEIGHTS[1] * 256.0 + 0.5) as u32,
    (WEIGHTS[2] * 256.0 + 0.5) as u32,
];

/// The luma Y′ of an RGB colour (grey levels).
#[inline]
pub(crate) fn luma([r, g, b]: [f32; 3]) -> f32 {
    WEIGHTS[0] * r + WEIGHTS[1] * g + WEIGHTS[2] * b
}

/// Y′, Cb, Cr of an RGB colour (grey levels; Cb and Cr centred on 0, BT.601's rounded
/// coefficients 0.564 and 0.713).
pub(crate) fn ycbcr(rgb @ [r, _, b]: [f32; 3]) -> [f32; 3] {
    let y = luma(rgb);
    [y, 0.564 * (b - y), 0.713 * (r - y)]
}

/// The luma of 8-bit code values times 256, in fixed point ([`WEIGHTS_X256`]).
#[inline]
pub(crate) fn luma_x256(r: u8, g: u8, b: u8) -> u32 {
    WEIGHTS_X256[0] * u32::from(r) + WEIGHTS_X256[1] * u32::from(g) + WEIGHTS_X256[2] * u32::from(b)
}

/// The luma of an 8-bit pixel (R′, G′, B′ first), rounded to 8 bits.
#[inline]
pub(crate) fn luma_u8(p: &[u8]) -> u8 {
    ((luma_x256(p[0], p[1], p[2]) + 128) >> 8) as u8
}

/// Row `y` of the luma of `image` into `out` (its width long; 0 for a layout without one): the
/// grey value, or [`luma`] of R, G, B (alpha ignored). One loop per layout: a slice pattern
/// matched per pixel does not vectorize.
pub(crate) fn luma_row(image: &Image, y: usize, out: &mut [f32]) {
    let c = image.channels();
    let w = out.len();
    let Some(line) = image.data().get(y * w * c..(y + 1) * w * c) else {
        out.fill(0.0);
        return;
    };
    match c {
        1 => {
            for (o, &g) in out.iter_mut().zip(line) {
                *o = f32::from(g);
            }
        }
        3 | 4 => {
            for (o, p) in out.iter_mut().zip(line.chunks_exact(c)) {
                let (r, g, b) = (usize::from(p[0]), usize::from(p[1]), usize::from(p[2]));
                *o = LUMA_R[r] + LUMA_G[g] + LUMA_B[b];
            }
        }
        _ => out.fill(0.0),
    }
}

/// Each weight of [`WEIGHTS`] times each 8-bit value, made at compile time: the products
/// [`luma`] computes, without a pixel's three integer-to-float conversions.
static LUMA_R: [f32; 256] = weighted(WEIGHTS[0]);
static LUMA_G: [f32; 256] = weighted(WEIGHTS[1]);
static LUMA_B: [f32; 256] = weighted(WEIGHTS[2]);

const fn weighted(k: f32) -> [f32; 256] {
    let mut t = [0.0; 256];
    let mut v = 0;
    while v < 256 {
        t[v] = k * v as f32;
        v += 1;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fixed_point_weights_are_the_rounded_ones_and_sum_to_256() {
        assert_eq!(WEIGHTS_X256, [77, 150, 29]);
        assert_eq!(luma_x256(255, 255, 255), 255 * 256);
        assert_eq!(luma_u8(&[255, 0, 0]), 77);
    }

    #[test]
    fn a_row_of_luma_is_the_weighted_sum_of_each_pixel() {
        use crate::image::PixelFormat;
        let image = Image::from_fn(11, 6, PixelFormat::Rgba, |x, y, p| {
            p.copy_from_slice(&[(x * 20) as u8, (y * 40) as u8, ((x + y) * 9) as u8, 7]);
        })
        .unwrap();
        let mut row = vec![0f32; 11];
        luma_row(&image, 2, &mut row);
        for (x, v) in row.iter().enumerate() {
            let want = luma([(x * 20) as f32, 80.0, ((x + 2) * 9) as f32]);
            assert_eq!(*v, want);
        }
        let [y, cb, cr] = ycbcr([200.0, 200.0, 200.0]);
        assert!((y - 200.0).abs() < 1e-3 && cb.abs() < 1e-3 && cr.abs() < 1e-3);
    }
}
