//! The page's pose and true aspect ratio from its four image corners (Sec. 6).

mod corners;
mod error;
mod focal;
mod paper_size;
mod pose;
mod refine;
mod sec6;

pub use corners::{COLLINEAR_TOLERANCE, PageCorners};
pub use error::RectifyError;
pub use focal::{
    DEFAULT_MAX_RELATIVE_SIGMA, FULL_FRAME_DIAGONAL_MM, FocalConstraint, FocalEstimate, FocalOptions,
    FocalRejection, FocalSource, JointFocal, JointFocalOptions, PRIOR_FOCAL_35MM, focal_constraint,
    focal_from_page, focal_from_pages, focal_prior,
};
pub use paper_size::{
    DEFAULT_SNAP_TOLERANCE, Paper, PaperFit, RECEIPT_MIN_ASPECT, UnknownPaper, snap,
};
pub use pose::PagePose;
pub use refine::{RefineOptions, RefinedPose, refine_pose};
pub use sec6::{EDGE_ON_TOLERANCE, Sec6Pose, estimate_pose};
