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

/// The integer tap index floor(p) clamped to [0, n − 1] and the weight of the next tap, in [0, 1].
#[inline(always)]
fn tap(p: f64, n: usize) -> (usize, f64) {
    let max = (n - 1) as f64;
    let i = p.floor().clamp(0.0, max);
    (i as usize, (p - i).clamp(0.0, 1.0))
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
    let data = src.data;
    debug_assert_eq!(data.len(), src.stride * src.height);
    for_each_pixel::<C>(row, bounds, start, fill, out, |x, y, px| {
        let (ix, fx) = tap(x, src.width);
        let (iy, fy) = tap(y, src.height);
        let ix1 = (ix + 1).min(src.width - 1);
        let iy1 = (iy + 1).min(src.height - 1);
        let wx = (fx * FRAC_ONE).round() as u32;
        let wy = (fy * FRAC_ONE).round() as u32;
        let one = 1u32 << FRAC_BITS;
        let (r0, r1) = (iy * src.stride, iy1 * src.stride);
        let (c0, c1) = (ix * C, ix1 * C);
        for (ch, o) in px.iter_mut().enumerate() {
            // SAFETY: ix, ix1 < width and iy, iy1 < height (clamped above), ch < C, so every
            // index is below height · stride = data.len().
            let p = |r: usize, c: usize| u32::from(unsafe { *data.get_unchecked(r + c + ch) });
            let top = p(r0, c0) * (one - wx) + p(r0, c1) * wx;
            let bottom = p(r1, c0) * (one - wx) + p(r1, c1) * wx;
            // ≤ 255 · 2^22 < 2^32.
            let v = (top * (one - wy) + bottom * wy + (1 << (2 * FRAC_BITS - 1))) >> (2 * FRAC_BITS);
            *o = v as u8;
        }
    });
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
    let data = src.data;
    debug_assert_eq!(data.len(), src.stride * src.height);
    let clamp_index = |i: f64, n: usize| i.clamp(0.0, (n - 1) as f64) as usize;
    for_each_pixel::<C>(row, bounds, start, fill, out, |x, y, px| {
        let (fx, fy) = (x.floor(), y.floor());
        let wx = keys_weights((x - fx) as f32);
        let wy = keys_weights((y - fy) as f32);
        let cols: [usize; 4] = core::array::from_fn(|k| clamp_index(fx + k as f64 - 1.0, src.width) * C);
        let rows: [usize; 4] =
            core::array::from_fn(|k| clamp_index(fy + k as f64 - 1.0, src.height) * src.stride);
        let mut acc = [0.0f32; C];
        for (r, wr) in rows.iter().zip(wy) {
            let mut h = [0.0f32; C];
            for (c, wc) in cols.iter().zip(wx) {
                for (ch, hv) in h.iter_mut().enumerate() {
                    // SAFETY: every column index < width and row index < height (clamped above),
                    // ch < C, so the index is below height · stride = data.len().
                    let p = unsafe { *data.get_unchecked(r + c + ch) };
                    *hv += wc * f32::from(p);
                }
            }
            for (a, hv) in acc.iter_mut().zip(h) {
                *a += wr * hv;
            }
        }
        for (o, a) in px.iter_mut().zip(acc) {
            *o = a.round().clamp(0.0, 255.0) as u8;
        }
    });
}
