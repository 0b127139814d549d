//! The scanner: from a photo of a page and its four corners to the flat page at its true aspect
//! ratio (the data flow of DESIGN.md: choose K → plane pose by Sec. 6 → output size → warp).
//!
//! [`scan_page`] is one page; the `docam scan` command adds decoding, detection, batches, files
//! and reports around it. Coordinates are pixels of the displayed image (x right, y down, (0, 0) at
//! the centre of the top-left pixel); corners are TL, TR, BR, BL of the page as it appears in the
//! output — [`order_corners`] puts four points in that order, the top being the side nearest the
//! top of the photo.
//!
//! With [`OrientPolicy::Auto`] the enhanced page is then turned by a quarter turn so that its
//! text is upright ([`crate::orient`]); the corners stay those of the page as it lay in the photo,
//! and the turned page's top-left corner is `corners[rotation.top_left_corner()]`
//! ([`Rotation::top_left_corner`]). A turn of 90° or 270° swaps the output's width and height
//! and the paper's: an A4 page photographed sideways comes out portrait, 2480 × 3508 at 300 dpi.
//!
//! With a calibrated lens ([`FocalPolicy::Lens`]) the corners, found on the distorted photo, are
//! undistorted ([`LensCamera::undistort_pixel`]) before the geometry of Sec. 6, which holds for
//! the ideal pinhole image only; the warp then maps each output pixel through the page homography
//! to the ideal image and on through the distortion to the photo ([`warp::warp_through_lens`]),
//! so that the page's straight edges come out straight.

mod geometry;

use nalgebra::{Vector2, Vector3};

use crate::camera::{EulerZyz, Intrinsics, LensCamera, NormalizedFrame};
use crate::enhance::{self, EnhanceError, EnhanceOptions, Mode};
use crate::estimate::{self, EstimateError};
use crate::image::{Image, ImageError};
use crate::orient::{self, OrientOptions, PageOrientation, Rotation};
use crate::rectify::{
    self, FocalOptions, FocalSource, PageCorners, Paper, PaperFit, RectifyError, RefineOptions,
};
use crate::warp::{self, Interpolation, WarpError, WarpOptions};

pub use geometry::{order_corners, output_size};

/// Millimetres per inch.
const MM_PER_INCH: f64 = 25.4;

/// An error of [`scan_page`].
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
    /// A lens camera for another image size than the photo's.
    #[error(
        "the camera is for {camera_width}×{camera_height} images; the photo is {width}×{height}"
    )]
    CameraSize {
        /// The camera's image width (pixels).
        camera_width: u32,
        /// The camera's image height (pixels).
        camera_height: u32,
        /// The photo's width (pixels).
        width: u32,
        /// The photo's height (pixels).
        height: u32,
    },
    /// The enhancement failed.
    #[error("enhance: {0}")]
    Enhance(#[from] EnhanceError),
    /// The page could not be turned upright (its pixels could not be copied).
    #[error("turning the page upright: {0}")]
    Rotate(ImageError),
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

/// Where the intrinsic matrix K comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FocalPolicy {
    /// A calibrated pinhole camera, in the pixels of the displayed image.
    Camera(Intrinsics),
    /// A calibrated camera with lens distortion (`--camera FILE`), in the pixels of the displayed
    /// image: its width and height must be the photo's (scale K for a resized photo first). The
    /// corners are undistorted and the warp goes through the distortion (module docs).
    Lens(LensCamera),
    /// A focal length in pixels (`--focal PX`), principal point at the image centre, square pixels.
    Given(f64),
    /// A focal length in pixels fitted jointly to a batch of pages from one camera
    /// (`--same-camera`, [`rectify::focal_from_pages`]).
    SameCamera(f64),
    /// Try in turn (DESIGN.md): the EXIF focal length, the page's own vanishing points
    /// ([`rectify::focal_from_page`], refused when a view is too frontal for f to be observable),
    /// the prior ([`rectify::focal_prior`]). EXIF comes first because on generated scenes its
    /// focal error was p90 1.2 % against 7.3 % from the page (bench/scan/README.md).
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
    /// Keep the page as it lay in the photo: its top is the side nearest the top of the photo
    /// ([`order_corners`]).
    #[default]
    None,
    /// Turn the enhanced page by the quarter turn [`orient::detect_orientation`] finds (with
    /// [`OrientOptions::default`]); a page without enough text to tell is kept as it lay.
    Auto,
}

