//! A photo to scan: its displayed pixels and what its file says about the camera.

use std::path::Path;
use std::time::Instant;

use crate::image::Image;
use crate::io::{self, IoError, ReadOptions};

/// A decoded photo (EXIF orientation applied, CONVENTIONS.md), ready for [`super::scan`].
#[derive(Debug, Clone, PartialEq)]
pub struct Photo {
    /// The displayed pixels.
    pub image: Image,
    /// The EXIF focal length in pixels of this image ([`io::ExifInfo`]), if the file gives one.
    pub exif_focal_px: Option<f64>,
    /// The name it is reported under (the path it was opened from); `None` for pixels in memory.
    pub name: Option<String>,
    /// Milliseconds spent reading and decoding it (0 for pixels in memory).
    pub decode_ms: f64,
}

impl Photo {
    /// Reads and decodes a JPEG or PNG file ([`io::read_image`]).
    ///
    /// # Errors
    /// [`IoError`] when the file cannot be read or is not a supported image.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, IoError> {
        let path = path.as_ref();
        let start = Instant::now();
        let decoded = io::read_image(path, &ReadOptions::default())?;
        Ok(Self {
            image: decoded.image,
            exif_focal_px: decoded.exif.focal_px,
            name: Some(path.display().to_string()),
            decode_ms: ms_since(start),
        })
    }

    /// Decodes a JPEG or PNG file's bytes ([`io::decode_image`]).
    ///
    /// # Errors
    /// [`IoError`] when the bytes are not a supported image.
    pub fn decode(bytes: &[u8]) -> Result<Self, IoError> {
        let start = Instant::now();
        let decoded = io::decode_image(bytes, &ReadOptions::default())?;
        Ok(Self {
            image: decoded.image,
            exif_focal_px: decoded.exif.focal_px,
            name: None,
            decode_ms: ms_since(start),
        })
    }
}

impl From<Image> for Photo {
    /// Pixels in memory, without EXIF.
    fn from(image: Image) -> Self {
        Self {
            image,
            exif_focal_px: None,
            name: None,
            decode_ms: 0.0,
        }
    }
}

/// Milliseconds since `start`.
#[must_use]
pub fn ms_since(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}
