//! Warps through a lens: image undistortion, and a homography followed by the lens distortion
//! (the scanner's page warp with a calibrated camera).
//!
//! Both are inverse maps, per output pixel: the **ideal** pixel (the distortion-free camera's,
//! CONVENTIONS.md's pixel convention) → K⁻¹ → normalized point x → distortion x_d = D(x)
//! ([`Distortion::distort`]) → K x_d, the **observed** pixel of the photo, which is sampled with
//! the interpolation kernels of [`super::warp`] (bilinear fixed point or Keys bicubic, the same
//! inside test and fill). For [`undistort`] the ideal pixel is K'⁻¹ of the output pixel for a
//! chosen K' ([`NewCamera`]); for [`warp_through_lens`] it is P_H of the output pixel for a
//! homography H (output → ideal image), e.g. the page homography G of Sec. 5.3 (Eq. 85) estimated
//! on undistorted corners, composed with the output → page map.
//!
//! **Where the lens model folds back.** The radial polynomial r ↦ r (1 + k1 r² + k2 r⁴ + k3 r⁶)
//! is increasing only up to its first stationary point; beyond it, points far outside the field
//! of view would be mapped back into the photo and show ghost copies of the image's border. Ideal
//! points with r² beyond that limit (radial terms only) take the fill value.
//!
//! **Antialiasing** as in [`super::warp`]: when [`WarpOptions::antialias`] is on, each tile of
//! [`TILE`] × [`BAND_ROWS`] output pixels whose local scale (central differences of the full map
//! at the tile's corners, source pixels per output pixel) exceeds [`ANTIALIAS_THRESHOLD`] is
//! supersampled with ⌈scale⌉ samples per axis (at most [`MAX_SUPERSAMPLING`]).
//!
//! **Speed.** Bands of [`BAND_ROWS`] rows run in parallel (rayon, [`WarpOptions::threads`]); the
//! map is evaluated per pixel in f64 (a few dozen flops) and sampled by the portable kernels
//! ([`WarpOptions::simd`] is not used: the source points of a row are not affine in the column).

use nalgebra::Matrix3;

use super::geometry::{Bounds, Map};
use super::scalar::{Source, bicubic_at, bilinear_at, fill_pixels};
use super::{
    ANTIALIAS_THRESHOLD, BAND_ROWS, Interpolation, MAX_SUPERSAMPLING, TILE, WarpError, WarpOptions,
};
use crate::camera::{Distortion, Intrinsics, LensCamera};
use crate::image::Image;

/// Points per side of the image border used to find the undistorted field for
/// [`NewCamera::Alpha`].
const BORDER_SAMPLES: usize = 64;

/// The camera matrix K' of the undistorted image made by [`undistort`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum NewCamera {
    /// K' = K: an output pixel is where the distortion-free camera with the same K sees the
    /// point (OpenCV's `undistort` with its default new matrix). Under barrel distortion
    /// (k1 < 0) the photo's periphery falls outside the output; under pincushion distortion the
    /// output's corners see beyond the photo and take the fill value.
    #[default]
    Same,
    /// K' scaled and shifted to fit the undistorted field into the output, as OpenCV's
    /// `getOptimalNewCameraMatrix`: α = 0 keeps only output pixels that see the photo (no fill),
    /// α = 1 keeps every pixel of the photo (fill at the border); in between, linear in f and c.
    /// K' has zero skew; f_x and f_y are chosen separately.
    Alpha(f64),
    /// This K' (pixels of the output).
    Given(Intrinsics),
}

/// The settings of [`undistort`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct UndistortOptions {
    /// K' of the output. Default: [`NewCamera::Same`].
    pub camera: NewCamera,
    /// The output's width and height (pixels). Default (`None`): the input's.
    pub size: Option<(u32, u32)>,
    /// Interpolation, fill, antialiasing and threads (`simd` is not used).
    pub warp: WarpOptions,
}

/// The distortion model and K of the photo, checked, with the radial fold-back limit.
#[derive(Debug, Clone, Copy)]
struct Lens {
    k: Intrinsics,
    d: Distortion,
    /// The largest r² of a normalized point mapped (see the module docs).
    max_r2: f64,
}

