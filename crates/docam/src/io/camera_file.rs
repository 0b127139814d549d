//! Camera files: a calibrated [`LensCamera`] (K in pixels, distortion k1, k2, p1, p2, k3 and the
//! image size) read from and written to docam's JSON, OpenCV FileStorage YAML and ROS
//! camera_info YAML.
//!
//! # Layouts
//! **docam JSON** ([`CameraFileFormat::Json`]):
//! ```json
//! {
//!   "image_width": 640,
//!   "image_height": 480,
//!   "camera_matrix": [[800.0, 0.0, 320.0], [0.0, 800.0, 240.0], [0.0, 0.0, 1.0]],
//!   "distortion_coefficients": [-0.28, 0.07, 0.001, -0.0005, 0.0],
//!   "camera_name": "webcam", "model": "k1k2p1p2k3", "rms_px": 0.21, "views": 12,
//!   "calibration_time": "2026-12-12T08:00:00Z"
//! }
//! ```
//! `camera_matrix` (row-major, pixels, DESIGN.md's pixel convention), `image_width` and
//! `image_height` are required; `distortion_coefficients` (OpenCV's order, 0 to 5 numbers, missing
//! ones zero) defaults to none; the rest is optional [`CameraMetadata`]. The minimal file docam
//! 0.1's `scan --camera` read (`camera_matrix`, `image_width`, `image_height`) is such a file.
//! OpenCV's FileStorage JSON (`{"camera_matrix": {"type_id": "opencv-matrix", "rows": 3, ...}}`)
//! reads too.
//!
//! **OpenCV FileStorage YAML** ([`CameraFileFormat::OpenCvYaml`]), as `cv::FileStorage` and
//! OpenCV's calibration sample write it: `%YAML:1.0` (OpenCV ≤ 4; docam writes this header, which
//! OpenCV 5.1 reads) or `%YAML 1.2` (OpenCV 5), `image_width`, `image_height`,
//! `camera_matrix: !!opencv-matrix` {rows: 3, cols: 3, dt: d, data: [...]},
//! `distortion_coefficients: !!opencv-matrix` (1×n or n×1), and optionally `calibration_time`,
//! `nr_of_frames` and `avg_reprojection_error`; other keys (per-view errors, extrinsics, image
//! points, flags) are read past. Block or flow style, data lists over any number of lines.
//!
//! **ROS camera_info YAML** ([`CameraFileFormat::RosYaml`]), as ROS's camera_calibration and
//! camera_calibration_parsers write it: `image_width`, `image_height`, `camera_name`,
//! `camera_matrix` {rows, cols, data}, `distortion_model: plumb_bob`, `distortion_coefficients`
//! {rows, cols, data}, `rectification_matrix`, `projection_matrix`. docam writes R = I and
//! P = [K | 0] (a monocular camera whose rectified image keeps K); on reading, K comes from
//! `camera_matrix` and R and P are not used.
//!
//! # Reading
//! The format is told from the contents, never from the file name ([`CameraFileFormat::sniff`]):
//! a text starting with `{` is JSON; a `%YAML` directive or an `!!opencv-matrix` camera matrix is
//! OpenCV; other YAML is ROS. JSON is read by serde_json, YAML by saphyr-parser (maintained,
//! YAML 1.2, safe Rust), with OpenCV's `%YAML:1.0` line and its flow style's `key:value` handled
//! on top; every error names its line and the problem.
//! Distortion: 4 or 5 coefficients (OpenCV's 8, 12 and 14 too when all beyond the fifth are zero —
//! the rational and thin-prism terms are not modelled and non-zero ones are refused); ROS
//! `plumb_bob` and `rational_polynomial` (same rule); fisheye (`equidistant`, OpenCV's
//! `fisheye_model: 1`) is refused.
//!
//! # Writing
//! [`format_camera`] gives the text, [`write_camera_file`] writes it atomically
//! ([`super::write_atomic`]). Numbers are written so they read back to the same `f64`: the
//! shortest such decimal in JSON and ROS YAML, OpenCV's `%.16e` (and `1.` for whole numbers) in
//! OpenCV YAML. The layouts are laid out here (a matrix row a line, OpenCV's tags, header and
//! line wrapping, which no serializer gives); strings are quoted by serde_json.
//!
//! ```
//! use docam::camera::{Distortion, Intrinsics, LensCamera};
//! use docam::io::{CameraFileFormat, format_camera, parse_camera};
//! let camera = LensCamera {
//!     intrinsics: Intrinsics { fx: 812.5, fy: 810.25, skew: 0.0, cx: 319.5, cy: 241.0 },
//!     distortion: Distortion { k1: -0.28, k2: 0.07, p1: 1e-3, p2: -5e-4, k3: 0.0 },
//!     width: 640,
//!     height: 480,
//! };
//! for format in [CameraFileFormat::Json, CameraFileFormat::OpenCvYaml, CameraFileFormat::RosYaml] {
//!     let text = format_camera(&camera, format);
//!     assert_eq!(CameraFileFormat::sniff(&text), Some(format));
//!     assert_eq!(parse_camera(&text)?, camera);
//! }
//! # Ok::<(), docam::io::CameraFileError>(())
//! ```

