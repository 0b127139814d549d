//! Enhancement of the rectified page: the look of a scanner's output.
//!
//! Not part of the paper (which ends at the rectified page, Sec. 6); the methods are the
//! standard ones of document imaging:
//! - [`Mode::Color`] — illumination flattening and white balance in one step: the paper's
//!   background (the light falling on it times the paper's colour) is estimated per channel
//!   ([`flatten`]: block maxima on a copy about 256 px on its short side, a morphological closing
//!   that removes the ink, a smoothing blur) and divided out in linear light, so paper becomes
//!   white and inks keep their colour relative to it; shadows and gradients go with it. A levels
//!   step then sets the white point just below the paper's level, so paper is 255 and ink stays
//!   as dark as it was.
//! - [`Mode::Gray`] — the same on the luma ([`to_gray`]), one channel out.
//! - [`Mode::Bw`] — Sauvola's threshold ([`sauvola`]; J. Sauvola & M. Pietikäinen, "Adaptive
//!   document image binarization", Pattern Recognition 33, 2000) on the flattened grey page, with
//!   a window from the text's stroke width ([`text_window`]) and integral images
//!   ([`IntegralImage`]), so the cost per pixel does not depend on the window. Output 0 / 255.
//! - [`Mode::Photo`] — geometry only: the page as warped.
//!
//! ```
//! use docam::enhance::{enhance, EnhanceOptions, Mode};
//! use docam::image::{Image, PixelFormat};
//! // A page lit from the left: paper from 120 to 220, with a dark bar.
//! let page = Image::from_fn(400, 300, PixelFormat::Rgb, |x, y, p| {
//!     let light = 120.0 + 100.0 * f64::from(x) / 399.0;
//!     let ink = (140..150).contains(&y) && (50..350).contains(&x);
//!     let v = if ink { light * 0.1 } else { light };
//!     p.copy_from_slice(&[v as u8, v as u8, (v * 0.95) as u8]);
//! })?;
//! let flat = enhance(&page, &EnhanceOptions::default())?; // Mode::Color
//! assert_eq!(flat.pixel(20, 20), Some(&[255u8, 255, 255][..]));
//! assert_eq!(flat.pixel(380, 280), Some(&[255u8, 255, 255][..]));
//! assert!(flat.pixel(200, 145).unwrap()[0] < 110);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod background;
mod binarize;
mod integral;

use std::str::FromStr;

use crate::image::{Image, ImageError, PixelFormat};

pub use background::flatten;
pub use binarize::{sauvola, text_window};
pub use integral::{IntegralImage, WindowSums};

/// Sauvola's default sensitivity k (with R = 128). On flattened generated pages (8 MP photos with
/// shading and a shadow, as in crates/docam/tests/enhance.rs) k = 0.4 had the best worst-case ink
/// F-measure against the clean page of 0.1, 0.2, …, 0.5 (0.86 against 0.75 at 0.2 and 0.81 at 0.5).
pub const DEFAULT_SAUVOLA_K: f64 = 0.4;

/// What the enhancement makes of the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Mode {
    /// White paper, flattened illumination, ink colours kept (the default: a scanner's output).
    #[default]
    Color,
    /// As `Color` on the luma: one grey channel.
    Gray,
    /// Black and white (0 / 255), one channel: Sauvola's threshold on the flattened grey page.
    Bw,
    /// Geometry only: the warped photo as it is.
    Photo,
}

impl Mode {
    /// Every mode, in the order of the command line's help.
    pub const ALL: [Mode; 4] = [Mode::Color, Mode::Gray, Mode::Bw, Mode::Photo];

    /// The lower-case name: `color`, `gray`, `bw`, `photo` (the values of `docam scan --mode`).
    ///
    /// ```
    /// assert_eq!(docam::enhance::Mode::Bw.name(), "bw");
    /// ```
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Mode::Color => "color",
            Mode::Gray => "gray",
            Mode::Bw => "bw",
            Mode::Photo => "photo",
        }
    }
}

impl FromStr for Mode {
    type Err = EnhanceError;

    /// The mode named as [`Mode::name`] spells it (ASCII case ignored; `grey` and `colour` too).
    ///
    /// ```
    /// use docam::enhance::Mode;
    /// assert_eq!("Gray".parse::<Mode>()?, Mode::Gray);
    /// assert!("sepia".parse::<Mode>().is_err());
    /// # Ok::<(), docam::enhance::EnhanceError>(())
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "color" | "colour" => Ok(Mode::Color),
            "gray" | "grey" => Ok(Mode::Gray),
            "bw" => Ok(Mode::Bw),
            "photo" => Ok(Mode::Photo),
            _ => Err(EnhanceError::UnknownMode(s.to_owned())),
        }
    }
}