impl Lens {
    fn new(camera: &LensCamera) -> Result<Self, WarpError> {
        let k = camera.intrinsics;
        let all = [k.fx, k.fy, k.skew, k.cx, k.cy];
        if !all
            .iter()
            .chain(camera.distortion.to_array().iter())
            .all(|v| v.is_finite())
        {
            return Err(WarpError::InvalidLens("a parameter is not finite"));
        }
        if k.fx == 0.0 || k.fy == 0.0 {
            return Err(WarpError::InvalidLens("K is singular (f_x or f_y is zero)"));
        }
        Ok(Self {
            k,
            d: camera.distortion,
            max_r2: monotonic_r2(&camera.distortion),
        })
    }

    /// The observed pixel of the normalized point (x, y), or `None` beyond the fold-back limit.
    #[inline(always)]
    fn observe(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let r2 = x * x + y * y;
        if r2 > self.max_r2 || r2.is_nan() {
            return None;
        }
        let d = &self.d;
        let radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
        let xd = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
        let yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
        let k = &self.k;
        Some((k.fx * xd + k.skew * yd + k.cx, k.fy * yd + k.cy))
    }
}

/// K⁻¹ with the divisions done once: x = a u + b v + c, y = d v + e.
#[derive(Debug, Clone, Copy)]
struct InverseK {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    e: f64,
}

impl InverseK {
    fn new(k: &Intrinsics) -> Self {
        let (d, e) = (1.0 / k.fy, -k.cy / k.fy);
        let a = 1.0 / k.fx;
        Self {
            a,
            b: -k.skew * d * a,
            c: (-k.cx - k.skew * e) * a,
            d,
            e,
        }
    }

    #[inline(always)]
    fn apply(&self, u: f64, v: f64) -> (f64, f64) {
        (self.a * u + self.b * v + self.c, self.d * v + self.e)
    }
}

/// The first r² > 0 where d/dr [r (1 + k1 r² + k2 r⁴ + k3 r⁶)] = 1 + 3 k1 r² + 5 k2 r⁴ + 7 k3 r⁶
/// reaches zero (∞ if it stays positive up to r = 1000, far beyond any lens's field).
fn monotonic_r2(d: &Distortion) -> f64 {
    let slope = |s: f64| 1.0 + s * (3.0 * d.k1 + s * (5.0 * d.k2 + s * 7.0 * d.k3));
    let (mut lo, mut s) = (0.0, 1e-6);
    while s <= 1e6 {
        if slope(s) <= 0.0 {
            let mut hi = s;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if slope(mid) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return lo;
        }
        lo = s;
        s *= 1.02;
    }
    f64::INFINITY
}

/// An output pixel → observed source pixel map.
trait SourceMap: Sync {
    /// The source point of output point (u, v), or `None` where nothing is seen.
    fn source(&self, u: f64, v: f64) -> Option<(f64, f64)>;
}

/// [`undistort`]'s map: K'⁻¹, then the lens.
struct UndistortMap {
    new_k: InverseK,
    lens: Lens,
}

impl SourceMap for UndistortMap {
    #[inline(always)]
    fn source(&self, u: f64, v: f64) -> Option<(f64, f64)> {
        let (x, y) = self.new_k.apply(u, v);
        self.lens.observe(x, y)
    }
}

/// [`warp_through_lens`]'s map: P_H to the ideal image, K⁻¹, then the lens.
struct HomographyLensMap {
    map: Map,
    k_inv: InverseK,
    lens: Lens,
}

impl SourceMap for HomographyLensMap {
    #[inline(always)]
    fn source(&self, u: f64, v: f64) -> Option<(f64, f64)> {
        let (iu, iv) = self.map.point(u, v)?;
        let (x, y) = self.k_inv.apply(iu, iv);
        self.lens.observe(x, y)
    }
}

