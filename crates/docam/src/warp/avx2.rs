//! Row kernels in AVX2 + FMA, eight output pixels per step (x86-64, chosen at run time):
//! bilinear and bicubic (Keys, a = −½), for 1, 3 and 4 channels.
//!
//! Per pair of blocks (16 columns) starting at column i: the homogeneous source point (x, y, w) of
//! column i is stepped in f64 (one increment of 16 columns per pair); the pair's anchor
//! x₀ = x/w, y₀ = y/w is split into an integer part and a fraction, and lane j of the pair is
//! placed relative to it in f32 by the exact identity
//!   x(i + j) − x₀ = j (h₁₁ − h₃₁ x₀) / w / (1 + j h₃₁ / w),
//! for j = 0 … 15, so the f32 arithmetic only ever handles offsets of a few pixels (error ~1e-6 px).
//! The source lines that the rows below will need are prefetched once per pair. Each lane then
//! gets the per-pixel inside test, tap indices clamped into the image (which keeps every load
//! inside it whatever the coordinates, and gives the edge clamping of the module docs), gathers of
//! the neighbours, and interpolation in f32 rounded to nearest.

use core::arch::x86_64::*;

use super::geometry::{Bounds, RowMap};
use super::scalar::Source;

/// Whether the CPU has the features these kernels need.
pub(crate) fn available() -> bool {
    is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")
}

/// Whether these kernels can serve `src`: at least 2 × 2 pixels (so a 2 × 2 neighbourhood exists)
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
        a0, a1, a2, a3, b0, b1, b2, b3, c0, c1, c2, c3, d0, d1, d2, d3, a0, a1, a2, a3, b0, b1, b2,
        b3, c0, c1, c2, c3, d0, d1, d2, d3,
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

/// The four Keys weights (a = −½) of the taps at floor − 1 … floor + 2 for fractions t in [0, 1),
/// as in [`super::scalar::keys_weights`].
#[target_feature(enable = "avx2,fma")]
#[inline]
fn keys(t: __m256) -> [__m256; 4] {
    let half = _mm256_set1_ps(0.5);
    let t2 = _mm256_mul_ps(t, t);
    let t3 = _mm256_mul_ps(t2, t);
    let c = |a: f32, b: f32, d: f32, e: f32| {
        // 0.5 · (a t³ + b t² + d t + e)
        let v = _mm256_fmadd_ps(_mm256_set1_ps(a), t3, _mm256_set1_ps(e));
        let v = _mm256_fmadd_ps(_mm256_set1_ps(b), t2, v);
        _mm256_mul_ps(half, _mm256_fmadd_ps(_mm256_set1_ps(d), t, v))
    };
    [
        c(-1.0, 2.0, -1.0, 0.0),
        c(3.0, -5.0, 0.0, 2.0),
        c(-3.0, 4.0, 1.0, 0.0),
        c(1.0, -1.0, 0.0, 0.0),
    ]
}

/// `v · C` for C = 1, 3 or 4.
#[target_feature(enable = "avx2")]
#[inline]
fn times_channels<const C: usize>(v: __m256i) -> __m256i {
    match C {
        1 => v,
        3 => _mm256_add_epi32(_mm256_slli_epi32::<1>(v), v),
        _ => _mm256_slli_epi32::<2>(v),
    }
}

/// One block of eight columns: source points relative to the integer anchor (ix0, iy0), and the
/// inside test.
struct Block {
    /// x − ix0 and y − iy0 (source pixels).
    xr: __m256,
    yr: __m256,
    /// The anchor's integer parts, broadcast.
    ix0: __m256i,
    iy0: __m256i,
    /// All ones in the lanes whose point is inside (w > 0 and in the source rectangle).
    valid: __m256,
    /// The first block of a pair carries its anchor (x0, y0) in f64, for prefetching.
    anchor: Option<(f64, f64)>,
}

