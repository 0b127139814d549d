//! Portable row kernels: bilinear in 11-bit fixed point and bicubic (Keys, a = −½) in f32, both
//! with the homography evaluated incrementally along the row in f64.
//!
//! Every kernel fills columns [start, end) of one output row; `out` holds exactly those columns.
//! A column whose source point fails the per-pixel inside test (w > 0 and the point in the source
//! rectangle out to the outer half-pixel border) gets the fill value.

use super::geometry::{Bounds, RowMap};

/// Bits of the fractional position used as bilinear weights: positions are rounded to 1/2048 px.
const FRAC_BITS: u32 = 11;
const FRAC_ONE: f64 = (1u32 << FRAC_BITS) as f64;

/// A borrowed source image: `data` holds `height` rows of `stride = width · channels` bytes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Source<'a> {
    pub(crate) data: &'a [u8],
    pub(crate) width: usize,
    pub(crate) height: usize,
    pub(crate) stride: usize,
}

/// Writes the first `C` entries of `fill` into every pixel of `out`.
pub(crate) fn fill_pixels<const C: usize>(out: &mut [u8], fill: &[u8; 4]) {
    if C == 1 {
        out.fill(fill[0]);
    } else {
        for px in out.chunks_exact_mut(C) {
            px.copy_from_slice(&fill[..C]);
        }
    }
}

/// Calls `pixel(i, x, y, out_px)` for every column i in [start, end) whose source point (x, y) is
/// inside, and fills the others. The homogeneous source point is stepped by one column increment
/// per pixel.
#[inline(always)]
fn for_each_pixel<const C: usize>(
    row: &RowMap,
    bounds: &Bounds,
    start: usize,
    fill: &[u8; 4],
    out: &mut [u8],
    mut pixel: impl FnMut(f64, f64, &mut [u8]),
) {
    let s = start as f64;
    let (mut xn, mut yn, mut wn) = (row.x.at(s), row.y.at(s), row.w.at(s));
    for px in out.chunks_exact_mut(C) {
        let inv = 1.0 / wn;
        let (x, y) = (xn * inv, yn * inv);
        if wn > 0.0 && bounds.contains(x, y) {
            pixel(x, y, px);
        } else {
            px.copy_from_slice(&fill[..C]);
        }
        xn += row.x.slope;
        yn += row.y.slope;
        wn += row.w.slope;
    }
}

/// floor(p) for the source coordinates of inside points (p ≥ −1), without a libm call (the
/// portable x86-64 baseline has no rounding instruction). Truncation of p + 2 > 0 is its floor;
/// anything below −2 (never an inside point) saturates and is clamped by the callers.
#[inline(always)]
fn floor_index(p: f64) -> isize {
    (p + 2.0) as isize - 2
}

/// The integer tap index floor(p) clamped to [0, n − 1] and the weight of the next tap, in [0, 1].
#[inline(always)]
fn tap(p: f64, n: usize) -> (usize, f64) {
    let i = floor_index(p).clamp(0, n as isize - 1) as usize;
    (i, (p - i as f64).clamp(0.0, 1.0))
}

/// Bilinear interpolation, 11-bit fixed-point weights. Out-of-range taps clamp to the edge pixel,
/// which for points in the outer half-pixel border gives the edge pixel itself.
pub(crate) fn bilinear_row<const C: usize>(
    src: &Source,
    row: &RowMap,
    bounds: &Bounds,
    start: usize,
    fill: &[u8; 4],
    out: &mut [u8],
) {
    debug_assert_eq!(src.data.len(), src.stride * src.height);
    for_each_pixel::<C>(row, bounds, start, fill, out, |x, y, px| {
        bilinear_at::<C>(src, x, y, px)
    });
}