mod tree;

use std::fmt::{self, Write as _};
use std::path::{Path, PathBuf};
use std::str::FromStr;

use nalgebra::Matrix3;

use self::tree::{Node, Value};
use super::{IoError, write_atomic};
use crate::camera::{Distortion, Intrinsics, LensCamera};

/// The three camera-file layouts (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CameraFileFormat {
    /// docam's JSON.
    Json,
    /// OpenCV FileStorage YAML (`%YAML:1.0`, `!!opencv-matrix`).
    OpenCvYaml,
    /// ROS camera_info YAML.
    RosYaml,
}

impl CameraFileFormat {
    /// The format to write for a file name: `.json` → JSON, `.yml` / `.yaml` → OpenCV YAML (ask
    /// for [`CameraFileFormat::RosYaml`] explicitly: both YAML layouts use both extensions).
    /// `None` for another or no extension.
    ///
    /// ```
    /// use docam::io::CameraFileFormat;
    /// assert_eq!(CameraFileFormat::from_path("cam.JSON".as_ref()), Some(CameraFileFormat::Json));
    /// assert_eq!(CameraFileFormat::from_path("cam.yml".as_ref()), Some(CameraFileFormat::OpenCvYaml));
    /// assert_eq!(CameraFileFormat::from_path("cam.txt".as_ref()), None);
    /// ```
    #[must_use]
    pub fn from_path(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "json" => Some(Self::Json),
            "yml" | "yaml" => Some(Self::OpenCvYaml),
            _ => None,
        }
    }

    /// The format of a camera file's text, told from its contents (module docs); `None` when it
    /// is neither JSON nor YAML this module reads, or has no `camera_matrix`.
    #[must_use]
    pub fn sniff(text: &str) -> Option<Self> {
        let root = tree::parse(text).ok()?;
        root.get("camera_matrix")?;
        Some(layout_of(text, &root))
    }

    /// The name used on the command line and in messages: `json`, `opencv`, `ros`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Json => "json",
            Self::OpenCvYaml => "opencv",
            Self::RosYaml => "ros",
        }
    }
}

impl fmt::Display for CameraFileFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for CameraFileFormat {
    type Err = CameraFileError;

    /// `json`, `opencv` (or `opencv-yaml`) and `ros` (or `ros-yaml`), any case.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "json" => Ok(Self::Json),
            "opencv" | "opencv-yaml" => Ok(Self::OpenCvYaml),
            "ros" | "ros-yaml" => Ok(Self::RosYaml),
            _ => Err(CameraFileError::UnknownFormatName(s.to_owned())),
        }
    }
}

/// What a camera file may say besides the camera (every field optional). Written where the
/// layout has a place for it: JSON all; OpenCV `calibration_time`, `nr_of_frames`,
/// `avg_reprojection_error`; ROS `camera_name`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CameraMetadata {
    /// The camera's name (JSON and ROS `camera_name`).
    pub camera_name: Option<String>,
    /// The distortion model the calibration estimated, e.g. `k1k2` (JSON `model`).
    pub model: Option<String>,
    /// Reprojection RMS of the calibration, pixels (JSON `rms_px`, OpenCV
    /// `avg_reprojection_error`).
    pub rms_px: Option<f64>,
    /// Number of views calibrated from (JSON `views`, OpenCV `nr_of_frames`).
    pub views: Option<u32>,
    /// When the calibration was made, as free text (JSON and OpenCV `calibration_time`).
    pub calibration_time: Option<String>,
}