/// K' for an undistorted image of `width × height` pixels made from a photo taken with `camera`
/// (see [`NewCamera`]). For [`NewCamera::Alpha`], the photo's border (out to the outer edge of
/// its border pixels, 64 points a side) is undistorted; the inner rectangle is the
/// largest axis-aligned one inside it, the outer the smallest containing it, and the output's
/// pixel edges −½ and width − ½ are put on them (α = 0, α = 1).
///
/// ```
/// use docam::camera::{Distortion, Intrinsics, LensCamera};
/// use docam::warp::{NewCamera, undistorted_intrinsics};
/// let camera = LensCamera {
///     intrinsics: Intrinsics { fx: 500.0, fy: 500.0, skew: 0.0, cx: 319.5, cy: 239.5 },
///     distortion: Distortion::radial(-0.3, 0.1),
///     width: 640,
///     height: 480,
/// };
/// let same = undistorted_intrinsics(&camera, &NewCamera::Same, 640, 480)?;
/// assert_eq!(same, camera.intrinsics);
/// // Barrel distortion: keeping every photo pixel (α = 1) needs a shorter focal length than
/// // filling the output (α = 0).
/// let all = undistorted_intrinsics(&camera, &NewCamera::Alpha(1.0), 640, 480)?;
/// let filled = undistorted_intrinsics(&camera, &NewCamera::Alpha(0.0), 640, 480)?;
/// assert!(all.fx < filled.fx);
/// # Ok::<(), docam::warp::WarpError>(())
/// ```
///
/// # Errors
/// [`WarpError::InvalidLens`] for a camera with non-finite values or a singular K;
/// [`WarpError::InvalidAlpha`] for α outside [0, 1]; [`WarpError::NoUndistortedField`] when the
/// border cannot be undistorted (the distortion cannot be inverted there); [`WarpError::InvalidLens`]
/// also for a given K' that is singular or not finite.
pub fn undistorted_intrinsics(
    camera: &LensCamera,
    choice: &NewCamera,
    width: u32,
    height: u32,
) -> Result<Intrinsics, WarpError> {
    Lens::new(camera)?;
    match *choice {
        NewCamera::Same => Ok(camera.intrinsics),
        NewCamera::Given(k) => {
            let all = [k.fx, k.fy, k.skew, k.cx, k.cy];
            if all.iter().all(|v| v.is_finite()) && k.fx != 0.0 && k.fy != 0.0 {
                Ok(k)
            } else {
                Err(WarpError::InvalidLens(
                    "the given K' is singular or not finite",
                ))
            }
        }
        NewCamera::Alpha(alpha) => {
            if !(0.0..=1.0).contains(&alpha) {
                return Err(WarpError::InvalidAlpha(alpha));
            }
            fit_alpha(camera, alpha, width, height)
        }
    }
}

/// The [`NewCamera::Alpha`] K' (see [`undistorted_intrinsics`]).
fn fit_alpha(
    camera: &LensCamera,
    alpha: f64,
    width: u32,
    height: u32,
) -> Result<Intrinsics, WarpError> {
    let (w, h) = (f64::from(camera.width), f64::from(camera.height));
    let n = BORDER_SAMPLES;
    let at = |t: usize, length: f64| -0.5 + length * t as f64 / (n - 1) as f64;
    let undistort = |u: f64, v: f64| {
        camera
            .pixel_to_normalized(&nalgebra::Vector2::new(u, v))
            .ok_or(WarpError::NoUndistortedField)
    };
    let (mut outer_x, mut outer_y) = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    let (mut inner_x, mut inner_y) = (
        (f64::NEG_INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::INFINITY),
    );
    for t in 0..n {
        let (u, v) = (at(t, w), at(t, h));
        let left = undistort(-0.5, v)?;
        let right = undistort(w - 0.5, v)?;
        let top = undistort(u, -0.5)?;
        let bottom = undistort(u, h - 0.5)?;
        inner_x = (inner_x.0.max(left.x), inner_x.1.min(right.x));
        inner_y = (inner_y.0.max(top.y), inner_y.1.min(bottom.y));
        for p in [left, right, top, bottom] {
            outer_x = (outer_x.0.min(p.x), outer_x.1.max(p.x));
            outer_y = (outer_y.0.min(p.y), outer_y.1.max(p.y));
        }
    }
    if !(inner_x.0 < inner_x.1 && inner_y.0 < inner_y.1) {
        return Err(WarpError::NoUndistortedField);
    }
    // Output edge −½ on lo and width − ½ on hi: f = size / (hi − lo), c = −½ − f lo.
    let fit = |(lo, hi): (f64, f64), size: u32| {
        let f = f64::from(size) / (hi - lo);
        (f, -0.5 - f * lo)
    };
    let blend = |inner: (f64, f64), outer: (f64, f64)| {
        (
            inner.0 + alpha * (outer.0 - inner.0),
            inner.1 + alpha * (outer.1 - inner.1),
        )
    };
    let (fx, cx) = blend(fit(inner_x, width), fit(outer_x, width));
    let (fy, cy) = blend(fit(inner_y, height), fit(outer_y, height));
    let k = Intrinsics {
        fx,
        fy,
        skew: 0.0,
        cx,
        cy,
    };
    if [fx, fy, cx, cy].iter().all(|v| v.is_finite()) {
        Ok(k)
    } else {
        Err(WarpError::NoUndistortedField)
    }
}

