//! Camera calibration from views of a planar target: the closed form of the paper's App. B
//! (intrinsics from homographies, Eq. 136–147; poses, Eq. 151–154), then a Levenberg–Marquardt
//! refinement of intrinsics, lens distortion and every view's pose on the reprojection error
//! (Zhang, "A flexible new technique for camera calibration", IEEE TPAMI 22(11), 2000), with the
//! statistics a user needs to trust the result: per-parameter standard deviations, per-view RMS,
//! outlier views, a split-half cross-validation figure and plain warnings.
//!
//! | paper | equation | item |
//! |---|---|---|
//! | 𝒱_ij\[G\] | Eq. 139 | [`closed_form::bilinear_row`] |
//! | V\[G\] | Eq. 142 | [`closed_form::constraint_matrix`] |
//! | 𝕍 | Eq. 144 | [`closed_form::stacked_system`] |
//! | w̃ from 𝕍 w = 0 by SVD | Eq. 143 | [`closed_form::solve_w`] |
//! | sign of W̃ (CONVENTIONS.md, pitfalls) | Eq. 145 | [`closed_form::normalize_sign`] |
//! | K from W̃ | Eq. 147 | [`closed_form::intrinsics_from_w`], [`closed_form::intrinsics_from_w_as_printed`] |
//! | all of B.1 | Eq. 138–147 | [`closed_form()`] |
//! | f, τ from K | Eq. 148–150 | [`crate::camera::focal_from_k`], [`crate::camera::physical_from_k`] |
//! | R, t of a view | Eq. 151–154 | [`closed_form::pose_from_homography`] |
//!
//! Conventions: board points are on the plane Z = 0 in any length unit (the translations are in
//! that unit); image points are pixels (CONVENTIONS.md: x right, y down, (0, 0) the centre of the
//! top-left pixel). A view's pose maps the board to the camera: p_c = R p + t (Zhang's and
//! OpenCV's convention; [`ViewResult::extrinsics`] gives the paper's camera pose, Eq. 81).
//!
//! ```
//! use docam::calib::{calibrate, CalibrationOptions, DistortionModel, PlanarView};
//! use docam::camera::{Distortion, Intrinsics, LensCamera};
//! use nalgebra::{Rotation3, Vector2, Vector3};
//! let truth = LensCamera {
//!     intrinsics: Intrinsics { fx: 800.0, fy: 790.0, skew: 0.0, cx: 322.0, cy: 238.0 },
//!     distortion: Distortion::radial(-0.2, 0.05),
//!     width: 640,
//!     height: 480,
//! };
//! let board: Vec<Vector2<f64>> =
//!     (0..48).map(|k| Vector2::new(f64::from(k % 8) * 0.03, f64::from(k / 8) * 0.03)).collect();
//! let views: Vec<PlanarView> = [(0.4, 0.1, 0.0), (-0.3, 0.35, 0.5), (0.1, -0.45, -0.3), (0.5, 0.4, 1.0)]
//!     .iter()
//!     .map(|&(a, b, c)| {
//!         let r = Rotation3::from_euler_angles(a, b, c);
//!         let t = Vector3::new(-0.1, -0.08, 0.5);
//!         let image = board.iter().map(|p| {
//!             let q = r * Vector3::new(p.x, p.y, 0.0) + t;
//!             truth.normalized_to_pixel(&Vector2::new(q.x / q.z, q.y / q.z))
//!         }).collect();
//!         PlanarView { board: board.clone(), image }
//!     })
//!     .collect();
//! let options = CalibrationOptions { model: DistortionModel::K1K2, ..CalibrationOptions::default() };
//! let result = calibrate(&views, 640, 480, &options)?;
//! assert!((result.camera.intrinsics.fx - 800.0).abs() < 1e-6);
//! assert!((result.camera.distortion.k1 + 0.2).abs() < 1e-8);
//! assert!(result.rms_px < 1e-8);
//! # Ok::<(), docam::calib::CalibError>(())
//! ```

mod calibrate;
pub mod closed_form;
mod error;
mod lm;
pub mod points_file;
mod types;
pub mod zhang;

pub use calibrate::calibrate;
pub use closed_form::closed_form;
pub use error::CalibError;
pub use types::{
    CalibWarning, Calibration, CalibrationOptions, DistortionModel, ParameterStdDev, PlanarView,
    ViewResult,
};
