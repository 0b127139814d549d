//! Perspective warping of an [`Image`] by inverse mapping through a homography, and through a
//! lens with distortion ([`undistort`], [`warp_through_lens`]; see their module notes there).
//!
//! # The map
//! [`warp`] takes the 3 × 3 matrix H that maps **output** pixel coordinates to **source** pixel
//! coordinates (`cv2.warpPerspective` calls this `WARP_INVERSE_MAP`): output pixel (u, v) takes
//! the source value at (x, y) = (h₁·p / h₃·p, h₂·p / h₃·p) with p = (u, v, 1) and h_i the rows of
//! H — the projection P_H of the paper (Eq. 32). For a page rectified with the plane homography G
//! of Sec. 5.3 (page → image, Eq. 85) that matrix is G composed with the map from output pixels
//! to page units. [`warp_forward`] takes the source → output map instead and inverts it.
//!
//! Pixel coordinates are those of CONVENTIONS.md in both images: x right, y down, (0, 0) at the centre
//! of the top-left pixel, units of pixels. Any nonzero multiple of H is the same map; H is scaled
//! so that h₃·p > 0 at the centre of the output, and output pixels with h₃·p ≤ 0 (on or beyond the
//! vanishing line — in a photograph, points behind the camera) get the fill value.
//!
//! # Sampling
//! * A source point is **inside** when −½ ≤ x ≤ width − ½ and −½ ≤ y ≤ height − ½: on the
//!   source's pixels, out to the outer edge of its border pixels. Inside points are interpolated
//!   with taps beyond the image clamped to the edge pixel (so in the outer half-pixel border a
//!   sample equals the edge pixel under bilinear interpolation). Outside points give
//!   [`WarpOptions::fill`] (per channel).
//! * [`Interpolation::Bilinear`] (default): the four neighbours, positions rounded to 1/2048 px
//!   (fixed point) or kept in f32 (AVX2 path); within one grey level of the exact value.
//!   [`Interpolation::Bicubic`]: Keys' cubic convolution with a = −½ on 4 × 4 neighbours, in f32,
//!   rounded and saturated to 0…255.
//! * Channels are interpolated independently; RGBA is taken as straight (not premultiplied) alpha.
//! * A source point at integer coordinates is read exactly, so a warp by an integer translation
//!   (or any map taking pixel centres to pixel centres: flips, 90° turns) is lossless.
//!
//! # Antialiasing
//! Where the page is shrunk, one output pixel covers several source pixels and plain
//! interpolation aliases. The local scale is the Jacobian of the map: s_u = ‖∂(x, y)/∂u‖ and
//! s_v = ‖∂(x, y)/∂v‖ (source pixels per output pixel), evaluated at the corner pixels of each
//! tile of [`TILE`] × [`BAND_ROWS`] output pixels and maximised. When [`WarpOptions::antialias`]
//! is on and max(s_u, s_v) > [`ANTIALIAS_THRESHOLD`] (1.5 px), the tile is **supersampled**: each
//! output pixel is the mean of k_u × k_v interpolated samples on a regular grid inside its square,
//! k = ⌈s⌉ per axis (at most [`MAX_SUPERSAMPLING`]), so the samples are at most one source pixel
//! apart — a box prefilter of the output pixel's footprint. Supersampling was chosen over a
//! pyramid because it follows the perspective's anisotropic, varying footprint per tile and needs
//! no extra copies of the source; its cost grows with k_u · k_v, i.e. with the shrink factor.
//! Samples outside the source count as the fill value, so page edges are blended with it.
//!
//! # Speed
//! Per output row, the columns that can land inside the source are found by solving the row's
//! five linear inequalities (w > 0 and the inside test multiplied by w), and the columns outside
//! are filled at once. Inside that span, the homogeneous point is stepped by the column increment
//! (no matrix product per pixel), and the kernels run eight pixels at a time in AVX2 + FMA
//! (when the CPU has it; [`WarpOptions::simd`]) or, portably, one pixel at a time (bilinear in
//! 11-bit fixed point, bicubic in f32), with tap indices clamped into the image instead of
//! bounds-checked. Bands of [`BAND_ROWS`] rows run in parallel
//! on [`WarpOptions::threads`] threads (rayon).
//!
//! ```
//! use docam::image::{Image, PixelFormat};
//! use docam::warp::{WarpOptions, warp};
//! use nalgebra::Matrix3;
//! let src = Image::from_fn(8, 8, PixelFormat::Gray, |x, y, p| p[0] = (10 * x + y) as u8)?;
//! // Output pixel (u, v) reads source pixel (u + 2, v + 1): a lossless shift.
//! let h = Matrix3::new(1.0, 0.0, 2.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0);
//! let out = warp(&src, &h, 4, 4, &WarpOptions::default())?;
//! assert_eq!(out.pixel(3, 2), src.pixel(5, 3));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#[cfg(target_arch = "x86_64")]
mod avx2;
mod error;
mod geometry;
mod lens;
mod scalar;