/// A camera file read: the camera, its metadata and the layout it was in.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraFile {
    /// The calibrated camera.
    pub camera: LensCamera,
    /// The optional facts the file gave.
    pub metadata: CameraMetadata,
    /// The layout the file was in.
    pub format: CameraFileFormat,
}

/// Why a camera file could not be read or written. Variants with a `line` point at the
/// 1-based line of the file where the problem is.
#[derive(Debug, thiserror::Error)]
pub enum CameraFileError {
    /// The file could not be opened or read as UTF-8 text.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the operating system reported.
        source: std::io::Error,
    },
    /// The file could not be written (nothing was changed).
    #[error(transparent)]
    Write(#[from] IoError),
    /// The text is not valid JSON (text starting with `{`) or YAML.
    #[error("line {line}: {problem}")]
    Syntax {
        /// Where.
        line: usize,
        /// What is wrong.
        problem: String,
    },
    /// The text parses but is not a mapping with the keys of a camera file.
    #[error("not a camera file: {0}")]
    NotACameraFile(String),
    /// A required key is absent.
    #[error("{key} is missing")]
    Missing {
        /// The key.
        key: &'static str,
    },
    /// A key whose value has the wrong shape or an impossible value.
    #[error("line {line}: {key}: {problem}")]
    Invalid {
        /// Where the value starts.
        line: usize,
        /// The key.
        key: String,
        /// What is wrong with it.
        problem: String,
    },
    /// More distortion terms than docam models (k1, k2, p1, p2, k3).
    #[error(
        "line {line}: distortion_coefficients: {count} coefficients with non-zero terms beyond the fifth; \
         docam models k1, k2, p1, p2, k3 only (OpenCV's rational and thin-prism terms are not supported)"
    )]
    TooManyCoefficients {
        /// Where.
        line: usize,
        /// How many coefficients the file gives.
        count: usize,
    },
    /// A distortion model other than Brown–Conrady (e.g. fisheye).
    #[error(
        "line {line}: the {model} distortion model is not supported (docam reads plumb_bob / OpenCV's standard model)"
    )]
    UnsupportedModel {
        /// Where.
        line: usize,
        /// The model the file names.
        model: String,
    },
    /// A camera that cannot be written (a non-finite or singular K, a zero image size or a
    /// non-finite coefficient).
    #[error("cannot write the camera: {0}")]
    InvalidCamera(String),
    /// A format name that is none of `json`, `opencv`, `ros`.
    #[error("unknown camera file format `{0}` (expected json, opencv or ros)")]
    UnknownFormatName(String),
}

/// Reads the camera file at `path` (any of the three layouts, told from the contents).
///
/// # Errors
/// [`CameraFileError::Read`], and as [`parse_camera`].
pub fn read_camera_file(path: &Path) -> Result<LensCamera, CameraFileError> {
    read_camera_file_with_metadata(path).map(|file| file.camera)
}