/// An error of the enhancement.
#[derive(Debug, thiserror::Error)]
pub enum EnhanceError {
    /// A mode name that is none of `color`, `gray`, `bw`, `photo`.
    #[error("unknown mode {0:?} (expected color, gray, bw or photo)")]
    UnknownMode(String),
    /// An option has a value that cannot work.
    #[error("{name} must be {expected}, got {value}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// What it must be.
        expected: &'static str,
        /// The value given.
        value: f64,
    },
    /// A function that needs a one-channel image was given another.
    #[error("expected a grey image, got {0:?}")]
    NotGray(PixelFormat),
    /// The thread pool could not be made.
    #[error("cannot start {threads} worker threads: {source}")]
    Threads {
        /// The number of threads asked for.
        threads: usize,
        /// What the thread pool reported.
        source: rayon::ThreadPoolBuildError,
    },
    /// The output image could not be made.
    #[error("image: {0}")]
    Image(#[from] ImageError),
}

/// The settings of [`enhance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnhanceOptions {
    /// The mode. Default: [`Mode::Color`].
    pub mode: Mode,
    /// Sauvola's k for [`Mode::Bw`], in (0, 1). Default: [`DEFAULT_SAUVOLA_K`].
    pub sauvola_k: f64,
    /// The side of Sauvola's square window (pixels, odd; an even value is made odd by adding 1)
    /// for [`Mode::Bw`]; `None` takes it from the text ([`text_window`]). Default: `None`.
    pub window: Option<u32>,
    /// Worker threads: 0 = all cores (rayon's global pool), n = a pool of n threads, made on
    /// first use and kept (1 for one core). Default: 0.
    pub threads: usize,
}

impl Default for EnhanceOptions {
    fn default() -> Self {
        Self {
            mode: Mode::Color,
            sauvola_k: DEFAULT_SAUVOLA_K,
            window: None,
            threads: 0,
        }
    }
}

/// The page enhanced by `options.mode` (see the module docs). [`Mode::Color`] keeps the pixel
/// format (grey stays grey; alpha is copied); [`Mode::Gray`] and [`Mode::Bw`] give a grey image;
/// [`Mode::Photo`] gives a copy.
///
/// # Errors
/// [`EnhanceError::InvalidOption`] for a k outside (0, 1) or a window of 0 (Bw only);
/// [`EnhanceError::Threads`] when the thread pool cannot be made.
pub fn enhance(page: &Image, options: &EnhanceOptions) -> Result<Image, EnhanceError> {
    if options.mode == Mode::Bw {
        check_bw(options)?;
    }
    let run = || -> Result<Image, EnhanceError> {
        match options.mode {
            Mode::Photo => Ok(page.clone()),
            Mode::Color => flatten(page),
            Mode::Gray => flatten(&to_gray(page)?),
            Mode::Bw => sauvola_flat(&flatten(&to_gray(page)?)?, options),
        }
    };
    crate::threads::install(options.threads, run).map_err(|source| EnhanceError::Threads {
        threads: options.threads,
        source,
    })?
}

/// [`Mode::Bw`]'s second half: the black and white of a page that [`Mode::Gray`] made
/// (Sauvola's threshold with `options.sauvola_k` and `options.window`, else [`text_window`]), so
/// that a caller can keep both; `enhance(page, Bw)` is `binarize(enhance(page, Gray))`.
///
/// # Errors
/// As [`enhance`] for [`Mode::Bw`]; [`EnhanceError::NotGray`] for a colour image.
pub fn binarize(flat: &Image, options: &EnhanceOptions) -> Result<Image, EnhanceError> {
    check_bw(options)?;
    crate::threads::install(options.threads, || sauvola_flat(flat, options)).map_err(|source| {
        EnhanceError::Threads {
            threads: options.threads,
            source,
        }
    })?
}

fn sauvola_flat(flat: &Image, options: &EnhanceOptions) -> Result<Image, EnhanceError> {
    let window = options.window.unwrap_or_else(|| text_window(flat));
    sauvola(flat, window, options.sauvola_k)
}

