//! `docam.Camera` (a calibrated camera: K, lens distortion, image size; camera files),
//! `docam.calibrate` ([`docam::calib::calibrate`], from chessboard photos or corner arrays) and
//! `docam.undistort` ([`docam::warp::undistort`]).

use std::path::PathBuf;

use docam::calib::{self, CalibrationOptions, DistortionModel, PlanarView};
use docam::camera::{Distortion, Intrinsics, LensCamera};
use docam::detect::chessboard::{self, BoardSize, ChessboardBuffers, ChessboardOptions};
use docam::io::{self, CameraFileFormat, CameraMetadata, ReadOptions};
use docam::warp::{self, NewCamera, UndistortOptions, WarpOptions};
use nalgebra::Vector2;
use numpy::IntoPyArray;
use numpy::PyArray1;
use numpy::ndarray::Array1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{
    float_array, image_from_array, image_to_array, matrix3, matrix3_to_array, path_of, points,
};
use crate::errors::{
    calib_error, camera_error, camera_file_error, chessboard_error, failed, io_error, value_error,
    warp_error,
};
use crate::scan::{interpolation_of, threads_of};

/// What a calibration found besides the camera.
#[derive(Clone)]
struct Fit {
    std_dev: Vec<(&'static str, Option<f64>)>,
    rms_px: f64,
    views: Vec<View>,
    skipped: Vec<(String, String)>,
    cross_validation_px: Option<f64>,
    warnings: Vec<String>,
}

/// One calibrated view.
#[derive(Clone)]
struct View {
    input: String,
    rms_px: f64,
    tilt_deg: f64,
    outlier: bool,
}

/// A calibrated camera: K (pixels), the lens distortion [k1, k2, p1, p2, k3] (OpenCV's model
/// and order) and the image size it is for.
#[pyclass(module = "docam", frozen)]
#[derive(Clone)]
pub struct Camera {
    /// The camera.
    pub camera: LensCamera,
    /// The file it was read from.
    pub file: Option<String>,
    metadata: CameraMetadata,
    fit: Option<Fit>,
}

impl Camera {
    /// A `Camera`, or the camera file at a path.
    pub fn of(value: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(camera) = value.cast::<Camera>() {
            return Ok(camera.get().clone());
        }
        match path_of(value)? {
            Some(path) => load(&path),
            None => Err(value_error(format!(
                "camera must be a docam.Camera or the path of a camera file, got {}",
                crate::convert::type_name(value)
            ))),
        }
    }
}

fn load(path: &std::path::Path) -> PyResult<Camera> {
    let file = io::read_camera_file_with_metadata(path).map_err(|e| camera_file_error(&e))?;
    Ok(Camera {
        camera: file.camera,
        file: Some(path.display().to_string()),
        metadata: file.metadata,
        fit: None,
    })
}

/// [k1, k2, p1, p2, k3] from up to five coefficients (the missing ones zero).
fn distortion_of(value: Option<&Bound<'_, PyAny>>) -> PyResult<Distortion> {
    let Some(value) = value else {
        return Ok(Distortion::default());
    };
    let (c, shape) = float_array(value, "distortion")?;
    if shape.len() > 2 || c.len() > 5 || c.iter().any(|v| !v.is_finite()) {
        return Err(value_error(format!(
            "distortion must be up to 5 finite coefficients [k1, k2, p1, p2, k3], got shape {shape:?}"
        )));
    }
    let at = |k: usize| c.get(k).copied().unwrap_or(0.0);
    Ok(Distortion {
        k1: at(0),
        k2: at(1),
        p1: at(2),
        p2: at(3),
        k3: at(4),
    })
}

#[pymethods]
impl Camera {
    /// A camera from K (a 3×3 pixel camera matrix), the distortion coefficients
    /// [k1, k2, p1, p2, k3] (fewer are padded with zeros) and the image size (width, height).
    #[new]
    #[pyo3(signature = (K, image_size, distortion = None))]
    #[allow(non_snake_case)]
    fn new(
        K: &Bound<'_, PyAny>,
        image_size: (u32, u32),
        distortion: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let k = matrix3(K, "K")?;
        let intrinsics = Intrinsics::from_matrix(&k).map_err(|e| camera_error(&e))?;
        let (width, height) = image_size;
        if width == 0 || height == 0 {
            return Err(value_error(format!(
                "image_size must be positive, got {width}×{height}"
            )));
        }
        Ok(Camera {
            camera: LensCamera {
                intrinsics,
                distortion: distortion_of(distortion)?,
                width,
                height,
            },
            file: None,
            metadata: CameraMetadata::default(),
            fit: None,
        })
    }

