//! Homography estimation (App. A, Sec. 5.3): find G with μ ≈ P_G\[ρ] (Eq. 85) from point
//! correspondences (ρ_k, μ_k).
//!
//! Conventions: `src` holds the points ρ of the reference plane, `dst` the points μ of the image;
//! the estimated G maps `src` to `dst`, `dst ≈ hom::project(&g, &src)`. Coordinates are in
//! whatever unit the caller uses (pixels, the paper's normalized units, millimetres on the
//! page); residuals and thresholds are in the unit of `dst` unless stated otherwise.
//!
//! | what | function |
//! |---|---|
//! | the direct linear transformation of App. A (Eq. 124–127) | [`dlt()`] |
//! | the same with Hartley's normalization of both point sets | [`dlt_normalized`] |
//! | Levenberg–Marquardt on the geometric error | [`refine()`] |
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

use normalize::Similarity;

pub use dlt::{dlt, dlt_normalized};
pub use error::{EstimateError, PointSet};
pub use refine::{Cost, RefineOptions, Refinement, refine};
pub use robust::{RobustFit, RobustOptions, lmeds, ransac};
pub use validate::DEGENERACY_TOLERANCE;

/// The estimator used by [`find_homography`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// [`dlt()`]: the DLT of App. A on the raw coordinates.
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
    /// If set, the estimate is refined by [`refine()`] (on the inliers) with this cost and the
    /// default [`RefineOptions`] otherwise. Default `None`: the linear estimate of App. A.
    pub refine: Option<Cost>,
}

/// The result of [`find_homography`].
#[derive(Debug, Clone, PartialEq)]
pub struct Homography {
    /// G, with `dst ≈ P_G[src]` (Eq. 85), scaled to unit Frobenius norm, its sign chosen so that
    /// the inliers have positive scale λ = S\[G H\[ρ]] (Eq. 88: they are in front of the camera).
    pub matrix: Matrix3<f64>,
    /// Which correspondences the estimate was computed from: all `true` unless the method is
    /// robust.
    pub inliers: Vec<bool>,
    /// The one-sided reprojection RMS, √(mean ‖P_G\[ρ_k] − μ_k‖²) over the inliers, in `dst`
    /// units (see [`reprojection_rms`]).
    pub rms: f64,
    /// The estimate is unreliable. Set when (a) G is nearly singular as seen in the
    /// Hartley-normalized coordinates of the inliers (so that units and offsets do not count):
    /// σ_min(Ĝ) / σ_max(Ĝ) < [`NEAR_SINGULAR_G`] with Ĝ = T_dst G T_src⁻¹ (the pinhole is nearly
    /// on the reference plane, Sec. 5.3, or the points of one set are nearly collinear — with
    /// four points, the DLT system stays well conditioned and only this test sees it), or (b) the
    /// inliers nearly fail to determine G: with σ_1 ≥ … ≥ σ_9 the singular values of the
    /// Hartley-normalized DLT matrix 𝔸 (Eq. 126) of the inliers,
    /// σ_8 < [`NEAR_SINGULAR_DLT`] · σ_1 (a nearly degenerate configuration) or
    /// σ_9 ≥ [`NEAR_SINGULAR_GAP`] · σ_8 (the two smallest are nearly equal: the solution is not
    /// separated from the next candidate).
    pub near_singular: bool,
}

/// Threshold (a) of [`Homography::near_singular`] on σ_min(Ĝ) / σ_max(Ĝ) (dimensionless).
pub const NEAR_SINGULAR_G: f64 = 1e-6;
/// Threshold (b) of [`Homography::near_singular`] on σ_8 / σ_1 of the normalized DLT matrix
/// (dimensionless).
pub const NEAR_SINGULAR_DLT: f64 = 1e-6;
/// Threshold (b) of [`Homography::near_singular`] on σ_9 / σ_8 of the normalized DLT matrix
/// (dimensionless).
pub const NEAR_SINGULAR_GAP: f64 = 0.5;

