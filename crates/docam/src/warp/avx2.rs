//! The bilinear row kernel in AVX2 + FMA, eight output pixels per step (x86-64, chosen at run
//! time).
//!
//! Per pair of blocks (16 columns) starting at column i: the homogeneous source point (x, y, w) of
//! column i is stepped in f64 (one increment of 16 columns per pair); the pair's anchor
//! x₀ = x/w, y₀ = y/w is split into an integer part and a fraction, and lane j of the block is
//! placed relative to it in f32 by the exact identity
//!   x(i + j) − x₀ = j (h₁₁ − h₃₁ x₀) / w / (1 + j h₃₁ / w),
//! for j = 0 … 15, so the f32 arithmetic only ever handles offsets of a few pixels (error ~1e-6 px).
//! The source lines that the rows below will need are prefetched once per pair. Each lane
//! then gets the per-pixel inside test, the tap indices clamped to [0, width − 2] × [0, height − 2]
//! (which keeps every load inside the image whatever the coordinates, and gives clamp-to-edge in
//! the outer half-pixel border), four gathers of the 2 × 2 neighbours, and bilinear interpolation
//! in f32 rounded to nearest.

use core::arch::x86_64::*;

use super::geometry::{Bounds, RowMap};
use super::scalar::Source;

/// Whether the CPU has the features this kernel needs.
pub(crate) fn available() -> bool {
    is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")
}

/// Whether this kernel can serve `src`: at least 2 × 2 pixels (so a 2 × 2 neighbourhood exists)
/// and byte offsets that fit the gathers' i32 indices.
pub(crate) fn supports(src: &Source) -> bool {
    src.width >= 2 && src.height >= 2 && src.data.len() <= i32::MAX as usize
}

/// The shuffle mask that moves byte `k` of every 32-bit lane to its low byte and zeroes the rest.
#[target_feature(enable = "avx2")]
#[inline]
fn byte_mask(k: i8) -> __m256i {
    let z = -128i8; // high bit set: shuffle writes 0
    let l = |j: i8| [4 * j + k, z, z, z];
    let [a0, a1, a2, a3] = l(0);
    let [b0, b1, b2, b3] = l(1);
    let [c0, c1, c2, c3] = l(2);
    let [d0, d1, d2, d3] = l(3);
    _mm256_setr_epi8(
        a0, a1, a2, a3, b0, b1, b2, b3, c0, c1, c2, c3, d0, d1, d2, d3, a0, a1, a2, a3, b0, b1,
        b2, b3, c0, c1, c2, c3, d0, d1, d2, d3,
    )
}

/// Byte `mask` of each 32-bit lane of `v` as f32.
#[target_feature(enable = "avx2")]
#[inline]
fn channel(v: __m256i, mask: __m256i) -> __m256 {
    _mm256_cvtepi32_ps(_mm256_shuffle_epi8(v, mask))
}

/// Bilinear blend of the four neighbours of one channel.
#[target_feature(enable = "avx2,fma")]
#[inline]
fn blend(p00: __m256, p01: __m256, p10: __m256, p11: __m256, fx: __m256, fy: __m256) -> __m256 {
    let top = _mm256_fmadd_ps(fx, _mm256_sub_ps(p01, p00), p00);
    let bottom = _mm256_fmadd_ps(fx, _mm256_sub_ps(p11, p10), p10);
    _mm256_fmadd_ps(fy, _mm256_sub_ps(bottom, top), top)
}

