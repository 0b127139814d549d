//! The scanner: from a photo of a page to the flat page at its true aspect ratio, with a report
//! of what was found and done. [`scan`] is the entry point; the CLI's `docam scan` is this plus
//! files and printing.
//!
//! A scan runs in two stages:
//! 1. [`locate`]: the page's corners, given or found by the page detector
//!    ([`crate::detect::detect_page`]), in the report order of [`PageCorners`](crate::rectify::PageCorners) (CONVENTIONS.md).
//! 2. [`scan_located`]: K by [`FocalPolicy`] → the plane pose by Sec. 6 → the output size from
//!    the true aspect and the dpi → the warp → the enhancement → the turn upright.
//!
//! Photos from one camera share one K: [`locate`] them all, fit its focal length (and its
//! principal point, when the pages determine it) with [`joint_focal`] and give it as
//! [`FocalPolicy::SameCamera`] to [`scan_located`]; each photo is decoded once.
//!
//! With [`OrientPolicy::Auto`] the page is turned by a quarter turn so that its text is upright
//! ([`crate::orient`]); the corners stay those of the page as it lay in the photo, and the turned
//! page's top-left corner is `corners[rotation.top_left_corner()]`. A turn of 90° or 270° swaps
//! the output's width and height and the paper's: an A4 page photographed sideways comes out
//! portrait, 2480 × 3508 at 300 dpi.
//!
//! With a calibrated lens ([`FocalPolicy::Lens`]) the page is found on the undistorted photo (given
//! corners are undistorted), the geometry of Sec. 6, which holds for the ideal pinhole image only,
//! is computed there, and the warp maps each output pixel through the page homography to the ideal
//! image and on through the distortion to the photo ([`crate::warp::warp_through_lens`]), so that the
//! page's straight edges come out straight.
//!
//! ```no_run
//! use docam::scan::{scan, Photo, ScanOptions};
//! let scanned = scan(&Photo::open("page.jpg")?, None, &ScanOptions::default())?;
//! docam::io::write_png("page-scan.png", &scanned.page, &Default::default())?;
//! println!("{}", serde_json::to_string_pretty(&scanned.report)?);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod geometry;
mod limits;
mod locate;
mod page;
mod photo;
mod report;

use nalgebra::Vector2;

use crate::camera::{CameraError, Intrinsics, LensCamera};
use crate::detect::{DetectError, DetectOptions};
use crate::enhance::{EnhanceError, Mode};
use crate::estimate::EstimateError;
use crate::image::{Image, ImageError};
use crate::rectify::{self, FocalRejection, Paper, RectifyError};
use crate::warp::{Interpolation, WarpError};

pub use geometry::output_size;
pub use limits::{
    DEFAULT_MAX_OUTPUT_PIXELS, DEFAULT_MAX_PAGE_BYTES, MAX_THREADS, ScanLimits, page_bytes,
};
pub use locate::{CornersSource, Located, joint_focal, locate};
pub use page::scan_located;
pub use photo::{Photo, ms_since};
pub use report::{
    CameraReport, FocalReport, LOW_CONFIDENCE, OcrReport, OrientationReport, OutputReport,
    PlaneReport, ScanReport, ScanWarning, Timing,
};

