//! The inputs, options and results of [`calibrate`](fn@super::calibrate).

use std::fmt;
use std::str::FromStr;

use nalgebra::{Rotation3, Vector2, Vector3};

use crate::camera::{Extrinsics, LensCamera, rodrigues_from_rotation};

/// One view of the planar target: `board` are points of the plane Z = 0 (any length unit),
/// `image` where they are seen (pixels), in the same order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanarView {
    /// Points of the target on its plane Z = 0 (length units of the caller's choice).
    pub board: Vec<Vector2<f64>>,
    /// Their observed pixels.
    pub image: Vec<Vector2<f64>>,
}

/// Which lens distortion terms are estimated (see [`crate::camera::Distortion`]); the others are
/// held at zero. CLI names: `none`, `k1`, `k1k2`, `k1k2p1p2`, `k1k2p1p2k3`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DistortionModel {
    /// The pinhole camera, no distortion.
    None,
    /// Radial k1.
    K1,
    /// Radial k1, k2: Zhang's model (the default).
    #[default]
    K1K2,
    /// Radial k1, k2 and tangential p1, p2.
    K1K2P1P2,
    /// OpenCV's five coefficients k1, k2, p1, p2, k3.
    K1K2P1P2K3,
}

impl DistortionModel {
    /// Every model, simplest first.
    pub const ALL: [DistortionModel; 5] = [
        DistortionModel::None,
        DistortionModel::K1,
        DistortionModel::K1K2,
        DistortionModel::K1K2P1P2,
        DistortionModel::K1K2P1P2K3,
    ];

    /// The CLI name (`k1k2`, …).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            DistortionModel::None => "none",
            DistortionModel::K1 => "k1",
            DistortionModel::K1K2 => "k1k2",
            DistortionModel::K1K2P1P2 => "k1k2p1p2",
            DistortionModel::K1K2P1P2K3 => "k1k2p1p2k3",
        }
    }

    /// The estimated terms, as indices in OpenCV's order (0 = k1, 1 = k2, 2 = p1, 3 = p2, 4 = k3).
    #[must_use]
    pub fn terms(self) -> &'static [usize] {
        match self {
            DistortionModel::None => &[],
            DistortionModel::K1 => &[0],
            DistortionModel::K1K2 => &[0, 1],
            DistortionModel::K1K2P1P2 => &[0, 1, 2, 3],
            DistortionModel::K1K2P1P2K3 => &[0, 1, 2, 3, 4],
        }
    }
}

impl fmt::Display for DistortionModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for DistortionModel {
    type Err = String;

    /// Parses a CLI name (case-insensitive).
    ///
    /// ```
    /// use docam::calib::DistortionModel;
    /// assert_eq!("k1k2p1p2".parse::<DistortionModel>(), Ok(DistortionModel::K1K2P1P2));
    /// assert!("k4".parse::<DistortionModel>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        DistortionModel::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| {
                format!("unknown distortion model `{s}` (expected none, k1, k1k2, k1k2p1p2 or k1k2p1p2k3)")
            })
    }
}

/// Options of [`calibrate`](fn@super::calibrate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrationOptions {
    /// Distortion terms to estimate (default [`DistortionModel::K1K2`], Zhang's model: k3 and
    /// tangential terms are rarely determined by a handful of views).
    pub model: DistortionModel,
    /// Estimate the skew (default false: skew = 0, as for nearly every sensor; Zhang's own
    /// figures include it).
    pub skew: bool,
    /// Hold the principal point at the image centre ((W − 1)/2, (H − 1)/2) (default false).
    pub fix_principal_point: bool,
    /// Hold fy / fx at [`CalibrationOptions::aspect_ratio`] (default false).
    pub fix_aspect_ratio: bool,
    /// The fy / fx held with `fix_aspect_ratio` (default 1, square pixels).
    pub aspect_ratio: f64,
    /// Maximum Levenberg–Marquardt iterations (damped solves; default 100).
    pub max_iterations: usize,
    /// Relative cost decrease below which the refinement stops (default 1e-12).
    pub tolerance: f64,
    /// Compute the split-half cross-validation (two more calibrations; default true).
    pub cross_validate: bool,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        CalibrationOptions {
            model: DistortionModel::K1K2,
            skew: false,
            fix_principal_point: false,
            fix_aspect_ratio: false,
            aspect_ratio: 1.0,
            max_iterations: 100,
            tolerance: 1e-12,
            cross_validate: true,
        }
    }
}

