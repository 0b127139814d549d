//! `docam.scan`, `docam.scan_batch`, `docam.detect`: the library's pipeline ([`docam::scan`]) and
//! page detector ([`docam::detect::detect_page`]).

use std::path::{Path, PathBuf};
use std::time::Instant;

use docam::detect::{DetectOptions, detect_page};
use docam::enhance::Mode;
use docam::image::Image;
use docam::io::{self, JpegOptions, PageSize, PdfDocument, PngOptions};
use docam::rectify::Paper;
use docam::scan::{
    self as pipeline, FocalPolicy, OrientPolicy, PaperPolicy, Photo, ScanOptions, ScanReport,
    ms_since,
};
use docam::warp::Interpolation;
use nalgebra::Vector2;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyList};

use crate::calib::Camera;
use crate::convert::{corners, image_from_array, image_to_array, path_of, points_to_array};
use crate::errors::{detect_error, failed, io_error, scan_error, value_error};

/// A photo as Python gives it, with its pixels still to decode where it is a file.
enum Source {
    Path(PathBuf),
    Bytes(Vec<u8>),
    Pixels(Image),
}

impl Source {
    /// A path (`str`, `os.PathLike`), the bytes of a JPEG or PNG file, or an image array.
    fn of(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        if let Some(path) = path_of(value)? {
            return Ok(Source::Path(path));
        }
        if let Ok(bytes) = value.cast::<PyBytes>() {
            return Ok(Source::Bytes(bytes.as_bytes().to_vec()));
        }
        image_from_array(value, name).map(Source::Pixels)
    }

    /// The decoded photo (run without the GIL).
    fn open(self) -> PyResult<Photo> {
        match self {
            Source::Path(path) => Photo::open(&path).map_err(|e| io_error(&e)),
            Source::Bytes(bytes) => Photo::decode(&bytes).map_err(|e| io_error(&e)),
            Source::Pixels(image) => Ok(Photo::from(image)),
        }
    }
}

/// The options of a scan, from the keywords named as `docam scan`'s flags.
struct Settings {
    options: ScanOptions,
    /// The camera file the camera was read from, for the report.
    camera_file: Option<String>,
}

#[allow(clippy::too_many_arguments)]
fn settings(
    focal: Option<f64>,
    camera: Option<&Bound<'_, PyAny>>,
    paper: &str,
    dpi: f64,
    mode: &str,
    orient: &str,
    interpolation: &str,
    threads: i64,
) -> PyResult<Settings> {
    let paper = match paper.to_ascii_lowercase().as_str() {
        "auto" => PaperPolicy::Auto,
        "none" => PaperPolicy::None,
        name => PaperPolicy::Fixed(
            name.parse::<Paper>()
                .map_err(|e| value_error(format!("paper: {e}; or auto, none")))?,
        ),
    };
    if !(dpi.is_finite() && dpi > 0.0) {
        return Err(value_error(format!(
            "dpi must be a positive number, got {dpi}"
        )));
    }
    let mode: Mode = mode
        .parse()
        .map_err(|e| value_error(format!("mode: {e}")))?;
    let orient = match orient.to_ascii_lowercase().as_str() {
        "auto" => OrientPolicy::Auto,
        "none" => OrientPolicy::None,
        other => {
            return Err(value_error(format!(
                "orient must be 'auto' or 'none', got '{other}'"
            )));
        }
    };
    let interpolation = interpolation_of(interpolation)?;
    let threads = threads_of(threads)?;
    let (focal, camera_file) = match (focal, camera) {
        (Some(_), Some(_)) => {
            return Err(value_error("give focal or camera, not both"));
        }
        (Some(f), None) if !(f.is_finite() && f > 0.0) => {
            return Err(value_error(format!(
                "focal must be a positive number of pixels, got {f}"
            )));
        }
        (Some(f), None) => (FocalPolicy::Given(f), None),
        (None, Some(camera)) => {
            let camera = Camera::of(camera)?;
            (FocalPolicy::Lens(camera.camera), camera.file)
        }
        (None, None) => (FocalPolicy::Auto, None),
    };
    Ok(Settings {
        options: ScanOptions {
            focal,
            paper,
            dpi,
            interpolation,
            threads,
            mode,
            orient,
            ..ScanOptions::default()
        },
        camera_file,
    })
}

