//! The first stage of a scan: the page's corners in the photo, given or detected, and through the
//! lens when the camera has one.

use std::time::Instant;

use nalgebra::Vector2;

use super::photo::ms_since;
use super::{FocalPolicy, LOW_CONFIDENCE, Photo, ScanError, ScanOptions};
use crate::camera::{CameraError, LensCamera};
use crate::detect::{self, DetectOptions};
use crate::rectify::{self, FocalFitOptions, PageCorners, PageView, SharedCamera};
use crate::warp::{self, UndistortOptions};

/// Where a page's corners came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CornersSource {
    /// Found by the page detector, with its confidence in [0, 1].
    Detected {
        /// The detector's confidence.
        confidence: f64,
    },
    /// Given by the caller.
    Given,
}

impl CornersSource {
    /// The name in reports: `detected` or `given`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            CornersSource::Detected { .. } => "detected",
            CornersSource::Given => "given",
        }
    }

    /// The detector's confidence, when the detector found the corners.
    #[must_use]
    pub fn confidence(self) -> Option<f64> {
        match self {
            CornersSource::Detected { confidence } => Some(confidence),
            CornersSource::Given => None,
        }
    }
}

/// A page located in its photo ([`locate`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Located {
    /// The corners in the photo, in the report order.
    pub corners: PageCorners,
    /// With [`FocalPolicy::Lens`], the corners in the ideal pinhole image of the same K (the
    /// undistorted photo), where the geometry of Sec. 6 holds; `None` otherwise.
    pub ideal: Option<PageCorners>,
    /// Where the corners came from.
    pub source: CornersSource,
    /// The photo's size (pixels).
    pub width: u32,
    /// The photo's height (pixels).
    pub height: u32,
    /// Milliseconds spent finding the corners (0 when they were given).
    pub detect_ms: f64,
}

impl Located {
    /// The corners the geometry is computed on: [`Located::ideal`] with a lens, else
    /// [`Located::corners`].
    #[must_use]
    pub fn geometry_corners(&self) -> &PageCorners {
        self.ideal.as_ref().unwrap_or(&self.corners)
    }
}

/// The camera of `policy` for this photo: a lens camera scaled to its size.
pub(super) fn lens_for(
    photo: &Photo,
    policy: FocalPolicy,
) -> Result<Option<LensCamera>, ScanError> {
    match policy {
        FocalPolicy::Lens(camera) => Ok(Some(
            camera.for_image(photo.image.width(), photo.image.height())?,
        )),
        _ => Ok(None),
    }
}

/// Finds the page in `photo`: takes `corners` (any order) when given, else runs the page
/// detector ([`detect::detect_page`]). With a lens camera ([`FocalPolicy::Lens`]) the page is found
/// on the undistorted photo, where its sides are the straight lines the detector looks for, and
/// its corners are mapped to the photo once; given corners are undistorted once.
///
/// # Errors
/// [`ScanError::Detect`] when no page is found, [`ScanError::Rectify`] for corners that cannot
/// be a page's, [`ScanError::Camera`] for a camera of another image size, [`ScanError::Undistort`]
/// where the lens cannot be inverted.
pub fn locate(
    photo: &Photo,
    corners: Option<[Vector2<f64>; 4]>,
    options: &ScanOptions,
) -> Result<Located, ScanError> {
    let (width, height) = (photo.image.width(), photo.image.height());
    let lens = lens_for(photo, options.focal)?;
    let start = Instant::now();
    let (corners, ideal, source) = match corners {
        Some(given) => {
            let corners = PageCorners::from_points(given)?;
            let ideal = match lens {
                Some(camera) => Some(undistort(&camera, &corners)?),
                None => None,
            };
            (corners, ideal, CornersSource::Given)
        }
        None => {
            let detect_options = DetectOptions {
                intrinsics: match options.focal {
                    FocalPolicy::Camera(k) => Some(k),
                    FocalPolicy::Lens(_) => lens.map(|l| l.intrinsics),
                    _ => options.detect.intrinsics,
                },
                ..options.detect.clone()
            };
            match lens.filter(|l| !l.distortion.is_zero()) {
                None => {
                    let found = detect::detect_page(&photo.image, &detect_options)?;
                    let corners = PageCorners::from_report_order(found.corners)?;
                    let source = CornersSource::Detected {
                        confidence: found.confidence,
                    };
                    (corners, lens.map(|_| corners), source)
                }
                Some(camera) => {
                    let straight =
                        warp::undistort(&photo.image, &camera, &UndistortOptions::default())?;
                    let found = detect::detect_page(&straight, &detect_options)?;
                    let ideal = PageCorners::from_report_order(found.corners)?;
                    let source = CornersSource::Detected {
                        confidence: found.confidence,
                    };
                    (distort(&camera, &ideal)?, Some(ideal), source)
                }
            }
        }
    };
    let detect_ms = match source {
        CornersSource::Given => 0.0,
        CornersSource::Detected { .. } => ms_since(start),
    };
    Ok(Located {
        corners,
        ideal,
        source,
        width,
        height,
        detect_ms,
    })
}

/// One camera for pages photographed by it: f, and the principal point when the pages determine
/// it, from all their vanishing points jointly ([`rectify::fit_same_camera`], robust to bad
/// pages), for the first page's image size. It is fitted on the pages whose corners were given
/// or found with a confidence of at least [`LOW_CONFIDENCE`] when there are two or more of
/// them: a page found wrongly can determine f well, and wrongly.
///
/// # Errors
/// [`ScanError::JointFocal`] when the pages do not determine f.
pub fn joint_focal<'a>(
    pages: impl IntoIterator<Item = &'a Located>,
) -> Result<SharedCamera, ScanError> {
    let pages: Vec<&Located> = pages.into_iter().collect();
    let trusted: Vec<&Located> = pages
        .iter()
        .copied()
        .filter(|p| p.source.confidence().is_none_or(|c| c >= LOW_CONFIDENCE))
        .collect();
    let fitted = if trusted.len() >= 2 { trusted } else { pages };
    let views: Vec<PageView> = fitted
        .iter()
        .map(|p| PageView {
            corners: *p.geometry_corners(),
            width: p.width,
            height: p.height,
        })
        .collect();
    rectify::fit_same_camera(&views, &FocalFitOptions::default()).map_err(ScanError::JointFocal)
}

/// The corners moved from the photo to the ideal pinhole image (unchanged without distortion).
fn undistort(camera: &LensCamera, corners: &PageCorners) -> Result<PageCorners, ScanError> {
    if camera.distortion.is_zero() {
        return Ok(*corners);
    }
    let seen = corners.report_order();
    let mut ideal = seen;
    for (index, (out, corner)) in ideal.iter_mut().zip(&seen).enumerate() {
        *out = camera
            .undistort_pixel(corner)
            .ok_or(ScanError::Undistort { index })?;
    }
    Ok(PageCorners::from_report_order(ideal)?)
}

/// The corners moved from the ideal pinhole image to the photo.
fn distort(camera: &LensCamera, ideal: &PageCorners) -> Result<PageCorners, ScanError> {
    let mut seen = ideal.report_order();
    for corner in &mut seen {
        *corner = camera
            .distort_pixel(corner)
            .ok_or(CameraError::SingularIntrinsics)?;
    }
    Ok(PageCorners::from_report_order(seen)?)
}
