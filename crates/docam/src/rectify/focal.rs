//! The focal length when K is unknown: from the page itself (the two vanishing directions of a
//! rectangle are perpendicular), for one page or jointly for many pages from one camera.

use std::cmp::Ordering;

use nalgebra::{Vector2, Vector3};

use crate::camera::{NormalizedFrame, equivalent_focal_to_pixels};

use super::PageCorners;

/// Where the focal length used for a page came from, in the order `docam scan` tries them: a
/// camera file or `--focal` first, then EXIF, then the page's vanishing points,
/// then a prior.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FocalSource {
    /// Given on the command line (`--focal PX`).
    Given,
    /// From a calibrated camera file (`--camera FILE`).
    CameraFile,
    /// From the image's EXIF focal length.
    Exif,
    /// From the page's own vanishing points ([`super::fit_page_focal`], the page outweighing
    /// the prior).
    PageVanishingPoints,
    /// Fitted jointly from the vanishing points of all pages of a batch from one camera
    /// (`--same-camera`, [`super::fit_same_camera`]).
    SameCamera,
    /// The prior ([`super::FocalPrior`]), or [`super::fit_page_focal`] with the prior outweighing
    /// the page.
    Prior,
}

impl FocalSource {
    /// The name used in reports: `given`, `camera_file`, `exif`, `page`, `same_camera`, `prior`.
    ///
    /// ```
    /// assert_eq!(docam::rectify::FocalSource::PageVanishingPoints.name(), "page");
    /// ```
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            FocalSource::Given => "given",
            FocalSource::CameraFile => "camera_file",
            FocalSource::Exif => "exif",
            FocalSource::PageVanishingPoints => "page",
            FocalSource::SameCamera => "same_camera",
            FocalSource::Prior => "prior",
        }
    }
}

/// Why no focal length was obtained from the page(s): the caller should try the next source.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FocalRejection {
    /// An image of zero width or height (pixels).
    #[error("image size must be at least 1×1 pixel, got {width}×{height}")]
    InvalidImageSize {
        /// The width (pixels).
        width: u32,
        /// The height (pixels).
        height: u32,
    },
    /// A pair of opposite sides is parallel in the image (μ_a or μ_b ideal, Eq. 95): the
    /// perpendicularity of the two directions then does not involve f at all.
    #[error("a pair of opposite sides is parallel in the image: f is not observable")]
    IdealVanishingPoint,
    /// The constraint gives f² ≤ 0 (px²): the corners are inconsistent with a rectangle seen by a
    /// camera with its principal point at the image centre and square pixels (or too noisy for a
    /// view this frontal).
    #[error("the vanishing points give f² = {f_squared:e} px², not positive")]
    NotPositive {
        /// The estimate of f² (px²).
        f_squared: f64,
    },
    /// The view is too frontal for f to be determined: the standard deviation of f per pixel of
    /// corner noise, relative to f, exceeds the limit of [`FocalOptions::max_relative_sigma`].
    #[error(
        "f is not observable: σ_f / f = {relative_sigma:.3} per pixel of corner noise exceeds {limit}"
    )]
    Unobservable {
        /// σ_f / f per pixel of corner noise (dimensionless per pixel).
        relative_sigma: f64,
        /// The limit it exceeds.
        limit: f64,
    },
    /// f lies outside the plausible range [`FocalOptions::min_factor`] …
    /// [`FocalOptions::max_factor`] times the long side of the image.
    #[error("f = {focal:.1} px is outside the plausible range {min:.1}–{max:.1} px")]
    OutOfRange {
        /// The estimate (pixels).
        focal: f64,
        /// The lower bound (pixels).
        min: f64,
        /// The upper bound (pixels).
        max: f64,
    },
    /// [`focal_from_pages`] was given no constraint.
    #[error("no page gives a focal length constraint")]
    NoPages,
}

/// Limits of [`focal_from_page`] and [`focal_from_pages`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FocalOptions {
    /// The smallest plausible f as a multiple of the long image side (default 0.3; a 35 mm
    /// equivalent of about 13 mm, wider than any phone's ultra-wide camera).
    pub min_factor: f64,
    /// The largest plausible f as a multiple of the long image side (default 3.0; about 130 mm
    /// equivalent, a long telephoto).
    pub max_factor: f64,
    /// The largest accepted σ_f / f per pixel of corner noise (dimensionless per pixel; default
    /// [`DEFAULT_MAX_RELATIVE_SIGMA`]).
    pub max_relative_sigma: f64,
}

