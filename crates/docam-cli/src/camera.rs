//! Camera files on the command line (`docam scan --camera`, `docam undistort --camera`): read by
//! [`docam::io::camera_file`] (docam JSON, OpenCV FileStorage YAML, ROS camera_info YAML) and
//! fitted to the size of each photo.

use std::path::Path;

use docam::camera::{Intrinsics, LensCamera};
use docam::io;

/// A calibrated camera read from a file.
#[derive(Clone)]
pub struct CameraModel {
    camera: LensCamera,
    path: String,
}

impl CameraModel {
    /// Reads the camera file at `path` (any of the three layouts).
    pub fn read(path: &Path) -> Result<Self, String> {
        let camera = io::read_camera_file(path).map_err(|e| match e {
            io::CameraFileError::Read { .. } => e.to_string(),
            other => format!("{}: {other}", path.display()),
        })?;
        Ok(Self {
            camera,
            path: path.display().to_string(),
        })
    }

    /// The file's path as given.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The camera for a photo of `width × height` pixels: the calibrated one, with K scaled when
    /// the photo is the calibrated size resized (same aspect within a pixel); any other size is
    /// an error. The distortion, a function of normalized coordinates, does not change.
    pub fn for_image(&self, width: u32, height: u32) -> Result<LensCamera, String> {
        let c = &self.camera;
        if (width, height) == (c.width, c.height) {
            return Ok(*c);
        }
        let scale = f64::from(width) / f64::from(c.width);
        if (f64::from(c.height) * scale - f64::from(height)).abs() > 1.0 {
            return Err(format!(
                "the camera was calibrated for {}×{} images; this image is {width}×{height}",
                c.width, c.height
            ));
        }
        // pixel centres: u' + ½ = scale (u + ½)
        let shift = |p: f64| scale * (p + 0.5) - 0.5;
        let k = c.intrinsics;
        let intrinsics = Intrinsics {
            fx: k.fx * scale,
            fy: k.fy * scale,
            skew: k.skew * scale,
            cx: shift(k.cx),
            cy: shift(k.cy),
        };
        Ok(LensCamera {
            intrinsics,
            distortion: c.distortion,
            width,
            height,
        })
    }
}