pub use error::WarpError;
pub use lens::{NewCamera, UndistortOptions, undistort, undistorted_intrinsics, warp_through_lens};

use nalgebra::Matrix3;
use rayon::prelude::*;

use crate::image::Image;
use geometry::{Bounds, Map, span};
use scalar::{Source, fill_pixels};

/// Output rows per parallel work item (a band), and the height of an antialiasing tile.
pub const BAND_ROWS: usize = 16;

/// Width of an antialiasing tile (output pixels): the local scale is judged per tile.
pub const TILE: usize = 64;

/// The most output columns a band renders row after row before moving right: a band is worked
/// through in blocks of [`BAND_ROWS`] × `RUN` pixels, whose source footprint stays in cache.
const RUN: usize = 256;

/// How many output rows ahead the AVX2 kernels prefetch the source: each run of 16 pixels
/// asks for the source lines its first pixel will need this many rows further down, found from the
/// row's step in the source (the map's derivative along v), so that the lines a slanted row walks
/// into arrive before they are needed.
#[cfg(target_arch = "x86_64")]
const PREFETCH_ROWS: f64 = 3.0;

/// The local scale (source pixels per output pixel, on either axis) above which a tile is
/// supersampled when [`WarpOptions::antialias`] is on.
pub const ANTIALIAS_THRESHOLD: f64 = 1.5;

/// The largest number of samples per axis of an output pixel when supersampling: shrinks by more
/// than this factor are filtered over at most this many samples (and may alias slightly).
pub const MAX_SUPERSAMPLING: u32 = 16;

/// How a source value is read between pixel centres.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Bilinear: the 2 × 2 neighbours weighted by distance.
    #[default]
    Bilinear,
    /// Bicubic: Keys' cubic convolution (a = −½) on the 4 × 4 neighbours.
    Bicubic,
}

/// The settings of a warp.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WarpOptions {
    /// The interpolation. Default: bilinear.
    pub interpolation: Interpolation,
    /// The value of output pixels whose source point is outside the source, per channel; the
    /// first `channels` entries are used. Default: 0 (black, and transparent for RGBA).
    pub fill: [u8; 4],
    /// Supersample where the map shrinks by more than [`ANTIALIAS_THRESHOLD`]. Default: on.
    pub antialias: bool,
    /// Worker threads: 0 = all cores (rayon's global pool), 1 = the calling thread only (no
    /// rayon), n = a pool of n threads, made on first use and kept. Default: 0.
    pub threads: usize,
    /// Use the CPU's vector instructions when it has them (AVX2 + FMA on x86-64, detected at run
    /// time). Off forces the portable kernels. Default: on.
    pub simd: bool,
}

impl Default for WarpOptions {
    fn default() -> Self {
        Self {
            interpolation: Interpolation::Bilinear,
            fill: [0; 4],
            antialias: true,
            threads: 0,
            simd: true,
        }
    }
}