/// The undistorted image of `image`, a photo taken with `camera`: output pixel μ' shows what the
/// distortion-free camera with K' (`options.camera`, see [`undistorted_intrinsics`]) sees at μ'.
/// The output has the input's size unless `options.size` says otherwise. The photo must have the
/// size `camera` was calibrated for (scale K first for a resized photo).
///
/// ```
/// use docam::camera::{Distortion, Intrinsics, LensCamera};
/// use docam::image::{Image, PixelFormat};
/// use docam::warp::{UndistortOptions, undistort};
/// let camera = LensCamera {
///     intrinsics: Intrinsics { fx: 80.0, fy: 80.0, skew: 0.0, cx: 31.5, cy: 23.5 },
///     distortion: Distortion::radial(-0.2, 0.0),
///     width: 64,
///     height: 48,
/// };
/// let photo = Image::from_fn(64, 48, PixelFormat::Gray, |x, y, p| p[0] = (x + y) as u8)?;
/// let flat = undistort(&photo, &camera, &UndistortOptions::default())?;
/// assert_eq!((flat.width(), flat.height()), (64, 48));
/// // The principal point does not move.
/// assert_eq!(flat.pixel(31, 23), photo.pixel(31, 23));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`WarpError::CameraSize`] when the photo is not `camera.width × camera.height`; as
/// [`undistorted_intrinsics`]; [`WarpError::OutputSize`], [`WarpError::Threads`].
pub fn undistort(
    image: &Image,
    camera: &LensCamera,
    options: &UndistortOptions,
) -> Result<Image, WarpError> {
    if (image.width(), image.height()) != (camera.width, camera.height) {
        return Err(WarpError::CameraSize {
            camera_width: camera.width,
            camera_height: camera.height,
            width: image.width(),
            height: image.height(),
        });
    }
    let (width, height) = options.size.unwrap_or((image.width(), image.height()));
    let new_k = undistorted_intrinsics(camera, &options.camera, width, height)?;
    let map = UndistortMap {
        new_k: InverseK::new(&new_k),
        lens: Lens::new(camera)?,
    };
    let mut dst = Image::new(width, height, image.format())?;
    render(image, &map, &mut dst, &options.warp)?;
    Ok(dst)
}

/// Warps `src`, a photo taken through `lens`, into a `width × height` image: output pixel (u, v)
/// takes the photo's value at the observed pixel of the ideal pixel P_H\[(u, v)\], with
/// `out_to_ideal` = H mapping output pixels to the **undistorted** photo's pixels (same K). With
/// zero distortion this is the map of [`super::warp`] (results within a grey level: positions are
/// computed per pixel here, stepped along the row there). The photo's size need not be the
/// lens's: `lens` must already be in the photo's pixels.
///
/// ```
/// use docam::camera::{Distortion, Intrinsics, LensCamera};
/// use docam::image::{Image, PixelFormat};
/// use docam::warp::{WarpOptions, warp, warp_through_lens};
/// use nalgebra::Matrix3;
/// let photo = Image::from_fn(40, 30, PixelFormat::Gray, |x, y, p| p[0] = (3 * x + 2 * y) as u8)?;
/// let pinhole = LensCamera {
///     intrinsics: Intrinsics { fx: 50.0, fy: 50.0, skew: 0.0, cx: 19.5, cy: 14.5 },
///     distortion: Distortion::default(),
///     width: 40,
///     height: 30,
/// };
/// let shift = Matrix3::new(1.0, 0.0, 5.0, 0.0, 1.0, 3.0, 0.0, 0.0, 1.0);
/// let options = WarpOptions::default();
/// let through = warp_through_lens(&photo, &shift, &pinhole, 20, 20, &options)?;
/// assert_eq!(through, warp(&photo, &shift, 20, 20, &options)?);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`WarpError::NonFiniteHomography`], [`WarpError::SingularHomography`],
/// [`WarpError::InvalidLens`], [`WarpError::OutputSize`], [`WarpError::Threads`].
pub fn warp_through_lens(
    src: &Image,
    out_to_ideal: &Matrix3<f64>,
    lens: &LensCamera,
    width: u32,
    height: u32,
    options: &WarpOptions,
) -> Result<Image, WarpError> {
    let map = HomographyLensMap {
        map: Map::new(out_to_ideal, width, height)?,
        k_inv: InverseK::new(&lens.intrinsics),
        lens: Lens::new(lens)?,
    };
    let mut dst = Image::new(width, height, src.format())?;
    render(src, &map, &mut dst, options)?;
    Ok(dst)
}