    /// Reads a camera file: docam JSON, OpenCV FileStorage YAML or ROS camera_info YAML.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        load(&path)
    }

    /// Writes the camera file atomically; `format` is 'json', 'opencv' or 'ros' (default: from
    /// the extension, .json or .yml/.yaml for OpenCV).
    #[pyo3(signature = (path, *, format = None))]
    fn save(&self, path: PathBuf, format: Option<&str>) -> PyResult<()> {
        let format = match format.map(str::to_ascii_lowercase).as_deref() {
            Some("json") => CameraFileFormat::Json,
            Some("opencv") => CameraFileFormat::OpenCvYaml,
            Some("ros") => CameraFileFormat::RosYaml,
            Some(other) => {
                return Err(value_error(format!(
                    "format must be 'json', 'opencv' or 'ros', got '{other}'"
                )));
            }
            None => CameraFileFormat::from_path(&path).ok_or_else(|| {
                value_error(format!(
                    "{}: give format=, or a name ending in .json, .yml or .yaml",
                    path.display()
                ))
            })?,
        };
        io::write_camera_file_with(&path, &self.camera, &self.metadata, format)
            .map_err(|e| camera_file_error(&e))
    }

    /// The same camera for images of another size of the same aspect (K scaled).
    fn for_image(&self, width: u32, height: u32) -> PyResult<Self> {
        let camera = self
            .camera
            .for_image(width, height)
            .map_err(|e| camera_error(&e))?;
        Ok(Camera {
            camera,
            file: self.file.clone(),
            metadata: self.metadata.clone(),
            fit: None,
        })
    }

    /// K, the 3×3 pixel camera matrix.
    #[getter(K)]
    fn k<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        matrix3_to_array(py, &self.camera.intrinsics.matrix())
    }

    /// The distortion coefficients [k1, k2, p1, p2, k3].
    #[getter]
    fn distortion<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        Array1::from(self.camera.distortion.to_array().to_vec()).into_pyarray(py)
    }

    /// (width, height) of the images K is for.
    #[getter]
    fn image_size(&self) -> (u32, u32) {
        (self.camera.width, self.camera.height)
    }

    /// 1σ of each estimated parameter by name (fx, fy, skew, cx, cy, k1, k2, p1, p2, k3; None
    /// when held fixed); None when the camera was not calibrated here.
    #[getter]
    fn std_dev<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(fit) = &self.fit else {
            return Ok(None);
        };
        let dict = PyDict::new(py);
        for (name, sigma) in &fit.std_dev {
            dict.set_item(name, sigma)?;
        }
        Ok(Some(dict))
    }

    /// The RMS reprojection error over all points (pixels): the calibration's, or the file's.
    #[getter]
    fn rms_px(&self) -> Option<f64> {
        self.fit.as_ref().map(|f| f.rms_px).or(self.metadata.rms_px)
    }

    /// Per view calibrated from: {input, rms_px, tilt_deg, outlier}; empty when not calibrated
    /// here.
    #[getter]
    fn views<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let views = self.fit.as_ref().map_or(&[][..], |f| &f.views[..]);
        views
            .iter()
            .map(|v| {
                let dict = PyDict::new(py);
                dict.set_item("input", &v.input)?;
                dict.set_item("rms_px", v.rms_px)?;
                dict.set_item("tilt_deg", v.tilt_deg)?;
                dict.set_item("outlier", v.outlier)?;
                Ok(dict)
            })
            .collect()
    }

    /// The photos left out, (input, why): no board found, or another image size.
    #[getter]
    fn skipped(&self) -> Vec<(String, String)> {
        self.fit
            .as_ref()
            .map_or_else(Vec::new, |f| f.skipped.clone())
    }

    /// The split-half cross-validation figure (pixels), when the views allowed it.
    #[getter]
    fn cross_validation_px(&self) -> Option<f64> {
        self.fit.as_ref().and_then(|f| f.cross_validation_px)
    }

    /// What the views leave uncertain, in plain words.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.fit
            .as_ref()
            .map_or_else(Vec::new, |f| f.warnings.clone())
    }

    fn __repr__(&self) -> String {
        let k = &self.camera.intrinsics;
        format!(
            "<docam.Camera fx {:.2} fy {:.2} cx {:.2} cy {:.2}, distortion {:?}, {}×{}>",
            k.fx,
            k.fy,
            k.cx,
            k.cy,
            self.camera.distortion.to_array(),
            self.camera.width,
            self.camera.height
        )
    }
}