/// Refuses a Sauvola k outside (0, 1) and a window of 0.
fn check_bw(options: &EnhanceOptions) -> Result<(), EnhanceError> {
    let k = options.sauvola_k;
    if !(k.is_finite() && k > 0.0 && k < 1.0) {
        return Err(EnhanceError::InvalidOption {
            name: "sauvola k",
            expected: "in (0, 1)",
            value: k,
        });
    }
    if options.window == Some(0) {
        return Err(EnhanceError::InvalidOption {
            name: "the window",
            expected: "at least 1 pixel",
            value: 0.0,
        });
    }
    Ok(())
}

/// The luma of an image as one grey channel: the ITU-R BT.601 weighting of the sRGB code values,
/// in 8-bit fixed point, rounded. Grey is copied; alpha is dropped.
///
/// ```
/// use docam::enhance::to_gray;
/// use docam::image::{Image, PixelFormat};
/// let img = Image::filled(2, 1, PixelFormat::Rgb, &[255, 0, 0])?;
/// assert_eq!(to_gray(&img)?.data(), &[77, 77]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`EnhanceError::Image`] only if the grey image cannot be allocated.
pub fn to_gray(image: &Image) -> Result<Image, EnhanceError> {
    let c = image.channels();
    if c == 1 {
        return Ok(image.clone());
    }
    let data = image
        .data()
        .chunks_exact(c)
        .map(crate::imgproc::luma::luma_u8)
        .collect();
    Ok(Image::from_vec(
        image.width(),
        image.height(),
        PixelFormat::Gray,
        data,
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mode_parses_from_its_name() {
        for mode in Mode::ALL {
            assert_eq!(mode.name().parse::<Mode>().unwrap(), mode);
        }
        assert!(matches!(
            "blue".parse::<Mode>(),
            Err(EnhanceError::UnknownMode(_))
        ));
    }

    #[test]
    fn bw_is_the_binarized_gray_page() {
        // Shaded paper with strokes.
        let page = Image::from_fn(300, 200, PixelFormat::Rgb, |x, y, p| {
            let light = 160 + (x + y) / 8;
            let ink = (x / 7 + y / 11) % 5 == 0;
            p.fill(if ink { 40 } else { light.min(255) as u8 });
        })
        .unwrap();
        let with = |mode| EnhanceOptions {
            mode,
            ..EnhanceOptions::default()
        };
        let gray = enhance(&page, &with(Mode::Gray)).unwrap();
        assert_eq!(
            binarize(&gray, &with(Mode::Bw)).unwrap(),
            enhance(&page, &with(Mode::Bw)).unwrap()
        );
    }

    #[test]
    fn bw_options_that_cannot_work_are_refused() {
        let page = Image::filled(8, 8, PixelFormat::Gray, &[200]).unwrap();
        for k in [0.0, 1.0, f64::NAN] {
            let options = EnhanceOptions {
                mode: Mode::Bw,
                sauvola_k: k,
                ..EnhanceOptions::default()
            };
            assert!(matches!(
                enhance(&page, &options),
                Err(EnhanceError::InvalidOption { .. })
            ));
        }
        let options = EnhanceOptions {
            mode: Mode::Bw,
            window: Some(0),
            ..EnhanceOptions::default()
        };
        assert!(matches!(
            enhance(&page, &options),
            Err(EnhanceError::InvalidOption { .. })
        ));
    }

    #[test]
    fn photo_mode_is_the_identity() {
        let page =
            Image::from_fn(5, 3, PixelFormat::Rgb, |x, y, p| p.fill((x * 40 + y) as u8)).unwrap();
        let options = EnhanceOptions {
            mode: Mode::Photo,
            ..EnhanceOptions::default()
        };
        assert_eq!(enhance(&page, &options).unwrap(), page);
    }

    #[test]
    fn gray_and_bw_give_one_channel_color_keeps_the_format() {
        let page = Image::filled(40, 30, PixelFormat::Rgba, &[200, 190, 180, 77]).unwrap();
        for (mode, format) in [
            (Mode::Color, PixelFormat::Rgba),
            (Mode::Gray, PixelFormat::Gray),
            (Mode::Bw, PixelFormat::Gray),
        ] {
            let out = enhance(
                &page,
                &EnhanceOptions {
                    mode,
                    ..EnhanceOptions::default()
                },
            )
            .unwrap();
            assert_eq!(
                (out.format(), out.width(), out.height()),
                (format, 40, 30),
                "{mode:?}"
            );
        }
        let color = enhance(&page, &EnhanceOptions::default()).unwrap();
        assert!(
            color
                .data()
                .chunks_exact(4)
                .all(|p| p == [255, 255, 255, 77])
        );
    }
}
