//! The pinhole camera of Sec. 5.
