//! The `--interpolation` argument shared by the commands that resample a photo.

use clap::ValueEnum;
use docam::warp::Interpolation;

/// The resampling.
#[derive(Clone, Copy, ValueEnum)]
pub enum InterpolationArg {
    /// Bilinear (the default).
    Bilinear,
    /// Bicubic (Keys, a = -0.5): sharper.
    Bicubic,
}

impl From<InterpolationArg> for Interpolation {
    fn from(arg: InterpolationArg) -> Self {
        match arg {
            InterpolationArg::Bilinear => Interpolation::Bilinear,
            InterpolationArg::Bicubic => Interpolation::Bicubic,
        }
    }
}
