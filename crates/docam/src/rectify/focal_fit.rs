//! The focal length (and the principal point) of an uncalibrated camera from page corners that
//! carry noise: the orthogonality of the page's two vanishing directions weighted by how well the
//! corners determine it (a Sampson residual), a robust loss over a batch, and a log-normal prior
//! on f in 35 mm-equivalent units.
//!
//! For a rectangle, the back-projected vanishing directions d_a = K⁻¹ μ_a, d_b = K⁻¹ μ_b are
//! perpendicular (Zhang & He, "Whiteboard scanning and image enhancement", MSR-TR-2003-39, 2003;
//! the paper's Eq. 94–95 give μ_a, μ_b). The residual of one page is r = cos ∠(d_a, d_b). Four
//! corners (8 numbers) against a rectangle's image under a known K (pose 6 and aspect 1, its size
//! lost to the depth: 7 unknowns) leave this one constraint, so the first-order maximum-likelihood cost of
//! corners with isotropic noise σ is Sampson's, e = r / (σ ‖∂r/∂μ‖) (Hartley & Zisserman,
//! "Multiple View Geometry", 2nd ed., Sec. 4.2.6): each page counts as much as its corners
//! determine f, and a frontal page, whose r barely moves with f, counts for little without being
//! thrown away. A batch minimizes Σ ρ(e_j) with Cauchy's ρ(e) = (c²/2) ln(1 + e²/c²) (Hartley &
//! Zisserman, App. A6.8), plus the prior's −ln p.

use nalgebra::{Matrix3, Vector2, Vector3};

use super::PageCorners;
use super::focal::{FocalRejection, PRIOR_FOCAL_35MM, vanishing_points};
use crate::camera::{Intrinsics, NormalizedFrame, equivalent_focal_to_pixels};

/// The standard deviation of a page corner assumed by the fits (pixels of a 1080-line image,
/// default 2): the middle of the 1–3 px of detected and hand-annotated corners of 1080p frames
/// (the real-docs set states its SmartDoc 2015 corners to about 2 px). It scales with the image's
/// short side ([`corner_sigma`]).
pub const CORNER_SIGMA_1080P: f64 = 2.0;

/// σ of a corner (pixels) for an image of `width` × `height`: [`CORNER_SIGMA_1080P`] × short
/// side / 1080.
///
/// ```
/// assert_eq!(docam::rectify::corner_sigma(1920, 1080), 2.0);
/// assert_eq!(docam::rectify::corner_sigma(3000, 4000), 2.0 * 3000.0 / 1080.0);
/// ```
#[must_use]
pub fn corner_sigma(width: u32, height: u32) -> f64 {
    CORNER_SIGMA_1080P * f64::from(width.min(height)) / 1080.0
}

/// A log-normal prior on the focal length: ln f_35 ~ N(ln `median_35mm`, `log_sigma`²), with
/// f_35 the 35 mm-equivalent focal length of the image as it is (the diagonal rule,
/// [`equivalent_focal_to_pixels`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FocalPrior {
    /// The median f_35 (millimetres).
    pub median_35mm: f64,
    /// The standard deviation of ln f_35 (dimensionless).
    pub log_sigma: f64,
}

/// The prior for a photo (not 16:9): a phone's main camera, 26 mm ([`PRIOR_FOCAL_35MM`]; current
/// phones' main cameras span 23–28 mm), with ln σ = 0.15, so that 23–28 mm lie within ±0.8 σ and
/// 30 mm within 1 σ.
pub const PHOTO_FOCAL_PRIOR: FocalPrior = FocalPrior {
    median_35mm: PRIOR_FOCAL_35MM,
    log_sigma: 0.15,
};

/// The prior for a video frame or any 16:9 image: a 16:9 frame is a crop of a 4:3 sensor, full
/// width, so its 35 mm equivalent is √(4² + 3²) / √(4² + 2.25²) = 1.09 times the sensor's (26 mm
/// → 28.3 mm), and electronic stabilization crops a few per cent more; median 30 mm, with
/// ln σ = 0.2 for the wider spread of devices that record video (25–37 mm within ±1 σ).
pub const VIDEO_FOCAL_PRIOR: FocalPrior = FocalPrior {
    median_35mm: 30.0,
    log_sigma: 0.2,
};

/// Images whose long side / short side is at least this are taken as 16:9 crops
/// ([`FocalPrior::for_image`]): between 3:2 (1.5) and 16:9 (1.78).
const CROP_ASPECT: f64 = 1.7;

impl FocalPrior {
    /// [`VIDEO_FOCAL_PRIOR`] for a 16:9 (or wider) image, else [`PHOTO_FOCAL_PRIOR`].
    ///
    /// ```
    /// use docam::rectify::{FocalPrior, PHOTO_FOCAL_PRIOR, VIDEO_FOCAL_PRIOR};
    /// assert_eq!(FocalPrior::for_image(1920, 1080), VIDEO_FOCAL_PRIOR);
    /// assert_eq!(FocalPrior::for_image(3000, 4000), PHOTO_FOCAL_PRIOR);
    /// ```
    #[must_use]
    pub fn for_image(width: u32, height: u32) -> FocalPrior {
        let (long, short) = (width.max(height), width.min(height).max(1));
        if f64::from(long) / f64::from(short) >= CROP_ASPECT {
            VIDEO_FOCAL_PRIOR
        } else {
            PHOTO_FOCAL_PRIOR
        }
    }

