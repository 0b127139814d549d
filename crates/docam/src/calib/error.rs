//! The error type of camera calibration.

use crate::estimate::EstimateError;

/// Why a calibration (or one of its steps, or reading its input) failed. Views and points are
/// numbered from 0, in the order given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CalibError {
    /// Fewer views than the closed form of App. B needs: three in general, two with zero skew.
    #[error("at least {needed} views are needed ({reason}), got {got}")]
    TooFewViews {
        /// The minimum number of views.
        needed: usize,
        /// The number given.
        got: usize,
        /// Why that many (e.g. "with skew").
        reason: &'static str,
    },
    /// A view with fewer points than a homography needs (four).
    #[error("view {view} has {got} points; a view needs at least {needed}")]
    TooFewPoints {
        /// The view.
        view: usize,
        /// Its number of points.
        got: usize,
        /// The minimum.
        needed: usize,
    },
    /// More parameters to estimate than observations (two per point).
    #[error("{parameters} parameters cannot be estimated from {observations} observations")]
    TooFewObservations {
        /// Number of parameters (intrinsics, distortion, 6 per view).
        parameters: usize,
        /// Number of observations (2 per point).
        observations: usize,
    },
    /// A view whose board and image point lists have different lengths.
    #[error("view {view} has {board} board points but {image} image points")]
    LengthMismatch {
        /// The view.
        view: usize,
        /// Number of board points.
        board: usize,
        /// Number of image points.
        image: usize,
    },
    /// A coordinate (board or image) that is NaN or infinite.
    #[error("point {index} of view {view} has a non-finite coordinate")]
    NonFinite {
        /// The view.
        view: usize,
        /// The point.
        index: usize,
    },
    /// The homography of a view could not be estimated (collinear or repeated points, …).
    #[error("view {view}: the homography cannot be estimated: {source}")]
    DegenerateHomography {
        /// The view.
        view: usize,
        /// What the estimator reported.
        source: EstimateError,
    },
    /// A homography given to [`closed_form`](super::closed_form()) that is not finite or is
    /// singular.
    #[error("homography {index} is singular or not finite")]
    InvalidHomography {
        /// Its index.
        index: usize,
    },
    /// The stacked system 𝕍 w = 0 (Eq. 143) does not have a one-dimensional null space: the
    /// views do not determine W (e.g. all boards parallel to each other).
    #[error(
        "the views do not determine the intrinsics: the system of Eq. 143 has a null space of \
         dimension above one (second smallest singular value {ratio:e} of the largest); use views \
         with more varied orientations"
    )]
    DegenerateViews {
        /// Second smallest singular value over the largest.
        ratio: f64,
    },
    /// W̃ (Eq. 145) is neither positive nor negative definite, so it is not λ K^-T K^-1 for any K:
    /// the homographies are too noisy or the views too alike.
    #[error(
        "the estimated W of Eq. 145 is not definite (eigenvalues {eigenvalues:.4?}): no intrinsic \
         matrix fits the views; use views with more varied orientations"
    )]
    NotPositiveDefinite {
        /// The eigenvalues of W̃ after the sign normalization, ascending.
        eigenvalues: [f64; 3],
    },
    /// A view whose board, under the closed-form intrinsics, lies behind the camera or through
    /// its centre.
    #[error("view {view}: the board is not in front of the camera")]
    BoardBehindCamera {
        /// The view.
        view: usize,
    },
    /// An image size of zero.
    #[error("image size must be at least 1×1 pixel, got {width}×{height}")]
    InvalidImageSize {
        /// Width (pixels).
        width: u32,
        /// Height (pixels).
        height: u32,
    },
    /// An option outside its valid range.
    #[error("option `{name}` has the invalid value {value}")]
    InvalidOption {
        /// The option's field name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The Levenberg–Marquardt refinement failed; the text says why.
    #[error("the refinement failed: {0}")]
    Refinement(String),
    /// A malformed input file (Zhang's format, a corner file).
    #[error("line {line}: {message}")]
    Parse {
        /// The line (from 1; 0 when the whole text is at fault).
        line: usize,
        /// What is wrong.
        message: String,
    },
}
