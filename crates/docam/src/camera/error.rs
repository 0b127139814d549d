//! The error type of the camera module.

/// What can go wrong when building a camera model or a plane homography.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum CameraError {
    /// A pixel width s_x or height s_y (Eq. 73) that is not finite and positive.
    #[error("pixel size must be finite and positive, got s_x = {sx}, s_y = {sy}")]
    InvalidPixelSize {
        /// The pixel width s_x (length units).
        sx: f64,
        /// The pixel height s_y (length units).
        sy: f64,
    },
    /// A focal length f (Eq. 70) that is not finite and positive.
    #[error("focal length must be finite and positive, got f = {0}")]
    InvalidFocalLength(f64),
    /// A parameter that must be a finite number is NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// An intrinsic matrix K whose entries below the diagonal are not zero.
    #[error(
        "the intrinsic matrix is not upper triangular (largest lower entry is {relative:e} of the largest entry)"
    )]
    NotUpperTriangular {
        /// The largest |k_21|, |k_31|, |k_32| divided by the largest |k_ij|.
        relative: f64,
    },
    /// An intrinsic matrix K that is singular (a zero diagonal entry, relative to its scale).
    #[error("the intrinsic matrix is singular")]
    SingularIntrinsics,
    /// An image of zero width or height.
    #[error("image size must be at least 1×1 pixel, got {width}×{height}")]
    InvalidImageSize {
        /// The width (pixels).
        width: u32,
        /// The height (pixels).
        height: u32,
    },
    /// The pinhole lies on (or numerically on) the reference plane, so the plane homography
    /// A camera used for an image of another size that is not the calibrated one resized.
    #[error(
        "the camera was calibrated for {camera_width}×{camera_height} images; this image is {width}×{height}"
    )]
    ImageSizeMismatch {
        /// The calibrated image width (pixels).
        camera_width: u32,
        /// The calibrated image height (pixels).
        camera_height: u32,
        /// The image's width (pixels).
        width: u32,
        /// The image's height (pixels).
        height: u32,
    },
    /// G = K R^T Π̄ (Eq. 86) is singular and cannot be inverted (Eq. 89).
    #[error("the pinhole lies on the reference plane: the plane homography is singular")]
    PinholeOnPlane,
    /// A homography matrix that is singular relative to the scale of its entries, or not finite.
    #[error("the homography matrix is singular or not finite")]
    SingularHomography,
}