    /// The median focal length in pixels for an image of `width` × `height`.
    #[must_use]
    pub fn median_px(&self, width: u32, height: u32) -> f64 {
        equivalent_focal_to_pixels(self.median_35mm, width, height)
    }
}

/// Settings of [`fit_page_focal`] and [`fit_same_camera`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FocalFitOptions {
    /// σ of a corner in pixels of a 1080-line image (default [`CORNER_SIGMA_1080P`]).
    pub corner_sigma_1080p: f64,
    /// The prior on f; `None` (default): [`FocalPrior::for_image`] of the (first) image.
    pub prior: Option<FocalPrior>,
    /// Cauchy's c of the batch loss, in Sampson residuals (default 2.385, 95 % efficiency under
    /// Gaussian noise).
    pub cauchy: f64,
    /// σ of the principal point about the image centre, as a fraction of the long side (default
    /// 0.015: an assumption, that a camera's principal point lies within about 1–2 % of the long
    /// side from the centre).
    pub principal_point_sigma: f64,
    /// Whether [`fit_same_camera`] may estimate the principal point (default true). It does so
    /// only when all images have one size and the pages alone pin the principal point more
    /// tightly than its prior.
    pub estimate_principal_point: bool,
    /// The search range of f, as multiples of the long side (default 0.3–3.0, as
    /// [`super::FocalOptions`]).
    pub range: (f64, f64),
}

impl Default for FocalFitOptions {
    fn default() -> Self {
        Self {
            corner_sigma_1080p: CORNER_SIGMA_1080P,
            prior: None,
            cauchy: 2.385,
            principal_point_sigma: 0.015,
            estimate_principal_point: true,
            range: (0.3, 3.0),
        }
    }
}

/// One page for [`fit_same_camera`]: its corners (ideal pinhole image) and its image size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PageView {
    /// The corners.
    pub corners: PageCorners,
    /// The image width (pixels).
    pub width: u32,
    /// The image height (pixels).
    pub height: u32,
}

/// A page prepared for the fit: its corners in the frame centred on the image centre with unit
/// the long side L, and σ of a corner in that unit.
struct Conditioned {
    h: [Vector3<f64>; 4],
    sigma: f64,
}

impl Conditioned {
    fn new(view: &PageView, corner_sigma_1080p: f64) -> Result<Self, FocalRejection> {
        let (width, height) = (view.width, view.height);
        let frame = NormalizedFrame::new(width, height)
            .map_err(|_| FocalRejection::InvalidImageSize { width, height })?;
        let (c, long) = (frame.centre(), f64::from(width.max(height)));
        let h = view
            .corners
            .sec6()
            .map(|m| hom::to_homogeneous(&((m - c) / long)));
        let sigma = corner_sigma_1080p * f64::from(width.min(height)) / 1080.0 / long;
        Ok(Self { h, sigma })
    }

    /// The Sampson residual e = cos ∠(d_a, d_b) / (σ ‖∂cos/∂μ‖) for f = L·exp(`p[0]`) and the
    /// principal point L·(`p[1]`, `p[2]`) from the image centre; `None` when it is undefined.
    fn residual(&self, p: &[f64; 3]) -> Option<f64> {
        let f = p[0].exp();
        let direction =
            |v: &Vector3<f64>| Vector3::new(v.x - p[1] * v.z, v.y - p[2] * v.z, f * v.z);
        let [va, _, vb, _] = vanishing_points(&self.h, &[Vector3::zeros(); 4]);
        let (a, b) = (direction(&va), direction(&vb));
        let (na, nb) = (a.norm(), b.norm());
        let cos = a.dot(&b) / (na * nb);
        let mut gradient_sq = 0.0;
        for corner in 0..4 {
            for axis in 0..2 {
                let mut dh = [Vector3::zeros(); 4];
                dh[corner][axis] = 1.0;
                let [_, dva, _, dvb] = vanishing_points(&self.h, &dh);
                let (da, db) = (direction(&dva), direction(&dvb));
                let d = (da.dot(&b) + a.dot(&db)) / (na * nb)
                    - cos * (a.dot(&da) / (na * na) + b.dot(&db) / (nb * nb));
                gradient_sq += d * d;
            }
        }
        let e = cos / (self.sigma * gradient_sq.sqrt());
        e.is_finite().then_some(e)
    }
}

/// Cauchy's loss (c²/2) ln(1 + (e/c)²) and its IRLS weight 1 / (1 + (e/c)²).
fn cauchy(e: f64, c: f64) -> (f64, f64) {
    let t = (e / c).powi(2);
    (0.5 * c * c * t.ln_1p(), 1.0 / (1.0 + t))
}

/// The cost of a fit: the pages' losses and the priors' −ln p (up to a constant).
struct Problem<'a> {
    pages: &'a [Conditioned],
    /// Cauchy's c, or `None` for the plain ½ e².
    cauchy: Option<f64>,
    /// The prior's mean of ln(f / L) and its σ.
    prior_mean: f64,
    prior_sigma: f64,
    /// σ of each principal point coordinate (unit L), or `None` when it is held at the centre.
    principal_sigma: Option<f64>,
}

