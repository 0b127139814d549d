//! The page detector ([`detect_page`], method in the docs of [`crate::detect`]): the working
//! copy and the looks at it ([`detect`]), each of which finds the lines ([`lines`]), the
//! quadrilaterals they make ([`quad`]) and the choice among them ([`choice`]), refined at full
//! resolution ([`refine`]).

mod choice;
mod edges;
mod gradient;
mod hough;
mod lines;
mod plausibility;
mod quad;
mod refine;
mod whiteness;

use nalgebra::Vector2;

use crate::camera::Intrinsics;
use crate::detect::DetectError;
use crate::image::Image;
use crate::imgproc::{Planes, View, downscale::downscale};
use choice::{HOLDER_ROUNDS, Ranking};
use lines::{EdgeMap, edge_map};
use quad::{QuadLimits, candidates, coverage};

/// The shorter side of the working copy must have at least this many pixels.
pub const MIN_WORKING_SIDE: u32 = 32;

/// The largest downscale factor (an image up to this many times [`DetectOptions::working_size`]
/// pixels on its long side); beyond it the block sums of the downscale could overflow.
pub const MAX_DOWNSCALE_FACTOR: u32 = 4096;

/// Edge support along a side: the gradient within 20° of the side's normal (this is cos 20°).
const SUPPORT_COS: f32 = 0.939_692_6;
/// Contrast of [`Evidence::contrast`] from which an outline counts as fully contrasted (grey
/// levels): [`CONTRAST_PER_LEVEL`] times the image's gradient level, between
/// [`MIN_CONTRAST_FULL`] and this.
const CONTRAST_FULL: f64 = 25.0;
/// See [`CONTRAST_FULL`].
const CONTRAST_PER_LEVEL: f64 = 8.0;
/// See [`CONTRAST_FULL`].
const MIN_CONTRAST_FULL: f64 = 6.0;
/// The blur of the second look ([`DetectOptions::retry_below`]), in multiples of
/// [`DetectOptions::blur_sigma`].
pub const RETRY_BLUR: f32 = 1.5;
/// The working size of the third look ([`DetectOptions::retry_below`]), in multiples of
/// [`DetectOptions::working_size`].
pub const RETRY_FINER: f64 = 1.5;
/// The largest [`DetectOptions::blur_sigma`], and the most blur a retry takes.
const MAX_BLUR_SIGMA: f32 = 8.0;

/// Parameters of [`detect_page`]. [`Default`] gives the values documented per field.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectOptions {
    /// Upper bound on the long side of the working copy (pixels; default 640, at least 64).
    /// The downscale factor is the smallest integer that meets it.
    pub working_size: u32,
    /// Standard deviation of the Gaussian blur of the working copy (working pixels; default
    /// 1.0, in (0, 8]).
    pub blur_sigma: f32,
    /// Hysteresis thresholds on the gradient magnitude of the working copy (grey levels per
    /// working pixel; defaults 2 and 5; 0 < low ≤ high): upper bounds, lowered in their ratio
    /// on images whose gradient level is low ([method](crate::detect), step 2). The low one in use
    /// also decides which samples of a side count as supported.
    pub low_threshold: f32,
    /// See [`DetectOptions::low_threshold`].
    pub high_threshold: f32,
    /// The number of strongest lines from which quadrilaterals are formed (default 40, 4 to
    /// 60; the work grows with the number of 4-cycles among them), and up to 8 more that lie
    /// end to end with lines of their orientation ([method](crate::detect), step 3).
    pub max_lines: usize,
    /// The smallest and largest page area as a fraction of the frame (defaults 0.05 and 0.95;
    /// 0 ≤ min < max ≤ 1). Pages in real video frames fill as little as 9 % of them
    /// (data/real-docs).
    pub min_area_fraction: f64,
    /// See [`DetectOptions::min_area_fraction`].
    pub max_area_fraction: f64,
    /// Below this confidence the result is [`DetectError::NoPageFound`] (default 0.15, in
    /// [0, 1]).
    pub min_confidence: f64,
    /// When the answer's confidence is below this, or no page is found, the detection is run
    /// once more on the same working copy with [`RETRY_BLUR`] times the blur, and the more
    /// confident answer is kept (default 0.5, in [0, 1]; 0 never retries). A soft or noisy
    /// outline — a light desk under blur and JPEG noise, a side whose edge points the ruled
    /// lines of a scrap cut into pieces — can hold together only at the coarser scale. When
    /// the answer is still below it, a third look runs on a finer working copy
    /// ([`RETRY_FINER`]), if the photo is large enough to give one, for faint sides that need
    /// more pixels ([method](crate::detect), step 7).
    pub retry_below: f64,
    /// The camera's intrinsics in pixels of this image, when known: the plausibility check then
    /// uses this K instead of a range of focal lengths (default `None`).
    pub intrinsics: Option<Intrinsics>,
    /// Whether to refine the corners at full resolution (default `true`); without it they are
    /// the working copy's line intersections, scaled up.
    pub refine: bool,
    /// Whether the pixel values are sRGB-encoded, as in JPEG and PNG photos (default `true`):
    /// the refinement then locates edges in linear light, where a lens's blur is symmetric about
    /// them. Set it to `false` for linear data.
    pub srgb: bool,
}

