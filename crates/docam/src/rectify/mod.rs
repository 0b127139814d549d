//! The page's pose and true aspect ratio from its four image corners (Sec. 6), the focal length
//! when K is unknown, and snapping to standard paper sizes.
//!
//! Given the corners μ_k of a rectangular page in an image and the intrinsic matrix K of a centred
//! pinhole camera (R = I, t = 0, Sec. 6.1), [`estimate_pose`] recovers the plane of the page —
//! normal q_3, centre s, Euler angles φ, θ, γ, Π = [q_1 q_2 s] and G = K Π — and the page's true
//! aspect ratio, by the method of Sec. 6.2 exactly. [`refine_pose`] then fits the pose and aspect
//! to the corners in the least-squares sense.
//!
//! | paper | equation | item |
//! |---|---|---|
//! | corners ρ_k of the page, ρ_2 = Tρ_1, ρ_4 = Tρ_3 | Eq. 90–92 | [`PagePose::page_corners`], [`PagePose::rectangle`] |
//! | image corners μ_k | Eq. 93 | [`PageCorners`] |
//! | lines m_1 … m_6 | Eq. 94 | [`estimate_pose`] step 1 |
//! | μ_0, μ_a, μ_b (homogeneous) | Eq. 95 | [`Sec6Pose::center`], [`Sec6Pose::vanishing_a`], [`Sec6Pose::vanishing_b`] |
//! | H_f\[β_i\] = K^-1 H\[μ_i\] | Eq. 96 | [`crate::camera::Camera::ray`] |
//! | q_3 = K^T[(m_3 × m_4) × (m_5 × m_6)] / ‖·‖ | Eq. 97–99 | [`PagePose::normal`] |
//! | s = ξ H_f\[β_0\], p_k = ζ_k H_f\[β_k\], ξ_k, ξ | Eq. 100–104 | [`PagePose::translation`], [`Sec6Pose::xi`] |
//! | tan φ = q_23/q_13, cos θ = q_33 | Eq. 105 | [`PagePose::angles`] |
//! | Q = Q_z(φ) Q_y(θ) Q_z(γ) | Eq. 106–107 | [`PagePose::rotation`] |
//! | δ_k, ρ_k = Q̄_z^T(γ) δ_k | Eq. 108–110 | [`estimate_pose`] step 6 |
//! | 𝓑\[δ_k\], 𝔹 Γ = 0, tan γ = H^-1\[Γ\] | Eq. 111–116 | [`Sec6Pose::symmetry_residual`], [`PagePose::angles`] |
//! | Π = [q_1 q_2 s] | Eq. 84 | [`PagePose::plane`] |
//! | G = K Π (R = I, t = 0) | Eq. 86 | [`PagePose::homography`] |
//! | ρ = P_{G^-1}\[μ\] | Eq. 89 | [`PagePose::page_corners`] |
//!
//! # Conventions
//! - Corners are numbered as in Sec. 6.2 (CONVENTIONS.md): 1–3 and 2–4 are the diagonals. The page
//!   frame has ρ_x to the right and ρ_y downward as the page is displayed, so ρ_1 is the
//!   bottom-right corner, ρ_2 bottom-left, ρ_3 top-left and ρ_4 top-right; in the report order
//!   TL, TR, BR, BL the corners are μ_3, μ_4, μ_1, μ_2 ([`PageCorners::from_report_order`]).
//! - The sign of the normal is the one for which the camera sees the page, q_3 · s > 0; then
//!   G maps the page frame to the image without mirroring, whichever way round the corners are
//!   numbered ([`PagePose::mirrored_numbering`]).
//! - The page is on the unit circle (Fig. 10a): lengths on its plane and in the camera frame are in
//!   units of half its diagonal. Corners and K share one image unit (pixels, or the paper's
//!   normalized units of App. B); K may have any nonzero scale (the pixel K of Eq. 146 or the
//!   paper's K of Eq. 78). Angles are in radians.
//! - The aspect ratio is height / width: the extent along ρ_y over the extent along ρ_x, i.e.
//!   along TR–BR over along TL–TR. A page in landscape has aspect < 1.
//!
//! # Accuracy
//! On exact corners every quantity is recovered to about 1e-12 (tests to 1e-9), including pages
//! whose sides are parallel in the image (μ_a, μ_b or both ideal). With corner noise the aspect
//! error is set by the information four corners carry: the least-squares pose of
//! [`refine_pose`] — the maximum-likelihood estimate for Gaussian noise — has the same aspect
//! error as Sec. 6 to within 1 % (its normal is better: at 60° tilt and σ = 0.5 px, p95 0.065°
//! against 0.115°). The aspect depends on the normal alone (see [`estimate_pose`]), so neither the
//! mean of the ξ_k nor the γ fit is a weak point. Measured on A4 pages filling 80 % of a
//! 4000 × 3000 frame (short side about 1200 px in the image), f = 3000 px, 1000 pages per cell,
//! relative aspect error median / p95:
//!
//! | tilt | σ = 0.25 px | σ = 0.5 px | σ = 1 px | uniform ±0.5 px |
//! |---|---|---|---|---|
//! | 0° | 0.013 % / 0.041 % | 0.026 % / 0.081 % | 0.052 % / 0.163 % | 0.016 % / 0.046 % |
//! | 30° | 0.021 % / 0.061 % | 0.041 % / 0.122 % | 0.082 % / 0.244 % | 0.026 % / 0.072 % |
//! | 60° | 0.030 % / 0.091 % | 0.060 % / 0.182 % | 0.119 % / 0.364 % | 0.037 % / 0.098 % |
//!
//! The error is proportional to σ and inversely to the page's size in the image
//! (`cargo test -p docam --test rectify report_ -- --nocapture --test-threads 1` prints the full
//! tables). An aspect error ≤ 0.1 % in the p95 up to 60° thus holds for corners within ±0.5 px
//! (uniform) or Gaussian σ ≤ 0.25 px, not for Gaussian σ = 0.5 px (0.18 %), by any estimator that
//! uses only the four corners. Snapping to a paper size ([`snap`]) removes the residual error for
//! standard sizes.
//!
//! # K unknown
//! [`focal_from_page`] takes f from the perpendicularity of the page's two vanishing directions
//! (principal point at the image centre, square pixels; Zhang & He), with its uncertainty
//! propagated exactly from the corners, and refuses when it is not observable.
//! [`focal_from_pages`] fits one f to many pages from one camera, robustly. [`FocalSource`] names
//! where f came from; [`focal_prior`] is the last resort.
//!
//! With corners that carry noise (1–3 px at 1080p), [`fit_page_focal`] and [`fit_same_camera`]
//! weigh each page by how well its corners determine f (the Sampson residual of the same
//! perpendicularity), under a log-normal prior on f for photos or for 16:9 crops ([`FocalPrior`]);
//! the batch fit is robust and estimates the principal point when the pages determine it.
//!
//! ```
//! use docam::camera::{EulerZyz, Intrinsics};
//! use docam::rectify::{estimate_pose, refine_pose, snap, PageCorners, Paper, RefineOptions, DEFAULT_SNAP_TOLERANCE};
//! use nalgebra::{Vector2, Vector3};
//! // A Letter page 45° from frontal, corners measured to a fraction of a pixel.
//! let k = Intrinsics { fx: 3000.0, fy: 3000.0, skew: 0.0, cx: 1999.5, cy: 1499.5 };
//! let q = EulerZyz { phi: 2.0, theta: 45f64.to_radians(), gamma: 0.1 }.rotation();
//! let g = k.matrix() * hom::reference_plane(&q, &Vector3::new(0.05, 0.0, 2.4));
//! let aspect: f64 = 279.4 / 215.9;
//! let (a, b) = (1.0 / aspect.hypot(1.0), aspect / aspect.hypot(1.0));
//! let at = |x: f64, y: f64| hom::project(&g, &Vector2::new(x, y)).unwrap();
//! let noise = Vector2::new(0.3, -0.2);
//! let corners = PageCorners::from_report_order([at(-a, -b) + noise, at(a, -b), at(a, b) - noise, at(-a, b)])?;
//! let sec6 = estimate_pose(&corners, &k.matrix())?;
//! let refined = refine_pose(&corners, &k.matrix(), &sec6.pose, &RefineOptions::default())?;
//! assert!((sec6.pose.aspect / aspect - 1.0).abs() < 2e-3);
//! assert!((refined.pose.aspect / aspect - 1.0).abs() < 2e-3);
//! let paper = snap(refined.pose.aspect, DEFAULT_SNAP_TOLERANCE).unwrap();
//! assert_eq!((paper.paper, paper.width_mm, paper.height_mm), (Paper::Letter, 215.9, 279.4));
//! # Ok::<(), docam::rectify::RectifyError>(())
//! ```