/// An error of a scan.
#[derive(Debug, thiserror::Error)]
pub enum ScanError {
    /// The corners or K do not describe a page that a camera can see.
    #[error("{0}")]
    Rectify(#[from] RectifyError),
    /// The corners admit no homography (degenerate; normally refused earlier as no rectangle).
    #[error("{0}")]
    Estimate(#[from] EstimateError),
    /// The warp failed (e.g. an output too large to address).
    #[error("warp: {0}")]
    Warp(#[from] WarpError),
    /// A corner where the lens distortion cannot be inverted (far outside the calibrated field).
    #[error("corner {index} cannot be undistorted: the lens model cannot be inverted there")]
    Undistort {
        /// The corner (0 = TL, 1 = TR, 2 = BR, 3 = BL).
        index: usize,
    },
    /// No page was found in the photo.
    #[error("{0}")]
    Detect(#[from] DetectError),
    /// The camera does not fit the photo (another image size), or its K is singular.
    #[error("{0}")]
    Camera(#[from] CameraError),
    /// `--same-camera`: the pages do not determine one focal length.
    #[error("no focal length from these pages: {0}")]
    JointFocal(FocalRejection),
    /// The enhancement failed.
    #[error("enhance: {0}")]
    Enhance(#[from] EnhanceError),
    /// The page could not be turned upright (its pixels could not be copied).
    #[error("turning the page upright: {0}")]
    Rotate(ImageError),
    /// The output page would exceed a [`ScanLimits`] ceiling; nothing was allocated.
    #[error("the page would be {width}×{height} px, {exceeded}{}", lower_hint(*.max_dpi))]
    OutputTooLarge {
        /// The output's width (pixels).
        width: u32,
        /// The output's height (pixels).
        height: u32,
        /// Which ceiling, by how much.
        exceeded: LimitExceeded,
        /// The highest dpi within every ceiling, when the size comes from a dpi (a paper size).
        max_dpi: Option<f64>,
    },
    /// More worker threads than [`MAX_THREADS`].
    #[error("{0} worker threads asked for; at most {MAX_THREADS}")]
    TooManyThreads(usize),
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
}

/// The [`ScanLimits`] ceiling an output page exceeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum LimitExceeded {
    /// [`ScanLimits::max_output_pixels`].
    #[error("{:.1} Mpx, above the limit of {:.1} Mpx", mega(*pixels), mega(*limit))]
    Pixels {
        /// The output's pixel count.
        pixels: u64,
        /// The ceiling.
        limit: u64,
    },
    /// [`ScanLimits::max_page_bytes`] ([`page_bytes`]).
    #[error("needing {:.1} GiB at once, above the limit of {:.1} GiB", gib(*bytes), gib(*limit))]
    Memory {
        /// The page stage's peak bytes.
        bytes: u64,
        /// The ceiling.
        limit: u64,
    },
}

fn mega(n: u64) -> f64 {
    n as f64 / 1e6
}

fn gib(n: u64) -> f64 {
    n as f64 / f64::from(1u32 << 30)
}

/// How to lower a request that exceeds a limit.
fn lower_hint(max_dpi: Option<f64>) -> String {
    match max_dpi {
        Some(dpi) => format!(": lower the dpi to at most {}", dpi.floor()),
        None => ": its size comes from the corners (no paper size); give corners within the photo"
            .to_owned(),
    }
}

/// Where the intrinsic matrix K comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FocalPolicy {
    /// A calibrated pinhole camera, in the pixels of the displayed image.
    Camera(Intrinsics),
    /// A calibrated camera with lens distortion (`--camera FILE`), for the photo's size or for
    /// the photo's size before it was resized ([`LensCamera::for_image`] scales K). The page is
    /// found on the undistorted photo and the warp goes through the distortion (module docs).
    Lens(LensCamera),
    /// A focal length in pixels (`--focal PX`), principal point at the image centre, square pixels.
    Given(f64),
    /// The camera fitted jointly to a batch of pages from one camera (`--same-camera`,
    /// [`joint_focal`]): f, and the principal point when the batch determined it, for the photos'
    /// size ([`rectify::SharedCamera::intrinsics_for`] adapts it to another size).
    SameCamera(rectify::SharedCamera),
    /// Try in turn: the EXIF focal length, then the page's own vanishing points under the prior
    /// for the image's kind ([`rectify::fit_page_focal`]: a frontal page leaves f at the prior,
    /// which the report then names). EXIF comes first because on generated scenes its focal
    /// error was p90 1.2 % against 7.3 % from the page (bench/scan/README.md).
    Auto,
}

/// Which paper size the page is snapped to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PaperPolicy {
    /// The nearest standard size within the tolerance ([`rectify::snap`]), else none.
    Auto,
    /// This size, whatever the measured aspect (in the measured orientation).
    Fixed(Paper),
    /// Keep the measured aspect; no physical size.
    None,
}

/// Whether the page is turned so that its text is upright.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OrientPolicy {
    /// Turn the enhanced page by the quarter turn [`crate::orient::detect_orientation`] finds;
    /// a page without enough text to tell is kept as it lay.
    #[default]
    Auto,
    /// Keep the page as it lay in the photo: its top is the side nearest the top of the photo
    /// ([`PageCorners::from_points`](crate::rectify::PageCorners::from_points)).
    None,
}

impl OrientPolicy {
    /// The name in reports: `auto` or `none`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            OrientPolicy::Auto => "auto",
            OrientPolicy::None => "none",
        }
    }
}

