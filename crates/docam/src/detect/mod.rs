//! Page detection: the four corners of a page in a photo, with a confidence — on dark, light,
//! wooden or woven desks, among clutter and paper scraps, under shadows, light gradients and
//! glare, with a corner occluded or slightly out of view (corners are line intersections).
//!
//! The method ([`detect_page`]):
//! 1. **Working copy.** An area-average downscale by the smallest integer factor k that brings
//!    the long side to at most [`DetectOptions::working_size`] pixels (k = 7 for 4000 × 3000).
//!    RGB becomes luma and two chroma planes (BT.601 Y, Cb, Cr), each blurred by a separable
//!    Gaussian of [`DetectOptions::blur_sigma`].
//! 2. **Edges.** The Scharr gradient of the three planes combined by Di Zenzo's structure tensor
//!    (so an edge between colours of equal luma still counts), each plane's derivatives less
//!    their medians over the photo (the slope of a light gradient across the desk, which would
//!    otherwise turn the normals of a faint side by 5–10° — beyond the reach of a point's vote in
//!    step 3 — and in opposite senses on opposite sides), non-maximum suppression across
//!    the edge and hysteresis between a low and a high threshold (Canny): those of
//!    [`DetectOptions::low_threshold`] and [`DetectOptions::high_threshold`], lowered in their
//!    ratio when the image's own gradient level g (the median magnitude: its noise and texture)
//!    is low, so that high = max(0.6, min(high_threshold, 4 g)) — a white page on a white desk
//!    still has edges well above the noise. Where the photo is quieter than g — in a block of
//!    16 × 16 working pixels whose median magnitude g_b is below it — the gradient is first
//!    scaled by g / g_b, at most 3 (interpolated between blocks): thresholds then stand
//!    relative to the local noise, so the side of a receipt across a smooth scrap of white
//!    paper (a step of a couple of grey levels) is an edge there, while a wooden or woven desk
//!    elsewhere in the photo still sets g.
//! 3. **Lines.** A Hough transform in which every edge point votes only within ±4° of its own
//!    normal direction, with its gradient magnitude capped at 4 times the high threshold times
//!    its weight: 1, or ¼ when other edge points lie 2–6 px from it on *both* sides along its
//!    normal. With uncapped votes the dozens of lines of text parallel to a faint side (a white
//!    page on a white desk: a step of a few grey levels, against print's hundred) fill its
//!    orientation's peaks and the side is never a candidate; capped, a point of the side votes
//!    about as much as a point of print, and the side, longer than any line of text on it,
//!    wins. The weight adds that a page's side has the desk on one side and mostly a blank
//!    margin on the other, while the edge of a line of text (at the working resolution a grey
//!    band a few pixels high) has the band's other edge and the next line on both sides, and so
//!    has a line through wood grain or a weave. The strongest peaks of each 10°
//!    sector of orientations (so a desk's grain, which fills its own orientations with peaks,
//!    cannot crowd out the page's other sides) are refitted by total least squares to the
//!    aligned edge points within 1.5 px. Lines are ranked by the votes summed over their
//!    longest *run* of points (gaps of at most 3 px, or 6 px beside an edge across the line at
//!    least 4 times as strong as the line's own points — the dashes of a scrap under a white
//!    page's faint side): a page's side is one long straight edge, while a line through wood
//!    grain or a weave gathers many short pieces. Up to
//!    [`DetectOptions::max_lines`] distinct lines are kept, at most 8 of them within 10° of one
//!    orientation, and up to 8 more that this bound alone turned away although they lie end to
//!    end with those kept (their runs side by side with fewer than 8 of them over half the
//!    shorter one's length): a receipt's short side beyond the ruled lines of a notebook under
//!    it.
//! 4. **Quadrilaterals.** Four lines make a candidate when consecutive ones meet at a corner
//!    (an angle above 17°, at most 10% of the frame outside it — a corner slightly out of view is
//!    still found, corners being line intersections), the corners form a convex quadrilateral
//!    of [`DetectOptions::min_area_fraction`] to [`DetectOptions::max_area_fraction`] of the
//!    frame, and every side has edge support (the cycles of the graph of lines that meet at a
//!    corner are walked, and a path is dropped at its first unsupported side). Each candidate's
//!    [`Evidence`] is measured: edge support along its sides, the part of its outline inside the
//!    frame, the contrast across its sides (per side the median over its samples, so an object
//!    over a corner or a scrap against part of a side does not sink it) and whether each side
//!    is an edge or a line drawn on one surface, whether its interior looks like paper (light
//!    and nearly grey, not a dark phone or a coloured folder: [`Evidence::paper`]), and whether
//!    it can be the image of a rectangle seen by a pinhole camera, and of one no more elongated
//!    than a receipt (asked of [`crate::rectify`], see [`Evidence::plausibility`]).
//! 5. **Choice.** Each of the best 64 candidates by edge support (near-duplicates dropped) has a
//!    bound: edge · contrast · paper · in_frame · plausibility (the confidence before refinement,
//!    see below) × (area fraction)^¼. The answer is the candidate of highest score, its confidence
//!    after refinement (step 6) × (area fraction)^¼, found by branch and bound: candidates are
//!    refined in the order of their bounds until the best score reaches the next bound (refinement
//!    can only lower the confidence; usually one or two are refined, at most 12). Between equally
//!    convincing outlines the page is the larger one (a table or a text block on a page also has
//!    four straight sides); an outline that follows a desk's texture along part of a side loses
//!    contrast and refinement inliers there. The background round the outline plays no part in this
//!    score — among clutter a page borders many things — except for one case: a card's coloured
//!    band, or a card without its band, has one side that borders the rest of the card, not the
//!    desk. An outline that *holds* the answer (contains it and carries two of its sides on its
//!    lines, within 2 working pixels, so near-duplicate lines of one edge count as one), at least
//!    1.15 times its area, with at least two thirds of its score, replaces it when the strip
//!    between the two is unlike the desk: the interquartile mean colour of the strip and of the
//!    desk just outside the answer's shared sides differ by at least 40 grey levels, or by 0.3 of
//!    the contrast of the weakest of those sides when that is less (a white page on a white desk;
//!    `quad::strip_difference`). The rest of a card round its band does; a strip of desk that a
//!    grain line, a weave or a page's shadow bounds, or the desk between a page and a scrap, does
//!    not. And the holder's sides beyond the answer must look like its own edge: the strongest
//!    contrast across them at least 0.7 of its weakest side's that carries none of the answer's
//!    (`quad::extension_likeness`). A card's sides run on past its band with the card against the
//!    desk, as its far side does; a page's sides continued across a strip of desk, a scrap or
//!    another object to that object's edge have the same thing on both sides there. A holder
//!    found, the rule is asked again of it (at most three times): a holder may still be a part
//!    of the page, one side on the start of its lines of text, and be held in turn by the page.
//! 6. **Refinement** at full resolution: along normals across each side, the strongest change
//!    of colour (the length of the colour derivative, of the side's polarity, in linear light
//!    when [`DetectOptions::srgb`]), located to a fraction of a pixel by a parabola through the
//!    logarithms of three samples, in a band about the side (the polarity taken locally from
//!    the ends of each profile when they differ clearly, so a side along a band and along white
//!    paper is followed along both); a robust (Tukey) total-least-squares
//!    line through those points, twice with a narrowing band; the corners where neighbouring
//!    lines meet.
//!
//! 7. **A second look.** When the answer's confidence is below
//!    [`DetectOptions::retry_below`] (0.5), or nothing was found, steps 2–6 run again on the
//!    same working copy with 1.5 times the blur, and the more confident answer is kept. The
//!    coarser scale holds together what the finer one breaks up: a faint outline under JPEG
//!    noise and blur, a side whose edge points the ruled lines of a scrap cut into short runs.
//!    On the development scene sets (mostly clutter and combined conditions) about one photo
//!    in twenty takes it. When the answer is still below that confidence, steps 2–6 run a
//!    third time, at the original blur, on a finer working copy ([`RETRY_FINER`] times
//!    [`DetectOptions::working_size`] on its long side, when the photo has the pixels), and
//!    again the most confident answer is kept: the short side of a small receipt, or a page's
//!    edge between the dashes of a scrap of paper, can hold together only with more pixels.
//!
//! Corners are in full-resolution pixels of the image as given (DESIGN.md: x right, y down,
//! (0, 0) the centre of the top-left pixel), ordered TL, TR, BR, BL as the page appears: the
//! side nearest the top of the photo (its midpoint highest) is the top side, and the corners run
//! clockwise on the screen. When nothing is convincing the result is
//! [`DetectError::NoPageFound`] — never the whole frame.
//!
//! The confidence is the product of factors in [0, 1], each nondecreasing in its evidence (see
//! [`Evidence`] for the definitions):
//! `edge · contrast · paper · in_frame · plausibility · refined`, with
//! `edge = √(s₁ s₂ s₃ s₄)` over the four side supports,
//! `contrast = (t₁ t₂ t₃ t₄)^¼` with `tₖ = min(1, cₖ / c_full) · ℓₖ` for the contrast cₖ of
//! side k in grey levels, c_full = 8 g between 6 and 25 grey levels (contrast relative to the
//! image's noise and texture), and ℓₖ its line factor: 1 for a side of line-ness λₖ ≤ 0.5,
//! falling linearly to 0.1 at λₖ = 0.86 and staying there (a line of print, a table's rule or
//! the edge of a column of text on a page has the page's paper either side and dips to the ink
//! between; its contrast is the ink's, not an edge's), `paper` in [0.5, 1] the interior's
//! likeness to paper ([`Evidence::paper`]),
//! and `refined = (r₁ r₂ r₃ r₄)^¼` over the refinement's inlier fractions (1 without
//! refinement). A clean page on a contrasting desk scores above 0.95; below
//! [`DetectOptions::min_confidence`] nothing is returned.

