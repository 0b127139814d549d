//! Homography estimation (App. A).
