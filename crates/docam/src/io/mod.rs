//! Image and document files: JPEG and PNG in, PNG, JPEG and PDF out; camera files (docam JSON,
//! OpenCV FileStorage YAML, ROS camera_info YAML) in and out ([`camera_file`]).
//!
//! # Reading
//! [`read_image`] (a file) and [`decode_image`] (bytes) tell the format from the signature, never
//! from the file name ([`detect_format`]), check the pixel size declared in the header against
//! [`ReadOptions::max_pixels`] **before** the image is allocated, decode into an
//! [`Image`] (8-bit gray, RGB or RGBA; see below), read the EXIF block and
//! apply its orientation ([`Orientation`]), so that every coordinate docam takes and gives is in
//! the **displayed** image. The EXIF focal length is turned into pixels by the rule documented
//! in [`ExifInfo`] — FocalLengthIn35mmFilm by the diagonal, else FocalLength with the focal
//! plane resolution — and returned in [`ExifInfo`].
//!
//! Layouts: JPEG gray and YCbCr/RGB (baseline and progressive) decode to gray and RGB; CMYK,
//! arithmetic-coded, 12-bit and hierarchical JPEG are refused as unsupported. PNG gray, RGB and
//! RGBA at any bit depth decode to gray, RGB and RGBA with 16-bit samples rounded to the nearest
//! 8-bit value; palette images expand to RGB (RGBA with transparency), gray + alpha to RGBA.
//!
//! # Writing
//! [`write_png`], [`write_jpeg`], [`PdfDocument::write`] and [`write_atomic`] never leave a partial
//! file: they write a temporary file in the destination directory and rename it over the
//! destination, so a failure leaves an existing output as it was.
//!
//! PDF pages are JPEG (DCTDecode), lossless (FlateDecode) or bilevel: one bit per pixel in CCITT
//! Group 4, docam's own encoder ([`encode_ccitt_g4`], ITU-T T.6); a page can carry recognised
//! words as an invisible text layer ([`PdfDocument::add_text_layer`]).
//!
//! Crates: `jpeg-decoder` (decoding), `jpeg-encoder` (encoding, AVX2 at run time), `png`,
//! `kamadak-exif` (the TIFF structure of EXIF), `pdf-writer`, `miniz_oxide` (the PDF's content
//! streams).

mod atomic;
pub mod camera_file;
mod ccitt;
mod error;
mod exif;
mod format;
mod jpeg;
mod limited;
mod orientation;
mod pdf;
mod png;

use std::path::Path;

pub use self::atomic::{write_atomic, write_atomic_with, write_new};
pub use self::camera_file::{
    CameraFile, CameraFileError, CameraFileFormat, CameraMetadata, format_camera,
    format_camera_with, parse_camera, parse_camera_file, read_camera_file,
    read_camera_file_with_metadata, write_camera_file, write_camera_file_with,
};
pub use self::error::IoError;
pub use self::exif::{ExifFocalRule, ExifInfo};
pub use self::format::{ImageFormat, detect_format};
pub use self::jpeg::{ChromaSubsampling, JpegOptions};
pub use self::limited::{MAX_IMAGE_FILE_BYTES, MAX_TEXT_FILE_BYTES, read_limited, read_text};
pub use self::orientation::Orientation;
pub use self::pdf::{
    BILEVEL_THRESHOLD, PAGE_SIDE_RANGE_PT, POINTS_PER_INCH, PageSize, PdfDocument, PdfInfo,
};
pub use self::png::{PngCompression, PngOptions};

use crate::image::{Image, PixelFormat};

/// The default [`ReadOptions::max_pixels`]: 100 megapixels.
pub const DEFAULT_MAX_PIXELS: u64 = 100_000_000;