/// The default limit on σ_f / f per pixel of corner noise: 0.1, i.e. f to 10 % when the corners
/// are good to a pixel — better than a prior (phone main cameras span 23–28 mm equivalent, and
/// crops or zoom move them further). Beyond it a view is "too frontal" (or tilted about one of
/// the page's axes, which puts a vanishing point near infinity).
///
/// The limit is loose on purpose: the nearer a view is to frontal, the less f matters for the
/// aspect ratio, so a weakly determined f from the page still gives a good aspect. On generated
/// A4 pages (4000 × 3000, f = 3000 px, tilt uniform in 0–60°, σ = 0.5 px), with the rejected
/// pages falling back to an f 15 % off, the aspect error p90 is 3.3 % with a limit of 0.01 and
/// 0.32 % with 0.1 (test `focal_guard_limit_trades_rejections_for_aspect` in
/// `tests/rectify.rs`).
pub const DEFAULT_MAX_RELATIVE_SIGMA: f64 = 0.1;

impl Default for FocalOptions {
    fn default() -> Self {
        Self {
            min_factor: 0.3,
            max_factor: 3.0,
            max_relative_sigma: DEFAULT_MAX_RELATIVE_SIGMA,
        }
    }
}

/// The constraint one page puts on the focal length of a camera with zero skew, square pixels
/// and its principal point c at the image centre ((W − 1)/2, (H − 1)/2, the pixel convention of
/// [`NormalizedFrame::centre`]): the directions K^-1 μ_a and K^-1 μ_b of the page's axes are
/// perpendicular, which for vanishing points μ_a = (x_a, y_a, w_a), μ_b = (x_b, y_b, w_b)
/// (homogeneous, Eq. 95) reads
///
/// f² w_a w_b + (x_a − c_x w_a)(x_b − c_x w_b) + (y_a − c_y w_a)(y_b − c_y w_b) = 0,
///
/// i.e. f² = −(v_a − c)·(v_b − c) for finite vanishing points v_a, v_b (Zhang & He, "Whiteboard
/// scanning and image enhancement", MSR-TR-2003-39, 2003).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FocalConstraint {
    /// The estimate of f² (px²); may be ≤ 0 for a noisy, nearly frontal view.
    pub f_squared: f64,
    /// The standard deviation of `f_squared` per pixel of independent corner noise (px² per px),
    /// from the exact first derivatives with respect to the eight corner coordinates.
    pub f_squared_sigma: f64,
    /// The long side of the image (pixels), for the plausible range of f.
    pub long_side: f64,
}

impl FocalConstraint {
    /// σ_f / f per pixel of corner noise, σ_{f²} / (2 f²) (dimensionless per pixel); infinite
    /// when f² ≤ 0.
    #[must_use]
    pub fn relative_sigma(&self) -> f64 {
        if self.f_squared > 0.0 {
            self.f_squared_sigma / (2.0 * self.f_squared)
        } else {
            f64::INFINITY
        }
    }
}

/// A focal length estimated from page vanishing points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FocalEstimate {
    /// f (pixels), for K = [[f, 0, c_x], [0, f, c_y], [0, 0, 1]] with c the image centre.
    pub focal: f64,
    /// σ_f / f per pixel of corner noise (dimensionless per pixel).
    pub relative_sigma: f64,
    /// The principal point assumed, the image centre (pixels).
    pub principal_point: Vector2<f64>,
}

/// The vanishing points μ_a ∝ m_3 × m_4 and μ_b ∝ m_5 × m_6 (Eq. 94–95) of homogeneous corners,
/// and, given perturbations `dh` of the corners, their first-order perturbations.
pub(super) fn vanishing_points(h: &[Vector3<f64>; 4], dh: &[Vector3<f64>; 4]) -> [Vector3<f64>; 4] {
    let line = |i: usize, j: usize| (h[i].cross(&h[j]), dh[i].cross(&h[j]) + h[i].cross(&dh[j]));
    let (m3, dm3) = line(2, 3);
    let (m4, dm4) = line(0, 1);
    let (m5, dm5) = line(3, 0);
    let (m6, dm6) = line(1, 2);
    [
        m3.cross(&m4),
        dm3.cross(&m4) + m3.cross(&dm4),
        m5.cross(&m6),
        dm5.cross(&m6) + m5.cross(&dm6),
    ]
}

