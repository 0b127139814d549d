//! Hartley's normalization of a point set.
