//! The error type of page detection.

/// Why no page was returned.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum DetectError {
    /// Nothing in the photo is convincing as a page: no candidate quadrilateral passed the
    /// geometric tests, or the best one's confidence is below
    /// [`DetectOptions::min_confidence`](super::DetectOptions::min_confidence). The detector never
    /// falls back to the whole frame.
    #[error("no page found{}", best_confidence.map_or(String::new(), |c| format!(" (best candidate's confidence {c:.2})")))]
    NoPageFound {
        /// The confidence of the best candidate that was rejected, if there was one.
        best_confidence: Option<f64>,
    },
    /// The image is too small to hold a detectable page: after downscaling, its shorter side
    /// has fewer than [`MIN_WORKING_SIDE`](super::MIN_WORKING_SIDE) pixels.
    #[error("an image of {width}×{height} pixels is too small for page detection")]
    ImageTooSmall {
        /// The width (pixels).
        width: u32,
        /// The height (pixels).
        height: u32,
    },
    /// The image is so large that the downscale factor it needs exceeds
    /// [`MAX_DOWNSCALE_FACTOR`](super::MAX_DOWNSCALE_FACTOR) (raise
    /// [`DetectOptions::working_size`](super::DetectOptions::working_size)).
    #[error("an image of {width}×{height} pixels needs a downscale factor above the supported maximum")]
    ImageTooLarge {
        /// The width (pixels).
        width: u32,
        /// The height (pixels).
        height: u32,
    },
    /// An option is outside its valid range (see [`DetectOptions`](super::DetectOptions)).
    #[error("option `{name}` has the invalid value {value}")]
    InvalidOption {
        /// The option's field name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
}