/// The settings of a scan.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanOptions {
    /// Where K comes from. Default: [`FocalPolicy::Auto`].
    pub focal: FocalPolicy,
    /// Snapping to a paper size. Default: [`PaperPolicy::Auto`].
    pub paper: PaperPolicy,
    /// The relative tolerance of [`PaperPolicy::Auto`]. Default: [`rectify::DEFAULT_SNAP_TOLERANCE`].
    pub snap_tolerance: f64,
    /// Output resolution (dots per inch) when the page's physical size is known. Default: 300.
    pub dpi: f64,
    /// The warp's interpolation. Default: bilinear.
    pub interpolation: Interpolation,
    /// Worker threads of the warp and the enhancement (0 = all cores; at most [`MAX_THREADS`]).
    /// Default: 0.
    pub threads: usize,
    /// The enhancement of the warped page ([`crate::enhance::enhance`]). Default: [`Mode::Color`], a flat
    /// white page.
    pub mode: Mode,
    /// Turning the page upright. Default: [`OrientPolicy::Auto`].
    pub orient: OrientPolicy,
    /// The page detector's settings ([`locate`]; its K is set from `focal` when that is a
    /// camera).
    pub detect: DetectOptions,
    /// The ceilings of the output page, checked before it is allocated. Default: [`ScanLimits`]'s.
    pub limits: ScanLimits,
}

impl Default for ScanOptions {
    fn default() -> Self {
        Self {
            focal: FocalPolicy::Auto,
            paper: PaperPolicy::Auto,
            snap_tolerance: rectify::DEFAULT_SNAP_TOLERANCE,
            dpi: 300.0,
            interpolation: Interpolation::Bilinear,
            threads: 0,
            mode: Mode::Color,
            orient: OrientPolicy::Auto,
            detect: DetectOptions::default(),
            limits: ScanLimits::default(),
        }
    }
}

/// A scanned page: the flat page, the report and what to check.
#[derive(Debug, Clone)]
pub struct Scan {
    /// The flat page, enhanced and turned upright as the options say.
    pub page: Image,
    /// With [`Mode::Bw`], the flattened grey page the black and white was made from, turned as
    /// the page: what text recognition reads best ([`Scan::ocr_page`]).
    pub flat_gray: Option<Image>,
    /// What was found and done (serializes to the `docam scan` report).
    pub report: ScanReport,
    /// What the caller should look at.
    pub warnings: Vec<ScanWarning>,
}

impl Scan {
    /// The page to recognise the text of: the flattened page before binarization
    /// ([`Scan::flat_gray`]) with [`Mode::Bw`], else the page.
    #[must_use]
    pub fn ocr_page(&self) -> &Image {
        self.flat_gray.as_ref().unwrap_or(&self.page)
    }
}

/// Scans the page in `photo`: [`locate`] (the page detector, unless `corners` are given, in any
/// order), then [`scan_located`].
///
/// ```
/// use docam::enhance::Mode;
/// use docam::image::{Image, PixelFormat};
/// use docam::scan::{scan, FocalPolicy, PaperPolicy, Photo, ScanOptions};
/// use nalgebra::Vector2;
/// // A photo of a page seen head-on: a 300 × 200 px bright rectangle.
/// let photo = Image::from_fn(400, 300, PixelFormat::Gray, |x, y, p| {
///     p[0] = if (50..350).contains(&x) && (50..250).contains(&y) { 230 } else { 20 }
/// })?;
/// let v = Vector2::new;
/// let corners = [v(49.5, 49.5), v(349.5, 49.5), v(349.5, 249.5), v(49.5, 249.5)];
/// let options = ScanOptions {
///     focal: FocalPolicy::Given(500.0),
///     paper: PaperPolicy::None,
///     mode: Mode::Photo,
///     ..ScanOptions::default()
/// };
/// let scanned = scan(&Photo::from(photo), Some(corners), &options)?;
/// assert!((scanned.report.measured_aspect - 2.0 / 3.0).abs() < 1e-9);
/// assert_eq!((scanned.page.width(), scanned.page.height()), (300, 200));
/// assert!(scanned.page.data().iter().all(|&v| v == 230));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// Those of [`locate`] and [`scan_located`].
pub fn scan(
    photo: &Photo,
    corners: Option<[Vector2<f64>; 4]>,
    options: &ScanOptions,
) -> Result<Scan, ScanError> {
    let located = locate(photo, corners, options)?;
    scan_located(photo, &located, options)
}