mod corners;
mod error;
mod focal;
mod focal_fit;
mod paper_size;
mod pose;
mod refine;
mod sec6;

pub use corners::{COLLINEAR_TOLERANCE, PageCorners, start_at_topmost_side};
pub use error::RectifyError;
pub use focal::{
    DEFAULT_MAX_RELATIVE_SIGMA, FocalConstraint, FocalEstimate, FocalOptions, FocalRejection,
    FocalSource, JointFocal, JointFocalOptions, PRIOR_FOCAL_35MM, focal_constraint,
    focal_from_page, focal_from_pages, focal_prior,
};
pub use focal_fit::{
    CORNER_SIGMA_1080P, FocalFitOptions, FocalPrior, PHOTO_FOCAL_PRIOR, PageFocal, PageView,
    SharedCamera, VIDEO_FOCAL_PRIOR, corner_sigma, fit_page_focal, fit_same_camera,
};
pub use paper_size::{
    DEFAULT_SNAP_TOLERANCE, MM_PER_INCH, Paper, PaperFit, RECEIPT_MIN_ASPECT, UnknownPaper, snap,
};
pub use pose::PagePose;
pub use refine::{RefineOptions, RefinedPose, refine_pose};
pub use sec6::{EDGE_ON_TOLERANCE, Sec6Pose, estimate_pose};