impl Default for DetectOptions {
    fn default() -> Self {
        Self {
            working_size: 640,
            blur_sigma: 1.0,
            low_threshold: 2.0,
            high_threshold: 5.0,
            max_lines: 40,
            min_area_fraction: 0.05,
            max_area_fraction: 0.95,
            min_confidence: 0.15,
            retry_below: 0.5,
            intrinsics: None,
            refine: true,
            srgb: true,
        }
    }
}

impl DetectOptions {
    /// The first option outside its range, as an error.
    fn validate(&self) -> Result<(), DetectError> {
        let bad = |name, value: f64| Err(DetectError::InvalidOption { name, value });
        if self.working_size < 64 {
            return bad("working_size", f64::from(self.working_size));
        }
        if !(self.blur_sigma > 0.0 && self.blur_sigma <= MAX_BLUR_SIGMA) {
            return bad("blur_sigma", f64::from(self.blur_sigma));
        }
        if !(self.low_threshold > 0.0 && self.low_threshold.is_finite()) {
            return bad("low_threshold", f64::from(self.low_threshold));
        }
        if !(self.high_threshold >= self.low_threshold && self.high_threshold.is_finite()) {
            return bad("high_threshold", f64::from(self.high_threshold));
        }
        if !(4..=60).contains(&self.max_lines) {
            return bad("max_lines", self.max_lines as f64);
        }
        if !(self.min_area_fraction >= 0.0 && self.min_area_fraction < 1.0) {
            return bad("min_area_fraction", self.min_area_fraction);
        }
        if !(self.max_area_fraction > self.min_area_fraction && self.max_area_fraction <= 1.0) {
            return bad("max_area_fraction", self.max_area_fraction);
        }
        if !(0.0..=1.0).contains(&self.min_confidence) {
            return bad("min_confidence", self.min_confidence);
        }
        if !(0.0..=1.0).contains(&self.retry_below) {
            return bad("retry_below", self.retry_below);
        }
        Ok(())
    }
}

