//! Finding things in photos: a page's four corners ([`detect_page`]) and a chessboard's inner
//! corners ([`chessboard`]).
//!
//! # Page detection
//!
//! [`detect_page`] finds a page on dark, light, wooden or woven desks, among clutter and paper
//! scraps, under shadows, light gradients and glare, with a corner occluded or slightly out of
//! view (corners are line intersections):
//! 1. **Working copy.** An area-average downscale by the smallest integer factor that brings the
//!    long side to at most [`DetectOptions::working_size`]; RGB becomes Y, Cb, Cr (BT.601), each
//!    blurred by a Gaussian of [`DetectOptions::blur_sigma`].
//! 2. **Edges.** The Scharr gradient of the planes combined by Di Zenzo's structure tensor (an
//!    edge between colours of equal luma still counts), less the slope of the light across the
//!    photo, and lifted where the photo is quieter than its own level; then non-maximum
//!    suppression and hysteresis (Canny) between [`DetectOptions::low_threshold`] and
//!    [`DetectOptions::high_threshold`], lowered in their ratio on a quiet photo (a white page
//!    on a white desk).
//! 3. **Lines.** A Hough transform in which each edge point votes only near its own normal, its
//!    vote capped (so that lines of print do not outvote a faint side) and weighted down when
//!    other edges lie on both sides of it (print, grain, a weave); lines are ranked by their
//!    longest run of points, up to [`DetectOptions::max_lines`] of them.
//! 4. **Quadrilaterals.** Four lines that meet at corners make a candidate, convex, of
//!    [`DetectOptions::min_area_fraction`] to [`DetectOptions::max_area_fraction`] of the frame,
//!    every side supported by edges; its [`Evidence`] is measured.
//! 5. **Choice.** The candidate of highest confidence, with a preference for larger outlines,
//!    found by branch and bound over the refined candidates; an outline that holds it across a
//!    strip unlike the desk (a card round its coloured band) replaces it.
//! 6. **Refinement** at full resolution ([`DetectOptions::refine`]): along normals across each
//!    side, the strongest change of colour (in linear light when [`DetectOptions::srgb`]) to a
//!    fraction of a pixel; a robust total-least-squares line through those points; the corners
//!    where neighbouring lines meet.
//! 7. **More looks.** Below [`DetectOptions::retry_below`], steps 2–6 run again with
//!    [`RETRY_BLUR`] times the blur, then on a working copy [`RETRY_FINER`] times finer, and the
//!    most confident answer is kept.
//!
//! Corners are in full-resolution pixels of the image as given (CONVENTIONS.md), in the report
//! order TL, TR, BR, BL. When nothing is convincing the result is [`DetectError::NoPageFound`],
//! never the whole frame. The confidence is the product of factors in [0, 1], each
//! nondecreasing in its evidence: `edge · contrast · paper · in_frame · plausibility · refined`
//! ([`Evidence`] defines them); below [`DetectOptions::min_confidence`] nothing is returned.
//! How the thresholds were chosen is told in bench/scan/TUNING.md.

pub mod chessboard;
mod error;
mod geometry;
mod page;

pub use error::DetectError;
pub use geometry::convex_iou;
pub use page::{
    DetectOptions, Evidence, MAX_DOWNSCALE_FACTOR, MIN_WORKING_SIDE, PageDetection, RETRY_BLUR,
    RETRY_FINER, detect_page,
};