/// The walk along one row, block by block.
struct Walk {
    /// The homogeneous point (x, y, w) at the next pair's first column, and its step per pair.
    xn: f64,
    yn: f64,
    wn: f64,
    step: (f64, f64, f64),
    /// The row's slopes (per column) and the inside rectangle.
    slope: (f64, f64, f64),
    bounds: Bounds,
    lanes: __m256,
    lanes_hi: __m256,
    /// The current pair's anchor as broadcast vectors: r = h31/w, the slopes ax, ay, the
    /// fractions of (x0, y0), and the inside bounds relative to (ix0, iy0).
    anchor: [__m256; 9],
    ix0: __m256i,
    iy0: __m256i,
    /// Whether the next block is the second of its pair (lanes 8 … 15 of the anchor).
    second: bool,
}

impl Walk {
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn new(row: &RowMap, bounds: &Bounds, start: usize) -> Self {
        let s = start as f64;
        let lanes = _mm256_setr_ps(0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0);
        Self {
            xn: row.x.at(s),
            yn: row.y.at(s),
            wn: row.w.at(s),
            step: (row.x.slope * 16.0, row.y.slope * 16.0, row.w.slope * 16.0),
            slope: (row.x.slope, row.y.slope, row.w.slope),
            bounds: *bounds,
            lanes,
            lanes_hi: _mm256_add_ps(lanes, _mm256_set1_ps(8.0)),
            anchor: [_mm256_setzero_ps(); 9],
            ix0: _mm256_setzero_si256(),
            iy0: _mm256_setzero_si256(),
            second: false,
        }
    }

    /// The next eight columns. The denominator at the first column of each pair must be positive.
    /// Always inlined, which a `#[target_feature]` function cannot be (it is too large for the
    /// inliner's taste and returns a struct of vectors).
    ///
    /// # Safety
    /// Only to be called from a function compiled with AVX2 and FMA enabled.
    #[inline(always)]
    unsafe fn next(&mut self) -> Block {
        // SAFETY: the caller runs with AVX2 and FMA enabled.
        unsafe {
            let mut anchor = None;
            if !self.second {
                let inv = 1.0 / self.wn;
                let (x0, y0) = (self.xn * inv, self.yn * inv);
                let (sx, sy, sw) = self.slope;
                let r = sw * inv;
                let ax = (sx - sw * x0) * inv;
                let ay = (sy - sw * y0) * inv;
                // Clamped so that the integer parts fit i32 whatever the anchor (they only steer the
                // relative coordinates; loads are kept in the image by the kernels' clamps).
                let ix0 = x0.floor().clamp(-1e9, 1e9);
                let iy0 = y0.floor().clamp(-1e9, 1e9);
                self.ix0 = _mm256_set1_epi32(ix0 as i32);
                self.iy0 = _mm256_set1_epi32(iy0 as i32);
                let b = &self.bounds;
                self.anchor = [
                    r,
                    ax,
                    ay,
                    x0 - ix0,
                    y0 - iy0,
                    b.x_lo - ix0,
                    b.x_hi - ix0,
                    b.y_lo - iy0,
                    b.y_hi - iy0,
                ]
                .map(|v| _mm256_set1_ps(v as f32));
                anchor = Some((x0, y0));
                self.xn += self.step.0;
                self.yn += self.step.1;
                self.wn += self.step.2;
            }
            let [r, ax, ay, fx0, fy0, x_lo, x_hi, y_lo, y_hi] = self.anchor;
            let j = if self.second {
                self.lanes_hi
            } else {
                self.lanes
            };
            self.second = !self.second;
            let one = _mm256_set1_ps(1.0);
            let den = _mm256_fmadd_ps(j, r, one);
            let q = _mm256_div_ps(one, den);
            let xr = _mm256_fmadd_ps(_mm256_mul_ps(j, ax), q, fx0);
            let yr = _mm256_fmadd_ps(_mm256_mul_ps(j, ay), q, fy0);
            let inside = |v: __m256, lo: __m256, hi: __m256| {
                _mm256_and_ps(
                    _mm256_cmp_ps::<_CMP_GE_OQ>(v, lo),
                    _mm256_cmp_ps::<_CMP_LE_OQ>(v, hi),
                )
            };
            let valid = _mm256_and_ps(
                _mm256_and_ps(inside(xr, x_lo, x_hi), inside(yr, y_lo, y_hi)),
                _mm256_cmp_ps::<_CMP_GT_OQ>(den, _mm256_setzero_ps()),
            );
            Block {
                xr,
                yr,
                ix0: self.ix0,
                iy0: self.iy0,
                valid,
                anchor,
            }
        }
    }
}

