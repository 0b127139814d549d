//! The direct linear transformation (App. A, Eq. 124–127), raw and Hartley-normalized.

use nalgebra::{Matrix3, Vector2};

use super::EstimateError;

/// The DLT of App. A on the raw coordinates.
pub fn dlt(src: &[Vector2<f64>], dst: &[Vector2<f64>]) -> Result<Matrix3<f64>, EstimateError> {
    let _ = (src, dst);
    todo!()
}

/// The DLT on Hartley-normalized coordinates.
pub fn dlt_normalized(src: &[Vector2<f64>], dst: &[Vector2<f64>]) -> Result<Matrix3<f64>, EstimateError> {
    let _ = (src, dst);
    todo!()
}