pub mod chessboard;
mod edges;
mod error;
mod geometry;
mod hough;
mod kernels;
mod paper;
mod plausibility;
mod quad;
mod refine;

use nalgebra::Vector2;

pub use error::DetectError;
pub use geometry::convex_iou;

use crate::camera::Intrinsics;
use crate::image::Image;
use crate::imgproc::gaussian::{blur_in_place, kernel};
use crate::imgproc::luma::ycbcr;
use crate::imgproc::{Planes, View, downscale::downscale};
use edges::edge_points;
use geometry::{Line, report_order};
use hough::find_lines;
use kernels::{gradient, median, trend};
use quad::{
    Candidate, QuadLimits, candidates, contrast, coverage, extension_likeness, strip_difference,
};
use refine::{Polarity, refine};

/// The shorter side of the working copy must have at least this many pixels.
pub const MIN_WORKING_SIDE: u32 = 32;

/// The largest downscale factor (an image up to 4096 × [`DetectOptions::working_size`] pixels
/// on its long side); beyond it the block sums of the downscale could overflow.
pub const MAX_DOWNSCALE_FACTOR: u32 = 4096;

/// A line must be supported by at least this fraction of the working copy's long side in edge
/// points (and at least [`MIN_LINE_VOTES`]).
const MIN_LINE_FRACTION: f32 = 0.06;
const MIN_LINE_VOTES: f32 = 15.0;
/// Edge support along a side: the gradient within 20° of the side's normal (cos 20°).
const SUPPORT_COS: f32 = 0.939_692_6;
/// Candidates kept after the cheap ranking (before contrast and plausibility).
const TOP_CANDIDATES: usize = 64;
/// Contrast of [`Evidence::contrast`] from which an outline counts as fully contrasted (grey
/// levels): [`CONTRAST_PER_LEVEL`] times the image's gradient level, between
/// [`MIN_CONTRAST_FULL`] and this.
const CONTRAST_FULL: f64 = 25.0;
const CONTRAST_PER_LEVEL: f64 = 8.0;
const MIN_CONTRAST_FULL: f64 = 6.0;
/// The hysteresis thresholds are lowered, keeping their ratio, so that the high one is at most
/// this many times the image's gradient level (the median magnitude: under pure noise, a
/// magnitude above 4 times the median has a probability of about 10⁻⁵), and at least
/// [`MIN_HIGH_THRESHOLD`] (grey levels per working pixel).
const HIGH_PER_LEVEL: f32 = 4.0;
const MIN_HIGH_THRESHOLD: f32 = 0.6;
/// The gradient is scaled up by at most this factor where a block of this many working pixels
/// square is quieter than the image ([`kernels::Gradient::lift_quiet_blocks`]).
const MAX_LOCAL_GAIN: f32 = 3.0;
const LOCAL_LEVEL_BLOCK: usize = 16;
/// A point adds at most this many times the high threshold to its line's run
/// ([`hough::FoundLine::run`]), so a faint but long side outranks short strong print.
const RUN_CAP_PER_HIGH: f32 = 4.0;
/// The blur of the second pass ([`DetectOptions::retry_below`]), in multiples of
/// [`DetectOptions::blur_sigma`], and the largest blur allowed.
pub const RETRY_BLUR: f32 = 1.5;
/// The working size of the third look ([`DetectOptions::retry_below`]), in multiples of
/// [`DetectOptions::working_size`].
pub const RETRY_FINER: f64 = 1.5;
const MAX_BLUR_SIGMA: f32 = 8.0;
/// Candidates whose corners are all this close to a better one's are dropped (working pixels).
const SAME_OUTLINE_PX: f64 = 2.0;
/// At most this many candidates are refined at full resolution in the search for the best
/// score (the bound usually stops it after one or two).
const MAX_REFINED: usize = 12;
/// The choice gives way to an outline that holds it (module documentation, step 5) when the
/// holder's score is at least this fraction of the choice's, its area at least [`HOLDER_AREA`]
/// times the choice's, and the strip between them differs from the desk by at least
/// [`MIN_STRIP_DIFFERENCE`] ([`quad::strip_difference`], grey levels) — or by
/// [`STRIP_PER_CONTRAST`] times the contrast of the weakest of the choice's sides that the holder
/// carries, when that is less (a white page on a white desk, whose sides measure 17 grey levels and
/// whose paper differs from the desk by 10, round a part of it cut off by a column of text or a
/// glare spot) — and its sides beyond the choice are at least [`MIN_EXTENSION_LIKENESS`] as
/// contrasted as its own weakest side ([`quad::extension_likeness`]). A card's band is 15–30 % of
/// the card; a thinner strip is the desk or the page's shadow along a side. Over the development
/// scene sets (1434 scenes) the right holders, mostly cards round their band (or body), scored
/// 0.68–1.0 of its score, while a receipt or a page lying on another object mostly outscored the
/// object round it by 1.5 to 2 (seven of the ten it lost to); 0.45 took those, two thirds gives up
/// four right holders at 0.45–0.61 (three receipts, a legal page).
const HOLDER_SCORE: f64 = 2.0 / 3.0;
const HOLDER_AREA: f64 = 1.15;
const MIN_STRIP_DIFFERENCE: f64 = 40.0;
const STRIP_PER_CONTRAST: f64 = 0.3;
const MIN_EXTENSION_LIKENESS: f64 = 0.7;
/// At most this many holders are refined, per round.
const MAX_HOLDERS: usize = 4;
/// The rule is applied to its own answer until no holder is found, at most this many times. On
/// 1440 development scenes (clutter and combined) a second round found the page or card round a
/// first holder that was still a part of it (4 scenes better, 1 worse with both answers wrong;
/// on 684 held-out scenes none better, 1 worse, both wrong); a third round changed none.
const HOLDER_ROUNDS: usize = 3;
/// A corner counts as inside an outline up to this far outside it (working pixels).
const HOLD_TOLERANCE: f64 = 3.0;
/// A side's colour difference below this (grey levels) leaves its polarity unknown.
const MIN_POLARITY_CONTRAST: f32 = 2.0;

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
    /// on images whose gradient level is low (module documentation, step 2). The low one in use
    /// also decides which samples of a side count as supported.
    pub low_threshold: f32,
    /// See [`DetectOptions::low_threshold`].
    pub high_threshold: f32,
    /// The number of strongest lines from which quadrilaterals are formed (default 40, 4 to
    /// 60; the work grows with the number of 4-cycles among them), and up to 8 more that lie
    /// end to end with lines of their orientation (module documentation, step 3).
    pub max_lines: usize,
    /// The smallest and largest page area as a fraction of the frame (defaults 0.15 and 0.95;
    /// 0 ≤ min < max ≤ 1).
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
    /// more pixels (module documentation, step 7).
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
            min_area_fraction: 0.15,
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
    /// left out) with a gradient (scaled up where the photo is quiet, module documentation,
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
    /// Per side, the fraction of the refinement's sample positions whose edge point lies within
    /// 1 pixel of the refined side (1 each without refinement).
    pub refined_inliers: [f64; 4],
}