/// The bilinear value at the source point (x, y) (an inside point: −1 ≤ x, y) into `px` (C
/// channels), as [`bilinear_row`] computes it.
#[inline(always)]
pub(crate) fn bilinear_at<const C: usize>(src: &Source, x: f64, y: f64, px: &mut [u8]) {
    let data = src.data;
    let (ix, fx) = tap(x, src.width);
    let (iy, fy) = tap(y, src.height);
    let ix1 = (ix + 1).min(src.width - 1);
    let iy1 = (iy + 1).min(src.height - 1);
    // Rounded to nearest: fx, fy ≥ 0.
    let wx = (fx * FRAC_ONE + 0.5) as u32;
    let wy = (fy * FRAC_ONE + 0.5) as u32;
    let one = 1u32 << FRAC_BITS;
    let (r0, r1) = (iy * src.stride, iy1 * src.stride);
    let (c0, c1) = (ix * C, ix1 * C);
    for (ch, o) in px.iter_mut().enumerate().take(C) {
        // SAFETY: ix, ix1 < width and iy, iy1 < height (clamped above), ch < C, so every
        // index is below height · stride = data.len().
        let p = |r: usize, c: usize| u32::from(unsafe { *data.get_unchecked(r + c + ch) });
        let top = p(r0, c0) * (one - wx) + p(r0, c1) * wx;
        let bottom = p(r1, c0) * (one - wx) + p(r1, c1) * wx;
        // ≤ 255 · 2^22 < 2^32.
        let v = (top * (one - wy) + bottom * wy + (1 << (2 * FRAC_BITS - 1))) >> (2 * FRAC_BITS);
        *o = v as u8;
    }
}

/// The four Keys cubic-convolution weights (a = −½) of the taps at floor(p) − 1 … floor(p) + 2
/// for a fractional position t in [0, 1] (Keys, IEEE Trans. ASSP 29(6), 1981, Eq. 15).
#[inline(always)]
pub(crate) fn keys_weights(t: f32) -> [f32; 4] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        0.5 * (-t3 + 2.0 * t2 - t),
        0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
        0.5 * (-3.0 * t3 + 4.0 * t2 + t),
        0.5 * (t3 - t2),
    ]
}

/// Bicubic interpolation (Keys, a = −½) in f32, rounded and saturated to 0…255. Taps beyond the
/// image clamp to the edge pixel.
pub(crate) fn bicubic_row<const C: usize>(
    src: &Source,
    row: &RowMap,
    bounds: &Bounds,
    start: usize,
    fill: &[u8; 4],
    out: &mut [u8],
) {
    debug_assert_eq!(src.data.len(), src.stride * src.height);
    for_each_pixel::<C>(row, bounds, start, fill, out, |x, y, px| {
        bicubic_at::<C>(src, x, y, px)
    });
}

/// The bicubic value at the source point (x, y) (an inside point) into `px` (C channels), as
/// [`bicubic_row`] computes it.
#[inline(always)]
pub(crate) fn bicubic_at<const C: usize>(src: &Source, x: f64, y: f64, px: &mut [u8]) {
    let data = src.data;
    let (w, h) = (src.width as isize, src.height as isize);
    let (ix, iy) = (floor_index(x), floor_index(y));
    let wx = keys_weights((x - ix as f64) as f32);
    let wy = keys_weights((y - iy as f64) as f32);
    // Byte offsets of the four tap columns and rows: consecutive inside the image, clamped
    // to the edge pixel near the border.
    let (cols, rows): ([usize; 4], [usize; 4]) = if ix >= 1 && ix + 2 < w && iy >= 1 && iy + 2 < h {
        let (c, r) = ((ix - 1) as usize * C, (iy - 1) as usize * src.stride);
        (
            [c, c + C, c + 2 * C, c + 3 * C],
            [r, r + src.stride, r + 2 * src.stride, r + 3 * src.stride],
        )
    } else {
        (
            core::array::from_fn(|k| (ix + k as isize - 1).clamp(0, w - 1) as usize * C),
            core::array::from_fn(|k| (iy + k as isize - 1).clamp(0, h - 1) as usize * src.stride),
        )
    };
    let mut acc = [0.0f32; C];
    for (r, wr) in rows.iter().zip(wy) {
        let mut hsum = [0.0f32; C];
        for (c, wc) in cols.iter().zip(wx) {
            for (ch, hv) in hsum.iter_mut().enumerate() {
                // SAFETY: every tap column is < width and every tap row < height (by the
                // interior test or the clamps above) and ch < C, so the index is below
                // height · stride = data.len().
                let p = unsafe { *data.get_unchecked(r + c + ch) };
                *hv += wc * f32::from(p);
            }
        }
        for (a, hv) in acc.iter_mut().zip(hsum) {
            *a += wr * hv;
        }
    }
    for (o, a) in px.iter_mut().zip(acc) {
        // Round half up and saturate: `as u8` maps below 0 to 0 and above 255 to 255.
        *o = (a + 0.5) as u8;
    }
}