/// The board (columns, rows of inner corners) from "9x6" or a pair.
fn board_of(value: &Bound<'_, PyAny>) -> PyResult<BoardSize> {
    if let Ok(text) = value.extract::<String>() {
        return text.parse().map_err(|e| chessboard_error(&e));
    }
    let (columns, rows): (u32, u32) = value
        .extract()
        .map_err(|_| value_error("board must be 'COLUMNSxROWS' or (columns, rows)"))?;
    format!("{columns}x{rows}")
        .parse()
        .map_err(|e| chessboard_error(&e))
}

/// The board points of view `k`: (N, 2), or (N, 3) on the plane Z = 0 as OpenCV's.
fn board_points(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Vector2<f64>>> {
    let (data, shape) = float_array(value, name)?;
    match shape.as_slice() {
        [_, 3] | [_, 1, 3] => {
            if data.chunks_exact(3).any(|p| p[2] != 0.0) {
                return Err(value_error(format!(
                    "{name}: a planar target's points must have z = 0"
                )));
            }
            Ok(data
                .chunks_exact(3)
                .map(|p| Vector2::new(p[0], p[1]))
                .collect())
        }
        _ => points(value, name),
    }
}

/// Calibrates a camera: from photos of a chessboard (`board`, `square`), or from corner arrays
/// (`image_points` per view, `object_points` one array for all views or one per view, and
/// `image_size`).
#[pyfunction]
#[pyo3(signature = (photos = None, *, board = None, square = 1.0, image_points = None,
    object_points = None, image_size = None, model = "k1k2", skew = false,
    fix_principal_point = false, fix_aspect_ratio = false, max_iterations = 100))]
