//! What a scan found and did, typed; its serialization is the JSON of `docam scan --report`
//! (fields and units in CONVENTIONS.md).

use nalgebra::Vector3;
use serde::ser::{Serialize, SerializeStruct, Serializer};

use super::{CornersSource, OrientPolicy};
use crate::camera::{EulerZyz, LensCamera};
use crate::enhance::Mode;
use crate::ocr::OcrPage;
use crate::orient::{PageOrientation, Rotation};
use crate::rectify::{FocalSource, PageCorners, PaperFit};

/// A detection below this confidence is written all the same, with [`ScanWarning::LowConfidence`].
/// Of 867 detections on generated scenes (bench/scan), 20 of the 34 below it were wrong
/// (JI < 0.95), 11 of the 833 above it.
pub const LOW_CONFIDENCE: f64 = 0.5;

/// The report of one scanned page.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanReport {
    /// The photo's name ([`super::Photo::name`]).
    pub input: Option<String>,
    /// The displayed photo's width (pixels).
    pub width: u32,
    /// The displayed photo's height (pixels).
    pub height: u32,
    /// The corners in the photo, report order (pixels), of the page as it lay there: the
    /// output's top-left corner is `corners[orientation.rotation.top_left_corner()]`.
    pub corners: PageCorners,
    /// Where the corners came from.
    pub corners_source: CornersSource,
    /// K's focal length and its source.
    pub focal: FocalReport,
    /// The lens camera used ([`super::FocalPolicy::Lens`]), scaled to the photo.
    pub camera: Option<CameraReport>,
    /// The page's aspect (height / width) as written: the paper's when snapped, else measured.
    pub aspect: f64,
    /// The page's aspect as measured, in the orientation written.
    pub measured_aspect: f64,
    /// The paper size snapped to (aspect and millimetres as written), if any.
    pub paper: Option<PaperFit>,
    /// The page's pose.
    pub plane: PlaneReport,
    /// The turn upright.
    pub orientation: OrientationReport,
    /// The page as written.
    pub output: OutputReport,
    /// The enhancement.
    pub mode: Mode,
    /// What the text recognition found, when it ran (the caller's: [`OcrReport::of`]).
    pub ocr: Option<OcrReport>,
    /// Milliseconds per stage.
    pub timing_ms: Timing,
}

/// What the text recognition ([`crate::ocr::recognize`]) found on the page.
#[derive(Debug, Clone, PartialEq)]
pub struct OcrReport {
    /// The languages asked for (Tesseract's codes joined by `+`).
    pub languages: String,
    /// The number of words recognised.
    pub words: usize,
    /// Their mean confidence (Tesseract's, 0–100); `None` without words.
    pub mean_confidence: Option<f64>,
}

impl OcrReport {
    /// The report of the words `page` recognised in `languages`.
    #[must_use]
    pub fn of(languages: &str, page: &OcrPage) -> Self {
        Self {
            languages: languages.to_owned(),
            words: page.words.len(),
            mean_confidence: page.mean_confidence(),
        }
    }
}

/// The focal length used, and where it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FocalReport {
    /// The focal length (pixels; for a camera, f_x).
    pub px: f64,
    /// The principal point (pixels, CONVENTIONS.md): the image centre, or the camera file's, or
    /// the one a same-camera batch estimated.
    pub principal_point: [f64; 2],
    /// Its source.
    pub source: FocalSource,
}

/// The lens camera a page was scanned with.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraReport {
    /// The camera file it was read from, when the caller says.
    pub file: Option<String>,
    /// The camera, K scaled to the photo ([`LensCamera::for_image`]).
    pub camera: LensCamera,
    /// The corners in the ideal pinhole image, on which the geometry was computed.
    pub undistorted_corners: PageCorners,
}

/// The plane of the page in the camera frame (Sec. 6; lengths in units of half the page's
/// diagonal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneReport {
    /// q_3, the unit normal (Eq. 99).
    pub normal: Vector3<f64>,
    /// s, the page's centre (Eq. 100–104).
    pub s: Vector3<f64>,
    /// φ, θ, γ (Eq. 105, 116), radians.
    pub angles: EulerZyz,
}

/// How the page was turned upright.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientationReport {
    /// The policy asked for.
    pub policy: OrientPolicy,
    /// The clockwise turn applied to the page as it lay in the photo.
    pub rotation: Rotation,
    /// What [`crate::orient::detect_orientation`] found; `None` with [`OrientPolicy::None`].
    pub detected: Option<PageOrientation>,
}

/// The page as written.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputReport {
    /// Where it was written, when the caller says.
    pub path: Option<String>,
    /// Width (pixels).
    pub width: u32,
    /// Height (pixels).
    pub height: u32,
    /// Resolution (dots per inch) when the page's physical size is known.
    pub dpi: Option<f64>,
}

/// Milliseconds spent per stage.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Timing {
    /// Reading and decoding the photo.
    pub decode: f64,
    /// Finding the page (0 when the corners were given).
    pub detect: f64,
    /// Choosing K, the pose, the warp, the enhancement and the turn.
    pub rectify: f64,
    /// Encoding and writing the output (the caller's).
    pub encode: f64,
    /// Recognising the text (the caller's; 0 without it).
    pub ocr: f64,
}