/// What every kernel needs of the source and the call.
struct Ctx<'a> {
    src: &'a Source<'a>,
    base: *const u8,
    /// data.len() − 4: a 4-byte load starts at most here.
    last_word: __m256i,
    stride: __m256i,
    fills: [__m256; 4],
    masks: [__m256i; 4],
    /// Prefetch displacement (source pixels) and the largest prefetch indices.
    ahead: (f64, f64),
    pf_max: (f64, f64),
}

impl<'a> Ctx<'a> {
    #[target_feature(enable = "avx2")]
    #[inline]
    fn new(src: &'a Source<'a>, fill: &[u8; 4], ahead: (f64, f64)) -> Self {
        Self {
            src,
            base: src.data.as_ptr(),
            last_word: _mm256_set1_epi32(src.data.len() as i32 - 4),
            stride: _mm256_set1_epi32(src.stride as i32),
            fills: core::array::from_fn(|c| _mm256_set1_ps(f32::from(fill[c]))),
            masks: core::array::from_fn(|k| byte_mask(k as i8)),
            ahead,
            pf_max: ((src.width - 1) as f64, (src.height - 2) as f64),
        }
    }

    /// Prefetches the two source lines that the rows below will read near (x0, y0). The indices
    /// are clamped into the image, so the address (and the one a row below) is inside data.
    #[target_feature(enable = "avx2")]
    #[inline]
    fn prefetch<const C: usize>(&self, x0: f64, y0: f64) {
        let px = (x0 + self.ahead.0).clamp(0.0, self.pf_max.0) as usize;
        let py = (y0 + self.ahead.1).clamp(0.0, self.pf_max.1) as usize;
        let p = self.base.wrapping_add(py * self.src.stride + px * C) as *const i8;
        _mm_prefetch::<_MM_HINT_T0>(p);
        _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(self.src.stride));
    }

    /// The 4 bytes at each lane's byte offset `off` into the source, in the lane's low bytes
    /// first. A load that would pass the end starts earlier and is shifted into place.
    ///
    /// # Safety
    /// Every lane's `off` must be a byte offset inside the source data.
    #[target_feature(enable = "avx2")]
    #[inline]
    unsafe fn load(&self, off: __m256i) -> __m256i {
        let at = _mm256_min_epi32(off, self.last_word);
        // SAFETY: 0 ≤ at ≤ len − 4 (off ≥ 0 and len ≥ 4 since the source is at least 2 × 2),
        // so all four bytes of every lane are inside data.
        let v = unsafe { _mm256_i32gather_epi32::<1>(self.base as *const i32, at) };
        _mm256_srlv_epi32(v, _mm256_slli_epi32::<3>(_mm256_sub_epi32(off, at)))
    }

    /// The 4 bytes at each lane's byte offset `off`, where `off + 4 ≤ len` in every lane.
    ///
    /// # Safety
    /// As stated: every lane's 4-byte load must be inside the source data.
    #[target_feature(enable = "avx2")]
    #[inline]
    unsafe fn load_inside(&self, off: __m256i) -> __m256i {
        // SAFETY: the caller's condition.
        unsafe { _mm256_i32gather_epi32::<1>(self.base as *const i32, off) }
    }

    /// Writes the first `C` channel vectors of `vals` (values in [0, 255]) or, in invalid lanes,
    /// the fill value, as `take` pixels at byte `at` of `out`, which has room for `room` pixels
    /// from there (take = min(8, room)).
    #[target_feature(enable = "avx2")]
    #[inline]
    fn store<const C: usize>(&self, vals: &[__m256; 4], valid: __m256, out: &mut [u8], at: usize) {
        let room = (out.len() - at) / C;
        let take = room.min(8);
        let mut word = _mm256_setzero_si256();
        for (c, v) in vals.iter().enumerate().take(C) {
            let v = _mm256_cvtps_epi32(_mm256_blendv_ps(self.fills[c], *v, valid));
            let v = match c {
                0 => v,
                1 => _mm256_slli_epi32::<8>(v),
                2 => _mm256_slli_epi32::<16>(v),
                _ => _mm256_slli_epi32::<24>(v),
            };
            word = _mm256_or_si256(word, v);
        }
        let mut packed = [0u8; 32];
        // Bytes written at `at` by a direct store, and the room (pixels) it needs.
        let direct = match C {
            1 => take == 8,
            3 => room >= 10,
            _ => take == 8,
        };
        let dst = if direct {
            // SAFETY: `at` < out.len(), so the pointer is inside `out`.
            unsafe { out.as_mut_ptr().add(at) }
        } else {
            packed.as_mut_ptr()
        };
        // SAFETY: a direct store writes 8 (C = 1), 28 (C = 3) or 32 (C = 4) bytes from `at`,
        // within the room checked by `direct`; otherwise it writes into `packed` (32 bytes).
        unsafe {
            match C {
                1 => {
                    let pack = _mm256_setr_epi8(
                        0, 4, 8, 12, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 4, 8, 12,
                        -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1,
                    );
                    let v = _mm256_shuffle_epi8(word, pack);
                    let v =
                        _mm256_permutevar8x32_epi32(v, _mm256_setr_epi32(0, 4, 1, 1, 1, 1, 1, 1));
                    _mm_storel_epi64(dst as *mut __m128i, _mm256_castsi256_si128(v));
                }
                3 => {
                    // 12 bytes per 128-bit half; two 16-byte stores, the second overlapping the
                    // first's 4 spare bytes; bytes 24..28 belong to the next block.
                    let pack = _mm256_setr_epi8(
                        0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1, 0, 1, 2, 4, 5, 6,
                        8, 9, 10, 12, 13, 14, -1, -1, -1, -1,
                    );
                    let v = _mm256_shuffle_epi8(word, pack);
                    _mm_storeu_si128(dst as *mut __m128i, _mm256_castsi256_si128(v));
                    _mm_storeu_si128(
                        dst.add(12) as *mut __m128i,
                        _mm256_extracti128_si256::<1>(v),
                    );
                }
                _ => _mm256_storeu_si256(dst as *mut __m256i, word),
            }
        }
        if !direct {
            out[at..at + take * C].copy_from_slice(&packed[..take * C]);
        }
    }
}