#[allow(clippy::too_many_arguments)]
fn calibrate(
    py: Python<'_>,
    photos: Option<&Bound<'_, PyAny>>,
    board: Option<&Bound<'_, PyAny>>,
    square: f64,
    image_points: Option<&Bound<'_, PyAny>>,
    object_points: Option<&Bound<'_, PyAny>>,
    image_size: Option<(u32, u32)>,
    model: &str,
    skew: bool,
    fix_principal_point: bool,
    fix_aspect_ratio: bool,
    max_iterations: usize,
) -> PyResult<Camera> {
    let model: DistortionModel = model.parse().map_err(value_error)?;
    let options = CalibrationOptions {
        model,
        skew,
        fix_principal_point,
        fix_aspect_ratio,
        max_iterations,
        ..CalibrationOptions::default()
    };
    let (views, names, size, skipped) = match (photos, image_points) {
        (Some(photos), None) => {
            let board = board.ok_or_else(|| value_error("photos need board='COLUMNSxROWS'"))?;
            from_photos(py, photos, board_of(board)?, square, image_size)?
        }
        (None, Some(image_points)) => {
            let size = image_size
                .ok_or_else(|| value_error("image_points need image_size=(width, height)"))?;
            let object_points =
                object_points.ok_or_else(|| value_error("image_points need object_points"))?;
            let (views, names) = from_points(image_points, object_points)?;
            (views, names, size, Vec::new())
        }
        _ => {
            return Err(value_error(
                "give photos (with board) or image_points (with object_points and image_size)",
            ));
        }
    };
    let (width, height) = size;
    let result = py
        .detach(|| calib::calibrate(&views, width, height, &options))
        .map_err(|e| calib_error(&e))?;
    let fit = Fit {
        std_dev: result.std_dev.entries().to_vec(),
        rms_px: result.rms_px,
        views: result
            .views
            .iter()
            .zip(names)
            .map(|(v, input)| View {
                input,
                rms_px: v.rms_px,
                tilt_deg: v.tilt_deg,
                outlier: v.outlier,
            })
            .collect(),
        skipped,
        cross_validation_px: result.cross_validation_px,
        warnings: result.warnings.iter().map(ToString::to_string).collect(),
    };
    Ok(Camera {
        camera: result.camera,
        file: None,
        metadata: CameraMetadata {
            model: Some(model.name().to_owned()),
            rms_px: Some(result.rms_px),
            views: u32::try_from(fit.views.len()).ok(),
            ..CameraMetadata::default()
        },
        fit: Some(fit),
    })
}

type Gathered = (
    Vec<PlanarView>,
    Vec<String>,
    (u32, u32),
    Vec<(String, String)>,
);

/// The views of the chessboard photos that show it (the others skipped, with the reason).
fn from_photos(
    py: Python<'_>,
    photos: &Bound<'_, PyAny>,
    board: BoardSize,
    square: f64,
    image_size: Option<(u32, u32)>,
) -> PyResult<Gathered> {
    if !(square.is_finite() && square > 0.0) {
        return Err(value_error(format!(
            "square must be a positive length, got {square}"
        )));
    }
    enum Input {
        Path(PathBuf),
        Pixels(docam::image::Image),
    }
    let mut inputs = Vec::new();
    for (k, photo) in photos.try_iter()?.enumerate() {
        let photo = photo?;
        match path_of(&photo)? {
            Some(path) => inputs.push((path.display().to_string(), Input::Path(path))),
            None => {
                let name = format!("photos[{k}]");
                let image = image_from_array(&photo, &name)?;
                inputs.push((name, Input::Pixels(image)));
            }
        }
    }
    let board_points = chessboard::board_points(board, square);
    py.detach(|| {
        let options = ChessboardOptions::default();
        let mut buffers = ChessboardBuffers::default();
        let mut size = image_size;
        let (mut views, mut names, mut skipped) = (Vec::new(), Vec::new(), Vec::new());
        for (name, input) in inputs {
            let image = match input {
                Input::Pixels(image) => image,
                Input::Path(path) => match io::read_image(&path, &ReadOptions::default()) {
                    Ok(decoded) => decoded.image,
                    Err(e @ io::IoError::Read { .. }) => return Err(io_error(&e)),
                    Err(e) => {
                        skipped.push((name, e.to_string()));
                        continue;
                    }
                },
            };
            let this = (image.width(), image.height());
            match size {
                Some((w, h)) if (w, h) != this => {
                    let why = format!("the image is {}×{} px, the others {w}×{h}", this.0, this.1);
                    skipped.push((name, why));
                    continue;
                }
                Some(_) => {}
                None => size = Some(this),
            }
            match chessboard::find_chessboard_with(&image, board, &options, &mut buffers) {
                Ok(found) => {
                    views.push(PlanarView {
                        board: board_points.clone(),
                        image: found.corners,
                    });
                    names.push(name);
                }
                Err(e) => skipped.push((name, e.to_string())),
            }
        }
        let size = size.ok_or_else(|| value_error("photos is empty"))?;
        Ok((views, names, size, skipped))
    })
}

