//! Levenberg–Marquardt refinement of a homography on the geometric error.

use nalgebra::{Matrix3, Vector2};

use super::EstimateError;

/// The geometric error minimized by [`refine`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Cost {
    /// One-sided: Σ ‖P_G[ρ_k] − μ_k‖², residuals in `dst`.
    #[default]
    Reprojection,
    /// Forward and backward transfer: Σ ‖P_G[ρ_k] − μ_k‖² + ‖P_{G⁻¹}[μ_k] − ρ_k‖².
    SymmetricTransfer,
}

/// Options of [`refine`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefineOptions {
    /// The cost.
    pub cost: Cost,
    /// The maximum number of iterations.
    pub max_iterations: usize,
    /// The relative tolerance of the stopping rule.
    pub tolerance: f64,
}

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions { cost: Cost::Reprojection, max_iterations: 100, tolerance: 1e-12 }
    }
}

/// The result of [`refine`].
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    /// The refined G.
    pub matrix: Matrix3<f64>,
    /// The number of iterations performed.
    pub iterations: usize,
    /// The RMS of the cost at the input G.
    pub initial_rms: f64,
    /// The RMS of the cost at the refined G.
    pub final_rms: f64,
}

/// Refines G by Levenberg–Marquardt.
pub fn refine(
    g: &Matrix3<f64>,
    src: &[Vector2<f64>],
    dst: &[Vector2<f64>],
    opts: &RefineOptions,
) -> Result<Refinement, EstimateError> {
    let _ = (g, src, dst, opts);
    todo!()
}