/// The settings of [`scan_page`].
#[derive(Debug, Clone, Copy, PartialEq)]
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
    /// Worker threads of the warp and the enhancement (0 = all cores). Default: 0.
    pub threads: usize,
    /// The enhancement of the warped page ([`enhance::enhance`]). Default: [`Mode::Color`], a flat
    /// white page.
    pub mode: Mode,
    /// Turning the page upright. Default: [`OrientPolicy::None`], the page as it lay in the photo
    /// (`docam scan` defaults to [`OrientPolicy::Auto`]).
    pub orient: OrientPolicy,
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
            orient: OrientPolicy::None,
        }
    }
}

/// The focal length used, and where it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FocalReport {
    /// The focal length (pixels; for a camera file, f_x).
    pub px: f64,
    /// Its source.
    pub source: FocalSource,
}

/// The plane of the page in the camera frame (Sec. 6; lengths in units of half the page's
/// diagonal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneReport {
    /// q_3, the unit normal (Eq. 99).
    pub normal: Vector3<f64>,
    /// s, the page's centre (Eq. 100–104).
    pub s: Vector3<f64>,
    /// φ, θ, γ (Eq. 105, 116), radians.
    pub angles: EulerZyz,
}

/// What [`scan_page`] found and made.
#[derive(Debug, Clone)]
pub struct PageScan {
    /// The flat page.
    pub page: Image,
    /// The corners used, TL, TR, BR, BL of the page as it lay in the photo (pixels of the
    /// displayed photo), before any turn: the output's top-left corner is
    /// `corners[rotation.top_left_corner()]`.
    pub corners: [Vector2<f64>; 4],
    /// With [`FocalPolicy::Lens`], the corners undistorted (pixels of the ideal pinhole image
    /// with the same K) on which the geometry was computed; `None` otherwise.
    pub undistorted_corners: Option<[Vector2<f64>; 4]>,
    /// K's focal length and its source.
    pub focal: FocalReport,
    /// The page's aspect ratio (height / width of the output, after any turn) as measured.
    pub measured_aspect: f64,
    /// The paper size snapped to, if any (its aspect and its width and height in mm are the
    /// output's, after any turn).
    pub paper: Option<PaperFit>,
    /// The pose of the page.
    pub plane: PlaneReport,
    /// The output resolution (dpi) when the physical size is known.
    pub dpi: Option<f64>,
    /// What [`orient::detect_orientation`] found ([`OrientPolicy::Auto`]); `None` with
    /// [`OrientPolicy::None`].
    pub orientation: Option<PageOrientation>,
    /// The clockwise turn applied to the page as it lay in the photo ([`Rotation::None`] when the
    /// orientation was not sought or not found).
    pub rotation: Rotation,
}