/// Estimates the homography G with `dst ≈ P_G[src]` (Eq. 85) by `opts.method`, optionally refines
/// it on the inliers ([`refine()`] with `opts.refine`), and reports its inliers, its reprojection
/// RMS and whether it is near-singular (see [`Homography::near_singular`] for the rule).
///
/// # Errors
/// Those of the method ([`dlt()`], [`dlt_normalized`], [`ransac`], [`lmeds`]) and of [`refine()`].
///
/// ```
/// use docam::estimate::{find_homography, HomographyOptions};
/// use nalgebra::{Matrix3, Vector2};
/// // the unit square to a quadrilateral of the image
/// let src = [Vector2::new(0.0, 0.0), Vector2::new(1.0, 0.0), Vector2::new(1.0, 1.0), Vector2::new(0.0, 1.0)];
/// let dst = [Vector2::new(102.0, 54.0), Vector2::new(520.0, 80.0), Vector2::new(560.0, 420.0), Vector2::new(60.0, 400.0)];
/// let h = find_homography(&src, &dst, &HomographyOptions::default())?;
/// assert!(h.rms < 1e-9 && !h.near_singular && h.inliers == [true; 4]);
/// let centre = hom::project(&h.matrix, &Vector2::new(0.5, 0.5)).unwrap(); // where the diagonals meet
/// assert!((centre - Vector2::new(313.92, 223.36)).norm() < 0.01);
/// # Ok::<(), docam::estimate::EstimateError>(())
/// ```
pub fn find_homography(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    opts: &HomographyOptions,
) -> Result<Homography, EstimateError> {
    let all = || vec![true; src.len()];
    let (mut matrix, inliers, mut singular_values) = match opts.method {
        Method::Dlt => (dlt(src, dst)?, all(), None),
        Method::Normalized => {
            validate::validate(src, dst)?;
            let solution = dlt::solve_normalized(src, dst)?;
            (solution.matrix, all(), Some(solution.singular_values))
        }
        Method::Ransac => {
            let fit = ransac(src, dst, &opts.robust)?;
            (fit.matrix, fit.inliers, None)
        }
        Method::Lmeds => {
            let fit = lmeds(src, dst, &opts.robust)?;
            (fit.matrix, fit.inliers, None)
        }
    };
    let (inlier_src, inlier_dst) = select(src, dst, &inliers);
    if let Some(cost) = opts.refine {
        let refined = refine(
            &matrix,
            &inlier_src,
            &inlier_dst,
            &RefineOptions {
                cost,
                ..RefineOptions::default()
            },
        )?;
        matrix = refined.matrix;
    }
    let matrix = dlt::orient(&matrix, &inlier_src);
    if singular_values.is_none() {
        singular_values = dlt::solve_normalized(&inlier_src, &inlier_dst)
            .ok()
            .map(|s| s.singular_values);
    }
    let g_near_singular = match (Similarity::of(&inlier_src), Similarity::of(&inlier_dst)) {
        (Some(t_src), Some(t_dst)) => {
            let sv = (t_dst.matrix() * matrix * t_src.inverse_matrix()).singular_values();
            let well_conditioned = sv.min() >= NEAR_SINGULAR_G * sv.max(); // false for NaN too
            !well_conditioned
        }
        _ => true,
    };
    let dlt_near_singular = singular_values.is_none_or(|sv| {
        !(sv[7] >= NEAR_SINGULAR_DLT * sv[0] && sv[8] < NEAR_SINGULAR_GAP * sv[7])
    });
    Ok(Homography {
        rms: reprojection_rms(&matrix, src, dst, Some(&inliers)),
        matrix,
        inliers,
        near_singular: g_near_singular || dlt_near_singular,
    })
}

/// The correspondences selected by `mask`.
fn select(
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    mask: &[bool],
) -> (Vec<Vector2<f64>>, Vec<Vector2<f64>>) {
    src.iter()
        .zip(dst)
        .zip(mask)
        .filter(|(_, keep)| **keep)
        .map(|((s, d), _)| (*s, *d))
        .unzip()
}

/// The one-sided reprojection RMS √(mean_k ‖P_G\[ρ_k] − μ_k‖²) of G (Eq. 85) in `dst` units, over
/// the pairs (`src[k]`, `dst[k]`) with `mask[k]` true (all pairs when `mask` is `None`; a mask
/// shorter than the points leaves the rest out). Pairs beyond the shorter of `src` and `dst`
/// are ignored. +∞ if G sends a selected point of `src` to infinity; NaN if no pair is selected.
///
/// ```
/// use docam::estimate::reprojection_rms;
/// use nalgebra::{Matrix3, Vector2};
/// let shift = Matrix3::new(1.0, 0.0, 3.0, 0.0, 1.0, 4.0, 0.0, 0.0, 1.0);
/// let src = [Vector2::new(0.0, 0.0), Vector2::new(1.0, 1.0)];
/// let dst = [Vector2::new(3.0, 4.0), Vector2::new(1.0, 1.0)]; // the second pair is 5 off
/// assert!((reprojection_rms(&shift, &src, &dst, None) - (12.5f64).sqrt()).abs() < 1e-12);
/// assert_eq!(reprojection_rms(&shift, &src, &dst, Some(&[true, false])), 0.0);
/// ```
#[must_use]
pub fn reprojection_rms(
    g: &Matrix3<f64>,
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    mask: Option<&[bool]>,
) -> f64 {
    let mut sum = 0.0;
    let mut count = 0usize;
    for (k, (rho, mu)) in src.iter().zip(dst).enumerate() {
        if mask.is_some_and(|m| !m.get(k).copied().unwrap_or(false)) {
            continue;
        }
        match hom::project(g, rho) {
            Some(p) => sum += (p - mu).norm_squared(),
            None => return f64::INFINITY,
        }
        count += 1;
    }
    if count == 0 {
        f64::NAN
    } else {
        (sum / count as f64).sqrt()
    }
}