/// Standard deviations (1σ) of the camera parameters at the optimum: σ² = s² ((JᵀJ)^-1)_ii with
/// s² = SSR / (2N − p) (N points, p free parameters including 6 per view). Units of the
/// parameter (pixels for fx … cy, none for the distortion terms). `None` when the parameter is
/// fixed or not estimated (a fixed aspect ratio makes σ_fy = a σ_fx).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ParameterStdDev {
    /// σ of fx (pixels).
    pub fx: Option<f64>,
    /// σ of fy (pixels).
    pub fy: Option<f64>,
    /// σ of the skew (pixels).
    pub skew: Option<f64>,
    /// σ of cx (pixels).
    pub cx: Option<f64>,
    /// σ of cy (pixels).
    pub cy: Option<f64>,
    /// σ of k1.
    pub k1: Option<f64>,
    /// σ of k2.
    pub k2: Option<f64>,
    /// σ of p1.
    pub p1: Option<f64>,
    /// σ of p2.
    pub p2: Option<f64>,
    /// σ of k3.
    pub k3: Option<f64>,
}

impl ParameterStdDev {
    /// (name, σ) in the order fx, fy, skew, cx, cy, k1, k2, p1, p2, k3.
    #[must_use]
    pub fn entries(&self) -> [(&'static str, Option<f64>); 10] {
        [
            ("fx", self.fx),
            ("fy", self.fy),
            ("skew", self.skew),
            ("cx", self.cx),
            ("cy", self.cy),
            ("k1", self.k1),
            ("k2", self.k2),
            ("p1", self.p1),
            ("p2", self.p2),
            ("k3", self.k3),
        ]
    }

    pub(crate) fn from_array(s: [Option<f64>; 10]) -> Self {
        let [fx, fy, skew, cx, cy, k1, k2, p1, p2, k3] = s;
        ParameterStdDev {
            fx,
            fy,
            skew,
            cx,
            cy,
            k1,
            k2,
            p1,
            p2,
            k3,
        }
    }
}

/// The refined pose of one view and how well it fits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewResult {
    /// R of p_c = R p + t, board → camera.
    pub rotation: Rotation3<f64>,
    /// t of p_c = R p + t (board length units): the board's origin in the camera frame.
    pub translation: Vector3<f64>,
    /// RMS reprojection error of the view's points, √(Σ‖r‖² / n) (pixels).
    pub rms_px: f64,
    /// The angle between the board's normal and the optical axis (degrees).
    pub tilt_deg: f64,
    /// Flagged as an outlier: RMS above 3 × the median view RMS and above 0.1 px (needs ≥ 3
    /// views).
    pub outlier: bool,
}

impl ViewResult {
    /// The Rodrigues vector (angle · axis, radians) of [`ViewResult::rotation`].
    #[must_use]
    pub fn rodrigues(&self) -> Vector3<f64> {
        rodrigues_from_rotation(&self.rotation)
    }

    /// Where `camera` sees the board point `p` (plane Z = 0, board units) from this view: the
    /// pixel of the calibrated model (distortion included). `None` when the point is not in front
    /// of the camera.
    ///
    /// ```
    /// use docam::calib::ViewResult;
    /// use docam::camera::{Distortion, Intrinsics, LensCamera};
    /// use nalgebra::{Rotation3, Vector2, Vector3};
    /// let camera = LensCamera {
    ///     intrinsics: Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 },
    ///     distortion: Distortion::default(), width: 640, height: 480,
    /// };
    /// let view = ViewResult { rotation: Rotation3::identity(), translation: Vector3::new(0.0, 0.0, 2.0),
    ///                         rms_px: 0.0, tilt_deg: 0.0, outlier: false };
    /// assert_eq!(view.project(&camera, &Vector2::new(0.5, 0.0)), Some(Vector2::new(520.0, 240.0)));
    /// ```
    #[must_use]
    pub fn project(&self, camera: &LensCamera, p: &Vector2<f64>) -> Option<Vector2<f64>> {
        let q = self.rotation * Vector3::new(p.x, p.y, 0.0) + self.translation;
        (q.z > 0.0).then(|| camera.normalized_to_pixel(&Vector2::new(q.x / q.z, q.y / q.z)))
    }

    /// The camera pose in the paper's convention (Eq. 81, board frame = world): orientation
    /// Rᵀ, position −Rᵀ t.
    #[must_use]
    pub fn extrinsics(&self) -> Extrinsics {
        let r_t = self.rotation.inverse();
        Extrinsics::new(r_t, -(r_t * self.translation))
    }
}