/// Rectifies one page: K by `options.focal` (`exif_focal_px` is the photo's EXIF focal length in
/// pixels, if any), the page's pose by Sec. 6 refined on the corners ([`rectify::refine_pose`]),
/// the aspect snapped by `options.paper`, the output size by [`output_size`], the warp, the
/// enhancement by `options.mode`, and the turn upright by `options.orient`.
///
/// `corners` are four points in any order ([`order_corners`] orders them).
///
/// ```
/// use docam::image::{Image, PixelFormat};
/// use docam::enhance::Mode;
/// use docam::scan::{scan_page, FocalPolicy, PaperPolicy, ScanOptions};
/// use nalgebra::Vector2;
/// // A photo of a page seen head-on: a 300 × 200 px bright rectangle.
/// let photo = Image::from_fn(400, 300, PixelFormat::Gray, |x, y, p| {
///     p[0] = if (50..350).contains(&x) && (50..250).contains(&y) { 230 } else { 20 }
/// })?;
/// let v = Vector2::new;
/// let corners = [v(49.5, 49.5), v(349.5, 49.5), v(349.5, 249.5), v(49.5, 249.5)];
/// let opts = ScanOptions { focal: FocalPolicy::Given(500.0), paper: PaperPolicy::None, mode: Mode::Photo, ..ScanOptions::default() };
/// let scan = scan_page(&photo, corners, None, &opts)?;
/// assert!((scan.measured_aspect - 2.0 / 3.0).abs() < 1e-9);
/// assert_eq!((scan.page.width(), scan.page.height()), (300, 200));
/// assert!(scan.page.data().iter().all(|&v| v == 230));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`ScanError::Rectify`] when the corners cannot be a rectangle's (collinear, not convex, seen
/// edge-on); [`ScanError::InvalidOption`] for a non-positive dpi, focal length or tolerance;
/// [`ScanError::Warp`] when the output cannot be made; [`ScanError::Enhance`] when the
/// enhancement fails (its thread pool cannot start); [`ScanError::Rotate`] when the page cannot
/// be turned (not for a valid page).
pub fn scan_page(
    photo: &Image,
    corners: [Vector2<f64>; 4],
    exif_focal_px: Option<f64>,
    options: &ScanOptions,
) -> Result<PageScan, ScanError> {
    check_positive("dpi", options.dpi)?;
    check_positive("the snap tolerance", options.snap_tolerance)?;
    let corners = order_corners(corners)?;
    let lens = match options.focal {
        FocalPolicy::Lens(camera) => Some(checked_lens(photo, camera)?),
        _ => None,
    };
    let undistorted_corners = match lens {
        Some(camera) => Some(undistort_corners(&camera, &corners)?),
        None => None,
    };
    let ideal = undistorted_corners.unwrap_or(corners);
    let page_corners = PageCorners::from_report_order(ideal)?;
    let (k, focal) = intrinsics(photo, &page_corners, exif_focal_px, options.focal)?;
    let sec6 = rectify::estimate_pose(&page_corners, &k.matrix())?;
    let pose = rectify::refine_pose(
        &page_corners,
        &k.matrix(),
        &sec6.pose,
        &RefineOptions::default(),
    )?
    .pose;

    let paper = match options.paper {
        PaperPolicy::Auto => rectify::snap(pose.aspect, options.snap_tolerance),
        PaperPolicy::Fixed(p) => p.fit(pose.aspect, f64::INFINITY),
        PaperPolicy::None => None,
    };
    let aspect = paper.map_or(pose.aspect, |p| p.aspect);
    let physical_mm = paper.map(|p| (p.width_mm, p.height_mm));
    let (width, height) = output_size(&ideal, aspect, physical_mm, options.dpi);

    // Output pixel (u, v) → photo μ (the ideal photo, with a lens): the homography taking the
    // output's pixel edges (−½ and width − ½ are the page's edges) to the page's corners there; K
    // and the pose set the output's aspect and size. With a K that fits the corners this is
    // P_G[ρ] after output → ρ; with an inexact K (focal from EXIF or the page, 13 % off on a
    // generated scene) the pose's G misses the corners by its residual and a snapped size adds the
    // snap's difference, and the page would come out cropped or bordered.
    let (w, h) = (f64::from(width) - 0.5, f64::from(height) - 0.5);
    let edges = [
        Vector2::new(-0.5, -0.5),
        Vector2::new(w, -0.5),
        Vector2::new(w, h),
        Vector2::new(-0.5, h),
    ];
    let out_to_photo = estimate::dlt_normalized(&edges, &ideal)?;
    let warp_options = WarpOptions {
        interpolation: options.interpolation,
        threads: options.threads,
        ..WarpOptions::default()
    };
    let page = match lens {
        Some(camera) if !camera.distortion.is_zero() => {
            warp::warp_through_lens(photo, &out_to_photo, &camera, width, height, &warp_options)?
        }
        _ => warp::warp(photo, &out_to_photo, width, height, &warp_options)?,
    };
    let page = match options.mode {
        Mode::Photo => page,
        mode => enhance::enhance(
            &page,
            &EnhanceOptions {
                mode,
                threads: options.threads,
                ..EnhanceOptions::default()
            },
        )?,
    };
    let orientation = match options.orient {
        OrientPolicy::None => None,
        OrientPolicy::Auto => Some(orient::detect_orientation(&page, &OrientOptions::default())),
    };
    let rotation = orientation.and_then(|o| o.rotation).unwrap_or_default();
    let page = rotation.apply(page).map_err(ScanError::Rotate)?;
    let (measured_aspect, paper) = if rotation.swaps_axes() {
        (1.0 / pose.aspect, paper.map(turned_quarter))
    } else {
        (pose.aspect, paper)
    };
    Ok(PageScan {
        page,
        corners,
        undistorted_corners,
        focal,
        measured_aspect,
        paper,
        plane: PlaneReport {
            normal: pose.normal,
            s: pose.translation,
            angles: pose.angles,
        },
        dpi: paper.map(|_| options.dpi),
        orientation,
        rotation,
    })
}

