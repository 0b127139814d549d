//! `docam.article` (the numbers the paper publishes, [`docam::article`]) and the camera
//! functions its examples use: Q from Euler angles (Eq. 107), K from W̃ (Eq. 147), the closed
//! form of App. B, f from K (Eq. 148).

use docam::article as paper;
use docam::calib::closed_form;
use docam::camera::{EulerZyz, Intrinsics, focal_from_k as focal};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;

use crate::convert::{matrix3, matrix3_to_array};
use crate::errors::{calib_error, camera_error};

/// Q = Q_z(φ) Q_y(θ) Q_z(γ) (Eq. 107), a 3×3 rotation matrix.
#[pyfunction]
fn rotation_zyz(py: Python<'_>, phi: f64, theta: f64, gamma: f64) -> Bound<'_, PyArray2<f64>> {
    let q = EulerZyz { phi, theta, gamma }.rotation();
    matrix3_to_array(py, q.matrix())
}

/// K from W̃ = λ K⁻ᵀ K⁻¹ (Eq. 147), after normalizing the sign of W̃ (CONVENTIONS.md).
#[pyfunction]
#[allow(non_snake_case)]
fn intrinsics_from_w<'py>(
    py: Python<'py>,
    W: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let w = matrix3(W, "W")?;
    let k = closed_form::intrinsics_from_w(&w).map_err(|e| calib_error(&e))?;
    Ok(matrix3_to_array(py, &k.matrix()))
}

/// K by the closed form of App. B (Eq. 138–147) from the homographies of three or more views
/// (two with `zero_skew`).
#[pyfunction]
#[pyo3(name = "closed_form", signature = (homographies, *, zero_skew = false))]
fn closed_form_k<'py>(
    py: Python<'py>,
    homographies: &Bound<'py, PyAny>,
    zero_skew: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let gs = homographies
        .try_iter()?
        .enumerate()
        .map(|(k, g)| matrix3(&g?, &format!("homographies[{k}]")))
        .collect::<PyResult<Vec<_>>>()?;
    let k = closed_form::closed_form(&gs, zero_skew).map_err(|e| calib_error(&e))?;
    Ok(matrix3_to_array(py, &k.matrix()))
}

/// The focal length f by Eq. 148 from K and the pixel size s_x, s_y (length units, the unit of
/// f) and skew σ.
#[pyfunction]
#[pyo3(signature = (K, sx, sy, sigma = 0.0))]
#[allow(non_snake_case)]
fn focal_from_k(K: &Bound<'_, PyAny>, sx: f64, sy: f64, sigma: f64) -> PyResult<f64> {
    let k = Intrinsics::from_matrix(&matrix3(K, "K")?).map_err(|e| camera_error(&e))?;
    focal(&k, sx, sy, sigma).map_err(|e| camera_error(&e))
}

fn rows3<'py>(py: Python<'py>, m: &[[f64; 3]; 3]) -> Bound<'py, PyArray2<f64>> {
    matrix3_to_array(py, &paper::matrix(m))
}

fn points<'py>(py: Python<'py>, p: &[[f64; 2]; 4]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((4, 2), |(k, i)| p[k][i]).into_pyarray(py)
}

pub fn register(parent: &Bound<'_, PyModule>) -> PyResult<()> {
    parent.add_function(wrap_pyfunction!(rotation_zyz, parent)?)?;
    parent.add_function(wrap_pyfunction!(intrinsics_from_w, parent)?)?;
    parent.add_function(wrap_pyfunction!(closed_form_k, parent)?)?;
    parent.add_function(wrap_pyfunction!(focal_from_k, parent)?)?;

    let py = parent.py();
    let m = PyModule::new(py, "article")?;
    m.add(
        "__doc__",
        "The numbers the paper publishes (4 decimals; normalized image units of App. B, Eq. 157).",
    )?;
    m.add("FIG12_PAGE_CORNERS", points(py, &paper::FIG12_PAGE_CORNERS))?;
    m.add(
        "FIG12_IMAGE_CORNERS",
        points(py, &paper::FIG12_IMAGE_CORNERS),
    )?;
    m.add("FIG12_HOMOGRAPHY", rows3(py, &paper::FIG12_HOMOGRAPHY))?;
    m.add(
        "SEC63_TRANSLATION",
        Array1::from(paper::SEC63_TRANSLATION.to_vec()).into_pyarray(py),
    )?;
    m.add(
        "SEC63_EULER",
        Array1::from(paper::SEC63_EULER.to_vec()).into_pyarray(py),
    )?;
    m.add("SEC63_PLANE", rows3(py, &paper::SEC63_PLANE))?;
    m.add("SEC63_HOMOGRAPHY", rows3(py, &paper::SEC63_HOMOGRAPHY))?;
    m.add("APPB_W", rows3(py, &paper::APPB_W))?;
    m.add("APPB_K", rows3(py, &paper::APPB_K))?;
    m.add("APPB_FOCAL_MM", paper::APPB_FOCAL_MM)?;
    parent.add_submodule(&m)?;
    Ok(())
}
