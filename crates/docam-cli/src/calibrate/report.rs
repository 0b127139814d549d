//! The JSON report of `docam calibrate --report FILE.json`: one object.
//!
//! ```text
//! {
//!   "images": [                        one entry per input, in the order given: an image, a Zhang
//!     { "path": "left00.jpg",          data file, or a view of the --points file ("view 1", …)
//!       "found": true,                 a board was found (false: skipped, see "error")
//!       "corners": [[x, y], …],        its corners, pixels, in the calibration's order ([] when not found)
//!       "rms_px": 0.18,                RMS reprojection error of this view, pixels (null when not found)
//!       "tilt_deg": 12.3,              angle between the board's normal and the optical axis (null when not found)
//!       "outlier": false,              flagged as fitting much worse than the others
//!       "error": "…" }                 why it was skipped (only when not found)
//!   ],
//!   "board": { "columns": 9, "rows": 6, "square": 0.025 },   images only (null otherwise)
//!   "image_size": { "width": 640, "height": 480 },
//!   "model": "k1k2",                   the distortion model estimated
//!   "skew": false,                     whether the skew was estimated
//!   "camera": { "fx", "fy", "skew", "cx", "cy" (pixels), "k1", "k2", "p1", "p2", "k3" (OpenCV's
//!               order), "width", "height" },
//!   "std_dev": { "fx", "fy", "skew", "cx", "cy", "k1", "k2", "p1", "p2", "k3" }: 1σ, in the
//!               parameter's unit; null when fixed or not estimated,
//!   "rms_px": 0.337,                   RMS reprojection error over all points, pixels
//!   "points": 245,                     points used
//!   "cross_validation_px": 3.2,        split-half cross-validation, RMS pixels (null when too few views)
//!   "cross_validation_max_px": 8.1,    its largest distance, pixels (null likewise)
//!   "warnings": ["…"],                 each in plain words
//!   "iterations": 12,                  Levenberg–Marquardt iterations
//!   "timing_ms": { "read": …, "detect": …, "calibrate": …, "total": … }
//! }
//! ```

use docam::calib::{Calibration, DistortionModel};
use serde::Serialize;

use super::Input;

/// The whole report.
#[derive(Serialize)]
pub struct Report {
    images: Vec<ImageEntry>,
    board: Option<Board>,
    image_size: Size,
    model: &'static str,
    skew: bool,
    camera: Camera,
    std_dev: StdDev,
    rms_px: f64,
    points: usize,
    cross_validation_px: Option<f64>,
    cross_validation_max_px: Option<f64>,
    warnings: Vec<String>,
    iterations: usize,
    timing_ms: Timing,
}

#[derive(Serialize)]
struct ImageEntry {
    path: String,
    found: bool,
    corners: Vec<[f64; 2]>,
    rms_px: Option<f64>,
    tilt_deg: Option<f64>,
    outlier: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
}

/// The chessboard of an image calibration.
#[derive(Serialize, Clone, Copy)]
pub struct Board {
    /// Inner corners per row.
    pub columns: u32,
    /// Inner corners per column.
    pub rows: u32,
    /// Side of a square (the unit of the poses).
    pub square: f64,
}

#[derive(Serialize)]
struct Size {
    width: u32,
    height: u32,
}

#[derive(Serialize)]
struct Camera {
    fx: f64,
    fy: f64,
    skew: f64,
    cx: f64,
    cy: f64,
    k1: f64,
    k2: f64,
    p1: f64,
    p2: f64,
    k3: f64,
    width: u32,
    height: u32,
}

#[derive(Serialize)]
struct StdDev {
    fx: Option<f64>,
    fy: Option<f64>,
    skew: Option<f64>,
    cx: Option<f64>,
    cy: Option<f64>,
    k1: Option<f64>,
    k2: Option<f64>,
    p1: Option<f64>,
    p2: Option<f64>,
    k3: Option<f64>,
}

/// Milliseconds spent per stage.
#[derive(Serialize, Default, Clone, Copy)]
pub struct Timing {
    /// Reading and decoding the inputs.
    pub read: f64,
    /// Finding the boards (0 for corner files).
    pub detect: f64,
    /// The calibration (closed form, refinement, statistics, cross-validation).
    pub calibrate: f64,
    /// The whole command.
    pub total: f64,
}

impl Report {
    /// The report of `calibration` made from the views of `inputs` (those with a view index).
    pub fn new(
        inputs: &[Input],
        board: Option<Board>,
        model: DistortionModel,
        skew: bool,
        calibration: &Calibration,
        timing: Timing,
    ) -> Self {
        let images = inputs
            .iter()
            .map(|input| {
                let view = input.view.and_then(|v| calibration.views.get(v));
                ImageEntry {
                    path: input.name.clone(),
                    found: input.view.is_some(),
                    corners: input.corners.iter().map(|c| [c.x, c.y]).collect(),
                    rms_px: view.map(|v| v.rms_px),
                    tilt_deg: view.map(|v| v.tilt_deg),
                    outlier: view.is_some_and(|v| v.outlier),
                    error: input.error.clone(),
                }
            })
            .collect();
        let cam = &calibration.camera;
        let (k, d) = (&cam.intrinsics, &cam.distortion);
        let s = &calibration.std_dev;
        Self {
            images,
            board,
            image_size: Size {
                width: cam.width,
                height: cam.height,
            },
            model: model.name(),
            skew,
            camera: Camera {
                fx: k.fx,
                fy: k.fy,
                skew: k.skew,
                cx: k.cx,
                cy: k.cy,
                k1: d.k1,
                k2: d.k2,
                p1: d.p1,
                p2: d.p2,
                k3: d.k3,
                width: cam.width,
                height: cam.height,
            },
            std_dev: StdDev {
                fx: s.fx,
                fy: s.fy,
                skew: s.skew,
                cx: s.cx,
                cy: s.cy,
                k1: s.k1,
                k2: s.k2,
                p1: s.p1,
                p2: s.p2,
                k3: s.k3,
            },
            rms_px: calibration.rms_px,
            points: inputs
                .iter()
                .filter(|i| i.view.is_some())
                .map(|i| i.corners.len())
                .sum(),
            cross_validation_px: calibration.cross_validation_px,
            cross_validation_max_px: calibration.cross_validation_max_px,
            warnings: calibration
                .warnings
                .iter()
                .map(ToString::to_string)
                .collect(),
            iterations: calibration.iterations,
            timing_ms: timing,
        }
    }
}