/// The perpendicularity constraint of one page on f ([`FocalConstraint`]), for an image of
/// `width` × `height` pixels (displayed, after any EXIF orientation) with its principal point at
/// the centre. The arithmetic is done in a frame centred on c with unit the long side.
///
/// Errors: [`FocalRejection::InvalidImageSize`], [`FocalRejection::IdealVanishingPoint`] when
/// μ_a or μ_b is exactly ideal.
///
/// ```
/// use docam::rectify::{focal_constraint, PageCorners};
/// use nalgebra::Vector2;
/// let v = Vector2::new;
/// // Vanishing points (2500, 1000) and (−900, 1400) about the centre (999.5, 749.5) of a
/// // 2000 × 1500 image: f² = −(1500.5·(−1899.5) + 250.5·650.5) ≈ 2.687e6 px².
/// let (va, vb) = (v(2500.0, 1000.0), v(-900.0, 1400.0));
/// let o = v(800.0, 900.0);
/// let (p, q) = (o + (va - o) * 0.3, o + (vb - o) * 0.25);
/// let far = hom::intersection(&hom::line_through(&p, &vb), &hom::line_through(&q, &va)).unwrap();
/// let corners = PageCorners::new([o, p, far, q])?;
/// let c = focal_constraint(&corners, 2000, 1500)?;
/// let expected = -((2500.0 - 999.5) * (-900.0 - 999.5) + (1000.0 - 749.5) * (1400.0 - 749.5));
/// assert!((c.f_squared / expected - 1.0).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn focal_constraint(
    corners: &PageCorners,
    width: u32,
    height: u32,
) -> Result<FocalConstraint, FocalRejection> {
    let frame = NormalizedFrame::new(width, height)
        .map_err(|_| FocalRejection::InvalidImageSize { width, height })?;
    let c = frame.centre();
    let long_side = f64::from(width.max(height));
    let h = corners
        .sec6()
        .map(|m| hom::to_homogeneous(&((m - c) / long_side)));
    let [va, _, vb, _] = vanishing_points(&h, &[Vector3::zeros(); 4]);
    if va.z == 0.0 || vb.z == 0.0 {
        return Err(FocalRejection::IdealVanishingPoint);
    }
    // u' = f²/L² = −(x_a x_b + y_a y_b) / (w_a w_b), and its gradient by forward differentiation.
    let numerator = va.x * vb.x + va.y * vb.y;
    let denominator = va.z * vb.z;
    let u = -numerator / denominator;
    let mut gradient_sq = 0.0;
    for corner in 0..4 {
        for axis in 0..2 {
            let mut dh = [Vector3::zeros(); 4];
            dh[corner][axis] = 1.0;
            let [va, dva, vb, dvb] = vanishing_points(&h, &dh);
            let d_num = dva.x * vb.x + va.x * dvb.x + dva.y * vb.y + va.y * dvb.y;
            let d_den = dva.z * vb.z + va.z * dvb.z;
            let du = -(d_num * denominator - numerator * d_den) / (denominator * denominator);
            gradient_sq += du * du;
        }
    }
    // u = L² u' and μ = L μ' + c, so ∂u/∂μ = L ∂u'/∂μ'.
    let f_squared = u * long_side * long_side;
    let f_squared_sigma = gradient_sq.sqrt() * long_side;
    if !(f_squared.is_finite() && f_squared_sigma.is_finite()) {
        return Err(FocalRejection::IdealVanishingPoint);
    }
    Ok(FocalConstraint {
        f_squared,
        f_squared_sigma,
        long_side,
    })
}

/// x ≤ limit, false when either is NaN.
fn at_most(x: f64, limit: f64) -> bool {
    matches!(
        x.partial_cmp(&limit),
        Some(Ordering::Less | Ordering::Equal)
    )
}

/// The plausible range of f for an image whose long side is `long_side` pixels.
fn range(options: &FocalOptions, long_side: f64) -> (f64, f64) {
    (
        options.min_factor * long_side,
        options.max_factor * long_side,
    )
}