/// What a detection rests on. Side k runs from corner k to corner k + 1 of
/// [`PageDetection::corners`] (0: TL–TR, 1: TR–BR, 2: BR–BL, 3: BL–TL).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evidence {
    /// Per side, the fraction of its samples inside the frame (one per working pixel, its ends
    /// left out) with a gradient (scaled up where the photo is quiet, [method](crate::detect),
    /// step 2) of at least the low threshold in use (at most [`DetectOptions::low_threshold`])
    /// within 20° of the side's normal, within one working pixel of the side.
    pub edge_support: [f64; 4],
    /// The fraction of the outline's length inside the frame (1 when all corners are in view).
    pub in_frame: f64,
    /// Per side, the contrast across it (grey levels, 0–255 per channel): the median over 16
    /// points of the distance (Euclidean over R, G, B, or grey) between the colours 3 working
    /// pixels inside and outside the side.
    pub contrast: [f64; 4],
    /// Per side, how much it looks like a line drawn on one surface (a line of print, a rule)
    /// rather than an edge between two, in [0, 1]: the median over the same 16 points of
    /// d / (d + c), for c the distance between the colours inside and outside and d the largest
    /// distance, over the points within 2 working pixels across the side, from the colour
    /// there to the nearer of the two (about 1/3 across a step edge, near 1 across a line).
    pub lineness: [f64; 4],
    /// Whether the coarse quadrilateral can be a rectangle seen by a pinhole camera, in [0, 1]:
    /// 1 when some focal length in [0.3, 3] × the long side (principal point at the centre,
    /// square pixels), or the given [`DetectOptions::intrinsics`], makes the page's two axes
    /// perpendicular within |cos| ≤ 0.1 by Sec. 6 ([`crate::rectify::estimate_pose`]), falling
    /// linearly to 0 at |cos| = 0.35, times a factor for the rectangle's elongation under that
    /// camera: 1 up to 4.5 (long side over short; receipts reach about 4), falling linearly to
    /// 0.4 at 5.4 and staying there (a card's coloured band is 5–8) — the best product over the
    /// focal lengths.
    pub plausibility: f64,
    /// How much the interior looks like paper, in [0.5, 1]: 1 when its median colour (over a
    /// 14 × 14 grid, on the working copy) has a luma of at least half the photo's white (its
    /// 99th percentile of luma) and a chroma √(Cb² + Cr²) of at most 15 grey levels, each
    /// falling linearly to 0.5 — at a quarter of the white, at a chroma of 40 — and the smaller
    /// of the two taken. A dark phone, a coloured folder or a card's band is not the page.
    pub paper: f64,
    /// The quadrilateral's area over the frame's.
    pub area_fraction: f64,
    /// Per side, the fraction of the refinement's first (wide) pass's sample positions whose edge
    /// point lies within 2 pixels of the parabola fitted robustly through them: the side's edge is
    /// continuous along it, straight or gently bent (1 each without refinement).
    pub refined_inliers: [f64; 4],
}

/// A detected page.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PageDetection {
    /// The corners TL, TR, BR, BL (full-resolution pixels, CONVENTIONS.md; they may lie
    /// slightly outside the image when a corner is out of view).
    pub corners: [Vector2<f64>; 4],
    /// The confidence in [0, 1] (see the [method](crate::detect)).
    pub confidence: f64,
    /// The evidence the confidence is made of.
    pub evidence: Evidence,
}

/// Finds the page in a photo: the four corners, TL, TR, BR, BL, in full-resolution pixels, and a
/// confidence (method and confidence in the docs of [`crate::detect`]). Grey, RGB and RGBA
/// images are accepted (alpha is ignored).
///
/// ```
/// use docam::detect::{DetectOptions, detect_page};
/// use docam::image::{Image, PixelFormat};
/// // A light page with corners (100, 80), (520, 100), (500, 400), (120, 380) on a dark desk.
/// let corners = [(100.0, 80.0), (520.0, 100.0), (500.0, 400.0), (120.0, 380.0)];
/// let inside = |x: f64, y: f64| {
///     (0..4).all(|k| {
///         let (a, b) = (corners[k], corners[(k + 1) % 4]);
///         (b.0 - a.0) * (y - a.1) - (b.1 - a.1) * (x - a.0) >= 0.0
///     })
/// };
/// let photo = Image::from_fn(640, 480, PixelFormat::Gray, |x, y, p| {
///     p[0] = if inside(f64::from(x), f64::from(y)) { 210 } else { 60 };
/// })?;
/// let page = detect_page(&photo, &DetectOptions::default())?;
/// for (found, want) in page.corners.iter().zip(corners) {
///     assert!((found.x - want.0).abs() < 1.0 && (found.y - want.1).abs() < 1.0);
/// }
/// assert!(page.confidence > 0.8);
///
/// let blank = Image::filled(640, 480, PixelFormat::Gray, &[128])?;
/// assert!(detect_page(&blank, &DetectOptions::default()).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`DetectError::NoPageFound`] when no candidate is convincing, [`DetectError::ImageTooSmall`]
/// / [`DetectError::ImageTooLarge`] for images outside the working range,
/// [`DetectError::InvalidOption`] for an option outside its range.
pub fn detect_page(image: &Image, options: &DetectOptions) -> Result<PageDetection, DetectError> {
    options.validate()?;
    let view = View::of(image);
    if !view.is_consistent() {
        // An `Image` always is; this guards the kernels' slicing all the same.
        return Err(DetectError::ImageTooSmall {
            width: image.width(),
            height: image.height(),
        });
    }
    detect(&view, options)
}