/// Something the caller should look at; the page was made all the same.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ScanWarning {
    /// The detector found the page with a confidence below [`LOW_CONFIDENCE`]: check its corners.
    #[error("the page was found with a low confidence ({confidence:.2}); check its corners")]
    LowConfidence {
        /// The detector's confidence.
        confidence: f64,
    },
}

fn xy(corners: &PageCorners) -> [[f64; 2]; 4] {
    corners.report_order().map(|c| [c.x, c.y])
}

fn xyz(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

#[derive(serde::Serialize)]
struct Size {
    width: u32,
    height: u32,
}

#[derive(serde::Serialize)]
struct Detection {
    confidence: f64,
}

#[derive(serde::Serialize)]
struct Focal {
    px: f64,
    principal_point: [f64; 2],
    source: &'static str,
}

#[derive(serde::Serialize)]
struct Camera<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    file: Option<&'a str>,
    camera_matrix: [[f64; 3]; 3],
    distortion_coefficients: [f64; 5],
    undistorted_corners: [[f64; 2]; 4],
}

#[derive(serde::Serialize)]
struct Paper {
    name: &'static str,
    width_mm: f64,
    height_mm: f64,
}

#[derive(serde::Serialize)]
struct Plane {
    normal: [f64; 3],
    s: [f64; 3],
    phi: f64,
    theta: f64,
    gamma: f64,
}

#[derive(serde::Serialize)]
struct Orientation {
    policy: &'static str,
    rotation: u32,
    found: bool,
    confidence: Option<f64>,
    line_ratio: Option<f64>,
    upright_score: Option<f64>,
    stem_score: Option<f64>,
    text_lines: Option<usize>,
}

#[derive(serde::Serialize)]
struct Ocr<'a> {
    languages: &'a str,
    words: usize,
    mean_confidence: Option<f64>,
}

#[derive(serde::Serialize)]
struct Output<'a> {
    #[serde(skip_serializing_if = "Option::is_none")]
    path: Option<&'a str>,
    width: u32,
    height: u32,
    dpi: Option<f64>,
    top_left_corner: usize,
}

impl Serialize for ScanReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("ScanReport", 16)?;
        if let Some(input) = &self.input {
            s.serialize_field("input", input)?;
        } else {
            s.skip_field("input")?;
        }
        s.serialize_field(
            "image",
            &Size {
                width: self.width,
                height: self.height,
            },
        )?;
        s.serialize_field("corners", &xy(&self.corners))?;
        s.serialize_field("corners_source", self.corners_source.name())?;
        let detection = self
            .corners_source
            .confidence()
            .map(|confidence| Detection { confidence });
        s.serialize_field("detection", &detection)?;
        s.serialize_field(
            "focal",
            &Focal {
                px: self.focal.px,
                principal_point: self.focal.principal_point,
                source: self.focal.source.name(),
            },
        )?;
        let camera = self.camera.as_ref().map(|c| {
            let k = c.camera.intrinsics.matrix();
            Camera {
                file: c.file.as_deref(),
                camera_matrix: std::array::from_fn(|r| std::array::from_fn(|col| k[(r, col)])),
                distortion_coefficients: c.camera.distortion.to_array(),
                undistorted_corners: xy(&c.undistorted_corners),
            }
        });
        s.serialize_field("camera", &camera)?;
        s.serialize_field("aspect", &self.aspect)?;
        s.serialize_field("measured_aspect", &self.measured_aspect)?;
        let paper = self.paper.map(|p| Paper {
            name: p.paper.name(),
            width_mm: p.width_mm,
            height_mm: p.height_mm,
        });
        s.serialize_field("paper", &paper)?;
        s.serialize_field(
            "plane",
            &Plane {
                normal: xyz(&self.plane.normal),
                s: xyz(&self.plane.s),
                phi: self.plane.angles.phi,
                theta: self.plane.angles.theta,
                gamma: self.plane.angles.gamma,
            },
        )?;
        let o = &self.orientation;
        let detected = o.detected;
        s.serialize_field(
            "orientation",
            &Orientation {
                policy: o.policy.name(),
                rotation: o.rotation.degrees(),
                found: detected.is_some_and(|d| d.rotation.is_some()),
                confidence: detected.map(|d| d.confidence),
                line_ratio: detected.map(|d| d.line_ratio),
                upright_score: detected.map(|d| d.upright_score),
                stem_score: detected.map(|d| d.stem_score),
                text_lines: detected.map(|d| d.text_lines),
            },
        )?;
        s.serialize_field(
            "output",
            &Output {
                path: self.output.path.as_deref(),
                width: self.output.width,
                height: self.output.height,
                dpi: self.output.dpi,
                top_left_corner: o.rotation.top_left_corner(),
            },
        )?;
        s.serialize_field("mode", self.mode.name())?;
        let ocr = self.ocr.as_ref().map(|o| Ocr {
            languages: &o.languages,
            words: o.words,
            mean_confidence: o.mean_confidence,
        });
        s.serialize_field("ocr", &ocr)?;
        s.serialize_field("timing_ms", &self.timing_ms)?;
        s.end()
    }
}