/// The views of corner arrays.
fn from_points(
    image_points: &Bound<'_, PyAny>,
    object_points: &Bound<'_, PyAny>,
) -> PyResult<(Vec<PlanarView>, Vec<String>)> {
    let images: Vec<Bound<'_, PyAny>> = image_points.try_iter()?.collect::<PyResult<_>>()?;
    // One array for every view, or a list of one per view.
    let shared = float_array(object_points, "object_points")
        .ok()
        .filter(|(_, shape)| shape.len() == 2)
        .map(|_| board_points(object_points, "object_points"))
        .transpose()?;
    let per_view: Vec<Bound<'_, PyAny>> = match shared {
        Some(_) => Vec::new(),
        None => object_points.try_iter()?.collect::<PyResult<_>>()?,
    };
    if shared.is_none() && per_view.len() != images.len() {
        return Err(value_error(format!(
            "object_points has {} views, image_points {}",
            per_view.len(),
            images.len()
        )));
    }
    let mut views = Vec::with_capacity(images.len());
    for (k, image) in images.iter().enumerate() {
        let board = match &shared {
            Some(board) => board.clone(),
            None => board_points(&per_view[k], &format!("object_points[{k}]"))?,
        };
        views.push(PlanarView {
            board,
            image: points(image, &format!("image_points[{k}]"))?,
        });
    }
    let names = (0..views.len())
        .map(|k| format!("image_points[{k}]"))
        .collect();
    Ok((views, names))
}

/// Removes the lens distortion of a photo taken with `camera` (of its size, or of another size
/// of the same aspect): `alpha` None keeps K, 0 crops to pixels the photo sees, 1 keeps every
/// photo pixel (OpenCV's getOptimalNewCameraMatrix). Returns the image and the camera of it.
#[pyfunction]
#[pyo3(signature = (image, camera, *, alpha = None, interpolation = "bilinear", threads = 0))]
fn undistort<'py>(
    py: Python<'py>,
    image: &Bound<'py, PyAny>,
    camera: &Bound<'py, PyAny>,
    alpha: Option<f64>,
    interpolation: &str,
    threads: i64,
) -> PyResult<(Bound<'py, PyAny>, Camera)> {
    let photo = match path_of(image)? {
        Some(path) => {
            py.detach(|| io::read_image(&path, &ReadOptions::default()))
                .map_err(|e| io_error(&e))?
                .image
        }
        None => image_from_array(image, "image")?,
    };
    let camera = Camera::of(camera)?;
    let new_camera = match alpha {
        None => NewCamera::Same,
        Some(a) if (0.0..=1.0).contains(&a) => NewCamera::Alpha(a),
        Some(a) => {
            return Err(value_error(format!(
                "alpha must be between 0 and 1, got {a}"
            )));
        }
    };
    let options = UndistortOptions {
        camera: new_camera,
        size: None,
        warp: WarpOptions {
            interpolation: interpolation_of(interpolation)?,
            threads: threads_of(threads)?,
            ..WarpOptions::default()
        },
    };
    let (flat, k) = py.detach(|| {
        let lens = camera
            .camera
            .for_image(photo.width(), photo.height())
            .map_err(|e| camera_error(&e))?;
        let flat = warp::undistort(&photo, &lens, &options).map_err(|e| warp_error(&e))?;
        let k = warp::undistorted_intrinsics(&lens, &options.camera, flat.width(), flat.height())
            .map_err(failed)?;
        Ok::<_, PyErr>((flat, k))
    })?;
    let undistorted = Camera {
        camera: LensCamera {
            intrinsics: k,
            distortion: Distortion::default(),
            width: flat.width(),
            height: flat.height(),
        },
        file: None,
        metadata: CameraMetadata::default(),
        fit: None,
    };
    Ok((image_to_array(py, flat)?, undistorted))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Camera>()?;
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(undistort, m)?)?;
    Ok(())
}