/// Reads the camera file at `path` with its metadata and layout.
///
/// # Errors
/// [`CameraFileError::Read`], and as [`parse_camera`].
pub fn read_camera_file_with_metadata(path: &Path) -> Result<CameraFile, CameraFileError> {
    let text = super::read_text(path).map_err(|source| CameraFileError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_camera_file(&text)
}

/// The camera of a camera file's text (layout sniffed).
///
/// # Errors
/// [`CameraFileError::Syntax`] for text that is not valid JSON or YAML;
/// [`CameraFileError::NotACameraFile`] when it is not a mapping with `camera_matrix`;
/// [`CameraFileError::Missing`], [`CameraFileError::Invalid`],
/// [`CameraFileError::TooManyCoefficients`], [`CameraFileError::UnsupportedModel`] as named.
pub fn parse_camera(text: &str) -> Result<LensCamera, CameraFileError> {
    parse_camera_file(text).map(|file| file.camera)
}

/// The camera, metadata and layout of a camera file's text.
///
/// ```
/// use docam::io::{CameraFileFormat, parse_camera_file};
/// let text = "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n\
///     camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   \
///     data: [ 8.e+02, 0., 3.2e+02, 0., 8.e+02, 2.4e+02, 0., 0., 1. ]\n\
///     avg_reprojection_error: 2.5e-01\n";
/// let file = parse_camera_file(text)?;
/// assert_eq!(file.format, CameraFileFormat::OpenCvYaml);
/// assert_eq!(file.camera.intrinsics.fx, 800.0);
/// assert!(file.camera.distortion.is_zero());
/// assert_eq!(file.metadata.rms_px, Some(0.25));
/// # Ok::<(), docam::io::CameraFileError>(())
/// ```
///
/// # Errors
/// As [`parse_camera`].
pub fn parse_camera_file(text: &str) -> Result<CameraFile, CameraFileError> {
    let root = tree::parse(text).map_err(|e| CameraFileError::Syntax {
        line: e.line,
        problem: e.problem,
    })?;
    if !matches!(root.value, Value::Map(_)) {
        return Err(CameraFileError::NotACameraFile(
            "expected a mapping of keys (camera_matrix, image_width, image_height, ...)".into(),
        ));
    }
    let Some(k_node) = root.get("camera_matrix") else {
        return Err(CameraFileError::NotACameraFile(
            "there is no camera_matrix".into(),
        ));
    };
    let format = layout_of(text, &root);
    let width = dimension(&root, "image_width")?;
    let height = dimension(&root, "image_height")?;
    let k_values = matrix_values(k_node, "camera_matrix")?;
    let k = match k_values {
        Shape::Grid {
            rows: 3,
            cols: 3,
            values,
        }
        | Shape::Flat(values)
            if values.len() == 9 =>
        {
            values
        }
        other => {
            return Err(invalid(
                k_node,
                "camera_matrix",
                format!("expected a 3×3 matrix, found {}", other.describe()),
            ));
        }
    };
    let intrinsics = Intrinsics::from_matrix(&Matrix3::from_row_slice(&k))
        .map_err(|e| invalid(k_node, "camera_matrix", e.to_string()))?;
    check_model(&root)?;
    let distortion = match root.get("distortion_coefficients") {
        None => Distortion::default(),
        Some(node) => distortion(node)?,
    };
    let metadata = CameraMetadata {
        camera_name: optional_text(&root, "camera_name")?,
        model: optional_text(&root, "model")?,
        rms_px: match root
            .get("rms_px")
            .or_else(|| root.get("avg_reprojection_error"))
        {
            Some(node) => Some(number(node, "rms_px")?),
            None => None,
        },
        views: match root.get("views").or_else(|| root.get("nr_of_frames")) {
            Some(node) => Some(whole(node, "views")?),
            None => None,
        },
        calibration_time: optional_text(&root, "calibration_time")?,
    };
    Ok(CameraFile {
        camera: LensCamera {
            intrinsics,
            distortion,
            width,
            height,
        },
        metadata,
        format,
    })
}

/// The text of `camera` in `format`, without metadata (see [`format_camera_with`]).
#[must_use]
pub fn format_camera(camera: &LensCamera, format: CameraFileFormat) -> String {
    format_camera_with(camera, &CameraMetadata::default(), format)
}

/// The text of `camera` and `metadata` in `format` (module docs). A camera with non-finite
/// values gives text that does not read back ([`write_camera_file`] refuses it).
///
/// ```
/// use docam::camera::{Distortion, Intrinsics, LensCamera};
/// use docam::io::{CameraFileFormat, CameraMetadata, format_camera_with};
/// let camera = LensCamera {
///     intrinsics: Intrinsics { fx: 800.0, fy: 800.0, skew: 0.0, cx: 320.0, cy: 240.0 },
///     distortion: Distortion::radial(-0.2, 0.05),
///     width: 640,
///     height: 480,
/// };
/// let meta = CameraMetadata { camera_name: Some("left".into()), ..CameraMetadata::default() };
/// let ros = format_camera_with(&camera, &meta, CameraFileFormat::RosYaml);
/// assert!(ros.starts_with("image_width: 640\nimage_height: 480\ncamera_name: left\n"));
/// assert!(ros.contains("distortion_model: plumb_bob\n"));
/// ```
#[must_use]
pub fn format_camera_with(
    camera: &LensCamera,
    metadata: &CameraMetadata,
    format: CameraFileFormat,
) -> String {
    match format {
        CameraFileFormat::Json => format_json(camera, metadata),
        CameraFileFormat::OpenCvYaml => format_opencv(camera, metadata),
        CameraFileFormat::RosYaml => format_ros(camera, metadata),
    }
}

/// Writes `camera` to `path` in `format`, atomically.
///
/// ```
/// use docam::camera::{Distortion, Intrinsics, LensCamera};
/// use docam::io::{CameraFileFormat, read_camera_file, write_camera_file};
/// let camera = LensCamera {
///     intrinsics: Intrinsics { fx: 800.0, fy: 790.0, skew: 0.5, cx: 320.0, cy: 240.0 },
///     distortion: Distortion::radial(-0.2, 0.05),
///     width: 640,
///     height: 480,
/// };
/// let path = std::env::temp_dir().join(format!("docam-doc-camera-{}.yml", std::process::id()));
/// write_camera_file(&path, &camera, CameraFileFormat::OpenCvYaml)?;
/// assert_eq!(read_camera_file(&path)?, camera);
/// # std::fs::remove_file(&path).ok();
/// # Ok::<(), docam::io::CameraFileError>(())
/// ```
///
/// # Errors
/// [`CameraFileError::InvalidCamera`] (nothing is written), [`CameraFileError::Write`].
pub fn write_camera_file(
    path: &Path,
    camera: &LensCamera,
    format: CameraFileFormat,
) -> Result<(), CameraFileError> {
    write_camera_file_with(path, camera, &CameraMetadata::default(), format)
}

/// Writes `camera` and `metadata` to `path` in `format`, atomically.
///
/// # Errors
/// As [`write_camera_file`]; also [`CameraFileError::InvalidCamera`] for a non-finite `rms_px`.
pub fn write_camera_file_with(
    path: &Path,
    camera: &LensCamera,
    metadata: &CameraMetadata,
    format: CameraFileFormat,
) -> Result<(), CameraFileError> {
    check_camera(camera)?;
    if metadata.rms_px.is_some_and(|r| !r.is_finite()) {
        return Err(CameraFileError::InvalidCamera(
            "rms_px is not finite".into(),
        ));
    }
    let text = format_camera_with(camera, metadata, format);
    write_atomic(path, text.as_bytes())?;
    Ok(())
}

// ------------------------------------------------------------------------------------------
// Reading
// ------------------------------------------------------------------------------------------

fn layout_of(text: &str, root: &Node) -> CameraFileFormat {
    if text
        .trim_start_matches('\u{feff}')
        .trim_start()
        .starts_with('{')
    {
        CameraFileFormat::Json
    } else if tree::has_yaml_directive(text)
        || root
            .get("camera_matrix")
            .is_some_and(|k| k.tag.as_deref() == Some("opencv-matrix"))
    {
        CameraFileFormat::OpenCvYaml
    } else {
        CameraFileFormat::RosYaml
    }
}

fn invalid(node: &Node, key: &str, problem: impl Into<String>) -> CameraFileError {
    CameraFileError::Invalid {
        line: node.line,
        key: key.to_owned(),
        problem: problem.into(),
    }
}

fn scalar<'a>(node: &'a Node, key: &str) -> Result<&'a str, CameraFileError> {
    match &node.value {
        Value::Scalar(text) => Ok(text),
        Value::Null => Err(invalid(node, key, "no value")),
        Value::Seq(_) => Err(invalid(node, key, "expected a single value, found a list")),
        Value::Map(_) => Err(invalid(
            node,
            key,
            "expected a single value, found a mapping",
        )),
    }
}

