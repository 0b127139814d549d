//! The error type of homography estimation.

use std::fmt;

/// Which of the two point sets of a correspondence list a problem was found in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PointSet {
    /// `src`: the points ρ of the reference plane (App. A).
    Src,
    /// `dst`: the points μ of the image plane (App. A).
    Dst,
}

impl fmt::Display for PointSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PointSet::Src => f.write_str("src"),
            PointSet::Dst => f.write_str("dst"),
        }
    }
}

/// Why a homography could not be estimated. Every variant names the problem and, where there is
/// one, the offending point indices (0-based, into the `src` / `dst` slices).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimateError {
    /// Fewer correspondences than the estimator needs (four for a homography: 8 degrees of
    /// freedom, two equations per point, Eq. 124).
    #[error("at least {needed} point correspondences are needed, got {got}")]
    TooFewPoints {
        /// The minimum number of correspondences.
        needed: usize,
        /// The number given.
        got: usize,
    },
    /// `src` and `dst` have different lengths.
    #[error("src has {src} points but dst has {dst}: every point needs a correspondence")]
    LengthMismatch {
        /// Length of `src`.
        src: usize,
        /// Length of `dst`.
        dst: usize,
    },
    /// A coordinate of correspondence `index` (in `src` or `dst`) is NaN or infinite.
    #[error("correspondence {index} (numbered from 0) has a non-finite coordinate")]
    NonFinite {
        /// The index of the correspondence.
        index: usize,
    },
    /// Two points of `src`, or two points of `dst`, coincide (within a relative tolerance of
    /// [`DEGENERACY_TOLERANCE`](super::DEGENERACY_TOLERANCE) of the point set's size).
    #[error("points {first} and {second} (numbered from 0) coincide in src or dst")]
    RepeatedPoint {
        /// The smaller index.
        first: usize,
        /// The larger index.
        second: usize,
    },
    /// All points, or all points but one, of one set lie on a line (within a relative tolerance
    /// of [`DEGENERACY_TOLERANCE`](super::DEGENERACY_TOLERANCE)); with four points this is "3 of 4
    /// collinear". No four of them are in general position, so the homography is not determined.
    #[error(
        "{} (numbered from 0) of {set} are collinear: no four points in general position",
        describe(indices)
    )]
    Collinear {
        /// The point set the collinear points belong to.
        set: PointSet,
        /// The indices of the collinear points (all of them, or all but one), ascending.
        indices: Vec<usize>,
    },
    /// The correspondences, or a homography, do not allow the computation; the text says why.
    #[error("degenerate problem: {0}")]
    Degenerate(String),
    /// A robust fit (RANSAC, LMedS) found no model: every sample drawn was degenerate, or none
    /// was drawn (`max_iterations = 0`).
    #[error("the robust fit found no model: no non-degenerate sample was drawn")]
    NoConsensus,
    /// An option is outside its valid range.
    #[error("option `{name}` has the invalid value {value}")]
    InvalidOption {
        /// The option's field name.
        name: &'static str,
        /// The value given.
        value: f64,
    },
}

/// "points 0, 1, 3" — at most eight indices, then the count.
fn describe(indices: &[usize]) -> String {
    const SHOWN: usize = 8;
    let head: Vec<String> = indices
        .iter()
        .take(SHOWN)
        .map(ToString::to_string)
        .collect();
    if indices.len() > SHOWN {
        format!("{} points ({}, …)", indices.len(), head.join(", "))
    } else {
        format!("points {}", head.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collinear_message_lists_few_indices_and_counts_many() {
        let few = EstimateError::Collinear {
            set: PointSet::Dst,
            indices: vec![0, 1, 3],
        };
        assert_eq!(
            few.to_string(),
            "points 0, 1, 3 (numbered from 0) of dst are collinear: no four points in general position"
        );
        let many = EstimateError::Collinear {
            set: PointSet::Src,
            indices: (0..20).collect(),
        };
        assert!(
            many.to_string()
                .starts_with("20 points (0, 1, 2, 3, 4, 5, 6, 7, …) (numbered from 0) of src")
        );
    }
}
