//! Camera files on the command line (`docam scan --camera`, `docam undistort --camera`): read by
//! [`docam::io::camera_file`] (docam JSON, OpenCV FileStorage YAML, ROS camera_info YAML) and
//! fitted to the size of each photo.

use std::path::Path;

use docam::camera::LensCamera;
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

    /// The camera for a photo of `width × height` pixels ([`LensCamera::for_image`]).
    pub fn for_image(&self, width: u32, height: u32) -> Result<LensCamera, String> {
        self.camera
            .for_image(width, height)
            .map_err(|e| e.to_string())
    }

    /// The camera as calibrated.
    pub fn camera(&self) -> LensCamera {
        self.camera
    }
}