/// A finite number (YAML's `.inf` and `.nan` are refused as not finite).
fn number(node: &Node, key: &str) -> Result<f64, CameraFileError> {
    let text = scalar(node, key)?;
    let lower = text.to_ascii_lowercase();
    let special = matches!(
        lower.trim_start_matches(['+', '-']),
        ".inf" | ".nan" | "inf" | "nan" | "infinity"
    );
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ if special => Err(invalid(
            node,
            key,
            format!("`{text}` is not a finite number"),
        )),
        _ => Err(invalid(node, key, format!("`{text}` is not a number"))),
    }
}

/// A whole number from 0 to u32::MAX (also written with a zero fraction, e.g. `640.0`).
fn whole(node: &Node, key: &str) -> Result<u32, CameraFileError> {
    let text = scalar(node, key)?;
    if let Ok(v) = text.parse::<u32>() {
        return Ok(v);
    }
    match text.parse::<f64>() {
        Ok(v) if v.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&v) => Ok(v as u32),
        _ => Err(invalid(
            node,
            key,
            format!("`{text}` is not a whole number from 0 to {}", u32::MAX),
        )),
    }
}

fn dimension(root: &Node, key: &'static str) -> Result<u32, CameraFileError> {
    let node = root.get(key).ok_or(CameraFileError::Missing { key })?;
    match whole(node, key)? {
        0 => Err(invalid(node, key, "must be at least 1 pixel")),
        v => Ok(v),
    }
}

