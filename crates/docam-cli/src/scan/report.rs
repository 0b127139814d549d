//! The JSON report of `docam scan --report FILE.json`: an array with one object per input, in
//! input order, with the fields of DESIGN.md; an input that failed has `input` and `error` only.
//!
//! `corners` are always in the photo, TL, TR, BR, BL of the page as it lay there (its top the side
//! nearest the top of the photo); `orientation.rotation` is the clockwise turn applied to that
//! page to make its text upright, so the output's top-left corner is
//! `corners[output.top_left_corner]` and its corners follow clockwise from it. `aspect`,
//! `measured_aspect`, `paper` and `output` describe the output as written (turned).

use docam::enhance::Mode;
use docam::scan::{FocalPolicy, OrientPolicy, PageScan};
use serde::Serialize;

/// One input's entry.
#[derive(Serialize)]
#[serde(untagged)]
pub enum Entry {
    /// A page that was scanned.
    Scanned(Box<PageReport>),
    /// An input that failed, and why.
    Failed {
        /// The input as given.
        input: String,
        /// The error.
        error: String,
    },
}

/// The report of a scanned page.
#[derive(Serialize)]
pub struct PageReport {
    input: String,
    image: Size,
    corners: [[f64; 2]; 4],
    corners_source: &'static str,
    detection: Option<Detection>,
    focal: Focal,
    camera: Option<CameraUsed>,
    aspect: f64,
    measured_aspect: f64,
    paper: Option<Paper>,
    plane: Plane,
    orientation: OrientationReport,
    output: Output,
    mode: &'static str,
    timing_ms: Timing,
}

#[derive(Serialize)]
struct Size {
    width: u32,
    height: u32,
}

#[derive(Serialize)]
struct Detection {
    confidence: f64,
}

#[derive(Serialize)]
struct Focal {
    px: f64,
    source: &'static str,
}

/// The camera file used (`--camera`): its path, the K and distortion applied to this photo (K
/// scaled to its size) and the corners undistorted for the geometry.
#[derive(Serialize)]
struct CameraUsed {
    file: String,
    camera_matrix: [[f64; 3]; 3],
    distortion_coefficients: [f64; 5],
    undistorted_corners: Option<[[f64; 2]; 4]>,
}

#[derive(Serialize)]
struct Paper {
    name: &'static str,
    width_mm: f64,
    height_mm: f64,
}

#[derive(Serialize)]
struct Plane {
    normal: [f64; 3],
    s: [f64; 3],
    phi: f64,
    theta: f64,
    gamma: f64,
}

/// `--orient`: the policy, the turn applied (clockwise degrees) and what the detector found
/// (`confidence` and the evidence are null with `--orient none`; `found` is false when the page had
/// not enough text to tell, and nothing was turned).
#[derive(Serialize)]
struct OrientationReport {
    policy: &'static str,
    rotation: u32,
    found: bool,
    confidence: Option<f64>,
    line_ratio: Option<f64>,
    upright_score: Option<f64>,
    stem_score: Option<f64>,
    text_lines: Option<usize>,
}

#[derive(Serialize)]
struct Output {
    path: String,
    width: u32,
    height: u32,
    dpi: Option<f64>,
    top_left_corner: usize,
}

/// Milliseconds spent per stage.
#[derive(Serialize, Default, Clone, Copy)]
pub struct Timing {
    /// Reading and decoding the photo.
    pub decode: f64,
    /// Finding the page (0 when the corners were given).
    pub detect: f64,
    /// Choosing K, the pose, the warp and the enhancement.
    pub rectify: f64,
    /// Encoding and writing the output.
    pub encode: f64,
}

/// Where the corners came from: the detector (with its confidence) or the user.
pub enum CornersSource {
    /// Found by the page detector, with its confidence in [0, 1].
    Detected(f64),
    /// Given with `--corners` or `--corners-from`.
    Given,
}

impl PageReport {
    /// The detector's confidence, when the detector found the corners.
    pub fn detection_confidence(&self) -> Option<f64> {
        self.detection.as_ref().map(|d| d.confidence)
    }

    /// The report of `scan` of the input `input` (a photo of `width × height` displayed pixels),
    /// enhanced by `mode`, turned by `orient`, written to `output`; `camera` is the camera file's
    /// path and the policy made of it.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        input: &str,
        (width, height): (u32, u32),
        scan: &PageScan,
        (mode, orient): (Mode, OrientPolicy),
        source: &CornersSource,
        camera: Option<(&str, FocalPolicy)>,
        output: &str,
        timing: Timing,
    ) -> Self {
        let (corners_source, detection) = match *source {
            CornersSource::Detected(confidence) => ("detected", Some(Detection { confidence })),
            CornersSource::Given => ("given", None),
        };
        let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        let camera = match camera {
            Some((path, FocalPolicy::Lens(lens))) => {
                let k = lens.intrinsics.matrix();
                Some(CameraUsed {
                    file: path.to_owned(),
                    camera_matrix: std::array::from_fn(|r| std::array::from_fn(|c| k[(r, c)])),
                    distortion_coefficients: lens.distortion.to_array(),
                    undistorted_corners: scan.undistorted_corners.map(|c| c.map(|p| [p.x, p.y])),
                })
            }
            _ => None,
        };
        Self {
            input: input.to_owned(),
            image: Size { width, height },
            corners: scan.corners.map(|c| [c.x, c.y]),
            corners_source,
            detection,
            focal: Focal {
                px: scan.focal.px,
                source: scan.focal.source.name(),
            },
            camera,
            aspect: scan.paper.map_or(scan.measured_aspect, |p| p.aspect),
            measured_aspect: scan.measured_aspect,
            paper: scan.paper.map(|p| Paper {
                name: p.paper.name(),
                width_mm: p.width_mm,
                height_mm: p.height_mm,
            }),
            plane: Plane {
                normal: v3(&scan.plane.normal),
                s: v3(&scan.plane.s),
                phi: scan.plane.angles.phi,
                theta: scan.plane.angles.theta,
                gamma: scan.plane.angles.gamma,
            },
            orientation: OrientationReport {
                policy: match orient {
                    OrientPolicy::Auto => "auto",
                    OrientPolicy::None => "none",
                },
                rotation: scan.rotation.degrees(),
                found: scan.orientation.is_some_and(|o| o.rotation.is_some()),
                confidence: scan.orientation.map(|o| o.confidence),
                line_ratio: scan.orientation.map(|o| o.line_ratio),
                upright_score: scan.orientation.map(|o| o.upright_score),
                stem_score: scan.orientation.map(|o| o.stem_score),
                text_lines: scan.orientation.map(|o| o.text_lines),
            },
            output: Output {
                path: output.to_owned(),
                width: scan.page.width(),
                height: scan.page.height(),
                dpi: scan.dpi,
                top_left_corner: scan.rotation.top_left_corner(),
            },
            mode: mode.name(),
            timing_ms: timing,
        }
    }
}