/// How [`read_image`] and [`decode_image`] read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReadOptions {
    /// The largest width × height (pixels) accepted, checked from the header before the pixels
    /// are allocated. Default [`DEFAULT_MAX_PIXELS`].
    pub max_pixels: u64,
    /// Whether to turn the pixels by the EXIF orientation (default `true`). With `false` the
    /// stored pixels are returned and [`ExifInfo::orientation`] still says how to display them.
    pub apply_orientation: bool,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            max_pixels: DEFAULT_MAX_PIXELS,
            apply_orientation: true,
        }
    }
}

/// A decoded image with what its file says about it.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    /// The pixels: the displayed image, unless [`ReadOptions::apply_orientation`] was off.
    pub image: Image,
    /// The EXIF facts (orientation, focal length); the defaults when the file has no EXIF.
    pub exif: ExifInfo,
    /// The file's format.
    pub format: ImageFormat,
}

/// Refuses a size above the pixel limit.
pub(crate) fn check_pixel_limit(width: u32, height: u32, max_pixels: u64) -> Result<(), IoError> {
    if u64::from(width) * u64::from(height) > max_pixels {
        return Err(IoError::TooLarge {
            width,
            height,
            max_pixels,
        });
    }
    Ok(())
}

/// Decodes a JPEG or PNG file held in memory (see the module documentation).
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam::io::{decode_image, encode_png, ImageFormat, PngOptions, ReadOptions};
/// let img = Image::from_fn(3, 2, PixelFormat::Rgb, |x, y, p| p[0] = (x + 3 * y) as u8)?;
/// let png = encode_png(&img, &PngOptions::default())?;
/// let decoded = decode_image(&png, &ReadOptions::default())?;
/// assert_eq!(decoded.image, img);
/// assert_eq!(decoded.format, ImageFormat::Png);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`IoError::NotAnImage`] and [`IoError::UnsupportedFormat`] from [`detect_format`];
/// [`IoError::TooLarge`] above the pixel limit; [`IoError::Truncated`], [`IoError::Corrupt`]
/// and [`IoError::UnsupportedFeature`] from the decoder.
pub fn decode_image(bytes: &[u8], options: &ReadOptions) -> Result<Decoded, IoError> {
    let format = detect_format(bytes)?;
    let (stored, exif_block) = match format {
        ImageFormat::Jpeg => jpeg::decode(bytes, options.max_pixels)?,
        ImageFormat::Png => png::decode(bytes, options.max_pixels)?,
    };
    let exif = exif_block
        .map(|tiff| ExifInfo::from_tiff(&tiff, stored.width(), stored.height()))
        .unwrap_or_default();
    let image = if options.apply_orientation {
        exif.orientation.apply(stored)?
    } else {
        stored
    };
    Ok(Decoded {
        image,
        exif,
        format,
    })
}

