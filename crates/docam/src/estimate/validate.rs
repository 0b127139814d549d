//! Checks of the input correspondences.

/// Relative tolerance of the degeneracy checks.
pub const DEGENERACY_TOLERANCE: f64 = 1e-9;