/// A detected page.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PageDetection {
    /// The corners TL, TR, BR, BL (full-resolution pixels, DESIGN.md convention; they may lie
    /// slightly outside the image when a corner is out of view).
    pub corners: [Vector2<f64>; 4],
    /// The confidence in [0, 1] (see the [module documentation](self)).
    pub confidence: f64,
    /// The evidence the confidence is made of.
    pub evidence: Evidence,
}

/// Finds the page in a photo: the four corners, TL, TR, BR, BL, in full-resolution pixels, and a
/// confidence (method and confidence in the [module documentation](self)). Grey, RGB and RGBA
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

/// A candidate with its contrast and the confidence before plausibility and refinement.
struct Scored {
    candidate: Candidate,
    contrast: quad::Contrast,
    /// edge · contrast · in_frame · paper: the confidence before plausibility and refinement.
    partial: f64,
    /// [`Evidence::paper`].
    paper: f64,
    /// partial · (area fraction)^¼: an upper bound on the choice's score, which is this ×
    /// plausibility × refinement's factor.
    reach: f64,
}

/// A candidate after refinement.
#[derive(Clone)]
struct Verified {
    index: usize,
    plausibility: f64,
    confidence: f64,
    /// The choice's score: confidence · (area fraction)^¼.
    score: f64,
    corners: [Vector2<f64>; 4],
    inliers: [f64; 4],
}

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
    let (w, h) = (view.width, view.height);
    let (pw, ph) = (planes.width, planes.height);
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
    let contrast_full =
        (CONTRAST_PER_LEVEL * f64::from(level)).clamp(MIN_CONTRAST_FULL, CONTRAST_FULL);
    let limits = QuadLimits {
        min_area_fraction: o.min_area_fraction,
        max_area_fraction: o.max_area_fraction,
    };
    let mut cands = candidates(&lines, &coverages, pw, ph, &limits);
    if cands.is_empty() {
        return Err(DetectError::NoPageFound {
            best_confidence: None,
        });
    }
    // The best by edge support alone, without near-duplicates (from near-duplicate lines).
    let cheap = |c: &Candidate| edge_term(&c.support) * c.in_frame * area_weight(c.area_fraction);
    cands.sort_by(|a, b| cheap(b).total_cmp(&cheap(a)));
    let mut kept: Vec<Candidate> = Vec::with_capacity(TOP_CANDIDATES);
    for c in cands {
        if kept.len() == TOP_CANDIDATES {
            break;
        }
        if !kept.iter().any(|k| same_outline(&k.corners, &c.corners)) {
            kept.push(c);
        }
    }
    let to_full =
        |p: &Vector2<f64>| p * factor as f64 + Vector2::repeat((factor as f64 - 1.0) / 2.0);
    let white = paper::White::of(planes);
    let scored: Vec<Scored> = {
        let mut v: Vec<Scored> = kept
            .into_iter()
            .map(|candidate| {
                let contrast = contrast(&candidate, planes);
                let paper = white.paper(&candidate, planes);
                let partial = edge_term(&candidate.support)
                    * candidate.in_frame
                    * contrast.term(contrast_full)
                    * paper;
                Scored {
                    reach: partial * area_weight(candidate.area_fraction),
                    partial,
                    paper,
                    candidate,
                    contrast,
                }
            })
            .collect();
        v.sort_by(|a, b| b.reach.total_cmp(&a.reach));
        v
    };
    let plausibility_of = |s: &Scored| {
        let full = s.candidate.corners.map(|p| to_full(&p));
        plausibility::plausibility(&full, w, h, o.intrinsics.as_ref())
    };
    // Refinement at full resolution; the confidence and the choice's score follow.
    let verify = |index: usize, plaus: f64| -> Option<Verified> {
        let chosen = &scored[index];
        let coarse_full = chosen.candidate.corners.map(|p| to_full(&p));
        let (corners, inliers) = if o.refine {
            let polarities =
                [0, 1, 2, 3].map(|k| polarity(&chosen.contrast.difference[k], planes.planes.len()));
            let r = refine(view, &coarse_full, &polarities, factor, o.srgb);
            (r.corners, r.inliers)
        } else {
            (coarse_full, [1.0; 4])
        };
        let refined_term = inliers.iter().product::<f64>().powf(0.25);
        let confidence = (chosen.partial * plaus * refined_term).clamp(0.0, 1.0);
        confidence.is_finite().then(|| Verified {
            index,
            plausibility: plaus,
            confidence,
            score: confidence * area_weight(chosen.candidate.area_fraction),
            corners,
            inliers,
        })
    };

    // The outline of highest score, confidence × (area fraction)^¼, by branch and bound: the
    // score is at most its bound, reach × plausibility (refinement's factor is at most 1), so
    // candidates are refined in the order of their bounds until the best score found reaches
    // the next bound. Plausibility is asked only of candidates whose reach (≥ bound) could
    // still beat the bounds known.
    let mut plausibilities: Vec<Option<f64>> = vec![None; scored.len()];
    let mut pending: Vec<(usize, f64)> = Vec::new(); // (index, bound), not yet refined
    let mut next = 0;
    let mut refined = 0;
    let mut best: Option<Verified> = None;
    while refined < MAX_REFINED {
        while let Some(s) = scored.get(next)
            && pending.iter().all(|e| e.1 < s.reach)
        {
            let p = plausibility_of(s);
            plausibilities[next] = Some(p);
            pending.push((next, s.reach * p));
            next += 1;
        }
        // The highest bound, the earliest candidate on a tie.
        let Some(at) = (0..pending.len()).reduce(|a, b| {
            if pending[b].1 > pending[a].1
                || pending[b].1 == pending[a].1 && pending[b].0 < pending[a].0
            {
                b
            } else {
                a
            }
        }) else {
            break;
        };
        let (i, bound) = pending.swap_remove(at);
        if bound <= 0.0 || best.as_ref().is_some_and(|v| v.score >= bound) {
            break;
        }
        refined += 1;
        if let Some(v) = verify(i, plausibilities[i].unwrap_or(0.0))
            && best.as_ref().is_none_or(|b| v.score > b.score)
        {
            best = Some(v);
        }
    }
    // A card's colour band, or a card without its band: one side borders the rest of the card,
    // not the desk. An outline that holds it, across a strip unlike the desk, is the card.
    let holder_of = |b: &Verified| -> Option<Verified> {
        let inner = &scored[b.index].candidate;
        // The strip must differ from the desk by MIN_STRIP_DIFFERENCE, or by STRIP_PER_CONTRAST
        // of the weakest of the choice's sides that the holder carries, when that is less.
        let strip_needed = |holder: &Candidate| {
            let weakest = (0..4)
                .filter(|&k| holder.carries_side_of(inner, k))
                .map(|k| scored[b.index].contrast.sides[k])
                .fold(f64::INFINITY, f64::min);
            MIN_STRIP_DIFFERENCE.min(STRIP_PER_CONTRAST * weakest)
        };
        let wanted = HOLDER_SCORE * b.score;
        let mut holder: Option<Verified> = None;
        let mut tried = 0;
        for (i, s) in scored.iter().enumerate() {
            if tried == MAX_HOLDERS || s.reach < wanted {
                break;
            }
            if s.candidate.area_fraction < HOLDER_AREA * inner.area_fraction
                || !holds(&s.candidate, inner)
                || strip_difference(&s.candidate, inner, planes)
                    .is_none_or(|d| d < strip_needed(&s.candidate))
                || extension_likeness(&s.candidate, &s.contrast, inner, planes)
                    .is_some_and(|l| l < MIN_EXTENSION_LIKENESS)
            {
                continue;
            }
            let p = plausibilities[i].unwrap_or_else(|| plausibility_of(s));
            if s.reach * p < wanted {
                continue;
            }
            tried += 1;
            if let Some(v) = verify(i, p)
                && v.score >= wanted
                && v.confidence >= o.min_confidence
                && holder.as_ref().is_none_or(|h| v.score > h.score)
            {
                holder = Some(v);
            }
        }
        holder
    };
    // A holder may itself be held: still a part of the page or card (one side on the start of
    // the lines of text), held in turn by the page.
    for _ in 0..HOLDER_ROUNDS {
        let Some(holder) = best.as_ref().and_then(holder_of) else {
            break;
        };
        best = Some(holder);
    }
    let Some(Verified {
        index,
        plausibility: plaus,
        confidence,
        corners,
        inliers,
        ..
    }) = best
    else {
        return Err(DetectError::NoPageFound {
            best_confidence: Some(0.0),
        });
    };
    if confidence < o.min_confidence {
        return Err(DetectError::NoPageFound {
            best_confidence: Some(confidence),
        });
    }
    let chosen = &scored[index];
    let cand = &chosen.candidate;
    let (corners, shift) = report_order(corners);
    let side = |a: [f64; 4]| [0, 1, 2, 3].map(|k| a[(k + shift) % 4]);
    Ok(PageDetection {
        corners,
        confidence,
        evidence: Evidence {
            edge_support: side(cand.support),
            in_frame: cand.in_frame,
            contrast: side(chosen.contrast.sides),
            lineness: side(chosen.contrast.lineness),
            plausibility: plaus,
            paper: chosen.paper,
            area_fraction: cand.area_fraction,
            refined_inliers: side(inliers),
        },
    })
}