/// A number of worker threads: 0 (all cores) or more.
pub fn threads_of(threads: i64) -> PyResult<usize> {
    usize::try_from(threads).map_err(|_| {
        value_error(format!(
            "threads must be 0 (all cores) or more, got {threads}"
        ))
    })
}

/// `bilinear` or `bicubic`.
pub fn interpolation_of(name: &str) -> PyResult<Interpolation> {
    match name.to_ascii_lowercase().as_str() {
        "bilinear" => Ok(Interpolation::Bilinear),
        "bicubic" => Ok(Interpolation::Bicubic),
        other => Err(value_error(format!(
            "interpolation must be 'bilinear' or 'bicubic', got '{other}'"
        ))),
    }
}

/// A scanned page: the flat page, the report `docam scan --report` writes for it, and warnings.
#[pyclass(module = "docam")]
pub struct Scan {
    page: Py<PyAny>,
    report: ScanReport,
    warnings: Vec<String>,
    /// The dpi asked for: a PDF's page size when the page has no paper size.
    dpi: f64,
}

impl Scan {
    fn new(py: Python<'_>, scanned: pipeline::Scan, settings: &Settings) -> PyResult<Self> {
        let camera_file = settings.camera_file.as_deref();
        let mut report = scanned.report;
        if let (Some(file), Some(camera)) = (camera_file, &mut report.camera) {
            camera.file = Some(file.to_owned());
        }
        Ok(Self {
            page: image_to_array(py, scanned.page)?.unbind(),
            report,
            warnings: scanned.warnings.iter().map(ToString::to_string).collect(),
            dpi: settings.options.dpi,
        })
    }
}

/// The output formats of `Scan.save`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Format {
    Png,
    Jpg,
    Pdf,
}

impl Format {
    fn of(name: Option<&str>, path: &Path) -> PyResult<Self> {
        let name = match name {
            Some(name) => name.to_ascii_lowercase(),
            None => path
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase)
                .ok_or_else(|| {
                    value_error(format!(
                        "{}: give format='png', 'jpg' or 'pdf', or a name ending in one",
                        path.display()
                    ))
                })?,
        };
        match name.as_str() {
            "png" => Ok(Format::Png),
            "jpg" | "jpeg" => Ok(Format::Jpg),
            "pdf" => Ok(Format::Pdf),
            other => Err(value_error(format!(
                "format must be 'png', 'jpg' or 'pdf', got '{other}'"
            ))),
        }
    }
}

#[pymethods]
impl Scan {
    /// The flat page: an HxWx3 uint8 RGB array (HxW for mode 'gray' and 'bw').
    #[getter]
    fn page(&self, py: Python<'_>) -> Py<PyAny> {
        self.page.clone_ref(py)
    }