fn optional_text(root: &Node, key: &str) -> Result<Option<String>, CameraFileError> {
    match root.get(key) {
        None => Ok(None),
        Some(Node {
            value: Value::Null, ..
        }) => Ok(None),
        Some(node) => scalar(node, key).map(|s| Some(s.to_owned())),
    }
}

/// The numbers of a matrix-valued key.
enum Shape {
    /// A list of numbers.
    Flat(Vec<f64>),
    /// A list of rows, or an OpenCV/ROS {rows, cols, data} mapping: row-major values.
    Grid {
        rows: usize,
        cols: usize,
        values: Vec<f64>,
    },
}

impl Shape {
    fn describe(&self) -> String {
        match self {
            Shape::Flat(v) => format!("a list of {} numbers", v.len()),
            Shape::Grid { rows, cols, .. } => format!("{rows}×{cols}"),
        }
    }

    fn values(&self) -> &[f64] {
        match self {
            Shape::Flat(v) | Shape::Grid { values: v, .. } => v,
        }
    }
}

fn numbers(items: &[Node], key: &str) -> Result<Vec<f64>, CameraFileError> {
    items.iter().map(|item| number(item, key)).collect()
}

/// A matrix written as a list of numbers, a list of rows, or a {rows, cols, data} mapping
/// (OpenCV's `!!opencv-matrix`, its JSON `type_id` form, or ROS).
fn matrix_values(node: &Node, key: &str) -> Result<Shape, CameraFileError> {
    match &node.value {
        Value::Seq(items)
            if items.iter().all(|i| matches!(i.value, Value::Seq(_))) && !items.is_empty() =>
        {
            let mut values = Vec::new();
            let mut cols = None;
            for row in items {
                let Value::Seq(entries) = &row.value else {
                    continue;
                };
                if *cols.get_or_insert(entries.len()) != entries.len() {
                    return Err(invalid(row, key, "rows of different lengths"));
                }
                values.extend(numbers(entries, key)?);
            }
            Ok(Shape::Grid {
                rows: items.len(),
                cols: cols.unwrap_or(0),
                values,
            })
        }
        Value::Seq(items) => Ok(Shape::Flat(numbers(items, key)?)),
        Value::Map(_) => {
            let field = |name: &'static str| {
                node.get(name)
                    .ok_or_else(|| invalid(node, key, format!("the matrix has no `{name}`")))
            };
            let rows = whole(field("rows")?, key)? as usize;
            let cols = whole(field("cols")?, key)? as usize;
            if let Some(dt) = node.get("dt") {
                let dt = scalar(dt, key)?;
                if dt.starts_with(|c: char| c.is_ascii_digit() && c != '1') {
                    return Err(invalid(
                        node,
                        key,
                        format!("dt `{dt}`: a multi-channel matrix is not a camera parameter"),
                    ));
                }
            }
            let data = field("data")?;
            let values = match &data.value {
                Value::Seq(items) => numbers(items, key)?,
                Value::Null => Vec::new(),
                _ => return Err(invalid(data, key, "data must be a list of numbers")),
            };
            if rows.checked_mul(cols) != Some(values.len()) {
                return Err(invalid(
                    data,
                    key,
                    format!(
                        "rows × cols = {rows} × {cols} but data has {} numbers",
                        values.len()
                    ),
                ));
            }
            Ok(Shape::Grid { rows, cols, values })
        }
        Value::Null => Err(invalid(node, key, "no value")),
        Value::Scalar(s) => Err(invalid(
            node,
            key,
            format!("expected a matrix, found `{s}`"),
        )),
    }
}

fn distortion(node: &Node) -> Result<Distortion, CameraFileError> {
    const KEY: &str = "distortion_coefficients";
    let shape = matrix_values(node, KEY)?;
    if let Shape::Grid { rows, cols, .. } = shape
        && rows > 1
        && cols > 1
    {
        return Err(invalid(
            node,
            KEY,
            format!("expected a 1×n or n×1 matrix, found {rows}×{cols}"),
        ));
    }
    let values = shape.values();
    if values.len() > 5 && values[5..].iter().any(|&c| c != 0.0) {
        return Err(CameraFileError::TooManyCoefficients {
            line: node.line,
            count: values.len(),
        });
    }
    let used = &values[..values.len().min(5)];
    Distortion::from_slice(used).ok_or_else(|| invalid(node, KEY, "coefficients must be finite"))
}

