//! numpy arrays in and out: images as HxW / HxWx3 / HxWx4 uint8 arrays, points as N×2 float64
//! arrays (OpenCV's N×1×2 too), matrices as 3×3 float64 arrays.

use docam::image::{Image, PixelFormat};
use nalgebra::{Matrix3, Vector2};
use numpy::ndarray::{Array2, Array3};
use numpy::{
    IntoPyArray, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::errors::value_error;

/// The pixels of `array`, an HxW (grey), HxWx3 (RGB) or HxWx4 (RGBA) uint8 ndarray, copied.
pub fn image_from_array(array: &Bound<'_, PyAny>, name: &str) -> PyResult<Image> {
    let untyped = array.cast::<PyUntypedArray>().map_err(|_| {
        value_error(format!(
            "{name} must be a path or a numpy array, got {}",
            type_name(array)
        ))
    })?;
    let dtype = untyped.dtype();
    let shape = untyped.shape().to_vec();
    let pixels = array.cast::<PyArrayDyn<u8>>().map_err(|_| {
        value_error(format!(
            "{name} must be a uint8 array (values 0-255), got dtype {dtype}"
        ))
    })?;
    let format = match shape.as_slice() {
        [_, _] | [_, _, 1] => PixelFormat::Gray,
        [_, _, 3] => PixelFormat::Rgb,
        [_, _, 4] => PixelFormat::Rgba,
        _ => {
            return Err(value_error(format!(
                "{name} must have the shape (H, W), (H, W, 3) or (H, W, 4), got {shape:?}"
            )));
        }
    };
    let side = |n: usize, what: &str| {
        u32::try_from(n)
            .map_err(|_| value_error(format!("{name}: a {what} of {n} pixels is too large")))
    };
    let (height, width) = (side(shape[0], "height")?, side(shape[1], "width")?);
    let readonly = pixels.try_readonly().map_err(value_error)?;
    let data = match readonly.as_slice() {
        Ok(slice) => slice.to_vec(),
        Err(_) => readonly.as_array().iter().copied().collect(),
    };
    Image::from_vec(width, height, format, data).map_err(|e| value_error(format!("{name}: {e}")))
}

/// `image` as an HxW (grey), HxWx3 (RGB) or HxWx4 (RGBA) uint8 ndarray, without a copy.
pub fn image_to_array<'py>(py: Python<'py>, image: Image) -> PyResult<Bound<'py, PyAny>> {
    let (width, height) = (image.width() as usize, image.height() as usize);
    let channels = image.channels();
    let data = image.into_vec();
    if channels == 1 {
        let array = Array2::from_shape_vec((height, width), data).map_err(value_error)?;
        Ok(array.into_pyarray(py).into_any())
    } else {
        let array = Array3::from_shape_vec((height, width, channels), data).map_err(value_error)?;
        Ok(array.into_pyarray(py).into_any())
    }
}

/// `value` as a float64 array (numpy.asarray) with its shape.
pub fn float_array(value: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<f64>, Vec<usize>)> {
    let numpy = value.py().import("numpy")?;
    let array = numpy
        .call_method1("asarray", (value, "float64"))
        .map_err(|e| value_error(format!("{name} must be an array of numbers: {e}")))?;
    let array = array.cast_into::<PyArrayDyn<f64>>().map_err(value_error)?;
    let readonly = array.try_readonly().map_err(value_error)?;
    let shape = readonly.shape().to_vec();
    Ok((readonly.as_array().iter().copied().collect(), shape))
}

/// An N×2 (or N×1×2, as OpenCV's) array of points.
pub fn points(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Vector2<f64>>> {
    let (data, shape) = float_array(value, name)?;
    match shape.as_slice() {
        [_, 2] | [_, 1, 2] => Ok(data
            .chunks_exact(2)
            .map(|p| Vector2::new(p[0], p[1]))
            .collect()),
        _ => Err(value_error(format!(
            "{name} must have the shape (N, 2) or (N, 1, 2), got {shape:?}"
        ))),
    }
}

/// Four finite corners, a (4, 2) array (any order).
pub fn corners(value: &Bound<'_, PyAny>, name: &str) -> PyResult<[Vector2<f64>; 4]> {
    let points = points(value, name)?;
    if points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(value_error(format!(
            "{name} must be finite, got {points:?}"
        )));
    }
    let count = points.len();
    points
        .try_into()
        .map_err(|_| value_error(format!("{name} must be 4 points, got {count}")))
}

/// A 3×3 array.
pub fn matrix3(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Matrix3<f64>> {
    let (data, shape) = float_array(value, name)?;
    if shape != [3, 3] {
        return Err(value_error(format!(
            "{name} must have the shape (3, 3), got {shape:?}"
        )));
    }
    Ok(Matrix3::from_row_slice(&data))
}

/// `m` as a 3×3 float64 array.
pub fn matrix3_to_array<'py>(py: Python<'py>, m: &Matrix3<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((3, 3), |(r, c)| m[(r, c)]).into_pyarray(py)
}

/// Points as an N×2 float64 array.
pub fn points_to_array<'py>(py: Python<'py>, points: &[Vector2<f64>]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((points.len(), 2), |(k, i)| points[k][i]).into_pyarray(py)
}

/// A path given as `str` or `os.PathLike`; `None` for anything else.
pub fn path_of(value: &Bound<'_, PyAny>) -> PyResult<Option<std::path::PathBuf>> {
    if value.is_instance_of::<PyString>() || value.hasattr("__fspath__")? {
        Ok(Some(value.extract()?))
    } else {
        Ok(None)
    }
}

/// The Python type's name of `value`, for messages.
pub fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
}