/// The paper fit of a page turned by a quarter: width and height swapped, the aspects inverted.
fn turned_quarter(fit: PaperFit) -> PaperFit {
    PaperFit {
        paper: fit.paper,
        measured_aspect: 1.0 / fit.measured_aspect,
        aspect: 1.0 / fit.aspect,
        width_mm: fit.height_mm,
        height_mm: fit.width_mm,
    }
}

/// K for the photo by `policy` (see [`FocalPolicy`]): pixel units of the displayed image.
fn intrinsics(
    photo: &Image,
    corners: &PageCorners,
    exif_focal_px: Option<f64>,
    policy: FocalPolicy,
) -> Result<(Intrinsics, FocalReport), ScanError> {
    let (width, height) = (photo.width(), photo.height());
    let (px, source) = match policy {
        FocalPolicy::Camera(k) => {
            return Ok((
                k,
                FocalReport {
                    px: k.fx,
                    source: FocalSource::CameraFile,
                },
            ));
        }
        FocalPolicy::Lens(camera) => {
            let k = camera.intrinsics;
            return Ok((
                k,
                FocalReport {
                    px: k.fx,
                    source: FocalSource::CameraFile,
                },
            ));
        }
        FocalPolicy::Given(f) => (f, FocalSource::Given),
        FocalPolicy::SameCamera(f) => (f, FocalSource::SameCamera),
        FocalPolicy::Auto => match exif_focal_px {
            Some(f) if f.is_finite() && f > 0.0 => (f, FocalSource::Exif),
            _ => match rectify::focal_from_page(corners, width, height, &FocalOptions::default()) {
                Ok(estimate) => (estimate.focal, FocalSource::PageVanishingPoints),
                Err(_) => (rectify::focal_prior(width, height), FocalSource::Prior),
            },
        },
    };
    check_positive("the focal length", px)?;
    let centre = NormalizedFrame::new(width, height)
        .map_err(RectifyError::Camera)?
        .centre();
    let k = Intrinsics {
        fx: px,
        fy: px,
        skew: 0.0,
        cx: centre.x,
        cy: centre.y,
    };
    Ok((k, FocalReport { px, source }))
}

/// The lens camera, if it is for the photo's size.
fn checked_lens(photo: &Image, camera: LensCamera) -> Result<LensCamera, ScanError> {
    if (camera.width, camera.height) == (photo.width(), photo.height()) {
        Ok(camera)
    } else {
        Err(ScanError::CameraSize {
            camera_width: camera.width,
            camera_height: camera.height,
            width: photo.width(),
            height: photo.height(),
        })
    }
}

/// The corners (TL, TR, BR, BL, observed pixels) moved to the ideal pinhole image (unchanged
/// without distortion).
fn undistort_corners(
    camera: &LensCamera,
    corners: &[Vector2<f64>; 4],
) -> Result<[Vector2<f64>; 4], ScanError> {
    let mut ideal = *corners;
    if camera.distortion.is_zero() {
        return Ok(ideal);
    }
    for (index, (out, corner)) in ideal.iter_mut().zip(corners).enumerate() {
        *out = camera
            .undistort_pixel(corner)
            .ok_or(ScanError::Undistort { index })?;
    }
    Ok(ideal)
}

fn check_positive(name: &'static str, value: f64) -> Result<(), ScanError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ScanError::InvalidOption {
            name,
            expected: "a positive number",
            value,
        })
    }
}