/// The edge map of the working copy and the candidate lines through it (module
/// documentation, steps 2 and 3).
struct EdgeMap {
    /// The multi-channel gradient of the blurred working copy.
    grad: kernels::Gradient,
    /// The image's gradient level (the median magnitude; grey levels per working pixel).
    level: f32,
    /// The low hysteresis threshold in use (grey levels per working pixel).
    low: f32,
    /// The candidate lines, strongest first (working pixels).
    lines: Vec<Line>,
}

/// Steps 2 and 3 of the method on the working copy `planes`.
fn edge_map(planes: &Planes, o: &DetectOptions) -> EdgeMap {
    let (pw, ph) = (planes.width, planes.height);

    // Edge channels: Y, Cb, Cr (BT.601) for colour, the grey plane otherwise; blurred.
    let kernel = kernel(o.blur_sigma);
    let mut scratch = Vec::new();
    let mut channels = edge_channels(&planes.planes);
    for c in &mut channels {
        blur_in_place(c, &mut scratch, pw, ph, &kernel);
    }
    drop(scratch);
    let refs: Vec<&[f32]> = channels.iter().map(Vec::as_slice).collect();
    // The slope of the light across the photo, taken out of every channel's derivatives.
    let trends: Vec<[f32; 2]> = refs.iter().map(|c| trend(c, pw, ph)).collect();
    let mut grad = gradient(&refs, pw, ph, &trends);

    // Thresholds relative to the image's own gradient level where that is lower than the
    // options' (a white page on a white desk), never higher; and relative to the local level
    // where that is lower still (a side across a smooth scrap of white paper).
    let level = gradient_level(&grad.mag, pw, ph);
    grad.lift_quiet_blocks(level, LOCAL_LEVEL_BLOCK, MAX_LOCAL_GAIN);
    let high = (HIGH_PER_LEVEL * level)
        .max(MIN_HIGH_THRESHOLD)
        .min(o.high_threshold);
    let low = o.low_threshold * high / o.high_threshold;
    let points = edge_points(&grad, low, high);
    let min_votes = (MIN_LINE_FRACTION * pw.max(ph) as f32).max(MIN_LINE_VOTES);
    let min_strength = min_votes * low;
    let lines: Vec<Line> = find_lines(
        &points,
        pw,
        ph,
        min_votes,
        min_strength,
        o.max_lines,
        RUN_CAP_PER_HIGH * high,
    )
    .iter()
    .map(|f| f.line)
    .collect();
    EdgeMap {
        grad,
        level,
        low,
        lines,
    }
}