fn render<M: SourceMap>(
    src: &Image,
    map: &M,
    dst: &mut Image,
    options: &WarpOptions,
) -> Result<(), WarpError> {
    let source = Source {
        data: src.data(),
        width: src.width() as usize,
        height: src.height() as usize,
        stride: src.stride(),
    };
    let bicubic = options.interpolation == Interpolation::Bicubic;
    match (src.channels(), bicubic) {
        (1, false) => run::<M, 1, false>(source, map, dst, options),
        (1, true) => run::<M, 1, true>(source, map, dst, options),
        (3, false) => run::<M, 3, false>(source, map, dst, options),
        (3, true) => run::<M, 3, true>(source, map, dst, options),
        (_, false) => run::<M, 4, false>(source, map, dst, options),
        (_, true) => run::<M, 4, true>(source, map, dst, options),
    }
}

/// Renders every band of `dst`, in parallel as `options.threads` says: C channels, bicubic or
/// bilinear.
fn run<M: SourceMap, const C: usize, const BICUBIC: bool>(
    source: Source<'_>,
    map: &M,
    dst: &mut Image,
    options: &WarpOptions,
) -> Result<(), WarpError> {
    let width = dst.width() as usize;
    let stride = dst.stride();
    let band_bytes = BAND_ROWS * stride;
    let bounds = Bounds::of_source(source.width, source.height);
    let band = |(b, chunk): (usize, &mut [u8])| {
        let renderer = Renderer {
            source,
            map,
            bounds,
            options,
            width,
        };
        renderer.band::<C, BICUBIC>(b * BAND_ROWS, chunk, stride);
    };
    super::for_each_band(dst.data_mut(), band_bytes, options.threads, band)
}

/// What one band needs.
struct Renderer<'a, M> {
    source: Source<'a>,
    map: &'a M,
    bounds: Bounds,
    options: &'a WarpOptions,
    width: usize,
}

