//! Telling the file format from its first bytes (its signature), never from the file name.

use super::IoError;

/// The image formats docam reads and writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ImageFormat {
    /// JPEG (JFIF or Exif), ISO/IEC 10918-1: starts with the SOI marker FF D8 and a marker FF.
    Jpeg,
    /// PNG, ISO/IEC 15948: starts with the 8-byte signature 89 `PNG` 0D 0A 1A 0A.
    Png,
}

impl ImageFormat {
    /// The format's usual name: "JPEG" or "PNG".
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            ImageFormat::Jpeg => "JPEG",
            ImageFormat::Png => "PNG",
        }
    }
}

/// The PNG file signature (ISO/IEC 15948, 5.2).
pub(crate) const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];

/// The format of an encoded image, from its signature.
///
/// ```
/// use docam::io::{detect_format, ImageFormat, IoError};
/// assert_eq!(detect_format(&[0xFF, 0xD8, 0xFF, 0xE0])?, ImageFormat::Jpeg);
/// assert!(matches!(
///     detect_format(b"GIF89a\x01\x00"),
///     Err(IoError::UnsupportedFormat { format: "GIF" })
/// ));
/// assert!(matches!(detect_format(b"hello"), Err(IoError::NotAnImage)));
/// # Ok::<(), IoError>(())
/// ```
///
/// # Errors
/// [`IoError::UnsupportedFormat`] for a recognised signature of another format (GIF, WebP, TIFF,
/// BMP, HEIF/AVIF, JPEG 2000, JPEG XL, PDF), [`IoError::NotAnImage`] otherwise.
pub fn detect_format(bytes: &[u8]) -> Result<ImageFormat, IoError> {
    if bytes.starts_with(&[0xFF, 0xD8, 0xFF]) {
        return Ok(ImageFormat::Jpeg);
    }
    if bytes.starts_with(&PNG_SIGNATURE) {
        return Ok(ImageFormat::Png);
    }
    let other = if bytes.starts_with(b"GIF87a") || bytes.starts_with(b"GIF89a") {
        Some("GIF")
    } else if bytes.starts_with(b"RIFF") && bytes.get(8..12) == Some(b"WEBP") {
        Some("WebP")
    } else if bytes.starts_with(b"II*\0") || bytes.starts_with(b"MM\0*") {
        Some("TIFF")
    } else if bytes.starts_with(b"BM") && bytes.len() >= 14 {
        Some("BMP")
    } else if bytes.get(4..8) == Some(b"ftyp") {
        Some("HEIF/AVIF (ISO base media file)")
    } else if bytes.starts_with(&[0, 0, 0, 0x0C, b'j', b'P', b' ', b' ']) {
        Some("JPEG 2000")
    } else if bytes.starts_with(&[0xFF, 0x0A])
        || bytes.starts_with(&[0, 0, 0, 0x0C, b'J', b'X', b'L', b' '])
    {
        Some("JPEG XL")
    } else if bytes.starts_with(b"%PDF-") {
        Some("PDF")
    } else {
        None
    };
    match other {
        Some(format) => Err(IoError::UnsupportedFormat { format }),
        None => Err(IoError::NotAnImage),
    }
}