impl Problem<'_> {
    fn dims(&self) -> usize {
        if self.principal_sigma.is_some() { 3 } else { 1 }
    }

    /// The whitened residuals (data weighted by `weights` when given, then the priors).
    fn residuals(&self, p: &[f64; 3], weights: Option<&[f64]>) -> Option<Vec<f64>> {
        let mut r = Vec::with_capacity(self.pages.len() + 3);
        for (j, page) in self.pages.iter().enumerate() {
            let e = page.residual(p)?;
            r.push(weights.map_or(e, |w| w[j].sqrt() * e));
        }
        r.push((p[0] - self.prior_mean) / self.prior_sigma);
        if let Some(s) = self.principal_sigma {
            r.push(p[1] / s);
            r.push(p[2] / s);
        }
        Some(r)
    }

    fn cost(&self, p: &[f64; 3]) -> f64 {
        let mut total = 0.0;
        for page in self.pages {
            let Some(e) = page.residual(p) else {
                return f64::INFINITY;
            };
            total += self.cauchy.map_or(0.5 * e * e, |c| cauchy(e, c).0);
        }
        let mut prior = ((p[0] - self.prior_mean) / self.prior_sigma).powi(2);
        if let Some(s) = self.principal_sigma {
            prior += (p[1] / s).powi(2) + (p[2] / s).powi(2);
        }
        total + 0.5 * prior
    }

    fn weights(&self, p: &[f64; 3]) -> Vec<f64> {
        self.pages
            .iter()
            .map(|page| match (page.residual(p), self.cauchy) {
                (Some(e), Some(c)) => cauchy(e, c).1,
                _ => 1.0,
            })
            .collect()
    }

    /// The Jacobian (by central differences) of the residuals at `p`, rows × `dims`.
    fn jacobian(&self, p: &[f64; 3], weights: Option<&[f64]>) -> Option<Vec<[f64; 3]>> {
        const STEP: f64 = 1e-6;
        let rows = self.pages.len() + 1 + 2 * usize::from(self.principal_sigma.is_some());
        let mut jacobian = vec![[0.0; 3]; rows];
        for k in 0..self.dims() {
            let (mut plus, mut minus) = (*p, *p);
            plus[k] += STEP;
            minus[k] -= STEP;
            let (rp, rm) = (
                self.residuals(&plus, weights)?,
                self.residuals(&minus, weights)?,
            );
            for (row, (a, b)) in jacobian.iter_mut().zip(rp.iter().zip(&rm)) {
                row[k] = (a - b) / (2.0 * STEP);
            }
        }
        Some(jacobian)
    }

    /// JᵀJ of the data rows only (the information of the pages), dims × dims.
    fn data_information(&self, p: &[f64; 3]) -> Option<Matrix3<f64>> {
        let weights = self.weights(p);
        let jacobian = self.jacobian(p, Some(&weights))?;
        let mut m = Matrix3::zeros();
        for row in &jacobian[..self.pages.len()] {
            let v = Vector3::from(*row);
            m += v * v.transpose();
        }
        Some(m)
    }

    /// The minimum of the cost over ln(f/L) on a grid of step 0.01 in `range`, principal point at
    /// the centre: the start of [`Problem::minimize`], clear of the local minima of a robust cost.
    fn grid_start(&self, range: (f64, f64)) -> Option<[f64; 3]> {
        let (lo, hi) = (range.0.ln(), range.1.ln());
        let steps = ((hi - lo) / 0.01).ceil() as usize;
        (0..=steps)
            .map(|i| [lo + (hi - lo) * i as f64 / steps as f64, 0.0, 0.0])
            .map(|p| (p, self.cost(&p)))
            .filter(|(_, c)| c.is_finite())
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(p, _)| p)
    }

    /// Levenberg–Marquardt on the iteratively reweighted residuals from `start`.
    fn minimize(&self, start: [f64; 3]) -> [f64; 3] {
        let n = self.dims();
        let (mut p, mut cost, mut lambda) = (start, self.cost(&start), 1e-3);
        for _ in 0..100 {
            let weights = self.weights(&p);
            let (Some(r), Some(jacobian)) = (
                self.residuals(&p, Some(&weights)),
                self.jacobian(&p, Some(&weights)),
            ) else {
                break;
            };
            let (mut jtj, mut jtr) = (Matrix3::zeros(), Vector3::zeros());
            for (row, ri) in jacobian.iter().zip(&r) {
                let v = Vector3::from(*row);
                jtj += v * v.transpose();
                jtr += v * *ri;
            }
            let mut improved = false;
            for _ in 0..10 {
                let mut a = jtj;
                for k in 0..3 {
                    a[(k, k)] = if k < n {
                        a[(k, k)] * (1.0 + lambda) + 1e-12
                    } else {
                        1.0
                    };
                }
                let Some(step) = a.lu().solve(&-jtr) else {
                    break;
                };
                let candidate = [p[0] + step[0], p[1] + step[1], p[2] + step[2]];
                let next = self.cost(&candidate);
                if next < cost {
                    let small = step.norm() < 1e-10;
                    (p, cost, lambda) = (candidate, next, (lambda * 0.3).max(1e-9));
                    improved = !small;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        p
    }
}

/// A focal length from one page with the prior ([`fit_page_focal`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PageFocal {
    /// f (pixels), principal point at the image centre.
    pub focal: f64,
    /// The posterior σ of ln f, i.e. σ_f / f (dimensionless), at the modelled corner noise.
    pub relative_sigma: f64,
    /// Whether the page says more about f than the prior does (its information on ln f at
    /// least the prior's): the report's source is then `page`, else `prior`.
    pub from_page: bool,
}

/// The focal length of one page's camera: the maximum a posteriori f of the page's Sampson
/// residual (module docs) with corner noise σ ([`FocalFitOptions::corner_sigma_1080p`]) under the
/// log-normal prior ([`FocalFitOptions::prior`], by default [`FocalPrior::for_image`]), principal
/// point at the centre. A frontal page leaves f at the prior; a steep one overrides it. Unlike
/// [`super::focal_from_page`] it never refuses a valid image: the prior answers when the page
/// cannot.
///
/// Errors: [`FocalRejection::InvalidImageSize`]; [`FocalRejection::NoPages`] when the residual is
/// undefined everywhere (degenerate corners); [`FocalRejection::OutOfRange`] when the most likely
/// f lies outside [`FocalFitOptions::range`] (corners no rectangle seen by a plausible camera
/// can give, so that neither they nor the prior say anything).
///
/// ```
/// use docam::camera::EulerZyz;
/// use docam::rectify::{fit_page_focal, FocalFitOptions, PageCorners, VIDEO_FOCAL_PRIOR};
/// use nalgebra::{Matrix3, Vector2, Vector3};
/// let shoot = |f: f64, theta: f64| {
///     let k = Matrix3::new(f, 0.0, 959.5, 0.0, f, 539.5, 0.0, 0.0, 1.0);
///     let q = EulerZyz { phi: 0.5, theta, gamma: 0.3 }.rotation();
///     let g = k * hom::reference_plane(&q, &Vector3::new(0.02, -0.03, 2.8));
///     let (a, b) = (0.58, 0.82);
///     PageCorners::new([(a, b), (-a, b), (-a, -b), (a, -b)].map(|(x, y)| hom::project(&g, &Vector2::new(x, y)).unwrap()))
/// };
/// let options = FocalFitOptions::default();
/// let steep = fit_page_focal(&shoot(1500.0, 0.7)?, 1920, 1080, &options)?;
/// assert!((steep.focal / 1500.0 - 1.0).abs() < 0.02 && steep.from_page);
/// let frontal = fit_page_focal(&shoot(1500.0, 0.02)?, 1920, 1080, &options)?;
/// let prior = VIDEO_FOCAL_PRIOR.median_px(1920, 1080);
/// assert!((frontal.focal / prior - 1.0).abs() < 0.01 && !frontal.from_page);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn fit_page_focal(
    corners: &PageCorners,
    width: u32,
    height: u32,
    options: &FocalFitOptions,
) -> Result<PageFocal, FocalRejection> {
    let view = PageView {
        corners: *corners,
        width,
        height,
    };
    let page = [Conditioned::new(&view, options.corner_sigma_1080p)?];
    let prior = options
        .prior
        .unwrap_or_else(|| FocalPrior::for_image(width, height));
    let long = f64::from(width.max(height));
    let problem = Problem {
        pages: &page,
        cauchy: None,
        prior_mean: (prior.median_px(width, height) / long).ln(),
        prior_sigma: prior.log_sigma,
        principal_sigma: None,
    };
    let start = problem
        .grid_start(options.range)
        .ok_or(FocalRejection::NoPages)?;
    let p = problem.minimize(start);
    let focal = long * p[0].exp();
    let (min, max) = (options.range.0 * long, options.range.1 * long);
    if !(min..=max).contains(&focal) {
        return Err(FocalRejection::OutOfRange { focal, min, max });
    }
    let information = problem.data_information(&p).map_or(0.0, |m| m[(0, 0)]);
    let prior_information = prior.log_sigma.powi(-2);
    Ok(PageFocal {
        focal,
        relative_sigma: (information + prior_information).sqrt().recip(),
        from_page: information >= prior_information,
    })
}

