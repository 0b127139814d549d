//! `docam.find_homography`: [`docam::estimate::find_homography`] with OpenCV's arrays (N×2 or
//! N×1×2 points in; G with g33 = 1 and an N×1 uint8 inlier mask out).

use docam::estimate::{self, Cost, HomographyOptions, Method, RobustOptions};
use nalgebra::Matrix3;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;

use crate::convert::{matrix3_to_array, points};
use crate::errors::{estimate_error, value_error};

/// G (3 × 3) and the inlier mask (N × 1, uint8), as cv2.findHomography returns them.
type GAndMask<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<u8>>);

/// G scaled so that g33 = 1 (as OpenCV's), or to unit Frobenius norm when g33 is (relatively)
/// zero.
fn g33_scaled(g: &Matrix3<f64>) -> Matrix3<f64> {
    if g[(2, 2)].abs() > 1e-12 * g.amax() {
        g / g[(2, 2)]
    } else {
        g / g.norm()
    }
}

/// Estimates G with dst ≈ P_G[src] (Eq. 85) by the DLT of App. A ('dlt'), on Hartley-normalized
/// points ('normalized'), or robustly ('ransac', 'lmeds'); `refine` ('reprojection' or
/// 'symmetric') adds Levenberg–Marquardt on the inliers. Returns (G, mask): G (3, 3) with
/// g33 = 1, the mask (N, 1) uint8, 1 for the inliers (all for the non-robust methods).
#[pyfunction]
#[pyo3(signature = (src, dst, method = "normalized", ransac_threshold = None, *, refine = None,
    seed = 0))]
fn find_homography<'py>(
    py: Python<'py>,
    src: &Bound<'py, PyAny>,
    dst: &Bound<'py, PyAny>,
    method: &str,
    ransac_threshold: Option<f64>,
    refine: Option<&str>,
    seed: u64,
) -> PyResult<GAndMask<'py>> {
    let method = match method.to_ascii_lowercase().as_str() {
        "dlt" => Method::Dlt,
        "normalized" => Method::Normalized,
        "ransac" => Method::Ransac,
        "lmeds" => Method::Lmeds,
        other => {
            return Err(value_error(format!(
                "method must be 'dlt', 'normalized', 'ransac' or 'lmeds', got '{other}'"
            )));
        }
    };
    let mut robust = RobustOptions {
        seed,
        ..RobustOptions::default()
    };
    match ransac_threshold {
        Some(t) if method != Method::Ransac => {
            return Err(value_error(format!(
                "ransac_threshold ({t}) applies to method='ransac' only"
            )));
        }
        Some(t) if !(t.is_finite() && t > 0.0) => {
            return Err(value_error(format!(
                "ransac_threshold must be a positive distance, got {t}"
            )));
        }
        Some(t) => robust.threshold = t,
        None => {}
    }
    let refine = match refine.map(str::to_ascii_lowercase).as_deref() {
        None => None,
        Some("reprojection") => Some(Cost::Reprojection),
        Some("symmetric") => Some(Cost::SymmetricTransfer),
        Some(other) => {
            return Err(value_error(format!(
                "refine must be 'reprojection' or 'symmetric', got '{other}'"
            )));
        }
    };
    let (src, dst) = (points(src, "src")?, points(dst, "dst")?);
    let options = HomographyOptions {
        method,
        robust,
        refine,
    };
    let found = py
        .detach(|| estimate::find_homography(&src, &dst, &options))
        .map_err(|e| estimate_error(&e))?;
    let mask = Array2::from_shape_fn((found.inliers.len(), 1), |(k, _)| {
        u8::from(found.inliers[k])
    });
    Ok((
        matrix3_to_array(py, &g33_scaled(&found.matrix)),
        mask.into_pyarray(py),
    ))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(find_homography, m)?)?;
    Ok(())
}