/// Refuses distortion models other than Brown–Conrady: ROS `distortion_model` (plumb_bob and
/// rational_polynomial read), OpenCV's calibration sample's `fisheye_model`.
fn check_model(root: &Node) -> Result<(), CameraFileError> {
    if let Some(node) = root.get("distortion_model") {
        let model = scalar(node, "distortion_model")?;
        if !matches!(model, "plumb_bob" | "rational_polynomial") {
            return Err(CameraFileError::UnsupportedModel {
                line: node.line,
                model: model.to_owned(),
            });
        }
    }
    if let Some(node) = root.get("fisheye_model")
        && !matches!(scalar(node, "fisheye_model")?, "0" | "false")
    {
        return Err(CameraFileError::UnsupportedModel {
            line: node.line,
            model: "fisheye".into(),
        });
    }
    Ok(())
}

// ------------------------------------------------------------------------------------------
// Writing
// ------------------------------------------------------------------------------------------

fn check_camera(camera: &LensCamera) -> Result<(), CameraFileError> {
    let k = &camera.intrinsics;
    let values = [k.fx, k.fy, k.skew, k.cx, k.cy];
    if values
        .iter()
        .chain(camera.distortion.to_array().iter())
        .any(|v| !v.is_finite())
    {
        return Err(CameraFileError::InvalidCamera(
            "a parameter is not finite".into(),
        ));
    }
    if k.fx == 0.0 || k.fy == 0.0 {
        return Err(CameraFileError::InvalidCamera(
            "K is singular (fx or fy is zero)".into(),
        ));
    }
    if camera.width == 0 || camera.height == 0 {
        return Err(CameraFileError::InvalidCamera(format!(
            "image size {}×{} is empty",
            camera.width, camera.height
        )));
    }
    Ok(())
}

fn k_row_major(camera: &LensCamera) -> [f64; 9] {
    let k = &camera.intrinsics;
    [k.fx, k.skew, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0]
}

/// The shortest decimal that reads back to `v` (Rust's `{:?}`: `800.0`, `-0.28`, `1e-20`).
fn shortest(v: f64) -> String {
    format!("{v:?}")
}

/// OpenCV's way: `%d.` for a whole number, else `%.16e` with a signed two-digit exponent.
fn opencv_number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        return format!("{v:.0}.");
    }
    let text = format!("{v:.16e}");
    match text.split_once('e') {
        Some((mantissa, exponent)) => {
            let (sign, digits) = match exponent.strip_prefix('-') {
                Some(d) => ('-', d),
                None => ('+', exponent),
            };
            format!("{mantissa}e{sign}{digits:0>2}")
        }
        None => text,
    }
}

/// A double-quoted string: JSON's escapes, which YAML reads too.
fn quoted(s: &str) -> String {
    serde_json::Value::from(s).to_string()
}

/// A YAML scalar: plain when it is a simple word, else double-quoted.
fn yaml_text(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-./".contains(c))
        && !s.starts_with(['-', '.'])
        && s.parse::<f64>().is_err();
    if plain { s.to_owned() } else { quoted(s) }
}

fn format_json(camera: &LensCamera, metadata: &CameraMetadata) -> String {
    let k = k_row_major(camera);
    let row = |r: usize| {
        let cells: Vec<String> = k[3 * r..3 * r + 3].iter().map(|&v| shortest(v)).collect();
        format!("[{}]", cells.join(", "))
    };
    let d: Vec<String> = camera
        .distortion
        .to_array()
        .iter()
        .map(|&v| shortest(v))
        .collect();
    let mut out = String::from("{\n");
    let _ = writeln!(out, "  \"image_width\": {},", camera.width);
    let _ = writeln!(out, "  \"image_height\": {},", camera.height);
    let _ = writeln!(
        out,
        "  \"camera_matrix\": [{}, {}, {}],",
        row(0),
        row(1),
        row(2)
    );
    let _ = write!(out, "  \"distortion_coefficients\": [{}]", d.join(", "));
    let mut extra = |key: &str, value: String| {
        let _ = write!(out, ",\n  \"{key}\": {value}");
    };
    if let Some(name) = &metadata.camera_name {
        extra("camera_name", quoted(name));
    }
    if let Some(model) = &metadata.model {
        extra("model", quoted(model));
    }
    if let Some(rms) = metadata.rms_px {
        extra("rms_px", shortest(rms));
    }
    if let Some(views) = metadata.views {
        extra("views", views.to_string());
    }
    if let Some(time) = &metadata.calibration_time {
        extra("calibration_time", quoted(time));
    }
    out.push_str("\n}\n");
    out
}