/// The focal length (pixels) from one page's vanishing points ([`focal_constraint`]), guarded:
/// refused when a vanishing point is ideal, when f² ≤ 0, when the view is too frontal
/// (σ_f / f per pixel of corner noise above [`FocalOptions::max_relative_sigma`]), or when f is
/// outside [`FocalOptions::min_factor`] … [`FocalOptions::max_factor`] times the long side.
/// Then the caller tries the next source (EXIF, then [`focal_prior`]).
///
/// f is not observable at all when either pair of sides is parallel in the image — a page seen
/// head-on, but also a page tilted about one of its own axes, however steeply.
///
/// ```
/// use docam::camera::EulerZyz;
/// use docam::rectify::{focal_from_page, FocalOptions, FocalRejection, PageCorners};
/// use nalgebra::{Matrix3, Vector2, Vector3};
/// let k = Matrix3::new(3200.0, 0.0, 1999.5, 0.0, 3200.0, 1499.5, 0.0, 0.0, 1.0);
/// let shoot = |q: nalgebra::Rotation3<f64>| {
///     let g = k * hom::reference_plane(&q, &Vector3::new(0.05, -0.1, 2.6));
///     let (a, b) = (0.6, 0.8);
///     [(a, b), (-a, b), (-a, -b), (a, -b)].map(|(x, y)| hom::project(&g, &Vector2::new(x, y)).unwrap())
/// };
/// let tilted = PageCorners::new(shoot(EulerZyz { phi: 0.5, theta: 0.8, gamma: 0.3 }.rotation()))?;
/// let f = focal_from_page(&tilted, 4000, 3000, &FocalOptions::default()).unwrap();
/// assert!((f.focal - 3200.0).abs() < 1e-6);
/// let frontal = PageCorners::new(shoot(EulerZyz { phi: 0.5, theta: 0.02, gamma: 0.3 }.rotation()))?;
/// assert!(matches!(focal_from_page(&frontal, 4000, 3000, &FocalOptions::default()),
///                  Err(FocalRejection::Unobservable { .. })));
/// # Ok::<(), docam::rectify::RectifyError>(())
/// ```
pub fn focal_from_page(
    corners: &PageCorners,
    width: u32,
    height: u32,
    options: &FocalOptions,
) -> Result<FocalEstimate, FocalRejection> {
    let constraint = focal_constraint(corners, width, height)?;
    if constraint.f_squared <= 0.0 {
        return Err(FocalRejection::NotPositive {
            f_squared: constraint.f_squared,
        });
    }
    let relative_sigma = constraint.relative_sigma();
    if !at_most(relative_sigma, options.max_relative_sigma) {
        return Err(FocalRejection::Unobservable {
            relative_sigma,
            limit: options.max_relative_sigma,
        });
    }
    let focal = constraint.f_squared.sqrt();
    let (min, max) = range(options, constraint.long_side);
    if !(focal >= min && focal <= max) {
        return Err(FocalRejection::OutOfRange { focal, min, max });
    }
    let principal_point = NormalizedFrame::new(width, height)
        .map_err(|_| FocalRejection::InvalidImageSize { width, height })?
        .centre();
    Ok(FocalEstimate {
        focal,
        relative_sigma,
        principal_point,
    })
}

/// Options of [`focal_from_pages`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointFocalOptions {
    /// The plausible range and the observability limit, applied to the joint result.
    pub limits: FocalOptions,
    /// The assumed standard deviation of the corner coordinates (pixels, default 1.0): it turns
    /// each page's σ per pixel into the scale against which its disagreement is judged.
    pub corner_sigma: f64,
    /// The Tukey biweight cutoff, in standard deviations (default 4.685, 95 % efficiency under
    /// Gaussian noise): a page further than this from the joint estimate is an outlier and gets
    /// no weight.
    pub cutoff: f64,
}

impl Default for JointFocalOptions {
    fn default() -> Self {
        Self {
            limits: FocalOptions::default(),
            corner_sigma: 1.0,
            cutoff: 4.685,
        }
    }
}

/// The focal length fitted jointly from many pages ([`focal_from_pages`]).
#[derive(Debug, Clone, PartialEq)]
pub struct JointFocal {
    /// f (pixels).
    pub focal: f64,
    /// σ_f / f per pixel of corner noise of the joint estimate, from the inliers' weights
    /// (dimensionless per pixel).
    pub relative_sigma: f64,
    /// For each constraint given, whether it agreed with the result (within the cutoff).
    pub inliers: Vec<bool>,
}