/// The planes the edges are computed on: Y, Cb, Cr (BT.601) of RGB planes, or the grey plane.
fn edge_channels(planes: &[Vec<f32>]) -> Vec<Vec<f32>> {
    match planes {
        [r, g, b] => {
            let n = r.len();
            let (mut y, mut cb, mut cr) = (vec![0f32; n], vec![0f32; n], vec![0f32; n]);
            for i in 0..n {
                [y[i], cb[i], cr[i]] = ycbcr([r[i], g[i], b[i]]);
            }
            vec![y, cb, cr]
        }
        other => other.to_vec(),
    }
}

/// √(s₁ s₂ s₃ s₄): the squared geometric mean of the side supports.
fn edge_term(support: &[f64; 4]) -> f64 {
    support.iter().product::<f64>().max(0.0).sqrt()
}

/// The median gradient magnitude of the working copy's interior, over every other row and
/// column (grey levels per working pixel): the level of its noise and texture.
fn gradient_level(mag: &[f32], width: usize, height: usize) -> f32 {
    let mut sample: Vec<f32> = (1..height.saturating_sub(1))
        .step_by(2)
        .flat_map(|y| {
            let row = mag.get(y * width + 1..(y + 1) * width - 1).unwrap_or(&[]);
            row.iter().step_by(2).copied()
        })
        .collect();
    median(&mut sample)
}