/// Something about the views or the result a user should know; [`fmt::Display`] says it plainly,
/// with a suggestion.
#[derive(Debug, Clone, PartialEq)]
pub enum CalibWarning {
    /// The closed form of App. B found no intrinsics (W̃ not definite, or the views do not
    /// determine it): the refinement started from the principal point at the image centre and
    /// focal lengths alone. A sign of weak views.
    ClosedFormFailed {
        /// The closed form's error.
        reason: String,
    },
    /// Fewer views than recommended: with the minimum (2 with zero skew, 3 with skew) the closed
    /// form has no redundancy; one more is recommended, ten or more are usual.
    TooFewViews {
        /// Views given.
        views: usize,
        /// Views recommended at least.
        recommended: usize,
    },
    /// Every board is nearly parallel to the image plane (largest tilt below 10°): the focal
    /// length is then confounded with the distance.
    TooFrontal {
        /// The largest tilt of a board (degrees).
        max_tilt_deg: f64,
    },
    /// All boards have nearly the same orientation (their normals within 10° of each other):
    /// parallel boards add no constraint on the intrinsics (Zhang, Sec. 3.1).
    ViewsAlike {
        /// The largest angle between two boards' normals (degrees).
        max_difference_deg: f64,
    },
    /// A parameter the views do not determine well. `relative_sigma` is σ / fx for fx, fy (via
    /// its own value), cx, cy and skew (σ as a fraction of the focal length, flagged above 1 %),
    /// and σ / |value| for a distortion term (flagged above 0.5 when, also, 1σ of the whole
    /// distortion model — all its terms, with their correlations — at the image's farthest
    /// corner exceeds 0.5 px).
    PoorlyDetermined {
        /// The parameter (`fx`, `fy`, `skew`, `cx`, `cy`, `k1`, `k2`, `p1`, `p2`, `k3`).
        parameter: &'static str,
        /// Its σ relative to its scale, as above.
        relative_sigma: f64,
    },
    /// The split-half cross-validation differs by more than 1 px RMS and more than 3 × the
    /// overall RMS: the two halves of the views give different cameras, so the whole set
    /// probably does not pin the camera down either.
    HalvesDisagree {
        /// [`Calibration::cross_validation_px`].
        rms_px: f64,
    },
    /// Views whose RMS is far above the others' (see [`ViewResult::outlier`]).
    OutlierViews {
        /// The views (numbered from 0).
        views: Vec<usize>,
    },
    /// The refinement stopped at the iteration limit before converging.
    NotConverged {
        /// Iterations performed.
        iterations: usize,
    },
}

impl fmt::Display for CalibWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CalibWarning::ClosedFormFailed { reason } => write!(
                f,
                "the closed-form solution failed ({reason}); the refinement started from the image centre \
                 instead: the views are weak, add tilted views"
            ),
            CalibWarning::TooFewViews { views, recommended } => write!(
                f,
                "only {views} views: the calibration has little redundancy; use at least {recommended}, \
                 better 10 or more"
            ),
            CalibWarning::TooFrontal { max_tilt_deg } => write!(
                f,
                "all boards face the camera (largest tilt {max_tilt_deg:.1}°): the focal length is poorly \
                 determined; add views with the board tilted 20–45°"
            ),
            CalibWarning::ViewsAlike { max_difference_deg } => write!(
                f,
                "all boards have nearly the same orientation (normals within {max_difference_deg:.1}°): add \
                 views tilted in different directions"
            ),
            CalibWarning::PoorlyDetermined {
                parameter,
                relative_sigma,
            } => {
                let hint = if matches!(*parameter, "k1" | "k2" | "p1" | "p2" | "k3") {
                    "choose a simpler distortion model (fewer terms) or add views that fill the image corners"
                } else {
                    "add tilted views, or fix the principal point / aspect ratio"
                };
                write!(
                    f,
                    "{parameter} is poorly determined (relative σ {relative_sigma:.3}): {hint}"
                )
            }
            CalibWarning::HalvesDisagree { rms_px } => write!(
                f,
                "calibrations on two halves of the views disagree by {rms_px:.2} px RMS over the image: add \
                 views (tilted, covering the whole image) or choose a simpler distortion model"
            ),
            CalibWarning::OutlierViews { views } => write!(
                f,
                "views {views:?} fit much worse than the others: check their corners, or leave them out"
            ),
            CalibWarning::NotConverged { iterations } => write!(
                f,
                "the refinement did not converge in {iterations} iterations: raise the limit or check the views"
            ),
        }
    }
}

/// The result of [`calibrate`](fn@super::calibrate).
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// K (pixels), distortion and the image size.
    pub camera: LensCamera,
    /// σ of every estimated parameter.
    pub std_dev: ParameterStdDev,
    /// Per view: pose, RMS, outlier flag, in the order given.
    pub views: Vec<ViewResult>,
    /// RMS reprojection error over all points, √(Σ‖r‖² / N) (pixels).
    pub rms_px: f64,
    /// Split-half cross-validation: the views are split into even- and odd-numbered halves, each
    /// calibrated alone, and the two cameras project the rays of a 16 × 12 grid of pixels over the
    /// image (rays of the full calibration); this is the RMS distance between their projections
    /// (pixels), after the rotation between the two camera frames that best aligns them (a camera
    /// frame is defined only through the board poses). `None` when a half has fewer views than the closed form needs, when a half fails,
    /// or when not asked for.
    pub cross_validation_px: Option<f64>,
    /// The largest distance of that comparison (pixels).
    pub cross_validation_max_px: Option<f64>,
    /// Warnings, in the order of [`CalibWarning`]'s variants.
    pub warnings: Vec<CalibWarning>,
    /// Levenberg–Marquardt iterations (damped solves) performed.
    pub iterations: usize,
}
