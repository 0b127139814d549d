//! Library errors as Python exceptions: `ValueError` for a bad argument, [`DocamError`] for a
//! computation that failed, `FileNotFoundError` / `OSError` for a file that cannot be read.

use std::fmt::Display;

use docam::calib::CalibError;
use docam::camera::CameraError;
use docam::detect::DetectError;
use docam::detect::chessboard::ChessboardError;
use docam::estimate::EstimateError;
use docam::io::{CameraFileError, IoError};
use docam::scan::ScanError;
use docam::warp::WarpError;
use pyo3::PyErr;
use pyo3::exceptions::{PyException, PyFileNotFoundError, PyOSError, PyValueError};

pyo3::create_exception!(
    docam,
    DocamError,
    PyException,
    "A computation of docam failed (no page found, degenerate points, views that do not determine the camera, ...); the message is the library's."
);

/// A `ValueError` with `message`.
pub fn value_error(message: impl Display) -> PyErr {
    PyValueError::new_err(message.to_string())
}

/// A [`DocamError`] with `message`.
pub fn failed(message: impl Display) -> PyErr {
    DocamError::new_err(message.to_string())
}

/// A file that cannot be read: `FileNotFoundError` when it does not exist, else `OSError`.
fn unreadable(source: &std::io::Error, message: impl Display) -> PyErr {
    if source.kind() == std::io::ErrorKind::NotFound {
        PyFileNotFoundError::new_err(message.to_string())
    } else {
        PyOSError::new_err(message.to_string())
    }
}

/// The exception of an image file's or an encoder's error.
pub fn io_error(e: &IoError) -> PyErr {
    match e {
        IoError::Read { source, .. } | IoError::Write { source, .. } => unreadable(source, e),
        IoError::InvalidQuality(_)
        | IoError::InvalidResolution(_)
        | IoError::InvalidPageSize(_) => value_error(e),
        _ => failed(e),
    }
}

/// The exception of a camera file's error.
pub fn camera_file_error(e: &CameraFileError) -> PyErr {
    match e {
        CameraFileError::Read { source, .. } => unreadable(source, e),
        CameraFileError::Write(io) => io_error(io),
        CameraFileError::InvalidCamera(_) => value_error(e),
        _ => failed(e),
    }
}

/// The exception of a scan's error: an option out of range is a bad argument.
pub fn scan_error(e: &ScanError) -> PyErr {
    match e {
        ScanError::InvalidOption { .. } | ScanError::Detect(DetectError::InvalidOption { .. }) => {
            value_error(e)
        }
        _ => failed(e),
    }
}

/// The exception of a page detection's error.
pub fn detect_error(e: &DetectError) -> PyErr {
    match e {
        DetectError::InvalidOption { .. } => value_error(e),
        _ => failed(e),
    }
}

/// The exception of a homography estimate's error: malformed point lists are bad arguments,
/// degenerate configurations failed computations.
pub fn estimate_error(e: &EstimateError) -> PyErr {
    match e {
        EstimateError::TooFewPoints { .. }
        | EstimateError::LengthMismatch { .. }
        | EstimateError::NonFinite { .. }
        | EstimateError::InvalidOption { .. } => value_error(e),
        _ => failed(e),
    }
}

/// The exception of a calibration's error.
pub fn calib_error(e: &CalibError) -> PyErr {
    match e {
        CalibError::TooFewViews { .. }
        | CalibError::TooFewPoints { .. }
        | CalibError::LengthMismatch { .. }
        | CalibError::NonFinite { .. }
        | CalibError::InvalidImageSize { .. }
        | CalibError::InvalidOption { .. } => value_error(e),
        _ => failed(e),
    }
}

/// The exception of a chessboard detection's error.
pub fn chessboard_error(e: &ChessboardError) -> PyErr {
    match e {
        ChessboardError::InvalidSize(_) | ChessboardError::InvalidOption { .. } => value_error(e),
        _ => failed(e),
    }
}

/// The exception of a camera model's error: its values are the caller's.
pub fn camera_error(e: &CameraError) -> PyErr {
    value_error(e)
}

/// The exception of a warp's error.
pub fn warp_error(e: &WarpError) -> PyErr {
    match e {
        WarpError::InvalidAlpha(_) | WarpError::CameraSize { .. } | WarpError::InvalidLens(_) => {
            value_error(e)
        }
        _ => failed(e),
    }
}