    /// The report `docam scan --report` writes for this input, as a dict (fields and units in
    /// CONVENTIONS.md).
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = serde_json::to_string(&self.report).map_err(failed)?;
        py.import("json")?.call_method1("loads", (json,))
    }

    /// The page's corners in the photo, TL, TR, BR, BL of the page as it lay there: a (4, 2)
    /// float64 array.
    #[getter]
    fn corners<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        points_to_array(py, &self.report.corners.report_order())
    }

    /// What to check (e.g. a page found with a low confidence).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Writes the page as `docam scan` does: PNG, JPEG (with the dpi) or a one-page PDF at the
    /// paper's size, atomically; the format from `format` or the name's extension. The report's
    /// `output.path` and `timing_ms.encode` then say so.
    #[pyo3(signature = (path, *, format = None, quality = 90))]
    fn save(
        &mut self,
        py: Python<'_>,
        path: PathBuf,
        format: Option<&str>,
        quality: u8,
    ) -> PyResult<()> {
        let format = Format::of(format, &path)?;
        if !(1..=100).contains(&quality) {
            return Err(value_error(format!(
                "quality must be from 1 to 100, got {quality}"
            )));
        }
        let page = image_from_array(self.page.bind(py), "page")?;
        let report = &self.report;
        let page_size = report
            .paper
            .map_or(PageSize::Dpi(self.dpi), |p| PageSize::Millimetres {
                width: p.width_mm,
                height: p.height_mm,
            });
        let jpeg = JpegOptions {
            quality,
            dpi: report.output.dpi,
            ..JpegOptions::default()
        };
        let encode_ms = py
            .detach(|| {
                let start = Instant::now();
                match format {
                    Format::Png => io::write_png(&path, &page, &PngOptions::default()),
                    Format::Jpg => io::write_jpeg(&path, &page, &jpeg),
                    Format::Pdf => io::encode_jpeg(&page, &jpeg).and_then(|bytes| {
                        let mut doc = PdfDocument::new();
                        doc.add_jpeg(bytes, page_size)?;
                        doc.write(&path)
                    }),
                }
                .map(|()| ms_since(start))
            })
            .map_err(|e| io_error(&e))?;
        self.report.timing_ms.encode = encode_ms;
        self.report.output.path = Some(path.to_string_lossy().into_owned());
        Ok(())
    }

    fn __repr__(&self) -> String {
        format!(
            "<docam.Scan {}×{} page, aspect {:.4}>",
            self.report.output.width, self.report.output.height, self.report.aspect
        )
    }
}

/// Scans the page in a photo: `docam scan` for one input.
#[pyfunction]
#[pyo3(signature = (photo, *, corners = None, focal = None, camera = None, paper = "auto",
    dpi = 300.0, mode = "color", orient = "auto", interpolation = "bilinear", threads = 0))]
#[allow(clippy::too_many_arguments)]
fn scan(
    py: Python<'_>,
    photo: &Bound<'_, PyAny>,
    corners: Option<&Bound<'_, PyAny>>,
    focal: Option<f64>,
    camera: Option<&Bound<'_, PyAny>>,
    paper: &str,
    dpi: f64,
    mode: &str,
    orient: &str,
    interpolation: &str,
    threads: i64,
) -> PyResult<Scan> {
    let source = Source::of(photo, "photo")?;
    let given = corners.map(|c| self::corners(c, "corners")).transpose()?;
    let settings = settings(
        focal,
        camera,
        paper,
        dpi,
        mode,
        orient,
        interpolation,
        threads,
    )?;
    let options = &settings.options;
    let scanned = py.detach(|| {
        let photo = source.open()?;
        pipeline::scan(&photo, given, options).map_err(|e| scan_error(&e))
    })?;
    Scan::new(py, scanned, &settings)
}

/// Scans a batch of photos with the same options; with `same_camera`, one camera fitted to all
/// pages (`docam scan --same-camera`).
#[pyfunction]
#[pyo3(signature = (photos, *, corners = None, same_camera = false, focal = None, camera = None,
    paper = "auto", dpi = 300.0, mode = "color", orient = "auto", interpolation = "bilinear",
    threads = 0))]