/// The camera shared by a batch of pages ([`fit_same_camera`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SharedCamera {
    /// K for images of [`SharedCamera::width`] × [`SharedCamera::height`]: f_x = f_y = f, no
    /// skew, the principal point estimated or at the image centre.
    pub intrinsics: Intrinsics,
    /// The image width K is for (pixels; the first page's).
    pub width: u32,
    /// The image height K is for (pixels).
    pub height: u32,
    /// Whether the principal point was estimated (else it is the image centre).
    pub principal_point_estimated: bool,
    /// The posterior σ of ln f (σ_f / f, dimensionless) at the modelled corner noise.
    pub relative_sigma: f64,
    /// How many pages gave a residual.
    pub pages: usize,
}

impl SharedCamera {
    /// K for an image of `width` × `height` from this camera: K itself for the fitted size;
    /// for another size, f scaled by the long sides (a resized or turned photo) and the principal
    /// point at that image's centre.
    #[must_use]
    pub fn intrinsics_for(&self, width: u32, height: u32) -> Intrinsics {
        if (width, height) == (self.width, self.height) {
            return self.intrinsics;
        }
        let scale = f64::from(width.max(height)) / f64::from(self.width.max(self.height));
        let f = self.intrinsics.fx * scale;
        Intrinsics {
            fx: f,
            fy: f,
            skew: 0.0,
            cx: (f64::from(width) - 1.0) / 2.0,
            cy: (f64::from(height) - 1.0) / 2.0,
        }
    }
}