/// An OpenCV `data: [ ... ]` list, four numbers a line as `cv::FileStorage` wraps it.
fn opencv_data(values: &[f64]) -> String {
    let cells: Vec<String> = values.iter().map(|&v| opencv_number(v)).collect();
    let lines: Vec<String> = cells.chunks(4).map(|c| c.join(", ")).collect();
    format!("[ {} ]", lines.join(",\n       "))
}

fn format_opencv(camera: &LensCamera, metadata: &CameraMetadata) -> String {
    let mut out = String::from("%YAML:1.0\n---\n");
    if let Some(time) = &metadata.calibration_time {
        let _ = writeln!(out, "calibration_time: {}", quoted(time));
    }
    if let Some(views) = metadata.views {
        let _ = writeln!(out, "nr_of_frames: {views}");
    }
    let _ = writeln!(out, "image_width: {}", camera.width);
    let _ = writeln!(out, "image_height: {}", camera.height);
    let _ = writeln!(
        out,
        "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: {}",
        opencv_data(&k_row_major(camera))
    );
    let _ = writeln!(
        out,
        "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: {}",
        opencv_data(&camera.distortion.to_array())
    );
    if let Some(rms) = metadata.rms_px {
        let _ = writeln!(out, "avg_reprojection_error: {}", opencv_number(rms));
    }
    out
}

/// A ROS `{rows, cols, data}` block, one matrix row a line as ROS's camera_calibration writes it.
fn ros_matrix(out: &mut String, key: &str, rows: usize, cols: usize, values: &[f64]) {
    let cells: Vec<String> = values.iter().map(|&v| shortest(v)).collect();
    let lines: Vec<String> = cells.chunks(cols.max(1)).map(|c| c.join(", ")).collect();
    let _ = writeln!(
        out,
        "{key}:\n  rows: {rows}\n  cols: {cols}\n  data: [{}]",
        lines.join(",\n         ")
    );
}

fn format_ros(camera: &LensCamera, metadata: &CameraMetadata) -> String {
    let k = k_row_major(camera);
    let mut out = String::new();
    let _ = writeln!(out, "image_width: {}", camera.width);
    let _ = writeln!(out, "image_height: {}", camera.height);
    let _ = writeln!(
        out,
        "camera_name: {}",
        yaml_text(metadata.camera_name.as_deref().unwrap_or("camera"))
    );
    ros_matrix(&mut out, "camera_matrix", 3, 3, &k);
    out.push_str("distortion_model: plumb_bob\n");
    ros_matrix(
        &mut out,
        "distortion_coefficients",
        1,
        5,
        &camera.distortion.to_array(),
    );
    ros_matrix(
        &mut out,
        "rectification_matrix",
        3,
        3,
        &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    );
    let p = [
        k[0], k[1], k[2], 0.0, k[3], k[4], k[5], 0.0, k[6], k[7], k[8], 0.0,
    ];
    ros_matrix(&mut out, "projection_matrix", 3, 4, &p);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opencv_numbers_look_like_opencv_and_read_back_exactly() {
        assert_eq!(opencv_number(0.0), "0.");
        assert_eq!(opencv_number(1.0), "1.");
        assert_eq!(opencv_number(-3.0), "-3.");
        for written in ["5.3591573396163199e+02", "-2.6637260909660682e-01"] {
            assert_eq!(opencv_number(written.parse().unwrap()), written);
        }
        assert!(opencv_number(1.5e-120).ends_with("e-120"));
        for v in [
            std::f64::consts::PI,
            -1.0 / 3.0,
            1e-300,
            123456.789e10,
            0.1 + 0.2,
        ] {
            assert_eq!(opencv_number(v).parse::<f64>().unwrap(), v);
        }
    }

    #[test]
    fn yaml_text_quotes_what_would_not_read_back_as_the_same_text() {
        assert_eq!(yaml_text("narrow_stereo"), "narrow_stereo");
        assert_eq!(yaml_text("my cam: #1"), "\"my cam: #1\"");
        assert_eq!(yaml_text("640"), "\"640\"");
        assert_eq!(yaml_text(""), "\"\"");
        assert_eq!(yaml_text("-x"), "\"-x\"");
    }
}