/// Whether two outlines (working pixels) have every corner within [`SAME_OUTLINE_PX`] of one of
/// the other's.
fn same_outline(a: &[Vector2<f64>; 4], b: &[Vector2<f64>; 4]) -> bool {
    a.iter().all(|p| {
        b.iter()
            .any(|q| (p - q).norm_squared() <= SAME_OUTLINE_PX * SAME_OUTLINE_PX)
    })
}

/// Whether `outer` is a different outline from `inner` that holds it (every corner of `inner`
/// inside `outer`, within [`HOLD_TOLERANCE`]) and carries at least two of its sides on its
/// lines.
fn holds(outer: &Candidate, inner: &Candidate) -> bool {
    if same_outline(&outer.corners, &inner.corners) || outer.area_fraction <= inner.area_fraction {
        return false;
    }
    let shared = (0..4).filter(|&k| outer.carries_side_of(inner, k)).count();
    // Clockwise on the screen, the interior is where the side's cross product is positive.
    let inside = |p: &Vector2<f64>| {
        (0..4).all(|k| {
            let (a, b) = (outer.corners[k], outer.corners[(k + 1) % 4]);
            let d = b - a;
            d.perp(&(p - a)) >= -HOLD_TOLERANCE * d.norm()
        })
    };
    shared >= 2 && inner.corners.iter().all(inside)
}

/// The choice's preference for larger outlines: (area fraction)^¼.
fn area_weight(area_fraction: f64) -> f64 {
    area_fraction.max(0.0).powf(0.25)
}

/// The polarity for refining a side whose inside − outside colour difference is `d`: d / |d|,
/// or unknown when |d| is tiny.
fn polarity(d: &[f32; 3], nplanes: usize) -> Polarity {
    let d = if nplanes == 1 { [d[0], 0.0, 0.0] } else { *d };
    let norm = d.iter().map(|v| v * v).sum::<f32>().sqrt();
    if norm >= MIN_POLARITY_CONTRAST {
        Polarity {
            direction: d.map(|v| v / norm),
            known: true,
        }
    } else {
        Polarity {
            direction: [0.0; 3],
            known: false,
        }
    }
}
