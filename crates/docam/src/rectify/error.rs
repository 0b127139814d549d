//! The error type of page rectification.

use crate::camera::CameraError;

/// Why the pose of a page could not be recovered from its four image corners. Corner indices are
/// those of the paper's Sec. 6.2 numbering, 1 to 4 (see [`super::PageCorners`] for how they map
/// to the report order TL, TR, BR, BL).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum RectifyError {
    /// A coordinate of corner μ_`index` is NaN or infinite.
    #[error("corner {index} has a non-finite coordinate")]
    NonFiniteCorner {
        /// The corner, 1 to 4.
        index: usize,
    },
    /// Three corners lie on a line (two coincide, or the sine of the angle they make is at most
    /// [`super::COLLINEAR_TOLERANCE`]): they cannot be the corners of a page seen by a pinhole
    /// camera unless the page is seen exactly edge-on.
    #[error("corners {corners:?} are collinear")]
    CollinearCorners {
        /// The three corners, 1 to 4, in increasing order.
        corners: [usize; 3],
    },
    /// The corners, taken in the order μ_1, μ_2, μ_3, μ_4, do not form a convex quadrilateral
    /// (it is concave, or it crosses itself because two corners are swapped). The image of a
    /// rectangle in front of a pinhole camera is always convex.
    #[error("corners 1-2-3-4 do not form a convex quadrilateral in that order")]
    NotConvex,
    /// The intrinsic matrix K (or the pose built from it) was refused by the camera model, e.g. a
    /// singular or non-finite K.
    #[error("camera model: {0}")]
    Camera(#[from] CameraError),
    /// The page is seen (numerically) edge-on: the ray to some corner makes with the page's plane
    /// an angle whose sine is at most [`super::EDGE_ON_TOLERANCE`], so its depth is not
    /// determined.
    #[error(
        "the page is seen edge-on (sine of the most grazing corner ray's elevation: {elevation:e})"
    )]
    EdgeOn {
        /// The smallest sine, over the corners, of the angle between the corner's ray and the
        /// plane of the page (dimensionless).
        elevation: f64,
    },
    /// A step of the computation produced no finite answer (the singular value decomposition of
    /// the symmetry fit did not converge, or an intermediate was not finite): the input is too
    /// close to degenerate for this method.
    #[error("degenerate configuration: {0}")]
    Degenerate(&'static str),
}