/// Warps `src` into a new `width × height` image of the same format: output pixel (u, v) takes the
/// source value at P_H\[(u, v)\], with `out_to_src` = H mapping output pixels to source pixels
/// (see the [module docs](self) for the conventions).
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam::warp::{WarpOptions, warp};
/// use nalgebra::Matrix3;
/// let src = Image::from_fn(2, 1, PixelFormat::Gray, |x, _, p| p[0] = [10, 30][x as usize])?;
/// // Halfway between the two pixel centres: their mean.
/// let h = Matrix3::new(1.0, 0.0, 0.5, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
/// assert_eq!(warp(&src, &h, 1, 1, &WarpOptions::default())?.data(), &[20]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`WarpError::NonFiniteHomography`], [`WarpError::SingularHomography`],
/// [`WarpError::OutputSize`] for a zero or unaddressable size, [`WarpError::Threads`].
pub fn warp(
    src: &Image,
    out_to_src: &Matrix3<f64>,
    width: u32,
    height: u32,
    options: &WarpOptions,
) -> Result<Image, WarpError> {
    let mut dst = Image::new(width, height, src.format())?;
    warp_into(src, out_to_src, &mut dst, options)?;
    Ok(dst)
}

/// As [`warp`], with the map given the other way: `src_to_out` maps source pixels to output
/// pixels (e.g. a page's corners in the photo to the corners of the flat page), and is inverted.
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam::warp::{WarpOptions, warp, warp_forward};
/// use nalgebra::Matrix3;
/// let src = Image::from_fn(9, 9, PixelFormat::Gray, |x, y, p| p[0] = (x * y) as u8)?;
/// let to_out = Matrix3::new(1.0, 0.0, -3.0, 0.0, 1.0, -2.0, 0.0, 0.0, 1.0);
/// let opts = WarpOptions::default();
/// let a = warp_forward(&src, &to_out, 4, 4, &opts)?;
/// assert_eq!(a, warp(&src, &to_out.try_inverse().unwrap(), 4, 4, &opts)?);
/// assert_eq!(a.pixel(0, 0), src.pixel(3, 2));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// As [`warp`]; [`WarpError::SingularHomography`] also when `src_to_out` cannot be inverted.
pub fn warp_forward(
    src: &Image,
    src_to_out: &Matrix3<f64>,
    width: u32,
    height: u32,
    options: &WarpOptions,
) -> Result<Image, WarpError> {
    if !src_to_out.iter().all(|v| v.is_finite()) {
        return Err(WarpError::NonFiniteHomography);
    }
    let inverse = src_to_out
        .try_inverse()
        .ok_or(WarpError::SingularHomography)?;
    warp(src, &inverse, width, height, options)
}

/// As [`warp`], writing into `dst` (its size is the output size) instead of a new image, so that
/// a caller warping many pages of one size can reuse the buffer.
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam::warp::{WarpOptions, warp_into};
/// use nalgebra::Matrix3;
/// let src = Image::filled(10, 10, PixelFormat::Rgb, &[200, 100, 50])?;
/// let mut dst = Image::new(4, 4, PixelFormat::Rgb)?;
/// // Output (u, v) reads source (u + 8, v): columns 2 and 3 land past the source's edge.
/// let h = Matrix3::new(1.0, 0.0, 8.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
/// let options = WarpOptions { fill: [1, 2, 3, 0], ..WarpOptions::default() };
/// warp_into(&src, &h, &mut dst, &options)?;
/// assert_eq!(dst.pixel(1, 0), Some(&[200u8, 100, 50][..]));
/// assert_eq!(dst.pixel(2, 0), Some(&[1u8, 2, 3][..]));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`WarpError::FormatMismatch`] when `dst` has another pixel format than `src`; otherwise as
/// [`warp`].
pub fn warp_into(
    src: &Image,
    out_to_src: &Matrix3<f64>,
    dst: &mut Image,
    options: &WarpOptions,
) -> Result<(), WarpError> {
    if dst.format() != src.format() {
        return Err(WarpError::FormatMismatch {
            source_format: src.format(),
            output: dst.format(),
        });
    }
    let map = Map::new(out_to_src, dst.width(), dst.height())?;
    let source = Source {
        data: src.data(),
        width: src.width() as usize,
        height: src.height() as usize,
        stride: src.stride(),
    };
    let job = Job {
        source,
        map,
        bounds: Bounds::of_source(source.width, source.height),
        options: *options,
        simd: options.simd && simd_supported(&source),
        width: dst.width() as usize,
    };
    match src.channels() {
        1 => job.run::<1>(dst),
        3 => job.run::<3>(dst),
        _ => job.run::<4>(dst),
    }
}