/// Reads and decodes the JPEG or PNG file at `path` (see [`decode_image`]).
///
/// # Errors
/// [`IoError::Read`] when the file cannot be read or is larger than [`MAX_IMAGE_FILE_BYTES`],
/// else as [`decode_image`].
pub fn read_image(path: impl AsRef<Path>, options: &ReadOptions) -> Result<Decoded, IoError> {
    let path = path.as_ref();
    let bytes = read_limited(path, MAX_IMAGE_FILE_BYTES).map_err(|source| IoError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    decode_image(&bytes, options)
}

/// The PNG file of `image` (8 bits per sample, gray, RGB or RGBA as the image).
///
/// # Errors
/// [`IoError::InvalidResolution`] for a resolution that is not positive; [`IoError::Encode`] if
/// the encoder fails.
pub fn encode_png(image: &Image, options: &PngOptions) -> Result<Vec<u8>, IoError> {
    png::encode(image, options)
}

/// The JPEG file of `image` at [`JpegOptions::quality`]. RGBA is written as RGB (JPEG has no
/// alpha channel; the alpha is dropped).
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam::io::{decode_image, encode_jpeg, JpegOptions, ReadOptions};
/// let gray = Image::filled(16, 16, PixelFormat::Gray, &[128])?;
/// let jpeg = encode_jpeg(&gray, &JpegOptions { quality: 75, ..JpegOptions::default() })?;
/// let back = decode_image(&jpeg, &ReadOptions::default())?.image;
/// assert!(back.data().iter().all(|&v| v.abs_diff(128) <= 1));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`IoError::InvalidQuality`] outside 1–100; [`IoError::TooLargeForFormat`] for a side above
/// 65 535 pixels; [`IoError::InvalidResolution`] for a resolution outside 1–65 535 dpi;
/// [`IoError::Encode`] for an EXIF block too large for one APP1 segment.
pub fn encode_jpeg(image: &Image, options: &JpegOptions) -> Result<Vec<u8>, IoError> {
    jpeg::encode(image, options)
}

/// The JPEG file of `image` at the highest quality, at most [`JpegOptions::quality`], whose size
/// is at most `max_bytes`, and that quality: a bisection over the quality, about seven
/// encodings.
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam::io::{encode_jpeg_within, JpegOptions};
/// let noise = Image::from_fn(64, 64, PixelFormat::Gray, |x, y, p| p[0] = ((x * 7919 + y * 104_729) % 251) as u8)?;
/// let (jpeg, quality) = encode_jpeg_within(&noise, &JpegOptions::default(), 2000)?;
/// assert!(jpeg.len() <= 2000 && quality < 90);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`IoError::SizeLimit`] when even quality 1 is larger; else as [`encode_jpeg`].
pub fn encode_jpeg_within(
    image: &Image,
    options: &JpegOptions,
    max_bytes: usize,
) -> Result<(Vec<u8>, u8), IoError> {
    let at = |quality: u8| {
        encode_jpeg(
            image,
            &JpegOptions {
                quality,
                ..options.clone()
            },
        )
    };
    let best = at(options.quality)?;
    if best.len() <= max_bytes {
        return Ok((best, options.quality));
    }
    let smallest = at(1)?;
    if smallest.len() > max_bytes {
        return Err(IoError::SizeLimit {
            max_bytes,
            smallest: smallest.len(),
        });
    }
    // Invariant: quality `lo` fits, `hi` does not.
    let (mut lo, mut hi, mut fit) = (1u8, options.quality, smallest);
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        let bytes = at(mid)?;
        if bytes.len() <= max_bytes {
            (lo, fit) = (mid, bytes);
        } else {
            hi = mid;
        }
    }
    Ok((fit, lo))
}

/// The CCITT Group 4 data (ITU-T T.6, as PDF's CCITTFaxDecode reads it with `/K -1` and the
/// other parameters at their defaults but `/Columns` and `/Rows`, ending with EOFB) of a grey
/// image made bilevel: black below [`BILEVEL_THRESHOLD`].
///
/// # Errors
/// [`IoError::NotGray`] for a colour image.
pub fn encode_ccitt_g4(image: &Image) -> Result<Vec<u8>, IoError> {
    if image.format() != PixelFormat::Gray {
        return Err(IoError::NotGray);
    }
    let w = image.width() as usize;
    let data = image.data();
    Ok(ccitt::encode_g4(w, image.height() as usize, |x, y| {
        data[y * w + x] < BILEVEL_THRESHOLD
    }))
}

/// Writes `image` as a PNG file at `path`, atomically.
///
/// # Errors
/// As [`encode_png`] (nothing is written then), and [`IoError::Write`].
pub fn write_png(
    path: impl AsRef<Path>,
    image: &Image,
    options: &PngOptions,
) -> Result<(), IoError> {
    let bytes = encode_png(image, options)?;
    write_atomic(path, &bytes)
}

/// Writes `image` as a JPEG file at `path`, atomically.
///
/// # Errors
/// As [`encode_jpeg`] (nothing is written then), and [`IoError::Write`].
pub fn write_jpeg(
    path: impl AsRef<Path>,
    image: &Image,
    options: &JpegOptions,
) -> Result<(), IoError> {
    let bytes = encode_jpeg(image, options)?;
    write_atomic(path, &bytes)
}
