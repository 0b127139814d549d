//! The image primitives the detectors, [`crate::orient`], [`crate::enhance`] and [`crate::io`]
//! share: luma ([`luma`]), the Gaussian kernel and blur ([`gaussian`]), area-average downscales
//! ([`downscale`]), f32 planes ([`Plane`]), the quarter turns and mirrorings ([`Dihedral`]) and
//! the row loops compiled for AVX2 ([`lanes`]). Pixel centres are at integer coordinates
//! (CONVENTIONS.md).

mod dihedral;
pub(crate) mod downscale;
pub(crate) mod gaussian;
pub(crate) mod lanes;
pub(crate) mod luma;
mod plane;

pub(crate) use dihedral::Dihedral;
pub(crate) use downscale::{Planes, View, luma_means};
pub(crate) use plane::Plane;