#[cfg(target_arch = "x86_64")]
fn simd_supported(src: &Source) -> bool {
    avx2::available() && avx2::supports(src)
}

#[cfg(not(target_arch = "x86_64"))]
fn simd_supported(_: &Source) -> bool {
    false
}

/// One warp call: everything the bands share.
struct Job<'a> {
    source: Source<'a>,
    map: Map,
    bounds: Bounds,
    options: WarpOptions,
    /// Whether the AVX2 kernels serve this call (only read on x86-64).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    simd: bool,
    /// Output width (pixels).
    width: usize,
}

/// A run of output columns [u0, u1) of a band rendered with k_u × k_v samples per pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Segment {
    u0: usize,
    u1: usize,
    ku: u32,
    kv: u32,
}

impl Job<'_> {
    fn run<const C: usize>(&self, dst: &mut Image) -> Result<(), WarpError> {
        let stride = dst.stride();
        let band_bytes = BAND_ROWS * stride;
        let band = |(b, chunk): (usize, &mut [u8])| self.band::<C>(b * BAND_ROWS, chunk, stride);
        for_each_band(dst.data_mut(), band_bytes, self.options.threads, band)
    }

    /// The rows [v0, v0 + chunk.len() / stride) of the output.
    fn band<const C: usize>(&self, v0: usize, chunk: &mut [u8], stride: usize) {
        let rows = chunk.len() / stride;
        let segments = self.segments(v0, rows);
        let mut scratch = Scratch::default();
        for seg in &segments {
            for (dv, row_out) in chunk.chunks_exact_mut(stride).enumerate() {
                let v = (v0 + dv) as f64;
                let out = &mut row_out[seg.u0 * C..seg.u1 * C];
                if seg.ku == 1 && seg.kv == 1 {
                    self.render_row::<C>(&self.map, v, seg.u0 as f64, out);
                } else {
                    self.supersample_row::<C>(seg, v, out, &mut scratch);
                }
            }
        }
    }

    /// The band's columns cut into runs of equal supersampling, one decision per tile.
    fn segments(&self, v0: usize, rows: usize) -> Vec<Segment> {
        let mut segments: Vec<Segment> = Vec::new();
        for u0 in (0..self.width).step_by(TILE) {
            let u1 = (u0 + TILE).min(self.width);
            let (ku, kv) = if self.options.antialias {
                self.supersampling(u0, u1, v0, v0 + rows)
            } else {
                (1, 1)
            };
            match segments.last_mut() {
                Some(last) if last.ku == ku && last.kv == kv && u1 - last.u0 <= RUN => last.u1 = u1,
                _ => segments.push(Segment { u0, u1, ku, kv }),
            }
        }
        segments
    }

    /// k_u × k_v for the tile [u0, u1) × [v0, v1): from the largest local scale at its corner
    /// pixels; 1 × 1 unless it exceeds [`ANTIALIAS_THRESHOLD`].
    fn supersampling(&self, u0: usize, u1: usize, v0: usize, v1: usize) -> (u32, u32) {
        let (ul, ur) = (u0 as f64, (u1 - 1) as f64);
        let (vt, vb) = (v0 as f64, (v1 - 1) as f64);
        let (mut su, mut sv) = (0.0_f64, 0.0_f64);
        for (u, v) in [(ul, vt), (ur, vt), (ul, vb), (ur, vb)] {
            if let Some((a, b)) = self.map.local_scale(u, v) {
                su = su.max(a);
                sv = sv.max(b);
            }
        }
        if su.max(sv) <= ANTIALIAS_THRESHOLD {
            return (1, 1);
        }
        let k = |s: f64| (s.ceil().clamp(1.0, f64::from(MAX_SUPERSAMPLING))) as u32;
        (k(su), k(sv))
    }

    /// Output row `v` of `map`, columns u0, u0 + 1, … (as many as `out` holds), one sample each.
    fn render_row<const C: usize>(&self, map: &Map, v: f64, u0: f64, out: &mut [u8]) {
        let n = out.len() / C;
        let row = map.row(v, u0);
        let (start, end) = span(&row, &self.bounds, n);
        let fill = &self.options.fill;
        let (before, rest) = out.split_at_mut(start * C);
        let (inside, after) = rest.split_at_mut((end - start) * C);
        fill_pixels::<C>(before, fill);
        fill_pixels::<C>(after, fill);
        if inside.is_empty() {
            return;
        }
        let src = &self.source;
        let bounds = &self.bounds;
        #[cfg(target_arch = "x86_64")]
        if self.simd {
            let s = u0 + start as f64;
            let ahead = match (map.point(s, v), map.point(s, v + PREFETCH_ROWS)) {
                (Some(a), Some(b)) => (b.0 - a.0, b.1 - a.1),
                _ => (0.0, 0.0),
            };
            // SAFETY: `simd` is set only when the CPU has AVX2 and FMA and the source passes
            // `avx2::supports`; C is the source's channel count (1, 3 or 4); `inside` is the
            // span of `span`, whose columns all have w > 0.
            unsafe {
                match self.options.interpolation {
                    Interpolation::Bilinear => {
                        avx2::bilinear_row::<C>(src, &row, bounds, start, fill, ahead, inside);
                    }
                    Interpolation::Bicubic => {
                        avx2::bicubic_row::<C>(src, &row, bounds, start, fill, ahead, inside);
                    }
                }
            }
            return;
        }
        match self.options.interpolation {
            Interpolation::Bilinear => {
                scalar::bilinear_row::<C>(src, &row, bounds, start, fill, inside);
            }
            Interpolation::Bicubic => {
                scalar::bicubic_row::<C>(src, &row, bounds, start, fill, inside);
            }
        }
    }

    /// Output row `v`, columns [seg.u0, seg.u1), each pixel the mean of seg.ku × seg.kv samples.
    fn supersample_row<const C: usize>(
        &self,
        seg: &Segment,
        v: f64,
        out: &mut [u8],
        scratch: &mut Scratch,
    ) {
        let n = seg.u1 - seg.u0;
        let ku = seg.ku as usize;
        let fine = self.map.fine_grid(seg.u0 as f64, v, seg.ku, seg.kv);
        scratch.samples.resize(n * ku * C, 0);
        scratch.sums.clear();
        scratch.sums.resize(n * C, 0);
        for j in 0..seg.kv {
            self.render_row::<C>(&fine, f64::from(j), 0.0, &mut scratch.samples);
            for (sum, block) in scratch
                .sums
                .chunks_exact_mut(C)
                .zip(scratch.samples.chunks_exact(ku * C))
            {
                for px in block.chunks_exact(C) {
                    for (s, &p) in sum.iter_mut().zip(px) {
                        *s += u32::from(p);
                    }
                }
            }
        }
        let count = seg.ku * seg.kv;
        for (o, &s) in out.iter_mut().zip(&scratch.sums) {
            *o = ((s + count / 2) / count) as u8;
        }
    }
}

/// Per-band buffers of the supersampling path, reused across its rows.
#[derive(Default)]
struct Scratch {
    /// One fine row of samples.
    samples: Vec<u8>,
    /// Per output pixel and channel, the sum of its samples so far.
    sums: Vec<u32>,
}

/// Runs `band` on every (index, chunk) of `data` cut into chunks of `band_bytes`: in order on
/// this thread when `threads` is 1, else on the workers of [`crate::threads::install`].
pub(crate) fn for_each_band(
    data: &mut [u8],
    band_bytes: usize,
    threads: usize,
    band: impl Fn((usize, &mut [u8])) + Sync + Send,
) -> Result<(), WarpError> {
    match threads {
        1 => data.chunks_mut(band_bytes).enumerate().for_each(band),
        threads => crate::threads::install(threads, || {
            data.par_chunks_mut(band_bytes).enumerate().for_each(band);
        })
        .map_err(|source| WarpError::Threads { threads, source })?,
    }
    Ok(())
}