/// Columns [start, end) of one output row, bilinear, for `C` = 1, 3 or 4 channels; `out` holds
/// exactly those columns. `ahead` is the source displacement (pixels) of a point a few output
/// rows further down: the lines there are prefetched, one pair per block. Same results as the scalar kernel up to rounding (both within one grey
/// level of exact).
///
/// # Safety
/// The CPU must have AVX2 and FMA ([`available`]), [`supports`] must hold for `src`, `C` must be
/// the number of channels of `src` (1, 3 or 4), `src.data.len() == src.stride · src.height`, and
/// the denominator `row.w` must be positive at `start` and at every 16th column after it below
/// `end` (as [`super::geometry::span`] guarantees for all its columns).
#[target_feature(enable = "avx2,fma")]
pub(crate) unsafe fn bilinear_row<const C: usize>(
    src: &Source,
    row: &RowMap,
    bounds: &Bounds,
    start: usize,
    fill: &[u8; 4],
    ahead: (f64, f64),
    out: &mut [u8],
) {
    debug_assert!(C == 1 || C == 3 || C == 4);
    let (pf_xmax, pf_ymax) = ((src.width - 1) as f64, (src.height - 2) as f64);
    debug_assert!(supports(src) && src.data.len() == src.stride * src.height);
    let n = out.len() / C;
    let base = src.data.as_ptr();
    let stride = _mm256_set1_epi32(src.stride as i32);
    let x_max = _mm256_set1_epi32(src.width as i32 - 2);
    let y_max = _mm256_set1_epi32(src.height as i32 - 2);
    let zero_i = _mm256_setzero_si256();
    let zero = _mm256_setzero_ps();
    let one = _mm256_set1_ps(1.0);
    let lanes = _mm256_setr_ps(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0);
    // Gray: a 4-byte load at the last pixels would pass the end; loads start at most here.
    let last_word = _mm256_set1_epi32(src.data.len() as i32 - 4);
    let fills: [__m256; 4] = core::array::from_fn(|c| _mm256_set1_ps(f32::from(fill[c])));
    let masks: [__m256i; 4] = core::array::from_fn(|k| byte_mask(k as i8));
    // Packs the low bytes of 3-channel lanes (r | g << 8 | b << 16) into 12 bytes per 128 bits.
    let pack3 = _mm256_setr_epi8(
        0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1, 0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13,
        14, -1, -1, -1, -1,
    );
    let pack1 = _mm256_setr_epi8(
        0, 4, 8, 12, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 4, 8, 12, -1, -1, -1, -1,
        -1, -1, -1, -1, -1, -1, -1, -1,
    );

    let s = start as f64;
    let (mut xn, mut yn, mut wn) = (row.x.at(s), row.y.at(s), row.w.at(s));
    let (step_x, step_y, step_w) = (row.x.slope * 16.0, row.y.slope * 16.0, row.w.slope * 16.0);
    let lanes_hi = _mm256_add_ps(lanes, _mm256_set1_ps(8.0));
    // The anchor of the current pair of blocks (16 columns), as broadcast vectors: the
    // denominator ratio r = h31/w, the slopes ax, ay, the fractions of (x0, y0), their integer
    // parts, and the inside bounds relative to those.
    let mut anchor = [zero; 9];
    let (mut ix0i, mut iy0i) = (zero_i, zero_i);
    let mut done = 0;
    let mut block = 0usize;
    while done < n {
        if block % 2 == 0 {
            // The anchor, in f64.
            let inv = 1.0 / wn;
            let (x0, y0) = (xn * inv, yn * inv);
            let r = row.w.slope * inv;
            let ax = (row.x.slope - row.w.slope * x0) * inv;
            let ay = (row.y.slope - row.w.slope * y0) * inv;
            // Clamped so that the integer parts fit i32 whatever the anchor (they only steer the
            // relative coordinates; loads are kept in the image by the clamps below).
            let ix0 = x0.floor().clamp(-1e9, 1e9);
            let iy0 = y0.floor().clamp(-1e9, 1e9);
            ix0i = _mm256_set1_epi32(ix0 as i32);
            iy0i = _mm256_set1_epi32(iy0 as i32);
            anchor = [r, ax, ay, x0 - ix0, y0 - iy0, bounds.x_lo - ix0, bounds.x_hi - ix0, bounds.y_lo - iy0, bounds.y_hi - iy0]
                .map(|v| _mm256_set1_ps(v as f32));
            // Prefetch the two source lines the rows below will read here. The indices are
            // clamped into the image, so the address (and the one a row below) is inside data.
            let px = (x0 + ahead.0).clamp(0.0, pf_xmax) as usize;
            let py = (y0 + ahead.1).clamp(0.0, pf_ymax) as usize;
            let p = base.wrapping_add(py * src.stride + px * C) as *const i8;
            _mm_prefetch::<_MM_HINT_T0>(p);
            _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(src.stride));
            xn += step_x;
            yn += step_y;
            wn += step_w;
        }
        let [r, ax, ay, fx0, fy0, x_lo, x_hi, y_lo, y_hi] = anchor;
        let j = if block % 2 == 0 { lanes } else { lanes_hi };
        block += 1;
        // Lanes relative to (ix0, iy0).
        let den = _mm256_fmadd_ps(j, r, one);
        let q = _mm256_div_ps(one, den);
        let xr = _mm256_fmadd_ps(_mm256_mul_ps(j, ax), q, fx0);
        let yr = _mm256_fmadd_ps(_mm256_mul_ps(j, ay), q, fy0);
        // The inside test, in the same relative frame.
        let inside = |v: __m256, lo: __m256, hi: __m256| {
            _mm256_and_ps(_mm256_cmp_ps::<_CMP_GE_OQ>(v, lo), _mm256_cmp_ps::<_CMP_LE_OQ>(v, hi))
        };
        let valid = _mm256_and_ps(
            _mm256_and_ps(inside(xr, x_lo, x_hi), inside(yr, y_lo, y_hi)),
            _mm256_cmp_ps::<_CMP_GT_OQ>(den, zero),
        );
        // Tap indices, clamped; fractions measured from the clamped taps, clamped to [0, 1].
        let ix = _mm256_add_epi32(_mm256_cvttps_epi32(_mm256_floor_ps(xr)), ix0i);
        let iy = _mm256_add_epi32(_mm256_cvttps_epi32(_mm256_floor_ps(yr)), iy0i);
        let ix = _mm256_min_epi32(_mm256_max_epi32(ix, zero_i), x_max);
        let iy = _mm256_min_epi32(_mm256_max_epi32(iy, zero_i), y_max);
        let fx = _mm256_sub_ps(xr, _mm256_cvtepi32_ps(_mm256_sub_epi32(ix, ix0i)));
        let fy = _mm256_sub_ps(yr, _mm256_cvtepi32_ps(_mm256_sub_epi32(iy, iy0i)));
        let fx = _mm256_min_ps(_mm256_max_ps(fx, zero), one);
        let fy = _mm256_min_ps(_mm256_max_ps(fy, zero), one);
        // Byte offset of the top-left tap: iy · stride + ix · C ≤ (h − 2) · stride + (w − 2) · C.
        let ixc = match C {
            1 => ix,
            3 => _mm256_add_epi32(_mm256_slli_epi32::<1>(ix), ix),
            _ => _mm256_slli_epi32::<2>(ix),
        };
        let off0 = _mm256_add_epi32(_mm256_mullo_epi32(iy, stride), ixc);
        let off1 = _mm256_add_epi32(off0, stride);

        let mut packed = [0u8; 32];
        let take = (n - done).min(8);
        let dst_at = done * C;
        // SAFETY (loads): with 0 ≤ ix ≤ w − 2 and 0 ≤ iy ≤ h − 2, the 4-byte loads below end at
        // or before the last byte of pixel (ix + 1, iy + 1) for C = 3 (loads at off and off + 2)
        // and C = 4 (loads at off and off + 4), which is inside data; for C = 1 the load starts
        // at min(off, len − 4) ≥ 0 and so ends inside data too.
        // SAFETY (stores): each store writes inside `out` (checked by the `room` conditions) or
        // into `packed`.
        unsafe {
            match C {
                1 => {
                    let g = |off: __m256i| {
                        let at = _mm256_min_epi32(off, last_word);
                        let v = _mm256_i32gather_epi32::<1>(base as *const i32, at);
                        _mm256_srlv_epi32(v, _mm256_slli_epi32::<3>(_mm256_sub_epi32(off, at)))
                    };
                    let (t, b) = (g(off0), g(off1));
                    let v = blend(
                        channel(t, masks[0]),
                        channel(t, masks[1]),
                        channel(b, masks[0]),
                        channel(b, masks[1]),
                        fx,
                        fy,
                    );
                    let v = _mm256_cvtps_epi32(_mm256_blendv_ps(fills[0], v, valid));
                    let v = _mm256_shuffle_epi8(v, pack1);
                    let v = _mm256_permutevar8x32_epi32(v, _mm256_setr_epi32(0, 4, 1, 1, 1, 1, 1, 1));
                    if take == 8 {
                        _mm_storel_epi64(out.as_mut_ptr().add(dst_at) as *mut __m128i, _mm256_castsi256_si128(v));
                    } else {
                        _mm256_storeu_si256(packed.as_mut_ptr() as *mut __m256i, v);
                    }
                }
                3 => {
                    let g = |off: __m256i, add: i32| {
                        _mm256_i32gather_epi32::<1>(base as *const i32, _mm256_add_epi32(off, _mm256_set1_epi32(add)))
                    };
                    // t0 = [r0 g0 b0 r1], t1 = [b0 r1 g1 b1], likewise for the lower row.
                    let (t0, t1, b0, b1) = (g(off0, 0), g(off0, 2), g(off1, 0), g(off1, 2));
                    let mut acc = zero_i;
                    for c in 0..3 {
                        let v = blend(
                            channel(t0, masks[c]),
                            channel(t1, masks[c + 1]),
                            channel(b0, masks[c]),
                            channel(b1, masks[c + 1]),
                            fx,
                            fy,
                        );
                        let v = _mm256_cvtps_epi32(_mm256_blendv_ps(fills[c], v, valid));
                        let v = match c {
                            0 => v,
                            1 => _mm256_slli_epi32::<8>(v),
                            _ => _mm256_slli_epi32::<16>(v),
                        };
                        acc = _mm256_or_si256(acc, v);
                    }
                    let v = _mm256_shuffle_epi8(acc, pack3);
                    let (lo, hi) = (_mm256_castsi256_si128(v), _mm256_extracti128_si256::<1>(v));
                    // Two 16-byte stores, the second overlapping the first's 4 spare bytes; the
                    // last 4 bytes written (24..28) belong to the next block.
                    if n - done >= 10 {
                        let p = out.as_mut_ptr().add(dst_at);
                        _mm_storeu_si128(p as *mut __m128i, lo);
                        _mm_storeu_si128(p.add(12) as *mut __m128i, hi);
                    } else {
                        _mm_storeu_si128(packed.as_mut_ptr() as *mut __m128i, lo);
                        _mm_storeu_si128(packed.as_mut_ptr().add(12) as *mut __m128i, hi);
                    }
                }
                _ => {
                    let g = |off: __m256i, add: i32| {
                        _mm256_i32gather_epi32::<1>(base as *const i32, _mm256_add_epi32(off, _mm256_set1_epi32(add)))
                    };
                    let (t0, t1, b0, b1) = (g(off0, 0), g(off0, 4), g(off1, 0), g(off1, 4));
                    let mut acc = zero_i;
                    for c in 0..4 {
                        let v = blend(
                            channel(t0, masks[c]),
                            channel(t1, masks[c]),
                            channel(b0, masks[c]),
                            channel(b1, masks[c]),
                            fx,
                            fy,
                        );
                        let v = _mm256_cvtps_epi32(_mm256_blendv_ps(fills[c], v, valid));
                        let v = match c {
                            0 => v,
                            1 => _mm256_slli_epi32::<8>(v),
                            2 => _mm256_slli_epi32::<16>(v),
                            _ => _mm256_slli_epi32::<24>(v),
                        };
                        acc = _mm256_or_si256(acc, v);
                    }
                    if take == 8 {
                        _mm256_storeu_si256(out.as_mut_ptr().add(dst_at) as *mut __m256i, acc);
                    } else {
                        _mm256_storeu_si256(packed.as_mut_ptr() as *mut __m256i, acc);
                    }
                }
            }
        }
        let direct = match C {
            3 => n - done >= 10,
            _ => take == 8,
        };
        if !direct {
            out[dst_at..dst_at + take * C].copy_from_slice(&packed[..take * C]);
        }
        done += take;
    }
}