/// Columns [start, end) of one output row, bilinear, for `C` = 1, 3 or 4 channels; `out` holds
/// exactly those columns. `ahead` is the source displacement (pixels) of a point a few output
/// rows further down: the lines there are prefetched, one pair per 16 columns. Same results as
/// the scalar kernel up to rounding (both within one grey level of exact).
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
    debug_assert!(supports(src) && src.data.len() == src.stride * src.height);
    let ctx = Ctx::new(src, fill, ahead);
    let mut walk = Walk::new(row, bounds, start);
    let zero_i = _mm256_setzero_si256();
    let (zero, one) = (_mm256_setzero_ps(), _mm256_set1_ps(1.0));
    let x_max = _mm256_set1_epi32(src.width as i32 - 2);
    let y_max = _mm256_set1_epi32(src.height as i32 - 2);
    let masks = &ctx.masks;
    for at in (0..out.len()).step_by(8 * C) {
        // SAFETY: this function has AVX2 and FMA enabled.
        let b = unsafe { walk.next() };
        if let Some((x0, y0)) = b.anchor {
            ctx.prefetch::<C>(x0, y0);
        }
        // Tap indices clamped to [0, w − 2] × [0, h − 2]; fractions measured from the clamped
        // taps, clamped to [0, 1] (so points in the outer half-pixel border read the edge).
        let ix = _mm256_add_epi32(_mm256_cvttps_epi32(_mm256_floor_ps(b.xr)), b.ix0);
        let iy = _mm256_add_epi32(_mm256_cvttps_epi32(_mm256_floor_ps(b.yr)), b.iy0);
        let ix = _mm256_min_epi32(_mm256_max_epi32(ix, zero_i), x_max);
        let iy = _mm256_min_epi32(_mm256_max_epi32(iy, zero_i), y_max);
        let fx = _mm256_sub_ps(b.xr, _mm256_cvtepi32_ps(_mm256_sub_epi32(ix, b.ix0)));
        let fy = _mm256_sub_ps(b.yr, _mm256_cvtepi32_ps(_mm256_sub_epi32(iy, b.iy0)));
        let fx = _mm256_min_ps(_mm256_max_ps(fx, zero), one);
        let fy = _mm256_min_ps(_mm256_max_ps(fy, zero), one);
        // Byte offset of the top-left tap: iy · stride + ix · C ≤ (h − 2) · stride + (w − 2) · C.
        let off0 = _mm256_add_epi32(_mm256_mullo_epi32(iy, ctx.stride), times_channels::<C>(ix));
        let off1 = _mm256_add_epi32(off0, ctx.stride);
        let mut vals = [zero; 4];
        // SAFETY: off0 and off1 are offsets of pixels (ix, iy) and (ix, iy + 1) with ix ≤ w − 2
        // and iy + 1 ≤ h − 1, inside data. For C = 3 the loads at off and off + 2 end at the
        // last byte of pixel (ix + 1, ·); for C = 4 the loads at off and off + 4 are exactly the
        // pixels (ix, ·) and (ix + 1, ·): all inside data.
        unsafe {
            match C {
                1 => {
                    let (t, u) = (ctx.load(off0), ctx.load(off1));
                    vals[0] = blend(
                        channel(t, masks[0]),
                        channel(t, masks[1]),
                        channel(u, masks[0]),
                        channel(u, masks[1]),
                        fx,
                        fy,
                    );
                }
                3 => {
                    let plus = |off: __m256i, k: i32| _mm256_add_epi32(off, _mm256_set1_epi32(k));
                    // t0 = [r0 g0 b0 r1], t1 = [b0 r1 g1 b1], likewise for the lower row.
                    let t0 = ctx.load_inside(off0);
                    let t1 = ctx.load_inside(plus(off0, 2));
                    let u0 = ctx.load_inside(off1);
                    let u1 = ctx.load_inside(plus(off1, 2));
                    for (c, v) in vals.iter_mut().enumerate().take(3) {
                        *v = blend(
                            channel(t0, masks[c]),
                            channel(t1, masks[c + 1]),
                            channel(u0, masks[c]),
                            channel(u1, masks[c + 1]),
                            fx,
                            fy,
                        );
                    }
                }
                _ => {
                    let plus = |off: __m256i| _mm256_add_epi32(off, _mm256_set1_epi32(4));
                    let t0 = ctx.load_inside(off0);
                    let t1 = ctx.load_inside(plus(off0));
                    let u0 = ctx.load_inside(off1);
                    let u1 = ctx.load_inside(plus(off1));
                    for (c, v) in vals.iter_mut().enumerate() {
                        *v = blend(
                            channel(t0, masks[c]),
                            channel(t1, masks[c]),
                            channel(u0, masks[c]),
                            channel(u1, masks[c]),
                            fx,
                            fy,
                        );
                    }
                }
            }
        }
        ctx.store::<C>(&vals, b.valid, out, at);
    }
}

