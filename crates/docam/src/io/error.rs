//! The error type of the io module.

use std::path::PathBuf;

use crate::image::ImageError;

/// Why an image or document could not be read or written.
///
/// Each variant names the problem with the file, not only the operation that met it; the path
/// is part of the variants for file-system failures. Decoding errors of [`super::decode_image`]
/// have no path (the bytes may not come from a file): [`super::read_image`] reports them as they
/// are, and a caller that reads many files names the file alongside.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The file could not be opened or read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the operating system reported.
        source: std::io::Error,
    },
    /// The output could not be written (creating, writing, syncing or renaming the temporary
    /// file in the destination directory). The destination, if it existed, is unchanged.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The destination file.
        path: PathBuf,
        /// What the operating system reported.
        source: std::io::Error,
    },
    /// The bytes start with the signature of neither a JPEG nor a PNG file, nor of another
    /// known image format.
    #[error("not an image: the file starts with neither the JPEG nor the PNG signature")]
    NotAnImage,
    /// An image format that is recognised by its signature but not read (GIF, WebP, TIFF, …).
    #[error("unsupported image format: {format} (docam reads JPEG and PNG)")]
    UnsupportedFormat {
        /// The format recognised from the first bytes.
        format: &'static str,
    },
    /// A JPEG or PNG file using a feature that is not supported (e.g. CMYK or arithmetic-coded
    /// JPEG).
    #[error("unsupported {format} file: {feature}")]
    UnsupportedFeature {
        /// "JPEG" or "PNG".
        format: &'static str,
        /// What the file uses.
        feature: String,
    },
    /// The file ends before its image data does.
    #[error("truncated {format} file: the data ends before the image is complete")]
    Truncated {
        /// "JPEG" or "PNG".
        format: &'static str,
    },
    /// The file's structure or compressed data is invalid.
    #[error("corrupt {format} file: {detail}")]
    Corrupt {
        /// "JPEG" or "PNG".
        format: &'static str,
        /// What the decoder found wrong.
        detail: String,
    },
    /// The header declares more pixels than [`super::ReadOptions::max_pixels`] allows; nothing of
    /// the image's size was allocated.
    #[error(
        "image too large: {width}×{height} = {} pixels exceeds the limit of {max_pixels}",
        *width as u64 * *height as u64
    )]
    TooLarge {
        /// The width in the header (pixels).
        width: u32,
        /// The height in the header (pixels).
        height: u32,
        /// The limit in force (pixels).
        max_pixels: u64,
    },
    /// An image too large for the output format (a JPEG side is at most 65 535 pixels).
    #[error(
        "a {width}×{height} image cannot be written as {format}: at most {max_side} pixels a side"
    )]
    TooLargeForFormat {
        /// The image width (pixels).
        width: u32,
        /// The image height (pixels).
        height: u32,
        /// The output format.
        format: &'static str,
        /// The largest side the format allows (pixels).
        max_side: u32,
    },
    /// A JPEG quality outside 1–100.
    #[error("JPEG quality must be 1 to 100, got {0}")]
    InvalidQuality(u8),
    /// A resolution (dots per inch) that is not finite and positive, or outside what the file
    /// format stores.
    #[error("invalid resolution: {0}")]
    InvalidResolution(String),
    /// A physical page size that is not finite and positive, or a PDF page side outside the
    /// 3–14 400 pt that viewers support.
    #[error("invalid page size: {0}")]
    InvalidPageSize(String),
    /// Bytes given as a JPEG file that are not one.
    #[error("JPEG data expected, got {found}")]
    NotJpeg {
        /// What the bytes are: a format name, or "no image".
        found: &'static str,
    },
    /// A PDF with no pages was to be written.
    #[error("a PDF document needs at least one page")]
    EmptyDocument,
    /// A bilevel page ([`super::PdfDocument::add_bilevel`]) was given a colour image.
    #[error("a bilevel page needs a grey image")]
    NotGray,
    /// No JPEG quality gives a file within the size asked for.
    #[error("no JPEG quality fits {max_bytes} bytes: quality 1 takes {smallest}")]
    SizeLimit {
        /// The limit (bytes).
        max_bytes: usize,
        /// The size at quality 1 (bytes).
        smallest: usize,
    },
    /// The encoder failed.
    #[error("cannot encode {format}: {detail}")]
    Encode {
        /// The output format.
        format: &'static str,
        /// What the encoder reported.
        detail: String,
    },
    /// The decoded pixels do not form a valid [`crate::image::Image`].
    #[error("decoded image is invalid: {0}")]
    Image(#[from] ImageError),
}