/// One camera for many pages (`--same-camera`): f (as a multiple of each image's long side, so
/// resized photos share it) and, when the batch determines it, the principal point, minimizing
/// Σ_j ρ(e_j) over the pages' Sampson residuals e_j (module docs; Cauchy's ρ, corner noise σ of
/// [`FocalFitOptions::corner_sigma_1080p`]) plus the log-normal prior on f and a Gaussian prior on
/// the principal point about the centre ([`FocalFitOptions::principal_point_sigma`]).
///
/// The start is the best f on a grid (principal point at the centre), so a minority of bad pages
/// cannot pull the start towards them; Levenberg–Marquardt on the reweighted residuals refines
/// it. The principal point is then fitted too when all images have one size and the pages' own
/// information pins both of its coordinates more tightly than the prior (in the worst direction);
/// otherwise it stays at the centre.
///
/// Errors: [`FocalRejection::NoPages`] when no page gives a residual;
/// [`FocalRejection::InvalidImageSize`].
///
/// ```
/// use docam::camera::EulerZyz;
/// use docam::rectify::{fit_same_camera, FocalFitOptions, PageCorners, PageView};
/// use nalgebra::{Matrix3, Vector2, Vector3};
/// let k = Matrix3::new(1600.0, 0.0, 959.5, 0.0, 1600.0, 539.5, 0.0, 0.0, 1.0);
/// let view = |phi: f64, theta: f64| {
///     let q = EulerZyz { phi, theta, gamma: 0.3 }.rotation();
///     let g = k * hom::reference_plane(&q, &Vector3::new(0.02, -0.03, 2.8));
///     let (a, b) = (0.58, 0.82);
///     let mu = [(a, b), (-a, b), (-a, -b), (a, -b)].map(|(x, y)| hom::project(&g, &Vector2::new(x, y)).unwrap());
///     PageView { corners: PageCorners::new(mu).unwrap(), width: 1920, height: 1080 }
/// };
/// let pages = [view(0.3, 0.4), view(1.4, 0.5), view(2.6, 0.6), view(-1.0, 0.35)];
/// let camera = fit_same_camera(&pages, &FocalFitOptions::default())?;
/// assert!((camera.intrinsics.fx / 1600.0 - 1.0).abs() < 1e-3);
/// # Ok::<(), docam::rectify::FocalRejection>(())
/// ```
pub fn fit_same_camera(
    pages: &[PageView],
    options: &FocalFitOptions,
) -> Result<SharedCamera, FocalRejection> {
    let first = pages.first().ok_or(FocalRejection::NoPages)?;
    let (width, height) = (first.width, first.height);
    let conditioned: Vec<Conditioned> = pages
        .iter()
        .map(|p| Conditioned::new(p, options.corner_sigma_1080p))
        .collect::<Result<_, _>>()?;
    // Pages whose residual is undefined (degenerate corners) say nothing.
    let usable: Vec<Conditioned> = conditioned
        .into_iter()
        .filter(|c| c.residual(&[0.0; 3]).is_some())
        .collect();
    if usable.is_empty() {
        return Err(FocalRejection::NoPages);
    }
    let prior = options
        .prior
        .unwrap_or_else(|| FocalPrior::for_image(width, height));
    let long = f64::from(width.max(height));
    let mut problem = Problem {
        pages: &usable,
        cauchy: Some(options.cauchy),
        prior_mean: (prior.median_px(width, height) / long).ln(),
        prior_sigma: prior.log_sigma,
        principal_sigma: None,
    };
    let start = problem
        .grid_start(options.range)
        .ok_or(FocalRejection::NoPages)?;
    let mut p = problem.minimize(start);
    let one_size = pages.iter().all(|v| (v.width, v.height) == (width, height));
    let mut principal_point_estimated = false;
    if options.estimate_principal_point && one_size && usable.len() >= 3 {
        let sigma = options.principal_point_sigma;
        problem.principal_sigma = Some(sigma);
        let with_centre = problem.minimize(p);
        let determined = problem.data_information(&with_centre).is_some_and(|m| {
            // The data-only covariance of (c_x, c_y), marginal over f, against the prior's σ².
            m.try_inverse().is_some_and(|cov| {
                let block = cov.fixed_view::<2, 2>(1, 1).into_owned();
                let largest = block.symmetric_eigenvalues().max();
                largest.is_finite() && largest > 0.0 && largest < sigma * sigma
            })
        });
        if determined {
            p = with_centre;
            principal_point_estimated = true;
        } else {
            problem.principal_sigma = None;
        }
    }
    // The information on ln f from the pages, marginal over a fitted principal point.
    let information =
        problem
            .data_information(&p)
            .map_or(0.0, |mut m| match problem.principal_sigma {
                Some(s) => {
                    m[(1, 1)] += s.powi(-2);
                    m[(2, 2)] += s.powi(-2);
                    m.try_inverse().map_or(0.0, |cov| cov[(0, 0)].recip())
                }
                None => m[(0, 0)],
            });
    let centre = NormalizedFrame::new(width, height)
        .map_err(|_| FocalRejection::InvalidImageSize { width, height })?
        .centre();
    let f = long * p[0].exp();
    let principal = centre + Vector2::new(p[1], p[2]) * long;
    Ok(SharedCamera {
        intrinsics: Intrinsics {
            fx: f,
            fy: f,
            skew: 0.0,
            cx: principal.x,
            cy: principal.y,
        },
        width,
        height,
        principal_point_estimated,
        relative_sigma: (information + prior.log_sigma.powi(-2)).sqrt().recip(),
        pages: usable.len(),
    })
}