impl<M: SourceMap> Renderer<'_, M> {
    /// Rows [v0, v0 + chunk.len() / stride) of the output.
    fn band<const C: usize, const BICUBIC: bool>(
        &self,
        v0: usize,
        chunk: &mut [u8],
        stride: usize,
    ) {
        let rows = chunk.len() / stride;
        let mut points: Vec<(f64, f64)> = Vec::with_capacity(TILE);
        for u0 in (0..self.width).step_by(TILE) {
            let u1 = (u0 + TILE).min(self.width);
            let (ku, kv) = if self.options.antialias {
                self.supersampling(u0, u1, v0, v0 + rows)
            } else {
                (1, 1)
            };
            for (dv, row) in chunk.chunks_exact_mut(stride).enumerate() {
                let v = (v0 + dv) as f64;
                let out = &mut row[u0 * C..u1 * C];
                if ku == 1 && kv == 1 {
                    points.clear();
                    points.extend(
                        (u0..u1)
                            .map(|u| self.map.source(u as f64, v).unwrap_or((f64::NAN, f64::NAN))),
                    );
                    for (&(x, y), px) in points.iter().zip(out.chunks_exact_mut(C)) {
                        self.sample::<C, BICUBIC>(x, y, px);
                    }
                } else {
                    for (i, px) in out.chunks_exact_mut(C).enumerate() {
                        self.supersampled::<C, BICUBIC>((u0 + i) as f64, v, ku, kv, px);
                    }
                }
            }
        }
    }

    /// The value at source point (x, y), or the fill outside the source (NaN included).
    #[inline(always)]
    fn sample<const C: usize, const BICUBIC: bool>(&self, x: f64, y: f64, px: &mut [u8]) {
        if !self.bounds.contains(x, y) {
            fill_pixels::<C>(px, &self.options.fill);
        } else if BICUBIC {
            bicubic_at::<C>(&self.source, x, y, px);
        } else {
            bilinear_at::<C>(&self.source, x, y, px);
        }
    }

    /// The mean of ku × kv samples on a regular grid inside output pixel (u, v).
    fn supersampled<const C: usize, const BICUBIC: bool>(
        &self,
        u: f64,
        v: f64,
        ku: u32,
        kv: u32,
        px: &mut [u8],
    ) {
        let mut sums = [0u32; C];
        let mut one = [0u8; C];
        for j in 0..kv {
            let sv = v + (f64::from(j) + 0.5) / f64::from(kv) - 0.5;
            for i in 0..ku {
                let su = u + (f64::from(i) + 0.5) / f64::from(ku) - 0.5;
                let (x, y) = self.map.source(su, sv).unwrap_or((f64::NAN, f64::NAN));
                self.sample::<C, BICUBIC>(x, y, &mut one);
                for (s, &p) in sums.iter_mut().zip(&one) {
                    *s += u32::from(p);
                }
            }
        }
        let count = ku * kv;
        for (o, s) in px.iter_mut().zip(sums) {
            *o = ((s + count / 2) / count) as u8;
        }
    }

    /// k_u × k_v for the tile [u0, u1) × [v0, v1) from the largest local scale at its corners.
    fn supersampling(&self, u0: usize, u1: usize, v0: usize, v1: usize) -> (u32, u32) {
        let (mut su, mut sv) = (0.0_f64, 0.0_f64);
        for (u, v) in [(u0, v0), (u1 - 1, v0), (u0, v1 - 1), (u1 - 1, v1 - 1)] {
            let (u, v) = (u as f64, v as f64);
            let step = |a: Option<(f64, f64)>, b: Option<(f64, f64)>| match (a, b) {
                (Some(a), Some(b)) => (b.0 - a.0).hypot(b.1 - a.1),
                _ => 0.0,
            };
            su = su.max(step(
                self.map.source(u - 0.5, v),
                self.map.source(u + 0.5, v),
            ));
            sv = sv.max(step(
                self.map.source(u, v - 0.5),
                self.map.source(u, v + 0.5),
            ));
        }
        if su.max(sv) <= ANTIALIAS_THRESHOLD {
            return (1, 1);
        }
        let k = |s: f64| s.ceil().clamp(1.0, f64::from(MAX_SUPERSAMPLING)) as u32;
        (k(su), k(sv))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fold_back_limit_is_where_the_radial_map_stops_increasing() {
        // r (1 + k1 r²) with k1 < 0 is increasing up to r² = −1 / (3 k1).
        let d = Distortion::radial(-0.25, 0.0);
        assert!((monotonic_r2(&d) - 4.0 / 3.0).abs() < 1e-9);
        assert_eq!(monotonic_r2(&Distortion::radial(0.1, 0.01)), f64::INFINITY);
        assert_eq!(monotonic_r2(&Distortion::default()), f64::INFINITY);
    }

    #[test]
    fn the_lens_map_is_the_lens_cameras_distort_pixel() {
        let camera = LensCamera {
            intrinsics: Intrinsics {
                fx: 700.0,
                fy: 690.0,
                skew: 0.4,
                cx: 330.0,
                cy: 250.0,
            },
            distortion: Distortion {
                k1: -0.21,
                k2: 0.05,
                p1: 1e-3,
                p2: -7e-4,
                k3: 0.01,
            },
            width: 640,
            height: 480,
        };
        let lens = Lens::new(&camera).unwrap();
        for &(u, v) in &[(0.0, 0.0), (639.0, 479.0), (100.5, 400.25), (330.0, 250.0)] {
            let (x, y) = InverseK::new(&camera.intrinsics).apply(u, v);
            let (a, b) = lens.observe(x, y).unwrap();
            let expected = camera.distort_pixel(&nalgebra::Vector2::new(u, v)).unwrap();
            assert!((a - expected.x).abs() < 1e-9 && (b - expected.y).abs() < 1e-9);
        }
    }
}
