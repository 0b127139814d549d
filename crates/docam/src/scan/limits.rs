//! What one scan may allocate: the output's pixel count and the memory of the page stage (warp,
//! enhancement, turn upright), both checked from the output size before anything is allocated.

use super::{LimitExceeded, ScanError};
use crate::enhance::Mode;
use crate::image::PixelFormat;

/// The default [`ScanLimits::max_output_pixels`]: 200 megapixels (an A4 page at 1400 dpi; twice
/// the largest photo [`crate::io::DEFAULT_MAX_PIXELS`] reads).
pub const DEFAULT_MAX_OUTPUT_PIXELS: u64 = 200_000_000;

/// The default [`ScanLimits::max_page_bytes`]: 4 GiB.
pub const DEFAULT_MAX_PAGE_BYTES: u64 = 4 << 30;

/// The most worker threads a scan accepts ([`super::ScanOptions::threads`]).
pub const MAX_THREADS: usize = 1024;

/// The bytes per pixel of the integral images of [`Mode::Bw`] (a `u32` sum and a `u64` sum of
/// squares, [`crate::enhance::IntegralImage`]).
const INTEGRAL_BYTES_PER_PIXEL: u64 = 12;

/// The ceilings of one scan ([`super::ScanOptions::limits`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScanLimits {
    /// The largest output page, width × height pixels. Default [`DEFAULT_MAX_OUTPUT_PIXELS`].
    pub max_output_pixels: u64,
    /// The most memory the page stage may hold at once ([`page_bytes`]). Default
    /// [`DEFAULT_MAX_PAGE_BYTES`].
    pub max_page_bytes: u64,
}

impl Default for ScanLimits {
    fn default() -> Self {
        Self {
            max_output_pixels: DEFAULT_MAX_OUTPUT_PIXELS,
            max_page_bytes: DEFAULT_MAX_PAGE_BYTES,
        }
    }
}

/// The bytes the page stage holds at its peak for a `width × height` output from a photo of
/// `format` in `mode`: the warped page, plus for [`Mode::Color`] the enhanced page and its turned
/// copy, for [`Mode::Gray`] the grey, flattened and turned pages, for [`Mode::Bw`] the flattened
/// page, its integral images and the binarized page, for [`Mode::Photo`] the turned copy.
/// Saturates at `u64::MAX`.
///
/// ```
/// use docam::enhance::Mode;
/// use docam::image::PixelFormat;
/// use docam::scan::page_bytes;
/// assert_eq!(page_bytes(2480, 3508, PixelFormat::Rgb, Mode::Color), 2480 * 3508 * 9);
/// ```
#[must_use]
pub fn page_bytes(width: u32, height: u32, format: PixelFormat, mode: Mode) -> u64 {
    let warped = format.channels() as u64;
    let per_pixel = match mode {
        Mode::Photo => 2 * warped,
        Mode::Color => 3 * warped,
        Mode::Gray => warped + 3,
        Mode::Bw => warped + 2 + INTEGRAL_BYTES_PER_PIXEL,
    };
    (u64::from(width) * u64::from(height)).saturating_mul(per_pixel)
}

/// Refuses a `width × height` output above `limits` ([`ScanError::OutputTooLarge`]); `dpi` is
/// the resolution its size comes from (`None`: from the corners).
pub(crate) fn check_output(
    (width, height): (u32, u32),
    format: PixelFormat,
    mode: Mode,
    limits: &ScanLimits,
    dpi: Option<f64>,
) -> Result<(), ScanError> {
    let pixels = u64::from(width) * u64::from(height);
    let bytes = page_bytes(width, height, format, mode);
    let exceeded = if pixels > limits.max_output_pixels {
        LimitExceeded::Pixels {
            pixels,
            limit: limits.max_output_pixels,
        }
    } else if bytes > limits.max_page_bytes {
        LimitExceeded::Memory {
            bytes,
            limit: limits.max_page_bytes,
        }
    } else {
        return Ok(());
    };
    // Pixels and bytes grow with the square of the dpi.
    let ratio = |limit: u64, used: u64| limit as f64 / used as f64;
    let scale = ratio(limits.max_output_pixels, pixels)
        .min(ratio(limits.max_page_bytes, bytes))
        .sqrt();
    Err(ScanError::OutputTooLarge {
        width,
        height,
        exceeded,
        max_dpi: dpi.map(|d| d * scale),
    })
}