/// The working copy (step 1) and up to three looks at it ([`detect_on`], step 7).
fn detect(view: &View<'_>, o: &DetectOptions) -> Result<PageDetection, DetectError> {
    let (w, h) = (view.width, view.height);
    let factor = w.max(h).div_ceil(o.working_size as usize).max(1);
    let too_small = DetectError::ImageTooSmall {
        width: w as u32,
        height: h as u32,
    };
    if factor > MAX_DOWNSCALE_FACTOR as usize {
        return Err(DetectError::ImageTooLarge {
            width: w as u32,
            height: h as u32,
        });
    }
    if (w / factor).min(h / factor) < MIN_WORKING_SIDE as usize {
        return Err(too_small);
    }
    let planes = downscale(view, factor);
    let first = detect_on(view, &planes, factor, o);
    let weak = match &first {
        Ok(found) => found.confidence < o.retry_below,
        Err(DetectError::NoPageFound { .. }) => o.retry_below > 0.0,
        Err(_) => false,
    };
    if !weak {
        return first;
    }
    let coarser = DetectOptions {
        blur_sigma: (o.blur_sigma * RETRY_BLUR).min(MAX_BLUR_SIGMA),
        ..o.clone()
    };
    let second = detect_on(view, &planes, factor, &coarser);
    let confidence = |r: &Result<PageDetection, DetectError>| match r {
        Ok(found) => found.confidence,
        Err(_) => 0.0,
    };
    let mut best = first;
    if confidence(&second) > confidence(&best) {
        best = second;
    }
    if confidence(&best) < o.retry_below {
        let finer_size = (f64::from(o.working_size) * RETRY_FINER) as usize;
        let finer = w.max(h).div_ceil(finer_size).max(1);
        if finer < factor {
            let third = detect_on(view, &downscale(view, finer), finer, o);
            if confidence(&third) > confidence(&best) {
                best = third;
            }
        }
    }
    best
}

/// Steps 2 to 6 of the method on the working copy `planes` of `view`, downscaled by `factor`.
fn detect_on(
    view: &View<'_>,
    planes: &Planes,
    factor: usize,
    o: &DetectOptions,
) -> Result<PageDetection, DetectError> {
    let EdgeMap {
        grad,
        level,
        low,
        lines,
    } = edge_map(planes, o);
    let coverages: Vec<_> = lines
        .iter()
        .map(|l| coverage(l, &grad, low, SUPPORT_COS))
        .collect();
    let limits = QuadLimits {
        min_area_fraction: o.min_area_fraction,
        max_area_fraction: o.max_area_fraction,
    };
    let cands = candidates(&lines, &coverages, planes.width, planes.height, &limits);
    if cands.is_empty() {
        return Err(DetectError::NoPageFound {
            best_confidence: None,
        });
    }
    let contrast_full =
        (CONTRAST_PER_LEVEL * f64::from(level)).clamp(MIN_CONTRAST_FULL, CONTRAST_FULL);
    let mut ranking = Ranking::new(view, planes, factor, o, cands, contrast_full);
    let mut best = ranking.best();
    for _ in 0..HOLDER_ROUNDS {
        let Some(holder) = best.as_ref().and_then(|b| ranking.holder_of(b)) else {
            break;
        };
        best = Some(holder);
    }
    ranking.detection(best)
}