// The report_ tests print their tables (`cargo test -p docam --lib --release focal_fit::tests::report_
// -- --nocapture`).
#[cfg(test)]
#[allow(clippy::print_stdout)]
mod tests {
    use std::f64::consts::PI;

    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::camera::EulerZyz;
    use crate::rectify::{
        FocalOptions, JointFocalOptions, RefineOptions, estimate_pose, focal_constraint,
        focal_from_page, focal_from_pages, focal_prior, refine_pose,
    };

    const W: u32 = 1920;
    const H: u32 = 1080;
    const ASPECTS: [f64; 2] = [297.0 / 210.0, 279.4 / 215.9];

    fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }

    fn percentile(values: &[f64], p: f64) -> f64 {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * p).round() as usize]
    }

    fn k_of(f: f64, c: Vector2<f64>) -> Intrinsics {
        Intrinsics {
            fx: f,
            fy: f,
            skew: 0.0,
            cx: c.x,
            cy: c.y,
        }
    }

    fn centre() -> Vector2<f64> {
        Vector2::new((f64::from(W) - 1.0) / 2.0, (f64::from(H) - 1.0) / 2.0)
    }

    /// A page seen by `k` in a 1920 × 1080 frame: A4 or Letter, tilt uniform in 18–40°, random
    /// azimuth and in-plane turn, centre within ±15 % of the frame's, spanning 40–80 % of the
    /// frame in the tighter direction, all corners inside; corners with Gaussian noise σ (px).
    /// With `aligned`, the page is tilted within 15° of one of its own axes (γ within 15° of a
    /// quarter turn, EulerZyz), as a page held square to a moving camera: one vanishing point
    /// is then far away and each page says little about f. Returns the noisy corners and the
    /// true shape (long side / short side).
    fn shot(rng: &mut ChaCha8Rng, k: &Intrinsics, sigma: f64, aligned: bool) -> (PageCorners, f64) {
        let aspect = ASPECTS[rng.random_range(0..2)];
        let (a, b) = (1.0 / aspect.hypot(1.0), aspect / aspect.hypot(1.0));
        let rho = [(a, b), (-a, b), (-a, -b), (a, -b)].map(|(x, y)| Vector2::new(x, y));
        let (w, h) = (f64::from(W), f64::from(H));
        loop {
            let q = EulerZyz {
                phi: rng.random_range(-PI..PI),
                theta: rng.random_range(18f64..40.0).to_radians(),
                gamma: if aligned {
                    f64::from(rng.random_range(0..4u8)) * PI / 2.0
                        + rng.random_range(-15f64..15.0).to_radians()
                } else {
                    rng.random_range(-PI..PI)
                },
            }
            .rotation();
            let fill = rng.random_range(0.4..0.8);
            let aim = Vector2::new(
                w * (0.5 + rng.random_range(-0.15..0.15)),
                h * (0.5 + rng.random_range(-0.15..0.15)),
            );
            let dir = Vector3::new((aim.x - k.cx) / k.fx, (aim.y - k.cy) / k.fy, 1.0);
            let mut d = 4.0;
            let mut mu = [Vector2::zeros(); 4];
            for _ in 0..8 {
                let g = k.matrix() * hom::reference_plane(&q, &(dir * d));
                mu = rho.map(|r| hom::project(&g, &r).unwrap_or(Vector2::repeat(f64::NAN)));
                let lo = mu
                    .iter()
                    .fold(Vector2::repeat(f64::INFINITY), |s, p| s.inf(p));
                let hi = mu
                    .iter()
                    .fold(Vector2::repeat(-f64::INFINITY), |s, p| s.sup(p));
                d *= ((hi.x - lo.x) / w).max((hi.y - lo.y) / h) / fill;
            }
            let inside = mu
                .iter()
                .all(|p| p.x >= 0.0 && p.x <= w - 1.0 && p.y >= 0.0 && p.y <= h - 1.0);
            if !inside {
                continue;
            }
            let noisy = mu.map(|m| m + sigma * Vector2::new(gaussian(rng), gaussian(rng)));
            if let Ok(corners) = PageCorners::new(noisy) {
                return (corners, aspect);
            }
        }
    }

    /// The relative shape error of the page under K (Sec. 6 refined, as `docam scan` does).
    fn aspect_error(corners: &PageCorners, k: &Intrinsics, truth: f64) -> f64 {
        let m = k.matrix();
        let shape = |a: f64| a.max(1.0 / a);
        estimate_pose(corners, &m)
            .and_then(|s| refine_pose(corners, &m, &s.pose, &RefineOptions::default()))
            .map_or(1.0, |r| (shape(r.pose.aspect) / shape(truth) - 1.0).abs())
    }

    /// A camera of a video-recording device: f_35 log-uniform in 24–38 mm, principal point at the
    /// centre moved by `offset` × the long side in a random direction.
    fn device(rng: &mut ChaCha8Rng, offset: f64) -> Intrinsics {
        let f35 = rng.random_range(24f64.ln()..38f64.ln()).exp();
        let turn = rng.random_range(-PI..PI);
        let c = centre() + Vector2::new(turn.cos(), turn.sin()) * offset * f64::from(W);
        k_of(equivalent_focal_to_pixels(f35, W, H), c)
    }

    #[derive(Default)]
    struct Figures {
        focal_old: Vec<f64>,
        focal_new: Vec<f64>,
        aspect_old: Vec<f64>,
        aspect_new: Vec<f64>,
        /// The aspect error with the true K: the floor set by the corner noise alone.
        aspect_true: Vec<f64>,
        /// Batches whose principal point was estimated.
        principal_estimated: usize,
    }

    impl Figures {
        fn row(&self, name: &str) -> String {
            let pc = |v: &[f64], p: f64| 100.0 * percentile(v, p);
            format!(
                "{name}: |f̂/f − 1| old {:.2} / {:.2} %, new {:.2} / {:.2} %; aspect old {:.2} / {:.2} %, new {:.2} / {:.2} %, true K {:.2} / {:.2} % (median / p90)",
                pc(&self.focal_old, 0.5),
                pc(&self.focal_old, 0.9),
                pc(&self.focal_new, 0.5),
                pc(&self.focal_new, 0.9),
                pc(&self.aspect_old, 0.5),
                pc(&self.aspect_old, 0.9),
                pc(&self.aspect_new, 0.5),
                pc(&self.aspect_new, 0.9),
                pc(&self.aspect_true, 0.5),
                pc(&self.aspect_true, 0.9),
            )
        }
    }

    /// Batches from one camera each: the old joint f (`focal_from_pages`, the prior when it
    /// refuses) against [`fit_same_camera`].
    fn joint(
        seed: u64,
        (size, batches): (usize, usize),
        sigma: f64,
        offset: f64,
        aligned: bool,
    ) -> Figures {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut out = Figures::default();
        for _ in 0..batches {
            let k = device(&mut rng, offset);
            let shots: Vec<_> = (0..size)
                .map(|_| shot(&mut rng, &k, sigma, aligned))
                .collect();
            let constraints: Vec<_> = shots
                .iter()
                .filter_map(|(c, _)| focal_constraint(c, W, H).ok())
                .collect();
            let old = focal_from_pages(&constraints, &JointFocalOptions::default())
                .map_or(focal_prior(W, H), |j| j.focal);
            let views: Vec<_> = shots
                .iter()
                .map(|(corners, _)| PageView {
                    corners: *corners,
                    width: W,
                    height: H,
                })
                .collect();
            let fit = fit_same_camera(&views, &FocalFitOptions::default()).unwrap();
            out.principal_estimated += usize::from(fit.principal_point_estimated);
            let new = fit.intrinsics;
            out.focal_old.push((old / k.fx - 1.0).abs());
            out.focal_new.push((new.fx / k.fx - 1.0).abs());
            for (corners, truth) in &shots {
                out.aspect_old
                    .push(aspect_error(corners, &k_of(old, centre()), *truth));
                out.aspect_new.push(aspect_error(corners, &new, *truth));
                out.aspect_true.push(aspect_error(corners, &k, *truth));
            }
        }
        out
    }

    /// Pages one by one: the old `focal_from_page` (the 26 mm prior when it refuses) against
    /// [`fit_page_focal`].
    fn per_page(seed: u64, pages: usize, sigma: f64, aligned: bool) -> Figures {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut out = Figures::default();
        for _ in 0..pages {
            let k = device(&mut rng, 0.0);
            let (corners, truth) = shot(&mut rng, &k, sigma, aligned);
            let old = focal_from_page(&corners, W, H, &FocalOptions::default())
                .map_or(focal_prior(W, H), |f| f.focal);
            let new = fit_page_focal(&corners, W, H, &FocalFitOptions::default())
                .unwrap()
                .focal;
            out.focal_old.push((old / k.fx - 1.0).abs());
            out.focal_new.push((new / k.fx - 1.0).abs());
            out.aspect_old
                .push(aspect_error(&corners, &k_of(old, centre()), truth));
            out.aspect_new
                .push(aspect_error(&corners, &k_of(new, centre()), truth));
            out.aspect_true.push(aspect_error(&corners, &k, truth));
        }
        out
    }

    #[test]
    fn the_sampson_residual_vanishes_at_the_true_camera_and_grows_away_from_it() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let k = device(&mut rng, 0.01);
        let (corners, _) = shot(&mut rng, &k, 0.0, false);
        let view = PageView {
            corners,
            width: W,
            height: H,
        };
        let page = Conditioned::new(&view, 2.0).unwrap();
        let long = f64::from(W);
        let truth = [
            (k.fx / long).ln(),
            (k.cx - centre().x) / long,
            (k.cy - centre().y) / long,
        ];
        assert!(page.residual(&truth).unwrap().abs() < 1e-9);
        let off = [truth[0] + 0.1, truth[1], truth[2]];
        assert!(page.residual(&off).unwrap().abs() > 0.5);
    }

    #[test]
    fn same_camera_is_not_spoiled_by_bad_pages() {
        // Batches of 10 pages (σ = 1 px) of which two are bad: a corner 80 px off, and a page seen
        // by a camera of twice the focal length. Against the fit to the 8 good pages alone, the
        // fit moves by 0.7 % (median) and 2 % (p90); with ½ e² instead of the Cauchy loss, by 7 %
        // and 34 %.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (mut robust, mut plain) = (Vec::new(), Vec::new());
        for _ in 0..40 {
            let k = device(&mut rng, 0.0);
            let mut views: Vec<PageView> = (0..10)
                .map(|_| PageView {
                    corners: shot(&mut rng, &k, 1.0, false).0,
                    width: W,
                    height: H,
                })
                .collect();
            let fit = |views: &[PageView], cauchy: f64| {
                let options = FocalFitOptions {
                    cauchy,
                    ..FocalFitOptions::default()
                };
                fit_same_camera(views, &options).unwrap().intrinsics.fx
            };
            let cauchy = FocalFitOptions::default().cauchy;
            let clean = fit(&views[2..], cauchy);
            let mut mu = *views[0].corners.sec6();
            mu[2] += Vector2::new(80.0, -60.0);
            views[0].corners = PageCorners::new(mu).unwrap();
            views[1].corners = shot(&mut rng, &k_of(2.0 * k.fx, centre()), 1.0, false).0;
            robust.push((fit(&views, cauchy) / clean - 1.0).abs());
            plain.push((fit(&views, 1e9) / clean - 1.0).abs());
        }
        assert!(
            percentile(&robust, 0.5) < 0.01,
            "{}",
            percentile(&robust, 0.5)
        );
        assert!(
            percentile(&robust, 0.9) < 0.03,
            "{}",
            percentile(&robust, 0.9)
        );
        assert!(percentile(&plain, 0.5) > 5.0 * percentile(&robust, 0.5));
        assert!(percentile(&plain, 0.9) > 5.0 * percentile(&robust, 0.9));
    }

    #[test]
    fn the_sampson_residual_is_a_standard_normal_under_the_modelled_noise() {
        // At the true camera, e = cos / (σ ‖∂cos/∂μ‖) of corners with noise σ has unit spread.
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut e = Vec::new();
        for _ in 0..2000 {
            let k = device(&mut rng, 0.0);
            let (corners, _) = shot(&mut rng, &k, 2.0, false);
            let view = PageView {
                corners,
                width: W,
                height: H,
            };
            let page = Conditioned::new(&view, 2.0).unwrap();
            let p = [(k.fx / f64::from(W)).ln(), 0.0, 0.0];
            e.push(page.residual(&p).unwrap().abs());
        }
        let median = percentile(&e, 0.5) / 0.6745;
        assert!(
            (median - 1.0).abs() < 0.08,
            "median |e| / 0.6745 = {median}"
        );
    }

    impl Figures {
        fn extend(&mut self, other: &Figures) {
            self.focal_old.extend(&other.focal_old);
            self.focal_new.extend(&other.focal_new);
            self.aspect_old.extend(&other.aspect_old);
            self.aspect_new.extend(&other.aspect_new);
            self.aspect_true.extend(&other.aspect_true);
            self.principal_estimated += other.principal_estimated;
        }
    }

    const SIZES: [(usize, usize); 3] = [(5, 40), (20, 15), (100, 6)];

    /// Per σ and batch size, the old joint f against the new; returns all batches together.
    fn joint_table(title: &str, seed: u64, offset: f64, aligned: bool) -> Figures {
        println!("{title}");
        let mut all = Figures::default();
        for sigma in [1.0, 2.0, 3.0] {
            for (size, batches) in SIZES {
                let f = joint(seed + size as u64, (size, batches), sigma, offset, aligned);
                println!(
                    "{}; c estimated in {}",
                    f.row(&format!("σ {sigma} px, {size:>3} pages × {batches:>2}")),
                    f.principal_estimated
                );
                all.extend(&f);
            }
        }
        println!("{}", all.row("all"));
        all
    }

    #[test]
    fn report_same_camera_on_noisy_batches() {
        let all = joint_table(
            "1920 × 1080, f_35 24–38 mm, tilts 18–40°, any turn, principal point at the centre",
            10,
            0.0,
            false,
        );
        let off = joint_table(
            "the same, principal point 1.5 % of the long side off the centre",
            40,
            0.015,
            false,
        );
        let aligned = joint_table(
            "tilted within 15° of a page axis, principal point 1.5 % off",
            70,
            0.015,
            true,
        );
        let p = percentile;
        // Principal point at the centre: f better, the aspect at the old level (both near the
        // floor the corner noise sets with the true K).
        assert!(p(&all.focal_new, 0.9) < 0.9 * p(&all.focal_old, 0.9));
        assert!(p(&all.aspect_new, 0.5) < 1.1 * p(&all.aspect_old, 0.5));
        // Off the centre, the principal point estimated: f and the aspect clearly better.
        assert!(p(&off.focal_new, 0.9) < 0.6 * p(&off.focal_old, 0.9));
        assert!(p(&off.aspect_new, 0.5) < 0.85 * p(&off.aspect_old, 0.5));
        // Pages tilted about their own axes, each weak on f: the weighting matters most.
        assert!(p(&aligned.focal_new, 0.5) < 0.8 * p(&aligned.focal_old, 0.5));
        assert!(p(&aligned.aspect_new, 0.5) < 0.85 * p(&aligned.aspect_old, 0.5));
    }

    #[test]
    fn report_page_focal_with_the_prior() {
        for aligned in [false, true] {
            println!("one page, 1920 × 1080, f_35 24–38 mm, tilts 18–40°, aligned {aligned}");
            let mut all = Figures::default();
            for sigma in [1.0, 2.0, 3.0] {
                let f = per_page(20, 400, sigma, aligned);
                println!("{}", f.row(&format!("σ {sigma} px")));
                all.extend(&f);
            }
            println!("{}", all.row("all"));
            assert!(percentile(&all.aspect_new, 0.5) < percentile(&all.aspect_old, 0.5));
            assert!(percentile(&all.aspect_new, 0.9) < 0.95 * percentile(&all.aspect_old, 0.9));
        }
    }
}
