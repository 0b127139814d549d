//! The error type of the warp module.

use crate::image::{ImageError, PixelFormat};

/// Why a warp could not be carried out.
#[derive(Debug, thiserror::Error)]
pub enum WarpError {
    /// A homography with a NaN or infinite entry.
    #[error("the homography has an entry that is not finite")]
    NonFiniteHomography,
    /// A homography that is singular relative to its scale: |det H| ≤ 1e-12 · ‖h_1‖ ‖h_2‖ ‖h_3‖
    /// (see [`crate::camera::SINGULARITY_TOLERANCE`]). It would squash the output onto a line or a
    /// point of the source, or (for [`super::warp_forward`]) cannot be inverted.
    #[error("the homography is singular")]
    SingularHomography,
    /// The output image of [`super::warp_into`] has another pixel format than the source.
    #[error(
        "the output is {output:?} but the source is {source_format:?}: a warp keeps the format"
    )]
    FormatMismatch {
        /// The source's format.
        source_format: PixelFormat,
        /// The output's format.
        output: PixelFormat,
    },
    /// The requested output size is not a valid image size.
    #[error("invalid output size: {0}")]
    OutputSize(#[from] ImageError),
    /// A lens camera ([`crate::camera::LensCamera`]) or K' with a non-finite value or a singular
    /// K.
    #[error("invalid lens camera: {0}")]
    InvalidLens(&'static str),
    /// A photo of another size than the lens camera was calibrated for.
    #[error(
        "the camera was calibrated for {camera_width}×{camera_height} images; this image is {width}×{height}"
    )]
    CameraSize {
        /// The camera's image width (pixels).
        camera_width: u32,
        /// The camera's image height (pixels).
        camera_height: u32,
        /// The photo's width (pixels).
        width: u32,
        /// The photo's height (pixels).
        height: u32,
    },
    /// An α of [`super::NewCamera::Alpha`] outside [0, 1].
    #[error("alpha must be between 0 and 1, got {0}")]
    InvalidAlpha(f64),
    /// The photo's border cannot be undistorted (the distortion cannot be inverted there), so
    /// [`super::NewCamera::Alpha`] has no field to fit.
    #[error("the distortion cannot be inverted at the image border: no undistorted field to fit")]
    NoUndistortedField,
    /// The worker threads for [`super::WarpOptions::threads`] could not be started.
    #[error("could not start {threads} worker threads: {source}")]
    Threads {
        /// The number of threads asked for.
        threads: usize,
        /// What the thread pool reported.
        source: rayon::ThreadPoolBuildError,
    },
}
