//! Robust estimation: RANSAC and least median of squares.

use nalgebra::{Matrix3, Vector2};

use super::EstimateError;

/// Options of [`ransac`] and [`lmeds`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobustOptions {
    /// The inlier threshold in `dst` units (pixels).
    pub threshold: f64,
    /// The probability of drawing at least one outlier-free sample.
    pub confidence: f64,
    /// The maximum number of samples.
    pub max_iterations: usize,
    /// The seed of the random generator.
    pub seed: u64,
}

impl Default for RobustOptions {
    fn default() -> Self {
        RobustOptions { threshold: 3.0, confidence: 0.995, max_iterations: 2000, seed: 0x5eed }
    }
}

/// The result of [`ransac`] and [`lmeds`].
#[derive(Debug, Clone, PartialEq)]
pub struct RobustFit {
    /// G.
    pub matrix: Matrix3<f64>,
    /// The inlier mask.
    pub inliers: Vec<bool>,
    /// The number of samples drawn.
    pub iterations: usize,
}

/// RANSAC.
pub fn ransac(src: &[Vector2<f64>], dst: &[Vector2<f64>], opts: &RobustOptions) -> Result<RobustFit, EstimateError> {
    let _ = (src, dst, opts);
    todo!()
}

/// Least median of squares.
pub fn lmeds(src: &[Vector2<f64>], dst: &[Vector2<f64>], opts: &RobustOptions) -> Result<RobustFit, EstimateError> {
    let _ = (src, dst, opts);
    todo!()
}