/// Columns [start, end) of one output row, bicubic (Keys, a = −½), for `C` = 1, 3 or 4 channels;
/// `out` holds exactly those columns. Each of the 4 × 4 taps is clamped into the image on its
/// own (the image extended by its edge pixels), and results are saturated to 0…255.
///
/// # Safety
/// As [`bilinear_row`].
#[target_feature(enable = "avx2,fma")]
pub(crate) unsafe fn bicubic_row<const C: usize>(
    src: &Source,
    row: &RowMap,
    bounds: &Bounds,
    start: usize,
    fill: &[u8; 4],
    ahead: (f64, f64),
    out: &mut [u8],
) {
    debug_assert!(C == 1 || C == 3 || C == 4);
    debug_assert!(supports(src) && src.data.len() == src.stride * src.height);
    let ctx = Ctx::new(src, fill, ahead);
    let mut walk = Walk::new(row, bounds, start);
    let zero_i = _mm256_setzero_si256();
    let zero = _mm256_setzero_ps();
    let top = _mm256_set1_ps(255.0);
    let x_max = _mm256_set1_epi32(src.width as i32 - 1);
    let y_max = _mm256_set1_epi32(src.height as i32 - 1);
    let masks = &ctx.masks;
    for at in (0..out.len()).step_by(8 * C) {
        // SAFETY: this function has AVX2 and FMA enabled.
        let b = unsafe { walk.next() };
        if let Some((x0, y0)) = b.anchor {
            ctx.prefetch::<C>(x0, y0);
        }
        let (flx, fly) = (_mm256_floor_ps(b.xr), _mm256_floor_ps(b.yr));
        let wx = keys(_mm256_sub_ps(b.xr, flx));
        let wy = keys(_mm256_sub_ps(b.yr, fly));
        let ix = _mm256_add_epi32(_mm256_cvttps_epi32(flx), b.ix0);
        let iy = _mm256_add_epi32(_mm256_cvttps_epi32(fly), b.iy0);
        // Tap k at index floor + k − 1, clamped to the image, as a byte offset.
        let tap = |i: __m256i, k: i32, max: __m256i| {
            let t = _mm256_add_epi32(i, _mm256_set1_epi32(k - 1));
            _mm256_min_epi32(_mm256_max_epi32(t, zero_i), max)
        };
        let cols: [__m256i; 4] =
            core::array::from_fn(|k| times_channels::<C>(tap(ix, k as i32, x_max)));
        let rows: [__m256i; 4] =
            core::array::from_fn(|k| _mm256_mullo_epi32(tap(iy, k as i32, y_max), ctx.stride));
        let mut acc = [zero; 4];
        for (r, wr) in rows.iter().zip(wy) {
            let mut h = [zero; 4];
            for (c, wc) in cols.iter().zip(wx) {
                // SAFETY: the tap (column ≤ w − 1, row ≤ h − 1) is a pixel of the image, so its
                // offset is inside data; `load` keeps the 4-byte read inside too.
                let v = unsafe {
                    if C == 4 {
                        ctx.load_inside(_mm256_add_epi32(*r, *c))
                    } else {
                        ctx.load(_mm256_add_epi32(*r, *c))
                    }
                };
                for (ch, hv) in h.iter_mut().enumerate().take(C) {
                    *hv = _mm256_fmadd_ps(wc, channel(v, masks[ch]), *hv);
                }
            }
            for (a, hv) in acc.iter_mut().zip(h).take(C) {
                *a = _mm256_fmadd_ps(wr, hv, *a);
            }
        }
        for a in acc.iter_mut().take(C) {
            *a = _mm256_min_ps(_mm256_max_ps(*a, zero), top);
        }
        ctx.store::<C>(&acc, b.valid, out, at);
    }
}
