//! The page's pose and true aspect ratio from its four image corners (Sec. 6).

mod corners;
mod error;
mod pose;
mod sec6;

pub use corners::{COLLINEAR_TOLERANCE, PageCorners};
pub use error::RectifyError;
pub use pose::PagePose;
pub use sec6::{EDGE_ON_TOLERANCE, Sec6Pose, estimate_pose};