/// Tukey's biweight loss ρ(r) = (c²/6)(1 − (1 − (r/c)²)³) for |r| ≤ c, c²/6 beyond.
fn tukey_loss(r: f64, c: f64) -> f64 {
    let t = (r / c).powi(2);
    if t >= 1.0 {
        c * c / 6.0
    } else {
        c * c / 6.0 * (1.0 - (1.0 - t).powi(3))
    }
}

/// Tukey's biweight weight (1 − (r/c)²)² for |r| < c, 0 beyond.
fn tukey_weight(r: f64, c: f64) -> f64 {
    let t = (r / c).powi(2);
    if t >= 1.0 { 0.0 } else { (1.0 - t).powi(2) }
}

/// One focal length for many pages photographed by the same camera (same f, principal point
/// at the centre of each image; `--same-camera`), fitted robustly from the pages' constraints
/// ([`focal_constraint`]): each page j gives an estimate u_j of f² with standard deviation
/// τ σ_j (τ = [`JointFocalOptions::corner_sigma`], σ_j = [`FocalConstraint::f_squared_sigma`]),
/// and u minimizes Σ_j ρ((u_j − u) / (τ σ_j)) with Tukey's biweight ρ — a weighted mean with
/// weights 1/σ_j² in which pages that disagree by more than the cutoff count for nothing.
///
/// It starts from the page estimate u_i (among those with u_i > 0) of least total loss, so a
/// minority of bad pages — wrong corners, a non-rectangular object — cannot pull the start
/// towards them, then iterates reweighted least squares to convergence. Weakly observable
/// (frontal) pages have large σ_j and count for little; they need not be removed first.
///
/// Errors: [`FocalRejection::NoPages`] for an empty slice or when no page has u_i > 0;
/// [`FocalRejection::NotPositive`], [`FocalRejection::Unobservable`] and
/// [`FocalRejection::OutOfRange`] for the joint result, with the limits of
/// [`JointFocalOptions::limits`] and the largest long side among the pages.
///
/// ```
/// use docam::rectify::{focal_from_pages, FocalConstraint, JointFocalOptions};
/// let page = |f: f64, sigma: f64| FocalConstraint { f_squared: f * f, f_squared_sigma: sigma, long_side: 4000.0 };
/// // three consistent pages and one far off
/// let pages = [page(3000.0, 2e4), page(3010.0, 3e4), page(2995.0, 2e4), page(4200.0, 2e4)];
/// let joint = focal_from_pages(&pages, &JointFocalOptions::default())?;
/// assert!((joint.focal - 3000.0).abs() < 10.0);
/// assert_eq!(joint.inliers, [true, true, true, false]);
/// # Ok::<(), docam::rectify::FocalRejection>(())
/// ```
pub fn focal_from_pages(
    pages: &[FocalConstraint],
    options: &JointFocalOptions,
) -> Result<JointFocal, FocalRejection> {
    let c = options.cutoff;
    let scale = |p: &FocalConstraint| options.corner_sigma * p.f_squared_sigma;
    let usable = |p: &&FocalConstraint| {
        p.f_squared.is_finite() && p.f_squared_sigma.is_finite() && scale(p) > 0.0
    };
    let total_loss = |u: f64| {
        pages
            .iter()
            .filter(usable)
            .map(|p| tukey_loss((p.f_squared - u) / scale(p), c))
            .sum::<f64>()
    };
    let mut u = pages
        .iter()
        .filter(usable)
        .map(|p| p.f_squared)
        .filter(|u| *u > 0.0)
        .map(|u| (u, total_loss(u)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(u, _)| u)
        .ok_or(FocalRejection::NoPages)?;
    for _ in 0..200 {
        let (mut sum_w, mut sum_wu) = (0.0, 0.0);
        for p in pages.iter().filter(usable) {
            let w = tukey_weight((p.f_squared - u) / scale(p), c) / (scale(p) * scale(p));
            sum_w += w;
            sum_wu += w * p.f_squared;
        }
        if sum_w <= 0.0 {
            break;
        }
        let next = sum_wu / sum_w;
        let done = (next - u).abs() <= 1e-12 * u.abs();
        u = next;
        if done {
            break;
        }
    }
    let inliers: Vec<bool> = pages
        .iter()
        .map(|p| usable(&p) && ((p.f_squared - u) / scale(p)).abs() < c)
        .collect();
    let information: f64 = pages
        .iter()
        .zip(&inliers)
        .filter(|(_, inlier)| **inlier)
        .map(|(p, _)| 1.0 / (p.f_squared_sigma * p.f_squared_sigma))
        .sum();
    if u.is_nan() || u <= 0.0 {
        return Err(FocalRejection::NotPositive { f_squared: u });
    }
    let relative_sigma = 1.0 / (information.sqrt() * 2.0 * u);
    if !at_most(relative_sigma, options.limits.max_relative_sigma) {
        return Err(FocalRejection::Unobservable {
            relative_sigma,
            limit: options.limits.max_relative_sigma,
        });
    }
    let focal = u.sqrt();
    let long_side = pages.iter().map(|p| p.long_side).fold(0.0, f64::max);
    let (min, max) = range(&options.limits, long_side);
    if !(focal >= min && focal <= max) {
        return Err(FocalRejection::OutOfRange { focal, min, max });
    }
    Ok(JointFocal {
        focal,
        relative_sigma,
        inliers,
    })
}

/// The 35 mm-equivalent focal length of the prior, 26 mm: the main camera of most current
/// phones (23–28 mm).
pub const PRIOR_FOCAL_35MM: f64 = 26.0;

/// The prior focal length (pixels) for an image of `width` × `height` pixels, when neither a
/// camera file, EXIF nor the page gives one: [`PRIOR_FOCAL_35MM`] converted by the diagonal
/// rule of 35 mm-equivalent focal lengths, f_px = f_35 / 43.27 mm × √(W² + H²). For a
/// 4000 × 3000 image, about 3004 px.
///
/// ```
/// let f = docam::rectify::focal_prior(4000, 3000);
/// assert!((f - 26.0 / 43.2666 * 5000.0).abs() < 0.01);
/// ```
#[must_use]
pub fn focal_prior(width: u32, height: u32) -> f64 {
    equivalent_focal_to_pixels(PRIOR_FOCAL_35MM, width, height)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tukey_loss_is_flat_beyond_the_cutoff_and_its_weight_vanishes_there() {
        let c = 4.685;
        assert_eq!(tukey_loss(0.0, c), 0.0);
        assert_eq!(tukey_loss(c, c), c * c / 6.0);
        assert_eq!(tukey_loss(-10.0 * c, c), c * c / 6.0);
        assert_eq!(tukey_weight(0.0, c), 1.0);
        assert_eq!(tukey_weight(c, c), 0.0);
        // ρ'(r) = r w(r)
        let (r, h) = (1.3, 1e-6);
        let derivative = (tukey_loss(r + h, c) - tukey_loss(r - h, c)) / (2.0 * h);
        assert!((derivative - r * tukey_weight(r, c)).abs() < 1e-8);
    }

    #[test]
    fn a_nan_limit_accepts_nothing() {
        assert!(!at_most(0.01, f64::NAN));
        assert!(!at_most(f64::NAN, 0.1));
        assert!(at_most(0.1, 0.1));
    }

    #[test]
    fn the_gradient_of_f_squared_matches_finite_differences() {
        // A generic quadrilateral with finite vanishing points, in the conditioned frame.
        let mu = [(0.1, 0.2), (-0.2, 0.25), (-0.25, -0.15), (0.15, -0.2)];
        let h = mu.map(|(x, y)| Vector3::new(x, y, 1.0));
        let u = |h: &[Vector3<f64>; 4]| {
            let [va, _, vb, _] = vanishing_points(h, &[Vector3::zeros(); 4]);
            -(va.x * vb.x + va.y * vb.y) / (va.z * vb.z)
        };
        for corner in 0..4 {
            for axis in 0..2 {
                let mut dh = [Vector3::zeros(); 4];
                dh[corner][axis] = 1.0;
                let [va, dva, vb, dvb] = vanishing_points(&h, &dh);
                let (n, d) = (va.x * vb.x + va.y * vb.y, va.z * vb.z);
                let dn = dva.x * vb.x + va.x * dvb.x + dva.y * vb.y + va.y * dvb.y;
                let dd = dva.z * vb.z + va.z * dvb.z;
                let analytic = -(dn * d - n * dd) / (d * d);
                let e = 1e-6;
                let (mut hp, mut hm) = (h, h);
                hp[corner][axis] += e;
                hm[corner][axis] -= e;
                let numeric = (u(&hp) - u(&hm)) / (2.0 * e);
                assert!(
                    (analytic - numeric).abs() < 1e-6 * analytic.abs().max(1.0),
                    "{analytic} vs {numeric}"
                );
            }
        }
    }
}
