//! Homography estimation (App. A, Sec. 5.3): find G with μ ≈ P_G[ρ] (Eq. 85) from point
//! correspondences (ρ_k, μ_k).
//!
//! Conventions: `src` holds the points ρ of the reference plane, `dst` the points μ of the image;
//! the estimated G maps `src` to `dst`, `dst ≈ hom::project(&g, &src)`. Coordinates are in
//! whatever unit the caller uses (pixels, the paper's normalized units, millimetres on the
//! page); residuals and thresholds are in the unit of `dst` unless stated otherwise.
//!
//! | what | function |
//! |---|---|
//! | the direct linear transformation of App. A (Eq. 124–127) | [`dlt`] |
//! | the same with Hartley's normalization of both point sets | [`dlt_normalized`] |
//! | Levenberg–Marquardt on the geometric error | [`refine`] |
//! | robust fits | [`ransac`], [`lmeds`] |
//! | everything above behind one call | [`find_homography`] |
//! | one-sided reprojection RMS | [`reprojection_rms`] |
//!
//! Degenerate input is an error that names the problem ([`EstimateError`]): fewer than four
//! points, slices of different lengths, NaN or infinite coordinates, repeated points, and point
//! sets that contain no four points in general position (all points collinear, or all but one —
//! with exactly four points, three of them collinear).

mod dlt;
mod error;
mod normalize;
mod refine;
mod robust;
mod validate;

use nalgebra::{Matrix3, Vector2};

pub use dlt::{dlt, dlt_normalized};
pub use error::{EstimateError, PointSet};
pub use refine::{refine, Cost, RefineOptions, Refinement};
pub use robust::{lmeds, ransac, RobustFit, RobustOptions};
pub use validate::DEGENERACY_TOLERANCE;

/// The estimator used by [`find_homography`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// [`dlt`]: the DLT of App. A on the raw coordinates.
    Dlt,
    /// [`dlt_normalized`]: the DLT on Hartley-normalized coordinates (the default).
    #[default]
    Normalized,
    /// [`ransac`]: robust to outliers, with the threshold of [`RobustOptions`].
    Ransac,
    /// [`lmeds`]: least median of squares, robust to fewer than 50 % outliers, no threshold.
    Lmeds,
}

/// Options of [`find_homography`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HomographyOptions {
    /// The estimator (default [`Method::Normalized`]).
    pub method: Method,
    /// Options of the robust methods (ignored by [`Method::Dlt`] and [`Method::Normalized`]).
    pub robust: RobustOptions,
    /// If set, the estimate is refined by [`refine`] (on the inliers) with this cost and the
    /// default [`RefineOptions`] otherwise. Default `None`: the linear estimate of App. A.
    pub refine: Option<Cost>,
}

/// The result of [`find_homography`].
#[derive(Debug, Clone, PartialEq)]
pub struct Homography {
    /// G, with `dst ≈ P_G[src]` (Eq. 85), scaled to unit Frobenius norm, its sign chosen so that
    /// the inliers have positive scale λ = S[G H[ρ]] (Eq. 88: they are in front of the camera).
    pub matrix: Matrix3<f64>,
    /// Which correspondences the estimate was computed from: all `true` unless the method is
    /// robust.
    pub inliers: Vec<bool>,
    /// The one-sided reprojection RMS, √(mean ‖P_G[ρ_k] − μ_k‖²) over the inliers, in `dst`
    /// units (see [`reprojection_rms`]).
    pub rms: f64,
    /// The estimate is unreliable. Set when (a) G itself is nearly singular,
    /// σ_min(G) / σ_max(G) < [`NEAR_SINGULAR_G`] (the pinhole is nearly on the reference plane,
    /// Sec. 5.3), or (b) the inliers nearly fail to determine G: with σ_1 ≥ … ≥ σ_9 the singular
    /// values of the Hartley-normalized DLT matrix 𝔸 (Eq. 126) of the inliers,
    /// σ_8 < [`NEAR_SINGULAR_DLT`] · σ_1 (a nearly degenerate configuration) or
    /// σ_9 ≥ [`NEAR_SINGULAR_GAP`] · σ_8 (the two smallest are nearly equal: the solution is not
    /// separated from the next candidate).
    pub near_singular: bool,
}

/// Threshold (a) of [`Homography::near_singular`] on σ_min(G) / σ_max(G).
pub const NEAR_SINGULAR_G: f64 = 1e-9;
/// Threshold (b) of [`Homography::near_singular`] on σ_8 / σ_1 of the normalized DLT matrix.
pub const NEAR_SINGULAR_DLT: f64 = 1e-6;
/// Threshold (b) of [`Homography::near_singular`] on σ_9 / σ_8 of the normalized DLT matrix.
pub const NEAR_SINGULAR_GAP: f64 = 0.5;

/// Estimates the homography G with `dst ≈ P_G[src]` (Eq. 85) by `opts.method`, then optionally
/// refines it, and reports its inliers, RMS and whether it is near-singular.
pub fn find_homography(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    opts: &HomographyOptions,
) -> Result<Homography, EstimateError> {
    let _ = (src, dst, opts);
    todo!()
}

/// The one-sided reprojection RMS √(mean ‖P_G[ρ_k] − μ_k‖²) in `dst` units over the pairs
/// selected by `mask` (all pairs when `None`).
pub fn reprojection_rms(
    g: &Matrix3<f64>,
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    mask: Option<&[bool]>,
) -> f64 {
    let _ = (g, src, dst, mask);
    todo!()
}