#[allow(clippy::too_many_arguments)]
fn scan_batch(
    py: Python<'_>,
    photos: &Bound<'_, PyAny>,
    corners: Option<&Bound<'_, PyAny>>,
    same_camera: bool,
    focal: Option<f64>,
    camera: Option<&Bound<'_, PyAny>>,
    paper: &str,
    dpi: f64,
    mode: &str,
    orient: &str,
    interpolation: &str,
    threads: i64,
) -> PyResult<Vec<Scan>> {
    let photos: Vec<Bound<'_, PyAny>> = photos.try_iter()?.collect::<PyResult<_>>()?;
    let sources = photos
        .iter()
        .enumerate()
        .map(|(k, p)| Source::of(p, &format!("photos[{k}]")))
        .collect::<PyResult<Vec<_>>>()?;
    let given: Vec<Option<[Vector2<f64>; 4]>> = match corners {
        None => vec![None; sources.len()],
        Some(list) => {
            let list = list.cast::<PyList>().map_err(|_| {
                value_error("corners must be a list with one (4, 2) array (or None) per photo")
            })?;
            if list.len() != sources.len() {
                return Err(value_error(format!(
                    "corners has {} entries for {} photos",
                    list.len(),
                    sources.len()
                )));
            }
            list.iter()
                .enumerate()
                .map(|(k, c)| {
                    (!c.is_none())
                        .then(|| self::corners(&c, &format!("corners[{k}]")))
                        .transpose()
                })
                .collect::<PyResult<_>>()?
        }
    };
    if same_camera && (focal.is_some() || camera.is_some()) {
        return Err(value_error(
            "same_camera fits the camera: give no focal or camera",
        ));
    }
    let settings = settings(
        focal,
        camera,
        paper,
        dpi,
        mode,
        orient,
        interpolation,
        threads,
    )?;
    let names: Vec<String> = photos
        .iter()
        .zip(&sources)
        .enumerate()
        .map(|(k, (p, s))| match s {
            Source::Path(path) => path.display().to_string(),
            _ => format!("photos[{k}] ({})", crate::convert::type_name(p)),
        })
        .collect();
    let mut options = settings.options.clone();
    let scanned = py.detach(|| {
        let in_input = |k: usize, e: PyErr| {
            Python::attach(|py| {
                let message = format!("{}: {}", names[k], e.value(py));
                let error = PyErr::from_type(e.get_type(py), message);
                error.set_cause(py, Some(e));
                error
            })
        };
        let mut located = Vec::with_capacity(sources.len());
        for (k, (source, corners)) in sources.into_iter().zip(given).enumerate() {
            let photo = source.open().map_err(|e| in_input(k, e))?;
            let page = pipeline::locate(&photo, corners, &options)
                .map_err(|e| in_input(k, scan_error(&e)))?;
            located.push((photo, page));
        }
        if same_camera {
            let camera = pipeline::joint_focal(located.iter().map(|(_, l)| l))
                .map_err(|e| failed(format!("same_camera: {e}")))?;
            options.focal = FocalPolicy::SameCamera(camera);
        }
        located
            .iter()
            .enumerate()
            .map(|(k, (photo, page))| {
                pipeline::scan_located(photo, page, &options)
                    .map_err(|e| in_input(k, scan_error(&e)))
            })
            .collect::<PyResult<Vec<_>>>()
    })?;
    scanned
        .into_iter()
        .map(|s| Scan::new(py, s, &settings))
        .collect()
}

/// A page found by the detector.
#[pyclass(module = "docam", frozen)]
pub struct Detection {
    corners: [Vector2<f64>; 4],
    /// The detector's confidence in [0, 1].
    #[pyo3(get)]
    confidence: f64,
}

#[pymethods]
impl Detection {
    /// The corners TL, TR, BR, BL, a (4, 2) float64 array (pixels, CONVENTIONS.md).
    #[getter]
    fn corners<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        points_to_array(py, &self.corners)
    }

    fn __repr__(&self) -> String {
        format!("<docam.Detection confidence {:.3}>", self.confidence)
    }
}

/// Finds the page in a photo: its four corners and a confidence.
#[pyfunction]
fn detect(py: Python<'_>, image: &Bound<'_, PyAny>) -> PyResult<Detection> {
    let source = Source::of(image, "image")?;
    let found = py.detach(|| {
        let photo = source.open()?;
        detect_page(&photo.image, &DetectOptions::default()).map_err(|e| detect_error(&e))
    })?;
    Ok(Detection {
        corners: found.corners,
        confidence: found.confidence,
    })
}

/// Reads a JPEG or PNG file as `docam scan` does (EXIF orientation applied): an HxWx3 uint8 RGB
/// array (HxW for a grey file, HxWx4 with alpha).
#[pyfunction]
fn read_image(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyAny>> {
    let decoded = py
        .detach(|| io::read_image(&path, &io::ReadOptions::default()))
        .map_err(|e| io_error(&e))?;
    image_to_array(py, decoded.image)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_image, m)?)?;
    m.add_class::<Scan>()?;
    m.add_class::<Detection>()?;
    m.add_function(wrap_pyfunction!(scan, m)?)?;
    m.add_function(wrap_pyfunction!(scan_batch, m)?)?;
    m.add_function(wrap_pyfunction!(detect, m)?)?;
    Ok(())
}
