//! The second stage of a scan: from a located page to the flat page at its true aspect ratio.

use std::time::Instant;

use nalgebra::Vector2;

use super::locate::lens_for;
use super::photo::ms_since;
use super::report::{
    CameraReport, FocalReport, LOW_CONFIDENCE, OrientationReport, OutputReport, PlaneReport,
    ScanReport, ScanWarning, Timing,
};
use super::{FocalPolicy, Located, OrientPolicy, PaperPolicy, Photo, Scan, ScanError, ScanOptions};
use crate::camera::{Intrinsics, LensCamera, NormalizedFrame};
use crate::enhance::{self, EnhanceOptions, Mode};
use crate::estimate;
use crate::orient::{self, OrientOptions};
use crate::rectify::{
    self, FocalFitOptions, FocalPrior, FocalSource, PageCorners, PaperFit, RectifyError,
    RefineOptions,
};
use crate::warp::{self, WarpOptions};

use super::geometry::output_size;
use super::limits::{self, MAX_THREADS};

/// Rectifies a located page of `photo`: K by `options.focal`, the page's pose by Sec. 6 refined
/// on the corners ([`rectify::refine_pose`]), the aspect snapped by `options.paper`, the output
/// size by [`output_size`], the warp (through the lens with [`FocalPolicy::Lens`]), the
/// enhancement by `options.mode` and the turn upright by `options.orient`.
///
/// # Errors
/// [`ScanError::Rectify`] when the corners cannot be a rectangle's seen by a camera (e.g. seen
/// edge-on); [`ScanError::InvalidOption`] for a non-positive dpi, focal length or tolerance;
/// [`ScanError::TooManyThreads`] above [`MAX_THREADS`]; [`ScanError::OutputTooLarge`] for an
/// output above [`ScanOptions::limits`](super::ScanOptions::limits) (checked before the warp);
/// [`ScanError::Camera`] for a lens camera of another image size; [`ScanError::Warp`] when the
/// output cannot be made; [`ScanError::Enhance`] when the enhancement fails;
/// [`ScanError::Rotate`] when the page cannot be turned (not for a valid page).
pub fn scan_located(
    photo: &Photo,
    located: &Located,
    options: &ScanOptions,
) -> Result<Scan, ScanError> {
    let start = Instant::now();
    check_positive("dpi", options.dpi)?;
    check_positive("the snap tolerance", options.snap_tolerance)?;
    check_threads(options.threads)?;
    let image = &photo.image;
    let size = (image.width(), image.height());
    let lens = lens_for(photo, options.focal)?;
    let ideal = located.geometry_corners();
    let policy = lens.map_or(options.focal, FocalPolicy::Lens);
    let (k, focal) = intrinsics(size, ideal, photo.exif_focal_px, policy)?;
    let sec6 = rectify::estimate_pose(ideal, &k.matrix())?;
    let pose =
        rectify::refine_pose(ideal, &k.matrix(), &sec6.pose, &RefineOptions::default())?.pose;

    let paper = match options.paper {
        PaperPolicy::Auto => rectify::snap(pose.aspect, options.snap_tolerance),
        PaperPolicy::Fixed(p) => p.fit(pose.aspect, f64::INFINITY),
        PaperPolicy::None => None,
    };
    let aspect = paper.map_or(pose.aspect, |p| p.aspect);
    let physical_mm = paper.map(|p| (p.width_mm, p.height_mm));
    let ideal_corners = ideal.report_order();
    let (width, height) = output_size(&ideal_corners, aspect, physical_mm, options.dpi);
    limits::check_output(
        (width, height),
        image.format(),
        options.mode,
        &options.limits,
        physical_mm.map(|_| options.dpi),
    )?;

    // Output pixel (u, v) → photo μ (the ideal photo, with a lens): the homography taking the
    // output's pixel edges (−½ and width − ½ are the page's edges) to the page's corners there; K
    // and the pose set the output's aspect and size. With a K that fits the corners this is
    // P_G[ρ] after output → ρ; with an inexact K (focal from EXIF or the page) the pose's G misses
    // the corners by its residual and a snapped size adds the snap's difference, and the page
    // would come out cropped or bordered.
    let (w, h) = (f64::from(width) - 0.5, f64::from(height) - 0.5);
    let edges = [
        Vector2::new(-0.5, -0.5),
        Vector2::new(w, -0.5),
        Vector2::new(w, h),
        Vector2::new(-0.5, h),
    ];
    let out_to_photo = estimate::dlt_normalized(&edges, &ideal_corners)?;
    let warp_options = WarpOptions {
        interpolation: options.interpolation,
        threads: options.threads,
        ..WarpOptions::default()
    };
    let page = match lens {
        Some(camera) if !camera.distortion.is_zero() => {
            warp::warp_through_lens(image, &out_to_photo, &camera, width, height, &warp_options)?
        }
        _ => warp::warp(image, &out_to_photo, width, height, &warp_options)?,
    };
    let enhance_in = |mode| EnhanceOptions {
        mode,
        threads: options.threads,
        ..EnhanceOptions::default()
    };
    let (page, flat_gray) = match options.mode {
        Mode::Photo => (page, None),
        Mode::Bw => {
            let flat = enhance::enhance(&page, &enhance_in(Mode::Gray))?;
            (enhance::binarize(&flat, &enhance_in(Mode::Bw))?, Some(flat))
        }
        mode => (enhance::enhance(&page, &enhance_in(mode))?, None),
    };
    let detected = match options.orient {
        OrientPolicy::None => None,
        OrientPolicy::Auto => Some(orient::detect_orientation(&page, &OrientOptions::default())),
    };
    let rotation = detected.and_then(|o| o.rotation).unwrap_or_default();
    let page = rotation.apply(page).map_err(ScanError::Rotate)?;
    let flat_gray = flat_gray
        .map(|g| rotation.apply(g))
        .transpose()
        .map_err(ScanError::Rotate)?;
    let (measured_aspect, paper) = if rotation.swaps_axes() {
        (1.0 / pose.aspect, paper.map(turned_quarter))
    } else {
        (pose.aspect, paper)
    };
    let warnings = located
        .source
        .confidence()
        .filter(|&c| c < LOW_CONFIDENCE)
        .map(|confidence| ScanWarning::LowConfidence { confidence })
        .into_iter()
        .collect();
    let report = ScanReport {
        input: photo.name.clone(),
        width: size.0,
        height: size.1,
        corners: located.corners,
        corners_source: located.source,
        focal,
        camera: lens.map(|camera| CameraReport {
            file: None,
            camera,
            undistorted_corners: *ideal,
        }),
        aspect: paper.map_or(measured_aspect, |p| p.aspect),
        measured_aspect,
        paper,
        plane: PlaneReport {
            normal: pose.normal,
            s: pose.translation,
            angles: pose.angles,
        },
        orientation: OrientationReport {
            policy: options.orient,
            rotation,
            detected,
        },
        output: OutputReport {
            path: None,
            width: page.width(),
            height: page.height(),
            dpi: paper.map(|_| options.dpi),
        },
        mode: options.mode,
        timing_ms: Timing {
            decode: photo.decode_ms,
            detect: located.detect_ms,
            rectify: ms_since(start),
            encode: 0.0,
            ocr: 0.0,
        },
        ocr: None,
    };
    Ok(Scan {
        page,
        flat_gray,
        report,
        warnings,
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
    (width, height): (u32, u32),
    corners: &PageCorners,
    exif_focal_px: Option<f64>,
    policy: FocalPolicy,
) -> Result<(Intrinsics, FocalReport), ScanError> {
    let (k, source) = match policy {
        FocalPolicy::Camera(k) | FocalPolicy::Lens(LensCamera { intrinsics: k, .. }) => {
            (k, FocalSource::CameraFile)
        }
        FocalPolicy::SameCamera(camera) => {
            let k = camera.intrinsics_for(width, height);
            check_positive("the focal length", k.fx)?;
            (k, FocalSource::SameCamera)
        }
        FocalPolicy::Given(f) => centred((width, height), f, FocalSource::Given)?,
        FocalPolicy::Auto => match exif_focal_px {
            Some(f) if f.is_finite() && f > 0.0 => centred((width, height), f, FocalSource::Exif)?,
            _ => match rectify::fit_page_focal(corners, width, height, &FocalFitOptions::default())
            {
                Ok(page) if page.from_page => centred(
                    (width, height),
                    page.focal,
                    FocalSource::PageVanishingPoints,
                )?,
                Ok(page) => centred((width, height), page.focal, FocalSource::Prior)?,
                Err(_) => centred(
                    (width, height),
                    FocalPrior::for_image(width, height).median_px(width, height),
                    FocalSource::Prior,
                )?,
            },
        },
    };
    let report = FocalReport {
        px: k.fx,
        principal_point: [k.cx, k.cy],
        source,
    };
    Ok((k, report))
}

/// K of focal length `px` with the principal point at the image centre, square pixels.
fn centred(
    (width, height): (u32, u32),
    px: f64,
    source: FocalSource,
) -> Result<(Intrinsics, FocalSource), ScanError> {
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
    Ok((k, source))
}

fn check_threads(threads: usize) -> Result<(), ScanError> {
    if threads <= MAX_THREADS {
        Ok(())
    } else {
        Err(ScanError::TooManyThreads(threads))
    }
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
